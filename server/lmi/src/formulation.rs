//! The LMIs of Proposition 2.5 and of sub-problem (3.8) written as Clarabel
//! programs, in scaled units (see [`crate::model`]).
//!
//! Decision variables (scaled): `P_z`, `B_z`, `B_e` (symmetric 3×3, six
//! entries each), epigraph variables `r1 ≤ ρ1`, `r2 ≥ ρ2`, `r3 ≤ ρ3`
//! ((2.59)–(2.61)), optionally `k_P` (3) and `ω_max` (1), and a homogenising
//! variable `τ`.
//!
//! *Homogenised* (Charnes–Cooper) form: every constant term of the LMIs is
//! multiplied by `τ ≥ 0` and the variables stand for `τ·x`; with the
//! normalisation `w1 r1 + w3 r3 = 1` the linear-fractional objective
//! `r2 / (w1 r1 + w3 r3)` becomes the linear objective `r2`. This is exact
//! because the numerator is convex, the denominator concave and positive on
//! the feasible set, and every constraint is an LMI (Boyd & Vandenberghe §4.3.2;
//! MODEL.md §5). *Level* form (`τ = 1`): `min r2 − s (w1 r1 + w3 r3)`, whose
//! optimal value is `≤ 0` exactly when the objective level `s` is reachable:
//! the convex feasibility problem the bisection of (3.8) asks at each step.

use crate::model::Data;
use crate::sdp::{BlockId, Program, SymAffine, sym_var};

pub(crate) const P_BASE: usize = 0;
pub(crate) const BE_BASE: usize = 6;
pub(crate) const R1: usize = 12;
pub(crate) const R2: usize = 13;
pub(crate) const R3: usize = 14;
pub(crate) const TAU: usize = 15;
pub(crate) const KP_BASE: usize = 16;
/// `B_z` is a variable of the margin program only (see [`Formulation::build`]).
pub(crate) const BZ_BASE: usize = 16;

/// How `K_P` enters: fixed, or free in a box with the torque guard of (3.8).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum KpMode {
    /// Scaled `K_P` diagonal.
    Fixed([f64; 3]),
    /// Scaled bounds; `torque` is `(ē_ω,max, ē_α,max·k_I + …)`: componentwise
    /// `ē_ω k_P ≤ cap` where `cap = τ_max − ē_α k_I` (scaled torque).
    Free {
        lo: [f64; 3],
        hi: [f64; 3],
        e_omega: f64,
        torque_cap: [f64; 3],
    },
}

/// How `ω_max` enters: fixed at `Data::omega_hi`, or free in a box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum OmegaMode {
    Fixed,
    Free { lo: f64, hi: f64 },
}

/// A certificate / sub-problem instance.
#[derive(Debug, Clone)]
pub(crate) struct Formulation<'a> {
    pub data: &'a Data,
    pub k_p: KpMode,
    pub omega: OmegaMode,
    /// `ρ2 − b_s ρ1 ≤ 0` of (3.8), when present.
    pub b_s: Option<f64>,
    /// Scaled strict lower bound on `ρ1` (makes `P_z ≻ 0` strict).
    pub rho1_min: f64,
    /// Scaled strict lower bound on `ρ3` (strictness of (2.41)–(2.43), and
    /// the optional guaranteed-decay floor of (3.8)).
    pub rho3_min: f64,
    /// Leave out every entry of this axis: the relaxation of the sweep's
    /// component split (see `optimizer::split_axis`). `None` in every
    /// certificate.
    pub drop_axis: Option<usize>,
}

/// Weights of the denominator of `ρ2 / (w1 ρ1 + w3 ρ3)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ratio {
    pub w1: f64,
    pub w3: f64,
}

/// Whether constants are multiplied by `τ` (Charnes–Cooper) or `τ = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Form {
    Homogeneous(Ratio),
    /// Minimise `r2 − s (w1 r1 + w3 r3)` with `τ = 1`.
    Level(Ratio, f64),
    /// Pure feasibility (no objective) with `τ = 1`.
    Feasibility,
}

