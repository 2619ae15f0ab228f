//! The truth plant: the rigid body (2.1)–(2.3) plus the selected actuator
//! model (MODEL.md §1), integrated by fixed-step RK4 with quaternion
//! renormalisation after every step. Controllers never see this module's
//! state or parameters; they see [`crate::sensors`] outputs only.

use serde::{Deserialize, Serialize};

use crate::error::{FieldError, FieldResult};
use crate::math::{Quat, Vec3, cross, hadamard};
use crate::mixer::{Mixer, YAW_SIGN};
use crate::rotor::{MotorModel, RotorAero, hub_climb_velocities};
use crate::settings::{Choice, Described, Setting};
use crate::vehicle::Vehicle;
use wide::f64x4;

/// Which actuator model is the truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ActuatorConfig {
    /// τ = commanded torque, f = commanded thrust.
    Ideal,
    /// LTI lag (4.15): τ̇ = −A τ + B u per axis (1/s).
    Lti {
        #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
        a_per_s: Vec3,
        #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3], min_items = 3, max_items = 3))]
        b_per_s: Vec3,
    },
    /// LTV Chapter-4 form (4.4)–(4.6): a_i = θ_i1 + θ_i2 ω_di + θ_i3 ω̇_di,
    /// b_i = θ_i4 + θ_i5 ω_di + θ_i6 ω̇_di, clipped below at a_min, b_min.
    Ltv4 {
        theta: [[f64; 6]; 3],
        a_min_per_s: f64,
        b_min_per_s: f64,
    },
    /// LTV Chapter-5 form (5.4)–(5.7): per axis a = θ1 + θ2 ψ1(ω_a) + θ3 ψ2(ω̇_a),
    /// b = θ4 + θ5 ψ1(ω_a) + θ6 ψ2(ω̇_a), ψ_k(x) = x/√(1 + ε_k² x²),
    /// ω_a = ωᵀ a_f, ω̇_a = ω̇ᵀ a_f (true values), clipped below at a_min, b_min.
    Ltv5 {
        theta: [f64; 6],
        eps1: f64,
        eps2: f64,
        a_min_per_s: f64,
        b_min_per_s: f64,
    },
    /// Four rotors with inflow-dependent aerodynamics and motor dynamics
    /// ([`crate::rotor`]). The default truth.
    Rotor,
}

