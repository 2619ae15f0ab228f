//! Modular adaptive controller with torque feedback (5.34)–(5.48): an ISS
//! controller with nonlinear damping and a separate identifier (x-swapping
//! filters and recursive least squares with projection).
//!
//! Per axis, τ̇ = −a τ + b u = θᵀ w with w = [−τ φ; u φ], θ = [θ_a; θ_b]
//! (5.4)–(5.5). The estimator works with scaled regressors
//! φ' = φ ⊙ [1, ε1, ε2] (so |φ'_k| ≤ 1) and torques in units of
//! τ_s = J_ii · `torque_scale` (rad/s²); θ' = θ ⊘ [1, ε1, ε2] per half.
//!
//! ISS controller (5.36)–(5.37), z = τ − τ_a:
//!   ξ = â τ + τ̇_a − Q2⁻¹ e − K4 z,
//!   u = ξ / b̂ − (q3 / b_min) (φ'ᵀφ') (τ̄² + ξ̄²) z,  τ̄ = τ/τ_s, ξ̄ = ξ/(b̂ τ_s)
//! gives Q2 z ż ≤ −Q2 K4 z² + Q2 τ_s² |θ̃'|² / (4 q3) (ISS in θ̃; docs/adaptive.md).
//! The −Q2⁻¹e term (absent from MODEL.md's ξ) cancels the e–z cross term of
//! V = ½eᵀJe + ½vᵀQ1v + ½zᵀQ2z, as in (5.18).
//!
//! x-swapping filters (5.43)–(5.44), with A0 = −c0:
//!   Ω̇0 = −c0 (Ω0 + τ),  Ω̇ = −c0 Ω + w,
//! so ε = τ + Ω0 − Ωᵀθ̂ (5.46) obeys ε̇ = −c0 ε + Ωᵀθ̃ up to a decaying term.
//! RLS with projection (5.47)–(5.48):
//!   θ̂̇ = Proj(Γ Ω ε / (1 + ν ΩᵀΓΩ)),  Γ̇ = −Γ Ω Ωᵀ Γ / (1 + ν ΩᵀΓΩ) (+ forgetting β Γ).
//!
//! # Discretisation (500 Hz)
//! Filters: exact ZOH steps from the previous sample to this one, u held,
//! τ and φ' by their trapezoidal average (a held τ leaves a residual of ~9 %
//! of the RMS torque for the true θ on the LTV-5 plant; see the tests);
//! Ω = 0, Ω0 = −τ at the first sample. RLS: [`super::Rls`].

use serde::{Deserialize, Serialize};

use super::parameter_estimation::{Axes, Rls, advance_v, backstep_terms, psi};
use super::shared_settings::{
    A_MIN, AXES, B_MIN, DIFFERENTIATOR, EPS1, EPS2, K1, K2, K3, LAMBDA, OBSERVER_PARAM, Q2_INV,
    THETA_A_MAX, THETA_A_MIN, THETA_B_MAX, THETA_B_MIN, TORQUE_SCALE, check_estimates_in_boxes,
};
use super::torque_observer::{Differentiator, TorqueObserver};
use super::{ControlInput, Controller};
use crate::error::FieldResult;
use crate::math::{Vec3, dot, sub};
use crate::settings::{Described, Setting, validate};

/// Gains of (5.36), the filters and the RLS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct ModularGains {
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2: Vec3,
    pub lambda_per_s: f64,
    /// Q2⁻¹, N·m/rad (> 0).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub q2_inv: Vec3,
    /// K4, 1/s (torque-error gain of ξ).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k4: Vec3,
    /// q3, 1/s: nonlinear-damping gain.
    pub q3: f64,
    /// c0, 1/s: pole of the x-swapping filters.
    pub c0: f64,
    /// Initial Γ = γ0 I (scaled parameters).
    pub gamma0: f64,
    /// ν of the RLS normalisation.
    pub nu: f64,
    /// Forgetting β, 1/s, and bound R0 on tr Γ.
    pub beta: f64,
    pub r0: f64,
    pub a_initial: f64,
    pub b_initial: f64,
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
    pub eps1: f64,
    pub eps2: f64,
    /// Torque scale τ_s / J_ii, rad/s².
    pub torque_scale: f64,
    /// ω̇ estimator of the torque observer (filtered derivative without the field).
    #[serde(default)]
    pub differentiator: Differentiator,
    /// L (rad/s³ or rad/s⁴) or η (1/s, at most 10⁴), as for [`super::LyapunovGains`].
    pub observer_param: f64,
    #[serde(default = "flip_axes")]
    pub axes: Axes,
}

