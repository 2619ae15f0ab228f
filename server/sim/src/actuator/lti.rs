//! The LTI lag (MODEL.md §1, (4.15)): τ̇ = −A τ + B u with A = diag(a_i),
//! B = diag(b_i), a_i, b_i > 0. Its states are the lagged torque τ.

use super::{ActuatorInput, ActuatorModel, AppliedWrench, lagged};
use crate::math::Vec3;
use crate::plant::{ACT, RigidBody, STATE_LEN};
use crate::vehicle::Mixer;

/// Per-axis rates of the lag, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lti {
    pub a_per_s: Vec3,
    pub b_per_s: Vec3,
}

impl ActuatorModel for Lti {
    type Command = ActuatorInput;

    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> ActuatorInput {
        *u
    }

    /// ẋ: the body driven by the lagged torque, and (4.15).
    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        u: &ActuatorInput,
        d: &mut [f64; STATE_LEN],
    ) {
        body.derivative(x, u.thrust_n, lagged::torque(x), d);
        for i in 0..3 {
            d[ACT + i] = -self.a_per_s[i] * x[ACT + i] + self.b_per_s[i] * u.torque_nm[i];
        }
    }

    fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        lagged::applied(x, u, mixer)
    }
}
