//! Certified-region maps: every node is the answer of `certify_run` for the
//! same configuration, the boundary separates certified from uncertified
//! nodes, the refinement streams every node once, and bad requests name
//! their field.

use std::sync::atomic::AtomicBool;

use aerobat_analysis::certificates::{CertifyOptions, certify_run};
use aerobat_analysis::config;
use aerobat_analysis::region::{
    AxisScale, AxisSpec, GammaMode, Region, RegionEvent, RegionSpec, region_fields,
};
use aerobat_sim::ResolvedConfig;
use aerobat_sim::control::ControllerConfig;

const TRIPLE_FLIP: &str = include_str!("../../../assets/presets/triple-flip.json");

fn resolved(text: &str) -> ResolvedConfig {
    config::parse_text(text)
        .expect("parses")
        .resolve()
        .expect("resolves")
}

fn req(x: &AxisSpec, y: &AxisSpec, n: usize) -> RegionSpec {
    RegionSpec {
        x: x.clone(),
        y: y.clone(),
        n,
        e0_rad_s: 1.0,
        gamma: GammaMode::Best,
        gamma_per_s: None,
    }
}

fn spec(field: &str, lo: f64, hi: f64, scale: AxisScale) -> AxisSpec {
    AxisSpec {
        field: field.into(),
        lo,
        hi,
        scale,
    }
}

/// K_P,2 × K_I,2 of the triple flip (about b1, so axes 2 and 3 couple):
/// both sides of the boundary.
fn kp_ki() -> (AxisSpec, AxisSpec) {
    (
        spec("controller.k_p[1]", 1e-6, 1.0, AxisScale::Log),
        spec("controller.k_i[1]", 1e-8, 1e-2, AxisScale::Log),
    )
}

#[test]
fn nodes_agree_with_certify_of_the_same_gains() {
    let r = resolved(TRIPLE_FLIP);
    let (x, y) = kp_ki();
    for mode in [GammaMode::Best, GammaMode::Configured] {
        let mut spec = req(&x, &y, 6);
        spec.gamma = mode;
        let region = Region::new(&r, &spec).expect("valid map");
        let map = region
            .compute(2, &AtomicBool::new(false))
            .expect("finishes");
        assert_eq!(map.cells.len(), 36);
        assert!(
            map.counts.certified > 0 && map.counts.certified < 36,
            "{:?}",
            map.counts
        );
        // Best: each node at its own γ; Configured: the preset's best γ
        let opts = CertifyOptions {
            gamma_per_s: map.gamma.gamma_per_s,
            ..CertifyOptions::default()
        };
        match mode {
            GammaMode::Best => assert_eq!(map.gamma.gamma_per_s, None),
            _ => {
                let preset = certify_run(&r, &CertifyOptions::default(), "e0").expect("certifies");
                assert_eq!(map.gamma.gamma_per_s, preset.segments[0].gamma_per_s);
            }
        }
        for cell in map.cells.iter().step_by(5) {
            // Set the gains on the typed configuration, independently of the
            // map's JSON patching, and certify as the command does.
            let mut cfg = r.config.clone();
            let mut gains = match &r.controller {
                ControllerConfig::Linear(g) => g.clone(),
                other => panic!("linear preset, got {}", other.kind()),
            };
            gains.k_p[1] = cell.x;
            gains.k_i[1] = cell.y;
            cfg.controller = Some(ControllerConfig::Linear(gains));
            let rep =
                certify_run(&cfg.resolve().expect("resolves"), &opts, "e0").expect("certifies");
            assert_eq!(rep.certified, Some(cell.certified), "{cell:?}");
            assert_eq!(rep.decay_rate_per_s, cell.decay_rate_per_s, "{cell:?}");
            assert_eq!(rep.rho_bound_rad, cell.rho_bound_rad, "{cell:?}");
            assert_eq!(rep.margin, cell.margin, "{cell:?}");
            assert_eq!(rep.binding_block, cell.binding_block, "{cell:?}");
        }
        // the configured point is what certify says of the preset at that γ
        let rep = certify_run(&r, &opts, "e0").expect("certifies");
        assert_eq!(Some(map.current.certified), rep.certified);
        assert_eq!(map.current.decay_rate_per_s, rep.decay_rate_per_s);
    }
}

