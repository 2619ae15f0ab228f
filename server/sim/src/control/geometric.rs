//! Geometric tracking controller on SO(3) of Lee, Leok and McClamroch,
//! "Geometric tracking control of a quadrotor UAV on SE(3)", CDC 2010 — the
//! seed's state-of-the-art baseline (Chapter 2.3.5). Attitude part, eqs.
//! (10)–(11) and (16) of the paper:
//!
//! e_R = ½ (R_dᵀR − RᵀR_d)^∨,  e_Ω = Ω − RᵀR_d Ω_d,
//! M = −k_R e_R − k_Ω e_Ω + Ω × JΩ − J(Ω̂ RᵀR_d Ω_d − RᵀR_d Ω̇_d),
//!
//! with the Ω_d and Ω̇_d feed-forward terms. During a maneuver the desired
//! attitude R_d is the frame driven by the reference, Ṙ_d = R_d Ω̂_d with
//! Ω_d = ω_d (2.65), started at the controller's own attitude estimate when
//! the maneuver begins (it never sees the truth). The thrust is set by the
//! flight phase (half the maximum), as for every aerobatic controller here.
//! R is the estimator's attitude (gyro integration during the maneuver) and
//! Ω the gyro.

use serde::{Deserialize, Serialize};

use super::{ControlInput, Controller};
use crate::error::FieldResult;
use crate::math::{Quat, Vec3, add, cross, hadamard, mat_tmul, mat_vec, scale, sub, vee_skew};
use crate::settings::{Described, Setting, validate};

/// Gains of the attitude controller (diagonal, per axis).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct GeometricGains {
    /// k_R, N·m/rad (per axis).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k_r: Vec3,
    /// k_Ω, N·m·s/rad (per axis).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k_omega: Vec3,
}

impl Described for GeometricGains {
    const SETTINGS: &'static [Setting] = &[
        Setting::axes("k_r", "k_R", "N*m/rad", 0.0, 100.0)
            .log()
            .doc("attitude error gain")
            .eq("Lee, Leok, McClamroch (CDC 2010), eq. (16)"),
        Setting::axes("k_omega", "k_Ω", "N*m*s/rad", 0.0, 100.0)
            .log()
            .doc("angular-velocity error gain")
            .eq("Lee, Leok, McClamroch (CDC 2010), eq. (16)"),
    ];
}

impl GeometricGains {
    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }

    /// The catalogue default: tuned by the docs/adaptive.md §8 method on the
    /// Crazyflie 2.0 (docs/adaptive.md, "Baselines"), in units of each
    /// axis' J.
    pub fn default_for(inertia: Vec3) -> GeometricGains {
        GeometricGains {
            k_r: inertia.map(|j| TUNED_K_R_J * j),
            k_omega: inertia.map(|j| TUNED_K_OMEGA_J * j),
        }
    }

    /// The `"formula"` set: k_Ω equal to the seed-style linear K_P (200 J)
    /// and k_R = 2500 J, i.e. ω_n = 50 rad/s and ζ = 2 about each principal
    /// axis of the rigid body (no actuator lag, no saturation).
    pub fn formula(inertia: Vec3) -> GeometricGains {
        GeometricGains {
            k_r: inertia.map(|j| 2500.0 * j),
            k_omega: inertia.map(|j| 200.0 * j),
        }
    }
}

/// The tuned default in units of J (docs/adaptive.md, "Baselines").
const TUNED_K_R_J: f64 = 1250.0;
const TUNED_K_OMEGA_J: f64 = 500.0;

/// State of the geometric controller.
#[derive(Debug, Clone)]
pub struct GeometricController {
    gains: GeometricGains,
    inertia: Vec3,
    /// Desired attitude R_d as a quaternion, integrated from ω_d.
    q_d: Quat,
    last_t: f64,
    e_r: Vec3,
}

impl GeometricController {
    pub fn new(gains: GeometricGains, nominal_inertia: Vec3) -> Self {
        GeometricController {
            gains,
            inertia: nominal_inertia,
            q_d: Quat::IDENTITY,
            last_t: 0.0,
            e_r: [0.0; 3],
        }
    }

    /// The moment (16) of the paper for attitude `q`, rate `omega`, desired
    /// attitude `q_d`, desired rate `omega_d` and its derivative (all body/desired-frame components).
    pub fn moment(
        &mut self,
        q: Quat,
        omega: Vec3,
        q_d: Quat,
        omega_d: Vec3,
        omega_d_dot: Vec3,
    ) -> Vec3 {
        let r = q.to_matrix();
        let rd = q_d.to_matrix();
        let rt_rd = mat_tmul(&r, &rd);
        let rd_t_r = mat_tmul(&rd, &r);
        // e_R = ½(R_dᵀR − RᵀR_d)^∨ = vee of the skew part of R_dᵀR.
        let e_r = vee_skew(&rd_t_r);
        self.e_r = e_r;
        let wd_b = mat_vec(&rt_rd, omega_d);
        let wdd_b = mat_vec(&rt_rd, omega_d_dot);
        let e_w = sub(omega, wd_b);
        let j = self.inertia;
        let g = &self.gains;
        let feedback = add(hadamard(g.k_r, e_r), hadamard(g.k_omega, e_w));
        let gyro = cross(omega, hadamard(j, omega));
        let ff = hadamard(j, sub(cross(omega, wd_b), wdd_b));
        sub(sub(gyro, ff), feedback)
    }
}

