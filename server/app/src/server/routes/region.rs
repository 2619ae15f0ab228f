//! Certified-region maps ([`aerobat_analysis::region`]): `POST
//! /api/region/fields` lists what a map of a configuration can vary, `POST
//! /api/region` computes a whole map, and `GET /api/region/ws` streams one
//! coarse to fine. Every number is a bound (`kind: "bound"`). A map holds
//! one thread of the run pool and solves its nodes on
//! [`map_threads`] threads; a dropped request or a closed socket stops it.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use aerobat_analysis::certificates::CertifyOptions;
use aerobat_analysis::region::{
    AxisSpec, DEFAULT_N, GammaMode, MAX_N, MIN_N, Region, RegionEvent, RegionField, RegionMap,
    RegionSpec, region_fields,
};
use axum::Json;
use axum::extract::State;
use axum::extract::ws::rejection::WebSocketUpgradeRejection;
use axum::extract::ws::{Message, WebSocketUpgrade};
use axum::response::Response;
use futures_util::{SinkExt, StreamExt};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use tokio::sync::mpsc;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody, ErrorDetail};
use crate::server::extract::{ApiJson, ClientAddr, parse_config};
use crate::server::state::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(fields))
        .routes(routes!(region))
        .routes(routes!(region_ws))
}

/// Threads one map solves its nodes on: every core.
pub fn map_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Body of `POST /api/region/fields`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FieldsRequest {
    /// A `RunConfig`, as for `POST /api/simulate`.
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
}

/// The parameters a map of the configuration can vary.
#[derive(Debug, Serialize, ToSchema)]
pub struct FieldsReply {
    /// The controller's certificate gains (one per component), each
    /// sub-rotation's `ω_max`, the inertia scale; empty for a controller
    /// without a certificate.
    pub fields: Vec<RegionField>,
    /// Nodes per axis: `{min, max, default}`.
    pub n: NodeRange,
    /// `|e_ω(t0)|` of the bounds by default, rad/s.
    pub e0_rad_s_default: f64,
    /// `gamma` by default.
    pub gamma_default: GammaMode,
    /// Every `gamma` mode, with its label and what it costs.
    pub gamma_modes: Vec<GammaChoice>,
    /// Largest `gamma_per_s` of a `fixed` γ, 1/s (above 0).
    pub gamma_per_s_max: f64,
}

/// One `gamma` mode of a map.
#[derive(Debug, Serialize, ToSchema)]
pub struct GammaChoice {
    pub value: GammaMode,
    pub label: &'static str,
    pub doc: &'static str,
}

/// The allowed and default number of nodes per axis.
#[derive(Debug, Serialize, ToSchema)]
pub struct NodeRange {
    pub min: usize,
    pub max: usize,
    pub default: usize,
}

/// Body of `POST /api/region` (and each message of `GET /api/region/ws`).
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RegionRequest {
    /// A `RunConfig`, as for `POST /api/simulate`.
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    pub x: AxisSpec,
    pub y: AxisSpec,
    /// Nodes per axis, 2 to 100 (default 50).
    pub n: Option<usize>,
    /// `|e_ω(t0)|` of the bounds, rad/s (0 to 100, default 1).
    pub e0_rad_s: Option<f64>,
    /// γ of the certificates (default `configured`: the configured gains' γ).
    pub gamma: Option<GammaMode>,
    /// γ when `gamma` is `fixed`, 1/s.
    pub gamma_per_s: Option<f64>,
    /// WebSocket only: echoed in every reply to this request.
    pub id: Option<u64>,
}

impl RegionRequest {
    fn spec(&self) -> RegionSpec {
        RegionSpec {
            x: self.x.clone(),
            y: self.y.clone(),
            n: self.n.unwrap_or(DEFAULT_N),
            e0_rad_s: self
                .e0_rad_s
                .unwrap_or(CertifyOptions::default().e_omega0_rad_s),
            gamma: self.gamma.unwrap_or_default(),
            gamma_per_s: self.gamma_per_s,
        }
    }
}

