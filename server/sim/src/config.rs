//! A run configuration: everything needed to reproduce a run exactly —
//! vehicle, plant, sensors and seed, maneuver, controllers and gains, flight
//! plan and simulation settings, with a schema version. Shipped presets
//! (`assets/presets/*.json`) are run configurations with a title.

use serde::{Deserialize, Serialize};

use crate::analysis::MetricsSettings;
use crate::control::{ControllerConfig, LinearGains, RegularGains};
use crate::error::{FieldError, FieldResult, check_positive};
use crate::maneuver::Maneuver;
use crate::plant::{Plant, PlantConfig, TruthConfig};
use crate::sensing::SensorConfig;
use crate::settings::{Described, Setting, check_object, validate};
use crate::vehicle::{Vehicle, VehicleFile, builtin};

/// Current schema version of [`RunConfig`].
pub const CONFIG_SCHEMA_VERSION: u32 = 2;
/// Longest simulated time accepted for one run, s.
pub const MAX_SIM_TIME_S: f64 = 600.0;
/// Most physics steps accepted for one run.
pub const MAX_STEPS: u64 = 5_000_000;
/// Most consecutive maneuvers in one run.
pub const MAX_CONSECUTIVE: u32 = 100;

/// A vehicle by shipped id or written out in full.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum VehicleSpec {
    Id(String),
    Inline(Box<VehicleFile>),
}

impl VehicleSpec {
    pub fn resolve(&self) -> FieldResult<Vehicle> {
        match self {
            VehicleSpec::Id(id) => builtin(id),
            VehicleSpec::Inline(f) => f.validate().map_err(|e| e.within("vehicle")),
        }
    }
}

/// The phase schedule (MODEL.md §2.4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlightPlan {
    /// Hover altitude at the start, and the altitude DR-2 returns to, m.
    #[serde(default = "d_alt")]
    pub start_altitude_m: f64,
    /// Hover before the first climb, s.
    #[serde(default = "d_hover")]
    pub hover_s: f64,
    /// Climb duration, s.
    #[serde(default = "d_climb")]
    pub climb_s: f64,
    /// Collective thrust during the climb as a fraction of the maximum.
    #[serde(default = "d_climb_thrust")]
    pub climb_thrust_fraction: f64,
    /// DR-1 duration (aerobatic controller with ω_d = 0), s.
    #[serde(default = "d_dr1")]
    pub dr1_s: f64,
    /// DR-2 duration before the next climb (or the end of the run), s.
    #[serde(default = "d_settle")]
    pub settle_s: f64,
    /// Number of maneuvers flown in a row.
    #[serde(default = "d_consecutive")]
    pub consecutive: u32,
}

fn d_alt() -> f64 {
    2.0
}
fn d_hover() -> f64 {
    0.2
}
fn d_climb() -> f64 {
    0.3
}
fn d_climb_thrust() -> f64 {
    0.95
}
fn d_dr1() -> f64 {
    0.15
}
fn d_settle() -> f64 {
    2.0
}
fn d_consecutive() -> u32 {
    1
}

impl Default for FlightPlan {
    fn default() -> Self {
        FlightPlan {
            start_altitude_m: d_alt(),
            hover_s: d_hover(),
            climb_s: d_climb(),
            climb_thrust_fraction: d_climb_thrust(),
            dr1_s: d_dr1(),
            settle_s: d_settle(),
            consecutive: d_consecutive(),
        }
    }
}

impl Described for FlightPlan {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("start_altitude_m", "start altitude", "m", 0.05, 1000.0)
            .doc("hover altitude at the start, and the altitude DR-2 returns to"),
        Setting::real("hover_s", "hover", "s", 0.0, 60.0).doc("hover before the first climb"),
        Setting::real("climb_s", "climb", "s", 0.0, 10.0).doc("climb before each maneuver"),
        Setting::real("climb_thrust_fraction", "climb thrust / max", "", 0.0, 1.0)
            .doc("collective thrust during the climb as a fraction of the maximum"),
        Setting::real("dr1_s", "DR-1", "s", 0.0, 5.0)
            .doc("aerobatic controller with ω_d = 0 after the maneuver"),
        Setting::real("settle_s", "DR-2 (settle)", "s", 0.0, 60.0)
            .doc("regular flight before the next climb or the end of the run"),
        Setting::integer(
            "consecutive",
            "maneuvers in a row",
            1,
            MAX_CONSECUTIVE as u64,
        )
        .doc("number of maneuvers flown in a row"),
    ];
}

