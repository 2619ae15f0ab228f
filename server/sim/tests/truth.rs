//! Model error (the `truth` section): each effect against an analytic fact,
//! and the run configuration's handling of it.

use aerobat_sim::actuator::{ActuatorConfig, ActuatorInput};
use aerobat_sim::math::{Vec3, cross, dot, mat_vec, norm, sub};
use aerobat_sim::plant::{Plant, PlantConfig, PlantState, TruthConfig};
use aerobat_sim::vehicle::{Vehicle, YAW_SIGN, builtin};
use aerobat_sim::{RunConfig, simulate};

fn cf2() -> Vehicle {
    builtin("crazyflie2").expect("shipped")
}

fn plant(act: ActuatorConfig, truth: &TruthConfig) -> Plant {
    let cfg = PlantConfig {
        actuator: act,
        ..Default::default()
    };
    Plant::with_truth(&cf2(), &cfg, truth).expect("valid truth")
}

/// Förster 2015's products of inertia of the Crazyflie 2.0.
const FORSTER_PRODUCTS: Vec3 = [0.830806e-6, 0.718277e-6, 1.800197e-6];

#[test]
fn products_of_inertia_torque_free_motion_conserves_momentum_and_energy() {
    let truth = TruthConfig {
        inertia_products_kg_m2: FORSTER_PRODUCTS,
        inertia_scale: [1.05, 0.95, 1.1],
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Ideal, &truth);
    p.body.gravity = 0.0;
    let j = truth.inertia(&cf2()).expect("positive definite");
    let mut s = p.hover_state([0.0; 3]);
    s.0[10..13].copy_from_slice(&[3.0, 20.0, -7.0]);
    let energy =
        |s: &PlantState| 0.5 * dot(s.omega_body_rad_s(), mat_vec(&j, s.omega_body_rad_s()));
    let momentum = |s: &PlantState| {
        s.q_world_from_body()
            .rotate(mat_vec(&j, s.omega_body_rad_s()))
    };
    let (e0, h0) = (energy(&s), momentum(&s));
    let w0 = s.omega_body_rad_s();
    let u = ActuatorInput::default();
    for _ in 0..20_000 {
        p.step(&mut s, &u);
    }
    let (e1, h1) = (energy(&s), momentum(&s));
    assert!((e1 - e0).abs() < 1e-9 * e0, "energy {e0} -> {e1}");
    assert!(
        norm(sub(h1, h0)) < 1e-9 * norm(h0),
        "momentum {h0:?} -> {h1:?}"
    );
    // The products matter: the body rate differs from the principal-axis body's.
    let mut q = plant(ActuatorConfig::Ideal, &TruthConfig::default());
    q.body.gravity = 0.0;
    let mut r = q.hover_state([0.0; 3]);
    r.0[10..13].copy_from_slice(&w0);
    for _ in 0..20_000 {
        q.step(&mut r, &u);
    }
    assert!(norm(sub(r.omega_body_rad_s(), s.omega_body_rad_s())) > 0.1);
}

#[test]
fn com_offset_hover_trim_needs_the_moment_of_the_offset() {
    let c = [0.004, -0.003, 0.0];
    let truth = TruthConfig {
        com_offset_m: c,
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Ideal, &truth);
    let f = p.body.mass_kg * p.body.gravity;
    // Untrimmed: ω̇ = J⁻¹ (−c × f b3) at once.
    let s0 = p.hover_state([0.0, 0.0, 5.0]);
    let untrimmed = ActuatorInput {
        thrust_n: f,
        ..Default::default()
    };
    let mut s = s0;
    let n = 20;
    for _ in 0..n {
        p.step(&mut s, &untrimmed);
    }
    let t = n as f64 * p.dt;
    let moment = cross(c, [0.0, 0.0, f]);
    let j = p.body.inertia;
    for i in 0..2 {
        let expected = -moment[i] / j[i] * t;
        let got = s.omega_body_rad_s()[i];
        assert!(
            (got - expected).abs() < 1e-3 * expected.abs(),
            "axis {i}: {got} vs {expected}"
        );
    }
    // Trimmed with τ = c × f b3 the body stays level.
    let trimmed = ActuatorInput {
        thrust_n: f,
        torque_nm: moment,
        ..Default::default()
    };
    let mut s = s0;
    for _ in 0..2000 {
        p.step(&mut s, &trimmed);
    }
    assert!(
        norm(s.omega_body_rad_s()) < 1e-12,
        "{:?}",
        s.omega_body_rad_s()
    );
    assert!((s.pos_world_m()[2] - 5.0).abs() < 1e-9);
}

