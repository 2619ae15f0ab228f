//! A flapping-wing run configuration: robot, plant, motion capture,
//! controller, flight plan, loop rates and seed, with a schema version.
//! Shipped presets are `assets/presets/flapping/*.json`.

use serde::{Deserialize, Serialize};

use super::body::FlapperPlantConfig;
use super::control::FlapperControllerConfig;
use super::mocap::MocapConfig;
use super::plan::{FlapperPlan, Timeline};
use super::vehicle::{Flapper, FlapperFile, flapper};
use crate::config::{MAX_SIM_TIME_S, MAX_STEPS};
use crate::error::{FieldError, FieldResult};
use crate::settings::{Described, Setting, validate};

/// Current schema version of [`FlapperConfig`].
pub const FLAPPER_SCHEMA_VERSION: u32 = 1;
/// Physics steps per flapping cycle at least (the issue's ≥ 20).
pub const MIN_STEPS_PER_FLAP: f64 = 20.0;

/// A flapping-wing robot by shipped id or written out in full.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(untagged)]
pub enum FlapperSpec {
    Id(String),
    Inline(Box<FlapperFile>),
}

impl FlapperSpec {
    pub fn resolve(&self) -> FieldResult<Flapper> {
        match self {
            FlapperSpec::Id(id) => flapper(id),
            FlapperSpec::Inline(f) => f.validate().map_err(|e| e.within("vehicle")),
        }
    }
}

/// Loop rates of a flapping-wing run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlapperSimSettings {
    /// RK4 rate, Hz: at least 20 steps per flapping cycle; 0 picks the
    /// smallest multiple of the control rate that gives 20 (Bee+ at 100 Hz
    /// and 2 kHz control: 2 kHz; RoboBee at 120 Hz: 4 kHz).
    #[serde(default)]
    pub physics_rate_hz: f64,
    /// Controller rate, Hz (the seed: 2 kHz); divides the physics rate.
    #[serde(default = "d_control")]
    pub control_rate_hz: f64,
    /// Telemetry rate, Hz; divides the physics rate.
    #[serde(default = "d_telemetry")]
    pub telemetry_rate_hz: f64,
}

fn d_control() -> f64 {
    2000.0
}
fn d_telemetry() -> f64 {
    500.0
}

impl Default for FlapperSimSettings {
    fn default() -> Self {
        FlapperSimSettings {
            physics_rate_hz: 0.0,
            control_rate_hz: d_control(),
            telemetry_rate_hz: d_telemetry(),
        }
    }
}

impl Described for FlapperSimSettings {
    const SETTINGS: &'static [Setting] = &[
        Setting::real("physics_rate_hz", "physics rate", "Hz", 0.0, 1e6)
            .doc("RK4 steps per second, at least 20 per flapping cycle; 0: the smallest multiple of the control rate that gives 20 (Bee+ 2 kHz, RoboBee 4 kHz)"),
        Setting::real("control_rate_hz", "control rate", "Hz", 1.0, 1e5)
            .log()
            .doc("the seed: 2 kHz (Chapter 6.3.1); a divisor of the physics rate"),
        Setting::real("telemetry_rate_hz", "telemetry rate", "Hz", 1.0, 1e5)
            .log()
            .doc("a divisor of the physics rate"),
    ];
}

/// A complete, reproducible flapping-wing run configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct FlapperConfig {
    #[serde(default = "d_schema")]
    pub schema_version: u32,
    #[serde(default)]
    pub title: String,
    #[serde(default)]
    pub description: String,
    pub vehicle: FlapperSpec,
    #[serde(default)]
    pub plant: FlapperPlantConfig,
    #[serde(default)]
    pub sensors: MocapConfig,
    /// Absent: the position controller with the tuned defaults for the robot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<FlapperControllerConfig>,
    pub plan: FlapperPlan,
    #[serde(default)]
    pub sim: FlapperSimSettings,
    /// Seed of every random number in the run.
    #[serde(default)]
    pub seed: u64,
}

