//! `POST /api/compare`: the controller bake-off ([`aerobat_sim::analysis::bake_off`]) of
//! the compare view — every listed controller flies the editor's maneuver
//! for seeds `seed .. seed + runs` on the chosen plant and sensors. The whole
//! bake-off runs on one thread of the server's bounded blocking pool (one
//! admitted run), so it counts against the same per-client and total limits
//! as `POST /api/simulate`. With `randomize: N` it is the Monte Carlo
//! bake-off ([`aerobat_sim::analysis::monte_carlo`]): N truth vehicles drawn
//! from an uncertainty set with `seed`, every controller flying the same N.
//! Every figure in the answer is a simulation.

use aerobat_sim::ActuatorConfig;
use aerobat_sim::analysis::{BakeOff, MonteCarlo, bake_off, monte_carlo};
use aerobat_sim::control::{ControllerConfig, choose};
use aerobat_sim::plant::{UncertaintySet, builtin_uncertainty};
use aerobat_sim::sensing::SensorMode;
use axum::Json;
use axum::extract::State;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::server::error::{ApiError, ApiResult, ErrorBody};
use crate::server::extract::{ApiJson, ClientAddr, from_value, nest, parse_unresolved};
use crate::server::state::AppState;

/// Most runs (seeds) per controller in one request.
pub const MAX_RUNS: u32 = 20;
/// Most controllers in one request.
pub const MAX_CONTROLLERS: usize = 6;
/// Most simulated seconds in one bake-off (runs × controllers × run length).
pub const MAX_SIMULATED_S: f64 = 1200.0;
/// Most truth vehicles in one Monte Carlo request (also bound by
/// [`MAX_SIMULATED_S`] and [`aerobat_sim::analysis::MAX_FLIGHTS`]).
pub const MAX_RANDOMIZE: u32 = 200;

pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(compare))
}

/// Body of `POST /api/compare`.
#[derive(Debug, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CompareRequest {
    /// A `RunConfig`: the maneuver, flight plan, vehicle (its controller is ignored).
    #[schema(value_type = aerobat_sim::RunConfig)]
    pub config: Value,
    /// 1 to 6 controllers: a kind (`"linear"`, `"adaptive"`, … with the
    /// vehicle's default gains), `kind:set` for a named gain set
    /// (`"linear:seed-style"`, `"geometric:formula"`; `GET /api/controllers`
    /// lists them) or a whole controller configuration
    /// (`{"kind": "linear", "k_p": [...], ...}`). The first is the reference of `rho_change_pct`.
    #[schema(value_type = Vec<crate::server::schema::ControllerChoice>)]
    pub controllers: Vec<Value>,
    /// Runs per controller, 1 to 20 (default 10).
    pub runs: Option<u32>,
    /// First seed (default: the configuration's seed).
    pub seed: Option<u64>,
    /// Actuator truth model: `ideal`, `lti`, `ltv4`, `ltv5` or `rotor` (default: the configuration's).
    pub plant: Option<String>,
    /// `ideal` or `real` sensors (default: the configuration's).
    pub sensors: Option<String>,
    /// Monte Carlo: the number of truth vehicles drawn from `uncertainty`,
    /// 1 to 200 (and at most 1200 simulated seconds in all); replaces `runs`.
    /// Absent: the seeded bake-off on the configuration's own truth.
    pub randomize: Option<u32>,
    /// The uncertainty set of `randomize`: a shipped id (default
    /// `"crazyflie-typical"`) or a whole set (the JSON form of an
    /// `assets/uncertainty/*.toml` file).
    pub uncertainty: Option<Value>,
}

/// The answer of `POST /api/compare`: the bake-off table, or the Monte
/// Carlo table when `randomize` was given. Both are simulations.
#[derive(Debug, Serialize, ToSchema)]
#[serde(untagged)]
pub enum CompareAnswer {
    BakeOff(BakeOff),
    MonteCarlo(MonteCarlo),
}

/// What a validated request runs.
struct Job {
    cfg: aerobat_sim::RunConfig,
    controllers: Vec<ControllerConfig>,
    runs: u32,
    seed: u64,
    monte_carlo: Option<(UncertaintySet, u32)>,
}

/// Runs the bake-off; answers the table (simulation).
#[utoipa::path(post, path = "/api/compare", tag = "simulation", request_body = CompareRequest,
    responses((status = 200, description = "The bake-off table `BakeOff` (each row names its gain set and where it comes from), or `MonteCarlo` with `randomize` (kind \"simulation\")", body = CompareAnswer),
              (status = 400, body = ErrorBody), (status = 413, body = ErrorBody),
              (status = 422, body = ErrorBody), (status = 429, body = ErrorBody)))]
pub async fn compare(
    State(s): State<AppState>,
    client: ClientAddr,
    ApiJson(req): ApiJson<CompareRequest>,
) -> ApiResult<Json<CompareAnswer>> {
    let job = validate(req)?;
    let ticket = s.runs.admit(client.0)?;
    let table =
        s.runs
            .run(ticket, move || match &job.monte_carlo {
                Some((set, n)) => monte_carlo(&job.cfg, &job.controllers, set, *n, job.seed)
                    .map(CompareAnswer::MonteCarlo),
                None => bake_off(&job.cfg, &job.controllers, job.runs, job.seed)
                    .map(CompareAnswer::BakeOff),
            })
            .await??;
    Ok(Json(table))
}

