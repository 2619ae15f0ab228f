//! Live re-simulation over a real WebSocket on 127.0.0.1: the protocol,
//! latest-wins, limits, and 50 clients re-simulating at once with every
//! reply checked against the library.
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::LazyLock;
use std::time::{Duration, Instant};

use aerobat::server::compact::compact;
use aerobat::server::{Limits, app};
use api_support::*;
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio_tungstenite::tungstenite::Message;

/// The document's `LiveReply`: every message the server sends fits it.
static REPLY: LazyLock<jsonschema::Validator> = LazyLock::new(|| component_validator("LiveReply"));

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

async fn server(limits: Limits) -> SocketAddr {
    bind(app(state_with(limits).await)).await
}

async fn connect(addr: SocketAddr) -> Ws {
    let (ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/live"))
        .await
        .unwrap();
    ws
}

async fn send(ws: &mut Ws, v: Value) {
    ws.send(Message::text(v.to_string())).await.unwrap();
}

/// The next text message as JSON (30 s at most).
async fn recv(ws: &mut Ws) -> Value {
    loop {
        let m = tokio::time::timeout(Duration::from_secs(30), ws.next())
            .await
            .expect("no reply in 30 s")
            .expect("socket closed")
            .unwrap();
        if let Message::Text(t) = m {
            let v: Value = serde_json::from_str(t.as_str()).unwrap();
            assert_eq!(v["v"], 1, "{v}");
            let broken = schema_errors(&REPLY, &v);
            assert!(broken.is_empty(), "{v}: {broken:?}");
            return v;
        }
    }
}

/// A quick configuration with the controller written out, and its lambda set.
fn config_with_lambda(lambda: f64) -> Value {
    let mut c = quick_config();
    let v = aerobat_sim::vehicle::builtin(c["vehicle"].as_str().unwrap()).unwrap();
    let gains = aerobat_sim::control::LinearGains::default_for(&v);
    let mut ctrl =
        serde_json::to_value(aerobat_sim::control::ControllerConfig::Linear(gains)).unwrap();
    ctrl["lambda_per_s"] = json!(lambda);
    c["controller"] = ctrl;
    c
}

/// The compact run the server must send for `cfg` (as parsed JSON).
fn expected(cfg: &Value, max_points: usize) -> Value {
    let rc = aerobat_sim::RunConfig::from_value(cfg.clone()).unwrap();
    let run = aerobat_sim::simulate(&rc).unwrap();
    serde_json::from_str(&serde_json::to_string(&compact(&run, max_points)).unwrap()).unwrap()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn config_patch_ping_and_errors() {
    let addr = server(Limits::default()).await;
    let mut ws = connect(addr).await;

    send(&mut ws, json!({"v": 1, "type": "ping", "id": 1})).await;
    assert_eq!(
        recv(&mut ws).await,
        json!({"v": 1, "type": "pong", "id": 1})
    );

    // A patch before any configuration.
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 2, "patch": {"seed": 3}}),
    )
    .await;
    let r = recv(&mut ws).await;
    assert_eq!(
        (r["type"].as_str(), r["id"].as_u64()),
        (Some("error"), Some(2))
    );
    assert_eq!(r["error"]["status"], 409);

    let c = config_with_lambda(120.0);
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 3, "config": c, "max_points": 300}),
    )
    .await;
    let r = recv(&mut ws).await;
    assert_eq!(r["type"], "result", "{r}");
    assert_eq!(r["id"], 3);
    assert!(r["elapsed_ms"].as_f64().unwrap() > 0.0);
    assert_eq!(r["run"], expected(&c, 300));
    for col in aerobat_sim::Telemetry::columns() {
        assert!(
            r["run"]["columns"][col.name].as_array().unwrap().len() <= 300,
            "{}",
            col.name
        );
    }

    // A gain patch re-simulates from the current configuration.
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 4, "patch": {"controller": {"lambda_per_s": 60.0}}}),
    )
    .await;
    let r = recv(&mut ws).await;
    assert_eq!(
        (r["type"].as_str(), r["id"].as_u64()),
        (Some("result"), Some(4))
    );
    assert_eq!(r["run"], expected(&config_with_lambda(60.0), 300));

    // A bad patch is refused with the field, and the configuration stays.
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 5, "patch": {"controller": {"lambda_per_s": -1.0}}}),
    )
    .await;
    let r = recv(&mut ws).await;
    assert_eq!(
        (r["type"].as_str(), r["id"].as_u64()),
        (Some("error"), Some(5))
    );
    assert_eq!(r["error"]["status"], 422);
    assert_eq!(r["error"]["field"], "patch.controller.lambda_per_s");
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 6, "patch": {}}),
    )
    .await;
    let r = recv(&mut ws).await;
    assert_eq!(r["id"], 6);
    assert_eq!(r["run"], expected(&config_with_lambda(60.0), 300));

    // Protocol errors.
    send(&mut ws, json!({"v": 2, "type": "ping", "id": 7})).await;
    let r = recv(&mut ws).await;
    assert_eq!(
        (r["error"]["field"].as_str(), r["id"].as_u64()),
        (Some("v"), Some(7))
    );
    send(&mut ws, json!({"v": 1, "type": "jump", "id": 8})).await;
    assert_eq!(recv(&mut ws).await["error"]["field"], "type");
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 9, "patch": [1]}),
    )
    .await;
    assert_eq!(recv(&mut ws).await["error"]["field"], "patch");
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 10, "config": c, "max_points": 1}),
    )
    .await;
    assert_eq!(recv(&mut ws).await["error"]["field"], "max_points");
    ws.send(Message::text("{nope")).await.unwrap();
    assert_eq!(recv(&mut ws).await["error"]["status"], 400);
    ws.send(Message::binary(vec![1u8, 2, 3])).await.unwrap();
    assert_eq!(recv(&mut ws).await["error"]["status"], 400);
    let big = format!(
        "{{\"v\":1,\"type\":\"ping\",\"id\":1,\"pad\":\"{}\"}}",
        "x".repeat(300 * 1024)
    );
    ws.send(Message::text(big)).await.unwrap();
    assert_eq!(recv(&mut ws).await["error"]["status"], 413);
    // Still alive.
    send(&mut ws, json!({"v": 1, "type": "ping", "id": 11})).await;
    assert_eq!(recv(&mut ws).await["type"], "pong");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn latest_wins() {
    let addr = server(Limits::default()).await;
    let mut ws = connect(addr).await;
    // Long enough runs that the patches arrive while one is running.
    let mut c = config_with_lambda(120.0);
    c["flight"]["settle_s"] = json!(3.0);
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 1, "config": c, "max_points": 200}),
    )
    .await;
    let lambdas = [100.0, 90.0, 80.0, 70.0, 60.0];
    for (i, l) in lambdas.iter().enumerate() {
        send(
            &mut ws,
            json!({"v": 1, "type": "patch", "id": 2 + i, "patch": {"controller": {"lambda_per_s": l}}}),
        )
        .await;
    }
    // Every request is answered exactly once: a result or superseded.
    let mut answers: HashMap<u64, String> = HashMap::new();
    while answers.len() < 6 {
        let r = recv(&mut ws).await;
        let id = r["id"].as_u64().unwrap();
        let kind = r["type"].as_str().unwrap().to_string();
        assert!(kind == "result" || kind == "superseded", "{r}");
        if kind == "result" && id == 6 {
            let mut want = c.clone();
            want["controller"]["lambda_per_s"] = json!(60.0);
            assert_eq!(r["run"], expected(&want, 200));
        }
        assert!(answers.insert(id, kind).is_none(), "id {id} answered twice");
    }
    assert_eq!(
        answers[&6], "result",
        "the newest request is run: {answers:?}"
    );
    let superseded = answers.values().filter(|k| *k == "superseded").count();
    assert!(superseded >= 3, "{answers:?}");
    // Nothing more arrives.
    send(&mut ws, json!({"v": 1, "type": "ping", "id": 99})).await;
    assert_eq!(
        recv(&mut ws).await,
        json!({"v": 1, "type": "pong", "id": 99})
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn message_rate_is_limited() {
    let addr = server(Limits {
        ws_messages_per_s: 20,
        ..Limits::default()
    })
    .await;
    let mut ws = connect(addr).await;
    for i in 0..60 {
        send(&mut ws, json!({"v": 1, "type": "ping", "id": i})).await;
    }
    let (mut pongs, mut limited) = (0, 0);
    for _ in 0..60 {
        let r = recv(&mut ws).await;
        match r["type"].as_str().unwrap() {
            "pong" => pongs += 1,
            "error" => {
                assert_eq!(r["error"]["status"], 429);
                limited += 1;
            }
            t => panic!("{t}"),
        }
    }
    assert!(pongs >= 20 && limited >= 30, "{pongs} {limited}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn connections_per_client_are_limited() {
    let addr = server(Limits {
        ws_connections_per_client: 2,
        ..Limits::default()
    })
    .await;
    let _a = connect(addr).await;
    let _b = connect(addr).await;
    let r = tokio_tungstenite::connect_async(format!("ws://{addr}/api/live")).await;
    match r {
        Err(tokio_tungstenite::tungstenite::Error::Http(resp)) => assert_eq!(resp.status(), 429),
        other => panic!("expected a 429, got {:?}", other.map(|_| ())),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn fifty_clients_resimulate_at_once() {
    const CLIENTS: usize = 50;
    const PATCHES: usize = 3;
    let addr = server(Limits::default()).await;
    let lambdas = [120.0, 100.0, 80.0, 60.0];
    let want: Vec<Value> = lambdas
        .iter()
        .map(|l| expected(&config_with_lambda(*l), 500))
        .collect();
    let want = std::sync::Arc::new(want);
    let started = Instant::now();
    let mut tasks = Vec::new();
    for k in 0..CLIENTS {
        let want = want.clone();
        tasks.push(tokio::spawn(async move {
            let mut ws = connect(addr).await;
            send(&mut ws, json!({"v": 1, "type": "config", "id": 0, "config": config_with_lambda(120.0), "max_points": 500})).await;
            let r = recv(&mut ws).await;
            assert_eq!((r["type"].as_str(), r["id"].as_u64()), (Some("result"), Some(0)), "client {k}");
            assert_eq!(r["run"], want[0]);
            for p in 1..=PATCHES {
                let which = (k + p) % lambdas.len();
                send(&mut ws, json!({"v": 1, "type": "patch", "id": p, "patch": {"controller": {"lambda_per_s": lambdas[which]}}})).await;
                let r = recv(&mut ws).await;
                assert_eq!((r["type"].as_str(), r["id"].as_u64()), (Some("result"), Some(p as u64)), "client {k}");
                assert!(r["run"] == want[which], "client {k} patch {p}: wrong run");
            }
            ws.close(None).await.ok();
            PATCHES + 1
        }));
    }
    let mut replies = 0;
    for t in tasks {
        replies += tokio::time::timeout(Duration::from_secs(240), t)
            .await
            .expect("client timed out")
            .unwrap();
    }
    assert_eq!(replies, CLIENTS * (PATCHES + 1));
    let took = started.elapsed();
    eprintln!("{CLIENTS} clients x {} runs: {took:?}", PATCHES + 1);
    assert!(took < Duration::from_secs(240));
}

/// A superseded run that is already running is cancelled at its next
/// control tick: with a single simulation thread, the newer request is
/// answered long before the superseded run could have finished.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_running_superseded_run_is_cancelled() {
    let addr = server(Limits {
        runs_running: 1,
        ..Limits::default()
    })
    .await;
    let mut long = config_with_lambda(120.0);
    long["flight"]["settle_s"] = json!(30.0);
    long["flight"]["consecutive"] = json!(12);
    // How long the long run takes on this machine, right now.
    let rc = aerobat_sim::RunConfig::from_value(long.clone()).unwrap();
    let t0 = Instant::now();
    aerobat_sim::simulate(&rc).unwrap();
    let t_long = t0.elapsed();

    let mut ws = connect(addr).await;
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 1, "config": long, "max_points": 200}),
    )
    .await;
    // Let the long run start on the only thread.
    tokio::time::sleep(t_long / 10).await;
    let sent = Instant::now();
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 2, "max_points": 200,
               "patch": {"flight": {"settle_s": 0.5, "consecutive": 1}}}),
    )
    .await;
    let mut seen = Vec::new();
    let waited = loop {
        let r = recv(&mut ws).await;
        seen.push(r["type"].as_str().unwrap().to_string());
        if r["id"] == 2 {
            assert_eq!(r["type"], "result", "{r}");
            break sent.elapsed();
        }
        assert_eq!(r["id"], 1);
        assert_eq!(r["type"], "superseded", "{r}");
    };
    assert_eq!(seen, ["superseded", "result"]);
    assert!(
        waited < t_long / 2,
        "newer result after {waited:?}; the superseded run alone takes {t_long:?}"
    );
}

