//! Certified-region maps through the router and a real socket: the fields a
//! map can vary, a whole map whose nodes agree with `POST /api/certify` of
//! the same gains, the streamed refinement (coarse first, every node once,
//! a new request cancels the old), and bad input naming its field. Every
//! reply fits the OpenAPI document.
#![allow(clippy::unwrap_used)]

mod api_support;

use std::sync::LazyLock;
use std::time::Duration;

use api_support::*;
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

static MAP: LazyLock<jsonschema::Validator> = LazyLock::new(|| component_validator("RegionMap"));
static REPLY: LazyLock<jsonschema::Validator> =
    LazyLock::new(|| component_validator("RegionReply"));
static FIELDS: LazyLock<jsonschema::Validator> =
    LazyLock::new(|| component_validator("FieldsReply"));

/// K_P,2 × K_I,2 of the triple flip: both sides of the boundary.
fn request(n: usize) -> Value {
    json!({
        "config": triple_flip(),
        "x": {"field": "controller.k_p[1]", "lo": 1e-6, "hi": 1.0, "scale": "log"},
        "y": {"field": "controller.k_i[1]", "lo": 1e-8, "hi": 1e-2, "scale": "log"},
        "n": n
    })
}

#[tokio::test]
async fn fields_list_the_certificate_gains_with_units_and_ranges() {
    let app = test_app().await;
    let a = call_json(
        &app,
        "POST",
        "/api/region/fields",
        &json!({"config": triple_flip()}),
        &[],
    )
    .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert!(
        schema_errors(&FIELDS, &v).is_empty(),
        "{:?}",
        schema_errors(&FIELDS, &v)
    );
    let fields = v["fields"].as_array().unwrap();
    let lambda = fields
        .iter()
        .find(|f| f["field"] == "controller.lambda_per_s")
        .unwrap();
    assert_eq!(lambda["unit"], "1/s");
    // The preset flies the catalogue's default linear gains.
    let vehicle = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    let linear = aerobat_sim::control::ControllerConfig::default_named("linear", &vehicle).unwrap();
    let default_lambda = serde_json::to_value(&linear).unwrap()["lambda_per_s"].clone();
    assert!(default_lambda.as_f64().is_some(), "{default_lambda}");
    assert_eq!(lambda["value"], default_lambda);
    assert!(lambda["max"].as_f64().unwrap() > default_lambda.as_f64().unwrap());
    assert!(fields.iter().any(|f| f["field"] == "controller.k_i[2]"));
    assert!(
        fields
            .iter()
            .any(|f| f["field"] == "maneuver.segments[0].omega_max_rad_s")
    );
    // the geometric controller has none
    let geo = preset_json("gains/geometric");
    let a = call_json(
        &app,
        "POST",
        "/api/region/fields",
        &json!({"config": geo}),
        &[],
    )
    .await;
    assert_eq!(a.json()["fields"], json!([]));
}

