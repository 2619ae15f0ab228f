//! Sub-problem (3.8) of the gain optimizer (Chapter 3, MODEL.md §5): for fixed
//! `(k_I, λ, γ)` minimise `f0 = ρ2 / (ρ1 + γ0 ρ3)` (3.4) over
//! `z_op = (k_P, ω_max, P_z, B_z, B_e)` under the Proposition 2.5 LMIs,
//! `ρ2 − b_s ρ1 ≤ 0`, box bounds on `k_P` and `ω_max`, and the torque guard
//! `ē_ω,max k_P + ē_α,max k_I ≤ τ_max` (componentwise).
//!
//! Two exact methods:
//! - [`Method::CharnesCooper`] (production): one SDP, the perspective
//!   transformation of the linear-fractional objective (see
//!   [`crate::formulation`]);
//! - [`Method::Bisection`] (the seed's, kept as a test oracle): bisection on
//!   the level `s`, each step a convex feasibility problem "is `f0 ≤ s`
//!   reachable", decided by the sign of `min ρ2 − s(ρ1 + γ0 ρ3)`; a feasible
//!   step also lowers the upper end to the `f0` of the point it found.
//!
//! Two exact reductions keep the production SDP small:
//! - `k_P` enters only `A_e,1` and `A_e,2`, each with coefficient `+I`, so any
//!   feasible point stays feasible with the same `ρ`s when `k_P` grows: the
//!   optimum is attained at the largest allowed
//!   `k_P = min(u_kP, (τ_max − ē_α k_I)/ē_ω)` (componentwise). `k_P` is fixed
//!   there unless [`SubproblemSettings::k_p_free`] asks to keep it a variable
//!   (the bisection oracle does, and the tests check both give one answer).
//! - `ω_max` is not rewarded by `f0` and a larger `ω_max` only adds
//!   constraints (Proposition 2.1), so left free it would sit at its lower
//!   bound: a slower maneuver. It is fixed at its upper bound `u_ω` (the
//!   maneuver's speed) unless [`SubproblemSettings::omega_free`] is set.

use crate::certificate::{Rhos, read_candidate};
use crate::error::{LmiError, LmiResult};
use crate::formulation::{
    BE_BASE, Form, Formulation, KpMode, OmegaMode, P_BASE, R1, R2, R3, Ratio, TAU,
};
use crate::model::{Data, SCALE, arr3};
use crate::sdp::sym_var;
use crate::verify::{Margins, Verification, check};
use serde::{Deserialize, Serialize};

/// The vehicle and maneuver a sweep is for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Plant {
    /// Diagonal of `J`, kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Body-fixed flip axis (normalised here).
    pub flip_axis: [f64; 3],
    /// Smallest reference speed of the maneuver, rad/s (0 for a flip).
    #[serde(default)]
    pub omega_min_rad_s: f64,
}

/// The fixed parameters `(k_I, λ, γ)` of one sub-problem (one grid point).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct GainPoint {
    /// Diagonal of `K_I`, N·m·s²/rad.
    pub k_i: [f64; 3],
    /// `λ`, 1/s.
    pub lambda_per_s: f64,
    /// `γ`, 1/s.
    pub gamma_per_s: f64,
}

/// Constants of sub-problem (3.8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SubproblemSettings {
    /// Weight `γ0` of (3.4), seconds (ρ1 is kg·m², ρ3 kg·m²/s).
    pub gamma0_s: f64,
    /// Upper bound `b_s` on `ρ2/ρ1` (3.8).
    pub b_s: f64,
    /// Lower bounds `l_kP`, N·m·s/rad.
    pub k_p_min: [f64; 3],
    /// Upper bounds `u_kP`, N·m·s/rad.
    pub k_p_max: [f64; 3],
    /// `l_ω`, rad/s.
    pub omega_max_lo_rad_s: f64,
    /// `u_ω`, rad/s (the maneuver's `ω_max`).
    pub omega_max_hi_rad_s: f64,
    /// `τ_max`, N·m, per axis.
    pub tau_max_n_m: [f64; 3],
    /// `ē_ω,max`, rad/s.
    pub e_omega_max_rad_s: f64,
    /// `ē_α,max`, rad/s².
    pub e_alpha_max_rad_s2: f64,
    /// Floor on the guaranteed decay term `ρ3`, kg·m²/s (keeps the optimum
    /// off `ρ3 = 0` for small `γ0`).
    pub rho3_min_kg_m2_s: f64,
    /// Keep `k_P` a decision variable instead of fixing it at its cap.
    #[serde(default)]
    pub k_p_free: bool,
    /// Let `ω_max` float in `[l_ω, u_ω]` instead of fixing it at `u_ω`.
    #[serde(default)]
    pub omega_free: bool,
    /// Skip the pre-screen and send every point to the SDP (to test the
    /// screen; results are the same, only slower).
    #[serde(default)]
    pub no_prescreen: bool,
    /// Strictness margins of the re-verification.
    #[serde(default)]
    pub margins: Margins,
}

