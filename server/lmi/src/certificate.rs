//! The Proposition 2.5 certificate for the linear controller (2.12), the best
//! one for given gains, and the bounds it implies: (2.63), (2.72), (3.2).

use crate::diagnosis::{Diagnosis, diagnose_data};
use crate::error::LmiResult;
use crate::formulation::{BE_BASE, Form, Formulation, KpMode, OmegaMode, P_BASE, R3, Ratio, TAU};
use crate::model::{CertificateInput, Data, SCALE, arr3};
use crate::sdp::read_sym;
use crate::verify::{Margins, Verification, check};
use serde::{Deserialize, Serialize};

/// Which certificate is "best" among the feasible `(P_z, B_z, B_e)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CertificateObjective {
    /// Maximise the guaranteed decay rate `ρ3 / (2ρ2)` of (2.63), exactly
    /// (one Charnes–Cooper SDP of `min ρ2/ρ3`).
    #[default]
    MaxDecay,
    /// Minimise `f0 = ρ2 / (ρ1 + γ0 ρ3)` of (3.4) with weight `γ0` (seconds).
    MinF0 {
        /// The weight `γ0`, s.
        gamma0_s: f64,
    },
}

/// Settings of [`certify`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CertifySettings {
    /// What "best" means.
    #[serde(default)]
    pub objective: CertificateObjective,
    /// Strictness margins of the re-verification.
    #[serde(default)]
    pub margins: Margins,
}

/// `ρ1, ρ2, ρ3` of (2.59)–(2.61), SI (kg·m², kg·m², kg·m²/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Rhos {
    /// `½ min(λ_min J, λ_min P_z)`, kg·m².
    pub rho1: f64,
    /// `½ max(λ_max J, λ_max P_z)`, kg·m².
    pub rho2: f64,
    /// `min` of the smallest eigenvalues of (2.41)–(2.43), kg·m²/s.
    pub rho3: f64,
}

impl Rhos {
    /// Guaranteed decay rate `ρ3 / (2ρ2)` of (2.63), 1/s.
    pub fn decay_rate_per_s(&self) -> f64 {
        self.rho3 / (2.0 * self.rho2)
    }

    /// Overshoot factor `√(ρ2/ρ1)` of (2.63).
    pub fn overshoot(&self) -> f64 {
        (self.rho2 / self.rho1).sqrt()
    }

    /// The (2.63) envelope: `|e_ω(t)| ≤ √(ρ2/ρ1) |e_ω(t0)| exp(−ρ3 (t−t0)/(2ρ2))`,
    /// at `t − t0 = elapsed_s`, rad/s.
    pub fn envelope_rad_s(&self, e_omega0_rad_s: f64, elapsed_s: f64) -> f64 {
        self.overshoot() * e_omega0_rad_s * (-self.decay_rate_per_s() * elapsed_s).exp()
    }

    /// The attitude bound (2.72):
    /// `Θ(t) ≤ Θ(t0) + 2ρ2^{3/2}/(ρ3 ρ1^{1/2}) (1 − exp(−ρ3 (t−t0)/(2ρ2))) |e_ω(t0)|`, rad.
    pub fn attitude_bound_rad(&self, theta0_rad: f64, e_omega0_rad_s: f64, elapsed_s: f64) -> f64 {
        theta0_rad + self.integral_bound(e_omega0_rad_s, elapsed_s)
    }

    /// `ρ_bound` of (3.2): the bound on `∫|e_ω| dt` over `horizon_s`, rad.
    pub fn rho_bound_rad(&self, e_omega0_rad_s: f64, horizon_s: f64) -> f64 {
        self.integral_bound(e_omega0_rad_s, horizon_s)
    }

    fn integral_bound(&self, e0: f64, t: f64) -> f64 {
        let k = 2.0 * self.rho2.powf(1.5) / (self.rho3 * self.rho1.sqrt());
        k * (1.0 - (-self.decay_rate_per_s() * t).exp()) * e0
    }
}

/// Initial condition and horizon for the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BoundsQuery {
    /// `|e_ω(t0)|`, rad/s.
    pub e_omega0_rad_s: f64,
    /// `Θ(t0)`, rad.
    pub theta0_rad: f64,
    /// `t_f − t0`, s.
    pub horizon_s: f64,
}

/// Bounds implied by a certificate for a [`BoundsQuery`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Bounds {
    /// (3.2), rad.
    pub rho_bound_rad: f64,
    /// (2.72) at `t_f`, rad.
    pub attitude_bound_rad: f64,
    /// (2.72) as `t → ∞`, rad.
    pub attitude_bound_sup_rad: f64,
    /// (2.63) at `t_f`, rad/s.
    pub envelope_end_rad_s: f64,
}

