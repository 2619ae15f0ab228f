//! The LTI lag (MODEL.md §1, (4.15)): τ̇ = −A τ + B u with A = diag(a_i),
//! B = diag(b_i), a_i, b_i > 0. Its states are the lagged torque τ; u is
//! the command or the wrench the rotors deliver of it ([`super::Lagged`]).

use super::{ActuatorInput, LagRates};
use crate::math::Vec3;

/// Per-axis rates of the lag, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lti {
    pub a_per_s: Vec3,
    pub b_per_s: Vec3,
}

impl LagRates for Lti {
    /// A and B of (4.15), constant.
    #[inline(always)]
    fn rates(&self, _u: &ActuatorInput, _omega: Vec3, _omega_dot: Vec3) -> (Vec3, Vec3) {
        (self.a_per_s, self.b_per_s)
    }
}
