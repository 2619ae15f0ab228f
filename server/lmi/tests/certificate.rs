//! Known answers for the Proposition 2.5 certificate (MODEL.md §4).

#![allow(
    clippy::unwrap_used,
    reason = "test helpers outside #[test] fns: a panic there is a test failure"
)]

use aerobat_lmi::{
    BoundsQuery, CertificateInput, CertificateObjective, CertifySettings, Margins, certify,
    diagnose, flip_jacobian_sym, verify_certificate,
};
use nalgebra::{DMatrix, Matrix3, SymmetricEigen};

/// Crazyflie 1.0, triple flip about b1 at 32 rad/s, hand-tuned gains.
fn crazyflie_b1() -> CertificateInput {
    CertificateInput {
        inertia_kg_m2: [1.395e-5, 1.436e-5, 2.173e-5],
        flip_axis: [1.0, 0.0, 0.0],
        k_p: [2e-3, 2e-3, 1e-3],
        k_i: [4e-5, 4e-5, 4e-5],
        lambda_per_s: 150.0,
        gamma_per_s: 170.0,
        omega_max_rad_s: 32.0,
        omega_min_rad_s: 0.0,
    }
}

fn m3(a: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| a[i][j])
}

fn min_eig(m: DMatrix<f64>) -> f64 {
    SymmetricEigen::new(0.5 * (&m + m.transpose()))
        .eigenvalues
        .min()
}

fn dm(m: Matrix3<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, 3, |i, j| m[(i, j)])
}

/// Rebuilds every block of Proposition 2.5 in SI from the returned matrices,
/// written out from MODEL.md §4 independently of the crate's own code.
fn independent_blocks(
    inp: &CertificateInput,
    p: Matrix3<f64>,
    bz: Matrix3<f64>,
    be: Matrix3<f64>,
) -> [f64; 5] {
    let j = Matrix3::from_diagonal(&inp.inertia_kg_m2.into());
    let kp = Matrix3::from_diagonal(&inp.k_p.into());
    let ki = Matrix3::from_diagonal(&inp.k_i.into());
    let l = inp.lambda_per_s;
    let k = Matrix3::from_diagonal(
        &inp.inertia_kg_m2
            .map(|x| 1.0 / (x * inp.gamma_per_s))
            .into(),
    );
    let kinv = j * inp.gamma_per_s;
    let s = m3(&flip_jacobian_sym(inp.inertia_kg_m2, inp.flip_axis));
    let ae1 = kp + ki * l;
    let ae2 = kp + ki * l + s * inp.omega_max_rad_s;
    let az = p * l;
    let aze = p * k * ki * (l * l) + kinv;
    let mut c = DMatrix::zeros(6, 6);
    c.view_mut((0, 0), (3, 3)).copy_from(&bz);
    c.view_mut((3, 3), (3, 3)).copy_from(&be);
    c.view_mut((0, 3), (3, 3)).copy_from(&(aze * -0.5));
    c.view_mut((3, 0), (3, 3))
        .copy_from(&(aze.transpose() * -0.5));
    [
        min_eig(dm(p)),
        min_eig(c),
        min_eig(dm(ae1 - be)),
        min_eig(dm(ae2 - be)),
        min_eig(dm(az - bz)),
    ]
}

