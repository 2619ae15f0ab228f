//! Rotor aerodynamics of the rotor-level truth (MODEL.md §1, Chapter 4.1.3):
//! thrust and drag moment (4.13) from blade-element/momentum theory driven by
//! each rotor's own axial inflow, and an empirical induced-velocity model in
//! the vortex-ring state. The motor dynamics (4.12) are in `motor.rs`.
//!
//! # Aerodynamics
//! For a rotor of radius R at speed Ω with axial climb velocity V (velocity of
//! the hub along +b3 relative to still air; V > 0 means air enters the disk
//! from above), write λ_c = V/(ΩR) and λ_i = v_i/(ΩR).
//!
//! * Blade element (untwisted blade, solidity σ, lift slope a, pitch θ₀):
//!   C_T = (σa/2)(θ₀/3 − (λ_c + λ_i)/2),  C_Q = (λ_c + λ_i) C_T + σ C_d0/8.
//! * Momentum theory, climb and hover (V ≥ 0), the axial case of (4.7)–(4.10):
//!   C_T = 2 λ_i (λ_c + λ_i), i.e. T = 2ρA v_i (V + v_i). Combined with the
//!   blade element relation it gives a quadratic in λ_i, solved in closed form.
//! * Descent (V < 0): with v_h = √(T/(2ρA)) and x = V/v_h,
//!   - windmill-brake state (x ≤ −2): v_i/v_h = −x/2 − √(x²/4 − 1) (momentum theory);
//!   - vortex-ring and turbulent-wake states (−2 < x < 0), where momentum
//!     theory fails: Leishman's empirical fit (Principles of Helicopter
//!     Aerodynamics, 2nd ed., §2.14) v_i/v_h = κ + k1 x + k2 x² + k3 x³ + k4 x⁴ with
//!     κ = 1.15, k1 = −1.125, k2 = −1.372, k3 = −1.718, k4 = −0.655, minus the linear
//!     correction 0.15 + 0.013·(−x) that makes it meet momentum theory (v_i = v_h)
//!     at both ends x = 0 and x = −2. It peaks near x ≈ −1 at v_i ≈ 1.8 v_h: the
//!     induced flow eats most of the inflow a descent would otherwise remove,
//!     the vortex-ring state's loss of thrust against a naive momentum estimate.
//!
//!   The coupling with the blade-element thrust is solved by a short
//!   fixed-point iteration (two passes) warm-started from the previous step.
//!
//! θ₀ and C_d0 are calibrated so that in hover T = k_f Ω² and Q = k_m T
//! exactly (the vehicle file's k_f and k_m). Negative thrust (a propeller
//! driven into reverse loading) is clipped to zero.
//!
//! The coefficients T/Ω² and Q/Ω² are recomputed every second physics step
//! (1 ms at the default 0.5 ms step) from the inflow at that time and held in
//! between (the inflow changes on a 10 ms scale); the rotor speed itself is
//! integrated by RK4 at every step.
//!

use crate::math::Vec3;
use crate::vehicle::Vehicle;
use wide::{CmpGe, CmpGt, CmpLt, CmpNe, f64x4};

/// Newton steps of the edgewise inflow solve (quadratic convergence from
/// the axial solution: six steps reach round-off at flight speeds).
const EDGEWISE_NEWTON_STEPS: usize = 6;

const LEISHMAN: [f64; 5] = [1.15, -1.125, -1.372, -1.718, -0.655];

/// Constants of one rotor type, derived from the vehicle and the air density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorAero {
    /// ρ π R⁴, kg·m (T = ρπR⁴ Ω² C_T).
    pub rho_a_r2: f64,
    pub radius_m: f64,
    /// σa/4.
    pub half_sigma_a_over_2: f64,
    /// Collective pitch θ₀, rad (calibrated).
    pub theta0_rad: f64,
    /// σ C_d0 / 8 (calibrated).
    pub profile_cq: f64,
    /// Hover thrust coefficient C_T0 = k_f/(ρπR⁴).
    pub ct_hover: f64,
    /// Hover inflow ratio λ_h = √(C_T0/2).
    pub lambda_hover: f64,
    /// 2θ₀/3 of the blade-element C_T (precomputed: a division per call otherwise).
    two_theta0_over_3: f64,
    /// ρπR⁴·R, kg·m² (Q = ρπR⁴·R Ω² C_Q).
    rho_a_r2_r: f64,
}

