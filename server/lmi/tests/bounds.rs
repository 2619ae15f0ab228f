//! The bounds hold: for random certified gain sets, the exact closed-loop
//! angular-velocity error dynamics (2.21)–(2.22), integrated here with RK4
//! along the seed's flip profile (2.6)–(2.9), stay below the (2.63)
//! envelope at every sample, `∫|e_ω| dt` stays below `ρ_bound` (3.2), and the
//! attitude error angle `Θ` between the body frame (driven by `ω = ω_d + e_ω`)
//! and the ideal frame (driven by `ω_d`), (2.64)–(2.66), stays below (2.72).
//!
//! This is the error model itself, not `aerobat-sim`'s full plant (this crate
//! does not depend on it): `J ė = −(D_f ω_d(t) + K_P + λK_I) e + v − e × Je`,
//! `v̇ = −λv + λ²K_I e`, `v(t0) = 0`. It is exact for the rigid body (2.3)
//! under the controller (2.12) with ideal actuators and sensors.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{CertificateInput, CertifySettings, certify, flip_jacobian};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The sub-rotation speed profile (2.6)–(2.9).
fn omega_d(t: f64, th: [f64; 3], w: f64) -> f64 {
    let b1 = th[0] / w;
    let a1 = -0.75 * w / b1.powi(3);
    let t1 = 2.0 * b1;
    let t2 = th[1] / w;
    let b3 = th[2] / w;
    let a3 = -0.75 * w / b3.powi(3);
    let tot = t1 + t2 + 2.0 * b3;
    if t <= 0.0 || t >= tot {
        0.0
    } else if t <= t1 {
        a1 / 3.0 * (t - b1).powi(3) - a1 * b1 * b1 * t + a1 / 3.0 * b1.powi(3)
    } else if t <= t1 + t2 {
        w
    } else {
        let s = tot - t;
        a3 / 3.0 * (s - b3).powi(3) - a3 * b3 * b3 * s + a3 / 3.0 * b3.powi(3)
    }
}

/// `q ⊗ exp(½ w dt)` for a body-rate `w` held over `dt` (scalar-first).
fn advance(q: [f64; 4], w: [f64; 3], dt: f64) -> [f64; 4] {
    let n = norm(w);
    let half = 0.5 * n * dt;
    let (c, s) = (half.cos(), if n > 0.0 { half.sin() / n } else { 0.5 * dt });
    let r = [c, w[0] * s, w[1] * s, w[2] * s];
    let p = [
        q[0] * r[0] - q[1] * r[1] - q[2] * r[2] - q[3] * r[3],
        q[0] * r[1] + q[1] * r[0] + q[2] * r[3] - q[3] * r[2],
        q[0] * r[2] - q[1] * r[3] + q[2] * r[0] + q[3] * r[1],
        q[0] * r[3] + q[1] * r[2] - q[2] * r[1] + q[3] * r[0],
    ];
    let m = (p.iter().map(|x| x * x).sum::<f64>()).sqrt();
    p.map(|x| x / m)
}