#[test]
fn hand_tuned_gains_are_certified_and_agree_with_an_independent_check() {
    let inp = crazyflie_b1();
    let cert = certify(&inp, &CertifySettings::default()).unwrap();
    assert!(cert.certified, "{cert:#?}");
    let r = cert.rhos.unwrap();
    let (p, bz, be) = (
        m3(&cert.p_z.unwrap()),
        m3(&cert.b_z.unwrap()),
        m3(&cert.b_e.unwrap()),
    );
    let blocks = independent_blocks(&inp, p, bz, be);
    assert!(
        blocks[0] > 0.0 && blocks[2] > 0.0 && blocks[3] > 0.0 && blocks[4] > 0.0,
        "{blocks:?}"
    );
    assert!(blocks[1] >= -1e-15, "coupling {}", blocks[1]);
    // ρ's are the (2.59)-(2.61) of these matrices
    let pe = SymmetricEigen::new(p).eigenvalues;
    let rho1 = 0.5 * pe.min().min(1.395e-5);
    let rho2 = 0.5 * pe.max().max(2.173e-5);
    let rho3 = blocks[2].min(blocks[3]).min(blocks[4]);
    assert!((r.rho1 - rho1).abs() <= 1e-9 * rho1);
    assert!((r.rho2 - rho2).abs() <= 1e-9 * rho2);
    assert!(
        (r.rho3 - rho3).abs() <= 1e-7 * rho3,
        "{} vs {}",
        r.rho3,
        rho3
    );
    assert!(cert.decay_rate_per_s.unwrap() > 1.0);
    // the bounds are consistent with each other
    let q = BoundsQuery {
        e_omega0_rad_s: 1.0,
        theta0_rad: 0.1,
        horizon_s: 0.5,
    };
    let b = cert.bounds(&q).unwrap();
    assert!((b.attitude_bound_rad - 0.1 - b.rho_bound_rad).abs() < 1e-12);
    assert!(b.attitude_bound_sup_rad >= b.attitude_bound_rad);
    assert!((cert.envelope_rad_s(2.0, 0.0).unwrap() - 2.0 * cert.overshoot.unwrap()).abs() < 1e-12);
}

/// Isotropic inertia makes D_f = 0 and, with equal gains on the three axes,
/// the problem reduces to scalars p, b_z, b_e. For each p the best
/// ρ3 = min(A − b_e, λp − b_z) subject to b_z b_e ≥ a²/4 (a = p c + γ j) is the
/// smaller root r(p) = ((A + λp) − √((A − λp)² + a²))/2, so the best decay is
/// max_p r(p) / max(j, p): a one-dimensional search, by hand.
#[test]
fn decoupled_case_matches_the_scalar_answer() {
    let j = 1.6e-5;
    let (kp, ki, l, g) = (1.5e-3, 3e-5, 120.0, 150.0);
    let inp = CertificateInput {
        inertia_kg_m2: [j; 3],
        flip_axis: [0.0, 0.0, 1.0],
        k_p: [kp; 3],
        k_i: [ki; 3],
        lambda_per_s: l,
        gamma_per_s: g,
        omega_max_rad_s: 30.0,
        omega_min_rad_s: 0.0,
    };
    let a_big = kp + l * ki;
    let c = l * l * ki / (g * j);
    let decay_of = |p: f64| {
        let a = p * c + g * j;
        let r = ((a_big + l * p) - ((a_big - l * p).powi(2) + a * a).sqrt()) / 2.0;
        r / (2.0 * 0.5 * j.max(p))
    };
    // golden-section search on a bracket found by a coarse scan
    let mut best = (0.0, f64::NEG_INFINITY);
    for k in 1..4000 {
        let p = j * 1e-3 * (1.003f64).powi(k);
        let d = decay_of(p);
        if d > best.1 {
            best = (p, d);
        }
    }
    let (mut lo, mut hi) = (best.0 / 1.01, best.0 * 1.01);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let (x1, x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if decay_of(x1) > decay_of(x2) {
            hi = x2
        } else {
            lo = x1
        }
    }
    let want = decay_of(0.5 * (lo + hi));
    let cert = certify(&inp, &CertifySettings::default()).unwrap();
    assert!(cert.certified);
    let got = cert.decay_rate_per_s.unwrap();
    assert!(
        (got - want).abs() <= 1e-4 * want,
        "sdp {got} vs scalar {want}"
    );
}

#[test]
fn negative_proportional_gain_is_not_certified_and_is_diagnosed() {
    let mut inp = crazyflie_b1();
    inp.k_p = [-1e-3, 2e-3, 1e-3];
    let cert = certify(&inp, &CertifySettings::default()).unwrap();
    assert!(!cert.certified);
    assert!(
        cert.bounds(&BoundsQuery {
            e_omega0_rad_s: 1.0,
            theta0_rad: 0.0,
            horizon_s: 1.0
        })
        .is_none()
    );
    let d = cert.diagnosis.unwrap();
    assert!(d.margin < 0.0, "{d:#?}");
    assert_eq!(d.blocks.len(), 5);
    let shares: f64 = d.blocks.iter().map(|b| b.dual_share).sum();
    assert!((shares - 1.0).abs() < 1e-3, "{shares}");
    // the A_e blocks or the coupling block must be what fails, not P_z
    assert_ne!(d.binding_block, "P_z", "{d:#?}");
    // and the positive-gain case has a positive margin
    let d_ok = diagnose(&crazyflie_b1()).unwrap();
    assert!(d_ok.margin > 0.0, "{d_ok:#?}");
}

