//! `GET /api/reproduce`: the reproduction report — one row per figure of
//! the data file, each labelled, matching the OpenAPI schema; bad `runs`
//! refused naming the field. The bake-off rows name their gain set.
#![allow(clippy::unwrap_used)]

mod api_support;

use api_support::*;
use serde_json::json;

#[tokio::test]
async fn reproduce_answers_one_labelled_row_per_seed_figure() {
    let app = test_app().await;
    let a = call(&app, "GET", "/api/reproduce?runs=1", None, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    let errors = schema_errors(&component_validator("Reproduction"), &v);
    assert!(errors.is_empty(), "{errors:?}");
    assert_eq!(v["runs"], 1);
    let figs = aerobat_analysis::reproduction::seed_figures().unwrap();
    let rows = v["rows"].as_array().unwrap();
    let ids: Vec<&str> = rows.iter().map(|r| r["id"].as_str().unwrap()).collect();
    let want: Vec<&str> = figs.iter().map(|f| f.id.as_str()).collect();
    assert_eq!(ids, want);
    for r in rows {
        assert!(
            ["flight experiment", "simulation", "vehicle data"]
                .contains(&r["seed_kind"].as_str().unwrap()),
            "{r}"
        );
        assert!(
            ["simulation", "model input"].contains(&r["ours_kind"].as_str().unwrap()),
            "{r}"
        );
        assert!(
            ["holds", "fails", "reference", "undecided"].contains(&r["ordering"].as_str().unwrap()),
            "{r}"
        );
        assert!(!r["conditions"].as_str().unwrap().is_empty(), "{r}");
    }
    // The seed's Chapter 4.3 triple flip is a flight experiment, ours a simulation.
    let t = rows
        .iter()
        .find(|r| r["id"] == "ch4.triple.linear")
        .unwrap();
    assert_eq!(t["seed_kind"], "flight experiment");
    assert_eq!(t["ours_kind"], "simulation");
    assert_eq!(t["seed"], 0.9391);
    let ratio = t["ratio"].as_f64().unwrap();
    assert!((ratio - t["ours"].as_f64().unwrap() / 0.9391).abs() < 1e-12);
}

#[tokio::test]
async fn reproduce_refuses_runs_out_of_range_naming_the_field() {
    let app = test_app().await;
    for q in ["runs=0", "runs=21"] {
        let a = call(&app, "GET", &format!("/api/reproduce?{q}"), None, &[]).await;
        let e = error_of(&a, 422);
        assert_eq!(e["field"], "runs", "{e}");
        assert!(e["message"].as_str().unwrap().contains("1 to 20"), "{e}");
    }
}

#[tokio::test]
async fn bake_off_rows_name_their_gain_set_and_source() {
    let app = test_app().await;
    let body = json!({"config": quick_config(),
                      "controllers": ["linear", "linear:seed-style", "geometric:formula"],
                      "runs": 1, "seed": 1});
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    let r = v["results"].as_array().unwrap();
    let sets: Vec<&str> = r.iter().map(|x| x["gains"].as_str().unwrap()).collect();
    assert_eq!(sets, ["default", "seed-style", "formula"]);
    assert!(
        r[0]["gains_source"].as_str().unwrap().contains("§8"),
        "{}",
        r[0]
    );
    assert!(
        r[1]["gains_source"]
            .as_str()
            .unwrap()
            .starts_with("seed-style"),
        "{}",
        r[1]
    );
    // Hand-written gains are "custom".
    let mut custom = serde_json::to_value(aerobat_sim::control::LinearGains::seed_style(
        &aerobat_sim::vehicle::builtin("crazyflie2").unwrap(),
    ))
    .unwrap();
    custom["kind"] = json!("linear");
    custom["lambda_per_s"] = json!(99.0);
    let body = json!({"config": quick_config(), "controllers": [custom], "runs": 1});
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    assert_eq!(a.json()["results"][0]["gains"], "custom");
    // An unknown set is refused naming the entry.
    let body =
        json!({"config": quick_config(), "controllers": ["linear", "linear:best"], "runs": 1});
    let e = error_of(
        &call_json(&app, "POST", "/api/compare", &body, &[]).await,
        422,
    );
    assert_eq!(e["field"], "controllers[1]", "{e}");
}
