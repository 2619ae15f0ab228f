//! One run in progress: everything the loop's stages read and write, its
//! setup, the stages of every physics step (truth snapshot, sensing,
//! metrics, telemetry, physics and ground contact) and the run's end. The
//! control tick's stages are in `control_tick.rs`.

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

use super::attitude::{FlipAngle, IdealFrame};
use super::clock::Ticks;
use super::metrics_log::MetricsLog;
use super::phase_log::PhaseLog;
use super::{Crash, ExitStatus, Internals, RUN_SCHEMA_VERSION, Run, TelemetryRecorder};
use crate::actuator::{ActuatorInput, AppliedWrench};
use crate::config::ResolvedConfig;
use crate::control::{Controller, HoldTarget, RegularController};
use crate::error::FieldResult;
use crate::maneuver::{ManeuverPlan, Reference, Schedule, check_feasibility};
use crate::math::{Quat, Vec3, norm, sub};
use crate::plant::{Plant, PlantState, TruthDeviation};
use crate::sensing::{Estimator, SensedTruth, SensorMode, SensorReading, Sensors, StateEstimate};

/// The truth at the start of one physics step and what it ticks.
#[derive(Debug, Clone, Copy)]
pub(super) struct Now {
    pub(super) t: f64,
    pub(super) q: Quat,
    pub(super) omega: Vec3,
    pub(super) pos: Vec3,
    pub(super) control_tick: bool,
    pub(super) telemetry_tick: bool,
    /// The step is in a maneuver's metrics window (the phase before this
    /// step's control tick is aerobatic).
    pub(super) in_window: bool,
    /// ω_d at physics resolution (continuous-time reference for the metrics).
    pub(super) w_d: Vec3,
    /// |e_ω| from the true ω, for the metrics and the telemetry.
    pub(super) e: f64,
}

/// The telemetry and the controller's internal signals, sized once.
pub(super) struct Recorder {
    tel: TelemetryRecorder,
    internals: Option<Internals>,
    internal_row: Vec<f64>,
}

impl Recorder {
    /// Room for `n` samples of the telemetry and of `ctrl`'s internal signals.
    fn new(ctrl: &dyn Controller, n: usize) -> Recorder {
        let names = ctrl.internal_names();
        Recorder {
            tel: TelemetryRecorder::with_capacity(n),
            internals: (!names.is_empty()).then(|| Internals::with_capacity(ctrl.name(), names, n)),
            internal_row: Vec::with_capacity(names.len()),
        }
    }
}

/// The estimate before the first sample: level, at rest at altitude `z0`.
fn at_rest(z0: f64) -> StateEstimate {
    StateEstimate {
        q_world_from_body: Quat::IDENTITY,
        altitude_m: z0,
        vertical_speed_m_s: 0.0,
        horizontal: None,
    }
}

/// Everything one run reads and writes.
pub(super) struct Flight<'a> {
    pub(super) r: &'a ResolvedConfig,
    pub(super) plan: ManeuverPlan,
    pub(super) schedule: Schedule,
    pub(super) n_steps: u64,
    pub(super) dt: f64,
    /// Control period, s.
    pub(super) tc: f64,
    pub(super) f_max: f64,
    pub(super) ideal_sensors: bool,
    pub(super) plant: Plant,
    pub(super) state: PlantState,
    pub(super) applied: AppliedWrench,
    pub(super) sensors: Sensors,
    pub(super) estimator: Estimator,
    pub(super) ctrl: Box<dyn Controller>,
    pub(super) regular: RegularController,
    pub(super) hold: HoldTarget,
    pub(super) reading: SensorReading,
    pub(super) estimate: StateEstimate,
    pub(super) reference: Reference,
    pub(super) cmd: ActuatorInput,
    pub(super) saturated: [bool; 4],
    pub(super) ticks: Ticks,
    pub(super) phases: PhaseLog,
    pub(super) flip: FlipAngle,
    pub(super) ideal: IdealFrame,
    pub(super) metrics: MetricsLog,
    pub(super) record: Recorder,
    pub(super) warnings: Vec<String>,
    /// The truth's deviations from the nominal vehicle (empty: none).
    pub(super) truth: Vec<TruthDeviation>,
    pub(super) crash: Option<Crash>,
}