/// The uncertainty set of a request: a shipped id or an inline set.
fn uncertainty_of(v: Option<Value>) -> Result<UncertaintySet, ApiError> {
    match v {
        None => Ok(builtin_uncertainty("crazyflie-typical")?),
        Some(Value::String(id)) => Ok(builtin_uncertainty(&id)?),
        Some(v @ Value::Object(_)) => {
            let set: UncertaintySet = from_value(v).map_err(|e| nest(e, "uncertainty"))?;
            set.validate().map_err(|e| e.within("uncertainty"))?;
            Ok(set)
        }
        Some(other) => Err(ApiError::field(
            "uncertainty",
            other,
            "a shipped uncertainty-set id or an uncertainty set object",
        )),
    }
}

/// Checks every field before any simulation starts; errors name the field.
fn validate(req: CompareRequest) -> Result<Job, ApiError> {
    // Parsed once; the request's plant and sensors replace the configuration's
    // before the one resolve below.
    let mut cfg = parse_unresolved(req.config, "config")?;
    let runs = req.runs.unwrap_or(10);
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(ApiError::field("runs", runs, format!("1 to {MAX_RUNS}")));
    }
    if let Some(n) = req.randomize
        && !(1..=MAX_RANDOMIZE).contains(&n)
    {
        return Err(ApiError::field(
            "randomize",
            n,
            format!("1 to {MAX_RANDOMIZE}"),
        ));
    }
    if req.randomize.is_none() && req.uncertainty.is_some() {
        return Err(ApiError::field(
            "uncertainty",
            "(given)",
            "only together with randomize",
        ));
    }
    let monte_carlo = match req.randomize {
        Some(n) => Some((uncertainty_of(req.uncertainty.clone())?, n)),
        None => None,
    };
    if req.controllers.is_empty() || req.controllers.len() > MAX_CONTROLLERS {
        return Err(ApiError::field(
            "controllers",
            format!("{} entries", req.controllers.len()),
            format!("1 to {MAX_CONTROLLERS} controllers"),
        ));
    }
    if let Some(p) = &req.plant {
        let vehicle = cfg.vehicle.resolve().map_err(|e| e.within("config"))?;
        const PLANTS: [&str; 5] = ["ideal", "lti", "ltv4", "ltv5", "rotor"];
        if !PLANTS.contains(&p.as_str()) {
            return Err(ApiError::field(
                "plant",
                format!("{p:?}"),
                "one of ideal, lti, ltv4, ltv5, rotor",
            ));
        }
        cfg.plant.actuator =
            ActuatorConfig::default_named(p, &vehicle).map_err(|e| e.within("plant"))?;
    }
    if let Some(m) = &req.sensors {
        cfg.sensors.mode = match m.as_str() {
            "ideal" => SensorMode::Ideal,
            "real" => SensorMode::Real,
            other => {
                return Err(ApiError::field(
                    "sensors",
                    format!("{other:?}"),
                    "ideal or real",
                ));
            }
        };
    }
    let resolved = cfg.resolve().map_err(|e| e.within("config"))?;
    let vehicle = &resolved.vehicle;
    let mut controllers = Vec::with_capacity(req.controllers.len());
    for (i, c) in req.controllers.into_iter().enumerate() {
        let path = format!("controllers[{i}]");
        let c = match c {
            Value::String(spec) => choose(&spec, vehicle, &path)?,
            v @ Value::Object(_) => {
                from_value::<ControllerConfig>(v).map_err(|e| nest(e, &path))?
            }
            other => {
                return Err(ApiError::field(
                    path,
                    other,
                    "a controller kind or a controller configuration object",
                ));
            }
        };
        // Validate the gains before anything runs (what the resolve checks of a controller).
        c.validate().map_err(|e| e.within(&path))?;
        controllers.push(c);
    }
    let per_run = resolved.duration_s().map_err(|e| e.within("config"))?;
    let (field, count, cap) = match &monte_carlo {
        Some((_, n)) => ("randomize", *n, MAX_RANDOMIZE),
        None => ("runs", runs, MAX_RUNS),
    };
    if let Some((_, n)) = &monte_carlo {
        aerobat_sim::analysis::check_draws(*n, controllers.len(), "randomize")?;
    }
    let total = per_run * f64::from(count) * controllers.len() as f64;
    if total > MAX_SIMULATED_S {
        return Err(ApiError::field(
            field,
            count,
            format!(
                "at most {} {} per controller for {} controllers of {per_run:.2} s each ({MAX_SIMULATED_S} s simulated in all)",
                ((MAX_SIMULATED_S / (per_run * controllers.len() as f64)).floor() as u32)
                    .clamp(1, cap),
                if monte_carlo.is_some() {
                    "truth vehicles"
                } else {
                    "runs"
                },
                controllers.len()
            ),
        ));
    }
    let seed = req.seed.unwrap_or(cfg.seed);
    Ok(Job {
        cfg,
        controllers,
        runs,
        seed,
        monte_carlo,
    })
}