#[test]
fn the_contour_separates_certified_from_uncertified_nodes() {
    let r = resolved(TRIPLE_FLIP);
    let (x, y) = kp_ki();
    let n = 9;
    let region = Region::new(&r, &req(&x, &y, n)).expect("valid map");
    let map = region
        .compute(2, &AtomicBool::new(false))
        .expect("finishes");
    let at = |ix: usize, iy: usize| map.cells[iy * n + ix].certified;
    // every pair of neighbours that differ has exactly one segment between
    // them (at the log-midpoint of their values), and no other segment exists
    let mid = |a: f64, b: f64| (a.log10() + b.log10()) / 2.0;
    let close = |a: f64, b: f64| (a.log10() - b).abs() < 1e-9;
    let mut expected = 0;
    for iy in 0..n {
        for ix in 0..n {
            if ix + 1 < n && at(ix, iy) != at(ix + 1, iy) {
                expected += 1;
                let u = mid(map.x.values[ix], map.x.values[ix + 1]);
                let hits = map
                    .contour
                    .iter()
                    .filter(|s| {
                        close(s[0][0], u)
                            && close(s[1][0], u)
                            && s[0][1].min(s[1][1]) <= map.y.values[iy]
                            && s[0][1].max(s[1][1]) >= map.y.values[iy]
                    })
                    .count();
                assert_eq!(hits, 1, "between ({ix},{iy}) and ({},{iy})", ix + 1);
            }
            if iy + 1 < n && at(ix, iy) != at(ix, iy + 1) {
                expected += 1;
            }
        }
    }
    assert!(expected > 0, "the map crosses the boundary");
    assert_eq!(map.contour.len(), expected);
}

#[test]
fn refinement_streams_every_node_once_coarse_first() {
    let r = resolved(TRIPLE_FLIP);
    let (x, y) = kp_ki();
    let n = 10;
    let region = Region::new(&r, &req(&x, &y, n)).expect("valid map");
    let mut seen = vec![0u32; n * n];
    let mut kinds = Vec::new();
    let mut last_level = 0;
    let mut done_cells = 0;
    let map = region
        .run(2, &AtomicBool::new(false), &mut |e| {
            match &e {
                RegionEvent::Start(s) => {
                    assert_eq!(s.levels, vec![8, 4, 2, 1]);
                    assert_eq!(s.total_cells, n * n);
                    assert_eq!(s.kind, "bound");
                }
                RegionEvent::Cells(c) => {
                    assert!(c.level >= last_level);
                    last_level = c.level;
                    for cell in &c.cells {
                        assert_eq!(cell.level, c.level);
                        assert_eq!((cell.ix % c.stride, cell.iy % c.stride), (0, 0));
                        seen[cell.iy * n + cell.ix] += 1;
                    }
                    assert!(c.done_cells > done_cells);
                    done_cells = c.done_cells;
                }
                RegionEvent::Level(_) | RegionEvent::Done(_) => {}
            }
            kinds.push(match e {
                RegionEvent::Start(_) => 's',
                RegionEvent::Cells(_) => 'c',
                RegionEvent::Level(_) => 'l',
                RegionEvent::Done(_) => 'd',
            });
        })
        .expect("finishes");
    assert!(seen.iter().all(|&k| k == 1));
    assert_eq!(done_cells, n * n);
    assert_eq!(kinds.first(), Some(&'s'));
    assert_eq!(kinds.last(), Some(&'d'));
    assert_eq!(kinds.iter().filter(|&&k| k == 'l').count(), 4);
    assert_eq!(map.cells.len(), n * n);
    for (i, c) in map.cells.iter().enumerate() {
        assert_eq!(c.iy * n + c.ix, i);
    }
    // a cancelled map stops and returns nothing
    let cancel = AtomicBool::new(true);
    assert!(region.compute(2, &cancel).is_none());
}

