//! The dependency rule (tools/src/dependency_rule.rs) on the graph that
//! `cargo metadata` resolves for this workspace. The HTTP, async and
//! database crates (axum, tokio, hyper, tower, sqlx, reqwest) stay out of
//! the simulator side transitively; utoipa, a schema description crate
//! with no I/O, is allowed there only as an optional dependency (the
//! libraries' `openapi` feature, enabled by the server) and only while its
//! own tree pulls in none of those crates.

use aerobat_tools::dependency_rule::{Graph, is_http_crate, violations};

fn cargo() -> std::process::Command {
    std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// The host's target triple (`host:` of `cargo -vV`).
fn host() -> String {
    let out = cargo().arg("-vV").output().expect("cargo -vV runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .expect("cargo -vV names the host")
        .trim()
        .to_owned()
}

/// The resolved graph for the host platform: dependencies of other targets
/// (wgpu's WebAssembly ones, say) are not built here and are left out.
fn workspace_graph() -> Graph {
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.toml");
    let out = cargo()
        .args([
            "metadata",
            "--format-version",
            "1",
            "--manifest-path",
            manifest,
        ])
        .args(["--filter-platform", &host()])
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    Graph::from_metadata(&meta).expect("cargo metadata has the resolved graph")
}

#[test]
fn the_workspace_keeps_the_dependency_rule() {
    let g = workspace_graph();
    for m in [
        "aerobat",
        "aerobat-sim",
        "aerobat-lmi",
        "aerobat-render",
        "aerobat-tools",
    ] {
        assert!(
            g.members.contains(m),
            "workspace member {m} missing: {:?}",
            g.members
        );
    }
    let v = violations(&g);
    assert!(v.is_empty(), "dependency rule broken:\n{}", v.join("\n"));
}

/// The graph the check walks is the real one: the binary does reach the
/// HTTP crates (so a library that did would be seen), and the dev-only and
/// the non-dev edges are told apart.
#[test]
fn the_parsed_graph_sees_the_binarys_http_crates_and_the_kinds() {
    let g = workspace_graph();
    let direct = |from: &str, to: &str| g.edges.iter().find(|e| e.from == from && e.to == to);
    assert!(direct("aerobat", "axum").is_some_and(|e| e.non_dev));
    assert!(direct("aerobat", "tokio").is_some_and(|e| e.non_dev));
    assert!(
        g.edges
            .iter()
            .any(|e| e.from == "aerobat" && is_http_crate(&e.to))
    );
    assert!(direct("aerobat-render", "aerobat-sim").is_some_and(|e| e.non_dev));
    assert!(direct("aerobat-sim", "criterion").is_some_and(|e| !e.non_dev));
    // The server enables the libraries' `openapi` feature: the optional
    // edge to utoipa is in the graph and is seen as optional.
    assert!(direct("aerobat-sim", "utoipa").is_some_and(|e| e.non_dev && e.optional));
    assert!(direct("aerobat", "utoipa").is_some_and(|e| !e.optional));
}
