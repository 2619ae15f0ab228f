//! The truth models of the actuators (MODEL.md §1, "Actuator dynamics"): what
//! thrust and torque act on the body for a command, in increasing fidelity
//! — [`Ideal`], the lags [`Lti`] (4.15), [`Ltv4`] (4.4)–(4.6) and [`Ltv5`]
//! (5.4)–(5.7), and the rotor-level [`Rotors`] (Chapter 4.1.3), one file
//! each. Controllers never read the truth's parameters.
//!
//! Saturation: the rotor-level truth flies the clipped allocation of the
//! command. The other truths are driven by the wrench that allocation
//! delivers ([`driving_wrench`], `Mixer::wrench` of the thrusts clipped to
//! [0, T_max]), unless `plant.saturate: false` lets the command act
//! unsaturated (theory demos).
//!
//! Every model implements [`ActuatorModel`]; the plant's RK4 is generic
//! over it (static dispatch), and [`Actuator`] holds the model of a run and
//! picks it once per step.

mod config;
mod ideal;
mod lagged;
mod lti;
mod ltv4;
mod ltv5;
mod rotor;

pub use config::ActuatorConfig;
pub use ideal::Ideal;
pub use lagged::{LagInput, LagRates, Lagged};
pub use lti::Lti;
pub use ltv4::Ltv4;
pub use ltv5::Ltv5;
pub use rotor::{
    LOAD_EVERY, MotorModel, RotorAero, RotorCmd, RotorLoad, RotorLoads4, Rotors,
    hub_climb_velocities, induced_ratio_descent,
};

use crate::error::FieldResult;
use crate::math::Vec3;
use crate::plant::{PlantState, RigidBody, STATE_LEN};
use crate::vehicle::{Mixer, Vehicle};

/// One truth model of the actuators: the wrench it puts on the body at a
/// plant state and the rates of its own states (the plant state's last
/// entries, [`crate::plant::PlantState`]).
pub trait ActuatorModel {
    /// What the model reads of the command, prepared once per step and held
    /// over the four RK4 stages.
    type Command: Copy;

    /// The step's command from the control side's input.
    fn command(&self, u: &ActuatorInput) -> Self::Command;

    /// ẋ at state `x`: the body's part from [`RigidBody::derivative`] with this
    /// model's thrust and torque, and the model's own states' part.
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        cmd: &Self::Command,
        d: &mut [f64; STATE_LEN],
    );

    /// The wrench at state `x` (for the sensors and the telemetry); models
    /// without rotors split it over the rotors with `mixer`, unclipped.
    fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench;

    /// Sets the model's states to the hover equilibrium with thrust
    /// `rotor_thrust_n` per rotor (the lag models start at τ = 0).
    fn init_hover(&mut self, _s: &mut PlantState, _rotor_thrust_n: f64) {}

    /// After each RK4 step (quaternion renormalised): limits on the model's
    /// states and the coefficients held over the next step.
    #[inline(always)]
    fn end_step(&mut self, _s: &mut PlantState) {}
}

/// `$body` with `$a` bound to the model inside the [`Actuator`] `$actuator`:
/// one arm per model, each calling its own monomorphised code.
macro_rules! for_model {
    ($actuator:expr, $a:ident => $body:expr) => {
        match $actuator {
            $crate::actuator::Actuator::Ideal($a) => $body,
            $crate::actuator::Actuator::Lti($a) => $body,
            $crate::actuator::Actuator::Ltv4($a) => $body,
            $crate::actuator::Actuator::Ltv5($a) => $body,
            $crate::actuator::Actuator::Rotor($a) => $body,
        }
    };
}
pub(crate) use for_model;

/// The actuator model of a run, one variant per model.
// One value per plant, never moved in the step loop: the rotor model's
// inline size (its model-error state included) costs nothing there, and a
// box would put a pointer chase in every derivative.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Actuator {
    Ideal(Ideal),
    Lti(Lagged<Lti>),
    Ltv4(Lagged<Ltv4>),
    Ltv5(Lagged<Ltv5>),
    Rotor(Rotors),
}

