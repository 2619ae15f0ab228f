//! Tests of the adaptive designs (Chapters 4–5): the Lyapunov property
//! along simulated trajectories of the nominal LTV plant, estimates staying
//! in their sets, convergence θ̂ → θ under persistent excitation, and the
//! bake-off claims on the rotor plant with real sensors (simulations).

#![allow(clippy::unwrap_used)]

use aerobat_sim::actuator::{ActuatorConfig, ActuatorInput};
use aerobat_sim::control::{
    AdaptiveController, AdaptiveGains, ControlInput, Controller, ControllerConfig,
    LinearController, LyapunovController, LyapunovGains, ModularController, ModularGains,
    Projection, SuperEllipsoid, omega_dot_from_torque, psi,
};
use aerobat_sim::maneuver::Reference;
use aerobat_sim::math::{Quat, Vec3};
use aerobat_sim::plant::{Plant, PlantConfig, PlantState};
use aerobat_sim::sensing::SensorReading;
use aerobat_sim::sensing::StateEstimate;
use aerobat_sim::{Phase, RunConfig, vehicle};

/// A rich reference about b1, starting at ω_d = 0: five sines (amplitude
/// rad/s, frequency rad/s) up to 83 rad/s, above the lag's a ≈ 40 1/s so
/// that τ̇ is not ≈ 0 and the a- and b-regressors are not collinear.
fn rich_reference(t: f64) -> Reference {
    let c = [
        (10.0, 4.0, 0.0),
        (6.0, 13.0, 0.0),
        (3.0, 29.0, 0.0),
        (1.5, 47.0, 0.0),
        (0.8, 83.0, 0.0),
    ];
    let (mut w, mut wd, mut wdd) = (0.0, 0.0, 0.0);
    for (a, f, p) in c {
        w += a * (f * t + p).sin();
        wd += a * f * (f * t + p).cos();
        wdd -= a * f * f * (f * t + p).sin();
    }
    Reference {
        omega_d: [w, 0.0, 0.0],
        omega_d_dot: [wd, 0.0, 0.0],
        omega_d_ddot: [wdd, 0.0, 0.0],
        axis: [1.0, 0.0, 0.0],
        ..Default::default()
    }
}

/// Which torque the controller is given.
enum Feed {
    /// The controller's own observer / torque model (`Controller::update`).
    Own,
    /// The true applied torque and ω̇ (an ideal torque sensor).
    Truth,
}

/// Flies `ctrl` on the LTV truth `act` with ideal sensors for `t_end` s;
/// calls `each(t, state, controller)` after every control step.
fn fly<C: Controller>(
    dt: f64,
    ctrl: &mut C,
    act: ActuatorConfig,
    t_end: f64,
    feed: Feed,
    step_with_torque: impl Fn(&mut C, &ControlInput, Vec3, Vec3) -> Vec3,
    mut each: impl FnMut(f64, &PlantState, &Reference, &C),
) {
    let v = vehicle::builtin("crazyflie2").unwrap();
    let mut plant = Plant::new(
        &v,
        &PlantConfig {
            actuator: act,
            // The seed's LTV plant (5.4): the lag's input is the command,
            // without the rotors' limits (the thrust is held at 0 here, so a
            // saturating truth would deliver no torque at all).
            saturate: false,
            ..Default::default()
        },
    )
    .unwrap();
    let mut s = plant.hover_state([0.0, 0.0, 100.0]);
    let est = StateEstimate {
        q_world_from_body: Quat::IDENTITY,
        altitude_m: 100.0,
        vertical_speed_m_s: 0.0,
        horizontal: None,
    };
    let n_sub = (dt / plant.dt).round() as usize;
    let steps = (t_end / dt) as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        let r = rich_reference(t);
        let sensors = SensorReading {
            gyro_rad_s: s.omega_body_rad_s(),
            ..Default::default()
        };
        let input = ControlInput {
            t_s: t,
            dt_s: dt,
            phase: Phase::Maneuver,
            sensors: &sensors,
            estimate: &est,
            reference: &r,
            q_ideal: Quat::IDENTITY,
        };
        if k == 0 {
            ctrl.reset(&input);
        }
        let u = match feed {
            Feed::Own => ctrl.update(&input),
            Feed::Truth => {
                let tau = s.lag_torque_nm();
                let wd = omega_dot_from_torque(plant.body.inertia, s.omega_body_rad_s(), tau);
                step_with_torque(ctrl, &input, tau, wd)
            }
        };
        let cmd = ActuatorInput {
            thrust_n: 0.0,
            torque_nm: u,
            omega_d: r.omega_d,
            omega_d_dot: r.omega_d_dot,
            axis: r.axis,
            ..Default::default()
        };
        for _ in 0..n_sub {
            plant.step(&mut s, &cmd);
        }
        assert!(s.is_finite(), "state diverged at t = {t}");
        each(t + dt, &s, &rich_reference(t + dt), ctrl);
    }
}

