//! Parquet copy of a sweep file (issue #5: "CSV and Parquet"), and the
//! one Parquet table writer ([`write_table`]) other tables (a region map) use too.
//!
//! The CSV written by [`run_sweep`](crate::run_sweep) stays the resumable
//! journal: rows are appended as points finish, and a killed sweep resumes
//! from it. The Parquet file is derived from those rows, never appended
//! to: [`run_sweep`](crate::run_sweep) writes `<out>.parquet` (same stem,
//! e.g. `sweep.parquet` next to `sweep.csv`) when the shard is complete —
//! on the first run or on the resume that completes it — to a `*.tmp` file
//! that is fsynced and renamed, so a kill at any moment leaves either no
//! Parquet file or a complete one, and the CSV has every row in both cases.
//! [`csv_to_parquet`] converts any sweep CSV (a partial one too).
//!
//! Schema (one column per CSV column, same names and order): `index`
//! INT64; `k_i_1_kg_m2..k_i_3_kg_m2`, `lambda_per_s`, `gamma_per_s` required
//! DOUBLE; `status`, `detail` required UTF8; `k_p_1_n_m_s_rad` …
//! `overshoot_ratio` optional DOUBLE
//! (null where the CSV is empty); the simulate hook's columns typed
//! ([`hook_kind`]): `rho_sim_rad` optional DOUBLE, `crashed` optional
//! BOOLEAN (null where the CSV has no number or `true`/`false`, e.g. an
//! unsolved point or a flight that failed to start, `error: …` in the CSV);
//! any other hook column required UTF8, verbatim. The CSV's first line (grid name,
//! fingerprint, shard) is the key-value metadata `aerobat.sweep.header`.
//! Uncompressed (the `parquet` crate is built without codecs, see
//! docs/lmi.md), one row group per 65,536 rows.

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;

use crate::error::{LmiError, LmiResult};
use crate::optimizer::{GainPoint, PointStatus};
use crate::sweep::{COLUMNS, SweepRow, clean, read_sweep};

/// Rows per Parquet row group.
pub const ROW_GROUP_ROWS: usize = 65_536;

/// Key of the key-value metadata entry holding the CSV's first line.
pub const HEADER_KEY: &str = "aerobat.sweep.header";

fn pq_err(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> LmiError + '_ {
    move |e| LmiError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> LmiError + '_ {
    move |source| LmiError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Column kinds of the schema, in [`COLUMNS`] order then the hook columns.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Index,
    Double,
    Text,
    OptDouble,
    /// A hook column holding a number as text (null when not a number).
    HookDouble,
    /// A hook column holding `true`/`false` (null otherwise).
    HookBool,
}

/// The Parquet type of a hook column, by name: the simulate hook's
/// `rho_sim_rad` and `rho_sim_nominal_rad` (ρ_sim (2.75), rad) are DOUBLE,
/// `crashed` and `crashed_nominal` BOOLEAN; other hook columns stay text.
fn hook_kind(name: &str) -> Kind {
    match name {
        "rho_sim_rad" | "rho_sim_nominal_rad" => Kind::HookDouble,
        "crashed" | "crashed_nominal" => Kind::HookBool,
        _ => Kind::Text,
    }
}

fn kind_of(columns: &[String], i: usize) -> Kind {
    match i {
        0 => Kind::Index,
        1..=5 => Kind::Double,
        6 | 7 => Kind::Text,
        8..=18 => Kind::OptDouble,
        _ => hook_kind(columns.get(i).map_or("", String::as_str)),
    }
}

