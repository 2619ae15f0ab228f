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

use aerobat_lmi::{GainPoint, PointHook, SubproblemSolution};
use aerobat_sim::control::{ControllerConfig, LinearGains};
use aerobat_sim::{RunConfig, simulate};

/// Settle flown after the maneuver for ρ_sim, s (when the preset's is longer).
pub const SWEEP_SETTLE_S: f64 = 0.5;

/// Flies each solved grid point: ρ_sim (2.75) of the maneuver with the
/// point's gains (`K_P`, `K_I`, `λ` of (2.12)); columns `rho_sim_rad` and
/// `crashed`.
#[derive(Debug, Clone)]
pub struct SimulateHook {
    base: RunConfig,
}

impl SimulateHook {
    /// A hook flying `base` (already resolved) with each point's gains. With
    /// `full_settle = false` the settle after a single maneuver is cut to
    /// [`SWEEP_SETTLE_S`] (ρ_sim unchanged, see the module documentation).
    pub fn new(mut base: RunConfig, full_settle: bool) -> Self {
        if !full_settle && base.flight.consecutive <= 1 {
            base.flight.settle_s = base.flight.settle_s.min(SWEEP_SETTLE_S);
        }
        Self { base }
    }

    /// The configuration flown for the point (gains put in).
    pub fn config_for(&self, point: &GainPoint, k_p: [f64; 3]) -> RunConfig {
        let mut cfg = self.base.clone();
        cfg.controller = Some(ControllerConfig::Linear(LinearGains {
            k_p,
            k_i: point.k_i,
            lambda_per_s: point.lambda_per_s,
        }));
        cfg
    }
}

impl PointHook for SimulateHook {
    fn columns(&self) -> Vec<String> {
        vec!["rho_sim_rad".into(), "crashed".into()]
    }

    fn evaluate(
        &self,
        _index: u64,
        point: &GainPoint,
        solution: &SubproblemSolution,
    ) -> Vec<String> {
        let Some(kp) = solution.k_p else {
            return vec![String::new(), String::new()];
        };
        match simulate(&self.config_for(point, kp)) {
            Ok(run) => vec![
                format!("{}", run.metrics.rho_rad),
                format!("{}", run.metrics.crashed),
            ],
            Err(e) => vec![String::new(), format!("error: {}", e.field)],
        }
    }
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
