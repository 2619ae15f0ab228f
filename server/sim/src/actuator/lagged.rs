//! What the three lag models (LTI, LTV-4, LTV-5) share: τ̇ = −a τ + b u per
//! axis, their states are the torque τ acting on the body, the thrust acts
//! as commanded. Each model gives its coefficients a and b ([`LagRates`]).

use super::{ActuatorInput, ActuatorModel, AppliedWrench};
use crate::math::Vec3;
use crate::plant::{ACT, RigidBody, STATE_LEN};
use crate::vehicle::Mixer;

/// The coefficients of one lag model.
pub trait LagRates {
    /// a and b per axis (1/s) for the command `u` at the true body rate
    /// `omega` and acceleration `omega_dot`.
    fn rates(&self, u: &ActuatorInput, omega: Vec3, omega_dot: Vec3) -> (Vec3, Vec3);
}

/// A lag model with the coefficients `R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lagged<R>(pub R);

/// The lagged torque τ at state `x`, N·m.
#[inline(always)]
fn torque(x: &[f64; STATE_LEN]) -> Vec3 {
    [x[ACT], x[ACT + 1], x[ACT + 2]]
}

impl<R: LagRates> ActuatorModel for Lagged<R> {
    type Command = ActuatorInput;

    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> ActuatorInput {
        *u
    }

    /// ẋ: the body driven by the lagged torque, and τ̇ = −a τ + b u.
    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        u: &ActuatorInput,
        d: &mut [f64; STATE_LEN],
    ) {
        let w = [x[10], x[11], x[12]];
        let wdot = body.derivative(x, u.thrust_n, torque(x), d);
        let (a, b) = self.0.rates(u, w, wdot);
        for i in 0..3 {
            d[ACT + i] = -a[i] * x[ACT + i] + b[i] * u.torque_nm[i];
        }
    }

    /// The commanded thrust and the lagged torque, split over the rotors
    /// without clipping (for the telemetry).
    fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        let torque_nm = torque(x);
        AppliedWrench {
            thrust_n: u.thrust_n,
            torque_nm,
            rotor_thrust_n: mixer.unclipped(u.thrust_n, torque_nm),
        }
    }
}