/// Parquet's schema parser takes identifiers only.
fn sanitize(c: &str) -> String {
    let s: String = c
        .chars()
        .map(|ch| {
            if ch.is_ascii_alphanumeric() || ch == '_' {
                ch
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|ch: char| ch.is_ascii_digit()) {
        format!("c_{s}")
    } else {
        s
    }
}

fn opt_values(row: &SweepRow, i: usize) -> Option<f64> {
    let k_p = row.k_p.map(|k| k.map(Some)).unwrap_or([None; 3]);
    let v = match i {
        8..=10 => k_p[i - 8],
        11 => row.omega_max_rad_s,
        12 => row.rho1,
        13 => row.rho2,
        14 => row.rho3,
        15 => row.f0,
        16 => row.rho_bound_rad,
        17 => row.decay_rate_per_s,
        18 => row.overshoot,
        _ => None,
    };
    // the CSV leaves non-finite numbers empty
    v.filter(|x| x.is_finite())
}

fn req_value(row: &SweepRow, i: usize) -> f64 {
    match i {
        1..=3 => row.point.k_i[i - 1],
        4 => row.point.lambda_per_s,
        _ => row.point.gamma_per_s,
    }
}

fn text_value(row: &SweepRow, i: usize) -> String {
    // the CSV's cleaning (commas, newlines → spaces), so both files agree
    match i {
        6 => row.status.as_str().to_string(),
        7 => clean(&row.detail),
        _ => row
            .extra
            .get(i - COLUMNS.len())
            .map(|e| clean(e))
            .unwrap_or_default(),
    }
}

/// The Parquet type of one column of a [`write_table`] table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// required INT64
    Int64,
    /// required DOUBLE
    Double,
    /// optional DOUBLE
    OptDouble,
    /// optional BOOLEAN
    OptBool,
    /// required BYTE_ARRAY (UTF8)
    Text,
    /// optional BYTE_ARRAY (UTF8)
    OptText,
}

/// The values of one column of a row group, of its [`ColumnKind`].
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    Int64(Vec<i64>),
    Double(Vec<f64>),
    OptDouble(Vec<Option<f64>>),
    OptBool(Vec<Option<bool>>),
    Text(Vec<String>),
    OptText(Vec<Option<String>>),
}

/// Definition levels of an optional column, and its present values.
fn levels<T: Clone>(all: &[Option<T>]) -> (Vec<i16>, Vec<T>) {
    let def = all.iter().map(|v| i16::from(v.is_some())).collect();
    (def, all.iter().flatten().cloned().collect())
}

fn bytes(v: &[String]) -> Vec<ByteArray> {
    v.iter()
        .map(|s| ByteArray::from(s.as_bytes().to_vec()))
        .collect()
}

/// Writes a table to `path`, atomically (`path.tmp`, fsync, rename): the
/// schema `message` with `columns` (names are sanitised to identifiers),
/// `metadata` as key-value metadata, and one row group per item of
/// `groups` (each one [`ColumnData`] per column, in order, of its kind).
/// Uncompressed, the writer's default encodings.
pub fn write_table(
    path: &Path,
    message: &str,
    created_by: &str,
    metadata: Vec<(String, String)>,
    columns: &[(String, ColumnKind)],
    groups: impl IntoIterator<Item = Vec<ColumnData>>,
) -> LmiResult<()> {
    let mut schema_text = format!("message {message} {{\n");
    for (name, kind) in columns {
        let name = sanitize(name);
        schema_text.push_str(&match kind {
            ColumnKind::Int64 => format!("  required int64 {name};\n"),
            ColumnKind::Double => format!("  required double {name};\n"),
            ColumnKind::OptDouble => format!("  optional double {name};\n"),
            ColumnKind::OptBool => format!("  optional boolean {name};\n"),
            ColumnKind::Text => format!("  required binary {name} (UTF8);\n"),
            ColumnKind::OptText => format!("  optional binary {name} (UTF8);\n"),
        });
    }
    schema_text.push('}');
    let tmp = path.with_extension("parquet.tmp");
    let schema = parquet::schema::parser::parse_message_type(&schema_text).map_err(pq_err(path))?;
    let kv = metadata
        .into_iter()
        .map(|(k, v)| KeyValue::new(k, v))
        .collect();
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(kv))
        .set_created_by(created_by.to_string())
        .build();
    let file = File::create(&tmp).map_err(io_err(&tmp))?;
    let mut w = SerializedFileWriter::new(file, Arc::new(schema as Type), Arc::new(props))
        .map_err(pq_err(&tmp))?;
    for group in groups {
        let mut rg = w.next_row_group().map_err(pq_err(&tmp))?;
        let mut data = group.iter();
        while let Some(mut col) = rg.next_column().map_err(pq_err(&tmp))? {
            let Some(d) = data.next() else {
                return Err(LmiError::BadInput {
                    field: "columns",
                    reason: format!("a row group has fewer than {} columns", columns.len()),
                });
            };
            let written = match d {
                ColumnData::Int64(v) => col.typed::<Int64Type>().write_batch(v, None, None),
                ColumnData::Double(v) => col.typed::<DoubleType>().write_batch(v, None, None),
                ColumnData::OptDouble(all) => {
                    let (def, v) = levels(all);
                    col.typed::<DoubleType>().write_batch(&v, Some(&def), None)
                }
                ColumnData::OptBool(all) => {
                    let (def, v) = levels(all);
                    col.typed::<BoolType>().write_batch(&v, Some(&def), None)
                }
                ColumnData::Text(v) => {
                    col.typed::<ByteArrayType>()
                        .write_batch(&bytes(v), None, None)
                }
                ColumnData::OptText(all) => {
                    let (def, v) = levels(all);
                    col.typed::<ByteArrayType>()
                        .write_batch(&bytes(&v), Some(&def), None)
                }
            };
            written.map_err(pq_err(&tmp))?;
            col.close().map_err(pq_err(&tmp))?;
        }
        rg.close().map_err(pq_err(&tmp))?;
    }
    let file = w.into_inner().map_err(pq_err(&tmp))?;
    file.sync_all().map_err(io_err(&tmp))?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(io_err(path))?;
    Ok(())
}

