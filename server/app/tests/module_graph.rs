//! The modules of the `aerobat` crate import one way: `cli` (the clap tree
//! and exit codes) → `commands` → `server`, and no module imports one that
//! imports it back. The graph is read from the `crate::`/`super::` paths in
//! the code (comments and test modules left out).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/src");

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src is readable") {
        let p = e.expect("a directory entry").path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// `src/server/routes/mod.rs` → `["server", "routes"]`, `src/lib.rs` → `[]`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file
        .strip_prefix(SRC)
        .expect("a file under src")
        .with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into()).collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

fn is_module(path: &[String]) -> bool {
    let base: PathBuf = path.iter().fold(PathBuf::from(SRC), |p, s| p.join(s));
    base.with_extension("rs").is_file() || base.join("mod.rs").is_file()
}

/// The code of a file without comments and without its `#[cfg(test)]` module.
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every module path named after `crate::` or `super::` (braces expanded one level).
fn imports(module: &[String], code: &str) -> BTreeSet<Vec<String>> {
    let mut out = BTreeSet::new();
    let parent = module[..module.len().saturating_sub(1)].to_vec();
    for (root, base) in [("crate::", Vec::new()), ("super::", parent)] {
        let mut rest = code;
        while let Some(i) = rest.find(root) {
            rest = &rest[i + root.len()..];
            let tail: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || "_:{}, \n".contains(*c))
                .collect();
            let heads: Vec<String> = if let Some(inner) = tail.strip_prefix('{') {
                let inner = inner.split('}').next().unwrap_or("");
                inner.split(',').map(|s| s.trim().to_string()).collect()
            } else {
                vec![
                    tail.split(['{', ',', ' ', '\n'])
                        .next()
                        .unwrap_or("")
                        .to_string(),
                ]
            };
            for h in heads {
                let mut path = base.clone();
                let mut best = None;
                for seg in h.split("::").filter(|s| !s.is_empty()) {
                    path.push(seg.to_string());
                    if is_module(&path) {
                        best = Some(path.clone());
                    } else {
                        break;
                    }
                }
                if let Some(b) = best {
                    out.insert(b);
                }
            }
        }
    }
    out
}

fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut files = Vec::new();
    rust_files(Path::new(SRC), &mut files);
    let mut g = BTreeMap::new();
    for f in files {
        let m = module_of(&f);
        let text = std::fs::read_to_string(&f).expect("a source file");
        let mut deps = imports(&m, &code(&text));
        // A module naming its own ancestors or descendants is its tree, not an edge.
        deps.retain(|d| !d.starts_with(&m) && !m.starts_with(d));
        g.insert(m, deps);
    }
    g
}

/// Does `from` reach `to` through the graph? Edges go to a module and
/// everything under it (`crate::server::x` reaches what `server::x` imports).
fn reaches(
    g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
    from: &[String],
    to: &[String],
) -> bool {
    let mut seen = BTreeSet::new();
    let mut stack = vec![from.to_vec()];
    while let Some(m) = stack.pop() {
        if !seen.insert(m.clone()) {
            continue;
        }
        for d in g.get(&m).into_iter().flatten() {
            if d.starts_with(to) {
                return true;
            }
            stack.push(d.clone());
        }
    }
    false
}

fn m(path: &str) -> Vec<String> {
    path.split("::").map(str::to_string).collect()
}

#[test]
fn modules_import_one_way() {
    let g = graph();
    assert!(g.len() > 20, "{g:?}");
    // The graph is read: cli reaches commands, commands reach server.
    assert!(reaches(&g, &m("cli"), &m("commands")));
    assert!(reaches(&g, &m("commands::serve"), &m("server")));
    // The named directions.
    for module in g
        .keys()
        .filter(|k| k.first().is_some_and(|s| s == "server"))
    {
        for other in [m("cli"), m("commands")] {
            assert!(!reaches(&g, module, &other), "{module:?} imports {other:?}");
        }
    }
    for module in g
        .keys()
        .filter(|k| k.first().is_some_and(|s| s == "commands"))
    {
        assert!(!reaches(&g, module, &m("cli")), "{module:?} imports cli");
    }
    // No cycles at all.
    for (a, deps) in &g {
        for b in deps {
            assert!(
                !reaches(&g, b, a),
                "cycle: {a:?} imports {b:?}, which imports {a:?} back"
            );
        }
    }
}