#[test]
fn rotor_gyroscopic_torque_is_minus_omega_cross_rotor_momentum() {
    let v = cf2();
    let on = TruthConfig {
        rotor_gyroscopic: true,
        ..Default::default()
    };
    let mut with = plant(ActuatorConfig::Rotor, &on);
    let mut without = plant(ActuatorConfig::Rotor, &TruthConfig::default());
    let mut s = with.hover_state([0.0, 0.0, 5.0]);
    let _ = without.hover_state([0.0, 0.0, 5.0]);
    let omega_body = [4.0, -9.0, 2.0];
    s.0[10..13].copy_from_slice(&omega_body);
    let u = ActuatorInput {
        rotor_speed_cmd_rad_s: s.rotor_speed_rad_s(),
        ..Default::default()
    };
    // One rotor at a time: its own spin direction sets the sign.
    for k in 0..4 {
        let mut x = s;
        for i in 0..4 {
            x.0[13 + i] = if i == k { 2000.0 } else { 0.0 };
        }
        let d = sub(
            with.applied(&x, &u).torque_nm,
            without.applied(&x, &u).torque_nm,
        );
        // Rotors with drag reaction +b3 spin clockwise seen from above: h = −J_r Ω b3.
        let h = [0.0, 0.0, -YAW_SIGN[k] * v.rotor_inertia_kg_m2 * 2000.0];
        let expected = cross(h, omega_body); // −ω × h
        for a in 0..3 {
            assert!(
                (d[a] - expected[a]).abs() < 1e-15 + 1e-9 * norm(expected),
                "rotor {k} axis {a}: {d:?} vs {expected:?}"
            );
        }
        assert!(norm(expected) > 0.0);
    }
}

#[test]
fn body_drag_decelerates_as_the_closed_form() {
    let truth = TruthConfig {
        body_drag_area_m2: 0.01,
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Ideal, &truth);
    p.body.gravity = 0.0;
    let mut s = p.hover_state([0.0; 3]);
    let v0 = 6.0;
    s.0[3] = v0;
    let u = ActuatorInput::default();
    let n = 4000;
    for _ in 0..n {
        p.step(&mut s, &u);
    }
    let t = n as f64 * p.dt;
    // m v̇ = −k v², k = ½ ρ C_D A: v(t) = v0 / (1 + k v0 t / m), x(t) = (m/k) ln(1 + k v0 t / m).
    let k = 0.5 * 1.225 * 0.01;
    let m = p.body.mass_kg;
    let v = v0 / (1.0 + k * v0 * t / m);
    let x = m / k * (1.0 + k * v0 * t / m).ln();
    assert!(
        (s.vel_world_m_s()[0] - v).abs() < 1e-9 * v,
        "{} vs {v}",
        s.vel_world_m_s()[0]
    );
    assert!((s.pos_world_m()[0] - x).abs() < 1e-9 * x);
    assert!(v < 0.5 * v0, "the test must see real deceleration");
}

