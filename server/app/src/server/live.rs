//! `GET /api/live`: live re-simulation over a WebSocket (protocol v1, see
//! docs/API.md). The client sends a configuration, then RFC 7386 merge
//! patches; every accepted one asks for a run. Latest wins: a newer request
//! supersedes every older one whose result has not been sent yet (a queued
//! run is never started; a running one is cancelled at its next control
//! tick, freeing its thread). Runs go through the server's bounded pool.
//!
//! The protocol is written against a generic `Sink`/`Stream` of messages
//! ([`serve_socket`]) so it can be driven without a network.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use aerobat_analysis::compact::compact;
use aerobat_sim::ResolvedConfig;
use aerobat_sim::simulation::simulate_resolved_cancellable;
use axum::extract::State;
use axum::extract::ws::rejection::WebSocketUpgradeRejection;
use axum::extract::ws::{CloseFrame, Message, Utf8Bytes, WebSocketUpgrade, close_code};
use axum::response::Response;
use futures_util::{Sink, SinkExt, Stream, StreamExt};
use serde::Deserialize;
use serde_json::{Map, Value};
use tokio::sync::{Notify, mpsc};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::binary::encode_result;
use super::error::{ApiError, ApiResult, ErrorBody};
use super::extract::{ClientAddr, parse_config};
use super::limits::RateLimiter;
pub use super::live_messages::Format;
use super::live_messages::{LiveReply, LiveRequest};
use super::state::AppState;

/// Version of the live protocol.
pub const PROTOCOL_VERSION: u64 = 1;
/// `max_points` when a request gives none.
pub const DEFAULT_MAX_POINTS: usize = 2000;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(live))
}

