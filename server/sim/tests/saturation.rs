//! Saturation on every truth model (`plant.saturate`): the ideal and lag
//! truths are driven by the wrench the clipped rotor thrusts deliver
//! (`Mixer::delivered` of the allocation), the rotor-level truth refuses to
//! fly unsaturated, and the run reports the time each axis [f, τ1, τ2, τ3]
//! missed its command — checked here against the telemetry sample by
//! sample, and against a hover that needs no saturation at all.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::actuator::ActuatorInput;
use aerobat_sim::plant::{Plant, PlantConfig};
use aerobat_sim::sensing::SensorMode;
use aerobat_sim::settings::{Described, SettingKind};
use aerobat_sim::vehicle::{AXIS_SATURATION_RTOL, Mixer};
use aerobat_sim::{ActuatorConfig, ExitStatus, Run, RunConfig, Telemetry, simulate};

const TRUTHS: [&str; 5] = ["ideal", "lti", "ltv4", "ltv5", "rotor"];

/// The triple flip on the ideal truth with ideal sensors, recorded at the
/// physics rate, its plateau raised until the linear controller asks for
/// more roll torque than the rotors have.
fn hard_flip(saturate: bool) -> RunConfig {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut cfg = RunConfig::from_json(text).unwrap();
    cfg.plant.actuator = ActuatorConfig::Ideal;
    cfg.plant.saturate = saturate;
    cfg.sensors.mode = SensorMode::Ideal;
    cfg.flight.settle_s = 0.5;
    for s in &mut cfg.maneuver.segments {
        s.omega_max_rad_s *= 1.5;
        // Half the acceleration angle: a steeper ramp, a larger τ_d.
        s.theta_g_rad[0] *= 0.5;
    }
    cfg.sim.telemetry_rate_hz = 1.0 / cfg.plant.physics_dt_s;
    cfg
}

fn mixer_of(cfg: &RunConfig) -> Mixer {
    let v = cfg.vehicle.resolve().unwrap();
    Plant::new(&v, &cfg.plant).unwrap().mixer
}

/// Commanded and applied [f, τ1, τ2, τ3] of sample `k`.
fn wrenches(tel: &Telemetry, k: usize) -> ([f64; 4], [f64; 4]) {
    let cmd = [
        tel.thrust_cmd_n[k],
        tel.torque_cmd_body_nm[0][k],
        tel.torque_cmd_body_nm[1][k],
        tel.torque_cmd_body_nm[2][k],
    ];
    let applied = [
        tel.thrust_applied_n[k],
        tel.torque_applied_body_nm[0][k],
        tel.torque_applied_body_nm[1][k],
        tel.torque_applied_body_nm[2][k],
    ];
    (cmd, applied)
}

/// Per axis, the recorded time (samples × physics step) in which the
/// applied wrench misses the command by more than the metric's tolerance:
/// an independent count of what `axis_saturated_s` sums per control tick.
fn recorded_axis_time(cfg: &RunConfig, run: &Run, m: &Mixer) -> [f64; 4] {
    let tel = &run.telemetry;
    let auth = m.axis_authority();
    let mut out = [0.0; 4];
    for k in 0..tel.len() {
        let (cmd, applied) = wrenches(tel, k);
        for i in 0..4 {
            if (applied[i] - cmd[i]).abs() > AXIS_SATURATION_RTOL * cmd[i].abs().max(auth[i]) {
                out[i] += cfg.plant.physics_dt_s;
            }
        }
    }
    out
}

