//! The sweep engine of Chapter 3 steps (ii)–(iii): solve sub-problem (3.8) at
//! every point of a [`Grid`] (or of one shard of it), in parallel on std
//! threads, streaming one CSV row per point to disk as it finishes.
//!
//! - **Pre-screen**: the torque guard of (3.8) and the `b_s` floor rule a
//!   point out exactly before any SDP ([`SubproblemSettings::prescreen`]);
//!   such points still get a row, with status `screened`.
//! - **Resumable**: a restarted sweep reads the existing output, drops a torn
//!   last line (a `SIGKILL` mid-write), truncates the file there and skips
//!   every point already written, so nothing is lost or duplicated.
//! - **Deterministic**: when every point of the shard is done the file is
//!   rewritten sorted by point index (write to `*.tmp`, then rename), so the
//!   same grid always gives the same bytes, whatever the thread count,
//!   interruptions or completion order.
//! - **Shards** `i/n` (1-based) take the points with `index % n == i − 1`.
//! - A [`PointHook`] adds columns per point (e.g. `ρ_sim` from a simulator),
//!   computed on the worker threads.
//! - **Parquet**: when the shard is complete the same rows are also written
//!   to `<out>.parquet` (atomically, after the sorted CSV), see
//!   [`crate::parquet_out`]; the CSV stays the journal a resume reads.
//!
//! [`SubproblemSettings::prescreen`]: crate::SubproblemSettings::prescreen

use crate::chapter3::Chapter3;
use crate::error::{LmiError, LmiResult};
use crate::grid::Grid;
use crate::optimizer::{
    GainPoint, Method, PointStatus, SplitGroup, SubproblemSolution, solve_subproblem, split_axis,
};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The fixed columns of a sweep CSV, in order, each with its unit: `k_I`
/// in N·m·s²/rad = kg·m², `K_P` in N·m·s/rad, `ρ1`, `ρ2` in kg·m², `ρ3` in
/// kg·m²/s; `f0` (3.4) and the overshoot `√(ρ2/ρ1)` are ratios. `index`,
/// `status` and `detail` are no quantities.
pub const COLUMNS: [&str; 19] = [
    "index",
    "k_i_1_kg_m2",
    "k_i_2_kg_m2",
    "k_i_3_kg_m2",
    "lambda_per_s",
    "gamma_per_s",
    "status",
    "detail",
    "k_p_1_n_m_s_rad",
    "k_p_2_n_m_s_rad",
    "k_p_3_n_m_s_rad",
    "omega_max_rad_s",
    "rho1_kg_m2",
    "rho2_kg_m2",
    "rho3_kg_m2_s",
    "f0_ratio",
    "rho_bound_rad",
    "decay_rate_per_s",
    "overshoot_ratio",
];

/// The same columns as files written before the units were in every name
/// had them; [`read_sweep`], [`crate::read_parquet`] and a resume read such
/// files (the rows are the same), and a resume that completes one rewrites
/// it with [`COLUMNS`].
pub const LEGACY_COLUMNS: [&str; 19] = [
    "index",
    "k_i_1",
    "k_i_2",
    "k_i_3",
    "lambda_per_s",
    "gamma_per_s",
    "status",
    "detail",
    "k_p_1",
    "k_p_2",
    "k_p_3",
    "omega_max_rad_s",
    "rho1",
    "rho2",
    "rho3",
    "f0",
    "rho_bound_rad",
    "decay_rate_per_s",
    "overshoot",
];

/// Column names with [`LEGACY_COLUMNS`] renamed to [`COLUMNS`] (hook
/// columns unchanged); other names as they are.
pub fn migrate_columns(columns: &[String]) -> Vec<String> {
    let legacy = columns.len() >= LEGACY_COLUMNS.len()
        && columns[..LEGACY_COLUMNS.len()]
            .iter()
            .zip(LEGACY_COLUMNS)
            .all(|(a, b)| a == b);
    columns
        .iter()
        .enumerate()
        .map(|(i, c)| match COLUMNS.get(i) {
            Some(new) if legacy => new.to_string(),
            _ => c.clone(),
        })
        .collect()
}

