//! HTTP API integration tests through the router (`oneshot`): every
//! endpoint, its success and its error paths, and the OpenAPI spec against
//! the routes served and docs/API.md.
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::collections::BTreeSet;
use std::net::SocketAddr;

use aerobat::server::{Limits, app};
use api_support::*;
use axum::extract::ConnectInfo;
use serde_json::{Value, json};

#[tokio::test]
async fn healthz_names_the_database() {
    let app = test_app().await;
    let a = call(&app, "GET", "/healthz", None, &[]).await;
    assert_eq!(a.status, 200);
    let v = a.json();
    assert_eq!(v["status"], "ok");
    assert_eq!(v["database"], "sqlite");
    assert_eq!(v["version"], env!("CARGO_PKG_VERSION"));
}

#[tokio::test]
async fn catalogue_endpoints() {
    let app = test_app().await;
    let v = call(&app, "GET", "/api/vehicles", None, &[]).await.json();
    let ids: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["crazyflie1", "crazyflie2"]);
    for x in v.as_array().unwrap() {
        assert!(
            x["derived"]["max_thrust_n"].as_f64().unwrap()
                > x["derived"]["hover_thrust_n"].as_f64().unwrap()
        );
        assert!(x["file"]["mass"]["value"].as_f64().unwrap() > 0.0);
    }

    // The library is every file of assets/presets, id = file stem.
    let lib = call(&app, "GET", "/api/presets/library", None, &[])
        .await
        .json();
    let got: BTreeSet<String> = lib
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["id"].as_str().unwrap().to_string())
        .collect();
    let dir = format!("{}/../../assets/presets", env!("CARGO_MANIFEST_DIR"));
    let want: BTreeSet<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "json").then(|| p.file_stem().unwrap().to_string_lossy().to_string())
        })
        .collect();
    assert_eq!(
        got, want,
        "state.rs LIBRARY_FILES must list every assets/presets file"
    );
    let tf = lib
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["id"] == "triple-flip")
        .unwrap();
    assert!(tf["title"].as_str().unwrap().contains("Triple"));
    assert_eq!(tf["config"]["vehicle"], "crazyflie2");

    let c = call(&app, "GET", "/api/controllers", None, &[]).await;
    assert_eq!(c.status, 200);
    let c = c.json();
    let kinds: Vec<&str> = c
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"linear"), "{kinds:?}");
    for g in c[0]["gains"].as_array().unwrap() {
        assert!(g["min"].as_f64().unwrap() <= g["max"].as_f64().unwrap());
        assert!(g["unit"].is_string());
    }
    let c1 = call(
        &app,
        "GET",
        "/api/controllers?vehicle=crazyflie1",
        None,
        &[],
    )
    .await
    .json();
    assert_ne!(c1[0]["gains"][0]["default"], c[0]["gains"][0]["default"]);
    let e = error_of(
        &call(&app, "GET", "/api/controllers?vehicle=nope", None, &[]).await,
        422,
    );
    assert_eq!(e["field"], "vehicle");
    let e = error_of(
        &call(&app, "GET", "/api/controllers?gravity_m_s2=99", None, &[]).await,
        422,
    );
    assert_eq!(e["field"], "gravity_m_s2");
    assert_eq!(e["allowed"], "0 to 30 m/s^2");
    error_of(
        &call(&app, "GET", "/api/controllers?gravity_m_s2=abc", None, &[]).await,
        400,
    );
    error_of(
        &call(&app, "GET", "/api/controllers?bogus=1", None, &[]).await,
        400,
    );
}