impl SubproblemSettings {
    /// Checks ranges; errors name the field.
    pub fn validate(&self) -> LmiResult<()> {
        let bad = |field: &'static str, reason: String| Err(LmiError::BadInput { field, reason });
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(self.gamma0_s) {
            return bad("gamma0_s", format!("must be > 0 s, got {}", self.gamma0_s));
        }
        if !(self.b_s.is_finite() && self.b_s >= 1.0) {
            return bad(
                "b_s",
                format!("must be ≥ 1 (it bounds ρ2/ρ1), got {}", self.b_s),
            );
        }
        for i in 0..3 {
            if !(self.k_p_min[i].is_finite()
                && self.k_p_min[i] >= 0.0
                && self.k_p_min[i] <= self.k_p_max[i]
                && self.k_p_max[i].is_finite())
            {
                return bad(
                    "k_p_min",
                    format!("need 0 ≤ k_p_min ≤ k_p_max (finite), axis {i}"),
                );
            }
            if !pos(self.tau_max_n_m[i]) {
                return bad("tau_max_n_m", format!("must be > 0, axis {i}"));
            }
        }
        if !(self.omega_max_lo_rad_s.is_finite()
            && self.omega_max_hi_rad_s.is_finite()
            && 0.0 <= self.omega_max_lo_rad_s
            && self.omega_max_lo_rad_s <= self.omega_max_hi_rad_s)
        {
            return bad(
                "omega_max_lo_rad_s",
                "need 0 ≤ omega_max_lo ≤ omega_max_hi".into(),
            );
        }
        if !pos(self.e_omega_max_rad_s) {
            return bad("e_omega_max_rad_s", "must be > 0".into());
        }
        if !(self.e_alpha_max_rad_s2.is_finite() && self.e_alpha_max_rad_s2 >= 0.0) {
            return bad("e_alpha_max_rad_s2", "must be ≥ 0".into());
        }
        if !(self.rho3_min_kg_m2_s.is_finite() && self.rho3_min_kg_m2_s >= 0.0) {
            return bad("rho3_min_kg_m2_s", "must be ≥ 0".into());
        }
        Ok(())
    }

    /// Largest `k_P` the box and the torque guard allow, N·m·s/rad.
    pub fn k_p_cap(&self, k_i: [f64; 3]) -> [f64; 3] {
        [0, 1, 2].map(|i| {
            let guard =
                (self.tau_max_n_m[i] - self.e_alpha_max_rad_s2 * k_i[i]) / self.e_omega_max_rad_s;
            self.k_p_max[i].min(guard)
        })
    }

