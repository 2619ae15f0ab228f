//! The output of one simulation: column-oriented telemetry, phase spans,
//! metrics and the reason the run ended. Every number in a [`Run`] is a
//! simulation result (`Run::kind == "simulation"`), never a measured or
//! quoted figure.

use serde::{Deserialize, Serialize};

use crate::actuator::{ActuatorInput, AppliedWrench};
use crate::analysis::Metrics;
use crate::maneuver::Phase;
use crate::math::Vec3;
use crate::plant::PlantState;
use crate::sensing::SensorReading;

/// Version of the [`Run`] JSON schema. Bump on any breaking change.
pub const RUN_SCHEMA_VERSION: u32 = 1;

/// The telemetry's time convention, as the CSV export's header states it.
pub const HOLD_CONVENTION: &str = "zero-order hold: the state columns are at t_s; the commanded and applied thrust \
and torque, the rotor thrusts and the clipping flags are the inputs held over [t_s, t_s + one physics step) \
(with the lag and rotor-level truths, the applied values at t_s, which then evolve through the step)";

/// One telemetry column: a name (with its unit in the name), the unit alone,
/// and a description. The CSV header is `name`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub doc: &'static str,
}

/// Time series sampled at the telemetry rate, column-oriented: every vector
/// has the same length (`t_s.len()`). Frames: `_world` is the inertial frame
/// N (n3 up), `_body` the body frame B. Zero-order hold ([`HOLD_CONVENTION`]):
/// the sample at t_k holds the state at t_k and the inputs (commanded and
/// applied thrust and torque, rotor thrusts and clipping) held over
/// [t_k, t_k+1).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Telemetry {
    /// Time since the start of the run, s.
    pub t_s: Vec<f64>,
    /// Position of the centre of mass in N, m (`[n1, n2, n3]`, n3 = altitude).
    pub pos_world_m: [Vec<f64>; 3],
    /// Velocity of the centre of mass in N, m/s.
    pub vel_world_m_s: [Vec<f64>; 3],
    /// Attitude quaternion rotating body to world, scalar first `[q0, q1, q2, q3]`.
    pub q_world_from_body: [Vec<f64>; 4],
    /// True angular velocity in B, rad/s.
    pub omega_body_rad_s: [Vec<f64>; 3],
    /// Gyro reading as the controller saw it (after clipping and noise), rad/s.
    pub gyro_body_rad_s: [Vec<f64>; 3],
    /// Reference angular velocity ω_d in B, rad/s (zero outside the maneuver).
    pub omega_d_body_rad_s: [Vec<f64>; 3],
    /// |e_ω| = |ω − ω_d|₂ from the true ω, rad/s.
    pub e_omega_norm_rad_s: Vec<f64>,
    /// Generalized flipping angle θ_g (2.73)–(2.74) of the current sub-rotation, unwrapped, rad.
    pub flip_angle_rad: Vec<f64>,
    /// Attitude error angle Θ to the ideal frame (2.64)–(2.70), rad (zero outside maneuvers).
    pub attitude_error_rad: Vec<f64>,
    /// Torque commanded by the controller, body frame, N·m.
    pub torque_cmd_body_nm: [Vec<f64>; 3],
    /// Torque applied to the rigid body by the actuator truth model, N·m.
    pub torque_applied_body_nm: [Vec<f64>; 3],
    /// Collective thrust commanded, N.
    pub thrust_cmd_n: Vec<f64>,
    /// Collective thrust applied, N.
    pub thrust_applied_n: Vec<f64>,
    /// Per-rotor thrust, N (rotor-level model: aerodynamic thrust; other models:
    /// the allocation of the applied wrench).
    pub rotor_thrust_n: [Vec<f64>; 4],
    /// 1 where rotor i's command was clipped by the allocator at this sample, else 0.
    pub rotor_saturated: [Vec<u8>; 4],
    /// Flight phase code at each sample ([`Phase::code`]).
    pub phase: Vec<u8>,
}

