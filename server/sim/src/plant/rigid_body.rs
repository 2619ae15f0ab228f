//! The rigid body of MODEL.md §1 (Chapter 2.1), valid globally:
//! m r̈ = −m g n3 + f b3 (2.1), q̇ = ½ q ⊗ [0, ω] (2.2), J ω̇ = −ω × Jω + τ (2.3).
//!
//! With model error ([`TruthConfig`]) the body is the truth's: its mass, a
//! full inertia tensor, the thrust's moment about an offset centre of mass
//! and body drag, in [`RigidBody::derivative_with_force`].

use super::STATE_LEN;
use super::truth::{TruthConfig, inv3};
use crate::error::FieldResult;
use crate::math::{Mat3, Quat, Vec3, cross, hadamard, mat_vec, norm};
use crate::vehicle::Vehicle;

/// The truth's body terms beyond the seed's (2.1)–(2.3).
#[derive(Debug, Clone)]
pub struct BodyTruth {
    /// Full inertia tensor J, kg·m².
    pub inertia_kg_m2: Mat3,
    inertia_inv: Mat3,
    /// Centre of mass relative to the rotor plane's centre, body frame, m.
    pub com_offset_m: Vec3,
    /// ½ ρ C_D A, kg/m.
    pub drag_kg_per_m: f64,
}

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
    /// The truth's terms; `None` for the seed's body (the default truth).
    truth: Option<BodyTruth>,
}

impl RigidBody {
    pub fn new(v: &Vehicle, gravity_m_s2: f64) -> RigidBody {
        RigidBody {
            mass_kg: v.mass_kg,
            inv_mass: 1.0 / v.mass_kg,
            inertia: v.inertia_kg_m2,
            inertia_inv: v.inertia_kg_m2.map(|j| 1.0 / j),
            gravity: gravity_m_s2,
            truth: None,
        }
    }

    /// The truth body of nominal vehicle `v` under model error `t`
    /// (validated), in air of density `air_density_kg_m3`.
    pub fn with_truth(
        v: &Vehicle,
        gravity_m_s2: f64,
        air_density_kg_m3: f64,
        t: &TruthConfig,
    ) -> FieldResult<RigidBody> {
        let mut b = RigidBody::new(v, gravity_m_s2);
        let j = t.inertia(v)?;
        b.mass_kg = v.mass_kg * t.mass_scale;
        b.inv_mass = 1.0 / b.mass_kg;
        b.inertia = [j[0][0], j[1][1], j[2][2]];
        b.inertia_inv = b.inertia.map(|x| 1.0 / x);
        if t.has_body_effects() {
            b.truth = Some(BodyTruth {
                inertia_kg_m2: j,
                inertia_inv: inv3(&j),
                com_offset_m: t.com_offset_m,
                drag_kg_per_m: 0.5 * air_density_kg_m3 * t.body_drag_area_m2,
            });
        }
        Ok(b)
    }

    /// The truth's terms beyond the seed's body, if any.
    pub fn truth(&self) -> Option<&BodyTruth> {
        self.truth.as_ref()
    }

    /// Angular momentum J ω in the body frame (full tensor with model error).
    pub fn angular_momentum_body(&self, omega: Vec3) -> Vec3 {
        match &self.truth {
            Some(t) => mat_vec(&t.inertia_kg_m2, omega),
            None => hadamard(self.inertia, omega),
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
        if self.truth.is_some() {
            return self.derivative_with_force(x, [0.0, 0.0, thrust_n], torque_nm, d);
        }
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

    /// ẋ of the body for a body-frame force `force_body_n` acting in the
    /// rotor plane (thrust along b3 plus any in-plane rotor force) and torque
    /// `torque_nm` about the rotor plane's centre: (2.1) with m r̈ = −m g n3 +
    /// R F − ½ρC_DA |ṙ| ṙ, and (2.3) with the full tensor J and the moment
    /// about the true centre of mass, τ − c × F.
    #[inline(always)]
    pub fn derivative_with_force(
        &self,
        x: &[f64; STATE_LEN],
        force_body_n: Vec3,
        torque_nm: Vec3,
        d: &mut [f64; STATE_LEN],
    ) -> Vec3 {
        let q = Quat([x[6], x[7], x[8], x[9]]);
        let w = [x[10], x[11], x[12]];
        let vel = [x[3], x[4], x[5]];
        let f_world = q.rotate(force_body_n);
        let (drag, com, j, j_inv) = match &self.truth {
            Some(t) => (
                t.drag_kg_per_m,
                t.com_offset_m,
                t.inertia_kg_m2,
                t.inertia_inv,
            ),
            None => {
                let [a, b, c] = self.inertia;
                let [ia, ib, ic] = self.inertia_inv;
                (
                    0.0,
                    [0.0; 3],
                    [[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]],
                    [[ia, 0.0, 0.0], [0.0, ib, 0.0], [0.0, 0.0, ic]],
                )
            }
        };
        let k = drag * norm(vel);
        d[0] = x[3];
        d[1] = x[4];
        d[2] = x[5];
        d[3] = (f_world[0] - k * vel[0]) * self.inv_mass;
        d[4] = (f_world[1] - k * vel[1]) * self.inv_mass;
        d[5] = (f_world[2] - k * vel[2]) * self.inv_mass - self.gravity;
        let qd = q.derivative(w);
        d[6..10].copy_from_slice(&qd);
        let c_f = cross(com, force_body_n);
        let jw = mat_vec(&j, w);
        let gyro = cross(w, jw);
        let net = [
            torque_nm[0] - c_f[0] - gyro[0],
            torque_nm[1] - c_f[1] - gyro[1],
            torque_nm[2] - c_f[2] - gyro[2],
        ];
        let wdot = mat_vec(&j_inv, net);
        d[10..13].copy_from_slice(&wdot);
        wdot
    }
}