/// A certificate of Proposition 2.5, or the reason there is none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Certificate {
    /// The SDP found a candidate *and* it passed the independent check.
    pub certified: bool,
    /// Solver status of the certificate SDP (`Solved`, `PrimalInfeasible`, …).
    pub solver_status: String,
    /// Solver iterations.
    pub iterations: u32,
    /// `ρ1, ρ2, ρ3` of the verified matrices (when a candidate existed).
    pub rhos: Option<Rhos>,
    /// `ρ3/(2ρ2)`, 1/s.
    pub decay_rate_per_s: Option<f64>,
    /// `√(ρ2/ρ1)`.
    pub overshoot: Option<f64>,
    /// `P_z`, kg·m².
    pub p_z: Option<[[f64; 3]; 3]>,
    /// `B_z`, kg·m²/s.
    pub b_z: Option<[[f64; 3]; 3]>,
    /// `B_e`, kg·m²/s.
    pub b_e: Option<[[f64; 3]; 3]>,
    /// The independent eigenvalue check of the candidate.
    pub verification: Option<Verification>,
    /// Margin and failing block, when not certified.
    pub diagnosis: Option<Diagnosis>,
}

impl Certificate {
    /// The bounds (3.2), (2.72), (2.63) for a query; `None` if not certified.
    pub fn bounds(&self, q: &BoundsQuery) -> Option<Bounds> {
        if !self.certified {
            return None;
        }
        let r = self.rhos?;
        Some(Bounds {
            rho_bound_rad: r.rho_bound_rad(q.e_omega0_rad_s, q.horizon_s),
            attitude_bound_rad: r.attitude_bound_rad(q.theta0_rad, q.e_omega0_rad_s, q.horizon_s),
            attitude_bound_sup_rad: r.attitude_bound_rad(
                q.theta0_rad,
                q.e_omega0_rad_s,
                f64::INFINITY,
            ),
            envelope_end_rad_s: r.envelope_rad_s(q.e_omega0_rad_s, q.horizon_s),
        })
    }

    /// The (2.63) envelope at `elapsed_s` after `t0`; `None` if not certified.
    pub fn envelope_rad_s(&self, e_omega0_rad_s: f64, elapsed_s: f64) -> Option<f64> {
        if !self.certified {
            return None;
        }
        Some(self.rhos?.envelope_rad_s(e_omega0_rad_s, elapsed_s))
    }
}

/// Candidate matrices read back from a homogenised solution, scaled units.
pub(crate) struct Candidate {
    pub p: [[f64; 3]; 3],
    pub bz: [[f64; 3]; 3],
    pub be: [[f64; 3]; 3],
    pub k_p: Option<[f64; 3]>,
    pub omega: Option<f64>,
}

pub(crate) fn read_candidate(
    f: &Formulation<'_>,
    x: &[f64],
    homogeneous: bool,
) -> Option<Candidate> {
    let tau = if homogeneous { x[TAU] } else { 1.0 };
    if !(tau.is_finite() && tau > 0.0) {
        return None;
    }
    let inv = 1.0 / tau;
    let p = read_sym(x, P_BASE, inv);
    // B_z = λP_z − r3 I (eliminated, see Formulation::build)
    let mut bz = p.map(|r| r.map(|v| v * f.data.lambda));
    for (i, row) in bz.iter_mut().enumerate() {
        row[i] -= x[R3] * inv;
    }
    let k_p = match f.k_p {
        KpMode::Fixed(_) => None,
        KpMode::Free { .. } => Some([0, 1, 2].map(|i| x[crate::formulation::KP_BASE + i] * inv)),
    };
    Some(Candidate {
        p,
        bz,
        be: read_sym(x, BE_BASE, inv),
        k_p,
        omega: f.omega_var().map(|v| x[v] * inv),
    })
}

/// Computes the best Proposition 2.5 certificate for the given gains.
///
/// Errors only on invalid vehicle/structure inputs; gains that cannot be
/// certified give `certified = false` with a [`Diagnosis`].
pub fn certify(input: &CertificateInput, settings: &CertifySettings) -> LmiResult<Certificate> {
    let data = Data::from_input(input)?;
    if let CertificateObjective::MinF0 { gamma0_s } = settings.objective
        && !(gamma0_s.is_finite() && gamma0_s > 0.0)
    {
        return Err(crate::error::LmiError::BadInput {
            field: "objective.gamma0_s",
            reason: format!("must be finite and > 0 s, got {gamma0_s}"),
        });
    }
    let k_p = input.k_p.map(|k| k * SCALE);
    Ok(certify_data(&data, k_p, settings))
}

