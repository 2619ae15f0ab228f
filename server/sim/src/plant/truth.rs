//! Model error: how the truth the plant flies differs from the nominal
//! vehicle the controllers, the allocator and the certificates are built
//! from (the `truth` section of a run configuration). Every setting's
//! default is "no error", so a run without a `truth` section flies exactly
//! the nominal vehicle.
//!
//! Body effects (every actuator model): inertia scale and products of
//! inertia in (2.3), mass in (2.1), the centre-of-mass offset (the thrust's
//! moment about the true CoM) and body drag. Rotor effects (the rotor-level
//! truth only): per-motor k_f and motor time constant, battery voltage sag,
//! rotor drag (H-force), the edgewise inflow term of (4.7)–(4.10) and the
//! rotor gyroscopic torque. Typical values with their sources are in
//! `assets/uncertainty/crazyflie-typical.toml`.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::{Mat3, Vec3};
use crate::settings::{Described, Setting, validate};
use crate::vehicle::Vehicle;

/// How the truth differs from the nominal vehicle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct TruthConfig {
    /// Truth principal moments as multiples of the nominal J (per axis).
    #[serde(default = "ones3")]
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub inertia_scale: Vec3,
    /// Off-diagonal entries [J12, J13, J23] of the truth inertia tensor,
    /// kg·m² (the nominal vehicle is principal-axis).
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub inertia_products_kg_m2: Vec3,
    /// Truth mass as a multiple of the nominal mass.
    #[serde(default = "one")]
    pub mass_scale: f64,
    /// Centre of mass relative to the rotor plane's centre, body frame, m.
    #[serde(default)]
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub com_offset_m: Vec3,
    /// Per-rotor thrust (and drag-moment) coefficient as a multiple of k_f.
    #[serde(default = "ones4")]
    pub thrust_coefficient_scale: [f64; 4],
    /// Per-motor time constant as a multiple of the vehicle's.
    #[serde(default = "ones4")]
    pub motor_time_constant_scale: [f64; 4],
    /// Fraction of the battery voltage lost from the hover draw to full
    /// collective thrust.
    #[serde(default)]
    pub battery_sag_fraction: f64,
    /// Rotor drag (H-force) coefficient k_h: F_i = −k_h Ω_i v_edge,i, kg/rad.
    #[serde(default)]
    pub rotor_drag_kg_per_rad: f64,
    /// The edgewise (V cos α)² term of the induced-velocity relation (4.7)–(4.10).
    #[serde(default)]
    pub edgewise_inflow: bool,
    /// The rotors' gyroscopic torque −ω × Σ h_i on the body.
    #[serde(default)]
    pub rotor_gyroscopic: bool,
    /// Body drag area C_D·A: F = −½ ρ C_D A |v| v, m².
    #[serde(default)]
    pub body_drag_area_m2: f64,
}

fn one() -> f64 {
    1.0
}
fn ones3() -> Vec3 {
    [1.0; 3]
}
fn ones4() -> [f64; 4] {
    [1.0; 4]
}

impl Default for TruthConfig {
    fn default() -> Self {
        TruthConfig {
            inertia_scale: ones3(),
            inertia_products_kg_m2: [0.0; 3],
            mass_scale: one(),
            com_offset_m: [0.0; 3],
            thrust_coefficient_scale: ones4(),
            motor_time_constant_scale: ones4(),
            battery_sag_fraction: 0.0,
            rotor_drag_kg_per_rad: 0.0,
            edgewise_inflow: false,
            rotor_gyroscopic: false,
            body_drag_area_m2: 0.0,
        }
    }
}

/// Settings that act on the rotor-level truth only.
pub const ROTOR_ONLY: &[&str] = &[
    "thrust_coefficient_scale",
    "motor_time_constant_scale",
    "battery_sag_fraction",
    "rotor_drag_kg_per_rad",
    "edgewise_inflow",
    "rotor_gyroscopic",
];

