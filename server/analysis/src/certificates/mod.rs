//! Certificates of a run configuration, shared by `aerobat certify` and
//! `POST /api/certify`. Every number here is a **bound** (or a check), not a
//! simulation.
//!
//! - Linear controller (2.12) ([`linear`]): the Proposition 2.5 certificate
//!   (aerobat-lmi) of every sub-rotation of the maneuver, each for its own
//!   flip axis and `ω_d ∈ [0, ω_max]` (Proposition 2.1), with `ρ1, ρ2, ρ3`
//!   (2.59)–(2.61), the decay rate and overshoot of the envelope (2.63),
//!   `ρ_bound` (3.2) and the attitude bound (2.72); a diagnosis (largest
//!   margin `t`, binding block) where one fails. γ (the rescaling
//!   `K = (γJ)⁻¹` of the filter state) is an analysis freedom, not a gain:
//!   the best certificate over the Table 3.1 values γ = 110…230 s⁻¹ (step 10)
//!   is reported, with its γ (or the certificate at one given γ,
//!   [`CertifyOptions::gamma_per_s`]).
//! - Backstepping, adaptive (4.31)–(4.46) and Lyapunov-adaptive
//!   (5.15)–(5.27) ([`hull`]): the hull check (4.26)–(4.27) of `G(t) ≻ 0`
//!   (also (5.17)) with the best diagonal `Q1` (closed form, docs/lmi.md).
//! - Modular (5.34)–(5.48) ([`hull`]): `H(t) ≻ 0` of (5.40) (reconstructed,
//!   docs/lmi.md) with that `Q1` and the controller's `q3`, `K4`.
//! - Geometric: no certificate (`certified: None` and a reason).
//!
//! The envelope over the maneuver window is chained across sub-rotations:
//! on sub-rotation `i` (from `t_i`), (2.63) gives
//! `|e_ω(t)| ≤ √(ρ2,i/ρ1,i) E_i exp(−ρ3,i (t − t_i)/(2ρ2,i))` with `E_i` the
//! bound at `t_i` (`E_0 = |e_ω(t0)|`), and (2.72)/(3.2) add
//! `∫|e_ω|` to `Θ` the same way. The bounds start at `t0`: by default the
//! first maneuver's start, or any time `t0_s` inside a maneuver window of a
//! series (maneuver and DR-1) — e.g. where the simulated error peaks, from
//! the run's `|e_ω(t0)|`, `Θ(t0)` there; the chain then begins with the
//! sub-rotation flown at `t0` and ends with that maneuver's DR-1. These bounds are for the error dynamics
//! (2.21)–(2.22) with the torque applied as commanded; a simulated plant
//! with motor lag, saturation or sensor noise may exceed them.

pub mod hull;
pub mod linear;
pub mod report;

pub use linear::gamma_values;
pub use report::{
    CertifyOptions, CertifyReport, Envelope, KIND, LEGEND, MAX_GAMMA_PER_S, MAX_SAMPLES,
    SegmentCertificate,
};

use aerobat_lmi::ModularWeights;
use aerobat_sim::control::ControllerConfig;
use aerobat_sim::maneuver::ManeuverPlan;
use aerobat_sim::maneuver::Schedule;
use aerobat_sim::{FieldError, FieldResult, ResolvedConfig};

/// The error of a certificate computation, named for the request's `config`.
fn lmi_error(e: aerobat_lmi::LmiError) -> FieldError {
    match e {
        aerobat_lmi::LmiError::BadInput { field, reason } => {
            FieldError::new(format!("config.{field}"), reason, "a certifiable value")
        }
        other => FieldError::new("config", other, "a certifiable configuration"),
    }
}

/// Horizon of each sub-rotation: its duration, the last one with DR-1.
fn segment_horizons(plan: &ManeuverPlan, dr1_s: f64) -> Vec<f64> {
    let n = plan.segments.len();
    plan.segments
        .iter()
        .enumerate()
        .map(|(i, s)| s.profile.duration() + if i + 1 == n { dr1_s } else { 0.0 })
        .collect()
}

