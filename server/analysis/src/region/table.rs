//! A map as a table, one row per node (row-major), for CSV and Parquet:
//! `ix, iy, x, y, certified, decay_rate_per_s, rho_bound_rad, margin,
//! binding_block, error, level`. What the axes are (field, unit, scale),
//! the γ, the method and `kind = bound` go into the CSV's first line (a `#`
//! comment) and the Parquet key-value metadata [`METADATA_KEY`].

use aerobat_lmi::{ColumnData, ColumnKind};

use super::{AxisScale, RegionAxis, RegionMap};

/// Column names, in order.
pub const COLUMNS: [&str; 11] = [
    "ix",
    "iy",
    "x",
    "y",
    "certified",
    "decay_rate_per_s",
    "rho_bound_rad",
    "margin",
    "binding_block",
    "error",
    "level",
];

/// Key of the Parquet metadata entry holding [`describe`].
pub const METADATA_KEY: &str = "aerobat.region";

fn axis(name: &str, a: &RegionAxis) -> String {
    let scale = match a.scale {
        AxisScale::Linear => "linear",
        AxisScale::Log => "log",
    };
    let unit = if a.unit.is_empty() {
        "1"
    } else {
        a.unit.as_str()
    };
    format!(
        "{name} = {} ({}, {unit}, {scale}, {} to {})",
        a.field, a.label, a.lo, a.hi
    )
}

/// One line saying what the table holds.
pub fn describe(m: &RegionMap) -> String {
    let gamma = m
        .gamma
        .gamma_per_s
        .map_or("each node's best over 110..230 1/s".to_string(), |g| {
            format!("{g} 1/s")
        });
    format!(
        "aerobat region map, kind = {} ({}, {} controller), {}; {}; n = {}; gamma = {gamma}; |e_omega(t0)| = {} rad/s; decay_rate_per_s = rho3/(2 rho2) of (2.63), rho_bound_rad of (3.2), margin = diagnosis t (uncertified) or hull margin",
        m.kind,
        m.method,
        m.controller,
        axis("x", &m.x),
        axis("y", &m.y),
        m.n,
        m.e0_rad_s
    )
}

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x}"))
}

fn text(s: &Option<String>) -> String {
    s.as_deref().unwrap_or("").replace([',', '\n', '\r'], " ")
}

/// The map as CSV text: a `# …` line ([`describe`]), the header, a row per node.
pub fn csv(m: &RegionMap) -> String {
    let mut out = format!("# {}\n{}\n", describe(m), COLUMNS.join(","));
    for c in &m.cells {
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            c.ix,
            c.iy,
            c.x,
            c.y,
            c.certified,
            num(c.decay_rate_per_s),
            num(c.rho_bound_rad),
            num(c.margin),
            text(&c.binding_block),
            text(&c.error),
            c.level
        ));
    }
    out
}

/// The Parquet schema of [`COLUMNS`].
pub fn schema() -> Vec<(String, ColumnKind)> {
    use ColumnKind::*;
    let kinds = [
        Int64, Int64, Double, Double, OptBool, OptDouble, OptDouble, OptDouble, OptText, OptText,
        Int64,
    ];
    COLUMNS
        .iter()
        .zip(kinds)
        .map(|(n, k)| (n.to_string(), k))
        .collect()
}

/// The map's columns, one row group.
pub fn columns(m: &RegionMap) -> Vec<ColumnData> {
    let c = &m.cells;
    let int = |f: &dyn Fn(usize) -> usize| -> ColumnData {
        ColumnData::Int64((0..c.len()).map(|i| f(i) as i64).collect())
    };
    vec![
        int(&|i| c[i].ix),
        int(&|i| c[i].iy),
        ColumnData::Double(c.iter().map(|x| x.x).collect()),
        ColumnData::Double(c.iter().map(|x| x.y).collect()),
        ColumnData::OptBool(
            c.iter()
                .map(|x| x.error.is_none().then_some(x.certified))
                .collect(),
        ),
        ColumnData::OptDouble(c.iter().map(|x| x.decay_rate_per_s).collect()),
        ColumnData::OptDouble(c.iter().map(|x| x.rho_bound_rad).collect()),
        ColumnData::OptDouble(c.iter().map(|x| x.margin).collect()),
        ColumnData::OptText(c.iter().map(|x| x.binding_block.clone()).collect()),
        ColumnData::OptText(c.iter().map(|x| x.error.clone()).collect()),
        int(&|i| c[i].level),
    ]
}
