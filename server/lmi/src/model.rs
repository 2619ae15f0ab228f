//! The closed-loop error model of Chapter 2.2.3 (MODEL.md §4) as the constant
//! matrices the certificate LMIs are built from, in *scaled units*.
//!
//! # Scaling
//! Every inertia-like quantity (kg·m²: `J`, `K_I`, `P_z`) and every
//! rate-like quantity (kg·m²/s: `K_P`, `B_z`, `B_e`, the LMI blocks, `ρ3`) is
//! multiplied by [`SCALE`] = 1e5 before it reaches the solver; time stays in
//! seconds and angles in radians. Each LMI of Proposition 2.5 is homogeneous of
//! degree one in this scaling (`A_ze = λ² P_z K K_I + K⁻¹` with `K = (γJ)⁻¹`
//! scales like `P_z`), so the scaled problem has exactly the solutions of the
//! SI one, multiplied by `SCALE`. In SI the entries are ~1e-5…1e-2 and the
//! solver's absolute tolerances (1e-8) would be of the size of the answer.
//! Results are divided by `SCALE` again before they leave the crate.

use crate::error::{LmiError, LmiResult};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

/// Factor applied to kg·m² and kg·m²/s quantities before solving.
pub const SCALE: f64 = 1e5;

/// Gains and vehicle data the Proposition 2.5 certificate is computed for.
/// SI units; `k_p` in N·m·s/rad, `k_i` in N·m·s²/rad (= kg·m², the filtered
/// angular-acceleration path of (2.12)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct CertificateInput {
    /// Diagonal of the inertia matrix `J`, kg·m².
    pub inertia_kg_m2: [f64; 3],
    /// Body-fixed flip axis `a` (normalised here; must not be zero), (2.17).
    pub flip_axis: [f64; 3],
    /// Diagonal of `K_P`, N·m·s/rad.
    pub k_p: [f64; 3],
    /// Diagonal of `K_I`, N·m·s²/rad.
    pub k_i: [f64; 3],
    /// Filter pole `λ` of (2.12), 1/s.
    pub lambda_per_s: f64,
    /// Rescaling `γ` of the filter state, `K = (γJ)⁻¹`, 1/s.
    pub gamma_per_s: f64,
    /// Largest reference flip speed `ω_max`, rad/s (Proposition 2.1 hull
    /// vertex `A_e,2`).
    pub omega_max_rad_s: f64,
    /// Smallest reference flip speed, rad/s; 0 for the seed's profiles (the
    /// hull vertex `A_e,1`). Negative for maneuvers flown backwards.
    #[serde(default)]
    pub omega_min_rad_s: f64,
}

/// `D_f` of (2.17): the Jacobian of `ω × Jω` along `ω_d = ω_d a` divided by `ω_d`.
pub fn flip_jacobian(inertia: [f64; 3], axis: [f64; 3]) -> [[f64; 3]; 3] {
    let [j11, j22, j33] = inertia;
    let [a1, a2, a3] = axis;
    [
        [0.0, (j33 - j22) * a3, (j33 - j22) * a2],
        [(j11 - j33) * a3, 0.0, (j11 - j33) * a1],
        [(j22 - j11) * a2, (j22 - j11) * a1, 0.0],
    ]
}

/// Symmetric part `½(D_f + D_fᵀ)` of (2.32).
pub fn flip_jacobian_sym(inertia: [f64; 3], axis: [f64; 3]) -> [[f64; 3]; 3] {
    let d = flip_jacobian(inertia, axis);
    let mut s = [[0.0; 3]; 3];
    for (i, row) in s.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = 0.5 * (d[i][j] + d[j][i]);
        }
    }
    s
}

/// Validated, scaled constant data of the certificate LMIs.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Data {
    /// Scaled `diag J`.
    pub j: [f64; 3],
    /// Scaled `½(D_f + D_fᵀ)`.
    pub s: [[f64; 3]; 3],
    /// Scaled `diag K_I`.
    pub k_i: [f64; 3],
    pub lambda: f64,
    pub gamma: f64,
    pub omega_lo: f64,
    pub omega_hi: f64,
    /// `λ² K K_I` (diagonal, dimensionless·1/s²·s… the coefficient of `P_z` in
    /// `A_ze`), (2.34).
    pub c: [f64; 3],
    /// Scaled `K⁻¹ = γJ` (diagonal), (2.34).
    pub k_inv: [f64; 3],
    /// `mask[i][j]`: axes `i` and `j` are coupled through `½(D_f + D_fᵀ)`
    /// (same connected component of its sparsity graph). `J`, `K_P`, `K_I`
    /// are diagonal, so the LMIs are invariant under flipping the sign of all
    /// axes of one component; averaging any certificate over those flips
    /// keeps it feasible with no worse `ρ1, ρ2, ρ3` (they are concave,
    /// convex, concave) and zeroes the entries of `P_z, B_z, B_e` between
    /// components. Restricting the unknowns to this pattern is therefore
    /// exact, and splits the LMIs into smaller blocks (for a flip about `b1`:
    /// axis 1 alone and axes 2–3 together).
    pub mask: [[bool; 3]; 3],
}

fn finite3(name: &'static str, v: [f64; 3]) -> LmiResult<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(LmiError::BadInput {
            field: name,
            reason: "must be finite".into(),
        })
    }
}

fn positive(name: &'static str, v: f64) -> LmiResult<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(LmiError::BadInput {
            field: name,
            reason: format!("must be finite and > 0, got {v}"),
        })
    }
}