/// One shard of a grid: points with `index % count == index_1based − 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Shard {
    /// 1-based shard number, `1 ≤ number ≤ count`.
    pub number: u32,
    /// Number of shards.
    pub count: u32,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard {
        number: 1,
        count: 1,
    };

    /// Parses `"i/n"` with `1 ≤ i ≤ n`.
    pub fn parse(text: &str) -> LmiResult<Self> {
        let bad = || LmiError::BadInput {
            field: "shard",
            reason: format!("expected i/n with 1 ≤ i ≤ n, got {text:?}"),
        };
        let (a, b) = text.split_once('/').ok_or_else(bad)?;
        let number: u32 = a.trim().parse().map_err(|_| bad())?;
        let count: u32 = b.trim().parse().map_err(|_| bad())?;
        if count == 0 || number == 0 || number > count {
            return Err(bad());
        }
        Ok(Self { number, count })
    }

    /// Whether point `index` belongs to this shard.
    pub fn contains(&self, index: u64) -> bool {
        index % u64::from(self.count) == u64::from(self.number - 1)
    }

    /// Number of points of a grid of `total` points in this shard.
    pub fn size(&self, total: u64) -> u64 {
        let (n, k) = (u64::from(self.count), u64::from(self.number - 1));
        total / n + u64::from(total % n > k)
    }
}

/// Options of [`run_sweep`].
#[derive(Debug, Clone)]
pub struct SweepOptions<'a> {
    /// How each sub-problem is solved.
    pub method: Method,
    /// Worker threads (≥ 1).
    pub threads: usize,
    /// The part of the grid to do.
    pub shard: Shard,
    /// Least time between two progress calls.
    pub progress_every: Duration,
    /// Set to stop early: workers take no new points, what is done is kept,
    /// the file is left unsorted for a later resume.
    pub cancel: Option<&'a AtomicBool>,
    /// Solve the points that differ only in the split axis' `k_I` from one
    /// shared SDP where the plant allows it (`optimizer::SplitGroup`; the
    /// default). `false` gives every point its own SDP.
    pub split: bool,
}

impl Default for SweepOptions<'_> {
    fn default() -> Self {
        Self {
            method: Method::CharnesCooper,
            threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            shard: Shard::ALL,
            progress_every: Duration::from_millis(500),
            cancel: None,
            split: true,
        }
    }
}

/// Progress of a running sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Progress {
    /// Points of the shard with a row (including resumed ones).
    pub done: u64,
    /// Points in the shard.
    pub total: u64,
    /// Points found already done in the existing output.
    pub resumed: u64,
    /// Points per second in this run.
    pub rate_per_s: f64,
    /// Estimated seconds left.
    pub eta_s: f64,
}

/// Extra per-point columns computed by the caller, e.g. `ρ_sim`.
pub trait PointHook: Sync {
    /// Names of the extra columns (no commas).
    fn columns(&self) -> Vec<String>;
    /// Values for one point, one per column (commas and newlines are
    /// replaced by spaces).
    fn evaluate(&self, index: u64, point: &GainPoint, solution: &SubproblemSolution)
    -> Vec<String>;
}

/// One row of a sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SweepRow {
    /// Grid index.
    pub index: u64,
    /// The grid point.
    pub point: GainPoint,
    /// Outcome.
    pub status: PointStatus,
    /// Reason, when not optimal (may be empty).
    pub detail: String,
    /// Optimal `K_P`, N·m·s/rad.
    pub k_p: Option<[f64; 3]>,
    /// `ω_max`, rad/s.
    pub omega_max_rad_s: Option<f64>,
    /// `ρ1`, kg·m².
    pub rho1: Option<f64>,
    /// `ρ2`, kg·m².
    pub rho2: Option<f64>,
    /// `ρ3`, kg·m²/s.
    pub rho3: Option<f64>,
    /// `f0` (3.4).
    pub f0: Option<f64>,
    /// `ρ_bound` (3.2), rad.
    pub rho_bound_rad: Option<f64>,
    /// `ρ3/(2ρ2)`, 1/s.
    pub decay_rate_per_s: Option<f64>,
    /// `√(ρ2/ρ1)`.
    pub overshoot: Option<f64>,
    /// Hook columns.
    pub extra: Vec<String>,
}