impl Telemetry {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Names, units and meaning of every scalar column, in CSV order.
    pub fn columns() -> Vec<ColumnInfo> {
        let mut out = Vec::with_capacity(48);
        let c = |name, unit, doc| ColumnInfo { name, unit, doc };
        out.push(c("t_s", "s", "time since the start of the run"));
        for (n, d) in [
            ("pos_n1_m", "n1"),
            ("pos_n2_m", "n2"),
            ("pos_n3_m", "n3 (altitude)"),
        ] {
            out.push(c(n, "m", d));
        }
        for n in ["vel_n1_m_s", "vel_n2_m_s", "vel_n3_m_s"] {
            out.push(c(n, "m/s", "velocity in N"));
        }
        for n in ["q0", "q1", "q2", "q3"] {
            out.push(c(n, "1", "quaternion world_from_body, scalar first"));
        }
        for n in ["omega_b1_rad_s", "omega_b2_rad_s", "omega_b3_rad_s"] {
            out.push(c(n, "rad/s", "true angular velocity in B"));
        }
        for n in ["gyro_b1_rad_s", "gyro_b2_rad_s", "gyro_b3_rad_s"] {
            out.push(c(n, "rad/s", "gyro reading seen by the controller"));
        }
        for n in ["omega_d_b1_rad_s", "omega_d_b2_rad_s", "omega_d_b3_rad_s"] {
            out.push(c(n, "rad/s", "reference angular velocity in B"));
        }
        out.push(c("e_omega_norm_rad_s", "rad/s", "|omega - omega_d|"));
        out.push(c(
            "flip_angle_rad",
            "rad",
            "generalized flipping angle (2.74), unwrapped",
        ));
        out.push(c(
            "attitude_error_rad",
            "rad",
            "attitude error to the ideal frame (2.70)",
        ));
        for n in ["tau_cmd_b1_nm", "tau_cmd_b2_nm", "tau_cmd_b3_nm"] {
            out.push(c(n, "N*m", "commanded torque"));
        }
        for n in [
            "tau_applied_b1_nm",
            "tau_applied_b2_nm",
            "tau_applied_b3_nm",
        ] {
            out.push(c(n, "N*m", "applied torque"));
        }
        out.push(c("thrust_cmd_n", "N", "commanded collective thrust"));
        out.push(c("thrust_applied_n", "N", "applied collective thrust"));
        for n in [
            "rotor1_thrust_n",
            "rotor2_thrust_n",
            "rotor3_thrust_n",
            "rotor4_thrust_n",
        ] {
            out.push(c(n, "N", "rotor thrust"));
        }
        for n in [
            "rotor1_saturated",
            "rotor2_saturated",
            "rotor3_saturated",
            "rotor4_saturated",
        ] {
            out.push(c(n, "1", "1 when the allocator clipped this rotor"));
        }
        out.push(c(
            "phase",
            "code",
            "0 hover, 1 climb, 2 maneuver, 3 DR-1, 4 DR-2",
        ));
        out
    }

    /// Values of sample `k` in the order of [`Telemetry::columns`].
    pub fn row(&self, k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.t_s[k]);
        out.extend(self.pos_world_m.iter().map(|c| c[k]));
        out.extend(self.vel_world_m_s.iter().map(|c| c[k]));
        out.extend(self.q_world_from_body.iter().map(|c| c[k]));
        out.extend(self.omega_body_rad_s.iter().map(|c| c[k]));
        out.extend(self.gyro_body_rad_s.iter().map(|c| c[k]));
        out.extend(self.omega_d_body_rad_s.iter().map(|c| c[k]));
        out.push(self.e_omega_norm_rad_s[k]);
        out.push(self.flip_angle_rad[k]);
        out.push(self.attitude_error_rad[k]);
        out.extend(self.torque_cmd_body_nm.iter().map(|c| c[k]));
        out.extend(self.torque_applied_body_nm.iter().map(|c| c[k]));
        out.push(self.thrust_cmd_n[k]);
        out.push(self.thrust_applied_n[k]);
        out.extend(self.rotor_thrust_n.iter().map(|c| c[k]));
        out.extend(self.rotor_saturated.iter().map(|c| f64::from(c[k])));
        out.push(f64::from(self.phase[k]));
    }

    /// Writes the whole table as CSV: two comment lines (`#`: what the
    /// numbers are and [`HOLD_CONVENTION`]), then the header with units in
    /// the names.
    pub fn write_csv<W: std::io::Write>(&self, mut w: W) -> std::io::Result<()> {
        writeln!(
            w,
            "# aerobat telemetry: simulation results, SI units in the column names"
        )?;
        writeln!(w, "# {HOLD_CONVENTION}")?;
        let cols = Self::columns();
        let header: Vec<&str> = cols.iter().map(|c| c.name).collect();
        writeln!(w, "{}", header.join(","))?;
        let mut row = Vec::with_capacity(cols.len());
        let mut line = String::with_capacity(cols.len() * 12);
        for k in 0..self.len() {
            self.row(k, &mut row);
            line.clear();
            for (i, v) in row.iter().enumerate() {
                if i > 0 {
                    line.push(',');
                }
                use std::fmt::Write as _;
                let _ = write!(line, "{v}");
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }
}

/// A contiguous stretch of one flight phase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct PhaseSpan {
    pub phase: Phase,
    /// Index of the maneuver in a consecutive series (0-based).
    pub maneuver_index: u32,
    pub start_s: f64,
    pub end_s: f64,
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum ExitStatus {
    /// Every phase of every maneuver completed.
    Completed,
    /// The vehicle hit the ground faster than the touch-down threshold.
    Crashed,
    /// The state became non-finite (diverged).
    Diverged,
}

/// Where and when the vehicle hit the ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Crash {
    pub t_s: f64,
    pub pos_world_m: [f64; 3],
    /// Vertical speed at impact (negative: downwards), m/s.
    pub vertical_speed_m_s: f64,
    pub phase: Phase,
    pub maneuver_index: u32,
}

