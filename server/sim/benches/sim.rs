//! Criterion benchmarks of the simulator (issue 2's performance targets):
//! a full triple-flip process (hover, climb, maneuver, DR-1, DR-2; about
//! 1.5 s of simulated time) on the rotor-level plant with real sensors,
//! 500 Hz control and 2 kHz physics — target: median ≤ 1 ms on one core —
//! and raw plant steps per second for each actuator model. The same process
//! with every model-error effect of the `truth` section on
//! (`triple_flip_process/rotor_real_sensors_full_truth` and
//! `triple_flip_process/flip3_b1_full_truth`) — target (issue 14): median
//! ≤ 1.5 ms on one core; `plant_steps/rotor_full_truth` times the plant step
//! of that truth.

use aerobat_sim::actuator::{ActuatorConfig, ActuatorInput};
use aerobat_sim::plant::{Plant, PlantConfig, TruthConfig};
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

/// `cfg` flying a truth with every model-error effect on.
fn full_truth(cfg: &RunConfig) -> RunConfig {
    let mut full = cfg.clone();
    full.truth = full_truth_config();
    full
}

/// Every model-error effect on (values inside the Crazyflie-typical set,
/// assets/uncertainty/crazyflie-typical.toml).
fn full_truth_config() -> TruthConfig {
    TruthConfig {
        inertia_scale: [1.2, 1.2, 1.05],
        inertia_products_kg_m2: [0.83e-6, 0.72e-6, 1.8e-6],
        mass_scale: 1.03,
        com_offset_m: [0.001, -0.001, 0.0005],
        thrust_coefficient_scale: [1.03, 0.97, 1.01, 0.99],
        motor_time_constant_scale: [1.1, 0.95, 1.0, 1.05],
        battery_sag_fraction: 0.12,
        rotor_drag_kg_per_rad: 9.1785e-7,
        edgewise_inflow: true,
        rotor_gyroscopic: true,
        body_drag_area_m2: 5e-4,
    }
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
    // Issue 14's target: the same process with every truth effect on,
    // median ≤ 1.5 ms on one core.
    let full = full_truth(&cfg);
    g.bench_function("rotor_real_sensors_full_truth", |b| {
        b.iter(|| simulate(black_box(&full)).expect("runs"))
    });
    let mut flip3 = RunConfig::from_json(include_str!("../../../assets/presets/flip3-b1.json"))
        .expect("preset parses");
    flip3.flight.settle_s = 0.16;
    let flip3 = full_truth(&flip3);
    g.bench_function("flip3_b1_full_truth", |b| {
        b.iter(|| simulate(black_box(&flip3)).expect("runs"))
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
    let plants = ["ideal", "lti", "ltv4", "ltv5", "rotor"]
        .map(|name| (name, name, TruthConfig::default()))
        .into_iter()
        .chain([("rotor_full_truth", "rotor", full_truth_config())]);
    for (name, kind, truth) in plants {
        let act = ActuatorConfig::default_named(kind, &v).expect("known");
        let cfg = PlantConfig {
            actuator: act,
            ..Default::default()
        };
        let mut plant = Plant::with_truth(&v, &cfg, &truth).expect("valid");
        let mut s0 = plant.hover_state([0.0, 0.0, 10.0]);
        if !truth.is_nominal() {
            // Moving forward: edgewise inflow, H-force and body drag at work.
            s0.0[3] = 1.0;
        }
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

/// Each controller's `update` (1000 calls on a flip-like input sequence)
/// and a full triple-flip process per controller (rotor plant, real
/// sensors). Target (issue 6): the slowest keeps the run under 2 ms.
fn bench_controllers(c: &mut Criterion) {
    use aerobat_sim::control::{ControlInput, ControllerConfig};
    use aerobat_sim::maneuver::Reference;
    use aerobat_sim::math::Quat;
    use aerobat_sim::sensing::SensorReading;
    use aerobat_sim::sensing::StateEstimate;
    let v = aerobat_sim::vehicle::builtin("crazyflie2").expect("shipped");
    let est = StateEstimate {
        q_world_from_body: Quat::IDENTITY,
        altitude_m: 4.0,
        vertical_speed_m_s: 0.0,
        horizontal: None,
    };
    const N: usize = 1000;
    let refs: Vec<Reference> = (0..N)
        .map(|k| {
            let t = k as f64 * 0.002;
            Reference {
                omega_d: [30.0 * (5.0 * t).sin(), 0.0, 0.0],
                omega_d_dot: [150.0 * (5.0 * t).cos(), 0.0, 0.0],
                omega_d_ddot: [-750.0 * (5.0 * t).sin(), 0.0, 0.0],
                axis: [1.0, 0.0, 0.0],
                ..Default::default()
            }
        })
        .collect();
    let gyros: Vec<SensorReading> = refs
        .iter()
        .enumerate()
        .map(|(k, r)| SensorReading {
            gyro_rad_s: [r.omega_d[0] + 0.3 * ((k % 7) as f64 - 3.0), 0.1, -0.1],
            ..Default::default()
        })
        .collect();
    let mut g = c.benchmark_group("controller_update");
    g.throughput(Throughput::Elements(N as u64));
    for cfg in ControllerConfig::defaults_for(&v) {
        let mut ctrl = cfg.build(&v).expect("valid");
        g.bench_function(cfg.kind(), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for k in 0..N {
                    let input = ControlInput {
                        t_s: k as f64 * 0.002,
                        dt_s: 0.002,
                        phase: aerobat_sim::Phase::Maneuver,
                        sensors: &gyros[k],
                        estimate: &est,
                        reference: &refs[k],
                        q_ideal: Quat::IDENTITY,
                    };
                    if k == 0 {
                        ctrl.reset(&input);
                    }
                    acc += ctrl.update(black_box(&input))[0];
                }
                acc
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("triple_flip_per_controller");
    g.throughput(Throughput::Elements(1));
    for ctrl in ControllerConfig::defaults_for(&v) {
        let mut cfg = triple_flip();
        let kind = ctrl.kind();
        cfg.controller = Some(ctrl);
        g.bench_function(kind, |b| {
            b.iter(|| simulate(black_box(&cfg)).expect("runs"))
        });
    }
    g.finish();
}

/// Issue target: a 5 s Bee+ position hold (take-off and hover, the default
/// controller, motion capture and drive limits) in at most 10 ms on one core.
fn bench_flapping(c: &mut Criterion) {
    use aerobat_sim::flapping::{FlapperConfig, simulate_flapper};
    let cfg: FlapperConfig = serde_json::from_value(serde_json::json!({
        "vehicle": "beeplus",
        "plan": {"segments": [
            {"kind": "takeoff", "altitude_m": 0.1, "duration_s": 0.5},
            {"kind": "hover", "duration_s": 4.5}
        ]},
        "seed": 1
    }))
    .expect("bench configuration");
    let mut g = c.benchmark_group("flapping");
    g.throughput(Throughput::Elements(1));
    g.bench_function("beeplus_position_hold_5s", |b| {
        b.iter(|| simulate_flapper(&cfg).expect("run"))
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_run,
    bench_steps,
    bench_controllers,
    bench_flapping
);
criterion_main!(benches);
