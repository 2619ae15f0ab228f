//! Sharded sweeps in a shared directory, and their merge (`aerobat sweep
//! --shard i/n`, `aerobat sweep merge`).
//!
//! - **File names**: shard `i/n` of a sweep writes `sweep-shard-IIII-of-NNNN`
//!   `.csv` (its resumable journal, [`crate::run_sweep`]), `.parquet` (when
//!   complete) and `.json` (its [`ShardManifest`], written before the first
//!   row), at least four digits, so that the tasks of an array share one
//!   directory and no two write the same file. The whole grid (`1/1`) keeps
//!   `sweep.csv`, `sweep.parquet` and `sweep.json`.
//! - **Manifest**: the grid file, its fingerprint, the shard, the columns and
//!   what the caller flew the points with (`run`: the maneuver, the plant…,
//!   opaque here). A resume with another `run` is refused, as the CSV header
//!   refuses another grid.
//! - **Merge** ([`merge_shards`]): the manifests of the given directories
//!   must all be of one grid, one `run`, one shard count and one set of
//!   columns; every shard `1..n` must be there exactly once and complete
//!   (every row, no torn tail). The rows are written sorted by point index
//!   with the header of the whole grid, so the merged `sweep.csv` and
//!   `sweep.parquet` are byte for byte those of a single-machine sweep of
//!   the grid; `summary.json` holds the global summary (the counts, the best
//!   point and its grid edges of the single-machine summary, and the
//!   assumptions: plant, vehicle, constants of (3.8), bound settings, `run`).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{LmiError, LmiResult};
use crate::grid::{BoundsSettings, Grid, GridFile, VehicleInfo};
use crate::optimizer::{Plant, SubproblemSettings};
use crate::sweep::{
    BestPoint, COLUMNS, Shard, StatusCounts, SweepRow, header_line, parquet_path, read_existing,
    summarize, write_sweep_csv,
};

/// The `format` of a [`ShardManifest`].
pub const MANIFEST_FORMAT: &str = "aerobat-sweep-shard v1";

/// The file stem of a shard's outputs: `sweep` for the whole grid,
/// `sweep-shard-0003-of-0004` for shard 3/4 (at least four digits, as many
/// as the count needs).
pub fn shard_stem(shard: Shard) -> String {
    if shard == Shard::ALL {
        return "sweep".into();
    }
    let w = shard.count.to_string().len().max(4);
    format!(
        "sweep-shard-{:0w$}-of-{:0w$}",
        shard.number,
        shard.count,
        w = w
    )
}

/// The CSV journal of `shard` in `dir`.
pub fn shard_csv(dir: &Path, shard: Shard) -> PathBuf {
    dir.join(format!("{}.csv", shard_stem(shard)))
}

/// The manifest of `shard` in `dir`.
pub fn shard_manifest_path(dir: &Path, shard: Shard) -> PathBuf {
    dir.join(format!("{}.json", shard_stem(shard)))
}

/// What one shard of a sweep is (`<stem>.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// [`MANIFEST_FORMAT`].
    pub format: String,
    /// The grid file (a merge rebuilds the grid from it).
    pub grid: GridFile,
    /// [`Grid::fingerprint`].
    pub fingerprint: String,
    /// This shard.
    pub shard: Shard,
    /// Points in this shard.
    pub points: u64,
    /// The CSV columns ([`COLUMNS`] then the hook's).
    pub columns: Vec<String>,
    /// What the points were flown with (maneuver, plant…), set by the caller.
    pub run: Value,
}

impl ShardManifest {
    /// The manifest of `shard` of `grid` with `columns` and `run`.
    pub fn new(grid: &Grid, shard: Shard, columns: Vec<String>, run: Value) -> Self {
        ShardManifest {
            format: MANIFEST_FORMAT.into(),
            grid: grid.file.clone(),
            fingerprint: grid.fingerprint(),
            shard,
            points: shard.size(grid.len()),
            columns,
            run,
        }
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> LmiError + '_ {
    move |source| LmiError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn json_err(path: &Path) -> impl Fn(serde_json::Error) -> LmiError + '_ {
    move |e| LmiError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e.to_string()),
    }
}

