//! Vehicle parameters as data (`assets/vehicles/*.toml`, VEHICLES.md): every
//! value with its unit and its source. [`VehicleFile`] is the file as
//! written; [`Vehicle`] is the validated, SI-only form the simulator uses.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::Vec3;
use crate::settings::Setting;

/// A scalar with its unit and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Quantity {
    pub value: f64,
    pub unit: String,
    pub source: String,
}

/// A 3-vector with its unit and where it comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Quantity3 {
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub value: Vec3,
    pub unit: String,
    pub source: String,
}

/// A vehicle file as written (TOML or JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    pub id: String,
    pub name: String,
    pub mass: Quantity,
    pub tip_to_tip: Quantity,
    pub arm_length: Quantity,
    pub inertia_diag: Quantity3,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_products: Option<Quantity3>,
    pub thrust_coefficient: Quantity,
    pub drag_torque_ratio: Quantity,
    pub thrust_to_weight: Quantity,
    pub motor_time_constant: Quantity,
    pub rotor_inertia: Quantity,
    pub rotor_radius: Quantity,
    pub rotor_solidity: Quantity,
    pub blade_lift_slope: Quantity,
    pub gyro_range: Quantity,
    pub control_rate: Quantity,
}

/// Validated vehicle parameters, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Vehicle {
    pub id: String,
    pub name: String,
    pub mass_kg: f64,
    pub tip_to_tip_m: f64,
    /// Centre of mass to motor axis, m.
    pub arm_length_m: f64,
    /// Principal moments of inertia, kg·m².
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
    pub inertia_kg_m2: Vec3,
    /// k_f in T = k_f Ω² at hover, N/(rad/s)².
    pub thrust_coefficient_n_per_rad2_s2: f64,
    /// k_m = Q/T at hover, m.
    pub drag_torque_ratio_m: f64,
    pub thrust_to_weight: f64,
    pub motor_time_constant_s: f64,
    pub rotor_inertia_kg_m2: f64,
    pub rotor_radius_m: f64,
    pub rotor_solidity: f64,
    pub blade_lift_slope_per_rad: f64,
    pub gyro_range_rad_s: f64,
    pub control_rate_hz: f64,
}

/// The vehicles shipped under `assets/vehicles/`.
const BUILTIN: &[(&str, &str)] = &[
    (
        "crazyflie1",
        include_str!("../../../../assets/vehicles/crazyflie1.toml"),
    ),
    (
        "crazyflie2",
        include_str!("../../../../assets/vehicles/crazyflie2.toml"),
    ),
];

/// Ids of the shipped vehicles.
pub fn builtin_ids() -> Vec<&'static str> {
    BUILTIN.iter().map(|(id, _)| *id).collect()
}

/// The shipped vehicle file with this id.
pub fn builtin_file(id: &str) -> FieldResult<VehicleFile> {
    let (_, text) = BUILTIN.iter().find(|(k, _)| *k == id).ok_or_else(|| {
        FieldError::new(
            "vehicle",
            format!("{id:?}"),
            format!("one of {:?}", builtin_ids()),
        )
    })?;
    VehicleFile::from_toml(text)
}

/// The shipped vehicle with this id, validated (parsed once per process).
pub fn builtin(id: &str) -> FieldResult<Vehicle> {
    static PARSED: std::sync::OnceLock<Vec<FieldResult<Vehicle>>> = std::sync::OnceLock::new();
    let all = PARSED.get_or_init(|| {
        BUILTIN
            .iter()
            .map(|(k, _)| builtin_file(k).and_then(|f| f.validate()))
            .collect()
    });
    match BUILTIN.iter().position(|(k, _)| *k == id) {
        Some(i) => all[i].clone(),
        None => builtin_file(id)?.validate(),
    }
}

impl VehicleFile {
    /// Parses TOML; unknown fields and missing ones are errors naming the field.
    pub fn from_toml(text: &str) -> FieldResult<VehicleFile> {
        toml::from_str(text).map_err(|e| {
            let msg = e.message().to_string();
            FieldError::new(field_from_toml_error(&msg), "(file)", msg)
        })
    }