#[test]
fn h_force_opposes_the_edgewise_velocity() {
    let k_h = 9.1785e-7;
    let truth = TruthConfig {
        rotor_drag_kg_per_rad: k_h,
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Rotor, &truth);
    let mut s = p.hover_state([0.0, 0.0, 5.0]);
    let vel = [2.0, -1.0, 0.0];
    s.0[3..6].copy_from_slice(&vel);
    let u = ActuatorInput {
        rotor_speed_cmd_rad_s: s.rotor_speed_rad_s(),
        ..Default::default()
    };
    // The edgewise velocities are sampled with the loads (every second step).
    p.step(&mut s, &u);
    p.step(&mut s, &u);
    let rotors = p.rotors().expect("rotor truth");
    let f = rotors.in_plane_force_n(&s.0, &u);
    let vb = s.q_world_from_body().rotate_inv(s.vel_world_m_s());
    let sum_omega: f64 = s.rotor_speed_rad_s().iter().sum();
    let expected = [-k_h * sum_omega * vb[0], -k_h * sum_omega * vb[1]];
    for i in 0..2 {
        assert!(
            (f[i] - expected[i]).abs() < 1e-6 * norm([expected[0], expected[1], 0.0]),
            "{f:?} vs {expected:?}"
        );
    }
    assert!(f[0] * vb[0] + f[1] * vb[1] < 0.0);
    // And it decelerates the body against a drag-free truth.
    let mut free = plant(ActuatorConfig::Rotor, &TruthConfig::default());
    let mut r = free.hover_state([0.0, 0.0, 5.0]);
    r.0[3..6].copy_from_slice(&vel);
    let mut s = p.hover_state([0.0, 0.0, 5.0]);
    s.0[3..6].copy_from_slice(&vel);
    for _ in 0..200 {
        p.step(&mut s, &u);
        free.step(&mut r, &u);
    }
    assert!(s.vel_world_m_s()[0] < r.vel_world_m_s()[0] - 1e-3);
}

/// Holds the body at rest at hover (position, attitude, velocity, rate) so
/// that only the rotors evolve.
fn pin_body(s: &mut PlantState) {
    s.0[0..3].copy_from_slice(&[0.0, 0.0, 5.0]);
    s.0[3..6].copy_from_slice(&[0.0; 3]);
    s.0[6..10].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
    s.0[10..13].copy_from_slice(&[0.0; 3]);
}

#[test]
fn battery_sag_lowers_the_max_thrust_as_modelled() {
    let v = cf2();
    let g = PlantConfig::default().gravity_m_s2;
    let t_max = v.max_thrust_n(g);
    let steady_thrust = |sag: f64| {
        let truth = TruthConfig {
            battery_sag_fraction: sag,
            ..Default::default()
        };
        let mut p = plant(ActuatorConfig::Rotor, &truth);
        let mut s = p.hover_state([0.0, 0.0, 5.0]);
        let w_max = p.rotors().expect("rotor").max_speed_rad_s();
        let u = ActuatorInput {
            rotor_speed_cmd_rad_s: [w_max; 4],
            ..Default::default()
        };
        for _ in 0..4000 {
            p.step(&mut s, &u);
            pin_body(&mut s);
        }
        p.applied(&s, &u).thrust_n
    };
    // (The body climbs for one step between pins: the climb inflow takes
    // a few 1e-4 of the thrust, the same fraction with and without sag.)
    let full = steady_thrust(0.0);
    assert!((full - t_max).abs() < 1e-3 * t_max, "{full} vs {t_max}");
    let w = v.weight_n(g) / t_max;
    for sag in [0.1_f64, 0.25] {
        // Ω = r Ω_max with r = 1 − s (T − W)/(T_max − W) and T = T_max r²:
        // a r² + r − (1 + a w) = 0, a = s/(1 − w), w = W/T_max.
        let a = sag / (1.0 - w);
        let r = (-1.0 + (1.0 + 4.0 * a * (1.0 + a * w)).sqrt()) / (2.0 * a);
        let got = steady_thrust(sag) / full;
        assert!((got - r * r).abs() < 2e-4, "sag {sag}: {got} vs {}", r * r);
    }
}

