//! Catalogue: health, vehicles, shipped presets, controllers and gains.

use aerobat_sim::PlantConfig;
use aerobat_sim::catalog::{SettingsCatalog, settings_catalog};
use aerobat_sim::control::controller_catalog;
use aerobat_sim::vehicle::{VehicleFile, builtin_file, builtin_ids};
use axum::Json;
use axum::extract::State;
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::ApiQuery;
use crate::server::state::{AppState, LibraryPreset};

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .routes(routes!(healthz))
        .routes(routes!(vehicles))
        .routes(routes!(library))
        .routes(routes!(controllers))
        .routes(routes!(settings))
}

/// `GET /healthz`.
#[derive(Debug, Serialize, ToSchema)]
pub struct Health {
    /// `ok`, or `degraded` when the database does not answer.
    pub status: &'static str,
    pub version: &'static str,
    /// `sqlite` or `postgres`.
    pub database: &'static str,
}

/// Liveness and the database in use.
#[utoipa::path(get, path = "/healthz", tag = "catalogue",
    responses((status = 200, body = Health), (status = 503, body = ErrorBody)))]
pub async fn healthz(State(s): State<AppState>) -> ApiResult<Json<Health>> {
    s.store
        .ping()
        .await
        .map_err(|e| ApiError::Unavailable(format!("database: {e}")))?;
    Ok(Json(Health {
        status: "ok",
        version: env!("CARGO_PKG_VERSION"),
        database: s.store.backend(),
    }))
}

/// One shipped vehicle with figures derived from its file.
#[derive(Debug, Serialize, ToSchema)]
pub struct VehicleEntry {
    pub id: String,
    pub name: String,
    /// The vehicle file (values with units and sources).
    pub file: VehicleFile,
    pub derived: VehicleDerived,
}

/// Figures derived at the default gravity (9.8 m/s²).
#[derive(Debug, Serialize, ToSchema)]
pub struct VehicleDerived {
    pub gravity_m_s2: f64,
    pub max_thrust_n: f64,
    pub max_rotor_thrust_n: f64,
    pub max_rotor_speed_rad_s: f64,
    pub moment_arm_m: f64,
    pub hover_thrust_n: f64,
}

/// The shipped vehicles.
#[utoipa::path(get, path = "/api/vehicles", tag = "catalogue",
    responses((status = 200, body = [VehicleEntry])))]
pub async fn vehicles() -> ApiResult<Json<Vec<VehicleEntry>>> {
    let g = PlantConfig::default().gravity_m_s2;
    let mut out = Vec::new();
    for id in builtin_ids() {
        let file = builtin_file(id).map_err(|e| ApiError::internal(anyhow::anyhow!("{e}")))?;
        let v = file
            .validate()
            .map_err(|e| ApiError::internal(anyhow::anyhow!("{e}")))?;
        out.push(VehicleEntry {
            id: v.id.clone(),
            name: v.name.clone(),
            derived: VehicleDerived {
                gravity_m_s2: g,
                max_thrust_n: v.max_thrust_n(g),
                max_rotor_thrust_n: v.max_rotor_thrust_n(g),
                max_rotor_speed_rad_s: v.max_rotor_speed_rad_s(g),
                moment_arm_m: v.moment_arm_m(),
                hover_thrust_n: v.weight_n(g),
            },
            file,
        });
    }
    Ok(Json(out))
}

/// The shipped seed maneuvers (`assets/presets/*.json`, id = file stem).
#[utoipa::path(get, path = "/api/presets/library", tag = "catalogue",
    responses((status = 200, body = [LibraryPreset])))]
pub async fn library(State(s): State<AppState>) -> Json<Vec<LibraryPreset>> {
    Json(s.library.as_ref().clone())
}

/// Query of `GET /api/controllers`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct ControllersQuery {
    /// A shipped vehicle id (default `crazyflie2`).
    pub vehicle: Option<String>,
    /// Gravity for the defaults, m/s² (default 9.8).
    #[param(minimum = 0.0, maximum = 30.0)]
    pub gravity_m_s2: Option<f64>,
}

/// Every controller with its gains: unit, range, default for the vehicle.
#[utoipa::path(get, path = "/api/controllers", tag = "catalogue", params(ControllersQuery),
    responses((status = 200, body = [aerobat_sim::control::ControllerInfo]), (status = 400, body = ErrorBody),
              (status = 422, body = ErrorBody)))]
