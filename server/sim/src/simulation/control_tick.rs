//! The stages of one control tick, in order: phase transitions, sensing and
//! estimation, the reference, the control law, the allocation to the
//! rotors, and the figures sampled on control ticks (discrete ρ, flipping
//! angle, settling, attitude error).

use super::flight::{Flight, Now};
use super::metrics_log::SettleSample;
use crate::control::{ControlInput, HoldTarget, RegularController};
use crate::maneuver::{Phase, Reference};
use crate::math::Vec3;
use crate::sensing::StateEstimate;

impl Flight<'_> {
    /// Everything that runs on a control tick.
    pub(super) fn control_tick(&mut self, now: &Now) {
        self.switch_phase(now);
        self.sense();
        self.update_reference(now);
        let (thrust, torque) = self.control_law(now);
        self.allocate(thrust, torque);
        self.sample_figures(now);
    }

    /// Enters the schedule's phase at `now.t` when it changed.
    fn switch_phase(&mut self, now: &Now) {
        let Some(phase) = self.phases.advance(&self.schedule, now.t) else {
            return;
        };
        on_enter(phase, &mut self.hold, &self.estimate, &mut self.regular);
        if phase == Phase::Maneuver {
            self.ideal.q_ideal = now.q;
            self.flip.restart();
            self.metrics.start_maneuver(self.phases.idx, now.pos[2]);
        }
        if phase == Phase::Dr2 {
            self.metrics.start_dr2();
        }
    }

    /// Samples the sensors and updates the state estimate (the truth itself
    /// with ideal sensors).
    fn sense(&mut self) {
        self.reading = self.sensors.sample(self.tc);
        if self.reading.gyro_clipped {
            self.metrics.gyro_clip_time += self.tc;
        }
        self.estimate = if self.ideal_sensors {
            let q = self.state.q_world_from_body();
            let pos = self.state.pos_world_m();
            let vel = self.state.vel_world_m_s();
            StateEstimate {
                q_world_from_body: q,
                altitude_m: pos[2],
                vertical_speed_m_s: vel[2],
                horizontal: Some(([pos[0], pos[1]], [vel[0], vel[1]])),
            }
        } else {
            self.estimator.update(&self.reading, self.tc)
        };
    }

    /// The maneuver's reference in the aerobatic phases (ω_d held at zero
    /// in DR-1), none otherwise; a new segment restarts the flipping angle.
    fn update_reference(&mut self, now: &Now) {
        let phase = self.phases.phase;
        let mt = self.schedule.maneuvers[self.phases.idx];
        self.reference = if phase.is_aerobatic() {
            let mut rf = self.plan.reference(now.t - mt.maneuver_start);
            if phase == Phase::Dr1 {
                rf.omega_d = [0.0; 3];
                rf.omega_d_dot = [0.0; 3];
                rf.omega_d_ddot = [0.0; 3];
            }
            rf
        } else {
            Reference {
                axis: self.reference.axis,
                ..Default::default()
            }
        };
        if phase.is_aerobatic() {
            self.flip.follow_segment(&self.reference, now.q);
        }
    }

    /// Thrust (N) and torque (N·m) commands: the aerobatic controller in the
    /// aerobatic phases (reset at the maneuver's first tick), the regular
    /// controller otherwise.
    fn control_law(&mut self, now: &Now) -> (f64, Vec3) {
        let phase = self.phases.phase;
        if phase.is_aerobatic() {
            let mt = self.schedule.maneuvers[self.phases.idx];
            let input = ControlInput {
                t_s: now.t,
                dt_s: self.tc,
                phase,
                sensors: &self.reading,
                estimate: &self.estimate,
                reference: &self.reference,
                q_ideal: self.ideal.q_ideal,
            };
            if phase == Phase::Maneuver && now.t <= mt.maneuver_start + 1e-12 {
                self.ctrl.reset(&input);
            }
            (0.5 * self.f_max, self.ctrl.update(&input))
        } else {
            let climb = self.r.config.flight.climb_thrust_fraction * self.f_max;
            self.hold.thrust_override_n = (phase == Phase::Climb).then_some(climb);
            (self.regular).update(&self.estimate, self.reading.gyro_rad_s, &self.hold, self.tc)
        }
    }

    /// Allocates the commands to the rotors (clipping, saturation) and sets
    /// the plant's input held until the next tick: the command itself (the
    /// truth limits it to what the rotors deliver when the plant
    /// saturates). An axis is saturated on this tick when the clipped
    /// allocation's wrench misses the command on it
    /// ([`crate::vehicle::AXIS_SATURATION_RTOL`]) and the plant saturates.
    fn allocate(&mut self, thrust: f64, torque: Vec3) {
        let mixer = &self.plant.mixer;
        let alloc = mixer.allocate(thrust, torque);
        self.saturated = alloc.saturated;
        let axes = if self.plant.saturates() && alloc.saturated.contains(&true) {
            mixer.saturated_axes(thrust, torque, mixer.delivered(&alloc))
        } else {
            [false; 4]
        };
        self.metrics.add_saturation(&self.saturated, &axes, self.tc);
        let cmd = &mut self.cmd;
        cmd.thrust_n = thrust;
        cmd.torque_nm = torque;
        cmd.omega_d = self.reference.omega_d;
        cmd.omega_d_dot = self.reference.omega_d_dot;
        cmd.axis = self.reference.axis;
        if let Some(rotors) = self.plant.rotors() {
            cmd.rotor_speed_cmd_rad_s = rotors.speed_commands(alloc.thrust_n);
        }
    }

    /// The figures sampled on control ticks, with the true ω: discrete ρ
    /// (4.48), the flipping angle, settling in DR-2, and Θ against the ideal
    /// frame, which then advances to the next tick.
    fn sample_figures(&mut self, now: &Now) {
        let phase = self.phases.phase;
        let idx = self.phases.idx;
        if phase.is_aerobatic() {
            self.metrics.add_discrete_pfm(idx, now.t, now.e, self.tc);
        }
        self.flip.update(phase.is_aerobatic(), now.q);
        if phase == Phase::Dr2 {
            let sample = SettleSample {
                t: now.t,
                pos: now.pos,
                vel: self.state.vel_world_m_s(),
                q: now.q,
                omega: now.omega,
                target_altitude_m: self.hold.altitude_m,
            };
            self.metrics.check_settled(idx, &self.schedule, &sample);
        }
        let mt = self.schedule.maneuvers[idx];
        (self.ideal).update(phase.is_aerobatic(), now.q, &self.plan, &mt, now.t, self.tc);
    }
}

/// Resets the regular controller and its hold target on entering `phase`.
fn on_enter(
    phase: Phase,
    hold: &mut HoldTarget,
    est: &StateEstimate,
    regular: &mut RegularController,
) {
    match phase {
        Phase::Climb => {
            regular.reset();
            hold.yaw_rad = est.q_world_from_body.euler_zyx()[2];
        }
        Phase::Dr2 => {
            regular.reset();
            hold.yaw_rad = est.q_world_from_body.euler_zyx()[2];
            hold.thrust_override_n = None;
            if let Some((p, _)) = est.horizontal {
                hold.horizontal_m = p;
            }
        }
        _ => {}
    }
}
