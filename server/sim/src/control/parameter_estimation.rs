//! Pieces shared by the adaptive designs (Chapters 4–5): which axes run the
//! adaptive law, the backstepping terms τ_a, τ̇_a of (4.20)/(4.30), box
//! projection (Chapter 5.3.2) and the least-squares estimator with
//! forgetting, covariance bound and projection (4.41)–(4.45), (5.47)–(5.48).
//! Derivations: docs/adaptive.md.

use serde::{Deserialize, Serialize};

use super::LinearController;
use crate::maneuver::Reference;
use crate::math::{Vec3, add, cross, hadamard, sub};

/// Where a backstepping or adaptive design runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Axes {
    /// Only on the axes of the active flip axis (|a_f,i| ≥ 0.3, Chapter 5.3.2);
    /// the linear controller (2.12) — the same K1, K2, λ, i.e. τ = τ_a — on the others.
    Flip,
    /// On all three body axes.
    #[default]
    All,
}

impl Axes {
    /// Which body axes run the full design for this reference.
    pub fn active(self, r: &Reference) -> [bool; 3] {
        match self {
            Axes::All => [true; 3],
            Axes::Flip => r.axis.map(|a| a.abs() >= 0.3),
        }
    }
}

/// τ_a (4.20) and τ̇_a (4.30) per axis for the torque `tau`, the filter
/// state `v` and gains K1, K2, λ, with τ_d (2.15) and
/// τ̇_d = J ω̈_d + ω̇_d × Jω_d + ω_d × Jω̇_d. `e` = ω − ω_d.
/// Returns (τ_a, τ̇_a, ė) with J ė = τ − τ_d − A_f(ω_d) e − h(e).
#[allow(clippy::too_many_arguments)]
pub(crate) fn backstep_terms(
    j: Vec3,
    e: Vec3,
    v: Vec3,
    tau: Vec3,
    r: &Reference,
    k1: Vec3,
    k2: Vec3,
    lambda: f64,
) -> (Vec3, Vec3) {
    let tau_d = LinearController::reference_torque(j, r.omega_d, r.omega_d_dot);
    let tau_d_dot = add(
        hadamard(j, r.omega_d_ddot),
        add(
            cross(r.omega_d_dot, hadamard(j, r.omega_d)),
            cross(r.omega_d, hadamard(j, r.omega_d_dot)),
        ),
    );
    let a_f_e = add(
        cross(r.omega_d, hadamard(j, e)),
        cross(e, hadamard(j, r.omega_d)),
    );
    let h = cross(e, hadamard(j, e));
    let je_dot = sub(sub(sub(tau, tau_d), a_f_e), h);
    let mut tau_a = [0.0; 3];
    let mut tau_a_dot = [0.0; 3];
    for i in 0..3 {
        tau_a[i] = -k1[i] * e[i] + v[i] + tau_d[i];
        tau_a_dot[i] = -k1[i] * je_dot[i] / j[i] - lambda * v[i] + k2[i] * e[i] + tau_d_dot[i];
    }
    (tau_a, tau_a_dot)
}

/// Exact zero-order-hold step of v̇ = −λ v + K2 e over `dt`.
pub(crate) fn advance_v(v: &mut Vec3, e: Vec3, k2: Vec3, lambda: f64, dt: f64) {
    let phi = (-lambda * dt).exp();
    for i in 0..3 {
        v[i] = phi * v[i] + (1.0 - phi) * k2[i] / lambda * e[i];
    }
}

/// Euclidean projection onto the box [lo, hi] (componentwise clipping). For a
/// diagonal adaptation gain Γ it is also the projection in the Γ⁻¹ metric, so
/// it never increases ½ θ̃ᵀΓ⁻¹θ̃ when θ lies in the box (docs/adaptive.md).
pub fn project_box(theta: &mut [f64], lo: &[f64], hi: &[f64]) {
    for ((t, l), h) in theta.iter_mut().zip(lo).zip(hi) {
        *t = t.clamp(*l, *h);
    }
}

/// Which parameter set the Lyapunov design projects onto.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Projection {
    /// Box clipping, the simplification flown in Chapter 5.3.2.
    #[default]
    Box,
    /// The convex sets S1, S2 of (5.24)–(5.25): superellipsoids inscribed in
    /// the box, g(θ) = Σ_k ((θ_k − c_k)/h_k)^{2n} − 1 ≤ 0, with the
    /// projection operator (5.26)–(5.27).
    Superellipsoid,
}

