//! System tests of whole flights: every shipped preset, every plant, the
//! seed's qualitative findings, determinism and crash detection.

#![allow(clippy::unwrap_used)] // test helpers outside #[test] fns may unwrap too

use aerobat_sim::ActuatorConfig;
use aerobat_sim::sensing::SensorMode;
use aerobat_sim::{ExitStatus, RunConfig, simulate};

fn presets() -> Vec<(String, RunConfig)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/presets");
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|x| x.to_str()) == Some("json") {
            let cfg = RunConfig::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap();
            out.push((p.file_stem().unwrap().to_string_lossy().into_owned(), cfg));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(
        out.len() >= 9,
        "the six Chapter 2.3 flips, the triple flip, the cobra and the mixed flip"
    );
    out
}

fn preset(name: &str) -> RunConfig {
    presets().into_iter().find(|(n, _)| n == name).unwrap().1
}

fn nominal(mut cfg: RunConfig) -> RunConfig {
    cfg.plant.actuator = ActuatorConfig::Ideal;
    cfg.sensors.mode = SensorMode::Ideal;
    cfg
}

/// Bound stated in docs/simulator.md: with ideal actuators, ideal sensors and
/// the nominal model the linear controller keeps ρ ≤ 0.03 rad, Θ ≤ 0.5° and
/// |e_ω| ≤ 0.15 rad/s on every shipped maneuver, and lands nothing.
#[test]
fn every_shipped_maneuver_is_tracked_on_the_nominal_model() {
    for (name, cfg) in presets() {
        let run = simulate(&nominal(cfg)).unwrap();
        let m = &run.metrics;
        assert_eq!(run.exit, ExitStatus::Completed, "{name}");
        assert!(!m.crashed, "{name}");
        assert!(m.rho_rad <= 0.03, "{name}: ρ = {}", m.rho_rad);
        assert!(
            m.theta_max_rad.to_degrees() <= 0.5,
            "{name}: Θ = {}°",
            m.theta_max_rad.to_degrees()
        );
        assert!(
            m.e_omega_max_rad_s <= 0.15,
            "{name}: max |e| = {}",
            m.e_omega_max_rad_s
        );
        // The maneuver ends upright: thrust axis within 5° of vertical at the end of DR-1.
        let dr1_end = run
            .phases
            .iter()
            .find(|p| p.phase == aerobat_sim::Phase::Dr1)
            .unwrap()
            .end_s;
        let k = run
            .telemetry
            .t_s
            .iter()
            .position(|t| *t >= dr1_end)
            .unwrap();
        let q: Vec<f64> = (0..4)
            .map(|i| run.telemetry.q_world_from_body[i][k])
            .collect();
        let b3z = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
        assert!(b3z > 5f64.to_radians().cos(), "{name}: b3·n3 = {b3z}");
    }
}

#[test]
fn flip_angle_accumulates_the_commanded_rotation() {
    let run = simulate(&nominal(preset("triple-flip"))).unwrap();
    let tel = &run.telemetry;
    let maneuver_end = run
        .phases
        .iter()
        .find(|p| p.phase == aerobat_sim::Phase::Maneuver)
        .unwrap()
        .end_s;
    let k = tel.t_s.iter().position(|t| *t >= maneuver_end).unwrap();
    let total = 6.0 * std::f64::consts::PI;
    assert!(
        (tel.flip_angle_rad[k] - total).abs() < 0.02,
        "{} vs {total}",
        tel.flip_angle_rad[k]
    );
}

/// The seed's observation (Chapter 4.1.3): on the rotor-level plant the
/// time-varying actuator dynamics make the error grow.
#[test]
fn rotor_level_plant_makes_the_error_grow() {
    for name in ["triple-flip", "cobra", "mixed-flip", "flip2-b1"] {
        let ideal = simulate(&nominal(preset(name))).unwrap().metrics.rho_rad;
        let mut cfg = preset(name);
        cfg.plant.actuator = ActuatorConfig::Rotor;
        cfg.sensors.mode = SensorMode::Ideal;
        let rotor = simulate(&cfg).unwrap().metrics.rho_rad;
        assert!(
            rotor > 5.0 * ideal,
            "{name}: rotor {rotor} vs ideal {ideal}"
        );
        // The lag models sit in between.
        let v = cfg.vehicle.resolve().unwrap();
        cfg.plant.actuator = ActuatorConfig::default_named("lti", &v).unwrap();
        let lti = simulate(&cfg).unwrap().metrics.rho_rad;
        assert!(lti > ideal, "{name}: lti {lti} vs ideal {ideal}");
    }
}

