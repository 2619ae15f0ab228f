//! The flapping-wing robot's body: the seed's rigid body (6.1)–(6.3) with
//! thrust along b3, plus what the seed's model leaves out and its robots
//! feel (each term a setting that can be switched off):
//!
//! - the wings' inertial reaction, as a pitch couple τ_osc sin(2π f_w t)
//!   whose amplitude scales with the stroke amplitude, i.e. with the thrust
//!   (f_i = k_f v_i): τ_osc = J2 (2π f_w)² θ_osc f / (m g), so that a free
//!   body at hover thrust oscillates in pitch with amplitude θ_osc (the
//!   seed's Fig. 6.7 remark). The reaction's net force is left out: with the
//!   amplitudes of Fig. 6.7 a force at the stroke hinge consistent with the
//!   couple would be several times the robot's weight, and its product with
//!   the pitch oscillation would lift the robot by rectification;
//! - aerodynamic damping: the wings' lumped drag −b_w v_p on the in-plane
//!   velocity v_p of the point r_w above the centre of mass (translational
//!   and roll/pitch damping, after Chirarattananon et al. 2014), and a yaw
//!   damping −c_ψ ω3 (flapping counter-torque);
//! - an optional tether: the weight of the hanging cable and a lateral
//!   spring towards the anchor above which the robot took off;
//! - a constant torque bias (manufacturing mis-trim), zero by default;
//! - the ground: the body stands upright on its legs at n3 = 0 (level, with
//!   its yaw) until the thrust lifts it, rocking with the wings'
//!   oscillation: its pitch rate is the periodic solution −θ ω_w cos ω_w t,
//!   so that it lifts off on that solution rather than from rest, which
//!   would leave it a mean pitch rate of up to θ ω_w.
//!
//! The state is [r (3), ṙ (3), q (4), ω (3)].

use serde::{Deserialize, Serialize};

use super::vehicle::Flapper;
use crate::error::FieldResult;
use crate::math::{Quat, Vec3, cross};
use crate::settings::{Described, Setting, validate};

/// Length of the body state.
pub const BODY_STATE_LEN: usize = 13;

/// The optional tether of the seed's experiments (Fig. 6.8: "the cable
/// tethered to the robot provides the power and control signals").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TetherConfig {
    #[serde(default)]
    pub enabled: bool,
    /// Mass per length of the cable, kg/m.
    #[serde(default = "d_cable")]
    pub mass_per_length_kg_m: f64,
    /// Lateral stiffness towards the anchor, N/m.
    #[serde(default = "d_stiffness")]
    pub lateral_stiffness_n_m: f64,
}

fn d_cable() -> f64 {
    2.0e-5
}
fn d_stiffness() -> f64 {
    5.0e-4
}

impl Default for TetherConfig {
    fn default() -> Self {
        TetherConfig {
            enabled: false,
            mass_per_length_kg_m: d_cable(),
            lateral_stiffness_n_m: d_stiffness(),
        }
    }
}

impl Described for TetherConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::flag("enabled", "tether").doc("the seed's robots fly tethered; off by default"),
        Setting::real(
            "mass_per_length_kg_m",
            "cable mass per length",
            "kg/m",
            0.0,
            1e-2,
        )
        .doc("assumed: four thin wires, 20 mg/m; the hanging length (the altitude) pulls down"),
        Setting::real(
            "lateral_stiffness_n_m",
            "lateral stiffness",
            "N/m",
            0.0,
            1.0,
        )
        .doc("assumed: the cable's pull back towards the anchor, per metre of offset"),
    ];
}

/// The flapping-wing plant's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlapperPlantConfig {
    #[serde(default = "d_gravity")]
    pub gravity_m_s2: f64,
    /// Pitch oscillation amplitude of a free body at the flapping frequency, deg.
    #[serde(default = "d_oscillation")]
    pub body_oscillation_deg: f64,
    /// Wing drag and yaw damping on (the seed's model (6.1)–(6.3) has none).
    #[serde(default = "d_true")]
    pub aero_damping: bool,
    /// Constant body torque (manufacturing mis-trim), N·m.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub torque_bias_nm: Vec3,
    /// Drive limits on (v_i in [0, v_max], the offset in ±v_o,max).
    #[serde(default = "d_true")]
    pub saturate: bool,
    #[serde(default)]
    pub tether: TetherConfig,
}

