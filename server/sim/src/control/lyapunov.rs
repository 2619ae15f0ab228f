//! Lyapunov-based adaptive controller with torque feedback (5.15)–(5.27).
//!
//! Per axis, the actuator is τ̇ = −a(t) τ + b(t) u with a = θ_aᵀφ,
//! b = θ_bᵀφ, φ = [1, ψ1(ω_a), ψ2(ω̇_a)]ᵀ (5.4)–(5.7). With
//! z = τ − τ_a (τ_a of (4.20)) and
//!
//! V1 = ½eᵀJe + ½vᵀQ1v + ½ zᵀQ2 z + ½θ̃_aᵀΓ_a⁻¹θ̃_a + ½θ̃_bᵀΓ_b⁻¹θ̃_b,  θ̃ = θ − θ̂,
//!
//! the control (5.18) u = b̂⁻¹(â τ + τ̇_a − Q2⁻¹ e − K3 z) and the update laws
//!
//! θ̂̇_a = Proj(−Γ_a φ τ Q2 z),  θ̂̇_b = Proj(Γ_b φ u Q2 z)
//!
//! cancel every θ̃ term of V̇1 (signs derived in docs/adaptive.md; they agree
//! with MODEL.md's reconstruction). τ comes from the torque observer
//! ([`super::TorqueObserver`]); ω̇_a from its differentiator.
//!
//! # Discretisation (500 Hz)
//! v: exact ZOH step; θ̂: explicit Euler step of the update law followed by
//! box projection (Chapter 5.3.2), which for diagonal Γ is the Γ⁻¹-metric
//! projection onto the box, so the projected step never increases the
//! θ̃-part of V1.

use serde::{Deserialize, Serialize};

use super::parameter_estimation::{
    Axes, Projection, SuperEllipsoid, advance_v, backstep_terms, project_box, psi,
};
use super::shared_settings::{
    A_MIN, AXES, B_MIN, DIFFERENTIATOR, EPS1, EPS2, K1, K2, K3, LAMBDA, OBSERVER_PARAM, Q2_INV,
    THETA_A_MAX, THETA_A_MIN, THETA_B_MAX, THETA_B_MIN, check_boxes,
};
use super::torque_observer::{Differentiator, TorqueObserver};
use super::{ControlInput, Controller};
use crate::error::{FieldError, FieldResult};
use crate::math::{Vec3, cross, dot, hadamard, sub};
use crate::settings::{Choice, Described, Setting, validate};

/// Gains of (5.18) and its update laws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LyapunovGains {
    /// K1, N·m·s/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k1: Vec3,
    /// K2, N·m/rad.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k2: Vec3,
    /// λ, 1/s.
    pub lambda_per_s: f64,
    /// Q2⁻¹, N·m/rad (> 0: Q2 weights z in V1).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub q2_inv: Vec3,
    /// K3, 1/s.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k3: Vec3,
    /// Γ_a = diag(γ_a) for the components [1, ψ1, ψ2] of φ.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub gamma_a: Vec3,
    /// Γ_b = diag(γ_b).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub gamma_b: Vec3,
    /// Initial â = θ̂_a1 and b̂ = θ̂_b1 (θ̂_a2,3 = θ̂_b2,3 = 0), 1/s.
    pub a_initial: f64,
    pub b_initial: f64,
    /// Box of θ_a = [θ1, θ2, θ3] and θ_b = [θ4, θ5, θ6].
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_a_min: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_a_max: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_b_min: Vec3,
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub theta_b_max: Vec3,
    /// â ≥ a_min, b̂ ≥ b_min, 1/s.
    pub a_min: f64,
    pub b_min: f64,
    /// ε1 of ψ1, s/rad; ε2 of ψ2, s²/rad.
    pub eps1: f64,
    pub eps2: f64,
    /// ω̇ estimator of the torque observer; without the field the filtered
    /// derivative (the §8 default, which is what `observer_param` of the
    /// catalogue is for).
    #[serde(default)]
    pub differentiator: Differentiator,
    /// Levant's L (rad/s³), the second-order Levant's L (rad/s⁴) or the
    /// filtered derivative's η (1/s, at most 10⁴).
    pub observer_param: f64,
    #[serde(default = "flip_axes")]
    pub axes: Axes,
    /// Box clipping (default) or the sets S1, S2 of (5.24)–(5.25).
    #[serde(default)]
    pub projection: Projection,
    /// Exponent n of (5.24)–(5.25) (g uses the power 2n).
    #[serde(default = "default_n")]
    pub projection_n: u32,
}

fn default_n() -> u32 {
    4
}

fn flip_axes() -> Axes {
    Axes::Flip
}