/// Rotation angle between two attitudes, rad: `2 acos |⟨q_d, q⟩|`.
fn angle_between(qd: [f64; 4], q: [f64; 4]) -> f64 {
    let dot: f64 = (0..4).map(|i| qd[i] * q[i]).sum();
    2.0 * dot.abs().min(1.0).acos()
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn profile_reaches_omega_max_and_integrates_to_the_flip_angle() {
    let th = [
        std::f64::consts::PI,
        4.0 * std::f64::consts::PI,
        std::f64::consts::PI,
    ];
    let w = 30.0;
    let tot = 2.0 * th[0] / w + th[1] / w + 2.0 * th[2] / w;
    let n = 200_000;
    let dt = tot / n as f64;
    let mut angle = 0.0;
    let mut peak: f64 = 0.0;
    for k in 0..n {
        let v = omega_d((k as f64 + 0.5) * dt, th, w);
        angle += v * dt;
        peak = peak.max(v);
    }
    assert!((angle - 6.0 * std::f64::consts::PI).abs() < 1e-6, "{angle}");
    assert!((peak - w).abs() < 1e-9 && peak <= w + 1e-12);
}

#[test]
fn simulated_error_stays_below_the_certified_bounds() {
    let mut rng = ChaCha8Rng::seed_from_u64(2_63);
    let th = [
        std::f64::consts::PI,
        4.0 * std::f64::consts::PI,
        std::f64::consts::PI,
    ];
    let mut checked = 0;
    for case in 0..10 {
        let axis = if case % 2 == 0 {
            [1.0, 0.0, 0.0]
        } else {
            [1.0, 1.0, 0.0]
        };
        let inp = CertificateInput {
            inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
            flip_axis: axis,
            k_p: [0, 1, 2].map(|_| rng.random_range(2e-4..3e-3)),
            k_i: [0, 1, 2].map(|_| rng.random_range(8e-6..8e-5)),
            lambda_per_s: rng.random_range(30.0..330.0),
            gamma_per_s: rng.random_range(110.0..230.0),
            omega_max_rad_s: 30.0,
            omega_min_rad_s: 0.0,
        };
        let cert = certify(&inp, &CertifySettings::default()).unwrap();
        if !cert.certified {
            continue;
        }
        let r = cert.rhos.unwrap();
        let n = norm(axis);
        let a = axis.map(|x| x / n);
        let d = flip_jacobian(inp.inertia_kg_m2, a);
        let j = inp.inertia_kg_m2;
        let (kp, ki, l) = (inp.k_p, inp.k_i, inp.lambda_per_s);
        // state [e; v]
        let rhs = |t: f64, x: [f64; 6]| -> [f64; 6] {
            let e = [x[0], x[1], x[2]];
            let wd = omega_d(t, th, 30.0);
            let je = [j[0] * e[0], j[1] * e[1], j[2] * e[2]];
            let h = [
                e[1] * je[2] - e[2] * je[1],
                e[2] * je[0] - e[0] * je[2],
                e[0] * je[1] - e[1] * je[0],
            ];
            let mut out = [0.0; 6];
            for i in 0..3 {
                let af: f64 = (0..3).map(|k| d[i][k] * wd * e[k]).sum();
                out[i] = (-af - (kp[i] + l * ki[i]) * e[i] + x[3 + i] - h[i]) / j[i];
                out[3 + i] = -l * x[3 + i] + l * l * ki[i] * e[i];
            }
            out
        };
        let dir = [0, 1, 2].map(|_| rng.random_range(-1.0..1.0));
        let e0n = rng.random_range(0.5..5.0);
        let dn = norm(dir);
        let mut x = [
            dir[0] / dn * e0n,
            dir[1] / dn * e0n,
            dir[2] / dn * e0n,
            0.0,
            0.0,
            0.0,
        ];
        let horizon = 1.2; // longer than the 0.838 s flip: ω_d = 0 afterwards
        let dt = 1e-5;
        let steps = (horizon / dt) as usize;
        let mut integral = 0.0;
        let theta0 = rng.random_range(0.0..0.2);
        let tilt = [0, 1, 2].map(|_| rng.random_range(-1.0..1.0));
        let mut qd = [1.0, 0.0, 0.0, 0.0];
        let mut q = advance(qd, tilt.map(|x| x / norm(tilt)), theta0);
        assert!((angle_between(qd, q) - theta0).abs() < 1e-9);
        let mut worst: f64 = 0.0;
        let mut prev = norm([x[0], x[1], x[2]]);
        for k in 0..steps {
            let t = k as f64 * dt;
            let add = |x: [f64; 6], k: [f64; 6], s: f64| {
                std::array::from_fn::<f64, 6, _>(|i| x[i] + s * k[i])
            };
            let k1 = rhs(t, x);
            let k2 = rhs(t + dt / 2.0, add(x, k1, dt / 2.0));
            let k3 = rhs(t + dt / 2.0, add(x, k2, dt / 2.0));
            let k4 = rhs(t + dt, add(x, k3, dt));
            let e_before = [x[0], x[1], x[2]];
            x = std::array::from_fn(|i| {
                x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            let en = norm([x[0], x[1], x[2]]);
            // attitudes over the step with midpoint rates
            let wd = omega_d(t + dt / 2.0, th, 30.0);
            let wd_v = a.map(|c| c * wd);
            let w = std::array::from_fn::<f64, 3, _>(|i| wd_v[i] + 0.5 * (e_before[i] + x[i]));
            qd = advance(qd, wd_v, dt);
            q = advance(q, w, dt);
            let theta = angle_between(qd, q);
            let theta_bound = r.attitude_bound_rad(theta0, e0n, t + dt);
            assert!(
                theta <= theta_bound + 1e-6,
                "case {case}: Θ {theta} > (2.72) {theta_bound} at t = {}",
                t + dt
            );
            integral += 0.5 * (prev + en) * dt;
            prev = en;
            let env = r.envelope_rad_s(e0n, t + dt);
            worst = worst.max(en / env);
            assert!(
                en <= env * (1.0 + 1e-6),
                "case {case}: |e| {en} > envelope {env} at t = {}",
                t + dt
            );
        }
        let bound = r.rho_bound_rad(e0n, horizon);
        eprintln!(
            "case {case}: max |e|/env {worst:.4}, integral/bound {:.4}, decay {:.2}, e0 {e0n:.2}",
            integral / bound,
            r.decay_rate_per_s()
        );
        assert!(
            integral <= bound * (1.0 + 1e-6),
            "case {case}: ∫|e| {integral} > ρ_bound {bound}"
        );
        checked += 1;
    }
    assert!(checked >= 6, "only {checked} certified cases");
}