fn d_schema() -> u32 {
    FLAPPER_SCHEMA_VERSION
}

/// A validated configuration with everything resolved.
#[derive(Debug, Clone)]
pub struct ResolvedFlapper {
    pub config: FlapperConfig,
    pub vehicle: Flapper,
    /// The physics rate in use (the setting, or the automatic choice), Hz.
    pub physics_rate_hz: f64,
    pub controller: FlapperControllerConfig,
    pub timeline: Timeline,
    /// Physics steps per control tick, per telemetry sample, per mocap sample.
    pub steps_per_control: u64,
    pub steps_per_telemetry: u64,
    pub steps_per_mocap: u64,
    /// Physics steps of the whole run.
    pub steps: u64,
}

/// `rate` divides `physics` into a whole number of steps.
fn divisor(physics: f64, rate: f64, field: &str) -> FieldResult<u64> {
    let n = physics / rate;
    let k = n.round();
    if k < 1.0 || (n - k).abs() > 1e-9 * n {
        return Err(FieldError::new(
            field,
            rate,
            format!(
                "a divisor of the physics rate {physics} Hz (physics rate / {field} a whole number)"
            ),
        ));
    }
    Ok(k as u64)
}

impl FlapperConfig {
    /// Validates every setting; resolves the robot, controller and plan.
    pub fn resolve(&self) -> FieldResult<ResolvedFlapper> {
        if self.schema_version != FLAPPER_SCHEMA_VERSION {
            return Err(FieldError::new(
                "schema_version",
                self.schema_version,
                format!("{FLAPPER_SCHEMA_VERSION}"),
            ));
        }
        let vehicle = self.vehicle.resolve()?;
        validate(&self.plant).map_err(|e| e.within("plant"))?;
        validate(&self.sensors).map_err(|e| e.within("sensors"))?;
        validate(&self.sim).map_err(|e| e.within("sim"))?;
        let controller = self
            .controller
            .clone()
            .unwrap_or_else(|| FlapperControllerConfig::defaults_for(&vehicle).remove(0));
        controller.validate().map_err(|e| e.within("controller"))?;
        let timeline = self.plan.compile().map_err(|e| e.within("plan"))?;
        let need = MIN_STEPS_PER_FLAP * vehicle.flapping_frequency_hz;
        let control = self.sim.control_rate_hz;
        let physics = if self.sim.physics_rate_hz == 0.0 {
            (need / control).ceil().max(1.0) * control
        } else {
            self.sim.physics_rate_hz
        };
        if physics < need {
            return Err(FieldError::new(
                "sim.physics_rate_hz",
                physics,
                format!(
                    "at least {need} Hz: 20 steps per flapping cycle of {} Hz",
                    vehicle.flapping_frequency_hz
                ),
            ));
        }
        let steps_per_control = divisor(physics, self.sim.control_rate_hz, "sim.control_rate_hz")?;
        let steps_per_telemetry =
            divisor(physics, self.sim.telemetry_rate_hz, "sim.telemetry_rate_hz")?;
        let steps_per_mocap = divisor(physics, self.sensors.rate_hz, "sensors.rate_hz")?;
        if timeline.duration_s > MAX_SIM_TIME_S {
            return Err(FieldError::new(
                "plan.segments",
                format!("{} s in all", timeline.duration_s),
                format!("at most {MAX_SIM_TIME_S} s in all"),
            ));
        }
        let steps = (timeline.duration_s * physics).ceil() as u64;
        if steps > MAX_STEPS {
            return Err(FieldError::new(
                "sim.physics_rate_hz",
                physics,
                format!(
                    "at most {MAX_STEPS} physics steps for the plan's {} s",
                    timeline.duration_s
                ),
            ));
        }
        Ok(ResolvedFlapper {
            config: self.clone(),
            physics_rate_hz: physics,
            vehicle,
            controller,
            timeline,
            steps_per_control,
            steps_per_telemetry,
            steps_per_mocap,
            steps,
        })
    }
}
