//! What a Chapter 3 sweep's result rests on and how far to trust it: the
//! constants of (3.8) that the seed does not give (each with its source or
//! reasoning), whether the best point sits on a grid edge (and which axis to
//! extend, in which direction, to what range), Spearman's rank correlation
//! between ρ_bound (3.2) and ρ_sim (2.75) over the optimal points (the
//! relation of the seed's Figs. 3.1–3.2), whether the maneuver flown matches
//! the grid's `[plant]`, and what an `--extend-until-interior` run did.
//!
//! The list of assumptions is defined here, once; the CLI, the API and the
//! Sweep page show it as sent.

use crate::grid::{Axis, Grid};
use crate::optimizer::PointStatus;
use crate::sweep::{BestPoint, SweepRow};
use serde::{Deserialize, Serialize};

/// One constant (or modelling choice) of the optimisation that the seed does
/// not give, with where its value comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Assumption {
    /// Grid-file key, e.g. `subproblem.gamma0_s`.
    pub field: String,
    /// The seed's symbol, e.g. `γ0`.
    pub symbol: String,
    /// The value in this grid (numbers as written, components joined by `, `).
    pub value: String,
    /// Unit of `value` (empty for ratios and choices).
    pub unit: String,
    /// Source or reasoning; quantities derived from other values say so.
    pub source: String,
}

/// One axis the grid should grow along.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AxisExtension {
    /// Grid-file key of the axis: `grid.k_i`, `grid.lambda_per_s` or `grid.gamma_per_s`.
    pub axis: String,
    /// `down` (below the first value) or `up` (above the last).
    pub direction: String,
    /// First and last value of the axis now.
    pub current: [f64; 2],
    /// The axis with one more value in that direction (`None` when the
    /// axis is at its allowed limit already).
    pub suggested: Option<Axis>,
    /// `suggested` as a grid-file line, e.g. `k_i = { start = 4e-6, … }`.
    pub suggested_text: String,
}

/// The best point sits on a grid edge: the optimum may lie outside the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct EdgeAdvice {
    /// The edges, as [`BestPoint::on_edge`].
    pub on_edge: Vec<String>,
    /// The axes to extend.
    pub extensions: Vec<AxisExtension>,
    /// One sentence for a reader.
    pub message: String,
}

/// Spearman's rank correlation between `rho_bound_rad` and one ρ_sim column
/// over the optimal rows with a finite value in both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct RankCorrelation {
    /// The ρ_sim column (a simulation), e.g. `rho_sim_rad`.
    pub column: String,
    /// The plant that column was flown on (set by the caller that flew it).
    #[serde(default)]
    pub plant: Option<String>,
    /// Rows used.
    pub n: u64,
    /// Of those, flights that crashed (`crashed` column `true`).
    #[serde(default)]
    pub crashed: u64,
    /// Spearman's ρ (ties get average ranks); `None` with fewer than two
    /// rows or a constant column.
    pub spearman: Option<f64>,
}

/// One field of the grid's `[plant]` (or bound settings) that the flown
/// maneuver does not match.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PlantMismatch {
    /// Grid-file key, e.g. `plant.flip_axis`.
    pub field: String,
    /// The grid's value.
    pub grid: String,
    /// The maneuver's value.
    pub maneuver: String,
}

/// Whether the maneuver flown for ρ_sim is the one the grid certifies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PlantCheck {
    /// The maneuver checked (file or preset name).
    pub maneuver: String,
    /// Fields that differ (empty: it matches).
    pub mismatches: Vec<PlantMismatch>,
    /// The run went ahead although they differ (`--force-plant-mismatch`).
    pub forced: bool,
    /// One sentence for a reader.
    pub message: String,
}

/// One grid of an `--extend-until-interior` run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ExtensionStep {
    /// 0 for the grid as given, then 1, 2, ….
    pub step: u32,
    /// Points of this grid.
    pub points: u64,
    /// Points solved in this step (the others were carried over).
    pub computed: u64,
    /// The axes of this grid that differ from the file's, as grid-file lines.
    pub axes: Vec<String>,
    /// The CSV of this grid (file name).
    pub file: String,
    /// The best point's `(k_I, λ, γ)` and `f0` (none when nothing is optimal).
    pub best_index: Option<u64>,
    /// Its `f0` (3.4).
    pub best_f0: Option<f64>,
    /// Its edges.
    pub on_edge: Vec<String>,
}

