//! Stability conditions of the backstepping and adaptive designs:
//! (4.26)–(4.27) (Chapter 4.2.1, also `G(t) ≻ 0` of (5.17)) and the modular
//! design's `H(t) ≻ 0` of (5.40) (Chapter 5.2.2). Pure checks: the gains and
//! Lyapunov weights are given, nothing is solved.
//!
//! With `τ_a = −K1 e_ω + v + τ_d`, `v̇ = −λv + K2 e_ω` (4.20) and
//! `L = ½e_ωᵀJe_ω + ½vᵀQ1v + …` (4.21), the `(e_ω, v)` part of `L̇` is
//! `−[e_ω; v]ᵀ G(t) [e_ω; v]` with
//!
//! ```text
//! G(t) = [[K1 + ½(A_f(ω_d) + A_fᵀ(ω_d)), −½(I + K2ᵀQ1)],
//!         [−½(I + Q1K2),                  λQ1        ]]          (4.25), (5.17)
//! ```
//!
//! (the `λ` of the lower-right block is lost in the seed's text extraction and
//! restored from the derivation: `vᵀQ1 v̇ = −λ vᵀQ1v + vᵀQ1K2 e_ω`). As in
//! Proposition 2.1, `½(A_f + A_fᵀ) = ½(D_f + D_fᵀ) ω_d(t)` lies in the hull of
//! its values at `ω_d = ω_min` (0 for a flip) and `ω_d = ω_max`, so `G(t) ≻ 0`
//! for all `t` iff the two vertex matrices (4.26), (4.27) are `≻ 0`.
//!
//! (5.40), *reconstructed*: with `z = τ − τ_a`, `V2 = L + ½zᵀQ3z`
//! (5.34), `Q3 = q3 I`, and `u` of (5.36)–(5.37), `V̇2 ≤ −xᵀH(t)x + …` for
//! `x = [e_ω; v; z]` (5.38)–(5.39) where the cross term `e_ωᵀz` comes from
//! `J ė_ω = … + (τ − τ_a)` and the `z` block from `−zᵀQ3K4z`:
//!
//! ```text
//! H(t) = [[G(t),            [−½I; 0]],
//!         [[−½I, 0],         Q3 K4  ]]                            (5.40)
//! ```
//!
//! which is affine in `G(t)`, so again the two hull vertices decide.

use crate::error::{LmiError, LmiResult};
use crate::model::{flip_jacobian_sym, unit_axis};
use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Gains and weights of the backstepping / Lyapunov-adaptive design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BacksteppingInput {
    /// Diagonal of `J`, kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Body-fixed flip axis.
    pub flip_axis: [f64; 3],
    /// Diagonal of `K1`, N·m·s/rad.
    pub k1: [f64; 3],
    /// Diagonal of `K2`.
    pub k2: [f64; 3],
    /// Diagonal of `Q1 ≻ 0`.
    pub q1: [f64; 3],
    /// `λ`, 1/s.
    pub lambda_per_s: f64,
    /// `ω_max`, rad/s.
    pub omega_max_rad_s: f64,
    /// `ω_min`, rad/s (0 for a flip).
    #[serde(default)]
    pub omega_min_rad_s: f64,
}

/// Extra weights of the modular design (5.34)–(5.40).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct ModularWeights {
    /// `q3 > 0` of `Q3 = q3 I`.
    pub q3: f64,
    /// Diagonal of `K4 ≻ 0`.
    pub k4: [f64; 3],
}

/// The smallest eigenvalue at one hull vertex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct VertexEig {
    /// `ω_d` at this vertex, rad/s.
    pub omega_rad_s: f64,
    /// Smallest eigenvalue of the vertex matrix.
    pub min_eig: f64,
    /// Largest eigenvalue of the vertex matrix.
    pub max_eig: f64,
}

/// Result of a hull check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct HullCheck {
    /// Both vertices are positive definite with margin
    /// `λ_min > rel_margin · λ_max`, and `Q1 ≻ 0` (and `q3, K4 ≻ 0`).
    pub certified: bool,
    /// The two vertices, `ω_min` first.
    pub vertices: [VertexEig; 2],
    /// Which precondition failed, if any.
    pub detail: Option<String>,
}

/// Relative strictness margin of the hull checks.
pub const HULL_REL_MARGIN: f64 = 1e-12;

fn validate(inp: &BacksteppingInput) -> LmiResult<[f64; 3]> {
    for (i, j) in inp.inertia_kg_m2.iter().enumerate() {
        if !(j.is_finite() && *j > 0.0) {
            return Err(LmiError::BadInput {
                field: "inertia_kg_m2",
                reason: format!("axis {i} must be > 0"),
            });
        }
    }
    let all = inp.k1.iter().chain(&inp.k2).chain(&inp.q1);
    if !all.clone().all(|x| x.is_finite()) || !inp.lambda_per_s.is_finite() {
        return Err(LmiError::BadInput {
            field: "k1",
            reason: "gains must be finite".into(),
        });
    }
    if !(inp.omega_max_rad_s.is_finite() && inp.omega_min_rad_s.is_finite()) {
        return Err(LmiError::BadInput {
            field: "omega_max_rad_s",
            reason: "must be finite".into(),
        });
    }
    unit_axis(inp.flip_axis)
}