/// The loads of the four rotors at one inflow sample (see
/// [`RotorAero::loads4`]): per rotor T/Ω² and Q/Ω², and the induced inflow
/// ratios that warm-start the next sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorLoads4 {
    pub thrust_per_omega2: [f64; 4],
    pub torque_per_omega2: [f64; 4],
    pub lambda_i: [f64; 4],
}

/// [`RotorLoads4`] in lanes, inside the solves.
#[derive(Debug, Clone, Copy)]
struct Lanes4 {
    thrust_per_omega2: f64x4,
    torque_per_omega2: f64x4,
    lambda_i: f64x4,
}

impl Lanes4 {
    #[inline(always)]
    fn to_loads(self) -> RotorLoads4 {
        RotorLoads4 {
            thrust_per_omega2: self.thrust_per_omega2.to_array(),
            torque_per_omega2: self.torque_per_omega2.to_array(),
            lambda_i: self.lambda_i.to_array(),
        }
    }
}

/// Aerodynamic state of a rotor at one inflow.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorLoad {
    /// Thrust coefficient T/Ω², N/(rad/s)².
    pub thrust_per_omega2: f64,
    /// Drag-moment coefficient Q/Ω², N·m/(rad/s)².
    pub torque_per_omega2: f64,
    /// Induced velocity, m/s.
    pub induced_velocity_m_s: f64,
}

impl RotorAero {
    /// Calibrates θ₀ and C_d0 to the vehicle's hover k_f and k_m.
    pub fn new(v: &Vehicle, air_density_kg_m3: f64) -> RotorAero {
        let r = v.rotor_radius_m;
        let rho_a_r2 = air_density_kg_m3 * std::f64::consts::PI * r.powi(4);
        let ct0 = v.thrust_coefficient_n_per_rad2_s2 / rho_a_r2;
        let lh = (ct0 / 2.0).sqrt();
        let sa = v.rotor_solidity * v.blade_lift_slope_per_rad;
        let theta0 = 3.0 * (2.0 * ct0 / sa + lh / 2.0);
        let cq0 = v.drag_torque_ratio_m * ct0 / r;
        RotorAero {
            rho_a_r2,
            radius_m: r,
            half_sigma_a_over_2: sa / 4.0,
            theta0_rad: theta0,
            profile_cq: cq0 - lh * ct0,
            ct_hover: ct0,
            lambda_hover: lh,
            two_theta0_over_3: 2.0 * theta0 / 3.0,
            rho_a_r2_r: rho_a_r2 * r,
        }
    }

    /// Blade-element thrust coefficient for a total inflow ratio λ.
    #[inline]
    fn blade_ct(&self, lambda: f64) -> f64 {
        let a = self.half_sigma_a_over_2;
        a * (self.two_theta0_over_3 - lambda)
    }

    /// Loads at rotor speed `omega` (rad/s) and axial climb velocity `v_climb`
    /// (m/s). `lambda_i_guess` warm-starts the descent iteration; the returned
    /// induced inflow ratio can be fed back next step. The plant uses the
    /// four-rotor form `loads4`; this scalar one is its reference (the tests
    /// compare them bit for bit and check the momentum-theory facts on it).
    #[inline]
    pub fn load(&self, omega: f64, v_climb: f64, lambda_i_guess: f64) -> (RotorLoad, f64) {
        if omega < 1.0 {
            return (RotorLoad::default(), lambda_i_guess);
        }
        let tip = omega * self.radius_m;
        let lc = v_climb / tip;
        let a = self.half_sigma_a_over_2;
        let (ct, li) = if lc >= 0.0 {
            // 2λ_i² + (2λ_c + A)λ_i + A(λ_c − 2θ₀/3) = 0, A = σa/4.
            let b = 2.0 * lc + a;
            let c = a * (lc - self.two_theta0_over_3);
            let disc = (b * b - 8.0 * c).max(0.0);
            let li = ((-b + disc.sqrt()) / 4.0).max(0.0);
            let ct = 2.0 * li * (lc + li);
            (ct.max(0.0), li)
        } else {
            let mut li = if lambda_i_guess > 0.0 {
                lambda_i_guess
            } else {
                self.lambda_hover
            };
            let mut ct = 0.0;
            for _ in 0..2 {
                ct = self.blade_ct(lc + li).max(0.0);
                let lh = (ct / 2.0).sqrt();
                if lh < 1e-9 {
                    li = 0.0;
                    break;
                }
                let x = lc / lh;
                let next = lh * induced_ratio_descent(x);
                li = 0.5 * (li + next);
            }
            (ct, li)
        };
        let lambda = lc + li;
        let cq = lambda * ct + self.profile_cq;
        let load = RotorLoad {
            thrust_per_omega2: self.rho_a_r2 * ct,
            torque_per_omega2: self.rho_a_r2_r * cq,
            induced_velocity_m_s: li * tip,
        };
        (load, li)
    }

