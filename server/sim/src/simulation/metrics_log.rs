//! The run's metrics as they accumulate (MODEL.md §4): the performance
//! figure ρ (4.48) continuous and discrete, its RMS, the peak |e_ω| and Θ,
//! altitudes, settling back to hover ([`SETTLE_DEFINITION`]), and the time
//! each motor, each axis of the wrench and the gyro spent saturated.
//!
//! [`SETTLE_DEFINITION`]: crate::analysis::SETTLE_DEFINITION

use crate::analysis::{ManeuverMetrics, Metrics, RhoWindow};
use crate::maneuver::{Phase, Schedule};
use crate::math::{Quat, Vec3, norm};

/// What the truth looks like at one control tick, for the settling check.
#[derive(Debug, Clone, Copy)]
pub(super) struct SettleSample {
    pub(super) t: f64,
    pub(super) pos: Vec3,
    pub(super) vel: Vec3,
    pub(super) q: Quat,
    pub(super) omega: Vec3,
    /// The hover target's altitude, m.
    pub(super) target_altitude_m: f64,
}

/// Per-maneuver and whole-run accumulators.
#[derive(Debug, Clone)]
pub(super) struct MetricsLog {
    rho_window: RhoWindow,
    per: Vec<ManeuverMetrics>,
    start_alt: Vec<f64>,
    rho_sq: Vec<f64>,
    /// |e_ω| at the previous step (trapezoid rule).
    prev_e: f64,
    settle_since: Option<f64>,
    min_alt: f64,
    sat_time: [f64; 4],
    axis_sat_time: [f64; 4],
    pub(super) gyro_clip_time: f64,
}

impl MetricsLog {
    /// Empty figures for every maneuver of `schedule`, starting at altitude
    /// `z0`, ρ over `rho_window` of each maneuver.
    pub(super) fn new(schedule: &Schedule, z0: f64, rho_window: RhoWindow) -> MetricsLog {
        let per = schedule
            .maneuvers
            .iter()
            .enumerate()
            .map(|(i, m)| ManeuverMetrics {
                index: i as u32,
                t0_s: m.maneuver_start,
                tf_s: rho_window.end_s(m),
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
        MetricsLog {
            rho_window,
            per,
            start_alt: vec![z0; schedule.maneuvers.len()],
            rho_sq: vec![0.0; schedule.maneuvers.len()],
            prev_e: 0.0,
            settle_since: None,
            min_alt: z0,
            sat_time: [0.0; 4],
            axis_sat_time: [0.0; 4],
            gyro_clip_time: 0.0,
        }
    }

    /// Maneuver `idx` starts at altitude `z`.
    pub(super) fn start_maneuver(&mut self, idx: usize, z: f64) {
        self.start_alt[idx] = z;
    }

    /// DR-2 starts: settling is timed afresh.
    pub(super) fn start_dr2(&mut self) {
        self.settle_since = None;
    }

    /// One control period `tc` with these motors and these axes
    /// [f, τ1, τ2, τ3] saturated.
    pub(super) fn add_saturation(&mut self, motors: &[bool; 4], axes: &[bool; 4], tc: f64) {
        for i in 0..4 {
            if motors[i] {
                self.sat_time[i] += tc;
            }
            if axes[i] {
                self.axis_sat_time[i] += tc;
            }
        }
    }

    /// Discrete PFM (4.48) on the control sample at `t` of maneuver `idx`
    /// in the aerobatic phases, with the true |e_ω| `e`: Σ_k |e_ω(k)| T_c
    /// over the samples t0 ≤ t_k < tf of the ρ window.
    pub(super) fn add_discrete_pfm(&mut self, idx: usize, t: f64, e: f64, tc: f64) {
        let m = &mut self.per[idx];
        if t < m.tf_s - 1e-12 {
            m.rho_discrete_rad += e * tc;
        }
    }

    /// Settling back to hover in DR-2 of maneuver `idx`
    /// ([`crate::analysis::SETTLE_DEFINITION`]), on control ticks.
    pub(super) fn check_settled(&mut self, idx: usize, schedule: &Schedule, s: &SettleSample) {
        if self.per[idx].settle_time_s.is_some() {
            return;
        }
        let tilt = s.q.b3_world()[2].clamp(-1.0, 1.0).acos();
        let ok = (s.pos[2] - s.target_altitude_m).abs() < 0.1
            && s.vel[2].abs() < 0.1
            && tilt < 5f64.to_radians()
            && norm(s.omega) < 0.5;
        match (ok, self.settle_since) {
            (true, None) => self.settle_since = Some(s.t),
            (true, Some(since)) if s.t - since >= 0.25 - 1e-9 => {
                self.per[idx].settle_time_s = Some(since - schedule.maneuvers[idx].dr1_end)
            }
            (false, _) => self.settle_since = None,
            _ => {}
        }
    }

    /// The continuous figures at every physics step `dt`: ρ (2.75) and the
    /// square integral of (4.49) by the trapezoid rule over the ρ window
    /// `[t0_s, tf_s]` of maneuver `idx`, the peaks over its aerobatic phases
    /// (`in_window`), the altitudes after its start.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn add_step(
        &mut self,
        in_window: bool,
        phase: Phase,
        idx: usize,
        maneuver_start: f64,
        t: f64,
        dt: f64,
        e: f64,
        theta: f64,
        z: f64,
    ) {
        if in_window {
            let m = &mut self.per[idx];
            if t > m.t0_s + 1e-12 && t < m.tf_s + 1e-12 {
                m.rho_rad += 0.5 * (e + self.prev_e) * dt;
                self.rho_sq[idx] += 0.5 * (e * e + self.prev_e * self.prev_e) * dt;
            }
            m.e_omega_max_rad_s = m.e_omega_max_rad_s.max(e);
            m.theta_max_rad = m.theta_max_rad.max(theta);
        }
        self.prev_e = e;
        if matches!(phase, Phase::Maneuver | Phase::Dr1 | Phase::Dr2) && t >= maneuver_start {
            self.per[idx].min_altitude_m = self.per[idx].min_altitude_m.min(z);
        }
        self.min_alt = self.min_alt.min(z);
    }

    /// The altitude `z` of the crash.
    pub(super) fn add_crash_altitude(&mut self, z: f64) {
        self.min_alt = self.min_alt.min(z);
    }

    /// The metrics of a run that ended at `t_end`: only maneuvers that
    /// started count.
    pub(super) fn finish(mut self, schedule: &Schedule, t_end: f64, crashed: bool) -> Metrics {
        let flown = schedule
            .maneuvers
            .iter()
            .filter(|m| m.maneuver_start <= t_end)
            .count();
        self.per.truncate(flown);
        for (i, m) in self.per.iter_mut().enumerate() {
            m.rho_rms = self.rho_sq[i].sqrt();
            if !m.min_altitude_m.is_finite() {
                m.min_altitude_m = self.start_alt[i];
            }
            m.altitude_lost_m = (self.start_alt[i] - m.min_altitude_m).max(0.0);
        }
        Metrics::summarise(
            self.rho_window,
            self.per,
            crashed,
            self.sat_time,
            self.axis_sat_time,
            self.min_alt,
            t_end,
        )
    }
}
