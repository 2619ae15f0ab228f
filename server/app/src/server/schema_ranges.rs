//! The setting descriptions of `aerobat-sim` (`aerobat_sim::settings`) put
//! into the OpenAPI document: every real or integer setting of a described
//! component schema gets its allowed range (`minimum`/`exclusiveMinimum`,
//! `maximum`, on each component of a vector or matrix) and its unit
//! (`x-unit`). The same description validates the runs, so the document
//! states the ranges the server enforces.

use aerobat_sim::control::{ControllerConfig, RegularGains};
use aerobat_sim::maneuver::SubRotation;
use aerobat_sim::settings::{Described, Setting, SettingKind};
use aerobat_sim::{FlightPlan, PlantConfig, RunConfig, SensorConfig, SimSettings};
use serde_json::{Value, json};

/// The described component schemas, by their name in the document.
pub fn described_components() -> Vec<(&'static str, &'static [Setting])> {
    let mut out: Vec<(&'static str, &'static [Setting])> = vec![
        ("RegularGains", RegularGains::SETTINGS),
        ("FlightPlan", FlightPlan::SETTINGS),
        ("SimSettings", SimSettings::SETTINGS),
        ("SensorConfig", SensorConfig::SETTINGS),
        ("PlantConfig", PlantConfig::SETTINGS),
        ("SubRotation", SubRotation::SETTINGS),
        ("RunConfig", RunConfig::SETTINGS),
    ];
    for (kind, name) in [
        ("linear", "LinearGains"),
        ("backstepping", "BacksteppingGains"),
        ("geometric", "GeometricGains"),
        ("adaptive", "AdaptiveGains"),
        ("lyapunov", "LyapunovGains"),
        ("modular", "ModularGains"),
    ] {
        if let Some(s) = ControllerConfig::settings_of(kind) {
            out.push((name, s));
        }
    }
    out
}

/// Puts the range of a number setting on `schema` (the innermost items of
/// an array of the setting's shape, each array level with its length).
fn bound(schema: &mut Value, shape: &[usize], s: &Setting) {
    if let Some((&n, rest)) = shape.split_first() {
        if let Some(o) = schema.as_object_mut() {
            o.insert("minItems".into(), json!(n));
            o.insert("maxItems".into(), json!(n));
        }
        if let Some(items) = schema.get_mut("items") {
            bound(items, rest, s);
        }
        return;
    }
    let Some(o) = schema.as_object_mut() else {
        return;
    };
    match s.kind {
        SettingKind::Real {
            min,
            max,
            min_exclusive,
            ..
        } => {
            if min_exclusive {
                o.remove("minimum");
                o.insert("exclusiveMinimum".into(), json!(min));
            } else {
                o.insert("minimum".into(), json!(min));
            }
            o.insert("maximum".into(), json!(max));
        }
        SettingKind::Integer { min, max } => {
            o.insert("minimum".into(), json!(min));
            o.insert("maximum".into(), json!(max));
        }
        SettingKind::Flag | SettingKind::Choice { .. } => {}
    }
}

/// Adds the described ranges and units to the document (JSON form).
pub fn add_ranges(doc: &mut Value) {
    for (name, settings) in described_components() {
        let Some(props) = doc
            .pointer_mut(&format!("/components/schemas/{name}/properties"))
            .and_then(Value::as_object_mut)
        else {
            continue;
        };
        for s in settings {
            let Some(p) = props.get_mut(s.name) else {
                continue;
            };
            let shape: &[usize] = match s.kind {
                SettingKind::Real { shape, .. } => shape,
                SettingKind::Integer { .. } => &[],
                SettingKind::Flag | SettingKind::Choice { .. } => continue,
            };
            bound(p, shape, s);
            if !s.unit.is_empty()
                && let Some(o) = p.as_object_mut()
            {
                o.insert("x-unit".into(), json!(s.unit));
            }
        }
    }
}
