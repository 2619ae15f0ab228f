//! Aerobat simulator: 6-DoF plant, actuators, sensors, maneuvers, flight
//! phases, controllers and metrics. Pure and deterministic: no I/O, no async.
//!
//! Data flow of one run: [`RunConfig`] → [`RunConfig::resolve`] (validation,
//! defaults) → [`simulate`] (physics at the RK4 step, sensors and
//! [`controller::Controller`]s at the control rate) → [`Run`] (telemetry,
//! phases, [`Metrics`]).

pub mod bakeoff;
pub mod catalog;
pub mod config;
pub mod controller;
pub mod error;
pub mod estimator;
pub mod feasibility;
pub mod maneuver;
pub mod math;
pub mod metrics;
pub mod migrate;
pub mod mixer;
pub mod noise;
pub mod phases;
pub mod plant;
pub mod rotor;
pub mod run;
pub mod sensors;
pub mod settings;
pub mod sim;
pub mod vehicle;

pub use config::{FlightPlan, ResolvedConfig, RunConfig, SimSettings, VehicleSpec};
pub use error::{FieldError, FieldResult};
pub use metrics::{ManeuverMetrics, Metrics};
pub use phases::Phase;
pub use run::{Crash, ExitStatus, Internals, PhaseSpan, RUN_SCHEMA_VERSION, Run, Telemetry};
pub use sim::{simulate, simulate_cancellable, simulate_with};
