//! The flapping-wing run loop and its output. Physics at the RK4 rate (at
//! least 20 steps per flapping cycle), motion capture at its rate, the
//! controller and the drive at the control rate, telemetry at its rate.
//! Every number in a [`FlapperRun`] is a simulation result.

use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};

use super::actuation::{DriveAllocation, MAX_CHANNELS, WingMap};
use super::body::{BODY_STATE_LEN, BodyInput, FlapperBody, ground_contact};
use super::config::{FlapperConfig, ResolvedFlapper};
use super::control::{Command, FlapperController, level};
use super::feasibility::{FlapperFeasibility, check_flapper};
use super::mocap::Mocap;
use super::plan::FlapperPhase;
use super::vehicle::Flapper;
use crate::error::FieldResult;
use crate::maneuver::unwrap_angle;
use crate::math::{Quat, Vec3, dot, norm};

/// Version of the [`FlapperRun`] JSON schema.
pub const FLAPPER_RUN_SCHEMA_VERSION: u32 = 1;
/// A touchdown outside a landing faster than this is a crash, m/s.
pub const CRASH_SPEED_M_S: f64 = 0.5;
/// A touchdown tilted more than this is a crash, rad (60°).
pub const CRASH_TILT_RAD: f64 = std::f64::consts::FRAC_PI_3;
/// A robot farther than this from the origin has diverged, m.
pub const DIVERGED_DISTANCE_M: f64 = 100.0;

/// Time series at the telemetry rate, column-oriented (all of one length).
/// Zero-order hold: the state at t_s, the inputs held over the next step.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperTelemetry {
    pub t_s: Vec<f64>,
    /// True position in N, m.
    pub pos_world_m: [Vec<f64>; 3],
    /// Reference r_d of (6.9), m.
    pub pos_ref_m: [Vec<f64>; 3],
    /// Position as the motion capture gave it to the controller, m.
    pub pos_measured_m: [Vec<f64>; 3],
    pub vel_world_m_s: [Vec<f64>; 3],
    /// Attitude quaternion (body to world), scalar first.
    pub q_world_from_body: [Vec<f64>; 4],
    /// Z-Y-X Euler angles [roll, pitch, yaw] of the true attitude, rad.
    pub euler_rad: [Vec<f64>; 3],
    /// Z-Y-X Euler angles of the desired attitude q_d, rad.
    pub euler_d_rad: [Vec<f64>; 3],
    /// True ω in B, rad/s.
    pub omega_body_rad_s: [Vec<f64>; 3],
    /// ω̂ from the filter (6.14), rad/s.
    pub omega_est_rad_s: [Vec<f64>; 3],
    pub thrust_cmd_n: Vec<f64>,
    pub thrust_applied_n: Vec<f64>,
    pub torque_cmd_nm: [Vec<f64>; 3],
    pub torque_applied_nm: [Vec<f64>; 3],
    /// Drive of each channel ([`FlapperRun::channels`]), V.
    pub drive_v: [Vec<f64>; MAX_CHANNELS],
    /// 1 where the drive limit clipped the channel.
    pub drive_clipped: [Vec<u8>; MAX_CHANNELS],
    /// [`FlapperPhase::code`].
    pub phase: Vec<u8>,
}

/// A phase span.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperSpan {
    pub phase: FlapperPhase,
    pub label: String,
    pub start_s: f64,
    pub end_s: f64,
}

/// One flip attempt's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlipOutcome {
    /// Plan segment of the flip.
    pub segment: usize,
    /// The profile's total angle, rad.
    pub target_angle_rad: f64,
    /// ∫ ω·a_f dt over the rotation, rad.
    pub achieved_angle_rad: f64,
    /// Lowest altitude from the climb to the end of the recovery, m.
    pub lowest_altitude_m: f64,
    /// Airborne at the end of the recovery, within 5 cm of the held point and
    /// tilted less than 15°.
    pub recovered: bool,
}

