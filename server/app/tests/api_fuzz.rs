//! Property-based fuzzing of request bodies: arbitrary JSON, mutated valid
//! configurations and raw bytes never give a 5xx or a panic, and every
//! error has the API's shape.
// Tests may unwrap (clippy.toml allows it in #[test] fns; this covers the helpers).
#![allow(clippy::unwrap_used)]

mod api_support;

use api_support::*;
use proptest::prelude::*;
use serde_json::{Map, Value, json};

fn arb_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        prop::num::f64::NORMAL.prop_map(Value::from),
        prop_oneof![
            Just(-1.0),
            Just(0.0),
            Just(1e-9),
            Just(1e300),
            Just(-1e300),
            Just(0.5)
        ]
        .prop_map(Value::from),
        "[a-z_0-9 ]{0,12}".prop_map(Value::from),
        Just(Value::from("crazyflie2")),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(("[a-z_]{1,10}", inner), 0..6)
                .prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Paths of every leaf and object in `v`.
fn paths(v: &Value, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    out.push(prefix.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let mut p = prefix.clone();
                p.push(k.clone());
                paths(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let mut p = prefix.clone();
                p.push(i.to_string());
                paths(x, p, out);
            }
        }
        _ => {}
    }
}

fn set(v: &mut Value, path: &[String], new: Value) {
    match path.split_first() {
        None => *v = new,
        Some((k, rest)) => match v {
            Value::Object(m) => {
                if let Some(x) = m.get_mut(k) {
                    set(x, rest, new)
                }
            }
            Value::Array(a) => {
                if let Some(x) = k.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                    set(x, rest, new)
                }
            }
            _ => {}
        },
    }
}

/// A short configuration with one node replaced (or removed when `new` is null).
fn mutated(which: prop::sample::Index, new: Value) -> Value {
    let mut c = quick_config();
    let mut ps = Vec::new();
    paths(&c, Vec::new(), &mut ps);
    let p = which.get(&ps).clone();
    set(&mut c, &p, new);
    c
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap()
}

static STATUSES: std::sync::Mutex<Vec<u16>> = std::sync::Mutex::new(Vec::new());

fn check(a: &Answer) {
    STATUSES.lock().unwrap().push(a.status.as_u16());
    assert!(
        a.status.as_u16() < 500,
        "{}: {}",
        a.status,
        String::from_utf8_lossy(&a.body)
    );
    if a.status.as_u16() >= 400 {
        let v = a.json();
        assert_eq!(v["error"]["status"], a.status.as_u16());
        assert!(v["error"]["message"].is_string());
    }
}

const ENDPOINTS: &[(&str, &str)] = &[
    ("POST", "/api/simulate"),
    ("POST", "/api/flapping/simulate"),
    ("POST", "/api/maneuvers/check"),
    ("POST", "/api/presets"),
    ("POST", "/api/presets/import"),
    ("PUT", "/api/presets/AAAAAAAAAAAA"),
    ("POST", "/api/presets/AAAAAAAAAAAA/fork"),
];

/// Runs `cases` cases of `strategy` against one app (one database).
fn fuzz<S: Strategy>(
    cases: u32,
    strategy: S,
    f: impl Fn(&axum::Router, S::Value) -> std::pin::Pin<Box<dyn std::future::Future<Output = ()> + '_>>,
) {
    let rt = rt();
    let app = rt.block_on(test_app());
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    runner
        .run(&strategy, |v| {
            rt.block_on(f(&app, v));
            Ok(())
        })
        .unwrap();
}

#[test]
fn arbitrary_json_bodies_never_5xx() {
    fuzz(128, (arb_json(), 0..ENDPOINTS.len()), |app, (body, e)| {
        Box::pin(async move {
            let (m, p) = ENDPOINTS[e];
            check(&call_json(app, m, p, &body, &[("authorization", "Bearer x")]).await);
            // Wrapped where a config is expected, too.
            let wrapped =
                json!({"config": body, "title": "t", "vehicle": "crazyflie2", "maneuver": body});
            check(&call_json(app, m, p, &wrapped, &[]).await);
        })
    });
}

