//! `aerobat serve`: the HTTP and WebSocket API ([`crate::server`]) on a
//! multi-threaded tokio runtime until SIGTERM or ctrl-c.

pub use crate::server::ServeArgs;

use super::CliError;

pub fn run(args: ServeArgs) -> Result<(), CliError> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| CliError::Failure(format!("starting the runtime: {e}")))?;
    rt.block_on(crate::server::serve(args))
        .map_err(|e| CliError::Failure(format!("{e:#}")))
}
