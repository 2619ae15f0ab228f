//! The workspace's dependency rule, checked on the graph `cargo metadata`
//! resolves: dependencies point one way, from the binary down to the
//! libraries, and the simulator side never knows about HTTP.
//!
//! 1. Each workspace crate depends (with any kind: normal, build or dev) only
//!    on the workspace crates its row of [`RULES`] allows; nothing depends on
//!    a binary crate ([`BINARIES`]). A workspace crate without a row fails
//!    the check: its place in the rule is a decision to write down.
//! 2. Transitively over the non-dev graph (normal and build dependencies),
//!    the crates of [`NO_HTTP`] reach none of [`HTTP_CRATES`] (nor their
//!    `name-*` companions such as `tokio-util` or `tower-http`).

use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// Which workspace crates a workspace crate may depend on.
#[derive(Clone, Copy, Debug)]
pub enum May {
    /// Every workspace crate that is not a binary ([`BINARIES`]).
    AnyLibrary,
    /// These and no other.
    Only(&'static [&'static str]),
}

/// The table of the rule: one row per workspace crate.
pub const RULES: &[(&str, May)] = &[
    ("aerobat", May::AnyLibrary),
    ("aerobat-tools", May::AnyLibrary),
    (
        "aerobat-analysis",
        May::Only(&["aerobat-sim", "aerobat-lmi"]),
    ),
    ("aerobat-render", May::Only(&["aerobat-sim"])),
    ("aerobat-lmi", May::Only(&[])),
    ("aerobat-sim", May::Only(&[])),
];

/// Workspace crates nothing may depend on.
pub const BINARIES: &[&str] = &["aerobat", "aerobat-tools"];

/// Crates that pull in no HTTP, async or database crate, transitively.
pub const NO_HTTP: &[&str] = &["aerobat-sim", "aerobat-lmi", "aerobat-render"];

/// HTTP, async runtime, database and OpenAPI crates.
pub const HTTP_CRATES: &[&str] = &[
    "axum", "tokio", "hyper", "tower", "sqlx", "reqwest", "utoipa",
];

/// One resolved dependency edge between two packages (by name).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    pub from: String,
    pub to: String,
    /// A normal or build dependency (not only a dev-dependency).
    pub non_dev: bool,
}

/// The resolved package graph: the workspace's crates and every edge.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    pub members: BTreeSet<String>,
    pub edges: Vec<Edge>,
}

impl Graph {
    /// The graph of `cargo metadata --format-version 1` (with its `resolve`).
    pub fn from_metadata(meta: &serde_json::Value) -> Result<Graph, String> {
        let packages = meta["packages"].as_array().ok_or("no `packages`")?;
        let mut name_of = BTreeMap::new();
        for p in packages {
            let id = p["id"].as_str().ok_or("package without `id`")?;
            let name = p["name"].as_str().ok_or("package without `name`")?;
            name_of.insert(id, name);
        }
        let name = |id: &serde_json::Value| -> Result<String, String> {
            let id = id.as_str().ok_or("id is not a string")?;
            name_of
                .get(id)
                .map(|n| (*n).to_owned())
                .ok_or_else(|| format!("unknown package id {id}"))
        };
        let members = meta["workspace_members"]
            .as_array()
            .ok_or("no `workspace_members`")?
            .iter()
            .map(name)
            .collect::<Result<_, _>>()?;
        let nodes = meta["resolve"]["nodes"]
            .as_array()
            .ok_or("no `resolve.nodes` (was --no-deps given?)")?;
        let mut edges = Vec::new();
        for node in nodes {
            let from = name(&node["id"])?;
            for dep in node["deps"].as_array().ok_or("node without `deps`")? {
                let kinds = dep["dep_kinds"]
                    .as_array()
                    .ok_or("dep without `dep_kinds`")?;
                // `kind` is null for a normal dependency, "build" or "dev".
                let non_dev = kinds.iter().any(|k| k["kind"].as_str() != Some("dev"));
                edges.push(Edge {
                    from: from.clone(),
                    to: name(&dep["pkg"])?,
                    non_dev,
                });
            }
        }
        Ok(Graph { members, edges })
    }

