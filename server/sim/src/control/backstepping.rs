//! Backstepping controller for the LTI actuator lag (4.20)–(4.30):
//!
//! τ_a = −K1 e_ω + v + τ_d,  v̇ = −λ v + K2 e_ω                          (4.20)
//! u = B⁻¹(A τ + τ̇_a) − B⁻¹ Q2⁻¹ e_ω − B⁻¹ K3 (τ − τ_a)                  (4.28)
//! τ̇_a = −K1 J⁻¹(τ − τ_d − A_f(ω_d) e_ω − h(e_ω)) − λ v + K2 e_ω + τ̇_d     (4.30)
//!
//! with τ_d = J ω̇_d + ω_d × Jω_d (2.15), τ̇_d = J ω̈_d + ω̇_d × Jω_d + ω_d × Jω̇_d,
//! A_f(ω_d) e = ω_d × Je + e × Jω_d and h(e) = e × Je (so that
//! J ė = τ − τ_d − A_f e − h(e) exactly). The applied torque τ is not
//! measured: the controller runs its own nominal lag model
//! τ̂̇ = −A τ̂ + B u (the certainty-equivalent (4.46) with the identified, not the
//! truth's, A and B) and uses τ̂ for τ. v and τ̂ are advanced with the exact
//! zero-order-hold solutions over the control period, as in the linear
//! controller. Stability conditions: (4.26)–(4.27), checked by `aerobat-lmi`.

use serde::{Deserialize, Serialize};

use super::shared_settings::{AXES, K1, K2, K3, LAMBDA};
use super::{Axes, ControlInput, Controller, LinearController};
use crate::error::FieldResult;
use crate::math::{Vec3, add, cross, hadamard, sub};
use crate::settings::{Described, Setting, validate};

/// Gains and nominal actuator parameters of (4.28).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct BacksteppingGains {
    /// K1, N·m·s/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1: Vec3,
    /// K2, N·m/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2: Vec3,
    /// λ, 1/s.
    pub lambda_per_s: f64,
    /// Q2⁻¹, N·m/rad (coupling of e_ω into the torque loop).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub q2_inv: Vec3,
    /// K3, 1/s (torque-error gain).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k3: Vec3,
    /// Nominal (identified) lag A = diag(a), 1/s.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub a_nominal: Vec3,
    /// Nominal input gain B = diag(b), 1/s.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub b_nominal: Vec3,
    /// Only the flip axis (the catalogue default, as for the adaptive designs),
    /// with the linear controller (2.12) — τ = τ_a, the same K1, K2, λ — on the
    /// others, or all three axes (what a configuration without the field gets).
    #[serde(default)]
    pub axes: Axes,
}

impl Described for BacksteppingGains {
    const SETTINGS: &'static [Setting] = &[
        K1,
        K2,
        LAMBDA,
        // Backstepping allows Q2⁻¹ = 0 (no e_ω coupling); the adaptive designs do not.
        Setting::axes("q2_inv", "Q2⁻¹", "N*m/rad", 0.0, 100.0)
            .log()
            .doc("coupling of e_ω into the torque loop")
            .eq("(4.28)"),
        K3.log(),
        Setting::axes("a_nominal", "A (nominal)", "1/s", 0.0, 10_000.0)
            .exclusive_min()
            .log()
            .doc("identified actuator lag")
            .eq("(4.15)"),
        Setting::axes("b_nominal", "B (nominal)", "1/s", 0.0, 10_000.0)
            .exclusive_min()
            .log()
            .doc("identified actuator gain")
            .eq("(4.15)"),
        AXES,
    ];
}