fn read_manifest(path: &Path) -> LmiResult<ShardManifest> {
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    let m: ShardManifest = serde_json::from_slice(&bytes).map_err(json_err(path))?;
    if m.format != MANIFEST_FORMAT {
        return Err(LmiError::ResumeMismatch {
            path: path.display().to_string(),
            reason: format!("format {:?}, expected {MANIFEST_FORMAT:?}", m.format),
        });
    }
    Ok(m)
}

/// Writes the manifest of a shard into `dir` (atomically), or, when one is
/// there already (a resume), checks that it is the same: another grid,
/// shard, columns or `run` is refused.
pub fn write_manifest(dir: &Path, m: &ShardManifest) -> LmiResult<PathBuf> {
    let path = shard_manifest_path(dir, m.shard);
    if path.exists() {
        let old = read_manifest(&path)?;
        if old != *m {
            let what = if old.fingerprint != m.fingerprint {
                format!("grid {} (fingerprint {})", old.grid.name, old.fingerprint)
            } else if old.run != m.run {
                format!("run settings {}", old.run)
            } else {
                "columns or point count".into()
            };
            return Err(LmiError::ResumeMismatch {
                path: path.display().to_string(),
                reason: format!(
                    "it is of another sweep ({what}); use another --out or remove its files"
                ),
            });
        }
        return Ok(path);
    }
    let tmp = path.with_extension("json.tmp");
    let text = serde_json::to_vec_pretty(m).map_err(json_err(&path))?;
    {
        let mut f = File::create(&tmp).map_err(io_err(&tmp))?;
        f.write_all(&text).map_err(io_err(&tmp))?;
        f.sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, &path).map_err(io_err(&path))?;
    Ok(path)
}

/// The assumptions a sweep's numbers rest on (from the grid file and the
/// manifests' `run`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assumptions {
    /// The grid file's description.
    pub description: String,
    /// Vehicle inertia and maneuver axis.
    pub plant: Plant,
    /// Where `τ_max` comes from.
    pub vehicle: Option<VehicleInfo>,
    /// Constants of (3.8).
    pub subproblem: SubproblemSettings,
    /// Bound settings of ρ_bound (3.2).
    pub bounds: BoundsSettings,
    /// What the points were flown with.
    pub run: Value,
}

/// What [`merge_shards`] wrote (also `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MergeSummary {
    /// The grid's name.
    pub grid: String,
    /// Its fingerprint.
    pub fingerprint: String,
    /// Shards merged.
    pub shards: u32,
    /// Points of the grid (= rows written).
    pub points: u64,
    /// Rows by status.
    pub counts: StatusCounts,
    /// Fraction of rows that passed the pre-screen.
    pub prescreen_pass_rate: f64,
    /// The best point (smallest `f0`), with the grid edges it sits on.
    pub best: Option<BestPoint>,
    /// What the numbers assume.
    pub assumptions: Assumptions,
    /// The merged CSV.
    pub csv: PathBuf,
    /// The merged Parquet file.
    pub parquet: PathBuf,
    /// Assumptions, grid edge, rank correlations ([`crate::Chapter3`]).
    #[serde(default)]
    pub chapter3: crate::Chapter3,
}

/// Whether `name` is a shard manifest's file name (`sweep.json` or
/// `sweep-shard-N-of-M.json`).
fn is_manifest_name(name: &str) -> bool {
    if name == "sweep.json" {
        return true;
    }
    let Some(mid) = name
        .strip_prefix("sweep-shard-")
        .and_then(|r| r.strip_suffix(".json"))
    else {
        return false;
    };
    let mut parts = mid.split("-of-");
    let digits =
        |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_none()
}

fn refuse(reason: String) -> LmiError {
    LmiError::BadInput {
        field: "merge",
        reason,
    }
}

/// Merges the shards found in `dirs` into `out` (created): `sweep.csv`,
/// `sweep.parquet` and `summary.json`. Refuses shards of different grids,
/// runs, shard counts or columns, and missing, duplicated or incomplete
/// shards, naming them.
pub fn merge_shards(dirs: &[PathBuf], out: &Path) -> LmiResult<MergeSummary> {
    merge_shards_of(dirs, out, Shard::ALL)
}