impl ActuatorConfig {
    /// Short name used by the CLI (`ideal|lti|ltv4|ltv5|rotor`).
    pub fn short_name(&self) -> &'static str {
        match self {
            ActuatorConfig::Ideal => "ideal",
            ActuatorConfig::Lti { .. } => "lti",
            ActuatorConfig::Ltv4 { .. } => "ltv4",
            ActuatorConfig::Ltv5 { .. } => "ltv5",
            ActuatorConfig::Rotor => "rotor",
        }
    }

    /// The model with this short name and default parameters for `v`.
    pub fn default_named(name: &str, v: &Vehicle) -> FieldResult<ActuatorConfig> {
        let a = 1.0 / v.motor_time_constant_s;
        Ok(match name {
            "ideal" => ActuatorConfig::Ideal,
            "lti" => ActuatorConfig::Lti {
                a_per_s: [a; 3],
                b_per_s: [a; 3],
            },
            // Defaults: the lag slows with flipping speed and the gain drops
            // (rotor thrust coefficients fall with the inflow), Chapter 4.1.3.
            "ltv4" => ActuatorConfig::Ltv4 {
                theta: [
                    [a, -0.25, -2e-4, a, -0.4, 0.0],
                    [a, -0.25, -2e-4, a, -0.4, 0.0],
                    [a, 0.0, 0.0, a, 0.0, 0.0],
                ],
                a_min_per_s: 0.3 * a,
                b_min_per_s: 0.3 * a,
            },
            "ltv5" => ActuatorConfig::Ltv5 {
                theta: [a, -0.8, -0.002, a, -1.2, 0.0],
                eps1: 0.05,
                eps2: 0.002,
                a_min_per_s: 0.3 * a,
                b_min_per_s: 0.3 * a,
            },
            "rotor" => ActuatorConfig::Rotor,
            other => {
                return Err(FieldError::new(
                    "plant.actuator.kind",
                    format!("{other:?}"),
                    "one of ideal, lti, ltv4, ltv5, rotor",
                ));
            }
        })
    }

    /// Every actuator kind, as the `kind` of the JSON.
    pub const KINDS: &'static [Choice] = &[
        Choice {
            value: "ideal",
            label: "ideal",
            doc: "τ and f as commanded",
        },
        Choice {
            value: "lti",
            label: "LTI lag",
            doc: "τ̇ = −A τ + B u per axis (4.15)",
        },
        Choice {
            value: "ltv4",
            label: "LTV (Chapter 4)",
            doc: "a, b linear in ω_d, ω̇_d (4.4)–(4.6)",
        },
        Choice {
            value: "ltv5",
            label: "LTV (Chapter 5)",
            doc: "a, b through ψ1(ω_a), ψ2(ω̇_a) (5.4)–(5.7)",
        },
        Choice {
            value: "rotor",
            label: "rotor level",
            doc: "four rotors with inflow-dependent aerodynamics and motor dynamics (the default)",
        },
    ];

    /// The settings of the actuator kind `kind` (without `kind` itself).
    pub fn settings_of(kind: &str) -> Option<&'static [Setting]> {
        const RATE: Setting = Setting::axes("a_per_s", "A", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log();
        const A_MIN: Setting = Setting::real("a_min_per_s", "a_min", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("a(t) is clipped below at a_min");
        const B_MIN: Setting = Setting::real("b_min_per_s", "b_min", "1/s", 0.0, 1e4)
            .exclusive_min()
            .log()
            .doc("b(t) is clipped below at b_min");
        const LTI: &[Setting] = &[
            RATE.doc("lag per axis").eq("(4.15)"),
            Setting {
                name: "b_per_s",
                label: "B",
                ..RATE
            }
            .doc("input gain per axis")
            .eq("(4.15)"),
        ];
        const LTV4: &[Setting] = &[
            Setting::array("theta", "θ (rows b1, b2, b3)", "", &[3, 6], -1e4, 1e4)
                .doc("per axis [θ1 … θ6]: a = θ1 + θ2 ω_d + θ3 ω̇_d, b = θ4 + θ5 ω_d + θ6 ω̇_d")
                .eq("(4.4)–(4.6)"),
            A_MIN,
            B_MIN,
        ];
        const LTV5: &[Setting] = &[
            Setting::array("theta", "θ", "", &[6], -1e4, 1e4)
                .doc("a = θ1 + θ2 ψ1 + θ3 ψ2, b = θ4 + θ5 ψ1 + θ6 ψ2")
                .eq("(5.4)–(5.5)"),
            Setting::real("eps1", "ε1", "s/rad", 0.0, 100.0)
                .exclusive_min()
                .log()
                .eq("(5.6)"),
            Setting::real("eps2", "ε2", "s^2/rad", 0.0, 100.0)
                .exclusive_min()
                .log()
                .eq("(5.7)"),
            A_MIN,
            B_MIN,
        ];
        Some(match kind {
            "ideal" | "rotor" => &[],
            "lti" => LTI,
            "ltv4" => LTV4,
            "ltv5" => LTV5,
            _ => return None,
        })
    }

    fn validate(&self) -> FieldResult<()> {
        let value = serde_json::to_value(self)
            .map_err(|e| FieldError::new("(document)", "(not serialisable)", e.to_string()))?;
        let settings = Self::settings_of(self.short_name()).unwrap_or(&[]);
        crate::settings::check_object(settings, &value)
    }
}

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

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            actuator: default_actuator(),
            gravity_m_s2: default_gravity(),
            air_density_kg_m3: default_air_density(),
            physics_dt_s: default_dt(),
            touchdown_speed_m_s: default_touchdown(),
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
    ];

    /// The actuator is a tagged object, checked by its own kind's settings.
    fn check_relations(&self) -> FieldResult<()> {
        self.actuator.validate().map_err(|e| e.within("actuator"))
    }
}

