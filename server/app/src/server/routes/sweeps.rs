//! `/api/sweeps`: the Chapter 3 gain optimizer over a grid as server jobs
//! (see [`crate::server::sweeps`] for the job lifecycle): create, status,
//! cancel, progress over a WebSocket, CSV and Parquet downloads and a
//! downsampled point cloud for the plots of Figs. 3.1–3.2 (ρ_bound (3.2), a
//! bound, and ρ_sim (2.75), a simulation, against ρ3/ρ2 and ρ1/ρ2).

use std::sync::Arc;

use aerobat_lmi::{Grid, GridFile, LmiError, Shard, SweepRow};
use aerobat_sim::ActuatorConfig;
use aerobat_sim::FieldError;
use axum::body::Body;
use axum::extract::ws::rejection::WebSocketUpgradeRejection;
use axum::extract::ws::{CloseFrame, Message, WebSocket, WebSocketUpgrade, close_code};
use axum::extract::{Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use tower::ServiceExt;
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{
    ApiJson, ApiPath, ApiQuery, ClientAddr, from_value, nest, parse_unresolved,
};
use crate::server::state::AppState;
use crate::server::sweeps::{Job, JobProgress, JobSpec, JobState, JobStatus};

/// Version of the sweep event protocol.
pub const EVENTS_VERSION: u64 = 1;

/// The shipped grids (`assets/grids/*.toml`), compiled in.
pub const SHIPPED_GRIDS: &[(&str, &str)] = &[(
    "table-3-1",
    include_str!("../../../../../assets/grids/table-3-1.toml"),
)];

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(create_sweep))
        .routes(routes!(list_grids))
        .routes(routes!(get_sweep, cancel_sweep))
        .routes(routes!(sweep_events))
        .routes(routes!(results_csv))
        .routes(routes!(results_parquet))
        .routes(routes!(sweep_points))
}

/// Body of `POST /api/sweeps`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// A shipped grid name (`table-3-1`), grid TOML text, or the grid as a
    /// JSON object with the TOML schema of docs/lmi.md.
    #[schema(value_type = crate::server::schema::GridChoice)]
    pub grid: Value,
    /// For `simulate`: a shipped preset id (default `flip3-b1`) or a `RunConfig`.
    #[schema(value_type = Option<crate::server::schema::PresetChoice>)]
    pub maneuver: Option<Value>,
    /// Fly every solved point and record ρ_sim (default false).
    pub simulate: Option<bool>,
    /// Plant flown by `simulate`: `ideal`, `lti`, `ltv4`, `ltv5` or `rotor` (default).
    pub plant: Option<String>,
    /// Part of the grid, `i/n` (1-based, interleaved; default `1/1`).
    pub shard: Option<String>,
    /// With `simulate`: fly every point on the nominal plant (the ideal
    /// actuator) too, for the ρ_bound–ρ_sim rank correlation on both plants
    /// (default false).
    pub also_nominal: Option<bool>,
    /// While the best point sits on a grid edge, grow the grid along that
    /// axis and sweep again, at most this many times (1 to 8; grids up to
    /// 3,000,000 points; whole grids only, in-process backend only).
    pub extend_until_interior: Option<u32>,
    /// Run although the maneuver does not match the grid's `[plant]`
    /// (vehicle, flip axis, ω_max, horizon); the summary says so (default false).
    pub force_plant_mismatch: Option<bool>,
}

/// A sweep job as the API shows it.
#[derive(Debug, Serialize, ToSchema)]
pub struct SweepView {
    pub id: String,
    /// `queued`, `running`, `done`, `cancelled` or `failed`.
    pub status: JobStatus,
    /// The grid's name.
    pub grid: String,
    pub shard: String,
    pub simulate: bool,
    /// Points in the job (the shard).
    pub points: u64,
    pub progress: JobProgress,
    /// `SweepSummary` of aerobat-lmi (counts, pre-screen pass rate, best point with `on_edge`) once ended.
    #[schema(value_type = Option<aerobat_lmi::SweepSummary>)]
    pub summary: Option<Value>,
    pub error: Option<String>,
    pub created_at: String,
    pub started_at: Option<String>,
    pub finished_at: Option<String>,
}

fn view(job: &Job) -> SweepView {
    let st = job.state();
    SweepView {
        id: job.id.clone(),
        status: st.status,
        grid: job.spec.grid_name.clone(),
        shard: job.spec.shard.clone(),
        simulate: job.spec.simulate,
        points: job.spec.points,
        progress: st.progress,
        summary: st.summary,
        error: st.error,
        created_at: st.created_at,
        started_at: st.started_at,
        finished_at: st.finished_at,
    }
}