impl Described for TruthConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::axes("inertia_scale", "inertia scale (truth / nominal)", "", 0.5, 2.0)
            .doc("truth principal moments of inertia as multiples of the nominal vehicle's")
            .eq("(2.3)"),
        Setting::axes(
            "inertia_products_kg_m2",
            "products of inertia [J12, J13, J23]",
            "kg*m^2",
            -1e-3,
            1e-3,
        )
        .doc("off-diagonal entries of the truth inertia tensor; the tensor must stay positive definite")
        .eq("(2.3)"),
        Setting::real("mass_scale", "mass scale (truth / nominal)", "", 0.5, 2.0)
            .doc("truth mass as a multiple of the nominal mass")
            .eq("(2.1)"),
        Setting::axes("com_offset_m", "centre-of-mass offset", "m", -0.02, 0.02)
            .doc("true centre of mass relative to the centre of the rotor plane, body frame; the thrust then has a moment −c × F about it")
            .eq("(2.3)"),
        Setting::array(
            "thrust_coefficient_scale",
            "rotor k_f scale (rotors 1–4)",
            "",
            &[4],
            0.5,
            1.5,
        )
        .doc("per-rotor thrust and drag-moment coefficients as multiples of the nominal k_f (rotor truth only); the allocator keeps the nominal k_f")
        .eq("(4.13)"),
        Setting::array(
            "motor_time_constant_scale",
            "motor time-constant scale (motors 1–4)",
            "",
            &[4],
            0.25,
            4.0,
        )
        .doc("per-motor time constant as a multiple of the vehicle's (rotor truth only)")
        .eq("(4.12)"),
        Setting::real("battery_sag_fraction", "battery sag, hover to full thrust", "", 0.0, 0.5)
            .doc("fraction of the battery voltage lost from the hover draw (where the nominal drive holds its command) to full collective thrust, linear in the thrust drawn; the effective speed command and the reachable speed scale with the voltage (rotor truth only)")
            .eq("(4.12)"),
        Setting::real("rotor_drag_kg_per_rad", "rotor drag (H-force) k_h", "kg/rad", 0.0, 1e-5)
            .doc("in-plane force −k_h Ω_i v_edge,i at each hub against its edgewise velocity (rotor truth only)"),
        Setting::flag("edgewise_inflow", "edgewise inflow")
            .doc("the induced velocity solves T = 2ρA v_i √((V sinα + v_i)² + (V cosα)²) with the hub's edgewise speed, in climb and hover (rotor truth only)")
            .eq("(4.7)–(4.10)"),
        Setting::flag("rotor_gyroscopic", "rotor gyroscopic torque")
            .doc("the torque −ω × Σ J_r σ_i Ω_i b3 of the spinning rotors on the body (rotor truth only)")
            .eq("(2.3)"),
        Setting::real("body_drag_area_m2", "body drag area C_D·A", "m^2", 0.0, 0.1)
            .doc("translational drag −½ ρ C_D A |v| v on the body, still air")
            .eq("(2.1)"),
    ];
}

impl TruthConfig {
    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }

    /// Whether any setting differs from "no error".
    pub fn is_nominal(&self) -> bool {
        *self == TruthConfig::default()
    }

    /// Whether any body-level setting differs from "no error".
    pub fn has_body_effects(&self) -> bool {
        let d = TruthConfig::default();
        self.inertia_scale != d.inertia_scale
            || self.inertia_products_kg_m2 != d.inertia_products_kg_m2
            || self.mass_scale != d.mass_scale
            || self.com_offset_m != d.com_offset_m
            || self.body_drag_area_m2 != d.body_drag_area_m2
    }

    /// The truth inertia tensor of vehicle `v`; an error naming
    /// `inertia_products_kg_m2` when it is not positive definite.
    pub fn inertia(&self, v: &Vehicle) -> FieldResult<Mat3> {
        let [a, b, c] = v.inertia_kg_m2;
        let s = self.inertia_scale;
        let [p12, p13, p23] = self.inertia_products_kg_m2;
        let j = [
            [a * s[0], p12, p13],
            [p12, b * s[1], p23],
            [p13, p23, c * s[2]],
        ];
        // Sylvester's criterion: every leading principal minor positive.
        let m2 = j[0][0] * j[1][1] - p12 * p12;
        if m2 <= 0.0 || det3(&j) <= 0.0 {
            return Err(FieldError::new(
                "inertia_products_kg_m2",
                format!("{:?}", self.inertia_products_kg_m2),
                format!(
                    "products that keep the truth inertia tensor positive definite (its diagonal is {:?} kg*m^2)",
                    [j[0][0], j[1][1], j[2][2]]
                ),
            ));
        }
        Ok(j)
    }

    /// The deviations in effect, setting by setting (what a run reports as
    /// its truth against the nominal vehicle); `rotor` says whether the
    /// rotor-level truth flies (the rotor-only settings apply then only).
    pub fn deviations(&self, rotor: bool) -> FieldResult<Vec<TruthDeviation>> {
        let value = crate::settings::serialised(self)?;
        let default = crate::settings::serialised(&TruthConfig::default())?;
        Ok(Self::SETTINGS
            .iter()
            .filter(|s| value[s.name] != default[s.name])
            .map(|s| TruthDeviation {
                setting: s.name.to_string(),
                label: s.label.to_string(),
                unit: s.unit.to_string(),
                value: value[s.name].clone(),
                nominal: default[s.name].clone(),
                applied: rotor || !ROTOR_ONLY.contains(&s.name),
            })
            .collect())
    }
}