impl PlantConfig {
    pub fn validate(&self) -> FieldResult<()> {
        let mut value = serde_json::to_value(self)
            .map_err(|e| FieldError::new("(document)", "(not serialisable)", e.to_string()))?;
        // The actuator's kind is the choice; its parameters follow the kind.
        value["actuator"] = value["actuator"]["kind"].take();
        crate::settings::check_object(Self::SETTINGS, &value)?;
        self.check_relations()
    }
}

/// Length of the flat state vector.
pub const STATE_LEN: usize = 17;
/// Index of the first actuator state (τ for lag models, Ω for rotors).
const ACT: usize = 13;

/// Rigid body plus actuator state. Flat inside the integrator, named here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState(pub [f64; STATE_LEN]);

impl PlantState {
    pub fn pos_world_m(&self) -> Vec3 {
        [self.0[0], self.0[1], self.0[2]]
    }
    pub fn vel_world_m_s(&self) -> Vec3 {
        [self.0[3], self.0[4], self.0[5]]
    }
    pub fn q_world_from_body(&self) -> Quat {
        Quat([self.0[6], self.0[7], self.0[8], self.0[9]])
    }
    pub fn omega_body_rad_s(&self) -> Vec3 {
        [self.0[10], self.0[11], self.0[12]]
    }
    /// Rotor speeds (rotor model), rad/s.
    pub fn rotor_speed_rad_s(&self) -> [f64; 4] {
        [self.0[13], self.0[14], self.0[15], self.0[16]]
    }
    /// Lagged torque (LTI/LTV models), N·m.
    pub fn lag_torque_nm(&self) -> Vec3 {
        [self.0[13], self.0[14], self.0[15]]
    }
    pub fn is_finite(&self) -> bool {
        // A NaN or ±∞ anywhere makes the sum non-finite; finite states of
        // this model are many orders of magnitude below f64::MAX / 17.
        // Summed as a tree (five adds deep, not sixteen): the check waits on
        // the step's last results, and a long chain of adds after them holds
        // up the next step's work in the reorder buffer.
        let x = &self.0;
        let v = |i: usize| f64x4::new([x[i], x[i + 1], x[i + 2], x[i + 3]]);
        let [a, b, c, d] = ((v(0) + v(4)) + (v(8) + v(12))).to_array();
        (((a + b) + (c + d)) + x[16]).is_finite()
    }
}

/// What the plant receives from the control side for one physics step.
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

/// Forces and torques acting on the body at one state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AppliedWrench {
    pub thrust_n: f64,
    pub torque_nm: Vec3,
    pub rotor_thrust_n: [f64; 4],
}

/// Motor constants of (4.12) laid out for the inner loop ([`MotorModel`]).
#[derive(Debug, Clone, Copy, Default)]
struct MotorFast {
    damping: f64,
    hover_torque_per_omega2: f64,
    rotor_inertia: f64,
    inv_rotor_inertia: f64,
}

/// The speed commands of one step and the hover drive torque they call for,
/// Q_h(Ω_c) = k_m k_f Ω_c² (4.12), one lane per rotor.
#[derive(Debug, Clone, Copy, Default)]
struct RotorCmd {
    omega: f64x4,
    hold_torque: f64x4,
}

impl RotorCmd {
    #[inline(always)]
    fn new(m: &MotorFast, u: &ActuatorInput) -> RotorCmd {
        let omega = f64x4::new(u.rotor_speed_cmd_rad_s);
        RotorCmd {
            omega,
            hold_torque: f64x4::splat(m.hover_torque_per_omega2) * omega * omega,
        }
    }
}

/// The truth plant: parameters and the step function.
#[derive(Debug, Clone)]
pub struct Plant {
    pub mass_kg: f64,
    inv_mass: f64,
    pub inertia: Vec3,
    inertia_inv: Vec3,
    pub gravity: f64,
    pub actuator: ActuatorConfig,
    pub mixer: Mixer,
    aero: RotorAero,
    motor: Option<MotorModel>,
    motor_fast: MotorFast,
    hubs: [Vec3; 4],
    /// Per-rotor T/Ω² and Q/Ω² held over the current step (rotor model),
    /// one lane per rotor.
    thrust_coef: f64x4,
    torque_coef: f64x4,
    lambda_i: [f64; 4],
    steps_since_loads: u32,
    /// Physics step, s (read-only: set through `PlantConfig::physics_dt_s`).
    pub dt: f64,
    /// dt/6, the RK4 weight.
    dt_over_6: f64,
}