impl<'a> Flight<'a> {
    /// Setup: the plant at hover, sensors, estimator and controllers at
    /// rest, every buffer sized for the whole run, the feasibility warnings.
    pub(super) fn new(r: &'a ResolvedConfig, ctrl: Box<dyn Controller>) -> FieldResult<Self> {
        let cfg = &r.config;
        let v = &r.vehicle;
        let plan = cfg.maneuver.plan()?;
        let mut plant = Plant::with_truth(v, &cfg.plant, &cfg.truth)?;
        let g = cfg.plant.gravity_m_s2;
        let dt = cfg.plant.physics_dt_s;
        let schedule = Schedule::new(r, &plan);
        let n_steps = (schedule.end_s / dt).round() as u64;
        let z0 = cfg.flight.start_altitude_m;
        let report = check_feasibility(&plan, v, g, &cfg.flight);
        let truth = cfg.truth.deviations(plant.rotors().is_some())?;
        let warnings = (report.checks.iter().filter(|c| !c.ok))
            .map(|c| format!("feasibility ({}): {}", c.check, c.message))
            .chain(truth.iter().filter(|d| !d.applied).map(|d| {
                format!(
                    "truth.{} acts on the rotor-level truth only; ignored with the {} actuator",
                    d.setting,
                    cfg.plant.actuator.short_name()
                )
            }))
            .collect();
        let state = plant.hover_state([0.0, 0.0, z0]);
        let rng = Pcg64Mcg::seed_from_u64(cfg.seed);
        let sensors = Sensors::new(&cfg.sensors, v.gyro_range_rad_s, dt, rng);
        let n_tel = (n_steps / r.telemetry_div + 2) as usize;
        let record = Recorder::new(ctrl.as_ref(), n_tel);
        let mut cmd = ActuatorInput {
            thrust_n: v.mass_kg * g,
            ..Default::default()
        };
        if plant.rotors().is_some() {
            cmd.rotor_speed_cmd_rad_s = state.rotor_speed_rad_s();
        }
        Ok(Flight {
            applied: plant.applied(&state, &cmd),
            estimator: Estimator::new(Quat::IDENTITY, z0, g),
            regular: RegularController::new(r.regular.clone(), v, g),
            hold: HoldTarget {
                altitude_m: z0,
                horizontal_m: [0.0, 0.0],
                yaw_rad: 0.0,
                thrust_override_n: None,
            },
            reading: Default::default(),
            estimate: at_rest(z0),
            reference: Reference {
                axis: [1.0, 0.0, 0.0],
                ..Default::default()
            },
            saturated: [false; 4],
            ticks: Ticks::new(r.control_div, r.telemetry_div),
            phases: PhaseLog::new(&schedule),
            flip: FlipAngle::new(),
            ideal: IdealFrame::new(),
            metrics: MetricsLog::new(&schedule, z0, cfg.metrics.rho_window),
            tc: r.control_div as f64 * dt,
            f_max: v.max_thrust_n(g),
            ideal_sensors: cfg.sensors.mode == SensorMode::Ideal,
            r,
            plan,
            schedule,
            n_steps,
            dt,
            plant,
            state,
            sensors,
            ctrl,
            cmd,
            record,
            warnings,
            truth,
            crash: None,
        })
    }

    /// The truth at step `step`, the ticks, and what the sensors record of it
    /// (the wrench is needed for the accelerometer and the telemetry only;
    /// without latency a sample reads only the truth of its own tick).
    #[inline(always)]
    pub(super) fn begin_step(&mut self, step: u64) -> Now {
        let t = step as f64 * self.dt;
        let q = self.state.q_world_from_body();
        let omega = self.state.omega_body_rad_s();
        let pos = self.state.pos_world_m();
        let (control_tick, telemetry_tick) = self.ticks.next();
        let every_step = self.sensors.records_every_step();
        if control_tick || telemetry_tick || every_step {
            self.applied = self.plant.applied(&self.state, &self.cmd);
        }
        if control_tick || every_step {
            self.sensors.record(SensedTruth {
                omega_body_rad_s: omega,
                specific_force_body_m_s2: [
                    0.0,
                    0.0,
                    self.applied.thrust_n / self.plant.body.mass_kg,
                ],
                altitude_m: pos[2],
                horizontal_m: [pos[0], pos[1]],
            });
        }
        let m_times = self.schedule.maneuvers[self.phases.idx];
        let in_window = self.phases.phase.is_aerobatic();
        let w_d = if in_window && t < m_times.maneuver_end + 1e-12 {
            self.plan.omega_d(t - m_times.maneuver_start)
        } else {
            [0.0; 3]
        };
        Now {
            t,
            q,
            omega,
            pos,
            control_tick,
            telemetry_tick,
            in_window,
            w_d,
            e: norm(sub(omega, w_d)),
        }
    }

