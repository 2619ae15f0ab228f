//! The catalogue of the flapping-wing robots: each vehicle's quantities
//! with unit, range, value and source; the plant, tether, motion-capture and
//! loop-rate settings; the controllers with their gains and the defaults for
//! each robot; the flight-plan segments. Derived from the types'
//! [`Described::SETTINGS`]; the API serves it and the front end builds its
//! forms from it.

use serde::Serialize;

use super::body::{FlapperPlantConfig, TetherConfig};
use super::config::FlapperSimSettings;
use super::control::FlapperControllerConfig;
use super::mocap::MocapConfig;
use super::plan::{AltitudeStep, Flip, Hover, Land, PositionStep, Takeoff};
use super::vehicle::{FlapperFile, flapper_file, flapper_ids};
use crate::catalog::{Section, section};
use crate::control::{ControllerInfo, catalog_entry};
use crate::maneuver::SubRotation;
use crate::settings::{SettingInfo, describe, describe_value};

/// One quantity of a vehicle file, with its value and source.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct QuantityInfo {
    #[serde(flatten)]
    pub setting: SettingInfo,
    /// Where the value comes from (the seed, a cited paper, "estimate",
    /// "assumed").
    pub source: String,
}

/// One shipped robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperVehicleInfo {
    pub id: String,
    pub name: String,
    pub wings: u32,
    /// Names of the drive channels (telemetry `drive_v` order).
    pub channels: Vec<String>,
    /// Derived constants: k_f and k_s of (6.4), N/V; weight, N; most lift
    /// over weight; physics rate the defaults use, Hz.
    pub k_f_n_per_v: f64,
    pub k_s_n_per_v: f64,
    pub weight_n: f64,
    pub lift_to_weight: f64,
    pub quantities: Vec<QuantityInfo>,
    /// The controllers with their defaults for this robot.
    pub controllers: Vec<ControllerInfo>,
}

/// One kind of flight-plan segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
// Named apart from the quadrotor maneuver check's `SegmentInfo` in the OpenAPI document.
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema), schema(as = FlapperSegmentInfo))]
pub struct PlanSegmentInfo {
    pub kind: &'static str,
    pub label: &'static str,
    pub settings: Vec<SettingInfo>,
}

/// Everything a flapping-wing run can set.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperCatalog {
    pub vehicles: Vec<FlapperVehicleInfo>,
    /// `plant`, `plant.tether`, `sensors`, `sim`.
    pub sections: Vec<Section>,
    pub segments: Vec<PlanSegmentInfo>,
    /// The flip segment's rotation (a sub-rotation of (2.6)–(2.9)).
    pub rotation: Vec<SettingInfo>,
}

fn quantities(file: &FlapperFile) -> Vec<QuantityInfo> {
    let doc = serde_json::to_value(file).unwrap_or(serde_json::Value::Null);
    FlapperFile::SETTINGS
        .iter()
        .map(|s| {
            let q = &doc[s.name];
            QuantityInfo {
                setting: describe_value(
                    std::slice::from_ref(s),
                    &serde_json::json!({ s.name: q["value"].clone() }),
                )
                .remove(0),
                source: q["source"].as_str().unwrap_or_default().to_string(),
            }
        })
        .collect()
}

