//! The seed's flapping-wing controllers (Chapter 6.2):
//!
//! - attitude (6.7)–(6.8): q_e = q_d⁻¹ ⊗ q = [m_e, n_eᵀ]ᵀ,
//!   τ = −K1 sgn(m_e) n_e − K2 (ω − ω_d) + τ_d;
//! - position (6.9)–(6.13): f_d = −K_p(r − r_d) − K_d(ṙ − ṙ_d) −
//!   K_i∫(r − r_d) + m g n3 + m r̈_d, f = f_dᵀ b3, i3 = f_d/|f_d|,
//!   i1 = (i_d × i3)/|i_d × i3| with i_d = [−sin ψ_d, cos ψ_d, 0]ᵀ, i2 = i3 × i1, q_d from [i1 i2 i3];
//! - altitude only (6.15)–(6.16): q_d = [cos(ψ/2), 0, 0, sin(ψ/2)]ᵀ with the
//!   measured yaw ψ, f = −k_p(r3 − r_d3) − k_d ṙ3 − k_i∫(r3 − r_d3) + m g.
//!
//! While holding a point the seed gives no desired-attitude dynamics for
//! q_d from (6.11)–(6.13): ω_d = 0 and τ_d = 0 there (a regulation setting).
//! During a flip the desired attitude follows (6.6) with the speed profile's
//! ω_d, and τ_d = J ω̇_d + ω_d × J ω_d.
//!
//! The integrators run only while the estimated altitude is above
//! [`AIRBORNE_ALTITUDE_M`] (a robot on the ground cannot reduce its error;
//! the seed does not say how its integrators start).

use serde::{Deserialize, Serialize};

use super::mocap::PoseEstimate;
use super::vehicle::Flapper;
use crate::error::FieldResult;
use crate::math::{Quat, Vec3, cross, dot, hadamard, norm, scale, sub};
use crate::settings::{Choice, Described, Setting, validate};

/// Above this estimated altitude the integrators run, m.
pub const AIRBORNE_ALTITUDE_M: f64 = 0.005;

/// How the desired yaw ψ_d is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum YawMode {
    /// ψ_d = ψ, the measured yaw (the seed's experiments: no yaw feedback).
    Measured,
    /// ψ_d = the plan's yaw (0 rad by default).
    Hold,
}

/// Gains of the attitude law (6.8) shared by both controllers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PositionGains {
    /// K1 of (6.8), N·m (per axis).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1_nm: Vec3,
    /// K2 of (6.8), N·m·s/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2_nm_s: Vec3,
    /// K_p of (6.9), N/m.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub kp_n_m: Vec3,
    /// K_d of (6.9), N·s/m.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub kd_n_s_m: Vec3,
    /// K_i of (6.9), N/(m·s).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub ki_n_m_s: Vec3,
    #[serde(default = "d_yaw")]
    pub yaw: YawMode,
}

/// Gains of the altitude-and-attitude controller (6.15)–(6.16) with (6.8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AltitudeGains {
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1_nm: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2_nm_s: Vec3,
    /// k_p of (6.16), N/m.
    pub kp_n_m: f64,
    /// k_d of (6.16), N·s/m.
    pub kd_n_s_m: f64,
    /// k_i of (6.16), N/(m·s).
    pub ki_n_m_s: f64,
}

fn d_yaw() -> YawMode {
    YawMode::Measured
}

const YAW_CHOICES: &[Choice] = &[
    Choice {
        value: "measured",
        label: "ψ_d = ψ (no yaw feedback)",
        doc: "the seed's experiments: the desired yaw is the measured one",
    },
    Choice {
        value: "hold",
        label: "hold the plan's yaw",
        doc: "yaw feedback to the plan's ψ_d (needs yaw authority; RoboBee has none)",
    },
];

/// Attitude gains are per unit of the axis' inertia in the catalogue's
/// ranges: the robots' J is about 1e-9 kg·m².
const ATTITUDE_SETTINGS: [Setting; 2] = [
    Setting::axes("k1_nm", "K1 (attitude)", "N*m", 0.0, 1e-3)
        .exclusive_min()
        .log()
        .doc("attitude stiffness on sgn(m_e) n_e = sin(θ_e/2) a_e")
        .eq("(6.8)"),
    Setting::axes("k2_nm_s", "K2 (rate)", "N*m*s/rad", 0.0, 1e-4)
        .log()
        .doc("damping on ω − ω_d, with ω from the filter (6.14)")
        .eq("(6.8)"),
];

