//! Settings that several controllers share, described once: the loop gains
//! of backstepping (4.28) that every adaptive design keeps (4.20), (5.18),
//! (5.36), the parameter boxes of their estimators, the axes a design flies
//! and the torque observer. Each controller lists the ones it has in its
//! own [`Described::SETTINGS`](crate::settings::Described).

use crate::error::{FieldResult, check_range};
use crate::math::Vec3;
use crate::settings::{Choice, Setting};

pub const K1: Setting = Setting::axes("k1", "K1", "N*m*s/rad", 0.0, 1.0)
    .log()
    .doc("angular-velocity error gain")
    .eq("(4.28)");
pub const K2: Setting = Setting::axes("k2", "K2", "N*m/rad", 0.0, 100.0)
    .log()
    .doc("filter-state input gain")
    .eq("(4.28)");
pub const LAMBDA: Setting = Setting::real("lambda_per_s", "λ", "1/s", 0.0, 5000.0)
    .exclusive_min()
    .log()
    .doc("filter pole")
    .eq("(4.28)");
/// Q2⁻¹ of the adaptive designs, strictly positive.
pub const Q2_INV: Setting = Setting::axes("q2_inv", "Q2⁻¹", "N*m/rad", 0.0, 100.0)
    .exclusive_min()
    .log()
    .doc("coupling of e_ω into the torque loop")
    .eq("(4.28)");
pub const K3: Setting = Setting::axes("k3", "K3", "1/s", 0.0, 10_000.0)
    .doc("torque-error gain")
    .eq("(4.28)");

/// The lower bound of the parameter estimates' lag parameter â, 1/s.
pub const A_MIN: Setting = Setting::real("a_min", "a_min", "1/s", 0.0, 1e4)
    .exclusive_min()
    .log()
    .doc("â ≥ a_min")
    .eq("(4.44)");
pub const B_MIN: Setting = Setting::real("b_min", "b_min", "1/s", 0.0, 1e4)
    .exclusive_min()
    .log()
    .doc("b̂ ≥ b_min")
    .eq("(4.45)");

/// Box of [θ1, θ2, θ3] and [θ4, θ5, θ6]: the three entries are the components
/// [1, ψ1 or ω_d, ψ2 or ω̇_d] of the regressor, not body axes.
pub const THETA_A_MIN: Setting =
    Setting::axes("theta_a_min", "θ_a min", "1/s, 1/rad, s/rad", -1e4, 1e4)
        .doc("lower box of [θ1, θ2, θ3] (regressor components, not axes)");
pub const THETA_A_MAX: Setting =
    Setting::axes("theta_a_max", "θ_a max", "1/s, 1/rad, s/rad", -1e4, 1e4)
        .doc("upper box of [θ1, θ2, θ3] (≥ the lower box)");
pub const THETA_B_MIN: Setting =
    Setting::axes("theta_b_min", "θ_b min", "1/s, 1/rad, s/rad", -1e4, 1e4)
        .doc("lower box of [θ4, θ5, θ6]");
pub const THETA_B_MAX: Setting =
    Setting::axes("theta_b_max", "θ_b max", "1/s, 1/rad, s/rad", -1e4, 1e4)
        .doc("upper box of [θ4, θ5, θ6] (≥ the lower box)");

pub const EPS1: Setting = Setting::real("eps1", "ε1", "s/rad", 0.0, 100.0)
    .exclusive_min()
    .log()
    .doc("ψ1 saturation")
    .eq("(5.6)");
pub const EPS2: Setting = Setting::real("eps2", "ε2", "s^2/rad", 0.0, 100.0)
    .exclusive_min()
    .log()
    .doc("ψ2 saturation")
    .eq("(5.7)");
pub const TORQUE_SCALE: Setting = Setting::real("torque_scale", "τ_s/J", "rad/s^2", 0.0, 1e7)
    .exclusive_min()
    .log()
    .doc("numerical torque scale of the estimator");

pub const AXES: Setting = Setting::choice(
    "axes",
    "axes",
    &[
        Choice {
            value: "flip",
            label: "flip axis only",
            doc: "the design on the axes of the active flip axis (|a_f,i| ≥ 0.3, Chapter 5.3.2), the linear controller (2.12) on the others",
        },
        Choice {
            value: "all",
            label: "all axes",
            doc: "the design on all three axes",
        },
    ],
);

pub const DIFFERENTIATOR: Setting = Setting::choice(
    "differentiator",
    "torque observer",
    &[
        Choice {
            value: "levant",
            label: "Levant (first order)",
            doc: "robust exact differentiator; observer_param is L, rad/s³ (≤ 10⁹)",
        },
        Choice {
            value: "filtered",
            label: "filtered derivative",
            doc: "η s/(s+η); observer_param is η, 1/s (≤ 10⁴)",
        },
        Choice {
            value: "levant2",
            label: "Levant (second order)",
            doc: "second-order robust exact differentiator; observer_param is L, rad/s⁴ (≤ 10¹²)",
        },
    ],
);

/// η or L of the torque observer; the range of the chosen differentiator is
/// checked by [`super::Differentiator::check_param`] (the widest is stated here).
pub const OBSERVER_PARAM: Setting =
    Setting::real("observer_param", "η or L", "1/s or rad/s^3", 0.0, 1e12)
        .exclusive_min()
        .log()
        .doc("η of the filtered derivative (1/s, ≤ 10⁴), L of Levant's differentiator (rad/s³, ≤ 10⁹) or of the second order (rad/s⁴, ≤ 10¹²)");

/// The parameter boxes: each upper bound at or above its lower bound.
pub fn check_boxes(a_min: Vec3, a_max: Vec3, b_min: Vec3, b_max: Vec3) -> FieldResult<()> {
    for (name, lo, hi) in [("theta_a", a_min, a_max), ("theta_b", b_min, b_max)] {
        for i in 0..3 {
            check_range(&format!("{name}_max[{i}]"), hi[i], lo[i], 1e4, "")?;
        }
    }
    Ok(())
}

/// The parameter boxes ([`check_boxes`]) and the initial estimates â(0),
/// b̂(0) inside the first component of their box (4.44)–(4.45).
pub fn check_estimates_in_boxes(
    theta_a: [Vec3; 2],
    theta_b: [Vec3; 2],
    a_initial: f64,
    b_initial: f64,
) -> FieldResult<()> {
    check_boxes(theta_a[0], theta_a[1], theta_b[0], theta_b[1])?;
    check_range("a_initial", a_initial, theta_a[0][0], theta_a[1][0], "1/s")?;
    check_range("b_initial", b_initial, theta_b[0][0], theta_b[1][0], "1/s")?;
    Ok(())
}
