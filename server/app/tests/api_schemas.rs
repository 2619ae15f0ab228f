//! The OpenAPI document's schemas against real bodies: every shipped preset
//! is a valid `RunConfig`, and the answers of the GET catalogue routes and
//! of `POST /api/simulate` match the schema their operation declares. The
//! schemas are derived from the Rust types (utoipa `ToSchema` behind the
//! library crates' `openapi` feature); this checks that the serde attributes
//! (tags, defaults, untagged, flatten, skipped fields) are reflected.
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use api_support::*;
use serde_json::{Value, json};

/// The document as JSON.
fn document() -> Value {
    aerobat::server::openapi::spec_json()
}

/// The schema of an operation's 200 answer (application/json).
fn answer_schema(doc: &Value, method: &str, path: &str) -> Value {
    doc["paths"][path][method]["responses"]["200"]["content"]["application/json"]["schema"].clone()
}

#[test]
fn every_shipped_preset_is_a_valid_run_config() {
    let v = component_validator("RunConfig");
    let dir = format!("{}/../../assets/presets", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.extension().and_then(|x| x.to_str()) != Some("json") {
            continue;
        }
        let body: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let errs = schema_errors(&v, &body);
        assert!(errs.is_empty(), "{}: {errs:#?}", path.display());
        n += 1;
    }
    assert!(n >= 5, "only {n} presets");
}

/// Every controller and regular-flight gain set the server writes out (the
/// defaults of each kind, as the live socket holds them) fits the schema,
/// alone and inside a run configuration; a misspelt gain does not.
#[test]
fn every_controller_kind_fits_the_controller_schema() {
    let v = component_validator("ControllerConfig");
    let run = component_validator("RunConfig");
    let vehicle = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    for kind in [
        "linear",
        "backstepping",
        "geometric",
        "adaptive",
        "lyapunov",
        "modular",
    ] {
        let c = aerobat_sim::control::ControllerConfig::default_named(kind, &vehicle).unwrap();
        let body = serde_json::to_value(&c).unwrap();
        let errs = schema_errors(&v, &body);
        assert!(errs.is_empty(), "{kind}: {errs:#?}");
        let mut cfg = triple_flip();
        cfg["controller"] = body.clone();
        let errs = schema_errors(&run, &cfg);
        assert!(errs.is_empty(), "{kind} in a RunConfig: {errs:#?}");
        let mut typo = body;
        typo["lambda_per_sec"] = serde_json::json!(1.0);
        assert!(!v.is_valid(&typo), "{kind} with an unknown gain fits");
        assert!(
            aerobat_sim::RunConfig::from_value(cfg.clone()).is_ok(),
            "{kind}: the parser refuses what the schema takes"
        );
    }
}

#[test]
fn the_run_config_schema_refuses_what_serde_refuses() {
    let v = component_validator("RunConfig");
    let good = triple_flip();
    assert!(v.is_valid(&good));
    // Each mutation is refused by the parser (deny_unknown_fields, tagged
    // enums, fixed-length vectors); the schema must refuse it too.
    let mut unknown = good.clone();
    unknown["flight"]["no_such_field"] = json!(1);
    let mut bad_kind = good.clone();
    bad_kind["controller"]["kind"] = json!("no-such-controller");
    let mut short_axis = good.clone();
    short_axis["maneuver"]["segments"][0]["axis"] = json!([1.0, 0.0]);
    let mut bad_actuator = good.clone();
    bad_actuator["plant"]["actuator"] = json!({"kind": "lti", "a_per_s": [1.0, 1.0, 1.0]});
    for (what, body) in [
        ("unknown field", unknown),
        ("unknown controller kind", bad_kind),
        ("two-component axis", short_axis),
        ("lti actuator without b_per_s", bad_actuator),
    ] {
        let refused = serde_json::from_value::<aerobat_sim::RunConfig>(body.clone()).is_err();
        assert!(refused, "serde accepted the {what}");
        assert!(!v.is_valid(&body), "the schema accepted the {what}");
    }
}