impl Described for LyapunovGains {
    const SETTINGS: &'static [Setting] = &[
        K1.eq("(5.18)"),
        K2.eq("(5.18)"),
        LAMBDA.eq("(5.18)"),
        Q2_INV.eq("(5.18)"),
        K3.eq("(5.18)"),
        Setting::axes("gamma_a", "Γ_a", "", 0.0, 1e12)
            .log()
            .doc("adaptation gains of θ_a per regressor component [1, ψ1, ψ2]")
            .eq("(5.15)–(5.27)"),
        Setting::axes("gamma_b", "Γ_b", "", 0.0, 1e12)
            .log()
            .doc("adaptation gains of θ_b per regressor component")
            .eq("(5.15)–(5.27)"),
        THETA_A_MIN,
        THETA_A_MAX,
        THETA_B_MIN,
        THETA_B_MAX,
        A_MIN,
        B_MIN,
        Setting::real("a_initial", "â(0)", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("initial θ̂1, inside [theta_a_min[0], theta_a_max[0]]"),
        Setting::real("b_initial", "b̂(0)", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("initial θ̂4, inside [theta_b_min[0], theta_b_max[0]]"),
        EPS1,
        EPS2,
        DIFFERENTIATOR,
        OBSERVER_PARAM,
        AXES,
        Setting::choice(
            "projection",
            "projection",
            &[
                Choice {
                    value: "box",
                    label: "box clipping",
                    doc: "the simplification flown in Chapter 5.3.2",
                },
                Choice {
                    value: "superellipsoid",
                    label: "super-ellipsoid",
                    doc: "the smooth projection onto S1, S2 of (5.24)–(5.25)",
                },
            ],
        ),
        Setting::integer("projection_n", "n", 1, 50)
            .doc("exponent of the sets S1, S2, used with projection = superellipsoid")
            .eq("(5.24)–(5.25)"),
    ];

    fn check_relations(&self) -> FieldResult<()> {
        check_boxes(
            self.theta_a_min,
            self.theta_a_max,
            self.theta_b_min,
            self.theta_b_max,
        )?;
        self.differentiator
            .check_param("observer_param", self.observer_param)?;
        if !(self.theta_a_min[0]..=self.theta_a_max[0]).contains(&self.a_initial)
            || !(self.theta_b_min[0]..=self.theta_b_max[0]).contains(&self.b_initial)
        {
            return Err(FieldError::new(
                "a_initial",
                self.a_initial,
                "initial estimates inside theta_a/theta_b boxes",
            ));
        }
        Ok(())
    }
}

impl LyapunovGains {
    /// Observer (filtered derivative, η = 1000 s⁻¹), loop gains (K1, K2, λ,
    /// Q2⁻¹, K3 of (5.18)) and adaptation gains from the three stages of
    /// docs/adaptive.md §8.
    pub fn default_for(inertia: Vec3, motor_time_constant_s: f64) -> LyapunovGains {
        let a = 1.0 / motor_time_constant_s;
        LyapunovGains {
            k1: inertia.map(|j| 80.0 * j),
            k2: inertia.map(|j| 1_800.0 * j),
            lambda_per_s: 120.0,
            q2_inv: inertia.map(|j| 30_000.0 * j),
            // 80 s⁻¹ on b3, as for backstepping (docs/adaptive.md §6).
            k3: [200.0, 200.0, 80.0],
            gamma_a: [6e3, 6e3 / 400.0, 6e3 / 250_000.0],
            gamma_b: [2e5, 2e5 / 400.0, 2e5 / 250_000.0],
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
            // The backward difference ηT = 2 at the 2 ms control period: the
            // discrete Levant differentiator's O(L T) error lost (§8, §9).
            differentiator: Differentiator::Filtered,
            observer_param: 1000.0,
            axes: Axes::Flip,
            projection: Projection::Box,
            projection_n: 4,
        }
    }

    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// State of (5.18) per axis.
#[derive(Debug, Clone)]
pub struct LyapunovController {
    g: LyapunovGains,
    inertia: Vec3,
    v: Vec3,
    /// θ̂ per axis: [θ1..θ3 | θ4..θ6].
    theta: [[f64; 6]; 3],
    observer: TorqueObserver,
    lo: [f64; 6],
    hi: [f64; 6],
    // Last values for the internals.
    tau: Vec3,
    z: Vec3,
    a_hat: Vec3,
    b_hat: Vec3,
}

impl LyapunovController {
    pub fn new(g: LyapunovGains, nominal_inertia: Vec3) -> Self {
        let mut lo = [0.0; 6];
        let mut hi = [0.0; 6];
        lo[..3].copy_from_slice(&g.theta_a_min);
        hi[..3].copy_from_slice(&g.theta_a_max);
        lo[3..].copy_from_slice(&g.theta_b_min);
        hi[3..].copy_from_slice(&g.theta_b_max);
        let observer = TorqueObserver::new(g.differentiator, g.observer_param, nominal_inertia);
        let mut c = LyapunovController {
            g,
            inertia: nominal_inertia,
            v: [0.0; 3],
            theta: [[0.0; 6]; 3],
            observer,
            lo,
            hi,
            tau: [0.0; 3],
            z: [0.0; 3],
            a_hat: [0.0; 3],
            b_hat: [0.0; 3],
        };
        c.reset_estimates();
        c
    }