impl Actuator {
    /// The model `cfg` (validated by [`crate::plant::PlantConfig::validate`])
    /// for vehicle `v` with the X-layout `mixer`; `saturate`: the non-rotor
    /// truths are limited to what the clipped rotor thrusts deliver (the
    /// rotor-level truth always is).
    pub fn new(
        cfg: &ActuatorConfig,
        v: &Vehicle,
        gravity_m_s2: f64,
        air_density_kg_m3: f64,
        mixer: &Mixer,
        saturate: bool,
    ) -> FieldResult<Actuator> {
        let limits = saturate.then_some(*mixer);
        Ok(match cfg {
            ActuatorConfig::Ideal => Actuator::Ideal(Ideal { limits }),
            ActuatorConfig::Lti { a_per_s, b_per_s } => Actuator::Lti(Lagged {
                rates: Lti {
                    a_per_s: *a_per_s,
                    b_per_s: *b_per_s,
                },
                limits,
            }),
            ActuatorConfig::Ltv4 {
                theta,
                a_min_per_s,
                b_min_per_s,
            } => Actuator::Ltv4(Lagged {
                rates: Ltv4 {
                    theta: *theta,
                    a_min_per_s: *a_min_per_s,
                    b_min_per_s: *b_min_per_s,
                },
                limits,
            }),
            ActuatorConfig::Ltv5 {
                theta,
                eps1,
                eps2,
                a_min_per_s,
                b_min_per_s,
            } => Actuator::Ltv5(Lagged {
                rates: Ltv5 {
                    theta: *theta,
                    eps1: *eps1,
                    eps2: *eps2,
                    a_min_per_s: *a_min_per_s,
                    b_min_per_s: *b_min_per_s,
                },
                limits,
            }),
            ActuatorConfig::Rotor => {
                Actuator::Rotor(Rotors::new(v, gravity_m_s2, air_density_kg_m3, mixer)?)
            }
        })
    }

    /// The rotor-level model, when it is the truth.
    pub fn rotors(&self) -> Option<&Rotors> {
        match self {
            Actuator::Rotor(r) => Some(r),
            _ => None,
        }
    }

    /// Whether the wrench acting on the body is limited to what the clipped
    /// rotor thrusts deliver: always for the rotor-level truth, for the
    /// others when the plant saturates.
    pub fn saturates(&self) -> bool {
        match self {
            Actuator::Ideal(a) => a.limits.is_some(),
            Actuator::Lti(a) => a.limits.is_some(),
            Actuator::Ltv4(a) => a.limits.is_some(),
            Actuator::Ltv5(a) => a.limits.is_some(),
            Actuator::Rotor(_) => true,
        }
    }

    /// [`ActuatorModel::applied`] of the model.
    pub fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, mixer: &Mixer) -> AppliedWrench {
        for_model!(self, a => a.applied(x, u, mixer))
    }

    /// [`ActuatorModel::init_hover`] of the model.
    pub fn init_hover(&mut self, s: &mut PlantState, rotor_thrust_n: f64) {
        for_model!(self, a => a.init_hover(s, rotor_thrust_n))
    }
}

/// What the plant receives from the control side for one physics step.
/// The thrust and torque are the controller's command as it issued it;
/// what acts on the body is the truth's ([`AppliedWrench`]), limited by the
/// rotors when the plant saturates ([`driving_wrench`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorInput {
    /// Commanded collective thrust, N.
    pub thrust_n: f64,
    /// Commanded body torque, N·m.
    pub torque_nm: Vec3,
    /// Rotor speed commands after allocation and clipping (rotor model), rad/s.
    pub rotor_speed_cmd_rad_s: [f64; 4],
    /// Reference ω_d and ω̇_d (for the LTV-4 truth only: its coefficients are
    /// scheduled on the reference, (4.5)–(4.6)).
    pub omega_d: Vec3,
    pub omega_d_dot: Vec3,
    /// Flip axis a_f (for the LTV-5 truth).
    pub axis: Vec3,
}

/// The wrench (thrust N, torque N·m) that drives a truth without rotors
/// for the input `u`: the command as it is, or with `limits` the wrench
/// `Mixer::wrench` of its allocation clipped to [0, T_max] — what four
/// rotors can deliver (MODEL.md §1, "Mixing").
#[inline(always)]
pub fn driving_wrench(u: &ActuatorInput, limits: Option<&Mixer>) -> (f64, Vec3) {
    match limits {
        Some(m) => m.delivered(&m.allocate(u.thrust_n, u.torque_nm)),
        None => (u.thrust_n, u.torque_nm),
    }
}

/// Forces and torques acting on the body at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AppliedWrench {
    pub thrust_n: f64,
    pub torque_nm: Vec3,
    pub rotor_thrust_n: [f64; 4],
}
