//! The simulate hook of a gain sweep (`aerobat sweep --simulate`, the
//! `simulate` option of `/api/sweeps`): every grid point the Chapter 3
//! optimizer solves is flown on the chosen plant and its ρ_sim (2.75) (a
//! simulation) is written next to ρ_bound (3.2) (a bound), as the seed's
//! Figs. 3.1–3.2.
//!
//! ρ_sim integrates over the flown configuration's `metrics.rho_window`
//! (the maneuver by default, or the maneuver and DR-1), as a full run does.
//! The flight flown for ρ_sim ends [`SWEEP_SETTLE_S`] after the maneuver
//! (unless `full_settle`): either window ends before the settle, and the
//! simulation is causal, so ρ_sim is bit-for-bit the same as with the
//! preset's settle (tested for both windows) while the flight is about
//! 2.4× shorter; `crashed` then covers the flight up to that point.

use aerobat_lmi::{
    GainPoint, Grid, PlantCheck, PlantMismatch, PointHook, SubproblemSolution, SweepSummary,
};
use aerobat_sim::control::{ControllerConfig, LinearGains};
use aerobat_sim::{ActuatorConfig, FieldResult, RunConfig, simulate};

/// Settle flown after the maneuver for ρ_sim, s (when the preset's is longer).
pub const SWEEP_SETTLE_S: f64 = 0.5;

/// The plant the certificates model: the rigid body with the commanded
/// torque applied as it is (the ideal actuator), flown for the
/// `rho_sim_nominal_rad` column.
pub const NOMINAL_PLANT: &str = "ideal";

/// Flies each solved grid point: ρ_sim (2.75) of the maneuver with the
/// point's gains (`K_P`, `K_I`, `λ` of (2.12)); columns `rho_sim_rad` and
/// `crashed` (the chosen plant) and, with [`SimulateHook::with_nominal`],
/// `rho_sim_nominal_rad` and `crashed_nominal` (the same flight on the
/// nominal plant, [`NOMINAL_PLANT`]).
#[derive(Debug, Clone)]
pub struct SimulateHook {
    base: RunConfig,
    nominal: Option<RunConfig>,
}

impl SimulateHook {
    /// A hook flying `base` (already resolved) with each point's gains. With
    /// `full_settle = false` the settle after a single maneuver is cut to
    /// [`SWEEP_SETTLE_S`] (ρ_sim unchanged, see the module documentation).
    pub fn new(mut base: RunConfig, full_settle: bool) -> Self {
        if !full_settle && base.flight.consecutive <= 1 {
            base.flight.settle_s = base.flight.settle_s.min(SWEEP_SETTLE_S);
        }
        Self {
            base,
            nominal: None,
        }
    }

    /// Also flies every point on the nominal plant (the ideal actuator,
    /// unsaturated, everything else as `base`): columns `rho_sim_nominal_rad`,
    /// `crashed_nominal`.
    pub fn with_nominal(mut self) -> Self {
        let mut n = self.base.clone();
        n.plant.actuator = ActuatorConfig::Ideal;
        // The certificates' model applies the commanded torque as it is,
        // without the rotors' limits.
        n.plant.saturate = false;
        self.nominal = Some(n);
        self
    }

    /// The configuration flown for the point (gains put in).
    pub fn config_for(&self, point: &GainPoint, k_p: [f64; 3]) -> RunConfig {
        with_gains(&self.base, point, k_p)
    }
}

fn with_gains(base: &RunConfig, point: &GainPoint, k_p: [f64; 3]) -> RunConfig {
    let mut cfg = base.clone();
    cfg.controller = Some(ControllerConfig::Linear(LinearGains {
        k_p,
        k_i: point.k_i,
        lambda_per_s: point.lambda_per_s,
    }));
    cfg
}

fn fly(cfg: &RunConfig) -> [String; 2] {
    match simulate(cfg) {
        Ok(run) => [
            format!("{}", run.metrics.rho_rad),
            format!("{}", run.metrics.crashed),
        ],
        Err(e) => [String::new(), format!("error: {}", e.field)],
    }
}