impl Described for PositionGains {
    const SETTINGS: &'static [Setting] = &[
        ATTITUDE_SETTINGS[0],
        ATTITUDE_SETTINGS[1],
        Setting::axes("kp_n_m", "K_p (position)", "N/m", 0.0, 1.0)
            .log()
            .eq("(6.9)"),
        Setting::axes("kd_n_s_m", "K_d (velocity)", "N*s/m", 0.0, 1.0)
            .log()
            .eq("(6.9)"),
        Setting::axes("ki_n_m_s", "K_i (integral)", "N/(m*s)", 0.0, 1.0)
            .log()
            .eq("(6.9)"),
        Setting::choice("yaw", "desired yaw ψ_d", YAW_CHOICES).eq("(6.12)"),
    ];
}

impl Described for AltitudeGains {
    const SETTINGS: &'static [Setting] = &[
        ATTITUDE_SETTINGS[0],
        ATTITUDE_SETTINGS[1],
        Setting::real("kp_n_m", "k_p (altitude)", "N/m", 0.0, 1.0)
            .log()
            .eq("(6.16)"),
        Setting::real("kd_n_s_m", "k_d (climb rate)", "N*s/m", 0.0, 1.0)
            .log()
            .eq("(6.16)"),
        Setting::real("ki_n_m_s", "k_i (integral)", "N/(m*s)", 0.0, 1.0)
            .log()
            .eq("(6.16)"),
    ];
}

/// Tuned closed-loop design, in units of each robot's J and m (so both
/// robots get the same poles): attitude ω_n = 50 rad/s, ζ = 0.6 on the
/// small-angle model τ ≈ −(K1/2) θ − K2 ω (K1 = 2ω_n² J, K2 = 2ζω_n J);
/// position ω_n = 12 rad/s, ζ = 0.6 (K_p = ω_n² m, K_d = 2ζω_n m), no
/// integral. Picked by `flapping-tune` (tools/src/bin/flapping-tune.rs;
/// docs/flapping.md, "Tuning"): the grid point with the least summed
/// position RMS over the shipped presets that fly these defaults (both
/// position holds and the flip attempt, which must recover) at 4 and 6 ms
/// of motion-capture latency.
pub const TUNED_ATTITUDE_K1_PER_J: f64 = 5000.0;
pub const TUNED_ATTITUDE_K2_PER_J: f64 = 60.0;
pub const TUNED_POSITION_KP_PER_M: f64 = 144.0;
pub const TUNED_POSITION_KD_PER_M: f64 = 14.4;
pub const TUNED_POSITION_KI_PER_M: f64 = 0.0;

impl PositionGains {
    /// The catalogue default for a robot (module constants × J and m).
    pub fn default_for(v: &Flapper) -> PositionGains {
        let j = v.inertia_kg_m2;
        let m = v.mass_kg;
        PositionGains {
            k1_nm: j.map(|x| TUNED_ATTITUDE_K1_PER_J * x),
            k2_nm_s: j.map(|x| TUNED_ATTITUDE_K2_PER_J * x),
            kp_n_m: [TUNED_POSITION_KP_PER_M * m; 3],
            kd_n_s_m: [TUNED_POSITION_KD_PER_M * m; 3],
            ki_n_m_s: [TUNED_POSITION_KI_PER_M * m; 3],
            yaw: YawMode::Measured,
        }
    }
}

impl AltitudeGains {
    /// The catalogue default: the position design's n3 gains and attitude gains.
    pub fn default_for(v: &Flapper) -> AltitudeGains {
        let p = PositionGains::default_for(v);
        AltitudeGains {
            k1_nm: p.k1_nm,
            k2_nm_s: p.k2_nm_s,
            kp_n_m: p.kp_n_m[2],
            kd_n_s_m: p.kd_n_s_m[2],
            ki_n_m_s: p.ki_n_m_s[2],
        }
    }
}

/// A flapping-wing controller as written in a configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FlapperControllerConfig {
    /// Attitude (6.8) and position (6.9)–(6.13).
    Position(PositionGains),
    /// Attitude (6.8) with q_d level (6.15) and altitude (6.16).
    Altitude(AltitudeGains),
}