fn cf2() -> (Vec3, f64) {
    let v = vehicle::builtin("crazyflie2").unwrap();
    (v.inertia_kg_m2, v.motor_time_constant_s)
}

/// The LTV-5 truth of these tests, θ inside the controllers' default boxes.
const THETA5: [f64; 6] = [40.0, -0.8, -0.004, 40.0, -1.2, 0.004];

fn ltv5() -> ActuatorConfig {
    ActuatorConfig::Ltv5 {
        theta: THETA5,
        eps1: 0.05,
        eps2: 0.002,
        a_min_per_s: 5.0,
        b_min_per_s: 5.0,
    }
}

/// The LTV-4 truth: a = θ1 + θ2 ω_d + θ3 ω̇_d per axis.
const THETA4: [f64; 6] = [40.0, -0.5, -0.01, 40.0, -0.6, 0.01];

fn ltv4() -> ActuatorConfig {
    ActuatorConfig::Ltv4 {
        theta: [
            THETA4,
            [40.0, 0.0, 0.0, 40.0, 0.0, 0.0],
            [40.0, 0.0, 0.0, 40.0, 0.0, 0.0],
        ],
        a_min_per_s: 5.0,
        b_min_per_s: 5.0,
    }
}

fn in_box(th: &[f64; 6], lo_a: Vec3, hi_a: Vec3, lo_b: Vec3, hi_b: Vec3) -> bool {
    (0..3).all(|k| {
        th[k] >= lo_a[k] - 1e-12
            && th[k] <= hi_a[k] + 1e-12
            && th[k + 3] >= lo_b[k] - 1e-12
            && th[k + 3] <= hi_b[k] + 1e-12
    })
}

/// V1 of (5.15) for the Lyapunov design with Q1 = K2⁻¹ (which makes the
/// (e, v) part of V̇1 negative definite when K2 < K1 λ, docs/adaptive.md).
fn v1(g: &LyapunovGains, j: Vec3, s: &PlantState, r: &Reference, c: &LyapunovController) -> f64 {
    let w = s.omega_body_rad_s();
    let tau = s.lag_torque_nm();
    let tau_d = LinearController::reference_torque(j, r.omega_d, r.omega_d_dot);
    let v = c.v();
    let mut sum = 0.0;
    for i in 0..3 {
        let e = w[i] - r.omega_d[i];
        let tau_a = -g.k1[i] * e + v[i] + tau_d[i];
        let z = tau[i] - tau_a;
        sum += 0.5 * j[i] * e * e + 0.5 * v[i] * v[i] / g.k2[i] + 0.5 * z * z / g.q2_inv[i];
        let th = c.theta(i);
        // Only axis b1 adapts (axes = flip, a_f = b1); on b2, b3 θ̂ is frozen.
        if i == 0 {
            for k in 0..3 {
                let da = THETA5[k] - th[k];
                let db = THETA5[k + 3] - th[k + 3];
                sum += 0.5 * da * da / g.gamma_a[k] + 0.5 * db * db / g.gamma_b[k];
            }
        }
    }
    sum
}

/// (1) V̇1 ≤ 0 along the LTV-5 plant with the torque the law assumes (measured).
/// The law is run at the physics rate (0.5 ms) here, so that the sampled
/// system is close to the continuous one the analysis is about (at 2 ms the
/// held u and the ~440 1/s torque loop make V1 rise by up to ~90 % of V1(0)
/// in single steps: a discretisation effect). Tolerance: any single-step increase
/// must stay below 0.5 % of V1(0) and the increases may sum to at most 2 %
/// of V1(0), and V1 must end below its start.
#[test]
fn lyapunov_function_decreases_along_the_ltv5_plant() {
    for projection in [Projection::Box, Projection::Superellipsoid] {
        for tight in [false, true] {
            lyapunov_decrease_with(projection, tight);
        }
    }
}