fn d_gravity() -> f64 {
    9.8
}
fn d_oscillation() -> f64 {
    5.0
}
fn d_true() -> bool {
    true
}

impl Default for FlapperPlantConfig {
    fn default() -> Self {
        FlapperPlantConfig {
            gravity_m_s2: d_gravity(),
            body_oscillation_deg: d_oscillation(),
            aero_damping: true,
            torque_bias_nm: [0.0; 3],
            saturate: true,
            tether: TetherConfig::default(),
        }
    }
}

impl Described for FlapperPlantConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("gravity_m_s2", "gravity g", "m/s^2", 0.0, 30.0).doc("the seed uses 9.8"),
        Setting::real("body_oscillation_deg", "flapping body oscillation", "deg", 0.0, 30.0)
            .doc("pitch amplitude of a free body at the flapping frequency; assumed 5°: half of the ±10° envelope of the seed's Fig. 6.7, which the seed says the flapping 'partially' causes")
            .eq("Fig. 6.7"),
        Setting::flag("aero_damping", "aerodynamic damping")
            .doc("wing drag b_w at r_w above the centre of mass and yaw damping (not in the seed's (6.1)–(6.3))"),
        Setting::axes("torque_bias_nm", "torque bias", "N*m", -1e-5, 1e-5)
            .doc("constant body torque, as a manufacturing mis-trim gives (the seed, Chapter 6.3.1: RoboBee needed open-loop trimming flights); RoboBee cannot counter a yaw bias"),
        Setting::flag("saturate", "drive limits")
            .doc("drive amplitudes in [0, v_max] and the stroke offset in ±v_o,max; off: the unlimited map (6.5)"),
    ];

    fn check_relations(&self) -> FieldResult<()> {
        validate(&self.tether).map_err(|e| e.within("tether"))
    }
}

/// The body with the settings resolved against its vehicle.
#[derive(Debug, Clone)]
pub struct FlapperBody {
    pub mass_kg: f64,
    pub inertia: Vec3,
    inertia_inv: Vec3,
    pub gravity: f64,
    /// ω_w = 2π f_w, rad/s.
    pub flapping_rad_s: f64,
    /// Amplitude of the wings' pitch couple at hover thrust, N·m.
    pub oscillation_torque_nm: f64,
    /// 1 / (m g): the reaction scales with f / (m g), 1/N.
    inv_hover_thrust: f64,
    /// Free-body pitch amplitude at hover thrust, rad.
    pub oscillation_rad: f64,
    pub wing_height_m: f64,
    pub wing_drag: f64,
    pub yaw_damping: f64,
    pub torque_bias_nm: Vec3,
    /// (cable weight per metre, N/m; lateral stiffness, N/m; anchor n1, n2), when tethered.
    pub tether: Option<(f64, f64, [f64; 2])>,
    /// (h, sin ω_w h/2, cos ω_w h/2) of the last step length.
    half_step: std::cell::Cell<(f64, f64, f64)>,
}

/// The inputs held over a physics step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyInput {
    /// Thrust along b3, N.
    pub thrust_n: f64,
    /// Torque in B, N·m.
    pub torque_nm: Vec3,
}

impl FlapperBody {
    /// The body of vehicle `v` under plant settings `p`, tethered above
    /// `anchor` (n1, n2) when the tether is on.
    pub fn new(v: &Flapper, p: &FlapperPlantConfig, anchor: [f64; 2]) -> FlapperBody {
        let w = v.flapping_rad_s();
        let r_w = v.wing_height_m;
        let torque_amp = v.inertia_kg_m2[1] * w * w * p.body_oscillation_deg.to_radians();
        FlapperBody {
            mass_kg: v.mass_kg,
            inertia: v.inertia_kg_m2,
            inertia_inv: v.inertia_kg_m2.map(|j| 1.0 / j),
            gravity: p.gravity_m_s2,
            flapping_rad_s: w,
            oscillation_torque_nm: torque_amp,
            inv_hover_thrust: if v.mass_kg * p.gravity_m_s2 > 0.0 {
                1.0 / (v.mass_kg * p.gravity_m_s2)
            } else {
                0.0
            },
            oscillation_rad: p.body_oscillation_deg.to_radians(),
            wing_height_m: r_w,
            wing_drag: if p.aero_damping {
                v.wing_drag_n_s_per_m
            } else {
                0.0
            },
            yaw_damping: if p.aero_damping {
                v.yaw_damping_nm_s
            } else {
                0.0
            },
            torque_bias_nm: p.torque_bias_nm,
            half_step: std::cell::Cell::new((0.0, 0.0, 1.0)),
            tether: p.tether.enabled.then_some((
                p.tether.mass_per_length_kg_m * p.gravity_m_s2,
                p.tether.lateral_stiffness_n_m,
                anchor,
            )),
        }
    }