/// What `--extend-until-interior` did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ExtensionReport {
    /// Most extensions allowed in this run.
    pub max_extensions: u32,
    /// Most points an extended grid may have.
    pub max_points: u64,
    /// Every grid swept, the given one first.
    pub steps: Vec<ExtensionStep>,
    /// The last grid's best point is interior.
    pub interior: bool,
    /// Why it stopped.
    pub stopped: String,
}

/// The Chapter 3 part of a sweep summary.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Chapter3 {
    /// Constants and choices the seed does not give ([`assumptions`]).
    pub assumptions: Vec<Assumption>,
    /// Set when the best point is on a grid edge.
    #[serde(default)]
    pub edge: Option<EdgeAdvice>,
    /// ρ_bound vs ρ_sim, per flown plant (empty without ρ_sim columns).
    #[serde(default)]
    pub rank_correlations: Vec<RankCorrelation>,
    /// Set by the caller that checked a maneuver against the grid.
    #[serde(default)]
    pub plant_check: Option<PlantCheck>,
    /// Set by an `--extend-until-interior` run.
    #[serde(default)]
    pub extension: Option<ExtensionReport>,
}

/// Most extensions one `--extend-until-interior` run may make.
pub const MAX_EXTENSIONS: u32 = 8;
/// Most points an extended grid may have (the rows are held in memory).
pub const MAX_EXTENDED_POINTS: u64 = 3_000_000;

