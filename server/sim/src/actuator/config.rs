//! The serialisable choice of actuator truth model and its parameters
//! (`plant.actuator` of a run configuration), with the defaults of each
//! model for a vehicle.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult, check_positive, check_range};
use crate::math::Vec3;
use crate::vehicle::Vehicle;

/// Which actuator model is the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActuatorConfig {
    /// τ = commanded torque, f = commanded thrust.
    Ideal,
    /// LTI lag (4.15): τ̇ = −A τ + B u per axis (1/s).
    Lti { a_per_s: Vec3, b_per_s: Vec3 },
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

    pub(crate) fn validate(&self) -> FieldResult<()> {
        let pos = |f: &str, x: f64| check_positive(f, x, 1e4, "1/s").map(|_| ());
        match self {
            ActuatorConfig::Ideal | ActuatorConfig::Rotor => Ok(()),
            ActuatorConfig::Lti { a_per_s, b_per_s } => {
                for i in 0..3 {
                    pos(&format!("a_per_s[{i}]"), a_per_s[i])?;
                    pos(&format!("b_per_s[{i}]"), b_per_s[i])?;
                }
                Ok(())
            }
            ActuatorConfig::Ltv4 {
                theta,
                a_min_per_s,
                b_min_per_s,
            } => {
                for (i, row) in theta.iter().enumerate() {
                    for (j, x) in row.iter().enumerate() {
                        check_range(&format!("theta[{i}][{j}]"), *x, -1e4, 1e4, "")?;
                    }
                }
                pos("a_min_per_s", *a_min_per_s)?;
                pos("b_min_per_s", *b_min_per_s)
            }
            ActuatorConfig::Ltv5 {
                theta,
                eps1,
                eps2,
                a_min_per_s,
                b_min_per_s,
            } => {
                for (j, x) in theta.iter().enumerate() {
                    check_range(&format!("theta[{j}]"), *x, -1e4, 1e4, "")?;
                }
                check_positive("eps1", *eps1, 100.0, "s/rad")?;
                check_positive("eps2", *eps2, 100.0, "s^2/rad")?;
                pos("a_min_per_s", *a_min_per_s)?;
                pos("b_min_per_s", *b_min_per_s)
            }
        }
    }
}