    fn reset_estimates(&mut self) {
        for th in &mut self.theta {
            *th = [self.g.a_initial, 0.0, 0.0, self.g.b_initial, 0.0, 0.0];
        }
    }

    /// θ̂ of axis `i` ([θ1..θ6] of (5.4)–(5.5)).
    pub fn theta(&self, i: usize) -> [f64; 6] {
        self.theta[i]
    }

    /// Filter state v of (4.20).
    pub fn v(&self) -> Vec3 {
        self.v
    }

    /// One step with a measured torque `tau` and ω̇ (for analysis with an
    /// ideal torque sensor); `update` calls it with the observer's estimates.
    pub fn update_with_torque(&mut self, input: &ControlInput, tau: Vec3, omega_dot: Vec3) -> Vec3 {
        let r = input.reference;
        let g = &self.g;
        let omega = input.sensors.gyro_rad_s;
        let e = sub(omega, r.omega_d);
        let (tau_a, tau_a_dot) =
            backstep_terms(self.inertia, e, self.v, tau, r, g.k1, g.k2, g.lambda_per_s);
        let phi = [
            1.0,
            psi(dot(omega, r.axis), g.eps1),
            psi(dot(omega_dot, r.axis), g.eps2),
        ];
        let active = g.axes.active(r);
        let dt = input.dt_s;
        let mut u = tau_a;
        for i in 0..3 {
            let th = &mut self.theta[i];
            let a_hat = (th[0] * phi[0] + th[1] * phi[1] + th[2] * phi[2]).max(g.a_min);
            let b_hat = (th[3] * phi[0] + th[4] * phi[1] + th[5] * phi[2]).max(g.b_min);
            let z = tau[i] - tau_a[i];
            self.a_hat[i] = a_hat;
            self.b_hat[i] = b_hat;
            self.z[i] = z;
            if !active[i] {
                continue;
            }
            u[i] = (a_hat * tau[i] + tau_a_dot[i] - g.q2_inv[i] * e[i] - g.k3[i] * z) / b_hat;
            let q2z = z / g.q2_inv[i];
            let mut ya = [0.0; 3];
            let mut yb = [0.0; 3];
            for k in 0..3 {
                ya[k] = -g.gamma_a[k] * phi[k] * tau[i] * q2z;
                yb[k] = g.gamma_b[k] * phi[k] * u[i] * q2z;
            }
            if g.projection == Projection::Superellipsoid {
                let (sa, sb) = (
                    SuperEllipsoid::in_box(g.theta_a_min, g.theta_a_max, g.projection_n),
                    SuperEllipsoid::in_box(g.theta_b_min, g.theta_b_max, g.projection_n),
                );
                sa.project_rate(&th[..3], &mut ya, &g.gamma_a);
                sb.project_rate(&th[3..], &mut yb, &g.gamma_b);
                for k in 0..3 {
                    th[k] += dt * ya[k];
                    th[k + 3] += dt * yb[k];
                }
                sa.pull_back(&mut th[..3]);
                sb.pull_back(&mut th[3..]);
            } else {
                for k in 0..3 {
                    th[k] += dt * ya[k];
                    th[k + 3] += dt * yb[k];
                }
            }
            project_box(th, &self.lo, &self.hi);
        }
        self.tau = tau;
        advance_v(&mut self.v, e, g.k2, g.lambda_per_s, dt);
        u
    }
}

pub(crate) const LYAPUNOV_INTERNALS: [&str; 33] = [
    "tau_b1_nm",
    "tau_b2_nm",
    "tau_b3_nm",
    "z_b1_nm",
    "z_b2_nm",
    "z_b3_nm",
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

impl Controller for LyapunovController {
    fn name(&self) -> &'static str {
        "lyapunov"
    }

    fn reset(&mut self, input: &ControlInput) {
        self.v = [0.0; 3];
        let r = input.reference;
        self.observer.reset(input.sensors.gyro_rad_s, r.omega_d_dot);
        self.reset_estimates();
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let (wd, tau) = self.observer.update(input.sensors.gyro_rad_s, input.dt_s);
        self.update_with_torque(input, tau, wd)
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &LYAPUNOV_INTERNALS
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.tau);
        out.extend_from_slice(&self.z);
        out.extend_from_slice(&self.a_hat);
        out.extend_from_slice(&self.b_hat);
        for th in &self.theta {
            out.extend_from_slice(th);
        }
        out.extend_from_slice(&self.v);
    }
}

/// ω̇ from a torque: J⁻¹(τ − ω × Jω).
pub fn omega_dot_from_torque(inertia: Vec3, omega: Vec3, tau: Vec3) -> Vec3 {
    let c = cross(omega, hadamard(inertia, omega));
    [
        (tau[0] - c[0]) / inertia[0],
        (tau[1] - c[1]) / inertia[1],
        (tau[2] - c[2]) / inertia[2],
    ]
}