/// Opens a live re-simulation WebSocket (text frames, JSON, `"v": 1`).
#[utoipa::path(get, path = "/api/live", tag = "live",
    responses((status = 101, description = "Switching to the WebSocket protocol of docs/API.md"),
              (status = 400, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn live(
    State(s): State<AppState>,
    client: ClientAddr,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> ApiResult<Response> {
    let ws = ws.map_err(|e| ApiError::bad_request("websocket_required", e.body_text()))?;
    let guard = s
        .live_connections
        .open(client.0, s.limits.ws_connections_per_client)?;
    // The protocol limit is checked per message (with an error reply); the
    // transport limit above it only stops abuse.
    let transport = s.limits.ws_message_bytes.saturating_mul(4);
    Ok(ws
        .max_message_size(transport)
        .max_frame_size(transport)
        .on_upgrade(move |socket| async move {
            let _open = guard;
            let (sink, stream) = socket.split();
            serve_socket(sink, stream, s).await;
        }))
}

#[derive(Debug, Deserialize)]
struct Envelope {
    v: Option<Value>,
    #[serde(rename = "type")]
    kind: Option<Value>,
    id: Option<Value>,
    config: Option<Value>,
    patch: Option<Value>,
    max_points: Option<Value>,
    format: Option<Value>,
}

fn text(reply: &LiveReply) -> Message {
    Message::Text(Utf8Bytes::from(
        serde_json::to_string(reply).unwrap_or_default(),
    ))
}

fn pong(id: u64) -> Message {
    text(&LiveReply::Pong {
        v: PROTOCOL_VERSION,
        id,
    })
}

fn superseded_msg(id: u64) -> Message {
    text(&LiveReply::Superseded {
        v: PROTOCOL_VERSION,
        id,
    })
}

fn error_msg(id: Option<u64>, e: &ApiError) -> Message {
    let body = e.body();
    text(&LiveReply::Error {
        v: PROTOCOL_VERSION,
        id,
        error: &body.error,
    })
}

/// Parses one text message; errors carry the request id when it was readable.
fn parse_request(text: &str, max_allowed: usize) -> Result<LiveRequest, (Option<u64>, ApiError)> {
    let env: Envelope = super::extract::parse_json(text.as_bytes()).map_err(|e| (None, e))?;
    let id = match &env.id {
        Some(v) => Some(v.as_u64().ok_or_else(|| {
            (
                None,
                ApiError::field("id", v, "an integer from 0 to 2^64-1"),
            )
        })?),
        None => None,
    };
    let fail = |e: ApiError| (id, e);
    match &env.v {
        Some(v) if v.as_u64() == Some(PROTOCOL_VERSION) => {}
        Some(v) => return Err(fail(ApiError::field("v", v, "1"))),
        None => return Err(fail(ApiError::field("v", "(missing)", "1"))),
    }
    let id = id.ok_or_else(|| {
        fail(ApiError::field(
            "id",
            "(missing)",
            "an integer from 0 to 2^64-1",
        ))
    })?;
    let max_points = match &env.max_points {
        None | Some(Value::Null) => None,
        Some(v) => match v.as_u64().and_then(|n| usize::try_from(n).ok()) {
            Some(n) if (2..=max_allowed).contains(&n) => Some(n),
            _ => {
                return Err(fail(ApiError::field(
                    "max_points",
                    v,
                    format!("2 to {max_allowed}"),
                )));
            }
        },
    };
    let format = match &env.format {
        None | Some(Value::Null) => None,
        Some(v) => match v.as_str() {
            Some("json") => Some(Format::Json),
            Some("binary") => Some(Format::Binary),
            _ => return Err(fail(ApiError::field("format", v, "json or binary"))),
        },
    };
    let kind = env.kind.as_ref().and_then(Value::as_str).unwrap_or("");
    match kind {
        "config" => Ok(LiveRequest::Config {
            v: PROTOCOL_VERSION,
            id,
            config: env
                .config
                .ok_or_else(|| fail(ApiError::field("config", "(missing)", "a RunConfig")))?,
            max_points,
            format,
        }),
        "patch" => {
            let patch = env.patch.ok_or_else(|| {
                fail(ApiError::field(
                    "patch",
                    "(missing)",
                    "a JSON merge patch object",
                ))
            })?;
            if !patch.is_object() {
                return Err(fail(ApiError::field(
                    "patch",
                    "(not an object)",
                    "a JSON object (RFC 7386 merge patch)",
                )));
            }
            Ok(LiveRequest::Patch {
                v: PROTOCOL_VERSION,
                id,
                patch,
                max_points,
                format,
            })
        }
        "ping" => Ok(LiveRequest::Ping {
            v: PROTOCOL_VERSION,
            id,
        }),
        _ => Err(fail(ApiError::field(
            "type",
            env.kind
                .map(|v| v.to_string())
                .unwrap_or_else(|| "(missing)".into()),
            "config, patch or ping",
        ))),
    }
}

/// Applies an RFC 7386 JSON merge patch in place.
pub fn merge_patch(target: &mut Value, patch: &Value) {
    match patch {
        Value::Object(p) => {
            if !target.is_object() {
                *target = Value::Object(Map::new());
            }
            if let Value::Object(t) = target {
                for (k, v) in p {
                    if v.is_null() {
                        t.remove(k);
                    } else {
                        merge_patch(t.entry(k.clone()).or_insert(Value::Null), v);
                    }
                }
            }
        }
        other => *target = other.clone(),
    }
}

/// The resolved configuration with every default made explicit in its
/// `config` (so a patch can change one gain of a configuration that gave
/// none), and that configuration as JSON. No second resolve: the explicit
/// controller and regular gains are the resolved ones.
fn explicit(mut r: ResolvedConfig) -> Result<(ResolvedConfig, Value), ApiError> {
    r.config.controller = Some(r.controller.clone());
    r.config.regular = Some(r.regular.clone());
    let v = serde_json::to_value(&r.config).map_err(ApiError::internal)?;
    Ok((r, v))
}

/// A run asked for and not yet answered.
#[derive(Debug)]
struct Job {
    generation: u64,
    id: u64,
    config: ResolvedConfig,
    max_points: usize,
    format: Format,
    received: Instant,
}

#[derive(Debug, Default)]
struct Slot {
    /// Generation of the newest request.
    generation: u64,
    /// The request waiting for the worker.
    pending: Option<Job>,
    /// Id and generation of the request being run, and its cancel flag.
    running: Option<(u64, u64, Arc<AtomicBool>)>,
}

/// Serves one live connection until the client closes it or the server
/// shuts down.
pub async fn serve_socket<Si, St, E>(mut sink: Si, mut stream: St, s: AppState)
where
    Si: Sink<Message> + Unpin + Send + 'static,
    St: Stream<Item = Result<Message, E>> + Unpin + Send,
{
    let (tx, mut rx) = mpsc::channel::<Message>(64);
    let writer = tokio::spawn(async move {
        while let Some(m) = rx.recv().await {
            let close = matches!(m, Message::Close(_));
            if sink.send(m).await.is_err() || close {
                break;
            }
        }
        let _ = sink.close().await;
    });
    let slot = Arc::new(Mutex::new(Slot::default()));
    let wake = Arc::new(Notify::new());
    let worker = tokio::spawn(worker(s.clone(), slot.clone(), wake.clone(), tx.clone()));

    let mut limiter = RateLimiter::new(s.limits.ws_messages_per_s);
    let mut shutdown = s.shutdown.clone();
    let mut current: Option<Value> = None;
    let mut max_points = DEFAULT_MAX_POINTS;
    let mut format = Format::Json;
    loop {
        let msg = tokio::select! {
            m = stream.next() => m,
            _ = async {
                // A dropped sender (state built without a server) never fires.
                if shutdown.wait_for(|v| *v).await.is_err() {
                    std::future::pending::<()>().await;
                }
            } => {
                let _ = tx.send(Message::Close(Some(CloseFrame {
                    code: close_code::AWAY,
                    reason: Utf8Bytes::from_static("server shutting down"),
                }))).await;
                break;
            }
        };
        let text = match msg {
            None | Some(Err(_)) | Some(Ok(Message::Close(_))) => break,
            Some(Ok(Message::Text(t))) => t,
            Some(Ok(Message::Binary(_))) => {
                let e = ApiError::bad_request(
                    "text_only",
                    "binary frames are not accepted: send JSON text frames",
                );
                if tx.send(error_msg(None, &e)).await.is_err() {
                    break;
                }
                continue;
            }
            Some(Ok(_)) => continue, // ping/pong frames: answered by the transport
        };
        let received = Instant::now();
        if !limiter.allow() {
            let e = ApiError::TooMany {
                message: format!(
                    "more than {} messages per second on this connection: message dropped",
                    s.limits.ws_messages_per_s
                ),
                retry_after_s: 1,
            };
            if tx.send(error_msg(None, &e)).await.is_err() {
                break;
            }
            continue;
        }
        if text.len() > s.limits.ws_message_bytes {
            let e = ApiError::TooLarge {
                message: format!(
                    "message of {} bytes (at most {})",
                    text.len(),
                    s.limits.ws_message_bytes
                ),
                field: None,
            };
            if tx.send(error_msg(None, &e)).await.is_err() {
                break;
            }
            continue;
        }
        let req = match parse_request(text.as_str(), s.limits.max_points) {
            Ok(r) => r,
            Err((id, e)) => {
                if tx.send(error_msg(id, &e)).await.is_err() {
                    break;
                }
                continue;
            }
        };
        let (id, next, mp, fmt) = match req {
            LiveRequest::Ping { id, .. } => {
                if tx.send(pong(id)).await.is_err() {
                    break;
                }
                continue;
            }
            LiveRequest::Config {
                id,
                config,
                max_points,
                format,
                ..
            } => (
                id,
                parse_config(config, "config")
                    .map_err(ApiError::from)
                    .and_then(explicit),
                max_points,
                format,
            ),
            LiveRequest::Patch {
                id,
                patch,
                max_points,
                format,
                ..
            } => {
                let r = match &current {
                    None => Err(ApiError::Conflict {
                        code: "no_config",
                        message: "send a config message before patches".into(),
                    }),
                    Some(cur) => {
                        let mut merged = cur.clone();
                        merge_patch(&mut merged, &patch);
                        parse_config(merged, "patch")
                            .map_err(ApiError::from)
                            .and_then(explicit)
                    }
                };
                (id, r, max_points, format)
            }
        };
        let (cfg, value) = match next {
            Ok(x) => x,
            Err(e) => {
                // The configuration stays as it was before the bad request.
                if tx.send(error_msg(Some(id), &e)).await.is_err() {
                    break;
                }
                continue;
            }
        };
        current = Some(value);
        if let Some(m) = mp {
            max_points = m;
        }
        if let Some(f) = fmt {
            format = f;
        }
        let superseded = {
            let Ok(mut sl) = slot.lock() else { break };
            sl.generation += 1;
            let mut out = Vec::new();
            if let Some(old) = sl.pending.take() {
                out.push(old.id);
            }
            if let Some((rid, rgen, cancel)) = &sl.running {
                // Stop the superseded run at its next control tick.
                cancel.store(true, Ordering::Relaxed);
                // Only the newest older request needs telling; earlier
                // generations were told when they were superseded.
                if rgen + 1 == sl.generation {
                    out.push(*rid);
                }
            }
            sl.pending = Some(Job {
                generation: sl.generation,
                id,
                config: cfg,
                max_points,
                format,
                received,
            });
            out
        };
        wake.notify_one();
        let mut dead = false;
        for old in superseded {
            if tx.send(superseded_msg(old)).await.is_err() {
                dead = true;
            }
        }
        if dead {
            break;
        }
    }
    worker.abort();
    drop(tx);
    let _ = tokio::time::timeout(std::time::Duration::from_secs(2), writer).await;
}

/// Runs the newest pending job, again and again.
async fn worker(s: AppState, slot: Arc<Mutex<Slot>>, wake: Arc<Notify>, tx: mpsc::Sender<Message>) {
    loop {
        wake.notified().await;
        loop {
            let job = {
                let Ok(mut sl) = slot.lock() else { return };
                let Some(job) = sl.pending.take() else { break };
                let cancel = Arc::new(AtomicBool::new(false));
                sl.running = Some((job.id, job.generation, cancel.clone()));
                (job, cancel)
            };
            let (job, cancel) = job;
            let (id, generation) = (job.id, job.generation);
            let out = run_job(&s, &slot, job, cancel).await;
            // Decide under the lock, with `running` cleared in the same step,
            // so a request is answered by a result or `superseded`, never both.
            let send = {
                let Ok(mut sl) = slot.lock() else { return };
                sl.running = None;
                sl.generation == generation
            };
            let msg = match out {
                Some(Ok(m)) if send => m,
                Some(Err(e)) if send => error_msg(Some(id), &e),
                _ => continue,
            };
            if tx.send(msg).await.is_err() {
                return;
            }
        }
    }
}

/// Runs one job unless it is superseded before a thread is free: the
/// serialised result message, an error, or `None` when skipped.
async fn run_job(
    s: &AppState,
    slot: &Arc<Mutex<Slot>>,
    job: Job,
    cancel: Arc<AtomicBool>,
) -> Option<Result<Message, ApiError>> {
    let generation = job.generation;
    let ticket = match s.runs.admit(None) {
        Ok(t) => t,
        Err(e) => return Some(Err(e)),
    };
    let slot = slot.clone();
    let still = move || {
        slot.lock()
            .map(|sl| sl.generation == generation)
            .unwrap_or(false)
    };
    let out = s
        .runs
        .run_if(
            ticket,
            still,
            move || -> Result<Option<Message>, ApiError> {
                let Some(run) = simulate_resolved_cancellable(&job.config, &cancel)? else {
                    return Ok(None);
                };
                let c = compact(&run, job.max_points);
                let elapsed_ms = job.received.elapsed().as_secs_f64() * 1e3;
                let msg = match job.format {
                    Format::Json => {
                        let msg = LiveReply::Result {
                            v: PROTOCOL_VERSION,
                            id: job.id,
                            elapsed_ms,
                            run: &c,
                        };
                        Message::Text(Utf8Bytes::from(
                            serde_json::to_string(&msg).map_err(ApiError::internal)?,
                        ))
                    }
                    Format::Binary => Message::Binary(
                        encode_result(PROTOCOL_VERSION, job.id, elapsed_ms, c)
                            .map_err(ApiError::internal)?
                            .into(),
                    ),
                };
                Ok(Some(msg))
            },
        )
        .await;
    match out {
        Ok(None) | Ok(Some(Ok(None))) => None,
        Ok(Some(Ok(Some(msg)))) => Some(Ok(msg)),
        Ok(Some(Err(e))) => Some(Err(e)),
        Err(e) => Some(Err(e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn merge_patch_follows_rfc7386() {
        let mut t = json!({"a": "b", "c": {"d": "e", "f": "g"}, "k": [1, 2]});
        merge_patch(&mut t, &json!({"a": "z", "c": {"f": null}, "k": [3]}));
        assert_eq!(t, json!({"a": "z", "c": {"d": "e"}, "k": [3]}));
    }

    #[test]
    fn requests_parse_and_errors_name_the_field() {
        assert!(matches!(
            parse_request(r#"{"v":1,"type":"ping","id":3}"#, 100),
            Ok(LiveRequest::Ping { v: 1, id: 3 })
        ));
        let (id, e) = parse_request(r#"{"v":2,"type":"ping","id":3}"#, 100).unwrap_err();
        assert_eq!(id, Some(3));
        assert_eq!(e.body().error.field.as_deref(), Some("v"));
        let (_, e) = parse_request(r#"{"v":1,"type":"nope","id":3}"#, 100).unwrap_err();
        assert_eq!(e.body().error.field.as_deref(), Some("type"));
        let (_, e) = parse_request("{not json", 100).unwrap_err();
        assert_eq!(e.status().as_u16(), 400);
    }
}