/// Certifies (or checks) every sub-rotation of the maneuver of `r` (a
/// configuration resolved once by its front end, [`crate::config::load`])
/// for its aerobatic controller. Errors name the field (`config.…`,
/// `e0_rad_s`, `theta0_rad`, `t0_s`, `horizon_s`, `samples`); a controller
/// without a certificate is an answer (`certified: None`), not an error.
pub fn certify_run(
    r: &ResolvedConfig,
    opts: &CertifyOptions,
    e0_field: &str,
) -> FieldResult<CertifyReport> {
    opts.validate(e0_field)?;
    let cfg = &r.config;
    let plan = cfg
        .maneuver
        .plan()
        .map_err(|e| e.within("config.maneuver"))?;
    let window = plan.duration_s + cfg.flight.dr1_s;
    let schedule = Schedule::new(r, &plan);
    let (index, start, tau0) = bounds_start(&schedule, window, opts.t0_s)?;
    let window_max = window - tau0;
    let horizon = match opts.horizon_s {
        None => window_max,
        Some(h) => aerobat_sim::check_positive("horizon_s", h, window_max, "s")?,
    };
    let horizons = segment_horizons(&plan, cfg.flight.dr1_s);
    let mut report = CertifyReport {
        kind: KIND.into(),
        controller: r.controller.kind().into(),
        method: None,
        certified: None,
        reason: None,
        e_omega0_rad_s: opts.e_omega0_rad_s,
        theta0_rad: opts.theta0_rad,
        maneuver_start_s: start,
        maneuver_index: index,
        t0_s: start + tau0,
        horizon_s: horizon,
        worst_segment: None,
        decay_rate_per_s: None,
        overshoot: None,
        rho_bound_rad: None,
        attitude_bound_rad: None,
        binding_block: None,
        margin: None,
        segments: Vec::new(),
        envelope: None,
    };
    let gains = match &r.controller {
        ControllerConfig::Linear(g) => {
            report.method = Some("proposition_2_5".into());
            linear::certify_linear(
                r,
                g,
                &plan,
                &horizons,
                opts,
                horizon,
                (start, tau0),
                &mut report,
            )?;
            return Ok(report);
        }
        ControllerConfig::Geometric(_) => {
            report.reason = Some(
                "no certificate for this controller: Proposition 2.5 covers the linear controller (2.12) and (4.26)–(4.27)/(5.40) the backstepping and adaptive designs; the geometric controller has none here"
                    .into(),
            );
            return Ok(report);
        }
        ControllerConfig::Backstepping(g) => hull::HullGains::new(g.k1, g.k2, g.lambda_per_s, None),
        ControllerConfig::Adaptive(g) => hull::HullGains::new(g.k1, g.k2, g.lambda_per_s, None),
        ControllerConfig::Lyapunov(g) => hull::HullGains::new(g.k1, g.k2, g.lambda_per_s, None),
        ControllerConfig::Modular(g) => hull::HullGains::new(
            g.k1,
            g.k2,
            g.lambda_per_s,
            Some(ModularWeights { q3: g.q3, k4: g.k4 }),
        ),
    };
    hull::check_hulls(r, &gains, &plan, &horizons, &mut report)?;
    Ok(report)
}

