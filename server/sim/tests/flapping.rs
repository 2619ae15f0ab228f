//! Flapping-wing flights (the seed's Chapter 6): the shipped presets'
//! qualitative results, and physical checks of whole runs.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::flapping::{
    AltitudeGains, FlapperConfig, FlapperControllerConfig, FlapperRun, PositionGains, YawMode,
    simulate_flapper,
};

fn preset(name: &str) -> FlapperConfig {
    let text = match name {
        "robobee-position-hold" => {
            include_str!("../../../assets/presets/flapping/robobee-position-hold.json")
        }
        "beeplus-altitude-attitude" => {
            include_str!("../../../assets/presets/flapping/beeplus-altitude-attitude.json")
        }
        "beeplus-position-hold" => {
            include_str!("../../../assets/presets/flapping/beeplus-position-hold.json")
        }
        "beeplus-flip-attempt" => {
            include_str!("../../../assets/presets/flapping/beeplus-flip-attempt.json")
        }
        _ => panic!("no preset {name}"),
    };
    serde_json::from_str(text).unwrap()
}

fn fly(name: &str) -> FlapperRun {
    let run = simulate_flapper(&preset(name)).unwrap();
    let m = &run.metrics;
    eprintln!(
        "{name}: exit {} at {:.2} s ({}); hold {:.2} s, rms {:?} m, max {:?} m, roll {:.1}°, pitch {:.1}°, tilt rms {:.1}°, flap amp {:.2}°, sat {:?} s, yaw drift {:.1}°, alt max {:.3}, landed {}, flips {:?}\nfeasibility {:?}",
        run.exit.status,
        run.exit.t_s,
        run.exit.reason,
        m.hold_s,
        m.position_rms_m,
        m.position_max_error_m,
        m.roll_peak_deg,
        m.pitch_peak_deg,
        m.tilt_rms_deg,
        m.flapping_pitch_amplitude_deg,
        m.saturation_s,
        m.yaw_drift_deg,
        m.max_altitude_m,
        m.landed,
        m.flips,
        run.feasibility.first_failure
    );
    run
}

#[test]
fn presets_fly() {
    for p in [
        "robobee-position-hold",
        "beeplus-altitude-attitude",
        "beeplus-position-hold",
        "beeplus-flip-attempt",
    ] {
        fly(p);
    }
}

fn with(name: &str, patch: serde_json::Value) -> FlapperConfig {
    let mut v = serde_json::to_value(preset(name)).unwrap();
    merge(&mut v, &patch);
    serde_json::from_value(v).unwrap()
}

fn merge(a: &mut serde_json::Value, b: &serde_json::Value) {
    match (a, b) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            for (k, v) in b {
                merge(a.entry(k.clone()).or_insert(serde_json::Value::Null), v);
            }
        }
        (a, b) => *a = b.clone(),
    }
}

/// Figs. 6.5–6.6 (flight experiment): RoboBee takes off, holds a point and
/// lands without crashing, with about 10 cm of error in n1, n2 and 5 cm in
/// altitude. Our simulation holds tighter (no unmodelled torque offsets or
/// wing asymmetry); the assertion is the seed's error scale as a ceiling.
#[test]
fn robobee_holds_a_point_and_lands() {
    let run = fly("robobee-position-hold");
    let m = &run.metrics;
    assert_eq!(run.exit.status, "landed", "{}", run.exit.reason);
    assert!(m.hold_s > 5.0);
    assert!(m.position_rms_m[0] < 0.10 && m.position_rms_m[1] < 0.10);
    assert!(m.position_rms_m[2] < 0.05);
    assert!(m.touchdown_speed_m_s.unwrap() < 0.5);
    // The yaw channel is open loop: ψ_d = ψ and no yaw torque.
    assert_eq!(
        run.telemetry.torque_applied_nm[2]
            .iter()
            .map(|t| t.abs())
            .fold(0.0, f64::max),
        0.0
    );
}