fn join(v: &[f64]) -> String {
    v.iter()
        .map(|x| format!("{x:e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn one(x: f64) -> String {
    format!("{x:e}")
}

/// The constants and modelling choices of the grid's optimisation that the
/// seed does not give, each with its source or reasoning. Derived figures
/// (the torque cap, the ratio to `u_ω`, …) are computed from the grid.
pub fn assumptions(grid: &Grid) -> Vec<Assumption> {
    let f = &grid.file;
    let s = &f.subproblem;
    let j = f.plant.inertia_kg_m2;
    let (jmin, jmax) = (
        j.iter().copied().fold(f64::INFINITY, f64::min),
        j.iter().copied().fold(0.0, f64::max),
    );
    let k_i_min = grid.k_i.first().copied().unwrap_or(0.0);
    let cap = |i: usize| (s.tau_max_n_m[i] - s.e_alpha_max_rad_s2 * k_i_min) / s.e_omega_max_rad_s;
    let cap_max = (0..3).map(cap).fold(f64::NEG_INFINITY, f64::max);
    let u_kp_binds = (0..3).any(|i| s.k_p_max[i] < cap(i));
    let a = |field: &str, symbol: &str, value: String, unit: &str, source: String| Assumption {
        field: field.into(),
        symbol: symbol.into(),
        value,
        unit: unit.into(),
        source,
    };
    let tau_src = match f.vehicle {
        Some(v) => {
            let t = v.roll_pitch_torque_max_n_m();
            format!(
                "not in the seed; the roll/pitch authority at the maneuver's thrust fraction, \
                 4·min(f, 1−f)·T_max·d from [vehicle] (m = {} kg, T/W = {}, d = {} m, f = {}) = {} N·m{}; \
                 one bound for every axis as the seed's guard (the yaw authority is far lower)",
                v.mass_kg,
                v.thrust_to_weight,
                v.arm_moment_m,
                v.maneuver_thrust_fraction,
                one(t),
                // the file writes τ_max rounded (5.144e-3 for 5.143775e-3)
                if s.tau_max_n_m.iter().all(|x| (x - t).abs() <= 1e-4 * t) {
                    ""
                } else {
                    " (this grid's τ_max differs from it)"
                }
            )
        }
        None => "not in the seed; given by this grid file without a [vehicle] to derive it".into(),
    };
    let peak_alpha = 0.75 * s.omega_max_hi_rad_s.powi(2) / std::f64::consts::PI;
    vec![
        a(
            "subproblem.gamma0_s",
            "γ0",
            one(s.gamma0_s),
            "s",
            "not in the seed; weight of ρ3 in f0 = ρ2/(ρ1 + γ0ρ3) (3.4), chosen so that ρ1 \
             (≈ 7e-6 kg·m²) and γ0ρ3 (ρ3 ≈ 1e-4…1e-3 kg·m²/s) weigh alike; a much smaller γ0 \
             puts ρ3 at its floor (no guaranteed decay)"
                .into(),
        ),
        a(
            "subproblem.b_s",
            "b_s",
            one(s.b_s),
            "",
            format!(
                "not in the seed; bound on ρ2/ρ1 of (3.8), overshoot √b_s = {:.2}; must exceed \
                 λ_max(J)/λ_min(J) = {:.3}",
                s.b_s.sqrt(),
                jmax / jmin
            ),
        ),
        a(
            "subproblem.tau_max_n_m",
            "τ_max",
            join(&s.tau_max_n_m),
            "N·m",
            tau_src,
        ),
        a(
            "subproblem.e_omega_max_rad_s",
            "ē_ω,max",
            one(s.e_omega_max_rad_s),
            "rad/s",
            format!(
                "not in the seed; a priori estimate of the largest |e_ω| in the maneuver, {:.0} % \
                 of u_ω",
                100.0 * s.e_omega_max_rad_s / s.omega_max_hi_rad_s
            ),
        ),
        a(
            "subproblem.e_alpha_max_rad_s2",
            "ē_α,max",
            one(s.e_alpha_max_rad_s2),
            "rad/s²",
            format!(
                "not in the seed; a priori estimate of the largest angular-acceleration error, \
                 {:.2} × the profile's peak ¾u_ω²/θ_g1 = {:.0} rad/s² for θ_g1 = π",
                s.e_alpha_max_rad_s2 / peak_alpha,
                peak_alpha
            ),
        ),
        a(
            "subproblem.k_p_min",
            "l_kP",
            join(&s.k_p_min),
            "N·m·s/rad",
            "not in the seed; the torque guard screens a point when no k_P ≥ l_kP fits under τ_max"
                .into(),
        ),
        a(
            "subproblem.k_p_max",
            "u_kP",
            join(&s.k_p_max),
            "N·m·s/rad",
            format!(
                "not in the seed; {} (largest torque cap (τ_max − ē_α,max k_I)/ē_ω,max on this grid: {} N·m·s/rad)",
                if u_kp_binds {
                    "binds where it is below the torque cap"
                } else {
                    "binds nowhere on this grid: K_P is the torque cap at every point"
                },
                one(cap_max)
            ),
        ),
        a(
            "subproblem.k_p_free",
            "K_P",
            s.k_p_free.to_string(),
            "",
            "a larger k_P keeps every feasible point feasible with the same ρs, so the optimum has \
             k_P at its cap min(u_kP, (τ_max − ē_α,max k_I)/ē_ω,max) (exact); with k_p_free = false \
             it is fixed there: K_P is not searched, it is the cap"
                .into(),
        ),
        a(
            "subproblem.omega_max_lo_rad_s",
            "l_ω",
            one(s.omega_max_lo_rad_s),
            "rad/s",
            if s.omega_free {
                "not in the seed; lower end of the free ω_max".into()
            } else {
                "not in the seed; unused while omega_free = false".into()
            },
        ),
        a(
            "subproblem.omega_max_hi_rad_s",
            "u_ω",
            one(s.omega_max_hi_rad_s),
            "rad/s",
            format!(
                "the maneuver's ω_max (checked against the flown maneuver); ω_max is {} \
                 (f0 does not reward ω_max, so a free one sits at l_ω)",
                if s.omega_free {
                    "free in [l_ω, u_ω]"
                } else {
                    "fixed at u_ω"
                }
            ),
        ),
        a(
            "subproblem.rho3_min_kg_m2_s",
            "ρ3,min",
            one(s.rho3_min_kg_m2_s),
            "kg·m²/s",
            "not in the seed; floor on ρ3 so the optimum keeps a guaranteed decay".into(),
        ),
        a(
            "subproblem.margins",
            "",
            format!(
                "{}, {}",
                one(s.margins.inertia_kg_m2),
                one(s.margins.rate_kg_m2_s)
            ),
            "kg·m², kg·m²/s",
            "not in the seed; strictness margins of the independent eigenvalue re-verification"
                .into(),
        ),
        a(
            "grid.gamma_per_s",
            "γ",
            format!(
                "{} … {}",
                one(grid.gamma[0]),
                one(grid.gamma[grid.gamma.len() - 1])
            ),
            "1/s",
            "Table 3.1's axis; γ enters only through K = (γJ)⁻¹ in the Lyapunov function: a \
             change of variables of the certificate, not a gain of the flown controller (2.12)"
                .into(),
        ),
        a(
            "plant.inertia_kg_m2",
            "J",
            join(&j),
            "kg·m²",
            "the grid's [plant]; checked against the flown maneuver's vehicle".into(),
        ),
        a(
            "bounds.e_omega0_rad_s",
            "|e_ω(t0)|",
            one(f.bounds.e_omega0_rad_s),
            "rad/s",
            "not in the seed; ρ_bound (3.2) is written for this initial error (it scales linearly)"
                .into(),
        ),
        a(
            "bounds.horizon_s",
            "t_f − t0",
            one(f.bounds.horizon_s),
            "s",
            "the maneuver's duration (checked against the flown maneuver)".into(),
        ),
    ]
}

/// Ranks with ties given their average rank (1-based). NaN values must be
/// filtered out before.
pub fn average_ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut ranks = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut k = i + 1;
        while k < idx.len() && x[idx[k]] == x[idx[i]] {
            k += 1;
        }
        // positions i..k (0-based) share the ranks i+1..=k
        let r = (i + 1 + k) as f64 / 2.0;
        for &m in &idx[i..k] {
            ranks[m] = r;
        }
        i = k;
    }
    ranks
}

