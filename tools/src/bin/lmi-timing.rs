//! Quick timing of one certificate and one sub-problem (3.8), wall clock and
//! this thread's CPU time (the latter is not inflated when other processes
//! share the cores). `target/release/lmi-timing`

use aerobat_lmi::{
    CertifySettings, GainPoint, Margins, Method, Plant, SubproblemSettings, certify,
    solve_subproblem,
};
use aerobat_tools::certificate_inputs::crazyflie1_flip_b1;
use aerobat_tools::cpu_time::{Clock, time_per_call};

fn time<T>(label: &str, n: usize, f: impl FnMut() -> T) {
    let e = time_per_call(Clock::Thread, n, f);
    let (wall, cpu) = (e.wall_s * 1e6, e.cpu_s * 1e6);
    println!("{label}: wall {wall:.1} µs, cpu {cpu:.1} µs");
}

fn main() {
    let input = crazyflie1_flip_b1();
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
