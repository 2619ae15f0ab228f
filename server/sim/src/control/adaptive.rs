//! Nonlinear adaptive controller without torque measurement (4.31)–(4.46).
//!
//! Per axis i the actuator is the Chapter-4 LTV lag (4.4)–(4.6),
//! τ̇ = −a τ + b u, a = θ1 + θ2 ω_d + θ3 ω̇_d, b = θ4 + θ5 ω_d + θ6 ω̇_d.
//!
//! * Filtered true torque (4.34): τ_f = η/(s+η)[J ω̇ + c],
//!   c = (ω × Jω)_i, realised as τ_f = η J (s/(s+η))[ω] + η/(s+η)[c].
//! * Parametric model (4.35)–(4.36): z = s/(s+η)[τ_f] = θᵀζ,
//!   ζ = η/(s+η)²[w], w = [−τ, −ω_d τ, −ω̇_d τ, u, ω_d u, ω̇_d u].
//! * The τ entries are computable (4.37)–(4.40): η/(s+η)²[τ] = 1/(s+η)[τ_f],
//!   and by the swapping lemma, for W = η/(s+η) = C(sI−A)⁻¹B,
//!   W[ω_d τ] = ω_d W[τ] − W_c[W_b[τ] ω̇_d] = ω_d τ_f − 1/(s+η)[ω̇_d τ_f],
//!   so η/(s+η)²[ω_d τ] = 1/(s+η)[ω_d τ_f − 1/(s+η)[ω̇_d τ_f]]
//!   (and the same with ω̇_d, ω̈_d for the third entry).
//! * Normalised estimation error ε = (z − θ̂ᵀζ)/m_s², m_s² = 1 + α ζᵀζ (4.41);
//!   modified least squares with forgetting β and covariance bound R0 (4.42);
//!   projection onto the box [θ_min, θ_max] and â ≥ a_min, b̂ ≥ b_min (4.43)–(4.45).
//! * Torque model (4.46): τ̂̇ = −â τ̂ + b̂ u; certainty-equivalent (4.28) with τ̂.
//!
//! Torques are worked in units of τ_s = J_ii · `torque_scale` and the ω_d,
//! ω̇_d columns are divided by ω_s = 30 rad/s and ω̇_s = 1000 rad/s², so that
//! the estimator's numbers are O(1); θ̂ is reported in the units of (4.5)–(4.6).
//!
//! # Discretisation (500 Hz)
//! Every first-order filter 1/(s+η) or η/(s+η) is advanced from the previous
//! sample to the current one by its exact solution for an input equal to the
//! trapezoidal average of the two samples (the held command u enters as
//! held); the least squares with [`super::Rls`] (exact information update,
//! then forgetting).

use serde::{Deserialize, Serialize};

use super::parameter_estimation::{Axes, Rls, advance_v, backstep_terms};
use super::shared_settings::{
    A_MIN, AXES, B_MIN, K1, K2, K3, LAMBDA, Q2_INV, THETA_A_MAX, THETA_A_MIN, THETA_B_MAX,
    THETA_B_MIN, TORQUE_SCALE, check_estimates_in_boxes,
};
use super::{ControlInput, Controller, LinearController};
use crate::error::FieldResult;
use crate::math::{Vec3, cross, hadamard, sub};
use crate::settings::{Described, Setting, validate};

/// ω_d column scale, rad/s.
const OMEGA_S: f64 = 30.0;
/// ω̇_d column scale, rad/s².
const OMEGA_DOT_S: f64 = 1000.0;
const COL: [f64; 6] = [1.0, OMEGA_S, OMEGA_DOT_S, 1.0, OMEGA_S, OMEGA_DOT_S];