impl FlightPlan {
    pub fn validate(&self) -> FieldResult<()> {
        validate(self)
    }
}

/// Loop rates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Controller and sensor sampling rate, Hz (must divide the physics rate).
    #[serde(default = "d_control")]
    pub control_rate_hz: f64,
    /// Telemetry sampling rate, Hz (must divide the physics rate).
    #[serde(default = "d_telemetry")]
    pub telemetry_rate_hz: f64,
}

fn d_control() -> f64 {
    500.0
}
fn d_telemetry() -> f64 {
    500.0
}

impl Described for SimSettings {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("control_rate_hz", "control rate", "Hz", 0.0, 1e5)
            .exclusive_min()
            .log()
            .doc("controller and sensor sampling rate; a divisor of the physics rate"),
        Setting::real("telemetry_rate_hz", "telemetry rate", "Hz", 0.0, 1e5)
            .exclusive_min()
            .log()
            .doc("telemetry sampling rate; a divisor of the physics rate"),
    ];
}

impl Default for SimSettings {
    fn default() -> Self {
        SimSettings {
            control_rate_hz: d_control(),
            telemetry_rate_hz: d_telemetry(),
        }
    }
}

/// A complete, reproducible run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    #[serde(default = "d_schema")]
    pub schema_version: u32,
    /// Title shown in the library.
    #[serde(default)]
    pub title: String,
    #[serde(default)]
    pub description: String,
    pub vehicle: VehicleSpec,
    #[serde(default)]
    pub plant: PlantConfig,
    /// How the truth the plant flies differs from the nominal vehicle (model
    /// error); absent: the truth is the nominal vehicle.
    #[serde(default, skip_serializing_if = "TruthConfig::is_nominal")]
    pub truth: TruthConfig,
    #[serde(default)]
    pub sensors: SensorConfig,
    /// Seed of every random number in the run.
    #[serde(default)]
    pub seed: u64,
    pub maneuver: Maneuver,
    #[serde(default)]
    pub flight: FlightPlan,
    /// Aerobatic controller; defaults to the linear controller with the
    /// vehicle's default gains.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<ControllerConfig>,
    /// Regular-flight gains; defaults from the vehicle (pole placement).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regular: Option<RegularGains>,
    #[serde(default)]
    pub sim: SimSettings,
    /// How the figures of merit are defined (the ρ window).
    #[serde(default)]
    pub metrics: MetricsSettings,
}

fn d_schema() -> u32 {
    CONFIG_SCHEMA_VERSION
}

impl RunConfig {
    /// The configuration's own settings outside its sections.
    pub const SETTINGS: &'static [Setting] = &[Setting::integer(
        "seed",
        "random seed",
        0,
        u64::MAX,
    )
    .doc("Seed of every random number in the run (sensor noise and biases); the same seed gives the same run")];

    /// `seed` when a configuration gives none.
    pub const DEFAULT_SEED: u64 = 0;
}

/// A validated configuration with every default made explicit.
#[derive(Debug, Clone)]
pub struct ResolvedConfig {
    pub vehicle: Vehicle,
    pub config: RunConfig,
    pub controller: ControllerConfig,
    pub regular: RegularGains,
    pub control_div: u64,
    pub telemetry_div: u64,
}

