//! The one parser of run configurations, shared by the command line (a
//! preset file) and the HTTP and WebSocket API (a JSON value inside a
//! request): older schema versions are migrated
//! ([`aerobat_sim::migrate_config`]), the document is deserialised
//! with errors naming the field path (`maneuver.segments[0].axis`), and
//! [`load`] resolves it ([`RunConfig::resolve`]: validation and defaults)
//! once. A front end that changes the configuration after parsing (a
//! command-line `--plant`, a request's `telemetry_rate_hz`) calls [`parse`]
//! and resolves the changed configuration itself.

use aerobat_sim::{FieldError, FieldResult, ResolvedConfig, RunConfig};
use serde::de::DeserializeOwned;
use serde_json::Value;

/// A configuration document (JSON value) → its [`RunConfig`], migrated to
/// the current schema; not yet resolved.
pub fn parse(mut doc: Value) -> FieldResult<RunConfig> {
    aerobat_sim::migrate_config(&mut doc)?;
    from_value(doc)
}

/// JSON text → its [`RunConfig`] ([`parse`]); a syntax error names the line
/// and column.
pub fn parse_text(text: &str) -> FieldResult<RunConfig> {
    parse(parse_document(text)?)
}

/// True when a configuration document flies a flapping-wing robot
/// (Chapter 6): its `vehicle` is a shipped flapping-wing id or an inline
/// file with `wings`. Such a document is an
/// [`aerobat_sim::flapping::FlapperConfig`], parsed by [`parse_flapper`].
pub fn is_flapper(doc: &Value) -> bool {
    match doc.get("vehicle") {
        Some(Value::String(id)) => aerobat_sim::flapping::flapper_ids().contains(&id.as_str()),
        Some(Value::Object(o)) => o.contains_key("wings"),
        _ => false,
    }
}

/// A flapping-wing configuration document → its
/// [`aerobat_sim::flapping::FlapperConfig`] (not yet resolved), errors
/// naming the field path.
pub fn parse_flapper(doc: Value) -> FieldResult<aerobat_sim::flapping::FlapperConfig> {
    from_value(doc)
}

/// JSON text → a document, a syntax error naming the line and column.
pub fn parse_document(text: &str) -> FieldResult<Value> {
    serde_json::from_str(text).map_err(|e| {
        FieldError::new(
            "(document)",
            format!("line {} column {}", e.line(), e.column()),
            format!("valid JSON: {e}"),
        )
    })
}

/// A configuration document → the resolved configuration: [`parse`], then
/// [`RunConfig::resolve`] once.
pub fn load(doc: Value) -> FieldResult<ResolvedConfig> {
    parse(doc)?.resolve()
}

/// Deserialises a JSON value into `T`, errors naming the field path
/// (`(document)` for the document itself).
pub fn from_value<T: DeserializeOwned>(v: Value) -> FieldResult<T> {
    serde_path_to_error::deserialize(v).map_err(|e| {
        let path = e.path().to_string();
        data_error(&path, &e.into_inner().to_string())
    })
}

/// Builds a field error from serde's message at `path`.
fn data_error(path: &str, msg: &str) -> FieldError {
    let mut field = if path == "." {
        String::new()
    } else {
        path.to_string()
    };
    // serde data messages without line info: strip " at line L column C".
    let msg = msg.split(" at line ").next().unwrap_or(msg).to_string();
    let named = msg.split('`').nth(1).map(str::to_string);
    if msg.starts_with("missing field") || msg.starts_with("unknown field") {
        // The path names the unknown field already; a missing one is named
        // in the message only.
        if msg.starts_with("missing field")
            && let Some(n) = &named
        {
            field = if field.is_empty() {
                n.clone()
            } else {
                format!("{field}.{n}")
            };
        }
        let allowed = if msg.starts_with("missing field") {
            "a value (the field is required)".to_string()
        } else {
            msg.split(", expected ")
                .nth(1)
                .map(|s| s.to_string())
                .unwrap_or_else(|| "no such field".into())
        };
        let value = if msg.starts_with("missing field") {
            "(missing)"
        } else {
            "(unknown field)"
        };
        return FieldError::new(or_document(field), value, allowed);
    }
    if msg.contains("untagged enum VehicleSpec") {
        return FieldError::new(
            or_document(field),
            "(neither an id nor a vehicle file)",
            format!(
                "a shipped vehicle id ({}) or a complete vehicle file",
                aerobat_sim::vehicle::builtin_ids().join(", ")
            ),
        );
    }
    if msg.contains("untagged enum FlapperSpec") {
        return FieldError::new(
            or_document(field),
            "(neither an id nor a flapping-wing vehicle file)",
            format!(
                "a shipped flapping-wing id ({}) or a complete vehicle file with wings",
                aerobat_sim::flapping::flapper_ids().join(", ")
            ),
        );
    }
    let (value, allowed) = match msg.split_once(", expected ") {
        Some((v, a)) => (v.to_string(), a.to_string()),
        None => (msg.clone(), "(see message)".to_string()),
    };
    FieldError::new(or_document(field), value, allowed)
}

