//! What the three lag models (LTI, LTV-4, LTV-5) share: their states are
//! the torque τ acting on the body, the thrust acts as commanded.

use super::{ActuatorInput, AppliedWrench};
use crate::math::Vec3;
use crate::plant::{ACT, STATE_LEN};
use crate::vehicle::Mixer;

/// The lagged torque τ at state `x`, N·m.
#[inline(always)]
pub(super) fn torque(x: &[f64; STATE_LEN]) -> Vec3 {
    [x[ACT], x[ACT + 1], x[ACT + 2]]
}

/// The commanded thrust and the lagged torque, split over the rotors
/// without clipping (for the telemetry).
pub(super) fn applied(x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
    let torque_nm = torque(x);
    AppliedWrench {
        thrust_n: u.thrust_n,
        torque_nm,
        rotor_thrust_n: mixer.unclipped(u.thrust_n, torque_nm),
    }
}
