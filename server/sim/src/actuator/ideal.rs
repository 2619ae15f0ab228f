//! The ideal actuator (MODEL.md §1, "Ideal"): τ and f as commanded, or —
//! when the plant saturates (`plant.saturate`, the default) — as the
//! clipped rotor thrusts deliver them ([`super::driving_wrench`]). No
//! states of its own.

use super::{ActuatorInput, ActuatorModel, AppliedWrench, driving_wrench};
use crate::math::Vec3;
use crate::plant::{RigidBody, STATE_LEN};
use crate::vehicle::Mixer;

/// The command acts on the body at once, limited by `limits` when set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ideal {
    /// The rotors' limits (the mixer with T_max); `None`: the command acts
    /// unsaturated (`plant.saturate: false`).
    pub limits: Option<Mixer>,
}

impl ActuatorModel for Ideal {
    /// The thrust (N) and torque (N·m) acting over the step.
    type Command = (f64, Vec3);

    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> (f64, Vec3) {
        driving_wrench(u, self.limits.as_ref())
    }

    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        w: &(f64, Vec3),
        d: &mut [f64; STATE_LEN],
    ) {
        body.derivative(x, w.0, w.1, d);
    }

    /// The driving wrench, split over the rotors (the clipped thrusts when
    /// it is limited).
    fn applied(&self, _x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        let (thrust_n, torque_nm) = self.command(u);
        AppliedWrench {
            thrust_n,
            torque_nm,
            rotor_thrust_n: mixer.unclipped(thrust_n, torque_nm),
        }
    }
}
