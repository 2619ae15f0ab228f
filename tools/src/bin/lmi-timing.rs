//! Quick timing of one certificate and one sub-problem (3.8), wall clock and
//! this thread's CPU time (the latter is not inflated when other processes
//! share the cores). `cargo run -p aerobat-lmi --release --example timing`

use aerobat_lmi::{
    CertificateInput, CertifySettings, GainPoint, Margins, Method, Plant, SubproblemSettings,
    certify, solve_subproblem,
};
use std::time::Instant;

/// CPU time of this thread, s (Linux `/proc/thread-self/schedstat`).
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| {
            s.split_whitespace()
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

fn time<T>(label: &str, n: usize, mut f: impl FnMut() -> T) {
    let (t, c) = (Instant::now(), cpu_s());
    for _ in 0..n {
        std::hint::black_box(f());
    }
    let wall = t.elapsed().as_secs_f64() / n as f64 * 1e6;
    let cpu = (cpu_s() - c) / n as f64 * 1e6;
    println!("{label}: wall {wall:.1} µs, cpu {cpu:.1} µs");
}

fn main() {
    let input = CertificateInput {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        k_p: [2e-3, 2e-3, 1e-3],
        k_i: [4e-5, 4e-5, 4e-5],
        lambda_per_s: 150.0,
        gamma_per_s: 170.0,
        omega_max_rad_s: 32.0,
        omega_min_rad_s: 0.0,
    };
    let mut oblique = input.clone();
    oblique.flip_axis = [1.0, 1.0, 0.0];
    time("certificate b1", 300, || {
        certify(&input, &CertifySettings::default())
    });
    time("certificate 45deg", 300, || {
        certify(&oblique, &CertifySettings::default())
    });
    let plant = Plant {
        inertia_kg_m2: input.inertia_kg_m2,
        flip_axis: input.flip_axis,
        omega_min_rad_s: 0.0,
    };
    let s = SubproblemSettings {
        gamma0_s: 0.01,
        b_s: 10.0,
        k_p_min: [1e-4; 3],
        k_p_max: [4e-3; 3],
        omega_max_lo_rad_s: 10.0,
        omega_max_hi_rad_s: 32.0,
        tau_max_n_m: [5.14e-3, 5.14e-3, 1.5e-3],
        e_omega_max_rad_s: 2.0,
        e_alpha_max_rad_s2: 60.0,
        rho3_min_kg_m2_s: 1e-5,
        k_p_free: false,
        omega_free: false,
        no_prescreen: false,
        margins: Margins::default(),
    };
    let pt = GainPoint {
        k_i: [2e-5, 2e-5, 1.2e-5],
        lambda_per_s: 90.0,
        gamma_per_s: 170.0,
    };
    time("sub-problem b1, Charnes-Cooper", 300, || {
        solve_subproblem(&plant, &pt, &s, Method::CharnesCooper)
    });
    let solves = solve_subproblem(&plant, &pt, &s, Method::Bisection { rel_tol: 1e-6 })
        .map(|r| r.sdp_solves);
    time(
        &format!("sub-problem b1, bisection ({solves:?} SDPs)"),
        20,
        || solve_subproblem(&plant, &pt, &s, Method::Bisection { rel_tol: 1e-6 }),
    );
}
