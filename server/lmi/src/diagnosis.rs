//! Infeasibility diagnosis: by how much, and where, Proposition 2.5 fails.
//!
//! Solves `max t` such that `P_z ⪰ t·s_J·I` and every other block of
//! Proposition 2.5 (the coupling (2.37), (2.41), (2.42), (2.43)) `⪰ t·s_r·I`,
//! over all `(P_z, B_z, B_e)`. The scales make `t` dimensionless:
//! `s_J = mean(diag J)` (kg·m²) and `s_r = mean(|K_P| + λK_I)` (kg·m²/s). The
//! problem is always feasible and bounded (`t·(s_r + s_r) ≤ λ_min(A_e,1)` since
//! the coupling block forces `B_e ⪰ t·s_r I`). `t > 0` exactly when the LMIs
//! are strictly feasible. The *binding* block is the one carrying the largest
//! share of the dual weight at the optimum (the shares sum to one: they are
//! the sensitivities of `t` to each block's right-hand side).

use crate::error::LmiResult;
use crate::formulation::{BE_BASE, BZ_BASE, MarginScales, P_BASE, R1, margin_program};
use crate::model::{CertificateInput, Data, SCALE, mat3};
use crate::sdp::read_sym;
use crate::verify::{BLOCK_NAMES, coupling_matrix, sym_eigs3};
use serde::{Deserialize, Serialize};

/// One block at the max-margin point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BlockMargin {
    /// One of [`BLOCK_NAMES`].
    pub name: String,
    /// Smallest eigenvalue at the max-margin point, SI (kg·m² for `P_z`,
    /// kg·m²/s otherwise).
    pub min_eig: f64,
    /// `min_eig` divided by its scale (dimensionless, comparable to `margin`).
    pub relative: f64,
    /// Share of the dual weight (0…1).
    pub dual_share: f64,
}

/// Result of [`diagnose`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Diagnosis {
    /// Largest dimensionless margin `t`; negative when not certifiable.
    pub margin: f64,
    /// The block that binds (largest dual share).
    pub binding_block: String,
    /// Every block at the max-margin point.
    pub blocks: Vec<BlockMargin>,
    /// `s_J`, kg·m².
    pub inertia_scale_kg_m2: f64,
    /// `s_r`, kg·m²/s.
    pub rate_scale_kg_m2_s: f64,
    /// Solver status of the margin SDP.
    pub solver_status: String,
}

/// Diagnoses the Proposition 2.5 LMIs for the given gains.
pub fn diagnose(input: &CertificateInput) -> LmiResult<Diagnosis> {
    let data = Data::from_input(input)?;
    Ok(diagnose_data(&data, input.k_p.map(|k| k * SCALE)))
}

pub(crate) fn diagnose_data(data: &Data, k_p: [f64; 3]) -> Diagnosis {
    let sc = MarginScales {
        inertia: data.j.iter().sum::<f64>() / 3.0,
        rate: (0..3)
            .map(|i| k_p[i].abs() + data.lambda * data.k_i[i])
            .sum::<f64>()
            / 3.0,
    };
    let sc = MarginScales {
        inertia: sc.inertia,
        rate: if sc.rate > 0.0 { sc.rate } else { 1.0 },
    };
    let (prog, ids) = margin_program(data, k_p, sc);
    let out = prog.solve();
    let status = format!("{:?}", out.status);
    if !out.solved() {
        return Diagnosis {
            margin: f64::NAN,
            binding_block: "unknown".into(),
            blocks: Vec::new(),
            inertia_scale_kg_m2: sc.inertia / SCALE,
            rate_scale_kg_m2_s: sc.rate / SCALE,
            solver_status: status,
        };
    }
    let p = mat3(&read_sym(&out.x, P_BASE, 1.0));
    let bz = mat3(&read_sym(&out.x, BZ_BASE, 1.0));
    let be = mat3(&read_sym(&out.x, BE_BASE, 1.0));
    let c = coupling_matrix(data, &p, &bz, &be);
    let cmin = nalgebra::SymmetricEigen::new(0.5 * (&c + c.transpose()))
        .eigenvalues
        .min();
    let mins = [
        sym_eigs3(&p).0,
        cmin,
        sym_eigs3(&(data.a_e(k_p, data.omega_lo) - be)).0,
        sym_eigs3(&(data.a_e(k_p, data.omega_hi) - be)).0,
        sym_eigs3(&(p * data.lambda - bz)).0,
    ];
    let weights: Vec<f64> = ids
        .iter()
        .enumerate()
        .map(|(k, &id)| out.dual_trace(id) * if k == 0 { sc.inertia } else { sc.rate })
        .collect();
    let total: f64 = weights.iter().map(|w| w.max(0.0)).sum();
    let shares: Vec<f64> = weights
        .iter()
        .map(|w| if total > 0.0 { w.max(0.0) / total } else { 0.0 })
        .collect();
    let mut best = 0;
    for (k, s) in shares.iter().enumerate() {
        if *s > shares[best] {
            best = k;
        }
    }
    let blocks = (0..5)
        .map(|k| {
            let s = if k == 0 { sc.inertia } else { sc.rate };
            BlockMargin {
                name: BLOCK_NAMES[k].to_string(),
                min_eig: mins[k] / SCALE,
                relative: mins[k] / s,
                dual_share: shares[k],
            }
        })
        .collect();
    Diagnosis {
        margin: out.x[R1],
        binding_block: BLOCK_NAMES[best].to_string(),
        blocks,
        inertia_scale_kg_m2: sc.inertia / SCALE,
        rate_scale_kg_m2_s: sc.rate / SCALE,
        solver_status: status,
    }
}