/// Gains of (4.28) and the estimator (4.41)–(4.45).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct AdaptiveGains {
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2: Vec3,
    pub lambda_per_s: f64,
    /// Q2⁻¹, N·m/rad (> 0).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub q2_inv: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k3: Vec3,
    /// η, 1/s: pole of the torque filters (4.34)–(4.36).
    pub eta: f64,
    /// α of m_s² = 1 + α ζᵀζ.
    pub alpha: f64,
    /// Forgetting β, 1/s.
    pub beta: f64,
    /// Covariance bound R0 on tr P.
    pub r0: f64,
    /// Initial P = p0 I (scaled parameters).
    pub p0: f64,
    pub a_initial: f64,
    pub b_initial: f64,
    /// Box of [θ1, θ2, θ3] (1/s, 1/rad, s/rad) and [θ4, θ5, θ6].
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_a_min: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_a_max: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_b_min: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_b_max: Vec3,
    pub a_min: f64,
    pub b_min: f64,
    /// τ_s / J_ii, rad/s².
    pub torque_scale: f64,
    #[serde(default = "flip_axes")]
    pub axes: Axes,
}

fn flip_axes() -> Axes {
    Axes::Flip
}

impl Described for AdaptiveGains {
    const SETTINGS: &'static [Setting] = &[
        K1,
        K2,
        LAMBDA,
        Q2_INV,
        K3,
        Setting::real("eta", "η", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("pole of the torque filters")
            .eq("(4.34)–(4.36)"),
        Setting::real("alpha", "α", "", 0.0, 1e6)
            .log()
            .doc("normalisation m_s² = 1 + α ζᵀζ")
            .eq("(4.41)"),
        Setting::real("beta", "β", "1/s", 0.0, 1e3)
            .doc("forgetting factor")
            .eq("(4.42)"),
        Setting::real("r0", "R0", "", 0.0, 1e15)
            .exclusive_min()
            .log()
            .doc("covariance bound on tr P")
            .eq("(4.42)"),
        Setting::real("p0", "P(0)", "", 0.0, 1e12)
            .exclusive_min()
            .log()
            .doc("initial covariance (scaled parameters)"),
        THETA_A_MIN,
        THETA_A_MAX,
        THETA_B_MIN,
        THETA_B_MAX,
        A_MIN,
        B_MIN,
        Setting::real("a_initial", "â(0)", "1/s", -1e4, 1e4)
            .doc("initial θ̂1, inside [theta_a_min[0], theta_a_max[0]]"),
        Setting::real("b_initial", "b̂(0)", "1/s", -1e4, 1e4)
            .doc("initial θ̂4, inside [theta_b_min[0], theta_b_max[0]]"),
        TORQUE_SCALE,
        AXES,
    ];

    fn check_relations(&self) -> FieldResult<()> {
        check_estimates_in_boxes(
            [self.theta_a_min, self.theta_a_max],
            [self.theta_b_min, self.theta_b_max],
            self.a_initial,
            self.b_initial,
        )?;
        Ok(())
    }
}

