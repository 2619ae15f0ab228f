//! The simulation loop: physics at the RK4 step, sensors and controllers at
//! the control rate, telemetry at its own rate, phases switched on control
//! ticks (MODEL.md §2.4). Deterministic: the same configuration and seed give
//! bit-identical runs. Nothing allocates inside the step loop: every buffer
//! is sized before it starts.

mod attitude;
mod clock;
mod control_tick;
mod flight;
mod metrics_log;
mod phase_log;
mod run;

pub use run::{
    ColumnInfo, Crash, ExitStatus, Internals, PhaseSpan, RUN_SCHEMA_VERSION, Run, Telemetry,
};

use std::sync::atomic::{AtomicBool, Ordering};

use crate::config::{ResolvedConfig, RunConfig};
use crate::control::Controller;
use crate::error::FieldResult;
use flight::Flight;
use run::TelemetryRecorder;

/// Validates `cfg`, builds its controller and runs it.
pub fn simulate(cfg: &RunConfig) -> FieldResult<Run> {
    let r = cfg.resolve()?;
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_with(&r, ctrl)
}

/// Runs a resolved configuration with a given aerobatic controller (any
/// implementation of [`Controller`]).
pub fn simulate_with(r: &ResolvedConfig, ctrl: Box<dyn Controller>) -> FieldResult<Run> {
    let run = simulate_inner(r, ctrl, None)?;
    Ok(run.expect("a run without a cancel flag always completes"))
}

/// Like [`simulate`], but gives up at the next control tick once `cancel` is
/// set (a newer live patch superseded this run): `Ok(None)` then.
pub fn simulate_cancellable(cfg: &RunConfig, cancel: &AtomicBool) -> FieldResult<Option<Run>> {
    let r = cfg.resolve()?;
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_inner(&r, ctrl, Some(cancel))
}

/// [`simulate`] of a configuration its caller resolved already (once per
/// request: the front ends parse and resolve with one call).
pub fn simulate_resolved(r: &ResolvedConfig) -> FieldResult<Run> {
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_with(r, ctrl)
}

/// [`simulate_cancellable`] of a configuration its caller resolved already.
pub fn simulate_resolved_cancellable(
    r: &ResolvedConfig,
    cancel: &AtomicBool,
) -> FieldResult<Option<Run>> {
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_inner(r, ctrl, Some(cancel))
}

/// The run loop: at every physics step the truth snapshot and sensing,
/// on control ticks the control stages (`control_tick.rs`), the
/// continuous metrics, the telemetry on its ticks, then the physics step
/// and the checks that end a run.
fn simulate_inner(
    r: &ResolvedConfig,
    ctrl: Box<dyn Controller>,
    cancel: Option<&AtomicBool>,
) -> FieldResult<Option<Run>> {
    let mut flight = Flight::new(r, ctrl)?;
    let mut exit = ExitStatus::Completed;
    for step in 0..=flight.n_steps {
        let now = flight.begin_step(step);
        if now.control_tick {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            flight.control_tick(&now);
        }
        flight.add_step_metrics(&now);
        if now.telemetry_tick {
            flight.record_telemetry(&now);
        }
        if step == flight.n_steps {
            break;
        }
        if let Some(end) = flight.advance_physics(now.t) {
            exit = end;
            break;
        }
    }
    Ok(Some(flight.finish(exit)))
}
