//! Persistence of presets across a graceful restart and across SIGKILL in
//! the middle of a burst of writes: every acknowledged (2xx) write is there
//! after the restart. Runs on SQLite always, and on PostgreSQL when
//! `AEROBAT_TEST_POSTGRES_URL` is set (see docs/server.md).
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use api_support::*;
use serde_json::{Value, json};

/// A server process.
struct Server {
    child: Child,
    addr: SocketAddr,
}

fn start(data_dir: &Path, database_url: Option<&str>) -> Server {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_aerobat"));
    cmd.args(["serve", "--addr", "127.0.0.1:0", "--data-dir"])
        .arg(data_dir)
        .env("RUST_LOG", "warn")
        .env_remove("DATABASE_URL")
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit());
    if let Some(u) = database_url {
        cmd.env("DATABASE_URL", u);
    }
    let mut child = cmd.spawn().unwrap();
    let stdout = child.stdout.take().unwrap();
    let mut lines = BufReader::new(stdout).lines();
    let line = lines.next().expect("server printed nothing").unwrap();
    let addr = line
        .rsplit("http://")
        .next()
        .and_then(|a| a.trim().parse().ok())
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"));
    // Keep draining stdout so the child never blocks on it.
    std::thread::spawn(move || for _ in lines {});
    Server { child, addr }
}

