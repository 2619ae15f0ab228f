//! `POST /api/certify` through the router: a feasible preset is certified
//! (and its certificate passes the independent check again here), bad input
//! names the field, infeasible gains give `certified: false` with the
//! binding block, a mixed flip reports every sub-rotation, and the other
//! controllers get their hull checks or "no certificate".
#![allow(clippy::unwrap_used)]

mod api_support;

use aerobat_lmi::{CertificateInput, Margins, verify_certificate};
use api_support::*;
use serde_json::{Value, json};

async fn certify(app: &axum::Router, body: &Value) -> Answer {
    call_json(app, "POST", "/api/certify", body, &[]).await
}

fn arr3(v: &Value) -> [f64; 3] {
    [0, 1, 2].map(|i| v[i].as_f64().unwrap())
}

/// A JSON array of numbers.
fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn mat3(v: &Value) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| arr3(&v[i]))
}

#[tokio::test]
async fn default_triple_flip_is_certified_with_bounds_and_envelope() {
    let app = test_app().await;
    let a = certify(
        &app,
        &json!({"config": triple_flip(), "e0_rad_s": 0.5, "theta0_rad": 0.02}),
    )
    .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["kind"], "bound");
    assert_eq!(v["controller"], "linear");
    assert_eq!(v["method"], "proposition_2_5");
    assert_eq!(v["certified"], true);
    let decay = v["decay_rate_per_s"].as_f64().unwrap();
    assert!(decay > 0.0);
    let seg = &v["segments"][0];
    let c = &seg["certificate"];
    let r = &c["rhos"];
    let (r1, r2, r3) = (
        r["rho1"].as_f64().unwrap(),
        r["rho2"].as_f64().unwrap(),
        r["rho3"].as_f64().unwrap(),
    );
    assert!(r1 > 0.0 && r2 >= r1 && r3 > 0.0);
    assert!((decay - r3 / (2.0 * r2)).abs() <= 1e-12 * decay);
    let overshoot = v["overshoot"].as_f64().unwrap();
    assert!((overshoot - (r2 / r1).sqrt()).abs() <= 1e-12 * overshoot);

    // The returned matrices pass the independent eigenvalue check again,
    // for the vehicle's inertia and the gains the preset resolves to.
    let r = aerobat_sim::RunConfig::from_json(&triple_flip().to_string())
        .unwrap()
        .resolve()
        .unwrap();
    let aerobat_sim::control::ControllerConfig::Linear(g) = r.controller else {
        panic!("the triple flip flies the linear controller by default")
    };
    let input = CertificateInput {
        inertia_kg_m2: r.vehicle.inertia_kg_m2,
        flip_axis: arr3(&seg["axis"]),
        k_p: g.kp,
        k_i: g.ki,
        lambda_per_s: g.lambda,
        gamma_per_s: seg["gamma_per_s"].as_f64().unwrap(),
        omega_max_rad_s: seg["omega_max_rad_s"].as_f64().unwrap(),
        omega_min_rad_s: 0.0,
    };
    let (ver, rhos) = verify_certificate(
        &input,
        &mat3(&c["p_z"]),
        &mat3(&c["b_z"]),
        &mat3(&c["b_e"]),
        &Margins::default(),
    )
    .unwrap();
    assert!(ver.passed, "{ver:?}");
    assert!((rhos.rho3 - r3).abs() <= 1e-6 * r3);

    // One sub-rotation: the window bound is the segment's own, and (2.72)
    // is Θ(t0) + (3.2).
    let rho_bound = v["rho_bound_rad"].as_f64().unwrap();
    assert!((rho_bound - seg["rho_bound_rad"].as_f64().unwrap()).abs() <= 1e-12);
    assert!(
        (v["attitude_bound_rad"].as_f64().unwrap() - (0.02 + rho_bound)).abs() <= 1e-12,
        "{v}"
    );
    let env = &v["envelope"];
    assert_eq!(env["label"], "bound (Prop. 2.5)");
    let t: Vec<f64> = serde_json::from_value(env["t_s"].clone()).unwrap();
    let e: Vec<f64> = serde_json::from_value(env["e_omega_bound_rad_s"].clone()).unwrap();
    let th: Vec<f64> = serde_json::from_value(env["attitude_bound_rad"].clone()).unwrap();
    assert_eq!(t.len(), 200);
    assert_eq!((e.len(), th.len()), (200, 200));
    let t0 = v["maneuver_start_s"].as_f64().unwrap();
    // hover 0.2 s + climb 0.3 s in the preset
    assert!((t0 - 0.5).abs() < 0.01, "{t0}");
    assert_eq!(t[0], t0);
    assert!((t[199] - t0 - v["horizon_s"].as_f64().unwrap()).abs() < 1e-9);
    assert!((e[0] - overshoot * 0.5).abs() <= 1e-12);
    assert!(
        e.windows(2).all(|w| w[1] < w[0] || w[1] == 0.0),
        "(2.63) decays"
    );
    // (2.72) grows to its supremum (reached in f64 within the window at a fast decay).
    assert!(
        th.windows(2).all(|w| w[1] >= w[0]) && th[1] > th[0],
        "(2.72) grows"
    );
    assert!((th[199] - v["attitude_bound_rad"].as_f64().unwrap()).abs() <= 1e-12);
    let k = 100;
    let want = overshoot * 0.5 * (-decay * (t[k] - t0)).exp();
    assert!((e[k] - want).abs() <= 1e-9 * want);
}