#[test]
fn bad_requests_name_their_field_and_range() {
    let r = resolved(TRIPLE_FLIP);
    let ok = spec("controller.lambda_per_s", 50.0, 500.0, AxisScale::Linear);
    let ki = spec("controller.k_i[0]", 1e-7, 1e-4, AxisScale::Log);
    let field = |x: &AxisSpec, y: &AxisSpec, n: usize| {
        Region::new(&r, &req(x, y, n))
            .err()
            .map(|e| (e.field, e.allowed))
    };
    let (f, allowed) = field(
        &spec("controller.nope", 1.0, 2.0, AxisScale::Linear),
        &ki,
        10,
    )
    .expect("unknown field");
    assert_eq!(f, "x.field");
    assert!(allowed.contains("controller.lambda_per_s"), "{allowed}");
    let (f, allowed) = field(
        &ok,
        &spec("controller.k_i[0]", 1e-7, 0.5, AxisScale::Log),
        10,
    )
    .expect("above the setting's range");
    assert_eq!(f, "y.hi");
    assert!(allowed.contains("0.01"), "{allowed}");
    let (f, _) = field(
        &ok,
        &spec("controller.k_i[0]", 0.0, 1e-4, AxisScale::Log),
        10,
    )
    .expect("log axis from 0");
    assert_eq!(f, "y.lo");
    let (f, _) = field(
        &spec("controller.lambda_per_s", 500.0, 50.0, AxisScale::Linear),
        &ki,
        10,
    )
    .expect("reversed");
    assert_eq!(f, "x.hi");
    assert_eq!(field(&ok, &ok, 10).expect("same field").0, "y.field");
    assert_eq!(field(&ok, &ki, 1).expect("too few").0, "n");
    assert_eq!(field(&ok, &ki, 101).expect("too many").0, "n");
    // a sub-rotation's plateau speed and the inertia scale are fields too
    let names: Vec<String> = region_fields(&r)
        .expect("fields")
        .into_iter()
        .map(|f| f.field)
        .collect();
    for want in [
        "controller.k_p[2]",
        "controller.lambda_per_s",
        "maneuver.segments[0].omega_max_rad_s",
        "vehicle.inertia_scale",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
    }
    // the geometric controller has no certificate to map
    let geo = resolved(include_str!("../../../assets/presets/gains/geometric.json"));
    let e = Region::new(&geo, &req(&ok, &ki, 10))
        .err()
        .expect("no certificate");
    assert_eq!(e.field, "config.controller.kind");
}

#[test]
fn hull_designs_and_the_inertia_scale_map_too() {
    let r = resolved(include_str!(
        "../../../assets/presets/gains/backstepping.json"
    ));
    let x = spec("controller.lambda_per_s", 10.0, 1000.0, AxisScale::Log);
    let y = spec("vehicle.inertia_scale", 0.5, 2.0, AxisScale::Linear);
    let region = Region::new(&r, &req(&x, &y, 4)).expect("valid map");
    let map = region
        .compute(2, &AtomicBool::new(false))
        .expect("finishes");
    assert_eq!(map.method, "hull_4_26_4_27");
    assert_eq!(map.current.x, 120.0);
    assert_eq!(map.current.y, 1.0);
    for c in &map.cells {
        assert!(c.error.is_none(), "{c:?}");
        assert!(c.margin.is_some(), "{c:?}");
        assert_eq!(c.certified, c.margin.expect("margin") > 0.0, "{c:?}");
    }
    // the inertia scale reaches the check: the margins differ along y
    let col: Vec<f64> = (0..4)
        .map(|iy| map.cells[iy * 4 + 1].margin.expect("m"))
        .collect();
    assert!(col.windows(2).any(|w| w[0] != w[1]), "{col:?}");
}