#[test]
fn mutated_configs_never_5xx() {
    let rate = prop_oneof![
        Just(None),
        Just(Some(json!(100))),
        Just(Some(json!(-5))),
        Just(Some(json!("x")))
    ];
    fuzz(
        128,
        (any::<prop::sample::Index>(), arb_json(), rate),
        |app, (which, new, rate)| {
            Box::pin(async move {
                let c = mutated(which, new);
                let mut body = json!({"config": c, "max_points": 100});
                if let Some(r) = rate {
                    body["telemetry_rate_hz"] = r;
                }
                check(&call_json(app, "POST", "/api/simulate", &body, &[]).await);
                check(
                    &call_json(
                        app,
                        "POST",
                        "/api/presets",
                        &json!({"title": "fuzz", "config": c}),
                        &[],
                    )
                    .await,
                );
                let m = json!({"vehicle": c.get("vehicle").cloned().unwrap_or(Value::Null), "maneuver": c.get("maneuver").cloned().unwrap_or(Value::Null), "flight": c.get("flight").cloned().unwrap_or(Value::Null)});
                check(&call_json(app, "POST", "/api/maneuvers/check", &m, &[]).await);
            })
        },
    );
    let s = STATUSES.lock().unwrap();
    let ok = s.iter().filter(|x| **x < 300).count();
    eprintln!("{} requests, {ok} answered 2xx", s.len());
    assert!(
        ok > 0,
        "no mutated config was valid: the fuzzing only reached validation"
    );
}

/// A short flapping-wing configuration (the Bee+ position hold shortened
/// to a take-off and a hover).
fn quick_flapper() -> Value {
    let p = format!(
        "{}/../../assets/presets/flapping/beeplus-position-hold.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut c: Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    c["plan"]["segments"] = json!([
        {"kind": "takeoff", "altitude_m": 0.1, "duration_s": 0.3},
        {"kind": "hover", "duration_s": 0.3},
        {"kind": "flip", "rotation": {"axis": [1.0, 0.0, 0.0], "theta_g_rad": [2.0, 2.28, 2.0], "omega_max_rad_s": 40.0},
         "climb_s": 0.1, "climb_thrust_fraction": 1.0, "flip_thrust_fraction": 0.5, "recover_s": 0.3}
    ]);
    c
}

static FLAPPING_OK: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

#[test]
fn mutated_flapping_configs_never_5xx() {
    fuzz(
        128,
        (any::<prop::sample::Index>(), arb_json()),
        |app, (which, new)| {
            Box::pin(async move {
                let mut c = quick_flapper();
                let mut ps = Vec::new();
                paths(&c, Vec::new(), &mut ps);
                let p = which.get(&ps).clone();
                set(&mut c, &p, new);
                let body = json!({"config": c, "max_points": 100});
                let a = call_json(app, "POST", "/api/flapping/simulate", &body, &[]).await;
                check(&a);
                if a.status.as_u16() < 300 {
                    FLAPPING_OK.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                }
            })
        },
    );
    let ok = FLAPPING_OK.load(std::sync::atomic::Ordering::Relaxed);
    assert!(ok > 0, "no mutated flapping-wing config was valid");
}

#[test]
fn raw_bytes_never_5xx() {
    fuzz(
        128,
        (
            prop::collection::vec(any::<u8>(), 0..256),
            0..ENDPOINTS.len(),
        ),
        |app, (bytes, e)| {
            Box::pin(async move {
                let (m, p) = ENDPOINTS[e];
                check(&call(app, m, p, Some(&bytes), &[]).await);
            })
        },
    );
}

#[test]
fn query_strings_never_5xx() {
    fuzz(128, "[a-z=&%0-9_.-]{0,40}", |app, q| {
        Box::pin(async move {
            for p in ["/api/presets", "/api/controllers"] {
                check(&call(app, "GET", &format!("{p}?{q}"), None, &[]).await);
            }
        })
    });
}