fn flip_axes() -> Axes {
    Axes::Flip
}

impl Described for ModularGains {
    const SETTINGS: &'static [Setting] = &[
        K1.eq("(5.36)"),
        K2.eq("(5.36)"),
        LAMBDA.eq("(5.36)"),
        Q2_INV.eq("(5.36)"),
        // The torque-error gain of (5.36) is K4 (K3 is the Lyapunov design's).
        Setting {
            name: "k4",
            label: "K4",
            ..K3
        }
        .eq("(5.36)"),
        Setting::real("q3", "q3", "1/s", 0.0, 1e6)
            .log()
            .doc("nonlinear-damping gain")
            .eq("(5.36)"),
        Setting::real("c0", "c0", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("pole of the x-swapping filters")
            .eq("(5.43)–(5.44)"),
        Setting::real("gamma0", "Γ(0)", "", 0.0, 1e12)
            .exclusive_min()
            .log()
            .doc("initial RLS covariance (scaled parameters)")
            .eq("(5.47)"),
        Setting::real("nu", "ν", "", 0.0, 1e6)
            .log()
            .doc("RLS normalisation 1 + ν ΩᵀΓΩ")
            .eq("(5.47)"),
        Setting::real("beta", "β", "1/s", 0.0, 1e3)
            .doc("forgetting factor")
            .eq("(5.47)"),
        Setting::real("r0", "R0", "", 0.0, 1e15)
            .exclusive_min()
            .log()
            .doc("covariance bound on tr Γ")
            .eq("(5.47)"),
        Setting::real("a_initial", "â(0)", "1/s", -1e4, 1e4)
            .doc("initial θ̂1, inside [theta_a_min[0], theta_a_max[0]]"),
        Setting::real("b_initial", "b̂(0)", "1/s", -1e4, 1e4)
            .doc("initial θ̂4, inside [theta_b_min[0], theta_b_max[0]]"),
        THETA_A_MIN,
        THETA_A_MAX,
        THETA_B_MIN,
        THETA_B_MAX,
        A_MIN,
        B_MIN.doc("b̂ ≥ b_min (also in the damping term)"),
        EPS1,
        EPS2,
        TORQUE_SCALE.doc("torque scale of the estimator and the damping term"),
        DIFFERENTIATOR,
        OBSERVER_PARAM,
        AXES,
    ];

    fn check_relations(&self) -> FieldResult<()> {
        check_estimates_in_boxes(
            [self.theta_a_min, self.theta_a_max],
            [self.theta_b_min, self.theta_b_max],
            self.a_initial,
            self.b_initial,
        )?;
        self.differentiator
            .check_param("observer_param", self.observer_param)
    }
}

