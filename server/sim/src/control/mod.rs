//! Controllers. The aerobatic (rate) controllers implement [`Controller`];
//! the simulation loop only knows the trait, so new designs (backstepping,
//! adaptive, geometric) plug in without touching it. A controller sees the
//! sensor outputs, the state estimate, the reference and its own parameters
//! — never the truth model.
//!
//! Beside the controllers: `parameter_estimation.rs` (the RLS, projections
//! and regressor helpers the adaptive designs share) and `torque_observer.rs`
//! (the τ estimate of the torque-feedback designs). The catalogue of gains is
//! `gains.rs`.

mod adaptive;
mod backstepping;
mod gain_sets;
mod gains;
mod geometric;
mod linear;
mod lyapunov;
mod modular;
mod parameter_estimation;
mod regular;
mod shared_settings;
mod torque_observer;

pub use adaptive::{AdaptiveController, AdaptiveGains};
pub use backstepping::{BacksteppingController, BacksteppingGains};
pub use gain_sets::{
    CUSTOM_SET, DEFAULT_SET, GainSet, choose, default_source, gain_sets, provenance,
};
pub(crate) use gains::entry as catalog_entry;
pub use gains::{ControllerInfo, GainSpec, controller_catalog};
pub use geometric::{GeometricController, GeometricGains};
pub use linear::{LinearController, LinearGains};
pub use lyapunov::{LyapunovController, LyapunovGains, omega_dot_from_torque};
pub use modular::{ModularController, ModularGains};
pub use parameter_estimation::{Axes, Projection, Rls, SuperEllipsoid, project_box, psi};
pub use regular::{HoldTarget, RegularController, RegularGains};
pub use torque_observer::{Differentiator, TorqueObserver};

use serde::{Deserialize, Serialize};

use crate::error::FieldResult;
use crate::maneuver::Phase;
use crate::maneuver::Reference;
use crate::math::{Quat, Vec3};
use crate::sensing::SensorReading;
use crate::sensing::StateEstimate;
use crate::settings::{Described, Setting};
use crate::vehicle::Vehicle;

/// Everything a controller may look at in one control period.
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Time since the start of the run, s.
    pub t_s: f64,
    /// Control period, s.
    pub dt_s: f64,
    pub phase: Phase,
    pub sensors: &'a SensorReading,
    pub estimate: &'a StateEstimate,
    /// ω_d, ω̇_d, ω̈_d in B and the flip axis (zero ω_d in DR-1).
    pub reference: &'a Reference,
    /// Attitude of the ideal frame I driven by ω_d from the maneuver start (2.65).
    pub q_ideal: Quat,
}

/// An aerobatic (angular-velocity) controller: torque command from the input.
pub trait Controller: Send {
    /// Name as used by the CLI and the API.
    fn name(&self) -> &'static str;
    /// Called once at the start of each maneuver phase: clears internal state.
    fn reset(&mut self, input: &ControlInput);
    /// Torque command in B, N·m.
    fn update(&mut self, input: &ControlInput) -> Vec3;
    /// Names of internal signals exposed for plotting (may be empty).
    fn internal_names(&self) -> &'static [&'static str] {
        &[]
    }
    /// Current values of the internal signals, same order as `internal_names`.
    fn internals(&self, _out: &mut Vec<f64>) {}
}

/// A serialisable choice of aerobatic controller with its gains.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerConfig {
    /// The linear controller (2.12).
    Linear(LinearGains),
    /// Backstepping for the LTI lag (4.28), with its nominal torque model.
    Backstepping(BacksteppingGains),
    /// Geometric tracking on SO(3) (Lee, Leok, McClamroch 2010).
    Geometric(GeometricGains),
    /// Nonlinear adaptive without torque measurement (4.31)–(4.46).
    Adaptive(AdaptiveGains),
    /// Lyapunov-based adaptive with torque feedback (5.15)–(5.27).
    Lyapunov(LyapunovGains),
    /// Modular adaptive: ISS controller, x-swapping, RLS (5.34)–(5.48).
    Modular(ModularGains),
}