impl Formulation<'_> {
    pub(crate) fn n_vars(&self) -> usize {
        let mut n = KP_BASE;
        if matches!(self.k_p, KpMode::Free { .. }) {
            n += 3;
        }
        if matches!(self.omega, OmegaMode::Free { .. }) {
            n += 1;
        }
        n
    }

    pub(crate) fn omega_var(&self) -> Option<usize> {
        match self.omega {
            OmegaMode::Free { .. } => Some(self.n_vars() - 1),
            OmegaMode::Fixed => None,
        }
    }

    /// Adds `K_P + λK_I + S·ω − B_e − r3 I` (homogenised) for vertex `ω`
    /// (`None`: the free `ω_max` variable).
    fn a_e_block(&self, m: &mut SymAffine, omega: Option<f64>) {
        let d = self.data;
        for i in 0..3 {
            m.add_var(i, i, TAU, d.lambda * d.k_i[i]);
            match &self.k_p {
                KpMode::Fixed(k) => m.add_var(i, i, TAU, k[i]),
                KpMode::Free { .. } => m.add_var(i, i, KP_BASE + i, 1.0),
            }
        }
        for i in 0..3 {
            for j in i..3 {
                let s = d.s[i][j];
                if s != 0.0 {
                    match (omega, self.omega_var()) {
                        (Some(w), _) => m.add_var(i, j, TAU, s * w),
                        (None, Some(v)) => m.add_var(i, j, v, s),
                        (None, None) => m.add_var(i, j, TAU, s * d.omega_hi),
                    }
                }
            }
        }
        m.add_sym_var(0, BE_BASE, -1.0, &d.mask);
        m.add_identity_var(R3, -1.0);
    }

    /// The coupling block (2.37): `[[B_z, −½A_ze], [−½A_zeᵀ, B_e]]`, `z` first.
    /// With `bz_eliminated`, `B_z` is replaced by its largest admissible value
    /// `λP_z − r3 I` (see [`Formulation::build`]).
    fn coupling(&self, bz_eliminated: bool) -> SymAffine {
        let d = self.data;
        let mut m = SymAffine::new(6);
        if bz_eliminated {
            m.add_sym_var(0, P_BASE, d.lambda, &d.mask);
            for i in 0..3 {
                m.add_var(i, i, R3, -1.0);
            }
        } else {
            m.add_sym_var(0, BZ_BASE, 1.0, &d.mask);
        }
        m.add_sym_var(3, BE_BASE, 1.0, &d.mask);
        for i in 0..3 {
            for j in 0..3 {
                // A_ze[i][j] = P[i][j] c_j + δ_ij k_inv_j
                if d.mask[i][j] {
                    m.add_var(i, 3 + j, sym_var(P_BASE, i, j), -0.5 * d.c[j]);
                }
            }
            m.add_var(i, 3 + i, TAU, -0.5 * d.k_inv[i]);
        }
        m
    }

    /// Builds the program.
    ///
    /// `B_z` is eliminated exactly: it appears only in the coupling block,
    /// where a larger `B_z` only helps, and in (2.43) `λP_z − B_z ⪰ r3 I`, so
    /// at any feasible point `B_z` can be raised to `λP_z − r3 I`. The
    /// coupling block is written with that value and (2.43) holds with
    /// equality; the certificate reports `B_z = λP_z − r3 I`.
    pub(crate) fn build(&self, form: Form) -> Program {
        let d = self.data;
        let mut p = Program::new(self.n_vars());
        // the 3×3 blocks lose row/column `a`, the coupling block `a` and `3 + a`
        let dropped: Vec<usize> = self.drop_axis.into_iter().collect();
        let dropped6: Vec<usize> = self
            .drop_axis
            .into_iter()
            .flat_map(|a| [a, 3 + a])
            .collect();
        let lmi = |p: &mut Program, mut m: SymAffine| {
            if m.dim() == 6 {
                m.drop_indices(&dropped6);
            } else {
                m.drop_indices(&dropped);
            }
            p.add_lmi(&m);
        };
        // τ ≥ 0, or τ = 1.
        match form {
            Form::Homogeneous(r) => {
                p.add_ge0(0.0, &[(TAU, 1.0)]);
                p.add_eq0(-1.0, &[(R1, r.w1), (R3, r.w3)]);
                p.set_cost(R2, 1.0);
            }
            Form::Level(r, s) => {
                p.add_eq0(-1.0, &[(TAU, 1.0)]);
                p.set_cost(R2, 1.0);
                p.set_cost(R1, -s * r.w1);
                p.set_cost(R3, -s * r.w3);
            }
            Form::Feasibility => {
                p.add_eq0(-1.0, &[(TAU, 1.0)]);
            }
        }
        // ρ1 (2.59): ½P_z ⪰ r1 I, ½λ_min(J) ≥ r1, r1 ≥ ρ1_min. Left out when
        // nothing uses r1 (max-decay certificate without b_s): P_z ≻ 0 then
        // still follows from the coupling block's λP_z − r3 I ⪰ 0, r3 > 0.
        let r1_unused = matches!(form, Form::Homogeneous(r) if r.w1 == 0.0) && self.b_s.is_none();
        if !r1_unused {
            let mut m = SymAffine::new(3);
            m.add_sym_var(0, P_BASE, 0.5, &d.mask);
            m.add_identity_var(R1, -1.0);
            lmi(&mut p, m);
            p.add_ge0(0.0, &[(TAU, 0.5 * d.j_min()), (R1, -1.0)]);
            p.add_ge0(0.0, &[(R1, 1.0), (TAU, -self.rho1_min)]);
        }
        // ρ2 (2.60): r2 I ⪰ ½P_z, r2 ≥ ½λ_max(J).
        let mut m = SymAffine::new(3);
        m.add_sym_var(0, P_BASE, -0.5, &d.mask);
        m.add_identity_var(R2, 1.0);
        lmi(&mut p, m);
        p.add_ge0(0.0, &[(R2, 1.0), (TAU, -0.5 * d.j_max())]);
        // Coupling (2.37), with (2.43) folded in.
        lmi(&mut p, self.coupling(true));
        // (2.41), (2.42) with the ρ3 epigraph (2.61).
        let mut m = SymAffine::new(3);
        self.a_e_block(&mut m, Some(d.omega_lo));
        lmi(&mut p, m);
        let mut m = SymAffine::new(3);
        self.a_e_block(&mut m, None);
        lmi(&mut p, m);
        p.add_ge0(0.0, &[(R3, 1.0), (TAU, -self.rho3_min)]);
        // (3.8): ρ2 − b_s ρ1 ≤ 0.
        if let Some(b_s) = self.b_s {
            p.add_ge0(0.0, &[(R1, b_s), (R2, -1.0)]);
        }
        if let KpMode::Free {
            lo,
            hi,
            e_omega,
            torque_cap,
        } = &self.k_p
        {
            for i in 0..3 {
                p.add_ge0(0.0, &[(KP_BASE + i, 1.0), (TAU, -lo[i])]);
                p.add_ge0(0.0, &[(KP_BASE + i, -1.0), (TAU, hi[i])]);
                p.add_ge0(0.0, &[(KP_BASE + i, -e_omega), (TAU, torque_cap[i])]);
            }
        }
        if let (OmegaMode::Free { lo, hi }, Some(v)) = (self.omega, self.omega_var()) {
            p.add_ge0(0.0, &[(v, 1.0), (TAU, -lo)]);
            p.add_ge0(0.0, &[(v, -1.0), (TAU, hi)]);
        }
        p
    }
}

