//! The linear controller's chain (2.12): the best Proposition 2.5
//! certificate over γ of every sub-rotation, its `ρ1, ρ2, ρ3` (2.59)–(2.61),
//! and the bounds (2.63), (2.72), (3.2) chained across sub-rotations from
//! `t0` (see the [module documentation](super)).

use aerobat_lmi::{BoundsQuery, Certificate, CertificateInput, CertifySettings, Rhos, certify};
use aerobat_sim::control::LinearGains;
use aerobat_sim::maneuver::ManeuverPlan;
use aerobat_sim::{FieldError, FieldResult, ResolvedConfig};

use super::{CertifyOptions, CertifyReport, Envelope, LEGEND, SegmentCertificate, lmi_error};

/// The Table 3.1 values of γ.
pub fn gamma_values() -> impl Iterator<Item = f64> {
    (0..13).map(|k| 110.0 + 10.0 * f64::from(k))
}

/// The Proposition 2.5 certificate of every input, in input order, solved on
/// up to `threads` threads ([`CertifyOptions::sdp_threads`]): the 13 γ values
/// of each sub-rotation are independent SDPs, and the live badge waits for
/// all of them.
fn certify_all(inputs: &[CertificateInput], threads: usize) -> Vec<FieldResult<Certificate>> {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(threads)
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
/// Sub-rotations with the same axis and `ω_max` share one certificate (it
/// depends on nothing else), solved once.
fn best_over_gamma(
    r: &ResolvedConfig,
    gains: &LinearGains,
    segments: &[([f64; 3], f64)],
    opts: &CertifyOptions,
) -> FieldResult<Vec<(f64, Certificate)>> {
    let threads = opts.sdp_threads;
    let mut distinct: Vec<([f64; 3], f64)> = Vec::new();
    for s in segments {
        if !distinct.contains(s) {
            distinct.push(*s);
        }
    }
    let gammas: Vec<f64> = match opts.gamma_per_s {
        Some(g) => vec![g],
        None => gamma_values().collect(),
    };
    let inputs: Vec<CertificateInput> = distinct
        .iter()
        .flat_map(|&(axis, omega_max)| {
            gammas.iter().map(move |&gamma| CertificateInput {
                inertia_kg_m2: r.vehicle.inertia_kg_m2,
                flip_axis: axis,
                k_p: gains.k_p,
                k_i: gains.k_i,
                lambda_per_s: gains.lambda_per_s,
                gamma_per_s: gamma,
                omega_max_rad_s: omega_max,
                omega_min_rad_s: 0.0,
            })
        })
        .collect();
    let mut answers = certify_all(&inputs, threads).into_iter();
    let mut best_of = Vec::with_capacity(distinct.len());
    for _ in &distinct {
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
        best_of.push(best.ok_or_else(|| FieldError::new("gamma", "none", "110 to 230 1/s"))?);
    }
    Ok(segments
        .iter()
        .filter_map(|s| distinct.iter().position(|d| d == s))
        .filter_map(|k| best_of.get(k).cloned())
        .collect())
}

fn diag_margin(c: &Certificate) -> f64 {
    c.diagnosis.as_ref().map_or(f64::NEG_INFINITY, |d| d.margin)
}

/// Certifies every sub-rotation of `plan` for the linear gains and fills
/// `report`: segments, worst segment, decay rate, overshoot, (3.2), (2.72)
/// and the sampled envelope when every one is certified.
#[allow(clippy::too_many_arguments)]
pub(super) fn certify_linear(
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
    let best = best_over_gamma(r, gains, &axes, opts)?;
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