    /// The cheap pre-screen, run before any SDP; every test is a necessary
    /// condition of (3.8), so a point it rules out is infeasible:
    /// - the torque guard leaves no `k_P ≥ l_kP` on some axis;
    /// - `b_s` is below `λ_max(J)/λ_min(J)`, under which `ρ2/ρ1` never goes;
    /// - the *diagonal test* fails on some axis `i`. The 2×2 principal minor
    ///   `(z_i, e_i)` of the coupling block (2.37) is PSD, `(B_z)_ii ≤ λ(P_z)_ii − ρ3`
    ///   by (2.43), `(B_e)_ii ≤ k_P,i + λk_I,i − ρ3` by (2.41) (`D_f` has a zero
    ///   diagonal), and `ρ2 ≤ b_s ρ1` forces every eigenvalue, hence every
    ///   diagonal entry `p = (P_z)_ii`, into `[λ_max(J)/b_s, b_s λ_min(J)]`. So
    ///   some such `p` must have `λp − ρ3 ≥ 0`, `A − ρ3 ≥ 0` and
    ///   `(λp − ρ3)(A − ρ3) ≥ ¼(p c_i + γ j_i)²` with `A = cap_i + λk_I,i`,
    ///   `c_i = λ²k_I,i/(γ j_i)`, `ρ3 = rho3_min`: a concave quadratic in `p`,
    ///   maximised in closed form.
    pub fn prescreen(&self, plant: &Plant, point: &GainPoint) -> Result<(), String> {
        let cap = self.k_p_cap(point.k_i);
        if (0..3).any(|i| cap[i] < self.k_p_min[i]) {
            return Err("torque guard".into());
        }
        let j = plant.inertia_kg_m2;
        let j_max = j.iter().copied().fold(0.0, f64::max);
        let j_min = j.iter().copied().fold(f64::INFINITY, f64::min);
        if self.b_s < j_max / j_min {
            return Err("b_s below J condition number".into());
        }
        // scaled units for the quadratic test
        let (l, g) = (point.lambda_per_s, point.gamma_per_s);
        let r = self.rho3_min_kg_m2_s * SCALE;
        let (p_lo, p_hi) = (j_max / self.b_s * SCALE, self.b_s * j_min * SCALE);
        for i in 0..3 {
            let ji = j[i] * SCALE;
            let a = (cap[i] + l * point.k_i[i]) * SCALE - r;
            let c = l * l * point.k_i[i] * SCALE / (g * ji);
            let k_inv = g * ji;
            let lo = p_lo.max(r / l);
            if a < 0.0 || lo > p_hi {
                return Err(format!("diagonal test axis {}", i + 1));
            }
            let q = |p: f64| (l * p - r) * a - 0.25 * (p * c + k_inv).powi(2);
            let p_star = if c > 0.0 {
                (2.0 * l * a / c - k_inv) / c
            } else {
                p_hi
            };
            let best = q(p_star.clamp(lo, p_hi));
            // a clear violation only (relative to the size of the terms)
            if best < -1e-9 * ((l * p_hi + r) * (a + r)).abs().max(1e-300) {
                return Err(format!("diagonal test axis {}", i + 1));
            }
        }
        Ok(())
    }
}

/// How to solve sub-problem (3.8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Method {
    /// One Charnes–Cooper SDP.
    CharnesCooper,
    /// Bisection over convex feasibility problems until `(hi − lo) ≤ rel_tol·hi`.
    Bisection {
        /// Relative width at which to stop.
        rel_tol: f64,
    },
}

/// Outcome class of one sub-problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum PointStatus {
    /// Solved and the optimum passed the independent check.
    Optimal,
    /// Ruled out before any SDP (torque guard or `b_s`).
    Screened,
    /// The constraints of (3.8) have no solution.
    Infeasible,
    /// The solver found a point but it failed the independent check.
    NotVerified,
    /// The solver stopped without an answer.
    SolverFailed,
}

impl PointStatus {
    /// Stable lower-case name (CSV column).
    pub fn as_str(&self) -> &'static str {
        match self {
            PointStatus::Optimal => "optimal",
            PointStatus::Screened => "screened",
            PointStatus::Infeasible => "infeasible",
            PointStatus::NotVerified => "not_verified",
            PointStatus::SolverFailed => "solver_failed",
        }
    }

    /// Inverse of [`PointStatus::as_str`].
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "optimal" => PointStatus::Optimal,
            "screened" => PointStatus::Screened,
            "infeasible" => PointStatus::Infeasible,
            "not_verified" => PointStatus::NotVerified,
            "solver_failed" => PointStatus::SolverFailed,
            _ => return None,
        })
    }
}