#[tokio::test]
async fn maneuver_check_reports_and_samples_the_profile() {
    let app = test_app().await;
    let tf = triple_flip();
    let body = json!({"vehicle": "crazyflie2", "maneuver": tf["maneuver"], "flight": tf["flight"], "samples": 100});
    let a = call_json(&app, "POST", "/api/maneuvers/check", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["report"]["kind"], "estimate");
    assert_eq!(v["report"]["feasible"], true);
    assert_eq!(v["profile"]["t_s"].as_array().unwrap().len(), 100);
    assert_eq!(
        v["profile"]["omega_d_rad_s"][0].as_array().unwrap().len(),
        100
    );
    let peak = v["profile"]["omega_d_rad_s"][0]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!((peak - 33.0).abs() < 0.5, "{peak}");
    let seg = &v["profile"]["segments"][0];
    let j = seg["joints_s"].as_array().unwrap();
    assert!(j[0].as_f64() < j[1].as_f64() && j[1].as_f64() < j[2].as_f64());
    assert!(seg["max_accel_rad_s2"].as_f64().unwrap() > 0.0);

    // A vehicle file inline works too.
    let vf = call(&app, "GET", "/api/vehicles", None, &[]).await.json()[1]["file"].clone();
    let body = json!({"vehicle": vf, "maneuver": tf["maneuver"]});
    assert_eq!(
        call_json(&app, "POST", "/api/maneuvers/check", &body, &[])
            .await
            .status,
        200
    );

    let mut bad = tf["maneuver"].clone();
    bad["segments"][0]["omega_max_rad_s"] = json!(-3);
    let body = json!({"vehicle": "crazyflie2", "maneuver": bad});
    let e = error_of(
        &call_json(&app, "POST", "/api/maneuvers/check", &body, &[]).await,
        422,
    );
    assert_eq!(e["field"], "maneuver.segments[0].omega_max_rad_s");
    assert_eq!(e["value"], "-3");
    assert_eq!(e["allowed"], "0.1 to 200 rad/s");

    let body = json!({"vehicle": "crazyflie2", "maneuver": tf["maneuver"], "samples": 1});
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/maneuvers/check", &body, &[]).await,
            422
        )["field"],
        "samples"
    );
    let body = json!({"vehicle": 7, "maneuver": tf["maneuver"]});
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/maneuvers/check", &body, &[]).await,
            422
        )["field"],
        "vehicle"
    );
    let body = json!({"vehicle": "crazyflie2"});
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/maneuvers/check", &body, &[]).await,
            422
        )["field"],
        "maneuver"
    );
    error_of(
        &call(
            &app,
            "POST",
            "/api/maneuvers/check",
            Some(b"{\"vehicle\":"),
            &[],
        )
        .await,
        400,
    );
}

#[tokio::test]
async fn simulate_answers_the_run() {
    let app = test_app().await;
    let body = json!({"config": quick_config(), "telemetry_rate_hz": 100});
    let a = call_json(&app, "POST", "/api/simulate", &body, &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["kind"], "simulation");
    assert_eq!(v["exit"], "completed");
    assert_eq!(v["telemetry_rate_hz"], 100.0);
    let n = v["telemetry"]["t_s"].as_array().unwrap().len();
    assert!(n > 100, "{n}");
    // Identical to the library simulating the same configuration.
    let cfg = aerobat_sim::RunConfig::from_value({
        let mut c = quick_config();
        c["sim"] = json!({"telemetry_rate_hz": 100.0});
        c
    })
    .unwrap();
    // (Through JSON text, as the answer came.)
    let want: Value = serde_json::from_str(
        &serde_json::to_string(&aerobat_sim::simulate(&cfg).unwrap()).unwrap(),
    )
    .unwrap();
    assert_eq!(v, want);

    // Downsampled.
    let body = json!({"config": quick_config(), "max_points": 50});
    let v = call_json(&app, "POST", "/api/simulate", &body, &[])
        .await
        .json();
    assert!(v["telemetry"]["t_s"].as_array().unwrap().len() <= 50);

    // Gzip when accepted.
    let bytes = serde_json::to_vec(&json!({"config": quick_config()})).unwrap();
    let a = call(
        &app,
        "POST",
        "/api/simulate",
        Some(&bytes),
        &[("accept-encoding", "gzip")],
    )
    .await;
    assert_eq!(a.status, 200);
    assert_eq!(a.headers["content-encoding"], "gzip");
    let mut d = flate2::read::GzDecoder::new(&a.body[..]);
    let mut s = String::new();
    std::io::Read::read_to_string(&mut d, &mut s).unwrap();
    assert_eq!(
        serde_json::from_str::<Value>(&s).unwrap()["exit"],
        "completed"
    );
}

