//! The ideal actuator (MODEL.md §1, "Ideal"): τ = commanded torque,
//! f = commanded thrust. No states of its own.

use super::{ActuatorInput, ActuatorModel, AppliedWrench};
use crate::plant::{RigidBody, STATE_LEN};
use crate::vehicle::Mixer;

/// The command acts on the body as it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ideal;

impl ActuatorModel for Ideal {
    type Command = ActuatorInput;

    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> ActuatorInput {
        *u
    }

    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        u: &ActuatorInput,
        d: &mut [f64; STATE_LEN],
    ) {
        body.derivative(x, u.thrust_n, u.torque_nm, d);
    }

    fn applied(&self, _x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        AppliedWrench {
            thrust_n: u.thrust_n,
            torque_nm: u.torque_nm,
            rotor_thrust_n: mixer.unclipped(u.thrust_n, u.torque_nm),
        }
    }
}