/// Counts of rows by status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct StatusCounts {
    /// `optimal`.
    pub optimal: u64,
    /// `screened`.
    pub screened: u64,
    /// `infeasible`.
    pub infeasible: u64,
    /// `not_verified`.
    pub not_verified: u64,
    /// `solver_failed`.
    pub solver_failed: u64,
}

/// The best point of a sweep (smallest `f0`, ties to the smallest index).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BestPoint {
    /// Its row.
    pub row: SweepRow,
    /// Axes on which it sits at the first or last grid value and `f0` still
    /// falls towards that edge (the inward neighbour is worse by more than
    /// 1e-9 relative), e.g. `["lambda_per_s=max"]`: the optimum may lie
    /// outside the grid. A plateau along an axis is not an edge.
    pub on_edge: Vec<String>,
}

/// What [`run_sweep`] did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SweepSummary {
    /// Points in the shard.
    pub total: u64,
    /// Rows in the file now.
    pub rows: u64,
    /// Rows that were already there.
    pub resumed: u64,
    /// Rows written in this run.
    pub computed: u64,
    /// All points of the shard have a row (and the file is sorted).
    pub complete: bool,
    /// Rows by status.
    pub counts: StatusCounts,
    /// Fraction of rows that passed the pre-screen.
    pub prescreen_pass_rate: f64,
    /// The best point.
    pub best: Option<BestPoint>,
    /// Wall time of this run, s.
    pub elapsed_s: f64,
    /// The output file (left out where no file is named, as in the server's
    /// job summaries, whose files are the job's downloads).
    #[serde(default, skip_serializing_if = "is_unnamed")]
    #[cfg_attr(feature = "openapi", schema(value_type = String))]
    pub path: PathBuf,
    /// The Parquet copy ([`parquet_path`]), written when `complete`.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(value_type = Option<String>))]
    pub parquet_path: Option<PathBuf>,
    /// What the result rests on and how far to trust it: assumptions, grid
    /// edge, ρ_bound–ρ_sim rank correlation, plant check, extensions.
    #[serde(default)]
    pub chapter3: Chapter3,
}

fn is_unnamed(p: &Path) -> bool {
    p.as_os_str().is_empty()
}

/// Writes a whole sweep CSV at `out`: the header line, the column names
/// and `rows` in the order given, through a temporary file renamed into
/// place (a reader never sees half a file). Every complete sweep file —
/// a finished run, a merge of shards, the joined rows of unfinished
/// shards — is written by this one function, so they agree byte for byte.
pub(crate) fn write_sweep_csv<'a>(
    out: &Path,
    header: &str,
    columns: &str,
    rows: impl IntoIterator<Item = &'a SweepRow>,
) -> LmiResult<()> {
    let tmp = out.with_extension("csv.tmp");
    {
        let f = File::create(&tmp).map_err(io_err(&tmp))?;
        let mut w = BufWriter::new(f);
        writeln!(w, "{header}\n{columns}").map_err(io_err(&tmp))?;
        for r in rows {
            writeln!(w, "{}", r.to_csv()).map_err(io_err(&tmp))?;
        }
        w.flush().map_err(io_err(&tmp))?;
        w.get_ref().sync_all().map_err(io_err(&tmp))?;
    }
    std::fs::rename(&tmp, out).map_err(io_err(out))
}

/// Where the Parquet copy of the sweep CSV `out` goes: same path with the
/// extension `parquet` (`sweep.csv` → `sweep.parquet`).
pub fn parquet_path(out: &Path) -> PathBuf {
    out.with_extension("parquet")
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> LmiError + '_ {
    move |source| LmiError::Io {
        path: path.display().to_string(),
        source,
    }
}

pub(crate) fn header_line(grid: &Grid, shard: Shard) -> String {
    format!(
        "# aerobat-lmi sweep v1 grid={} fingerprint={} shard={}/{} points={}",
        grid.file.name.replace(char::is_whitespace, "_"),
        grid.fingerprint(),
        shard.number,
        shard.count,
        grid.len()
    )
}

pub(crate) fn columns_line(hook: Option<&dyn PointHook>) -> String {
    let mut cols: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
    if let Some(h) = hook {
        cols.extend(h.columns().into_iter().map(|c| clean(&c)));
    }
    cols.join(",")
}

pub(crate) fn clean(s: &str) -> String {
    s.replace([',', '\n', '\r'], " ")
}

fn num(x: Option<f64>) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:e}"),
        _ => String::new(),
    }
}