/// Fig. 6.7 (flight experiment): with the altitude law (6.16) and the level
/// attitude (6.15) the Bee+ reaches its altitude and keeps roll and pitch
/// within about ±10°, the flapping oscillation included; with no position
/// feedback it drifts in n1–n2 more than the position controller does.
#[test]
fn beeplus_altitude_and_attitude() {
    let run = fly("beeplus-altitude-attitude");
    let m = &run.metrics;
    assert_eq!(run.exit.status, "completed", "{}", run.exit.reason);
    assert!(
        m.roll_peak_deg < 12.0 && m.pitch_peak_deg < 12.0,
        "{} {}",
        m.roll_peak_deg,
        m.pitch_peak_deg
    );
    let n = run.telemetry.len();
    let z_end = run.telemetry.pos_world_m[2][n - 1];
    assert!((z_end - 0.1).abs() < 0.01, "altitude at the end {z_end}");
    // The flapping shakes the body at about the set amplitude.
    assert!(
        (m.flapping_pitch_amplitude_deg - 5.0).abs() < 1.0,
        "{}",
        m.flapping_pitch_amplitude_deg
    );
    // Same robot, same plan, position feedback on: less horizontal error.
    let pos = simulate_flapper(&with(
        "beeplus-altitude-attitude",
        serde_json::json!({"controller": null}),
    ))
    .unwrap();
    let horiz = |m: &aerobat_sim::flapping::FlapperMetrics| {
        m.position_max_error_m[0].max(m.position_max_error_m[1])
    };
    assert!(
        horiz(m) > 2.0 * horiz(&pos.metrics),
        "drift {} vs held {}",
        horiz(m),
        horiz(&pos.metrics)
    );
}

/// Fig. 6.9 (flight experiment): the Bee+ holds and moves between points
/// with the position controller; a 5 cm step converges.
#[test]
fn beeplus_position_control_converges() {
    let run = fly("beeplus-position-hold");
    assert_eq!(run.exit.status, "landed", "{}", run.exit.reason);
    let tel = &run.telemetry;
    // End of the position step's hold (before the altitude step).
    let step_end = run
        .phases
        .iter()
        .find(|p| p.label == "position step")
        .unwrap()
        .end_s;
    let k = tel.t_s.iter().rposition(|t| *t < step_end).unwrap();
    let e = tel.pos_world_m[0][k] - tel.pos_ref_m[0][k];
    assert!((tel.pos_ref_m[0][k] - 0.05).abs() < 1e-12);
    assert!(e.abs() < 0.005, "n1 error at the end of the step {e}");
    assert!(run.metrics.position_rms_m[2] < 0.02);
}

/// Beyond the seed: the feasibility check passes for the shipped flip and
/// the simulation follows it and recovers; a much faster flip fails the
/// angular acceleration check first and the body falls far behind its
/// profile; a climb at full lift fails the climb-authority check first.
#[test]
fn beeplus_flip_attempt_is_honest() {
    let run = fly("beeplus-flip-attempt");
    assert!(
        run.feasibility.feasible,
        "{:?}",
        run.feasibility.first_failure
    );
    let f = &run.metrics.flips[0];
    assert!(f.recovered, "{f:?}");
    // The feasibility report's altitude estimate (point mass, closed form)
    // against a simulation under its assumptions: no flapping oscillation
    // and ideal sensing, so that the drive delivers the set thrust. (With
    // the 5° oscillation the attitude loop's torque takes drive headroom
    // and the climb falls short of the estimate: the estimate is an upper
    // bound on the climb, the simulation is the outcome.)
    let ideal = simulate_flapper(&with(
        "beeplus-flip-attempt",
        serde_json::json!({"plant": {"body_oscillation_deg": 0.0}, "sensors": {"ideal": true}}),
    ))
    .unwrap();
    let alt = ideal
        .feasibility
        .checks
        .iter()
        .find(|c| c.check == "altitude")
        .unwrap();
    let flip = ideal.phases.iter().find(|p| p.label == "flip").unwrap();
    let climb = ideal.phases.iter().find(|p| p.label == "climb").unwrap();
    let tel = &ideal.telemetry;
    let z_at = |t: f64| tel.pos_world_m[2][tel.t_s.iter().rposition(|s| *s <= t).unwrap()];
    let sim_change = z_at(flip.end_s) - z_at(climb.start_s);
    let est_change: f64 = alt
        .message
        .split("rotation ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    eprintln!(
        "altitude change over climb and flip: estimate {est_change} m, simulation {sim_change} m"
    );
    assert!(
        (est_change - sim_change).abs() < 0.05 * sim_change.abs(),
        "{est_change} vs {sim_change}"
    );
    assert!(
        (f.achieved_angle_rad / f.target_angle_rad - 1.0).abs() < 0.1,
        "{f:?}"
    );
    let fast = simulate_flapper(&with(
        "beeplus-flip-attempt",
        serde_json::json!({"plan": {"segments": [
            { "kind": "takeoff", "altitude_m": 0.5, "duration_s": 1.0 },
            { "kind": "hover", "duration_s": 1.0 },
            { "kind": "flip", "rotation": {"axis": [1.0, 0.0, 0.0], "theta_g_rad": [0.5, 5.28, 0.5], "omega_max_rad_s": 120.0},
              "climb_s": 0.3, "climb_thrust_fraction": 0.9, "flip_thrust_fraction": 0.5, "recover_s": 2.0 }
        ]}}),
    ))
    .unwrap();
    let first = fast.feasibility.checks.iter().find(|c| !c.ok).unwrap();
    assert_eq!(
        first.check, "angular_acceleration",
        "{:?}",
        fast.feasibility
    );
    // The drive cannot follow the profile: the body turns through much
    // less than the profile's 2π while it runs (it may still right itself
    // in the recovery).
    let f = &fast.metrics.flips[0];
    assert!(f.achieved_angle_rad < 0.8 * f.target_angle_rad, "{f:?}");
}