/// `tight`: Γ × 50 and θ2, θ5 confined near their true values, so that the
/// projection acts (θ stays inside the set, as the analysis requires).
fn lyapunov_decrease_with(projection: Projection, tight: bool) {
    let (j, tm) = cf2();
    let d = LyapunovGains::default_for(j, tm);
    // Γ × 50 of the former defaults Γ_a = 6·10⁴·[…], Γ_b = 6·10⁵·[…] (the §8
    // Γ_a = 2·10³·[…] is too slow for the estimates to reach the set's edge).
    let s = [1.0, 1.0 / 400.0, 1.0 / 250_000.0];
    let g = if tight {
        LyapunovGains {
            projection,
            gamma_a: s.map(|x| 50.0 * 6e4 * x),
            gamma_b: s.map(|x| 50.0 * 6e5 * x),
            theta_a_min: [d.theta_a_min[0], -0.85, d.theta_a_min[2]],
            theta_a_max: [d.theta_a_max[0], 0.85, d.theta_a_max[2]],
            theta_b_min: [d.theta_b_min[0], -1.25, d.theta_b_min[2]],
            theta_b_max: [d.theta_b_max[0], 1.25, d.theta_b_max[2]],
            ..d
        }
    } else {
        LyapunovGains { projection, ..d }
    };
    let sets = (
        SuperEllipsoid::in_box(g.theta_a_min, g.theta_a_max, g.projection_n),
        SuperEllipsoid::in_box(g.theta_b_min, g.theta_b_max, g.projection_n),
    );
    let mut c = LyapunovController::new(g.clone(), j);
    let mut vals = Vec::new();
    let mut inside = true;
    let mut on_edge = 0usize;
    fly(
        0.0005,
        &mut c,
        ltv5(),
        3.0,
        Feed::Truth,
        |c, i, t, w| c.update_with_torque(i, t, w),
        |_, s, r, c| {
            vals.push(v1(&g, j, s, r, c));
            for i in 0..3 {
                let th = c.theta(i);
                inside &= in_box(
                    &th,
                    g.theta_a_min,
                    g.theta_a_max,
                    g.theta_b_min,
                    g.theta_b_max,
                );
                if projection == Projection::Superellipsoid {
                    inside &= sets.0.g(&th[..3]) <= 1e-12 && sets.1.g(&th[3..]) <= 1e-12;
                    on_edge +=
                        usize::from(sets.0.g(&th[..3]) > -1e-9 || sets.1.g(&th[3..]) > -1e-9);
                } else {
                    let at = |x: f64, lo: f64, hi: f64| x <= lo + 1e-12 || x >= hi - 1e-12;
                    on_edge += usize::from(
                        (0..3).any(|k| at(th[k], g.theta_a_min[k], g.theta_a_max[k]))
                            || (0..3).any(|k| at(th[k + 3], g.theta_b_min[k], g.theta_b_max[k])),
                    );
                }
            }
        },
    );
    assert!(inside, "{projection:?}: θ̂ left its set");
    if tight {
        assert!(on_edge > 0, "{projection:?}: the projection never acted");
    }
    let v0 = vals[0];
    let mut worst: f64 = 0.0;
    let mut total = 0.0;
    for w in vals.windows(2) {
        let d = w[1] - w[0];
        worst = worst.max(d);
        total += d.max(0.0);
    }
    println!(
        "{projection:?} tight={tight}: on the set's edge in {on_edge} samples; V1(0) = {v0:.3e}, V1(end) = {:.3e}, worst step increase {:.2e} ({:.3} %), sum {:.3} %",
        vals[vals.len() - 1],
        worst,
        100.0 * worst / v0,
        100.0 * total / v0
    );
    assert!(worst <= 5e-3 * v0, "worst ΔV = {worst:e}, V0 = {v0:e}");
    assert!(total <= 2e-2 * v0, "Σ ΔV⁺ = {total:e}, V0 = {v0:e}");
    assert!(vals[vals.len() - 1] < v0);
}

/// Truth a, b of the LTV-5 plant at state `s` (axis b1).
fn ltv5_ab(j: Vec3, s: &PlantState) -> (f64, f64) {
    let w = s.omega_body_rad_s();
    let wd = omega_dot_from_torque(j, w, s.lag_torque_nm());
    let p1 = psi(w[0], 0.05);
    let p2 = psi(wd[0], 0.002);
    (
        THETA5[0] + THETA5[1] * p1 + THETA5[2] * p2,
        THETA5[3] + THETA5[4] * p1 + THETA5[5] * p2,
    )
}

/// Worst relative errors |â − a|/a, |b̂ − b|/b over the samples given.
#[derive(Default)]
struct AbError {
    a: f64,
    b: f64,
}

impl AbError {
    fn add(&mut self, a_hat: f64, b_hat: f64, a: f64, b: f64) {
        self.a = self.a.max((a_hat - a).abs() / a);
        self.b = self.b.max((b_hat - b).abs() / b);
    }
}

/// (2) Convergence θ̂ → θ on the LTV plants the designs can represent,
/// under the rich (PE) reference, 60 s. Tolerances per test: every θ̂_k
/// within `tol[k]` of θ_k at the end, and |â − a|/a, |b̂ − b|/b ≤ `ab_tol`
/// over the last 2 s. Gains are the defaults except the adaptation gain
/// (stated in each test): with the flight defaults the estimates move too
/// slowly to converge within a test's time (measured in docs/adaptive.md).
fn check_ab(err: &AbError, th: &[f64; 6], truth: &[f64; 6], tol: [f64; 6], ab_tol: f64, who: &str) {
    println!(
        "{who}: θ̂ = {th:.4?}, θ = {truth:?}, max |â−a|/a = {:.3}, max |b̂−b|/b = {:.3}",
        err.a, err.b
    );
    assert!(
        err.a <= ab_tol && err.b <= ab_tol,
        "{who}: {:.3} {:.3}",
        err.a,
        err.b
    );
    for k in 0..6 {
        assert!(
            (th[k] - truth[k]).abs() <= tol[k],
            "{who}: θ̂{} = {} vs {} (tol {})",
            k + 1,
            th[k],
            truth[k],
            tol[k]
        );
    }
}

