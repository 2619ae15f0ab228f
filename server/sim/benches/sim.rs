//! Criterion benchmarks of the simulator (issue 2's performance targets):
//! a full triple-flip process (hover, climb, maneuver, DR-1, DR-2; about
//! 1.5 s of simulated time) on the rotor-level plant with real sensors,
//! 500 Hz control and 2 kHz physics — target: median ≤ 1 ms on one core —
//! and raw plant steps per second for each actuator model.

use aerobat_sim::plant::{ActuatorConfig, ActuatorInput, Plant, PlantConfig};
use aerobat_sim::{RunConfig, simulate};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn triple_flip() -> RunConfig {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut cfg = RunConfig::from_json(text).expect("preset parses");
    // hover 0.2 + climb 0.3 + maneuver 0.69 + DR-1 0.15 + DR-2 0.16 ≈ 1.5 s
    cfg.flight.settle_s = 0.16;
    cfg
}

fn bench_run(c: &mut Criterion) {
    let cfg = triple_flip();
    let r = cfg.resolve().expect("valid");
    let simulated = r.duration_s().expect("valid");
    let mut g = c.benchmark_group("triple_flip_process");
    g.throughput(Throughput::Elements(1));
    g.bench_function(format!("rotor_real_sensors_{simulated:.2}s"), |b| {
        b.iter(|| simulate(black_box(&cfg)).expect("runs"))
    });
    let mut ideal = cfg.clone();
    ideal.plant.actuator = ActuatorConfig::Ideal;
    g.bench_function("ideal_plant", |b| {
        b.iter(|| simulate(black_box(&ideal)).expect("runs"))
    });
    g.finish();
}

fn bench_steps(c: &mut Criterion) {
    let v = aerobat_sim::vehicle::builtin("crazyflie2").expect("shipped");
    let mut g = c.benchmark_group("plant_steps");
    const N: u64 = 1000;
    g.throughput(Throughput::Elements(N));
    for name in ["ideal", "lti", "ltv4", "ltv5", "rotor"] {
        let act = ActuatorConfig::default_named(name, &v).expect("known");
        let mut plant = Plant::new(
            &v,
            &PlantConfig {
                actuator: act,
                ..Default::default()
            },
        )
        .expect("valid");
        let s0 = plant.hover_state([0.0, 0.0, 10.0]);
        let w = s0.rotor_speed_rad_s();
        let u = ActuatorInput {
            thrust_n: 0.27,
            torque_nm: [1e-4, 0.0, 0.0],
            rotor_speed_cmd_rad_s: [w[0] * 1.01, w[1], w[2], w[3]],
            ..Default::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut s = s0;
                for _ in 0..N {
                    plant.step(&mut s, black_box(&u));
                }
                s
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_run, bench_steps);
criterion_main!(benches);
