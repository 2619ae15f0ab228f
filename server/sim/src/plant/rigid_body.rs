//! The rigid body of MODEL.md §1 (Chapter 2.1), valid globally:
//! m r̈ = −m g n3 + f b3 (2.1), q̇ = ½ q ⊗ [0, ω] (2.2), J ω̇ = −ω × Jω + τ (2.3).

use super::STATE_LEN;
use crate::math::{Quat, Vec3, cross, hadamard};
use crate::vehicle::Vehicle;

/// Mass, inertia and gravity of the body, with the inverses the derivative uses.
#[derive(Debug, Clone)]
pub struct RigidBody {
    pub mass_kg: f64,
    inv_mass: f64,
    /// diag(J), kg·m².
    pub inertia: Vec3,
    inertia_inv: Vec3,
    /// g, m/s².
    pub gravity: f64,
}

impl RigidBody {
    pub fn new(v: &Vehicle, gravity_m_s2: f64) -> RigidBody {
        RigidBody {
            mass_kg: v.mass_kg,
            inv_mass: 1.0 / v.mass_kg,
            inertia: v.inertia_kg_m2,
            inertia_inv: v.inertia_kg_m2.map(|j| 1.0 / j),
            gravity: gravity_m_s2,
        }
    }

    /// Rigid-body part of ẋ, (2.1)–(2.3), for thrust `thrust_n` (N) and body
    /// torque `torque_nm` (N·m); returns ω̇ (rad/s²).
    #[inline(always)]
    pub fn derivative(
        &self,
        x: &[f64; STATE_LEN],
        thrust_n: f64,
        torque_nm: Vec3,
        d: &mut [f64; STATE_LEN],
    ) -> Vec3 {
        let q = Quat([x[6], x[7], x[8], x[9]]);
        let w = [x[10], x[11], x[12]];
        // (2.1) m r̈ = −m g n3 + f b3
        let b3 = q.b3_world();
        let acc = thrust_n * self.inv_mass;
        d[0] = x[3];
        d[1] = x[4];
        d[2] = x[5];
        d[3] = acc * b3[0];
        d[4] = acc * b3[1];
        d[5] = acc * b3[2] - self.gravity;
        // (2.2)
        let qd = q.derivative(w);
        d[6..10].copy_from_slice(&qd);
        // (2.3) J ω̇ = −ω × Jω + τ
        let jw = hadamard(self.inertia, w);
        let c = cross(w, jw);
        let wdot = [
            (torque_nm[0] - c[0]) * self.inertia_inv[0],
            (torque_nm[1] - c[1]) * self.inertia_inv[1],
            (torque_nm[2] - c[2]) * self.inertia_inv[2],
        ];
        d[10..13].copy_from_slice(&wdot);
        wdot
    }
}
