//! Aerobat application: the command-line interface (and, later, the HTTP
//! server) over the simulator library.

pub mod certificates;
pub mod cli;
pub mod commands;
pub mod server;
pub mod summary;