/// RoboBee has no yaw torque: a yaw torque bias b against the damping c
/// drifts the yaw as the closed form ∫ω3 = (b/c)(T − (J3/c)(1 − e^{−cT/J3}))
/// whatever the controller does; Bee+ with yaw feedback holds it.
#[test]
fn robobee_yaw_drifts_open_loop() {
    let bias = 1.0e-10;
    let run = simulate_flapper(&with(
        "robobee-position-hold",
        serde_json::json!({"plant": {"torque_bias_nm": [0.0, 0.0, bias], "body_oscillation_deg": 0.0}}),
    ))
    .unwrap();
    let v = &run.vehicle;
    let (c, j3) = (v.yaw_damping_nm_s, v.inertia_kg_m2[2]);
    let t = run.metrics.airborne_s;
    let expect = (bias / c) * (t - (j3 / c) * (1.0 - (-c * t / j3).exp()));
    let got = run.metrics.yaw_drift_deg.to_radians();
    assert!(
        (got / expect - 1.0).abs() < 0.05,
        "yaw drift {got} rad vs {expect} rad"
    );
    let bee_v = aerobat_sim::flapping::flapper("beeplus").unwrap();
    let hold = FlapperControllerConfig::Position(PositionGains {
        yaw: YawMode::Hold,
        ..PositionGains::default_for(&bee_v)
    });
    let bee = simulate_flapper(&with(
        "beeplus-position-hold",
        serde_json::json!({"plant": {"torque_bias_nm": [0.0, 0.0, bias]}, "controller": hold}),
    ))
    .unwrap();
    assert!(
        bee.metrics.yaw_drift_deg.abs() < 0.1 * got.to_degrees().abs(),
        "{}",
        bee.metrics.yaw_drift_deg
    );
}

#[test]
fn same_seed_same_run_other_seed_other_noise() {
    let a = simulate_flapper(&preset("beeplus-position-hold")).unwrap();
    let b = simulate_flapper(&preset("beeplus-position-hold")).unwrap();
    assert_eq!(a.telemetry, b.telemetry);
    let c = simulate_flapper(&with(
        "beeplus-position-hold",
        serde_json::json!({"seed": 2}),
    ))
    .unwrap();
    assert_ne!(a.telemetry.pos_world_m, c.telemetry.pos_world_m);
}

