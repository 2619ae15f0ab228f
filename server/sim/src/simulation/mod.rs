//! The simulation loop: physics at the RK4 step, sensors and controllers at
//! the control rate, telemetry at its own rate, phases switched on control
//! ticks (MODEL.md §2.4). Deterministic: the same configuration and seed give
//! bit-identical runs. Nothing allocates inside the step loop: every buffer
//! is sized before it starts.

use std::sync::atomic::{AtomicBool, Ordering};

use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

mod run;

pub use run::{
    ColumnInfo, Crash, ExitStatus, Internals, PhaseSpan, RUN_SCHEMA_VERSION, Run, Telemetry,
};

use run::TelemetryRecorder;

use crate::actuator::ActuatorInput;
use crate::analysis::{ManeuverMetrics, Metrics};
use crate::config::{ResolvedConfig, RunConfig};
use crate::control::{ControlInput, Controller, HoldTarget, RegularController};
use crate::error::FieldResult;
use crate::maneuver::{
    Phase, Reference, Schedule, axis_alignment, check_feasibility, flipping_angle, unwrap_angle,
};
use crate::math::{Quat, norm, sub};
use crate::plant::Plant;
use crate::sensing::{Estimator, SensedTruth, SensorMode, Sensors, StateEstimate};

/// Validates `cfg`, builds its controller and runs it.
pub fn simulate(cfg: &RunConfig) -> FieldResult<Run> {
    let r = cfg.resolve()?;
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_with(&r, ctrl)
}

/// Runs a resolved configuration with a given aerobatic controller (any
/// implementation of [`Controller`]).
pub fn simulate_with(r: &ResolvedConfig, ctrl: Box<dyn Controller>) -> FieldResult<Run> {
    let run = simulate_inner(r, ctrl, None)?;
    Ok(run.expect("a run without a cancel flag always completes"))
}

/// Like [`simulate`], but gives up at the next control tick once `cancel` is
/// set (a newer live patch superseded this run): `Ok(None)` then.
pub fn simulate_cancellable(cfg: &RunConfig, cancel: &AtomicBool) -> FieldResult<Option<Run>> {
    let r = cfg.resolve()?;
    let ctrl = r.controller.build(&r.vehicle)?;
    simulate_inner(&r, ctrl, Some(cancel))
}

