//! `aerobat sweep --grid assets/grids/table-3-1.toml --maneuver <preset> --out DIR
//! [--shard i/n] [--simulate] [--plant rotor]`: the Chapter 3 optimizer over a
//! grid (aerobat-lmi), streamed to `DIR/sweep.csv`, resumable after a kill.
//! With `--simulate` every solution is also flown on the chosen plant and its
//! ρ_sim (a simulation) is written next to ρ_bound (a bound), as the seed's
//! Figs. 3.1–3.2.
//!
//! The flight flown for ρ_sim ends [`SWEEP_SETTLE_S`] after the maneuver
//! (unless `--full-settle`): ρ_sim (2.75) integrates |e_ω| over the
//! aerobatic phases only (maneuver and DR1), which end before the settle, and
//! the simulation is causal, so ρ_sim is bit-for-bit the same as with the
//! preset's settle (tested) while the flight is about 2.4× shorter; `crashed`
//! then covers the flight up to that point.

use std::path::PathBuf;
use std::time::Duration;

use aerobat_lmi::{GainPoint, Grid, PointHook, Shard, SubproblemSolution, SweepOptions, run_sweep};
use aerobat_sim::control::{ControllerConfig, LinearGains};
use aerobat_sim::{RunConfig, simulate};

use crate::cli::{CliError, PlantArg, SimulateArgs, SummaryArg, apply_overrides, load_config};

#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Grid file (TOML), e.g. assets/grids/table-3-1.toml.
    #[arg(long)]
    pub grid: PathBuf,
    /// Maneuver preset flown by `--simulate`.
    #[arg(long)]
    pub maneuver: PathBuf,
    /// Output directory (created); results go to DIR/sweep.csv.
    #[arg(long)]
    pub out: PathBuf,
    /// Part of the grid, i/n (1-based).
    #[arg(long, default_value = "1/1")]
    pub shard: String,
    /// Fly every solution and record ρ_sim.
    #[arg(long)]
    pub simulate: bool,
    /// Plant for `--simulate`.
    #[arg(long, value_enum, default_value = "rotor")]
    pub plant: PlantArg,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Fly the preset's whole settle after the maneuver (default: cut to
    /// 0.5 s; ρ_sim is the same either way).
    #[arg(long)]
    pub full_settle: bool,
}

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
    pub fn config_for(&self, point: &GainPoint, kp: [f64; 3]) -> RunConfig {
        let mut cfg = self.base.clone();
        cfg.controller = Some(ControllerConfig::Linear(LinearGains {
            kp,
            ki: point.k_i,
            lambda: point.lambda_per_s,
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

pub fn run(a: &SweepArgs) -> Result<(), CliError> {
    let grid = Grid::from_path(&a.grid)
        .map_err(|e| CliError::Input(format!("--grid {}: {e}", a.grid.display())))?;
    let shard = Shard::parse(&a.shard).map_err(|e| CliError::Input(format!("--shard: {e}")))?;
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    if threads == 0 || threads > 256 {
        return Err(CliError::Input(format!(
            "--threads: {threads} is not allowed (allowed: 1 to 256)"
        )));
    }
    let mut base = load_config(&a.maneuver)?;
    let overrides = SimulateArgs {
        preset: a.maneuver.clone(),
        vehicle: None,
        plant: Some(a.plant),
        sensors: None,
        seed: None,
        consecutive: None,
        out: None,
        summary: SummaryArg::Table,
    };
    apply_overrides(&mut base, &overrides)?;
    base.resolve()?;
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::Failure(format!("--out {}: {e}", a.out.display())))?;
    let out = a.out.join("sweep.csv");
    let hook = SimulateHook::new(base, a.full_settle);
    let opts = SweepOptions {
        threads,
        shard,
        progress_every: Duration::from_secs(2),
        ..SweepOptions::default()
    };
    let mut report = |p: &aerobat_lmi::Progress| {
        eprintln!(
            "{}/{} points ({} resumed), {:.0} points/s, ETA {:.0} s",
            p.done, p.total, p.resumed, p.rate_per_s, p.eta_s
        );
    };
    let summary = run_sweep(
        &grid,
        &out,
        &opts,
        a.simulate.then_some(&hook as &dyn PointHook),
        &mut report,
    )
    .map_err(|e| CliError::Failure(e.to_string()))?;
    outln!(
        "{}",
        serde_json::to_string_pretty(&summary).map_err(|e| CliError::Failure(e.to_string()))?
    );
    eprintln!("wrote {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use aerobat_lmi::{Method, solve_subproblem};

    fn grid() -> Grid {
        Grid::from_path(&PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/grids/table-3-1.toml"
        )))
        .expect("the shipped grid loads")
    }

    fn flip3() -> RunConfig {
        let text = include_str!("../../../../assets/presets/flip3-b1.json");
        let mut cfg = RunConfig::from_json(text).expect("the preset loads");
        cfg.resolve().expect("the preset resolves");
        cfg.flight.settle_s = 3.5;
        cfg
    }

    /// ρ_sim (2.75) integrates only the aerobatic phases, which end before
    /// the settle: cutting the settle leaves it bit for bit the same.
    #[test]
    fn the_short_settle_leaves_rho_sim_unchanged() {
        let g = grid();
        let short = SimulateHook::new(flip3(), false);
        let full = SimulateHook::new(flip3(), true);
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
