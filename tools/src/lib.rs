//! Aerobat's developer tools: tuning and profiling programs, one binary each
//! under `src/bin/` (`sim-*` for the simulator, `lmi-*` for the certificates
//! and sweeps, `render-*` for the renderer), and the workspace's dependency
//! rule ([`dependency_rule`], checked by `tests/dependency_rule.rs`). The
//! programs are not shipped, and `./dev test` only compiles them. Build them
//! with the workspace's features, then run them from `target/release/`:
//! `cargo build --workspace --release --bins && target/release/sim-tune --defaults`.

pub mod certificate_inputs;
pub mod cpu_time;
pub mod dependency_rule;
