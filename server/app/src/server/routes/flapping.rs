//! The flapping-wing robots of Chapter 6 (RoboBee, Bee+): `GET
//! /api/flapping`, the catalogue (robots with every quantity's unit, value
//! and source, the controllers with their defaults per robot, plant,
//! motion-capture and loop-rate settings, plan segments) and the shipped
//! presets; `POST /api/flapping/simulate`, a flapping-wing configuration →
//! its `FlapperRun` (simulation results; the feasibility report is an
//! estimate). Proposition 2.5 and the bounds do not apply to these
//! controllers: no certificate is offered for them.

use aerobat_sim::flapping::{
    FlapperCatalog, FlapperConfig, FlapperRun, flapper_catalog, simulate_flapper_resolved,
};
use axum::extract::State;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::simulate::check_size;
use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ClientAddr};
use crate::server::state::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(catalogue))
        .routes(routes!(simulate))
}

/// The shipped flapping-wing presets (`assets/presets/flapping/`, id = file stem).
pub const FLAPPING_FILES: &[(&str, &str)] = &[
    (
        "robobee-position-hold",
        include_str!("../../../../../assets/presets/flapping/robobee-position-hold.json"),
    ),
    (
        "beeplus-altitude-attitude",
        include_str!("../../../../../assets/presets/flapping/beeplus-altitude-attitude.json"),
    ),
    (
        "beeplus-position-hold",
        include_str!("../../../../../assets/presets/flapping/beeplus-position-hold.json"),
    ),
    (
        "beeplus-flip-attempt",
        include_str!("../../../../../assets/presets/flapping/beeplus-flip-attempt.json"),
    ),
];

/// One shipped flapping-wing preset.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct FlapperPreset {
    pub id: String,
    pub title: String,
    pub description: String,
    pub config: FlapperConfig,
}

/// The shipped presets, parsed (a preset that does not parse is left out;
/// the tests check every one parses).
pub fn flapping_presets() -> Vec<FlapperPreset> {
    FLAPPING_FILES
        .iter()
        .filter_map(|(id, text)| {
            let config: FlapperConfig = serde_json::from_str(text).ok()?;
            Some(FlapperPreset {
                id: (*id).to_string(),
                title: config.title.clone(),
                description: config.description.clone(),
                config,
            })
        })
        .collect()
}

/// The answer of `GET /api/flapping`.
#[derive(Serialize, ToSchema)]
struct FlappingCatalogue {
    #[serde(flatten)]
    catalog: FlapperCatalog,
    presets: Vec<FlapperPreset>,
    /// Why no certificate is offered for these controllers.
    certificate: &'static str,
}

/// What a certificate badge says for a flapping-wing run.
pub const NO_CERTIFICATE: &str = "Proposition 2.5 does not apply: its certificate is for the quadrotor's linear aerobatic controller (2.12); the Chapter 6 attitude and position controllers have no stability certificate in the seed";

/// The flapping-wing catalogue and presets.
#[utoipa::path(get, path = "/api/flapping", operation_id = "flapping_catalogue", tag = "flapping",
    responses((status = 200, description = "Robots, settings, controllers, plan segments and presets", body = FlappingCatalogue)))]
pub async fn catalogue() -> impl IntoResponse {
    axum::Json(FlappingCatalogue {
        catalog: flapper_catalog(),
        presets: flapping_presets(),
        certificate: NO_CERTIFICATE,
    })
}

/// Body of `POST /api/flapping/simulate`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlapperSimulateRequest {
    /// A `FlapperConfig`.
    #[schema(value_type = FlapperConfig)]
    pub config: Value,
    /// Downsample the telemetry to at most this many samples (2 to the
    /// server's limit); the metrics come from the full-rate run.
    pub max_points: Option<usize>,
}

/// The answer: the run, with the full telemetry's length when downsampled.
#[derive(Serialize, ToSchema)]
struct FlapperSimulateResponse<'a> {
    #[serde(flatten)]
    run: &'a FlapperRun,
    /// Samples of the full-rate telemetry (more than `telemetry.t_s` when
    /// `max_points` downsampled it).
    telemetry_samples: usize,
}

/// Simulates a flapping-wing configuration.
#[utoipa::path(post, path = "/api/flapping/simulate", operation_id = "flapping_simulate", tag = "flapping", request_body = FlapperSimulateRequest,
    responses((status = 200, description = "The `FlapperRun`", body = FlapperSimulateResponse),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn simulate(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiJson(req): ApiJson<FlapperSimulateRequest>,
) -> ApiResult<Response> {
    let cfg =
        aerobat_analysis::config::parse_flapper(req.config).map_err(|e| e.within("config"))?;
    let resolved = cfg.resolve().map_err(|e| e.within("config"))?;
    check_size(
        &s.limits,
        req.max_points,
        resolved.timeline.duration_s,
        resolved.config.sim.telemetry_rate_hz,
        "config.sim.telemetry_rate_hz",
    )?;
    let ticket = s.runs.admit(client.0)?;
    let max_points = req.max_points;
    let body = s
        .runs
        .run(ticket, move || -> Result<Vec<u8>, ApiError> {
            let mut run = simulate_flapper_resolved(&resolved, None)
                .ok_or_else(|| ApiError::internal(anyhow::anyhow!("the run was cancelled")))?;
            let telemetry_samples = run.telemetry.len();
            if let Some(m) = max_points {
                run.telemetry = run.telemetry.downsampled(m);
            }
            serde_json::to_vec(&FlapperSimulateResponse {
                run: &run,
                telemetry_samples,
            })
            .map_err(ApiError::internal)
        })
        .await??;
    Ok(([(header::CONTENT_TYPE, "application/json")], body).into_response())
}
