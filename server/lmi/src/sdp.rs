//! A small builder for the linear-matrix-inequality programs of this crate,
//! on top of Clarabel's conic form.
//!
//! Clarabel solves `min ½xᵀPx + cᵀx  s.t.  s = b − A x ∈ K`. Every constraint
//! here is an affine symmetric matrix `M(x) = M₀ + Σ_k x_k M_k ⪰ 0`, written
//! into Clarabel's `PSDTriangleConeT(n)` as the *scaled upper-triangular
//! vectorisation* `svec(M)`: the upper triangle taken column by column
//! (`(0,0), (0,1), (1,1), (0,2), (1,2), (2,2), …`), off-diagonal entries
//! multiplied by √2 so that `svec(X)·svec(Y) = tr(XY)` (read from
//! `clarabel::algebra::dense::matrix_math::{mat_to_svec, svec_to_mat}` of
//! clarabel 0.11.1). So `b = svec(M₀)` and column `k` of `A` is `−svec(M_k)`.
//! A 1×1 matrix inequality is written as a nonnegative-cone row instead.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Index of the upper-triangle entry `(r, c)` (`r ≤ c`) in svec order.
pub(crate) fn svec_index(r: usize, c: usize) -> usize {
    let (r, c) = if r <= c { (r, c) } else { (c, r) };
    c * (c + 1) / 2 + r
}

/// Number of entries of the upper triangle of an `n × n` matrix.
pub(crate) fn tri(n: usize) -> usize {
    n * (n + 1) / 2
}

/// An affine symmetric `n × n` matrix expression `M₀ + Σ x_k M_k`, stored by
/// its upper triangle. Adding to entry `(r, c)` with `r ≠ c` means adding to
/// both `(r, c)` and `(c, r)`.
#[derive(Debug, Clone)]
pub(crate) struct SymAffine {
    n: usize,
    constant: Vec<f64>,
    /// `(svec index, variable, coefficient)`.
    terms: Vec<(usize, usize, f64)>,
}

impl SymAffine {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            n,
            constant: vec![0.0; tri(n)],
            terms: Vec::new(),
        }
    }

    pub(crate) fn dim(&self) -> usize {
        self.n
    }

    /// Adds `value` to the constant part of entry `(r, c)` (and `(c, r)`).
    #[cfg(test)]
    pub(crate) fn add_const(&mut self, r: usize, c: usize, value: f64) {
        if value != 0.0 {
            self.constant[svec_index(r, c)] += value;
        }
    }

    /// Adds `coef · x_var` to entry `(r, c)` (and `(c, r)`).
    pub(crate) fn add_var(&mut self, r: usize, c: usize, var: usize, coef: f64) {
        if coef != 0.0 {
            self.terms.push((svec_index(r, c), var, coef));
        }
    }

    /// Adds `coef · X` at offset `(r0, r0)` where `X` is the symmetric 3×3
    /// matrix variable whose upper triangle starts at variable `base`
    /// (see [`sym_var`]).
    pub(crate) fn add_sym_var(&mut self, r0: usize, base: usize, coef: f64) {
        for c in 0..3 {
            for r in 0..=c {
                self.add_var(r0 + r, r0 + c, sym_var(base, r, c), coef);
            }
        }
    }

    /// Adds `coef · x_var · I` on the diagonal.
    pub(crate) fn add_identity_var(&mut self, var: usize, coef: f64) {
        for i in 0..self.n {
            self.add_var(i, i, var, coef);
        }
    }
}

/// Variable index of entry `(r, c)` of a symmetric 3×3 matrix variable whose
/// six upper-triangle entries occupy variables `base .. base + 6`.
pub(crate) fn sym_var(base: usize, r: usize, c: usize) -> usize {
    base + svec_index(r, c)
}

/// Reads a symmetric 3×3 matrix variable out of a solution vector.
pub(crate) fn read_sym(x: &[f64], base: usize, scale: f64) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = x[sym_var(base, r, c)] * scale;
        }
    }
    m
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ConeKind {
    Zero,
    Nonneg,
    Psd(usize),
}

