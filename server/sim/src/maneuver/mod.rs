//! What is flown: maneuvers and their reference ω_d (MODEL.md §2.1–§2.3),
//! the feasibility checks of a maneuver on a vehicle, the flight phases
//! (§2.4) and their schedule on the control ticks.

mod feasibility;
mod phases;
mod plan;
mod schedule;

pub use feasibility::{
    FeasibilityCheck, FeasibilityReport, check_feasibility, max_angular_acceleration,
    min_altitude_estimate,
};
pub use phases::Phase;
pub use plan::{
    MAX_ANGLE_RAD, MAX_OMEGA_RAD_S, MAX_SEGMENTS, Maneuver, ManeuverPlan, ProfileSample, Reference,
    Segment, SpeedProfile, SubRotation, axis_alignment, flipping_angle, unwrap_angle,
};
pub use schedule::{ManeuverTimes, Schedule};