#[test]
fn bad_settings_name_the_field() {
    let e = with(
        "beeplus-position-hold",
        serde_json::json!({"sim": {"physics_rate_hz": 1000.0}}),
    )
    .resolve()
    .unwrap_err();
    assert_eq!(e.field, "sim.physics_rate_hz");
    assert!(e.allowed.contains("2000"), "{e}");
    let e = with(
        "beeplus-position-hold",
        serde_json::json!({"sensors": {"rate_hz": 300.0}}),
    )
    .resolve()
    .unwrap_err();
    assert_eq!(e.field, "sensors.rate_hz");
    let e = with(
        "beeplus-position-hold",
        serde_json::json!({"plant": {"body_oscillation_deg": -1.0}}),
    )
    .resolve()
    .unwrap_err();
    assert_eq!(e.field, "plant.body_oscillation_deg");
    let e = with(
        "beeplus-position-hold",
        serde_json::json!({"vehicle": "hornet"}),
    )
    .resolve()
    .unwrap_err();
    assert_eq!(e.field, "vehicle");
}

/// The tether's cable weight pulls the robot down: with the same gains the
/// altitude error grows, and the feasibility report counts its weight.
#[test]
fn tether_weighs_on_the_robot() {
    let free = simulate_flapper(&preset("beeplus-position-hold")).unwrap();
    let tied = simulate_flapper(&with(
        "beeplus-position-hold",
        serde_json::json!({"plant": {"tether": {"enabled": true, "mass_per_length_kg_m": 2e-4}}}),
    ))
    .unwrap();
    assert!(tied.feasibility.checks[0].value > free.feasibility.checks[0].value);
    let mean_err = |r: &FlapperRun| {
        let t = &r.telemetry;
        let ks: Vec<usize> = (0..t.len()).filter(|k| t.phase[*k] == 1).collect();
        ks.iter()
            .map(|k| t.pos_world_m[2][*k] - t.pos_ref_m[2][*k])
            .sum::<f64>()
            / ks.len() as f64
    };
    assert!(
        mean_err(&tied) < mean_err(&free),
        "{} {}",
        mean_err(&tied),
        mean_err(&free)
    );
}

/// A preset that writes its gains out uses the tuned defaults (to the
/// 4 significant digits it is written with), so the defaults cannot drift
/// from what the presets fly.
#[test]
fn written_out_gains_are_the_tuned_defaults() {
    let cfg = preset("beeplus-altitude-attitude");
    let v = cfg.vehicle.resolve().unwrap();
    let Some(FlapperControllerConfig::Altitude(g)) = cfg.controller else {
        panic!("the altitude preset flies the altitude controller");
    };
    let d = AltitudeGains::default_for(&v);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-3 * b.abs().max(1e-300);
    for i in 0..3 {
        assert!(close(g.k1_nm[i], d.k1_nm[i]) && close(g.k2_nm_s[i], d.k2_nm_s[i]));
    }
    assert!(close(g.kp_n_m, d.kp_n_m) && close(g.kd_n_s_m, d.kd_n_s_m));
    assert_eq!(g.ki_n_m_s, d.ki_n_m_s);
}

/// The automatic physics rate (20 steps per flapping cycle for Bee+) gives
/// the figures of a 4× finer step: RK4 has converged at the default.
#[test]
fn default_physics_rate_has_converged() {
    let coarse = simulate_flapper(&preset("beeplus-position-hold")).unwrap();
    assert_eq!(coarse.physics_rate_hz, 2000.0);
    let fine = simulate_flapper(&with(
        "beeplus-position-hold",
        serde_json::json!({"sim": {"physics_rate_hz": 8000.0}}),
    ))
    .unwrap();
    let (a, b) = (&coarse.metrics, &fine.metrics);
    assert!(
        (a.position_rms_norm_m / b.position_rms_norm_m - 1.0).abs() < 0.05,
        "{} {}",
        a.position_rms_norm_m,
        b.position_rms_norm_m
    );
    assert!((a.flapping_pitch_amplitude_deg / b.flapping_pitch_amplitude_deg - 1.0).abs() < 0.02);
    assert!((a.pitch_peak_deg - b.pitch_peak_deg).abs() < 0.5);
    let rb = simulate_flapper(&preset("robobee-position-hold")).unwrap();
    assert_eq!(rb.physics_rate_hz, 4000.0);
}
