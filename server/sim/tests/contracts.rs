//! Contract tests: every controller honours the `Controller` interface, and
//! the simulator crate keeps its dependency rule (no I/O or async stacks).

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::control::{Axes, ControlInput, ControllerConfig};
use aerobat_sim::maneuver::Reference;
use aerobat_sim::math::Quat;
use aerobat_sim::sensing::SensorReading;
use aerobat_sim::sensing::StateEstimate;
use aerobat_sim::{Phase, vehicle};

fn every_controller() -> Vec<ControllerConfig> {
    let v = vehicle::builtin("crazyflie2").unwrap();
    let mut all = ControllerConfig::defaults_for(&v);
    // The designs with an `axes` option, also in their other setting.
    for c in ControllerConfig::defaults_for(&v) {
        let other = match c {
            ControllerConfig::Backstepping(mut g) => {
                g.axes = Axes::Flip;
                ControllerConfig::Backstepping(g)
            }
            ControllerConfig::Adaptive(mut g) => {
                g.axes = Axes::All;
                ControllerConfig::Adaptive(g)
            }
            ControllerConfig::Lyapunov(mut g) => {
                g.axes = Axes::All;
                ControllerConfig::Lyapunov(g)
            }
            ControllerConfig::Modular(mut g) => {
                g.axes = Axes::All;
                ControllerConfig::Modular(g)
            }
            _ => continue,
        };
        all.push(other);
    }
    assert_eq!(all.len(), 10, "six kinds, four with an axes option");
    all
}

#[test]
fn every_controller_is_at_rest_with_zero_error_and_resets() {
    let v = vehicle::builtin("crazyflie2").unwrap();
    for cfg in every_controller() {
        let mut c = cfg.build(&v).unwrap();
        assert_eq!(c.name(), cfg.kind());
        let est = StateEstimate {
            q_world_from_body: Quat::IDENTITY,
            altitude_m: 1.0,
            vertical_speed_m_s: 0.0,
            horizontal: None,
        };
        let reference = Reference {
            axis: [1.0, 0.0, 0.0],
            ..Default::default()
        };
        let sensors = SensorReading::default();
        let input = ControlInput {
            t_s: 0.0,
            dt_s: 0.002,
            phase: Phase::Maneuver,
            sensors: &sensors,
            estimate: &est,
            reference: &reference,
            q_ideal: Quat::IDENTITY,
        };
        c.reset(&input);
        let tau = c.update(&input);
        assert!(tau.iter().all(|t| t.abs() < 1e-15), "{}: {tau:?}", c.name());
        // A positive rate error about b1 gives a restoring (negative) torque.
        let spinning = SensorReading {
            gyro_rad_s: [1.0, 0.0, 0.0],
            ..Default::default()
        };
        let input2 = ControlInput {
            sensors: &spinning,
            ..input
        };
        let t1 = c.update(&input2);
        assert!(t1[0] < 0.0, "{}: {t1:?}", c.name());
        // After a reset the response repeats exactly.
        c.reset(&input);
        let again = c.update(&input2);
        assert_eq!(t1, again, "{}", c.name());
        let mut internals = Vec::new();
        c.internals(&mut internals);
        assert_eq!(internals.len(), c.internal_names().len());
    }
}

#[test]
fn sim_crate_depends_on_no_io_or_async_stack() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let deps: toml::Table = toml::from_str(&manifest).unwrap();
    let names: Vec<&String> = deps["dependencies"].as_table().unwrap().keys().collect();
    for forbidden in [
        "tokio",
        "axum",
        "sqlx",
        "wgpu",
        "hyper",
        "reqwest",
        "async-std",
        "clarabel",
    ] {
        assert!(
            !names.iter().any(|n| n.as_str() == forbidden),
            "aerobat-sim must not depend on {forbidden}"
        );
    }
}

fn triple_flip(controller: &str) -> aerobat_sim::RunConfig {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut cfg = aerobat_sim::RunConfig::from_json(text).unwrap();
    let v = vehicle::builtin("crazyflie2").unwrap();
    cfg.controller = Some(ControllerConfig::default_named(controller, &v).unwrap());
    cfg
}

#[test]
fn runs_record_the_controller_internals_during_the_aerobatic_phases() {
    for kind in ["linear", "adaptive", "lyapunov", "modular"] {
        let run = aerobat_sim::simulate(&triple_flip(kind)).unwrap();
        let rec = run.internals.as_ref().expect("internals recorded");
        assert_eq!(rec.controller, kind);
        assert!(!rec.names.is_empty());
        assert_eq!(rec.values.len(), rec.names.len());
        assert!(rec.t_s.len() > 10, "{kind}: {} samples", rec.t_s.len());
        for col in &rec.values {
            assert_eq!(col.len(), rec.t_s.len());
            assert!(col.iter().all(|x| x.is_finite()));
        }
        // Only aerobatic phases: every sample lies inside a maneuver/DR-1 span.
        for &t in &rec.t_s {
            assert!(
                run.phases.iter().any(|p| p.phase.is_aerobatic()
                    && t >= p.start_s - 1e-9
                    && t <= p.end_s + 1e-9),
                "{kind}: sample at {t} s outside the aerobatic phases"
            );
        }
        // At least one internal signal moves during the flip.
        assert!(
            rec.values
                .iter()
                .any(|c| c.iter().fold(0.0f64, |m, x| m.max(x.abs())) > 0.0),
            "{kind}: every internal signal stayed at zero"
        );
    }
}

#[test]
fn a_cancelled_run_stops_and_an_uncancelled_one_matches_simulate() {
    use std::sync::atomic::AtomicBool;
    let cfg = triple_flip("linear");
    let stop = AtomicBool::new(true);
    assert!(
        aerobat_sim::simulate_cancellable(&cfg, &stop)
            .unwrap()
            .is_none()
    );
    let go = AtomicBool::new(false);
    let run = aerobat_sim::simulate_cancellable(&cfg, &go)
        .unwrap()
        .expect("not cancelled");
    assert_eq!(run, aerobat_sim::simulate(&cfg).unwrap());
}