/// The JSON value at a dotted path (`subproblem.b_s`), for error messages.
fn value_at(v: &Value, path: &str) -> String {
    let mut cur = v;
    for seg in path.split('.') {
        match cur.get(seg) {
            Some(x) => cur = x,
            None => return "(not given)".into(),
        }
    }
    cur.to_string()
}

const GRID_ALLOWED: &str =
    "a shipped grid name (table-3-1), grid TOML text, or a grid object (docs/lmi.md)";

/// Parses the `grid` of a request: the grid and the TOML text stored with the job.
pub fn parse_grid(v: &Value) -> Result<(Grid, String), ApiError> {
    let (json, text) = match v {
        Value::String(s) => {
            if let Some((_, t)) = SHIPPED_GRIDS.iter().find(|(n, _)| n == s) {
                let grid = Grid::from_toml_str(t).map_err(ApiError::internal)?;
                return Ok((grid, (*t).to_string()));
            }
            if !s.contains('=') {
                return Err(ApiError::field("grid", s, GRID_ALLOWED));
            }
            let t: toml::Value = toml::from_str(s).map_err(|e| {
                let msg = e.to_string();
                let first = msg.lines().next().unwrap_or("").to_string();
                ApiError::field("grid", "(TOML text)", format!("valid grid TOML: {first}"))
            })?;
            (
                serde_json::to_value(t).map_err(ApiError::internal)?,
                Some(s.clone()),
            )
        }
        Value::Object(_) => (v.clone(), None),
        other => return Err(ApiError::field("grid", other, GRID_ALLOWED)),
    };
    let file: GridFile = from_value(json.clone()).map_err(|e| nest(e, "grid"))?;
    let grid = Grid::new(file).map_err(|e| match e {
        LmiError::BadInput { field, reason } => ApiError::Invalid(FieldError::new(
            format!("grid.{field}"),
            value_at(&json, field),
            reason,
        )),
        other => ApiError::field("grid", "(grid)", other.to_string()),
    })?;
    let text = match text {
        Some(t) => t,
        None => toml::to_string(&grid.file).map_err(ApiError::internal)?,
    };
    Ok((grid, text))
}

/// Starts a sweep job.
#[utoipa::path(post, path = "/api/sweeps", tag = "sweeps", request_body = SweepRequest,
    responses((status = 202, description = "Queued; `Location` is the job", body = SweepView),
              (status = 400, body = ErrorBody), (status = 422, body = ErrorBody),
              (status = 429, body = ErrorBody), (status = 503, body = ErrorBody)))]
