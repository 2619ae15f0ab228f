//! Contract tests: every controller honours the `Controller` interface, and
//! the simulator crate keeps its dependency rule (no I/O or async stacks).

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::controller::{Axes, ControlInput, ControllerConfig};
use aerobat_sim::estimator::StateEstimate;
use aerobat_sim::maneuver::Reference;
use aerobat_sim::math::Quat;
use aerobat_sim::sensors::SensorReading;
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