impl ControllerConfig {
    pub fn validate(&self) -> FieldResult<()> {
        match self {
            ControllerConfig::Linear(g) => g.validate(),
            ControllerConfig::Backstepping(g) => g.validate(),
            ControllerConfig::Geometric(g) => g.validate(),
            ControllerConfig::Adaptive(g) => g.validate(),
            ControllerConfig::Lyapunov(g) => g.validate(),
            ControllerConfig::Modular(g) => g.validate(),
        }
    }

    /// Builds the controller with the vehicle's nominal parameters.
    pub fn build(&self, nominal: &Vehicle) -> FieldResult<Box<dyn Controller>> {
        self.validate()?;
        Ok(match self {
            ControllerConfig::Linear(g) => {
                Box::new(LinearController::new(g.clone(), nominal.inertia_kg_m2))
            }
            ControllerConfig::Backstepping(g) => Box::new(BacksteppingController::new(
                g.clone(),
                nominal.inertia_kg_m2,
            )),
            ControllerConfig::Geometric(g) => {
                Box::new(GeometricController::new(g.clone(), nominal.inertia_kg_m2))
            }
            ControllerConfig::Adaptive(g) => {
                Box::new(AdaptiveController::new(g.clone(), nominal.inertia_kg_m2))
            }
            ControllerConfig::Lyapunov(g) => {
                Box::new(LyapunovController::new(g.clone(), nominal.inertia_kg_m2))
            }
            ControllerConfig::Modular(g) => {
                Box::new(ModularController::new(g.clone(), nominal.inertia_kg_m2))
            }
        })
    }

    /// Every controller kind with its default gains for `v`.
    pub fn defaults_for(v: &Vehicle) -> Vec<ControllerConfig> {
        vec![
            ControllerConfig::Linear(LinearGains::default_for(v)),
            ControllerConfig::Backstepping(BacksteppingGains::default_for(
                v.inertia_kg_m2,
                v.motor_time_constant_s,
            )),
            ControllerConfig::Geometric(GeometricGains::default_for(v.inertia_kg_m2)),
            ControllerConfig::Adaptive(AdaptiveGains::default_for(
                v.inertia_kg_m2,
                v.motor_time_constant_s,
            )),
            ControllerConfig::Lyapunov(LyapunovGains::default_for(
                v.inertia_kg_m2,
                v.motor_time_constant_s,
            )),
            ControllerConfig::Modular(ModularGains::default_for(
                v.inertia_kg_m2,
                v.motor_time_constant_s,
            )),
        ]
    }

    /// The default configuration of the controller called `kind`.
    pub fn default_named(kind: &str, v: &Vehicle) -> FieldResult<ControllerConfig> {
        Self::defaults_for(v)
            .into_iter()
            .find(|c| c.kind() == kind)
            .ok_or_else(|| {
                crate::error::FieldError::new(
                    "controller.kind",
                    format!("{kind:?}"),
                    "one of linear, backstepping, geometric, adaptive, lyapunov, modular",
                )
            })
    }

    /// The settings of the controller called `kind` (without `kind` itself).
    pub fn settings_of(kind: &str) -> Option<&'static [Setting]> {
        Some(match kind {
            "linear" => LinearGains::SETTINGS,
            "backstepping" => BacksteppingGains::SETTINGS,
            "geometric" => GeometricGains::SETTINGS,
            "adaptive" => AdaptiveGains::SETTINGS,
            "lyapunov" => LyapunovGains::SETTINGS,
            "modular" => ModularGains::SETTINGS,
            _ => return None,
        })
    }

    pub fn kind(&self) -> &'static str {
        match self {
            ControllerConfig::Linear(_) => "linear",
            ControllerConfig::Backstepping(_) => "backstepping",
            ControllerConfig::Geometric(_) => "geometric",
            ControllerConfig::Adaptive(_) => "adaptive",
            ControllerConfig::Lyapunov(_) => "lyapunov",
            ControllerConfig::Modular(_) => "modular",
        }
    }
}