pub async fn create_sweep(
    State(s): State<AppState>,
    ApiJson(req): ApiJson<SweepRequest>,
) -> ApiResult<Response> {
    let (grid, grid_toml) = parse_grid(&req.grid)?;
    let shard_text = req.shard.clone().unwrap_or_else(|| "1/1".into());
    let shard = Shard::parse(&shard_text)
        .map_err(|_| ApiError::field("shard", &shard_text, "i/n with 1 ≤ i ≤ n"))?;
    let points = shard.size(grid.len());
    let max = s.sweeps.limits().max_points;
    if points > max {
        return Err(ApiError::field(
            "grid",
            format!("{points} points"),
            format!("at most {max} points in one job (a coarser grid, or a shard such as 1/2)"),
        ));
    }
    if points == 0 {
        return Err(ApiError::field(
            "shard",
            &shard_text,
            "a shard with at least one point",
        ));
    }
    let simulate = req.simulate.unwrap_or(false);
    let plant = req.plant.clone().unwrap_or_else(|| "rotor".into());
    const PLANTS: [&str; 5] = ["ideal", "lti", "ltv4", "ltv5", "rotor"];
    if !PLANTS.contains(&plant.as_str()) {
        return Err(ApiError::field("plant", &plant, PLANTS.join(", ")));
    }
    let config = if simulate {
        let mut cfg = match req.maneuver.clone().unwrap_or(json!("flip3-b1")) {
            Value::String(id) => s
                .library
                .iter()
                .find(|p| p.id == id)
                .map(|p| p.config.clone())
                .ok_or_else(|| {
                    let ids: Vec<&str> = s.library.iter().map(|p| p.id.as_str()).collect();
                    ApiError::field(
                        "maneuver",
                        &id,
                        format!("a shipped preset ({}) or a RunConfig", ids.join(", ")),
                    )
                })?,
            v @ Value::Object(_) => parse_unresolved(v, "maneuver")?,
            other => {
                return Err(ApiError::field(
                    "maneuver",
                    other,
                    "a shipped preset id or a RunConfig",
                ));
            }
        };
        let vehicle = cfg.vehicle.resolve().map_err(|e| e.within("maneuver"))?;
        cfg.plant.actuator = ActuatorConfig::default_named(&plant, &vehicle)
            .map_err(|e| FieldError::new("plant", &plant, e.allowed))?;
        cfg.resolve().map_err(|e| e.within("maneuver"))?;
        Some(cfg)
    } else {
        None
    };
    let also_nominal = req.also_nominal.unwrap_or(false);
    if also_nominal && !simulate {
        return Err(ApiError::field(
            "also_nominal",
            "true",
            "false unless simulate is true",
        ));
    }
    let slurm = matches!(
        s.sweeps.limits().backend,
        crate::server::sweeps::SweepBackend::Slurm(_)
    );
    if also_nominal && slurm {
        return Err(ApiError::field(
            "also_nominal",
            "true",
            "false with the Slurm sweep backend (in-process only)",
        ));
    }
    if let Some(n) = req.extend_until_interior {
        aerobat_lmi::ExtendLimits::new(n).map_err(|_| {
            ApiError::field(
                "extend_until_interior",
                n,
                format!("1 to {} extensions", aerobat_lmi::MAX_EXTENSIONS),
            )
        })?;
        if shard != Shard::ALL {
            return Err(ApiError::field(
                "extend_until_interior",
                n,
                "only with shard 1/1 (the whole grid)",
            ));
        }
        if slurm {
            return Err(ApiError::field(
                "extend_until_interior",
                n,
                "only with the in-process sweep backend",
            ));
        }
    }
    let force = req.force_plant_mismatch.unwrap_or(false);
    let plant_check = match &config {
        Some(cfg) => {
            let name = match &req.maneuver {
                Some(Value::String(id)) => id.clone(),
                Some(_) => "(the given RunConfig)".to_string(),
                None => "flip3-b1".to_string(),
            };
            let check = aerobat_analysis::sweep::check_plant(&grid, cfg, &name, force)
                .map_err(|e| e.within("maneuver"))?;
            if let Some(m) = check.mismatches.first()
                && !force
            {
                return Err(ApiError::Invalid(FieldError::new(
                    format!("grid.{}", m.field),
                    &m.maneuver,
                    format!(
                        "the maneuver's value must match the grid's {} ({}), or set \
                         force_plant_mismatch: true",
                        m.grid, check.message
                    ),
                )));
            }
            Some(check)
        }
        None => None,
    };
    let spec = JobSpec {
        grid_name: grid.file.name.clone(),
        grid_toml,
        shard: format!("{}/{}", shard.number, shard.count),
        simulate,
        config,
        points,
        plant: simulate.then_some(plant),
        also_nominal,
        extend_until_interior: req.extend_until_interior,
        plant_check,
    };
    let jobs = s.sweeps.clone();
    let job = jobs.create(spec, grid, shard)?;
    let mut resp = (StatusCode::ACCEPTED, axum::Json(view(&job))).into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("/api/sweeps/{}", job.id)) {
        resp.headers_mut().insert(header::LOCATION, v);
    }
    Ok(resp)
}

/// One shipped grid.
#[derive(Debug, Serialize, ToSchema)]
pub struct GridInfo {
    pub name: String,
    pub description: String,
    /// Grid points (sub-problems (3.8)).
    pub points: u64,
    /// The grid file, TOML.
    pub toml: String,
}

/// The shipped grids.
#[utoipa::path(get, path = "/api/sweeps/grids", tag = "sweeps",
    responses((status = 200, body = [GridInfo])))]
pub async fn list_grids() -> ApiResult<axum::Json<Vec<GridInfo>>> {
    let mut out = Vec::new();
    for (_, text) in SHIPPED_GRIDS {
        let g = Grid::from_toml_str(text).map_err(ApiError::internal)?;
        out.push(GridInfo {
            name: g.file.name.clone(),
            description: g.file.description.clone(),
            points: g.len(),
            toml: (*text).to_string(),
        });
    }
    Ok(axum::Json(out))
}