    /// The wings' stroke amplitude relative to hover, f / (m g) (1 with no
    /// gravity, where hover needs no thrust).
    #[inline]
    pub fn stroke_scale(&self, thrust_n: f64) -> f64 {
        if self.inv_hover_thrust > 0.0 {
            (thrust_n * self.inv_hover_thrust).max(0.0)
        } else {
            1.0
        }
    }

    /// The wings' pitch couple at time `t_s` with thrust `thrust_n`, N·m.
    #[inline]
    pub fn oscillation(&self, t_s: f64, thrust_n: f64) -> f64 {
        self.couple(thrust_n) * (self.flapping_rad_s * t_s).sin()
    }

    /// Amplitude of the pitch couple at thrust `thrust_n`, N·m.
    #[inline]
    fn couple(&self, thrust_n: f64) -> f64 {
        self.oscillation_torque_nm * self.stroke_scale(thrust_n)
    }

    /// ẋ at time `t_s` for inputs `u`.
    pub fn derivative(
        &self,
        t_s: f64,
        x: &[f64; BODY_STATE_LEN],
        u: &BodyInput,
        d: &mut [f64; BODY_STATE_LEN],
    ) {
        self.derivative_at_phase(self.oscillation(t_s, u.thrust_n), x, u, d);
    }

    /// ẋ with the pitch couple's value `tau_osc` (N·m) given.
    #[inline(always)]
    fn derivative_at_phase(
        &self,
        tau_osc: f64,
        x: &[f64; BODY_STATE_LEN],
        u: &BodyInput,
        d: &mut [f64; BODY_STATE_LEN],
    ) {
        let q = Quat([x[6], x[7], x[8], x[9]]);
        let vel = [x[3], x[4], x[5]];
        let w = [x[10], x[11], x[12]];
        let mut force_b = [0.0, 0.0, u.thrust_n];
        let b = self.torque_bias_nm;
        let mut torque = [
            u.torque_nm[0] + b[0],
            u.torque_nm[1] + tau_osc + b[1],
            u.torque_nm[2] + b[2],
        ];
        // One rotation matrix for both directions (R: body to world).
        let r = q.to_matrix();
        if self.wing_drag > 0.0 {
            // Wing drag on the in-plane velocity of the point p = r_w b3 above
            // the CoM: v_p = Rᵀ ṙ + ω × p, F = −b_w [v_p1, v_p2, 0], moment p × F.
            let h = self.wing_height_m;
            let v_b1 = r[0][0] * vel[0] + r[1][0] * vel[1] + r[2][0] * vel[2];
            let v_b2 = r[0][1] * vel[0] + r[1][1] * vel[1] + r[2][1] * vel[2];
            let d1 = -self.wing_drag * (v_b1 + w[1] * h);
            let d2 = -self.wing_drag * (v_b2 - w[0] * h);
            force_b[0] += d1;
            force_b[1] += d2;
            torque[0] -= h * d2;
            torque[1] += h * d1;
        }
        torque[2] -= self.yaw_damping * w[2];
        let mut f_world = crate::math::mat_vec(&r, force_b);
        if let Some((weight_per_m, k, anchor)) = self.tether {
            f_world[0] -= k * (x[0] - anchor[0]);
            f_world[1] -= k * (x[1] - anchor[1]);
            f_world[2] -= weight_per_m * x[2].max(0.0);
        }
        let inv_m = 1.0 / self.mass_kg;
        d[0] = vel[0];
        d[1] = vel[1];
        d[2] = vel[2];
        // (6.1) m r̈ = −m g n3 + f b3 (+ the terms above)
        d[3] = f_world[0] * inv_m;
        d[4] = f_world[1] * inv_m;
        d[5] = f_world[2] * inv_m - self.gravity;
        // (6.2)
        d[6..10].copy_from_slice(&q.derivative(w));
        // (6.3) J ω̇ = −ω × Jω + τ
        let jw = [
            self.inertia[0] * w[0],
            self.inertia[1] * w[1],
            self.inertia[2] * w[2],
        ];
        let c = cross(w, jw);
        for i in 0..3 {
            d[10 + i] = (torque[i] - c[i]) * self.inertia_inv[i];
        }
    }