#[tokio::test]
async fn simulate_error_paths() {
    let app = test_app().await;
    let post = |body: Value| {
        let app = app.clone();
        async move { call_json(&app, "POST", "/api/simulate", &body, &[]).await }
    };
    let mut c = quick_config();
    c["maneuver"]["segments"][0]["omega_max_rad_s"] = json!(-3);
    let e = error_of(&post(json!({"config": c})).await, 422);
    assert_eq!(e["field"], "config.maneuver.segments[0].omega_max_rad_s");
    assert_eq!(
        e["message"],
        "config.maneuver.segments[0].omega_max_rad_s: -3 is not allowed (allowed: 0.1 to 200 rad/s)"
    );

    let mut c = quick_config();
    c["plant"]["gravity_m_s2"] = json!("heavy");
    let e = error_of(&post(json!({"config": c})).await, 422);
    assert_eq!(e["field"], "config.plant.gravity_m_s2");

    let mut c = quick_config();
    c["bogus"] = json!(1);
    assert_eq!(
        error_of(&post(json!({"config": c})).await, 422)["field"],
        "config.bogus"
    );

    let mut c = quick_config();
    c["schema_version"] = json!(99);
    assert_eq!(
        error_of(&post(json!({"config": c})).await, 422)["field"],
        "config.schema_version"
    );

    // Too much simulated time (the simulator's MAX_SIM_TIME_S).
    let mut c = quick_config();
    c["flight"]["consecutive"] = json!(100);
    c["flight"]["settle_s"] = json!(60);
    let e = error_of(&post(json!({"config": c})).await, 422);
    assert_eq!(e["field"], "config.flight");
    // Too many physics steps (MAX_STEPS).
    let mut c = quick_config();
    c["flight"]["consecutive"] = json!(10);
    c["flight"]["settle_s"] = json!(30);
    c["plant"]["physics_dt_s"] = json!(0.00005);
    c["sim"] = json!({"control_rate_hz": 500, "telemetry_rate_hz": 500});
    let e = error_of(&post(json!({"config": c})).await, 422);
    assert_eq!(e["field"], "config.plant.physics_dt_s");
    // Too many telemetry samples: 413 naming the rate.
    let mut c = quick_config();
    c["flight"]["consecutive"] = json!(20);
    c["flight"]["settle_s"] = json!(20);
    let e = error_of(
        &post(json!({"config": c, "telemetry_rate_hz": 2000})).await,
        413,
    );
    assert_eq!(e["field"], "telemetry_rate_hz");
    // A telemetry rate that does not divide the physics rate.
    let e = error_of(
        &post(json!({"config": quick_config(), "telemetry_rate_hz": 333})).await,
        422,
    );
    assert_eq!(e["field"], "telemetry_rate_hz");
    assert_eq!(
        error_of(
            &post(json!({"config": quick_config(), "max_points": 1})).await,
            422
        )["field"],
        "max_points"
    );
    assert_eq!(
        error_of(&post(json!({"configg": 1})).await, 422)["field"],
        "configg"
    );
    assert_eq!(error_of(&post(json!({})).await, 422)["field"], "config");
    assert_eq!(
        error_of(&post(json!([1, 2])).await, 422)["field"],
        "(document)"
    );
    error_of(
        &call(&app, "POST", "/api/simulate", Some(b"{\"config\": }"), &[]).await,
        400,
    );
    error_of(
        &call(&app, "POST", "/api/simulate", Some(b"{} trailing"), &[]).await,
        400,
    );
    error_of(
        &call(&app, "POST", "/api/simulate", Some(b""), &[]).await,
        400,
    );
    let big = vec![b' '; 2 * 1024 * 1024];
    error_of(
        &call(&app, "POST", "/api/simulate", Some(&big), &[]).await,
        413,
    );
}

#[tokio::test]
async fn simulate_refuses_runs_over_the_limits_with_429() {
    let limits = Limits {
        runs_per_client: 1,
        runs_in_flight: 2,
        ..Limits::default()
    };
    let state = state_with(limits).await;
    let app = app(state.clone());
    let client: SocketAddr = "10.0.0.7:5000".parse().unwrap();
    let body = serde_json::to_vec(&json!({"config": quick_config()})).unwrap();
    let send = |ip: SocketAddr| {
        let app = app.clone();
        let body = body.clone();
        async move {
            let mut req = axum::http::Request::post("/api/simulate")
                .header("content-type", "application/json")
                .body(axum::body::Body::from(body))
                .unwrap();
            req.extensions_mut().insert(ConnectInfo(ip));
            let resp = tower::ServiceExt::oneshot(app, req).await.unwrap();
            (
                resp.status().as_u16(),
                resp.headers().get("retry-after").cloned(),
            )
        }
    };
    // This client already has a run in flight.
    let held = state.runs.admit(Some(client.ip())).unwrap();
    let (status, retry) = send(client).await;
    assert_eq!(status, 429);
    assert_eq!(retry.unwrap(), "1");
    // Another client still gets through.
    assert_eq!(send("10.0.0.8:5000".parse().unwrap()).await.0, 200);
    // The server-wide limit.
    let held2 = state.runs.admit(None).unwrap();
    assert_eq!(send("10.0.0.9:5000".parse().unwrap()).await.0, 429);
    drop((held, held2));
    assert_eq!(send(client).await.0, 200);
    assert_eq!(state.runs.in_flight(), 0);
}

