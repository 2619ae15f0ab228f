//! The catalogue of run settings other than the controllers' gains (those
//! are in [`crate::control::controller_catalog`]): plant, actuator truth
//! models, sensors, flight plan and loop rates, each setting with its unit,
//! range and default, derived from the types' [`Described::SETTINGS`]. The
//! API serves it; the front end builds its forms from it.

use serde::Serialize;

use crate::actuator::ActuatorConfig;
use crate::analysis::MetricsSettings;
use crate::config::{FlightPlan, RunConfig, SimSettings};
use crate::maneuver::SubRotation;
use crate::plant::{PlantConfig, TruthConfig};
use crate::sensing::SensorConfig;
use crate::settings::{Described, SettingInfo, describe, describe_value};
use crate::vehicle::{Vehicle, VehicleFile};

/// The settings of one part of a run configuration (`plant`, `sensors`…).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Section {
    /// The member of the run configuration these settings live in.
    pub key: &'static str,
    pub label: &'static str,
    pub settings: Vec<SettingInfo>,
}

/// One actuator truth model with its parameters and their defaults for the
/// vehicle asked about.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ActuatorInfo {
    pub kind: &'static str,
    pub label: &'static str,
    pub doc: &'static str,
    pub settings: Vec<SettingInfo>,
}

/// Every run setting outside the controllers.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SettingsCatalog {
    /// The quantities of an inline vehicle file (`vehicle` of a run
    /// configuration), each written `{"value", "unit", "source"}` with
    /// exactly the stated unit; defaults are the vehicle asked about.
    pub vehicle: Vec<SettingInfo>,
    pub sections: Vec<Section>,
    /// The kinds `plant.actuator` takes.
    pub actuators: Vec<ActuatorInfo>,
    /// The run configuration's own settings outside its sections (`seed`).
    pub run: Vec<SettingInfo>,
    /// The settings of one sub-rotation (`maneuver.segments[k]`); the
    /// defaults are the sub-rotation an editor adds.
    pub sub_rotation: Vec<SettingInfo>,
}

/// The described settings of `d` as a catalogue section.
pub(crate) fn section<T: Described>(key: &'static str, label: &'static str, d: &T) -> Section {
    Section {
        key,
        label,
        settings: describe(d),
    }
}

