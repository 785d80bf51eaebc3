//! The modules of `env/src` form a layered DAG: every `crate::` path in a
//! module's code (tests excluded) names a module on its own floor or below, and
//! no two modules import each other, directly or round a longer loop.
//!
//! The floors, ground first, are [`LAYERS`]. A new top-level module must be
//! given a floor here; the test fails naming the module, the forbidden edge with
//! the file and line that makes it, or the cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The floors of `env/src`, ground floor first. The ground floor is plain
/// vocabulary (geometry, actions, the catalog); each floor may import its own
/// and the floors below it, never a floor above.
const LAYERS: &[&[&str]] = &[
    &["geom", "action", "catalog"],
    &["world", "subgoal"],
    &["physics", "render"],
    &["scene", "rules"],
    &["interact"],
    &["sim", "task"],
    &["expert", "dialog"],
    &["benchmark"],
    &["episode"],
];

/// One import: from module, to module, where.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Edge {
    from: String,
    to: String,
    file: String,
    line: usize,
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file below `dir`, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            out.extend(files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

/// The top-level modules: files and folders of `src` except `lib.rs`.
fn modules() -> BTreeSet<String> {
    fs::read_dir(src())
        .expect("env/src")
        .map(|e| e.expect("an entry").path())
        .filter_map(|p| {
            let name = p.file_stem()?.to_str()?.to_string();
            (p.is_dir() || p.extension().is_some_and(|x| x == "rs")).then_some(name)
        })
        .filter(|n| n != "lib")
        .collect()
}

/// Whether a file holds only tests (`tests.rs`, `*_tests.rs`, files under `tests/`).
fn is_test_file(rel: &Path) -> bool {
    let name = rel.file_name().and_then(|n| n.to_str()).unwrap_or("");
    name == "tests.rs"
        || name.ends_with("_tests.rs")
        || rel
            .parent()
            .is_some_and(|p| p.components().any(|c| c.as_os_str() == "tests"))
}

/// The code of a file: comments and string literals blanked (newlines kept, so
/// line numbers hold), cut at the first `#[cfg(test)]` (tests come last).
fn code(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            while i < b.len() && !b[i..].starts_with(b"*/") {
                if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                } else if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A char literal ('x' or an escape); lifetimes have no closing quote.
            i += 1;
            while i < b.len() && b[i] != b'\'' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    match out.find("#[cfg(test)]") {
        Some(k) => out[..k].to_string(),
        None => out,
    }
}

fn ident_at(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The first path segments named after each `crate::` (in `use crate::{a, b::c}`,
/// each of `a` and `b`), with their line numbers.
fn crate_paths(code: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        let line = code[..at].matches('\n').count() + 1;
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0usize;
            let mut item_start = true;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && (c.is_alphanumeric() || c == '_') => {
                        out.push((ident_at(&group[k..]).to_string(), line));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push((ident_at(rest).to_string(), line));
        }
    }
    out
}

/// Root re-exports of `lib.rs`: `pub use module::{A, B}` maps `A` and `B` to `module`.
fn root_names(mods: &BTreeSet<String>) -> BTreeMap<String, String> {
    let lib = fs::read_to_string(src().join("lib.rs")).expect("lib.rs");
    let lib = code(&lib);
    let mut out = BTreeMap::new();
    for stmt in lib.split(';') {
        let Some(rest) = stmt.trim().strip_prefix("pub use ") else {
            continue;
        };
        let module = ident_at(rest).to_string();
        if !mods.contains(&module) {
            continue;
        }
        let names = rest.rsplit("::").next().unwrap_or("");
        for n in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            let n = n.trim();
            if !n.is_empty() {
                out.insert(n.to_string(), module.clone());
            }
        }
    }
    out
}

fn edges() -> Vec<Edge> {
    let mods = modules();
    let roots = root_names(&mods);
    let mut out = BTreeSet::new();
    let base = src();
    for path in files(&base) {
        let rel = path.strip_prefix(&base).expect("under src").to_path_buf();
        let from = rel
            .components()
            .next()
            .and_then(|c| Path::new(c.as_os_str()).file_stem())
            .and_then(|s| s.to_str())
            .unwrap_or("")
            .to_string();
        if from == "lib" || is_test_file(&rel) {
            continue;
        }
        let text = fs::read_to_string(&path).expect("a source file");
        for (name, line) in crate_paths(&code(&text)) {
            let to = if mods.contains(&name) {
                name
            } else if let Some(m) = roots.get(&name) {
                m.clone()
            } else {
                continue;
            };
            if to != from {
                out.insert(Edge {
                    from: from.clone(),
                    to,
                    file: format!("env/src/{}", rel.display()),
                    line,
                });
            }
        }
    }
    out.into_iter().collect()
}

fn floor_of(m: &str) -> Option<usize> {
    LAYERS.iter().position(|f| f.contains(&m))
}

/// A cycle of the module graph, if there is one (as a closed path of modules).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // 0 = unseen, 1 = on the current path, 2 = done.
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_string(), 1);
        path.push(m.to_string());
        for n in graph.get(m).into_iter().flatten() {
            match state.get(n.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == n).unwrap_or(0);
                    let mut cycle = path[start..].to_vec();
                    cycle.push(n.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(n, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(m, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn where_(es: &[Edge], from: &str, to: &str) -> String {
    es.iter()
        .filter(|e| e.from == from && e.to == to)
        .map(|e| format!("{}:{}", e.file, e.line))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn every_module_has_a_floor() {
    let unplaced: Vec<String> = modules()
        .into_iter()
        .filter(|m| floor_of(m).is_none())
        .collect();
    assert!(
        unplaced.is_empty(),
        "modules with no floor in LAYERS (env/tests/layers.rs): {unplaced:?}"
    );
    let listed: Vec<&str> = LAYERS.iter().flat_map(|f| f.iter().copied()).collect();
    let mods = modules();
    let gone: Vec<&&str> = listed.iter().filter(|m| !mods.contains(**m)).collect();
    assert!(
        gone.is_empty(),
        "LAYERS names modules that do not exist: {gone:?}"
    );
}

#[test]
fn the_module_imports_form_a_layered_dag() {
    let es = edges();
    assert!(
        es.iter().any(|e| e.from == "sim" && e.to == "world"),
        "the scan found no sim -> world import: the parser is broken"
    );
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for e in &es {
        graph
            .entry(e.from.clone())
            .or_default()
            .insert(e.to.clone());
    }
    if let Some(cycle) = find_cycle(&graph) {
        let hops: Vec<String> = cycle
            .windows(2)
            .map(|w| format!("{} -> {} ({})", w[0], w[1], where_(&es, &w[0], &w[1])))
            .collect();
        panic!(
            "import cycle in env/src: {}\n  {}",
            cycle.join(" -> "),
            hops.join("\n  ")
        );
    }
    let upward: Vec<String> = es
        .iter()
        .filter(|e| match (floor_of(&e.from), floor_of(&e.to)) {
            (Some(a), Some(b)) => b > a,
            _ => false,
        })
        .map(|e| {
            format!(
                "{} (floor {}) imports {} (floor {}) at {}:{}",
                e.from,
                floor_of(&e.from).unwrap_or(0),
                e.to,
                floor_of(&e.to).unwrap_or(0),
                e.file,
                e.line
            )
        })
        .collect();
    assert!(
        upward.is_empty(),
        "imports from a lower floor to a higher one:\n  {}",
        upward.join("\n  ")
    );
}

#[test]
fn the_scanner_reads_grouped_uses_and_ignores_comments_strings_and_tests() {
    let text = "use crate::{world::World, geom::{Vec3, Aabb}};\n\
                // crate::episode in a comment\n\
                let s = \"crate::benchmark\";\n\
                let c = '\"'; let x = crate::sim::MAX_STEPS;\n\
                #[cfg(test)]\nmod tests { use crate::expert; }\n";
    let names: Vec<(String, usize)> = crate_paths(&code(text));
    assert_eq!(
        names,
        vec![
            ("world".to_string(), 1),
            ("geom".to_string(), 1),
            ("sim".to_string(), 4)
        ]
    );
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (a, b) in [("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")] {
        g.entry(a.into()).or_default().insert(b.into());
    }
    assert_eq!(
        find_cycle(&g),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    g.get_mut("c").map(|s| s.remove("a"));
    assert_eq!(find_cycle(&g), None);
}
