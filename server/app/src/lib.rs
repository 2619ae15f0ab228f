//! Aerobat application: the command-line interface (and, later, the HTTP
//! server) over the simulator library.

/// `println!` for command output: a closed stdout (`aerobat … | head`)
/// ends the output quietly instead of panicking; other write errors fail.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::emit(&format!("{}\n", format_args!($($arg)*)))?
    };
}

/// `print!` for command output (see `outln!`).
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::emit(&format!($($arg)*))?
    };
}

pub mod certificates;
pub mod cli;
pub mod commands;
pub mod server;
pub mod summary;
