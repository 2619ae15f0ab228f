//! Insect-scale flapping-wing robots (the seed's Chapter 6): the two-winged
//! RoboBee and the four-winged Bee+, by role — [`vehicle`](FlapperFile)
//! files, the actuation map (6.4)–(6.5), the body (6.1)–(6.3) with the
//! wings' oscillation, damping, tether and ground, motion capture with the
//! filter (6.14), the attitude (6.7)–(6.8), position (6.9)–(6.13) and
//! altitude (6.15)–(6.16) controllers, flight plans, feasibility, and the
//! run loop with its telemetry and metrics.
//!
//! Data flow: [`FlapperConfig`] → [`FlapperConfig::resolve`] →
//! [`simulate_flapper`] → [`FlapperRun`].

mod actuation;
mod body;
mod catalog;
mod config;
mod control;
mod feasibility;
mod mocap;
mod plan;
mod run;
mod vehicle;

pub use actuation::{Drive, DriveAllocation, MAX_CHANNELS, WING_XY_SIGN, WING_YAW_SIGN, WingMap};
pub use body::{
    BODY_STATE_LEN, BodyInput, FlapperBody, FlapperPlantConfig, TetherConfig, ground_contact,
};
pub use catalog::{
    FlapperCatalog, FlapperVehicleInfo, PlanSegmentInfo, QuantityInfo, flapper_catalog,
};
pub use config::{
    FLAPPER_SCHEMA_VERSION, FlapperConfig, FlapperSimSettings, FlapperSpec, MIN_STEPS_PER_FLAP,
    ResolvedFlapper,
};
pub use control::{
    AIRBORNE_ALTITUDE_M, AltitudeGains, Command, ControlOutput, FlapperController,
    FlapperControllerConfig, PositionGains, YawMode, attitude_torque, desired_attitude,
    desired_attitude_heading, level, level_heading,
};
pub use feasibility::{FlapperFeasibility, MAX_ATTITUDE_LAG_RAD, check_flapper};
pub use mocap::{DerivativeFilter, Mocap, MocapConfig, PoseEstimate};
pub use plan::{
    AltitudeStep, FlapperPhase, FlapperPlan, Flip, Hover, LANDING_UNDERSHOOT_M, Land,
    MAX_PLAN_SEGMENTS, MIN_STEP_ALTITUDE_M, PlanRef, PlanSegment, PositionStep, RotationInfo,
    Takeoff, Timeline,
};
pub use run::{
    CRASH_SPEED_M_S, CRASH_TILT_RAD, FLAPPER_RUN_SCHEMA_VERSION, FlapperExit, FlapperMetrics,
    FlapperRun, FlapperSpan, FlapperTelemetry, FlipOutcome, simulate_flapper,
    simulate_flapper_resolved,
};
pub use vehicle::{Flapper, FlapperFile, flapper, flapper_file, flapper_ids};