/// One block of rows of `s = b − A x` and its cone.
#[derive(Debug, Clone)]
struct Rows {
    kind: ConeKind,
    b: Vec<f64>,
    /// `(row within block, variable, value of A)`.
    a: Vec<(usize, usize, f64)>,
}

/// Handle of a constraint block, to read its dual afterwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct BlockId(usize);

/// A linear program over LMI, linear-inequality and equality constraints.
#[derive(Debug, Clone, Default)]
pub(crate) struct Program {
    n_vars: usize,
    c: Vec<f64>,
    rows: Vec<Rows>,
}

/// What a solve returned.
#[derive(Debug, Clone)]
pub(crate) struct Outcome {
    pub status: SolverStatus,
    pub x: Vec<f64>,
    /// Dual values, one vector per block, in the order the blocks were added.
    duals: Vec<Vec<f64>>,
    kinds: Vec<ConeKind>,
    pub obj: f64,
    pub iterations: u32,
}

impl Outcome {
    /// True when the solver reports a solution (full or reduced accuracy).
    pub(crate) fn solved(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
    }

    /// True when the solver proved (or nearly proved) primal infeasibility.
    pub(crate) fn infeasible(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
        )
    }

    /// Trace of the dual matrix of an LMI block (sum for a linear block).
    pub(crate) fn dual_trace(&self, id: BlockId) -> f64 {
        let z = &self.duals[id.0];
        match self.kinds[id.0] {
            ConeKind::Psd(n) => (0..n).map(|i| z[svec_index(i, i)]).sum(),
            _ => z.iter().sum(),
        }
    }
}

impl Program {
    pub(crate) fn new(n_vars: usize) -> Self {
        Self {
            n_vars,
            c: vec![0.0; n_vars],
            rows: Vec::new(),
        }
    }

    /// Sets the linear objective coefficient of a variable (minimised).
    pub(crate) fn set_cost(&mut self, var: usize, coef: f64) {
        self.c[var] = coef;
    }

    /// `M(x) ⪰ 0`.
    pub(crate) fn add_lmi(&mut self, m: &SymAffine) -> BlockId {
        let n = m.dim();
        let sqrt2 = std::f64::consts::SQRT_2;
        let mut scales = vec![sqrt2; tri(n)];
        for i in 0..n {
            scales[svec_index(i, i)] = 1.0;
        }
        let scale = |idx: usize| scales[idx];
        if n == 1 {
            return self.push(Rows {
                kind: ConeKind::Nonneg,
                b: vec![m.constant[0]],
                a: m.terms.iter().map(|&(_, v, k)| (0, v, -k)).collect(),
            });
        }
        let b = m
            .constant
            .iter()
            .enumerate()
            .map(|(i, &v)| v * scale(i))
            .collect();
        let a = m
            .terms
            .iter()
            .map(|&(i, v, k)| (i, v, -k * scale(i)))
            .collect();
        self.push(Rows {
            kind: ConeKind::Psd(n),
            b,
            a,
        })
    }

    /// `constant + Σ coef·x ≥ 0`.
    pub(crate) fn add_ge0(&mut self, constant: f64, terms: &[(usize, f64)]) -> BlockId {
        self.push(Rows {
            kind: ConeKind::Nonneg,
            b: vec![constant],
            a: terms.iter().map(|&(v, k)| (0, v, -k)).collect(),
        })
    }

    /// `constant + Σ coef·x = 0`.
    pub(crate) fn add_eq0(&mut self, constant: f64, terms: &[(usize, f64)]) -> BlockId {
        self.push(Rows {
            kind: ConeKind::Zero,
            b: vec![constant],
            a: terms.iter().map(|&(v, k)| (0, v, -k)).collect(),
        })
    }

    fn push(&mut self, rows: Rows) -> BlockId {
        self.rows.push(rows);
        BlockId(self.rows.len() - 1)
    }

