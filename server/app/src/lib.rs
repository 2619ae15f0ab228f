//! Aerobat application: the command-line interface ([`cli`], [`commands`])
//! and the HTTP/WebSocket server ([`server`]), two front ends over the same
//! library calls (`aerobat-analysis`, `aerobat-sim`, `aerobat-lmi`,
//! `aerobat-render`). Modules import one way: `cli` → `commands` →
//! `server`; `server` imports neither.

/// `println!` for command output: a closed stdout (`aerobat … | head`)
/// ends the output quietly instead of panicking; other write errors fail.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::commands::emit(&format!("{}\n", format_args!($($arg)*)))?
    };
}

/// `print!` for command output (see `outln!`).
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::commands::emit(&format!($($arg)*))?
    };
}

pub mod cli;
pub mod commands;
pub mod server;
pub mod summary;
