//! The truth plant: the rigid body (2.1)–(2.3) plus the selected actuator
//! model (MODEL.md §1), integrated by fixed-step RK4 with quaternion
//! renormalisation after every step. Controllers never see this module's
//! state or parameters; they see [`crate::sensing`] outputs only.

mod rigid_body;
mod rk4;
mod state;
mod truth;
mod uncertainty;

pub use rigid_body::{BodyTruth, RigidBody};
pub(crate) use state::ACT;
pub use state::{PlantState, STATE_LEN};
pub use truth::{ROTOR_ONLY, TruthConfig, TruthDeviation};
pub use uncertainty::{
    Components, Spread, UncertaintySet, builtin_uncertainty, builtin_uncertainty_ids,
};

use serde::{Deserialize, Serialize};

use crate::actuator::{Actuator, ActuatorConfig, ActuatorInput, AppliedWrench, Rotors, for_model};
use crate::error::{FieldError, FieldResult};
use crate::math::Vec3;
use crate::settings::{Described, Setting};
use crate::vehicle::{Mixer, Vehicle};

/// Physical settings of the truth plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct PlantConfig {
    #[serde(default = "default_actuator")]
    pub actuator: ActuatorConfig,
    /// g, m/s² (the seed uses 9.8).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    #[serde(default = "default_air_density")]
    pub air_density_kg_m3: f64,
    /// RK4 step, s (default 0.5 ms).
    #[serde(default = "default_dt")]
    pub physics_dt_s: f64,
    /// Touching the ground faster than this is a crash, m/s.
    #[serde(default = "default_touchdown")]
    pub touchdown_speed_m_s: f64,
    /// The wrench acting on the body is what the four rotors can deliver:
    /// the ideal and lag truths are driven by the wrench of the allocation
    /// clipped to [0, T_max] (MODEL.md §1, "Mixing"). `false` lets them
    /// apply the command unsaturated (theory demos); the rotor-level truth
    /// always saturates and refuses `false`.
    #[serde(default = "default_saturate")]
    pub saturate: bool,
}

fn default_actuator() -> ActuatorConfig {
    ActuatorConfig::Rotor
}
fn default_gravity() -> f64 {
    9.8
}
fn default_air_density() -> f64 {
    1.225
}
fn default_dt() -> f64 {
    0.0005
}
fn default_touchdown() -> f64 {
    1.0
}
fn default_saturate() -> bool {
    true
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            actuator: default_actuator(),
            gravity_m_s2: default_gravity(),
            air_density_kg_m3: default_air_density(),
            physics_dt_s: default_dt(),
            touchdown_speed_m_s: default_touchdown(),
            saturate: default_saturate(),
        }
    }
}

impl Described for PlantConfig {
    const SETTINGS: &'static [Setting] = &[
        Setting::choice("actuator", "actuator truth model", ActuatorConfig::KINDS)
            .doc("the actuator model the plant flies; its parameters are described per kind"),
        Setting::real("gravity_m_s2", "gravity g", "m/s^2", 0.0, 30.0).doc("the seed uses 9.8"),
        Setting::real("air_density_kg_m3", "air density", "kg/m^3", 0.0, 10.0)
            .exclusive_min()
            .doc("rotor aerodynamics")
            .eq("(4.7)–(4.10)"),
        Setting::real("physics_dt_s", "physics step", "s", 1e-5, 0.01)
            .log()
            .doc("RK4 step"),
        Setting::real(
            "touchdown_speed_m_s",
            "crash above touch-down speed",
            "m/s",
            0.0,
            100.0,
        )
        .exclusive_min()
        .doc("touching the ground faster than this is a crash"),
        Setting::flag("saturate", "rotor limits on the truth").doc(
            "the thrust and torque acting on the body are what the four rotors can deliver \
             (the allocation clipped to [0, T_max]); off, the ideal and lag truths apply the \
             command unsaturated (theory demos); the rotor-level truth always saturates",
        ),
    ];

    /// The actuator is a tagged object, checked by its own kind's settings;
    /// the rotor-level truth's limits are physical, so it refuses
    /// `saturate: false`.
    fn check_relations(&self) -> FieldResult<()> {
        self.actuator.validate().map_err(|e| e.within("actuator"))?;
        if !self.saturate && self.actuator == ActuatorConfig::Rotor {
            return Err(FieldError::new(
                "saturate",
                false,
                "true with the rotor-level actuator (its rotor limits are physical); \
                 false only with the ideal, lti, ltv4 or ltv5 actuator",
            ));
        }
        Ok(())
    }
}