/// A sweep job: status, progress, and the summary with the best point once ended.
#[utoipa::path(get, path = "/api/sweeps/{id}", tag = "sweeps",
    params(("id" = String, Path, description = "Job id")),
    responses((status = 200, body = SweepView), (status = 404, body = ErrorBody)))]
pub async fn get_sweep(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> ApiResult<axum::Json<SweepView>> {
    let job = s.sweeps.get(&id)?;
    Ok(axum::Json(view(&job)))
}

/// Cancels a queued or running job (the rows done are kept); a job that has
/// ended is left as it is.
#[utoipa::path(delete, path = "/api/sweeps/{id}", tag = "sweeps",
    params(("id" = String, Path, description = "Job id")),
    responses((status = 200, description = "The job (status `cancelled`, or still `running` for the moment it takes the workers to stop)", body = SweepView),
              (status = 404, body = ErrorBody)))]
pub async fn cancel_sweep(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
) -> ApiResult<axum::Json<SweepView>> {
    let job = s.sweeps.get(&id)?;
    s.sweeps.cancel(&job);
    Ok(axum::Json(view(&job)))
}

/// What a sweep event says happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum SweepEventKind {
    /// The job is queued or running; `progress` is current.
    Progress,
    /// Every point has a row; `summary` is the job's.
    Done,
    /// Stopped by `DELETE`; the rows done so far are kept.
    Cancelled,
    /// Stopped by an error (in `error`).
    Failed,
}

/// A message of `/api/sweeps/{id}/events` (protocol v1, docs/API.md): the
/// job's state, sent on connecting and on every change; the server closes
/// the socket after the final one.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct SweepEvent {
    /// Protocol version (1).
    #[schema(minimum = 1, maximum = 1)]
    pub v: u64,
    #[serde(rename = "type")]
    pub kind: SweepEventKind,
    /// The job's id.
    pub id: String,
    pub status: JobStatus,
    pub progress: JobProgress,
    /// As in `SweepView`, once the job ended.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<aerobat_lmi::SweepSummary>)]
    pub summary: Option<Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The event message for a state.
pub fn event_message(job: &Job, st: &JobState) -> SweepEvent {
    SweepEvent {
        v: EVENTS_VERSION,
        kind: match st.status {
            JobStatus::Queued | JobStatus::Running => SweepEventKind::Progress,
            JobStatus::Done => SweepEventKind::Done,
            JobStatus::Cancelled => SweepEventKind::Cancelled,
            JobStatus::Failed => SweepEventKind::Failed,
        },
        id: job.id.clone(),
        status: st.status,
        progress: st.progress,
        summary: st.summary.clone(),
        error: st.error.clone(),
    }
}

/// Progress of a job over a WebSocket (text frames, JSON, `"v": 1`).
#[utoipa::path(get, path = "/api/sweeps/{id}/events", tag = "sweeps",
    params(("id" = String, Path, description = "Job id")),
    responses((status = 101, description = "Switching to the WebSocket protocol of docs/API.md"),
              (status = 400, body = ErrorBody), (status = 404, body = ErrorBody),
              (status = 429, body = ErrorBody)))]
