//! The crate boundary this crate exists for: `aerobat-lmi` (numerics) and
//! `aerobat-sim` (the simulator) never depend on each other, what needs both
//! is here, and here is no I/O, async or UI stack.

fn dependencies(manifest: &str) -> Vec<String> {
    let t: toml::Table = toml::from_str(manifest).expect("a Cargo manifest");
    t.get("dependencies")
        .and_then(toml::Value::as_table)
        .map(|d| d.keys().cloned().collect())
        .unwrap_or_default()
}

#[test]
fn lmi_and_sim_stay_apart_and_the_glue_stays_pure() {
    let own = dependencies(include_str!("../Cargo.toml"));
    let lmi = dependencies(include_str!("../../lmi/Cargo.toml"));
    let sim = dependencies(include_str!("../../sim/Cargo.toml"));
    assert!(own.iter().any(|d| d == "aerobat-sim"), "{own:?}");
    assert!(own.iter().any(|d| d == "aerobat-lmi"), "{own:?}");
    assert!(!lmi.iter().any(|d| d.starts_with("aerobat")), "{lmi:?}");
    assert!(!sim.iter().any(|d| d.starts_with("aerobat")), "{sim:?}");
    for forbidden in [
        "aerobat",
        "aerobat-render",
        "tokio",
        "axum",
        "sqlx",
        "wgpu",
        "clap",
        "hyper",
        "tracing",
    ] {
        assert!(
            !own.iter().any(|d| d == forbidden),
            "aerobat-analysis must not depend on {forbidden}"
        );
    }
}