/// Spearman's rank correlation: the Pearson correlation of the average
/// ranks. `None` for fewer than two pairs, unequal lengths or a constant
/// sample.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let (rx, ry) = (average_ranks(x), average_ranks(y));
    let n = x.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some(sxy / (sxx * syy).sqrt())
}

/// Spearman's ρ between `rho_bound_rad` and every hook column named
/// `rho_sim…_rad`, over the optimal rows. `columns` are the file's columns
/// (fixed ones first); a `crashed…` column right after a ρ_sim column counts
/// the crashed flights among the rows used.
pub fn rank_correlations(columns: &[String], rows: &[SweepRow]) -> Vec<RankCorrelation> {
    let fixed = crate::sweep::COLUMNS.len();
    let extra: Vec<&String> = columns.iter().skip(fixed).collect();
    let mut out = Vec::new();
    for (k, name) in extra.iter().enumerate() {
        if !(name.starts_with("rho_sim") && name.ends_with("_rad")) {
            continue;
        }
        let crashed_col = extra
            .get(k + 1)
            .filter(|c| c.starts_with("crashed"))
            .map(|_| k + 1);
        let (mut xs, mut ys, mut crashed) = (Vec::new(), Vec::new(), 0u64);
        for r in rows.iter().filter(|r| r.status == PointStatus::Optimal) {
            let (Some(b), Some(sim)) = (
                r.rho_bound_rad,
                r.extra.get(k).and_then(|s| s.parse::<f64>().ok()),
            ) else {
                continue;
            };
            if !(b.is_finite() && sim.is_finite()) {
                continue;
            }
            xs.push(b);
            ys.push(sim);
            if crashed_col.is_some_and(|c| r.extra.get(c).is_some_and(|v| v == "true")) {
                crashed += 1;
            }
        }
        out.push(RankCorrelation {
            column: (*name).clone(),
            plant: None,
            n: xs.len() as u64,
            crashed,
            spearman: spearman(&xs, &ys),
        });
    }
    out
}

/// Allowed range of each axis's values, as [`Grid::new`] checks them.
fn axis_limits(axis: &str) -> (f64, f64) {
    match axis {
        "grid.k_i" => (0.0, 1e-2),
        "grid.lambda_per_s" => (0.0, 1e5),
        _ => (0.0, 1e6),
    }
}

fn axis_text(key: &str, a: &Axis) -> String {
    let name = key.trim_start_matches("grid.");
    match a {
        Axis::Range { start, stop, step } => {
            format!("{name} = {{ start = {start:e}, stop = {stop:e}, step = {step:e} }}")
        }
        Axis::Values { values } => format!("{name} = {{ values = [{}] }}", join(values)),
    }
}