#[test]
fn a_perturbed_certificate_fails_the_independent_check() {
    let inp = crazyflie_b1();
    let cert = certify(&inp, &CertifySettings::default()).unwrap();
    assert!(cert.certified);
    let (p, bz, mut be) = (cert.p_z.unwrap(), cert.b_z.unwrap(), cert.b_e.unwrap());
    let m = Margins::default();
    let (v, _) = verify_certificate(&inp, &p, &bz, &be, &m).unwrap();
    assert!(v.passed, "{v:#?}");
    // push B_e up past K_P + λK_I on axis 1: (2.41) must fail
    be[0][0] += 2.0 * (inp.k_p[0] + inp.lambda_per_s * inp.k_i[0]);
    let (v, _) = verify_certificate(&inp, &p, &bz, &be, &m).unwrap();
    assert!(!v.passed);
    assert_eq!(v.failed_block.as_deref(), Some("A_e1-B_e"));
    // a P_z with a negative eigenvalue fails on P_z
    let mut p_bad = p;
    p_bad[2][2] = -1e-6;
    let (v, _) = verify_certificate(&inp, &p_bad, &bz, &cert.b_e.unwrap(), &m).unwrap();
    assert!(!v.passed);
    assert_eq!(v.failed_block.as_deref(), Some("P_z"));
    // a strictness margin larger than the certificate's ρ3 rejects it
    let big = Margins {
        rate_kg_m2_s: 10.0 * cert.rhos.unwrap().rho3,
        ..m
    };
    let (v, _) = verify_certificate(&inp, &p, &bz, &cert.b_e.unwrap(), &big).unwrap();
    assert!(!v.passed);
}

#[test]
fn f0_objective_and_oblique_axis_are_certified() {
    let mut inp = crazyflie_b1();
    inp.flip_axis = [1.0, 1.0, 0.0];
    let s = CertifySettings {
        objective: CertificateObjective::MinF0 { gamma0_s: 0.01 },
        ..Default::default()
    };
    let cert = certify(&inp, &s).unwrap();
    assert!(cert.certified, "{cert:#?}");
    let best_decay = certify(&inp, &CertifySettings::default()).unwrap();
    assert!(best_decay.decay_rate_per_s.unwrap() >= cert.decay_rate_per_s.unwrap() * (1.0 - 1e-6));
}

#[test]
fn bad_inputs_are_errors_naming_the_field() {
    let mut inp = crazyflie_b1();
    inp.flip_axis = [0.0; 3];
    let e = certify(&inp, &CertifySettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("flip_axis"), "{e}");
    let mut inp = crazyflie_b1();
    inp.lambda_per_s = -1.0;
    let e = certify(&inp, &CertifySettings::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("lambda_per_s"), "{e}");
}

#[test]
fn inputs_and_outputs_round_trip_through_json() {
    let inp = crazyflie_b1();
    let json = serde_json::to_string(&inp).unwrap();
    let back: CertificateInput = serde_json::from_str(&json).unwrap();
    assert_eq!(back, inp);
    // omega_min_rad_s may be left out
    let short = json.replace(",\"omega_min_rad_s\":0.0", "");
    assert_ne!(short, json);
    assert_eq!(
        serde_json::from_str::<CertificateInput>(&short).unwrap(),
        inp
    );
    let s: CertifySettings =
        serde_json::from_str(r#"{"objective": {"kind": "min_f0", "gamma0_s": 0.02}}"#).unwrap();
    assert_eq!(s.objective, CertificateObjective::MinF0 { gamma0_s: 0.02 });
    let cert = certify(&inp, &CertifySettings::default()).unwrap();
    let text = serde_json::to_string(&cert).unwrap();
    let back: aerobat_lmi::Certificate = serde_json::from_str(&text).unwrap();
    assert_eq!(back, cert);
}
