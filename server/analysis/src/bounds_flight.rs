//! The certified bounds against the full simulator: fly a maneuver with a
//! certified gain set of the linear controller (2.12) and compare, at every
//! telemetry sample of the maneuver, `|e_ω(t)|` with the (2.63) envelope and
//! the attitude error `Θ(t)` (2.64)–(2.70) with (2.72).
//!
//! The bounds start from an initial error `e_ω(t0)` with the filter state
//! `v(t0) = 0`. A flight from hover reaches the maneuver with `e_ω ≈ 0`, so
//! the flight gets a kick: over the maneuver's first control period the
//! controller's torque has an extra `J·Δω/T_c` added. At the end of that
//! period (`t1`, a control tick and a telemetry sample) `e_ω(t1)` is whatever
//! the kick made of it (read from the telemetry), and `v(t1)` is the filter's
//! update from `e_ω(t0) ≈ 0`, so the bounds are checked from `t1` with
//! `|e_ω(t1)|` and `Θ(t1)`. From `t1` on the controller is (2.12) unchanged.
//!
//! On the ideal actuator with ideal sensors this is the loop the certificate
//! is for, up to the sampling of the controller; on the rotor plant it is
//! not, and the figures say by how much the bound is off there (a bound for
//! a model, not for the truth).

use aerobat_lmi::{CertificateInput, CertifySettings, Rhos, certify};
use aerobat_sim::control::{ControlInput, Controller, LinearController, LinearGains};
use aerobat_sim::{FieldError, FieldResult, Phase, RunConfig, simulate_with};
use serde::Serialize;

/// A controller (2.12) whose first update after each reset adds `kick` N·m.
struct Kicked {
    inner: LinearController,
    kick_n_m: [f64; 3],
    fresh: bool,
}

impl Controller for Kicked {
    fn name(&self) -> &'static str {
        "linear"
    }

    fn reset(&mut self, input: &ControlInput) {
        self.inner.reset(input);
        self.fresh = true;
    }

    fn update(&mut self, input: &ControlInput) -> [f64; 3] {
        let mut tau = self.inner.update(input);
        if self.fresh {
            for (t, k) in tau.iter_mut().zip(self.kick_n_m) {
                *t += k;
            }
            self.fresh = false;
        }
        tau
    }
}

/// What one flight showed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundFlight {
    /// Guaranteed decay rate `ρ3/(2ρ2)` of the certificate, 1/s.
    pub decay_rate_per_s: f64,
    /// `|e_ω(t1)|`, rad/s.
    pub e_omega0_rad_s: f64,
    /// `Θ(t1)`, rad.
    pub theta0_rad: f64,
    /// Samples compared (from `t1` to the end of the maneuver).
    pub samples: usize,
    /// Largest `|e_ω(t)|` over the (2.63) envelope.
    pub worst_envelope_ratio: f64,
    /// Time after `t1` of that sample, s.
    pub worst_envelope_at_s: f64,
    /// Samples with `|e_ω|` above the envelope.
    pub envelope_exceeded: usize,
    /// Largest `|e_ω|` of the same flight without the kick, rad/s: the
    /// error the sampled loop makes from `e_ω(t0) ≈ 0` (its floor).
    pub floor_rad_s: f64,
    /// Largest `|e_ω(t)|` over the envelope plus that floor.
    pub worst_floored_ratio: f64,
    /// Samples with `|e_ω|` above the envelope plus the floor.
    pub floored_exceeded: usize,
    /// Largest `Θ(t)` over the (2.72) bound.
    pub worst_attitude_ratio: f64,
    /// Samples with `Θ` above (2.72).
    pub attitude_exceeded: usize,
    /// The flight crashed.
    pub crashed: bool,
}

/// The certificate's `ρ`s for `gains` on the resolved vehicle and the
/// maneuver's first flip axis, `None` when Proposition 2.5 does not certify.
pub fn certified_rhos(
    cfg: &RunConfig,
    gains: &LinearGains,
    gamma_per_s: f64,
) -> FieldResult<Option<Rhos>> {
    let vehicle = cfg.vehicle.resolve()?;
    let plan = cfg.maneuver.plan()?;
    let seg = &plan.segments[0];
    let input = CertificateInput {
        inertia_kg_m2: vehicle.inertia_kg_m2,
        flip_axis: seg.axis,
        k_p: gains.k_p,
        k_i: gains.k_i,
        lambda_per_s: gains.lambda_per_s,
        gamma_per_s,
        omega_max_rad_s: seg.profile.omega_max,
        omega_min_rad_s: 0.0,
    };
    let cert = certify(&input, &CertifySettings::default())
        .map_err(|e| FieldError::new("gains", "(certificate)", e.to_string()))?;
    Ok(if cert.certified { cert.rhos } else { None })
}