impl FlapperControllerConfig {
    pub fn kind(&self) -> &'static str {
        match self {
            FlapperControllerConfig::Position(_) => "position",
            FlapperControllerConfig::Altitude(_) => "altitude",
        }
    }

    /// Every kind with its defaults for `v`.
    pub fn defaults_for(v: &Flapper) -> Vec<FlapperControllerConfig> {
        vec![
            FlapperControllerConfig::Position(PositionGains::default_for(v)),
            FlapperControllerConfig::Altitude(AltitudeGains::default_for(v)),
        ]
    }

    pub fn validate(&self) -> FieldResult<()> {
        match self {
            FlapperControllerConfig::Position(g) => validate(g),
            FlapperControllerConfig::Altitude(g) => validate(g),
        }
    }
}

/// What the flight plan asks of the controller at one control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Hold or track a point: r_d, ṙ_d, r̈_d in N, and the plan's yaw.
    Track {
        pos_m: Vec3,
        vel_m_s: Vec3,
        acc_m_s2: Vec3,
        yaw_rad: f64,
    },
    /// Follow a desired attitude with a set thrust (climb and flip).
    Attitude {
        q_d: Quat,
        /// ω_d in B (the desired frame's rate with the same components), rad/s.
        omega_d: Vec3,
        omega_d_dot: Vec3,
        thrust_n: f64,
    },
    /// Wings stopped (on the ground before take-off or after landing).
    Idle,
}

/// The controller's output and what it aimed for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlOutput {
    /// [f, τ1, τ2, τ3]: N and N·m.
    pub wrench: [f64; 4],
    /// The desired attitude it used.
    pub q_d: Quat,
}

/// A flapping-wing controller with its integrator state.
#[derive(Debug, Clone)]
pub struct FlapperController {
    cfg: FlapperControllerConfig,
    mass_kg: f64,
    inertia: Vec3,
    gravity: f64,
    integral: Vec3,
}

/// (6.8): τ = −K1 sgn(m_e) n_e − K2 (ω − ω_d) + τ_d with q_e = q_d⁻¹ ⊗ q (6.7).
pub fn attitude_torque(
    k1: Vec3,
    k2: Vec3,
    q: Quat,
    q_d: Quat,
    omega: Vec3,
    omega_d: Vec3,
    tau_d: Vec3,
) -> Vec3 {
    let e = q_d.conj().hamilton(q);
    let s = if e.0[0] < 0.0 { -1.0 } else { 1.0 };
    let n_e = [e.0[1], e.0[2], e.0[3]];
    let w_e = sub(omega, omega_d);
    [
        -k1[0] * s * n_e[0] - k2[0] * w_e[0] + tau_d[0],
        -k1[1] * s * n_e[1] - k2[1] * w_e[1] + tau_d[1],
        -k1[2] * s * n_e[2] - k2[2] * w_e[2] + tau_d[2],
    ]
}

/// (6.11)–(6.13): the desired attitude whose b3 is along `f_d` with yaw ψ_d.
/// `None` when f_d is zero or vertical-degenerate with i_d.
pub fn desired_attitude(f_d: Vec3, yaw_d_rad: f64) -> Option<Quat> {
    let (s, c) = yaw_d_rad.sin_cos();
    desired_attitude_heading(f_d, (c, s))
}

/// [`desired_attitude`] with (cos ψ_d, sin ψ_d) given.
pub fn desired_attitude_heading(f_d: Vec3, (cos_d, sin_d): (f64, f64)) -> Option<Quat> {
    let n = norm(f_d);
    if n.is_nan() || n <= 0.0 {
        return None;
    }
    let i3 = scale(f_d, 1.0 / n);
    let i_d = [-sin_d, cos_d, 0.0];
    let c = cross(i_d, i3);
    let nc = norm(c);
    if nc < 1e-9 {
        return None;
    }
    let i1 = scale(c, 1.0 / nc);
    let i2 = cross(i3, i1);
    // S_d = [i1 i2 i3]: columns are the desired body axes in N.
    let m = [
        [i1[0], i2[0], i3[0]],
        [i1[1], i2[1], i3[1]],
        [i1[2], i2[2], i3[2]],
    ];
    Some(Quat::from_matrix(&m))
}

impl FlapperController {
    pub fn new(cfg: &FlapperControllerConfig, v: &Flapper, gravity_m_s2: f64) -> Self {
        FlapperController {
            cfg: cfg.clone(),
            mass_kg: v.mass_kg,
            inertia: v.inertia_kg_m2,
            gravity: gravity_m_s2,
            integral: [0.0; 3],
        }
    }