/// The maneuver whose window (maneuver + DR-1, `window` s) holds `t0_s`
/// (default: the first maneuver's start): `(index, maneuver start, t0 − start)`.
fn bounds_start(s: &Schedule, window: f64, t0_s: Option<f64>) -> FieldResult<(usize, f64, f64)> {
    let first = s.maneuvers.first().map_or(0.0, |m| m.maneuver_start);
    let Some(t0) = t0_s else {
        return Ok((0, first, 0.0));
    };
    // Control-rate snapping of the schedule: a t0 read off the run's own
    // time axis may sit a rounding error before the start.
    const EPS: f64 = 1e-9;
    for (i, m) in s.maneuvers.iter().enumerate() {
        let tau = t0 - m.maneuver_start;
        if t0.is_finite() && tau >= -EPS && tau < window - EPS {
            return Ok((i, m.maneuver_start, tau.max(0.0)));
        }
    }
    let windows: Vec<String> = s
        .maneuvers
        .iter()
        .map(|m| {
            format!(
                "{:.4} to {:.4} s",
                m.maneuver_start,
                m.maneuver_start + window
            )
        })
        .collect();
    Err(FieldError::new(
        "t0_s",
        t0,
        format!(
            "a time inside a maneuver window (maneuver and DR-1): {}",
            windows.join(", ")
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolved(text: &str) -> ResolvedConfig {
        crate::config::parse_text(text)
            .expect("the preset parses")
            .resolve()
            .expect("resolves")
    }

    #[test]
    fn the_linear_chain_starts_at_e0_and_only_decays() {
        let r = resolved(include_str!("../../../../assets/presets/triple-flip.json"));
        let opts = CertifyOptions::default();
        let rep = certify_run(&r, &opts, "e0_rad_s").expect("certifies");
        assert_eq!(rep.kind, KIND);
        assert_eq!(rep.method.as_deref(), Some("proposition_2_5"));
        assert_eq!(rep.certified, Some(true));
        assert_eq!(
            rep.segments.len(),
            r.config.maneuver.plan().expect("plan").segments.len()
        );
        let env = rep.envelope.as_ref().expect("certified: an envelope");
        assert_eq!(env.t_s.len(), opts.samples);
        assert_eq!(env.t_s[0], rep.t0_s);
        // (2.63) at t0 is the overshoot times e0, at most.
        let overshoot = rep.overshoot.expect("overshoot");
        assert!(env.e_omega_bound_rad_s[0] <= overshoot * opts.e_omega0_rad_s + 1e-12);
        // (2.72) grows from Θ(t0) and ends at the reported bound.
        let th = &env.attitude_bound_rad;
        assert!(th.windows(2).all(|w| w[1] >= w[0]));
        assert_eq!(th.last().copied(), rep.attitude_bound_rad);
        for s in &rep.segments {
            let g = s.gamma_per_s.expect("γ");
            assert!(gamma_values().any(|v| v == g), "{g}");
        }
    }

    #[test]
    fn the_adaptive_designs_get_their_hull_checks() {
        for (text, method) in [
            (
                include_str!("../../../../assets/presets/gains/backstepping.json"),
                "hull_4_26_4_27",
            ),
            (
                include_str!("../../../../assets/presets/gains/modular.json"),
                "hull_5_40",
            ),
        ] {
            let r = resolved(text);
            let rep = certify_run(&r, &CertifyOptions::default(), "e0_rad_s").expect("checks");
            assert_eq!(rep.method.as_deref(), Some(method));
            assert!(rep.envelope.is_none());
            for s in &rep.segments {
                assert!(s.hull.is_some() && s.q1.is_some(), "{s:?}");
                assert!(!s.certified || s.margin.expect("margin") > 0.0, "{s:?}");
            }
        }
        let r = resolved(include_str!(
            "../../../../assets/presets/gains/geometric.json"
        ));
        let rep = certify_run(&r, &CertifyOptions::default(), "e0_rad_s").expect("answers");
        assert_eq!((rep.method, rep.certified), (None, None));
        assert!(rep.reason.is_some());
    }

    #[test]
    fn options_and_t0_outside_a_window_name_their_field() {
        let r = resolved(include_str!("../../../../assets/presets/triple-flip.json"));
        let bad = CertifyOptions {
            e_omega0_rad_s: -1.0,
            ..CertifyOptions::default()
        };
        assert_eq!(
            certify_run(&r, &bad, "e0").expect_err("negative").field,
            "e0"
        );
        let late = CertifyOptions {
            t0_s: Some(1e6),
            ..CertifyOptions::default()
        };
        assert_eq!(
            certify_run(&r, &late, "e0_rad_s")
                .expect_err("after the run")
                .field,
            "t0_s"
        );
    }
}
