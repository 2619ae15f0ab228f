//! `POST /api/maneuvers/check`: feasibility of a maneuver for a vehicle and
//! its sampled reference profile, so the editor draws it without computing it.

use aerobat_sim::PlantConfig;
use aerobat_sim::maneuver::Maneuver;
use aerobat_sim::maneuver::{FeasibilityReport, check_feasibility, max_angular_acceleration};
use aerobat_sim::{FlightPlan, VehicleSpec};
use axum::Json;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, from_value, nest};
use crate::server::state::AppState;

/// Most profile samples per request.
pub const MAX_SAMPLES: usize = 10_000;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(check))
}

/// Body of `POST /api/maneuvers/check`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CheckRequest {
    /// A shipped vehicle id or a whole vehicle file.
    #[schema(value_type = VehicleSpec)]
    pub vehicle: Value,
    /// A `Maneuver`: `{"name", "segments": [{"axis", "theta_g_rad", "omega_max_rad_s"}]}`.
    #[schema(value_type = Maneuver)]
    pub maneuver: Value,
    /// A `FlightPlan` (defaults when absent).
    #[schema(value_type = Option<FlightPlan>)]
    pub flight: Option<Value>,
    /// g, m/s² (default 9.8).
    pub gravity_m_s2: Option<f64>,
    /// Profile samples, 2 to 10000 (default 400).
    pub samples: Option<usize>,
}

/// The answer: the report and the sampled profile.
#[derive(Debug, Serialize, ToSchema)]
pub struct CheckResponse {
    pub report: FeasibilityReport,
    pub profile: Profile,
}

/// The body-frame reference sampled over the maneuver.
#[derive(Debug, Serialize, ToSchema)]
pub struct Profile {
    pub t_s: Vec<f64>,
    /// ω_d per body axis `[b1[], b2[], b3[]]`, rad/s.
    pub omega_d_rad_s: [Vec<f64>; 3],
    /// ω̇_d per body axis, rad/s².
    pub omega_d_dot_rad_s2: [Vec<f64>; 3],
    pub segments: Vec<SegmentInfo>,
}

/// One sub-rotation: its handles (section joints) and accelerations.
#[derive(Debug, Serialize, ToSchema)]
pub struct SegmentInfo {
    pub start_s: f64,
    /// Ends of the acceleration, plateau and deceleration sections, s.
    pub joints_s: [f64; 3],
    /// Unit axis in B.
    pub axis: [f64; 3],
    pub omega_max_rad_s: f64,
    pub theta_g_rad: [f64; 3],
    /// Peak angular acceleration of the first and last sections, rad/s².
    pub peak_accel_rad_s2: [f64; 2],
    /// Largest angular acceleration the vehicle reaches about this axis, rad/s².
    pub max_accel_rad_s2: f64,
}

/// Feasibility of a maneuver and its reference profile.
#[utoipa::path(post, path = "/api/maneuvers/check", tag = "maneuvers", request_body = CheckRequest,
    responses((status = 200, body = CheckResponse), (status = 400, body = ErrorBody),
              (status = 413, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn check(ApiJson(req): ApiJson<CheckRequest>) -> ApiResult<Json<CheckResponse>> {
    let spec: VehicleSpec = from_value(req.vehicle).map_err(|e| nest(e, "vehicle"))?;
    let vehicle = spec.resolve()?;
    let maneuver: Maneuver = from_value(req.maneuver).map_err(|e| nest(e, "maneuver"))?;
    let plan = maneuver.plan().map_err(|e| e.within("maneuver"))?;
    let flight: FlightPlan = match req.flight {
        Some(f) => from_value(f).map_err(|e| nest(e, "flight"))?,
        None => FlightPlan::default(),
    };
    flight.validate().map_err(|e| e.within("flight"))?;
    let g = aerobat_sim::check_range(
        "gravity_m_s2",
        req.gravity_m_s2
            .unwrap_or(PlantConfig::default().gravity_m_s2),
        0.0,
        30.0,
        "m/s^2",
    )?;
    let n = req.samples.unwrap_or(400);
    if !(2..=MAX_SAMPLES).contains(&n) {
        return Err(crate::server::error::ApiError::field(
            "samples",
            n,
            format!("2 to {MAX_SAMPLES}"),
        ));
    }
    let report = check_feasibility(&plan, &vehicle, g, &flight);
    let mut t_s = Vec::with_capacity(n);
    let mut w: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    let mut wd: [Vec<f64>; 3] = std::array::from_fn(|_| Vec::with_capacity(n));
    for k in 0..n {
        let t = plan.duration_s * k as f64 / (n - 1) as f64;
        let r = plan.reference(t);
        t_s.push(t);
        for i in 0..3 {
            w[i].push(r.omega_d[i]);
            wd[i].push(r.omega_d_dot[i]);
        }
    }
    let segments = plan
        .segments
        .iter()
        .map(|s| {
            let tau = s.profile.tau;
            SegmentInfo {
                start_s: s.start_s,
                joints_s: [
                    s.start_s + tau[0],
                    s.start_s + tau[0] + tau[1],
                    s.start_s + tau[0] + tau[1] + tau[2],
                ],
                axis: s.axis,
                omega_max_rad_s: s.profile.omega_max,
                theta_g_rad: s.profile.theta_g,
                peak_accel_rad_s2: s.profile.peak_acceleration(),
                max_accel_rad_s2: finite_or_max(max_angular_acceleration(&vehicle, g, s.axis)),
            }
        })
        .collect();
    Ok(Json(CheckResponse {
        report,
        profile: Profile {
            t_s,
            omega_d_rad_s: w,
            omega_d_dot_rad_s2: wd,
            segments,
        },
    }))
}

/// JSON has no infinity: an unbounded limit goes out as f64::MAX.
fn finite_or_max(x: f64) -> f64 {
    if x.is_finite() { x } else { f64::MAX }
}
