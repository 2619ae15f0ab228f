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
use clarabel::solver::traits::ProblemData;
use clarabel::solver::{
    DefaultEquilibrationData, DefaultSettings, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT,
};
use std::cell::RefCell;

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
    /// (see [`sym_var`]). Only the entries with `mask[r][c]` exist; the others
    /// are structurally zero (see `Data::mask`).
    pub(crate) fn add_sym_var(&mut self, r0: usize, base: usize, coef: f64, mask: &[[bool; 3]; 3]) {
        for (r, row) in mask.iter().enumerate() {
            for (c, &on) in row.iter().enumerate().skip(r) {
                if on {
                    self.add_var(r0 + r, r0 + c, sym_var(base, r, c), coef);
                }
            }
        }
    }

    /// Adds `coef · x_var · I` on the diagonal.
    pub(crate) fn add_identity_var(&mut self, var: usize, coef: f64) {
        for i in 0..self.n {
            self.add_var(i, i, var, coef);
        }
    }

    /// Removes every entry in the rows and columns `drop` (the principal
    /// submatrix on the other indices stays). [`Program::add_lmi`] adds no
    /// cone for an index left without entries, so the LMI becomes the one of
    /// that submatrix.
    pub(crate) fn drop_indices(&mut self, drop: &[usize]) {
        let mut rc = vec![(0, 0); tri(self.n)];
        for c in 0..self.n {
            for r in 0..=c {
                rc[svec_index(r, c)] = (r, c);
            }
        }
        let gone = |idx: usize| drop.contains(&rc[idx].0) || drop.contains(&rc[idx].1);
        for (idx, v) in self.constant.iter_mut().enumerate() {
            if gone(idx) {
                *v = 0.0;
            }
        }
        self.terms.retain(|t| !gone(t.0));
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
    /// A 2×2 LMI `[[a, b], [b, c]] ⪰ 0` written as the second-order cone
    /// `(a + c, a − c, 2b)`: `(a + c)² ≥ (a − c)² + 4b²` ⇔ `ac ≥ b²`, and
    /// `a + c ≥ 0`. Clarabel's SOC avoids the eigendecompositions of its PSD cone.
    Soc3,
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
pub(crate) struct BlockId(usize, usize);

/// A linear program over LMI, linear-inequality and equality constraints.
#[derive(Debug, Clone, Default)]
pub(crate) struct Program {
    n_vars: usize,
    c: Vec<f64>,
    rows: Vec<Rows>,
    /// Clarabel's iterative refinement of each KKT solve (on by default).
    refine: bool,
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

    /// Trace of the dual matrix of an LMI block (sum for a linear block),
    /// over all the cones the block was split into.
    pub(crate) fn dual_trace(&self, id: BlockId) -> f64 {
        (id.0..id.1)
            .map(|k| {
                let z = &self.duals[k];
                match self.kinds[k] {
                    ConeKind::Psd(n) => (0..n).map(|i| z[svec_index(i, i)]).sum::<f64>(),
                    // Z = [[y0 + y1, y2/√2·…], [·, y0 − y1]]: trace 2 y0
                    ConeKind::Soc3 => 2.0 * z[0],
                    _ => z.iter().sum(),
                }
            })
            .sum()
    }
}

impl Program {
    pub(crate) fn new(n_vars: usize) -> Self {
        Self {
            n_vars,
            c: vec![0.0; n_vars],
            rows: Vec::new(),
            refine: true,
        }
    }

    /// Sets the linear objective coefficient of a variable (minimised).
    pub(crate) fn set_cost(&mut self, var: usize, coef: f64) {
        self.c[var] = coef;
    }

    /// Turns Clarabel's iterative refinement of the KKT solves off (or on).
    /// The termination tolerances are unchanged, so the solution meets the
    /// same criteria; refinement only polishes each Newton step, which a
    /// well-scaled small program does not need (the certificate SDP, whose
    /// result is re-verified independently anyway).
    pub(crate) fn set_refinement(&mut self, on: bool) {
        self.refine = on;
    }

    /// `M(x) ⪰ 0`, split into one cone per connected component of the
    /// sparsity graph of `M` (a block-diagonal matrix, up to a permutation, is
    /// PSD iff each block is); a 1×1 block becomes a nonnegative row.
    pub(crate) fn add_lmi(&mut self, m: &SymAffine) -> BlockId {
        let n = m.dim();
        let mut rc = vec![(0, 0); tri(n)];
        for c in 0..n {
            for r in 0..=c {
                rc[svec_index(r, c)] = (r, c);
            }
        }
        // union-find over the n indices
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        let join = |idx: usize, parent: &mut Vec<usize>| {
            let (r, c) = rc[idx];
            let (a, b) = (find(parent, r), find(parent, c));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        };
        for (idx, &v) in m.constant.iter().enumerate() {
            if v != 0.0 {
                join(idx, &mut parent);
            }
        }
        for &(idx, _, _) in &m.terms {
            join(idx, &mut parent);
        }
        let roots: Vec<usize> = (0..n).map(|i| find(&mut parent, i)).collect();
        let start = self.rows.len();
        let sqrt2 = std::f64::consts::SQRT_2;
        let mut seen = vec![false; n];
        for i in 0..n {
            let root = roots[i];
            if seen[root] {
                continue;
            }
            seen[root] = true;
            let members: Vec<usize> = (0..n).filter(|&k| roots[k] == root).collect();
            let k = members.len();
            // an index without any entry (dropped, see `SymAffine::drop_indices`)
            // is a component of its own with nothing to constrain
            let empty = k == 1
                && m.constant[svec_index(i, i)] == 0.0
                && !m.terms.iter().any(|t| rc[t.0] == (i, i));
            if empty {
                continue;
            }
            let mut pos = vec![usize::MAX; n];
            for (p, &g) in members.iter().enumerate() {
                pos[g] = p;
            }
            // map a global svec index of this component to (local index, scale)
            let local = |idx: usize| {
                let (r, c) = rc[idx];
                let (lr, lc) = (pos[r], pos[c]);
                (svec_index(lr, lc), if lr == lc { 1.0 } else { sqrt2 })
            };
            let mut b = vec![0.0; tri(k)];
            for (idx, &v) in m.constant.iter().enumerate() {
                if v != 0.0 && roots[rc[idx].0] == root {
                    let (li, sc) = local(idx);
                    b[li] += v * sc;
                }
            }
            let a: Vec<(usize, usize, f64)> = m
                .terms
                .iter()
                .filter(|t| roots[rc[t.0].0] == root)
                .map(|&(idx, v, coef)| {
                    let (li, sc) = local(idx);
                    (li, v, -coef * sc)
                })
                .collect();
            if k == 2 {
                // svec rows (a, √2 b, c) → SOC rows (a + c, a − c, 2b)
                let soc = |v: [f64; 3]| [v[0] + v[2], v[0] - v[2], sqrt2 * v[1]];
                let b = soc([b[0], b[1], b[2]]).to_vec();
                let mut a2 = Vec::with_capacity(a.len() * 2);
                for &(li, v, coef) in &a {
                    let mut e = [0.0; 3];
                    e[li] = coef;
                    for (row, val) in soc(e).into_iter().enumerate() {
                        if val != 0.0 {
                            a2.push((row, v, val));
                        }
                    }
                }
                self.rows.push(Rows {
                    kind: ConeKind::Soc3,
                    b,
                    a: a2,
                });
                continue;
            }
            let kind = if k == 1 {
                ConeKind::Nonneg
            } else {
                ConeKind::Psd(k)
            };
            self.rows.push(Rows { kind, b, a });
        }
        BlockId(start, self.rows.len())
    }

    /// `constant + Σ coef·x ≥ 0`.
    pub(crate) fn add_ge0(&mut self, constant: f64, terms: &[(usize, f64)]) -> BlockId {
        self.push(Rows {
            kind: ConeKind::Nonneg,
            b: vec![constant],
            a: terms
                .iter()
                .filter(|t| t.1 != 0.0)
                .map(|&(v, k)| (0, v, -k))
                .collect(),
        })
    }

    /// `constant + Σ coef·x = 0`.
    pub(crate) fn add_eq0(&mut self, constant: f64, terms: &[(usize, f64)]) -> BlockId {
        self.push(Rows {
            kind: ConeKind::Zero,
            b: vec![constant],
            a: terms
                .iter()
                .filter(|t| t.1 != 0.0)
                .map(|&(v, k)| (0, v, -k))
                .collect(),
        })
    }

    fn push(&mut self, rows: Rows) -> BlockId {
        self.rows.push(rows);
        BlockId(self.rows.len() - 1, self.rows.len())
    }

    /// Solves with quiet, default-tolerance settings. A solver that refuses
    /// the data (dimension errors, which would be a bug here) is reported as
    /// a `NumericalError` outcome rather than a panic.
    pub(crate) fn solve(&self) -> Outcome {
        // Variables no constraint or cost mentions (structural zeros, e.g.
        // the off-block entries of P_z) are left out of the solver and read
        // back as 0.
        let mut col = vec![usize::MAX; self.n_vars];
        for rows in &self.rows {
            for &(_, v, _) in &rows.a {
                col[v] = 0;
            }
        }
        for (v, &c) in self.c.iter().enumerate() {
            if c != 0.0 {
                col[v] = 0;
            }
        }
        let mut n_used = 0;
        for c in col.iter_mut() {
            if *c == 0 {
                *c = n_used;
                n_used += 1;
            }
        }
        // Rows grouped by kind: all equalities, all inequalities, then each
        // PSD block; `offsets` is where each block's rows start.
        let mut order: Vec<usize> = (0..self.rows.len()).collect();
        order.sort_by_key(|&k| match self.rows[k].kind {
            ConeKind::Zero => 0,
            ConeKind::Nonneg => 1,
            ConeKind::Soc3 => 2,
            ConeKind::Psd(_) => 3,
        });
        let mut ii = Vec::new();
        let mut jj = Vec::new();
        let mut vv = Vec::new();
        let mut b = Vec::new();
        let mut cones = Vec::new();
        let mut offsets = vec![0; self.rows.len()];
        let mut row0 = 0;
        let (mut n_zero, mut n_nonneg) = (0, 0);
        for &k in &order {
            let rows = &self.rows[k];
            offsets[k] = row0;
            for &(r, v, a) in &rows.a {
                ii.push(row0 + r);
                jj.push(col[v]);
                vv.push(a);
            }
            b.extend_from_slice(&rows.b);
            match rows.kind {
                ConeKind::Zero => n_zero += rows.b.len(),
                ConeKind::Nonneg => n_nonneg += rows.b.len(),
                ConeKind::Soc3 => cones.push(SupportedConeT::SecondOrderConeT(3)),
                ConeKind::Psd(n) => cones.push(SupportedConeT::PSDTriangleConeT(n)),
            }
            row0 += rows.b.len();
        }
        let mut all_cones = Vec::new();
        if n_zero > 0 {
            all_cones.push(SupportedConeT::ZeroConeT(n_zero));
        }
        if n_nonneg > 0 {
            all_cones.push(SupportedConeT::NonnegativeConeT(n_nonneg));
        }
        all_cones.extend(cones);
        let cones = all_cones;
        let cost: Vec<f64> = (0..self.n_vars)
            .filter(|&v| col[v] != usize::MAX)
            .map(|v| self.c[v])
            .collect();
        let a = CscMatrix::new_from_triplets(row0, n_used, ii, jj, vv);
        let p = CscMatrix::zeros((n_used, n_used));
        let settings = DefaultSettings::<f64> {
            verbose: false,
            chordal_decomposition_enable: false,
            presolve_enable: false,
            iterative_refinement_enable: self.refine,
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
        // A solver of the same structure from this thread's cache, reloaded
        // (see `reload`), or a new one. It is out of the cache while it
        // solves and goes back only after a normal return, so a panic inside
        // Clarabel (caught by the sweep) cannot leave a broken solver behind.
        let cached = SOLVERS.with_borrow_mut(|cache| {
            let k = cache
                .iter()
                .position(|c| c.key.matches(&a, &cones, self.refine))?;
            Some(cache.remove(k))
        });
        let reloaded = cached.and_then(|mut c| {
            reload(&mut c.solver, &c.settings, &a, &b, &cost).ok()?;
            Some(c)
        });
        let mut cached = match reloaded {
            Some(c) => c,
            None => {
                let Ok(solver) = DefaultSolver::new(&p, &cost, &a, &b, &cones, settings.clone())
                else {
                    return failed();
                };
                Cached {
                    key: Structure::of(&a, &cones, self.refine),
                    solver,
                    settings,
                }
            }
        };
        cached.solver.solve();
        let sol = &cached.solver.solution;
        let (status, sol_x, sol_z, obj, iterations) = (
            sol.status,
            sol.x.clone(),
            sol.z.clone(),
            sol.obj_val,
            sol.iterations,
        );
        // most recently used first; a few structures per thread (the
        // sweep's one, the certificate's and the diagnosis's)
        SOLVERS.with_borrow_mut(|cache| {
            cache.insert(0, cached);
            cache.truncate(CACHED_SOLVERS);
        });
        let duals = self
            .rows
            .iter()
            .zip(&offsets)
            .map(|(r, &o)| sol_z[o..o + r.b.len()].to_vec())
            .collect();
        let x = col
            .iter()
            .map(|&c| if c == usize::MAX { 0.0 } else { sol_x[c] })
            .collect();
        Outcome {
            status,
            x,
            duals,
            kinds,
            obj,
            iterations,
        }
    }
}

/// How many solvers (one per program structure) each thread keeps.
const CACHED_SOLVERS: usize = 4;

thread_local! {
    /// This thread's solvers, most recently used first (see [`reload`]).
    static SOLVERS: RefCell<Vec<Cached>> = const { RefCell::new(Vec::new()) };
}

/// A Clarabel solver kept for the next program of the same structure.
struct Cached {
    key: Structure,
    solver: DefaultSolver<f64>,
    settings: DefaultSettings<f64>,
}

/// What must match for a solver to be reused: the sparsity pattern of `A`,
/// the cones and the settings (`P` is always zero here).
#[derive(Debug, Clone)]
struct Structure {
    m: usize,
    n: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    cones: Vec<(u8, usize)>,
    refine: bool,
}

impl Structure {
    fn cone(c: &SupportedConeT<f64>) -> (u8, usize) {
        match c {
            SupportedConeT::ZeroConeT(k) => (0, *k),
            SupportedConeT::NonnegativeConeT(k) => (1, *k),
            SupportedConeT::SecondOrderConeT(k) => (2, *k),
            SupportedConeT::PSDTriangleConeT(k) => (3, *k),
            _ => (u8::MAX, 0),
        }
    }

    /// Whether a program has this structure (compared without allocating).
    fn matches(&self, a: &CscMatrix<f64>, cones: &[SupportedConeT<f64>], refine: bool) -> bool {
        self.m == a.m
            && self.n == a.n
            && self.refine == refine
            && self.colptr == a.colptr
            && self.rowval == a.rowval
            && self.cones.len() == cones.len()
            && self
                .cones
                .iter()
                .zip(cones)
                .all(|(&k, c)| k == Self::cone(c))
    }

    fn of(a: &CscMatrix<f64>, cones: &[SupportedConeT<f64>], refine: bool) -> Self {
        let cones = cones.iter().map(Self::cone).collect();
        Self {
            m: a.m,
            n: a.n,
            colptr: a.colptr.clone(),
            rowval: a.rowval.clone(),
            cones,
            refine,
        }
    }
}

/// Loads a new program of the same structure into a used solver so that it
/// solves exactly as a fresh `DefaultSolver::new` would: the raw data is
/// written back and Clarabel's own Ruiz equilibration is run on it from the
/// identity (Clarabel's `update_A/b/q` alone would keep the *previous*
/// problem's scaling, making a result depend on what the thread solved
/// before). The equilibrated values are then pushed into the KKT system
/// through `update_*` with an identity scaling in place (multiplying by 1
/// is exact) and the scaling is put back. What is saved is the setup: the
/// AMD ordering, the symbolic factorisation and the allocations.
fn reload(
    solver: &mut DefaultSolver<f64>,
    settings: &DefaultSettings<f64>,
    a: &CscMatrix<f64>,
    b: &[f64],
    q: &[f64],
) -> Result<(), clarabel::solver::DataUpdateError> {
    let (n, m) = (a.n, a.m);
    let data = &mut solver.data;
    data.A.nzval.copy_from_slice(&a.nzval);
    data.b.copy_from_slice(b);
    data.q.copy_from_slice(q);
    data.equilibration = DefaultEquilibrationData::new(n, m);
    data.equilibrate(&solver.cones, settings);
    let scaling = std::mem::replace(
        &mut solver.data.equilibration,
        DefaultEquilibrationData::new(n, m),
    );
    let (a_eq, b_eq, q_eq) = (
        solver.data.A.nzval.clone(),
        solver.data.b.clone(),
        solver.data.q.clone(),
    );
    solver.update_A(&a_eq)?;
    solver.update_b(&b_eq)?;
    solver.update_q(&q_eq)?;
    solver.data.equilibration = scaling;
    Ok(())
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

    /// `min x  s.t.  M₀ + x I ⪰ 0, x ≤ cap` with a full 3×3 `M₀` (one PSD
    /// cone): `x = −λ_min(M₀)`, infeasible when `cap` is below that.
    fn shifted(m0: [[f64; 3]; 3], cap: f64) -> Program {
        let mut p = Program::new(1);
        let mut m = SymAffine::new(3);
        for c in 0..3 {
            for r in 0..=c {
                m.add_const(r, c, m0[r][c]);
            }
        }
        m.add_identity_var(0, 1.0);
        p.add_lmi(&m);
        p.add_ge0(cap, &[(0, -1.0)]);
        p.set_cost(0, 1.0);
        p
    }

    /// A reused solver (same structure, other data, after an infeasible
    /// problem) gives bit for bit what a fresh one (a new thread) gives.
    #[test]
    fn reused_solver_matches_a_fresh_one_exactly() {
        let a = [[2.0, 0.5, 0.1], [0.5, 3.0, -0.4], [0.1, -0.4, 1.5]];
        let b = [[40.0, -3.0, 7.0], [-3.0, 0.2, 1.0], [7.0, 1.0, 9.0]];
        let mut seen = Vec::new();
        for (m0, cap) in [(a, 10.0), (b, -1e3), (b, 10.0), (a, 10.0)] {
            let here = shifted(m0, cap).solve();
            let fresh = std::thread::spawn(move || shifted(m0, cap).solve())
                .join()
                .unwrap();
            assert_eq!(here.status, fresh.status);
            assert_eq!(here.iterations, fresh.iterations);
            assert_eq!(here.x[0].to_bits(), fresh.x[0].to_bits(), "{m0:?}");
            seen.push(here.status);
        }
        assert_eq!(
            seen,
            [
                SolverStatus::Solved,
                SolverStatus::PrimalInfeasible,
                SolverStatus::Solved,
                SolverStatus::Solved
            ]
        );
        // the answer itself: x = −λ_min(a)
        let x = shifted(a, 10.0).solve().x[0];
        let lmin = nalgebra::Matrix3::from_fn(|r, c| a[r][c])
            .symmetric_eigen()
            .eigenvalues
            .min();
        assert!((x + lmin).abs() < 1e-7, "{x} vs {lmin}");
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
