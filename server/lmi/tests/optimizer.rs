//! Sub-problem (3.8): the Charnes–Cooper SDP against the seed's bisection.

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{
    GainPoint, Margins, Method, Plant, PointStatus, SplitGroup, SubproblemSettings,
    solve_subproblem, split_axis,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn plant(axis: [f64; 3]) -> Plant {
    Plant {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: axis,
        omega_min_rad_s: 0.0,
    }
}

fn settings() -> SubproblemSettings {
    SubproblemSettings {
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
    }
}

const BISECT: Method = Method::Bisection { rel_tol: 1e-7 };

#[test]
fn both_methods_agree_on_random_instances() {
    let mut rng = ChaCha8Rng::seed_from_u64(3_08);
    let mut optimal = 0;
    for case in 0..24 {
        let axis = if case % 2 == 0 {
            [1.0, 0.0, 0.0]
        } else {
            [1.0, 1.0, 0.0]
        };
        let pt = GainPoint {
            k_i: [0, 1, 2].map(|i| 4e-6 * rng.random_range(2..=if i == 2 { 5 } else { 20 }) as f64),
            lambda_per_s: 30.0 * rng.random_range(1..=11) as f64,
            gamma_per_s: 10.0 * rng.random_range(11..=23) as f64,
        };
        let mut s = settings();
        s.gamma0_s = [0.003, 0.01, 0.05][case % 3];
        let cc = solve_subproblem(&plant(axis), &pt, &s, Method::CharnesCooper).unwrap();
        // the oracle keeps k_P as a decision variable (no monotonicity shortcut)
        let mut s_free = s.clone();
        s_free.k_p_free = true;
        let bi = solve_subproblem(&plant(axis), &pt, &s_free, BISECT).unwrap();
        eprintln!(
            "case {case}: {:?} {:?} f0 {:?} {:?} solves {}",
            cc.status, bi.status, cc.f0, bi.f0, bi.sdp_solves
        );
        assert_eq!(cc.status, bi.status, "case {case} {pt:?}: {cc:?} vs {bi:?}");
        if cc.status == PointStatus::Optimal {
            optimal += 1;
            let (a, b) = (cc.f0.unwrap(), bi.f0.unwrap());
            assert!(
                (a - b).abs() <= 1e-4 * a,
                "case {case}: cc {a} vs bisection {b} ({} solves)",
                bi.sdp_solves
            );
            assert!(bi.sdp_solves > 1);
        }
    }
    assert!(
        optimal >= 8,
        "only {optimal} optimal cases: instance generator too harsh"
    );
}

#[test]
fn free_omega_goes_to_its_lower_bound_and_is_no_worse() {
    let pt = GainPoint {
        k_i: [2e-5; 3],
        lambda_per_s: 60.0,
        gamma_per_s: 150.0,
    };
    let mut s = settings();
    s.gamma0_s = 0.05;
    let fixed = solve_subproblem(&plant([1.0, 1.0, 0.0]), &pt, &s, Method::CharnesCooper).unwrap();
    s.omega_free = true;
    let free = solve_subproblem(&plant([1.0, 1.0, 0.0]), &pt, &s, Method::CharnesCooper).unwrap();
    assert_eq!(fixed.status, PointStatus::Optimal);
    assert_eq!(free.status, PointStatus::Optimal);
    assert!(free.f0.unwrap() <= fixed.f0.unwrap() * (1.0 + 1e-6));
    assert_eq!(fixed.omega_max_rad_s, Some(32.0));
    let w = free.omega_max_rad_s.unwrap();
    assert!((10.0..=32.0).contains(&w));
}

#[test]
fn torque_guard_screens_before_any_sdp() {
    let pt = GainPoint {
        k_i: [8e-5, 8e-5, 8e-5],
        lambda_per_s: 60.0,
        gamma_per_s: 150.0,
    };
    let s = settings(); // yaw: 60·8e-5 = 4.8e-3 > 1.5e-3
    let r = solve_subproblem(&plant([1.0, 0.0, 0.0]), &pt, &s, Method::CharnesCooper).unwrap();
    assert_eq!(r.status, PointStatus::Screened);
    assert_eq!(r.sdp_solves, 0);
}

#[test]
fn optimum_respects_the_constraints_of_3_8() {
    let pt = GainPoint {
        k_i: [1.2e-5, 1.2e-5, 1.2e-5],
        lambda_per_s: 90.0,
        gamma_per_s: 170.0,
    };
    let s = settings();
    let r = solve_subproblem(&plant([1.0, 0.0, 0.0]), &pt, &s, Method::CharnesCooper).unwrap();
    assert_eq!(r.status, PointStatus::Optimal, "{r:?}");
    let k = r.k_p.unwrap();
    let rh = r.rhos.unwrap();
    for (i, &ki) in k.iter().enumerate() {
        assert!(ki >= s.k_p_min[i] && ki <= s.k_p_max[i] * (1.0 + 1e-12));
        let torque = s.e_omega_max_rad_s * ki + s.e_alpha_max_rad_s2 * pt.k_i[i];
        assert!(torque <= s.tau_max_n_m[i] * (1.0 + 1e-12));
    }
    assert!(rh.rho2 <= s.b_s * rh.rho1 * (1.0 + 1e-6));
    assert!(rh.rho3 >= s.rho3_min_kg_m2_s * (1.0 - 1e-6));
    assert!(r.verification.unwrap().passed);
    let f0 = rh.rho2 / (rh.rho1 + s.gamma0_s * rh.rho3);
    assert!((f0 - r.f0.unwrap()).abs() < 1e-12);
}

#[test]
fn invalid_settings_name_the_field() {
    let mut s = settings();
    s.b_s = 0.5;
    let pt = GainPoint {
        k_i: [1e-5; 3],
        lambda_per_s: 90.0,
        gamma_per_s: 170.0,
    };
    let e = solve_subproblem(&plant([1.0, 0.0, 0.0]), &pt, &s, Method::CharnesCooper).unwrap_err();
    assert!(e.to_string().contains("b_s"), "{e}");
}

/// The pre-screen only rules out points the SDP also finds infeasible: on
/// every Table 3.1 point of a sample that it screens (all three tests), the
/// SDP with the screen switched off is not optimal; and it never screens a
/// point the SDP solves.
#[test]
fn prescreen_is_safe_on_table_3_1_samples() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    let g = aerobat_lmi::Grid::from_path(&path).unwrap();
    let mut s = g.file.subproblem.clone();
    s.no_prescreen = true;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut diag, mut checked) = (0, 0);
    while diag < 12 || checked < 60 {
        let i = rng.random_range(0..g.len());
        let pt = g.point(i);
        let screen = g.file.subproblem.prescreen(&g.file.plant, &pt);
        if screen.as_ref().is_err_and(|w| w == "torque guard") && rng.random_range(0..10) > 0 {
            continue; // most torque-guard points: trivially safe, sample a few
        }
        let full = solve_subproblem(&g.file.plant, &pt, &s, Method::CharnesCooper).unwrap();
        if let Err(why) = &screen {
            assert_ne!(
                full.status,
                PointStatus::Optimal,
                "point {i} screened ({why}) but solvable: {full:?}"
            );
            if why.starts_with("diagonal") {
                diag += 1;
            }
        }
        checked += 1;
        assert!(checked < 5000, "too few diagonal-screened points found");
    }
}