    /// [`RotorAero::load`] with the edgewise term of (4.7)–(4.10): in climb
    /// and hover (λ_c ≥ 0) the induced inflow solves
    /// C_T = 2 λ_i √((λ_c + λ_i)² + μ²), μ = V_edge/(ΩR), with the
    /// blade-element C_T = (σa/4)(2θ₀/3 − λ_c − λ_i) (the blade element's own
    /// μ² terms are left out). The residual is convex and increasing in λ_i
    /// and the axial solution lies at or above the root, so Newton's method
    /// from it converges monotonically. Descent (λ_c < 0) keeps the axial
    /// vortex-ring fit of [`RotorAero::load`].
    pub fn load_edgewise(
        &self,
        omega: f64,
        v_climb: f64,
        v_edge: f64,
        lambda_i_guess: f64,
    ) -> (RotorLoad, f64) {
        let (axial, li0) = self.load(omega, v_climb, lambda_i_guess);
        let tip = omega * self.radius_m;
        let lc = v_climb / tip;
        if omega < 1.0 || lc.is_nan() || lc < 0.0 || v_edge == 0.0 || !v_edge.is_finite() {
            return (axial, li0);
        }
        let mu = v_edge / tip;
        let a = self.half_sigma_a_over_2;
        let mut li = li0;
        for _ in 0..EDGEWISE_NEWTON_STEPS {
            let l = lc + li;
            let r = (l * l + mu * mu).sqrt();
            let g = 2.0 * li * r - a * (self.two_theta0_over_3 - l);
            let dg = 2.0 * r + 2.0 * li * l / r.max(1e-300) + a;
            li = (li - g / dg).max(0.0);
        }
        let ct = self.blade_ct(lc + li).max(0.0);
        let cq = (lc + li) * ct + self.profile_cq;
        let load = RotorLoad {
            thrust_per_omega2: self.rho_a_r2 * ct,
            torque_per_omega2: self.rho_a_r2_r * cq,
            induced_velocity_m_s: li * tip,
        };
        (load, li)
    }

    /// [`RotorAero::load`] for the four rotors at once: the same arithmetic
    /// in the same order (bit-identical results), four lanes wide (two SSE2
    /// registers), without a branch on the flow state. Every rotor evaluates
    /// both the climb/hover closed form (axial (4.7)–(4.10)) and the two
    /// descent passes, and keeps the one its λ_c selects; a descent pass whose
    /// v_h vanishes ends with λ_i = 0 as `load`'s early exit does. The solve is
    /// bound by div/sqrt: four lanes share each instruction and its latency.
    #[inline]
    pub fn loads4(
        &self,
        omega: [f64; 4],
        v_climb: [f64; 4],
        lambda_i_guess: [f64; 4],
    ) -> RotorLoads4 {
        let w = f64x4::new(omega);
        let lc = f64x4::new(v_climb) / (w * f64x4::splat(self.radius_m));
        self.axial4(w, lc, f64x4::new(lambda_i_guess)).to_loads()
    }

