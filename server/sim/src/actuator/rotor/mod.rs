//! The rotor-level truth (MODEL.md §1, Chapter 4.1.3): four rotors in X
//! configuration whose thrust T_i = (T/Ω²)_i Ω_i² and drag moment
//! Q_i = (Q/Ω²)_i Ω_i² (4.13) follow each rotor's own inflow ([`RotorAero`]),
//! driven by motors with their own dynamics (4.12) ([`MotorModel`]). Its
//! states are the four rotor speeds Ω.
//!
//! The coefficients T/Ω² and Q/Ω² are recomputed every [`LOAD_EVERY`] physics
//! steps and held in between; Ω itself is integrated by RK4 at every step.
//!
//! Model error ([`TruthConfig`], [`Rotors::apply_truth`]): per-rotor k_f and
//! motor time constant, battery sag (the effective speed command scales
//! with the voltage ratio 1 − s (ΣT − W)/(T_max − W), counted from the hover
//! draw W at which the nominal drive holds its command (`motor.rs`), held
//! with the coefficients), rotor
//! drag (the H-force −k_h Ω_i v_edge,i at each hub, edgewise velocity held
//! with the coefficients), the edgewise inflow of (4.7)–(4.10) and the
//! rotors' gyroscopic torque −ω × (J_r Σ σ_i Ω_i b3) with σ_i = −s_i the
//! spin direction about b3. The allocator's speed commands stay nominal.

mod aero;
mod motor;

pub use aero::{RotorAero, RotorLoad, RotorLoads4, hub_climb_velocities, induced_ratio_descent};
pub use motor::MotorModel;

use super::{ActuatorInput, ActuatorModel, AppliedWrench};
use crate::error::{FieldError, FieldResult};
use crate::math::Vec3;
use crate::plant::{ACT, PlantState, RigidBody, STATE_LEN, TruthConfig};
use crate::vehicle::{Mixer, Vehicle, YAW_SIGN};
use wide::f64x4;

/// Physics steps between two evaluations of the rotor aerodynamics.
pub const LOAD_EVERY: u32 = 2;

/// Motor constants of (4.12) laid out for the inner loop ([`MotorModel`]).
#[derive(Debug, Clone, Copy, Default)]
struct MotorFast {
    /// B_eff per motor (one lane per rotor).
    damping: f64x4,
    hover_torque_per_omega2: f64,
    rotor_inertia: f64,
    inv_rotor_inertia: f64,
}

/// The speed commands of one step and the hover drive torque they call for,
/// Q_h(Ω_c) = k_m k_f Ω_c² (4.12), one lane per rotor.
#[derive(Debug, Clone, Copy, Default)]
pub struct RotorCmd {
    omega: f64x4,
    hold_torque: f64x4,
}

impl RotorCmd {
    /// `volt_ratio` scales the commands (battery sag; exactly 1 without).
    #[inline(always)]
    fn new(m: &MotorFast, u: &ActuatorInput, volt_ratio: f64) -> RotorCmd {
        let omega = f64x4::new(u.rotor_speed_cmd_rad_s) * f64x4::splat(volt_ratio);
        RotorCmd {
            omega,
            hold_torque: f64x4::splat(m.hover_torque_per_omega2) * omega * omega,
        }
    }
}

/// The four rotors: aerodynamic and motor constants, and the inflow-dependent
/// coefficients held over the current step.
#[derive(Debug, Clone)]
pub struct Rotors {
    aero: RotorAero,
    motor: MotorModel,
    motor_fast: MotorFast,
    hubs: [Vec3; 4],
    /// The hubs' b1 and b2 coordinates, one lane per rotor, m.
    hub_x: f64x4,
    hub_y: f64x4,
    /// Moment arm d of the X layout, m.
    arm_m: f64,
    /// Per-rotor T/Ω² and Q/Ω² held over the current step, one lane per rotor.
    thrust_coef: f64x4,
    torque_coef: f64x4,
    lambda_i: [f64; 4],
    steps_since_loads: u32,
    /// Model error of the rotor truth (none by default).
    truth: RotorTruth,
}

/// The rotor truth's model error and what it holds between load samples.
#[derive(Debug, Clone)]
struct RotorTruth {
    /// Per-rotor k_f scale (thrust and drag moment).
    kf_scale: f64x4,
    /// Battery sag from the hover draw to full collective thrust (fraction of the voltage).
    sag: f64,
    /// Nominal weight W, N: the draw at which the drive holds its command.
    hover_thrust_n: f64,
    /// Nominal maximum collective thrust, N.
    max_thrust_n: f64,
    /// Voltage ratio held over the current step (1 without sag).
    volt_ratio: f64,
    /// Rotor drag k_h, kg/rad.
    drag_kg_per_rad: f64,
    /// Edgewise hub velocity along b1 and along b2 held over the current
    /// step, one lane per rotor, m/s.
    edge_x: f64x4,
    edge_y: f64x4,
    edgewise: bool,
    gyroscopic: bool,
}