pub async fn sweep_events(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    client: ClientAddr,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> ApiResult<Response> {
    let job = s.sweeps.get(&id)?;
    let ws = ws.map_err(|e| ApiError::bad_request("websocket_required", e.body_text()))?;
    let guard = s
        .live_connections
        .open(client.0, s.limits.ws_connections_per_client)?;
    let shutdown = s.shutdown.clone();
    Ok(ws.on_upgrade(move |socket| async move {
        let _open = guard;
        stream_events(socket, job, shutdown).await;
    }))
}

async fn stream_events(
    mut socket: WebSocket,
    job: Arc<Job>,
    mut shutdown: tokio::sync::watch::Receiver<bool>,
) {
    let mut rx = job.subscribe();
    let mut send = true;
    loop {
        if send {
            let st = rx.borrow_and_update().clone();
            let text = serde_json::to_string(&event_message(&job, &st)).unwrap_or_default();
            if socket.send(Message::Text(text.into())).await.is_err() {
                return;
            }
            if st.status.is_final() {
                let _ = socket
                    .send(Message::Close(Some(CloseFrame {
                        code: close_code::NORMAL,
                        reason: "sweep ended".into(),
                    })))
                    .await;
                return;
            }
        }
        tokio::select! {
            r = rx.changed() => {
                if r.is_err() {
                    return;
                }
                send = true;
            }
            _ = async {
                // the guard of `wait_for` is not Send: drop it here; a
                // dropped sender (no shutdown signal wired) never fires
                if shutdown.wait_for(|v| *v).await.map(|_| ()).is_err() {
                    std::future::pending::<()>().await;
                }
            } => {
                let _ = socket
                    .send(Message::Close(Some(CloseFrame {
                        code: close_code::AWAY,
                        reason: "server shutting down".into(),
                    })))
                    .await;
                return;
            }
            m = socket.recv() => {
                match m {
                    None | Some(Err(_)) | Some(Ok(Message::Close(_))) => return,
                    // client messages are not part of this protocol: ignored
                    Some(Ok(_)) => send = false,
                }
            }
        }
    }
}

fn ended(job: &Job) -> Result<(), ApiError> {
    let st = job.state().status;
    if st.is_final() {
        Ok(())
    } else {
        Err(ApiError::Conflict {
            code: "sweep_not_finished",
            message: format!(
                "the sweep is {}: results can be downloaded once it is done, cancelled or failed",
                serde_json::to_value(st)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default()
            ),
        })
    }
}

async fn serve_file(
    path: std::path::PathBuf,
    req: Request,
    content_type: &'static str,
    filename: String,
) -> ApiResult<Response> {
    let resp = tower_http::services::ServeFile::new(&path)
        .oneshot(req)
        .await
        .map_err(ApiError::internal)?;
    if resp.status() == StatusCode::NOT_FOUND {
        return Err(ApiError::NotFound("sweep results".into()));
    }
    let mut resp = resp.map(Body::new);
    resp.headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(content_type));
    if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"{filename}\"")) {
        resp.headers_mut().insert(header::CONTENT_DISPOSITION, v);
    }
    Ok(resp)
}

/// The results as CSV (the sweep's own file: a comment line, the header, one
/// row per point; partial for a cancelled job).
#[utoipa::path(get, path = "/api/sweeps/{id}/results.csv", tag = "sweeps",
    params(("id" = String, Path, description = "Job id")),
    responses((status = 200, description = "text/csv", content_type = "text/csv"),
              (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn results_csv(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    req: Request,
) -> ApiResult<Response> {
    let job = s.sweeps.get(&id)?;
    ended(&job)?;
    serve_file(
        job.csv_path(),
        req,
        "text/csv; charset=utf-8",
        format!("sweep-{}.csv", job.id),
    )
    .await
}

/// The results as Parquet (the same rows and columns as the CSV).
#[utoipa::path(get, path = "/api/sweeps/{id}/results.parquet", tag = "sweeps",
    params(("id" = String, Path, description = "Job id")),
    responses((status = 200, description = "Parquet", content_type = "application/vnd.apache.parquet"),
              (status = 404, body = ErrorBody), (status = 409, body = ErrorBody)))]
pub async fn results_parquet(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    req: Request,
) -> ApiResult<Response> {
    let job = s.sweeps.get(&id)?;
    ended(&job)?;
    let path = job.parquet_path();
    if !path.exists() {
        // a cancelled or failed job: convert the partial CSV once
        let j = job.clone();
        tokio::task::spawn_blocking(move || j.ensure_parquet())
            .await
            .map_err(ApiError::internal)??;
    }
    serve_file(
        path,
        req,
        "application/vnd.apache.parquet",
        format!("sweep-{}.parquet", job.id),
    )
    .await
}

/// Query of `GET /api/sweeps/{id}/points`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct PointsQuery {
    /// Most points returned, 2 to 20000 (default 4000). The best point is always included.
    #[param(minimum = 2, maximum = 20000)]
    pub max_points: Option<usize>,
}

/// One plotted point (an optimal grid point).
#[derive(Debug, Serialize, ToSchema)]
pub struct PlotPoint {
    pub index: u64,
    /// ρ3/ρ2, 1/s (twice the guaranteed decay rate of (2.63)).
    pub rho3_over_rho2_per_s: f64,
    /// ρ1/ρ2 (1/overshoot²).
    pub rho1_over_rho2: f64,
    /// ρ_bound (3.2), rad per rad/s of initial error: a bound.
    pub rho_bound_rad: Option<f64>,
    /// ρ_sim (2.75), rad: a simulation (null without `simulate`).
    pub rho_sim_rad: Option<f64>,
    /// The simulated flight crashed (null without `simulate`).
    pub crashed: Option<bool>,
    pub f0: Option<f64>,
    /// `{k_p, k_i, lambda_per_s, gamma_per_s, omega_max_rad_s}`.
    #[schema(value_type = crate::server::schema::PlotGains)]
    pub gains: Value,
}

