//! Certificates of a run configuration, shared by `aerobat certify` and
//! `POST /api/certify`. Every number here is a **bound** (or a check), not a
//! simulation.
//!
//! - Linear controller (2.12): the Proposition 2.5 certificate (aerobat-lmi)
//!   of every sub-rotation of the maneuver, each for its own flip axis and
//!   `ω_d ∈ [0, ω_max]` (Proposition 2.1), with `ρ1, ρ2, ρ3` (2.59)–(2.61),
//!   the decay rate and overshoot of the envelope (2.63), `ρ_bound` (3.2) and
//!   the attitude bound (2.72); a diagnosis (largest margin `t`, binding
//!   block) where one fails. γ (the rescaling `K = (γJ)⁻¹` of the filter
//!   state) is an analysis freedom, not a gain: the best certificate over the
//!   Table 3.1 values γ = 110…230 s⁻¹ (step 10) is reported, with its γ.
//! - Backstepping, adaptive (4.31)–(4.46) and Lyapunov-adaptive
//!   (5.15)–(5.27): the hull check (4.26)–(4.27) of `G(t) ≻ 0` (also (5.17))
//!   with the best diagonal `Q1` (closed form, docs/lmi.md).
//! - Modular (5.34)–(5.48): `H(t) ≻ 0` of (5.40) (reconstructed, docs/lmi.md)
//!   with that `Q1` and the controller's `q3`, `K4`.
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

use aerobat_lmi::{
    BacksteppingInput, BoundsQuery, Certificate, CertificateInput, CertifySettings, HullCheck,
    ModularWeights, Rhos, best_q1, certify, certify_backstepping, check_modular,
};
use aerobat_sim::controller::{ControllerConfig, LinearGains};
use aerobat_sim::maneuver::ManeuverPlan;
use aerobat_sim::sim::Schedule;
use aerobat_sim::{FieldError, FieldResult, ResolvedConfig, RunConfig};
use serde::Serialize;
use utoipa::ToSchema;

/// Always `"bound"`: computed guarantees, not simulations.
pub const KIND: &str = "bound";

/// Legend of the drawn bounds.
pub const LEGEND: &str = "bound (Prop. 2.5)";

/// Most envelope samples per answer.
pub const MAX_SAMPLES: usize = 5000;

/// The Table 3.1 values of γ.
pub fn gamma_values() -> impl Iterator<Item = f64> {
    (0..13).map(|k| 110.0 + 10.0 * f64::from(k))
}

/// Initial conditions, window and sampling of the bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// `|e_ω(t0)|`, rad/s (field `e0_rad_s`).
    pub e_omega0_rad_s: f64,
    /// `Θ(t0)`, rad (field `theta0_rad`).
    pub theta0_rad: f64,
    /// Start of the bounds from the run start, s (field `t0_s`); default the
    /// first maneuver's start. Must lie in a maneuver window (maneuver + DR-1).
    pub t0_s: Option<f64>,
    /// Window from `t0`, s (field `horizon_s`); default to the end of that
    /// maneuver's DR-1 phase, while the aerobatic controller flies.
    pub horizon_s: Option<f64>,
    /// Envelope samples (field `samples`).
    pub samples: usize,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            e_omega0_rad_s: 1.0,
            theta0_rad: 0.0,
            t0_s: None,
            horizon_s: None,
            samples: 200,
        }
    }
}

impl CertifyOptions {
    /// Checks the options; `e0_field` names `e_omega0_rad_s` (the CLI calls it `e0`).
    pub fn validate(&self, e0_field: &str) -> FieldResult<()> {
        aerobat_sim::error::check_range(e0_field, self.e_omega0_rad_s, 0.0, 100.0, "rad/s")?;
        aerobat_sim::error::check_range(
            "theta0_rad",
            self.theta0_rad,
            0.0,
            std::f64::consts::PI,
            "rad",
        )?;
        if !(2..=MAX_SAMPLES).contains(&self.samples) {
            return Err(FieldError::new(
                "samples",
                self.samples,
                format!("2 to {MAX_SAMPLES}"),
            ));
        }
        Ok(())
    }
}

