//! Command-line interface: the clap tree and the exit codes. Bad input
//! prints an error naming the field and the allowed range and exits with
//! code 2, a failure exits with 1; it never panics. The commands themselves
//! are [`crate::commands`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::commands::{self, CliError};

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
    Simulate(commands::simulate::SimulateArgs),
    /// Serve the HTTP and WebSocket API and the web bundle.
    Serve(commands::serve::ServeArgs),
    /// Run the controller bake-off on one maneuver (simulations).
    Compare(commands::compare::CompareArgs),
    /// Proposition 2.5 certificate and bounds of a preset's gains.
    Certify(commands::certify::CertifyArgs),
    /// Chapter 3 gain optimizer over a grid (resumable, sharded).
    Sweep(commands::sweep::SweepArgs),
    /// Certified-region map over two fields of a preset (bounds): CSV, Parquet, PNG, JSON.
    Region(commands::region::RegionArgs),
    /// Render a simulated run to PNG (frame or time-lapse).
    Render(commands::render::RenderArgs),
    /// Print the server's OpenAPI 3 document (no server needed).
    Openapi(commands::openapi::OpenapiArgs),
    /// Every seed figure of MODEL.md §6 next to ours (simulations, computed now).
    Reproduce(commands::reproduce::ReproduceArgs),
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

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Serve(a) => commands::serve::run(a),
        Command::Compare(a) => commands::compare::run(&a),
        Command::Certify(a) => commands::certify::run(&a),
        Command::Sweep(a) => commands::sweep::run(&a),
        Command::Region(a) => commands::region::run(&a),
        Command::Render(a) => commands::render::run(&a),
        Command::Openapi(a) => commands::openapi::run(&a),
        Command::Reproduce(a) => commands::reproduce::run(&a),
    }
}