impl Default for RotorTruth {
    fn default() -> Self {
        RotorTruth {
            kf_scale: f64x4::splat(1.0),
            sag: 0.0,
            hover_thrust_n: 0.0,
            max_thrust_n: 1.0,
            volt_ratio: 1.0,
            drag_kg_per_rad: 0.0,
            edge_x: f64x4::splat(0.0),
            edge_y: f64x4::splat(0.0),
            edgewise: false,
            gyroscopic: false,
        }
    }
}

impl RotorTruth {
    /// Whether the body sees forces or torques beyond the seed's rotor model.
    #[inline(always)]
    fn acts_on_body(&self) -> bool {
        self.gyroscopic || self.drag_kg_per_rad != 0.0
    }
}

impl Rotors {
    /// The rotors of `v`; an error when the rotor inertia is too small for
    /// the motor's time constant (no positive damping).
    pub fn new(
        v: &Vehicle,
        gravity_m_s2: f64,
        air_density_kg_m3: f64,
        mixer: &Mixer,
    ) -> FieldResult<Rotors> {
        let Some(motor) = MotorModel::new(v, gravity_m_s2) else {
            return Err(FieldError::new(
                "vehicle.rotor_inertia.value",
                v.rotor_inertia_kg_m2,
                "large enough that the motor's damping is positive: rotor_inertia/motor_time_constant > 2*Q_hover/Omega_hover",
            ));
        };
        let hubs = mixer.hub_positions();
        Ok(Rotors {
            aero: RotorAero::new(v, air_density_kg_m3),
            motor_fast: MotorFast {
                damping: f64x4::splat(motor.damping),
                hover_torque_per_omega2: motor.hover_torque_per_omega2,
                rotor_inertia: motor.rotor_inertia_kg_m2,
                inv_rotor_inertia: 1.0 / motor.rotor_inertia_kg_m2,
            },
            motor,
            hubs,
            hub_x: f64x4::new(hubs.map(|p| p[0])),
            hub_y: f64x4::new(hubs.map(|p| p[1])),
            arm_m: mixer.arm_m,
            thrust_coef: f64x4::splat(0.0),
            torque_coef: f64x4::splat(0.0),
            lambda_i: [0.0; 4],
            steps_since_loads: 0,
            truth: RotorTruth::default(),
        })
    }

    /// Applies the rotor-level model error of `t` (validated) on vehicle `v`:
    /// an error naming `motor_time_constant_scale[i]` when motor i would
    /// have no positive damping.
    pub fn apply_truth(
        &mut self,
        t: &TruthConfig,
        v: &Vehicle,
        gravity_m_s2: f64,
    ) -> FieldResult<()> {
        let kf = v.thrust_coefficient_n_per_rad2_s2;
        let hover_t = v.weight_n(gravity_m_s2) / 4.0;
        let omega_h = (hover_t / kf).sqrt();
        let q_h = v.drag_torque_ratio_m * hover_t;
        let mut damping = [0.0; 4];
        for (i, s) in t.motor_time_constant_scale.iter().enumerate() {
            if *s == 1.0 {
                damping[i] = self.motor.damping;
                continue;
            }
            let b = v.rotor_inertia_kg_m2 / (v.motor_time_constant_s * s) - 2.0 * q_h / omega_h;
            if b <= 0.0 {
                return Err(FieldError::new(
                    format!("motor_time_constant_scale[{i}]"),
                    s,
                    "small enough that the motor's damping stays positive (rotor_inertia/(scale*motor_time_constant) > 2*Q_hover/Omega_hover)",
                ));
            }
            damping[i] = b;
        }
        self.motor_fast.damping = f64x4::new(damping);
        self.truth = RotorTruth {
            kf_scale: f64x4::new(t.thrust_coefficient_scale),
            sag: t.battery_sag_fraction,
            hover_thrust_n: v.weight_n(gravity_m_s2),
            max_thrust_n: v.max_thrust_n(gravity_m_s2),
            volt_ratio: 1.0,
            drag_kg_per_rad: t.rotor_drag_kg_per_rad,
            edge_x: f64x4::splat(0.0),
            edge_y: f64x4::splat(0.0),
            edgewise: t.edgewise_inflow,
            gyroscopic: t.rotor_gyroscopic,
        };
        Ok(())
    }

    /// The battery's voltage ratio held over the current step (1 without sag).
    pub fn volt_ratio(&self) -> f64 {
        self.truth.volt_ratio
    }

