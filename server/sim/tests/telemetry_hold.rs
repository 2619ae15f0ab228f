//! The telemetry's time convention (zero-order hold): the applied thrust and
//! torque recorded at t_k are the ones held over [t_k, t_k+1). A run on the
//! ideal truth with ideal sensors, recorded at the physics rate, is
//! re-integrated open loop — the rigid body (2.1)–(2.3) by the plant's RK4
//! from the first recorded state, with the recorded applied thrust and
//! torque held per sample — and must reproduce every recorded state.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::actuator::ActuatorInput;
use aerobat_sim::plant::{Plant, PlantState, STATE_LEN};
use aerobat_sim::sensing::SensorMode;
use aerobat_sim::{ActuatorConfig, ExitStatus, RunConfig, Telemetry, simulate};

/// The body's part of the plant state of sample `k` (the ideal truth has
/// no states of its own).
fn state_at(tel: &Telemetry, k: usize) -> PlantState {
    let mut x = [0.0; STATE_LEN];
    for i in 0..3 {
        x[i] = tel.pos_world_m[i][k];
        x[3 + i] = tel.vel_world_m_s[i][k];
        x[10 + i] = tel.omega_body_rad_s[i][k];
    }
    for i in 0..4 {
        x[6 + i] = tel.q_world_from_body[i][k];
    }
    PlantState(x)
}

/// Largest difference of the re-integrated body state from the recorded
/// one over the run, with the input of sample `k + shift` held over
/// [t_k, t_k+1) (`shift` = 0 is the stated convention).
fn worst_deviation(cfg: &RunConfig, tel: &Telemetry, shift: usize) -> f64 {
    let v = cfg.vehicle.resolve().unwrap();
    // The recorded inputs are what was applied: the ideal truth integrates
    // them as they are.
    let mut plant = Plant::new(&v, &cfg.plant).unwrap();
    let mut s = state_at(tel, 0);
    let mut worst: f64 = 0.0;
    for k in 0..tel.len() - 1 - shift {
        let j = k + shift;
        let u = ActuatorInput {
            thrust_n: tel.thrust_applied_n[j],
            torque_nm: std::array::from_fn(|i| tel.torque_applied_body_nm[i][j]),
            ..Default::default()
        };
        plant.step(&mut s, &u);
        let want = state_at(tel, k + 1);
        for i in 0..13 {
            worst = worst.max((s.0[i] - want.0[i]).abs());
        }
    }
    worst
}

#[test]
fn a_run_re_integrates_from_its_own_recorded_inputs() {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut cfg = RunConfig::from_json(text).unwrap();
    cfg.plant.actuator = ActuatorConfig::Ideal;
    cfg.sensors.mode = SensorMode::Ideal;
    cfg.flight.settle_s = 0.5;
    cfg.sim.telemetry_rate_hz = 1.0 / cfg.plant.physics_dt_s;
    let run = simulate(&cfg).unwrap();
    assert_eq!(run.exit, ExitStatus::Completed);
    let tel = &run.telemetry;
    assert!(tel.len() > 2000, "{} samples", tel.len());
    let held = worst_deviation(&cfg, tel, 0);
    assert!(held < 1e-9, "zero-order hold: worst deviation {held:e}");
    // Off by one physics step (the record read as the old convention, a
    // sample holding what was applied over [t_k−1, t_k)), the same inputs
    // do not fly the run: the check sees a one-step offset.
    let late = worst_deviation(&cfg, tel, 1);
    assert!(late > 1e-4, "one step late: worst deviation {late:e}");
}
