//! Server benchmarks on loopback:
//! - `live/simulate_triple_flip_only`, `live/compact_and_serialise_1000_points`,
//!   `live/compact_and_encode_binary_1000_points`:
//!   the server-side work of one live run, in process.
//! - `live_roundtrip`: the triple flip re-simulated over the WebSocket
//!   (patch sent → result received) on one client while 9 other clients
//!   re-simulate too (each sends a patch every `BACKGROUND_PERIOD` and waits
//!   for its result). Prints p50/p95 of every measured round trip.
//! - `post_simulate`: `POST /api/simulate` of the triple flip (whole run,
//!   500 Hz telemetry, no compression) with 4 requests in flight, requests/s.
//!
//! Run: `CARGO_TARGET_DIR=target-app cargo bench -p aerobat --bench server`.
//! The server's pool uses every CPU the machine has (set
//! `AEROBAT_BENCH_THREADS` to pin the pool size, e.g. 2).

use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use aerobat::server::store::sqlite;
use aerobat::server::{AppState, Limits, app};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_tungstenite::tungstenite::Message;

type Ws =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

const CLIENTS: usize = 10;
const MAX_POINTS: usize = 1000;
const BACKGROUND_PERIOD: Duration = Duration::from_millis(100);

fn triple_flip() -> Value {
    let p = format!(
        "{}/../../assets/presets/triple-flip.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(p).expect("preset")).expect("json")
}

fn threads() -> usize {
    std::env::var("AEROBAT_BENCH_THREADS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(2)
        })
}