#[tokio::test]
async fn bad_input_names_the_field() {
    let app = test_app().await;
    let mut neg = triple_flip();
    neg["controller"] = json!({"kind": "linear", "kp": [-0.001, 0.003, 0.005], "ki": [1.6e-5, 1.6e-5, 2.9e-5], "lambda": 120.0});
    let cases: Vec<(Value, u16, &str)> = vec![
        (json!({"config": neg}), 422, "config.controller.kp[0]"),
        (
            json!({"config": triple_flip(), "e0_rad_s": -1.0}),
            422,
            "e0_rad_s",
        ),
        (
            json!({"config": triple_flip(), "theta0_rad": 4.0}),
            422,
            "theta0_rad",
        ),
        (
            json!({"config": triple_flip(), "horizon_s": 100.0}),
            422,
            "horizon_s",
        ),
        (
            json!({"config": triple_flip(), "horizon_s": 0.0}),
            422,
            "horizon_s",
        ),
        (
            json!({"config": triple_flip(), "samples": 1}),
            422,
            "samples",
        ),
        (
            json!({"config": triple_flip(), "e0_rad_s": "fast"}),
            422,
            "e0_rad_s",
        ),
    ];
    for (body, status, field) in cases {
        let a = certify(&app, &body).await;
        let err = error_of(&a, status);
        assert_eq!(err["field"], field, "{err}");
        assert!(err["allowed"].is_string(), "{err}");
    }
    let mut lam = triple_flip();
    lam["controller"] = json!({"kind": "linear", "kp": [0.003, 0.003, 0.005], "ki": [1.6e-5, 1.6e-5, 2.9e-5], "lambda": -5.0});
    let err = error_of(&certify(&app, &json!({"config": lam})).await, 422);
    assert_eq!(err["field"], "config.controller.lambda");
    // Malformed JSON is a 400, never a 500.
    let a = call(&app, "POST", "/api/certify", Some(b"{\"config\": "), &[]).await;
    assert_eq!(error_of(&a, 400)["code"], "malformed_json");
}

#[tokio::test]
async fn infeasible_gains_are_not_certified_and_name_the_block() {
    let app = test_app().await;
    let mut cfg = triple_flip();
    // K_P + λK_I far below ½(D_f + D_fᵀ)ω_max: (2.42) cannot hold.
    cfg["controller"] = json!({"kind": "linear", "kp": [1e-6, 1e-6, 1e-6], "ki": [1e-6, 1e-6, 1e-6], "lambda": 1.0});
    let a = certify(&app, &json!({"config": cfg})).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    assert_eq!(v["kind"], "bound");
    assert_eq!(v["certified"], false);
    assert!(v["envelope"].is_null());
    assert!(v["decay_rate_per_s"].is_null());
    let block = v["binding_block"].as_str().unwrap();
    assert!(
        ["P_z", "coupling", "A_e1-B_e", "A_e2-B_e", "A_z-B_z"].contains(&block),
        "{block}"
    );
    assert!(v["margin"].as_f64().unwrap() <= 0.0, "{v}");
    let seg = &v["segments"][0];
    assert_eq!(seg["certified"], false);
    assert_eq!(
        seg["certificate"]["diagnosis"]["binding_block"].as_str(),
        Some(block)
    );
}