    /// One RK4 step of `h` from time `t_s` with `u` held; the quaternion is
    /// renormalised. Returns the new state.
    pub fn step(
        &self,
        t_s: f64,
        h: f64,
        x: &[f64; BODY_STATE_LEN],
        u: &BodyInput,
    ) -> [f64; BODY_STATE_LEN] {
        self.step_at_phase(h, (self.flapping_rad_s * t_s).sin_cos(), x, u)
    }

    /// [`FlapperBody::step`] with (sin ω_w t, cos ω_w t) given: the
    /// couple's sine at the stages t + h/2 and t + h follows by the
    /// angle-sum formula, with sin and cos of ω_w h/2 computed once per step
    /// length.
    pub fn step_at_phase(
        &self,
        h: f64,
        (s0, c0): (f64, f64),
        x: &[f64; BODY_STATE_LEN],
        u: &BodyInput,
    ) -> [f64; BODY_STATE_LEN] {
        let mut k1 = [0.0; BODY_STATE_LEN];
        let mut k2 = [0.0; BODY_STATE_LEN];
        let mut k3 = [0.0; BODY_STATE_LEN];
        let mut k4 = [0.0; BODY_STATE_LEN];
        let mut s = [0.0; BODY_STATE_LEN];
        let a = self.couple(u.thrust_n);
        let (sh, ch) = match self.half_step.get() {
            (last, s, c) if last == h => (s, c),
            _ => {
                let (s, c) = (0.5 * self.flapping_rad_s * h).sin_cos();
                self.half_step.set((h, s, c));
                (s, c)
            }
        };
        let s_half = s0 * ch + c0 * sh;
        let s_full = s0 * (ch * ch - sh * sh) + c0 * (2.0 * sh * ch);
        self.derivative_at_phase(a * s0, x, u, &mut k1);
        for i in 0..BODY_STATE_LEN {
            s[i] = x[i] + 0.5 * h * k1[i];
        }
        self.derivative_at_phase(a * s_half, &s, u, &mut k2);
        for i in 0..BODY_STATE_LEN {
            s[i] = x[i] + 0.5 * h * k2[i];
        }
        self.derivative_at_phase(a * s_half, &s, u, &mut k3);
        for i in 0..BODY_STATE_LEN {
            s[i] = x[i] + h * k3[i];
        }
        self.derivative_at_phase(a * s_full, &s, u, &mut k4);
        let mut out = [0.0; BODY_STATE_LEN];
        for i in 0..BODY_STATE_LEN {
            out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let q = Quat([out[6], out[7], out[8], out[9]]).normalized();
        out[6..10].copy_from_slice(&q.0);
        out
    }
}

impl FlapperBody {
    /// Pitch rate of a free body's periodic oscillation at `t_s` with thrust
    /// `thrust_n`: −θ ω_w cos(ω_w t) scaled with the stroke, rad/s.
    pub fn rocking_rate(&self, t_s: f64, thrust_n: f64) -> f64 {
        -self.oscillation_rad
            * self.flapping_rad_s
            * (self.flapping_rad_s * t_s).cos()
            * self.stroke_scale(thrust_n)
    }
}

/// The ground at n3 = 0: a body at or below it that is not climbing stands
/// on it (position on the plane, no velocity, upright with its yaw, ω =
/// [0, `rocking_rad_s`, 0]: the wings' rocking,
/// [`FlapperBody::rocking_rate`]). Returns the downward speed at contact
/// when this step touched down, m/s.
pub fn ground_contact(
    x: &mut [f64; BODY_STATE_LEN],
    was_airborne: bool,
    rocking_rad_s: f64,
) -> Option<f64> {
    if x[2] > 0.0 || x[5] > 0.0 {
        return None;
    }
    let speed = -x[5];
    x[2] = 0.0;
    for v in &mut x[3..6] {
        *v = 0.0;
    }
    let yaw = Quat([x[6], x[7], x[8], x[9]]).euler_zyx()[2];
    let (s, c) = (0.5 * yaw).sin_cos();
    x[6..10].copy_from_slice(&[c, 0.0, 0.0, s]);
    x[10] = 0.0;
    x[11] = rocking_rad_s;
    x[12] = 0.0;
    was_airborne.then_some(speed)
}

#[cfg(test)]
mod tests {
    use super::super::vehicle::flapper;
    use super::*;

