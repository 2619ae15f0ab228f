//! `POST /api/certify`: a run configuration → its stability certificates
//! and the bounds they imply ([`aerobat_analysis::certificates`]): Proposition 2.5 with
//! (2.63), (2.72), (3.2) for the linear controller, the hull checks
//! (4.26)–(4.27) and (5.40) for the backstepping and adaptive designs, and
//! "no certificate" for the geometric controller. Every answer has
//! `kind: "bound"`. The SDPs run on the bounded pool of blocking threads,
//! like a simulation.

use aerobat_analysis::certificates::{CertifyOptions, CertifyReport, certify_run};
use axum::Json;
use axum::extract::State;
use serde::Deserialize;
use serde_json::Value;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ClientAddr, parse_config};
use crate::server::state::AppState;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(certify))
}

/// Body of `POST /api/certify`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CertifyRequest {
    /// A `RunConfig`, as for `POST /api/simulate` (older schema versions are migrated).
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    /// `|e_ω(t0)|` for the bounds, rad/s (0 to 100, default 1).
    pub e0_rad_s: Option<f64>,
    /// `Θ(t0)`, rad (0 to π, default 0).
    pub theta0_rad: Option<f64>,
    /// Start of the bounds `t0` from the run start, s: inside a maneuver window
    /// (maneuver and DR-1) of the series; default the first maneuver's start.
    pub t0_s: Option<f64>,
    /// Window of the bounds from t0, s (default and most: to the end of that maneuver's DR-1).
    pub horizon_s: Option<f64>,
    /// Samples of the envelope curves (2 to 5000, default 200).
    pub samples: Option<usize>,
    /// Certify at this γ only, 1/s (greater than 0, at most 1e5); default the
    /// best certificate over the Table 3.1 values 110 to 230.
    pub gamma_per_s: Option<f64>,
}

/// Certificates of a configuration's controller over its maneuver (bounds, not simulations).
#[utoipa::path(post, path = "/api/certify", tag = "certificates", request_body = CertifyRequest,
    responses((status = 200, description = "The certificates and bounds (`kind: \"bound\"`); `certified: null` when the controller has none", body = CertifyReport),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn certify(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiJson(req): ApiJson<CertifyRequest>,
) -> ApiResult<Json<CertifyReport>> {
    let resolved = parse_config(req.config, "config")?;
    let d = CertifyOptions::default();
    let opts = CertifyOptions {
        e_omega0_rad_s: req.e0_rad_s.unwrap_or(d.e_omega0_rad_s),
        theta0_rad: req.theta0_rad.unwrap_or(d.theta0_rad),
        t0_s: req.t0_s,
        horizon_s: req.horizon_s,
        samples: req.samples.unwrap_or(d.samples),
        gamma_per_s: req.gamma_per_s,
        ..d
    };
    // Cheap checks before taking a thread.
    opts.validate("e0_rad_s")?;
    let ticket = s.runs.admit(client.0)?;
    let report = s
        .runs
        .run(ticket, move || certify_run(&resolved, &opts, "e0_rad_s"))
        .await?
        .map_err(ApiError::from)?;
    Ok(Json(report))
}
