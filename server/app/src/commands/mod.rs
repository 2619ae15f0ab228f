//! The sub-commands: each turns its arguments into calls of the libraries
//! (`aerobat-analysis`, `aerobat-sim`, `aerobat-lmi`, `aerobat-render`, the
//! [`crate::server`]) and prints the answer. The clap tree and the exit
//! codes are [`crate::cli`]'s; nothing here imports it.

pub mod args;
pub mod certify;
pub mod compare;
pub mod openapi;
pub mod region;
pub mod region_png;
pub mod render;
pub mod reproduce;
pub mod serve;
pub mod simulate;
pub mod sweep;

pub use args::{PlantArg, SensorsArg, SummaryArg};
pub use simulate::{apply_overrides, load_config};

use aerobat_sim::FieldError;

/// An error of a command: bad input (exit 2) or a failure (exit 1).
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
