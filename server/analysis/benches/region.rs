//! Certified-region maps of the triple flip (K_P,2 × K_I,2, log axes, both
//! sides of the boundary), on every core: the whole 50 × 50 map at the
//! configured γ (target ≤ 2 s on 2 cores), its first refinement level
//! (target ≤ 200 ms), and a 10 × 10 map at each node's best γ.

use std::sync::atomic::AtomicBool;

use aerobat_analysis::region::{AxisScale, AxisSpec, GammaMode, Region, RegionEvent, RegionSpec};
use criterion::{Criterion, criterion_group, criterion_main};

fn region(n: usize, gamma: GammaMode) -> Region {
    let r = aerobat_analysis::config::parse_text(include_str!(
        "../../../assets/presets/triple-flip.json"
    ))
    .and_then(|c| c.resolve())
    .expect("the preset resolves");
    let axis = |field: &str, lo: f64, hi: f64| AxisSpec {
        field: field.into(),
        lo,
        hi,
        scale: AxisScale::Log,
    };
    let spec = RegionSpec {
        x: axis("controller.k_p[1]", 1e-6, 1.0),
        y: axis("controller.k_i[1]", 1e-8, 1e-2),
        n,
        e0_rad_s: 1.0,
        gamma,
        gamma_per_s: None,
    };
    Region::new(&r, &spec).expect("a valid map")
}

fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("region");
    g.sample_size(10);
    let map = region(50, GammaMode::Configured);
    g.bench_function("triple_flip_50x50_configured_gamma", |b| {
        b.iter(|| map.compute(threads(), &AtomicBool::new(false)))
    });
    g.bench_function("triple_flip_50x50_first_level", |b| {
        b.iter(|| {
            // the time to the first `level` event: stop the map there
            let stop = AtomicBool::new(false);
            map.run(threads(), &stop, &mut |e| {
                if let RegionEvent::Level(_) = e {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                }
            })
        })
    });
    let best = region(10, GammaMode::Best);
    g.bench_function("triple_flip_10x10_best_gamma", |b| {
        b.iter(|| best.compute(threads(), &AtomicBool::new(false)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