/// The result of one simulation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Run {
    pub schema_version: u32,
    /// Always `"simulation"`: these numbers are computed, not measured.
    pub kind: String,
    pub exit: ExitStatus,
    pub crash: Option<Crash>,
    pub telemetry_rate_hz: f64,
    pub telemetry: Telemetry,
    pub phases: Vec<PhaseSpan>,
    pub metrics: Metrics,
    /// Non-fatal findings (feasibility warnings, saturation, estimator resets).
    pub warnings: Vec<String>,
    /// How the truth flown differs from the nominal vehicle the controllers
    /// were built from, setting by setting (absent: no model error).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub truth: Vec<crate::plant::TruthDeviation>,
    /// The aerobatic controller's internal signals (estimates, filtered
    /// torques, ε) at the telemetry rate during the aerobatic phases; absent
    /// for controllers that expose none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub internals: Option<Internals>,
}

/// Internal signals of the aerobatic controller, column-oriented: `values[k]`
/// is the series of `names[k]` sampled at `t_s`. Units are in the names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Internals {
    /// Controller name (`Controller::name`).
    pub controller: String,
    /// Signal names, as `Controller::internal_names`.
    pub names: Vec<String>,
    /// Sample times, s from the run start.
    pub t_s: Vec<f64>,
    /// One series per name, each `t_s.len()` long.
    pub values: Vec<Vec<f64>>,
}