/// The optimum of one sub-problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SubproblemSolution {
    /// Outcome class.
    pub status: PointStatus,
    /// Why, for `Screened`, `SolverFailed`, `NotVerified`.
    pub detail: Option<String>,
    /// Optimal `K_P`, N·m·s/rad.
    pub k_p: Option<[f64; 3]>,
    /// `ω_max` of the certificate, rad/s.
    pub omega_max_rad_s: Option<f64>,
    /// Verified `ρ`s.
    pub rhos: Option<Rhos>,
    /// `f0 = ρ2/(ρ1 + γ0ρ3)` of the verified `ρ`s.
    pub f0: Option<f64>,
    /// `P_z`, kg·m².
    pub p_z: Option<[[f64; 3]; 3]>,
    /// `B_z`, kg·m²/s.
    pub b_z: Option<[[f64; 3]; 3]>,
    /// `B_e`, kg·m²/s.
    pub b_e: Option<[[f64; 3]; 3]>,
    /// The independent check.
    pub verification: Option<Verification>,
    /// `ρ3` sits at its floor (within 1e-6 relative).
    pub rho3_at_floor: bool,
    /// `ρ2/ρ1` sits at `b_s` (within 1e-6 relative).
    pub b_s_active: bool,
    /// Number of SDPs solved.
    pub sdp_solves: u32,
}

impl SubproblemSolution {
    fn empty(status: PointStatus, detail: Option<String>, solves: u32) -> Self {
        Self {
            status,
            detail,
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
            sdp_solves: solves,
        }
    }
}

/// Checks the settings, builds the point's data and runs the pre-screen:
/// the data, or the `screened` solution.
fn prepare(
    plant: &Plant,
    point: &GainPoint,
    settings: &SubproblemSettings,
) -> LmiResult<Result<Data, SubproblemSolution>> {
    settings.validate()?;
    let data = Data::new(
        plant.inertia_kg_m2,
        plant.flip_axis,
        point.k_i,
        point.lambda_per_s,
        point.gamma_per_s,
        plant.omega_min_rad_s,
        settings.omega_max_hi_rad_s,
    )?;
    if let (false, Err(why)) = (settings.no_prescreen, settings.prescreen(plant, point)) {
        return Ok(Err(SubproblemSolution::empty(
            PointStatus::Screened,
            Some(why),
            0,
        )));
    }
    Ok(Ok(data))
}

/// Solves sub-problem (3.8) for one grid point.
pub fn solve_subproblem(
    plant: &Plant,
    point: &GainPoint,
    settings: &SubproblemSettings,
    method: Method,
) -> LmiResult<SubproblemSolution> {
    let data = match prepare(plant, point, settings)? {
        Ok(data) => data,
        Err(screened) => return Ok(screened),
    };
    let f = subproblem_formulation(&data, point, settings, None);
    let ratio = Ratio {
        w1: 1.0,
        w3: settings.gamma0_s,
    };
    match method {
        Method::CharnesCooper => {
            let out = f.build(Form::Homogeneous(ratio)).solve();
            if out.infeasible() {
                return Ok(SubproblemSolution::empty(PointStatus::Infeasible, None, 1));
            }
            if !out.solved() {
                return Ok(SubproblemSolution::empty(
                    PointStatus::SolverFailed,
                    Some(format!("{:?}", out.status)),
                    1,
                ));
            }
            Ok(finish(&f, settings, &out.x, true, 1))
        }
        Method::Bisection { rel_tol } => {
            if !(rel_tol.is_finite() && rel_tol > 0.0) {
                return Err(LmiError::BadInput {
                    field: "rel_tol",
                    reason: "must be > 0".into(),
                });
            }
            let mut lo = 0.0;
            let mut hi = settings.b_s;
            let mut best: Option<Vec<f64>> = None;
            let mut solves = 0;
            let mut first = true;
            while first || hi - lo > rel_tol * hi {
                // The first problem (level 0: just `min ρ2`) decides whether
                // the constraints of (3.8) can be met at all; any point that
                // meets them has f0 ≤ ρ2/ρ1 ≤ b_s, so it also starts `hi`.
                let s = if first { 0.0 } else { 0.5 * (lo + hi) };
                let prog = f.build(Form::Level(ratio, s));
                let out = prog.solve();
                solves += 1;
                if first && out.infeasible() {
                    return Ok(SubproblemSolution::empty(
                        PointStatus::Infeasible,
                        None,
                        solves,
                    ));
                }
                let out = if first && !out.solved() && !out.infeasible() {
                    // retry the phase-I question without an objective
                    solves += 1;
                    f.build(Form::Feasibility).solve()
                } else {
                    out
                };
                if first && out.infeasible() {
                    return Ok(SubproblemSolution::empty(
                        PointStatus::Infeasible,
                        None,
                        solves,
                    ));
                }
                if first && !out.solved() {
                    let why = format!("first level problem: {:?}", out.status);
                    return Ok(SubproblemSolution::empty(
                        PointStatus::SolverFailed,
                        Some(why),
                        solves,
                    ));
                }
                let x = &out.x;
                let value = x[R2] / (x[R1] + settings.gamma0_s * x[R3]);
                if out.solved() && value.is_finite() && (first || value <= s || out.obj <= 0.0) {
                    hi = if first { value.min(hi) } else { s.min(value) };
                    best = Some(out.x.clone());
                } else {
                    lo = s;
                }
                first = false;
                if solves > 200 {
                    break;
                }
            }
            match best {
                Some(x) => Ok(finish(&f, settings, &x, false, solves)),
                None => Ok(SubproblemSolution::empty(
                    PointStatus::SolverFailed,
                    Some("bisection found no point".into()),
                    solves,
                )),
            }
        }
    }
}