async fn create(app: &axum::Router, title: &str, config: Value) -> Value {
    let a = call_json(
        app,
        "POST",
        "/api/presets",
        &json!({"title": title, "description": "d", "config": config}),
        &[],
    )
    .await;
    assert_eq!(a.status, 201, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(
        a.headers["location"],
        format!("/api/presets/{}", v["id"].as_str().unwrap())
    );
    v
}

#[tokio::test]
async fn presets_crud_revisions_and_tokens() {
    let app = test_app().await;
    let p = create(&app, "My triple", triple_flip()).await;
    let id = p["id"].as_str().unwrap().to_string();
    let token = p["owner_token"].as_str().unwrap().to_string();
    assert_eq!(id.len(), 12);
    assert!(id.chars().all(|c| c.is_ascii_alphanumeric()));
    assert_eq!(p["revision"], 1);
    assert_eq!(p["forked_from"], Value::Null);
    let cfg1 = p["config"].clone();
    assert_eq!(cfg1["maneuver"], triple_flip()["maneuver"]);
    let auth = format!("Bearer {token}");

    let g = call(&app, "GET", &format!("/api/presets/{id}"), None, &[]).await;
    assert_eq!(g.status, 200);
    assert_eq!(g.headers["etag"], "\"1\"");
    let g = g.json();
    assert_eq!(g["title"], "My triple");
    assert!(g.get("owner_token").is_none());

    // Writes need the token.
    let mut c2 = triple_flip();
    c2["seed"] = json!(7);
    let body = json!({"title": "My triple v2", "config": c2});
    error_of(
        &call_json(&app, "PUT", &format!("/api/presets/{id}"), &body, &[]).await,
        401,
    );
    error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &body,
            &[("authorization", "Bearer nope")],
        )
        .await,
        403,
    );
    error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &body,
            &[("authorization", "Basic abc")],
        )
        .await,
        401,
    );
    let e = error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &body,
            &[("authorization", &auth), ("if-match", "\"5\"")],
        )
        .await,
        409,
    );
    assert_eq!(e["code"], "revision_conflict");
    error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &body,
            &[("authorization", &auth), ("if-match", "x")],
        )
        .await,
        400,
    );
    let mut bad = body.clone();
    bad["config"]["seed"] = json!(-1);
    assert_eq!(
        error_of(
            &call_json(
                &app,
                "PUT",
                &format!("/api/presets/{id}"),
                &bad,
                &[("authorization", &auth)]
            )
            .await,
            422
        )["field"],
        "config.seed"
    );
    let u = call_json(
        &app,
        "PUT",
        &format!("/api/presets/{id}"),
        &body,
        &[("authorization", &auth), ("if-match", "\"1\"")],
    )
    .await;
    assert_eq!(u.status, 200);
    assert_eq!(u.json()["revision"], 2);
    let u = call_json(
        &app,
        "PUT",
        &format!("/api/presets/{id}"),
        &json!({"title": "v3", "config": triple_flip()}),
        &[("authorization", &auth)],
    )
    .await;
    assert_eq!(u.json()["revision"], 3);

    // History is immutable.
    let revs = call(
        &app,
        "GET",
        &format!("/api/presets/{id}/revisions"),
        None,
        &[],
    )
    .await
    .json();
    let titles: Vec<&str> = revs
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["title"].as_str().unwrap())
        .collect();
    assert_eq!(titles, ["My triple", "My triple v2", "v3"]);
    let r1 = call(
        &app,
        "GET",
        &format!("/api/presets/{id}/revisions/1"),
        None,
        &[],
    )
    .await
    .json();
    assert_eq!(r1["config"], cfg1);
    assert_eq!(r1["revision"], 1);
    assert_eq!(r1["current_revision"], 3);
    let r2 = call(
        &app,
        "GET",
        &format!("/api/presets/{id}/revisions/2"),
        None,
        &[],
    )
    .await
    .json();
    assert_eq!(r2["config"]["seed"], 7);
    error_of(
        &call(
            &app,
            "GET",
            &format!("/api/presets/{id}/revisions/9"),
            None,
            &[],
        )
        .await,
        404,
    );
    error_of(
        &call(
            &app,
            "GET",
            &format!("/api/presets/{id}/revisions/0"),
            None,
            &[],
        )
        .await,
        404,
    );
    error_of(
        &call(
            &app,
            "GET",
            &format!("/api/presets/{id}/revisions/abc"),
            None,
            &[],
        )
        .await,
        400,
    );

    // Search.
    create(&app, "Cobra thing", preset_json("cobra")).await;
    let l = call(&app, "GET", "/api/presets?q=TRIPLE", None, &[])
        .await
        .json();
    assert_eq!(l["total"], 0, "the title is v3 now: {l}");
    let l = call(&app, "GET", "/api/presets?q=cobra&limit=5", None, &[])
        .await
        .json();
    assert_eq!(l["total"], 1);
    assert!(l["items"][0].get("config").is_none());
    let l = call(&app, "GET", "/api/presets", None, &[]).await.json();
    assert_eq!(l["total"], 2);
    assert_eq!(l["items"].as_array().unwrap().len(), 2);
    let l = call(&app, "GET", "/api/presets?q=100%25_", None, &[])
        .await
        .json();
    assert_eq!(l["total"], 0);
    assert_eq!(
        error_of(
            &call(&app, "GET", "/api/presets?limit=0", None, &[]).await,
            422
        )["field"],
        "limit"
    );
    assert_eq!(
        error_of(
            &call(&app, "GET", "/api/presets?offset=-1", None, &[]).await,
            422
        )["field"],
        "offset"
    );
    error_of(
        &call(&app, "GET", "/api/presets?limit=x", None, &[]).await,
        400,
    );

    // Delete.
    error_of(
        &call(&app, "DELETE", &format!("/api/presets/{id}"), None, &[]).await,
        401,
    );
    error_of(
        &call(
            &app,
            "DELETE",
            &format!("/api/presets/{id}"),
            None,
            &[("authorization", "Bearer x")],
        )
        .await,
        403,
    );
    let d = call(
        &app,
        "DELETE",
        &format!("/api/presets/{id}"),
        None,
        &[("authorization", &auth)],
    )
    .await;
    assert_eq!(d.status, 204);
    error_of(
        &call(&app, "GET", &format!("/api/presets/{id}"), None, &[]).await,
        404,
    );
    error_of(
        &call(
            &app,
            "GET",
            &format!("/api/presets/{id}/revisions"),
            None,
            &[],
        )
        .await,
        404,
    );
    error_of(
        &call(
            &app,
            "DELETE",
            &format!("/api/presets/{id}"),
            None,
            &[("authorization", &auth)],
        )
        .await,
        404,
    );
    error_of(
        &call(&app, "GET", "/api/presets/AAAAAAAAAAAA", None, &[]).await,
        404,
    );
    error_of(
        &call(&app, "GET", "/api/presets/not-an-id", None, &[]).await,
        404,
    );
}

