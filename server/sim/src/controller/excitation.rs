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
}