/// The sweep column `i` of `chunk`, as [`write_table`] data.
fn sweep_column(columns: &[String], chunk: &[SweepRow], i: usize) -> ColumnData {
    match kind_of(columns, i) {
        Kind::Index => ColumnData::Int64(
            chunk
                .iter()
                .map(|r| i64::try_from(r.index).unwrap_or(i64::MAX))
                .collect(),
        ),
        Kind::Double => ColumnData::Double(chunk.iter().map(|r| req_value(r, i)).collect()),
        Kind::OptDouble => ColumnData::OptDouble(chunk.iter().map(|r| opt_values(r, i)).collect()),
        Kind::HookDouble => ColumnData::OptDouble(
            chunk
                .iter()
                .map(|r| {
                    text_value(r, i)
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                })
                .collect(),
        ),
        Kind::HookBool => ColumnData::OptBool(
            chunk
                .iter()
                .map(|r| match text_value(r, i).as_str() {
                    "true" => Some(true),
                    "false" => Some(false),
                    _ => None,
                })
                .collect(),
        ),
        Kind::Text => ColumnData::Text(chunk.iter().map(|r| text_value(r, i)).collect()),
    }
}

/// Writes `rows` (in the given order) with the CSV's `header` line and
/// `columns` (the fixed [`COLUMNS`] then any hook columns) to `path`,
/// atomically ([`write_table`], one row group per [`ROW_GROUP_ROWS`] rows).
pub fn write_parquet(
    path: &Path,
    header: &str,
    columns: &[String],
    rows: &[SweepRow],
) -> LmiResult<()> {
    if columns.len() < COLUMNS.len() || columns[..COLUMNS.len()] != COLUMNS {
        return Err(LmiError::BadInput {
            field: "columns",
            reason: format!("must start with the {} sweep columns", COLUMNS.len()),
        });
    }
    let schema: Vec<(String, ColumnKind)> = (0..columns.len())
        .map(|i| {
            let kind = match kind_of(columns, i) {
                Kind::Index => ColumnKind::Int64,
                Kind::Double => ColumnKind::Double,
                Kind::OptDouble | Kind::HookDouble => ColumnKind::OptDouble,
                Kind::HookBool => ColumnKind::OptBool,
                Kind::Text => ColumnKind::Text,
            };
            (columns[i].clone(), kind)
        })
        .collect();
    let groups = rows.chunks(ROW_GROUP_ROWS).map(|chunk| {
        (0..columns.len())
            .map(|i| sweep_column(columns, chunk, i))
            .collect()
    });
    write_table(
        path,
        "aerobat_sweep",
        "aerobat-lmi sweep",
        vec![(HEADER_KEY.to_string(), header.to_string())],
        &schema,
        groups,
    )
}