fn solution_row(
    grid: &Grid,
    index: u64,
    point: GainPoint,
    sol: &SubproblemSolution,
    extra: Vec<String>,
) -> SweepRow {
    let q = grid.bounds_query();
    let optimal = sol.status == PointStatus::Optimal;
    let rhos = if optimal { sol.rhos } else { None };
    SweepRow {
        index,
        point,
        status: sol.status,
        detail: sol.detail.clone().unwrap_or_default(),
        k_p: if optimal { sol.k_p } else { None },
        omega_max_rad_s: if optimal { sol.omega_max_rad_s } else { None },
        rho1: rhos.map(|r| r.rho1),
        rho2: rhos.map(|r| r.rho2),
        rho3: rhos.map(|r| r.rho3),
        f0: if optimal { sol.f0 } else { None },
        rho_bound_rad: rhos.map(|r| r.rho_bound_rad(q.e_omega0_rad_s, q.horizon_s)),
        decay_rate_per_s: rhos.map(|r| r.decay_rate_per_s()),
        overshoot: rhos.map(|r| r.overshoot()),
        extra,
    }
}

impl SweepRow {
    /// The CSV line (no newline).
    pub fn to_csv(&self) -> String {
        let k_p = self.k_p.map(|k| k.map(Some)).unwrap_or([None; 3]);
        let mut f = vec![
            self.index.to_string(),
            num(Some(self.point.k_i[0])),
            num(Some(self.point.k_i[1])),
            num(Some(self.point.k_i[2])),
            num(Some(self.point.lambda_per_s)),
            num(Some(self.point.gamma_per_s)),
            self.status.as_str().to_string(),
            clean(&self.detail),
            num(k_p[0]),
            num(k_p[1]),
            num(k_p[2]),
            num(self.omega_max_rad_s),
            num(self.rho1),
            num(self.rho2),
            num(self.rho3),
            num(self.f0),
            num(self.rho_bound_rad),
            num(self.decay_rate_per_s),
            num(self.overshoot),
        ];
        f.extend(self.extra.iter().map(|e| clean(e)));
        f.join(",")
    }

    /// Parses a CSV line with `n_extra` hook columns; `None` if malformed.
    pub fn from_csv(line: &str, n_extra: usize) -> Option<Self> {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != COLUMNS.len() + n_extra {
            return None;
        }
        let req = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        let opt = |s: &str| -> Option<Option<f64>> {
            if s.is_empty() {
                Some(None)
            } else {
                req(s).map(Some)
            }
        };
        let k_p = [opt(f[8])?, opt(f[9])?, opt(f[10])?];
        let k_p = match k_p {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            [None, None, None] => None,
            _ => return None,
        };
        Some(Self {
            index: f[0].parse().ok()?,
            point: GainPoint {
                k_i: [req(f[1])?, req(f[2])?, req(f[3])?],
                lambda_per_s: req(f[4])?,
                gamma_per_s: req(f[5])?,
            },
            status: PointStatus::parse(f[6])?,
            detail: f[7].to_string(),
            k_p,
            omega_max_rad_s: opt(f[11])?,
            rho1: opt(f[12])?,
            rho2: opt(f[13])?,
            rho3: opt(f[14])?,
            f0: opt(f[15])?,
            rho_bound_rad: opt(f[16])?,
            decay_rate_per_s: opt(f[17])?,
            overshoot: opt(f[18])?,
            extra: f[COLUMNS.len()..].iter().map(|s| s.to_string()).collect(),
        })
    }
}

