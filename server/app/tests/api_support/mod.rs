//! Helpers shared by the API tests: an app over a fresh SQLite file, a
//! oneshot caller, a server bound on 127.0.0.1, and a minimal HTTP/1.1
//! client for tests that talk to a separate server process.
#![allow(dead_code)]
#![allow(clippy::unwrap_used)] // test helpers may unwrap

use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use aerobat::server::store::sqlite;
use aerobat::server::{AppState, Limits, app};
use axum::Router;
use axum::body::Body;
use axum::http::{HeaderMap, Request, StatusCode};
use http_body_util::BodyExt;
use serde_json::Value;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tower::ServiceExt;

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh temporary directory.
pub fn temp_dir(tag: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::SeqCst);
    let d = std::env::temp_dir().join(format!(
        "aerobat-{tag}-{}-{n}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// State over a fresh SQLite database.
pub async fn state_with(limits: Limits) -> AppState {
    let dir = temp_dir("db");
    let store = sqlite::open(&dir).await.unwrap();
    AppState::new(Arc::new(store), limits).0
}

/// The app over a fresh SQLite database, default limits.
pub async fn test_app() -> Router {
    app(state_with(Limits::default()).await)
}

/// The triple flip preset as JSON.
pub fn triple_flip() -> Value {
    preset_json("triple-flip")
}

/// A shipped preset as JSON.
pub fn preset_json(name: &str) -> Value {
    let p = format!(
        "{}/../../assets/presets/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A short run (one flip, short settle): quick to simulate.
pub fn quick_config() -> Value {
    let mut c = preset_json("flip1-b1");
    c["flight"]["settle_s"] = serde_json::json!(0.5);
    c
}

/// The answer of one request.
#[derive(Debug)]
pub struct Answer {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub body: Vec<u8>,
}

impl Answer {
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "not JSON ({e}): {:?}",
                String::from_utf8_lossy(&self.body[..self.body.len().min(300)])
            )
        })
    }
}

/// Sends one request through the router.
pub async fn call(
    app: &Router,
    method: &str,
    uri: &str,
    body: Option<&[u8]>,
    headers: &[(&str, &str)],
) -> Answer {
    let mut b = Request::builder().method(method).uri(uri);
    if body.is_some() {
        b = b.header("content-type", "application/json");
    }
    for (k, v) in headers {
        b = b.header(*k, *v);
    }
    let req = b
        .body(match body {
            Some(x) => Body::from(x.to_vec()),
            None => Body::empty(),
        })
        .unwrap();
    let resp = app.clone().oneshot(req).await.unwrap();
    let status = resp.status();
    let headers = resp.headers().clone();
    let body = resp
        .into_body()
        .collect()
        .await
        .unwrap()
        .to_bytes()
        .to_vec();
    Answer {
        status,
        headers,
        body,
    }
}

/// Sends JSON.
pub async fn call_json(
    app: &Router,
    method: &str,
    uri: &str,
    body: &Value,
    headers: &[(&str, &str)],
) -> Answer {
    let bytes = serde_json::to_vec(body).unwrap();
    call(app, method, uri, Some(&bytes), headers).await
}

/// Checks the error shape and returns the error object.
pub fn error_of(a: &Answer, status: u16) -> Value {
    assert_eq!(
        a.status.as_u16(),
        status,
        "{}",
        String::from_utf8_lossy(&a.body[..a.body.len().min(500)])
    );
    let v = a.json();
    let e = v["error"].clone();
    assert_eq!(e["status"], status, "{v}");
    assert!(e["code"].is_string() && e["message"].is_string(), "{v}");
    e
}

/// Binds the app on 127.0.0.1 (port chosen by the OS) in this runtime.
pub async fn bind(app: Router) -> SocketAddr {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    tokio::spawn(async move {
        axum::serve(
            listener,
            app.into_make_service_with_connect_info::<SocketAddr>(),
        )
        .await
        .unwrap();
    });
    addr
}

/// A minimal HTTP/1.1 request over TCP (`Connection: close`): status and body.
pub async fn http(
    addr: SocketAddr,
    method: &str,
    path: &str,
    body: Option<&[u8]>,
    headers: &[(&str, &str)],
) -> std::io::Result<(u16, Vec<u8>)> {
    let mut s = tokio::net::TcpStream::connect(addr).await?;
    let mut req = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    for (k, v) in headers {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    let body = body.unwrap_or(&[]);
    req.push_str(&format!(
        "Content-Type: application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    ));
    s.write_all(req.as_bytes()).await?;
    s.write_all(body).await?;
    let mut out = Vec::new();
    s.read_to_end(&mut out).await?;
    let text_end = out
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .ok_or_else(|| std::io::Error::other("no header end"))?;
    let head = String::from_utf8_lossy(&out[..text_end]).to_string();
    let status: u16 = head
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| std::io::Error::other("no status"))?;
    let mut rest = out[text_end + 4..].to_vec();
    if head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        rest = dechunk(&rest);
    }
    Ok((status, rest))
}

fn dechunk(mut b: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    while let Some(eol) = b.windows(2).position(|w| w == b"\r\n") {
        let n = usize::from_str_radix(String::from_utf8_lossy(&b[..eol]).trim(), 16).unwrap_or(0);
        if n == 0 {
            break;
        }
        let start = eol + 2;
        out.extend_from_slice(&b[start..(start + n).min(b.len())]);
        b = &b[(start + n + 2).min(b.len())..];
    }
    out
}

/// A validator for the OpenAPI document's component `name` (draft 2020-12,
/// `#/components/...` resolved in the document the server serves).
pub fn component_validator(name: &str) -> jsonschema::Validator {
    let doc = aerobat::server::openapi::spec_json();
    assert!(
        doc["components"]["schemas"].get(name).is_some(),
        "no component {name}"
    );
    schema_validator(
        &doc,
        &serde_json::json!({"$ref": format!("#/components/schemas/{name}")}),
    )
}

/// A validator for `schema`, resolving `#/components/...` in `doc`.
pub fn schema_validator(doc: &Value, schema: &Value) -> jsonschema::Validator {
    let mut root = schema.clone();
    root["components"] = doc["components"].clone();
    jsonschema::draft202012::new(&root).expect("a valid JSON schema")
}

/// The first few ways `body` breaks the schema of `v` (empty when it fits).
pub fn schema_errors(v: &jsonschema::Validator, body: &Value) -> Vec<String> {
    v.iter_errors(body)
        .take(10)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect()
}