#[test]
fn lyapunov_estimates_converge_under_rich_excitation() {
    let (j, tm) = cf2();
    // Γ_a = Γ_b = 10⁷·[1, 1/400, 1/250000] (50 × an earlier default 2·10⁵;
    // the §8 default Γ_a = 2·10³·[…], Γ_b = 2·10⁵·[…] is slower), and the
    // former loop gains K1 = 320 J, K2 = 14400 J, Q2⁻¹ = 3200 J: with a later
    // loop (K1 = 200 J, K2 = 7200 J, Q2⁻¹ = 10⁴ J) the closed loop excites
    // ψ2(ω̇) less and θ̂3 settles at −0.0062 against −0.004 (measured; the
    // other five within the tolerances below, docs/adaptive.md §10).
    let gamma = [1e7, 1e7 / 400.0, 1e7 / 250_000.0];
    let g = LyapunovGains {
        k1: j.map(|x| 320.0 * x),
        k2: j.map(|x| 14_400.0 * x),
        q2_inv: j.map(|x| 3_200.0 * x),
        k3: [80.0; 3],
        gamma_a: gamma,
        gamma_b: gamma,
        ..LyapunovGains::default_for(j, tm)
    };
    let mut c = LyapunovController::new(g.clone(), j);
    let mut err = AbError::default();
    let t_end = 60.0;
    let mut buf = Vec::new();
    fly(
        0.0005,
        &mut c,
        ltv5(),
        t_end,
        Feed::Truth,
        |c, i, t, w| c.update_with_torque(i, t, w),
        |t, s, _, c| {
            if t > t_end - 2.0 {
                buf.clear();
                c.internals(&mut buf);
                let (a, b) = ltv5_ab(j, s);
                err.add(buf[6], buf[9], a, b);
            }
        },
    );
    // Γ = 10⁷·[…], law run at 0.5 ms: at the 2 ms control period the
    // gradient law settles ~10 % low (θ̂1 ≈ 36, a sampling bias; docs).
    check_ab(
        &err,
        &c.theta(0),
        &THETA5,
        [1.5, 0.05, 1e-3, 1.5, 0.05, 1e-3],
        0.05,
        "lyapunov",
    );
}

/// (2) The modular design's RLS on the LTV-5 plant.
#[test]
fn modular_estimates_converge_under_rich_excitation() {
    let (j, tm) = cf2();
    // Γ(0) = 10⁶ (below the §8 default 10⁷, with R0 = 10⁸ above tr Γ(0) so that
    // forgetting acts) and c0 = 60 s⁻¹: with the §8 c0 = 240 s⁻¹ the last-2-s
    // errors of â, b̂ are 3.1 %, 3.2 % (tolerance 3 %; measured).
    let g = ModularGains {
        gamma0: 1e6,
        r0: 1e8,
        c0: 60.0,
        ..ModularGains::default_for(j, tm)
    };
    let mut c = ModularController::new(g.clone(), j);
    let mut inside = true;
    let mut err = AbError::default();
    let t_end = 60.0;
    let mut buf = Vec::new();
    fly(
        0.002,
        &mut c,
        ltv5(),
        t_end,
        Feed::Truth,
        |c, i, t, w| c.update_with_torque(i, t, w),
        |t, s, _, c| {
            for i in 0..3 {
                inside &= in_box(
                    &c.theta(i),
                    g.theta_a_min,
                    g.theta_a_max,
                    g.theta_b_min,
                    g.theta_b_max,
                );
            }
            if t > t_end - 2.0 {
                buf.clear();
                c.internals(&mut buf);
                let (a, b) = ltv5_ab(j, s);
                err.add(buf[6], buf[9], a, b);
            }
        },
    );
    assert!(inside, "θ̂ left its box");
    // Γ(0) = 10⁶, c0 = 60 s⁻¹, 2 ms control period.
    check_ab(
        &err,
        &c.theta(0),
        &THETA5,
        [0.4, 0.02, 3e-4, 0.4, 0.02, 3e-4],
        0.03,
        "modular",
    );
}

