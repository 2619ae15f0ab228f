//! The Chapter 3 summary: Spearman's rank correlation (ties, closed form),
//! the assumption list, the grid-edge advice, and `--extend-until-interior`
//! (the best point minimises f0 over its file; extending the grid finds an
//! interior optimum with no larger f0; an extended sweep equals a fresh
//! sweep of the extended grid).

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{
    Axis, ExtendLimits, GainPoint, Grid, LmiError, MAX_EXTENSIONS, PointStatus, Shard,
    SweepOptions, assumptions, average_ranks, extend_axis, read_sweep, run_sweep,
    run_sweep_extending, spearman,
};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn table_3_1_text() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    std::fs::read_to_string(path).unwrap()
}

fn grid_with(k_i: &str, lambda: &str, gamma: &str) -> Grid {
    let text = table_3_1_text()
        .replace("k_i = { start = 8e-6, stop = 8e-5, step = 4e-6 }", k_i)
        .replace(
            "lambda_per_s = { start = 30.0, stop = 330.0, step = 30.0 }",
            lambda,
        )
        .replace(
            "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
            gamma,
        );
    Grid::from_toml_str(&text).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("aerobat-lmi-ch3-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn opts() -> SweepOptions<'static> {
    SweepOptions {
        threads: 2,
        progress_every: Duration::ZERO,
        ..SweepOptions::default()
    }
}

#[test]
fn average_ranks_share_tied_positions() {
    assert_eq!(
        average_ranks(&[10.0, 20.0, 20.0, 5.0]),
        [2.0, 3.5, 3.5, 1.0]
    );
    assert_eq!(average_ranks(&[1.0, 1.0, 1.0]), [2.0, 2.0, 2.0]);
}

/// x = 1, 2, 3, 4 and y = 1, 3, 2, 2: y's ranks are 1, 4, 2.5, 2.5, and the
/// Pearson correlation of the ranks is 1.5/√(5·4.5) = 1/√10 by hand.
#[test]
fn spearman_with_ties_matches_the_hand_computed_value() {
    let r = spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 2.0]).unwrap();
    assert!((r - 1.0 / 10f64.sqrt()).abs() < 1e-14, "{r}");
    // monotone but nonlinear: exactly 1 and −1
    let x: Vec<f64> = (1..=9).map(f64::from).collect();
    let y: Vec<f64> = x.iter().map(|v| v.powi(3)).collect();
    assert_eq!(spearman(&x, &y), Some(1.0));
    let z: Vec<f64> = x.iter().map(|v| (-v).exp()).collect();
    assert!((spearman(&x, &z).unwrap() + 1.0).abs() < 1e-15);
    // undefined cases
    assert_eq!(spearman(&[1.0], &[2.0]), None);
    assert_eq!(spearman(&[1.0, 2.0, 3.0], &[4.0, 4.0, 4.0]), None);
    assert_eq!(spearman(&[1.0, 2.0], &[1.0]), None);
}

/// Without ties Spearman's ρ is the closed form 1 − 6Σd²/(n(n² − 1)).
#[test]
fn spearman_without_ties_matches_the_closed_form() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for n in [2usize, 3, 7, 50] {
        let x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut perm: Vec<usize> = (0..n).collect();
        perm.shuffle(&mut rng);
        let y: Vec<f64> = perm.iter().map(|&p| p as f64 * 0.1 + 3.0).collect();
        let (rx, ry) = (average_ranks(&x), average_ranks(&y));
        let d2: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - b).powi(2)).sum();
        let nf = n as f64;
        let closed = 1.0 - 6.0 * d2 / (nf * (nf * nf - 1.0));
        let r = spearman(&x, &y).unwrap();
        assert!((r - closed).abs() < 1e-12, "n = {n}: {r} vs {closed}");
    }
}

/// Every constant of (3.8) the seed does not give is listed, with a source.
#[test]
fn assumptions_list_every_constant_the_seed_does_not_give() {
    let g = Grid::from_toml_str(&table_3_1_text()).unwrap();
    let list = assumptions(&g);
    for field in [
        "subproblem.gamma0_s",
        "subproblem.b_s",
        "subproblem.tau_max_n_m",
        "subproblem.e_omega_max_rad_s",
        "subproblem.e_alpha_max_rad_s2",
        "subproblem.k_p_min",
        "subproblem.k_p_max",
        "subproblem.omega_max_lo_rad_s",
        "subproblem.omega_max_hi_rad_s",
        "subproblem.rho3_min_kg_m2_s",
        "subproblem.k_p_free",
        "grid.gamma_per_s",
    ] {
        let a = list
            .iter()
            .find(|a| a.field == field)
            .unwrap_or_else(|| panic!("{field} missing"));
        assert!(!a.source.is_empty() && !a.value.is_empty(), "{field}");
    }
    // derived figures are computed from the grid: 3 rad/s is 10 % of 30 rad/s,
    // and τ_max is recomputed from [vehicle]
    let e = list
        .iter()
        .find(|a| a.field == "subproblem.e_omega_max_rad_s")
        .unwrap();
    assert!(e.source.contains("10 %"), "{}", e.source);
    let t = list
        .iter()
        .find(|a| a.field == "subproblem.tau_max_n_m")
        .unwrap();
    assert!(t.source.contains("5.1437"), "{}", t.source);
    assert!(!t.source.contains("differs"), "{}", t.source);
    // u_kP = 5e-3 is above every torque cap of Table 3.1: it binds nowhere
    let k = list
        .iter()
        .find(|a| a.field == "subproblem.k_p_max")
        .unwrap();
    assert!(k.source.contains("binds nowhere"), "{}", k.source);
}