/// The fields a region map of a configuration can vary, with units and ranges.
#[utoipa::path(post, path = "/api/region/fields", tag = "certificates", request_body = FieldsRequest,
    responses((status = 200, description = "The mappable fields", body = FieldsReply),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody)))]
pub async fn fields(ApiJson(req): ApiJson<FieldsRequest>) -> ApiResult<Json<FieldsReply>> {
    let r = parse_config(req.config, "config")?;
    Ok(Json(FieldsReply {
        fields: region_fields(&r)?,
        n: NodeRange {
            min: MIN_N,
            max: MAX_N,
            default: DEFAULT_N,
        },
        e0_rad_s_default: CertifyOptions::default().e_omega0_rad_s,
        gamma_default: GammaMode::default(),
        gamma_modes: GammaMode::CHOICES
            .iter()
            .map(|&(value, label, doc)| GammaChoice { value, label, doc })
            .collect(),
        gamma_per_s_max: aerobat_analysis::certificates::MAX_GAMMA_PER_S,
    }))
}

/// The map of a request, refused (naming `n`) when it would solve more than
/// `max_sdps` certificate SDPs.
fn prepare(
    r: &aerobat_sim::ResolvedConfig,
    spec: &RegionSpec,
    max_sdps: usize,
) -> ApiResult<Region> {
    let region = Region::new(r, spec)?;
    let sdps = region.sdp_count();
    if sdps > max_sdps {
        let per_node = sdps / (spec.n * spec.n).max(1);
        let n_max = ((max_sdps / per_node.max(1)) as f64).sqrt().floor() as usize;
        return Err(ApiError::field(
            "n",
            spec.n,
            format!(
                "at most {n_max} nodes per axis for this map ({per_node} SDPs per node at most, {max_sdps} per map on this server; gamma \"configured\" solves 13 times fewer)"
            ),
        ));
    }
    Ok(region)
}