/// Metrics of a flapping-wing run (simulation results).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperMetrics {
    /// Airborne time in hold phases (hover and steps), the window of the
    /// error and attitude figures below, s.
    pub hold_s: f64,
    /// RMS of r − r_d per axis over the hold window (true position), m.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3]))]
    pub position_rms_m: Vec3,
    /// RMS of |r − r_d| over the hold window, m.
    pub position_rms_norm_m: f64,
    /// Largest |r_i − r_d,i| over the hold window, m.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 3]))]
    pub position_max_error_m: Vec3,
    /// Largest |roll| and |pitch| over the hold window, deg.
    pub roll_peak_deg: f64,
    pub pitch_peak_deg: f64,
    /// RMS tilt of b3 from n3 over the hold window, deg.
    pub tilt_rms_deg: f64,
    /// Amplitude of the pitch component at the flapping frequency over the
    /// hold window (sampled at the control rate), deg.
    pub flapping_pitch_amplitude_deg: f64,
    /// Time each drive channel spent clipped, s.
    #[cfg_attr(feature = "openapi", schema(value_type = [f64; 4], min_items = 4, max_items = 4))]
    pub saturation_s: [f64; MAX_CHANNELS],
    /// Time any channel was clipped, s.
    pub any_saturation_s: f64,
    /// Yaw change while airborne (unwrapped), deg.
    pub yaw_drift_deg: f64,
    pub airborne_s: f64,
    pub max_altitude_m: f64,
    pub landed: bool,
    /// Downward speed at the last touchdown, m/s.
    pub touchdown_speed_m_s: Option<f64>,
    pub flips: Vec<FlipOutcome>,
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperExit {
    /// `completed`, `landed`, `crashed` or `diverged`.
    pub status: String,
    pub t_s: f64,
    pub reason: String,
}

/// The output of one flapping-wing simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct FlapperRun {
    pub schema_version: u32,
    /// Always `"simulation"`.
    pub kind: String,
    pub config: FlapperConfig,
    pub vehicle: Flapper,
    pub controller: String,
    /// The physics (RK4) rate the run used, Hz.
    pub physics_rate_hz: f64,
    /// Names of the drive channels in use.
    pub channels: Vec<String>,
    pub telemetry: FlapperTelemetry,
    pub phases: Vec<FlapperSpan>,
    pub metrics: FlapperMetrics,
    pub feasibility: FlapperFeasibility,
    pub exit: FlapperExit,
}