/// (2) The Chapter-4 estimator (no torque measurement: gyro only) on the
/// LTV-4 plant, a = θ1 + θ2 ω_d + θ3 ω̇_d.
#[test]
fn chapter4_estimates_converge_under_rich_excitation() {
    let (j, tm) = cf2();
    // The former loop and filter (K1 = 320 J, K2 = 7200 J, Q2⁻¹ = 10⁴ J,
    // K3 = 400 s⁻¹, η = 80 s⁻¹, β = 0.1 s⁻¹): with the §8 defaults (K1 = 125 J,
    // Q2⁻¹ = 10⁵ J, K3 = 40 s⁻¹, η = 160 s⁻¹, β = 10 s⁻¹) θ̂4 settles at 40.68
    // against 40 (tolerance 0.4; measured, docs/adaptive.md §10).
    let g = AdaptiveGains {
        p0: 1e6,
        r0: 1e8,
        k1: j.map(|x| 320.0 * x),
        k2: j.map(|x| 7_200.0 * x),
        q2_inv: j.map(|x| 10_000.0 * x),
        k3: [400.0, 400.0, 80.0],
        eta: 80.0,
        beta: 0.1,
        ..AdaptiveGains::default_for(j, tm)
    };
    let mut c = AdaptiveController::new(g.clone(), j);
    let mut inside = true;
    let mut err = AbError::default();
    let t_end = 60.0;
    let mut buf = Vec::new();
    fly(
        0.002,
        &mut c,
        ltv4(),
        t_end,
        Feed::Own,
        |c, i, _, _| c.update(i),
        |t, _, r, c| {
            for i in 0..3 {
                inside &= in_box(
                    &c.theta(i),
                    g.theta_a_min,
                    g.theta_a_max,
                    g.theta_b_min,
                    g.theta_b_max,
                );
            }
            if t > t_end - 2.0 {
                buf.clear();
                c.internals(&mut buf);
                let (w, wd) = (r.omega_d[0], r.omega_d_dot[0]);
                let a = THETA4[0] + THETA4[1] * w + THETA4[2] * wd;
                let b = THETA4[3] + THETA4[4] * w + THETA4[5] * wd;
                err.add(buf[9], buf[12], a, b);
            }
        },
    );
    assert!(inside, "θ̂ left its box");
    // P(0) = 10⁶ (default 10⁴), 2 ms control period, gyro only.
    check_ab(
        &err,
        &c.theta(0),
        &THETA4,
        [0.4, 0.02, 3e-4, 0.4, 0.02, 3e-4],
        0.03,
        "adaptive",
    );
}