async fn start_server() -> SocketAddr {
    let dir = std::env::temp_dir().join(format!("aerobat-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let store = sqlite::open(&dir).await.expect("store");
    let limits = Limits {
        runs_running: threads(),
        runs_in_flight: 256,
        runs_per_client: 64,
        ..Limits::default()
    };
    let state = AppState::new(Arc::new(store), limits).0;
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let addr = listener.local_addr().expect("addr");
    tokio::spawn(async move {
        axum::serve(
            listener,
            app(state).into_make_service_with_connect_info::<SocketAddr>(),
        )
        .await
        .expect("serve")
    });
    addr
}

async fn connect(addr: SocketAddr) -> Ws {
    let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/api/live"))
        .await
        .expect("connect");
    // Binary results, as the web front end asks for them (docs/API.md).
    let m = json!({"v": 1, "type": "config", "id": 0, "config": triple_flip(),
                   "max_points": MAX_POINTS, "format": "binary"});
    ws.send(Message::text(m.to_string())).await.expect("send");
    next_result(&mut ws).await;
    ws
}

/// The header of a binary result; the run's metadata is scanned, not built.
#[derive(serde::Deserialize)]
struct Envelope {
    #[serde(rename = "type")]
    kind: String,
    id: u64,
    #[allow(dead_code)]
    run: serde::de::IgnoredAny,
}

async fn next_result(ws: &mut Ws) -> u64 {
    loop {
        match ws.next().await.expect("open").expect("frame") {
            Message::Binary(b) => {
                // Magic, header length, header JSON (the columns stay bytes,
                // as a browser's typed-array views leave them).
                assert_eq!(&b[..4], b"ABR1");
                let h = u32::from_le_bytes(b[4..8].try_into().expect("4 bytes")) as usize;
                let v: Envelope = serde_json::from_slice(&b[8..8 + h]).expect("a result");
                assert_eq!(v.kind, "result");
                return v.id;
            }
            Message::Text(t) => panic!("expected a binary result, got {t}"),
            _ => continue,
        }
    }
}

/// One patch → result round trip.
async fn roundtrip(ws: &mut Ws, id: u64) -> Duration {
    let lambda = if id.is_multiple_of(2) { 110.0 } else { 120.0 };
    let m = json!({"v": 1, "type": "patch", "id": id, "patch": {"controller": {"lambda_per_s": lambda}}});
    let t = Instant::now();
    ws.send(Message::text(m.to_string())).await.expect("send");
    let r = next_result(ws).await;
    let d = t.elapsed();
    assert_eq!(r, id);
    d
}

/// The server-side work of one live run, in process: simulate, downsample,
/// serialise (what a round trip costs before the network).
fn live_work_in_process(c: &mut Criterion) {
    let cfg = aerobat_sim::RunConfig::from_value(triple_flip()).expect("config");
    let mut g = c.benchmark_group("live");
    g.sample_size(30);
    g.bench_function("simulate_triple_flip_only", |b| {
        b.iter(|| std::hint::black_box(aerobat_sim::simulate(&cfg).expect("run")))
    });
    let run = aerobat_sim::simulate(&cfg).expect("run");
    g.bench_function("compact_and_serialise_1000_points", |b| {
        b.iter(|| {
            let c = aerobat::server::compact::compact(&run, MAX_POINTS);
            std::hint::black_box(serde_json::to_string(&c).expect("json").len())
        })
    });
    g.bench_function("compact_and_encode_binary_1000_points", |b| {
        b.iter(|| {
            let c = aerobat::server::compact::compact(&run, MAX_POINTS);
            let frame = aerobat::server::binary::encode_result(1, 1, 0.0, c).expect("frame");
            std::hint::black_box(frame.len())
        })
    });
    g.finish();
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn live_roundtrip(c: &mut Criterion) {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    let addr = rt.block_on(start_server());
    let mut measured = rt.block_on(connect(addr));
    let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
    for _ in 1..CLIENTS {
        let stop = stop.clone();
        rt.spawn(async move {
            let mut ws = connect(addr).await;
            let mut id = 1;
            while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                let d = roundtrip(&mut ws, id).await;
                id += 1;
                tokio::time::sleep(BACKGROUND_PERIOD.saturating_sub(d)).await;
            }
        });
    }
    let samples: Arc<Mutex<Vec<Duration>>> = Arc::default();
    let mut id = 1u64;
    let mut g = c.benchmark_group("live");
    g.sample_size(30).measurement_time(Duration::from_secs(10));
    g.bench_function("roundtrip_triple_flip_10_clients", |b| {
        b.iter_custom(|iters| {
            rt.block_on(async {
                let mut total = Duration::ZERO;
                for _ in 0..iters {
                    let d = roundtrip(&mut measured, id).await;
                    id += 1;
                    samples.lock().expect("lock").push(d);
                    total += d;
                    // Stay under the 60 messages/s limit of a connection.
                    tokio::time::sleep(Duration::from_millis(17).saturating_sub(d)).await;
                }
                total
            })
        })
    });
    g.finish();
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let mut s = samples.lock().expect("lock").clone();
    s.sort();
    if !s.is_empty() {
        println!(
            "live round trip, triple flip, {CLIENTS} clients, max_points {MAX_POINTS}, pool {} threads: n = {}, p50 = {:.2} ms, p95 = {:.2} ms, max = {:.2} ms",
            threads(),
            s.len(),
            percentile(&s, 0.5).as_secs_f64() * 1e3,
            percentile(&s, 0.95).as_secs_f64() * 1e3,
            s[s.len() - 1].as_secs_f64() * 1e3
        );
    }
}

async fn post_simulate(addr: SocketAddr, body: &[u8]) -> usize {
    let mut s = tokio::net::TcpStream::connect(addr).await.expect("connect");
    let head = format!(
        "POST /api/simulate HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).await.expect("write");
    s.write_all(body).await.expect("write");
    let mut out = Vec::new();
    s.read_to_end(&mut out).await.expect("read");
    assert!(
        out.starts_with(b"HTTP/1.1 200"),
        "{}",
        String::from_utf8_lossy(&out[..out.len().min(200)])
    );
    out.len()
}

fn simulate_throughput(c: &mut Criterion) {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime");
    let addr = rt.block_on(start_server());
    let body = Arc::new(serde_json::to_vec(&json!({"config": triple_flip()})).expect("json"));
    let mut g = c.benchmark_group("http");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    g.throughput(Throughput::Elements(1));
    g.bench_function("post_simulate_triple_flip", |b| {
        b.iter_custom(|iters| {
            rt.block_on(async {
                let t = Instant::now();
                let next = Arc::new(std::sync::atomic::AtomicU64::new(0));
                let mut tasks = Vec::new();
                for _ in 0..4 {
                    let (next, body) = (next.clone(), body.clone());
                    tasks.push(tokio::spawn(async move {
                        while next.fetch_add(1, std::sync::atomic::Ordering::SeqCst) < iters {
                            std::hint::black_box(post_simulate(addr, &body).await);
                        }
                    }));
                }
                for t in tasks {
                    t.await.expect("task");
                }
                t.elapsed()
            })
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    live_work_in_process,
    live_roundtrip,
    simulate_throughput
);
criterion_main!(benches);