/// The set g(θ) ≤ 0 of (5.24)–(5.25) for one 3-vector: centre c, half
/// widths h (the box [c − h, c + h]) and exponent 2n.
#[derive(Debug, Clone, Copy)]
pub struct SuperEllipsoid {
    pub c: Vec3,
    pub h: Vec3,
    pub n: u32,
}

impl SuperEllipsoid {
    /// The superellipsoid inscribed in the box [lo, hi].
    pub fn in_box(lo: Vec3, hi: Vec3, n: u32) -> Self {
        SuperEllipsoid {
            c: [
                0.5 * (lo[0] + hi[0]),
                0.5 * (lo[1] + hi[1]),
                0.5 * (lo[2] + hi[2]),
            ],
            h: [
                0.5 * (hi[0] - lo[0]),
                0.5 * (hi[1] - lo[1]),
                0.5 * (hi[2] - lo[2]),
            ],
            n: n.max(1),
        }
    }

    fn x(&self, th: &[f64]) -> Vec3 {
        [0, 1, 2].map(|k| {
            if self.h[k] > 0.0 {
                (th[k] - self.c[k]) / self.h[k]
            } else {
                0.0
            }
        })
    }

    /// g(θ).
    pub fn g(&self, th: &[f64]) -> f64 {
        let p = 2 * self.n as i32;
        self.x(th).iter().map(|x| x.powi(p)).sum::<f64>() - 1.0
    }

    /// The projection operator (5.26)–(5.27) applied to the raw update `y`
    /// (= Γ times the gradient term) with diagonal Γ = `gamma`: y itself if θ
    /// is inside or y points inwards, else y − Γ∇g ∇gᵀy / (∇gᵀΓ∇g).
    pub fn project_rate(&self, th: &[f64], y: &mut [f64], gamma: &[f64]) {
        if self.g(th) < 0.0 {
            return;
        }
        let x = self.x(th);
        let p = 2 * self.n as i32;
        let grad: Vec3 = [0, 1, 2].map(|k| {
            if self.h[k] > 0.0 {
                f64::from(p) * x[k].powi(p - 1) / self.h[k]
            } else {
                0.0
            }
        });
        let gy: f64 = (0..3).map(|k| grad[k] * y[k]).sum();
        if gy <= 0.0 {
            return;
        }
        let ggg: f64 = (0..3).map(|k| grad[k] * gamma[k] * grad[k]).sum();
        if ggg > 0.0 {
            for k in 0..3 {
                y[k] -= gamma[k] * grad[k] * gy / ggg;
            }
        }
    }

    /// After a discrete step: pulls θ radially (in the normalised
    /// coordinates) back onto the boundary if the step left the set.
    pub fn pull_back(&self, th: &mut [f64]) {
        let g1 = self.g(th) + 1.0;
        if g1 <= 1.0 {
            return;
        }
        let s = g1.powf(-1.0 / f64::from(2 * self.n));
        for k in 0..3 {
            th[k] = self.c[k] + s * (th[k] - self.c[k]);
        }
    }
}

/// ψ(x) = x / √(1 + ε² x²) of (5.6)–(5.7).
#[inline]
pub fn psi(x: f64, eps: f64) -> f64 {
    x / (1.0 + eps * eps * x * x).sqrt()
}

/// Least squares with forgetting, covariance bound and box projection, for a
/// parameter vector of length N:
///
/// θ̂̇ = P ε ζ,   Ṗ = β P − P ζ ζᵀ P / m²  (Ṗ's β term dropped while tr P ≥ R0)
///
/// with ε the normalised error computed by the caller. Discretised over one
/// control period T with ζ held: the information update Ṗ⁻¹ = ζζᵀ/m² is
/// integrated exactly (Sherman–Morrison: P⁺ = P − T PζζᵀP/(m² + T ζᵀPζ)),
/// then forgetting P⁺ ← e^{βT} P⁺, so P stays symmetric positive definite for
/// any T; θ̂⁺ = Π(θ̂ + T P⁺ ζ ε) with P⁺ before forgetting and Π the box
/// projection. A step with ζ = 0 changes nothing (no forgetting wind-up).
#[derive(Debug, Clone)]
pub struct Rls<const N: usize> {
    pub theta: [f64; N],
    pub p: [[f64; N]; N],
}