#[tokio::test]
async fn preset_body_validation() {
    let app = test_app().await;
    let post = |b: Value| {
        let app = app.clone();
        async move { call_json(&app, "POST", "/api/presets", &b, &[]).await }
    };
    assert_eq!(
        error_of(
            &post(json!({"title": "  ", "config": triple_flip()})).await,
            422
        )["field"],
        "title"
    );
    assert_eq!(
        error_of(
            &post(json!({"title": "x".repeat(201), "config": triple_flip()})).await,
            422
        )["field"],
        "title"
    );
    assert_eq!(
        error_of(
            &post(
                json!({"title": "t", "description": "x".repeat(10_001), "config": triple_flip()})
            )
            .await,
            422
        )["field"],
        "description"
    );
    assert_eq!(
        error_of(&post(json!({"config": triple_flip()})).await, 422)["field"],
        "title"
    );
    assert_eq!(
        error_of(&post(json!({"title": "t"})).await, 422)["field"],
        "config"
    );
    let mut c = triple_flip();
    c["vehicle"] = json!("nope");
    assert_eq!(
        error_of(&post(json!({"title": "t", "config": c})).await, 422)["field"],
        "config.vehicle"
    );
    // A config without schema_version (the oldest files) loads.
    let mut c = triple_flip();
    c.as_object_mut().unwrap().remove("schema_version");
    let p = create(&app, "old", c).await;
    assert_eq!(p["config"]["schema_version"], 2);
}