    /// Rotor speed that gives thrust `t` in hover, rad/s.
    pub fn hover_speed_for_thrust(&self, t: f64) -> f64 {
        let kf = self.aero.rho_a_r2 * self.aero.ct_hover;
        (t.max(0.0) / kf).sqrt()
    }

    /// The maximum rotor speed, rad/s.
    pub fn max_speed_rad_s(&self) -> f64 {
        self.motor.max_speed_rad_s
    }

    /// Speed commands for the allocated rotor thrusts: each rotor's hover
    /// speed for its thrust, clipped to the maximum speed, rad/s.
    pub fn speed_commands(&self, rotor_thrust_n: [f64; 4]) -> [f64; 4] {
        let wmax = self.max_speed_rad_s();
        rotor_thrust_n.map(|t| self.hover_speed_for_thrust(t).min(wmax))
    }

    /// Recomputes the inflow-dependent rotor coefficients at the step's
    /// start. Inlined into the step: the next step waits on the result, and
    /// a call boundary makes the state round-trip through memory.
    #[inline(always)]
    fn refresh_loads(&mut self, s: &PlantState) {
        let q = s.q_world_from_body();
        let vb = q.rotate_inv(s.vel_world_m_s());
        let w = s.omega_body_rad_s();
        let vc = hub_climb_velocities(vb, w, &self.hubs);
        let omega = s.rotor_speed_rad_s();
        let tr = &mut self.truth;
        if tr.edgewise || tr.drag_kg_per_rad != 0.0 {
            // In-plane hub velocity: (R^T v + ω × p_i) along b1, b2 (p_i in the rotor plane).
            let k = f64x4::splat;
            tr.edge_x = k(vb[0]) - k(w[2]) * self.hub_y;
            tr.edge_y = k(vb[1]) + k(w[2]) * self.hub_x;
        }
        let l = if tr.edgewise {
            let edge = (tr.edge_x * tr.edge_x + tr.edge_y * tr.edge_y).sqrt();
            self.aero
                .loads4_edgewise(omega, vc, edge.to_array(), self.lambda_i)
        } else {
            self.aero.loads4(omega, vc, self.lambda_i)
        };
        self.lambda_i = l.lambda_i;
        self.thrust_coef = f64x4::new(l.thrust_per_omega2) * tr.kf_scale;
        self.torque_coef = f64x4::new(l.torque_per_omega2) * tr.kf_scale;
        if tr.sag != 0.0 {
            let w4 = f64x4::new(omega);
            let total: f64 = (self.thrust_coef * w4 * w4).to_array().iter().sum();
            let span = tr.max_thrust_n - tr.hover_thrust_n;
            tr.volt_ratio = (1.0 - tr.sag * (total - tr.hover_thrust_n) / span).max(0.0);
        }
    }

    /// The rotor-level wrench and rotor accelerations at state `x`, one lane
    /// per rotor: T_i = (T/Ω²)_i Ω_i², Q_i = (Q/Ω²)_i Ω_i² (4.13), the motor
    /// (4.12) J_r Ω̇_i = τ_M,i − Q_i with the drive
    /// τ_M = max(0, B_eff (Ω_c − Ω) + Q_h(Ω_c)) ([`MotorModel`]), and the
    /// reactions on the body.
    #[inline(always)]
    fn wrench(&self, x: &[f64; STATE_LEN], cmd: &RotorCmd) -> (AppliedWrench, [f64; 4], [f64; 2]) {
        let k = f64x4::splat;
        let m = &self.motor_fast;
        // Ω ≥ 0 is enforced after every step; stages stay within O(h) of it.
        let w = f64x4::new([x[ACT], x[ACT + 1], x[ACT + 2], x[ACT + 3]]);
        let w2 = w * w;
        let t = self.thrust_coef * w2;
        let q = self.torque_coef * w2;
        // The drive cannot brake: max(0, ·) (x > 0 ? x : 0, one maxpd).
        let drive = (m.damping * (cmd.omega - w) + cmd.hold_torque).fast_max(k(0.0));
        let wdot = (drive - q) * k(m.inv_rotor_inertia);
        // Reaction of rotor i on the body about b3, (4.12).
        let reaction = (f64x4::new(YAW_SIGN) * (q + k(m.rotor_inertia) * wdot)).to_array();
        let mut yaw = 0.0;
        for r in reaction {
            yaw += r;
        }
        let t = t.to_array();
        // X layout (crate::vehicle::Mixer): τ1 = d(−T1 − T2 + T3 + T4), τ2 = d(−T1 + T2 + T3 − T4).
        let d = self.arm_m;
        let mut tau = [
            d * (-t[0] - t[1] + t[2] + t[3]),
            d * (-t[0] + t[1] + t[2] - t[3]),
            yaw,
        ];
        let mut in_plane = [0.0; 2];
        if self.truth.acts_on_body() {
            in_plane = self.truth_terms(x, w, &mut tau);
        }
        (
            AppliedWrench {
                thrust_n: t[0] + t[1] + t[2] + t[3],
                torque_nm: tau,
                rotor_thrust_n: t,
            },
            wdot.to_array(),
            in_plane,
        )
    }

