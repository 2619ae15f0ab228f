//! The `aerobat` binary: a thin shell over [`aerobat::cli`].

fn main() -> std::process::ExitCode {
    aerobat::cli::main()
}