#[tokio::test]
async fn fork_import_export() {
    let app = test_app().await;
    let p = create(&app, "Original", triple_flip()).await;
    let id = p["id"].as_str().unwrap();
    let f = call_json(
        &app,
        "POST",
        &format!("/api/presets/{id}/fork"),
        &json!({}),
        &[],
    )
    .await;
    assert_eq!(f.status, 201);
    let f = f.json();
    assert_eq!(f["title"], "Original (fork)");
    assert_eq!(f["forked_from"], json!({"id": id, "revision": 1}));
    assert_ne!(f["owner_token"], p["owner_token"]);
    assert_eq!(f["config"], p["config"]);
    // Fork with no body at all, and of a named revision.
    let f2 = call(&app, "POST", &format!("/api/presets/{id}/fork"), None, &[]).await;
    assert_eq!(f2.status, 201);
    let f3 = call_json(
        &app,
        "POST",
        &format!("/api/presets/{id}/fork"),
        &json!({"title": "Mine", "revision": 1}),
        &[],
    )
    .await
    .json();
    assert_eq!(f3["title"], "Mine");
    error_of(
        &call_json(
            &app,
            "POST",
            &format!("/api/presets/{id}/fork"),
            &json!({"revision": 4}),
            &[],
        )
        .await,
        404,
    );
    assert_eq!(
        error_of(
            &call_json(
                &app,
                "POST",
                &format!("/api/presets/{id}/fork"),
                &json!({"revision": 0}),
                &[]
            )
            .await,
            422
        )["field"],
        "revision"
    );
    error_of(
        &call_json(
            &app,
            "POST",
            "/api/presets/AAAAAAAAAAAA/fork",
            &json!({}),
            &[],
        )
        .await,
        404,
    );
    error_of(
        &call(
            &app,
            "POST",
            &format!("/api/presets/{id}/fork"),
            Some(b"{"),
            &[],
        )
        .await,
        400,
    );

    // Export → import round trip keeps the provenance.
    let fid = f["id"].as_str().unwrap();
    let x = call(
        &app,
        "GET",
        &format!("/api/presets/{fid}/export"),
        None,
        &[],
    )
    .await;
    assert_eq!(x.status, 200);
    assert!(
        x.headers["content-disposition"]
            .to_str()
            .unwrap()
            .contains(".aerobat.json")
    );
    let file = x.json();
    assert_eq!(file["aerobat_preset"], 1);
    assert_eq!(file["forked_from"]["id"], id);
    let i = call_json(&app, "POST", "/api/presets/import", &file, &[]).await;
    assert_eq!(i.status, 201);
    let i = i.json();
    assert_ne!(i["id"], f["id"]);
    assert_eq!(i["config"], f["config"]);
    assert_eq!(i["forked_from"], f["forked_from"]);
    let mut bad = file.clone();
    bad["aerobat_preset"] = json!(2);
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/presets/import", &bad, &[]).await,
            422
        )["field"],
        "aerobat_preset"
    );
    let mut bad = file.clone();
    bad["config"]["flight"]["consecutive"] = json!(0);
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/presets/import", &bad, &[]).await,
            422
        )["field"],
        "config.flight.consecutive"
    );
    let mut bad = file.clone();
    bad["forked_from"] = json!({"id": "x", "revision": 1});
    assert_eq!(
        error_of(
            &call_json(&app, "POST", "/api/presets/import", &bad, &[]).await,
            422
        )["field"],
        "forked_from"
    );
    error_of(
        &call(&app, "GET", "/api/presets/AAAAAAAAAAAA/export", None, &[]).await,
        404,
    );
}

#[tokio::test]
async fn unknown_routes_and_methods_are_json_errors() {
    let app = test_app().await;
    assert_eq!(
        error_of(&call(&app, "GET", "/api/nope", None, &[]).await, 404)["code"],
        "no_route"
    );
    assert_eq!(
        error_of(
            &call(&app, "POST", "/api/vehicles/x/y", None, &[]).await,
            404
        )["code"],
        "no_route"
    );
    assert_eq!(
        error_of(&call(&app, "DELETE", "/api/vehicles", None, &[]).await, 405)["code"],
        "method_not_allowed"
    );
    assert_eq!(
        error_of(&call(&app, "GET", "/api/simulate", None, &[]).await, 405)["code"],
        "method_not_allowed"
    );
    // /api/live without an upgrade.
    assert_eq!(
        error_of(&call(&app, "GET", "/api/live", None, &[]).await, 400)["code"],
        "websocket_required"
    );
    // No web bundle: a plain 404 outside /api.
    assert_eq!(call(&app, "GET", "/", None, &[]).await.status, 404);
}