/// Physics steps between two evaluations of the rotor aerodynamics.
const LOAD_EVERY: u32 = 2;

impl Plant {
    /// Classic RK4 of `f` over one step with the input held, accumulating
    /// k1 + 2k2 + 2k3 + k4 as it goes.
    /// `ROTOR` picks the rotor-level derivative with the actuator dispatch
    /// hoisted out of the stages (direct calls, so both inline).
    #[inline(always)]
    fn rk4<const ROTOR: bool>(&self, x: &[f64; STATE_LEN], u: &ActuatorInput) -> [f64; STATE_LEN] {
        // The rotor commands' part of the drive torque is the same in all four stages.
        let cmd = if ROTOR {
            RotorCmd::new(&self.motor_fast, u)
        } else {
            RotorCmd::default()
        };
        let f = |p: &Plant, x: &[f64; STATE_LEN], u: &ActuatorInput, d: &mut [f64; STATE_LEN]| {
            if ROTOR {
                p.derivative_rotor(x, &cmd, d)
            } else {
                p.derivative(x, u, d)
            }
        };
        let h = self.dt;
        let mut k = [0.0; STATE_LEN];
        let mut acc = [0.0; STATE_LEN];
        let mut stage = [0.0; STATE_LEN];
        f(self, x, u, &mut k);
        for i in 0..STATE_LEN {
            acc[i] = k[i];
            stage[i] = x[i] + 0.5 * h * k[i];
        }
        f(self, &stage, u, &mut k);
        for i in 0..STATE_LEN {
            acc[i] += 2.0 * k[i];
            stage[i] = x[i] + 0.5 * h * k[i];
        }
        f(self, &stage, u, &mut k);
        for i in 0..STATE_LEN {
            acc[i] += 2.0 * k[i];
            stage[i] = x[i] + h * k[i];
        }
        f(self, &stage, u, &mut k);
        let h6 = self.dt_over_6;
        let mut out = [0.0; STATE_LEN];
        for i in 0..STATE_LEN {
            out[i] = x[i] + h6 * (acc[i] + k[i]);
        }
        out
    }

    pub fn new(v: &Vehicle, cfg: &PlantConfig) -> FieldResult<Plant> {
        cfg.validate()?;
        let mixer = Mixer {
            arm_m: v.moment_arm_m(),
            km_m: v.drag_torque_ratio_m,
            max_rotor_thrust_n: v.max_rotor_thrust_n(cfg.gravity_m_s2),
        };
        let motor = MotorModel::new(v, cfg.gravity_m_s2);
        if matches!(cfg.actuator, ActuatorConfig::Rotor) && motor.is_none() {
            return Err(FieldError::new(
                "vehicle.rotor_inertia.value",
                v.rotor_inertia_kg_m2,
                "large enough that the motor's damping is positive: rotor_inertia/motor_time_constant > 2*Q_hover/Omega_hover",
            ));
        }
        Ok(Plant {
            mass_kg: v.mass_kg,
            inv_mass: 1.0 / v.mass_kg,
            inertia: v.inertia_kg_m2,
            inertia_inv: v.inertia_kg_m2.map(|j| 1.0 / j),
            gravity: cfg.gravity_m_s2,
            actuator: cfg.actuator.clone(),
            hubs: mixer.hub_positions(),
            mixer,
            aero: RotorAero::new(v, cfg.air_density_kg_m3),
            motor_fast: motor.map_or(MotorFast::default(), |m| MotorFast {
                damping: m.damping,
                hover_torque_per_omega2: m.hover_torque_per_omega2,
                rotor_inertia: m.rotor_inertia_kg_m2,
                inv_rotor_inertia: 1.0 / m.rotor_inertia_kg_m2,
            }),
            motor,
            thrust_coef: f64x4::splat(0.0),
            torque_coef: f64x4::splat(0.0),
            lambda_i: [0.0; 4],
            steps_since_loads: 0,
            dt: cfg.physics_dt_s,
            dt_over_6: cfg.physics_dt_s / 6.0,
        })
    }