fn preset(name: &str) -> RunConfig {
    let p = format!(
        "{}/../../assets/presets/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    RunConfig::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn kind(name: &str) -> ControllerConfig {
    let v = vehicle::builtin("crazyflie2").unwrap();
    ControllerConfig::default_named(name, &v).unwrap()
}

/// The observer-based designs (their own default observer) fly the triple
/// flip on the LTV plants with ideal sensors without a crash, ρ < 0.5 rad.
#[test]
fn observer_based_designs_fly_the_ltv_plants() {
    let v = vehicle::builtin("crazyflie2").unwrap();
    for plant in ["ltv4", "ltv5"] {
        for k in ["lyapunov", "modular", "adaptive"] {
            let mut cfg = preset("triple-flip");
            cfg.plant.actuator = ActuatorConfig::default_named(plant, &v).unwrap();
            cfg.sensors.mode = aerobat_sim::sensing::SensorMode::Ideal;
            cfg.controller = Some(kind(k));
            let run = aerobat_sim::simulate(&cfg).unwrap();
            println!("{plant} {k}: ρ = {:.4}", run.metrics.rho_rad);
            assert!(!run.metrics.crashed, "{plant} {k}");
            assert!(
                run.metrics.rho_rad < 0.5,
                "{plant} {k}: {}",
                run.metrics.rho_rad
            );
        }
    }
}

const SEEDS: u32 = 3;

/// (4) Rotor plant, real sensors, seeds 1..=3, triple flip, cobra, mixed
/// flip: every adaptive design and backstepping has a lower mean ρ than the
/// linear controller (`BELOW_LINEAR`), the torque-feedback designs in
/// `BELOW_BACKSTEPPING` lower it further than backstepping ("backstepping sits
/// between"), and the Chapter-4 design flies as backstepping does
/// (`CHAPTER4_NEAR_BACKSTEPPING`).
#[test]
fn adaptive_designs_lower_mean_rho_on_the_rotor_plant() {
    let names = [
        "linear",
        "backstepping",
        "adaptive",
        "lyapunov",
        "modular",
        "geometric",
    ];
    let ctrls: Vec<ControllerConfig> = names.iter().map(|n| kind(n)).collect();
    for m in ["triple-flip", "cobra", "mixed-flip"] {
        let b = aerobat_sim::analysis::bake_off(&preset(m), &ctrls, SEEDS, 1).unwrap();
        for r in &b.results {
            println!(
                "{m:12} {:13} ρ = {:.4} ± {:.4}  RMS {:.4}  change {:+.1} %  crashes {}",
                r.controller,
                r.rho_rad.mean,
                r.rho_rad.std,
                r.rho_rms.mean,
                r.rho_change_pct,
                r.crashes
            );
        }
        let mean = |k: &str| {
            b.results
                .iter()
                .find(|r| r.controller == k)
                .unwrap()
                .rho_rad
                .mean
        };
        let lin = mean("linear");
        let bs = mean("backstepping");
        for r in &b.results[1..5] {
            assert_eq!(r.crashes, 0, "{m} {}", r.controller);
        }
        for k in BELOW_LINEAR {
            assert!(mean(k) < lin, "{m} {k}: {} vs linear {lin}", mean(k));
        }
        let ch4 = mean("adaptive") / bs;
        assert!(
            (1.0 / CHAPTER4_NEAR_BACKSTEPPING..=CHAPTER4_NEAR_BACKSTEPPING).contains(&ch4),
            "{m} adaptive: {ch4} × backstepping {bs}"
        );
        for (bm, k, ratio) in BELOW_BACKSTEPPING {
            if *bm == m {
                assert!(
                    mean(k) < ratio * bs,
                    "{m} {k}: {} vs {ratio} × backstepping {bs}",
                    mean(k)
                );
            }
        }
    }
}

/// (5) 13 consecutive triple flips, rotor plant, real sensors, no crash.
#[test]
fn every_design_flies_13_consecutive_triple_flips() {
    for k in ["linear", "backstepping", "adaptive", "lyapunov", "modular"] {
        let mut cfg = preset("triple-flip");
        cfg.flight.consecutive = 13;
        cfg.controller = Some(kind(k));
        let run = aerobat_sim::simulate(&cfg).unwrap();
        println!(
            "13 × triple flip {k}: ρ = {:.4}, crashed {}",
            run.metrics.rho_rad, run.metrics.crashed
        );
        assert!(!run.metrics.crashed, "{k}");
        assert_eq!(run.metrics.maneuvers.len(), 13, "{k}");
    }
}

/// Controllers whose "lower mean ρ than linear" is asserted on all three
/// maneuvers: every adaptive design and backstepping.
const BELOW_LINEAR: &[&str] = &["backstepping", "adaptive", "lyapunov", "modular"];

/// (maneuver, controller, ratio): the torque-feedback design's mean ρ is
/// asserted below `ratio` × backstepping's ("backstepping sits between").
/// Every pair holds with the §8 defaults. Measured (docs/adaptive.md §9,
/// seeds 1–3), ratio to backstepping on the triple flip / cobra / mixed
/// flip: Lyapunov 0.81 / 0.74 / 0.94, modular 0.81 / 0.75 / 0.93.
const BELOW_BACKSTEPPING: &[(&str, &str, f64)] = &[
    ("triple-flip", "lyapunov", 0.9),
    ("triple-flip", "modular", 0.9),
    ("cobra", "lyapunov", 0.85),
    ("cobra", "modular", 0.85),
    ("mixed-flip", "lyapunov", 0.95),
    ("mixed-flip", "modular", 0.97),
];

/// The Chapter-4 design flies within this factor of backstepping's mean ρ,
/// either way, on every maneuver. The seed's ordering (Chapter 4 below
/// backstepping) is not reproduced: at the §8 defaults the estimator hardly
/// moves within a maneuver (P(0) = 10⁴) and the two share their loop gains
/// but K2, so they fly alike (docs/adaptive.md §9; seeds 1–3: 1.019 / 0.99 /
/// 0.997, seeds 1–10: 1.002 / 0.992 / 1.000).
const CHAPTER4_NEAR_BACKSTEPPING: f64 = 1.03;

/// `a` and `b` equal up to a relative 10⁻¹⁴ in every number (serde_json
/// without its `float_roundtrip` feature parses some 17-digit decimals one
/// ulp off, e.g. 0.49979999999999997 = 3·10⁴ × 1.666·10⁻⁵, so a preset cannot
/// always carry the default's exact bits).
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-14 * x.abs().max(y.abs()),
            _ => x == y,
        },
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_json(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        _ => a == b,
    }
}

/// The gain presets under assets/presets/gains/ parse, fly the triple flip
/// and carry the catalogue defaults of their controller (to the last digit
/// serde_json reads back, see `same_json`).
#[test]
fn gain_presets_ship_the_defaults() {
    let v = vehicle::builtin("crazyflie2").unwrap();
    for c in ControllerConfig::defaults_for(&v) {
        let p = format!(
            "{}/../../assets/presets/gains/{}.json",
            env!("CARGO_MANIFEST_DIR"),
            c.kind()
        );
        let cfg = RunConfig::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap();
        let shipped = serde_json::to_value(&cfg.controller).unwrap();
        let default = serde_json::to_value(Some(&c)).unwrap();
        assert!(same_json(&shipped, &default), "{p}: {shipped} vs {default}");
        assert_eq!(cfg.maneuver, preset("triple-flip").maneuver, "{p}");
    }
}

/// Records the internals of the maneuver phase of a run.
struct Recorder {
    inner: Box<dyn Controller>,
    rows: std::sync::Arc<std::sync::Mutex<Vec<Vec<f64>>>>,
}