    /// [`RotorAero::loads4`] in lanes, from the rotor speeds `w` and the
    /// climb inflow ratios `lc` = V/(ΩR) (shared with the edgewise solve).
    #[inline(always)]
    fn axial4(&self, w: f64x4, lc: f64x4, g: f64x4) -> Lanes4 {
        let k = f64x4::splat;
        let zero = k(0.0);
        let a = k(self.half_sigma_a_over_2);
        let t23 = k(self.two_theta0_over_3);
        // Climb and hover: 2λ_i² + (2λ_c + A)λ_i + A(λ_c − 2θ₀/3) = 0.
        // (`fast_max(x, 0)` is x > 0 ? x : 0, what `f64::max(x, 0.0)` gives.)
        let b = k(2.0) * lc + a;
        let c = a * (lc - t23);
        let disc = (b * b - k(8.0) * c).fast_max(zero);
        let li_up = ((-b + disc.sqrt()) / k(4.0)).fast_max(zero);
        let ct_up = (k(2.0) * li_up * (lc + li_up)).fast_max(zero);
        // Descent (λ_c < 0 or NaN), first pass from the warm start.
        let descent = !lc.cmp_ge(zero);
        let (ct, li) = if descent.any() {
            self.descent4(a, t23, lc, g, descent, ct_up, li_up)
        } else {
            (ct_up, li_up)
        };
        let cq = (lc + li) * ct + k(self.profile_cq);
        // A stopped rotor (Ω < 1 rad/s) carries no load and keeps its guess.
        let stopped = w.cmp_lt(k(1.0));
        Lanes4 {
            thrust_per_omega2: stopped.blend(zero, k(self.rho_a_r2) * ct),
            torque_per_omega2: stopped.blend(zero, k(self.rho_a_r2_r) * cq),
            lambda_i: stopped.blend(g, li),
        }
    }

    /// [`RotorAero::load_edgewise`] for the four rotors at once: the axial
    /// loads of [`RotorAero::loads4`], then the Newton steps of the edgewise
    /// relation (4.7)–(4.10) in `f64x4` lanes for the rotors in climb or
    /// hover with a finite, non-zero edgewise speed `v_edge` (m/s); the
    /// other rotors keep their axial loads. The same arithmetic in the same
    /// order as the scalar form (bit-identical results, tested): the solve is
    /// a chain of square roots and divisions, and four lanes share each one.
    #[inline]
    pub fn loads4_edgewise(
        &self,
        omega: [f64; 4],
        v_climb: [f64; 4],
        v_edge: [f64; 4],
        lambda_i_guess: [f64; 4],
    ) -> RotorLoads4 {
        let k = f64x4::splat;
        let zero = k(0.0);
        let w = f64x4::new(omega);
        let tip = w * k(self.radius_m);
        let lc = f64x4::new(v_climb) / tip;
        let axial = self.axial4(w, lc, f64x4::new(lambda_i_guess));
        let ve = f64x4::new(v_edge);
        // `load_edgewise` keeps the axial loads for Ω < 1, λ_c < 0 or NaN,
        // and a zero or non-finite edgewise speed.
        let solve = !w.cmp_lt(k(1.0)) & lc.cmp_ge(zero) & ve.cmp_ne(zero) & ve.is_finite();
        if solve.none() {
            return axial.to_loads();
        }
        let mu = ve / tip;
        let a = k(self.half_sigma_a_over_2);
        let t23 = k(self.two_theta0_over_3);
        let mut li = axial.lambda_i;
        for _ in 0..EDGEWISE_NEWTON_STEPS {
            let l = lc + li;
            let r = (l * l + mu * mu).sqrt();
            let g = k(2.0) * li * r - a * (t23 - l);
            let dg = k(2.0) * r + k(2.0) * li * l / r.fast_max(k(1e-300)) + a;
            li = (li - g / dg).fast_max(zero);
        }
        let lambda = lc + li;
        let ct = (a * (t23 - lambda)).fast_max(zero);
        let cq = lambda * ct + k(self.profile_cq);
        let keep = |solved: f64x4, axial: f64x4| solve.blend(solved, axial).to_array();
        RotorLoads4 {
            thrust_per_omega2: keep(k(self.rho_a_r2) * ct, axial.thrust_per_omega2),
            torque_per_omega2: keep(k(self.rho_a_r2_r) * cq, axial.torque_per_omega2),
            lambda_i: keep(li, axial.lambda_i),
        }
    }

    /// The descent lanes of [`RotorAero::loads4`]: two passes of the
    /// vortex-ring fit from the warm start `g`; lanes outside `descent` keep
    /// the climb solution (`ct_up`, `li_up`).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn descent4(
        &self,
        a: f64x4,
        t23: f64x4,
        lc: f64x4,
        g: f64x4,
        descent: f64x4,
        ct_up: f64x4,
        li_up: f64x4,
    ) -> (f64x4, f64x4) {
        let k = f64x4::splat;
        let zero = k(0.0);
        let li0 = g.cmp_gt(zero).blend(g, k(self.lambda_hover));
        let ct1 = (a * (t23 - (lc + li0))).fast_max(zero);
        let lh1 = (ct1 / k(2.0)).sqrt();
        let dead1 = lh1.cmp_lt(k(1e-9));
        let r1 = induced_ratio_descent4(lc / lh1, descent & !dead1);
        let li1 = dead1.blend(zero, k(0.5) * (li0 + lh1 * r1));
        // Second pass (its result unused after a vanishing first one).
        let ct2 = (a * (t23 - (lc + li1))).fast_max(zero);
        let lh2 = (ct2 / k(2.0)).sqrt();
        let dead2 = lh2.cmp_lt(k(1e-9));
        let r2 = induced_ratio_descent4(lc / lh2, descent & !dead1 & !dead2);
        let li2 = dead2.blend(zero, k(0.5) * (li1 + lh2 * r2));
        (
            descent.blend(dead1.blend(ct1, ct2), ct_up),
            descent.blend(dead1.blend(zero, li2), li_up),
        )
    }
}