/// `"format": "binary"`: results arrive as binary frames (docs/API.md) that
/// carry the same run as the JSON result; a bad format names the field.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn binary_results_match_the_json_ones() {
    let addr = server(Limits::default()).await;
    let mut ws = connect(addr).await;
    let c = config_with_lambda(120.0);
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 1, "config": c, "max_points": 300, "format": "bogus"}),
    )
    .await;
    let e = recv(&mut ws).await;
    assert_eq!(e["type"], "error");
    assert_eq!(e["error"]["field"], "format", "{e}");
    send(
        &mut ws,
        json!({"v": 1, "type": "config", "id": 2, "config": c, "max_points": 300, "format": "binary"}),
    )
    .await;
    let frame = loop {
        let m = tokio::time::timeout(Duration::from_secs(30), ws.next())
            .await
            .unwrap()
            .unwrap()
            .unwrap();
        match m {
            Message::Binary(b) => break b.to_vec(),
            Message::Text(t) => panic!("expected a binary frame, got {t}"),
            _ => continue,
        }
    };
    assert_eq!(&frame[..4], b"ABR1");
    let h = u32::from_le_bytes(frame[4..8].try_into().unwrap()) as usize;
    let msg: Value = serde_json::from_slice(&frame[8..8 + h]).unwrap();
    let broken = schema_errors(&REPLY, &msg);
    assert!(broken.is_empty(), "binary header: {broken:?}");
    assert_eq!(msg["v"], 1);
    assert_eq!(msg["type"], "result");
    assert_eq!(msg["id"], 2);
    let want = expected(&c, 300);
    assert_eq!(msg["run"]["metrics"], want["metrics"]);
    assert_eq!(msg["run"]["phases"], want["phases"]);
    let data = (8 + h).div_ceil(8) * 8;
    let layout = msg["run"]["columns"].as_object().unwrap();
    assert_eq!(layout.len(), want["columns"].as_object().unwrap().len());
    // e_omega as f32 values, read from the frame, equal the JSON values.
    let l = &layout["e_omega_norm_rad_s"];
    assert_eq!(l["type"], "f32");
    let (off, len) = (
        l["offset"].as_u64().unwrap() as usize,
        l["len"].as_u64().unwrap() as usize,
    );
    let jv = want["columns"]["e_omega_norm_rad_s"].as_array().unwrap();
    assert_eq!(len, jv.len());
    for (i, w) in jv.iter().enumerate() {
        let at = data + off + 4 * i;
        let got = f32::from_le_bytes(frame[at..at + 4].try_into().unwrap());
        assert_eq!(got, w.as_f64().unwrap() as f32);
    }
    // The format sticks to the connection: a patch answers in binary too.
    send(
        &mut ws,
        json!({"v": 1, "type": "patch", "id": 3, "patch": {"controller": {"lambda_per_s": 100.0}}}),
    )
    .await;
    loop {
        let m = tokio::time::timeout(Duration::from_secs(30), ws.next())
            .await
            .unwrap()
            .unwrap()
            .unwrap();
        match m {
            Message::Binary(b) => {
                assert_eq!(&b[..4], b"ABR1");
                break;
            }
            Message::Text(t) => panic!("expected a binary frame, got {t}"),
            _ => continue,
        }
    }
}

/// The requests the protocol accepts fit the document's `LiveRequest`, and
/// the ones it refuses for their shape do not (the web's type is generated
/// from it).
#[test]
fn requests_fit_the_live_request_schema() {
    let v = component_validator("LiveRequest");
    let good = [
        json!({"v": 1, "type": "ping", "id": 1}),
        json!({"v": 1, "type": "config", "id": 2, "config": quick_config(), "max_points": 300, "format": "binary"}),
        json!({"v": 1, "type": "patch", "id": 3, "patch": {"controller": {"lambda_per_s": 60.0}}}),
    ];
    for m in &good {
        let broken = schema_errors(&v, m);
        assert!(broken.is_empty(), "{m}: {broken:?}");
    }
    let bad = [
        json!({"v": 2, "type": "ping", "id": 1}),
        json!({"v": 1, "type": "jump", "id": 1}),
        json!({"v": 1, "type": "patch", "id": 1, "patch": [1]}),
        json!({"v": 1, "type": "config", "id": 1}),
        json!({"v": 1, "type": "config", "id": 1, "config": quick_config(), "format": "xml"}),
    ];
    for m in &bad {
        assert!(!v.is_valid(m), "{m} fits the schema");
    }
}
