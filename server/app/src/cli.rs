//! Command-line interface. Bad input prints an error naming the field and
//! the allowed range and exits with code 2; it never panics.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use aerobat_sim::plant::ActuatorConfig;
use aerobat_sim::sensors::SensorMode;
use aerobat_sim::{FieldError, RunConfig, VehicleSpec, simulate};
use clap::{Parser, Subcommand, ValueEnum};

use crate::summary;

/// Design, tune, certify and show aerobatic flight controllers.
#[derive(Debug, Parser)]
#[command(name = "aerobat", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate a preset and print its summary.
    Simulate(SimulateArgs),
    /// Serve the HTTP and WebSocket API and the web bundle.
    Serve(crate::server::ServeArgs),
    /// Run the controller bake-off on one maneuver (simulations).
    Compare(crate::commands::compare::CompareArgs),
    /// Proposition 2.5 certificate and bounds of a preset's gains.
    Certify(crate::commands::certify::CertifyArgs),
    /// Chapter 3 gain optimizer over a grid (resumable, sharded).
    Sweep(crate::commands::sweep::SweepArgs),
    /// Render a simulated run to PNG (frame or time-lapse).
    Render(crate::commands::render::RenderArgs),
    /// Print the server's OpenAPI 3 document (no server needed).
    Openapi(crate::commands::openapi::OpenapiArgs),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlantArg {
    Ideal,
    Lti,
    Ltv4,
    Ltv5,
    Rotor,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SensorsArg {
    Ideal,
    Real,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SummaryArg {
    Table,
    Json,
}

#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Run configuration (JSON), e.g. assets/presets/triple-flip.json.
    #[arg(long)]
    pub preset: PathBuf,
    /// Vehicle: a shipped id (crazyflie1, crazyflie2) or a vehicle TOML file.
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

/// An error of the CLI: bad input (exit 2) or a failure (exit 1).
#[derive(Debug)]
pub enum CliError {
    Input(String),
    Failure(String),
}

impl From<FieldError> for CliError {
    fn from(e: FieldError) -> Self {
        CliError::Input(e.to_string())
    }
}

/// Entry point used by `main`.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::Input(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Err(CliError::Failure(m)) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
    }
}

/// Writes command output to stdout. A closed pipe (the reader went away,
/// as with `| head`) ends the output quietly: Rust ignores SIGPIPE, so the
/// write fails with `BrokenPipe`, which `print!` would turn into a panic.
pub fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Failure(format!("writing to stdout: {e}"))),
    }
}

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate(a) => simulate_cmd(&a),
        Command::Serve(a) => crate::server::serve_cmd(a),
        Command::Compare(a) => crate::commands::compare::run(&a),
        Command::Certify(a) => crate::commands::certify::run(&a),
        Command::Sweep(a) => crate::commands::sweep::run(&a),
        Command::Render(a) => crate::commands::render::run(&a),
        Command::Openapi(a) => crate::commands::openapi::run(&a),
    }
}

/// Loads a run configuration file.
pub fn load_config(path: &Path) -> Result<RunConfig, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("--preset {}: {e}", path.display())))?;
    RunConfig::from_json(&text).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))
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
        let name = match p {
            PlantArg::Ideal => "ideal",
            PlantArg::Lti => "lti",
            PlantArg::Ltv4 => "ltv4",
            PlantArg::Ltv5 => "ltv5",
            PlantArg::Rotor => "rotor",
        };
        cfg.plant.actuator = ActuatorConfig::default_named(name, &vehicle)?;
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

fn simulate_cmd(a: &SimulateArgs) -> Result<(), CliError> {
    let mut cfg = load_config(&a.preset)?;
    apply_overrides(&mut cfg, a)?;
    let run = simulate(&cfg)?;
    if let Some(out) = &a.out {
        let ext = out.extension().and_then(|e| e.to_str()).unwrap_or("");
        let file = std::fs::File::create(out)
            .map_err(|e| CliError::Failure(format!("--out {}: {e}", out.display())))?;
        let w = std::io::BufWriter::new(file);
        match ext {
            "json" => {
                serde_json::to_writer(w, &run).map_err(|e| CliError::Failure(e.to_string()))?
            }
            "csv" => run
                .telemetry
                .write_csv(w)
                .map_err(|e| CliError::Failure(e.to_string()))?,
            other => {
                return Err(CliError::Input(format!(
                    "--out: extension {other:?} is not allowed (allowed: .json, .csv)"
                )));
            }
        }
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