#[test]
fn the_ideal_truth_applies_what_the_clipped_rotors_deliver() {
    let cfg = hard_flip(true);
    let m = mixer_of(&cfg);
    let run = simulate(&cfg).unwrap();
    assert_eq!(run.exit, ExitStatus::Completed, "{:?}", run.warnings);
    let tel = &run.telemetry;
    let mut missed = 0;
    for k in 0..tel.len() {
        let (cmd, applied) = wrenches(tel, k);
        let (f, tau) = m.delivered(&m.allocate(cmd[0], [cmd[1], cmd[2], cmd[3]]));
        let want = [f, tau[0], tau[1], tau[2]];
        for i in 0..4 {
            assert!(
                (applied[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1e-3),
                "sample {k} axis {i}: applied {} delivered {}",
                applied[i],
                want[i]
            );
        }
        if (0..4).any(|i| applied[i] != cmd[i]) {
            missed += 1;
        }
        // The recorded rotor thrusts are the clipped allocation.
        for r in 0..4 {
            let t = tel.rotor_thrust_n[r][k];
            assert!(
                t >= -1e-12 && t <= m.max_rotor_thrust_n * (1.0 + 1e-12),
                "rotor {r}: {t}"
            );
        }
    }
    assert!(missed > 0, "the command was feasible throughout: no test");
    let axes = run.metrics.axis_saturated_s;
    println!(
        "hard flip, saturating ideal truth: axis_saturated_s {axes:?}, motor_saturated_s {:?}, ρ {:.4} rad",
        run.metrics.motor_saturated_s, run.metrics.rho_rad
    );
    // A flip about b1 runs out of roll torque first.
    assert!(axes[1] > 0.0, "{axes:?}");
    assert!(axes[1] >= axes[2] && axes[1] >= axes[3], "{axes:?}");
    // An axis misses its command only while some rotor is clipped.
    let motors: f64 = run.metrics.motor_saturated_s.iter().sum();
    for a in axes {
        assert!(a <= motors + 1e-12, "{axes:?} vs motors {motors}");
        assert!(a <= run.metrics.duration_s);
    }
    // The per-tick metric agrees with the sample-by-sample count of the
    // telemetry (recorded at every physics step) to within one control period.
    let tc = 1.0 / cfg.sim.control_rate_hz;
    let counted = recorded_axis_time(&cfg, &run, &m);
    for i in 0..4 {
        assert!(
            (axes[i] - counted[i]).abs() <= tc + 1e-9,
            "axis {i}: metric {} s, telemetry {} s",
            axes[i],
            counted[i]
        );
    }
}

#[test]
fn unsaturated_the_ideal_truth_applies_the_command() {
    let cfg = hard_flip(false);
    let run = simulate(&cfg).unwrap();
    let tel = &run.telemetry;
    for k in 0..tel.len() {
        let (cmd, applied) = wrenches(tel, k);
        assert_eq!(cmd, applied, "sample {k}");
    }
    assert_eq!(run.metrics.axis_saturated_s, [0.0; 4]);
    // The same command was out of the rotors' reach: the allocation clipped.
    let motors: f64 = run.metrics.motor_saturated_s.iter().sum();
    assert!(motors > 0.0);
    // And the limits change the flight.
    let limited = simulate(&hard_flip(true)).unwrap();
    assert!(
        limited.metrics.rho_rad > run.metrics.rho_rad,
        "limited ρ {} vs unsaturated {}",
        limited.metrics.rho_rad,
        run.metrics.rho_rad
    );
}

/// Each lag truth held at an infeasible command at rest: its torque
/// converges to the wrench the clipped rotors deliver (the lag's input u),
/// not to the command; unsaturated, to the command. The default lags have
/// b = a at rest (ω_d = 0, no flip axis), so the steady state is u itself.
#[test]
fn the_lag_truths_converge_to_the_clipped_wrench() {
    let v = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    for name in ["lti", "ltv4", "ltv5"] {
        for saturate in [true, false] {
            // (With g = 0 the vehicle's T_max, a thrust-to-weight ratio,
            // would be 0.)
            let cfg = PlantConfig {
                actuator: ActuatorConfig::default_named(name, &v).unwrap(),
                saturate,
                ..Default::default()
            };
            let mut plant = Plant::new(&v, &cfg).unwrap();
            let m = plant.mixer;
            let tmax = m.max_rotor_thrust_n;
            // Mid thrust, three times the roll authority and some yaw.
            let u = ActuatorInput {
                thrust_n: 2.0 * tmax,
                torque_nm: [
                    3.0 * m.axis_authority()[1],
                    0.0,
                    0.2 * m.axis_authority()[3],
                ],
                ..Default::default()
            };
            let (f_del, tau_del) = m.delivered(&m.allocate(u.thrust_n, u.torque_nm));
            assert!((tau_del[0] - u.torque_nm[0]).abs() > 0.5 * u.torque_nm[0]);
            let mut s = plant.hover_state([0.0, 0.0, 100.0]);
            // 40 time constants of the slowest default lag.
            let steps = (40.0 * v.motor_time_constant_s / 0.3 / plant.dt) as usize;
            for _ in 0..steps {
                plant.step(&mut s, &u);
                // Keep the body at rest: the lag's rates then stay at θ1, θ4.
                s.0[10..13].copy_from_slice(&[0.0; 3]);
            }
            let a = plant.applied(&s, &u);
            let (f_want, tau_want) = if saturate {
                (f_del, tau_del)
            } else {
                (u.thrust_n, u.torque_nm)
            };
            assert!((a.thrust_n - f_want).abs() < 1e-12, "{name} {saturate}");
            for i in 0..3 {
                assert!(
                    (a.torque_nm[i] - tau_want[i]).abs() < 1e-6 * m.axis_authority()[1],
                    "{name} saturate {saturate} axis {i}: {} vs {}",
                    a.torque_nm[i],
                    tau_want[i]
                );
            }
        }
    }
}

#[test]
fn the_rotor_truth_refuses_to_fly_unsaturated() {
    let v = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    let cfg = PlantConfig {
        actuator: ActuatorConfig::Rotor,
        saturate: false,
        ..Default::default()
    };
    let e = Plant::new(&v, &cfg).unwrap_err();
    assert_eq!(e.field, "saturate");
    assert!(e.allowed.contains("rotor"), "{e}");
    let text = include_str!("../../../assets/presets/triple-flip.json");
    let mut run = RunConfig::from_json(text).unwrap();
    run.plant.saturate = false;
    let e = simulate(&run).unwrap_err();
    assert_eq!(e.field, "plant.saturate", "{e}");
    // The same flag is accepted by every other truth.
    for name in ["ideal", "lti", "ltv4", "ltv5"] {
        let cfg = PlantConfig {
            actuator: ActuatorConfig::default_named(name, &v).unwrap(),
            saturate: false,
            ..Default::default()
        };
        Plant::new(&v, &cfg).unwrap();
    }
}

#[test]
fn saturate_is_on_unless_a_configuration_turns_it_off() {
    let text = include_str!("../../../assets/presets/triple-flip.json");
    assert!(!text.contains("saturate"));
    assert!(RunConfig::from_json(text).unwrap().plant.saturate);
    let with = |v: &str| {
        text.replacen(
            "\"plant\": {",
            &format!("\"plant\": {{\"saturate\": {v},"),
            1,
        )
    };
    assert!(!RunConfig::from_json(&with("false")).unwrap().plant.saturate);
    assert!(RunConfig::from_json(&with("true")).unwrap().plant.saturate);
    let e = RunConfig::from_json(&with("\"no\"")).unwrap_err();
    assert!(e.allowed.contains("boolean"), "{e}");
    // The catalogue describes it as a flag with its doc.
    let s = PlantConfig::setting("saturate").unwrap();
    assert_eq!(s.kind, SettingKind::Flag);
    assert!(s.doc.contains("T_max"), "{}", s.doc);
}

/// A hover with a small, slow turn (0.04 rad at up to 1 rad/s, no climb; the
/// 20 ms turn of 0.01 rad asks the LTI lag for more than the rotors give
/// at the tuned linear gains), well inside the rotors' reach on every truth: no axis (and no motor) ever
/// saturates, and the applied wrench of the ideal truth is the command at
/// every sample. The Crazyflie 2.0 hovers at ~60 % of its thrust; the
/// Crazyflie 1.0 (thrust-to-weight ≈ 1.1) would saturate recovering the
/// altitude any maneuver loses.
#[test]
fn a_hover_never_saturates_on_any_truth() {
    for name in TRUTHS {
        let text = include_str!("../../../assets/presets/flip1-b1.json");
        let mut cfg = RunConfig::from_json(&text.replace("crazyflie1", "crazyflie2")).unwrap();
        let v = cfg.vehicle.resolve().unwrap();
        cfg.plant.actuator = ActuatorConfig::default_named(name, &v).unwrap();
        cfg.sensors.mode = SensorMode::Ideal;
        cfg.flight.hover_s = 1.0;
        cfg.flight.climb_s = 0.0;
        cfg.flight.dr1_s = 0.05;
        cfg.flight.settle_s = 1.0;
        for s in &mut cfg.maneuver.segments {
            s.omega_max_rad_s = 1.0;
            s.theta_g_rad = [0.02, 0.0, 0.02];
        }
        let run = simulate(&cfg).unwrap();
        assert_eq!(run.exit, ExitStatus::Completed, "{name}");
        assert_eq!(run.metrics.axis_saturated_s, [0.0; 4], "{name}");
        assert_eq!(run.metrics.motor_saturated_s, [0.0; 4], "{name}");
        if name == "ideal" {
            let tel = &run.telemetry;
            for k in 0..tel.len() {
                let (cmd, applied) = wrenches(tel, k);
                for i in 0..4 {
                    assert!((cmd[i] - applied[i]).abs() <= 1e-12 * cmd[i].abs().max(1e-3));
                }
            }
        }
    }
}