    /// The integral of the position error, m·s.
    pub fn integral(&self) -> Vec3 {
        self.integral
    }

    /// One control tick of `dt_s` on estimate `est` for command `cmd`.
    pub fn update(&mut self, est: &PoseEstimate, cmd: &Command, dt_s: f64) -> ControlOutput {
        match *cmd {
            Command::Idle => ControlOutput {
                wrench: [0.0; 4],
                q_d: est.q,
            },
            Command::Attitude {
                q_d,
                omega_d,
                omega_d_dot,
                thrust_n,
            } => {
                let (k1, k2) = self.attitude_gains();
                // τ_d = J ω̇_d + ω_d × J ω_d (the reference dynamics of (6.6)).
                let jw = hadamard(self.inertia, omega_d);
                let tau_d =
                    crate::math::add(hadamard(self.inertia, omega_d_dot), cross(omega_d, jw));
                let tau = attitude_torque(k1, k2, est.q, q_d, est.omega_rad_s, omega_d, tau_d);
                ControlOutput {
                    wrench: [thrust_n, tau[0], tau[1], tau[2]],
                    q_d,
                }
            }
            Command::Track {
                pos_m,
                vel_m_s,
                acc_m_s2,
                yaw_rad,
            } => {
                let e = sub(est.pos_m, pos_m);
                let airborne = est.pos_m[2] > AIRBORNE_ALTITUDE_M;
                let mg = self.mass_kg * self.gravity;
                let b3 = est.q.b3_world();
                let (f, q_d) = match &self.cfg {
                    FlapperControllerConfig::Position(g) => {
                        if airborne {
                            for i in 0..3 {
                                self.integral[i] += e[i] * dt_s;
                            }
                        }
                        let ev = sub(est.vel_m_s, vel_m_s);
                        let mut f_d = [0.0; 3];
                        for i in 0..3 {
                            // (6.9)
                            f_d[i] = -g.kp_n_m[i] * e[i]
                                - g.kd_n_s_m[i] * ev[i]
                                - g.ki_n_m_s[i] * self.integral[i]
                                + self.mass_kg * acc_m_s2[i];
                        }
                        f_d[2] += mg;
                        let heading = match g.yaw {
                            YawMode::Measured => est.q.heading(),
                            YawMode::Hold => {
                                let (s, c) = yaw_rad.sin_cos();
                                (c, s)
                            }
                        };
                        // (6.10) f = f_dᵀ b3; (6.11)–(6.13) q_d.
                        let q_d = desired_attitude_heading(f_d, heading)
                            .unwrap_or_else(|| level_heading(heading));
                        (dot(f_d, b3), q_d)
                    }
                    FlapperControllerConfig::Altitude(g) => {
                        if airborne {
                            self.integral[2] += e[2] * dt_s;
                        }
                        // (6.16)
                        let f = -g.kp_n_m * e[2]
                            - g.kd_n_s_m * est.vel_m_s[2]
                            - g.ki_n_m_s * self.integral[2]
                            + mg;
                        // (6.15) with the measured yaw.
                        (f, level_heading(est.q.heading()))
                    }
                };
                let (k1, k2) = self.attitude_gains();
                let tau = attitude_torque(k1, k2, est.q, q_d, est.omega_rad_s, [0.0; 3], [0.0; 3]);
                ControlOutput {
                    wrench: [f, tau[0], tau[1], tau[2]],
                    q_d,
                }
            }
        }
    }

    fn attitude_gains(&self) -> (Vec3, Vec3) {
        match &self.cfg {
            FlapperControllerConfig::Position(g) => (g.k1_nm, g.k2_nm_s),
            FlapperControllerConfig::Altitude(g) => (g.k1_nm, g.k2_nm_s),
        }
    }
}

/// (6.15): the level attitude with yaw ψ.
pub fn level(yaw_rad: f64) -> Quat {
    Quat([(0.5 * yaw_rad).cos(), 0.0, 0.0, (0.5 * yaw_rad).sin()])
}

/// (6.15) from (cos ψ, sin ψ), ψ in (−π, π]: the half-angle formulas.
pub fn level_heading((c, s): (f64, f64)) -> Quat {
    let half_cos = (0.5 * (1.0 + c)).max(0.0).sqrt();
    let half_sin = (0.5 * (1.0 - c)).max(0.0).sqrt();
    Quat([
        half_cos,
        0.0,
        0.0,
        if s < 0.0 { -half_sin } else { half_sin },
    ])
}