pub async fn controllers(
    ApiQuery(q): ApiQuery<ControllersQuery>,
) -> ApiResult<Json<serde_json::Value>> {
    let id = q.vehicle.as_deref().unwrap_or("crazyflie2");
    let v = aerobat_sim::vehicle::builtin(id)?;
    let g = aerobat_sim::check_range(
        "gravity_m_s2",
        q.gravity_m_s2
            .unwrap_or(PlantConfig::default().gravity_m_s2),
        0.0,
        30.0,
        "m/s^2",
    )?;
    let cat = controller_catalog(&v, g);
    Ok(Json(serde_json::to_value(cat).map_err(ApiError::internal)?))
}

/// Query of `GET /api/settings`.
#[derive(Debug, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
#[serde(deny_unknown_fields)]
pub struct SettingsQuery {
    /// A shipped vehicle id for the defaults that depend on it (default `crazyflie2`).
    pub vehicle: Option<String>,
}

/// The bake-off's request limits (`POST /api/compare`).
#[derive(Debug, Serialize, ToSchema)]
pub struct CompareLimits {
    /// Most runs (seeds) per controller.
    pub max_runs: u32,
    /// Most controllers in one request.
    pub max_controllers: usize,
    /// Most simulated seconds in one bake-off (runs × controllers × run length), s.
    pub max_simulated_s: f64,
    /// The actuator truth models a bake-off may fly.
    pub plants: Vec<&'static str>,
    /// The sensor modes.
    pub sensors: Vec<&'static str>,
    /// Most truth vehicles (`randomize`) in one Monte Carlo bake-off.
    pub max_randomize: u32,
    /// Most flights (`randomize` × controllers) in one Monte Carlo bake-off.
    pub max_flights: u64,
    /// The shipped uncertainty sets `uncertainty` may name (the first is the default).
    pub uncertainty_sets: Vec<&'static str>,
}

/// The reproduction report's request limits (`GET /api/reproduce`).
#[derive(Debug, Serialize, ToSchema)]
pub struct ReproduceLimits {
    /// Most seeds per stochastic figure.
    pub max_runs: u32,
    /// Seeds per stochastic figure when the request names none.
    pub default_runs: u32,
}

/// `GET /api/settings`: every run setting outside the controllers' gains.
#[derive(Debug, Serialize, ToSchema)]
pub struct SettingsBody {
    #[serde(flatten)]
    pub catalog: SettingsCatalog,
    pub compare: CompareLimits,
    pub reproduce: ReproduceLimits,
}

/// Every plant, actuator, sensor, flight-plan and loop-rate setting with its
/// unit, allowed range (or options) and default; the bake-off's limits. The
/// simulator validates with exactly these ranges.
#[utoipa::path(get, path = "/api/settings", tag = "catalogue", params(SettingsQuery),
    responses((status = 200, body = SettingsBody), (status = 400, body = ErrorBody),
              (status = 422, body = ErrorBody)))]
pub async fn settings(ApiQuery(q): ApiQuery<SettingsQuery>) -> ApiResult<Json<SettingsBody>> {
    let id = q.vehicle.as_deref().unwrap_or("crazyflie2");
    let v = aerobat_sim::vehicle::builtin(id)?;
    Ok(Json(SettingsBody {
        catalog: settings_catalog(&v),
        compare: CompareLimits {
            max_runs: super::compare::MAX_RUNS,
            max_controllers: super::compare::MAX_CONTROLLERS,
            max_simulated_s: super::compare::MAX_SIMULATED_S,
            plants: aerobat_sim::ActuatorConfig::KINDS
                .iter()
                .map(|k| k.value)
                .collect(),
            sensors: vec!["ideal", "real"],
            max_randomize: super::compare::MAX_RANDOMIZE,
            max_flights: aerobat_sim::analysis::MAX_FLIGHTS,
            uncertainty_sets: aerobat_sim::plant::builtin_uncertainty_ids(),
        },
        reproduce: ReproduceLimits {
            max_runs: aerobat_analysis::reproduction::MAX_RUNS,
            default_runs: super::reproduce::DEFAULT_RUNS,
        },
    }))
}