impl FlapperTelemetry {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        FlapperTelemetry {
            t_s: v(),
            pos_world_m: [v(), v(), v()],
            pos_ref_m: [v(), v(), v()],
            pos_measured_m: [v(), v(), v()],
            vel_world_m_s: [v(), v(), v()],
            q_world_from_body: [v(), v(), v(), v()],
            euler_rad: [v(), v(), v()],
            euler_d_rad: [v(), v(), v()],
            omega_body_rad_s: [v(), v(), v()],
            omega_est_rad_s: [v(), v(), v()],
            thrust_cmd_n: v(),
            thrust_applied_n: v(),
            torque_cmd_nm: [v(), v(), v()],
            torque_applied_nm: [v(), v(), v()],
            drive_v: [v(), v(), v(), v()],
            drive_clipped: [
                Vec::with_capacity(n),
                Vec::with_capacity(n),
                Vec::with_capacity(n),
                Vec::with_capacity(n),
            ],
            phase: Vec::with_capacity(n),
        }
    }

    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// At most `max_points` (≥ 2) samples, evenly spaced in index, the first
    /// and the last kept: a plotting copy (metrics come from the full run).
    pub fn downsampled(&self, max_points: usize) -> FlapperTelemetry {
        let n = self.len();
        if n <= max_points || max_points < 2 {
            return self.clone();
        }
        let idx: Vec<usize> = (0..max_points)
            .map(|i| (i * (n - 1) + (max_points - 1) / 2) / (max_points - 1))
            .collect();
        let pick = |c: &Vec<f64>| idx.iter().map(|&k| c[k]).collect::<Vec<f64>>();
        let pick3 = |c: &[Vec<f64>; 3]| [pick(&c[0]), pick(&c[1]), pick(&c[2])];
        let pick4 = |c: &[Vec<f64>; 4]| [pick(&c[0]), pick(&c[1]), pick(&c[2]), pick(&c[3])];
        let pick_u8 = |c: &Vec<u8>| idx.iter().map(|&k| c[k]).collect::<Vec<u8>>();
        FlapperTelemetry {
            t_s: pick(&self.t_s),
            pos_world_m: pick3(&self.pos_world_m),
            pos_ref_m: pick3(&self.pos_ref_m),
            pos_measured_m: pick3(&self.pos_measured_m),
            vel_world_m_s: pick3(&self.vel_world_m_s),
            q_world_from_body: pick4(&self.q_world_from_body),
            euler_rad: pick3(&self.euler_rad),
            euler_d_rad: pick3(&self.euler_d_rad),
            omega_body_rad_s: pick3(&self.omega_body_rad_s),
            omega_est_rad_s: pick3(&self.omega_est_rad_s),
            thrust_cmd_n: pick(&self.thrust_cmd_n),
            thrust_applied_n: pick(&self.thrust_applied_n),
            torque_cmd_nm: pick3(&self.torque_cmd_nm),
            torque_applied_nm: pick3(&self.torque_applied_nm),
            drive_v: pick4(&self.drive_v),
            drive_clipped: [
                pick_u8(&self.drive_clipped[0]),
                pick_u8(&self.drive_clipped[1]),
                pick_u8(&self.drive_clipped[2]),
                pick_u8(&self.drive_clipped[3]),
            ],
            phase: pick_u8(&self.phase),
        }
    }

    /// CSV column names (units in the names), in [`FlapperTelemetry::row`] order.
    pub fn columns() -> Vec<&'static str> {
        vec![
            "t_s",
            "pos_n1_m",
            "pos_n2_m",
            "pos_n3_m",
            "ref_n1_m",
            "ref_n2_m",
            "ref_n3_m",
            "meas_n1_m",
            "meas_n2_m",
            "meas_n3_m",
            "vel_n1_m_s",
            "vel_n2_m_s",
            "vel_n3_m_s",
            "q0",
            "q1",
            "q2",
            "q3",
            "roll_rad",
            "pitch_rad",
            "yaw_rad",
            "roll_d_rad",
            "pitch_d_rad",
            "yaw_d_rad",
            "omega_b1_rad_s",
            "omega_b2_rad_s",
            "omega_b3_rad_s",
            "omega_est_b1_rad_s",
            "omega_est_b2_rad_s",
            "omega_est_b3_rad_s",
            "thrust_cmd_n",
            "thrust_applied_n",
            "tau_cmd_b1_nm",
            "tau_cmd_b2_nm",
            "tau_cmd_b3_nm",
            "tau_applied_b1_nm",
            "tau_applied_b2_nm",
            "tau_applied_b3_nm",
            "drive1_v",
            "drive2_v",
            "drive3_v",
            "drive4_v",
            "drive1_clipped",
            "drive2_clipped",
            "drive3_clipped",
            "drive4_clipped",
            "phase",
        ]
    }

    /// Values of sample `k` in [`FlapperTelemetry::columns`] order.
    pub fn row(&self, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.t_s[k]);
        for group in [
            &self.pos_world_m,
            &self.pos_ref_m,
            &self.pos_measured_m,
            &self.vel_world_m_s,
        ] {
            out.extend(group.iter().map(|c| c[k]));
        }
        out.extend(self.q_world_from_body.iter().map(|c| c[k]));
        for group in [
            &self.euler_rad,
            &self.euler_d_rad,
            &self.omega_body_rad_s,
            &self.omega_est_rad_s,
        ] {
            out.extend(group.iter().map(|c| c[k]));
        }
        out.push(self.thrust_cmd_n[k]);
        out.push(self.thrust_applied_n[k]);
        out.extend(self.torque_cmd_nm.iter().map(|c| c[k]));
        out.extend(self.torque_applied_nm.iter().map(|c| c[k]));
        out.extend(self.drive_v.iter().map(|c| c[k]));
        out.extend(self.drive_clipped.iter().map(|c| f64::from(c[k])));
        out.push(f64::from(self.phase[k]));
    }

    /// The whole table as CSV: a comment line, the header, the rows.
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(
            w,
            "# aerobat flapping-wing telemetry: simulation results, SI units in the column names; zero-order hold"
        )?;
        writeln!(w, "{}", Self::columns().join(","))?;
        let mut row = Vec::new();
        for k in 0..self.len() {
            self.row(k, &mut row);
            let line: Vec<String> = row.iter().map(|x| format!("{x}")).collect();
            writeln!(w, "{}", line.join(","))?;
        }
        Ok(())
    }
}