    /// Every quantity of the file: its unit (the file must state exactly
    /// this one) and its allowed range.
    pub const SETTINGS: &'static [Setting] = &[
        Setting::real("mass", "mass", "kg", 0.0, 100.0).exclusive_min(),
        Setting::real("tip_to_tip", "tip to tip", "m", 0.0, 10.0).exclusive_min(),
        Setting::real("arm_length", "arm length", "m", 0.0, 5.0)
            .exclusive_min()
            .doc("centre of mass to motor axis"),
        Setting::axes("inertia_diag", "principal inertia", "kg*m^2", 0.0, 100.0)
            .exclusive_min()
            .log()
            .doc("J1, J2, J3: below 100 and satisfying the triangle inequality"),
        Setting::axes(
            "inertia_products",
            "products of inertia",
            "kg*m^2",
            -100.0,
            100.0,
        )
        .doc("J12, J13, J23 (optional; stored for reference, the plant uses the diagonal)"),
        Setting::real("thrust_coefficient", "k_f", "N/(rad/s)^2", 0.0, 1.0)
            .exclusive_min()
            .log()
            .doc("T = k_f Ω² at hover"),
        Setting::real("drag_torque_ratio", "k_m", "m", 0.0, 1.0)
            .exclusive_min()
            .log()
            .doc("Q/T at hover"),
        Setting::real("thrust_to_weight", "thrust / weight", "1", 1.0, 20.0).exclusive_min(),
        Setting::real("motor_time_constant", "motor time constant", "s", 0.0, 1.0)
            .exclusive_min()
            .log()
            .eq("(4.12)"),
        Setting::real("rotor_inertia", "rotor inertia", "kg*m^2", 0.0, 1.0)
            .exclusive_min()
            .log(),
        Setting::real("rotor_radius", "rotor radius", "m", 0.0, 2.0)
            .exclusive_min()
            .doc("at most half of tip to tip"),
        Setting::real("rotor_solidity", "rotor solidity σ", "1", 0.0, 1.0).exclusive_min(),
        Setting::real("blade_lift_slope", "blade lift slope a", "1/rad", 0.0, 7.0).exclusive_min(),
        Setting::real("gyro_range", "gyro range", "deg/s", 0.0, 20000.0).exclusive_min(),
        Setting::real("control_rate", "control rate", "Hz", 0.0, 10000.0).exclusive_min(),
    ];

    /// Checks units and ranges; returns the SI form.
    pub fn validate(&self) -> FieldResult<Vehicle> {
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
        check_quantities(self, Self::SETTINGS)?;
        for (i, j) in self.inertia_diag.value.iter().enumerate() {
            if *j >= 100.0 {
                return Err(FieldError::new(
                    format!("inertia_diag.value[{i}]"),
                    j,
                    "greater than 0 and below 100 kg*m^2",
                ));
            }
        }
        let [j1, j2, j3] = self.inertia_diag.value;
        if j1 + j2 < j3 || j1 + j3 < j2 || j2 + j3 < j1 {
            return Err(FieldError::new(
                "inertia_diag.value",
                format!("{:?}", self.inertia_diag.value),
                "principal moments satisfying the triangle inequality (J_i + J_j >= J_k)",
            ));
        }
        let (tip, r) = (self.tip_to_tip.value, self.rotor_radius.value);
        if 2.0 * r > tip {
            return Err(FieldError::new(
                "rotor_radius.value",
                r,
                format!("at most half of tip_to_tip ({} m)", tip / 2.0),
            ));
        }
        Ok(Vehicle {
            id: self.id.clone(),
            name: self.name.clone(),
            mass_kg: self.mass.value,
            tip_to_tip_m: tip,
            arm_length_m: self.arm_length.value,
            inertia_kg_m2: self.inertia_diag.value,
            thrust_coefficient_n_per_rad2_s2: self.thrust_coefficient.value,
            drag_torque_ratio_m: self.drag_torque_ratio.value,
            thrust_to_weight: self.thrust_to_weight.value,
            motor_time_constant_s: self.motor_time_constant.value,
            rotor_inertia_kg_m2: self.rotor_inertia.value,
            rotor_radius_m: r,
            rotor_solidity: self.rotor_solidity.value,
            blade_lift_slope_per_rad: self.blade_lift_slope.value,
            gyro_range_rad_s: self.gyro_range.value.to_radians(),
            control_rate_hz: self.control_rate.value,
        })
    }
}