/// One truth setting that differs from the nominal vehicle, as a run
/// reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct TruthDeviation {
    /// The setting's name in the `truth` section.
    pub setting: String,
    pub label: String,
    pub unit: String,
    /// The truth's value.
    pub value: serde_json::Value,
    /// The value with no model error.
    pub nominal: serde_json::Value,
    /// False for a rotor-level setting on a truth without rotors (ignored).
    pub applied: bool,
}

/// Determinant of a 3×3 matrix.
pub(crate) fn det3(m: &Mat3) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Inverse of a 3×3 matrix with a non-zero determinant (adjugate / det).
pub(crate) fn inv3(m: &Mat3) -> Mat3 {
    let d = det3(m);
    let c =
        |r0: usize, c0: usize, r1: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    [
        [c(1, 1, 2, 2) / d, -c(0, 1, 2, 2) / d, c(0, 1, 1, 2) / d],
        [-c(1, 0, 2, 2) / d, c(0, 0, 2, 2) / d, -c(0, 0, 1, 2) / d],
        [c(1, 0, 2, 1) / d, -c(0, 0, 2, 1) / d, c(0, 0, 1, 1) / d],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    #[test]
    fn default_is_nominal_and_reports_nothing() {
        let t = TruthConfig::default();
        assert!(t.is_nominal() && !t.has_body_effects());
        t.validate().unwrap();
        assert!(t.deviations(true).unwrap().is_empty());
    }

    #[test]
    fn out_of_range_settings_are_refused_by_name() {
        let mut t = TruthConfig::default();
        t.thrust_coefficient_scale[2] = 1.7;
        let e = t.validate().unwrap_err();
        assert_eq!(e.field, "thrust_coefficient_scale[2]");
        assert!(e.allowed.contains("1.5"), "{e:?}");
        let t = TruthConfig {
            mass_scale: 0.1,
            ..Default::default()
        };
        assert_eq!(t.validate().unwrap_err().field, "mass_scale");
    }

    #[test]
    fn inertia_must_stay_positive_definite() {
        let v = builtin("crazyflie2").unwrap();
        let mut t = TruthConfig {
            inertia_products_kg_m2: [0.83e-6, 0.72e-6, 1.80e-6],
            ..Default::default()
        };
        let j = t.inertia(&v).unwrap();
        let ji = inv3(&j);
        for r in 0..3 {
            for c in 0..3 {
                let p: f64 = (0..3).map(|k| j[r][k] * ji[k][c]).sum();
                assert!((p - f64::from(r == c)).abs() < 1e-12, "{r},{c}: {p}");
            }
        }
        t.inertia_products_kg_m2 = [2e-5, 0.0, 0.0];
        assert_eq!(t.inertia(&v).unwrap_err().field, "inertia_products_kg_m2");
    }

    #[test]
    fn deviations_mark_rotor_settings_ignored_without_rotors() {
        let t = TruthConfig {
            mass_scale: 1.1,
            rotor_gyroscopic: true,
            ..Default::default()
        };
        let d = t.deviations(false).unwrap();
        assert_eq!(d.len(), 2);
        assert!(d.iter().any(|x| x.setting == "mass_scale" && x.applied));
        assert!(
            d.iter()
                .any(|x| x.setting == "rotor_gyroscopic" && !x.applied)
        );
    }
}