/// The catalogue of every shipped flapping-wing robot.
pub fn flapper_catalog() -> FlapperCatalog {
    let plant = FlapperPlantConfig::default();
    let vehicles = flapper_ids()
        .into_iter()
        .filter_map(|id| {
            let file = flapper_file(id).ok()?;
            let v = file.validate().ok()?;
            let g = plant.gravity_m_s2;
            let controllers = FlapperControllerConfig::defaults_for(&v)
                .iter()
                .map(|c| match c {
                    FlapperControllerConfig::Position(p) => catalog_entry(
                        c.kind(),
                        "Attitude and position (Chapter 6.2)",
                        "flapping",
                        "(6.7)–(6.13)",
                        p,
                    ),
                    FlapperControllerConfig::Altitude(a) => catalog_entry(
                        c.kind(),
                        "Altitude and level attitude (Chapter 6.3.3)",
                        "flapping",
                        "(6.8), (6.15)–(6.16)",
                        a,
                    ),
                })
                .collect();
            let map = super::actuation::WingMap::new(&v);
            Some(FlapperVehicleInfo {
                id: v.id.clone(),
                name: v.name.clone(),
                wings: v.wings,
                channels: map.channel_names().iter().map(|s| s.to_string()).collect(),
                k_f_n_per_v: v.k_f_n_per_v,
                k_s_n_per_v: v.k_s_n_per_v,
                weight_n: v.weight_n(g),
                lift_to_weight: v.lift_to_weight(g),
                quantities: quantities(&file),
                controllers,
            })
        })
        .collect();
    let takeoff = Takeoff {
        altitude_m: 0.1,
        duration_s: 1.0,
    };
    FlapperCatalog {
        vehicles,
        sections: vec![
            section("plant", "Plant", &plant),
            section("plant.tether", "Tether", &TetherConfig::default()),
            section("sensors", "Motion capture", &MocapConfig::default()),
            section("sim", "Loop rates", &FlapperSimSettings::default()),
        ],
        segments: vec![
            PlanSegmentInfo {
                kind: "takeoff",
                label: "take-off",
                settings: describe(&takeoff),
            },
            PlanSegmentInfo {
                kind: "hover",
                label: "hover",
                settings: describe(&Hover { duration_s: 2.0 }),
            },
            PlanSegmentInfo {
                kind: "altitude_step",
                label: "altitude step",
                settings: describe(&AltitudeStep {
                    delta_m: 0.05,
                    ramp_s: 0.5,
                    hold_s: 1.5,
                }),
            },
            PlanSegmentInfo {
                kind: "position_step",
                label: "position step",
                settings: describe(&PositionStep {
                    delta_m: [0.05, 0.0],
                    ramp_s: 0.5,
                    hold_s: 1.5,
                }),
            },
            PlanSegmentInfo {
                kind: "land",
                label: "landing",
                settings: describe(&Land {
                    duration_s: 1.0,
                    idle_s: 0.5,
                }),
            },
            PlanSegmentInfo {
                kind: "flip",
                label: "flip attempt",
                settings: describe(&Flip {
                    rotation: SubRotation::default(),
                    climb_s: 0.3,
                    climb_thrust_fraction: 1.0,
                    flip_thrust_fraction: 0.5,
                    recover_s: 2.0,
                }),
            },
        ],
        rotation: describe(&SubRotation::default()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::member_names;

    fn names(settings: &[SettingInfo]) -> Vec<String> {
        let mut n: Vec<String> = settings
            .iter()
            .map(|s| s.setting.name.to_string())
            .collect();
        n.sort();
        n
    }

    /// Every serde field of every flapping-wing configuration type is
    /// described, and nothing else; every default lies in its range.
    #[test]
    fn settings_cover_every_serde_field() {
        let cat = flapper_catalog();
        assert_eq!(cat.vehicles.len(), 2);
        let sections = [
            (
                "plant",
                serde_json::to_value(FlapperPlantConfig::default()),
                vec!["tether"],
            ),
            (
                "plant.tether",
                serde_json::to_value(TetherConfig::default()),
                vec![],
            ),
            (
                "sensors",
                serde_json::to_value(MocapConfig::default()),
                vec![],
            ),
            (
                "sim",
                serde_json::to_value(FlapperSimSettings::default()),
                vec![],
            ),
        ];
        for (key, value, skip) in sections {
            let value = value.expect("serialisable");
            let s = cat.sections.iter().find(|s| s.key == key).expect("section");
            let mut fields = member_names(&value, &skip);
            fields.sort();
            assert_eq!(fields, names(&s.settings), "{key}");
            for i in &s.settings {
                i.setting
                    .check(&i.default)
                    .unwrap_or_else(|e| panic!("{key}: {e}"));
            }
        }
        for seg in &cat.segments {
            let skip: &[&str] = if seg.kind == "flip" {
                &["rotation"]
            } else {
                &[]
            };
            let value: serde_json::Value = serde_json::to_value(
                seg.settings
                    .iter()
                    .map(|s| (s.setting.name.to_string(), s.default.clone()))
                    .collect::<serde_json::Map<_, _>>(),
            )
            .expect("map");
            let mut want = member_names(&value, skip);
            want.sort();
            assert_eq!(want, names(&seg.settings), "{}", seg.kind);
        }
        for v in &cat.vehicles {
            let file = serde_json::to_value(flapper_file(&v.id).expect("shipped")).expect("file");
            let mut fields = member_names(&file, &["id", "name", "wings"]);
            fields.sort();
            let got: Vec<SettingInfo> = v.quantities.iter().map(|q| q.setting.clone()).collect();
            assert_eq!(fields, names(&got), "{}", v.id);
            assert!(
                v.quantities.iter().all(|q| !q.source.is_empty()),
                "{}: every value has a source",
                v.id
            );
            for c in &v.controllers {
                let defaults = FlapperControllerConfig::defaults_for(&file_vehicle(&v.id));
                let value = serde_json::to_value(
                    defaults.iter().find(|d| d.kind() == c.kind).expect("kind"),
                )
                .expect("serialisable");
                let mut fields = member_names(&value, &["kind"]);
                fields.sort();
                let mut got: Vec<String> = c.gains.iter().map(|g| g.name.to_string()).collect();
                got.extend(c.options.iter().map(|o| o.setting.name.to_string()));
                got.sort();
                assert_eq!(fields, got, "{} {}", v.id, c.kind);
            }
        }
    }

    fn file_vehicle(id: &str) -> super::super::vehicle::Flapper {
        super::super::vehicle::flapper(id).expect("shipped")
    }
}