/// Resolves and runs `cfg`.
pub fn simulate_flapper(cfg: &FlapperConfig) -> FieldResult<FlapperRun> {
    let r = cfg.resolve()?;
    Ok(run(&r, None).expect("a run without a cancel flag completes"))
}

/// Runs a resolved configuration; `None` when `cancel` was set (checked at
/// every control tick).
pub fn simulate_flapper_resolved(
    r: &ResolvedFlapper,
    cancel: Option<&AtomicBool>,
) -> Option<FlapperRun> {
    run(r, cancel)
}

/// Running sums of the metrics.
#[derive(Default)]
struct Accum {
    hold_n: f64,
    err_sq: Vec3,
    err_norm_sq: f64,
    err_max: Vec3,
    roll_peak: f64,
    pitch_peak: f64,
    tilt_sq: f64,
    osc_sin: f64,
    osc_cos: f64,
    osc_n: f64,
    sat: [f64; MAX_CHANNELS],
    any_sat: f64,
    airborne_n: f64,
    yaw_start: Option<f64>,
    yaw_unwrapped: f64,
    max_alt: f64,
}

fn tilt(q: Quat) -> f64 {
    q.b3_world()[2].clamp(-1.0, 1.0).acos()
}

fn run(r: &ResolvedFlapper, cancel: Option<&AtomicBool>) -> Option<FlapperRun> {
    let cfg = &r.config;
    let v = &r.vehicle;
    let tl = &r.timeline;
    let physics_hz = r.physics_rate_hz;
    let h = 1.0 / physics_hz;
    let dt_c = h * r.steps_per_control as f64;
    let g = cfg.plant.gravity_m_s2;
    let start = cfg.plan.start_m;
    let body = FlapperBody::new(v, &cfg.plant, [start[0], start[1]]);
    let map = WingMap::new(v);
    let max_thrust = map.max_thrust_n();
    let mut mocap = Mocap::new(&cfg.sensors, dt_c, cfg.seed);
    let mut ctl = FlapperController::new(&r.controller, v, g);
    let feasibility = check_flapper(v, &cfg.plant, &cfg.sensors, &r.controller, tl);

    let mut x = [0.0; BODY_STATE_LEN];
    x[0..3].copy_from_slice(&start);
    x[6..10].copy_from_slice(&level(cfg.plan.yaw_rad).0);
    let mut on_ground = start[2] <= 0.0;
    let mut landed = false;
    let mut touchdown: Option<f64> = None;
    let mut exit: Option<FlapperExit> = None;

    let n_tel = (r.steps / r.steps_per_telemetry + 2) as usize;
    let mut tel = FlapperTelemetry::with_capacity(n_tel);
    let mut acc = Accum {
        max_alt: start[2],
        ..Default::default()
    };
    let mut input = BodyInput::default();
    let mut wrench_cmd = [0.0; 4];
    let mut alloc = DriveAllocation {
        drive: [0.0; MAX_CHANNELS],
        clipped: [false; MAX_CHANNELS],
    };
    let mut q_d = level(cfg.plan.yaw_rad);
    let mut est = mocap.estimate(0.0, ([0.0; 3], [0.0; 3], Quat::IDENTITY, [0.0; 3]));
    let mut q_level = level(cfg.plan.yaw_rad);
    let mut last_piece = usize::MAX;
    let mut reference = tl.reference(0.0);
    // Flip bookkeeping: (segment, target, achieved, lowest, hold point).
    let mut flips: Vec<FlipOutcome> = Vec::new();
    let rotations = tl.rotations();
    let w_flap = body.flapping_rad_s;
    let mut rotating_axis: Option<Vec3> = None;

    let mut step: u64 = 0;
    // Steps until the next mocap sample, control tick and telemetry sample
    // (counters: a modulo per step costs more than the rest of the loop's
    // bookkeeping).
    let (mut to_mocap, mut to_control, mut to_telemetry) = (0u64, 0u64, 0u64);
    let step_rot = (w_flap * h).sin_cos();
    let mut yaw_due = false;
    let mut phase = (0.0, 1.0);
    while step < r.steps {
        let t = step as f64 * h;
        let q = Quat([x[6], x[7], x[8], x[9]]);
        let pos = [x[0], x[1], x[2]];
        if to_mocap == 0 {
            to_mocap = r.steps_per_mocap;
            yaw_due = true;
            mocap.capture(t, pos, q);
        }
        if to_control == 0 {
            to_control = r.steps_per_control;
            // The flapping phase, exact at each control tick.
            phase = (w_flap * t).sin_cos();
            if let Some(c) = cancel
                && c.load(Ordering::Relaxed)
            {
                return None;
            }
            let vel = [x[3], x[4], x[5]];
            let omega = [x[10], x[11], x[12]];
            est = mocap.estimate(t, (pos, vel, q, omega));
            reference = tl.reference(t);
            let piece = &tl.pieces[reference.piece];
            if reference.piece != last_piece {
                // Entering a piece: the climb records the level attitude
                // with the measured yaw, which the flip starts from.
                if piece.phase == FlapperPhase::Climb {
                    q_level = super::control::level_heading(est.q.heading());
                }
                if piece.phase == FlapperPhase::Climb
                    && let Some(rot) = rotations.iter().find(|o| o.segment == piece.segment)
                {
                    flips.push(FlipOutcome {
                        segment: piece.segment,
                        target_angle_rad: rot.total_angle_rad,
                        achieved_angle_rad: 0.0,
                        lowest_altitude_m: pos[2],
                        recovered: false,
                    });
                }
                rotating_axis = if piece.phase == FlapperPhase::Flip {
                    rotations
                        .iter()
                        .find(|o| o.segment == piece.segment)
                        .map(|o| o.axis)
                } else {
                    None
                };
                last_piece = reference.piece;
            }
            let cmd = if landed {
                Command::Idle
            } else {
                tl.command_at(&reference, t, max_thrust, q_level)
            };
            let out = ctl.update(&est, &cmd, dt_c);
            wrench_cmd = out.wrench;
            q_d = out.q_d;
            alloc = if cfg.plant.saturate {
                map.allocate(wrench_cmd)
            } else {
                DriveAllocation {
                    drive: map.unclipped(wrench_cmd),
                    clipped: [false; MAX_CHANNELS],
                }
            };
            let applied = map.wrench(&alloc.drive);
            input = BodyInput {
                thrust_n: applied[0],
                torque_nm: [applied[1], applied[2], applied[3]],
            };
            // Metrics at the control rate.
            let airborne = !on_ground;
            if airborne {
                acc.airborne_n += 1.0;
            }
            // The yaw drift is sampled at the motion-capture rate (unwrapping
            // holds below π per sample, 785 rad/s at 250 Hz or faster).
            if airborne && yaw_due {
                yaw_due = false;
                let yaw = q.yaw_zyx();
                match acc.yaw_start {
                    None => {
                        acc.yaw_start = Some(yaw);
                        acc.yaw_unwrapped = yaw;
                    }
                    Some(_) => acc.yaw_unwrapped = unwrap_angle(acc.yaw_unwrapped, yaw),
                }
            }
            let any = alloc.clipped.iter().any(|c| *c);
            for i in 0..MAX_CHANNELS {
                if alloc.clipped[i] {
                    acc.sat[i] += dt_c;
                }
            }
            if any {
                acc.any_sat += dt_c;
            }
            if airborne && !landed && reference.phase.is_hold() {
                let eu = q.euler_zyx();
                let e = [
                    pos[0] - reference.pos_m[0],
                    pos[1] - reference.pos_m[1],
                    pos[2] - reference.pos_m[2],
                ];
                acc.hold_n += 1.0;
                for i in 0..3 {
                    acc.err_sq[i] += e[i] * e[i];
                    acc.err_max[i] = acc.err_max[i].max(e[i].abs());
                }
                acc.err_norm_sq += dot(e, e);
                acc.roll_peak = acc.roll_peak.max(eu[0].abs());
                acc.pitch_peak = acc.pitch_peak.max(eu[1].abs());
                // The flapping-frequency pitch component (2 kHz: 16 or more
                // samples per flapping cycle).
                let (s, c) = phase;
                acc.osc_sin += eu[1] * s;
                acc.osc_cos += eu[1] * c;
                acc.osc_n += 1.0;
                let tl_ = tilt(q);
                acc.tilt_sq += tl_ * tl_;
            }
        }
        if to_telemetry == 0 {
            to_telemetry = r.steps_per_telemetry;
            let phase = if landed {
                FlapperPhase::Landed
            } else {
                reference.phase
            };
            push_sample(
                &mut tel,
                t,
                &x,
                &reference.pos_m,
                &est.pos_m,
                q_d,
                &est.omega_rad_s,
                &wrench_cmd,
                &input,
                &alloc,
                phase,
            );
        }
        if let (Some(axis), Some(f)) = (rotating_axis, flips.last_mut()) {
            f.achieved_angle_rad += dot([x[10], x[11], x[12]], axis) * h;
        }

        // The flapping phase: exact at each control tick (above), advanced
        // by the angle-sum formula (sin and cos of ω_w h) in between.
        if to_control != r.steps_per_control {
            phase = (
                phase.0 * step_rot.1 + phase.1 * step_rot.0,
                phase.1 * step_rot.1 - phase.0 * step_rot.0,
            );
        }
        x = body.step_at_phase(h, phase, &x, &input);
        step += 1;
        to_mocap -= 1;
        to_control -= 1;
        to_telemetry -= 1;
        let t_next = step as f64 * h;
        if let Some(f) = flips.last_mut()
            && matches!(
                reference.phase,
                FlapperPhase::Climb | FlapperPhase::Flip | FlapperPhase::Recover
            )
        {
            f.lowest_altitude_m = f.lowest_altitude_m.min(x[2]);
        }
        acc.max_alt = acc.max_alt.max(x[2]);
        if x[2] <= 0.0 && x[5] <= 0.0 {
            let tilt_at = tilt(Quat([x[6], x[7], x[8], x[9]]));
            if let Some(speed) = ground_contact(
                &mut x,
                !on_ground,
                body.rocking_rate(t_next, input.thrust_n),
            ) {
                touchdown = Some(speed);
                if reference.phase == FlapperPhase::Land {
                    landed = true;
                } else if speed > CRASH_SPEED_M_S || tilt_at > CRASH_TILT_RAD {
                    exit = Some(FlapperExit {
                        status: "crashed".into(),
                        t_s: t_next,
                        reason: format!(
                            "hit the ground at {speed:.2} m/s, tilted {:.0}° during {} (a crash: faster than {CRASH_SPEED_M_S} m/s or tilted more than 60°)",
                            tilt_at.to_degrees(),
                            reference.phase.label()
                        ),
                    });
                }
            }
            on_ground = true;
        } else if x[2] > 0.0 {
            on_ground = false;
        }
        if !x.iter().all(|v| v.is_finite())
            || x[0] * x[0] + x[1] * x[1] + x[2] * x[2] > DIVERGED_DISTANCE_M * DIVERGED_DISTANCE_M
        {
            exit = Some(FlapperExit {
                status: "diverged".into(),
                t_s: t_next,
                reason: format!("the state left {DIVERGED_DISTANCE_M} m or became non-finite"),
            });
        }
        if exit.is_some() {
            break;
        }
    }
    let t_end = step as f64 * h;
    // Recovery: judged at the end of each flip's recovery piece from the
    // telemetry nearest to it.
    for f in &mut flips {
        if let Some(p) = tl
            .pieces
            .iter()
            .find(|p| p.segment == f.segment && p.phase == FlapperPhase::Recover)
        {
            let k = tel.t_s.iter().rposition(|t| *t <= p.end_s - 1e-9);
            let hold = tl.reference(p.end_s - 1e-9).pos_m;
            f.recovered = exit.is_none()
                && t_end >= p.end_s - 1e-9
                && k.is_some_and(|k| {
                    let e = [
                        tel.pos_world_m[0][k] - hold[0],
                        tel.pos_world_m[1][k] - hold[1],
                        tel.pos_world_m[2][k] - hold[2],
                    ];
                    let q = Quat([
                        tel.q_world_from_body[0][k],
                        tel.q_world_from_body[1][k],
                        tel.q_world_from_body[2][k],
                        tel.q_world_from_body[3][k],
                    ]);
                    tel.pos_world_m[2][k] > 0.0 && norm(e) < 0.05 && tilt(q) < 15f64.to_radians()
                });
        }
    }
    let exit = exit.unwrap_or_else(|| FlapperExit {
        status: if landed { "landed" } else { "completed" }.into(),
        t_s: t_end,
        reason: if landed {
            "touched down in the landing and stopped the wings".into()
        } else {
            "the plan ended in flight".into()
        },
    });
    let n = acc.hold_n.max(1.0);
    let metrics = FlapperMetrics {
        hold_s: acc.hold_n * dt_c,
        position_rms_m: acc.err_sq.map(|s| (s / n).sqrt()),
        position_rms_norm_m: (acc.err_norm_sq / n).sqrt(),
        position_max_error_m: acc.err_max,
        roll_peak_deg: acc.roll_peak.to_degrees(),
        pitch_peak_deg: acc.pitch_peak.to_degrees(),
        tilt_rms_deg: (acc.tilt_sq / n).sqrt().to_degrees(),
        flapping_pitch_amplitude_deg: if acc.osc_n > 0.0 {
            (2.0 * (acc.osc_sin * acc.osc_sin + acc.osc_cos * acc.osc_cos).sqrt() / acc.osc_n)
                .to_degrees()
        } else {
            0.0
        },
        saturation_s: acc.sat,
        any_saturation_s: acc.any_sat,
        yaw_drift_deg: acc
            .yaw_start
            .map(|y0| (acc.yaw_unwrapped - y0).to_degrees())
            .unwrap_or(0.0),
        airborne_s: acc.airborne_n * dt_c,
        max_altitude_m: acc.max_alt,
        landed,
        touchdown_speed_m_s: touchdown,
        flips,
    };
    let phases = tl
        .pieces
        .iter()
        .filter(|p| p.start_s < t_end)
        .map(|p| FlapperSpan {
            phase: p.phase,
            label: p.phase.label().to_string(),
            start_s: p.start_s,
            end_s: p.end_s.min(t_end),
        })
        .collect();
    Some(FlapperRun {
        schema_version: FLAPPER_RUN_SCHEMA_VERSION,
        kind: "simulation".into(),
        config: cfg.clone(),
        vehicle: v.clone(),
        controller: r.controller.kind().into(),
        physics_rate_hz: physics_hz,
        channels: map.channel_names().iter().map(|s| s.to_string()).collect(),
        telemetry: tel,
        phases,
        metrics,
        feasibility,
        exit,
    })
}