    /// A shortest non-dev path from `from` to a crate `is_bad` accepts.
    fn non_dev_path(&self, from: &str, is_bad: impl Fn(&str) -> bool) -> Option<Vec<String>> {
        let mut parent: BTreeMap<&str, &str> = BTreeMap::new();
        let mut queue = VecDeque::from([from]);
        while let Some(at) = queue.pop_front() {
            for e in self.edges.iter().filter(|e| e.non_dev && e.from == at) {
                if e.to == from || parent.contains_key(e.to.as_str()) {
                    continue;
                }
                parent.insert(&e.to, at);
                if is_bad(&e.to) {
                    let mut path = vec![e.to.clone()];
                    let mut n = e.to.as_str();
                    while let Some(&p) = parent.get(n) {
                        path.push(p.to_owned());
                        n = p;
                    }
                    path.reverse();
                    return Some(path);
                }
                queue.push_back(&e.to);
            }
        }
        None
    }
}

/// Whether a crate is one of [`HTTP_CRATES`] or a `name-*` companion of one.
pub fn is_http_crate(name: &str) -> bool {
    HTTP_CRATES.iter().any(|h| {
        name == *h
            || name
                .strip_prefix(h)
                .is_some_and(|rest| rest.starts_with(['-', '_']))
    })
}