/// [`induced_ratio_descent`] in four lanes: the vortex-ring fit, with the
/// lanes of `needed` that fall outside −2 < x < 0 (never in flight) redone
/// by the scalar formula. Lanes outside `needed` are left as they come.
#[inline(always)]
fn induced_ratio_descent4(x: f64x4, needed: f64x4) -> f64x4 {
    let k = f64x4::splat;
    let [k0, k1, k2, k3, k4] = LEISHMAN;
    let poly = k(k0) + x * (k(k1) + x * (k(k2) + x * (k(k3) + x * k(k4))));
    let ring = poly - k(0.15) - k(0.013) * (-x);
    let fit = x.cmp_gt(k(-2.0)) & x.cmp_lt(k(0.0));
    if (needed & !fit).any() {
        ratio_lanes_outside_fit(x, ring)
    } else {
        ring
    }
}

#[cold]
#[inline(never)]
fn ratio_lanes_outside_fit(x: f64x4, ring: f64x4) -> f64x4 {
    let (x, mut r) = (x.to_array(), ring.to_array());
    for i in 0..4 {
        r[i] = induced_ratio_descent(x[i]);
    }
    f64x4::new(r)
}

/// v_i/v_h in descent as a function of x = V/v_h < 0 (see module docs).
///
/// The vortex-ring fit is the only case a descent meets in flight; the
/// momentum-theory ends (x ≤ −2, x ≥ 0) live in a separate, never-inlined
/// function so that the compiler does not speculate their square roots on
/// every call (the solve is bound by div/sqrt throughput).
#[inline]
pub fn induced_ratio_descent(x: f64) -> f64 {
    if x > -2.0 && x < 0.0 {
        let [k0, k1, k2, k3, k4] = LEISHMAN;
        let poly = k0 + x * (k1 + x * (k2 + x * (k3 + x * k4)));
        poly - 0.15 - 0.013 * (-x)
    } else {
        induced_ratio_momentum(x)
    }
}

/// [`induced_ratio_descent`] written out over all x: also the windmill-brake
/// and climb ends of momentum theory.
#[cold]
#[inline(never)]
fn induced_ratio_momentum(x: f64) -> f64 {
    if x <= -2.0 {
        -x / 2.0 - (x * x / 4.0 - 1.0).max(0.0).sqrt()
    } else if x < 0.0 {
        let [k0, k1, k2, k3, k4] = LEISHMAN;
        let poly = k0 + x * (k1 + x * (k2 + x * (k3 + x * k4)));
        poly - 0.15 - 0.013 * (-x)
    } else {
        -x / 2.0 + (x * x / 4.0 + 1.0).sqrt()
    }
}