#[test]
fn kf_spread_changes_the_allocation_outcome() {
    let scale = [1.2, 0.9, 1.0, 1.05];
    let truth = TruthConfig {
        thrust_coefficient_scale: scale,
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Rotor, &truth);
    let mut s = p.hover_state([0.0, 0.0, 5.0]);
    let (f, tau) = (0.3, [2e-4, -1e-4, 3e-5]);
    let alloc = p.mixer.allocate(f, tau);
    let rotors = p.rotors().expect("rotor");
    let cmd = rotors.speed_commands(alloc.thrust_n);
    s.0[13..17].copy_from_slice(&cmd);
    let u = ActuatorInput {
        rotor_speed_cmd_rad_s: cmd,
        ..Default::default()
    };
    let got = p.applied(&s, &u);
    // The nominal allocator's thrusts, scaled rotor by rotor in the truth.
    let realised: [f64; 4] = std::array::from_fn(|i| scale[i] * alloc.thrust_n[i]);
    let (f_real, tau_real) = p.mixer.wrench(realised);
    assert!((got.thrust_n - f_real).abs() < 1e-9 * f_real);
    for a in 0..2 {
        assert!(
            (got.torque_nm[a] - tau_real[a]).abs() < 1e-9 * norm(tau_real),
            "{a}"
        );
        assert!(
            (got.torque_nm[a] - tau[a]).abs() > 1e-5,
            "the spread must show"
        );
    }
}

#[test]
fn motor_time_constant_spread_slows_that_motor() {
    let v = cf2();
    let truth = TruthConfig {
        motor_time_constant_scale: [1.25, 1.0, 0.8, 1.0],
        ..Default::default()
    };
    let mut p = plant(ActuatorConfig::Rotor, &truth);
    let mut s = p.hover_state([0.0, 0.0, 5.0]);
    let w0 = s.rotor_speed_rad_s();
    let dw = 2.0;
    let u = ActuatorInput {
        rotor_speed_cmd_rad_s: w0.map(|w| w + dw),
        ..Default::default()
    };
    let h = p.dt;
    p.step(&mut s, &u);
    pin_body(&mut s);
    for (i, expected) in [1.25, 1.0, 0.8, 1.0].iter().enumerate() {
        // Linear response: the gap closes as e^(−h/T_m,i).
        let gap = (w0[i] + dw - s.rotor_speed_rad_s()[i]) / dw;
        let tm = -h / gap.ln();
        let want = expected * v.motor_time_constant_s;
        assert!((tm - want).abs() < 0.02 * want, "motor {i}: {tm} vs {want}");
    }
}

fn triple_flip() -> RunConfig {
    RunConfig::from_json(include_str!("../../../assets/presets/triple-flip.json")).expect("preset")
}

#[test]
fn run_configuration_names_bad_truth_fields() {
    let mut cfg = triple_flip();
    cfg.truth.thrust_coefficient_scale[2] = 1.7;
    let e = cfg.resolve().unwrap_err();
    assert_eq!(e.field, "truth.thrust_coefficient_scale[2]");
    let mut cfg = triple_flip();
    cfg.truth.motor_time_constant_scale[0] = 3.0;
    let e = cfg.resolve().unwrap_err();
    assert_eq!(e.field, "truth.motor_time_constant_scale[0]");
    let mut cfg = triple_flip();
    cfg.truth.inertia_products_kg_m2 = [0.0, 0.0, 5e-5];
    assert_eq!(
        cfg.resolve().unwrap_err().field,
        "truth.inertia_products_kg_m2"
    );
    let text = r#"{"vehicle": "crazyflie2", "maneuver": {"name": "m", "segments": [{"axis": [1,0,0], "theta_g_rad": [2, 2.28, 2], "omega_max_rad_s": 20}]}, "truth": {"mass_scale": 1.1, "bogus": 1}}"#;
    assert!(
        RunConfig::from_json(text)
            .unwrap_err()
            .field
            .contains("bogus")
    );
}

