//! The bake-off endpoint `POST /api/compare`, and the controller internals
//! and PE figures that `POST /api/simulate` and the live WebSocket carry.
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::time::Duration;

use aerobat::server::{Limits, app};
use api_support::*;
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

/// The quick configuration flown by the Chapter-4 adaptive controller.
fn adaptive_config() -> Value {
    let mut c = quick_config();
    c["controller"] = json!({"kind": "adaptive"});
    let v = aerobat_sim::vehicle::builtin(c["vehicle"].as_str().unwrap()).unwrap();
    let ctrl = aerobat_sim::control::ControllerConfig::default_named("adaptive", &v).unwrap();
    c["controller"] = serde_json::to_value(ctrl).unwrap();
    c
}

#[tokio::test]
async fn compare_answers_the_bake_off_table() {
    let app = test_app().await;
    let body = json!({"config": quick_config(), "controllers": ["linear", "adaptive"],
                      "runs": 2, "seed": 5, "plant": "rotor", "sensors": "real"});
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["seeds"], json!([5, 6]));
    assert_eq!(v["plant"], "rotor");
    let r = v["results"].as_array().unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(
        (r[0]["controller"].as_str(), r[1]["controller"].as_str()),
        (Some("linear"), Some("adaptive"))
    );
    for x in r {
        assert_eq!(x["runs"], 2);
        for k in ["rho_rad", "rho_rms", "theta_max_deg", "altitude_lost_m"] {
            let s = &x[k];
            let (mean, min, max) = (
                s["mean"].as_f64().unwrap(),
                s["min"].as_f64().unwrap(),
                s["max"].as_f64().unwrap(),
            );
            assert!(
                min <= mean && mean <= max && s["std"].as_f64().unwrap() >= 0.0,
                "{k}: {s}"
            );
        }
    }
    assert_eq!(r[0]["rho_change_pct"], 0.0);
    // The same table as the library computes.
    let mut cfg = aerobat_sim::RunConfig::from_value(quick_config()).unwrap();
    cfg.plant.actuator =
        aerobat_sim::ActuatorConfig::default_named("rotor", &cfg.vehicle.resolve().unwrap())
            .unwrap();
    cfg.sensors.mode = aerobat_sim::sensing::SensorMode::Real;
    let veh = cfg.vehicle.resolve().unwrap();
    let ctrls: Vec<_> = ["linear", "adaptive"]
        .iter()
        .map(|k| aerobat_sim::control::ControllerConfig::default_named(k, &veh).unwrap())
        .collect();
    let want = aerobat_sim::analysis::bake_off(&cfg, &ctrls, 2, 5).unwrap();
    let want: Value = serde_json::from_str(&serde_json::to_string(&want).unwrap()).unwrap();
    assert_eq!(v, want);

    // A controller given as a whole configuration (the editor's gains) is flown as given.
    let mut lin = serde_json::to_value(&ctrls[0]).unwrap();
    lin["lambda_per_s"] = json!(60.0);
    let body = json!({"config": quick_config(), "controllers": ["linear", lin], "runs": 1});
    let v = call_json(&app, "POST", "/api/compare", &body, &[])
        .await
        .json();
    let r = v["results"].as_array().unwrap();
    assert_eq!(r[1]["controller"], "linear");
    assert_ne!(r[0]["rho_rad"]["mean"], r[1]["rho_rad"]["mean"], "{v}");
}

#[tokio::test]
async fn compare_randomize_answers_the_monte_carlo_table() {
    let app = test_app().await;
    let body = json!({"config": quick_config(), "controllers": ["linear", "lyapunov"],
                      "randomize": 3, "seed": 4, "plant": "rotor", "sensors": "real"});
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["draws"], 3);
    assert_eq!(v["uncertainty"], "Crazyflie 2.x, typical");
    // The library's table for the same request: same seed, same draws, same figures.
    let mut cfg = aerobat_sim::RunConfig::from_value(quick_config()).unwrap();
    cfg.sensors.mode = aerobat_sim::sensing::SensorMode::Real;
    let veh = cfg.vehicle.resolve().unwrap();
    cfg.plant.actuator = aerobat_sim::ActuatorConfig::default_named("rotor", &veh).unwrap();
    let ctrls: Vec<_> = ["linear", "lyapunov"]
        .iter()
        .map(|k| aerobat_sim::control::ControllerConfig::default_named(k, &veh).unwrap())
        .collect();
    let set = aerobat_sim::plant::builtin_uncertainty("crazyflie-typical").unwrap();
    let want = aerobat_sim::analysis::monte_carlo(&cfg, &ctrls, &set, 3, 4).unwrap();
    let want: Value = serde_json::from_str(&serde_json::to_string(&want).unwrap()).unwrap();
    assert_eq!(v, want);
    let again = call_json(&app, "POST", "/api/compare", &body, &[])
        .await
        .json();
    assert_eq!(v, again, "same seed, same table");
}