/// The axis the sweep splits off, if sub-problem (3.8) allows it exactly
/// (see [`SplitGroup`]): an axis that is a component of its own in
/// `Data::mask` (for a flip about a body axis, that axis), with the
/// production method (one Charnes–Cooper SDP, `k_P` at its cap, `ω_max`
/// fixed). `None` for an oblique flip axis (one component), the bisection
/// oracle and the free-`k_P`/free-`ω_max` variants.
pub fn split_axis(plant: &Plant, settings: &SubproblemSettings, method: Method) -> Option<usize> {
    if method != Method::CharnesCooper || settings.k_p_free || settings.omega_free {
        return None;
    }
    // the pattern depends on J and the axis only; the gains here are placeholders
    let data = Data::new(
        plant.inertia_kg_m2,
        plant.flip_axis,
        [1e-5; 3],
        1.0,
        1.0,
        plant.omega_min_rad_s,
        settings.omega_max_hi_rad_s,
    )
    .ok()?;
    (0..3).find(|&a| (0..3).all(|b| b == a || !data.mask[a][b]) && data.s[a][a] == 0.0)
}

/// The points of a grid that differ only in `k_I,a` of the split axis `a`
/// ([`split_axis`]), solved from one shared SDP — exactly.
///
/// With `J`, `K_P`, `K_I` diagonal and the unknowns restricted to the block
/// pattern of `Data::mask`, every LMI of (3.8) splits into axis `a`'s part
/// and the other axes' part; the two share only `ρ1, ρ2, ρ3` (and `τ`). Axis
/// `a`'s part is, with `p = (P_z)_aa` and `e = (B_e)_aa`: `2ρ1 ≤ p ≤ 2ρ2`
/// ((2.59), (2.60)), `e ≤ k_P,a + λk_I,a − ρ3` ((2.41), (2.42): `D_f` has a
/// zero diagonal) and the 2×2 block `[[λp − ρ3, −½(p c_a + γj_a)], [·, e]] ⪰ 0`
/// of (2.37) with (2.43) folded in. The other part does not involve `k_I,a`.
///
/// The *relaxation* — (3.8) without axis `a`'s part — is solved once per
/// group. Its optimum `ρ*` bounds the optimum of every point of the group
/// from below, so wherever axis `a`'s part can be met at `ρ*` the two optima
/// coincide; that test is closed-form: `e` at its largest value, the
/// determinant of the 2×2 block is a concave quadratic in `p`, maximised on
/// `[max(2ρ1, ρ3/λ), 2ρ2]` (as the pre-screen's diagonal test). The completed
/// point goes through the same independent re-verification as any other
/// (`finish`). A relaxation with no solution proves every point of the group
/// infeasible. Any other case (axis `a`'s part fails at `ρ*`, the check
/// fails, the solver stops) falls back to the point's own SDP.
///
/// The optimum `f0` is the one of the point's own SDP within the solver's
/// tolerance; the split of a nearly flat optimum between `ρ2` and `ρ3` may
/// differ from the one the point's own SDP lands on (docs/lmi.md).
#[derive(Debug)]
pub struct SplitGroup<'a> {
    plant: &'a Plant,
    settings: &'a SubproblemSettings,
    axis: usize,
    relaxed: Option<Relaxed>,
}