/// Scales for the dimensionless margin of the infeasibility diagnosis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MarginScales {
    /// kg·m² scale for the `P_z` block (scaled units).
    pub inertia: f64,
    /// kg·m²/s scale for the other blocks (scaled units).
    pub rate: f64,
}

/// The margin program: `max t` s.t. `P_z ⪰ t·inertia·I` and every other block
/// `⪰ t·rate·I`, at fixed `K_P` (scaled). Variable `t` is [`R1`]; `τ = 1`.
pub(crate) fn margin_program(
    data: &Data,
    k_p: [f64; 3],
    sc: MarginScales,
) -> (Program, [BlockId; 5]) {
    let f = Formulation {
        data,
        k_p: KpMode::Fixed(k_p),
        omega: OmegaMode::Fixed,
        b_s: None,
        rho1_min: 0.0,
        rho3_min: 0.0,
        drop_axis: None,
    };
    let t = R1;
    let mut p = Program::new(BZ_BASE + 6);
    p.add_eq0(-1.0, &[(TAU, 1.0)]);
    p.add_eq0(0.0, &[(R2, 1.0)]); // unused here
    p.set_cost(t, -1.0);
    let mut m = SymAffine::new(3);
    m.add_sym_var(0, P_BASE, 1.0, &data.mask);
    m.add_identity_var(t, -sc.inertia);
    let id_p = p.add_lmi(&m);
    let mut m = f.coupling(false);
    m.add_identity_var(t, -sc.rate);
    let id_c = p.add_lmi(&m);
    // reuse the A_e blocks with R3 := t·rate through an equality r3 = rate·t
    let mut m = SymAffine::new(3);
    f.a_e_block(&mut m, Some(data.omega_lo));
    let id_e1 = p.add_lmi(&m);
    let mut m = SymAffine::new(3);
    f.a_e_block(&mut m, None);
    let id_e2 = p.add_lmi(&m);
    let mut m = SymAffine::new(3);
    m.add_sym_var(0, P_BASE, data.lambda, &data.mask);
    m.add_sym_var(0, BZ_BASE, -1.0, &data.mask);
    m.add_identity_var(R3, -1.0);
    let id_z = p.add_lmi(&m);
    p.add_eq0(0.0, &[(R3, 1.0), (t, -sc.rate)]);
    (p, [id_p, id_c, id_e1, id_e2, id_z])
}