#[test]
fn too_short_a_climb_crashes_and_the_crash_is_recorded() {
    let mut cfg = preset("triple-flip");
    cfg.flight.climb_s = 0.0;
    cfg.flight.start_altitude_m = 1.0;
    let run = simulate(&cfg).unwrap();
    assert_eq!(run.exit, ExitStatus::Crashed);
    let c = run.crash.expect("crash recorded");
    assert!(c.pos_world_m[2] <= 0.0 && c.vertical_speed_m_s < -1.0);
    assert!(c.t_s > 0.2 && c.t_s < 4.0, "{}", c.t_s);
    assert!(run.metrics.crashed);
    // The feasibility check saw it coming.
    assert!(
        run.warnings.iter().any(|w| w.contains("altitude")),
        "{:?}",
        run.warnings
    );
    // With the preset's climb and altitude it does not crash.
    let ok = simulate(&preset("triple-flip")).unwrap();
    assert_eq!(ok.exit, ExitStatus::Completed);
}

#[test]
fn same_seed_gives_bit_identical_runs() {
    let cfg = preset("triple-flip");
    let a = serde_json::to_string(&simulate(&cfg).unwrap()).unwrap();
    let b = serde_json::to_string(&simulate(&cfg).unwrap()).unwrap();
    assert_eq!(a, b);
    let mut other = cfg.clone();
    other.seed = 2;
    let c = serde_json::to_string(&simulate(&other).unwrap()).unwrap();
    assert_ne!(a, c, "the seed must matter with real sensors");
}

/// The seed flies 13 triple flips in a row with the linear controller.
#[test]
fn thirteen_consecutive_triple_flips_on_the_rotor_plant() {
    let mut cfg = preset("triple-flip");
    cfg.flight.consecutive = 13;
    let run = simulate(&cfg).unwrap();
    assert_eq!(run.exit, ExitStatus::Completed, "{:?}", run.crash);
    assert_eq!(run.metrics.maneuvers.len(), 13);
    let first = run.metrics.maneuvers[0].rho_rad;
    for m in &run.metrics.maneuvers {
        assert!(
            (m.rho_rad - first).abs() < 0.5 * first,
            "maneuver {} ρ {} vs {first}",
            m.index,
            m.rho_rad
        );
    }
    // Phase spans tile the run without gaps.
    for w in run.phases.windows(2) {
        assert!((w[0].end_s - w[1].start_s).abs() < 1e-12);
    }
}

#[test]
fn discrete_and_continuous_pfm_agree() {
    let run = simulate(&preset("triple-flip")).unwrap();
    let m = &run.metrics;
    assert!(
        (m.rho_rad - m.rho_discrete_rad).abs() < 0.05 * m.rho_rad,
        "{} vs {}",
        m.rho_rad,
        m.rho_discrete_rad
    );
    // Cauchy–Schwarz: ρ ≤ √T · RMS ρ over the window.
    let w = &m.maneuvers[0];
    assert!(m.rho_rad <= (w.tf_s - w.t0_s).sqrt() * m.rho_rms + 1e-9);
}

/// ρ (2.75) and RMS ρ (4.49) of each maneuver, recomputed from the
/// telemetry at the physics rate by the trapezoid rule over the window's
/// phase spans: the maneuver by default (t0, tf of (2.75)), the maneuver
/// and DR-1 with `rho_window: "maneuver_dr1"`; per maneuver of a series.
#[test]
fn rho_integrates_over_the_chosen_window() {
    use aerobat_sim::{Phase, RhoWindow};
    let mut cfg = preset("triple-flip");
    assert_eq!(cfg.metrics.rho_window, RhoWindow::Maneuver);
    cfg.flight.consecutive = 2;
    cfg.flight.settle_s = 1.5;
    cfg.sim.telemetry_rate_hz = 1.0 / cfg.plant.physics_dt_s;
    let mut rhos = Vec::new();
    for window in [RhoWindow::Maneuver, RhoWindow::ManeuverDr1] {
        cfg.metrics.rho_window = window;
        let run = simulate(&cfg).unwrap();
        assert_eq!(run.exit, ExitStatus::Completed);
        assert_eq!(run.metrics.rho_window, window);
        let tel = &run.telemetry;
        let last = if window == RhoWindow::Maneuver {
            Phase::Maneuver
        } else {
            Phase::Dr1
        };
        for m in &run.metrics.maneuvers {
            let span = |p: Phase| {
                run.phases
                    .iter()
                    .find(|s| s.phase == p && s.maneuver_index == m.index)
                    .unwrap()
            };
            let (t0, tf) = (span(Phase::Maneuver).start_s, span(last).end_s);
            assert!((m.t0_s - t0).abs() < 1e-12 && (m.tf_s - tf).abs() < 1e-12);
            let (mut rho, mut sq) = (0.0, 0.0);
            for k in 1..tel.len() {
                if tel.t_s[k] > t0 + 1e-12 && tel.t_s[k] < tf + 1e-12 {
                    let (a, b) = (tel.e_omega_norm_rad_s[k - 1], tel.e_omega_norm_rad_s[k]);
                    let dt = tel.t_s[k] - tel.t_s[k - 1];
                    rho += 0.5 * (a + b) * dt;
                    sq += 0.5 * (a * a + b * b) * dt;
                }
            }
            assert!(
                (m.rho_rad - rho).abs() < 1e-9 * rho,
                "{window:?} #{}: {} vs {rho}",
                m.index,
                m.rho_rad
            );
            assert!((m.rho_rms - sq.sqrt()).abs() < 1e-9 * sq.sqrt());
        }
        rhos.push(run.metrics.rho_rad);
    }
    // DR-1 adds a positive part (the error does not vanish at the maneuver's end).
    assert!(rhos[0] < rhos[1], "{rhos:?}");
}

