//! Classic fixed-step RK4 of the plant (MODEL.md §1), generic over the
//! actuator model: each model gets its own copy of the loop, with its
//! derivative inlined into the four stages (static dispatch, no branch on
//! the model inside a step).

use super::{PlantState, RigidBody, STATE_LEN};
use crate::actuator::{ActuatorInput, ActuatorModel};
use crate::math::Quat;

/// One RK4 step of `h` (`h6` = h/6) with the command held, accumulating
/// k1 + 2k2 + 2k3 + k4 as it goes.
#[inline(always)]
fn rk4<A: ActuatorModel>(
    body: &RigidBody,
    act: &A,
    h: f64,
    h6: f64,
    x: &[f64; STATE_LEN],
    cmd: &A::Command,
) -> [f64; STATE_LEN] {
    let f = |x: &[f64; STATE_LEN], d: &mut [f64; STATE_LEN]| act.derivative(body, x, cmd, d);
    let mut k = [0.0; STATE_LEN];
    let mut acc = [0.0; STATE_LEN];
    let mut stage = [0.0; STATE_LEN];
    f(x, &mut k);
    for i in 0..STATE_LEN {
        acc[i] = k[i];
        stage[i] = x[i] + 0.5 * h * k[i];
    }
    f(&stage, &mut k);
    for i in 0..STATE_LEN {
        acc[i] += 2.0 * k[i];
        stage[i] = x[i] + 0.5 * h * k[i];
    }
    f(&stage, &mut k);
    for i in 0..STATE_LEN {
        acc[i] += 2.0 * k[i];
        stage[i] = x[i] + h * k[i];
    }
    f(&stage, &mut k);
    let mut out = [0.0; STATE_LEN];
    for i in 0..STATE_LEN {
        out[i] = x[i] + h6 * (acc[i] + k[i]);
    }
    out
}

/// One step of model `A`: RK4 with the command held, the quaternion
/// renormalised, then the model's own end of step (limits, held
/// coefficients). One function per model: sharing one body (and its
/// register allocation) made the lighter models pay for the rotor model's
/// code.
#[inline(never)]
pub(super) fn step<A: ActuatorModel>(
    body: &RigidBody,
    act: &mut A,
    h: f64,
    h6: f64,
    s: &mut PlantState,
    u: &ActuatorInput,
) {
    let cmd = act.command(u);
    let mut out = rk4(body, act, h, h6, &s.0, &cmd);
    let q = Quat([out[6], out[7], out[8], out[9]]).normalized();
    out[6..10].copy_from_slice(&q.0);
    s.0 = out;
    act.end_step(s);
}