impl<const N: usize> Rls<N> {
    pub fn new(theta0: [f64; N], p0: f64) -> Self {
        let mut p = [[0.0; N]; N];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = p0;
        }
        Rls { theta: theta0, p }
    }

    /// θ̂ᵀζ.
    pub fn predict(&self, zeta: &[f64; N]) -> f64 {
        self.theta.iter().zip(zeta).map(|(a, b)| a * b).sum()
    }

    /// ζᵀPζ.
    pub fn quad(&self, zeta: &[f64; N]) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            for k in 0..N {
                s += zeta[i] * self.p[i][k] * zeta[k];
            }
        }
        s
    }

    /// One step with normalised error `eps` (= (y − θ̂ᵀζ)/m²), normalisation
    /// `m2`, period `dt`, forgetting `beta` (1/s), covariance bound `r0` on tr P.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        zeta: &[f64; N],
        eps: f64,
        m2: f64,
        dt: f64,
        beta: f64,
        r0: f64,
        lo: &[f64; N],
        hi: &[f64; N],
    ) {
        // No information in a zero regressor: neither P (no forgetting
        // wind-up while unexcited) nor θ̂ moves.
        if zeta.iter().all(|z| *z == 0.0) {
            return;
        }
        let mut pz = [0.0; N];
        for i in 0..N {
            pz[i] = (0..N).map(|k| self.p[i][k] * zeta[k]).sum();
        }
        let zpz: f64 = (0..N).map(|i| zeta[i] * pz[i]).sum();
        let den = m2 + dt * zpz;
        for i in 0..N {
            for k in 0..N {
                self.p[i][k] -= dt * pz[i] * pz[k] / den;
            }
        }
        let tr: f64 = (0..N).map(|i| self.p[i][i]).sum();
        if tr < r0 {
            let f = (beta * dt).exp();
            for row in self.p.iter_mut() {
                for x in row.iter_mut() {
                    *x *= f;
                }
            }
        }
        // θ̂ += T P⁺ ζ ε, with P⁺ζ = Pζ m²/(m² + T ζᵀPζ).
        let g = dt * eps * m2 / den;
        for i in 0..N {
            self.theta[i] += g * pz[i];
        }
        project_box(&mut self.theta, lo, hi);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rls_identifies_a_static_linear_model() {
        let truth = [2.0, -1.0, 0.5];
        let mut rls = Rls::<3>::new([0.0; 3], 100.0);
        let lo = [-10.0; 3];
        let hi = [10.0; 3];
        for k in 0..5000 {
            let t = k as f64 * 0.002;
            let zeta = [1.0, (3.0 * t).sin(), (7.0 * t).cos()];
            let y: f64 = truth.iter().zip(&zeta).map(|(a, b)| a * b).sum();
            let m2 = 1.0 + zeta.iter().map(|z| z * z).sum::<f64>();
            let eps = (y - rls.predict(&zeta)) / m2;
            rls.step(&zeta, eps, m2, 0.002, 0.1, 1e4, &lo, &hi);
        }
        for i in 0..3 {
            assert!((rls.theta[i] - truth[i]).abs() < 1e-2, "{:?}", rls.theta);
        }
    }

    #[test]
    fn superellipsoid_projection_stops_outward_motion_on_the_boundary() {
        let s = SuperEllipsoid::in_box([0.0, -1.0, -1.0], [2.0, 1.0, 1.0], 2);
        // On the boundary at θ = c + h e1 = [2, 0, 0]: outward rate removed.
        let th = [2.0, 0.0, 0.0];
        assert!(s.g(&th).abs() < 1e-12);
        let mut y = [1.0, 0.5, 0.0];
        s.project_rate(&th, &mut y, &[1.0, 1.0, 1.0]);
        assert!(y[0].abs() < 1e-12 && (y[1] - 0.5).abs() < 1e-12, "{y:?}");
        // Inward rates pass unchanged; a point outside is pulled back onto g = 0.
        let mut y = [-1.0, 0.0, 0.0];
        s.project_rate(&th, &mut y, &[1.0, 1.0, 1.0]);
        assert_eq!(y, [-1.0, 0.0, 0.0]);
        let mut out = [2.5, 0.8, 0.0];
        s.pull_back(&mut out);
        assert!(s.g(&out).abs() < 1e-9, "{out:?}");
    }

    #[test]
    fn projection_keeps_the_box() {
        let mut rls = Rls::<2>::new([0.0; 2], 1e6);
        let lo = [-1.0, -1.0];
        let hi = [1.0, 1.0];
        rls.step(&[1.0, 1.0], 100.0, 1.0, 0.002, 0.0, 1e9, &lo, &hi);
        assert!(rls.theta.iter().all(|t| t.abs() <= 1.0), "{:?}", rls.theta);
        assert!(rls.theta.iter().any(|t| (t.abs() - 1.0).abs() < 1e-12));
    }
}
