//! Insect-scale flapping-wing vehicles as data (`assets/vehicles/robobee.toml`,
//! `beeplus.toml`; seed Table 6.1, VEHICLES.md): every value with its unit
//! and its source. [`FlapperFile`] is the file as written, [`Flapper`] the
//! validated SI form, with the per-wing thrust constant k_f derived from the
//! maximum lift at the drive amplitude limit.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::Vec3;
use crate::settings::Setting;
use crate::vehicle::{Quantity, Quantity3, check_quantities, field_from_toml_error};

/// A flapping-wing vehicle file as written (TOML or JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlapperFile {
    pub id: String,
    pub name: String,
    /// 2 (RoboBee: left and right wing) or 4 (Bee+: X layout).
    pub wings: u32,
    pub mass: Quantity,
    pub actuator_mass: Quantity,
    pub wingspan: Quantity,
    pub wing_area: Quantity,
    pub flapping_frequency: Quantity,
    pub max_lift: Quantity,
    pub inertia_diag: Quantity3,
    pub drive_amplitude_max: Quantity,
    pub roll_arm: Quantity,
    pub pitch_arm: Quantity,
    pub yaw_arm: Quantity,
    pub stroke_offset_max: Quantity,
    pub stroke_plane_inclination: Quantity,
    pub wing_drag: Quantity,
    pub wing_height: Quantity,
    pub yaw_damping: Quantity,
}

/// Validated flapping-wing vehicle, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Flapper {
    pub id: String,
    pub name: String,
    pub wings: u32,
    pub mass_kg: f64,
    pub wingspan_m: f64,
    pub flapping_frequency_hz: f64,
    /// Total mean lift at the drive amplitude limit, N.
    pub max_lift_n: f64,
    /// Principal moments of inertia, kg·m².
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub inertia_kg_m2: Vec3,
    /// Drive amplitude limit of each wing's actuator, V.
    pub drive_amplitude_max_v: f64,
    /// k_f = max lift / (wings × drive limit): f_i = k_f v_i (6.4), N/V.
    pub k_f_n_per_v: f64,
    /// k_s = k_f tan(stroke-plane inclination): f_s,i = k_s v_i (6.4), N/V.
    pub k_s_n_per_v: f64,
    /// Lever arms d1, d2, d3 of (6.4), m. For the two-winged robot d2 is the
    /// largest fore-aft shift of the centre of lift (at the offset limit).
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub arms_m: Vec3,
    /// Stroke-offset (DC bias) limit of the two-winged robot's drive, V.
    pub stroke_offset_max_v: f64,
    /// Lumped wing drag b_w, N·s/m.
    pub wing_drag_n_s_per_m: f64,
    /// Height of the wing forces above the centre of mass, m.
    pub wing_height_m: f64,
    /// Yaw damping (flapping counter-torque), N·m·s/rad.
    pub yaw_damping_nm_s: f64,
}

/// The flapping-wing vehicles shipped under `assets/vehicles/`.
const BUILTIN: &[(&str, &str)] = &[
    (
        "robobee",
        include_str!("../../../../assets/vehicles/robobee.toml"),
    ),
    (
        "beeplus",
        include_str!("../../../../assets/vehicles/beeplus.toml"),
    ),
];

/// Ids of the shipped flapping-wing vehicles.
pub fn flapper_ids() -> Vec<&'static str> {
    BUILTIN.iter().map(|(id, _)| *id).collect()
}

/// The shipped flapping-wing vehicle file with this id.
pub fn flapper_file(id: &str) -> FieldResult<FlapperFile> {
    let (_, text) = BUILTIN.iter().find(|(k, _)| *k == id).ok_or_else(|| {
        FieldError::new(
            "vehicle",
            format!("{id:?}"),
            format!("one of {:?}", flapper_ids()),
        )
    })?;
    FlapperFile::from_toml(text)
}

/// The shipped flapping-wing vehicle with this id, validated.
pub fn flapper(id: &str) -> FieldResult<Flapper> {
    flapper_file(id)?.validate()
}

impl FlapperFile {
    /// Parses TOML; unknown and missing fields are errors naming the field.
    pub fn from_toml(text: &str) -> FieldResult<FlapperFile> {
        toml::from_str(text).map_err(|e| {
            let msg = e.message().to_string();
            FieldError::new(field_from_toml_error(&msg), "(file)", msg)
        })
    }