#[derive(Debug)]
enum Relaxed {
    Infeasible,
    Unsolved,
    /// The solution vector (homogenised).
    Solved(Vec<f64>),
}

impl<'a> SplitGroup<'a> {
    /// An empty group for split axis `axis` (from [`split_axis`]).
    pub fn new(plant: &'a Plant, settings: &'a SubproblemSettings, axis: usize) -> Self {
        Self {
            plant,
            settings,
            axis,
            relaxed: None,
        }
    }

    /// Solves one point of the group: the same outcome as
    /// `solve_subproblem(plant, point, settings, Method::CharnesCooper)`.
    pub fn solve(&mut self, point: &GainPoint) -> LmiResult<SubproblemSolution> {
        let (plant, settings) = (self.plant, self.settings);
        let data = match prepare(plant, point, settings)? {
            Ok(data) => data,
            Err(screened) => return Ok(screened),
        };
        let mut solves = 0;
        let ratio = Ratio {
            w1: 1.0,
            w3: settings.gamma0_s,
        };
        let relaxed = self.relaxed.get_or_insert_with(|| {
            solves = 1;
            let f = subproblem_formulation(&data, point, settings, Some(self.axis));
            let out = f.build(Form::Homogeneous(ratio)).solve();
            if out.infeasible() {
                Relaxed::Infeasible
            } else if out.solved() {
                Relaxed::Solved(out.x)
            } else {
                Relaxed::Unsolved
            }
        });
        match relaxed {
            Relaxed::Infeasible => {
                return Ok(SubproblemSolution::empty(
                    PointStatus::Infeasible,
                    None,
                    solves,
                ));
            }
            Relaxed::Solved(x) => {
                let f = subproblem_formulation(&data, point, settings, None);
                if let Some(sol) = complete_axis(&f, settings, x, self.axis, solves)
                    && sol.status == PointStatus::Optimal
                {
                    return Ok(sol);
                }
            }
            Relaxed::Unsolved => {}
        }
        let mut sol = solve_subproblem(plant, point, settings, Method::CharnesCooper)?;
        sol.sdp_solves += solves;
        Ok(sol)
    }
}

/// Fills axis `a`'s entries into a solution `x` of the relaxation (see
/// [`SplitGroup`]) and verifies the result; `None` when axis `a`'s part
/// cannot be met at the relaxation's `ρ`s.
fn complete_axis(
    f: &Formulation<'_>,
    settings: &SubproblemSettings,
    x: &[f64],
    a: usize,
    solves: u32,
) -> Option<SubproblemSolution> {
    let tau = x[TAU];
    if !(tau.is_finite() && tau > 0.0) {
        return None;
    }
    let (r1, r2, r3) = (x[R1] / tau, x[R2] / tau, x[R3] / tau);
    let KpMode::Fixed(k_p) = &f.k_p else {
        return None;
    };
    let d = f.data;
    let l = d.lambda;
    // (2.41), (2.42) on axis a: B_e,aa ≤ k_P,a + λk_I,a − ρ3, taken with equality
    let e = k_p[a] + l * d.k_i[a] - r3;
    let (c, k_inv) = (d.c[a], d.k_inv[a]);
    let (lo, hi) = ((2.0 * r1).max(r3 / l), 2.0 * r2);
    if !(e >= 0.0 && lo <= hi) {
        return None;
    }
    // determinant of the 2×2 block of (2.37) on axis a, concave in p
    let q = |p: f64| (l * p - r3) * e - 0.25 * (p * c + k_inv).powi(2);
    let p = if c > 0.0 {
        ((2.0 * l * e / c - k_inv) / c).clamp(lo, hi)
    } else {
        hi
    };
    // `is_nan` too: a NaN determinant fails the test
    let det = q(p);
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    let mut x = x.to_vec();
    x[sym_var(P_BASE, a, a)] = p * tau;
    x[sym_var(BE_BASE, a, a)] = e * tau;
    Some(finish(f, settings, &x, true, solves))
}