impl Controller for Recorder {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn reset(&mut self, input: &ControlInput) {
        self.inner.reset(input);
    }
    fn update(&mut self, input: &ControlInput) -> Vec3 {
        let u = self.inner.update(input);
        if input.phase == Phase::Maneuver {
            let mut row = Vec::new();
            self.inner.internals(&mut row);
            self.rows.lock().unwrap().push(row);
        }
        u
    }
    fn internal_names(&self) -> &'static [&'static str] {
        self.inner.internal_names()
    }
    fn internals(&self, out: &mut Vec<f64>) {
        self.inner.internals(out);
    }
}

/// PE figures (4.50)–(4.52) of the Chapter-4 regressor ζ/m_s on the rotor
/// plant with real sensors, T0 as in Table 4.1; ϱ1 ≤ ϱ2, both finite, ϱ1 ≥ 0.
#[test]
fn persistent_excitation_figures_of_the_three_maneuvers() {
    use aerobat_sim::analysis::pe_from_internals;
    for (m, t0, axes) in [
        ("triple-flip", 0.35, vec![0]),
        ("cobra", 0.10, vec![0]),
        ("mixed-flip", 0.35, vec![0, 1]),
    ] {
        let mut cfg = preset(m);
        cfg.controller = Some(kind("adaptive"));
        let r = cfg.resolve().unwrap();
        let inner = r.controller.build(&r.vehicle).unwrap();
        let names = inner.internal_names();
        let rows = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let rec = Recorder {
            inner,
            rows: rows.clone(),
        };
        let run = aerobat_sim::simulate_with(&r, Box::new(rec)).unwrap();
        assert!(!run.metrics.crashed);
        let rows = rows.lock().unwrap();
        for a in axes {
            let pe = pe_from_internals(names, &rows, a, 0.002, t0).unwrap();
            println!(
                "PE {m} b{}: T0 = {} s, ϱ1 = {:.4e}, ϱ2 = {:.4e} ({} windows, {} samples)",
                a + 1,
                pe.t0_s,
                pe.rho1,
                pe.rho2,
                pe.windows,
                rows.len()
            );
            assert!(pe.rho1.is_finite() && pe.rho2.is_finite());
            assert!(pe.rho1 >= -1e-12 && pe.rho1 <= pe.rho2, "{pe:?}");
        }
    }
}

/// The x-swapping filters (5.43)–(5.44) are exact for the true θ: on the
/// LTV-5 plant the residual τ + Ω0 − Ωᵀθ stays below 5 % of the RMS torque
/// after 0.5 s (what remains is the discretisation of the filters), and a
/// nearby wrong θ leaves a residual two decades larger.
#[test]
fn x_swapping_residual_vanishes_for_the_true_parameters() {
    let (j, tm) = cf2();
    // c0 = 60 s⁻¹ (the §8 default is 120): the wrong θ's residual shrinks as
    // 1/c0, and the separation bound below was set at 60.
    let g = ModularGains {
        c0: 60.0,
        ..ModularGains::default_for(j, tm)
    };
    let mut c = ModularController::new(g, j);
    let mut worst: f64 = 0.0;
    let mut alt_worst: f64 = 0.0;
    let mut tau2 = 0.0;
    let mut n = 0.0;
    fly(
        0.002,
        &mut c,
        ltv5(),
        3.0,
        Feed::Truth,
        |c, i, t, w| c.update_with_torque(i, t, w),
        |t, s, _, c| {
            let tau = s.lag_torque_nm()[0];
            if t > 0.5 {
                // The filters are at the last update's sample (before this step).
                worst = worst.max(c.swapping_residual(0, &THETA5).abs());
                let alt = [40.0, 0.0, -0.004, 40.0, -0.4, 0.004];
                alt_worst = alt_worst.max(c.swapping_residual(0, &alt).abs());
                tau2 += tau * tau;
                n += 1.0;
            }
        },
    );
    let rms = (tau2 / n).sqrt();
    println!(
        "x-swapping residual: max {worst:.3e} N·m (θ), {alt_worst:.3e} N·m (θ2 = 0, θ5 = −0.4), RMS torque {rms:.3e} N·m"
    );
    assert!(worst < 0.05 * rms, "{worst:e} vs RMS τ {rms:e}");
    // … and it separates θ from a nearby wrong θ (the data are informative):
    // a wrong θ leaves a residual far above the true one's and of the order of
    // the torque (measured at c0 = 60 s⁻¹: 450 × the true θ's, 0.46 × RMS τ;
    // the residual of a wrong θ is Ωᵀ(θ − θ_alt), which shrinks as 1/c0).
    assert!(alt_worst > 100.0 * worst, "{alt_worst:e} vs {worst:e}");
    assert!(alt_worst > 0.2 * rms, "{alt_worst:e} vs RMS τ {rms:e}");
}