/// Converts the sweep CSV `csv` (complete or partial; rows in file order)
/// into the Parquet file `parquet`. Returns the number of rows.
pub fn csv_to_parquet(csv: &Path, parquet: &Path) -> LmiResult<u64> {
    let (header, columns, rows) = read_sweep(csv)?;
    write_parquet(parquet, &header, &columns, &rows)?;
    Ok(rows.len() as u64)
}

/// Reads a Parquet file written by [`write_parquet`]: the header line, the
/// column names and the rows, in file order. Typed hook columns come back
/// as the CSV writes them (`{}` of the number, `true`/`false`), nulls as
/// empty text.
pub fn read_parquet(path: &Path) -> LmiResult<(String, Vec<String>, Vec<SweepRow>)> {
    let file = File::open(path).map_err(io_err(path))?;
    let reader = SerializedFileReader::new(file).map_err(pq_err(path))?;
    let meta = reader.metadata().file_metadata();
    let header = meta
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == HEADER_KEY))
        .and_then(|k| k.value.clone())
        .unwrap_or_default();
    let columns: Vec<String> = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let columns = crate::sweep::migrate_columns(&columns);
    let bad = |reason: String| LmiError::ResumeMismatch {
        path: path.display().to_string(),
        reason,
    };
    if columns.len() < COLUMNS.len() || columns[..COLUMNS.len()] != COLUMNS {
        return Err(bad("not a sweep Parquet file (columns differ)".into()));
    }
    let mut rows = Vec::new();
    for (n, row) in reader.get_row_iter(None).map_err(pq_err(path))?.enumerate() {
        let row = row.map_err(pq_err(path))?;
        let f: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
        let malformed = || bad(format!("row {n} does not have the sweep schema"));
        let dbl = |i: usize| match f.get(i) {
            Some(Field::Double(v)) => Ok(Some(*v)),
            Some(Field::Null) => Ok(None),
            _ => Err(malformed()),
        };
        let req = |i: usize| dbl(i)?.ok_or_else(malformed);
        let text = |i: usize| match f.get(i) {
            Some(Field::Str(s)) => Ok(s.clone()),
            Some(Field::Double(v)) if i >= COLUMNS.len() => Ok(format!("{v}")),
            Some(Field::Bool(b)) if i >= COLUMNS.len() => Ok(format!("{b}")),
            Some(Field::Null) if i >= COLUMNS.len() => Ok(String::new()),
            _ => Err(malformed()),
        };
        let index = match f.first() {
            Some(Field::Long(v)) => u64::try_from(*v).map_err(|_| malformed())?,
            _ => return Err(malformed()),
        };
        let k_p = match (dbl(8)?, dbl(9)?, dbl(10)?) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            (None, None, None) => None,
            _ => return Err(malformed()),
        };
        rows.push(SweepRow {
            index,
            point: GainPoint {
                k_i: [req(1)?, req(2)?, req(3)?],
                lambda_per_s: req(4)?,
                gamma_per_s: req(5)?,
            },
            status: PointStatus::parse(&text(6)?).ok_or_else(malformed)?,
            detail: text(7)?,
            k_p,
            omega_max_rad_s: dbl(11)?,
            rho1: dbl(12)?,
            rho2: dbl(13)?,
            rho3: dbl(14)?,
            f0: dbl(15)?,
            rho_bound_rad: dbl(16)?,
            decay_rate_per_s: dbl(17)?,
            overshoot: dbl(18)?,
            extra: (COLUMNS.len()..columns.len())
                .map(text)
                .collect::<LmiResult<_>>()?,
        });
    }
    Ok((header, columns, rows))
}