#[test]
fn a_run_lists_its_truth_and_the_default_truth_is_the_nominal_run() {
    let base = triple_flip();
    let nominal = simulate(&base).expect("runs");
    assert!(nominal.truth.is_empty());
    let text = serde_json::to_string(&base).expect("serialises");
    assert!(
        !text.contains("\"truth\""),
        "a nominal truth is not written"
    );
    let mut cfg = base.clone();
    cfg.truth = TruthConfig {
        inertia_scale: [1.1, 1.1, 1.05],
        inertia_products_kg_m2: FORSTER_PRODUCTS,
        mass_scale: 1.05,
        com_offset_m: [0.001, -0.001, 0.0],
        thrust_coefficient_scale: [1.05, 0.95, 1.02, 0.98],
        motor_time_constant_scale: [1.1, 0.9, 1.0, 1.05],
        battery_sag_fraction: 0.1,
        rotor_drag_kg_per_rad: 9.1785e-7,
        edgewise_inflow: true,
        rotor_gyroscopic: true,
        body_drag_area_m2: 0.0015,
    };
    let run = simulate(&cfg).expect("runs");
    assert_eq!(run.truth.len(), 11);
    assert!(run.truth.iter().all(|d| d.applied));
    assert_ne!(run.metrics.rho_rad, nominal.metrics.rho_rad);
    // Rotor-only settings on a truth without rotors are reported as ignored.
    cfg.plant.actuator = ActuatorConfig::Ideal;
    let run = simulate(&cfg).expect("runs");
    assert_eq!(run.truth.iter().filter(|d| !d.applied).count(), 6);
    assert!(
        run.warnings
            .iter()
            .any(|w| w.contains("truth.rotor_gyroscopic"))
    );
}

#[test]
fn monte_carlo_is_reproducible_and_flies_the_drawn_truths() {
    use aerobat_sim::analysis::monte_carlo;
    use aerobat_sim::control::ControllerConfig;
    use aerobat_sim::plant::builtin_uncertainty;
    let mut cfg = RunConfig::from_json(include_str!("../../../assets/presets/flip1-b1.json"))
        .expect("preset");
    cfg.flight.settle_s = 0.3;
    let v = cf2();
    let ctrls: Vec<_> = ["linear", "lyapunov"]
        .iter()
        .map(|k| ControllerConfig::default_named(k, &v).expect("kind"))
        .collect();
    let set = builtin_uncertainty("crazyflie-typical").expect("shipped");
    let a = monte_carlo(&cfg, &ctrls, &set, 4, 11).expect("runs");
    let b = monte_carlo(&cfg, &ctrls, &set, 4, 11).expect("runs");
    assert_eq!(a, b, "same seed, same table");
    assert_eq!(a.truths.len(), 4);
    assert!(a.truths.windows(2).all(|w| w[0] != w[1]));
    // Draw k is flown as a plain run with that truth and sensor seed 11 + k.
    let mut one = cfg.clone();
    one.truth = a.truths[2].clone();
    one.seed = 13;
    one.controller = Some(ctrls[1].clone());
    let run = simulate(&one).expect("runs");
    let want = (!run.metrics.crashed).then_some(run.metrics.rho_rad);
    assert_eq!(a.results[1].rho_samples_rad[2], want);
    for r in &a.results {
        assert_eq!(r.flights, 4);
        assert_eq!(
            r.crashes as usize,
            r.rho_samples_rad.iter().filter(|x| x.is_none()).count()
        );
    }
    let c = monte_carlo(&cfg, &ctrls, &set, 4, 12).expect("runs");
    assert_ne!(a.truths, c.truths);
    assert_eq!(
        monte_carlo(&cfg, &ctrls, &set, 0, 11).unwrap_err().field,
        "randomize"
    );
}
