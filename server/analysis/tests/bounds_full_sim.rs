//! The certified bounds hold on the full simulator: random (seeded) gain
//! sets that Proposition 2.5 certifies, flown by `aerobat-sim` (controller
//! sampled at the physics rate, 10 kHz) on the ideal
//! actuator with ideal sensors (no noise), flips about b1 and about an
//! oblique axis, with a kick at the maneuver start
//! ([`aerobat_analysis::bounds_flight`]): `|e_ω(t)|` stays under the (2.63)
//! envelope plus the sampled loop's own floor (the largest `|e_ω|` of the
//! same flight without the kick) and `Θ(t)` under (2.72) at every
//! telemetry sample from `t0`. The envelope alone fails late in the flip for
//! fast-decaying gains (decay ≳ 6 1/s at 500 Hz, ≳ 15 1/s at 10 kHz): it
//! falls below the error the sampled feed-forward makes.
//!
//! The ideal truth applies the commanded torque unsaturated here
//! (`plant.saturate: false`: the kick asks for more than the rotors give); a
//! plant that saturates is not the loop the certificate is for.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_analysis::bounds_flight::{certified_rhos, fly_against_bounds};
use aerobat_sim::control::LinearGains;
use aerobat_sim::{ActuatorConfig, RunConfig, SensorMode};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn preset(text: &str) -> RunConfig {
    let mut cfg = aerobat_analysis::config::parse_text(text).unwrap();
    cfg.plant.actuator = ActuatorConfig::Ideal;
    // The certificate's loop: the commanded torque acts as it is, without the
    // rotors' limits (the kick asks for more than they give).
    cfg.plant.saturate = false;
    cfg.sensors.mode = SensorMode::Ideal;
    cfg.flight.settle_s = 0.2;
    // the controller sampled at the physics rate, 10 kHz: the certificate is
    // for the continuous loop, and at the default 500 Hz the sampled
    // feed-forward leaves an error floor (≈ 0.04 rad/s in the deceleration)
    // that a fast-decaying envelope falls below late in the flip
    // (tools/src/bin/bounds-on-sim.rs reports it)
    cfg.plant.physics_dt_s = 1e-4;
    cfg.sim.control_rate_hz = 1e4;
    cfg
}

#[test]
fn bounds_hold_on_the_full_simulator_with_ideal_actuator_and_sensors() {
    let flips = [
        (
            "b1",
            preset(include_str!("../../../assets/presets/flip3-b1.json")),
        ),
        (
            "45°",
            preset(include_str!("../../../assets/presets/flip3-45.json")),
        ),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(2_63_72);
    let (mut worst_env, mut worst_att, mut checked) = (0.0f64, 0.0f64, [0usize; 2]);
    for case in 0..24 {
        let (name, cfg) = &flips[case % 2];
        let gains = LinearGains {
            k_p: [0, 1, 2].map(|_| rng.random_range(4e-4..3e-3)),
            k_i: [0, 1, 2].map(|_| rng.random_range(4e-6..6e-5)),
            lambda_per_s: rng.random_range(30.0..330.0),
        };
        let gamma = rng.random_range(110.0..230.0);
        let dir = [0, 1, 2].map(|_| rng.random_range(-1.0..1.0f64));
        let n = dir.iter().map(|x| x * x).sum::<f64>().sqrt();
        let size = rng.random_range(0.5..3.0);
        let Some(rhos) = certified_rhos(cfg, &gains, gamma).unwrap() else {
            continue;
        };
        let f = fly_against_bounds(cfg, &gains, &rhos, dir.map(|x| x / n * size)).unwrap();
        eprintln!(
            "case {case} ({name}): decay {:.1}/s, |e(t1)| {:.3} rad/s, Θ(t1) {:.2e} rad, \
             floor {:.2e} rad/s, worst |e|/env {:.4} ({} samples over), worst |e|/(env + floor) {:.4}, \
             worst Θ/(2.72) {:.4}, {} samples",
            f.decay_rate_per_s,
            f.e_omega0_rad_s,
            f.theta0_rad,
            f.floor_rad_s,
            f.worst_envelope_ratio,
            f.envelope_exceeded,
            f.worst_floored_ratio,
            f.worst_attitude_ratio,
            f.samples
        );
        assert!(f.e_omega0_rad_s > 0.1, "case {case}: the kick did not act");
        assert!(f.samples > 50 && !f.crashed, "case {case}: {f:?}");
        // the envelope holds up to the sampled loop's own floor (the error
        // of the same flight from e_ω(t0) ≈ 0); Θ's bound holds outright
        assert_eq!(f.floored_exceeded, 0, "case {case} ({name}): {f:?}");
        assert!(
            f.floor_rad_s < 0.02 * f.e_omega0_rad_s,
            "case {case}: floor {f:?}"
        );
        assert_eq!(f.attitude_exceeded, 0, "case {case} ({name}): {f:?}");
        worst_env = worst_env.max(f.worst_floored_ratio);
        worst_att = worst_att.max(f.worst_attitude_ratio);
        checked[case % 2] += 1;
    }
    eprintln!(
        "worst |e_ω|/((2.63) + floor) {worst_env:.4}, worst Θ/(2.72) {worst_att:.4}, cases {checked:?}"
    );
    assert!(
        checked[0] >= 4 && checked[1] >= 4,
        "too few certified cases: {checked:?}"
    );
}