/// The axis with one more value below its first (`down`) or above its last
/// (`up`): a range keeps its step while the new value stays inside the
/// allowed range (else it becomes a list and the new value halves the first,
/// or adds the last spacing); `None` when no value fits.
pub fn extend_axis(key: &str, spec: &Axis, values: &[f64], down: bool) -> Option<Axis> {
    let (lo, hi) = axis_limits(key);
    let (first, last) = (*values.first()?, *values.last()?);
    let ok = |v: f64| v.is_finite() && v > lo && v <= hi;
    if let Axis::Range { start, stop, step } = spec {
        let (s, e) = if down {
            (start - step, *stop)
        } else {
            (*start, stop + step)
        };
        let new = if down { s } else { e };
        // not below a tenth of a step above zero: a range would be ill-spaced there
        if ok(new) && (!down || new > 0.1 * step) {
            return Some(Axis::Range {
                start: round12(s),
                stop: round12(e),
                step: *step,
            });
        }
    }
    let gap = if values.len() >= 2 {
        if down {
            values[1] - first
        } else {
            last - values[values.len() - 2]
        }
    } else {
        first
    };
    let new = if down {
        if first - gap > 0.1 * gap && ok(first - gap) {
            first - gap
        } else {
            first / 2.0
        }
    } else {
        last + gap
    };
    if !ok(new) {
        return None;
    }
    let mut v = values.to_vec();
    if down {
        v.insert(0, round12(new));
    } else {
        v.push(round12(new));
    }
    Some(Axis::Values { values: v })
}