impl RunConfig {
    /// Parses JSON; errors name the field where serde can tell.
    pub fn from_json(text: &str) -> FieldResult<RunConfig> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            FieldError::new(
                "(document)",
                format!("line {} column {}", e.line(), e.column()),
                format!("valid JSON: {e}"),
            )
        })?;
        Self::from_value(value)
    }

    /// Parses a JSON value, migrating older schema versions first.
    pub fn from_value(mut value: serde_json::Value) -> FieldResult<RunConfig> {
        crate::migrate::migrate_config(&mut value)?;
        serde_json::from_value(value).map_err(|e| {
            let msg = e.to_string();
            let field = msg.split('`').nth(1).unwrap_or("(document)").to_string();
            FieldError::new(field, "(see message)", msg)
        })
    }

    /// Validates every field and fills defaults.
    pub fn resolve(&self) -> FieldResult<ResolvedConfig> {
        if self.schema_version != CONFIG_SCHEMA_VERSION {
            return Err(FieldError::new(
                "schema_version",
                self.schema_version,
                format!("{CONFIG_SCHEMA_VERSION} (older versions are migrated on load)"),
            ));
        }
        check_object(Self::SETTINGS, &serde_json::json!({ "seed": self.seed }))?;
        let vehicle = self.vehicle.resolve()?;
        self.plant.validate().map_err(|e| e.within("plant"))?;
        // The truth's own ranges, then what depends on the vehicle (the
        // inertia tensor, each motor's damping): building the plant checks both.
        Plant::with_truth(&vehicle, &self.plant, &self.truth)?;
        self.sensors.validate().map_err(|e| e.within("sensors"))?;
        self.maneuver.plan().map_err(|e| e.within("maneuver"))?;
        self.flight.validate().map_err(|e| e.within("flight"))?;
        let controller = self
            .controller
            .clone()
            .unwrap_or_else(|| ControllerConfig::Linear(LinearGains::default_for(&vehicle)));
        controller.validate().map_err(|e| e.within("controller"))?;
        let regular = self
            .regular
            .clone()
            .unwrap_or_else(|| RegularGains::for_vehicle(&vehicle, self.plant.gravity_m_s2));
        regular.validate().map_err(|e| e.within("regular"))?;
        validate(&self.sim).map_err(|e| e.within("sim"))?;
        validate(&self.metrics).map_err(|e| e.within("metrics"))?;
        let physics_hz = 1.0 / self.plant.physics_dt_s;
        let div = |field: &str, hz: f64| -> FieldResult<u64> {
            check_positive(field, hz, physics_hz, "Hz")?;
            let d = physics_hz / hz;
            if (d - d.round()).abs() > 1e-6 {
                return Err(FieldError::new(
                    field,
                    hz,
                    format!(
                        "a divisor of the physics rate {physics_hz} Hz (e.g. {} Hz)",
                        physics_hz / d.round().max(1.0)
                    ),
                ));
            }
            Ok(d.round() as u64)
        };
        let control_div = div("sim.control_rate_hz", self.sim.control_rate_hz)?;
        let telemetry_div = div("sim.telemetry_rate_hz", self.sim.telemetry_rate_hz)?;
        let resolved = ResolvedConfig {
            vehicle,
            config: self.clone(),
            controller,
            regular,
            control_div,
            telemetry_div,
        };
        let t = resolved.duration_s()?;
        if t > MAX_SIM_TIME_S {
            return Err(FieldError::new(
                "flight",
                format!("{t:.1} s of simulated time"),
                format!("at most {MAX_SIM_TIME_S} s per run"),
            ));
        }
        let steps = (t / self.plant.physics_dt_s).ceil() as u64;
        if steps > MAX_STEPS {
            return Err(FieldError::new(
                "plant.physics_dt_s",
                format!("{steps} steps"),
                format!("at most {MAX_STEPS} physics steps per run"),
            ));
        }
        Ok(resolved)
    }
}

impl ResolvedConfig {
    /// Total simulated time of the schedule, s.
    pub fn duration_s(&self) -> FieldResult<f64> {
        let plan = self.config.maneuver.plan()?;
        let f = &self.config.flight;
        let per = f.climb_s + plan.duration_s + f.dr1_s + f.settle_s;
        Ok(f.hover_s + per * f64::from(f.consecutive))
    }
}
