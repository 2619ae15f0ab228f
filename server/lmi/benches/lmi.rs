//! Criterion benchmarks: one certificate, one sub-problem (3.8) by both
//! methods, and a small fixed slice of the Table 3.1 grid (the whole sweep,
//! and its SDP points alone).

use aerobat_lmi::{
    CertificateInput, CertifySettings, GainPoint, Grid, Margins, Method, Plant, Shard,
    SubproblemSettings, SweepOptions, certify, run_sweep, solve_subproblem,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn crazyflie() -> CertificateInput {
    CertificateInput {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        k_p: [2e-3, 2e-3, 1e-3],
        k_i: [4e-5, 4e-5, 4e-5],
        lambda_per_s: 150.0,
        gamma_per_s: 170.0,
        omega_max_rad_s: 32.0,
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

fn bench_certificate(c: &mut Criterion) {
    let inp = crazyflie();
    c.bench_function("certificate/b1", |b| {
        b.iter(|| certify(black_box(&inp), &CertifySettings::default()))
    });
    let mut oblique = crazyflie();
    oblique.flip_axis = [1.0, 1.0, 0.0];
    c.bench_function("certificate/45deg", |b| {
        b.iter(|| certify(black_box(&oblique), &CertifySettings::default()))
    });
}

fn bench_subproblem(c: &mut Criterion) {
    let plant = Plant {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        omega_min_rad_s: 0.0,
    };
    let pt = GainPoint {
        k_i: [2e-5, 2e-5, 1.2e-5],
        lambda_per_s: 90.0,
        gamma_per_s: 170.0,
    };
    let s = settings();
    c.bench_function("subproblem/charnes_cooper", |b| {
        b.iter(|| solve_subproblem(&plant, black_box(&pt), &s, Method::CharnesCooper))
    });
    let mut g = c.benchmark_group("subproblem_bisection");
    g.sample_size(10);
    g.bench_function("bisection_1e-6", |b| {
        b.iter(|| {
            solve_subproblem(
                &plant,
                black_box(&pt),
                &s,
                Method::Bisection { rel_tol: 1e-6 },
            )
        })
    });
    g.finish();
}

/// Shard 1/2000 of the Table 3.1 grid (491 interleaved points, the same mix
/// of screened, infeasible and optimal points as the whole grid), 2 threads.
fn bench_grid_slice(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    let Ok(grid) = Grid::from_path(&path) else {
        eprintln!("grid file missing: {}", path.display());
        return;
    };
    let out = std::env::temp_dir().join(format!("aerobat-lmi-bench-{}.csv", std::process::id()));
    let opts = SweepOptions {
        threads: 2,
        shard: Shard {
            number: 1,
            count: 2000,
        },
        ..SweepOptions::default()
    };
    let mut g = c.benchmark_group("grid_slice");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(opts.shard.size(grid.len())));
    g.bench_function("table_3_1_shard_1_of_2000", |b| {
        b.iter(|| {
            let _ = std::fs::remove_file(&out);
            run_sweep(&grid, &out, &opts, None, &mut |_| {})
        })
    });
    g.finish();
    let _ = std::fs::remove_file(&out);
    // The same slice's points that pass the pre-screen (the ones that reach
    // the SDP, ≈ 15 %), solved one after the other on this thread: the
    // solver alone, without threads, files or the screened points.
    let (plant, settings) = (&grid.file.plant, &grid.file.subproblem);
    let points: Vec<GainPoint> = (0..grid.len())
        .filter(|&i| opts.shard.contains(i))
        .map(|i| grid.point(i))
        .filter(|p| settings.prescreen(plant, p).is_ok())
        .collect();
    let mut g = c.benchmark_group("grid_slice_sdp");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(points.len() as u64));
    g.bench_function("table_3_1_shard_1_of_2000_sdp_points", |b| {
        b.iter(|| {
            for p in &points {
                let _ = black_box(solve_subproblem(
                    plant,
                    black_box(p),
                    settings,
                    Method::CharnesCooper,
                ));
            }
        })
    });
    g.finish();
}

/// A fixed slice of Table 3.1 along the split axis: every `k_I` combination
/// (6,859 points) at `λ = 150` 1/s, `γ = 170` 1/s, 2 threads, with the
/// component split (the default: the 19 points that differ only in `k_I,1`
/// share one SDP where they can) and with one SDP per point.
fn bench_split_slice(c: &mut Criterion) {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/grids/table-3-1.toml");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("grid file missing: {}", path.display());
        return;
    };
    let text = text
        .replace(
            "lambda_per_s = { start = 30.0, stop = 330.0, step = 30.0 }",
            "lambda_per_s = { values = [150.0] }",
        )
        .replace(
            "gamma_per_s = { start = 110.0, stop = 230.0, step = 10.0 }",
            "gamma_per_s = { values = [170.0] }",
        );
    let Ok(grid) = Grid::from_toml_str(&text) else {
        eprintln!("grid slice does not parse");
        return;
    };
    let out = std::env::temp_dir().join(format!("aerobat-lmi-split-{}.csv", std::process::id()));
    let mut g = c.benchmark_group("grid_split_slice");
    g.sample_size(10);
    g.throughput(criterion::Throughput::Elements(grid.len()));
    for split in [true, false] {
        let opts = SweepOptions {
            threads: 2,
            split,
            ..SweepOptions::default()
        };
        let name = if split { "split" } else { "one_sdp_per_point" };
        g.bench_function(name, |b| {
            b.iter(|| {
                let _ = std::fs::remove_file(&out);
                run_sweep(&grid, &out, &opts, None, &mut |_| {})
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(
    benches,
    bench_certificate,
    bench_subproblem,
    bench_grid_slice,
    bench_split_slice
);
criterion_main!(benches);