    /// Every quantity of the file: its unit (the file must state exactly
    /// this one) and its allowed range.
    pub const SETTINGS: &'static [Setting] = &[
        Setting::real("mass", "mass", "kg", 0.0, 0.01).exclusive_min(),
        Setting::real("actuator_mass", "actuator mass", "kg", 0.0, 0.01),
        Setting::real("wingspan", "wingspan", "m", 0.0, 0.5).exclusive_min(),
        Setting::real("wing_area", "wing area", "m^2", 0.0, 0.01).exclusive_min(),
        Setting::real(
            "flapping_frequency",
            "flapping frequency",
            "Hz",
            1.0,
            1000.0,
        ),
        Setting::real("max_lift", "maximum lift", "N", 0.0, 1.0)
            .exclusive_min()
            .doc("total mean lift of all wings at the drive amplitude limit"),
        Setting::axes("inertia_diag", "principal inertia", "kg*m^2", 0.0, 1e-3)
            .exclusive_min()
            .log(),
        Setting::real(
            "drive_amplitude_max",
            "drive amplitude limit",
            "V",
            0.0,
            2000.0,
        )
        .exclusive_min(),
        Setting::real("roll_arm", "roll lever arm d1", "m", 0.0, 0.25)
            .exclusive_min()
            .eq("(6.4)"),
        Setting::real("pitch_arm", "pitch lever arm d2", "m", 0.0, 0.25)
            .exclusive_min()
            .eq("(6.4)"),
        Setting::real("yaw_arm", "yaw lever arm d3", "m", 0.0, 0.25).eq("(6.4)"),
        Setting::real("stroke_offset_max", "stroke-offset limit", "V", 0.0, 2000.0),
        Setting::real(
            "stroke_plane_inclination",
            "stroke-plane inclination",
            "deg",
            0.0,
            45.0,
        ),
        Setting::real("wing_drag", "wing drag b_w", "N*s/m", 0.0, 1.0),
        Setting::real("wing_height", "wing height above the CoM", "m", 0.0, 0.25),
        Setting::real("yaw_damping", "yaw damping", "N*m*s/rad", 0.0, 1.0),
    ];

    /// Checks units, ranges and the relations of the wing layout; returns
    /// the SI form.
    pub fn validate(&self) -> FieldResult<Flapper> {
        if self.id.is_empty()
            || !self
                .id
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            return Err(FieldError::new(
                "id",
                format!("{:?}", self.id),
                "non-empty, letters, digits, '-' and '_'",
            ));
        }
        if self.wings != 2 && self.wings != 4 {
            return Err(FieldError::new("wings", self.wings, "2 or 4"));
        }
        check_quantities(self, Self::SETTINGS)?;
        let inclination = self.stroke_plane_inclination.value.to_radians();
        if self.wings == 4 && (inclination <= 0.0 || self.yaw_arm.value <= 0.0) {
            return Err(FieldError::new(
                "stroke_plane_inclination.value",
                self.stroke_plane_inclination.value,
                "greater than 0 deg with a yaw_arm greater than 0 m for four wings: \
                 (6.4) needs k_s d3 > 0 to be invertible",
            ));
        }
        if self.wings == 2 && self.stroke_offset_max.value <= 0.0 {
            return Err(FieldError::new(
                "stroke_offset_max.value",
                self.stroke_offset_max.value,
                "greater than 0 V for two wings (pitch comes from the stroke offset)",
            ));
        }
        let k_f = self.max_lift.value / (f64::from(self.wings) * self.drive_amplitude_max.value);
        Ok(Flapper {
            id: self.id.clone(),
            name: self.name.clone(),
            wings: self.wings,
            mass_kg: self.mass.value,
            wingspan_m: self.wingspan.value,
            flapping_frequency_hz: self.flapping_frequency.value,
            max_lift_n: self.max_lift.value,
            inertia_kg_m2: self.inertia_diag.value,
            drive_amplitude_max_v: self.drive_amplitude_max.value,
            k_f_n_per_v: k_f,
            k_s_n_per_v: k_f * inclination.tan(),
            arms_m: [
                self.roll_arm.value,
                self.pitch_arm.value,
                self.yaw_arm.value,
            ],
            stroke_offset_max_v: self.stroke_offset_max.value,
            wing_drag_n_s_per_m: self.wing_drag.value,
            wing_height_m: self.wing_height.value,
            yaw_damping_nm_s: self.yaw_damping.value,
        })
    }
}

impl Flapper {
    /// Weight m g, N.
    pub fn weight_n(&self, gravity_m_s2: f64) -> f64 {
        self.mass_kg * gravity_m_s2
    }

    /// Most lift over weight.
    pub fn lift_to_weight(&self, gravity_m_s2: f64) -> f64 {
        self.max_lift_n / self.weight_n(gravity_m_s2)
    }

    /// Angular flapping frequency, rad/s.
    pub fn flapping_rad_s(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.flapping_frequency_hz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_vehicles_validate_with_table_6_1() {
        let bee = flapper("beeplus").unwrap();
        assert_eq!(bee.wings, 4);
        assert_eq!(bee.mass_kg, 95e-6);
        assert_eq!(bee.flapping_frequency_hz, 100.0);
        // k_f from the maximum lift at the drive limit: 1.4 mN / (4 × 250 V).
        assert!((bee.k_f_n_per_v - 1.4e-6).abs() < 1e-15);
        assert!(bee.k_s_n_per_v > 0.0);
        let rb = flapper("robobee").unwrap();
        assert_eq!(rb.wings, 2);
        assert!((rb.k_f_n_per_v - 2.6e-6).abs() < 1e-15);
        assert_eq!(rb.k_s_n_per_v, 0.0);
        // Both robots lift more than their weight (Table 6.1).
        for v in [&bee, &rb] {
            assert!(v.lift_to_weight(9.81) > 1.4, "{}", v.id);
        }
    }

    #[test]
    fn bad_values_are_rejected_naming_the_field() {
        let text = include_str!("../../../../assets/vehicles/beeplus.toml");
        let err = FlapperFile::from_toml(&text.replace("wings = 4", "wings = 3"))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "wings");
        let err = FlapperFile::from_toml(&text.replace("value = 10.0\n", "value = 0.0\n"))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "stroke_plane_inclination.value", "{err}");
        let err = FlapperFile::from_toml(&text.replace("unit = \"Hz\"", "unit = \"1/s\""))
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "flapping_frequency.unit");
        let err = FlapperFile::from_toml(&text.replace("[wing_drag]", "[wing_dragg]")).unwrap_err();
        assert_eq!(err.field, "wing_dragg", "{err}");
        assert_eq!(flapper("bumblebee").unwrap_err().field, "vehicle");
    }
}
