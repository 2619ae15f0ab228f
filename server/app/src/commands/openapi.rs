//! `aerobat openapi`: the server's OpenAPI 3 document, without a server (the
//! web's generated types are built from it: `npm run gen:api`).

use std::path::PathBuf;

use super::CliError;

#[derive(Debug, clap::Args)]
pub struct OpenapiArgs {
    /// Write the document to this file instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(a: &OpenapiArgs) -> Result<(), CliError> {
    let json = serde_json::to_string_pretty(&crate::server::openapi::spec_json())
        .map_err(|e| CliError::Failure(format!("serialising the OpenAPI document: {e}")))?;
    let text = format!("{json}\n");
    match &a.out {
        Some(p) => std::fs::write(p, text)
            .map_err(|e| CliError::Failure(format!("--out {}: {e}", p.display()))),
        None => super::emit(&text),
    }
}