#[tokio::test]
async fn compare_errors_name_the_field() {
    let app = test_app().await;
    let ok = |extra: Value| {
        let mut b = json!({"config": quick_config(), "controllers": ["linear"], "runs": 1});
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        b
    };
    let cases: Vec<(Value, u16, &str)> = vec![
        (ok(json!({"runs": 0})), 422, "runs"),
        (ok(json!({"runs": 21})), 422, "runs"),
        (ok(json!({"controllers": []})), 422, "controllers"),
        (
            ok(json!({"controllers": vec!["linear"; 7]})),
            422,
            "controllers",
        ),
        (
            ok(json!({"controllers": ["linear", "pid"]})),
            422,
            "controllers[1]",
        ),
        (ok(json!({"controllers": [3]})), 422, "controllers[0]"),
        // (serde reports shape errors inside the tagged controller at the entry)
        (
            ok(json!({"controllers": [{"kind": "linear", "k_p": [1, 2]}]})),
            422,
            "controllers[0]",
        ),
        (
            ok(
                json!({"controllers": [{"kind": "linear", "k_p": [5.0, 0.001, 0.001], "k_i": [1e-6, 1e-6, 1e-6], "lambda_per_s": 100}]}),
            ),
            422,
            "controllers[0].k_p[0]",
        ),
        (ok(json!({"plant": "quantum"})), 422, "plant"),
        (ok(json!({"sensors": "perfect"})), 422, "sensors"),
        (ok(json!({"seed": -1})), 422, "seed"),
        (ok(json!({"surprise": 1})), 422, "surprise"),
        (ok(json!({"randomize": 0})), 422, "randomize"),
        (ok(json!({"randomize": 201})), 422, "randomize"),
        (
            ok(json!({"uncertainty": "crazyflie-typical"})),
            422,
            "uncertainty",
        ),
        (
            ok(json!({"randomize": 2, "uncertainty": "nowhere"})),
            422,
            "uncertainty",
        ),
        (
            ok(
                json!({"randomize": 2, "uncertainty": {"title": "t", "parameters": {"mass_scale": {"distribution": "uniform", "low": 0.1, "high": 1.0, "unit": "", "source": "s"}}}}),
            ),
            422,
            "uncertainty.parameters.mass_scale.low",
        ),
        (
            ok(json!({"config": {"schema_version": 1}})),
            422,
            "config.vehicle",
        ),
        // An unsaturated theory plant cannot be flown on the rotor plant.
        (
            {
                let mut cfg = quick_config();
                cfg["plant"]["actuator"] = json!({"kind": "ideal"});
                cfg["plant"]["saturate"] = json!(false);
                let mut b = ok(json!({"plant": "rotor"}));
                b["config"] = cfg;
                b
            },
            422,
            "config.plant.saturate",
        ),
    ];
    for (body, status, field) in cases {
        let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
        let e = error_of(&a, status);
        assert_eq!(e["field"], field, "{body}: {e}");
        assert!(e["allowed"].is_string(), "{e}");
    }
    // Too much simulated time in all: 20 runs × 6 controllers of a 60 s flight.
    let mut long = quick_config();
    long["flight"]["settle_s"] = json!(60.0);
    let body = json!({"config": long, "controllers": vec!["linear"; 6], "runs": 20});
    let e = error_of(
        &call_json(&app, "POST", "/api/compare", &body, &[]).await,
        422,
    );
    assert_eq!(e["field"], "runs", "{e}");
    // Malformed JSON.
    let a = call(&app, "POST", "/api/compare", Some(b"{"), &[]).await;
    assert_eq!(error_of(&a, 400)["code"], "malformed_json");
}

