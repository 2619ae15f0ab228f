//! `--extend-until-interior`: sweep a grid, and while its best point sits on
//! a grid edge grow the grid by one value along each such axis (in the edge's
//! direction, [`crate::chapter3::extend_axis`]) and sweep the extended grid,
//! until the best point is interior or a stated limit is hit.
//!
//! The rows of the previous grid are carried over: they are written, with
//! their indices in the extended grid, as the start of the extended grid's
//! journal, and [`run_sweep`] resumes from it, so only the new points are
//! solved (a point's row depends only on its gains and the grid's fixed
//! settings, which an extension leaves as they are). Grid `k` goes to
//! `<stem>-ext-<k>.csv` beside `out` (and its Parquet copy).

use crate::chapter3::{
    ExtensionReport, ExtensionStep, MAX_EXTENDED_POINTS, MAX_EXTENSIONS, changed_axes, edge_advice,
    extended_grid,
};
use crate::error::{LmiError, LmiResult};
use crate::grid::Grid;
use crate::sweep::{
    PointHook, Progress, Shard, SweepOptions, SweepRow, SweepSummary, columns_line, header_line,
    read_sweep, run_sweep, write_sweep_csv,
};
use std::path::{Path, PathBuf};

/// Limits of an `--extend-until-interior` run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExtendLimits {
    /// Most extensions, 1 to [`MAX_EXTENSIONS`].
    pub max_extensions: u32,
    /// Most points of an extended grid, up to [`MAX_EXTENDED_POINTS`].
    pub max_points: u64,
}

impl ExtendLimits {
    /// `max_extensions` extensions, grids up to [`MAX_EXTENDED_POINTS`].
    pub fn new(max_extensions: u32) -> LmiResult<Self> {
        let l = Self {
            max_extensions,
            max_points: MAX_EXTENDED_POINTS,
        };
        l.validate()?;
        Ok(l)
    }

    /// Checks the limits; the error names `extend_until_interior`.
    pub fn validate(&self) -> LmiResult<()> {
        if !(1..=MAX_EXTENSIONS).contains(&self.max_extensions) {
            return Err(LmiError::BadInput {
                field: "extend_until_interior",
                reason: format!(
                    "{} extensions is not allowed (allowed: 1 to {MAX_EXTENSIONS})",
                    self.max_extensions
                ),
            });
        }
        if self.max_points == 0 || self.max_points > MAX_EXTENDED_POINTS {
            return Err(LmiError::BadInput {
                field: "extend_until_interior",
                reason: format!(
                    "a limit of {} points is not allowed (allowed: 1 to {MAX_EXTENDED_POINTS})",
                    self.max_points
                ),
            });
        }
        Ok(())
    }
}

/// Where extension `step` of the sweep at `out` goes: `<stem>-ext-<step>.csv`.
pub fn extension_path(out: &Path, step: u32) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    out.with_file_name(format!("{stem}-ext-{step}.csv"))
}

fn index_of(values: &[f64], v: f64) -> Option<usize> {
    values
        .iter()
        .position(|x| (x - v).abs() <= 1e-9 * v.abs().max(x.abs()))
}

/// Writes the rows of `from` (a complete sweep of `old`) as the journal of
/// `new`, each with its index (and exact gains) in `new`.
fn carry_over(
    old: &Grid,
    from: &Path,
    new: &Grid,
    to: &Path,
    hook: Option<&dyn PointHook>,
) -> LmiResult<()> {
    let (_, _, rows) = read_sweep(from)?;
    if rows.len() as u64 != old.len() {
        return Err(LmiError::BadInput {
            field: "extend_until_interior",
            reason: format!(
                "{} holds {} of {} rows",
                from.display(),
                rows.len(),
                old.len()
            ),
        });
    }
    let (nk, nl, ng) = (
        new.k_i.len() as u64,
        new.lambda.len() as u64,
        new.gamma.len() as u64,
    );
    let lost = |r: &SweepRow| LmiError::BadInput {
        field: "extend_until_interior",
        reason: format!(
            "point {} of the old grid is not in the extended one",
            r.index
        ),
    };
    let mut moved = Vec::with_capacity(rows.len());
    for mut r in rows {
        let k: Vec<u64> = r
            .point
            .k_i
            .iter()
            .map(|&v| index_of(&new.k_i, v).map(|i| i as u64))
            .collect::<Option<_>>()
            .ok_or_else(|| lost(&r))?;
        let l = index_of(&new.lambda, r.point.lambda_per_s).ok_or_else(|| lost(&r))? as u64;
        let g = index_of(&new.gamma, r.point.gamma_per_s).ok_or_else(|| lost(&r))? as u64;
        let index = (((k[0] * nk + k[1]) * nk + k[2]) * nl + l) * ng + g;
        r.index = index;
        r.point = new.point(index);
        moved.push(r);
    }
    moved.sort_by_key(|r| r.index);
    write_sweep_csv(
        to,
        &header_line(new, Shard::ALL),
        &columns_line(hook),
        &moved,
    )
}