/// Axial climb velocity of each hub: (Rᵀ v + ω × p_i) · b3, m/s.
#[inline]
pub fn hub_climb_velocities(vel_body: Vec3, omega_body: Vec3, hubs: &[Vec3; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for i in 0..4 {
        let p = hubs[i];
        // z-component of ω × p: ω1 p2 − ω2 p1.
        out[i] = vel_body[2] + omega_body[0] * p[1] - omega_body[1] * p[0];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::builtin;

    fn aero() -> (RotorAero, Vehicle) {
        let v = builtin("crazyflie2").unwrap();
        (RotorAero::new(&v, 1.225), v)
    }

    /// Same bits, or both NaN.
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn descent_ratio_fast_path_is_the_full_formula() {
        for k in -4000..=400 {
            let x = k as f64 * 1e-3;
            for x in [
                x,
                x + 1e-17,
                -1e-300,
                -0.0,
                0.0,
                f64::NAN,
                f64::NEG_INFINITY,
            ] {
                let (a, b) = (induced_ratio_descent(x), induced_ratio_momentum(x));
                assert!(same(a, b), "x = {x}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn four_rotor_solve_is_bit_identical_to_the_scalar_one() {
        let (a, _) = aero();
        let omegas = [0.0, 0.5, 1.0, 3.0, 500.0, 2000.0, 2600.0, f64::NAN];
        let climbs = [
            -40.0,
            -12.0,
            -8.0,
            -3.0,
            -1.0,
            -0.1,
            -1e-300,
            -0.0,
            0.0,
            1e-12,
            0.5,
            3.0,
            20.0,
            f64::NAN,
        ];
        let guesses = [0.0, -0.1, 0.02, 0.05, 0.3];
        let mut cases = Vec::new();
        for &w in &omegas {
            for &v in &climbs {
                for &g in &guesses {
                    cases.push((w, v, g));
                }
            }
        }
        // Every case in every lane, next to different neighbours.
        for (k, chunk) in cases.windows(4).enumerate() {
            let mut lanes = [chunk[0], chunk[1], chunk[2], chunk[3]];
            lanes.rotate_left(k % 4);
            let l4 = a.loads4(lanes.map(|c| c.0), lanes.map(|c| c.1), lanes.map(|c| c.2));
            for i in 0..4 {
                let (w, v, g) = lanes[i];
                let (l, li) = a.load(w, v, g);
                assert!(
                    same(l4.thrust_per_omega2[i], l.thrust_per_omega2)
                        && same(l4.torque_per_omega2[i], l.torque_per_omega2)
                        && same(l4.lambda_i[i], li),
                    "omega {w}, v {v}, guess {g}: {l4:?} lane {i} vs {l:?}, {li}"
                );
            }
        }
    }

    #[test]
    fn four_rotor_edgewise_solve_is_bit_identical_to_the_scalar_one() {
        let (a, _) = aero();
        let omegas = [0.0, 0.5, 1.0, 3.0, 500.0, 2000.0, 2600.0, f64::NAN];
        let climbs = [-8.0, -0.1, -0.0, 0.0, 1e-12, 0.5, 3.0, 20.0, f64::NAN];
        let edges = [
            0.0,
            -0.0,
            1e-300,
            1e-9,
            0.3,
            2.0,
            8.0,
            40.0,
            -1.5,
            f64::INFINITY,
            f64::NAN,
        ];
        let guesses = [0.0, 0.02, 0.3];
        let mut cases = Vec::new();
        for &w in &omegas {
            for &v in &climbs {
                for &e in &edges {
                    for &g in &guesses {
                        cases.push((w, v, e, g));
                    }
                }
            }
        }
        // Every case in every lane, next to different neighbours (some
        // groups with no lane to solve, most with a mix).
        for (k, chunk) in cases.windows(4).enumerate() {
            let mut lanes = [chunk[0], chunk[1], chunk[2], chunk[3]];
            lanes.rotate_left(k % 4);
            let l4 = a.loads4_edgewise(
                lanes.map(|c| c.0),
                lanes.map(|c| c.1),
                lanes.map(|c| c.2),
                lanes.map(|c| c.3),
            );
            for i in 0..4 {
                let (w, v, e, g) = lanes[i];
                let (l, li) = a.load_edgewise(w, v, e, g);
                assert!(
                    same(l4.thrust_per_omega2[i], l.thrust_per_omega2)
                        && same(l4.torque_per_omega2[i], l.torque_per_omega2)
                        && same(l4.lambda_i[i], li),
                    "omega {w}, v {v}, edge {e}, guess {g}: {l4:?} lane {i} vs {l:?}, {li}"
                );
            }
        }
    }

    #[test]
    fn hover_matches_vehicle_constants() {
        let (a, v) = aero();
        let (l, _) = a.load(2000.0, 0.0, 0.0);
        let kf = v.thrust_coefficient_n_per_rad2_s2;
        assert!(
            (l.thrust_per_omega2 - kf).abs() < 1e-12 * 1e4 * kf,
            "{} vs {kf}",
            l.thrust_per_omega2
        );
        let km = l.torque_per_omega2 / l.thrust_per_omega2;
        assert!((km - v.drag_torque_ratio_m).abs() < 1e-9);
    }

    #[test]
    fn hover_induced_velocity_is_momentum_closed_form() {
        let (a, v) = aero();
        let omega = 2300.0;
        let (l, _) = a.load(omega, 0.0, 0.0);
        let thrust = l.thrust_per_omega2 * omega * omega;
        let area = std::f64::consts::PI * v.rotor_radius_m.powi(2);
        let vh = (thrust / (2.0 * 1.225 * area)).sqrt();
        assert!(
            (l.induced_velocity_m_s - vh).abs() < 1e-9 * vh,
            "{} vs {vh}",
            l.induced_velocity_m_s
        );
    }

    #[test]
    fn thrust_falls_in_climb_as_momentum_theory_says() {
        let (a, v) = aero();
        let omega = 2300.0;
        let area = std::f64::consts::PI * v.rotor_radius_m.powi(2);
        let mut last = f64::INFINITY;
        for k in 0..20 {
            let vc = 0.25 * k as f64;
            let (l, _) = a.load(omega, vc, 0.0);
            let t = l.thrust_per_omega2 * omega * omega;
            assert!(t < last || k == 0, "thrust must fall with climb inflow");
            // Momentum theory holds at every climb speed: T = 2ρA v_i (V + v_i).
            let vi = l.induced_velocity_m_s;
            let mt = 2.0 * 1.225 * area * vi * (vc + vi);
            assert!((t - mt).abs() < 1e-9 * t.max(1e-6), "{t} vs {mt}");
            last = t;
        }
    }

    #[test]
    fn vortex_ring_loses_thrust_and_curve_is_continuous() {
        assert!((induced_ratio_descent(0.0) - 1.0).abs() < 1e-12);
        assert!((induced_ratio_descent(-2.0) - 1.0).abs() < 2e-3);
        let peak = induced_ratio_descent(-1.0);
        assert!(peak > 1.6 && peak < 2.0, "{peak}");
        let (a, _) = aero();
        let omega = 2300.0;
        let (hover, _) = a.load(omega, 0.0, 0.0);
        let vh = hover.induced_velocity_m_s;
        // In the vortex-ring state (V ≈ −v_h) the induced velocity far exceeds
        // v_h, so the fixed-pitch rotor gains much less thrust from the descent
        // than the total inflow V + v_h alone would give.
        let (vrs, _) = a.load(omega, -vh, 0.0);
        assert!(
            vrs.induced_velocity_m_s > 1.5 * vh,
            "{} vs {vh}",
            vrs.induced_velocity_m_s
        );
        let naive = a.rho_a_r2 * a.blade_ct((-vh + vh) / (omega * a.radius_m));
        assert!(vrs.thrust_per_omega2 < naive);
        assert!(vrs.thrust_per_omega2 > 0.0);
        // Small descent and small climb give nearly the same thrust.
        let (up, _) = a.load(2300.0, 1e-4, 0.0);
        let (down, _) = a.load(2300.0, -1e-4, 0.0);
        assert!(
            (up.thrust_per_omega2 - down.thrust_per_omega2).abs() < 1e-3 * up.thrust_per_omega2
        );
    }

    #[test]
    fn edgewise_inflow_obeys_the_momentum_relation_and_adds_lift() {
        let (a, v) = aero();
        let omega = 2300.0;
        let area = std::f64::consts::PI * v.rotor_radius_m.powi(2);
        let (hover, _) = a.load(omega, 0.0, 0.0);
        let (same, _) = a.load_edgewise(omega, 0.0, 0.0, 0.0);
        assert_eq!(hover, same);
        let mut last = hover.thrust_per_omega2;
        for (vc, ve) in [(0.0, 0.5), (0.0, 1.0), (0.0, 3.0), (0.0, 8.0), (1.0, 2.0)] {
            let (l, _) = a.load_edgewise(omega, vc, ve, 0.0);
            let t = l.thrust_per_omega2 * omega * omega;
            let vi = l.induced_velocity_m_s;
            // (4.7)–(4.10): T = 2ρA v_i √((V sinα + v_i)² + (V cosα)²).
            let mt = 2.0 * 1.225 * area * vi * ((vc + vi).powi(2) + ve * ve).sqrt();
            assert!((t - mt).abs() < 1e-9 * t, "{vc} {ve}: {t} vs {mt}");
            if vc == 0.0 {
                // Translational lift: edgewise flow lowers v_i, thrust rises.
                assert!(l.thrust_per_omega2 > last, "{ve}");
                assert!(vi < hover.induced_velocity_m_s);
                last = l.thrust_per_omega2;
            }
        }
    }
}