fn simulate_inner(
    r: &ResolvedConfig,
    mut ctrl: Box<dyn Controller>,
    cancel: Option<&AtomicBool>,
) -> FieldResult<Option<Run>> {
    let cfg = &r.config;
    let v = &r.vehicle;
    let plan = cfg.maneuver.plan()?;
    let mut plant = Plant::new(v, &cfg.plant)?;
    let g = cfg.plant.gravity_m_s2;
    let dt = cfg.plant.physics_dt_s;
    let tc = r.control_div as f64 * dt;
    let schedule = Schedule::new(r, &plan);
    let n_steps = (schedule.end_s / dt).round() as u64;
    let z0 = cfg.flight.start_altitude_m;
    let f_max = v.max_thrust_n(g);
    let ideal_sensors = cfg.sensors.mode == SensorMode::Ideal;
    let mut warnings = Vec::new();
    let report = check_feasibility(&plan, v, g, &cfg.flight);
    for c in report.checks.iter().filter(|c| !c.ok) {
        warnings.push(format!("feasibility ({}): {}", c.check, c.message));
    }

    let mut state = plant.hover_state([0.0, 0.0, z0]);
    let rng = Pcg64Mcg::seed_from_u64(cfg.seed);
    let mut sensors = Sensors::new(&cfg.sensors, v.gyro_range_rad_s, dt, rng);
    let mut estimator = Estimator::new(Quat::IDENTITY, z0, g);
    let mut regular = RegularController::new(r.regular.clone(), v, g);

    // Telemetry, sized once.
    let n_tel = (n_steps / r.telemetry_div + 2) as usize;
    let mut tel = TelemetryRecorder::with_capacity(n_tel);
    let internal_names = ctrl.internal_names();
    let mut internals = (!internal_names.is_empty())
        .then(|| Internals::with_capacity(ctrl.name(), internal_names, n_tel));
    let mut internal_row: Vec<f64> = Vec::with_capacity(internal_names.len());
    let mut phases: Vec<PhaseSpan> = Vec::with_capacity(schedule.maneuvers.len() * 4 + 1);
    let mut per: Vec<ManeuverMetrics> = schedule
        .maneuvers
        .iter()
        .enumerate()
        .map(|(i, m)| ManeuverMetrics {
            index: i as u32,
            t0_s: m.maneuver_start,
            tf_s: m.dr1_end,
            rho_rad: 0.0,
            rho_discrete_rad: 0.0,
            rho_rms: 0.0,
            e_omega_max_rad_s: 0.0,
            theta_max_rad: 0.0,
            altitude_lost_m: 0.0,
            min_altitude_m: f64::INFINITY,
            settle_time_s: None,
        })
        .collect();
    let mut start_alt = vec![z0; schedule.maneuvers.len()];
    let mut rho_sq = vec![0.0; schedule.maneuvers.len()];

    let hover_thrust = v.mass_kg * g;
    let mut cmd = ActuatorInput {
        thrust_n: hover_thrust,
        ..Default::default()
    };
    if plant.rotors().is_some() {
        cmd.rotor_speed_cmd_rad_s = state.rotor_speed_rad_s();
    }
    let mut saturated = [false; 4];
    let mut sat_time = [0.0; 4];
    let mut gyro_clip_time = 0.0;
    let mut reading = Default::default();
    let mut estimate = StateEstimate {
        q_world_from_body: Quat::IDENTITY,
        altitude_m: z0,
        vertical_speed_m_s: 0.0,
        horizontal: None,
    };
    let mut phase = Phase::Hover;
    let mut idx = 0usize;
    let mut reference = Reference {
        axis: [1.0, 0.0, 0.0],
        ..Default::default()
    };
    let mut hold = HoldTarget {
        altitude_m: z0,
        horizontal_m: [0.0, 0.0],
        yaw_rad: 0.0,
        thrust_override_n: None,
    };
    let mut q_ideal = Quat::IDENTITY;
    let mut theta = 0.0;
    let mut applied = plant.applied(&state, &cmd);
    let mut q_seg_start = Quat::IDENTITY;
    let mut q_u = axis_alignment([1.0, 0.0, 0.0]);
    let mut seg = usize::MAX;
    let mut flip = 0.0;
    let mut prev_e = 0.0;
    let mut settle_since: Option<f64> = None;
    let mut exit = ExitStatus::Completed;
    let mut crash = None;
    let mut min_alt = z0;
    let mut span_start = 0.0;

    // Steps to the next control / telemetry tick (counters, not `%`: a
    // 64-bit division per step costs more than the rest of the loop's
    // bookkeeping).
    let (mut to_control, mut to_telemetry) = (0u64, 0u64);
    for step in 0..=n_steps {
        let t = step as f64 * dt;
        let q = state.q_world_from_body();
        let omega = state.omega_body_rad_s();
        let pos = state.pos_world_m();
        let control_tick = to_control == 0;
        let telemetry_tick = to_telemetry == 0;
        to_control = if control_tick {
            r.control_div
        } else {
            to_control
        } - 1;
        to_telemetry = if telemetry_tick {
            r.telemetry_div
        } else {
            to_telemetry
        } - 1;
        // The wrench is needed for the accelerometer and the telemetry only.
        if control_tick || telemetry_tick || sensors.records_every_step() {
            applied = plant.applied(&state, &cmd);
        }
        // Without latency a sample reads only the truth recorded at its own tick.
        if control_tick || sensors.records_every_step() {
            sensors.record(SensedTruth {
                omega_body_rad_s: omega,
                specific_force_body_m_s2: [0.0, 0.0, applied.thrust_n / v.mass_kg],
                altitude_m: pos[2],
                horizontal_m: [pos[0], pos[1]],
            });
        }

        // ω_d at physics resolution (continuous-time reference for the metrics).
        let m_times = schedule.maneuvers[idx];
        let in_window = phase.is_aerobatic();
        let w_d = if in_window && t < m_times.maneuver_end + 1e-12 {
            plan.omega_d(t - m_times.maneuver_start)
        } else {
            [0.0; 3]
        };

        // |e_ω| from the true ω, for the metrics and the telemetry.
        let e = norm(sub(omega, w_d));

        if control_tick {
            if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            let (new_phase, new_idx) = schedule.phase_at(t);
            if new_phase != phase || new_idx != idx {
                phases.push(PhaseSpan {
                    phase,
                    maneuver_index: idx as u32,
                    start_s: span_start,
                    end_s: t,
                });
                span_start = t;
                on_enter(new_phase, &mut hold, &estimate, &mut regular);
                if new_phase == Phase::Maneuver {
                    q_ideal = q;
                    seg = usize::MAX;
                    start_alt[new_idx] = pos[2];
                }
                if new_phase == Phase::Dr2 {
                    settle_since = None;
                }
                phase = new_phase;
                idx = new_idx;
            }
            reading = sensors.sample(tc);
            if reading.gyro_clipped {
                gyro_clip_time += tc;
            }
            estimate = if ideal_sensors {
                let vel = state.vel_world_m_s();
                StateEstimate {
                    q_world_from_body: q,
                    altitude_m: pos[2],
                    vertical_speed_m_s: vel[2],
                    horizontal: Some(([pos[0], pos[1]], [vel[0], vel[1]])),
                }
            } else {
                estimator.update(&reading, tc)
            };
            let mt = schedule.maneuvers[idx];
            reference = if phase.is_aerobatic() {
                let mut rf = plan.reference(t - mt.maneuver_start);
                if phase == Phase::Dr1 {
                    rf.omega_d = [0.0; 3];
                    rf.omega_d_dot = [0.0; 3];
                    rf.omega_d_ddot = [0.0; 3];
                }
                rf
            } else {
                Reference {
                    axis: reference.axis,
                    ..Default::default()
                }
            };
            if phase.is_aerobatic() && reference.segment != seg {
                seg = reference.segment;
                q_seg_start = q;
                q_u = axis_alignment(reference.axis);
                flip = 0.0;
            }
            let (thrust, torque) = if phase.is_aerobatic() {
                let input = ControlInput {
                    t_s: t,
                    dt_s: tc,
                    phase,
                    sensors: &reading,
                    estimate: &estimate,
                    reference: &reference,
                    q_ideal,
                };
                if phase == Phase::Maneuver && t <= mt.maneuver_start + 1e-12 {
                    ctrl.reset(&input);
                }
                (0.5 * f_max, ctrl.update(&input))
            } else {
                hold.thrust_override_n =
                    (phase == Phase::Climb).then_some(cfg.flight.climb_thrust_fraction * f_max);
                regular.update(&estimate, reading.gyro_rad_s, &hold, tc)
            };
            let alloc = plant.mixer.allocate(thrust, torque);
            saturated = alloc.saturated;
            for i in 0..4 {
                if saturated[i] {
                    sat_time[i] += tc;
                }
            }
            cmd.thrust_n = thrust;
            cmd.torque_nm = torque;
            cmd.omega_d = reference.omega_d;
            cmd.omega_d_dot = reference.omega_d_dot;
            cmd.axis = reference.axis;
            if let Some(rotors) = plant.rotors() {
                cmd.rotor_speed_cmd_rad_s = rotors.speed_commands(alloc.thrust_n);
            }
            // Discrete PFM (4.48) on control samples, with the true ω.
            if phase.is_aerobatic() {
                per[idx].rho_discrete_rad += e * tc;
            }
            if phase.is_aerobatic() {
                flip = unwrap_angle(flip, flipping_angle(q_seg_start.conj().hamilton(q), q_u));
            } else {
                flip = 0.0;
            }
            // Settling back to hover (metrics::SETTLE_DEFINITION).
            if phase == Phase::Dr2 && per[idx].settle_time_s.is_none() {
                let vel = state.vel_world_m_s();
                let tilt = q.b3_world()[2].clamp(-1.0, 1.0).acos();
                let ok = (pos[2] - hold.altitude_m).abs() < 0.1
                    && vel[2].abs() < 0.1
                    && tilt < 5f64.to_radians()
                    && norm(omega) < 0.5;
                match (ok, settle_since) {
                    (true, None) => settle_since = Some(t),
                    (true, Some(s)) if t - s >= 0.25 - 1e-9 => {
                        per[idx].settle_time_s = Some(s - schedule.maneuvers[idx].dr1_end)
                    }
                    (false, _) => settle_since = None,
                    _ => {}
                }
            }
        }

        // Continuous metrics (trapezoid on the physics step).
        if control_tick {
            // Θ (2.70) against the ideal frame I (2.65), on control ticks; then
            // advance I to the next tick with ω_d at the interval's midpoint
            // (q̇_d = ½ q_d ⊗ [0, ω_d]).
            theta = if phase.is_aerobatic() {
                q_ideal.conj().hamilton(q).angle()
            } else {
                0.0
            };
            if phase.is_aerobatic() {
                let mt = schedule.maneuvers[idx];
                let t_mid = t + 0.5 * tc;
                let w_mid = if t_mid < mt.maneuver_end {
                    plan.omega_d(t_mid - mt.maneuver_start)
                } else {
                    [0.0; 3]
                };
                q_ideal = q_ideal.integrate_body_rate(w_mid, tc);
            }
        }
        if in_window {
            let m = &mut per[idx];
            if t > m.t0_s + 1e-12 {
                m.rho_rad += 0.5 * (e + prev_e) * dt;
                rho_sq[idx] += 0.5 * (e * e + prev_e * prev_e) * dt;
            }
            m.e_omega_max_rad_s = m.e_omega_max_rad_s.max(e);
            m.theta_max_rad = m.theta_max_rad.max(theta);
        }
        prev_e = e;
        if matches!(phase, Phase::Maneuver | Phase::Dr1 | Phase::Dr2)
            && t >= schedule.maneuvers[idx].maneuver_start
        {
            per[idx].min_altitude_m = per[idx].min_altitude_m.min(pos[2]);
        }
        min_alt = min_alt.min(pos[2]);

        if telemetry_tick {
            tel.push_sample(
                t, &state, &reading, w_d, e, flip, theta, &cmd, &applied, saturated, phase,
            );
            if let Some(rec) = internals.as_mut().filter(|_| phase.is_aerobatic()) {
                internal_row.clear();
                ctrl.internals(&mut internal_row);
                rec.push(t, &internal_row);
            }
        }
        if step == n_steps {
            break;
        }
        plant.step(&mut state, &cmd);
        if !state.is_finite() {
            exit = ExitStatus::Diverged;
            warnings.push(format!(
                "the state became non-finite at t = {:.4} s",
                t + dt
            ));
            break;
        }
        let p = state.pos_world_m();
        if p[2] <= 0.0 {
            let vz = state.vel_world_m_s()[2];
            if vz < -cfg.plant.touchdown_speed_m_s {
                exit = ExitStatus::Crashed;
                crash = Some(Crash {
                    t_s: t + dt,
                    pos_world_m: p,
                    vertical_speed_m_s: vz,
                    phase,
                    maneuver_index: idx as u32,
                });
                min_alt = min_alt.min(p[2]);
                break;
            }
            // Gentle contact: the vehicle rests on the floor.
            state.0[2] = 0.0;
            for k in 3..6 {
                state.0[k] = if k == 5 { state.0[k].max(0.0) } else { 0.0 };
            }
        }
    }
    let t_end = tel.last_t_s().unwrap_or(0.0);
    phases.push(PhaseSpan {
        phase,
        maneuver_index: idx as u32,
        start_s: span_start,
        end_s: t_end,
    });

    // Only maneuvers that started count.
    let flown = schedule
        .maneuvers
        .iter()
        .filter(|m| m.maneuver_start <= t_end)
        .count();
    per.truncate(flown);
    for (i, m) in per.iter_mut().enumerate() {
        m.rho_rms = rho_sq[i].sqrt();
        if !m.min_altitude_m.is_finite() {
            m.min_altitude_m = start_alt[i];
        }
        m.altitude_lost_m = (start_alt[i] - m.min_altitude_m).max(0.0);
    }
    if gyro_clip_time > 0.0 {
        warnings.push(format!(
            "the gyro clipped at ±{:.0} deg/s for {gyro_clip_time:.3} s",
            v.gyro_range_rad_s.to_degrees()
        ));
    }
    if let Some(c) = &crash {
        warnings.push(format!(
            "crashed at t = {:.3} s in {} of maneuver {} at {:.2} m/s",
            c.t_s,
            c.phase.label(),
            c.maneuver_index + 1,
            -c.vertical_speed_m_s
        ));
    }
    let metrics = Metrics::summarise(per, exit == ExitStatus::Crashed, sat_time, min_alt, t_end);
    Ok(Some(Run {
        schema_version: RUN_SCHEMA_VERSION,
        kind: "simulation".into(),
        exit,
        crash,
        telemetry_rate_hz: 1.0 / (r.telemetry_div as f64 * dt),
        telemetry: tel.into_telemetry(),
        phases,
        metrics,
        warnings,
        internals,
    }))
}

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