#[tokio::test]
async fn mixed_flip_reports_every_axis_and_the_worst() {
    let app = test_app().await;
    let a = certify(&app, &json!({"config": preset_json("mixed-flip")})).await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let v = a.json();
    let segs = v["segments"].as_array().unwrap();
    assert_eq!(segs.len(), 3);
    let axes: Vec<[f64; 3]> = segs.iter().map(|s| arr3(&s["axis"])).collect();
    assert_eq!(axes, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]);
    let starts: Vec<f64> = segs
        .iter()
        .map(|s| s["start_s"].as_f64().unwrap())
        .collect();
    assert!(starts[0] == 0.0 && starts[1] > 0.0 && starts[2] > starts[1]);
    let all = segs.iter().all(|s| s["certified"] == true);
    assert_eq!(v["certified"], all);
    let w = v["worst_segment"].as_u64().unwrap() as usize;
    assert!(w < 3);
    if all {
        // The reported decay is the smallest of the three.
        let decays: Vec<f64> = segs
            .iter()
            .map(|s| s["certificate"]["decay_rate_per_s"].as_f64().unwrap())
            .collect();
        let min = decays.iter().cloned().fold(f64::INFINITY, f64::min);
        assert_eq!(v["decay_rate_per_s"].as_f64().unwrap(), min);
        assert_eq!(decays[w], min);
        // The chained envelope jumps by the next overshoot at each switch.
        let env = &v["envelope"];
        assert_eq!(env["t_s"].as_array().unwrap().len(), 200);
    }
}

#[tokio::test]
async fn other_controllers_get_their_checks_or_none() {
    let app = test_app().await;
    let a = certify(&app, &json!({"config": preset_json("gains/geometric")})).await;
    assert_eq!(a.status, 200);
    let v = a.json();
    assert_eq!(v["kind"], "bound");
    assert!(v["certified"].is_null());
    assert!(
        v["reason"]
            .as_str()
            .unwrap()
            .contains("no certificate for this controller")
    );
    for (preset, method) in [
        ("gains/backstepping", "hull_4_26_4_27"),
        ("gains/adaptive", "hull_4_26_4_27"),
        ("gains/lyapunov", "hull_4_26_4_27"),
        ("gains/modular", "hull_5_40"),
    ] {
        let a = certify(&app, &json!({"config": preset_json(preset)})).await;
        assert_eq!(a.status, 200, "{preset}");
        let v = a.json();
        assert_eq!(v["kind"], "bound");
        assert_eq!(v["method"], method, "{preset}");
        let s = &v["segments"][0];
        let hull = &s["hull"];
        assert_eq!(hull["vertices"].as_array().unwrap().len(), 2);
        let margin = s["margin"].as_f64().unwrap();
        // certified ⇔ both vertices positive definite (margin > 0)
        assert_eq!(s["certified"], hull["certified"]);
        assert_eq!(
            hull["certified"].as_bool().unwrap(),
            margin > 0.0,
            "{preset}: {s}"
        );
        assert!(s["binding_block"].as_str().unwrap().contains('('), "{s}");
        assert!(v["envelope"].is_null());
    }
    // A backstepping gain made to fail: K1 = 0 leaves (4.26) singular.
    let mut cfg = preset_json("gains/backstepping");
    cfg["controller"]["k1"] = json!([0.0, 0.0, 0.0]);
    let v = certify(&app, &json!({"config": cfg})).await.json();
    assert_eq!(v["certified"], false, "{v}");
    assert!(v["margin"].as_f64().unwrap() <= 0.0);
}