    fn at_rest(alt: f64) -> [f64; BODY_STATE_LEN] {
        let mut x = [0.0; BODY_STATE_LEN];
        x[2] = alt;
        x[6] = 1.0;
        x
    }

    #[test]
    fn hover_trim_holds_with_sigma_f_equal_to_m_g() {
        let v = flapper("beeplus").unwrap();
        let p = FlapperPlantConfig {
            body_oscillation_deg: 0.0,
            ..Default::default()
        };
        let b = FlapperBody::new(&v, &p, [0.0; 2]);
        let u = BodyInput {
            thrust_n: v.mass_kg * p.gravity_m_s2,
            torque_nm: [0.0; 3],
        };
        let mut x = at_rest(0.1);
        for k in 0..4000 {
            x = b.step(k as f64 * 2.5e-4, 2.5e-4, &x, &u);
        }
        assert!((x[2] - 0.1).abs() < 1e-12, "{}", x[2]);
        assert!(x[3..6].iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn free_body_oscillates_with_the_set_amplitude() {
        // No gravity, no damping: J2 θ̈ = J2 ω² θ_osc sin(ω t) has the
        // periodic solution θ = −θ_osc sin ω t, θ̇ = −θ_osc ω cos ω t; start
        // on it and the pitch amplitude is θ_osc.
        let v = flapper("robobee").unwrap();
        let p = FlapperPlantConfig {
            gravity_m_s2: 0.0,
            aero_damping: false,
            body_oscillation_deg: 5.0,
            ..Default::default()
        };
        let b = FlapperBody::new(&v, &p, [0.0; 2]);
        let w = v.flapping_rad_s();
        let amp = 5f64.to_radians();
        assert!(
            (b.rocking_rate(0.0, 0.0) + amp * w).abs() < 1e-12,
            "full stroke at g = 0"
        );
        let mut x = at_rest(1.0);
        x[11] = b.rocking_rate(0.0, 0.0);
        let h = 1.0 / (40.0 * v.flapping_frequency_hz);
        let mut peak: f64 = 0.0;
        let mut t = 0.0;
        for _ in 0..400 {
            x = b.step(t, h, &x, &BodyInput::default());
            t += h;
            let pitch = Quat([x[6], x[7], x[8], x[9]]).euler_zyx()[1];
            peak = peak.max(pitch.abs());
        }
        assert!((peak - amp).abs() < 0.03 * amp, "peak {peak} vs {amp}");
    }

    #[test]
    fn yaw_rate_decays_as_the_closed_form() {
        // J3 ω̇3 = b − c ω3: ω3(t) = b/c + (ω0 − b/c) e^{−c t / J3}.
        let v = flapper("robobee").unwrap();
        let bias = 2.0e-10;
        let p = FlapperPlantConfig {
            gravity_m_s2: 0.0,
            body_oscillation_deg: 0.0,
            torque_bias_nm: [0.0, 0.0, bias],
            ..Default::default()
        };
        let b = FlapperBody::new(&v, &p, [0.0; 2]);
        let mut x = at_rest(1.0);
        x[12] = 3.0;
        let h = 2.5e-4;
        for k in 0..800 {
            x = b.step(k as f64 * h, h, &x, &BodyInput::default());
        }
        let (c, j3) = (v.yaw_damping_nm_s, v.inertia_kg_m2[2]);
        let t = 800.0 * h;
        let expect = bias / c + (3.0 - bias / c) * (-c * t / j3).exp();
        assert!(
            (x[12] - expect).abs() < 1e-6 * expect.abs(),
            "{} {expect}",
            x[12]
        );
    }

    #[test]
    fn ground_holds_a_resting_body_and_reports_touchdown() {
        let mut x = at_rest(-0.001);
        x[5] = -0.4;
        assert_eq!(ground_contact(&mut x, true, 0.5), Some(0.4));
        assert_eq!(x[2], 0.0);
        assert_eq!(&x[10..13], &[0.0, 0.5, 0.0]);
        assert_eq!(ground_contact(&mut x, false, 0.0), None);
        let mut up = at_rest(0.0);
        up[5] = 0.1;
        assert_eq!(ground_contact(&mut up, false, 0.0), None);
    }
}
