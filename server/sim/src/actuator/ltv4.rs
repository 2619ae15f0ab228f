//! The LTV lag in its Chapter-4 form (MODEL.md §1, (4.4)–(4.6)):
//! τ̇ = −A(t) τ + B(t) u with a_i(t) = θ_i1 + θ_i2 ω_di + θ_i3 ω̇_di and
//! b_i(t) = θ_i4 + θ_i5 ω_di + θ_i6 ω̇_di, clipped below at a_min, b_min: the
//! coefficients are scheduled on the reference. Its states are the lagged
//! torque τ.

use super::{ActuatorInput, LagRates};
use crate::math::Vec3;

/// θ per axis (rows) and the floors of a and b, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ltv4 {
    pub theta: [[f64; 6]; 3],
    pub a_min_per_s: f64,
    pub b_min_per_s: f64,
}

impl LagRates for Ltv4 {
    /// (4.5)–(4.6) of the command's ω_d and ω̇_d.
    #[inline(always)]
    fn rates(&self, u: &ActuatorInput, _omega: Vec3, _omega_dot: Vec3) -> (Vec3, Vec3) {
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        for i in 0..3 {
            let t = &self.theta[i];
            a[i] = (t[0] + t[1] * u.omega_d[i] + t[2] * u.omega_d_dot[i]).max(self.a_min_per_s);
            b[i] = (t[3] + t[4] * u.omega_d[i] + t[5] * u.omega_d_dot[i]).max(self.b_min_per_s);
        }
        (a, b)
    }
}