#[tokio::test]
async fn bounds_start_at_t0_in_any_maneuver_of_a_series() {
    let app = test_app().await;
    let mut cfg = triple_flip();
    cfg["flight"]["consecutive"] = json!(2);
    let base = certify(&app, &json!({"config": cfg, "e0_rad_s": 1.0}))
        .await
        .json();
    assert_eq!(base["certified"], true, "{base}");
    assert_eq!(base["maneuver_index"], 0);
    let start0 = base["maneuver_start_s"].as_f64().unwrap();
    assert_eq!(base["t0_s"].as_f64().unwrap(), start0);
    let window = base["horizon_s"].as_f64().unwrap();
    let decay = base["decay_rate_per_s"].as_f64().unwrap();
    let overshoot = base["overshoot"].as_f64().unwrap();

    // The second maneuver's window: a t0 a third of the way in.
    let series = aerobat_sim::RunConfig::from_json(&cfg.to_string()).unwrap();
    let r = series.resolve().unwrap();
    let plan = series.maneuver.plan().unwrap();
    let sched = aerobat_sim::maneuver::Schedule::new(&r, &plan);
    let start1 = sched.maneuvers[1].maneuver_start;
    let t0 = start1 + window / 3.0;
    let (e0, th0) = (2.5, 0.1);
    let body = json!({"config": cfg, "e0_rad_s": e0, "theta0_rad": th0, "t0_s": t0, "samples": 50});
    let v = certify(&app, &body).await.json();
    assert_eq!(v["maneuver_index"], 1, "{v}");
    assert_eq!(v["maneuver_start_s"].as_f64().unwrap(), start1);
    assert!((v["t0_s"].as_f64().unwrap() - t0).abs() < 1e-12);
    let horizon = v["horizon_s"].as_f64().unwrap();
    assert!(
        (horizon - (window - window / 3.0)).abs() < 1e-9,
        "{horizon}"
    );
    let env = &v["envelope"];
    let (ts, es, th) = (
        floats(&env["t_s"]),
        floats(&env["e_omega_bound_rad_s"]),
        floats(&env["attitude_bound_rad"]),
    );
    assert_eq!(ts.len(), 50);
    assert!((ts[0] - t0).abs() < 1e-12 && (ts[49] - (t0 + horizon)).abs() < 1e-9);
    // (2.63) from (t0, e0): one sub-rotation, so the closed form throughout.
    for (t, e) in ts.iter().zip(&es) {
        let want = overshoot * e0 * (-decay * (t - t0)).exp();
        assert!((e - want).abs() <= 1e-9 * want, "t {t}: {e} vs {want}");
    }
    assert!((th[0] - th0).abs() < 1e-12);
    assert!(th.windows(2).all(|w| w[1] >= w[0]), "Θ bound grows");
    let rho = v["rho_bound_rad"].as_f64().unwrap();
    assert!((v["attitude_bound_rad"].as_f64().unwrap() - (th0 + rho)).abs() < 1e-12);

    // Outside every window (the hover before the first climb): named, with the windows.
    let err = error_of(
        &certify(&app, &json!({"config": cfg, "t0_s": 0.01})).await,
        422,
    );
    assert_eq!(err["field"], "t0_s", "{err}");
    assert!(err["allowed"].as_str().unwrap().contains(" s, "), "{err}");
    // A horizon past the end of that maneuver's DR-1.
    let body = json!({"config": cfg, "t0_s": t0, "horizon_s": window});
    assert_eq!(
        error_of(&certify(&app, &body).await, 422)["field"],
        "horizon_s"
    );
}

#[tokio::test]
async fn a_t0_inside_a_later_sub_rotation_starts_the_chain_there() {
    let app = test_app().await;
    let cfg = preset_json("mixed-flip");
    let v = certify(&app, &json!({"config": cfg})).await.json();
    // The chain needs every sub-rotation certified; the mixed flip's default gains are.
    assert_eq!(v["certified"], true, "{v}");
    let segs = v["segments"].as_array().unwrap();
    let start = v["maneuver_start_s"].as_f64().unwrap();
    let s2 = segs[2]["start_s"].as_f64().unwrap();
    let c2 = &segs[2]["certificate"];
    let r = &c2["rhos"];
    let (r1, r2, r3) = (
        r["rho1"].as_f64().unwrap(),
        r["rho2"].as_f64().unwrap(),
        r["rho3"].as_f64().unwrap(),
    );
    let t0 = start + s2 + 0.01;
    let e0 = 3.0;
    let w = certify(
        &app,
        &json!({"config": cfg, "t0_s": t0, "e0_rad_s": e0, "samples": 20}),
    )
    .await
    .json();
    let env = &w["envelope"];
    let e_first = env["e_omega_bound_rad_s"][0].as_f64().unwrap();
    // The third sub-rotation's (2.63) at t0: its own overshoot, not the first one's.
    let want = (r2 / r1).sqrt() * e0;
    assert!(
        (e_first - want).abs() <= 1e-12 * want,
        "{e_first} vs {want}"
    );
    let last = env["e_omega_bound_rad_s"][19].as_f64().unwrap();
    let h = w["horizon_s"].as_f64().unwrap();
    let want_last = want * (-r3 / (2.0 * r2) * h).exp();
    assert!(
        (last - want_last).abs() <= 1e-9 * want_last,
        "{last} vs {want_last}"
    );
}