/// Reads the rows of an existing sweep file whose first two lines must be
/// `header` and `columns`. Returns the rows and the byte length of the
/// valid prefix (a torn or malformed *last* line is not part of it).
pub(crate) fn read_existing(
    path: &Path,
    header: &str,
    columns: &str,
    n_extra: usize,
) -> LmiResult<(Vec<SweepRow>, u64)> {
    let mut text = String::new();
    File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(io_err(path))?;
    let mismatch = |reason: String| LmiError::ResumeMismatch {
        path: path.display().to_string(),
        reason,
    };
    let mut offset = 0usize;
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    // complete lines only: a last segment without '\n' is torn
    let mut start = 0usize;
    for (i, b) in text.bytes().enumerate() {
        if b == b'\n' {
            lines.push((start, &text[start..i]));
            start = i + 1;
        }
    }
    let n = lines.len();
    for (k, &(pos, line)) in lines.iter().enumerate() {
        let end = pos + line.len() + 1;
        match k {
            0 => {
                if line != header {
                    return Err(mismatch(format!(
                        "first line {line:?}, expected {header:?}"
                    )));
                }
            }
            1 => {
                let found: Vec<String> = line.split(',').map(str::to_string).collect();
                if line != columns && migrate_columns(&found).join(",") != columns {
                    return Err(mismatch(format!("columns {line:?}, expected {columns:?}")));
                }
            }
            _ => match SweepRow::from_csv(line, n_extra) {
                Some(r) => rows.push(r),
                None if k + 1 == n => break, // torn last line
                None => return Err(mismatch(format!("malformed line {}", k + 1))),
            },
        }
        offset = end;
    }
    if n < 2 {
        // header incomplete: start over
        return Ok((Vec::new(), 0));
    }
    Ok((rows, offset as u64))
}

/// Reads a sweep file written for `grid` (any shard, any hook columns; the
/// columns of a file with [`LEGACY_COLUMNS`] come back as [`COLUMNS`]).
pub fn read_sweep(path: &Path) -> LmiResult<(String, Vec<String>, Vec<SweepRow>)> {
    let mut text = String::new();
    File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(io_err(path))?;
    let mut lines = text.split_terminator('\n');
    let header = lines.next().unwrap_or_default().to_string();
    let columns: Vec<String> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(str::to_string)
        .collect();
    let columns = migrate_columns(&columns);
    let n_extra = columns.len().saturating_sub(COLUMNS.len());
    let rows = lines
        .filter_map(|l| SweepRow::from_csv(l, n_extra))
        .collect();
    Ok((header, columns, rows))
}

pub(crate) fn summarize(grid: &Grid, rows: &[SweepRow]) -> (StatusCounts, f64, Option<BestPoint>) {
    let mut c = StatusCounts::default();
    let mut best: Option<&SweepRow> = None;
    for r in rows {
        match r.status {
            PointStatus::Optimal => c.optimal += 1,
            PointStatus::Screened => c.screened += 1,
            PointStatus::Infeasible => c.infeasible += 1,
            PointStatus::NotVerified => c.not_verified += 1,
            PointStatus::SolverFailed => c.solver_failed += 1,
        }
        if let (PointStatus::Optimal, Some(f)) = (r.status, r.f0) {
            let better = match best {
                None => true,
                Some(b) => {
                    f < b.f0.unwrap_or(f64::INFINITY)
                        || (f == b.f0.unwrap_or(f64::INFINITY) && r.index < b.index)
                }
            };
            if better {
                best = Some(r);
            }
        }
    }
    let n = rows.len() as f64;
    let pass = if n > 0.0 {
        (n - c.screened as f64) / n
    } else {
        0.0
    };
    // An edge counts only where `f0` still falls towards it: where the inward
    // neighbour is as good (within 1e-9 relative, e.g. a plateau along an axis
    // that does not bind), the edge is only where the tie-break to the
    // smallest index lands, not a sign that the optimum lies outside the grid.
    let f0_of = |index: u64| {
        rows.iter()
            .find(|r| r.index == index && r.status == PointStatus::Optimal)
            .and_then(|r| r.f0)
    };
    let best = best.map(|r| {
        let f = r.f0.unwrap_or(f64::INFINITY);
        let on_edge = grid
            .edges_inward(r.index)
            .into_iter()
            .filter(|(_, inward)| f0_of(*inward).is_none_or(|g| g > f * (1.0 + 1e-9)))
            .map(|(name, _)| name)
            .collect();
        BestPoint {
            row: r.clone(),
            on_edge,
        }
    });
    (c, pass, best)
}

