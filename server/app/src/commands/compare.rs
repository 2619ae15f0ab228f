//! `aerobat compare --maneuver <preset> --controllers linear,backstepping,... --runs 10 --seed 1`:
//! the controller bake-off ([`aerobat_sim::analysis::bake_off`]) as a table or JSON.
//! With `--randomize N [--uncertainty FILE]` the Monte Carlo bake-off
//! ([`aerobat_sim::analysis::monte_carlo`]): N truth vehicles drawn from the
//! uncertainty set with `--seed`, every controller flying the same N.
//! Every figure is a simulation.

use std::path::PathBuf;

use aerobat_sim::analysis::{BakeOff, MonteCarlo, Quantiles, Stats, bake_off, monte_carlo};
use aerobat_sim::control::choose;
use aerobat_sim::plant::{UncertaintySet, builtin_uncertainty, builtin_uncertainty_ids};

use super::simulate::SimulateArgs;
use super::{CliError, PlantArg, SensorsArg, SummaryArg, apply_overrides, load_config};

#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// The maneuver: a run configuration (preset) file.
    #[arg(long)]
    pub maneuver: PathBuf,
    /// Comma-separated controllers, each a kind (its catalogue default) or
    /// `kind:set` for a named gain set (`linear:seed-style`, `geometric:formula`);
    /// the first is the reference for the % column.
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
    /// Monte Carlo: fly every controller on N truth vehicles drawn from the
    /// uncertainty set (1 to 1000; at most 6000 flights in all); replaces --runs.
    #[arg(long, value_name = "N")]
    pub randomize: Option<u32>,
    /// The uncertainty set of --randomize: a TOML file or a shipped id
    /// (default crazyflie-typical, assets/uncertainty/).
    #[arg(long, value_name = "FILE", requires = "randomize")]
    pub uncertainty: Option<PathBuf>,
}

/// The uncertainty set named on the command line: a file, else a shipped id.
fn uncertainty_set(arg: Option<&PathBuf>) -> Result<UncertaintySet, CliError> {
    let Some(path) = arg else {
        return Ok(builtin_uncertainty("crazyflie-typical")?);
    };
    if !path.exists()
        && let Some(id) = path.to_str()
        && builtin_uncertainty_ids().contains(&id)
    {
        return Ok(builtin_uncertainty(id)?);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--uncertainty {}: {e}", path.display())))?;
    UncertaintySet::from_toml(&text)
        .map_err(|e| CliError::Input(format!("--uncertainty {}: {e}", path.display())))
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
        let c =
            choose(kind, &vehicle, "--controllers").map_err(|e| CliError::Input(e.to_string()))?;
        controllers.push(c);
    }
    if let Some(n) = a.randomize {
        let set = uncertainty_set(a.uncertainty.as_ref())?;
        aerobat_sim::analysis::check_draws(n, controllers.len(), "randomize")
            .map_err(|e| CliError::Input(format!("--{e}")))?;
        let table = monte_carlo(&cfg, &controllers, &set, n, a.seed)
            .map_err(|e| CliError::Input(format!("--{e}")))?;
        match a.summary {
            SummaryArg::Json => outln!(
                "{}",
                serde_json::to_string_pretty(&table)
                    .map_err(|e| CliError::Failure(e.to_string()))?
            ),
            SummaryArg::Table => out!("{}", format_monte_carlo(&table)),
        }
        return Ok(());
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
        "{:<13}{:<12}{:>36}{:>8}{:>36}{:>32}{:>30}{:>9}\n",
        "controller",
        "gains",
        format!("rho (2.75), {} [rad]", t.rho_window.label()),
        "Δρ %",
        format!("RMS rho (4.49), {}", t.rho_window.label()),
        "Theta max [deg]",
        "altitude lost [m]",
        "crashes"
    ));
    for r in &t.results {
        s.push_str(&format!(
            "{:<13}{:<12}{:>36}{:>8.1}{:>36}{:>32}{:>30}{:>9}\n",
            r.controller,
            r.gains,
            cell(&r.rho_rad, 4),
            r.rho_change_pct,
            cell(&r.rho_rms, 4),
            cell(&r.theta_max_deg, 2),
            cell(&r.altitude_lost_m, 3),
            format!("{}/{}", r.crashes, r.runs)
        ));
    }
    s.push_str(&gain_sources(t.results.iter().map(|r| {
        (
            r.controller.as_str(),
            r.gains.as_str(),
            r.gains_source.as_str(),
        )
    })));
    s
}

/// "gains:" and one line per distinct (controller, gain set): where its gains come from.
fn gain_sources<'a>(rows: impl Iterator<Item = (&'a str, &'a str, &'a str)>) -> String {
    let mut s = String::from("gains:\n");
    let mut seen = Vec::new();
    for (controller, gains, source) in rows {
        if !seen.contains(&(controller, gains)) {
            seen.push((controller, gains));
            s.push_str(&format!("  {controller} {gains}: {source}\n"));
        }
    }
    s
}

fn quantile_cells(q: &Option<Quantiles>) -> String {
    match q {
        Some(q) => format!(
            "{:>10.4}{:>10.4}{:>10.4}{:>10.4}",
            q.mean, q.p5, q.p50, q.p95
        ),
        None => format!("{:>40}", "(every flight crashed)"),
    }
}

/// The Monte Carlo bake-off as a plain-text table.
pub fn format_monte_carlo(t: &MonteCarlo) -> String {
    let mut s = format!(
        "Monte Carlo bake-off: {} on the {} plant, {} truth vehicles drawn from \"{}\" with seed {} \
         (simulation on model truths; rho over the flights that did not crash)\n",
        t.maneuver, t.plant, t.draws, t.uncertainty, t.seed
    );
    s.push_str(&format!(
        "{:<13}{:<12}{:>10}{:>10}{:>10}{:>10}{:>16}\n",
        "controller", "gains", "mean rho", "p5", "p50", "p95", "crashes"
    ));
    s.push_str(&format!(
        "{:<25}{:>40}\n",
        "",
        format!("rho (2.75), {} [rad]", t.rho_window.label())
    ));
    for r in &t.results {
        s.push_str(&format!(
            "{:<13}{:<12}{}{:>16}\n",
            r.controller,
            r.gains,
            quantile_cells(&r.rho_rad),
            format!(
                "{}/{} ({:.0} %)",
                r.crashes,
                r.flights,
                100.0 * r.crash_rate
            )
        ));
    }
    s.push_str(&gain_sources(t.results.iter().map(|r| {
        (
            r.controller.as_str(),
            r.gains.as_str(),
            r.gains_source.as_str(),
        )
    })));
    s
}