#[tokio::test]
async fn serves_the_web_bundle_with_spa_fallback() {
    let dir = temp_dir("web");
    std::fs::write(
        dir.join("index.html"),
        "<!doctype html><title>Aerobat</title>",
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("assets")).unwrap();
    std::fs::write(dir.join("assets/app.js"), "console.log(1)").unwrap();
    let app = app(state_with(Limits::default()).await.with_web_dir(Some(dir)));
    let a = call(&app, "GET", "/", None, &[]).await;
    assert_eq!(a.status, 200);
    assert!(String::from_utf8_lossy(&a.body).contains("Aerobat"));
    let a = call(&app, "GET", "/assets/app.js", None, &[]).await;
    assert_eq!(a.status, 200);
    assert_eq!(a.body, b"console.log(1)");
    // A client-side route falls back to index.html.
    let a = call(&app, "GET", "/presets/k3J9xq2bT1", None, &[]).await;
    assert_eq!(a.status, 200);
    assert!(String::from_utf8_lossy(&a.body).contains("<title>Aerobat"));
    // The API keeps its JSON 404.
    assert_eq!(
        error_of(&call(&app, "GET", "/api/nope", None, &[]).await, 404)["code"],
        "no_route"
    );
}

/// (method, path) of every operation in the spec.
fn spec_operations(spec: &Value) -> BTreeSet<(String, String)> {
    let mut out = BTreeSet::new();
    for (path, item) in spec["paths"].as_object().unwrap() {
        for m in ["get", "post", "put", "delete", "patch"] {
            if item.get(m).is_some() {
                out.insert((m.to_uppercase(), path.clone()));
            }
        }
    }
    out
}

/// (method, path) of every endpoint written in docs/API.md (before "Later issues").
fn documented_operations() -> BTreeSet<(String, String)> {
    let text = std::fs::read_to_string(format!("{}/../../docs/API.md", env!("CARGO_MANIFEST_DIR")))
        .unwrap();
    let text = text.split("## Later issues").next().unwrap();
    let mut out = BTreeSet::new();
    for m in ["GET", "POST", "PUT", "DELETE"] {
        for piece in text.split(&format!("`{m} /")).skip(1) {
            let path: String = piece
                .chars()
                .take_while(|c| *c != '`' && *c != '?' && *c != ' ')
                .collect();
            out.insert((m.to_string(), format!("/{path}")));
        }
    }
    out
}

#[tokio::test]
async fn openapi_spec_lists_exactly_the_routes_served() {
    let app = test_app().await;
    let a = call(&app, "GET", "/api/openapi.json", None, &[]).await;
    assert_eq!(a.status, 200);
    let spec = a.json();
    assert!(spec["openapi"].as_str().unwrap().starts_with("3."));
    let ops = spec_operations(&spec);
    // The spec and the design document agree.
    assert_eq!(ops, documented_operations(), "spec vs docs/API.md");
    // Every operation of the spec is served (not the router's 404/405).
    for (m, path) in &ops {
        let uri = path.replace("{id}", "AAAAAAAAAAAA").replace("{n}", "1");
        let r = call(&app, m, &uri, Some(b"{}"), &[]).await;
        assert_ne!(r.status, 405, "{m} {path}");
        if r.status == 404 {
            assert_ne!(r.json()["error"]["code"], "no_route", "{m} {path}");
        }
    }
    // And an operation not in the spec is not served.
    for (m, path) in [
        ("PUT", "/api/vehicles"),
        ("DELETE", "/api/presets"),
        ("POST", "/healthz"),
    ] {
        assert!(!ops.contains(&(m.to_string(), path.to_string())));
        let r = call(&app, m, path, None, &[]).await;
        assert!(
            r.status == 405 || r.status == 404,
            "{m} {path}: {}",
            r.status
        );
    }
    // The error shape and the sim types are in the components.
    assert!(spec["components"]["schemas"]["ErrorBody"].is_object());
    assert!(spec["components"]["securitySchemes"]["owner_token"].is_object());
}