/// Runs (or resumes) a sweep of one shard of `grid` into `out`.
///
/// `progress` is called on the calling thread at most every
/// `opts.progress_every` and once at the end.
pub fn run_sweep(
    grid: &Grid,
    out: &Path,
    opts: &SweepOptions<'_>,
    hook: Option<&dyn PointHook>,
    progress: &mut dyn FnMut(&Progress),
) -> LmiResult<SweepSummary> {
    let t0 = Instant::now();
    if opts.threads == 0 {
        return Err(LmiError::BadInput {
            field: "threads",
            reason: "must be ≥ 1".into(),
        });
    }
    let shard = opts.shard;
    let header = header_line(grid, shard);
    let columns = columns_line(hook);
    let n_extra = columns.split(',').count() - COLUMNS.len();
    let exists = out.exists() && std::fs::metadata(out).map(|m| m.len() > 0).unwrap_or(false);
    let (mut rows, valid_len) = if exists {
        read_existing(out, &header, &columns, n_extra)?
    } else {
        (Vec::new(), 0)
    };
    // drop rows of other shards or out of range (cannot happen unless edited) and duplicates
    let total_points = grid.len();
    let mut done = vec![false; total_points as usize];
    rows.retain(|r| {
        let ok = r.index < total_points && shard.contains(r.index) && !done[r.index as usize];
        if ok {
            done[r.index as usize] = true;
        }
        ok
    });
    let resumed = rows.len() as u64;
    let file = OpenOptions::new()
        .create(true)
        .write(true)
        .truncate(false)
        .open(out)
        .map_err(io_err(out))?;
    file.set_len(valid_len).map_err(io_err(out))?;
    drop(file);
    let file = OpenOptions::new()
        .append(true)
        .open(out)
        .map_err(io_err(out))?;
    let mut w = BufWriter::new(file);
    if valid_len == 0 {
        writeln!(w, "{header}\n{columns}").map_err(io_err(out))?;
        w.flush().map_err(io_err(out))?;
    }
    let settings = &grid.file.subproblem;
    let plant = &grid.file.plant;
    let split = if opts.split {
        split_axis(plant, settings, opts.method)
    } else {
        None
    };
    let (pending, units) = work_units(grid, split, |i| shard.contains(i) && !done[i as usize]);
    let total = shard.size(total_points);
    let cursor = AtomicUsize::new(0);
    // rows travel in batches of one work unit: one hand-over (and at most
    // one wake-up of the writer) per unit, not per row
    let (tx, rx) = mpsc::sync_channel::<Vec<SweepRow>>(512);
    let stop = |c: Option<&AtomicBool>| c.is_some_and(|c| c.load(Ordering::Relaxed));
    let mut computed = 0u64;
    let mut new_rows = Vec::new();
    let mut write_result: LmiResult<()> = Ok(());
    std::thread::scope(|s| {
        for _ in 0..opts.threads.min(units.len().max(1)) {
            let tx = tx.clone();
            let (pending, units, cursor) = (&pending, &units, &cursor);
            s.spawn(move || {
                loop {
                    if stop(opts.cancel) {
                        return;
                    }
                    let k = cursor.fetch_add(1, Ordering::Relaxed);
                    let Some(unit) = units.get(k) else {
                        return;
                    };
                    let chunk = &pending[unit.clone()];
                    let mut group = split.map(|a| SplitGroup::new(plant, settings, a));
                    let mut batch = Vec::with_capacity(chunk.len());
                    for &index in chunk {
                        let point = grid.point(index);
                        // one bad point (a panic in the solver or the hook)
                        // must not end a million-point sweep: it gets a
                        // `solver_failed` row, or empty hook columns
                        let solved = catch_unwind(AssertUnwindSafe(|| match group.as_mut() {
                            Some(g) => g.solve(&point),
                            None => solve_subproblem(plant, &point, settings, opts.method),
                        }));
                        let sol = match solved {
                            Ok(Ok(s)) => s,
                            Ok(Err(e)) => SubproblemSolution {
                                status: PointStatus::SolverFailed,
                                detail: Some(e.to_string()),
                                ..failed_solution()
                            },
                            Err(_) => SubproblemSolution {
                                status: PointStatus::SolverFailed,
                                detail: Some("panic in the solver".into()),
                                ..failed_solution()
                            },
                        };
                        let mut extra = hook
                            .map(|h| {
                                catch_unwind(AssertUnwindSafe(|| h.evaluate(index, &point, &sol)))
                                    .unwrap_or_default()
                            })
                            .unwrap_or_default();
                        extra.resize(n_extra, String::new());
                        batch.push(solution_row(grid, index, point, &sol, extra));
                    }
                    if tx.send(batch).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        let rx = rx; // owned here, so it can be dropped to stop the workers
        let mut last = Instant::now();
        let mut report = |computed: u64, force: bool| {
            if force || last.elapsed() >= opts.progress_every {
                last = Instant::now();
                let el = t0.elapsed().as_secs_f64().max(1e-9);
                let rate = computed as f64 / el;
                let left = total - resumed - computed;
                progress(&Progress {
                    done: resumed + computed,
                    total,
                    resumed,
                    rate_per_s: rate,
                    eta_s: if rate > 0.0 {
                        left as f64 / rate
                    } else {
                        f64::INFINITY
                    },
                });
            }
        };
        loop {
            let batch = match rx.try_recv() {
                Ok(r) => r,
                Err(mpsc::TryRecvError::Empty) => {
                    // flush what we have before blocking
                    if let Err(e) = w.flush() {
                        write_result = Err(io_err(out)(e));
                    }
                    match rx.recv() {
                        Ok(r) => r,
                        Err(_) => break,
                    }
                }
                Err(mpsc::TryRecvError::Disconnected) => break,
            };
            for row in batch {
                if write_result.is_ok()
                    && let Err(e) = writeln!(w, "{}", row.to_csv())
                {
                    write_result = Err(io_err(out)(e));
                }
                new_rows.push(row);
                computed += 1;
                report(computed, false);
            }
            if stop(opts.cancel) {
                // rows still in flight are dropped unwritten (redone on resume)
                break;
            }
        }
        drop(rx);
        report(computed, true);
    });
    w.flush().map_err(io_err(out))?;
    write_result?;
    drop(w);
    rows.extend(new_rows);
    let complete = rows.len() as u64 == total;
    if complete {
        rows.sort_by_key(|r| r.index);
        write_sweep_csv(out, &header, &columns, &rows)?;
        let cols: Vec<String> = columns.split(',').map(str::to_string).collect();
        crate::parquet_out::write_parquet(&parquet_path(out), &header, &cols, &rows)?;
    }
    let (counts, pass, best) = summarize(grid, &rows);
    let cols: Vec<String> = columns.split(',').map(str::to_string).collect();
    let chapter3 = crate::chapter3::analyse(grid, &cols, &rows, best.as_ref());
    Ok(SweepSummary {
        total,
        rows: rows.len() as u64,
        resumed,
        computed,
        complete,
        counts,
        prescreen_pass_rate: pass,
        best,
        elapsed_s: t0.elapsed().as_secs_f64(),
        path: out.to_path_buf(),
        parquet_path: complete.then(|| parquet_path(out)),
        chapter3,
    })
}

/// The points still to do, in the order the workers take them, and the
/// work units (ranges of that list) they take one at a time. With a split
/// axis `a` a unit is the points that differ only in `k_I,a` (one
/// `SplitGroup`); without, chunks of 8 points in index order.
fn work_units(
    grid: &Grid,
    split: Option<usize>,
    todo: impl Fn(u64) -> bool,
) -> (Vec<u64>, Vec<std::ops::Range<usize>>) {
    const CHUNK: usize = 8;
    let total = grid.len();
    let mut pending = Vec::new();
    let mut units = Vec::new();
    match split {
        Some(a) => {
            let (stride, n) = (grid.k_i_stride(a), grid.k_i.len() as u64);
            for base in (0..total).filter(|&i| grid.coords(i).k_i[a] == 0) {
                let start = pending.len();
                pending.extend((0..n).map(|j| base + j * stride).filter(|&i| todo(i)));
                if pending.len() > start {
                    units.push(start..pending.len());
                }
            }
        }
        None => {
            pending.extend((0..total).filter(|&i| todo(i)));
            units.extend(
                (0..pending.len())
                    .step_by(CHUNK)
                    .map(|k| k..(k + CHUNK).min(pending.len())),
            );
        }
    }
    (pending, units)
}

fn failed_solution() -> SubproblemSolution {
    SubproblemSolution {
        status: PointStatus::SolverFailed,
        detail: None,
        k_p: None,
        omega_max_rad_s: None,
        rhos: None,
        f0: None,
        p_z: None,
        b_z: None,
        b_e: None,
        verification: None,
        rho3_at_floor: false,
        b_s_active: false,
        sdp_solves: 0,
    }
}