/// Sets the flag when dropped: a request whose client went away stops its map.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// A certified-region map over two fields of a configuration (bounds, not simulations).
#[utoipa::path(post, path = "/api/region", tag = "certificates", request_body = RegionRequest,
    responses((status = 200, description = "The whole map (`kind: \"bound\"`)", body = RegionMap),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn region(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiJson(req): ApiJson<RegionRequest>,
) -> ApiResult<Json<RegionMap>> {
    if req.id.is_some() {
        return Err(ApiError::field(
            "id",
            "(given)",
            "no id: it belongs to GET /api/region/ws",
        ));
    }
    let spec = req.spec();
    let r = parse_config(req.config, "config")?;
    let max_sdps = s.limits.region_sdps;
    let ticket = s.runs.admit(client.0)?;
    let cancel = Arc::new(AtomicBool::new(false));
    let _stop = CancelOnDrop(cancel.clone());
    let map = s
        .runs
        .run(ticket, move || {
            let region = prepare(&r, &spec, max_sdps)?;
            Ok::<_, ApiError>(region.compute(map_threads(), &cancel))
        })
        .await??;
    map.map(Json)
        .ok_or_else(|| ApiError::internal(anyhow::anyhow!("region map stopped before its end")))
}

/// What the socket sends: an event of the map `id`, or an error.
#[derive(Serialize, ToSchema)]
pub struct RegionReply {
    /// The request's `id` (null when it gave none or was unreadable).
    pub id: Option<u64>,
    #[serde(flatten)]
    pub body: RegionReplyBody,
}

/// The `type`-tagged body of a [`RegionReply`].
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
pub enum RegionReplyBody {
    /// `start`, `cells`, `level` or `done`.
    Event(RegionEvent),
    /// `{"type": "error", "error": …}`: the request was refused or failed.
    Error(RegionError),
}

/// The error reply of the region socket.
#[derive(Serialize, ToSchema)]
pub struct RegionError {
    /// Always `error`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    pub error: ErrorDetail,
}

fn reply_text(id: Option<u64>, body: RegionReplyBody) -> String {
    serde_json::to_string(&RegionReply { id, body }).unwrap_or_else(|e| {
        format!(r#"{{"id":null,"type":"error","error":{{"status":500,"code":"internal","message":"{e}"}}}}"#)
    })
}

fn error_text(id: Option<u64>, e: &ApiError) -> String {
    reply_text(
        id,
        RegionReplyBody::Error(RegionError {
            kind: "error",
            error: e.body().error,
        }),
    )
}

/// Streams certified-region maps over a WebSocket: send a `RegionRequest`
/// (JSON text, with an optional `id`); the server answers `start`, `cells`
/// batches, a `level` after each refinement level and `done`, each with the
/// request's `id`. A new request cancels the running map; closing cancels it too.
#[utoipa::path(get, path = "/api/region/ws", tag = "certificates",
    responses((status = 101, description = "Switching to the WebSocket protocol of docs/API.md; replies are RegionReply", body = RegionReply),
              (status = 400, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn region_ws(
    State(s): State<AppState>,
    client: ClientAddr,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> ApiResult<Response> {
    let ws = ws.map_err(|e| ApiError::bad_request("websocket_required", e.body_text()))?;
    let guard = s
        .live_connections
        .open(client.0, s.limits.ws_connections_per_client)?;
    let limit = s.limits.ws_message_bytes;
    Ok(ws
        .max_message_size(limit)
        .max_frame_size(limit)
        .on_upgrade(move |socket| async move {
            let _open = guard;
            serve(socket, s, client).await;
        }))
}

async fn serve(socket: axum::extract::ws::WebSocket, s: AppState, client: ClientAddr) {
    let (mut sink, mut stream) = socket.split();
    let (tx, mut rx) = mpsc::unbounded_channel::<String>();
    let mut running: Option<Arc<AtomicBool>> = None;
    loop {
        tokio::select! {
            msg = stream.next() => match msg {
                Some(Ok(Message::Text(text))) => {
                    if let Some(c) = running.take() {
                        c.store(true, Ordering::Relaxed);
                    }
                    let req: RegionRequest = match crate::server::extract::parse_json(text.as_bytes()) {
                        Ok(r) => r,
                        Err(e) => {
                            let _ = tx.send(error_text(None, &e));
                            continue;
                        }
                    };
                    let id = req.id;
                    let spec = req.spec();
                    let r = match parse_config(req.config, "config") {
                        Ok(r) => r,
                        Err(e) => {
                            let _ = tx.send(error_text(id, &ApiError::from(e)));
                            continue;
                        }
                    };
                    let ticket = match s.runs.admit(client.0) {
                        Ok(t) => t,
                        Err(e) => {
                            let _ = tx.send(error_text(id, &e));
                            continue;
                        }
                    };
                    let cancel = Arc::new(AtomicBool::new(false));
                    running = Some(cancel.clone());
                    let (pool, tx) = (s.runs.clone(), tx.clone());
                    let max_sdps = s.limits.region_sdps;
                    tokio::spawn(async move {
                        let out = tx.clone();
                        let done = pool
                            .run(ticket, move || {
                                let region = prepare(&r, &spec, max_sdps)?;
                                region.run(map_threads(), &cancel, &mut |e| {
                                    if !cancel.load(Ordering::Relaxed) {
                                        let _ = out.send(reply_text(id, RegionReplyBody::Event(e)));
                                    }
                                });
                                Ok::<(), ApiError>(())
                            })
                            .await;
                        if let Err(e) | Ok(Err(e)) = done {
                            let _ = tx.send(error_text(id, &e));
                        }
                    });
                }
                Some(Ok(Message::Close(_))) | None | Some(Err(_)) => break,
                Some(Ok(_)) => {}
            },
            Some(out) = rx.recv() => {
                if sink.send(Message::Text(out.into())).await.is_err() {
                    break;
                }
            }
        }
    }
    if let Some(c) = running {
        c.store(true, Ordering::Relaxed);
    }
}