impl AdaptiveGains {
    /// Loop gains (K1, K2, λ, Q2⁻¹, K3 of (4.28)) and estimator (P(0), η, β of
    /// (4.34)–(4.42)) from the two-stage grid of docs/adaptive.md §8.
    pub fn default_for(inertia: Vec3, motor_time_constant_s: f64) -> AdaptiveGains {
        let a = 1.0 / motor_time_constant_s;
        AdaptiveGains {
            k1: inertia.map(|j| 80.0 * j),
            k2: inertia.map(|j| 1_800.0 * j),
            lambda_per_s: 120.0,
            q2_inv: inertia.map(|j| 100_000.0 * j),
            // 80 s⁻¹ on every axis; b3's is not exercised by the grid (docs/adaptive.md §6).
            k3: [80.0; 3],
            eta: 160.0,
            alpha: 1.0,
            beta: 10.0,
            r0: 1e7,
            // P(0) = 10⁴ from the grids of docs/adaptive.md §8. With ζ ~ 10⁻³
            // (scaled) the adaptation rate P ζζᵀ is ~0.01 1/s: the estimator
            // hardly moves within a maneuver (the design flies within ~1 % of
            // backstepping at the same loop gains, §9).
            p0: 1e4,
            a_initial: a,
            b_initial: a,
            theta_a_min: [0.3 * a, -2.0, -0.02],
            theta_a_max: [3.0 * a, 2.0, 0.02],
            theta_b_min: [0.3 * a, -2.0, -0.02],
            theta_b_max: [3.0 * a, 2.0, 0.02],
            a_min: 0.3 * a,
            b_min: 0.3 * a,
            torque_scale: 1000.0,
            axes: Axes::Flip,
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// Filter states of one axis (scaled torque units).
#[derive(Debug, Clone, Copy, Default)]
struct AxisFilters {
    /// η/(s+η)[ω] (rad/s) and η/(s+η)[c/τ_s].
    x_w: f64,
    x_c: f64,
    /// η/(s+η)[τ_f] (for z = τ_f − x_t).
    x_t: f64,
    /// 1/(s+η)[τ_f], 1/(s+η)[ω̇_d τ_f], 1/(s+η)[ω̈_d τ_f].
    y1: f64,
    p2: f64,
    p3: f64,
    /// 1/(s+η)[ω_d τ_f − p2], 1/(s+η)[ω̇_d τ_f − p3].
    y2: f64,
    y3: f64,
    /// η/(s+η)[u, ω_d u, ω̇_d u] and 1/(s+η) of those.
    q: [f64; 3],
    zu: [f64; 3],
    /// η/(s+η)[τ̂] for the plot against τ_f.
    x_hat: f64,
    /// Previous sample's inputs (trapezoidal steps).
    prev_w: f64,
    prev_c: f64,
    prev_tf: f64,
    prev_r: [f64; 3],
    prev_ub: f64,
    prev_th: f64,
}

/// State of (4.28) with the estimator per axis.
#[derive(Debug, Clone)]
pub struct AdaptiveController {
    g: AdaptiveGains,
    inertia: Vec3,
    v: Vec3,
    tau_hat: Vec3,
    rls: [Rls<6>; 3],
    f: [AxisFilters; 3],
    lo: [f64; 6],
    hi: [f64; 6],
    primed: bool,
    tau_f: Vec3,
    eps: Vec3,
    a_hat: Vec3,
    b_hat: Vec3,
    zeta_ms: [[f64; 6]; 3],
}

impl AdaptiveController {
    pub fn new(g: AdaptiveGains, nominal_inertia: Vec3) -> Self {
        let mut lo = [0.0; 6];
        let mut hi = [0.0; 6];
        for k in 0..3 {
            lo[k] = g.theta_a_min[k] * COL[k];
            hi[k] = g.theta_a_max[k] * COL[k];
            lo[k + 3] = g.theta_b_min[k] * COL[k + 3];
            hi[k + 3] = g.theta_b_max[k] * COL[k + 3];
        }
        let rls0 = Rls::new([g.a_initial, 0.0, 0.0, g.b_initial, 0.0, 0.0], g.p0);
        AdaptiveController {
            inertia: nominal_inertia,
            v: [0.0; 3],
            tau_hat: [0.0; 3],
            rls: [rls0.clone(), rls0.clone(), rls0],
            f: [AxisFilters::default(); 3],
            lo,
            hi,
            primed: false,
            tau_f: [0.0; 3],
            eps: [0.0; 3],
            a_hat: [0.0; 3],
            b_hat: [0.0; 3],
            zeta_ms: [[0.0; 6]; 3],
            g,
        }
    }

    /// θ̂ of axis `i` in the units of (4.5)–(4.6).
    pub fn theta(&self, i: usize) -> [f64; 6] {
        let mut t = self.rls[i].theta;
        for k in 0..6 {
            t[k] /= COL[k];
        }
        t
    }
}

const ADAPTIVE_INTERNALS: [&str; 51] = [
    "tau_f_b1_nm",
    "tau_f_b2_nm",
    "tau_f_b3_nm",
    "tau_f_hat_b1_nm",
    "tau_f_hat_b2_nm",
    "tau_f_hat_b3_nm",
    "eps_b1",
    "eps_b2",
    "eps_b3",
    "a_hat_b1_per_s",
    "a_hat_b2_per_s",
    "a_hat_b3_per_s",
    "b_hat_b1_per_s",
    "b_hat_b2_per_s",
    "b_hat_b3_per_s",
    "theta1_b1",
    "theta2_b1",
    "theta3_b1",
    "theta4_b1",
    "theta5_b1",
    "theta6_b1",
    "theta1_b2",
    "theta2_b2",
    "theta3_b2",
    "theta4_b2",
    "theta5_b2",
    "theta6_b2",
    "theta1_b3",
    "theta2_b3",
    "theta3_b3",
    "theta4_b3",
    "theta5_b3",
    "theta6_b3",
    "zeta1_over_ms_b1",
    "zeta2_over_ms_b1",
    "zeta3_over_ms_b1",
    "zeta4_over_ms_b1",
    "zeta5_over_ms_b1",
    "zeta6_over_ms_b1",
    "zeta1_over_ms_b2",
    "zeta2_over_ms_b2",
    "zeta3_over_ms_b2",
    "zeta4_over_ms_b2",
    "zeta5_over_ms_b2",
    "zeta6_over_ms_b2",
    "zeta1_over_ms_b3",
    "zeta2_over_ms_b3",
    "zeta3_over_ms_b3",
    "zeta4_over_ms_b3",
    "zeta5_over_ms_b3",
    "zeta6_over_ms_b3",
];

impl Controller for AdaptiveController {
    fn name(&self) -> &'static str {
        "adaptive"
    }

    fn reset(&mut self, input: &ControlInput) {
        *self = AdaptiveController::new(self.g.clone(), self.inertia);
        let r = input.reference;
        self.tau_hat = LinearController::reference_torque(self.inertia, r.omega_d, r.omega_d_dot);
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let r = input.reference;
        let g = &self.g;
        let dt = input.dt_s;
        let j = self.inertia;
        let omega = input.sensors.gyro_rad_s;
        let c = cross(omega, hadamard(j, omega));
        let e = sub(omega, r.omega_d);
        let (tau_a, tau_a_dot) =
            backstep_terms(j, e, self.v, self.tau_hat, r, g.k1, g.k2, g.lambda_per_s);
        let active = g.axes.active(r);
        let eta = g.eta;
        let phi = (-eta * dt).exp();
        // Exact-ZOH gains: η/(s+η) → (1−φ); 1/(s+η) → (1−φ)/η. Sampled
        // continuous inputs (ω, c, τ_f, their products) enter by the
        // trapezoidal average of the two samples: a held ω would bias τ_f by
        // ηT/(1 − e^{−ηT}) − 1 (8 % at ηT = 0.16) and θ̂ with it.
        let lp = 1.0 - phi;
        let ip = lp / eta;
        let rk = [r.omega_d, r.omega_d_dot, r.omega_d_ddot];
        let mut u = tau_a;
        for i in 0..3 {
            let ts = j[i] * g.torque_scale;
            let (wd, wdd, wddd) = (rk[0][i], rk[1][i], rk[2][i]);
            let cs = c[i] / ts;
            let th_i = self.tau_hat[i];
            let fi = &mut self.f[i];
            let tau_f;
            if self.primed {
                let [pwd, pwdd, pwddd] = fi.prev_r;
                fi.x_w = phi * fi.x_w + lp * 0.5 * (fi.prev_w + omega[i]);
                fi.x_c = phi * fi.x_c + lp * 0.5 * (fi.prev_c + cs);
                // Filtered true torque (4.34), scaled by τ_s.
                tau_f = eta * j[i] * (omega[i] - fi.x_w) / ts + fi.x_c;
                let tp = fi.prev_tf;
                fi.x_t = phi * fi.x_t + lp * 0.5 * (tp + tau_f);
                fi.y1 = phi * fi.y1 + ip * 0.5 * (tp + tau_f);
                let p2 = phi * fi.p2 + ip * 0.5 * (pwdd * tp + wdd * tau_f);
                let p3 = phi * fi.p3 + ip * 0.5 * (pwddd * tp + wddd * tau_f);
                fi.y2 = phi * fi.y2 + ip * 0.5 * ((pwd * tp - fi.p2) + (wd * tau_f - p2));
                fi.y3 = phi * fi.y3 + ip * 0.5 * ((pwdd * tp - fi.p3) + (wdd * tau_f - p3));
                fi.p2 = p2;
                fi.p3 = p3;
                // u was held over the period; ω_d, ω̇_d by their average.
                let ub = fi.prev_ub;
                let w = [ub, ub * 0.5 * (pwd + wd), ub * 0.5 * (pwdd + wdd)];
                for k in 0..3 {
                    let q = phi * fi.q[k] + lp * w[k];
                    fi.zu[k] = phi * fi.zu[k] + ip * 0.5 * (fi.q[k] + q);
                    fi.q[k] = q;
                }
                fi.x_hat = phi * fi.x_hat + lp * 0.5 * (fi.prev_th + th_i / ts);
            } else {
                // Start at the equilibrium of the current inputs with ω̇ = 0
                // and no command yet.
                fi.x_w = omega[i];
                fi.x_c = cs;
                tau_f = cs;
                fi.x_t = tau_f;
                fi.y1 = tau_f / eta;
                fi.p2 = wdd * tau_f / eta;
                fi.p3 = wddd * tau_f / eta;
                fi.y2 = (wd * tau_f - fi.p2) / eta;
                fi.y3 = (wdd * tau_f - fi.p3) / eta;
                fi.q = [0.0; 3];
                fi.zu = [0.0; 3];
                fi.x_hat = th_i / ts;
            }
            let z = tau_f - fi.x_t;
            let zeta_raw = [-fi.y1, -fi.y2, -fi.y3, fi.zu[0], fi.zu[1], fi.zu[2]];
            let mut zeta = [0.0; 6];
            for k in 0..6 {
                zeta[k] = zeta_raw[k] / COL[k];
            }
            let m2 = 1.0 + g.alpha * zeta.iter().map(|x| x * x).sum::<f64>();
            let rls = &mut self.rls[i];
            let eps = (z - rls.predict(&zeta)) / m2;
            if active[i] {
                rls.step(&zeta, eps, m2, dt, g.beta, g.r0, &self.lo, &self.hi);
            }
            let th = &rls.theta;
            let a_hat = (th[0] + th[1] * wd / OMEGA_S + th[2] * wdd / OMEGA_DOT_S).max(g.a_min);
            let b_hat = (th[3] + th[4] * wd / OMEGA_S + th[5] * wdd / OMEGA_DOT_S).max(g.b_min);
            let ms = m2.sqrt();
            for k in 0..6 {
                self.zeta_ms[i][k] = zeta[k] / ms;
            }
            self.tau_f[i] = tau_f * ts;
            self.eps[i] = eps;
            self.a_hat[i] = a_hat;
            self.b_hat[i] = b_hat;
            if active[i] {
                u[i] = (a_hat * th_i + tau_a_dot[i]
                    - g.q2_inv[i] * e[i]
                    - g.k3[i] * (th_i - tau_a[i]))
                    / b_hat;
            }
            fi.prev_w = omega[i];
            fi.prev_c = cs;
            fi.prev_tf = tau_f;
            fi.prev_r = [wd, wdd, wddd];
            fi.prev_ub = u[i] / ts;
            fi.prev_th = th_i / ts;
            // Torque model (4.46), exact ZOH with u, â, b̂ held.
            let pa = (-a_hat * dt).exp();
            self.tau_hat[i] = pa * th_i + (1.0 - pa) * b_hat / a_hat * u[i];
        }
        self.primed = true;
        advance_v(&mut self.v, e, g.k2, g.lambda_per_s, dt);
        u
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &ADAPTIVE_INTERNALS
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.tau_f);
        for i in 0..3 {
            out.push(self.f[i].x_hat * self.inertia[i] * self.g.torque_scale);
        }
        out.extend_from_slice(&self.eps);
        out.extend_from_slice(&self.a_hat);
        out.extend_from_slice(&self.b_hat);
        for i in 0..3 {
            out.extend_from_slice(&self.theta(i));
        }
        for z in &self.zeta_ms {
            out.extend_from_slice(z);
        }
    }
}