/// The sweep's component split (`SplitGroup`): the points of Table 3.1 that
/// differ only in `k_I,1` share one relaxation. Every point gets the status
/// and the optimum `f0` of its own SDP (within the solver's tolerance), and
/// most groups need far fewer SDPs than points.
#[test]
fn split_groups_give_each_point_its_own_optimum() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    let g = aerobat_lmi::Grid::from_path(&path).unwrap();
    let (plant, s) = (&g.file.plant, &g.file.subproblem);
    assert_eq!(split_axis(plant, s, Method::CharnesCooper), Some(0));
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let (mut groups, mut points, mut own_sdps, mut split_sdps, mut optimal) = (0, 0, 0, 0, 0);
    while groups < 12 {
        let base = g.point(rng.random_range(0..g.k_i_stride(0)));
        // groups where some points reach the SDP
        let members: Vec<GainPoint> = g
            .k_i
            .iter()
            .map(|&k1| GainPoint {
                k_i: [k1, base.k_i[1], base.k_i[2]],
                ..base
            })
            .collect();
        if members.iter().all(|p| s.prescreen(plant, p).is_err()) {
            continue;
        }
        groups += 1;
        let mut group = SplitGroup::new(plant, s, 0);
        for pt in &members {
            let split = group.solve(pt).unwrap();
            let own = solve_subproblem(plant, pt, s, Method::CharnesCooper).unwrap();
            assert_eq!(split.status, own.status, "{pt:?}: {split:?} vs {own:?}");
            if own.status == PointStatus::Optimal {
                optimal += 1;
                let (a, b) = (split.f0.unwrap(), own.f0.unwrap());
                assert!((a - b).abs() <= 1e-6 * b, "{pt:?}: split {a} vs own {b}");
                let v = split.verification.as_ref().unwrap();
                assert!(v.passed, "{v:?}");
            }
            points += 1;
            own_sdps += own.sdp_solves;
            split_sdps += split.sdp_solves;
        }
    }
    eprintln!("{points} points, {optimal} optimal: {own_sdps} own SDPs, {split_sdps} split");
    assert!(optimal >= 40, "only {optimal} optimal points sampled");
    // on Table 3.1 axis 1 binds at the relaxation's optimum for about half
    // the points (they fall back to their own SDP): ≈ 0.64 of the SDPs
    assert!(
        4 * split_sdps < 3 * own_sdps,
        "the split saved little: {split_sdps} SDPs against {own_sdps}"
    );
}

#[test]
fn only_a_body_axis_flip_with_the_production_method_splits() {
    let s = settings();
    let cc = Method::CharnesCooper;
    assert_eq!(split_axis(&plant([1.0, 0.0, 0.0]), &s, cc), Some(0));
    assert_eq!(split_axis(&plant([0.0, 1.0, 0.0]), &s, cc), Some(1));
    assert_eq!(split_axis(&plant([0.0, 0.0, 1.0]), &s, cc), Some(2));
    assert_eq!(split_axis(&plant([1.0, 1.0, 0.0]), &s, cc), None);
    assert_eq!(split_axis(&plant([1.0, 1.0, 1.0]), &s, cc), None);
    assert_eq!(split_axis(&plant([1.0, 0.0, 0.0]), &s, BISECT), None);
    let mut free = s.clone();
    free.k_p_free = true;
    assert_eq!(split_axis(&plant([1.0, 0.0, 0.0]), &free, cc), None);
}