#[tokio::test]
async fn compare_is_refused_when_the_pool_is_full() {
    let limits = Limits {
        runs_in_flight: 1,
        ..Limits::default()
    };
    let state = state_with(limits).await;
    let app = app(state.clone());
    let body = json!({"config": quick_config(), "controllers": ["linear"], "runs": 1});
    let held = state.runs.admit(None).unwrap();
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    error_of(&a, 429);
    drop(held);
    let a = call_json(&app, "POST", "/api/compare", &body, &[]).await;
    assert_eq!(a.status, 200);
    assert_eq!(state.runs.in_flight(), 0);
}

#[tokio::test]
async fn simulate_carries_internals_and_pe_figures() {
    let app = test_app().await;
    let body = json!({"config": adaptive_config(), "max_points": 400});
    let a = call_json(&app, "POST", "/api/simulate", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    let int = &v["internals"];
    assert_eq!(int["controller"], "adaptive");
    let names: Vec<&str> = int["names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    for n in [
        "tau_f_b1_nm",
        "tau_f_hat_b1_nm",
        "a_hat_b1_per_s",
        "b_hat_b1_per_s",
        "theta1_b1",
        "eps_b1",
    ] {
        assert!(names.contains(&n), "{n}");
    }
    let t = int["t_s"].as_array().unwrap();
    assert!(!t.is_empty());
    let tel_t: Vec<f64> = v["telemetry"]["t_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(tel_t.len() <= 400);
    for x in t {
        assert!(
            tel_t.contains(&x.as_f64().unwrap()),
            "internals at a dropped instant {x}"
        );
    }
    for s in int["values"].as_array().unwrap() {
        assert_eq!(s.as_array().unwrap().len(), t.len());
    }
    // The full-rate run has more internal samples than the downsampled one.
    let full = call_json(
        &app,
        "POST",
        "/api/simulate",
        &json!({"config": adaptive_config()}),
        &[],
    )
    .await
    .json();
    assert!(full["internals"]["t_s"].as_array().unwrap().len() > t.len());
    // PE figures, the same with and without downsampling (computed at full rate).
    let pe = v["excitation"].as_array().unwrap();
    assert_eq!(pe.len(), 3);
    assert_eq!(v["excitation"], full["excitation"]);
    let b1 = &pe[0];
    assert_eq!(
        (b1["axis"].as_str(), b1["t0_s"].as_f64()),
        (Some("b1"), Some(0.35))
    );
    assert!(b1["rho1"].as_f64().unwrap() <= b1["rho2"].as_f64().unwrap());
    assert!(b1["rho2"].as_f64().unwrap() > 0.0);
    // A window longer than the maneuver: no figures; out of range: an error.
    let body = json!({"config": adaptive_config(), "max_points": 400, "pe_t0_s": 5.0});
    let v = call_json(&app, "POST", "/api/simulate", &body, &[])
        .await
        .json();
    assert!(v.get("excitation").is_none(), "{}", v["excitation"]);
    let body = json!({"config": adaptive_config(), "pe_t0_s": 0.0});
    let e = error_of(
        &call_json(&app, "POST", "/api/simulate", &body, &[]).await,
        422,
    );
    assert_eq!(e["field"], "pe_t0_s");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn live_results_carry_internals_and_pe_figures() {
    let addr = bind(app(state_with(Limits::default()).await)).await;
    let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/live"))
        .await
        .unwrap();
    let msg =
        json!({"v": 1, "type": "config", "id": 1, "config": adaptive_config(), "max_points": 300});
    ws.send(Message::text(msg.to_string())).await.unwrap();
    let r = loop {
        let m = tokio::time::timeout(Duration::from_secs(30), ws.next())
            .await
            .unwrap()
            .unwrap()
            .unwrap();
        if let Message::Text(t) = m {
            break serde_json::from_str::<Value>(t.as_str()).unwrap();
        }
    };
    assert_eq!(
        (r["v"].as_u64(), r["type"].as_str()),
        (Some(1), Some("result")),
        "{r}"
    );
    let run = &r["run"];
    let int = &run["internals"];
    assert_eq!(int["controller"], "adaptive");
    let n = int["t_s"].as_array().unwrap().len();
    assert!(n > 0 && n <= 300);
    let cols = run["columns"]["t_s"].as_array().unwrap();
    for x in int["t_s"].as_array().unwrap() {
        assert!(cols.contains(x));
    }
    assert_eq!(run["excitation"].as_array().unwrap().len(), 3);
}
