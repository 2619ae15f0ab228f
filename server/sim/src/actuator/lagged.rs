//! What the three lag models (LTI, LTV-4, LTV-5) share: τ̇ = −a τ + b u per
//! axis, their states are the torque τ acting on the body, the thrust acts
//! at once. The input u and the thrust are the command, or — when the plant
//! saturates (`plant.saturate`, the default) — the wrench the clipped rotor
//! thrusts deliver ([`super::driving_wrench`]). Each model gives its
//! coefficients a and b ([`LagRates`]).

use super::{ActuatorInput, ActuatorModel, AppliedWrench, driving_wrench};
use crate::math::Vec3;
use crate::plant::{ACT, RigidBody, STATE_LEN};
use crate::vehicle::Mixer;

/// The coefficients of one lag model.
pub trait LagRates {
    /// a and b per axis (1/s) for the command `u` at the true body rate
    /// `omega` and acceleration `omega_dot`.
    fn rates(&self, u: &ActuatorInput, omega: Vec3, omega_dot: Vec3) -> (Vec3, Vec3);
}

/// A lag model with the coefficients `rates`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lagged<R> {
    pub rates: R,
    /// The rotors' limits on the lag's input and the thrust; `None`: the
    /// command drives the lag unsaturated (`plant.saturate: false`).
    pub limits: Option<Mixer>,
}

/// One step's input of a lag model: the control side's input (for the
/// coefficients) and the thrust (N) and lag input u (N·m) it drives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagInput {
    pub input: ActuatorInput,
    pub thrust_n: f64,
    pub u_nm: Vec3,
}

/// The lagged torque τ at state `x`, N·m.
#[inline(always)]
fn torque(x: &[f64; STATE_LEN]) -> Vec3 {
    [x[ACT], x[ACT + 1], x[ACT + 2]]
}

impl<R: LagRates> ActuatorModel for Lagged<R> {
    type Command = LagInput;

    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> LagInput {
        let (thrust_n, u_nm) = driving_wrench(u, self.limits.as_ref());
        LagInput {
            input: *u,
            thrust_n,
            u_nm,
        }
    }

    /// ẋ: the body driven by the lagged torque, and τ̇ = −a τ + b u.
    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        c: &LagInput,
        d: &mut [f64; STATE_LEN],
    ) {
        let w = [x[10], x[11], x[12]];
        let wdot = body.derivative(x, c.thrust_n, torque(x), d);
        let (a, b) = self.rates.rates(&c.input, w, wdot);
        for i in 0..3 {
            d[ACT + i] = -a[i] * x[ACT + i] + b[i] * c.u_nm[i];
        }
    }

    /// The driving thrust and the lagged torque, split over the rotors
    /// without clipping (for the telemetry).
    fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        let torque_nm = torque(x);
        let thrust_n = self.command(u).thrust_n;
        AppliedWrench {
            thrust_n,
            torque_nm,
            rotor_thrust_n: mixer.unclipped(thrust_n, torque_nm),
        }
    }
}