#[cfg(test)]
mod tests {
    use super::super::vehicle::flapper;
    use super::*;

    #[test]
    fn desired_attitude_points_b3_along_f_d_with_the_yaw() {
        let f = [0.2, -0.1, 1.0];
        let q = desired_attitude(f, 0.7).unwrap();
        let b3 = q.b3_world();
        let n = norm(f);
        for i in 0..3 {
            assert!((b3[i] - f[i] / n).abs() < 1e-12);
        }
        // b1 is perpendicular to i_d (6.12), so b2 lies in the plane of i_d and i3.
        let b1 = q.rotate([1.0, 0.0, 0.0]);
        let i_d = [-(0.7f64).sin(), 0.7f64.cos(), 0.0];
        assert!(dot(b1, i_d).abs() < 1e-12);
        // Vertical f_d: the level attitude with that yaw (6.15).
        let lv = desired_attitude([0.0, 0.0, 2.0], 0.7).unwrap();
        let want = level(0.7);
        for i in 0..4 {
            assert!((lv.0[i] - want.0[i]).abs() < 1e-12);
        }
        // The heading forms agree with the angle forms, all round.
        for k in -7..=8 {
            let yaw = k as f64 * std::f64::consts::PI / 8.0;
            let q = Quat::from_euler_zyx([0.2, -0.3, yaw]);
            let (c, s) = q.heading();
            let y = q.yaw_zyx();
            assert!((c - y.cos()).abs() < 1e-12 && (s - y.sin()).abs() < 1e-12);
            let (a, b) = (level(y), level_heading((c, s)));
            let same = (0..4).all(|i| (a.0[i] - b.0[i]).abs() < 1e-9);
            let opposite = (0..4).all(|i| (a.0[i] + b.0[i]).abs() < 1e-9);
            assert!(same || opposite, "{yaw}: {a:?} {b:?}");
        }
    }

    #[test]
    fn attitude_law_is_sign_invariant_and_restoring() {
        let k = [1e-6; 3];
        let q = Quat::from_axis_angle([1.0, 0.0, 0.0], 0.3);
        let a = attitude_torque(k, k, q, Quat::IDENTITY, [0.0; 3], [0.0; 3], [0.0; 3]);
        let b = attitude_torque(
            k,
            k,
            Quat(q.0.map(|x| -x)),
            Quat::IDENTITY,
            [0.0; 3],
            [0.0; 3],
            [0.0; 3],
        );
        assert!(a[0] < 0.0, "restoring about b1");
        // sgn(m_e) n_e = sin(θ_e/2) a_e whichever sign q has.
        assert!((a[0] + k[0] * 0.15f64.sin()).abs() < 1e-18);
        assert_eq!(a, b);
    }

    #[test]
    fn position_law_gives_m_g_at_the_point() {
        let v = flapper("beeplus").unwrap();
        let cfg = FlapperControllerConfig::Position(PositionGains::default_for(&v));
        let mut c = FlapperController::new(&cfg, &v, 9.8);
        let est = PoseEstimate {
            pos_m: [0.0, 0.0, 0.1],
            vel_m_s: [0.0; 3],
            q: Quat::IDENTITY,
            omega_rad_s: [0.0; 3],
        };
        let cmd = Command::Track {
            pos_m: [0.0, 0.0, 0.1],
            vel_m_s: [0.0; 3],
            acc_m_s2: [0.0; 3],
            yaw_rad: 0.0,
        };
        let out = c.update(&est, &cmd, 5e-4);
        assert!((out.wrench[0] - v.mass_kg * 9.8).abs() < 1e-15);
        assert!(out.wrench[1..].iter().all(|t| t.abs() < 1e-18));
        // A point ahead in +n1 tilts q_d's b3 towards +n1: a positive
        // rotation about b2, so τ2 > 0.
        let ahead = Command::Track {
            pos_m: [0.05, 0.0, 0.1],
            vel_m_s: [0.0; 3],
            acc_m_s2: [0.0; 3],
            yaw_rad: 0.0,
        };
        let out = c.update(&est, &ahead, 5e-4);
        assert!(out.q_d.b3_world()[0] > 0.0);
        assert!(out.wrench[2] > 0.0, "{:?}", out.wrench);
    }
}
