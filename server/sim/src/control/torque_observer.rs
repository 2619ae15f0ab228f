//! Torque observer for Chapter 5 (5.3.2): τ = J ω̇ + ω × Jω, with ω̇
//! estimated from the sampled gyro by
//!
//! * Levant's first-order robust exact differentiator (Levant 1998, "Robust
//!   exact differentiation via sliding mode technique", Automatica 34(3)):
//!   ż0 = −1.5 L^{1/2} |z0 − ω|^{1/2} sgn(z0 − ω) + z1,  ż1 = −1.1 L sgn(z0 − ω),
//!   with L a bound on |ω̈| (rad/s³). Discretised with two explicit Euler
//!   half steps per control period T (ω held between samples): the discrete
//!   differentiator keeps Levant's accuracy orders, |z0 − ω| = O(L T²) and
//!   |z1 − ω̇| = O(L T) without noise, O(√(L δ)) with noise of size δ
//!   (Levant 2003, IJC 76).
//! * Levant's second-order differentiator (Levant 2003, "Higher-order sliding
//!   modes, differentiation and output-feedback control", IJC 76(9/10); the
//!   non-recursive form with λ = (2, 2.12, 1.1) of Levant 2018), used as a
//!   smoother differentiator of the first derivative:
//!   ż0 = −2 L^{1/3}|s|^{2/3} sgn s + z1, ż1 = −2.12 L^{2/3}|s|^{1/3} sgn s + z2,
//!   ż2 = −1.1 L sgn s, s = z0 − ω, L a bound on |ω⃛| (rad/s⁴). Its ω̇ error is
//!   O(L^{1/3} δ^{2/3}) with noise δ against the first order's O(L^{1/2} δ^{1/2});
//!   four explicit Euler sub-steps per period (ω held).
//! * or a filtered derivative η s/(s+η)[ω], Tustin (bilinear) form
//!   d⁺ = ((2 − ηT)/(2 + ηT)) d + (2η/(2 + ηT)) (ω⁺ − ω), exact for ramps
//!   (a zero-order-hold form would bias the gain by ηT/(1 − e^{−ηT}) − 1,
//!   21 % at ηT = 0.4).
//!
//! Both run per axis; the estimate of the applied torque uses the nominal J.

use serde::{Deserialize, Serialize};

use crate::error::{FieldResult, check_positive};
use crate::math::{Vec3, cross, hadamard};

/// The ω̇ estimator of the torque observer. The default (also for a
/// configuration without the field) is the filtered derivative, the choice
/// of docs/adaptive.md §8.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
#[serde(rename_all = "snake_case")]
pub enum Differentiator {
    /// Levant's robust exact differentiator (first order).
    Levant,
    /// η s/(s+η) filtered derivative.
    #[default]
    Filtered,
    /// Levant's second-order robust exact differentiator, output ω̇.
    Levant2,
}

impl Differentiator {
    /// Checks `param` (named `field`) in the range of this differentiator: a
    /// filtered derivative's η ≤ 10⁴ 1/s, Levant's L ≤ 10⁹ rad/s³, the second
    /// order's L ≤ 10¹² rad/s⁴. (A configuration written before the filtered
    /// derivative became the default carries Levant's L = 2·10⁴ rad/s³
    /// without naming the differentiator; it fails here instead of flying
    /// η = 2·10⁴.)
    pub fn check_param(self, field: &str, param: f64) -> FieldResult<()> {
        let (max, unit) = match self {
            Differentiator::Filtered => (1e4, "1/s"),
            Differentiator::Levant => (1e9, "rad/s^3"),
            Differentiator::Levant2 => (1e12, "rad/s^4"),
        };
        check_positive(field, param, max, unit).map(|_| ())
    }
}

/// ω̇ and τ estimates from the gyro.
#[derive(Debug, Clone)]
pub struct TorqueObserver {
    method: Differentiator,
    /// Levant: L (rad/s³); Levant2: L (rad/s⁴); filtered: η (1/s).
    param: f64,
    inertia: Vec3,
    z0: Vec3,
    z1: Vec3,
    /// ω̈ estimate of the second-order differentiator.
    z2: Vec3,
}

impl TorqueObserver {
    /// `param` is L (rad/s³) for Levant, L (rad/s⁴) for Levant2, η (1/s) for
    /// the filtered derivative.
    pub fn new(method: Differentiator, param: f64, inertia: Vec3) -> Self {
        TorqueObserver {
            method,
            param,
            inertia,
            z0: [0.0; 3],
            z1: [0.0; 3],
            z2: [0.0; 3],
        }
    }

    /// Starts from the measured ω with ω̇ = `omega_dot0`.
    pub fn reset(&mut self, omega: Vec3, omega_dot0: Vec3) {
        self.z0 = omega;
        self.z1 = omega_dot0;
        self.z2 = [0.0; 3];
    }