pub(crate) fn certify_data(data: &Data, k_p: [f64; 3], settings: &CertifySettings) -> Certificate {
    let margins = settings.margins;
    let f = Formulation {
        data,
        k_p: KpMode::Fixed(k_p),
        omega: OmegaMode::Fixed,
        b_s: None,
        rho1_min: margins.inertia_kg_m2 * SCALE,
        rho3_min: margins.rate_kg_m2_s * SCALE,
        drop_axis: None,
    };
    let ratio = match settings.objective {
        CertificateObjective::MaxDecay => Ratio { w1: 0.0, w3: 1.0 },
        CertificateObjective::MinF0 { gamma0_s } => Ratio {
            w1: 1.0,
            w3: gamma0_s,
        },
    };
    let mut prog = f.build(Form::Homogeneous(ratio));
    // No iterative refinement of the KKT solves: same termination
    // tolerances, ~13 % less time (docs/lmi.md, Performance); the candidate
    // is re-verified below in any case.
    prog.set_refinement(false);
    let out = prog.solve();
    let mut cert = Certificate {
        certified: false,
        solver_status: format!("{:?}", out.status),
        iterations: out.iterations,
        rhos: None,
        decay_rate_per_s: None,
        overshoot: None,
        p_z: None,
        b_z: None,
        b_e: None,
        verification: None,
        diagnosis: None,
    };
    if out.solved()
        && let Some(c) = read_candidate(&f, &out.x, true)
    {
        let chk = check(data, k_p, data.omega_hi, &c.p, &c.bz, &c.be, margins);
        let rhos = Rhos {
            rho1: chk.rho1 / SCALE,
            rho2: chk.rho2 / SCALE,
            rho3: chk.rho3 / SCALE,
        };
        cert.certified = chk.verification.passed;
        cert.rhos = Some(rhos);
        cert.decay_rate_per_s = Some(rhos.decay_rate_per_s());
        cert.overshoot = Some(rhos.overshoot());
        cert.p_z = Some(arr3(&chk.p, 1.0 / SCALE));
        cert.b_z = Some(arr3(&chk.bz, 1.0 / SCALE));
        cert.b_e = Some(arr3(&chk.be, 1.0 / SCALE));
        cert.verification = Some(chk.verification);
    }
    if !cert.certified {
        cert.diagnosis = Some(diagnose_data(data, k_p));
    }
    cert
}

/// Re-verifies a given certificate `(P_z, B_z, B_e)` (SI) for the gains of
/// `input`, independently of any solver: the check every [`certify`] result
/// passes through. Returns the check and the `ρ`s of (2.59)–(2.61).
pub fn verify_certificate(
    input: &CertificateInput,
    p_z: &[[f64; 3]; 3],
    b_z: &[[f64; 3]; 3],
    b_e: &[[f64; 3]; 3],
    margins: &Margins,
) -> LmiResult<(Verification, Rhos)> {
    let data = Data::from_input(input)?;
    let k_p = input.k_p.map(|k| k * SCALE);
    let up = |m: &[[f64; 3]; 3]| m.map(|r| r.map(|v| v * SCALE));
    let chk = check(
        &data,
        k_p,
        data.omega_hi,
        &up(p_z),
        &up(b_z),
        &up(b_e),
        *margins,
    );
    let rhos = Rhos {
        rho1: chk.rho1 / SCALE,
        rho2: chk.rho2 / SCALE,
        rho3: chk.rho3 / SCALE,
    };
    Ok((chk.verification, rhos))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Restricting P_z, B_z, B_e to the block pattern of ½(D_f + D_fᵀ)
    /// (Data::mask) loses nothing: the full 3×3 unknowns give the same best
    /// decay, for the b1 flip (blocks {1}, {2,3}) and an isotropic-ish case.
    #[test]
    fn block_pattern_restriction_is_exact() {
        for (j, axis) in [
            ([1.395e-5, 1.436e-5, 2.173e-5], [1.0, 0.0, 0.0]),
            ([1.6e-5, 1.6e-5, 2.9e-5], [0.0, 0.0, 1.0]),
        ] {
            let data = Data::new(j, axis, [3e-5, 5e-5, 2e-5], 120.0, 160.0, 0.0, 31.0).unwrap();
            assert!(data.mask.iter().flatten().any(|m| !m));
            let mut full = data.clone();
            full.mask = [[true; 3]; 3];
            let kp = [1.5e-3 * SCALE, 8e-4 * SCALE, 6e-4 * SCALE];
            let s = CertifySettings::default();
            let a = certify_data(&data, kp, &s);
            let b = certify_data(&full, kp, &s);
            assert!(a.certified && b.certified);
            let (da, db) = (a.decay_rate_per_s.unwrap(), b.decay_rate_per_s.unwrap());
            assert!((da - db).abs() <= 1e-6 * db, "{da} vs {db}");
        }
    }
}