#[test]
fn axes_extend_by_one_value_in_the_asked_direction() {
    let r = Axis::Range {
        start: 8e-6,
        stop: 8e-5,
        step: 4e-6,
    };
    let v = r.points("k", 0.0, 1.0).unwrap();
    // a range keeps its step while it can …
    let down = extend_axis("grid.k_i", &r, &v, true).unwrap();
    assert_eq!(
        down,
        Axis::Range {
            start: 4e-6,
            stop: 8e-5,
            step: 4e-6
        }
    );
    let v2 = down.points("k", 0.0, 1.0).unwrap();
    assert_eq!(v2.len(), v.len() + 1);
    assert_eq!(&v2[1..], &v[..]);
    // … then halves the first value
    let again = extend_axis("grid.k_i", &down, &v2, true).unwrap();
    let v3 = again.points("k", 0.0, 1.0).unwrap();
    assert_eq!(v3[0], 2e-6);
    assert_eq!(&v3[1..], &v2[..]);
    let up = extend_axis("grid.k_i", &r, &v, false).unwrap();
    assert_eq!(*up.points("k", 0.0, 1.0).unwrap().last().unwrap(), 8.4e-5);
    // at the allowed limit there is nothing to add
    let top = Axis::Values {
        values: vec![9e-3, 1e-2],
    };
    assert_eq!(extend_axis("grid.k_i", &top, &[9e-3, 1e-2], false), None);
}

/// The best point of a sweep minimises f0 over the rows of its file, and its
/// `on_edge` are exactly the axes on which its gains are the first or last
/// value and f0 still falls towards that edge (the inward neighbour is not
/// as good within 1e-9 relative).
fn check_best_is_the_minimum(grid: &Grid, path: &Path, s: &aerobat_lmi::SweepSummary) {
    let (_, _, rows) = read_sweep(path).unwrap();
    assert_eq!(rows.len() as u64, grid.len());
    let best = s.best.as_ref().unwrap();
    let min = rows
        .iter()
        .filter(|r| r.status == PointStatus::Optimal)
        .filter_map(|r| r.f0)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(best.row.f0, Some(min));
    let row = rows.iter().find(|r| r.index == best.row.index).unwrap();
    assert_eq!(row, &best.row);
    let p = grid.point(best.row.index);
    // f0 of the optimal row at a point, found by its gains
    let f0_at = |q: &GainPoint| {
        rows.iter()
            .find(|r| r.point == *q && r.status == PointStatus::Optimal)
            .and_then(|r| r.f0)
    };
    let falls = |q: GainPoint| f0_at(&q).is_none_or(|g| g > min * (1.0 + 1e-9));
    let mut edges = Vec::new();
    for (k, name) in ["k_i_1", "k_i_2", "k_i_3"].iter().enumerate() {
        let n = grid.k_i.len();
        let mut q = p;
        if p.k_i[k] == grid.k_i[0] {
            q.k_i[k] = grid.k_i[1];
            if falls(q) {
                edges.push(format!("{name}=min"));
            }
        } else if p.k_i[k] == grid.k_i[n - 1] {
            q.k_i[k] = grid.k_i[n - 2];
            if falls(q) {
                edges.push(format!("{name}=max"));
            }
        }
    }
    for (name, v, axis, lambda) in [
        ("lambda_per_s", p.lambda_per_s, &grid.lambda, true),
        ("gamma_per_s", p.gamma_per_s, &grid.gamma, false),
    ] {
        let n = axis.len();
        let moved = |x: f64| {
            let mut q = p;
            if lambda {
                q.lambda_per_s = x;
            } else {
                q.gamma_per_s = x;
            }
            q
        };
        if n > 1 && v == axis[0] {
            if falls(moved(axis[1])) {
                edges.push(format!("{name}=min"));
            }
        } else if n > 1 && v == axis[n - 1] && falls(moved(axis[n - 2])) {
            edges.push(format!("{name}=max"));
        }
    }
    assert_eq!(best.on_edge, edges);
}

