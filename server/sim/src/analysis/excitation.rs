//! Persistent-excitation figures of a run (4.50)–(4.52), Table 4.1.
//!
//! A regressor ζ/m_s ∈ Rⁿ is PE if ϱ2 I ≥ (1/T0) ∫_t^{t+T0} ζζᵀ/m_s² dτ ≥ ϱ1 I
//! for all t (4.50). From samples at interval Δt over the maneuver (indices
//! k0 ≤ k ≤ k1 − T0/Δt) the figures are (4.51)–(4.52):
//!   ϱ1 = min_k λ_min((1/T0) Σ_{window from k} ζζᵀ/m_s² Δt),
//!   ϱ2 = max_k λ_max(same).
//! The adaptive controller exposes ζ/m_s as the internals
//! `zeta{1..6}_over_ms_b{1,2,3}`; [`pe_from_internals`] picks them from a
//! recorded table of internals.

/// T0, ϱ1 and ϱ2 of (4.50)–(4.52).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeFigures {
    pub t0_s: f64,
    pub rho1: f64,
    pub rho2: f64,
    /// Number of windows evaluated.
    pub windows: usize,
}

/// Eigenvalues of a symmetric N×N matrix (cyclic Jacobi), ascending.
pub fn symmetric_eigenvalues<const N: usize>(mut a: [[f64; N]; N]) -> [f64; N] {
    for _sweep in 0..64 {
        let mut off = 0.0;
        for p in 0..N {
            for q in p + 1..N {
                off += a[p][q] * a[p][q];
            }
        }
        let scale: f64 = (0..N).map(|i| a[i][i] * a[i][i]).sum::<f64>() + off;
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                if a[p][q] == 0.0 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..N {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..N {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev = [0.0; N];
    for i in 0..N {
        ev[i] = a[i][i];
    }
    ev.sort_by(f64::total_cmp);
    ev
}

/// (4.51)–(4.52) for samples `x[k]` = ζ(k)/m_s(k) taken every `dt` s, window
/// `t0` s. None when the record is shorter than one window.
pub fn pe_figures<const N: usize>(x: &[[f64; N]], dt: f64, t0: f64) -> Option<PeFigures> {
    let w = (t0 / dt).round() as usize;
    if w == 0 || x.len() < w {
        return None;
    }
    let mut m = [[0.0; N]; N];
    let add = |m: &mut [[f64; N]; N], v: &[f64; N], s: f64| {
        for i in 0..N {
            for k in 0..N {
                m[i][k] += s * v[i] * v[k];
            }
        }
    };
    for v in &x[..w] {
        add(&mut m, v, dt / t0);
    }
    let mut rho1 = f64::INFINITY;
    let mut rho2: f64 = 0.0;
    let mut windows = 0;
    for k in 0..=x.len() - w {
        if k > 0 {
            add(&mut m, &x[k - 1], -dt / t0);
            add(&mut m, &x[k + w - 1], dt / t0);
        }
        let ev = symmetric_eigenvalues(m);
        rho1 = rho1.min(ev[0]);
        rho2 = rho2.max(ev[N - 1]);
        windows += 1;
    }
    Some(PeFigures {
        t0_s: t0,
        rho1,
        rho2,
        windows,
    })
}

/// PE figures of body axis `axis` (0, 1, 2) from a recorded table of the
/// adaptive controller's internals: `names` as from `internal_names`, `rows`
/// one vector of internals per control sample (only the samples of the
/// maneuver), `dt` the control period.
pub fn pe_from_internals(
    names: &[&str],
    rows: &[Vec<f64>],
    axis: usize,
    dt: f64,
    t0: f64,
) -> Option<PeFigures> {
    let mut idx = [0usize; 6];
    for (k, slot) in idx.iter_mut().enumerate() {
        let want = format!("zeta{}_over_ms_b{}", k + 1, axis + 1);
        *slot = names.iter().position(|n| *n == want)?;
    }
    let x: Vec<[f64; 6]> = rows
        .iter()
        .map(|r| {
            let mut v = [0.0; 6];
            for k in 0..6 {
                v[k] = r.get(idx[k]).copied().unwrap_or(0.0);
            }
            v
        })
        .collect();
    pe_figures(&x, dt, t0)
}

/// The PE figures (4.50)–(4.52) of one body axis of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct AxisExcitation {
    /// `"b1"`, `"b2"` or `"b3"`.
    pub axis: String,
    pub t0_s: f64,
    /// ϱ1 of (4.51): the least eigenvalue over the windows.
    pub rho1: f64,
    /// ϱ2 of (4.52): the largest eigenvalue over the windows.
    pub rho2: f64,
    pub windows: usize,
    /// Samples of ζ/m_s used (maneuver phases only).
    pub samples: usize,
}

/// PE figures (4.50)–(4.52) of every body axis whose regressor ζ/m_s
/// (`zeta{1..6}_over_ms_b{i}`) the recorded internals carry, over the
/// samples that fall in `spans` (the maneuver phases, s). The windows of T0
/// = `t0` slide within each span (never across two maneuvers); ϱ1, ϱ2 are
/// the extremes over all of them. `dt` is the sample interval of the record.
/// Empty when the controller exposes no regressor or no span is as long as T0.
pub fn excitation_of_run(
    internals: &crate::simulation::Internals,
    spans: &[(f64, f64)],
    dt: f64,
    t0: f64,
) -> Vec<AxisExcitation> {
    let mut out = Vec::new();
    for axis in 0..3 {
        let mut cols = [0usize; 6];
        let mut found = true;
        for (k, slot) in cols.iter_mut().enumerate() {
            let want = format!("zeta{}_over_ms_b{}", k + 1, axis + 1);
            match internals.names.iter().position(|n| *n == want) {
                Some(i) => *slot = i,
                None => found = false,
            }
        }
        if !found {
            continue;
        }
        let mut best: Option<PeFigures> = None;
        let mut samples = 0;
        for &(t_start, t_end) in spans {
            let x: Vec<[f64; 6]> = internals
                .t_s
                .iter()
                .enumerate()
                .filter(|(_, t)| **t >= t_start - 1e-9 && **t <= t_end + 1e-9)
                .map(|(j, _)| {
                    std::array::from_fn(|k| {
                        internals.values[cols[k]].get(j).copied().unwrap_or(0.0)
                    })
                })
                .collect();
            samples += x.len();
            if let Some(pe) = pe_figures(&x, dt, t0) {
                best = Some(match best {
                    None => pe,
                    Some(b) => PeFigures {
                        t0_s: t0,
                        rho1: b.rho1.min(pe.rho1),
                        rho2: b.rho2.max(pe.rho2),
                        windows: b.windows + pe.windows,
                    },
                });
            }
        }
        if let Some(pe) = best {
            out.push(AxisExcitation {
                axis: format!("b{}", axis + 1),
                t0_s: pe.t0_s,
                rho1: pe.rho1,
                rho2: pe.rho2,
                windows: pe.windows,
                samples,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_matches_a_known_spectrum() {
        let ev = symmetric_eigenvalues([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
        for (a, b) in ev.iter().zip([1.0, 3.0, 5.0]) {
            assert!((a - b).abs() < 1e-12, "{ev:?}");
        }
    }

    #[test]
    fn sines_are_pe_and_a_constant_pair_is_not() {
        let dt = 0.002;
        let x: Vec<[f64; 2]> = (0..1000)
            .map(|k| {
                let t = k as f64 * dt;
                [(10.0 * t).sin(), (10.0 * t).cos()]
            })
            .collect();
        let pe = pe_figures(&x, dt, 0.7).unwrap();
        assert!(pe.rho1 > 0.3 && pe.rho2 < 0.7, "{pe:?}");
        let y: Vec<[f64; 2]> = (0..1000).map(|_| [1.0, 2.0]).collect();
        let pe = pe_figures(&y, dt, 0.7).unwrap();
        assert!(
            pe.rho1.abs() < 1e-9 && (pe.rho2 - 5.0).abs() < 1e-9,
            "{pe:?}"
        );
    }

    #[test]
    fn run_excitation_uses_only_the_spans_and_matches_pe_figures() {
        let dt = 0.002;
        let n = 1000;
        let mut names = Vec::new();
        for k in 1..=6 {
            names.push(format!("zeta{k}_over_ms_b1"));
        }
        names.push("eps_b1".to_string());
        let t_s: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
        let mut values: Vec<Vec<f64>> = (0..7).map(|_| Vec::new()).collect();
        let mut x = Vec::new();
        for &t in &t_s {
            let v: [f64; 6] = std::array::from_fn(|k| ((k as f64 + 1.0) * 7.0 * t).sin());
            for k in 0..6 {
                values[k].push(v[k]);
            }
            values[6].push(0.0);
            if t <= 1.0 + 1e-9 {
                x.push(v);
            }
        }
        let int = crate::simulation::Internals {
            controller: "adaptive".into(),
            names,
            t_s,
            values,
        };
        let out = excitation_of_run(&int, &[(0.0, 1.0)], dt, 0.35);
        assert_eq!(out.len(), 1);
        let want = pe_figures(&x, dt, 0.35).unwrap();
        assert_eq!(out[0].axis, "b1");
        assert_eq!((out[0].rho1, out[0].rho2), (want.rho1, want.rho2));
        assert_eq!(out[0].samples, x.len());
        // A span shorter than T0 gives nothing.
        assert!(excitation_of_run(&int, &[(0.0, 0.2)], dt, 0.35).is_empty());
    }
}