impl PlantConfig {
    pub fn validate(&self) -> FieldResult<()> {
        let mut value = crate::settings::serialised(self)?;
        // The actuator's kind is the choice; its parameters follow the kind.
        value["actuator"] = value["actuator"]["kind"].take();
        crate::settings::check_object(Self::SETTINGS, &value)?;
        self.check_relations()
    }
}

/// The truth plant: the body, the actuator model and the step function.
#[derive(Debug, Clone)]
pub struct Plant {
    pub body: RigidBody,
    actuator: Actuator,
    pub mixer: Mixer,
    /// Physics step, s (read-only: set through `PlantConfig::physics_dt_s`).
    pub dt: f64,
    /// dt/6, the RK4 weight.
    dt_over_6: f64,
}

impl Plant {
    /// The plant flying the nominal vehicle `v` (no model error).
    pub fn new(v: &Vehicle, cfg: &PlantConfig) -> FieldResult<Plant> {
        Plant::with_truth(v, cfg, &TruthConfig::default())
    }

    /// The plant flying the truth `truth` of nominal vehicle `v`: the body
    /// and the rotor-level actuator carry the model error, the mixer (the
    /// control side's allocator) stays nominal. Errors name the field
    /// inside `truth` (or `plant`).
    pub fn with_truth(v: &Vehicle, cfg: &PlantConfig, truth: &TruthConfig) -> FieldResult<Plant> {
        cfg.validate()?;
        truth.validate().map_err(|e| e.within("truth"))?;
        let mixer = Mixer {
            arm_m: v.moment_arm_m(),
            km_m: v.drag_torque_ratio_m,
            max_rotor_thrust_n: v.max_rotor_thrust_n(cfg.gravity_m_s2),
        };
        let mut actuator = Actuator::new(
            &cfg.actuator,
            v,
            cfg.gravity_m_s2,
            cfg.air_density_kg_m3,
            &mixer,
            cfg.saturate,
        )?;
        if let Actuator::Rotor(r) = &mut actuator {
            (r.apply_truth(truth, v, cfg.gravity_m_s2)).map_err(|e| e.within("truth"))?;
        }
        Ok(Plant {
            body: RigidBody::with_truth(v, cfg.gravity_m_s2, cfg.air_density_kg_m3, truth)
                .map_err(|e| e.within("truth"))?,
            actuator,
            mixer,
            dt: cfg.physics_dt_s,
            dt_over_6: cfg.physics_dt_s / 6.0,
        })
    }

    /// The rotor-level actuator model, when it is the truth.
    pub fn rotors(&self) -> Option<&Rotors> {
        self.actuator.rotors()
    }

    /// Whether the wrench acting on the body is limited to what the
    /// clipped rotor thrusts deliver ([`PlantConfig::saturate`]; always
    /// with the rotor-level truth).
    pub fn saturates(&self) -> bool {
        self.actuator.saturates()
    }

    /// Initial state: at rest at `pos`, level, actuators in equilibrium with
    /// hover thrust.
    pub fn hover_state(&mut self, pos: Vec3) -> PlantState {
        let mut x = [0.0; STATE_LEN];
        x[0..3].copy_from_slice(&pos);
        x[6] = 1.0;
        let mut s = PlantState(x);
        let rotor_thrust_n = self.body.mass_kg * self.body.gravity / 4.0;
        self.actuator.init_hover(&mut s, rotor_thrust_n);
        s
    }

    /// The wrench applied at state `s` (for the sensors and the telemetry).
    pub fn applied(&self, s: &PlantState, u: &ActuatorInput) -> AppliedWrench {
        self.actuator.applied(&s.0, u, &self.mixer)
    }