fn flight(
    cfg: &RunConfig,
    gains: &LinearGains,
    delta_omega_rad_s: [f64; 3],
) -> FieldResult<(aerobat_sim::Run, f64)> {
    let mut cfg = cfg.clone();
    cfg.sim.telemetry_rate_hz = cfg.sim.control_rate_hz;
    cfg.flight.consecutive = 1;
    let r = cfg.resolve()?;
    let tc = 1.0 / cfg.sim.control_rate_hz;
    let j = r.vehicle.inertia_kg_m2;
    let ctrl = Kicked {
        inner: LinearController::new(gains.clone(), j),
        kick_n_m: [0, 1, 2].map(|i| j[i] * delta_omega_rad_s[i] / tc),
        fresh: false,
    };
    Ok((simulate_with(&r, Box::new(ctrl))?, tc))
}

fn maneuver_span(run: &aerobat_sim::Run) -> FieldResult<aerobat_sim::PhaseSpan> {
    run.phases
        .iter()
        .find(|p| p.phase == Phase::Maneuver)
        .copied()
        .ok_or_else(|| FieldError::new("maneuver", "(run)", "a flight that reaches the maneuver"))
}

/// Flies `cfg` (one maneuver; its plant, sensors and rates as given, the
/// telemetry at the control rate) with `gains` and a kick of
/// `delta_omega_rad_s` (the angular-velocity change asked of the first
/// control period), and compares the telemetry with the bounds of `rhos`;
/// the same flight without the kick gives the sampled loop's floor.
pub fn fly_against_bounds(
    cfg: &RunConfig,
    gains: &LinearGains,
    rhos: &Rhos,
    delta_omega_rad_s: [f64; 3],
) -> FieldResult<BoundFlight> {
    let (quiet, _) = flight(cfg, gains, [0.0; 3])?;
    let qs = maneuver_span(&quiet)?;
    let floor = quiet
        .telemetry
        .t_s
        .iter()
        .zip(&quiet.telemetry.e_omega_norm_rad_s)
        .filter(|(t, _)| **t >= qs.start_s && **t <= qs.end_s + 1e-9)
        .map(|(_, e)| *e)
        .fold(0.0, f64::max);
    let (run, tc) = flight(cfg, gains, delta_omega_rad_s)?;
    let span = maneuver_span(&run)?;
    let tel = &run.telemetry;
    let t1 = span.start_s + tc;
    let k1 = tel
        .t_s
        .iter()
        .position(|&t| t >= t1 - 1e-9)
        .ok_or_else(|| FieldError::new("maneuver", "(run)", "telemetry after the kick"))?;
    let (e0, th0, t1) = (
        tel.e_omega_norm_rad_s[k1],
        tel.attitude_error_rad[k1],
        tel.t_s[k1],
    );
    let mut out = BoundFlight {
        decay_rate_per_s: rhos.decay_rate_per_s(),
        e_omega0_rad_s: e0,
        theta0_rad: th0,
        samples: 0,
        worst_envelope_ratio: 0.0,
        worst_envelope_at_s: 0.0,
        envelope_exceeded: 0,
        floor_rad_s: floor,
        worst_floored_ratio: 0.0,
        floored_exceeded: 0,
        worst_attitude_ratio: 0.0,
        attitude_exceeded: 0,
        crashed: run.metrics.crashed,
    };
    // from the sample after t1 (at t1 the bounds hold by construction)
    for k in k1 + 1..tel.len() {
        let t = tel.t_s[k];
        if t > span.end_s + 1e-9 {
            break;
        }
        let dt = t - t1;
        let env = rhos.envelope_rad_s(e0, dt);
        let ratio = tel.e_omega_norm_rad_s[k] / env;
        if ratio > out.worst_envelope_ratio {
            out.worst_envelope_ratio = ratio;
            out.worst_envelope_at_s = dt;
        }
        out.envelope_exceeded += usize::from(ratio > 1.0);
        let floored = tel.e_omega_norm_rad_s[k] / (env + floor);
        out.worst_floored_ratio = out.worst_floored_ratio.max(floored);
        out.floored_exceeded += usize::from(floored > 1.0);
        let th = rhos.attitude_bound_rad(th0, e0, dt);
        let ratio = tel.attitude_error_rad[k] / th;
        out.worst_attitude_ratio = out.worst_attitude_ratio.max(ratio);
        out.attitude_exceeded += usize::from(ratio > 1.0);
        out.samples += 1;
    }
    Ok(out)
}