#[allow(clippy::too_many_arguments)]
fn push_sample(
    tel: &mut FlapperTelemetry,
    t: f64,
    x: &[f64; BODY_STATE_LEN],
    r_d: &Vec3,
    measured: &Vec3,
    q_d: Quat,
    omega_est: &Vec3,
    cmd: &[f64; 4],
    input: &BodyInput,
    alloc: &DriveAllocation,
    phase: FlapperPhase,
) {
    tel.t_s.push(t);
    let q = Quat([x[6], x[7], x[8], x[9]]);
    let e = q.euler_zyx();
    let ed = q_d.euler_zyx();
    for i in 0..3 {
        tel.pos_world_m[i].push(x[i]);
        tel.pos_ref_m[i].push(r_d[i]);
        tel.pos_measured_m[i].push(measured[i]);
        tel.vel_world_m_s[i].push(x[3 + i]);
        tel.euler_rad[i].push(e[i]);
        tel.euler_d_rad[i].push(ed[i]);
        tel.omega_body_rad_s[i].push(x[10 + i]);
        tel.omega_est_rad_s[i].push(omega_est[i]);
        tel.torque_cmd_nm[i].push(cmd[1 + i]);
        tel.torque_applied_nm[i].push(input.torque_nm[i]);
    }
    for i in 0..4 {
        tel.q_world_from_body[i].push(x[6 + i]);
        tel.drive_v[i].push(alloc.drive[i]);
        tel.drive_clipped[i].push(u8::from(alloc.clipped[i]));
    }
    tel.thrust_cmd_n.push(cmd[0]);
    tel.thrust_applied_n.push(input.thrust_n);
    tel.phase.push(phase.code());
}