    /// Rotor speed that gives thrust `t` in hover, rad/s.
    pub fn hover_speed_for_thrust(&self, t: f64) -> f64 {
        let kf = self.aero.rho_a_r2 * self.aero.ct_hover;
        (t.max(0.0) / kf).sqrt()
    }

    /// The maximum rotor speed, rad/s (rotor model).
    pub fn max_rotor_speed(&self) -> f64 {
        self.motor.map_or(f64::INFINITY, |m| m.max_speed_rad_s)
    }

    /// Initial state: at rest at `pos`, level, actuators in equilibrium with
    /// hover thrust.
    pub fn hover_state(&mut self, pos: Vec3) -> PlantState {
        let mut x = [0.0; STATE_LEN];
        x[0..3].copy_from_slice(&pos);
        x[6] = 1.0;
        if matches!(self.actuator, ActuatorConfig::Rotor) {
            let w = self.hover_speed_for_thrust(self.mass_kg * self.gravity / 4.0);
            x[ACT..ACT + 4].copy_from_slice(&[w; 4]);
        }
        let s = PlantState(x);
        self.update_loads(&s);
        s
    }

    /// Recomputes the inflow-dependent rotor coefficients at the step's start.
    pub fn update_loads(&mut self, s: &PlantState) {
        if matches!(self.actuator, ActuatorConfig::Rotor) {
            self.refresh_rotor_loads(s);
        }
    }

    /// [`Plant::update_loads`] for the rotor model, inlined into its step:
    /// the next step waits on the result, and a call boundary makes the state
    /// round-trip through memory.
    #[inline(always)]
    fn refresh_rotor_loads(&mut self, s: &PlantState) {
        let q = s.q_world_from_body();
        let vb = q.rotate_inv(s.vel_world_m_s());
        let vc = hub_climb_velocities(vb, s.omega_body_rad_s(), &self.hubs);
        let l = self.aero.loads4(s.rotor_speed_rad_s(), vc, self.lambda_i);
        self.lambda_i = l.lambda_i;
        self.thrust_coef = f64x4::new(l.thrust_per_omega2);
        self.torque_coef = f64x4::new(l.torque_per_omega2);
    }

    /// Wrench on the body and the rotor accelerations at state `x`.
    #[inline(always)]
    fn wrench(
        &self,
        x: &[f64; STATE_LEN],
        u: &ActuatorInput,
        omega_dot_hint: Vec3,
    ) -> (AppliedWrench, [f64; 4]) {
        match &self.actuator {
            ActuatorConfig::Ideal => (
                AppliedWrench {
                    thrust_n: u.thrust_n,
                    torque_nm: u.torque_nm,
                    ..Default::default()
                },
                [0.0; 4],
            ),
            ActuatorConfig::Lti { .. }
            | ActuatorConfig::Ltv4 { .. }
            | ActuatorConfig::Ltv5 { .. } => {
                let _ = omega_dot_hint;
                (
                    AppliedWrench {
                        thrust_n: u.thrust_n,
                        torque_nm: [x[ACT], x[ACT + 1], x[ACT + 2]],
                        ..Default::default()
                    },
                    [0.0; 4],
                )
            }
            ActuatorConfig::Rotor => self.rotor_wrench(x, &RotorCmd::new(&self.motor_fast, u)),
        }
    }

