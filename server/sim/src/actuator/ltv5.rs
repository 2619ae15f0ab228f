//! The LTV lag in its Chapter-5 form (MODEL.md §1, (5.4)–(5.7)): per axis
//! τ̇ = −a(t) τ + b(t) u with a = θ1 + θ2 ψ1(ω_a) + θ3 ψ2(ω̇_a),
//! b = θ4 + θ5 ψ1(ω_a) + θ6 ψ2(ω̇_a), ψ_k(x) = x/√(1 + ε_k² x²),
//! ω_a = ωᵀ a_f, ω̇_a = ω̇ᵀ a_f (true values, a_f the flip axis), clipped
//! below at a_min, b_min. Its states are the lagged torque τ.

use super::{ActuatorInput, LagRates};
use crate::math::{Vec3, dot};

/// θ (shared by the three axes), ε1 (s/rad), ε2 (s²/rad) and the floors of
/// a and b, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ltv5 {
    pub theta: [f64; 6],
    pub eps1: f64,
    pub eps2: f64,
    pub a_min_per_s: f64,
    pub b_min_per_s: f64,
}

impl LagRates for Ltv5 {
    /// (5.5)–(5.7) of the true ω and ω̇ along the command's flip axis, the
    /// same on every axis.
    #[inline(always)]
    fn rates(&self, u: &ActuatorInput, omega: Vec3, omega_dot: Vec3) -> (Vec3, Vec3) {
        let (theta, eps1, eps2) = (&self.theta, self.eps1, self.eps2);
        let wa = dot(omega, u.axis);
        let wda = dot(omega_dot, u.axis);
        let p1 = wa / (1.0 + eps1 * eps1 * wa * wa).sqrt();
        let p2 = wda / (1.0 + eps2 * eps2 * wda * wda).sqrt();
        let a = (theta[0] + theta[1] * p1 + theta[2] * p2).max(self.a_min_per_s);
        let b = (theta[3] + theta[4] * p1 + theta[5] * p2).max(self.b_min_per_s);
        ([a; 3], [b; 3])
    }
}