    /// One RK4 step of `dt` with the input held; renormalises the quaternion
    /// and lets the actuator model finish the step (rotor limits and loads).
    #[inline]
    pub fn step(&mut self, s: &mut PlantState, u: &ActuatorInput) {
        let (b, h, h6) = (&self.body, self.dt, self.dt_over_6);
        for_model!(&mut self.actuator, a => rk4::step(b, a, h, h6, s, u));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{dot, hadamard, norm};
    use crate::vehicle::builtin;

    fn plant(act: ActuatorConfig) -> Plant {
        let v = builtin("crazyflie2").unwrap();
        Plant::new(
            &v,
            &PlantConfig {
                actuator: act,
                ..Default::default()
            },
        )
        .unwrap()
    }

    #[test]
    fn torque_free_body_conserves_momentum_and_energy() {
        let mut p = plant(ActuatorConfig::Ideal);
        p.body.gravity = 0.0;
        let mut s = p.hover_state([0.0, 0.0, 0.0]);
        // Spin mostly about the intermediate axis region: a tumbling, non-trivial motion.
        s.0[10..13].copy_from_slice(&[3.0, 20.0, -7.0]);
        let j = p.body.inertia;
        let energy =
            |s: &PlantState| 0.5 * dot(s.omega_body_rad_s(), hadamard(j, s.omega_body_rad_s()));
        let momentum = |s: &PlantState| {
            s.q_world_from_body()
                .rotate(hadamard(j, s.omega_body_rad_s()))
        };
        let (e0, h0) = (energy(&s), momentum(&s));
        let u = ActuatorInput::default();
        for _ in 0..20_000 {
            p.step(&mut s, &u);
            assert!((s.q_world_from_body().norm() - 1.0).abs() < 1e-14);
        }
        let (e1, h1) = (energy(&s), momentum(&s));
        assert!((e1 - e0).abs() < 1e-9 * e0, "energy {e0} -> {e1}");
        let dh = norm(crate::math::sub(h1, h0));
        assert!(dh < 1e-9 * norm(h0), "momentum drift {dh}");
    }

    #[test]
    fn state_finiteness_sees_every_component() {
        let mut p = plant(ActuatorConfig::Rotor);
        let s = p.hover_state([1.0, -2.0, 3.0]);
        assert!(s.is_finite());
        for i in 0..STATE_LEN {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut t = s;
                t.0[i] = bad;
                assert!(!t.is_finite(), "component {i} = {bad}");
            }
        }
    }

    #[test]
    fn free_fall_is_a_parabola() {
        let mut p = plant(ActuatorConfig::Ideal);
        let mut s = p.hover_state([0.0, 0.0, 10.0]);
        s.0[3] = 1.5;
        s.0[5] = 2.0;
        let u = ActuatorInput::default();
        let n = 2000;
        for _ in 0..n {
            p.step(&mut s, &u);
        }
        let t = n as f64 * p.dt;
        let z = 10.0 + 2.0 * t - 0.5 * 9.8 * t * t;
        assert!((s.pos_world_m()[2] - z).abs() < 1e-10);
        assert!((s.pos_world_m()[0] - 1.5 * t).abs() < 1e-10);
    }

    #[test]
    fn rotor_model_balances_hover() {
        let mut p = plant(ActuatorConfig::Rotor);
        let mut s = p.hover_state([0.0, 0.0, 1.0]);
        let w = s.rotor_speed_rad_s()[0];
        let u = ActuatorInput {
            rotor_speed_cmd_rad_s: [w; 4],
            ..Default::default()
        };
        let applied = p.applied(&s, &u);
        let weight = p.body.mass_kg * p.body.gravity;
        assert!(
            (applied.thrust_n - weight).abs() < 1e-9 * weight,
            "{} vs {weight}",
            applied.thrust_n
        );
        for _ in 0..2000 {
            p.step(&mut s, &u);
        }
        // One second later it is still hovering (within numerical drift).
        assert!(
            (s.pos_world_m()[2] - 1.0).abs() < 1e-6,
            "{:?}",
            s.pos_world_m()
        );
        assert!(norm(s.omega_body_rad_s()) < 1e-9);
    }
}