    /// The rotor-level wrench and rotor accelerations at state `x`, one lane
    /// per rotor: T_i = (T/Ω²)_i Ω_i², Q_i = (Q/Ω²)_i Ω_i², the motor (4.12)
    /// J_r Ω̇_i = τ_M,i − Q_i with the drive τ_M = max(0, B_eff (Ω_c − Ω) + Q_h(Ω_c))
    /// (see [`crate::rotor`]), and the reactions on the body.
    #[inline(always)]
    fn rotor_wrench(&self, x: &[f64; STATE_LEN], cmd: &RotorCmd) -> (AppliedWrench, [f64; 4]) {
        let k = f64x4::splat;
        let m = &self.motor_fast;
        // Ω ≥ 0 is enforced after every step; stages stay within O(h) of it.
        let w = f64x4::new([x[ACT], x[ACT + 1], x[ACT + 2], x[ACT + 3]]);
        let w2 = w * w;
        let t = self.thrust_coef * w2;
        let q = self.torque_coef * w2;
        // The drive cannot brake: max(0, ·) (x > 0 ? x : 0, one maxpd).
        let drive = (k(m.damping) * (cmd.omega - w) + cmd.hold_torque).fast_max(k(0.0));
        let wdot = (drive - q) * k(m.inv_rotor_inertia);
        // Reaction of rotor i on the body about b3, (4.12).
        let reaction = (f64x4::new(YAW_SIGN) * (q + k(m.rotor_inertia) * wdot)).to_array();
        let mut yaw = 0.0;
        for r in reaction {
            yaw += r;
        }
        let t = t.to_array();
        // X layout (crate::mixer): τ1 = d(−T1 − T2 + T3 + T4), τ2 = d(−T1 + T2 + T3 − T4).
        let d = self.mixer.arm_m;
        let tau = [
            d * (-t[0] - t[1] + t[2] + t[3]),
            d * (-t[0] + t[1] + t[2] - t[3]),
            yaw,
        ];
        (
            AppliedWrench {
                thrust_n: t[0] + t[1] + t[2] + t[3],
                torque_nm: tau,
                rotor_thrust_n: t,
            },
            wdot.to_array(),
        )
    }

    /// The wrench applied at state `s` (for telemetry).
    pub fn applied(&self, s: &PlantState, u: &ActuatorInput) -> AppliedWrench {
        let (mut w, _) = self.wrench(&s.0, u, [0.0; 3]);
        if !matches!(self.actuator, ActuatorConfig::Rotor) {
            w.rotor_thrust_n = self.mixer.unclipped(w.thrust_n, w.torque_nm);
        }
        w
    }

    /// Rigid-body part of ẋ, (2.1)–(2.3), for thrust `thrust_n` (N) and body
    /// torque `torque_nm` (N·m); returns ω̇ (rad/s²).
    #[inline(always)]
    fn rigid_body_derivative(
        &self,
        x: &[f64; STATE_LEN],
        thrust_n: f64,
        torque_nm: Vec3,
        d: &mut [f64; STATE_LEN],
    ) -> Vec3 {
        let q = Quat([x[6], x[7], x[8], x[9]]);
        let w = [x[10], x[11], x[12]];
        // (2.1) m r̈ = −m g n3 + f b3
        let b3 = q.b3_world();
        let acc = thrust_n * self.inv_mass;
        d[0] = x[3];
        d[1] = x[4];
        d[2] = x[5];
        d[3] = acc * b3[0];
        d[4] = acc * b3[1];
        d[5] = acc * b3[2] - self.gravity;
        // (2.2)
        let qd = q.derivative(w);
        d[6..10].copy_from_slice(&qd);
        // (2.3) J ω̇ = −ω × Jω + τ
        let jw = hadamard(self.inertia, w);
        let c = cross(w, jw);
        let wdot = [
            (torque_nm[0] - c[0]) * self.inertia_inv[0],
            (torque_nm[1] - c[1]) * self.inertia_inv[1],
            (torque_nm[2] - c[2]) * self.inertia_inv[2],
        ];
        d[10..13].copy_from_slice(&wdot);
        wdot
    }

    /// ẋ for the rotor-level model: the body (2.1)–(2.3) driven by the four
    /// rotors, and the motor dynamics (4.12). The same arithmetic as
    /// [`Plant::derivative`] with the actuator dispatch hoisted out of RK4.
    #[inline(always)]
    fn derivative_rotor(&self, x: &[f64; STATE_LEN], cmd: &RotorCmd, d: &mut [f64; STATE_LEN]) {
        let (wr, rotor_dot) = self.rotor_wrench(x, cmd);
        self.rigid_body_derivative(x, wr.thrust_n, wr.torque_nm, d);
        d[ACT..ACT + 4].copy_from_slice(&rotor_dot);
    }

