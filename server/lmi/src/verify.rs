//! Independent re-verification of a Proposition 2.5 certificate in f64, with
//! nalgebra's symmetric eigenvalue solver, outside the SDP solver.
//!
//! The solver's answer is only a candidate. This module recomputes the
//! eigenvalues of every block from `(P_z, B_z, B_e)`, first *repairs* a
//! coupling block (2.37) that the interior-point method left a hair below
//! zero (adding `δI` to both `B_z` and `B_e` adds `δI` to the coupling block
//! and takes `δ` off the three strict blocks, which stays a valid certificate
//! when they had room), then requires every strict block (`P_z`, (2.41),
//! (2.42), (2.43)) to clear its strictness margin. `ρ1, ρ2, ρ3` are then the
//! exact (2.59)–(2.61) of the verified matrices, not the solver's epigraph
//! variables.

use crate::model::{Data, SCALE, mat3};
use nalgebra::{DMatrix, Matrix3, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// Names of the LMI blocks of Proposition 2.5, in a fixed order.
pub const BLOCK_NAMES: [&str; 5] = ["P_z", "coupling", "A_e1-B_e", "A_e2-B_e", "A_z-B_z"];

/// Strictness margins of the re-verification, SI units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(deny_unknown_fields)]
pub struct Margins {
    /// `λ_min(P_z)` must exceed this, kg·m². Default 1e-12 (1e-7 of a
    /// Crazyflie's inertia).
    pub inertia_kg_m2: f64,
    /// `λ_min` of (2.41)–(2.43) must exceed this, kg·m²/s. Default 1e-10.
    pub rate_kg_m2_s: f64,
}

impl Default for Margins {
    fn default() -> Self {
        Self {
            inertia_kg_m2: 1e-12,
            rate_kg_m2_s: 1e-10,
        }
    }
}

/// The smallest and largest eigenvalue of one block, SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct BlockEig {
    /// One of [`BLOCK_NAMES`].
    pub name: String,
    /// Smallest eigenvalue.
    pub min_eig: f64,
    /// Largest eigenvalue.
    pub max_eig: f64,
}

/// Outcome of the independent check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct Verification {
    /// Every block passed with its margin.
    pub passed: bool,
    /// The block that failed, when one did.
    pub failed_block: Option<String>,
    /// `δ` added to `B_z` and `B_e` to make the coupling block PSD, kg·m²/s.
    pub coupling_repair_kg_m2_s: f64,
    /// Eigenvalue ranges after the repair.
    pub blocks: Vec<BlockEig>,
}

pub(crate) fn sym_eigs3(m: &Matrix3<f64>) -> (f64, f64) {
    let s = 0.5 * (m + m.transpose());
    let e = SymmetricEigen::new(s).eigenvalues;
    (e.min(), e.max())
}

fn sym_eigs_dyn(m: &DMatrix<f64>) -> (f64, f64) {
    let s = 0.5 * (m + m.transpose());
    let e = SymmetricEigen::new(s).eigenvalues;
    (e.min(), e.max())
}

/// The coupling matrix (2.37), `z` first.
pub(crate) fn coupling_matrix(
    data: &Data,
    p: &Matrix3<f64>,
    bz: &Matrix3<f64>,
    be: &Matrix3<f64>,
) -> DMatrix<f64> {
    let aze = data.a_ze(p);
    let mut m = DMatrix::zeros(6, 6);
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = bz[(i, j)];
            m[(3 + i, 3 + j)] = be[(i, j)];
            m[(i, 3 + j)] = -0.5 * aze[(i, j)];
            m[(3 + j, i)] = -0.5 * aze[(i, j)];
        }
    }
    m
}

/// Verified matrices and quantities, scaled units.
#[derive(Debug, Clone)]
pub(crate) struct Checked {
    pub p: Matrix3<f64>,
    pub bz: Matrix3<f64>,
    pub be: Matrix3<f64>,
    pub rho1: f64,
    pub rho2: f64,
    pub rho3: f64,
    pub verification: Verification,
}

/// Re-verifies `(P_z, B_z, B_e)` (scaled, symmetrised here) for the scaled
/// `K_P` and `ω ∈ [data.omega_lo, omega_hi]`; the report is in SI.
pub(crate) fn check(
    data: &Data,
    k_p: [f64; 3],
    omega_hi: f64,
    p: &[[f64; 3]; 3],
    bz: &[[f64; 3]; 3],
    be: &[[f64; 3]; 3],
    margins: Margins,
) -> Checked {
    let unscale = 1.0 / SCALE;
    let sym = |m: &[[f64; 3]; 3]| {
        let m = mat3(m);
        0.5 * (m + m.transpose())
    };
    let p = sym(p);
    let mut bz = sym(bz);
    let mut be = sym(be);
    // Repair the coupling block.
    let (cmin, _) = sym_eigs_dyn(&coupling_matrix(data, &p, &bz, &be));
    let mut delta = 0.0;
    if cmin.is_nan() || cmin < 0.0 {
        // a little more than needed, against the eigenvalue solver's own error
        let scale_c = bz.abs().max().max(be.abs().max()).max(1.0);
        delta = -cmin + 1e-13 * scale_c;
        if !delta.is_finite() {
            delta = f64::INFINITY;
        }
        bz += Matrix3::identity() * delta;
        be += Matrix3::identity() * delta;
    }
    let c = coupling_matrix(data, &p, &bz, &be);
    let e_p = sym_eigs3(&p);
    let e_c = sym_eigs_dyn(&c);
    let e_1 = sym_eigs3(&(data.a_e(k_p, data.omega_lo) - be));
    let e_2 = sym_eigs3(&(data.a_e(k_p, omega_hi) - be));
    let e_z = sym_eigs3(&(p * data.lambda - bz));
    let eigs = [e_p, e_c, e_1, e_2, e_z];
    let m_in = margins.inertia_kg_m2 / unscale;
    let m_rate = margins.rate_kg_m2_s / unscale;
    let mut failed = None;
    for (k, (lo, _)) in eigs.iter().enumerate() {
        let ok = match k {
            0 => *lo > m_in,
            1 => *lo >= 0.0,
            _ => *lo > m_rate,
        };
        if !ok && failed.is_none() {
            failed = Some(BLOCK_NAMES[k].to_string());
        }
    }
    let rho1 = 0.5 * data.j_min().min(e_p.0);
    let rho2 = 0.5 * data.j_max().max(e_p.1);
    let rho3 = e_1.0.min(e_2.0).min(e_z.0);
    let blocks = eigs
        .iter()
        .zip(BLOCK_NAMES)
        .map(|(&(lo, hi), name)| BlockEig {
            name: name.to_string(),
            min_eig: lo * unscale,
            max_eig: hi * unscale,
        })
        .collect();
    Checked {
        p,
        bz,
        be,
        rho1,
        rho2,
        rho3,
        verification: Verification {
            passed: failed.is_none(),
            failed_block: failed,
            coupling_repair_kg_m2_s: delta * unscale,
            blocks,
        },
    }
}
