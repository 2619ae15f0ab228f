//! Aerobat simulator: 6-DoF plant, actuators, sensors, maneuvers, flight
//! phases, controllers and metrics. Pure and deterministic: no I/O, no async.
//!
//! Data flow of one run: [`RunConfig`] → [`RunConfig::resolve`] (validation,
//! defaults) → [`simulate`] (physics at the RK4 step, sensors and
//! [`control::Controller`]s at the control rate) → [`Run`] (telemetry,
//! phases, [`Metrics`]).
//!
//! The modules follow the roles of a simulated flight (the layout of
//! RotorPy): [`vehicle`] (parameters, rotor layout and mixer), [`actuator`]
//! (the truth models of the rotors' torque and thrust), [`plant`] (the rigid
//! body and the RK4 integrator over body and actuator), [`sensing`] (sensors,
//! their noise and the state estimator), [`maneuver`] (maneuvers, their
//! feasibility, the flight phases and their schedule), [`control`]
//! (controllers, their parameter estimators and the torque observer),
//! [`analysis`] (metrics, persistent excitation, the controller bake-off)
//! and [`simulation`] (the run loop and its output). Each role module
//! re-exports its public items; the files inside are private.

pub mod actuator;
pub mod analysis;
pub mod catalog;
mod config;
pub mod control;
mod error;
pub mod flapping;
pub mod maneuver;
pub mod math;
mod migrate;
pub mod plant;
pub mod sensing;
pub mod settings;
pub mod simulation;
pub mod vehicle;

pub use actuator::ActuatorConfig;
pub use analysis::{ManeuverMetrics, Metrics, MetricsSettings, RhoWindow};
pub use config::{
    CONFIG_SCHEMA_VERSION, FlightPlan, MAX_CONSECUTIVE, MAX_SIM_TIME_S, MAX_STEPS, ResolvedConfig,
    RunConfig, SimSettings, VehicleSpec,
};
pub use control::ControllerConfig;
pub use error::{FieldError, FieldResult, check_positive, check_range};
pub use maneuver::{Maneuver, Phase};
pub use migrate::migrate_config;
pub use plant::PlantConfig;
pub use sensing::{SensorConfig, SensorMode};
pub use simulation::{
    Crash, ExitStatus, Internals, PhaseSpan, RUN_SCHEMA_VERSION, Run, Telemetry, simulate,
    simulate_cancellable, simulate_with,
};
pub use vehicle::Vehicle;
