//! `POST /api/simulate`: a run configuration → the whole run, plus the
//! persistent-excitation figures (4.50)–(4.52) of its recorded regressor
//! (additive field `excitation`). With `max_points` the telemetry and the
//! controller's internals are downsampled to the same instants. The run and
//! its serialisation happen on the bounded pool of blocking threads.

use aerobat_analysis::compact::{downsample_indices, internals_at, subset};
use aerobat_analysis::excitation::{PE_T0_S, excitation};
use aerobat_sim::Run;
use aerobat_sim::analysis::AxisExcitation;
use aerobat_sim::simulation::simulate_resolved;
use axum::extract::State;
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ClientAddr, parse_unresolved};
use crate::server::state::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(simulate))
}

/// Body of `POST /api/simulate`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SimulateRequest {
    /// A `RunConfig` (older schema versions are migrated).
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    /// Telemetry rate, Hz (overrides `config.sim.telemetry_rate_hz`; must divide the physics rate).
    pub telemetry_rate_hz: Option<f64>,
    /// Downsample the telemetry to at most this many samples (2 to 20000).
    pub max_points: Option<usize>,
    /// Window T0 of the PE figures, s (0.01 to 10; default 0.35, Table 4.1).
    pub pe_t0_s: Option<f64>,
}

/// The answer: the `Run` with the PE figures of its regressor.
#[derive(Serialize, ToSchema)]
struct SimulateResponse<'a> {
    #[serde(flatten)]
    run: &'a Run,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    excitation: Vec<AxisExcitation>,
}

/// The size limits of a run's answer: `max_points` in 2 to the server's
/// limit, and without it at most the server's telemetry samples for
/// `duration_s` at `rate_hz` (413 naming `rate_field`).
pub(crate) fn check_size(
    limits: &crate::server::Limits,
    max_points: Option<usize>,
    duration: f64,
    rate_hz: f64,
    rate_field: &str,
) -> ApiResult<()> {
    let max = limits.max_points;
    if let Some(m) = max_points
        && !(2..=max).contains(&m)
    {
        return Err(ApiError::field("max_points", m, format!("2 to {max}")));
    }
    let samples = duration * rate_hz;
    let limit = limits.telemetry_samples;
    if max_points.is_none() && samples > limit as f64 {
        return Err(ApiError::TooLarge {
            message: format!(
                "the run would have {samples:.0} telemetry samples (at most {limit}): lower the telemetry rate or set max_points"
            ),
            field: Some(aerobat_sim::FieldError::new(
                rate_field,
                rate_hz,
                format!(
                    "at most {:.3} Hz for {duration:.2} s of flight, or set max_points",
                    limit as f64 / duration
                ),
            )),
        });
    }
    Ok(())
}

/// Simulates a configuration; answers the `Run` (gzip when accepted).
#[utoipa::path(post, path = "/api/simulate", tag = "simulation", request_body = SimulateRequest,
    responses((status = 200, description = "The `Run`", body = SimulateResponse),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn simulate(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiJson(req): ApiJson<SimulateRequest>,
) -> ApiResult<Response> {
    // A request's telemetry rate replaces the configuration's before the one resolve.
    let mut cfg = parse_unresolved(req.config, "config")?;
    if let Some(hz) = req.telemetry_rate_hz {
        cfg.sim.telemetry_rate_hz = hz;
    }
    let resolved = cfg.resolve().map_err(|mut e| {
        if req.telemetry_rate_hz.is_some() && e.field == "sim.telemetry_rate_hz" {
            e.field = "telemetry_rate_hz".into();
            e
        } else {
            e.within("config")
        }
    })?;
    let rate_hz = resolved.config.sim.telemetry_rate_hz;
    let duration = resolved.duration_s()?;
    check_size(
        &s.limits,
        req.max_points,
        duration,
        rate_hz,
        "telemetry_rate_hz",
    )?;
    let t0 = req.pe_t0_s.unwrap_or(PE_T0_S);
    if !(0.01..=10.0).contains(&t0) {
        return Err(ApiError::field("pe_t0_s", t0, "0.01 to 10 s"));
    }
    let ticket = s.runs.admit(client.0)?;
    let max_points = req.max_points;
    let body = s
        .runs
        .run(ticket, move || -> Result<Vec<u8>, ApiError> {
            let mut run = simulate_resolved(&resolved)?;
            let excitation = excitation(&run, t0);
            if let Some(m) = max_points {
                let idx = downsample_indices(&run.telemetry, m);
                if let Some(int) = &run.internals {
                    run.internals = Some(internals_at(int, &run.telemetry, &idx));
                }
                run.telemetry = subset(&run.telemetry, &idx);
            }
            serde_json::to_vec(&SimulateResponse {
                run: &run,
                excitation,
            })
            .map_err(ApiError::internal)
        })
        .await??;
    Ok(([(header::CONTENT_TYPE, "application/json")], body).into_response())
}