/// The certificate (or check) of one sub-rotation.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct SegmentCertificate {
    pub segment: usize,
    /// Unit flip axis in B.
    pub axis: [f64; 3],
    pub omega_max_rad_s: f64,
    /// Start relative to the maneuver start, s.
    pub start_s: f64,
    /// Duration covered by this sub-rotation's bounds (the last one includes DR-1), s.
    pub horizon_s: f64,
    pub certified: bool,
    /// γ of the best certificate, 1/s (linear).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gamma_per_s: Option<f64>,
    /// The Proposition 2.5 certificate (linear): `rhos`, `decay_rate_per_s`,
    /// `overshoot`, `P_z`, `B_z`, `B_e`, `verification`, `diagnosis`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub certificate: Option<Certificate>,
    /// (3.2) over this sub-rotation from `|e_ω| = e0_rad_s`, rad (linear, certified).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_bound_rad: Option<f64>,
    /// (2.72) at the end of this sub-rotation from `Θ = theta0_rad`, rad (linear, certified).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attitude_bound_rad: Option<f64>,
    /// The hull check (4.26)–(4.27) or (5.40): both vertices' eigenvalue ranges.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hull: Option<HullCheck>,
    /// The diagonal `Q1` used by the hull check.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q1: Option<[f64; 3]>,
    /// The failing (linear: binding) block, or the hull vertex with the smaller margin.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub binding_block: Option<String>,
    /// Linear, not certified: the diagnosis margin `t` (dimensionless, > 0 iff feasible).
    /// Hull checks: `λ_min/|λ_max|` at the worse vertex (> 0 iff positive definite).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
}

/// Sampled bounds over the maneuver window, on the run's time axis.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Envelope {
    /// `"bound (Prop. 2.5)"`.
    pub label: String,
    /// Time from the run start, s (from `t0`).
    pub t_s: Vec<f64>,
    /// (2.63), chained across sub-rotations, rad/s.
    pub e_omega_bound_rad_s: Vec<f64>,
    /// (2.72), chained across sub-rotations, rad.
    pub attitude_bound_rad: Vec<f64>,
}

/// The certificates of a configuration.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct CertifyReport {
    /// Always `"bound"`.
    pub kind: String,
    /// `controller.kind` of the configuration.
    pub controller: String,
    /// `proposition_2_5`, `hull_4_26_4_27`, `hull_5_40`, or null (no certificate).
    pub method: Option<String>,
    /// Every sub-rotation certified; null when the controller has no certificate.
    pub certified: Option<bool>,
    /// Why there is no certificate (`certified: null`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    pub e_omega0_rad_s: f64,
    pub theta0_rad: f64,
    /// Start of the maneuver whose window holds `t0`, from the run start, s.
    pub maneuver_start_s: f64,
    /// Which maneuver of the series (0-based) the bounds cover.
    pub maneuver_index: usize,
    /// Start of the bounds (`t0`), from the run start, s.
    pub t0_s: f64,
    /// Window of the bounds from t0, s.
    pub horizon_s: f64,
    /// The sub-rotation that decides the answer (smallest decay or margin, or the first failure).
    pub worst_segment: Option<usize>,
    /// Smallest guaranteed decay rate `ρ3/(2ρ2)` over the sub-rotations, 1/s (linear, certified).
    pub decay_rate_per_s: Option<f64>,
    /// Largest overshoot `√(ρ2/ρ1)`, (linear, certified).
    pub overshoot: Option<f64>,
    /// (3.2) over the window, chained, rad (linear, certified).
    pub rho_bound_rad: Option<f64>,
    /// (2.72) at the end of the window, chained, rad (linear, certified).
    pub attitude_bound_rad: Option<f64>,
    /// The failing block of the worst sub-rotation (or its binding hull vertex).
    pub binding_block: Option<String>,
    /// Its margin (see `SegmentCertificate.margin`).
    pub margin: Option<f64>,
    pub segments: Vec<SegmentCertificate>,
    /// Sampled bounds, when every sub-rotation is certified (linear).
    pub envelope: Option<Envelope>,
}

fn lmi_error(e: aerobat_lmi::LmiError) -> FieldError {
    match e {
        aerobat_lmi::LmiError::BadInput { field, reason } => {
            FieldError::new(format!("config.{field}"), reason, "a certifiable value")
        }
        other => FieldError::new("config", other, "a certifiable configuration"),
    }
}

/// Most threads one request solves its certificate SDPs on (the calling one included).
const CERT_THREADS: usize = 2;

