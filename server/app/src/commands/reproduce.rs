//! `aerobat reproduce [--summary table|json|markdown] [--runs N]`: every
//! figure of MODEL.md §6 next to ours ([`aerobat_analysis::reproduction`]),
//! computed now. `--summary markdown` writes docs/reproduction.md.

use aerobat_analysis::reproduction::{MAX_RUNS, reproduce, to_markdown, to_table};

use super::CliError;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReproduceSummary {
    Table,
    Json,
    /// The Markdown of docs/reproduction.md.
    Markdown,
}

#[derive(Debug, clap::Args)]
pub struct ReproduceArgs {
    /// Seeds (1..=N) per stochastic figure, 1 to 20.
    #[arg(long, default_value_t = 10)]
    pub runs: u32,
    #[arg(long, value_enum, default_value = "table")]
    pub summary: ReproduceSummary,
}

pub fn run(a: &ReproduceArgs) -> Result<(), CliError> {
    if !(1..=MAX_RUNS).contains(&a.runs) {
        return Err(CliError::Input(format!(
            "--runs: {} is not allowed (allowed: 1 to {MAX_RUNS})",
            a.runs
        )));
    }
    let r = reproduce(a.runs).map_err(|e| CliError::Failure(e.to_string()))?;
    match a.summary {
        ReproduceSummary::Json => outln!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(|e| CliError::Failure(e.to_string()))?
        ),
        ReproduceSummary::Table => out!("{}", to_table(&r)),
        ReproduceSummary::Markdown => out!("{}", to_markdown(&r)),
    }
    Ok(())
}