impl Internals {
    /// Empty series for `names`, each with room for `n` samples.
    pub fn with_capacity(controller: &str, names: &[&str], n: usize) -> Internals {
        Internals {
            controller: controller.to_string(),
            names: names.iter().map(|s| s.to_string()).collect(),
            t_s: Vec::with_capacity(n),
            values: names.iter().map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    /// Appends one sample; `row` must hold one value per name.
    pub fn push(&mut self, t_s: f64, row: &[f64]) {
        self.t_s.push(t_s);
        for (col, v) in self.values.iter_mut().zip(row) {
            col.push(*v);
        }
    }
}

/// One telemetry sample as the step loop records it: a row of [`Telemetry`]
/// (same units and frames).
#[derive(Debug, Clone, Copy, PartialEq)]
struct TelemetryRow {
    t_s: f64,
    pos: Vec3,
    vel: Vec3,
    q: [f64; 4],
    omega: Vec3,
    gyro: Vec3,
    omega_d: Vec3,
    e_norm: f64,
    flip: f64,
    theta: f64,
    torque_cmd: Vec3,
    torque_applied: Vec3,
    thrust_cmd: f64,
    thrust_applied: f64,
    rotor_thrust: [f64; 4],
    saturated: [bool; 4],
    phase: u8,
}

/// Telemetry as it is recorded during a run: whole rows, turned into the
/// columns of [`Telemetry`] once at the end. A row costs one capacity check
/// where forty column pushes cost forty.
#[derive(Debug, Clone)]
pub struct TelemetryRecorder {
    rows: Vec<TelemetryRow>,
}

impl TelemetryRecorder {
    /// Room for `n` samples (no allocation while within it).
    pub fn with_capacity(n: usize) -> TelemetryRecorder {
        TelemetryRecorder {
            rows: Vec::with_capacity(n),
        }
    }

    /// Appends one sample.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn push_sample(
        &mut self,
        t: f64,
        s: &PlantState,
        reading: &SensorReading,
        omega_d: Vec3,
        e_norm: f64,
        flip: f64,
        theta: f64,
        cmd: &ActuatorInput,
        applied: &AppliedWrench,
        saturated: [bool; 4],
        phase: Phase,
    ) {
        self.rows.push(TelemetryRow {
            t_s: t,
            pos: s.pos_world_m(),
            vel: s.vel_world_m_s(),
            q: s.q_world_from_body().0,
            omega: s.omega_body_rad_s(),
            gyro: reading.gyro_rad_s,
            omega_d,
            e_norm,
            flip,
            theta,
            torque_cmd: cmd.torque_nm,
            torque_applied: applied.torque_nm,
            thrust_cmd: cmd.thrust_n,
            thrust_applied: applied.thrust_n,
            rotor_thrust: applied.rotor_thrust_n,
            saturated,
            phase: phase.code(),
        });
    }

    /// Time of the last sample, s.
    pub fn last_t_s(&self) -> Option<f64> {
        self.rows.last().map(|r| r.t_s)
    }

    /// The samples as columns, filled block by block so that each block of
    /// rows is read from the L1 cache by every column.
    pub fn into_telemetry(self) -> Telemetry {
        let n = self.rows.len();
        let v = || Vec::with_capacity(n);
        let mut t = Telemetry {
            t_s: v(),
            pos_world_m: [v(), v(), v()],
            vel_world_m_s: [v(), v(), v()],
            q_world_from_body: [v(), v(), v(), v()],
            omega_body_rad_s: [v(), v(), v()],
            gyro_body_rad_s: [v(), v(), v()],
            omega_d_body_rad_s: [v(), v(), v()],
            e_omega_norm_rad_s: v(),
            flip_angle_rad: v(),
            attitude_error_rad: v(),
            torque_cmd_body_nm: [v(), v(), v()],
            torque_applied_body_nm: [v(), v(), v()],
            thrust_cmd_n: v(),
            thrust_applied_n: v(),
            rotor_thrust_n: [v(), v(), v(), v()],
            rotor_saturated: std::array::from_fn(|_| Vec::with_capacity(n)),
            phase: Vec::with_capacity(n),
        };
        for b in self.rows.chunks(64) {
            t.t_s.extend(b.iter().map(|r| r.t_s));
            for i in 0..3 {
                t.pos_world_m[i].extend(b.iter().map(|r| r.pos[i]));
                t.vel_world_m_s[i].extend(b.iter().map(|r| r.vel[i]));
                t.omega_body_rad_s[i].extend(b.iter().map(|r| r.omega[i]));
                t.gyro_body_rad_s[i].extend(b.iter().map(|r| r.gyro[i]));
                t.omega_d_body_rad_s[i].extend(b.iter().map(|r| r.omega_d[i]));
                t.torque_cmd_body_nm[i].extend(b.iter().map(|r| r.torque_cmd[i]));
                t.torque_applied_body_nm[i].extend(b.iter().map(|r| r.torque_applied[i]));
            }
            for i in 0..4 {
                t.q_world_from_body[i].extend(b.iter().map(|r| r.q[i]));
                t.rotor_thrust_n[i].extend(b.iter().map(|r| r.rotor_thrust[i]));
                t.rotor_saturated[i].extend(b.iter().map(|r| u8::from(r.saturated[i])));
            }
            t.e_omega_norm_rad_s.extend(b.iter().map(|r| r.e_norm));
            t.flip_angle_rad.extend(b.iter().map(|r| r.flip));
            t.attitude_error_rad.extend(b.iter().map(|r| r.theta));
            t.thrust_cmd_n.extend(b.iter().map(|r| r.thrust_cmd));
            t.thrust_applied_n
                .extend(b.iter().map(|r| r.thrust_applied));
            t.phase.extend(b.iter().map(|r| r.phase));
        }
        t
    }
}
