//! Aerobat's developer tools: tuning and profiling programs, one binary each
//! under `src/bin/` (`sim-*` for the simulator, `lmi-*` for the certificates
//! and sweeps, `render-*` for the renderer). Nothing here is shipped or run
//! by `./dev test`; the tests only compile the binaries. Build them with the
//! workspace's features, then run them from `target/release/`:
//! `cargo build --workspace --release --bins && target/release/sim-tune --defaults`.

pub mod certificate_inputs;
pub mod cpu_time;