fn round12(x: f64) -> f64 {
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// The axes a best point's edges ask to extend, in their directions.
pub fn edge_advice(grid: &Grid, best: &BestPoint) -> Option<EdgeAdvice> {
    if best.on_edge.is_empty() {
        return None;
    }
    let mut wanted: Vec<(&'static str, bool)> = Vec::new();
    for e in &best.on_edge {
        let (name, side) = e.split_once('=').unwrap_or((e.as_str(), ""));
        let key = match name {
            "k_i_1" | "k_i_2" | "k_i_3" => "grid.k_i",
            "lambda_per_s" => "grid.lambda_per_s",
            _ => "grid.gamma_per_s",
        };
        let down = side == "min";
        if !wanted.contains(&(key, down)) {
            wanted.push((key, down));
        }
    }
    let axes = &grid.file.grid;
    let mut extensions = Vec::new();
    for (key, down) in wanted {
        let (spec, values) = match key {
            "grid.k_i" => (&axes.k_i, &grid.k_i),
            "grid.lambda_per_s" => (&axes.lambda_per_s, &grid.lambda),
            _ => (&axes.gamma_per_s, &grid.gamma),
        };
        // both sides of one axis: extend the one already extended
        let base = extensions
            .iter()
            .rev()
            .find(|x: &&AxisExtension| x.axis == key)
            .and_then(|x| x.suggested.clone());
        let base_values: Vec<f64>;
        let (spec, values): (&Axis, &[f64]) = match &base {
            Some(b) => {
                base_values = b.points("grid", 0.0, f64::INFINITY).unwrap_or_default();
                (b, &base_values)
            }
            None => (spec, values),
        };
        let suggested = extend_axis(key, spec, values, down);
        extensions.push(AxisExtension {
            axis: key.into(),
            direction: if down { "down" } else { "up" }.into(),
            current: [values[0], values[values.len() - 1]],
            suggested_text: suggested
                .as_ref()
                .map(|a| axis_text(key, a))
                .unwrap_or_else(|| "none: the axis is at its allowed limit".into()),
            suggested,
        });
    }
    let message = format!(
        "The best point is on the grid's edge ({}): the optimum of (3.8) may lie outside the grid. \
         Extend {} (or run with --extend-until-interior).",
        best.on_edge.join(", "),
        extensions
            .iter()
            .map(|x| format!("{} {} ({})", x.axis, x.direction, x.suggested_text))
            .collect::<Vec<_>>()
            .join("; ")
    );
    Some(EdgeAdvice {
        on_edge: best.on_edge.clone(),
        extensions,
        message,
    })
}

/// The Chapter 3 part of a summary that the rows and the grid determine
/// (assumptions, edge advice, rank correlations).
pub fn analyse(
    grid: &Grid,
    columns: &[String],
    rows: &[SweepRow],
    best: Option<&BestPoint>,
) -> Chapter3 {
    Chapter3 {
        assumptions: assumptions(grid),
        edge: best.and_then(|b| edge_advice(grid, b)),
        rank_correlations: rank_correlations(columns, rows),
        plant_check: None,
        extension: None,
    }
}

/// The grid with the axes of `advice` extended (one value each), renamed
/// `NAME-ext-STEP`; `None` when no axis can grow.
pub fn extended_grid(
    grid: &Grid,
    advice: &EdgeAdvice,
    step: u32,
) -> Option<crate::LmiResult<Grid>> {
    let mut file = grid.file.clone();
    let mut any = false;
    for x in &advice.extensions {
        let Some(a) = &x.suggested else { continue };
        any = true;
        match x.axis.as_str() {
            "grid.k_i" => file.grid.k_i = a.clone(),
            "grid.lambda_per_s" => file.grid.lambda_per_s = a.clone(),
            _ => file.grid.gamma_per_s = a.clone(),
        }
    }
    if !any {
        return None;
    }
    let base = grid
        .file
        .name
        .split("-ext-")
        .next()
        .unwrap_or(&grid.file.name)
        .to_string();
    file.name = format!("{base}-ext-{step}");
    Some(Grid::new(file))
}

/// The grid-file lines of the axes of `g` that differ from `base`'s.
pub fn changed_axes(base: &Grid, g: &Grid) -> Vec<String> {
    let (a, b) = (&base.file.grid, &g.file.grid);
    let mut out = Vec::new();
    if a.k_i != b.k_i {
        out.push(axis_text("grid.k_i", &b.k_i));
    }
    if a.lambda_per_s != b.lambda_per_s {
        out.push(axis_text("grid.lambda_per_s", &b.lambda_per_s));
    }
    if a.gamma_per_s != b.gamma_per_s {
        out.push(axis_text("grid.gamma_per_s", &b.gamma_per_s));
    }
    out
}

impl Chapter3 {
    /// The summary as text for a terminal (the CLI prints it to stderr; the
    /// JSON summary carries the same fields).
    pub fn text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::from("Chapter 3 summary\n");
        if let Some(e) = &self.edge {
            let _ = writeln!(s, "  GRID EDGE: {}", e.message);
        } else {
            let _ = writeln!(
                s,
                "  best point: interior to the grid (or no optimal point)"
            );
        }
        if let Some(x) = &self.extension {
            let _ = writeln!(
                s,
                "  --extend-until-interior (at most {} extensions, {} points): {}",
                x.max_extensions, x.max_points, x.stopped
            );
            for st in &x.steps {
                let _ = writeln!(
                    s,
                    "    step {}: {} points ({} solved), {}, best {} f0 = {}, edges [{}]",
                    st.step,
                    st.points,
                    st.computed,
                    if st.axes.is_empty() {
                        "the grid as given".to_string()
                    } else {
                        st.axes.join("; ")
                    },
                    st.best_index.map_or("-".into(), |i| format!("#{i}")),
                    st.best_f0.map_or("-".into(), |f| format!("{f:.6}")),
                    st.on_edge.join(", ")
                );
            }
        }
        if let Some(p) = &self.plant_check {
            let _ = writeln!(
                s,
                "  plant check{}: {}",
                if p.forced && !p.mismatches.is_empty() {
                    " (FORCED)"
                } else {
                    ""
                },
                p.message
            );
        } else {
            let _ = writeln!(s, "  plant check: no maneuver given, not checked");
        }
        for r in &self.rank_correlations {
            let _ = writeln!(
                s,
                "  Spearman ρ(ρ_bound (bound), {} (simulation{})) over {} optimal points ({} crashed): {}",
                r.column,
                r.plant
                    .as_deref()
                    .map(|p| format!(", {p} plant"))
                    .unwrap_or_default(),
                r.n,
                r.crashed,
                r.spearman.map_or("undefined".into(), |v| format!("{v:.4}"))
            );
        }
        let _ = writeln!(s, "  assumptions (constants the seed does not give):");
        for a in &self.assumptions {
            let _ = writeln!(
                s,
                "    {} {} = {} {} — {}",
                a.field, a.symbol, a.value, a.unit, a.source
            );
        }
        s
    }
}