fn step_of(step: u32, base: &Grid, g: &Grid, s: &SweepSummary, out: &Path) -> ExtensionStep {
    ExtensionStep {
        step,
        points: g.len(),
        computed: s.computed,
        axes: changed_axes(base, g),
        file: out
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        best_index: s.best.as_ref().map(|b| b.row.index),
        best_f0: s.best.as_ref().and_then(|b| b.row.f0),
        on_edge: s
            .best
            .as_ref()
            .map(|b| b.on_edge.clone())
            .unwrap_or_default(),
    }
}

/// [`run_sweep`] of `grid` into `out`, then of extended grids until the best
/// point is interior or `limits` is hit; the last grid's summary, with
/// `chapter3.extension` saying what was done. Whole grids only
/// (`opts.shard` must be `1/1`).
pub fn run_sweep_extending(
    grid: &Grid,
    out: &Path,
    opts: &SweepOptions<'_>,
    hook: Option<&dyn PointHook>,
    progress: &mut dyn FnMut(&Progress),
    limits: ExtendLimits,
) -> LmiResult<SweepSummary> {
    limits.validate()?;
    if opts.shard != Shard::ALL {
        return Err(LmiError::BadInput {
            field: "extend_until_interior",
            reason: "works on the whole grid only (shard 1/1)".into(),
        });
    }
    let mut summary = run_sweep(grid, out, opts, hook, progress)?;
    let mut steps = vec![step_of(0, grid, grid, &summary, out)];
    let mut current = grid.clone();
    let mut current_out = out.to_path_buf();
    let mut interior = false;
    let stopped;
    let mut k = 0u32;
    loop {
        if !summary.complete {
            stopped = "the sweep did not complete (cancelled)".to_string();
            break;
        }
        let Some(best) = &summary.best else {
            stopped = "no optimal point".to_string();
            break;
        };
        let Some(advice) = edge_advice(&current, best) else {
            interior = true;
            stopped = "the best point is interior".to_string();
            break;
        };
        if k == limits.max_extensions {
            stopped = format!(
                "limit of {} extensions reached with the best point on {}",
                limits.max_extensions,
                advice.on_edge.join(", ")
            );
            break;
        }
        let next = match extended_grid(&current, &advice, k + 1) {
            Some(g) => g?,
            None => {
                stopped = "no edge axis can grow further (allowed range reached)".to_string();
                break;
            }
        };
        if next.len() > limits.max_points {
            stopped = format!(
                "the next grid ({}) would have {} points, more than the limit of {}",
                changed_axes(grid, &next).join("; "),
                next.len(),
                limits.max_points
            );
            break;
        }
        k += 1;
        let next_out = extension_path(out, k);
        // an existing journal of this grid (a rerun) already holds the
        // carried rows: resume it
        if !next_out.is_file() {
            carry_over(&current, &current_out, &next, &next_out, hook)?;
        }
        summary = run_sweep(&next, &next_out, opts, hook, progress)?;
        steps.push(step_of(k, grid, &next, &summary, &next_out));
        current = next;
        current_out = next_out;
    }
    summary.chapter3.extension = Some(ExtensionReport {
        max_extensions: limits.max_extensions,
        max_points: limits.max_points,
        steps,
        interior,
        stopped,
    });
    Ok(summary)
}