#[tokio::test]
async fn catalogue_answers_match_their_schemas() {
    let doc = document();
    let app = test_app().await;
    for path in [
        "/api/vehicles",
        "/api/presets/library",
        "/api/controllers",
        "/api/settings",
        "/api/presets",
        "/api/flapping",
    ] {
        let schema = answer_schema(&doc, "get", path);
        assert!(schema.is_object(), "{path}: no 200 schema");
        let a = call(&app, "GET", path, None, &[]).await;
        assert_eq!(a.status, 200, "{path}");
        let errs = schema_errors(&schema_validator(&doc, &schema), &a.json());
        assert!(errs.is_empty(), "{path}: {errs:#?}");
    }
}

/// Every operation has its own `operationId` (client generators refuse a
/// document that repeats one, e.g. the two `simulate` handlers).
#[test]
fn operation_ids_are_unique() {
    let doc = document();
    let mut seen = std::collections::BTreeMap::new();
    for (path, ops) in doc["paths"].as_object().unwrap() {
        for (method, op) in ops.as_object().unwrap() {
            if let Some(id) = op["operationId"].as_str()
                && let Some(prev) = seen.insert(id.to_string(), format!("{method} {path}"))
            {
                panic!("operationId {id} of {method} {path} is also {prev}'s");
            }
        }
    }
    assert!(seen.len() > 10, "{} operations", seen.len());
}

#[tokio::test]
async fn a_simulate_answer_matches_its_schema() {
    let doc = document();
    let app = test_app().await;
    let a = call_json(
        &app,
        "POST",
        "/api/simulate",
        &json!({"config": quick_config(), "max_points": 200}),
        &[],
    )
    .await;
    assert_eq!(a.status, 200);
    let run = a.json();
    let schema = answer_schema(&doc, "post", "/api/simulate");
    let errs = schema_errors(&schema_validator(&doc, &schema), &run);
    assert!(errs.is_empty(), "{errs:#?}");
    // The run's own schema (the CLI's output file) too.
    let mut plain = run.clone();
    plain.as_object_mut().unwrap().remove("excitation");
    let errs = schema_errors(&component_validator("Run"), &plain);
    assert!(errs.is_empty(), "{errs:#?}");
}

/// Every real or integer setting of every described component carries the
/// range its description states (on each component of a vector or matrix),
/// and values just outside it are refused by the schema as by the server.
#[test]
fn the_schemas_state_the_settings_ranges() {
    use aerobat::server::schema_ranges::described_components;
    use aerobat_sim::settings::SettingKind;
    let doc = document();
    let mut checked = 0;
    for (name, settings) in described_components() {
        for s in settings {
            let (depth, lo, hi, exclusive) = match s.kind {
                SettingKind::Real {
                    shape,
                    min,
                    max,
                    min_exclusive,
                    ..
                } => (shape.len(), min, max, min_exclusive),
                SettingKind::Integer { min, max } => (0, min as f64, max as f64, false),
                _ => continue,
            };
            let mut p = &doc["components"]["schemas"][name]["properties"][s.name];
            assert!(p.is_object(), "{name}.{} in the document", s.name);
            for _ in 0..depth {
                p = &p["items"];
            }
            let key = if exclusive {
                "exclusiveMinimum"
            } else {
                "minimum"
            };
            assert_eq!(p[key].as_f64(), Some(lo), "{name}.{} {key}", s.name);
            assert_eq!(p["maximum"].as_f64(), Some(hi), "{name}.{} maximum", s.name);
            checked += 1;
        }
    }
    assert!(checked > 100, "{checked} settings checked");
    // One refusal through the whole RunConfig schema: λ must be > 0.
    let v = component_validator("FlightPlan");
    assert!(!schema_errors(&v, &json!({"consecutive": 101})).is_empty());
    assert!(schema_errors(&v, &json!({"consecutive": 100})).is_empty());
    let v = component_validator("LinearGains");
    let ok =
        json!({"k_p": [0.003, 0.003, 0.005], "k_i": [1e-5, 1e-5, 2e-5], "lambda_per_s": 120.0});
    assert!(
        schema_errors(&v, &ok).is_empty(),
        "{:?}",
        schema_errors(&v, &ok)
    );
    let mut bad = ok.clone();
    bad["lambda_per_s"] = json!(0.0);
    assert!(!schema_errors(&v, &bad).is_empty(), "λ = 0 refused");
    bad["lambda_per_s"] = json!(120.0);
    bad["k_p"][1] = json!(1.5);
    assert!(!schema_errors(&v, &bad).is_empty(), "K_P above 1 refused");
}