/// Checks every quantity of a serialised vehicle file against `settings`:
/// the unit it states must be exactly the setting's, the value in range.
/// A quantity the file leaves out (an optional one) is skipped.
pub(crate) fn check_quantities<T: Serialize>(file: &T, settings: &[Setting]) -> FieldResult<()> {
    let doc = crate::settings::serialised(file)?;
    for s in settings {
        let Some(q) = doc.get(s.name) else {
            continue;
        };
        if q["unit"].as_str() != Some(s.unit) {
            return Err(FieldError::new(
                format!("{}.unit", s.name),
                format!("{:?}", q["unit"].as_str().unwrap_or_default()),
                format!("\"{}\"", s.unit),
            ));
        }
        let value = Setting {
            name: "value",
            ..*s
        };
        value.check(&q["value"]).map_err(|e| e.within(s.name))?;
    }
    Ok(())
}

/// The field a toml error message names (for [`FieldError`]s).
pub(crate) fn field_from_toml_error(msg: &str) -> String {
    // toml's messages look like "unknown field `foo`, expected ..." or "missing field `bar`".
    if let Some(start) = msg.find('`')
        && let Some(len) = msg[start + 1..].find('`')
    {
        return msg[start + 1..start + 1 + len].to_string();
    }
    "vehicle".to_string()
}

impl Vehicle {
    /// Weight m·g, N.
    pub fn weight_n(&self, gravity_m_s2: f64) -> f64 {
        self.mass_kg * gravity_m_s2
    }

    /// Maximum collective thrust f_max = (T/W)·m·g, N.
    pub fn max_thrust_n(&self, gravity_m_s2: f64) -> f64 {
        self.thrust_to_weight * self.weight_n(gravity_m_s2)
    }

    /// Maximum thrust of one rotor, N.
    pub fn max_rotor_thrust_n(&self, gravity_m_s2: f64) -> f64 {
        self.max_thrust_n(gravity_m_s2) / 4.0
    }

    /// Rotor speed limit from T_max = k_f Ω_max², rad/s.
    pub fn max_rotor_speed_rad_s(&self, gravity_m_s2: f64) -> f64 {
        (self.max_rotor_thrust_n(gravity_m_s2) / self.thrust_coefficient_n_per_rad2_s2).sqrt()
    }

    /// Moment arm of each rotor about b1 and b2 in the X layout, m (l/√2).
    pub fn moment_arm_m(&self) -> f64 {
        self.arm_length_m * std::f64::consts::FRAC_1_SQRT_2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_and_validate() {
        for id in builtin_ids() {
            let v = builtin(id).unwrap();
            assert_eq!(v.id, id);
        }
        let v = builtin("crazyflie2").unwrap();
        // VEHICLES.md: rotor speed limit ≈ 3190 rad/s from 1.9·m·g/4 and k_f.
        let w = v.max_rotor_speed_rad_s(9.81);
        assert!((w - 3190.0).abs() < 15.0, "{w}");
        assert!((v.moment_arm_m() - 0.0325).abs() < 1e-4);
    }

    #[test]
    fn negative_value_is_rejected_naming_the_field() {
        let text = include_str!("../../../../assets/vehicles/crazyflie2.toml")
            .replace("value = 0.028", "value = -0.028");
        let err = VehicleFile::from_toml(&text)
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "mass.value");
        assert!(err.allowed.contains("greater than 0"));
    }

    #[test]
    fn unknown_field_is_rejected_naming_it() {
        let text = format!(
            "{}\n[wingspan]\nvalue = 1.0\nunit = \"m\"\nsource = \"x\"\n",
            include_str!("../../../../assets/vehicles/crazyflie2.toml")
        );
        let err = VehicleFile::from_toml(&text).unwrap_err();
        assert_eq!(err.field, "wingspan", "{err}");
    }

    #[test]
    fn wrong_unit_is_rejected() {
        let text = include_str!("../../../../assets/vehicles/crazyflie2.toml")
            .replace("unit = \"kg\"\n", "unit = \"g\"\n");
        let err = VehicleFile::from_toml(&text)
            .unwrap()
            .validate()
            .unwrap_err();
        assert_eq!(err.field, "mass.unit");
    }
}
