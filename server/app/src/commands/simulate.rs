//! `aerobat simulate --preset <file> [--plant …] [--sensors …] [--seed N]
//! [--out run.json|run.csv] [--summary table|json]`: one run of a preset,
//! parsed by the one parser of `aerobat-analysis`, the command-line
//! overrides applied, resolved once and flown.

use std::path::{Path, PathBuf};

use aerobat_sim::ActuatorConfig;
use aerobat_sim::sensing::SensorMode;
use aerobat_sim::simulation::simulate_resolved;
use aerobat_sim::{RunConfig, VehicleSpec};

use super::{CliError, PlantArg, SensorsArg, SummaryArg};
use crate::summary;

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Run configuration (JSON), e.g. assets/presets/triple-flip.json or a
    /// flapping-wing one, assets/presets/flapping/beeplus-position-hold.json.
    #[arg(long)]
    pub preset: PathBuf,
    /// Vehicle: a shipped id (crazyflie1, crazyflie2; robobee, beeplus for a
    /// flapping-wing preset) or a vehicle TOML file.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Actuator truth model.
    #[arg(long, value_enum)]
    pub plant: Option<PlantArg>,
    /// Ideal or realistic sensors.
    #[arg(long, value_enum)]
    pub sensors: Option<SensorsArg>,
    /// Seed of every random number.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Number of maneuvers flown in a row.
    #[arg(long)]
    pub consecutive: Option<u32>,
    /// Write the run to this file: .json (whole run) or .csv (telemetry).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Summary format on standard output.
    #[arg(long, value_enum, default_value = "table")]
    pub summary: SummaryArg,
}

/// Loads a run configuration file ([`aerobat_analysis::config::parse_text`];
/// not yet resolved: the overrides come first).
/// A flapping-wing preset is refused with what does apply to it.
pub fn load_config(path: &Path) -> Result<RunConfig, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--preset {}: {e}", path.display())))?;
    let doc = aerobat_analysis::config::parse_document(&text)
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    if aerobat_analysis::config::is_flapper(&doc) {
        return Err(CliError::Input(format!(
            "{}: a flapping-wing preset (Chapter 6): `aerobat simulate` flies it; certificates, bounds, comparisons, sweeps and region maps are for the quadrotor's aerobatic controllers (Proposition 2.5 does not apply to the Chapter 6 controllers)",
            path.display()
        )));
    }
    aerobat_analysis::config::parse(doc)
        .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
}

/// Applies the command-line overrides to a configuration.
pub fn apply_overrides(cfg: &mut RunConfig, a: &SimulateArgs) -> Result<(), CliError> {
    if let Some(v) = &a.vehicle {
        cfg.vehicle = if v.ends_with(".toml") {
            let text = std::fs::read_to_string(v)
                .map_err(|e| CliError::Input(format!("--vehicle {v}: {e}")))?;
            let file = aerobat_sim::vehicle::VehicleFile::from_toml(&text)
                .map_err(|e| CliError::Input(format!("--vehicle {v}: {e}")))?;
            VehicleSpec::Inline(Box::new(file))
        } else {
            VehicleSpec::Id(v.clone())
        };
    }
    if let Some(p) = a.plant {
        let vehicle = cfg.vehicle.resolve()?;
        cfg.plant.actuator = ActuatorConfig::default_named(p.name(), &vehicle)?;
    }
    if let Some(s) = a.sensors {
        cfg.sensors.mode = match s {
            SensorsArg::Ideal => SensorMode::Ideal,
            SensorsArg::Real => SensorMode::Real,
        };
    }
    if let Some(s) = a.seed {
        cfg.seed = s;
    }
    if let Some(n) = a.consecutive {
        cfg.flight.consecutive = n;
    }
    Ok(())
}

