//! The linear aerobatic controller (2.12):
//! τ = −[K_P + (λs/(s+λ)) K_I] e_ω + τ_d,  τ_d = J ω̇_d + ω_d × J ω_d (2.15),
//! realised in the state-space form (2.19)–(2.20):
//! τ − τ_d = −(K_P + λK_I) e_ω + v,  v̇ = −λ v + λ² K_I e_ω.
//!
//! # Discretisation
//! The controller runs at the control rate with e_ω held between samples
//! (the gyro is sampled and held), so the filter state is advanced with the
//! exact zero-order-hold solution of v̇ = −λv + λ²K_I e:
//! v[k+1] = φ v[k] + (1 − φ) λ K_I e[k],  φ = exp(−λ T_c).
//! This keeps the filter's DC gain (λK_I, which cancels the direct λK_I term
//! so that a constant error sees only K_P) and is unconditionally stable for
//! any λT_c, unlike forward Euler. The output at sample k uses v[k].

use serde::{Deserialize, Serialize};

use super::{ControlInput, Controller};
use crate::error::FieldResult;
use crate::math::{Vec3, add, cross, hadamard, sub};
use crate::settings::{Described, Setting, validate};

/// Gains of (2.12), diagonal matrices as vectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct LinearGains {
    /// K_P = diag(k_P), N·m·s/rad (torque per angular-velocity error).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k_p: Vec3,
    /// K_I = diag(k_I), N·m·s²/rad = kg·m² (torque per angular-acceleration error).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub k_i: Vec3,
    /// Filter pole λ, 1/s.
    pub lambda_per_s: f64,
}

impl Described for LinearGains {
    const SETTINGS: &'static [Setting] = &[
        Setting::axes("k_p", "K_P", "N*m*s/rad", 0.0, 1.0)
            .log()
            .doc("angular-velocity error gain")
            .eq("(2.12)"),
        Setting::axes("k_i", "K_I", "kg*m^2", 0.0, 0.01)
            .log()
            .doc("filtered angular-acceleration error gain")
            .eq("(2.12)"),
        Setting::real("lambda_per_s", "λ", "1/s", 0.0, 5000.0)
            .exclusive_min()
            .log()
            .doc("pole of the filter λs/(s+λ)")
            .eq("(2.12)"),
    ];
}

impl LinearGains {
    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// State of (2.12) in discrete time.
#[derive(Debug, Clone)]
pub struct LinearController {
    gains: LinearGains,
    inertia: Vec3,
    v: Vec3,
}

impl LinearController {
    pub fn new(gains: LinearGains, nominal_inertia: Vec3) -> Self {
        LinearController {
            gains,
            inertia: nominal_inertia,
            v: [0.0; 3],
        }
    }

    /// Reference torque (2.15) with the nominal inertia.
    pub fn reference_torque(inertia: Vec3, omega_d: Vec3, omega_d_dot: Vec3) -> Vec3 {
        add(
            hadamard(inertia, omega_d_dot),
            cross(omega_d, hadamard(inertia, omega_d)),
        )
    }
}

impl Controller for LinearController {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn reset(&mut self, _input: &ControlInput) {
        self.v = [0.0; 3];
    }

    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let r = input.reference;
        let e = sub(input.sensors.gyro_rad_s, r.omega_d);
        let tau_d = Self::reference_torque(self.inertia, r.omega_d, r.omega_d_dot);
        let g = &self.gains;
        let phi = (-g.lambda_per_s * input.dt_s).exp();
        let mut tau = [0.0; 3];
        for i in 0..3 {
            tau[i] = -(g.k_p[i] + g.lambda_per_s * g.k_i[i]) * e[i] + self.v[i] + tau_d[i];
            self.v[i] = phi * self.v[i] + (1.0 - phi) * g.lambda_per_s * g.k_i[i] * e[i];
        }
        tau
    }

    fn internal_names(&self) -> &'static [&'static str] {
        &["v_b1_nm", "v_b2_nm", "v_b3_nm"]
    }

    fn internals(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.v);
    }
}