/// The formulation of sub-problem (3.8) at one point, in scaled units;
/// `drop_axis` leaves that axis out (the relaxation of [`SplitGroup`]).
fn subproblem_formulation<'a>(
    data: &'a Data,
    point: &GainPoint,
    settings: &SubproblemSettings,
    drop_axis: Option<usize>,
) -> Formulation<'a> {
    let cap = settings.k_p_cap(point.k_i);
    let k_p = if settings.k_p_free {
        KpMode::Free {
            lo: settings.k_p_min.map(|k| k * SCALE),
            hi: settings.k_p_max.map(|k| k * SCALE),
            e_omega: settings.e_omega_max_rad_s,
            torque_cap: [0, 1, 2].map(|i| {
                (settings.tau_max_n_m[i] - settings.e_alpha_max_rad_s2 * point.k_i[i]) * SCALE
            }),
        }
    } else {
        KpMode::Fixed(cap.map(|k| k * SCALE))
    };
    let omega = if settings.omega_free {
        OmegaMode::Free {
            lo: settings.omega_max_lo_rad_s,
            hi: settings.omega_max_hi_rad_s,
        }
    } else {
        OmegaMode::Fixed
    };
    Formulation {
        data,
        k_p,
        omega,
        // a hair inside b_s and above the ρ3 floor (1e-4 relative: the
        // coupling repair of `verify::check` takes up to ~1e-5 of ρ3 off),
        // so the verified values still meet them
        b_s: Some(settings.b_s * (1.0 - 1e-7)),
        rho1_min: settings.margins.inertia_kg_m2 * SCALE,
        rho3_min: settings
            .margins
            .rate_kg_m2_s
            .max(settings.rho3_min_kg_m2_s * (1.0 + 1e-4))
            * SCALE,
        drop_axis,
    }
}

/// Reads, verifies and reports a solution vector.
fn finish(
    f: &Formulation<'_>,
    settings: &SubproblemSettings,
    x: &[f64],
    homogeneous: bool,
    solves: u32,
) -> SubproblemSolution {
    let Some(c) = read_candidate(f, x, homogeneous) else {
        return SubproblemSolution::empty(PointStatus::SolverFailed, Some("τ = 0".into()), solves);
    };
    let k_p = match (&f.k_p, c.k_p) {
        (_, Some(k)) => k,
        (KpMode::Fixed(k), None) => *k,
        (KpMode::Free { .. }, None) => {
            return SubproblemSolution::empty(PointStatus::SolverFailed, None, solves);
        }
    };
    let omega = c.omega.unwrap_or(f.data.omega_hi);
    let chk = check(f.data, k_p, omega, &c.p, &c.bz, &c.be, settings.margins);
    let rhos = Rhos {
        rho1: chk.rho1 / SCALE,
        rho2: chk.rho2 / SCALE,
        rho3: chk.rho3 / SCALE,
    };
    let f0 = rhos.rho2 / (rhos.rho1 + settings.gamma0_s * rhos.rho3);
    // the constraints of (3.8) beyond the LMIs, on the verified values
    let bs_ok = rhos.rho2 <= settings.b_s * rhos.rho1 * (1.0 + 1e-6);
    let floor_ok = rhos.rho3 >= settings.rho3_min_kg_m2_s * (1.0 - 1e-6);
    let passed = chk.verification.passed && bs_ok && floor_ok;
    let status = if passed {
        PointStatus::Optimal
    } else {
        PointStatus::NotVerified
    };
    let detail = if passed {
        None
    } else if !chk.verification.passed {
        chk.verification.failed_block.clone()
    } else if !bs_ok {
        Some("rho2/rho1 > b_s".into())
    } else {
        Some("rho3 below floor".into())
    };
    SubproblemSolution {
        status,
        detail,
        k_p: Some(k_p.map(|k| k / SCALE)),
        omega_max_rad_s: Some(omega),
        rhos: Some(rhos),
        f0: Some(f0),
        p_z: Some(arr3(&chk.p, 1.0 / SCALE)),
        b_z: Some(arr3(&chk.bz, 1.0 / SCALE)),
        b_e: Some(arr3(&chk.be, 1.0 / SCALE)),
        verification: Some(chk.verification),
        rho3_at_floor: settings.rho3_min_kg_m2_s > 0.0
            && rhos.rho3 <= settings.rho3_min_kg_m2_s * (1.0 + 1e-6),
        b_s_active: rhos.rho2 >= settings.b_s * rhos.rho1 * (1.0 - 1e-6),
        sdp_solves: solves,
    }
}