fn or_document(field: String) -> String {
    if field.is_empty() {
        "(document)".into()
    } else {
        field
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const TRIPLE_FLIP: &str = include_str!("../../../assets/presets/triple-flip.json");

    #[test]
    fn a_preset_parses_and_resolves_as_the_simulator_reads_it() {
        let text_cfg = parse_text(TRIPLE_FLIP).expect("the preset parses");
        assert_eq!(
            text_cfg,
            RunConfig::from_json(TRIPLE_FLIP).expect("the simulator parses it")
        );
        let doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        assert_eq!(parse(doc.clone()).expect("parses"), text_cfg);
        let r = load(doc).expect("resolves");
        assert_eq!(r.config, text_cfg);
        let again = text_cfg.resolve().expect("resolves");
        assert_eq!(r.controller, again.controller);
        assert_eq!(r.regular, again.regular);
        assert_eq!(
            (r.control_div, r.telemetry_div),
            (again.control_div, again.telemetry_div)
        );
    }

    #[test]
    fn errors_name_the_field_path() {
        let mut doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        doc["maneuver"]["segments"][0]["axis"] = json!("sideways");
        let e = parse(doc.clone()).expect_err("a string is not an axis");
        assert!(e.field.starts_with("maneuver.segments[0]"), "{e}");
        assert_eq!(load(doc).expect_err("same error").field, e.field);

        let mut doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        doc["metrics"]["rho_window"] = json!("dr1");
        let e = parse(doc).expect_err("not a window");
        assert_eq!(e.field, "metrics.rho_window");
        assert!(
            e.allowed.contains("maneuver") && e.allowed.contains("maneuver_dr1"),
            "{e}"
        );

        let mut doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        doc["bogus"] = json!(1);
        assert_eq!(parse(doc).expect_err("unknown").field, "bogus");

        let e = parse(json!({"maneuver": {"name": "x", "segments": []}})).expect_err("no vehicle");
        assert_eq!(
            (e.field.as_str(), e.value.as_str()),
            ("vehicle", "(missing)")
        );

        let e = parse(json!([1, 2])).expect_err("not an object");
        assert_eq!(e.field, "(document)");
        let e = parse_text("{\"vehicle\": ").expect_err("not JSON");
        assert_eq!(e.field, "(document)");
        assert!(e.value.starts_with("line 1 column"), "{e}");
    }

    #[test]
    fn resolving_errors_come_from_load_not_parse() {
        let mut doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        doc["plant"]["physics_dt_s"] = json!(1.0);
        assert!(parse(doc.clone()).is_ok());
        assert_eq!(
            load(doc).expect_err("too coarse").field,
            "plant.physics_dt_s"
        );
    }

    /// The front ends fly what they resolved: bit for bit the run of
    /// [`aerobat_sim::simulate`], which resolves again.
    #[test]
    fn a_loaded_configuration_flies_as_simulate_does() {
        use std::sync::atomic::AtomicBool;
        let text = include_str!("../../../assets/presets/flip1-b1.json");
        let doc: Value = serde_json::from_str(text).expect("JSON");
        let r = load(doc).expect("resolves");
        let want = serde_json::to_string(&aerobat_sim::simulate(&r.config).expect("flies"))
            .expect("serialises");
        let run = aerobat_sim::simulation::simulate_resolved(&r).expect("flies");
        assert_eq!(serde_json::to_string(&run).expect("serialises"), want);
        let go = AtomicBool::new(false);
        let run = aerobat_sim::simulation::simulate_resolved_cancellable(&r, &go)
            .expect("flies")
            .expect("not cancelled");
        assert_eq!(serde_json::to_string(&run).expect("serialises"), want);
        let stop = AtomicBool::new(true);
        assert!(
            aerobat_sim::simulation::simulate_resolved_cancellable(&r, &stop)
                .expect("valid")
                .is_none()
        );
    }

    #[test]
    fn newer_schema_versions_are_refused() {
        let mut doc: Value = serde_json::from_str(TRIPLE_FLIP).expect("JSON");
        doc["schema_version"] = json!(999);
        assert_eq!(parse(doc).expect_err("newer").field, "schema_version");
    }
}