/// A flapping-wing preset (Chapter 6): `--vehicle` (a flapping-wing id or
/// file) and `--seed` apply; the quadrotor's `--plant`, `--sensors` and
/// `--consecutive` are refused, naming the flag.
fn run_flapper(a: &SimulateArgs, doc: serde_json::Value) -> Result<(), CliError> {
    use aerobat_sim::flapping::{FlapperFile, FlapperSpec, simulate_flapper_resolved};
    let path = a.preset.display();
    let mut cfg = aerobat_analysis::config::parse_flapper(doc)
        .map_err(|e| CliError::Input(format!("{path}: {e}")))?;
    for (set, flag) in [
        (a.plant.is_some(), "--plant"),
        (a.sensors.is_some(), "--sensors"),
        (a.consecutive.is_some(), "--consecutive"),
    ] {
        if set {
            return Err(CliError::Input(format!(
                "{flag}: not allowed for a flapping-wing preset (allowed: --vehicle, --seed, --out, --summary)"
            )));
        }
    }
    if let Some(v) = &a.vehicle {
        cfg.vehicle = if v.ends_with(".toml") {
            let text = std::fs::read_to_string(v)
                .map_err(|e| CliError::Input(format!("--vehicle {v}: {e}")))?;
            let file = FlapperFile::from_toml(&text)
                .map_err(|e| CliError::Input(format!("--vehicle {v}: {e}")))?;
            FlapperSpec::Inline(Box::new(file))
        } else {
            FlapperSpec::Id(v.clone())
        };
    }
    if let Some(s) = a.seed {
        cfg.seed = s;
    }
    let resolved = cfg.resolve()?;
    let run = simulate_flapper_resolved(&resolved, None)
        .ok_or_else(|| CliError::Failure("the run was cancelled".into()))?;
    if let Some(out) = &a.out {
        write_out(out, &run, |w| run.telemetry.write_csv(w))?;
    }
    match a.summary {
        SummaryArg::Table => out!("{}", summary::flapper_table(&run)),
        SummaryArg::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&summary::flapper_json(&run))
                .map_err(|e| CliError::Failure(e.to_string()))?
        ),
    }
    Ok(())
}

/// `--out`: the whole run as JSON (`.json`) or its telemetry as CSV (`.csv`).
fn write_out<R: serde::Serialize>(
    out: &Path,
    run: &R,
    csv: impl FnOnce(std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), CliError> {
    let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("");
    let file = std::fs::File::create(out)
        .map_err(|e| CliError::Failure(format!("--out {}: {e}", out.display())))?;
    let w = std::io::BufWriter::new(file);
    match ext {
        "json" => serde_json::to_writer(w, run).map_err(|e| CliError::Failure(e.to_string())),
        "csv" => csv(w).map_err(|e| CliError::Failure(e.to_string())),
        other => Err(CliError::Input(format!(
            "--out: extension {other:?} is not allowed (allowed: .json, .csv)"
        ))),
    }
}

pub fn run(a: &SimulateArgs) -> Result<(), CliError> {
    let text = std::fs::read_to_string(&a.preset)
        .map_err(|e| CliError::Input(format!("--preset {}: {e}", a.preset.display())))?;
    let doc = aerobat_analysis::config::parse_document(&text)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.preset.display())))?;
    if aerobat_analysis::config::is_flapper(&doc) {
        return run_flapper(a, doc);
    }
    let mut cfg = aerobat_analysis::config::parse(doc)
        .map_err(|e| CliError::Input(format!("{}: {e}", a.preset.display())))?;
    apply_overrides(&mut cfg, a)?;
    let resolved = cfg.resolve()?;
    let run = simulate_resolved(&resolved)?;
    if let Some(out) = &a.out {
        write_out(out, &run, |w| run.telemetry.write_csv(w))?;
    }
    match a.summary {
        SummaryArg::Table => out!("{}", summary::table(&cfg, &run)),
        SummaryArg::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&summary::json(&cfg, &run))
                .map_err(|e| CliError::Failure(e.to_string()))?
        ),
    }
    Ok(())
}
