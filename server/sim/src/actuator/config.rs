//! The serialisable choice of actuator truth model and its parameters
//! (`plant.actuator` of a run configuration), with the defaults of each
//! model for a vehicle.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::Vec3;
use crate::settings::{Choice, Setting};
use crate::vehicle::Vehicle;

/// Which actuator model is the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActuatorConfig {
    /// τ = commanded torque, f = commanded thrust.
    Ideal,
    /// LTI lag (4.15): τ̇ = −A τ + B u per axis (1/s).
    Lti {
        #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
        a_per_s: Vec3,
        #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
        b_per_s: Vec3,
    },
    /// LTV Chapter-4 form (4.4)–(4.6): a_i = θ_i1 + θ_i2 ω_di + θ_i3 ω̇_di,
    /// b_i = θ_i4 + θ_i5 ω_di + θ_i6 ω̇_di, clipped below at a_min, b_min.
    Ltv4 {
        theta: [[f64; 6]; 3],
        a_min_per_s: f64,
        b_min_per_s: f64,
    },
    /// LTV Chapter-5 form (5.4)–(5.7): per axis a = θ1 + θ2 ψ1(ω_a) + θ3 ψ2(ω̇_a),
    /// b = θ4 + θ5 ψ1(ω_a) + θ6 ψ2(ω̇_a), ψ_k(x) = x/√(1 + ε_k² x²),
    /// ω_a = ωᵀ a_f, ω̇_a = ω̇ᵀ a_f (true values), clipped below at a_min, b_min.
    Ltv5 {
        theta: [f64; 6],
        eps1: f64,
        eps2: f64,
        a_min_per_s: f64,
        b_min_per_s: f64,
    },
    /// Four rotors with inflow-dependent aerodynamics and motor dynamics
    /// ([`Rotors`](super::Rotors)). The default truth.
    Rotor,
}

impl ActuatorConfig {
    /// Short name used by the CLI (`ideal|lti|ltv4|ltv5|rotor`).
    pub fn short_name(&self) -> &'static str {
        match self {
            ActuatorConfig::Ideal => "ideal",
            ActuatorConfig::Lti { .. } => "lti",
            ActuatorConfig::Ltv4 { .. } => "ltv4",
            ActuatorConfig::Ltv5 { .. } => "ltv5",
            ActuatorConfig::Rotor => "rotor",
        }
    }

    /// The model with this short name and default parameters for `v`.
    pub fn default_named(name: &str, v: &Vehicle) -> FieldResult<ActuatorConfig> {
        let a = 1.0 / v.motor_time_constant_s;
        Ok(match name {
            "ideal" => ActuatorConfig::Ideal,
            "lti" => ActuatorConfig::Lti {
                a_per_s: [a; 3],
                b_per_s: [a; 3],
            },
            // Defaults: the lag slows with flipping speed and the gain drops
            // (rotor thrust coefficients fall with the inflow), Chapter 4.1.3.
            "ltv4" => ActuatorConfig::Ltv4 {
                theta: [
                    [a, -0.25, -2e-4, a, -0.4, 0.0],
                    [a, -0.25, -2e-4, a, -0.4, 0.0],
                    [a, 0.0, 0.0, a, 0.0, 0.0],
                ],
                a_min_per_s: 0.3 * a,
                b_min_per_s: 0.3 * a,
            },
            "ltv5" => ActuatorConfig::Ltv5 {
                theta: [a, -0.8, -0.002, a, -1.2, 0.0],
                eps1: 0.05,
                eps2: 0.002,
                a_min_per_s: 0.3 * a,
                b_min_per_s: 0.3 * a,
            },
            "rotor" => ActuatorConfig::Rotor,
            other => {
                return Err(FieldError::new(
                    "plant.actuator.kind",
                    format!("{other:?}"),
                    "one of ideal, lti, ltv4, ltv5, rotor",
                ));
            }
        })
    }

    /// Every actuator kind, as the `kind` of the JSON.
    pub const KINDS: &'static [Choice] = &[
        Choice {
            value: "ideal",
            label: "ideal",
            doc: "τ and f as commanded",
        },
        Choice {
            value: "lti",
            label: "LTI lag",
            doc: "τ̇ = −A τ + B u per axis (4.15)",
        },
        Choice {
            value: "ltv4",
            label: "LTV (Chapter 4)",
            doc: "a, b linear in ω_d, ω̇_d (4.4)–(4.6)",
        },
        Choice {
            value: "ltv5",
            label: "LTV (Chapter 5)",
            doc: "a, b through ψ1(ω_a), ψ2(ω̇_a) (5.4)–(5.7)",
        },
        Choice {
            value: "rotor",
            label: "rotor level",
            doc: "four rotors with inflow-dependent aerodynamics and motor dynamics (the default)",
        },
    ];

    /// The settings of the actuator kind `kind` (without `kind` itself).
    pub fn settings_of(kind: &str) -> Option<&'static [Setting]> {
        const RATE: Setting = Setting::axes("a_per_s", "A", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log();
        const A_MIN: Setting = Setting::real("a_min_per_s", "a_min", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("a(t) is clipped below at a_min");
        const B_MIN: Setting = Setting::real("b_min_per_s", "b_min", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("b(t) is clipped below at b_min");
        const LTI: &[Setting] = &[
            RATE.doc("lag per axis").eq("(4.15)"),
            Setting {
                name: "b_per_s",
                label: "B",
                ..RATE
            }
            .doc("input gain per axis")
            .eq("(4.15)"),
        ];
        const LTV4: &[Setting] = &[
            Setting::array("theta", "θ (rows b1, b2, b3)", "", &[3, 6], -1e4, 1e4)
                .doc("per axis [θ1 … θ6]: a = θ1 + θ2 ω_d + θ3 ω̇_d, b = θ4 + θ5 ω_d + θ6 ω̇_d")
                .eq("(4.4)–(4.6)"),
            A_MIN,
            B_MIN,
        ];
        const LTV5: &[Setting] = &[
            Setting::array("theta", "θ", "", &[6], -1e4, 1e4)
                .doc("a = θ1 + θ2 ψ1 + θ3 ψ2, b = θ4 + θ5 ψ1 + θ6 ψ2")
                .eq("(5.4)–(5.5)"),
            Setting::real("eps1", "ε1", "s/rad", 0.0, 100.0)
                .exclusive_min()
                .log()
                .eq("(5.6)"),
            Setting::real("eps2", "ε2", "s^2/rad", 0.0, 100.0)
                .exclusive_min()
                .log()
                .eq("(5.7)"),
            A_MIN,
            B_MIN,
        ];
        Some(match kind {
            "ideal" | "rotor" => &[],
            "lti" => LTI,
            "ltv4" => LTV4,
            "ltv5" => LTV5,
            _ => return None,
        })
    }

    pub(crate) fn validate(&self) -> FieldResult<()> {
        let value = crate::settings::serialised(self)?;
        let settings = Self::settings_of(self.short_name()).unwrap_or(&[]);
        crate::settings::check_object(settings, &value)
    }
}