/// [`merge_shards`] for the shards that split the shard `within` of a grid:
/// with shards `k/N`, `N` a multiple of `within.count`, those with
/// `k ≡ within.number (mod within.count)`, which together hold exactly the
/// points of `within`. The merged files are the ones a sweep of `within`
/// alone writes (its header, its rows), byte for byte; any other shard
/// found is refused by name.
pub fn merge_shards_of(dirs: &[PathBuf], out: &Path, within: Shard) -> LmiResult<MergeSummary> {
    if dirs.is_empty() {
        return Err(refuse("no shard directories given".into()));
    }
    let mut found: Vec<(PathBuf, ShardManifest)> = Vec::new();
    for dir in dirs {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .map_err(io_err(dir))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| is_manifest_name(n))
            .collect();
        if names.is_empty() {
            return Err(refuse(format!(
                "{} holds no sweep shard (no sweep.json or sweep-shard-*-of-*.json)",
                dir.display()
            )));
        }
        names.sort();
        for n in names {
            let path = dir.join(&n);
            let m = read_manifest(&path)?;
            found.push((path, m));
        }
    }
    let (first_path, first) = &found[0];
    for (path, m) in &found[1..] {
        let differ = |what: &str, a: String, b: String| {
            refuse(format!(
                "{} and {} are shards of different sweeps: {what} {a} vs {b}",
                first_path.display(),
                path.display()
            ))
        };
        if m.fingerprint != first.fingerprint {
            return Err(differ(
                "grid",
                format!("{} ({})", first.grid.name, first.fingerprint),
                format!("{} ({})", m.grid.name, m.fingerprint),
            ));
        }
        if m.run != first.run {
            return Err(differ(
                "maneuver/run settings",
                first.run.to_string(),
                m.run.to_string(),
            ));
        }
        if m.shard.count != first.shard.count {
            return Err(differ(
                "shard count",
                first.shard.count.to_string(),
                m.shard.count.to_string(),
            ));
        }
        if m.columns != first.columns {
            return Err(differ(
                "columns",
                first.columns.join(","),
                m.columns.join(","),
            ));
        }
    }
    let grid = Grid::new(first.grid.clone())?;
    if grid.fingerprint() != first.fingerprint {
        return Err(refuse(format!(
            "{}: the grid file does not give its fingerprint {}",
            first_path.display(),
            first.fingerprint
        )));
    }
    let n = first.shard.count;
    if n % within.count != 0 {
        return Err(refuse(format!(
            "{}: shards of {n} do not split shard {}/{} (the count must be a multiple of {})",
            first_path.display(),
            within.number,
            within.count,
            within.count
        )));
    }
    // Shard k/n lies in `within` when k ≡ within.number (mod within.count).
    let part_of = |k: u32| (k - 1) % within.count == within.number - 1;
    let mut by_number: BTreeMap<u32, PathBuf> = BTreeMap::new();
    for (path, m) in &found {
        if !part_of(m.shard.number) {
            return Err(refuse(format!(
                "{}: shard {}/{n} is not a part of shard {}/{}",
                path.display(),
                m.shard.number,
                within.number,
                within.count
            )));
        }
        if let Some(other) = by_number.insert(m.shard.number, path.clone()) {
            return Err(refuse(format!(
                "shard {}/{n} is there twice: {} and {}",
                m.shard.number,
                other.display(),
                path.display()
            )));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|&k| part_of(k) && !by_number.contains_key(&k))
        .map(|k| {
            format!(
                "{k}/{n} ({}.csv)",
                shard_stem(Shard {
                    number: k,
                    count: n
                })
            )
        })
        .collect();
    if !missing.is_empty() {
        return Err(refuse(format!(
            "missing shards: {} (run those tasks, then merge again)",
            missing.join(", ")
        )));
    }
    let columns = first.columns.join(",");
    let n_extra = first.columns.len().saturating_sub(COLUMNS.len());
    let total = grid.len();
    let mut rows: Vec<SweepRow> = Vec::with_capacity(within.size(total) as usize);
    let mut incomplete = Vec::new();
    for (&k, manifest) in &by_number {
        let shard = Shard {
            number: k,
            count: n,
        };
        let dir = manifest.parent().unwrap_or(Path::new("."));
        let csv = shard_csv(dir, shard);
        if !csv.exists() {
            incomplete.push(format!("{} (no rows yet)", csv.display()));
            continue;
        }
        let len = std::fs::metadata(&csv).map_err(io_err(&csv))?.len();
        let (shard_rows, valid) =
            read_existing(&csv, &header_line(&grid, shard), &columns, n_extra)?;
        let want = shard.size(total);
        let mut seen = std::collections::BTreeSet::new();
        let clean = shard_rows
            .iter()
            .all(|r| r.index < total && shard.contains(r.index) && seen.insert(r.index));
        if valid != len || shard_rows.len() as u64 != want || !clean {
            incomplete.push(format!(
                "{} ({} of {want} rows{})",
                csv.display(),
                shard_rows.len(),
                if valid != len { ", torn last line" } else { "" }
            ));
            continue;
        }
        rows.extend(shard_rows);
    }
    if !incomplete.is_empty() {
        return Err(refuse(format!(
            "incomplete shards: {} (rerun those tasks: they resume), then merge again",
            incomplete.join(", ")
        )));
    }
    rows.sort_by_key(|r| r.index);
    std::fs::create_dir_all(out).map_err(io_err(out))?;
    let csv = out.join("sweep.csv");
    let header = header_line(&grid, within);
    write_sweep_csv(&csv, &header, &columns, &rows)?;
    let parquet = parquet_path(&csv);
    crate::parquet_out::write_parquet(&parquet, &header, &first.columns, &rows)?;
    let (counts, pass, best) = summarize(&grid, &rows);
    let chapter3 = crate::chapter3::analyse(&grid, &first.columns, &rows, best.as_ref());
    let f = &grid.file;
    let summary = MergeSummary {
        grid: f.name.clone(),
        fingerprint: first.fingerprint.clone(),
        shards: n,
        points: rows.len() as u64,
        counts,
        prescreen_pass_rate: pass,
        best,
        assumptions: Assumptions {
            description: f.description.clone(),
            plant: f.plant.clone(),
            vehicle: f.vehicle,
            subproblem: f.subproblem.clone(),
            bounds: f.bounds,
            run: first.run.clone(),
        },
        csv,
        parquet,
        chapter3,
    };
    let path = out.join("summary.json");
    let text = serde_json::to_vec_pretty(&summary).map_err(json_err(&path))?;
    std::fs::write(&path, text).map_err(io_err(&path))?;
    Ok(summary)
}

