//! Regular-flight controller (2.10)–(2.11): six SISO PIDs designed on the
//! linearized hover model (2.4)–(2.5), m r̈ ≈ [fθ, −fφ, f − mg]ᵀ and
//! J [φ̈, θ̈, ψ̈]ᵀ ≈ τ (Z-Y-X Euler angles):
//!
//! τ_i = −k_p,i (η_i − η_des,i) − k_d,i ω_i − k_i,i ∫(η_i − η_des,i) dt  (η = [φ, θ, ψ]),
//! f = k_pz (z_des − z) − k_dz ż + k_iz ∫(z_des − z) dt + m g,
//! θ_des = [k_px (x_des − x) − k_dx ẋ + k_ix ∫…]/g,  φ_des = −[same in y]/g.
//!
//! The horizontal loops run only when the estimate includes horizontal
//! position (ideal sensors); otherwise φ_des = θ_des = 0, as in the seed,
//! where drift in n1–n2 is corrected by hand. Integrators are clamped, and
//! the altitude integrator only runs within 0.25 m of the target (anti-windup) and the outputs are limited to the vehicle's capability.

use serde::{Deserialize, Serialize};

use crate::error::FieldResult;
use crate::math::Vec3;
use crate::sensing::StateEstimate;
use crate::settings::{Described, Setting, validate};
use crate::vehicle::Vehicle;

/// Gains of the six PIDs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RegularGains {
    /// Attitude proportional gains (roll, pitch, yaw), N·m/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub att_kp: Vec3,
    /// Attitude derivative gains on the body rates, N·m·s/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub att_kd: Vec3,
    /// Attitude integral gains, N·m/(rad·s).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub att_ki: Vec3,
    /// Altitude gains: N/m, N·s/m, N/(m·s).
    pub z_kp: f64,
    pub z_kd: f64,
    pub z_ki: f64,
    /// Horizontal gains (position error → tilt): rad/m, rad·s/m, rad/(m·s).
    pub xy_kp: f64,
    pub xy_kd: f64,
    pub xy_ki: f64,
}

impl Described for RegularGains {
    const SETTINGS: &'static [Setting] = &[
        Setting::axes("att_kp", "attitude k_p", "N*m/rad", 0.0, 10.0)
            .log()
            .doc("roll, pitch, yaw")
            .eq("(2.10)"),
        Setting::axes("att_kd", "attitude k_d", "N*m*s/rad", 0.0, 10.0)
            .log()
            .doc("on body rates")
            .eq("(2.10)"),
        Setting::axes("att_ki", "attitude k_i", "N*m/(rad*s)", 0.0, 10.0)
            .log()
            .doc("integral")
            .eq("(2.10)"),
        Setting::real("z_kp", "altitude k_p", "N/m", 0.0, 1000.0)
            .log()
            .eq("(2.11)"),
        Setting::real("z_kd", "altitude k_d", "N*s/m", 0.0, 1000.0)
            .log()
            .eq("(2.11)"),
        Setting::real("z_ki", "altitude k_i", "N/(m*s)", 0.0, 1000.0)
            .log()
            .eq("(2.11)"),
        Setting::real("xy_kp", "horizontal k_p", "rad/m", 0.0, 10.0).doc("ideal sensors only"),
        Setting::real("xy_kd", "horizontal k_d", "rad*s/m", 0.0, 10.0).doc("ideal sensors only"),
        Setting::real("xy_ki", "horizontal k_i", "rad/(m*s)", 0.0, 10.0).doc("ideal sensors only"),
    ];
}