    /// The rotor truth's extra terms at state `x`: adds the rotors'
    /// gyroscopic torque −ω × (J_r Σ σ_i Ω_i b3) and the H-forces' moment
    /// about the rotor plane's centre to `tau`; returns the H-forces' sum
    /// (b1, b2), N.
    #[inline(always)]
    fn truth_terms(&self, x: &[f64; STATE_LEN], omega4: f64x4, tau: &mut Vec3) -> [f64; 2] {
        let w = [x[10], x[11], x[12]];
        let omega = [x[ACT], x[ACT + 1], x[ACT + 2], x[ACT + 3]];
        if self.truth.gyroscopic {
            // σ_i = −YAW_SIGN_i: rotors whose drag reacts along +b3 spin about −b3.
            let mut h = 0.0;
            for i in 0..4 {
                h -= YAW_SIGN[i] * omega[i];
            }
            let h = self.motor_fast.rotor_inertia * h;
            // −ω × (0, 0, h) = (−ω2 h, ω1 h, 0).
            tau[0] -= w[1] * h;
            tau[1] += w[0] * h;
        }
        let mut f = [0.0; 2];
        let k = self.truth.drag_kg_per_rad;
        if k != 0.0 {
            // F_i = −k_h Ω_i v_edge,i in lanes; the sums in rotor order.
            let kw = f64x4::splat(-k) * omega4;
            let fx = kw * self.truth.edge_x;
            let fy = kw * self.truth.edge_y;
            let m = (self.hub_x * fy - self.hub_y * fx).to_array();
            let (fx, fy) = (fx.to_array(), fy.to_array());
            for i in 0..4 {
                tau[2] += m[i];
                f[0] += fx[i];
                f[1] += fy[i];
            }
        }
        f
    }

    /// The in-plane rotor force (H-forces, b1 and b2) at state `x` with the
    /// input `u`, N (zero without rotor drag).
    pub fn in_plane_force_n(&self, x: &[f64; STATE_LEN], u: &ActuatorInput) -> [f64; 2] {
        self.wrench(x, &self.command(u)).2
    }
}

impl ActuatorModel for Rotors {
    type Command = RotorCmd;

    /// The rotor commands' part of the drive torque, the same in all four
    /// RK4 stages.
    #[inline(always)]
    fn command(&self, u: &ActuatorInput) -> RotorCmd {
        RotorCmd::new(&self.motor_fast, u, self.truth.volt_ratio)
    }

    /// ẋ: the body (2.1)–(2.3) driven by the four rotors, and the motor
    /// dynamics (4.12).
    #[inline(always)]
    fn derivative(
        &self,
        body: &RigidBody,
        x: &[f64; STATE_LEN],
        cmd: &RotorCmd,
        d: &mut [f64; STATE_LEN],
    ) {
        let (wr, rotor_dot, [hx, hy]) = self.wrench(x, cmd);
        if self.truth.acts_on_body() {
            body.derivative_with_force(x, [hx, hy, wr.thrust_n], wr.torque_nm, d);
        } else {
            body.derivative(x, wr.thrust_n, wr.torque_nm, d);
        }
        d[ACT..ACT + 4].copy_from_slice(&rotor_dot);
    }

    fn applied(&self, x: &[f64; STATE_LEN], u: &ActuatorInput, _mixer: &Mixer) -> AppliedWrench {
        self.wrench(x, &self.command(u)).0
    }

    /// Every rotor at the hover speed of `rotor_thrust_n`, and the loads at
    /// that state.
    fn init_hover(&mut self, s: &mut PlantState, rotor_thrust_n: f64) {
        let w = self.hover_speed_for_thrust(rotor_thrust_n);
        s.0[ACT..ACT + 4].copy_from_slice(&[w; 4]);
        self.refresh_loads(s);
    }

    /// Ω clipped to [0, 1.05 Ω_max]; the inflow-dependent coefficients
    /// refreshed every [`LOAD_EVERY`] steps (1 ms at the default step), held
    /// in between.
    #[inline(always)]
    fn end_step(&mut self, s: &mut PlantState) {
        let wmax = self.max_speed_rad_s() * 1.05;
        for w in &mut s.0[ACT..ACT + 4] {
            // clamp(0, wmax), NaN kept out of the comparison chain.
            *w = if *w > 0.0 { w.min(wmax) } else { 0.0 };
        }
        self.steps_since_loads += 1;
        if self.steps_since_loads >= LOAD_EVERY {
            self.steps_since_loads = 0;
            self.refresh_loads(s);
        }
    }
}