/// `G` at `ω_d = omega` (6×6), (4.25)/(5.17).
fn g_matrix(inp: &BacksteppingInput, axis: [f64; 3], omega: f64) -> DMatrix<f64> {
    let s = flip_jacobian_sym(inp.inertia_kg_m2, axis);
    let mut g = DMatrix::zeros(6, 6);
    for i in 0..3 {
        for j in 0..3 {
            g[(i, j)] = s[i][j] * omega;
        }
        g[(i, i)] += inp.k1[i];
        // −½(I + K2ᵀQ1) (diagonal)
        let off = -0.5 * (1.0 + inp.k2[i] * inp.q1[i]);
        g[(i, 3 + i)] = off;
        g[(3 + i, i)] = off;
        g[(3 + i, 3 + i)] = inp.lambda_per_s * inp.q1[i];
    }
    g
}

fn eig_range(m: &DMatrix<f64>) -> (f64, f64) {
    let e = SymmetricEigen::new(0.5 * (m + m.transpose())).eigenvalues;
    (e.min(), e.max())
}

fn hull(
    inp: &BacksteppingInput,
    build: impl Fn(f64) -> DMatrix<f64>,
    pre: Option<String>,
) -> HullCheck {
    let ws = [inp.omega_min_rad_s, inp.omega_max_rad_s];
    let vertices = ws.map(|w| {
        let (lo, hi) = eig_range(&build(w));
        VertexEig {
            omega_rad_s: w,
            min_eig: lo,
            max_eig: hi,
        }
    });
    let pd = vertices
        .iter()
        .all(|v| v.min_eig > HULL_REL_MARGIN * v.max_eig.abs() && v.min_eig > 0.0);
    let detail =
        pre.or_else(|| (!pd).then(|| "a hull vertex is not positive definite".to_string()));
    HullCheck {
        certified: detail.is_none(),
        vertices,
        detail,
    }
}

/// Checks (4.26)–(4.27): both hull vertices of `G(t)` positive definite.
pub fn check_backstepping(inp: &BacksteppingInput) -> LmiResult<HullCheck> {
    let axis = validate(inp)?;
    let pre =
        (!inp.q1.iter().all(|q| *q > 0.0)).then(|| "Q1 must be positive definite".to_string());
    Ok(hull(inp, |w| g_matrix(inp, axis, w), pre))
}

/// Checks `H(t) ≻ 0` of (5.40) at both hull vertices (reconstructed form,
/// see the module docs).
pub fn check_modular(inp: &BacksteppingInput, mw: &ModularWeights) -> LmiResult<HullCheck> {
    let axis = validate(inp)?;
    if !(mw.q3.is_finite() && mw.k4.iter().all(|k| k.is_finite())) {
        return Err(LmiError::BadInput {
            field: "k4",
            reason: "must be finite".into(),
        });
    }
    let pre = if !inp.q1.iter().all(|q| *q > 0.0) {
        Some("Q1 must be positive definite".to_string())
    } else if !(mw.q3 > 0.0 && mw.k4.iter().all(|k| *k > 0.0)) {
        Some("q3 and K4 must be positive".to_string())
    } else {
        None
    };
    let build = |w: f64| {
        let g = g_matrix(inp, axis, w);
        let mut h = DMatrix::zeros(9, 9);
        h.view_mut((0, 0), (6, 6)).copy_from(&g);
        for i in 0..3 {
            h[(i, 6 + i)] = -0.5;
            h[(6 + i, i)] = -0.5;
            h[(6 + i, 6 + i)] = mw.q3 * mw.k4[i];
        }
        h
    };
    Ok(hull(inp, build, pre))
}

/// The best diagonal `Q1` for given `K1, K2, λ`: `q_i = 1/|k2_i|`.
///
/// By the Schur complement on the `λQ1 ≻ 0` block, `G_k ≻ 0` iff
/// `K1 + ½(D_f + D_fᵀ)ω_k − diag(d_i(q_i)) ≻ 0` with
/// `d_i(q) = (1 + k2_i q)² / (4λq)`. Each `d_i` depends only on `q_i` and the
/// same `diag(d)` enters both vertices, so the `q` that minimises every
/// `d_i` is best in the Loewner order for both at once: `q_i = 1/k2_i` gives
/// `d_i = k2_i/λ` for `k2_i > 0` (the seed's case), `q_i = −1/k2_i` gives
/// `d_i = 0` for `k2_i < 0`. For `k2_i = 0`, `d_i = 1/(4λq)` has no minimiser;
/// `q_i = 1e6/λ` is returned (`d_i = 2.5e-7`). So (4.26)–(4.27) hold for
/// *some* diagonal `Q1` iff they hold for this one.
pub fn best_q1(inp: &BacksteppingInput) -> [f64; 3] {
    inp.k2.map(|k| {
        if k != 0.0 {
            1.0 / k.abs()
        } else {
            1e6 / inp.lambda_per_s.abs().max(1e-300)
        }
    })
}