/// The Proposition 2.5 certificate of every input, in input order, solved on
/// up to [`CERT_THREADS`] threads: the 13 γ values of each sub-rotation are
/// independent SDPs, and the live badge waits for all of them.
fn certify_all(inputs: &[CertificateInput]) -> Vec<FieldResult<Certificate>> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(CERT_THREADS)
        .min(inputs.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<FieldResult<Certificate>>>> =
        inputs.iter().map(|_| Mutex::new(None)).collect();
    let work = || {
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(input) = inputs.get(i) else { break };
            let c = certify(input, &CertifySettings::default()).map_err(lmi_error);
            if let Ok(mut slot) = slots[i].lock() {
                *slot = Some(c);
            }
        }
    };
    std::thread::scope(|s| {
        let helpers: Vec<_> = (1..workers).map(|_| s.spawn(work)).collect();
        work();
        for h in helpers {
            // A worker that panicked leaves its slots empty: reported below.
            let _ = h.join();
        }
    });
    slots
        .into_iter()
        .map(|m| {
            m.into_inner().ok().flatten().unwrap_or_else(|| {
                Err(FieldError::new(
                    "config",
                    "a certificate worker failed",
                    "a certifiable configuration",
                ))
            })
        })
        .collect()
}

/// The best Proposition 2.5 certificate over γ of every sub-rotation
/// `(axis, ω_max)`: `(γ, certificate)` per sub-rotation, in order.
fn best_over_gamma(
    r: &ResolvedConfig,
    gains: &LinearGains,
    segments: &[([f64; 3], f64)],
) -> FieldResult<Vec<(f64, Certificate)>> {
    let gammas: Vec<f64> = gamma_values().collect();
    let inputs: Vec<CertificateInput> = segments
        .iter()
        .flat_map(|&(axis, omega_max)| {
            gammas.iter().map(move |&gamma| CertificateInput {
                inertia_kg_m2: r.vehicle.inertia_kg_m2,
                flip_axis: axis,
                k_p: gains.kp,
                k_i: gains.ki,
                lambda_per_s: gains.lambda,
                gamma_per_s: gamma,
                omega_max_rad_s: omega_max,
                omega_min_rad_s: 0.0,
            })
        })
        .collect();
    let mut answers = certify_all(&inputs).into_iter();
    let mut out = Vec::with_capacity(segments.len());
    for _ in segments {
        let mut best: Option<(f64, Certificate)> = None;
        for &gamma in &gammas {
            let Some(c) = answers.next() else { break };
            let c = c?;
            let better = match &best {
                None => true,
                Some((_, b)) => match (c.certified, b.certified) {
                    (true, false) => true,
                    (true, true) => {
                        c.decay_rate_per_s.unwrap_or(0.0) > b.decay_rate_per_s.unwrap_or(0.0)
                    }
                    (false, false) => diag_margin(&c) > diag_margin(b),
                    (false, true) => false,
                },
            };
            if better {
                best = Some((gamma, c));
            }
        }
        out.push(best.ok_or_else(|| FieldError::new("gamma", "none", "110 to 230 1/s"))?);
    }
    Ok(out)
}