    /// ẋ of the full state (2.1)–(2.3) plus the actuator model.
    #[inline(always)]
    fn derivative(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, d: &mut [f64; STATE_LEN]) {
        let w = [x[10], x[11], x[12]];
        let (wr, rotor_dot) = self.wrench(x, u, [0.0; 3]);
        let wdot = self.rigid_body_derivative(x, wr.thrust_n, wr.torque_nm, d);
        match &self.actuator {
            ActuatorConfig::Ideal => {}
            ActuatorConfig::Lti { a_per_s, b_per_s } => {
                for i in 0..3 {
                    d[ACT + i] = -a_per_s[i] * x[ACT + i] + b_per_s[i] * u.torque_nm[i];
                }
            }
            ActuatorConfig::Ltv4 {
                theta,
                a_min_per_s,
                b_min_per_s,
            } => {
                for i in 0..3 {
                    let t = &theta[i];
                    let a =
                        (t[0] + t[1] * u.omega_d[i] + t[2] * u.omega_d_dot[i]).max(*a_min_per_s);
                    let b =
                        (t[3] + t[4] * u.omega_d[i] + t[5] * u.omega_d_dot[i]).max(*b_min_per_s);
                    d[ACT + i] = -a * x[ACT + i] + b * u.torque_nm[i];
                }
            }
            ActuatorConfig::Ltv5 {
                theta,
                eps1,
                eps2,
                a_min_per_s,
                b_min_per_s,
            } => {
                let wa = crate::math::dot(w, u.axis);
                let wda = crate::math::dot(wdot, u.axis);
                let p1 = wa / (1.0 + eps1 * eps1 * wa * wa).sqrt();
                let p2 = wda / (1.0 + eps2 * eps2 * wda * wda).sqrt();
                let a = (theta[0] + theta[1] * p1 + theta[2] * p2).max(*a_min_per_s);
                let b = (theta[3] + theta[4] * p1 + theta[5] * p2).max(*b_min_per_s);
                for i in 0..3 {
                    d[ACT + i] = -a * x[ACT + i] + b * u.torque_nm[i];
                }
            }
            ActuatorConfig::Rotor => {
                d[ACT..ACT + 4].copy_from_slice(&rotor_dot);
            }
        }
    }

    /// One RK4 step of `dt` with the input held; renormalises the quaternion
    /// and refreshes the rotor loads for the next step.
    #[inline]
    pub fn step(&mut self, s: &mut PlantState, u: &ActuatorInput) {
        // One function per path: sharing one body (and its register
        // allocation) made the lighter models pay for the rotor model's code.
        if matches!(self.actuator, ActuatorConfig::Rotor) {
            self.step_rotor(s, u);
        } else {
            self.step_lumped(s, u);
        }
    }

    #[inline(never)]
    fn step_rotor(&mut self, s: &mut PlantState, u: &ActuatorInput) {
        let mut out = self.rk4::<true>(&s.0, u);
        let q = Quat([out[6], out[7], out[8], out[9]]).normalized();
        out[6..10].copy_from_slice(&q.0);
        let wmax = self.max_rotor_speed() * 1.05;
        for w in &mut out[ACT..ACT + 4] {
            // clamp(0, wmax), NaN kept out of the comparison chain.
            *w = if *w > 0.0 { w.min(wmax) } else { 0.0 };
        }
        s.0 = out;
        // Inflow-dependent coefficients: refreshed every LOAD_EVERY steps
        // (1 ms at the default step), held in between.
        self.steps_since_loads += 1;
        if self.steps_since_loads >= LOAD_EVERY {
            self.steps_since_loads = 0;
            self.refresh_rotor_loads(s);
        }
    }

    /// The ideal and lag models (no inflow-dependent loads to refresh).
    #[inline(never)]
    fn step_lumped(&mut self, s: &mut PlantState, u: &ActuatorInput) {
        let mut out = self.rk4::<false>(&s.0, u);
        let q = Quat([out[6], out[7], out[8], out[9]]).normalized();
        out[6..10].copy_from_slice(&q.0);
        s.0 = out;
        self.steps_since_loads += 1;
        if self.steps_since_loads >= LOAD_EVERY {
            self.steps_since_loads = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{dot, norm};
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
        p.gravity = 0.0;
        let mut s = p.hover_state([0.0, 0.0, 0.0]);
        // Spin mostly about the intermediate axis region: a tumbling, non-trivial motion.
        s.0[10..13].copy_from_slice(&[3.0, 20.0, -7.0]);
        let j = p.inertia;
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
        let weight = p.mass_kg * p.gravity;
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