/// Searches the diagonal `Q1` (ignoring `inp.q1`) that satisfies
/// (4.26)–(4.27) if any does ([`best_q1`]), and checks it. Returns the `Q1`
/// and the check.
pub fn certify_backstepping(inp: &BacksteppingInput) -> LmiResult<([f64; 3], HullCheck)> {
    let mut with = inp.clone();
    with.q1 = best_q1(inp);
    let check = check_backstepping(&with)?;
    Ok((with.q1, check))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> BacksteppingInput {
        BacksteppingInput {
            inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
            flip_axis: [1.0, 0.0, 0.0],
            k1: [2e-3; 3],
            k2: [1.0; 3],
            q1: [1.0; 3],
            lambda_per_s: 100.0,
            omega_max_rad_s: 32.0,
            omega_min_rad_s: 0.0,
        }
    }

    /// Per axis (no D_f coupling) the 2×2 block [[k1, −½(1+k2q1)], [·, λq1]]
    /// is PD iff k1 λ q1 > ¼(1 + k2 q1)²: here 2e-3·100 = 0.2 < ¼·4 = 1 fails,
    /// and k1 = 2e-2 gives 2 > 1, passes.
    #[test]
    fn scalar_condition_by_hand() {
        let mut inp = base();
        assert!(!check_backstepping(&inp).unwrap().certified);
        inp.k1 = [2e-2; 3];
        let c = check_backstepping(&inp).unwrap();
        assert!(c.certified, "{c:?}");
        // λ min of [[a, b],[b, d]] = (a+d)/2 − sqrt(((a−d)/2)² + b²) at ω = 0, axis 1
        let (a, b, d) = (2e-2, -1.0, 100.0);
        let lmin = (a + d) / 2.0 - (((a - d) / 2.0f64).powi(2) + b * b).sqrt();
        assert!(c.vertices[0].min_eig <= lmin + 1e-12);
        // the modular H adds −½ couplings to e_ω: needs a big enough q3 K4
        let weak = ModularWeights {
            q3: 1.0,
            k4: [1e-3; 3],
        };
        assert!(!check_modular(&inp, &weak).unwrap().certified);
        let strong = ModularWeights {
            q3: 1.0,
            k4: [1e3; 3],
        };
        assert!(check_modular(&inp, &strong).unwrap().certified);
        inp.q1 = [-1.0; 3];
        assert!(!check_backstepping(&inp).unwrap().certified);
    }

    /// Any diagonal Q1 that certifies implies best_q1 certifies, with a
    /// margin at least as large after the Schur reduction; and best_q1 meets
    /// the closed form K1 + Sω − diag(k2/λ) ≻ 0.
    #[test]
    fn best_q1_dominates_random_q1() {
        let mut inp = base();
        inp.flip_axis = [1.0, 1.0, 0.0];
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let mut any = 0;
        for _ in 0..300 {
            inp.k1 = [0, 1, 2].map(|_| 5e-3 + 3e-2 * rnd());
            inp.k2 = [0, 1, 2].map(|_| 0.1 + 2.0 * rnd());
            let k2 = inp.k2;
            inp.q1 = [0, 1, 2].map(|i| 10f64.powf(-0.5 + rnd()) / k2[i]);
            let (q, best) = certify_backstepping(&inp).unwrap();
            let given = check_backstepping(&inp).unwrap();
            if given.certified {
                any += 1;
                assert!(
                    best.certified,
                    "{inp:?} certified with q1 but not with {q:?}"
                );
            }
            // closed form at both vertices
            let s = flip_jacobian_sym(inp.inertia_kg_m2, unit_axis(inp.flip_axis).unwrap());
            let closed = [inp.omega_min_rad_s, inp.omega_max_rad_s].iter().all(|&w| {
                let m = nalgebra::Matrix3::from_fn(|i, j| {
                    s[i][j] * w
                        + if i == j {
                            inp.k1[i] - inp.k2[i] / inp.lambda_per_s
                        } else {
                            0.0
                        }
                });
                SymmetricEigen::new(m).eigenvalues.min() > 1e-12
            });
            assert_eq!(closed, best.certified, "{inp:?}");
        }
        assert!(any > 10, "{any}");
    }
}
