//! `GET /api/reproduce?runs=N`: the reproduction report
//! ([`aerobat_analysis::reproduction`]) — every figure of MODEL.md §6 next to
//! ours, computed for this request (simulations; the seed's figures from
//! `assets/reproduction/seed-figures.toml`, each saying whether it is a
//! flight experiment, a simulation or vehicle data). It runs on one thread
//! of the bounded blocking pool, like a bake-off.

use aerobat_analysis::reproduction::{MAX_RUNS, Reproduction, reproduce};
use axum::Json;
use axum::extract::State;
use serde::Deserialize;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiQuery, ClientAddr};
use crate::server::state::AppState;

/// Seeds per stochastic figure when the query names none.
pub const DEFAULT_RUNS: u32 = 3;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(get_reproduction))
}

/// Query of `GET /api/reproduce`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct ReproduceQuery {
    /// Seeds (1..=runs) per stochastic figure, 1 to 20 (default 3).
    #[param(minimum = 1, maximum = 20)]
    pub runs: Option<u32>,
}

/// The reproduction report, computed now.
#[utoipa::path(get, path = "/api/reproduce", tag = "simulation", params(ReproduceQuery),
    responses((status = 200, description = "Every MODEL.md §6 figure next to ours (simulations) with the ratio and whether the ordering holds", body = Reproduction),
              (status = 400, body = ErrorBody), (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn get_reproduction(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiQuery(q): ApiQuery<ReproduceQuery>,
) -> ApiResult<Json<Reproduction>> {
    let runs = q.runs.unwrap_or(DEFAULT_RUNS);
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(ApiError::field("runs", runs, format!("1 to {MAX_RUNS}")));
    }
    let ticket = s.runs.admit(client.0)?;
    let report = s.runs.run(ticket, move || reproduce(runs)).await??;
    Ok(Json(report))
}