impl BacksteppingGains {
    /// Defaults from the 81-point loop grid of docs/adaptive.md §8 with its
    /// windows shifted along their ladders until no choice sits at a window's
    /// end (started at K1 ∈ {200, 320, 500} J, K2 ∈ {7200, 14400, 30000} J,
    /// Q2⁻¹ ∈ {1000, 3200, 10000} J, K3 ∈ {80, 200, 400} s⁻¹; λ = 120 s⁻¹ as
    /// the linear controller's) on the rotor plant with real sensors, triple
    /// flip, cobra and mixed flip, flip axis only, ρ over the seed's window
    /// (the maneuver): K1 = 80 J, K2 = 900 J,
    /// Q2⁻¹ = 10⁵ J, K3 = 80 s⁻¹. The nominal lag is the vehicle's motor time
    /// constant. A large Q2⁻¹ makes −B⁻¹Q2⁻¹e_ω of (4.28) the dominant rate
    /// feedback, which does not pass through the model torque τ̂; a small K1
    /// keeps the model error δ = τ̂ − τ, which (4.30) feeds back as −K1δ/J,
    /// small (§9).
    pub fn default_for(inertia: Vec3, motor_time_constant_s: f64) -> BacksteppingGains {
        let a = 1.0 / motor_time_constant_s;
        BacksteppingGains {
            k1: inertia.map(|j| 80.0 * j),
            k2: inertia.map(|j| 900.0 * j),
            lambda_per_s: 120.0,
            q2_inv: inertia.map(|j| 100_000.0 * j),
            // K3 on b3 is not exercised by the grid (flip axis only, no flip
            // about b3) and stays at 80 s⁻¹ (§6).
            k3: [80.0; 3],
            a_nominal: [a; 3],
            b_nominal: [a; 3],
            axes: Axes::Flip,
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// State of (4.28) with its nominal torque model.
#[derive(Debug, Clone)]
pub struct BacksteppingController {
    g: BacksteppingGains,
    inertia: Vec3,
    v: Vec3,
    tau_hat: Vec3,
}

impl BacksteppingController {
    pub fn new(g: BacksteppingGains, nominal_inertia: Vec3) -> Self {
        BacksteppingController {
            g,
            inertia: nominal_inertia,
            v: [0.0; 3],
            tau_hat: [0.0; 3],
        }
    }
}

impl Controller for BacksteppingController {
    fn name(&self) -> &'static str {
        "backstepping"
    }

    fn reset(&mut self, input: &ControlInput) {
        self.v = [0.0; 3];
        // The torque in flight just before the switch is unknown to the
        // controller; its model starts from the reference torque.
        let r = input.reference;
        self.tau_hat = LinearController::reference_torque(self.inertia, r.omega_d, r.omega_d_dot);
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let r = input.reference;
        let j = self.inertia;
        let g = &self.g;
        let e = sub(input.sensors.gyro_rad_s, r.omega_d);
        let tau_d = LinearController::reference_torque(j, r.omega_d, r.omega_d_dot);
        let tau_d_dot = add(
            hadamard(j, r.omega_d_ddot),
            add(
                cross(r.omega_d_dot, hadamard(j, r.omega_d)),
                cross(r.omega_d, hadamard(j, r.omega_d_dot)),
            ),
        );
        let a_f_e = add(
            cross(r.omega_d, hadamard(j, e)),
            cross(e, hadamard(j, r.omega_d)),
        );
        let h = cross(e, hadamard(j, e));
        let e_dot = sub(sub(sub(self.tau_hat, tau_d), a_f_e), h);
        let dt = input.dt_s;
        let phi_v = (-g.lambda_per_s * dt).exp();
        let active = g.axes.active(r);
        let mut u = [0.0; 3];
        for i in 0..3 {
            let tau_a = -g.k1[i] * e[i] + self.v[i] + tau_d[i];
            let tau_a_dot = -g.k1[i] * e_dot[i] / j[i] - g.lambda_per_s * self.v[i]
                + g.k2[i] * e[i]
                + tau_d_dot[i];
            u[i] = (g.a_nominal[i] * self.tau_hat[i] + tau_a_dot
                - g.q2_inv[i] * e[i]
                - g.k3[i] * (self.tau_hat[i] - tau_a))
                / g.b_nominal[i];
            if !active[i] {
                u[i] = tau_a;
            }
            // Exact ZOH updates of v̇ = −λv + K2 e and τ̂̇ = −aτ̂ + bu.
            self.v[i] = phi_v * self.v[i] + (1.0 - phi_v) * g.k2[i] / g.lambda_per_s * e[i];
            let phi_t = (-g.a_nominal[i] * dt).exp();
            self.tau_hat[i] =
                phi_t * self.tau_hat[i] + (1.0 - phi_t) * g.b_nominal[i] / g.a_nominal[i] * u[i];
        }
        u
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &[
            "tau_hat_b1_nm",
            "tau_hat_b2_nm",
            "tau_hat_b3_nm",
            "v_b1_nm",
            "v_b2_nm",
            "v_b3_nm",
        ]
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.tau_hat);
        out.extend_from_slice(&self.v);
    }
}