    /// Solves with quiet, default-tolerance settings. A solver that refuses
    /// the data (dimension errors, which would be a bug here) is reported as
    /// a `NumericalError` outcome rather than a panic.
    pub(crate) fn solve(&self) -> Outcome {
        let mut ii = Vec::new();
        let mut jj = Vec::new();
        let mut vv = Vec::new();
        let mut b = Vec::new();
        let mut cones = Vec::new();
        let mut offsets = Vec::new();
        let mut row0 = 0;
        for rows in &self.rows {
            offsets.push(row0);
            for &(r, v, k) in &rows.a {
                ii.push(row0 + r);
                jj.push(v);
                vv.push(k);
            }
            b.extend_from_slice(&rows.b);
            cones.push(match rows.kind {
                ConeKind::Zero => SupportedConeT::ZeroConeT(rows.b.len()),
                ConeKind::Nonneg => SupportedConeT::NonnegativeConeT(rows.b.len()),
                ConeKind::Psd(n) => SupportedConeT::PSDTriangleConeT(n),
            });
            row0 += rows.b.len();
        }
        let a = CscMatrix::new_from_triplets(row0, self.n_vars, ii, jj, vv);
        let p = CscMatrix::zeros((self.n_vars, self.n_vars));
        let settings = DefaultSettings::<f64> {
            verbose: false,
            chordal_decomposition_enable: false,
            presolve_enable: false,
            ..DefaultSettings::default()
        };
        let kinds: Vec<ConeKind> = self.rows.iter().map(|r| r.kind).collect();
        let failed = || Outcome {
            status: SolverStatus::NumericalError,
            x: vec![f64::NAN; self.n_vars],
            duals: self
                .rows
                .iter()
                .map(|r| vec![f64::NAN; r.b.len()])
                .collect(),
            kinds: kinds.clone(),
            obj: f64::NAN,
            iterations: 0,
        };
        let Ok(mut solver) = DefaultSolver::new(&p, &self.c, &a, &b, &cones, settings) else {
            return failed();
        };
        solver.solve();
        let sol = &solver.solution;
        let duals = self
            .rows
            .iter()
            .zip(&offsets)
            .map(|(r, &o)| sol.z[o..o + r.b.len()].to_vec())
            .collect();
        Outcome {
            status: sol.status,
            x: sol.x.clone(),
            duals,
            kinds,
            obj: sol.obj_val,
            iterations: sol.iterations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svec_order_matches_clarabel() {
        // (0,0),(0,1),(1,1),(0,2),(1,2),(2,2)
        assert_eq!(svec_index(0, 0), 0);
        assert_eq!(svec_index(0, 1), 1);
        assert_eq!(svec_index(1, 1), 2);
        assert_eq!(svec_index(0, 2), 3);
        assert_eq!(svec_index(2, 1), 4);
        assert_eq!(svec_index(2, 2), 5);
    }

    /// max t  s.t. [[2, 1], [1, 2]] − t I ⪰ 0  → t = λ_min = 1.
    #[test]
    fn smallest_eigenvalue_by_sdp() {
        let mut p = Program::new(1);
        let mut m = SymAffine::new(2);
        m.add_const(0, 0, 2.0);
        m.add_const(1, 1, 2.0);
        m.add_const(0, 1, 1.0);
        m.add_identity_var(0, -1.0);
        p.add_lmi(&m);
        p.set_cost(0, -1.0);
        let out = p.solve();
        assert!(out.solved(), "{:?}", out.status);
        assert!((out.x[0] - 1.0).abs() < 1e-7, "{}", out.x[0]);
    }

    /// x ⪰ I and x ≤ 0 is infeasible.
    #[test]
    fn infeasible_is_reported() {
        let mut p = Program::new(1);
        let mut m = SymAffine::new(2);
        m.add_identity_var(0, 1.0);
        m.add_const(0, 0, -1.0);
        m.add_const(1, 1, -1.0);
        p.add_lmi(&m);
        p.add_ge0(0.0, &[(0, -1.0)]);
        let out = p.solve();
        assert!(out.infeasible(), "{:?}", out.status);
    }
}