impl PointHook for SimulateHook {
    fn columns(&self) -> Vec<String> {
        let mut c = vec!["rho_sim_rad".to_string(), "crashed".to_string()];
        if self.nominal.is_some() {
            c.extend([
                "rho_sim_nominal_rad".to_string(),
                "crashed_nominal".to_string(),
            ]);
        }
        c
    }

    fn evaluate(
        &self,
        _index: u64,
        point: &GainPoint,
        solution: &SubproblemSolution,
    ) -> Vec<String> {
        let n = self.columns().len();
        let Some(kp) = solution.k_p else {
            return vec![String::new(); n];
        };
        let mut out = fly(&self.config_for(point, kp)).to_vec();
        if let Some(nominal) = &self.nominal {
            out.extend(fly(&with_gains(nominal, point, kp)));
        }
        out
    }
}

/// Names the plant of each rank correlation of `summary` (its
/// `rho_sim_rad` column was flown on `plant`, `rho_sim_nominal_rad` on
/// [`NOMINAL_PLANT`]).
pub fn label_plants(summary: &mut SweepSummary, plant: &str) {
    for r in &mut summary.chapter3.rank_correlations {
        r.plant = match r.column.as_str() {
            "rho_sim_rad" => Some(plant.to_string()),
            "rho_sim_nominal_rad" => Some(format!("{NOMINAL_PLANT} (nominal)")),
            _ => None,
        };
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

fn vec_text(v: [f64; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", v[0], v[1], v[2])
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if n > 0.0 { v.map(|x| x / n) } else { v }
}

/// Relative tolerance of the horizon check: the grid writes `t_f − t0`
/// rounded (Table 3.1: 0.8378 s for 0.837758 s).
pub const HORIZON_REL_TOL: f64 = 1e-3;
/// Relative tolerance of the inertia, mass and `ω_max` checks.
pub const PLANT_REL_TOL: f64 = 1e-6;

/// Whether `cfg`'s maneuver (vehicle, flip axis, `ω_max`, horizon) is the one
/// the grid certifies: its `[plant]` inertia and flip axis, `[vehicle]`
/// mass, `u_ω` (`subproblem.omega_max_hi_rad_s`) and `bounds.horizon_s`
/// (the duration of one maneuver, (2.6)–(2.9)). `forced` records that the
/// caller runs anyway.
pub fn check_plant(
    grid: &Grid,
    cfg: &RunConfig,
    maneuver: &str,
    forced: bool,
) -> FieldResult<PlantCheck> {
    let f = &grid.file;
    let vehicle = cfg.vehicle.resolve()?;
    let plan = cfg.maneuver.plan()?;
    let mut m = Vec::new();
    let mut push = |field: &str, grid: String, maneuver: String| {
        m.push(PlantMismatch {
            field: field.into(),
            grid,
            maneuver,
        })
    };
    let j = f.plant.inertia_kg_m2;
    if (0..3).any(|i| !close(j[i], vehicle.inertia_kg_m2[i], PLANT_REL_TOL)) {
        push(
            "plant.inertia_kg_m2",
            vec_text(j),
            format!("{} ({})", vec_text(vehicle.inertia_kg_m2), vehicle.id),
        );
    }
    if let Some(v) = &f.vehicle
        && !close(v.mass_kg, vehicle.mass_kg, PLANT_REL_TOL)
    {
        push(
            "vehicle.mass_kg",
            format!("{:e}", v.mass_kg),
            format!("{:e} ({})", vehicle.mass_kg, vehicle.id),
        );
    }
    let axis = unit(f.plant.flip_axis);
    for (i, s) in plan.segments.iter().enumerate() {
        let a = unit(s.axis);
        if (0..3).any(|k| (a[k] - axis[k]).abs() > 1e-9) {
            push(
                "plant.flip_axis",
                vec_text(axis),
                format!("{} (segments[{i}])", vec_text(a)),
            );
        }
        let w = s.profile.omega_max;
        if !close(w, f.subproblem.omega_max_hi_rad_s, PLANT_REL_TOL) {
            push(
                "subproblem.omega_max_hi_rad_s",
                format!("{:e}", f.subproblem.omega_max_hi_rad_s),
                format!("{w:e} (segments[{i}].omega_max_rad_s)"),
            );
        }
    }
    if !close(plan.duration_s, f.bounds.horizon_s, HORIZON_REL_TOL) {
        push(
            "bounds.horizon_s",
            format!("{:e}", f.bounds.horizon_s),
            format!("{:e} (the maneuver's duration)", plan.duration_s),
        );
    }
    let message = if m.is_empty() {
        format!("the maneuver {maneuver} matches the grid's [plant], u_ω and horizon")
    } else {
        format!(
            "the maneuver {maneuver} does not match the grid: {}{}",
            m.iter()
                .map(|x| format!("{} (grid {}, maneuver {})", x.field, x.grid, x.maneuver))
                .collect::<Vec<_>>()
                .join("; "),
            if forced {
                " — run anyway (forced): ρ_sim is not the flight the certificates are for"
            } else {
                ""
            }
        )
    };
    Ok(PlantCheck {
        maneuver: maneuver.into(),
        mismatches: m,
        forced,
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use aerobat_lmi::{Grid, Method, solve_subproblem};
    use aerobat_sim::RhoWindow;
    use std::path::PathBuf;

    fn grid() -> Grid {
        Grid::from_path(&PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/grids/table-3-1.toml"
        )))
        .expect("the shipped grid loads")
    }

    fn flip3() -> RunConfig {
        let text = include_str!("../../../assets/presets/flip3-b1.json");
        let mut cfg = crate::config::parse_text(text).expect("the preset loads");
        cfg.resolve().expect("the preset resolves");
        cfg.flight.settle_s = 3.5;
        cfg
    }

    /// ρ (2.75) integrates over a window that ends before the settle
    /// (either window): cutting the settle leaves it bit for bit the same
    /// as a full run under the same window.
    #[test]
    fn the_short_settle_leaves_rho_sim_unchanged() {
        for window in [RhoWindow::Maneuver, RhoWindow::ManeuverDr1] {
            short_settle_under(window);
        }
    }

    fn short_settle_under(window: RhoWindow) {
        let g = grid();
        let mut base = flip3();
        base.metrics.rho_window = window;
        let short = SimulateHook::new(base.clone(), false);
        let full = SimulateHook::new(base, true);
        assert_eq!(short.base.flight.settle_s, SWEEP_SETTLE_S);
        assert_eq!(full.base.flight.settle_s, 3.5);
        let mut checked = 0;
        for index in [128_u64, 0, 4321, 60_000] {
            let point = g.point(index);
            let sol = solve_subproblem(
                &g.file.plant,
                &point,
                &g.file.subproblem,
                Method::CharnesCooper,
            )
            .expect("solves");
            let Some(kp) = sol.k_p else { continue };
            let a = simulate(&short.config_for(&point, kp)).expect("flies");
            let b = simulate(&full.config_for(&point, kp)).expect("flies");
            assert_eq!(a.metrics.rho_window, window);
            assert_eq!(a.metrics.rho_rad.to_bits(), b.metrics.rho_rad.to_bits());
            assert!(a.metrics.duration_s < b.metrics.duration_s - 2.9);
            assert_eq!(
                short.evaluate(index, &point, &sol)[0],
                full.evaluate(index, &point, &sol)[0]
            );
            checked += 1;
        }
        assert!(checked >= 2, "too few optimal points checked");
        // several maneuvers in a row: the settle shapes the next one, kept
        let mut multi = flip3();
        multi.flight.consecutive = 2;
        assert_eq!(SimulateHook::new(multi, false).base.flight.settle_s, 3.5);
    }
}