impl ModularGains {
    /// Observer (filtered derivative, η = 1000 s⁻¹), loop gains (K1, K2, λ,
    /// Q2⁻¹, K4 of (5.36)–(5.37)), adaptation gain and damping (Γ(0), q3, c0)
    /// from the three stages of docs/adaptive.md §8.
    pub fn default_for(inertia: Vec3, motor_time_constant_s: f64) -> ModularGains {
        let a = 1.0 / motor_time_constant_s;
        ModularGains {
            k1: inertia.map(|j| 125.0 * j),
            k2: inertia.map(|j| 1_800.0 * j),
            lambda_per_s: 120.0,
            q2_inv: inertia.map(|j| 30_000.0 * j),
            // 80 s⁻¹ on b3, as for backstepping (docs/adaptive.md §6).
            k4: [200.0, 200.0, 80.0],
            q3: 3.0,
            c0: 240.0,
            gamma0: 1e7,
            nu: 1.0,
            beta: 0.5,
            r0: 1e6,
            a_initial: a,
            b_initial: a,
            theta_a_min: [0.3 * a, -2.0, -0.02],
            theta_a_max: [3.0 * a, 2.0, 0.02],
            theta_b_min: [0.3 * a, -2.0, -0.02],
            theta_b_max: [3.0 * a, 2.0, 0.02],
            a_min: 0.3 * a,
            b_min: 0.3 * a,
            eps1: 0.05,
            eps2: 0.002,
            torque_scale: 1000.0,
            // The backward difference ηT = 2 at the 2 ms control period (§8).
            differentiator: Differentiator::Filtered,
            observer_param: 1000.0,
            axes: Axes::Flip,
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// State of (5.36) and its identifier per axis.
#[derive(Debug, Clone)]
pub struct ModularController {
    g: ModularGains,
    inertia: Vec3,
    v: Vec3,
    rls: [Rls<6>; 3],
    /// x-swapping filters (scaled torque units).
    omega0: Vec3,
    omega: [[f64; 6]; 3],
    observer: TorqueObserver,
    /// [1, ε1, ε2] twice: θ' = θ ⊘ s.
    s: [f64; 6],
    lo: [f64; 6],
    hi: [f64; 6],
    tau: Vec3,
    eps: Vec3,
    a_hat: Vec3,
    b_hat: Vec3,
    /// Previous sample's τ̄, φ' and ū (the filters are advanced from the
    /// previous sample to this one when the new τ is known).
    prev_tb: Vec3,
    prev_phi: [f64; 3],
    prev_ub: Vec3,
    primed: bool,
}

impl ModularController {
    pub fn new(g: ModularGains, nominal_inertia: Vec3) -> Self {
        let s = [1.0, g.eps1, g.eps2, 1.0, g.eps1, g.eps2];
        let mut lo = [0.0; 6];
        let mut hi = [0.0; 6];
        for k in 0..3 {
            lo[k] = g.theta_a_min[k] / s[k];
            hi[k] = g.theta_a_max[k] / s[k];
            lo[k + 3] = g.theta_b_min[k] / s[k];
            hi[k + 3] = g.theta_b_max[k] / s[k];
        }
        let observer = TorqueObserver::new(g.differentiator, g.observer_param, nominal_inertia);
        let rls0 = Rls::new([g.a_initial, 0.0, 0.0, g.b_initial, 0.0, 0.0], g.gamma0);
        ModularController {
            inertia: nominal_inertia,
            v: [0.0; 3],
            rls: [rls0.clone(), rls0.clone(), rls0],
            omega0: [0.0; 3],
            omega: [[0.0; 6]; 3],
            observer,
            s,
            lo,
            hi,
            tau: [0.0; 3],
            eps: [0.0; 3],
            a_hat: [0.0; 3],
            b_hat: [0.0; 3],
            prev_tb: [0.0; 3],
            prev_phi: [0.0; 3],
            prev_ub: [0.0; 3],
            primed: false,
            g,
        }
    }

    /// θ̂ of axis `i` in the units of (5.4)–(5.5).
    pub fn theta(&self, i: usize) -> [f64; 6] {
        let mut t = self.rls[i].theta;
        for k in 0..6 {
            t[k] *= self.s[k];
        }
        t
    }

    /// The x-swapping residual τ + Ω0 − Ωᵀθ of axis `i` for a parameter
    /// vector `theta` in the units of (5.4)–(5.5), N·m (from the filter
    /// states before the next update). For the true θ it decays like
    /// e^{−c0 t} on the plant (5.4)–(5.7) (up to discretisation); τ is the
    /// torque of the last update.
    pub fn swapping_residual(&self, i: usize, theta: &[f64; 6]) -> f64 {
        let tau = self.tau[i];
        let ts = self.inertia[i] * self.g.torque_scale;
        let mut pred = 0.0;
        for k in 0..6 {
            pred += self.omega[i][k] * theta[k] / self.s[k];
        }
        (tau / ts + self.omega0[i] - pred) * ts
    }

    /// One step with measured τ and ω̇ (analysis with an ideal torque sensor).
    pub fn update_with_torque(&mut self, input: &ControlInput, tau: Vec3, omega_dot: Vec3) -> Vec3 {
        let r = input.reference;
        let g = &self.g;
        let dt = input.dt_s;
        let omega = input.sensors.gyro_rad_s;
        let e = sub(omega, r.omega_d);
        let (tau_a, tau_a_dot) =
            backstep_terms(self.inertia, e, self.v, tau, r, g.k1, g.k2, g.lambda_per_s);
        // Scaled regressor φ' = φ ⊙ [1, ε1, ε2].
        let phi = [
            1.0,
            psi(dot(omega, r.axis), g.eps1) * g.eps1,
            psi(dot(omega_dot, r.axis), g.eps2) * g.eps2,
        ];
        let phi2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2];
        let active = g.axes.active(r);
        let mut u = tau_a;
        let f = (-g.c0 * dt).exp();
        let gain = (1.0 - f) / g.c0;
        for i in 0..3 {
            let ts = self.inertia[i] * g.torque_scale;
            let tb = tau[i] / ts;
            // x-swapping filters advanced from the previous sample to this
            // one: u was held; τ and φ' enter by the trapezoidal average.
            if self.primed {
                let (tp, pp, up) = (self.prev_tb[i], self.prev_phi, self.prev_ub[i]);
                for k in 0..3 {
                    let tphi = 0.5 * (tp * pp[k] + tb * phi[k]);
                    let phim = 0.5 * (pp[k] + phi[k]);
                    self.omega[i][k] = f * self.omega[i][k] - gain * tphi;
                    self.omega[i][k + 3] = f * self.omega[i][k + 3] + gain * up * phim;
                }
                self.omega0[i] = f * self.omega0[i] - (1.0 - f) * 0.5 * (tp + tb);
            } else {
                // Ω = 0, Ω0 = −τ: the residual starts at zero for any θ.
                self.omega[i] = [0.0; 6];
                self.omega0[i] = -tb;
            }
            // Prediction error (5.46) and RLS (5.47)–(5.48).
            let rls = &mut self.rls[i];
            let eps = tb + self.omega0[i] - rls.predict(&self.omega[i]);
            if active[i] {
                let m2 = 1.0 + g.nu * rls.quad(&self.omega[i]);
                rls.step(
                    &self.omega[i],
                    eps / m2,
                    m2,
                    dt,
                    g.beta,
                    g.r0,
                    &self.lo,
                    &self.hi,
                );
            }
            self.eps[i] = eps * ts;
            let th = &rls.theta;
            let a_hat = (th[0] * phi[0] + th[1] * phi[1] + th[2] * phi[2]).max(g.a_min);
            let b_hat = (th[3] * phi[0] + th[4] * phi[1] + th[5] * phi[2]).max(g.b_min);
            self.a_hat[i] = a_hat;
            self.b_hat[i] = b_hat;
            if active[i] {
                let z = tau[i] - tau_a[i];
                let xi = a_hat * tau[i] + tau_a_dot[i] - g.q2_inv[i] * e[i] - g.k4[i] * z;
                let xb = xi / (b_hat * ts);
                u[i] = xi / b_hat - g.q3 / g.b_min * phi2 * (tb * tb + xb * xb) * z;
            }
            self.prev_tb[i] = tb;
            self.prev_ub[i] = u[i] / ts;
        }
        self.prev_phi = phi;
        self.primed = true;
        self.tau = tau;
        advance_v(&mut self.v, e, g.k2, g.lambda_per_s, dt);
        u
    }
}

const MODULAR_INTERNALS: [&str; 33] = [
    "tau_b1_nm",
    "tau_b2_nm",
    "tau_b3_nm",
    "eps_b1_nm",
    "eps_b2_nm",
    "eps_b3_nm",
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
    "v_b1_nm",
    "v_b2_nm",
    "v_b3_nm",
];

impl Controller for ModularController {
    fn name(&self) -> &'static str {
        "modular"
    }

    fn reset(&mut self, input: &ControlInput) {
        let fresh = ModularController::new(self.g.clone(), self.inertia);
        *self = fresh;
        let r = input.reference;
        let w = input.sensors.gyro_rad_s;
        self.observer.reset(w, r.omega_d_dot);
        // The filters start at this sample: τ from the observer's initial
        // state (ω̇ = ω̇_d), Ω = 0, Ω0 = −τ (zero residual for any θ), no
        // previous command.
        let g = &self.g;
        let tau0 = super::LinearController::reference_torque(self.inertia, w, r.omega_d_dot);
        for i in 0..3 {
            let tb = tau0[i] / (self.inertia[i] * g.torque_scale);
            self.prev_tb[i] = tb;
            self.omega0[i] = -tb;
        }
        self.prev_phi = [
            1.0,
            psi(dot(w, r.axis), g.eps1) * g.eps1,
            psi(dot(r.omega_d_dot, r.axis), g.eps2) * g.eps2,
        ];
        self.primed = true;
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let (wd, tau) = self.observer.update(input.sensors.gyro_rad_s, input.dt_s);
        self.update_with_torque(input, tau, wd)
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &MODULAR_INTERNALS
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.tau);
        out.extend_from_slice(&self.eps);
        out.extend_from_slice(&self.a_hat);
        out.extend_from_slice(&self.b_hat);
        for i in 0..3 {
            out.extend_from_slice(&self.theta(i));
        }
        out.extend_from_slice(&self.v);
    }
}