impl RegularGains {
    /// Pole placement on the linearized model: attitude ω_n = 25 rad/s
    /// (yaw 10 rad/s), ζ = 0.8; altitude ω_n = 5 rad/s, ζ = 0.9;
    /// horizontal ω_n = 1.5 rad/s, ζ = 0.9; small integral actions.
    pub fn for_vehicle(v: &Vehicle, gravity_m_s2: f64) -> RegularGains {
        let j = v.inertia_kg_m2;
        let (wa, wy, za) = (25.0, 10.0, 0.8);
        let wn = [wa, wa, wy];
        let mut att_kp = [0.0; 3];
        let mut att_kd = [0.0; 3];
        let mut att_ki = [0.0; 3];
        for i in 0..3 {
            att_kp[i] = j[i] * wn[i] * wn[i];
            att_kd[i] = 2.0 * za * wn[i] * j[i];
            att_ki[i] = 0.1 * att_kp[i];
        }
        let m = v.mass_kg;
        let (wz, zz) = (5.0, 0.9);
        let (wx, zx) = (1.5, 0.9);
        RegularGains {
            att_kp,
            att_kd,
            att_ki,
            z_kp: m * wz * wz,
            z_kd: 2.0 * zz * wz * m,
            z_ki: 0.5 * m * wz,
            xy_kp: wx * wx / gravity_m_s2,
            xy_kd: 2.0 * zx * wx / gravity_m_s2,
            xy_ki: 0.0,
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// Where the regular controller is asked to hold the vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldTarget {
    pub altitude_m: f64,
    pub horizontal_m: [f64; 2],
    pub yaw_rad: f64,
    /// Collective thrust override (climb phase), N; `None` holds altitude.
    pub thrust_override_n: Option<f64>,
}

/// The six PIDs with their integrator states.
#[derive(Debug, Clone)]
pub struct RegularController {
    g: RegularGains,
    mass: f64,
    gravity: f64,
    max_thrust: f64,
    max_tilt: f64,
    int_att: Vec3,
    int_z: f64,
    int_xy: [f64; 2],
}

impl RegularController {
    pub fn new(g: RegularGains, v: &Vehicle, gravity: f64) -> Self {
        RegularController {
            g,
            mass: v.mass_kg,
            gravity,
            max_thrust: v.max_thrust_n(gravity),
            max_tilt: 0.35,
            int_att: [0.0; 3],
            int_z: 0.0,
            int_xy: [0.0; 2],
        }
    }

    /// Clears the integrators (at each switch back to regular flight).
    pub fn reset(&mut self) {
        self.int_att = [0.0; 3];
        self.int_z = 0.0;
        self.int_xy = [0.0; 2];
    }

    /// (collective thrust N, body torque N·m).
    pub fn update(
        &mut self,
        est: &StateEstimate,
        gyro: Vec3,
        target: &HoldTarget,
        dt: f64,
    ) -> (f64, Vec3) {
        let g = &self.g;
        let mut des = [0.0, 0.0, target.yaw_rad];
        if let Some((pos, vel)) = est.horizontal {
            let ex = target.horizontal_m[0] - pos[0];
            let ey = target.horizontal_m[1] - pos[1];
            self.int_xy[0] = (self.int_xy[0] + ex * dt).clamp(-1.0, 1.0);
            self.int_xy[1] = (self.int_xy[1] + ey * dt).clamp(-1.0, 1.0);
            let ax = g.xy_kp * ex - g.xy_kd * vel[0] + g.xy_ki * self.int_xy[0];
            let ay = g.xy_kp * ey - g.xy_kd * vel[1] + g.xy_ki * self.int_xy[1];
            // Rotate the world-frame demand into the heading frame.
            let (s, c) = target.yaw_rad.sin_cos();
            let (fx, fy) = (c * ax + s * ay, -s * ax + c * ay);
            des[1] = fx.clamp(-self.max_tilt, self.max_tilt);
            des[0] = (-fy).clamp(-self.max_tilt, self.max_tilt);
        }
        let eta = est.q_world_from_body.euler_zyx();
        let mut tau = [0.0; 3];
        for i in 0..3 {
            let mut err = eta[i] - des[i];
            if i == 2 {
                err = wrap_pi(err);
            }
            let lim = if g.att_ki[i] > 0.0 {
                0.2 * g.att_kp[i] / g.att_ki[i]
            } else {
                0.0
            };
            self.int_att[i] = (self.int_att[i] + err * dt).clamp(-lim, lim);
            tau[i] = -g.att_kp[i] * err - g.att_kd[i] * gyro[i] - g.att_ki[i] * self.int_att[i];
        }
        let thrust = match target.thrust_override_n {
            Some(f) => f,
            None => {
                let ez = target.altitude_m - est.altitude_m;
                let lim = if g.z_ki > 0.0 {
                    0.3 * self.mass * self.gravity / g.z_ki
                } else {
                    0.0
                };
                // Conditional integration (anti-windup): only near the target, so
                // the large errors of a DR-2 recovery do not wind it up.
                if ez.abs() < 0.25 {
                    self.int_z = (self.int_z + ez * dt).clamp(-lim, lim);
                }
                g.z_kp * ez - g.z_kd * est.vertical_speed_m_s
                    + g.z_ki * self.int_z
                    + self.mass * self.gravity
            }
        };
        (thrust.clamp(0.0, self.max_thrust), tau)
    }
}

/// `x` wrapped into [−π, π): a branch for the usual |x| < 3π (both angles
/// in [−π, π]), `rem_euclid` (a libm `fmod`) only beyond.
#[inline]
fn wrap_pi(x: f64) -> f64 {
    use std::f64::consts::PI;
    if (-PI..PI).contains(&x) {
        x
    } else if (PI..3.0 * PI).contains(&x) {
        x - 2.0 * PI
    } else if (-3.0 * PI..-PI).contains(&x) {
        x + 2.0 * PI
    } else {
        (x + PI).rem_euclid(2.0 * PI) - PI
    }
}

#[cfg(test)]
mod tests {
    use super::wrap_pi;
    use std::f64::consts::PI;

    #[test]
    fn wrap_pi_agrees_with_rem_euclid_and_lands_in_range() {
        for k in -4000..=4000 {
            let x = k as f64 * 0.0037 * PI;
            let w = wrap_pi(x);
            let reference = (x + PI).rem_euclid(2.0 * PI) - PI;
            assert!((-PI..PI + 1e-12).contains(&w), "{x} → {w}");
            // Same angle (mod 2π) and same representative up to rounding.
            assert!((w - reference).abs() < 1e-12 || (w - reference).abs() > 2.0 * PI - 1e-9);
            assert!(((x - w) / (2.0 * PI) - ((x - w) / (2.0 * PI)).round()).abs() < 1e-9);
        }
    }
}