impl Controller for GeometricController {
    fn name(&self) -> &'static str {
        "geometric"
    }

    fn reset(&mut self, input: &ControlInput) {
        self.q_d = input.estimate.q_world_from_body;
        self.last_t = input.t_s;
        self.e_r = [0.0; 3];
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let r = input.reference;
        // Advance R_d from the last call to now (Ṙ_d = R_d Ω̂_d), midpoint rule.
        let dt = (input.t_s - self.last_t).max(0.0);
        if dt > 0.0 {
            let w_mid = sub(r.omega_d, scale(r.omega_d_dot, 0.5 * dt));
            self.q_d = self.q_d.integrate_body_rate(w_mid, dt);
        }
        self.last_t = input.t_s;
        self.moment(
            input.estimate.q_world_from_body,
            input.sensors.gyro_rad_s,
            self.q_d,
            r.omega_d,
            r.omega_d_dot,
        )
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &["e_r_b1", "e_r_b2", "e_r_b3"]
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.e_r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::{ActuatorConfig, ActuatorInput};
    use crate::math::norm;
    use crate::plant::{Plant, PlantConfig};
    use crate::vehicle::Vehicle;

    /// The paper's example vehicle (VEHICLES.md): m = 4.34 kg,
    /// J = diag(0.0820, 0.0845, 0.1377) kg·m², k_R = 8.81, k_Ω = 2.54.
    fn lee_vehicle() -> Vehicle {
        let mut v = crate::vehicle::builtin("crazyflie2").unwrap();
        v.mass_kg = 4.34;
        v.inertia_kg_m2 = [0.0820, 0.0845, 0.1377];
        v
    }

    /// Recovery from a 178° initial attitude error (the paper's case of an
    /// almost upside-down start), ideal actuators, no gravity torque: the
    /// error angle falls below 1° and the rate error vanishes.
    #[test]
    fn recovers_from_178_degrees_as_in_the_paper() {
        let v = lee_vehicle();
        let mut plant = Plant::new(
            &v,
            &PlantConfig {
                actuator: ActuatorConfig::Ideal,
                gravity_m_s2: 0.0,
                // The paper's analysis: the moment acts as computed. (With
                // g = 0 the rotors' T_max, a thrust-to-weight figure, is 0.)
                saturate: false,
                ..Default::default()
            },
        )
        .unwrap();
        let mut s = plant.hover_state([0.0, 0.0, 100.0]);
        let axis = crate::math::normalized([1.0, 1.0, 0.3]).unwrap();
        let q0 = Quat::from_axis_angle(axis, 178f64.to_radians());
        s.0[6..10].copy_from_slice(&q0.0);
        let gains = GeometricGains {
            k_r: [8.81; 3],
            k_omega: [2.54; 3],
        };
        let mut c = GeometricController::new(gains, v.inertia_kg_m2);
        let mut angle_at = Vec::new();
        let steps = (8.0 / plant.dt) as usize;
        for k in 0..steps {
            let m = c.moment(
                s.q_world_from_body(),
                s.omega_body_rad_s(),
                Quat::IDENTITY,
                [0.0; 3],
                [0.0; 3],
            );
            plant.step(
                &mut s,
                &ActuatorInput {
                    torque_nm: m,
                    ..Default::default()
                },
            );
            if k % 2000 == 0 {
                angle_at.push(s.q_world_from_body().angle().to_degrees());
            }
        }
        let final_angle = s.q_world_from_body().angle().to_degrees();
        assert!(
            final_angle < 1.0,
            "error after 8 s: {final_angle}° ({angle_at:?})"
        );
        assert!(norm(s.omega_body_rad_s()) < 1e-2);
        // It starts slowly from near the unstable equilibrium, then converges.
        assert!(angle_at[0] > 150.0);
    }

    #[test]
    fn tracks_a_constant_rate_with_feed_forward() {
        let v = lee_vehicle();
        let mut plant = Plant::new(
            &v,
            &PlantConfig {
                actuator: ActuatorConfig::Ideal,
                gravity_m_s2: 0.0,
                // The paper's analysis: the moment acts as computed. (With
                // g = 0 the rotors' T_max, a thrust-to-weight figure, is 0.)
                saturate: false,
                ..Default::default()
            },
        )
        .unwrap();
        let mut s = plant.hover_state([0.0, 0.0, 100.0]);
        let wd = [3.0, -1.0, 0.5];
        s.0[10..13].copy_from_slice(&wd);
        let mut c = GeometricController::new(
            GeometricGains {
                k_r: [8.81; 3],
                k_omega: [2.54; 3],
            },
            v.inertia_kg_m2,
        );
        let mut qd = Quat::IDENTITY;
        let mut worst: f64 = 0.0;
        for _ in 0..4000 {
            let m = c.moment(
                s.q_world_from_body(),
                s.omega_body_rad_s(),
                qd,
                wd,
                [0.0; 3],
            );
            plant.step(
                &mut s,
                &ActuatorInput {
                    torque_nm: m,
                    ..Default::default()
                },
            );
            qd = qd.integrate_body_rate(wd, plant.dt);
            worst = worst.max(qd.conj().hamilton(s.q_world_from_body()).angle());
        }
        // Started on the reference with the right rate: it stays on it.
        assert!(worst < 1e-6, "{worst}");
    }
}
