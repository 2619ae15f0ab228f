//! `aerobat compare --maneuver <preset> --controllers linear,backstepping,... --runs 10 --seed 1`:
//! the controller bake-off ([`aerobat_sim::analysis::bake_off`]) as a table or JSON.
//! Every figure is a simulation.

use std::path::PathBuf;

use aerobat_sim::analysis::{BakeOff, Stats, bake_off};
use aerobat_sim::control::ControllerConfig;

use super::simulate::SimulateArgs;
use super::{CliError, PlantArg, SensorsArg, SummaryArg, apply_overrides, load_config};

#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The maneuver: a run configuration (preset) file.
    #[arg(long)]
    pub maneuver: PathBuf,
    /// Comma-separated controller kinds; the first is the reference for the % column.
    #[arg(long, default_value = "linear,backstepping,geometric")]
    pub controllers: String,
    #[arg(long, value_enum, default_value = "rotor")]
    pub plant: PlantArg,
    #[arg(long, value_enum, default_value = "real")]
    pub sensors: SensorsArg,
    /// Runs per controller (seeds seed, seed+1, …).
    #[arg(long, default_value_t = 10)]
    pub runs: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Maneuvers flown in a row in each run.
    #[arg(long)]
    pub consecutive: Option<u32>,
    #[arg(long, value_enum, default_value = "table")]
    pub summary: SummaryArg,
}

pub fn run(a: &CompareArgs) -> Result<(), CliError> {
    let mut cfg = load_config(&a.maneuver)?;
    let overrides = SimulateArgs {
        preset: a.maneuver.clone(),
        vehicle: None,
        plant: Some(a.plant),
        sensors: Some(a.sensors),
        seed: None,
        consecutive: a.consecutive,
        out: None,
        summary: a.summary,
    };
    apply_overrides(&mut cfg, &overrides)?;
    let vehicle = cfg.vehicle.resolve()?;
    let mut controllers = Vec::new();
    for kind in a
        .controllers
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
    {
        let c = ControllerConfig::default_named(kind, &vehicle)
            .map_err(|e| CliError::Input(format!("--controllers: {e}")))?;
        controllers.push(c);
    }
    let table = bake_off(&cfg, &controllers, a.runs, a.seed)
        .map_err(|e| CliError::Input(format!("--{e}")))?;
    match a.summary {
        SummaryArg::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&table).map_err(|e| CliError::Failure(e.to_string()))?
        ),
        SummaryArg::Table => out!("{}", format_table(&table)),
    }
    Ok(())
}

fn cell(s: &Stats, digits: usize) -> String {
    format!(
        "{:.d$} ± {:.d$} [{:.d$}, {:.d$}]",
        s.mean,
        s.std,
        s.min,
        s.max,
        d = digits
    )
}

/// The bake-off as a plain-text table.
pub fn format_table(t: &BakeOff) -> String {
    let mut s = format!(
        "bake-off: {} on the {} plant, seeds {}..={} (simulation; mean ± std [min, max])\n",
        t.maneuver,
        t.plant,
        t.seeds.first().copied().unwrap_or(0),
        t.seeds.last().copied().unwrap_or(0)
    );
    s.push_str(&format!(
        "rho and RMS rho over the window: {}\n",
        t.rho_window.label()
    ));
    s.push_str(&format!(
        "{:<13}{:>36}{:>8}{:>36}{:>32}{:>30}{:>9}\n",
        "controller",
        format!("rho (2.75), {} [rad]", t.rho_window.label()),
        "Δρ %",
        format!("RMS rho (4.49), {}", t.rho_window.label()),
        "Theta max [deg]",
        "altitude lost [m]",
        "crashes"
    ));
    for r in &t.results {
        s.push_str(&format!(
            "{:<13}{:>36}{:>8.1}{:>36}{:>32}{:>30}{:>9}\n",
            r.controller,
            cell(&r.rho_rad, 4),
            r.rho_change_pct,
            cell(&r.rho_rms, 4),
            cell(&r.theta_max_deg, 2),
            cell(&r.altitude_lost_m, 3),
            format!("{}/{}", r.crashes, r.runs)
        ));
    }
    s
}
