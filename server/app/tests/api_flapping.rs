//! The flapping-wing API (Chapter 6): the catalogue and presets, a run, bad
//! input naming the field, and the answers against the OpenAPI schemas.
#![allow(clippy::unwrap_used)]

mod api_support;

use api_support::*;
use serde_json::{Value, json};

fn preset(name: &str) -> Value {
    let p = format!(
        "{}/../../assets/presets/flapping/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn answer_schema(doc: &Value, method: &str, path: &str) -> Value {
    doc["paths"][path][method]["responses"]["200"]["content"]["application/json"]["schema"].clone()
}

#[tokio::test]
async fn the_catalogue_lists_both_robots_every_source_and_every_shipped_preset() {
    let app = test_app().await;
    let a = call(&app, "GET", "/api/flapping", None, &[]).await;
    assert_eq!(a.status, 200);
    let cat = a.json();
    let ids: Vec<&str> = cat["vehicles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["robobee", "beeplus"]);
    for v in cat["vehicles"].as_array().unwrap() {
        for q in v["quantities"].as_array().unwrap() {
            assert!(!q["source"].as_str().unwrap().is_empty(), "{q}");
            assert!(q["unit"].is_string());
        }
        let kinds: Vec<&str> = v["controllers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["kind"].as_str().unwrap())
            .collect();
        assert_eq!(kinds, ["position", "altitude"]);
    }
    // Every file under assets/presets/flapping is served.
    let dir = format!(
        "{}/../../assets/presets/flapping",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut want: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            e.unwrap()
                .path()
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    want.sort();
    let mut got: Vec<String> = cat["presets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["id"].as_str().unwrap().to_string())
        .collect();
    got.sort();
    assert_eq!(
        got, want,
        "routes/flapping.rs FLAPPING_FILES must list every preset"
    );
    assert!(
        cat["certificate"]
            .as_str()
            .unwrap()
            .contains("Proposition 2.5 does not apply")
    );
    let doc = aerobat::server::openapi::spec_json();
    let schema = answer_schema(&doc, "get", "/api/flapping");
    let errs = schema_errors(&schema_validator(&doc, &schema), &cat);
    assert!(errs.is_empty(), "{errs:#?}");
}

#[tokio::test]
async fn a_run_matches_the_library_and_its_schema() {
    let app = test_app().await;
    let cfg = preset("beeplus-position-hold");
    let a = call_json(
        &app,
        "POST",
        "/api/flapping/simulate",
        &json!({"config": cfg, "max_points": 300}),
        &[],
    )
    .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let run = a.json();
    assert_eq!(run["kind"], "simulation");
    assert_eq!(run["telemetry"]["t_s"].as_array().unwrap().len(), 300);
    assert!(run["telemetry_samples"].as_u64().unwrap() > 300);
    // The same numbers as the library's run of the same configuration.
    let lib =
        aerobat_sim::flapping::simulate_flapper(&serde_json::from_value(cfg).unwrap()).unwrap();
    assert_eq!(
        run["metrics"]["position_rms_norm_m"].as_f64().unwrap(),
        lib.metrics.position_rms_norm_m
    );
    assert_eq!(run["exit"]["status"], lib.exit.status.as_str());
    let doc = aerobat::server::openapi::spec_json();
    let schema = answer_schema(&doc, "post", "/api/flapping/simulate");
    let errs = schema_errors(&schema_validator(&doc, &schema), &run);
    assert!(errs.is_empty(), "{errs:#?}");
}

#[tokio::test]
async fn bad_input_names_the_field() {
    let app = test_app().await;
    let mut cfg = preset("robobee-position-hold");
    cfg["plant"]["body_oscillation_deg"] = json!(99.0);
    let a = call_json(
        &app,
        "POST",
        "/api/flapping/simulate",
        &json!({"config": cfg}),
        &[],
    )
    .await;
    assert_eq!(a.status, 422);
    assert_eq!(
        a.json()["error"]["field"],
        "config.plant.body_oscillation_deg"
    );
    let mut cfg = preset("robobee-position-hold");
    cfg["plan"]["segments"][1] = json!({"kind": "hover", "duration_s": "long"});
    let a = call_json(
        &app,
        "POST",
        "/api/flapping/simulate",
        &json!({"config": cfg}),
        &[],
    )
    .await;
    assert_eq!(a.status, 422);
    let field = a.json()["error"]["field"].as_str().unwrap().to_string();
    assert!(field.starts_with("config.plan.segments[1]"), "{field}");
    let mut cfg = preset("robobee-position-hold");
    cfg["vehicle"] = json!("hornet");
    let a = call_json(
        &app,
        "POST",
        "/api/flapping/simulate",
        &json!({"config": cfg}),
        &[],
    )
    .await;
    assert_eq!(a.status, 422);
    assert_eq!(a.json()["error"]["field"], "config.vehicle");
    let a = call_json(
        &app,
        "POST",
        "/api/flapping/simulate",
        &json!({"config": preset("robobee-position-hold"), "max_points": 1}),
        &[],
    )
    .await;
    assert_eq!(a.status, 422);
    assert_eq!(a.json()["error"]["field"], "max_points");
}