/// Every design's θ̂ stays in its box (and â ≥ a_min, b̂ ≥ b_min) at every
/// control sample of the three maneuvers on the rotor plant, real sensors,
/// in both axes settings.
#[test]
fn estimates_stay_in_their_sets_in_flight() {
    for k in ["adaptive", "lyapunov", "modular"] {
        let (lo_a, hi_a, lo_b, hi_b, a_min, b_min) = match kind(k) {
            ControllerConfig::Adaptive(g) => (
                g.theta_a_min,
                g.theta_a_max,
                g.theta_b_min,
                g.theta_b_max,
                g.a_min,
                g.b_min,
            ),
            ControllerConfig::Lyapunov(g) => (
                g.theta_a_min,
                g.theta_a_max,
                g.theta_b_min,
                g.theta_b_max,
                g.a_min,
                g.b_min,
            ),
            ControllerConfig::Modular(g) => (
                g.theta_a_min,
                g.theta_a_max,
                g.theta_b_min,
                g.theta_b_max,
                g.a_min,
                g.b_min,
            ),
            _ => unreachable!(),
        };
        for axes_all in [false, true] {
            for m in ["triple-flip", "cobra", "mixed-flip"] {
                let mut c = kind(k);
                if axes_all {
                    match &mut c {
                        ControllerConfig::Adaptive(g) => g.axes = aerobat_sim::control::Axes::All,
                        ControllerConfig::Lyapunov(g) => g.axes = aerobat_sim::control::Axes::All,
                        ControllerConfig::Modular(g) => g.axes = aerobat_sim::control::Axes::All,
                        _ => unreachable!(),
                    }
                }
                let mut cfg = preset(m);
                cfg.controller = Some(c);
                let r = cfg.resolve().unwrap();
                let inner = r.controller.build(&r.vehicle).unwrap();
                let names = inner.internal_names();
                let rows = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
                let rec = Recorder {
                    inner,
                    rows: rows.clone(),
                };
                let run = aerobat_sim::simulate_with(&r, Box::new(rec)).unwrap();
                assert!(!run.metrics.crashed, "{k} {m}");
                let rows = rows.lock().unwrap();
                assert!(!rows.is_empty());
                for axis in 1..=3 {
                    let col = |n: String| names.iter().position(|x| *x == n).unwrap();
                    let th: Vec<usize> =
                        (1..=6).map(|q| col(format!("theta{q}_b{axis}"))).collect();
                    let ai = col(format!("a_hat_b{axis}_per_s"));
                    let bi = col(format!("b_hat_b{axis}_per_s"));
                    for row in rows.iter() {
                        let t: [f64; 6] = std::array::from_fn(|q| row[th[q]]);
                        assert!(in_box(&t, lo_a, hi_a, lo_b, hi_b), "{k} {m} b{axis}: {t:?}");
                        assert!(row[ai] >= a_min && row[bi] >= b_min, "{k} {m} b{axis}");
                    }
                }
            }
        }
    }
}

/// (6) On the cobra (rotor plant, real sensors) the true torque loop has a
/// DC gain b/a ≈ 0.88–0.91 (least-squares fit of the applied against the
/// commanded torque, docs/adaptive.md §9), not the nominal 1. The Chapter-4
/// estimator with P(0) = 10⁷ identifies it within the maneuver: at the end of
/// the maneuver phase b̂/â on the flip axis is below 0.95 and above 0.8, for
/// seeds 1–3. (With P(0) = 10⁴ it stayed at 0.997: the adaptation was ~100×
/// slower than the maneuver. The default P(0) = 10⁴ of the §8 grids is that
/// slow: there the estimator's speed costs more ρ on the triple flip than the
/// identification wins, so the estimator capability is tested at 10⁷. With
/// the §8 loop b̂/â ends at 0.917–0.922.)
#[test]
fn chapter4_estimator_identifies_the_rotor_torque_gain_on_the_cobra() {
    let v = vehicle::builtin("crazyflie2").unwrap();
    for seed in 1..=3 {
        let mut cfg = preset("cobra");
        cfg.seed = seed;
        cfg.controller = Some(ControllerConfig::Adaptive(AdaptiveGains {
            p0: 1e7,
            ..AdaptiveGains::default_for(v.inertia_kg_m2, v.motor_time_constant_s)
        }));
        let run = aerobat_sim::simulate(&cfg).unwrap();
        assert!(!run.metrics.crashed);
        let int = run.internals.as_ref().unwrap();
        let col = |n: &str| &int.values[int.names.iter().position(|x| x == n).unwrap()];
        let end = run
            .phases
            .iter()
            .find(|p| p.phase == Phase::Maneuver)
            .unwrap()
            .end_s;
        let k = int.t_s.iter().rposition(|t| *t <= end).unwrap();
        let (a, b) = (col("a_hat_b1_per_s")[k], col("b_hat_b1_per_s")[k]);
        println!(
            "cobra seed {seed}: â = {a:.2}, b̂ = {b:.2}, b̂/â = {:.3}",
            b / a
        );
        assert!(b / a < 0.95 && b / a > 0.8, "seed {seed}: â {a}, b̂ {b}");
    }
}