fn terminate(mut s: Server) {
    let ok = Command::new("kill")
        .args(["-TERM", &s.child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let deadline = Instant::now() + Duration::from_secs(15);
    loop {
        if let Some(st) = s.child.try_wait().unwrap() {
            assert!(st.success(), "graceful shutdown exit status {st}");
            return;
        }
        assert!(Instant::now() < deadline, "no exit 15 s after SIGTERM");
        std::thread::sleep(Duration::from_millis(50));
    }
}

async fn post(
    addr: SocketAddr,
    path: &str,
    body: &Value,
    auth: Option<&str>,
) -> std::io::Result<(u16, Value)> {
    let bytes = serde_json::to_vec(body).unwrap();
    let h = auth.map(|t| format!("Bearer {t}"));
    let headers: Vec<(&str, &str)> = h.iter().map(|v| ("Authorization", v.as_str())).collect();
    let method = if auth.is_some() { "PUT" } else { "POST" };
    let (st, b) = http(addr, method, path, Some(&bytes), &headers).await?;
    Ok((st, serde_json::from_slice(&b).unwrap_or(Value::Null)))
}

async fn get(addr: SocketAddr, path: &str) -> (u16, Value) {
    let (st, b) = http(addr, "GET", path, None, &[]).await.unwrap();
    (st, serde_json::from_slice(&b).unwrap_or(Value::Null))
}

fn body(title: &str) -> Value {
    json!({"title": title, "description": "persistence test", "config": quick_config()})
}

async fn restart_keeps_presets(database_url: Option<&str>) {
    let dir = temp_dir("restart");
    let s = start(&dir, database_url);
    let (st, p) = post(s.addr, "/api/presets", &body("kept across restart"), None)
        .await
        .unwrap();
    assert_eq!(st, 201, "{p}");
    let id = p["id"].as_str().unwrap().to_string();
    let token = p["owner_token"].as_str().unwrap().to_string();
    let (st, _) = post(
        s.addr,
        &format!("/api/presets/{id}"),
        &body("second revision"),
        Some(&token),
    )
    .await
    .unwrap();
    assert_eq!(st, 200);
    terminate(s);

    let s = start(&dir, database_url);
    let (st, v) = get(s.addr, &format!("/api/presets/{id}")).await;
    assert_eq!(st, 200);
    assert_eq!(v["title"], "second revision");
    assert_eq!(v["revision"], 2);
    let (_, r1) = get(s.addr, &format!("/api/presets/{id}/revisions/1")).await;
    assert_eq!(r1["title"], "kept across restart");
    // The token still works after the restart.
    let (st, _) = post(
        s.addr,
        &format!("/api/presets/{id}"),
        &body("third"),
        Some(&token),
    )
    .await
    .unwrap();
    assert_eq!(st, 200);
    terminate(s);
}

/// One acknowledged write: preset id, revision, title written.
type Ack = (String, i64, String);

async fn sigkill_keeps_acknowledged_writes(database_url: Option<&str>) {
    let dir = temp_dir("sigkill");
    let mut s = start(&dir, database_url);
    let addr = s.addr;
    let acked: Arc<Mutex<Vec<Ack>>> = Arc::default();
    let mut writers = Vec::new();
    for w in 0..8 {
        let acked = acked.clone();
        writers.push(tokio::spawn(async move {
            let mut n = 0u32;
            loop {
                let title = format!("w{w} n{n}");
                let Ok((st, p)) = post(addr, "/api/presets", &body(&title), None).await else {
                    return;
                };
                if st != 201 {
                    return;
                }
                let id = p["id"].as_str().unwrap().to_string();
                let token = p["owner_token"].as_str().unwrap().to_string();
                acked.lock().unwrap().push((id.clone(), 1, title));
                for r in 2..=3 {
                    let title = format!("w{w} n{n} r{r}");
                    let Ok((st, p)) = post(
                        addr,
                        &format!("/api/presets/{id}"),
                        &body(&title),
                        Some(&token),
                    )
                    .await
                    else {
                        return;
                    };
                    if st != 200 {
                        return;
                    }
                    assert_eq!(p["revision"], r);
                    acked.lock().unwrap().push((id.clone(), r, title));
                }
                n += 1;
            }
        }));
    }
    // Let the burst run, then kill the server in the middle of it.
    let t0 = Instant::now();
    while acked.lock().unwrap().len() < 300 && t0.elapsed() < Duration::from_secs(60) {
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    s.child.kill().unwrap(); // SIGKILL
    s.child.wait().unwrap();
    for w in writers {
        let _ = tokio::time::timeout(Duration::from_secs(20), w).await;
    }
    let acked = acked.lock().unwrap().clone();
    assert!(
        acked.len() >= 300,
        "only {} writes acknowledged",
        acked.len()
    );

    let s = start(&dir, database_url);
    for (id, rev, title) in &acked {
        let (st, v) = get(s.addr, &format!("/api/presets/{id}/revisions/{rev}")).await;
        assert_eq!(st, 200, "acknowledged {id} revision {rev} lost");
        assert_eq!(&v["title"], title);
        assert_eq!(v["config"]["maneuver"], quick_config()["maneuver"]);
        assert!(v["current_revision"].as_i64().unwrap() >= *rev);
    }
    eprintln!("{} acknowledged writes intact after SIGKILL", acked.len());
    terminate(s);
}

fn postgres_url() -> Option<String> {
    match std::env::var("AEROBAT_TEST_POSTGRES_URL") {
        Ok(u) if !u.is_empty() => Some(u),
        _ => {
            eprintln!("AEROBAT_TEST_POSTGRES_URL is not set: PostgreSQL part skipped");
            None
        }
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sqlite_restart_keeps_presets() {
    restart_keeps_presets(None).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn sqlite_sigkill_keeps_acknowledged_writes() {
    sigkill_keeps_acknowledged_writes(None).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn postgres_restart_keeps_presets() {
    if let Some(u) = postgres_url() {
        restart_keeps_presets(Some(&u)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn postgres_sigkill_keeps_acknowledged_writes() {
    if let Some(u) = postgres_url() {
        sigkill_keeps_acknowledged_writes(Some(&u)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn postgres_store_passes_the_api_tests() {
    // The oneshot CRUD flow against PostgreSQL (same code as SQLite).
    let Some(u) = postgres_url() else { return };
    let store = aerobat::server::store::postgres::open(&u).await.unwrap();
    let state = aerobat::server::AppState::new(
        std::sync::Arc::new(store),
        aerobat::server::Limits::default(),
    )
    .0;
    let app = aerobat::server::app(state);
    let a = call(&app, "GET", "/healthz", None, &[]).await;
    assert_eq!(a.json()["database"], "postgres");
    let a = call_json(
        &app,
        "POST",
        "/api/presets",
        &json!({"title": "pg 100% _x_", "config": quick_config()}),
        &[],
    )
    .await;
    assert_eq!(a.status, 201);
    let p = a.json();
    let id = p["id"].as_str().unwrap();
    let auth = format!("Bearer {}", p["owner_token"].as_str().unwrap());
    let a = call_json(
        &app,
        "PUT",
        &format!("/api/presets/{id}"),
        &json!({"title": "pg v2", "config": quick_config()}),
        &[("authorization", &auth), ("if-match", "1")],
    )
    .await;
    assert_eq!(a.json()["revision"], 2);
    error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &json!({"title": "pg v3", "config": quick_config()}),
            &[("authorization", &auth), ("if-match", "1")],
        )
        .await,
        409,
    );
    error_of(
        &call_json(
            &app,
            "PUT",
            &format!("/api/presets/{id}"),
            &json!({"title": "pg v3", "config": quick_config()}),
            &[("authorization", "Bearer no")],
        )
        .await,
        403,
    );
    let l = call(&app, "GET", "/api/presets?q=pg%20v2&limit=100", None, &[])
        .await
        .json();
    assert!(l["items"].as_array().unwrap().iter().any(|x| x["id"] == id));
    let revs = call(
        &app,
        "GET",
        &format!("/api/presets/{id}/revisions"),
        None,
        &[],
    )
    .await
    .json();
    assert_eq!(revs.as_array().unwrap().len(), 2);
    let f = call_json(
        &app,
        "POST",
        &format!("/api/presets/{id}/fork"),
        &json!({}),
        &[],
    )
    .await
    .json();
    assert_eq!(f["forked_from"]["id"], id);
    assert_eq!(
        call(
            &app,
            "DELETE",
            &format!("/api/presets/{id}"),
            None,
            &[("authorization", &auth)]
        )
        .await
        .status,
        204
    );
    error_of(
        &call(&app, "GET", &format!("/api/presets/{id}"), None, &[]).await,
        404,
    );
}