#[test]
fn telemetry_is_rectangular_and_csv_names_carry_units() {
    let run = simulate(&preset("cobra")).unwrap();
    let tel = &run.telemetry;
    let n = tel.len();
    assert!(n > 100);
    let mut row = Vec::new();
    for k in [0, n / 2, n - 1] {
        tel.row(k, &mut row);
        assert_eq!(row.len(), aerobat_sim::Telemetry::columns().len());
        assert!(row.iter().all(|x| x.is_finite()));
    }
    let mut csv = Vec::new();
    tel.write_csv(&mut csv).unwrap();
    let text = String::from_utf8(csv).unwrap();
    let comments: Vec<&str> = text.lines().take_while(|l| l.starts_with('#')).collect();
    assert_eq!(comments.len(), 2);
    assert!(
        comments[1].contains("zero-order hold")
            && comments[1].contains("[t_s, t_s + one physics step)")
    );
    let header = text.lines().nth(2).unwrap();
    assert!(header.starts_with("t_s,pos_n1_m"));
    assert!(header.contains("omega_b1_rad_s") && header.contains("tau_applied_b1_nm"));
    assert_eq!(text.lines().count(), n + 3);
    assert_eq!(run.kind, "simulation");
    assert_eq!(run.metrics.kind, "simulation");
}

#[test]
fn every_plant_model_flies_the_triple_flip() {
    let base = preset("triple-flip");
    let v = base.vehicle.resolve().unwrap();
    for name in ["ideal", "lti", "ltv4", "ltv5", "rotor"] {
        let mut cfg = base.clone();
        cfg.plant.actuator = ActuatorConfig::default_named(name, &v).unwrap();
        let run = simulate(&cfg).unwrap();
        assert_eq!(run.exit, ExitStatus::Completed, "{name}: {:?}", run.crash);
        assert!(
            run.metrics.maneuvers[0].settle_time_s.is_some(),
            "{name} settles back to hover"
        );
    }
}

#[test]
fn bad_configurations_name_the_field() {
    let mut cfg = preset("triple-flip");
    cfg.sim.control_rate_hz = 300.0;
    assert_eq!(cfg.resolve().unwrap_err().field, "sim.control_rate_hz");
    let mut cfg = preset("triple-flip");
    cfg.flight.consecutive = 0;
    assert_eq!(cfg.resolve().unwrap_err().field, "flight.consecutive");
    let mut cfg = preset("triple-flip");
    cfg.maneuver.segments[0].theta_g_rad[0] = f64::NAN;
    assert_eq!(
        cfg.resolve().unwrap_err().field,
        "maneuver.segments[0].theta_g_rad[0]"
    );
    let mut cfg = preset("triple-flip");
    cfg.plant.physics_dt_s = 1.0;
    assert_eq!(cfg.resolve().unwrap_err().field, "plant.physics_dt_s");
    let mut cfg = preset("triple-flip");
    cfg.flight.settle_s = 60.0;
    cfg.flight.consecutive = 100;
    let e = cfg.resolve().unwrap_err();
    assert!(e.allowed.contains("600"), "{e}");
    let e = RunConfig::from_json(
        r#"{"vehicle": "crazyflie2", "maneuver": {"name": "x", "segments": []}, "bogus": 1}"#,
    )
    .unwrap_err();
    assert!(e.field.contains("bogus"), "{e}");
}

/// The bake-off flies every controller on the same seeds; on the rotor
/// plant backstepping beats the linear controller on the mixed flip (the
/// case where it gains most in our simulations), and nothing crashes on a
/// single triple flip except what the table reports.
#[test]
fn bakeoff_runs_every_controller_on_the_same_seeds() {
    let v = aerobat_sim::vehicle::builtin("crazyflie2").unwrap();
    let ctrls = aerobat_sim::control::ControllerConfig::defaults_for(&v);
    let table = aerobat_sim::analysis::bake_off(&preset("mixed-flip"), &ctrls, 3, 1).unwrap();
    assert_eq!(table.kind, "simulation");
    assert_eq!(table.seeds, vec![1, 2, 3]);
    assert_eq!(table.results.len(), ctrls.len());
    let lin = &table.results[0];
    let bs = table
        .results
        .iter()
        .find(|r| r.controller == "backstepping")
        .unwrap();
    assert_eq!(lin.crashes, 0);
    assert!(
        bs.rho_rad.mean < lin.rho_rad.mean,
        "backstepping {} vs linear {}",
        bs.rho_rad.mean,
        lin.rho_rad.mean
    );
    assert!(lin.rho_rad.std > 0.0, "different seeds give different runs");
    assert_eq!(lin.rho_change_pct, 0.0);
}