#[tokio::test]
async fn a_map_agrees_with_certify_node_by_node() {
    let app = test_app().await;
    let a = call_json(&app, "POST", "/api/region", &request(5), &[]).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let map = a.json();
    let broken = schema_errors(&MAP, &map);
    assert!(broken.is_empty(), "{broken:?}");
    assert_eq!(map["kind"], "bound");
    assert_eq!(map["gamma"]["mode"], "configured");
    let gamma = map["gamma"]["gamma_per_s"].as_f64().unwrap();
    let cells = map["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 25);
    let certified = cells.iter().filter(|c| c["certified"] == true).count();
    assert!(certified > 0 && certified < 25, "{certified}");
    assert_eq!(map["counts"]["certified"], certified);
    assert!(!map["contour"].as_array().unwrap().is_empty());
    for c in cells.iter().step_by(3) {
        let mut cfg = triple_flip();
        let v = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
        let mut gains = aerobat_sim::control::LinearGains::default_for(&v);
        if let Some(ctrl) = cfg.get("controller") {
            gains = serde_json::from_value(ctrl.clone()).unwrap();
        }
        gains.k_p[1] = c["x"].as_f64().unwrap();
        gains.k_i[1] = c["y"].as_f64().unwrap();
        let mut ctrl =
            serde_json::to_value(aerobat_sim::control::ControllerConfig::Linear(gains)).unwrap();
        ctrl["kind"] = json!("linear");
        cfg["controller"] = ctrl;
        let rep = call_json(
            &app,
            "POST",
            "/api/certify",
            &json!({"config": cfg, "gamma_per_s": gamma}),
            &[],
        )
        .await
        .json();
        assert_eq!(rep["certified"], c["certified"], "{c}");
        assert_eq!(rep["decay_rate_per_s"], c["decay_rate_per_s"], "{c}");
        assert_eq!(rep["rho_bound_rad"], c["rho_bound_rad"], "{c}");
        assert_eq!(rep["margin"], c["margin"], "{c}");
        assert_eq!(rep["binding_block"], c["binding_block"], "{c}");
    }
}

#[tokio::test]
async fn bad_maps_name_their_field() {
    let app = test_app().await;
    let cases = [
        ("/x/field", json!("controller.nope"), "x.field"),
        ("/y/hi", json!(0.5), "y.hi"),
        ("/x/lo", json!(0.0), "x.lo"),
        ("/n", json!(101), "n"),
        ("/n", json!(1), "n"),
        ("/e0_rad_s", json!(-1.0), "e0_rad_s"),
        ("/gamma", json!("fixed"), "gamma_per_s"),
    ];
    for (pointer, value, field) in cases {
        let mut body = request(4);
        match body.pointer_mut(pointer) {
            Some(v) => *v = value.clone(),
            None => body[&pointer[1..]] = value.clone(),
        }
        let a = call_json(&app, "POST", "/api/region", &body, &[]).await;
        let e = error_of(&a, 422);
        assert_eq!(e["field"], field, "{pointer} = {value}: {e}");
        assert!(e["allowed"].as_str().is_some_and(|s| !s.is_empty()), "{e}");
    }
    // a map over the server's SDP budget names n, with the n that fits
    let mut body = request(100);
    body["gamma"] = json!("best");
    let e = error_of(
        &call_json(&app, "POST", "/api/region", &body, &[]).await,
        422,
    );
    assert_eq!(e["field"], "n", "{e}");
    assert!(
        e["allowed"].as_str().unwrap().contains("at most 39 nodes"),
        "{e}"
    );
    // unknown request fields and a config error are named too
    let mut body = request(4);
    body["nodes"] = json!(3);
    let a = call_json(&app, "POST", "/api/region", &body, &[]).await;
    assert!(a.status == 400 || a.status == 422, "{}", a.status);
    let mut body = request(4);
    body["config"]["maneuver"]["segments"][0]["omega_max_rad_s"] = json!(-3.0);
    let e = error_of(
        &call_json(&app, "POST", "/api/region", &body, &[]).await,
        422,
    );
    assert!(
        e["field"].as_str().unwrap().starts_with("config.maneuver"),
        "{e}"
    );
}

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

async fn recv(ws: &mut Ws) -> Value {
    loop {
        let m = tokio::time::timeout(Duration::from_secs(60), ws.next())
            .await
            .expect("no reply in 60 s")
            .expect("socket closed")
            .unwrap();
        if let Message::Text(t) = m {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            let broken = schema_errors(&REPLY, &v);
            assert!(broken.is_empty(), "{broken:?}");
            return v;
        }
    }
}

#[tokio::test]
async fn the_socket_streams_coarse_to_fine_and_a_new_request_wins() {
    let addr = bind(test_app().await).await;
    let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/region/ws"))
        .await
        .unwrap();
    // a big map first, replaced at once by a small one
    let mut big = request(100);
    big["id"] = json!(1);
    ws.send(Message::text(big.to_string())).await.unwrap();
    let mut small = request(9);
    small["id"] = json!(2);
    ws.send(Message::text(small.to_string())).await.unwrap();
    let n = 9;
    let mut seen = vec![0u32; n * n];
    let mut levels = Vec::new();
    let mut started = false;
    let map = loop {
        let v = recv(&mut ws).await;
        if v["id"] == 1 {
            // only what the first map sent before it was cancelled
            assert_ne!(v["type"], "done", "the replaced map finished");
            continue;
        }
        assert_eq!(v["id"], 2, "{v}");
        match v["type"].as_str().unwrap() {
            "start" => {
                started = true;
                assert_eq!(v["levels"], json!([8, 4, 2, 1]));
                assert_eq!(v["total_cells"], 81);
            }
            "cells" => {
                assert!(started);
                let stride = v["stride"].as_u64().unwrap() as usize;
                assert_eq!(levels.len(), v["level"].as_u64().unwrap() as usize);
                for c in v["cells"].as_array().unwrap() {
                    let (ix, iy) = (
                        c["ix"].as_u64().unwrap() as usize,
                        c["iy"].as_u64().unwrap() as usize,
                    );
                    assert_eq!((ix % stride, iy % stride), (0, 0));
                    seen[iy * n + ix] += 1;
                }
            }
            "level" => levels.push(v["stride"].as_u64().unwrap()),
            "done" => break v, // the map itself, tagged
            other => panic!("unexpected {other}: {v}"),
        }
    };
    assert_eq!(levels, vec![8, 4, 2, 1]);
    assert!(seen.iter().all(|&k| k == 1), "{seen:?}");
    assert_eq!(map["cells"].as_array().unwrap().len(), 81);
    // a bad request gets an error with its id, and the socket stays open
    let mut bad = request(9);
    bad["id"] = json!(3);
    bad["n"] = json!(0);
    ws.send(Message::text(bad.to_string())).await.unwrap();
    let v = recv(&mut ws).await;
    assert_eq!(
        (v["id"].clone(), v["type"].clone()),
        (json!(3), json!("error")),
        "{v}"
    );
    assert_eq!(v["error"]["field"], "n");
    ws.send(Message::text("{not json")).await.unwrap();
    let v = recv(&mut ws).await;
    assert_eq!(v["type"], "error");
    assert_eq!(v["id"], Value::Null);
}
