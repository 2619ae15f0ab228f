//! `aerobat sweep --grid assets/grids/table-3-1.toml --maneuver <preset> --out DIR
//! [--shard i/n] [--simulate] [--plant rotor]`: the Chapter 3 optimizer over a
//! grid (aerobat-lmi), streamed to `DIR/sweep.csv`, resumable after a kill.
//! With `--simulate` every solution is also flown on the chosen plant and its
//! ρ_sim (a simulation) is written next to ρ_bound (a bound), as the seed's
//! Figs. 3.1–3.2.
//!
//! The hook that flies the points is [`aerobat_analysis::sweep`], shared with
//! the server's sweep jobs: the flight flown for ρ_sim ends
//! [`SWEEP_SETTLE_S`](aerobat_analysis::sweep::SWEEP_SETTLE_S) after the
//! maneuver unless `--full-settle` (ρ_sim (2.75) is bit-for-bit the same).

use std::path::PathBuf;
use std::time::Duration;

use aerobat_analysis::sweep::SimulateHook;
use aerobat_lmi::{Grid, PointHook, Shard, SweepOptions, run_sweep};

use super::simulate::SimulateArgs;
use super::{CliError, PlantArg, SummaryArg, apply_overrides, load_config};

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