    /// Consumes the gyro sample `omega`; returns (ω̇, τ) at this sample.
    pub fn update(&mut self, omega: Vec3, dt: f64) -> (Vec3, Vec3) {
        let wd = match self.method {
            Differentiator::Levant => {
                let l = self.param;
                let sl = l.sqrt();
                // Correct the state with the new sample first (so the output
                // uses it), in two half steps for the chattering amplitude.
                let h = 0.5 * dt;
                for _ in 0..2 {
                    for i in 0..3 {
                        let s = self.z0[i] - omega[i];
                        let sg = s.signum() * f64::from(u8::from(s != 0.0));
                        self.z0[i] += h * (-1.5 * sl * s.abs().sqrt() * sg + self.z1[i]);
                        self.z1[i] += h * (-1.1 * l * sg);
                    }
                }
                self.z1
            }
            Differentiator::Levant2 => {
                let l = self.param;
                let (l13, l23) = (l.cbrt(), l.cbrt() * l.cbrt());
                let h = 0.25 * dt;
                for _ in 0..4 {
                    for i in 0..3 {
                        let s = self.z0[i] - omega[i];
                        let sg = s.signum() * f64::from(u8::from(s != 0.0));
                        let a = s.abs().cbrt();
                        self.z0[i] += h * (-2.0 * l13 * a * a * sg + self.z1[i]);
                        self.z1[i] += h * (-2.12 * l23 * a * sg + self.z2[i]);
                        self.z2[i] += h * (-1.1 * l * sg);
                    }
                }
                self.z1
            }
            Differentiator::Filtered => {
                // z0: previous sample, z1: previous output.
                let et = self.param * dt;
                let (c1, c2) = ((2.0 - et) / (2.0 + et), 2.0 * self.param / (2.0 + et));
                for i in 0..3 {
                    self.z1[i] = c1 * self.z1[i] + c2 * (omega[i] - self.z0[i]);
                    self.z0[i] = omega[i];
                }
                self.z1
            }
        };
        let jw = hadamard(self.inertia, omega);
        let c = cross(omega, jw);
        let mut tau = [0.0; 3];
        for i in 0..3 {
            tau[i] = self.inertia[i] * wd[i] + c[i];
        }
        (wd, tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(method: Differentiator, param: f64) -> f64 {
        let mut o = TorqueObserver::new(method, param, [1.0; 3]);
        let w = |t: f64| 30.0 * (8.0 * t).sin();
        o.reset([w(0.0); 3], [240.0; 3]);
        let dt = 0.002;
        let mut worst: f64 = 0.0;
        for k in 1..1000 {
            let t = k as f64 * dt;
            let (wd, _) = o.update([w(t); 3], dt);
            if t > 0.2 {
                worst = worst.max((wd[0] - 240.0 * (8.0 * t).cos()).abs());
            }
        }
        worst
    }

    #[test]
    fn levant_differentiates_a_sine() {
        // |ω̈| ≤ 1920 rad/s³; L = 4000; stated bound 4 L T (the O(L T) order).
        let err = track(Differentiator::Levant, 4000.0);
        assert!(err < 4.0 * 4000.0 * 0.002, "max error {err}");
    }

    #[test]
    fn second_order_levant_differentiates_a_sine() {
        // |ω⃛| ≤ 15360 rad/s⁴; L = 3·10⁴. The discrete differentiator's ω̇
        // error is O(L T²) without noise (Levant 2003), with a large constant
        // for a held sample: measured 7.0 rad/s² ≈ 58 L T², 2.9 % of the
        // 240 rad/s² amplitude; stated bound 5 % (the filtered derivative's).
        let err = track(Differentiator::Levant2, 3e4);
        assert!(err < 12.0, "max error {err}");
    }

    #[test]
    fn second_order_levant_is_less_noisy_than_first_order() {
        // Constant ω̇ = 100 rad/s² plus white noise of 0.02 rad/s (the gyro's),
        // L of each tuned to the same signal class; RMS of the ω̇ error.
        let rms = |method, l| {
            let mut o = TorqueObserver::new(method, l, [1.0; 3]);
            o.reset([0.0; 3], [100.0; 3]);
            // The sensors' own normal draws, seeded.
            let mut rng = <rand_pcg::Pcg64Mcg as rand::SeedableRng>::seed_from_u64(12345);
            let g = crate::sensing::Gauss::default();
            let mut noise = || g.draw(&mut rng);
            let (mut sum, mut n) = (0.0, 0);
            for k in 1..5000 {
                let t = k as f64 * 0.002;
                let w = 100.0 * t + 0.02 * noise();
                let (wd, _) = o.update([w; 3], 0.002);
                if k > 500 {
                    sum += (wd[0] - 100.0).powi(2);
                    n += 1;
                }
            }
            (sum / f64::from(n)).sqrt()
        };
        let (e1, e2) = (
            rms(Differentiator::Levant, 2e4),
            rms(Differentiator::Levant2, 1e6),
        );
        assert!(e2 < e1, "first order {e1}, second order {e2}");
    }

    #[test]
    fn filtered_derivative_lags_but_tracks() {
        // Phase lead of η s/(s+η) at 8 rad/s: |1 − jη/(jω+η)|·240 ≈ 9.6 rad/s².
        let err = track(Differentiator::Filtered, 200.0);
        assert!(err < 12.0, "max error {err}");
    }

    #[test]
    fn torque_is_j_omega_dot_plus_gyroscopic_term() {
        let mut o = TorqueObserver::new(Differentiator::Filtered, 100.0, [1.0, 2.0, 3.0]);
        o.reset([1.0, 1.0, 0.0], [0.0; 3]);
        let (_, tau) = o.update([1.0, 1.0, 0.0], 0.002);
        // ω × Jω = [1,1,0] × [1,2,0] = [0, 0, 1]
        assert!(
            (tau[2] - 1.0).abs() < 1e-12 && tau[0].abs() < 1e-12,
            "{tau:?}"
        );
    }
}