/// Every breach of the rule, one sentence each (empty: the graph keeps it).
pub fn violations(g: &Graph) -> Vec<String> {
    let mut out = Vec::new();
    let rules: BTreeMap<&str, May> = RULES.iter().copied().collect();
    for m in &g.members {
        if !rules.contains_key(m.as_str()) {
            out.push(format!(
                "workspace crate `{m}` is not in the dependency rule's table: add a row for it \
                 to RULES in tools/src/dependency_rule.rs (the workspace crates it may depend on)"
            ));
        }
    }
    let mut seen = BTreeSet::new();
    for e in &g.edges {
        if !g.members.contains(&e.from)
            || !g.members.contains(&e.to)
            || !seen.insert((&e.from, &e.to))
        {
            continue;
        }
        if BINARIES.contains(&e.to.as_str()) {
            out.push(format!(
                "`{}` depends on `{}`, a binary crate: nothing may depend on it",
                e.from, e.to
            ));
            continue;
        }
        let allowed = match rules.get(e.from.as_str()) {
            None => continue, // reported above
            Some(May::AnyLibrary) => true,
            Some(May::Only(list)) => list.contains(&e.to.as_str()),
        };
        if !allowed {
            out.push(format!(
                "`{}` depends on `{}`, which its row of the dependency rule does not allow",
                e.from, e.to
            ));
        }
    }
    for krate in NO_HTTP {
        if !g.members.contains(*krate) {
            continue;
        }
        if let Some(path) = g.non_dev_path(krate, is_http_crate) {
            out.push(format!(
                "`{krate}` pulls in the HTTP/async/database crate `{}`: {}",
                path.last().map_or("", String::as_str),
                path.join(" → ")
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph(members: &[&str], edges: &[(&str, &str, bool)]) -> Graph {
        Graph {
            members: members.iter().map(|m| (*m).to_owned()).collect(),
            edges: edges
                .iter()
                .map(|&(from, to, non_dev)| Edge {
                    from: from.into(),
                    to: to.into(),
                    non_dev,
                })
                .collect(),
        }
    }

    const MEMBERS: &[&str] = &[
        "aerobat",
        "aerobat-tools",
        "aerobat-render",
        "aerobat-lmi",
        "aerobat-sim",
    ];

    /// The shape of the workspace: binary on top, libraries below.
    const GOOD: &[(&str, &str, bool)] = &[
        ("aerobat", "aerobat-sim", true),
        ("aerobat", "aerobat-lmi", true),
        ("aerobat", "aerobat-render", true),
        ("aerobat", "axum", true),
        ("axum", "tokio", true),
        ("aerobat-tools", "aerobat-render", true),
        ("aerobat-render", "aerobat-sim", true),
        ("aerobat-render", "wgpu", true),
        ("aerobat-sim", "serde", true),
        ("aerobat-sim", "criterion", false),
        ("criterion", "tokio", true),
    ];

    /// The violations of the workspace's shape with `extra` edges added.
    fn with(extra: &[(&str, &str, bool)]) -> Vec<String> {
        let mut edges = GOOD.to_vec();
        edges.extend_from_slice(extra);
        violations(&graph(MEMBERS, &edges))
    }

    #[test]
    fn the_intended_shape_passes_with_or_without_the_analysis_crate() {
        assert_eq!(violations(&graph(MEMBERS, GOOD)), Vec::<String>::new());
        let mut members = MEMBERS.to_vec();
        members.push("aerobat-analysis");
        let mut edges = GOOD.to_vec();
        edges.push(("aerobat-analysis", "aerobat-sim", true));
        edges.push(("aerobat-analysis", "aerobat-lmi", true));
        edges.push(("aerobat", "aerobat-analysis", true));
        assert_eq!(violations(&graph(&members, &edges)), Vec::<String>::new());
    }

    #[test]
    fn an_upward_or_sideways_edge_fails() {
        for (from, to) in [
            ("aerobat-lmi", "aerobat-sim"),
            ("aerobat-sim", "aerobat-render"),
            ("aerobat-render", "aerobat-lmi"),
        ] {
            let v = with(&[(from, to, true)]);
            assert_eq!(v.len(), 1, "{from} → {to}: {v:?}");
            assert!(
                v[0].contains(from) && v[0].contains("does not allow"),
                "{v:?}"
            );
        }
    }

    #[test]
    fn a_dev_dependency_counts_for_workspace_edges() {
        assert_eq!(with(&[("aerobat-sim", "aerobat-lmi", false)]).len(), 1);
    }

    #[test]
    fn nothing_may_depend_on_a_binary() {
        for (from, to) in [
            ("aerobat-render", "aerobat"),
            ("aerobat", "aerobat-tools"),
            ("aerobat-tools", "aerobat"),
        ] {
            let v = with(&[(from, to, false)]);
            assert!(
                v.len() == 1 && v[0].contains("a binary crate"),
                "{from} → {to}: {v:?}"
            );
        }
    }

    #[test]
    fn an_unknown_workspace_crate_asks_for_its_row() {
        let mut members = MEMBERS.to_vec();
        members.push("aerobat-new");
        let v = violations(&graph(&members, GOOD));
        assert!(
            v.len() == 1 && v[0].contains("`aerobat-new`") && v[0].contains("RULES"),
            "{v:?}"
        );
    }

    #[test]
    fn a_transitive_http_crate_under_the_simulator_side_fails_with_its_path() {
        let v = with(&[
            ("serde", "some-glue", true),
            ("some-glue", "tokio-util", true),
        ]);
        // Both aerobat-sim and aerobat-render (through aerobat-sim) reach it.
        assert_eq!(v.len(), 2, "{v:?}");
        assert!(
            v.iter()
                .any(|s| s.contains("aerobat-sim → serde → some-glue → tokio-util")),
            "{v:?}"
        );
        let v = with(&[("aerobat-lmi", "utoipa", true)]);
        assert!(
            v.len() == 1 && v[0].contains("aerobat-lmi → utoipa"),
            "{v:?}"
        );
    }

    #[test]
    fn a_dev_only_http_crate_is_allowed_and_names_need_the_dash() {
        let v = with(&[
            ("aerobat-lmi", "tokio", false),
            ("aerobat-lmi", "towering", true),
        ]);
        assert_eq!(v, Vec::<String>::new());
        assert!(is_http_crate("tower-http") && is_http_crate("sqlx_core"));
        assert!(!is_http_crate("towering") && !is_http_crate("hyperloglog"));
    }
}