/// Normalises a flip axis; errors on a zero or non-finite vector.
pub(crate) fn unit_axis(axis: [f64; 3]) -> LmiResult<[f64; 3]> {
    finite3("flip_axis", axis)?;
    let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n < 1e-12 {
        return Err(LmiError::BadInput {
            field: "flip_axis",
            reason: "must not be zero".into(),
        });
    }
    Ok([axis[0] / n, axis[1] / n, axis[2] / n])
}

impl Data {
    /// Checks the vehicle/structure inputs (not the gains, which may be
    /// anything: a negative `K_P` is simply not certified).
    pub(crate) fn new(
        inertia: [f64; 3],
        axis: [f64; 3],
        k_i: [f64; 3],
        lambda: f64,
        gamma: f64,
        omega_lo: f64,
        omega_hi: f64,
    ) -> LmiResult<Self> {
        for (k, &j) in inertia.iter().enumerate() {
            positive(
                ["inertia_kg_m2[0]", "inertia_kg_m2[1]", "inertia_kg_m2[2]"][k],
                j,
            )?;
        }
        let axis = unit_axis(axis)?;
        finite3("k_i", k_i)?;
        positive("lambda_per_s", lambda)?;
        positive("gamma_per_s", gamma)?;
        if !(omega_lo.is_finite() && omega_hi.is_finite() && omega_lo <= omega_hi) {
            return Err(LmiError::BadInput {
                field: "omega_max_rad_s",
                reason: format!("need finite omega_min ≤ omega_max, got {omega_lo} and {omega_hi}"),
            });
        }
        let j = inertia.map(|x| x * SCALE);
        let mut s = flip_jacobian_sym(j, axis);
        for row in &mut s {
            for v in row.iter_mut() {
                if v.abs() < 1e-14 {
                    *v = 0.0;
                }
            }
        }
        let k_i = k_i.map(|x| x * SCALE);
        let k_inv = [gamma * j[0], gamma * j[1], gamma * j[2]];
        let c = [0, 1, 2].map(|i| lambda * lambda * k_i[i] / k_inv[i]);
        let mut comp = [0usize, 1, 2];
        for _ in 0..3 {
            for i in 0..3 {
                for j in 0..3 {
                    if s[i][j] != 0.0 {
                        let m = comp[i].min(comp[j]);
                        comp[i] = m;
                        comp[j] = m;
                    }
                }
            }
        }
        let mask = [0, 1, 2].map(|i| [0, 1, 2].map(|j| comp[i] == comp[j]));
        Ok(Self {
            j,
            s,
            k_i,
            lambda,
            gamma,
            omega_lo,
            omega_hi,
            c,
            k_inv,
            mask,
        })
    }

    pub(crate) fn from_input(input: &CertificateInput) -> LmiResult<Self> {
        finite3("k_p", input.k_p)?;
        Self::new(
            input.inertia_kg_m2,
            input.flip_axis,
            input.k_i,
            input.lambda_per_s,
            input.gamma_per_s,
            input.omega_min_rad_s,
            input.omega_max_rad_s,
        )
    }

    /// Scaled `A_e(ω) = K_P + λK_I + ½(D_f + D_fᵀ) ω` of (2.32), for a scaled `K_P`.
    pub(crate) fn a_e(&self, k_p: [f64; 3], omega: f64) -> Matrix3<f64> {
        let mut m = Matrix3::from_fn(|i, j| self.s[i][j] * omega);
        for i in 0..3 {
            m[(i, i)] += k_p[i] + self.lambda * self.k_i[i];
        }
        m
    }

    /// Scaled `A_ze = λ² P_z K K_I + K⁻¹` of (2.34).
    pub(crate) fn a_ze(&self, p: &Matrix3<f64>) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| p[(i, j)] * self.c[j] + if i == j { self.k_inv[i] } else { 0.0 })
    }

    pub(crate) fn j_min(&self) -> f64 {
        self.j.iter().copied().fold(f64::INFINITY, f64::min)
    }

    pub(crate) fn j_max(&self) -> f64 {
        self.j.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Converts a row-major array to a nalgebra matrix.
pub(crate) fn mat3(m: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m[i][j])
}

/// Converts a nalgebra matrix to a row-major array, multiplied by `k`.
pub(crate) fn arr3(m: &Matrix3<f64>, k: f64) -> [[f64; 3]; 3] {
    let mut a = [[0.0; 3]; 3];
    for (i, row) in a.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = m[(i, j)] * k;
        }
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (2.17) against a finite difference of f(ω) = ω × Jω along ω_d a.
    #[test]
    fn flip_jacobian_is_the_jacobian() {
        let j = [1.395, 1.436, 2.173];
        let a = unit_axis([1.0, 1.0, 0.3]).unwrap();
        let f = |w: [f64; 3]| {
            let jw = [j[0] * w[0], j[1] * w[1], j[2] * w[2]];
            [
                w[1] * jw[2] - w[2] * jw[1],
                w[2] * jw[0] - w[0] * jw[2],
                w[0] * jw[1] - w[1] * jw[0],
            ]
        };
        let wd = 7.0;
        let base = [a[0] * wd, a[1] * wd, a[2] * wd];
        let d = flip_jacobian(j, a);
        let h = 1e-6;
        for col in 0..3 {
            let mut wp = base;
            let mut wm = base;
            wp[col] += h;
            wm[col] -= h;
            let (fp, fm) = (f(wp), f(wm));
            for row in 0..3 {
                let fd = (fp[row] - fm[row]) / (2.0 * h);
                assert!(
                    (fd - d[row][col] * wd).abs() < 1e-6,
                    "({row},{col}) {fd} vs {}",
                    d[row][col] * wd
                );
            }
        }
    }
}
