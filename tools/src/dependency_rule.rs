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
//! 3. The schema-description crates of [`OPTIONAL_ONLY`] (utoipa and its
//!    `utoipa-gen` macros) reach the crates of [`NO_HTTP`] only as an
//!    optional dependency of the workspace crate itself (its `openapi`
//!    feature, which only the server enables). utoipa describes types as
//!    OpenAPI schemas and does no I/O; its own dependency tree is walked by
//!    rule 2 like any other, so it stays allowed only while it pulls in no
//!    HTTP, async or database crate.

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

/// HTTP, async runtime and database crates.
pub const HTTP_CRATES: &[&str] = &["axum", "tokio", "hyper", "tower", "sqlx", "reqwest"];

/// Crates (and `name-*` companions) the [`NO_HTTP`] crates may use only as an
/// optional dependency of their own (rule 3).
pub const OPTIONAL_ONLY: &[&str] = &["utoipa"];

/// One resolved dependency edge between two packages (by name).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edge {
    pub from: String,
    pub to: String,
    /// A normal or build dependency (not only a dev-dependency).
    pub non_dev: bool,
    /// Declared `optional = true` by `from` (behind one of its features).
    pub optional: bool,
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
        // (package, dependency name) declared optional (not as a dev-dependency).
        let mut optional = BTreeSet::new();
        for p in packages {
            let id = p["id"].as_str().ok_or("package without `id`")?;
            let name = p["name"].as_str().ok_or("package without `name`")?;
            name_of.insert(id, name);
            for d in p["dependencies"].as_array().into_iter().flatten() {
                if d["optional"].as_bool() == Some(true)
                    && d["kind"].as_str() != Some("dev")
                    && let Some(dep) = d["name"].as_str()
                {
                    optional.insert((name.to_owned(), dep.to_owned()));
                }
            }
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
                let to = name(&dep["pkg"])?;
                edges.push(Edge {
                    optional: optional.contains(&(from.clone(), to.clone())),
                    from: from.clone(),
                    to,
                    non_dev,
                });
            }
        }
        Ok(Graph { members, edges })
    }

    /// The non-dev edges reachable from `from`, each with the path to its start.
    fn non_dev_edges(&self, from: &str) -> Vec<(&Edge, Vec<String>)> {
        let mut path_to: BTreeMap<&str, Vec<String>> =
            BTreeMap::from([(from, vec![from.to_owned()])]);
        let mut queue = VecDeque::from([from]);
        let mut out = Vec::new();
        while let Some(at) = queue.pop_front() {
            let here = path_to.get(at).cloned().unwrap_or_default();
            for e in self.edges.iter().filter(|e| e.non_dev && e.from == at) {
                out.push((e, here.clone()));
                if !path_to.contains_key(e.to.as_str()) {
                    let mut p = here.clone();
                    p.push(e.to.clone());
                    path_to.insert(&e.to, p);
                    queue.push_back(&e.to);
                }
            }
        }
        out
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

/// Whether a crate is one of [`OPTIONAL_ONLY`] or a `name-*` companion of one.
pub fn is_optional_only(name: &str) -> bool {
    OPTIONAL_ONLY.iter().any(|h| {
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
        for (e, path) in g.non_dev_edges(krate) {
            let allowed = is_optional_only(&e.from) || (e.optional && g.members.contains(&e.from));
            if is_optional_only(&e.to) && !allowed {
                out.push(format!(
                    "`{krate}` reaches `{}` other than as an optional dependency of a workspace \
                     crate: {} → {}",
                    e.to,
                    path.join(" → "),
                    e.to
                ));
            }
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
                    optional: false,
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
    }

    /// `GOOD` plus an optional `aerobat-sim → utoipa` (its `openapi` feature)
    /// and `extra`.
    fn with_schema_crate(extra: &[(&str, &str, bool)]) -> Vec<String> {
        let mut g = graph(MEMBERS, GOOD);
        g.edges.push(Edge {
            from: "aerobat-sim".into(),
            to: "utoipa".into(),
            non_dev: true,
            optional: true,
        });
        g.edges.push(Edge {
            from: "utoipa".into(),
            to: "utoipa-gen".into(),
            non_dev: true,
            optional: false,
        });
        g.edges.extend(graph(&[], extra).edges);
        violations(&g)
    }

    #[test]
    fn utoipa_is_allowed_only_as_an_optional_dependency_without_http_below_it() {
        assert_eq!(with_schema_crate(&[]), Vec::<String>::new());
        // Required, not optional: refused, with the path.
        let v = with(&[("aerobat-lmi", "utoipa", true)]);
        assert!(
            v.len() == 1 && v[0].contains("aerobat-lmi → utoipa") && v[0].contains("optional"),
            "{v:?}"
        );
        // Through another crate: refused.
        let v = with(&[("aerobat-sim", "glue", true), ("glue", "utoipa-gen", true)]);
        assert!(
            v.len() == 2
                && v.iter()
                    .any(|s| s.contains("aerobat-sim → glue → utoipa-gen")),
            "{v:?}"
        );
        // utoipa pulling an HTTP crate: refused by rule 2 (sim and render reach it).
        let v = with_schema_crate(&[("utoipa", "axum", true)]);
        assert!(
            v.len() == 2 && v.iter().any(|s| s.contains("aerobat-sim → utoipa → axum")),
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