/// The catalogue with the defaults a run on `v` gets.
pub fn settings_catalog(v: &Vehicle) -> SettingsCatalog {
    let plant = PlantConfig::default();
    let mut plant_section = section("plant", "Plant", &plant);
    // The actuator's default is its kind; its parameters are per kind below.
    for s in &mut plant_section.settings {
        if s.setting.name == "actuator" {
            s.default = serde_json::Value::from(plant.actuator.short_name());
        }
    }
    let actuators = ActuatorConfig::KINDS
        .iter()
        .map(|k| {
            let defaults = ActuatorConfig::default_named(k.value, v)
                .ok()
                .and_then(|a| serde_json::to_value(a).ok())
                .unwrap_or(serde_json::Value::Null);
            ActuatorInfo {
                kind: k.value,
                label: k.label,
                doc: k.doc,
                settings: describe_value(
                    ActuatorConfig::settings_of(k.value).unwrap_or(&[]),
                    &defaults,
                ),
            }
        })
        .collect();
    let file = crate::vehicle::builtin_file(&v.id)
        .ok()
        .and_then(|f| serde_json::to_value(f).ok())
        .unwrap_or(serde_json::Value::Null);
    let values: serde_json::Map<String, serde_json::Value> = VehicleFile::SETTINGS
        .iter()
        .filter_map(|s| Some((s.name.to_string(), file.get(s.name)?["value"].clone())))
        .collect();
    SettingsCatalog {
        vehicle: describe_value(VehicleFile::SETTINGS, &serde_json::Value::Object(values)),
        sections: vec![
            plant_section,
            section("sensors", "Sensors", &SensorConfig::default()),
            section("flight", "Flight plan", &FlightPlan::default()),
            section("sim", "Loop rates", &SimSettings::default()),
            section("metrics", "Figures of merit", &MetricsSettings::default()),
            section(
                "truth",
                "Model error (truth vs nominal)",
                &TruthConfig::default(),
            ),
        ],
        actuators,
        run: describe_value(
            RunConfig::SETTINGS,
            &serde_json::json!({ "seed": RunConfig::DEFAULT_SEED }),
        ),
        sub_rotation: describe(&SubRotation::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::member_names;
    use crate::vehicle::builtin;

    fn names(settings: &[SettingInfo]) -> Vec<String> {
        let mut n: Vec<String> = settings
            .iter()
            .map(|s| s.setting.name.to_string())
            .collect();
        n.sort();
        n
    }

    /// Every serde field of the plant, sensor, flight and loop-rate settings
    /// and of every actuator kind is described, and nothing else.
    #[test]
    fn settings_cover_every_serde_field() {
        let v = builtin("crazyflie2").expect("shipped");
        let cat = settings_catalog(&v);
        let defaults = [
            ("plant", serde_json::to_value(PlantConfig::default())),
            ("sensors", serde_json::to_value(SensorConfig::default())),
            ("flight", serde_json::to_value(FlightPlan::default())),
            ("sim", serde_json::to_value(SimSettings::default())),
            ("metrics", serde_json::to_value(MetricsSettings::default())),
            ("truth", serde_json::to_value(TruthConfig::default())),
        ];
        for (key, value) in defaults {
            let value = value.expect("serialisable");
            let s = cat.sections.iter().find(|s| s.key == key).expect("section");
            let mut fields = member_names(&value, &[]);
            fields.sort();
            assert_eq!(fields, names(&s.settings), "{key}");
        }
        let mut fields = member_names(
            &serde_json::to_value(SubRotation::default()).expect("serialisable"),
            &[],
        );
        fields.sort();
        assert_eq!(fields, names(&cat.sub_rotation), "sub-rotation");
        // The run's own members: the sections, the vehicle and the maneuver
        // are described elsewhere; title and description are free text; the
        // schema version is the migration's.
        let cfg: RunConfig = serde_json::from_value(serde_json::json!({
            "vehicle": "crazyflie2",
            "maneuver": {"name": "m", "segments": [SubRotation::default()]}
        }))
        .expect("minimal config");
        let mut fields = member_names(
            &serde_json::to_value(cfg).expect("serialisable"),
            &[
                "schema_version",
                "title",
                "description",
                "vehicle",
                "maneuver",
                "plant",
                "sensors",
                "flight",
                "sim",
                "metrics",
                "truth",
                "controller",
                "regular",
            ],
        );
        fields.sort();
        assert_eq!(fields, names(&cat.run), "run");
        for a in &cat.actuators {
            let value = serde_json::to_value(
                ActuatorConfig::default_named(a.kind, &v).expect("named kind"),
            )
            .expect("serialisable");
            let mut fields = member_names(&value, &["kind"]);
            fields.sort();
            assert_eq!(fields, names(&a.settings), "actuator {}", a.kind);
            for s in &a.settings {
                s.setting
                    .check(&s.default)
                    .unwrap_or_else(|e| panic!("actuator {} default: {e}", a.kind));
            }
        }
    }

    /// Every quantity of a vehicle file is described (id and name are
    /// names, not quantities), with the file's own unit.
    #[test]
    fn vehicle_quantities_are_described_with_their_units() {
        for id in crate::vehicle::builtin_ids() {
            let v = builtin(id).expect("shipped");
            let file = serde_json::to_value(crate::vehicle::builtin_file(id).expect("shipped"))
                .expect("serialisable");
            let mut fields = member_names(&file, &["id", "name", "inertia_products"]);
            fields.push("inertia_products".into());
            fields.sort();
            let cat = settings_catalog(&v);
            assert_eq!(fields, names(&cat.vehicle), "{id}");
            for s in &cat.vehicle {
                if let Some(q) = file.get(s.setting.name) {
                    assert_eq!(q["unit"], s.setting.unit, "{id}.{}", s.setting.name);
                    assert_eq!(q["value"], s.default);
                }
            }
        }
        let mut f = crate::vehicle::builtin_file("crazyflie1").expect("shipped");
        f.inertia_diag.value[2] = -1.0;
        let e = f.validate().expect_err("negative inertia");
        assert_eq!(e.field, "inertia_diag.value[2]");
        assert_eq!(e.allowed, "greater than 0 and at most 100 kg*m^2");
    }

    /// The defaults the catalogue states are the ones a run gets, inside
    /// their own ranges.
    #[test]
    fn defaults_are_valid_and_in_range() {
        let v = builtin("crazyflie1").expect("shipped");
        let cat = settings_catalog(&v);
        for s in cat.sections.iter().flat_map(|s| &s.settings) {
            s.setting
                .check(&s.default)
                .unwrap_or_else(|e| panic!("default of {}: {e}", s.setting.name));
        }
        let flight = &cat.sections[2];
        let consecutive = flight
            .settings
            .iter()
            .find(|s| s.setting.name == "consecutive")
            .expect("listed");
        assert_eq!(consecutive.setting.allowed(), "an integer from 1 to 100");
        let alt = flight
            .settings
            .iter()
            .find(|s| s.setting.name == "start_altitude_m")
            .expect("listed");
        assert_eq!(alt.setting.allowed(), "0.05 to 1000 m");
    }

    /// A value one step outside a stated range is refused by the run's
    /// validation with the same field name and range text.
    #[test]
    fn run_validation_uses_the_stated_ranges() {
        let mut f = FlightPlan {
            hover_s: 61.0,
            ..FlightPlan::default()
        };
        let e = f.validate().expect_err("too long");
        assert_eq!(
            (e.field.as_str(), e.allowed.as_str()),
            ("hover_s", "0 to 60 s")
        );
        f.hover_s = 0.2;
        f.consecutive = 101;
        assert_eq!(f.validate().expect_err("too many").field, "consecutive");
        let s = SensorConfig {
            latency_s: 0.06,
            ..SensorConfig::default()
        };
        let e = s.validate().expect_err("too late");
        assert_eq!(
            (e.field.as_str(), e.allowed.as_str()),
            ("latency_s", "0 to 0.05 s")
        );
        let p = PlantConfig {
            actuator: ActuatorConfig::Lti {
                a_per_s: [10.0, 0.0, 10.0],
                b_per_s: [10.0; 3],
            },
            ..PlantConfig::default()
        };
        let e = p.validate().expect_err("zero lag");
        assert_eq!(e.field, "actuator.a_per_s[1]");
        assert_eq!(e.allowed, "greater than 0 and at most 10000 1/s");
    }

    /// The ρ window is a described choice: the catalogue states its
    /// options and the seed's window as the default, and a run
    /// configuration naming another is refused naming the field and the
    /// allowed values.
    #[test]
    fn the_rho_window_is_a_described_choice() {
        let v = builtin("crazyflie2").expect("shipped");
        let cat = settings_catalog(&v);
        let m = cat
            .sections
            .iter()
            .find(|s| s.key == "metrics")
            .expect("listed");
        let w = &m.settings[0];
        assert_eq!(w.setting.name, "rho_window");
        assert_eq!(w.default, "maneuver");
        assert_eq!(w.setting.allowed(), "one of maneuver, maneuver_dr1");
        let e = w
            .setting
            .check(&serde_json::json!("dr1"))
            .expect_err("not an option");
        assert_eq!(e.allowed, "one of maneuver, maneuver_dr1");
        let doc = serde_json::json!({
            "vehicle": "crazyflie2",
            "maneuver": {"name": "m", "segments": [SubRotation::default()]},
            "metrics": {"rho_window": "dr1"}
        });
        let e = RunConfig::from_value(doc).expect_err("not an option");
        assert!(e.allowed.contains("maneuver_dr1"), "{e}");
    }
}