/// Table 3.1's k_I axis near its lower end, at λ = 300 1/s and
/// γ = 220 1/s (the full grid's best): the best point is on the k_I edge,
/// the summary says so and suggests extending `grid.k_i` down; extending
/// finds an interior optimum with an f0 no larger, and the extended sweep's
/// file is byte for byte a fresh sweep of the extended grid.
#[test]
fn extending_the_grid_finds_an_interior_optimum() {
    let g = grid_with(
        "k_i = { start = 8e-6, stop = 1.6e-5, step = 4e-6 }",
        "lambda_per_s = { values = [300.0] }",
        "gamma_per_s = { values = [220.0] }",
    );
    let out = tmp("edge.csv");
    let s = run_sweep(&g, &out, &opts(), None, &mut |_| {}).unwrap();
    check_best_is_the_minimum(&g, &out, &s);
    let best = s.best.as_ref().unwrap();
    assert!(
        best.on_edge.iter().any(|e| e.starts_with("k_i_")),
        "{best:?}"
    );
    let edge = s.chapter3.edge.as_ref().expect("edge advice");
    assert!(edge.message.contains("grid.k_i down"), "{}", edge.message);
    assert_eq!(edge.extensions[0].axis, "grid.k_i");
    assert!(edge.extensions[0].suggested_text.contains("start = 4e-6"));
    assert!(!s.chapter3.assumptions.is_empty());

    let ext = run_sweep_extending(
        &g,
        &out,
        &opts(),
        None,
        &mut |_| {},
        ExtendLimits::new(MAX_EXTENSIONS).unwrap(),
    )
    .unwrap();
    let report = ext.chapter3.extension.as_ref().unwrap();
    assert!(report.interior, "{report:?}");
    assert!(ext.chapter3.edge.is_none());
    assert!(report.steps.len() >= 2, "{report:?}");
    let last = report.steps.last().unwrap();
    assert!(
        last.on_edge.iter().all(|e| !e.starts_with("k_i_")),
        "{last:?}"
    );
    let f0_ext = ext.best.as_ref().unwrap().row.f0.unwrap();
    assert!(
        f0_ext <= best.row.f0.unwrap(),
        "{f0_ext} > {:?}",
        best.row.f0
    );
    // the last grid, swept from scratch, gives the same file and best point
    let (header, _, _) = read_sweep(&ext.path).unwrap();
    let n_ext = report.steps.len() as u32 - 1;
    let mut fresh_grid = g.clone();
    for k in 1..=n_ext {
        let advice = aerobat_lmi::edge_advice(
            &fresh_grid,
            &aerobat_lmi::BestPoint {
                row: ext.best.clone().unwrap().row,
                on_edge: vec!["k_i_1=min".into()],
            },
        )
        .unwrap();
        fresh_grid = aerobat_lmi::extended_grid(&fresh_grid, &advice, k)
            .unwrap()
            .unwrap();
    }
    assert_eq!(fresh_grid.len(), ext.total);
    let fresh = tmp("fresh.csv");
    let fs = run_sweep(&fresh_grid, &fresh, &opts(), None, &mut |_| {}).unwrap();
    assert_eq!(
        std::fs::read_to_string(&fresh).unwrap(),
        std::fs::read_to_string(&ext.path).unwrap(),
        "{header}"
    );
    assert_eq!(fs.best, ext.best);
    check_best_is_the_minimum(&fresh_grid, &fresh, &fs);
    // only the new points were solved in each step
    for w in report.steps.windows(2) {
        assert_eq!(w[1].computed, w[1].points - w[0].points);
    }
}

#[test]
fn extension_limits_are_refused_beyond_the_stated_ones() {
    for n in [0, MAX_EXTENSIONS + 1] {
        match ExtendLimits::new(n) {
            Err(LmiError::BadInput { field, reason }) => {
                assert_eq!(field, "extend_until_interior");
                assert!(
                    reason.contains(&format!("1 to {MAX_EXTENSIONS}")),
                    "{reason}"
                );
            }
            other => panic!("{n}: {other:?}"),
        }
    }
    let g = grid_with(
        "k_i = { values = [8e-6, 1.2e-5] }",
        "lambda_per_s = { values = [300.0] }",
        "gamma_per_s = { values = [220.0] }",
    );
    let o = SweepOptions {
        shard: Shard::parse("1/2").unwrap(),
        ..opts()
    };
    let e = run_sweep_extending(
        &g,
        &tmp("shard.csv"),
        &o,
        None,
        &mut |_| {},
        ExtendLimits::new(1).unwrap(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("extend_until_interior"), "{e}");
    // a points limit the next grid exceeds stops the run, saying so
    let lim = ExtendLimits {
        max_extensions: 3,
        max_points: 8,
    };
    let s = run_sweep_extending(&g, &tmp("small.csv"), &opts(), None, &mut |_| {}, lim).unwrap();
    // (two values per k_I component: every point is on an edge)
    let r = s.chapter3.extension.unwrap();
    assert!(!r.interior);
    assert!(
        r.stopped.contains("more than the limit of 8"),
        "{}",
        r.stopped
    );
    assert_eq!(r.steps.len(), 1);
}