fn diag_margin(c: &Certificate) -> f64 {
    c.diagnosis.as_ref().map_or(f64::NEG_INFINITY, |d| d.margin)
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

/// Certifies (or checks) every sub-rotation of `cfg`'s maneuver for its
/// aerobatic controller. Errors name the field (`config.…`, `e0_rad_s`,
/// `theta0_rad`, `t0_s`, `horizon_s`, `samples`); a controller without a
/// certificate is an answer (`certified: None`), not an error.
pub fn certify_run(
    cfg: &RunConfig,
    opts: &CertifyOptions,
    e0_field: &str,
) -> FieldResult<CertifyReport> {
    opts.validate(e0_field)?;
    let r = cfg.resolve().map_err(|e| e.within("config"))?;
    let plan = cfg
        .maneuver
        .plan()
        .map_err(|e| e.within("config.maneuver"))?;
    let window = plan.duration_s + cfg.flight.dr1_s;
    let schedule = Schedule::new(&r, &plan);
    let (index, start, tau0) = bounds_start(&schedule, window, opts.t0_s)?;
    let window_max = window - tau0;
    let horizon = match opts.horizon_s {
        None => window_max,
        Some(h) => aerobat_sim::error::check_positive("horizon_s", h, window_max, "s")?,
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
    let hull_gains = match &r.controller {
        ControllerConfig::Linear(g) => {
            report.method = Some("proposition_2_5".into());
            certify_linear(
                &r,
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
        ControllerConfig::Backstepping(g) => (g.k1, g.k2, g.lambda, None),
        ControllerConfig::Adaptive(g) => (g.k1, g.k2, g.lambda, None),
        ControllerConfig::Lyapunov(g) => (g.k1, g.k2, g.lambda, None),
        ControllerConfig::Modular(g) => (
            g.k1,
            g.k2,
            g.lambda,
            Some(ModularWeights { q3: g.q3, k4: g.k4 }),
        ),
    };
    let (k1, k2, lambda, modular) = hull_gains;
    report.method = Some(
        if modular.is_some() {
            "hull_5_40"
        } else {
            "hull_4_26_4_27"
        }
        .into(),
    );
    let names: [&str; 2] = if modular.is_some() {
        ["H(ω_min) (5.40)", "H(ω_max) (5.40)"]
    } else {
        ["G(ω_min) (4.26)", "G(ω_max) (4.27)"]
    };
    for (i, s) in plan.segments.iter().enumerate() {
        let mut inp = BacksteppingInput {
            inertia_kg_m2: r.vehicle.inertia_kg_m2,
            flip_axis: s.axis,
            k1,
            k2,
            q1: [1.0; 3],
            lambda_per_s: lambda,
            omega_max_rad_s: s.profile.omega_max,
            omega_min_rad_s: 0.0,
        };
        let (q1, hull) = match &modular {
            None => certify_backstepping(&inp).map_err(lmi_error)?,
            Some(mw) => {
                inp.q1 = best_q1(&inp);
                (inp.q1, check_modular(&inp, mw).map_err(lmi_error)?)
            }
        };
        let rel = hull
            .vertices
            .map(|v| v.min_eig / v.max_eig.abs().max(f64::MIN_POSITIVE));
        let k = usize::from(rel[1] < rel[0]);
        let binding = hull
            .detail
            .clone()
            .filter(|d| d.contains("must be"))
            .unwrap_or_else(|| names[k].to_string());
        report.segments.push(SegmentCertificate {
            segment: i,
            axis: s.axis,
            omega_max_rad_s: s.profile.omega_max,
            start_s: s.start_s,
            horizon_s: horizons[i],
            certified: hull.certified,
            gamma_per_s: None,
            certificate: None,
            rho_bound_rad: None,
            attitude_bound_rad: None,
            q1: Some(q1),
            binding_block: Some(binding),
            margin: Some(rel[k]),
            hull: Some(hull),
        });
    }
    let worst = report
        .segments
        .iter()
        .min_by(|a, b| a.margin.unwrap_or(0.0).total_cmp(&b.margin.unwrap_or(0.0)));
    if let Some(w) = worst {
        report.worst_segment = Some(w.segment);
        report.binding_block = w.binding_block.clone();
        report.margin = w.margin;
    }
    report.certified = Some(report.segments.iter().all(|s| s.certified));
    Ok(report)
}

#[allow(clippy::too_many_arguments)]
fn certify_linear(
    r: &ResolvedConfig,
    gains: &LinearGains,
    plan: &ManeuverPlan,
    horizons: &[f64],
    opts: &CertifyOptions,
    horizon: f64,
    (start, tau0): (f64, f64),
    report: &mut CertifyReport,
) -> FieldResult<()> {
    let q = |h: f64| BoundsQuery {
        e_omega0_rad_s: opts.e_omega0_rad_s,
        theta0_rad: opts.theta0_rad,
        horizon_s: h,
    };
    let axes: Vec<([f64; 3], f64)> = plan
        .segments
        .iter()
        .map(|s| (s.axis, s.profile.omega_max))
        .collect();
    let best = best_over_gamma(r, gains, &axes)?;
    for ((i, s), (gamma, c)) in plan.segments.iter().enumerate().zip(best) {
        let bounds = c.bounds(&q(horizons[i]));
        let (binding, margin) = match (&c.diagnosis, c.certified) {
            (Some(d), false) => (Some(d.binding_block.clone()), Some(d.margin)),
            _ => (None, None),
        };
        report.segments.push(SegmentCertificate {
            segment: i,
            axis: s.axis,
            omega_max_rad_s: s.profile.omega_max,
            start_s: s.start_s,
            horizon_s: horizons[i],
            certified: c.certified,
            gamma_per_s: Some(gamma),
            rho_bound_rad: bounds.map(|b| b.rho_bound_rad),
            attitude_bound_rad: bounds.map(|b| b.attitude_bound_rad),
            certificate: Some(c),
            hull: None,
            q1: None,
            binding_block: binding,
            margin,
        });
    }
    let all = report.segments.iter().all(|s| s.certified);
    report.certified = Some(all);
    if !all {
        // The failing sub-rotation with the smallest diagnosis margin.
        let worst = report
            .segments
            .iter()
            .filter(|s| !s.certified)
            .min_by(|a, b| {
                a.margin
                    .unwrap_or(f64::NEG_INFINITY)
                    .total_cmp(&b.margin.unwrap_or(f64::NEG_INFINITY))
            });
        if let Some(w) = worst {
            report.worst_segment = Some(w.segment);
            report.binding_block = w.binding_block.clone();
            report.margin = w.margin;
        }
        return Ok(());
    }
    let rhos: Vec<Rhos> = report
        .segments
        .iter()
        .filter_map(|s| s.certificate.as_ref().and_then(|c| c.rhos))
        .collect();
    if rhos.len() != report.segments.len() {
        return Ok(());
    }
    let worst = (0..rhos.len()).min_by(|&a, &b| {
        rhos[a]
            .decay_rate_per_s()
            .total_cmp(&rhos[b].decay_rate_per_s())
    });
    report.worst_segment = worst;
    report.decay_rate_per_s = worst.map(|k| rhos[k].decay_rate_per_s());
    report.overshoot = rhos.iter().map(Rhos::overshoot).reduce(f64::max);
    let starts: Vec<f64> = plan.segments.iter().map(|s| s.start_s).collect();
    let chain = Chain::new(&rhos, &starts, tau0, opts.e_omega0_rad_s, opts.theta0_rad);
    let (_, theta_end) = chain.at(tau0 + horizon);
    report.rho_bound_rad = Some(theta_end - opts.theta0_rad);
    report.attitude_bound_rad = Some(theta_end);
    let n = opts.samples;
    let mut env = Envelope {
        label: LEGEND.into(),
        t_s: Vec::with_capacity(n),
        e_omega_bound_rad_s: Vec::with_capacity(n),
        attitude_bound_rad: Vec::with_capacity(n),
    };
    for k in 0..n {
        let tau = tau0 + horizon * k as f64 / (n - 1) as f64;
        let (e, th) = chain.at(tau);
        env.t_s.push(start + tau);
        env.e_omega_bound_rad_s.push(e);
        env.attitude_bound_rad.push(th);
    }
    report.envelope = Some(env);
    Ok(())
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

/// The bounds chained across sub-rotations (see the module docs): piece `i`
/// starts at `starts[i]` (from the maneuver start) with `|e_ω| ≤ E_i`,
/// `Θ ≤ Θ_i`; pieces before `tau0` are skipped and the one flown at `tau0`
/// starts there, with `(e0, θ0)`.
struct Chain<'a> {
    rhos: &'a [Rhos],
    starts: Vec<f64>,
    /// `(E_i, Θ_i)` at the start of each piece.
    init: Vec<(f64, f64)>,
}

impl<'a> Chain<'a> {
    fn new(rhos: &'a [Rhos], starts: &[f64], tau0: f64, e0: f64, theta0: f64) -> Self {
        let first = starts
            .iter()
            .rposition(|&s| s <= tau0)
            .unwrap_or(0)
            .min(rhos.len().saturating_sub(1));
        let mut starts: Vec<f64> = starts[first..].to_vec();
        if let Some(s) = starts.first_mut() {
            *s = tau0;
        }
        let rhos = &rhos[first..];
        let mut init = Vec::with_capacity(rhos.len());
        let (mut e, mut th) = (e0, theta0);
        for i in 0..rhos.len() {
            init.push((e, th));
            if let Some(&next) = starts.get(i + 1) {
                let dt = next - starts[i];
                // (2.63) and (2.72) at the end of piece i.
                let e_next = rhos[i].envelope_rad_s(e, dt);
                th = rhos[i].attitude_bound_rad(th, e, dt);
                e = e_next;
            }
        }
        Chain { rhos, starts, init }
    }

    /// `(|e_ω| bound (2.63), Θ bound (2.72))` at `tau` after the maneuver start (≥ tau0).
    fn at(&self, tau: f64) -> (f64, f64) {
        let i = self
            .starts
            .iter()
            .rposition(|&s| s <= tau)
            .unwrap_or(0)
            .min(self.rhos.len().saturating_sub(1));
        let (e, th) = self.init[i];
        let dt = (tau - self.starts[i]).max(0.0);
        (
            self.rhos[i].envelope_rad_s(e, dt),
            self.rhos[i].attitude_bound_rad(th, e, dt),
        )
    }
}