    /// The continuous metrics of this step (trapezoid on the physics step).
    #[inline(always)]
    pub(super) fn add_step_metrics(&mut self, now: &Now) {
        let idx = self.phases.idx;
        self.metrics.add_step(
            now.in_window,
            self.phases.phase,
            idx,
            self.schedule.maneuvers[idx].maneuver_start,
            now.t,
            self.dt,
            now.e,
            self.ideal.theta,
            now.pos[2],
        );
    }

    /// One telemetry sample, and the controller's internal signals in the
    /// aerobatic phases. Zero-order hold: the sample at t_k holds the state
    /// at t_k and the commanded and applied thrust and torque held over
    /// [t_k, t_k+1) — on a control tick the wrench of the input just set,
    /// not the one [`Flight::begin_step`] read for the sensors.
    pub(super) fn record_telemetry(&mut self, now: &Now) {
        if now.control_tick {
            self.applied = self.plant.applied(&self.state, &self.cmd);
        }
        let phase = self.phases.phase;
        let rec = &mut self.record;
        rec.tel.push_sample(
            now.t,
            &self.state,
            &self.reading,
            now.w_d,
            now.e,
            self.flip.angle,
            self.ideal.theta,
            &self.cmd,
            &self.applied,
            self.saturated,
            phase,
        );
        if let Some(internals) = rec.internals.as_mut().filter(|_| phase.is_aerobatic()) {
            rec.internal_row.clear();
            self.ctrl.internals(&mut rec.internal_row);
            internals.push(now.t, &rec.internal_row);
        }
    }

    /// One physics step from `t`, then the checks that end the run: a
    /// non-finite state (divergence) or touching the ground too fast (a
    /// crash). A gentle contact leaves the vehicle resting on the floor.
    #[inline(always)]
    pub(super) fn advance_physics(&mut self, t: f64) -> Option<ExitStatus> {
        self.plant.step(&mut self.state, &self.cmd);
        if !self.state.is_finite() {
            self.warnings.push(format!(
                "the state became non-finite at t = {:.4} s",
                t + self.dt
            ));
            return Some(ExitStatus::Diverged);
        }
        let p = self.state.pos_world_m();
        if p[2] <= 0.0 {
            return self.ground_contact(t, p);
        }
        None
    }

    /// Touching the floor at position `p` after the step from `t`.
    #[cold]
    fn ground_contact(&mut self, t: f64, p: Vec3) -> Option<ExitStatus> {
        let vz = self.state.vel_world_m_s()[2];
        if vz < -self.r.config.plant.touchdown_speed_m_s {
            self.crash = Some(Crash {
                t_s: t + self.dt,
                pos_world_m: p,
                vertical_speed_m_s: vz,
                phase: self.phases.phase,
                maneuver_index: self.phases.idx as u32,
            });
            self.metrics.add_crash_altitude(p[2]);
            return Some(ExitStatus::Crashed);
        }
        let x = &mut self.state.0;
        x[2] = 0.0;
        for k in 3..6 {
            x[k] = if k == 5 { x[k].max(0.0) } else { 0.0 };
        }
        None
    }

    /// The run as it ended (`exit`): phase spans closed, metrics summarised,
    /// the gyro-clipping and crash warnings added.
    pub(super) fn finish(self, exit: ExitStatus) -> Run {
        let t_end = self.record.tel.last_t_s().unwrap_or(0.0);
        let phases = self.phases.finish(t_end);
        let mut warnings = self.warnings;
        let gyro_clip_time = self.metrics.gyro_clip_time;
        if gyro_clip_time > 0.0 {
            warnings.push(format!(
                "the gyro clipped at ±{:.0} deg/s for {gyro_clip_time:.3} s",
                self.r.vehicle.gyro_range_rad_s.to_degrees()
            ));
        }
        if let Some(c) = &self.crash {
            warnings.push(format!(
                "crashed at t = {:.3} s in {} of maneuver {} at {:.2} m/s",
                c.t_s,
                c.phase.label(),
                c.maneuver_index + 1,
                -c.vertical_speed_m_s
            ));
        }
        let crashed = exit == ExitStatus::Crashed;
        let metrics = self.metrics.finish(&self.schedule, t_end, crashed);
        Run {
            schema_version: RUN_SCHEMA_VERSION,
            kind: "simulation".into(),
            exit,
            crash: self.crash,
            telemetry_rate_hz: 1.0 / (self.r.telemetry_div as f64 * self.dt),
            telemetry: self.record.tel.into_telemetry(),
            phases,
            metrics,
            warnings,
            truth: self.truth,
            internals: self.record.internals,
        }
    }
}