/// The downsampled point cloud.
#[derive(Debug, Serialize, ToSchema)]
pub struct PointsAnswer {
    /// `sweep_points`.
    pub kind: &'static str,
    pub status: JobStatus,
    /// Optimal points in the results so far.
    pub optimal: usize,
    /// Points returned.
    pub returned: usize,
    /// Grid index of the best point (smallest f0), if any.
    pub best_index: Option<u64>,
    /// Whether `rho_sim_rad` is present (the job flew the points).
    pub simulated: bool,
    pub points: Vec<PlotPoint>,
}

/// Indices of at most `max` of `n` items, evenly spaced, always including `keep`.
pub fn downsample(n: usize, max: usize, keep: Option<usize>) -> Vec<usize> {
    if n <= max {
        return (0..n).collect();
    }
    let slots = max.saturating_sub(usize::from(keep.is_some())).max(1);
    let mut out: Vec<usize> = (0..slots).map(|k| k * n / slots).collect();
    if let Some(b) = keep
        && !out.contains(&b)
    {
        out.push(b);
        out.sort_unstable();
    }
    out
}

fn plot_point(r: &SweepRow, simulated: bool) -> Option<PlotPoint> {
    let (rho1, rho2, rho3) = (r.rho1?, r.rho2?, r.rho3?);
    if rho2 <= 0.0 {
        return None;
    }
    let extra = |i: usize| r.extra.get(i).filter(|s| !s.is_empty());
    Some(PlotPoint {
        index: r.index,
        rho3_over_rho2_per_s: rho3 / rho2,
        rho1_over_rho2: rho1 / rho2,
        rho_bound_rad: r.rho_bound_rad,
        rho_sim_rad: if simulated {
            extra(0).and_then(|s| s.parse().ok())
        } else {
            None
        },
        crashed: if simulated {
            extra(1).and_then(|s| s.parse().ok())
        } else {
            None
        },
        f0: r.f0,
        gains: json!({
            "k_p": r.k_p,
            "k_i": r.point.k_i,
            "lambda_per_s": r.point.lambda_per_s,
            "gamma_per_s": r.point.gamma_per_s,
            "omega_max_rad_s": r.omega_max_rad_s,
        }),
    })
}

/// The optimal points, downsampled, for plotting ρ_bound and ρ_sim against
/// ρ3/ρ2 and ρ1/ρ2 (also while the job runs: the rows written so far).
#[utoipa::path(get, path = "/api/sweeps/{id}/points", tag = "sweeps",
    params(("id" = String, Path, description = "Job id"), PointsQuery),
    responses((status = 200, body = PointsAnswer), (status = 400, body = ErrorBody),
              (status = 404, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn sweep_points(
    State(s): State<AppState>,
    ApiPath(id): ApiPath<String>,
    ApiQuery(q): ApiQuery<PointsQuery>,
) -> ApiResult<axum::Json<PointsAnswer>> {
    let max = q.max_points.unwrap_or(4000);
    if !(2..=20_000).contains(&max) {
        return Err(ApiError::field("max_points", max, "2 to 20000"));
    }
    let job = s.sweeps.get(&id)?;
    let status = job.state().status;
    if !job.csv_path().exists() {
        return Ok(axum::Json(PointsAnswer {
            kind: "sweep_points",
            status,
            optimal: 0,
            returned: 0,
            best_index: None,
            simulated: job.spec.simulate,
            points: Vec::new(),
        }));
    }
    let j = job.clone();
    let rows = tokio::task::spawn_blocking(move || j.plot_rows())
        .await
        .map_err(ApiError::internal)??;
    let simulated = job.spec.simulate;
    let mut sorted: Vec<&SweepRow> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let best = sorted
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.f0.map(|f| (i, f)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let points: Vec<PlotPoint> = downsample(sorted.len(), max, best)
        .into_iter()
        .filter_map(|i| plot_point(sorted[i], simulated))
        .collect();
    Ok(axum::Json(PointsAnswer {
        kind: "sweep_points",
        status,
        optimal: sorted.len(),
        returned: points.len(),
        best_index: best.map(|i| sorted[i].index),
        simulated,
        points,
    }))
}