/// Joins whatever rows the shards in `dir` hold for the shard `within` of
/// `grid` (complete or not) into the CSV `out`, sorted, under the header of
/// `within` and `columns`: the partial results of a cancelled or failed
/// sharded sweep (a torn last line is left out). Returns the number of rows.
pub fn join_partial(
    grid: &Grid,
    within: Shard,
    dir: &Path,
    columns: &[String],
    out: &Path,
) -> LmiResult<u64> {
    let fingerprint = grid.fingerprint();
    let mut rows: BTreeMap<u64, SweepRow> = BTreeMap::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| is_manifest_name(n))
            .collect();
        names.sort();
        for n in names {
            let Ok(m) = read_manifest(&dir.join(&n)) else {
                continue;
            };
            if m.fingerprint != fingerprint || m.columns != columns {
                continue;
            }
            let csv = shard_csv(dir, m.shard);
            let Ok((_, _, shard_rows)) = crate::sweep::read_sweep(&csv) else {
                continue;
            };
            for r in shard_rows {
                if r.index < grid.len() && m.shard.contains(r.index) && within.contains(r.index) {
                    rows.entry(r.index).or_insert(r);
                }
            }
        }
    }
    write_sweep_csv(
        out,
        &header_line(grid, within),
        &columns.join(","),
        rows.values(),
    )?;
    Ok(rows.len() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_file_names_sort_and_keep_the_whole_grid_name() {
        assert_eq!(shard_stem(Shard::ALL), "sweep");
        assert_eq!(
            shard_stem(Shard {
                number: 3,
                count: 4
            }),
            "sweep-shard-0003-of-0004"
        );
        assert_eq!(
            shard_stem(Shard {
                number: 7,
                count: 12345
            }),
            "sweep-shard-00007-of-12345"
        );
        // 1/1 of a one-task array is the whole grid
        assert_eq!(
            shard_stem(Shard {
                number: 1,
                count: 1
            }),
            "sweep"
        );
        assert!(is_manifest_name("sweep.json"));
        assert!(is_manifest_name("sweep-shard-0003-of-0004.json"));
        assert!(!is_manifest_name("sweep-shard-0003-of-0004.csv"));
        assert!(!is_manifest_name("sweep-shard-x-of-0004.json"));
        assert!(!is_manifest_name("summary.json"));
    }
}
