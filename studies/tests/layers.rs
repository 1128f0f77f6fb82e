//! The crate's modules form layers (the module doc of `src/lib.rs` names them): a module imports
//! only from its own layer or the ones below, and the imports have no cycle. This test reads the
//! sources under `src/` (not the binary), builds the graph of module imports (`crate::x` paths,
//! including `use crate::{x, y::z}` groups; comments are left out) and fails naming each edge
//! that goes up, and any cycle.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, bottom first; each lists its top-level modules (a folder such as `figures/` is one
/// module). The same order as `src/lib.rs`'s module doc.
const LAYERS: &[(&str, &[&str])] = &[
    (
        "foundation",
        &["hash", "case_key", "status", "reference", "frames"],
    ),
    (
        "study files",
        &["scene", "presets", "report_spec", "study", "builtin"],
    ),
    ("cases", &["case_dir", "case", "guard", "plan", "slurm"]),
    ("runs", &["runner"]),
    ("tables", &["results", "markdown"]),
    ("figures", &["figures"]),
    ("report", &["findings", "report"]),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "bin") {
                rust_files(&p, out);
            }
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The source without `//` comments (line, doc and module-doc comments alike).
fn without_comments(text: &str) -> String {
    text.lines()
        .map(|line| line.find("//").map_or(line, |i| &line[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The first path segment of each item of a `{...}` group (`a, b::c, d::{e, f}` → a, b, d).
fn group_heads(group: &str) -> Vec<String> {
    let (mut depth, mut item, mut heads) = (0, String::new(), Vec::new());
    for ch in group.chars().chain([',']) {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                let head: String = item
                    .trim()
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !head.is_empty() {
                    heads.push(head);
                }
                item.clear();
                continue;
            }
            _ => {}
        }
        item.push(ch);
    }
    heads
}

/// The modules that `text` reaches through `crate::` paths, with the line of each first use.
fn imports(text: &str) -> BTreeMap<String, usize> {
    let mut found = BTreeMap::new();
    for (at, _) in text.match_indices("crate::") {
        let line = text[..at].matches('\n').count() + 1;
        let rest = &text[at + "crate::".len()..];
        let names = if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let end = group
                .char_indices()
                .find(|&(_, c)| {
                    depth += match c {
                        '{' => 1,
                        '}' => -1,
                        _ => 0,
                    };
                    depth == 0
                })
                .map_or(group.len(), |(i, _)| i);
            group_heads(&group[..end])
        } else {
            vec![
                rest.chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect(),
            ]
        };
        for name in names {
            found.entry(name).or_insert(line);
        }
    }
    found
}

#[test]
fn modules_import_only_from_their_layer_or_below() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let layer_of: BTreeMap<&str, usize> = LAYERS
        .iter()
        .enumerate()
        .flat_map(|(k, (_, mods))| mods.iter().map(move |m| (*m, k)))
        .collect();

    // Every module lib.rs declares is in a layer, and every listed module exists.
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let declared: BTreeSet<&str> = lib
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';'))
        .collect();
    let listed: BTreeSet<&str> = layer_of.keys().copied().collect();
    assert_eq!(
        declared, listed,
        "the modules of src/lib.rs and the layers of this test (and of lib.rs's doc) differ"
    );

    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut edges: BTreeMap<&str, BTreeMap<String, String>> = BTreeMap::new();
    for file in &files {
        let rel = file.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if top == "lib" {
            continue;
        }
        let module = *layer_of
            .keys()
            .find(|m| **m == top)
            .unwrap_or_else(|| panic!("{}: module `{top}` is in no layer", rel.display()));
        let text = without_comments(&std::fs::read_to_string(file).unwrap());
        for (target, line) in imports(&text) {
            if target != module && layer_of.contains_key(target.as_str()) {
                edges
                    .entry(module)
                    .or_default()
                    .entry(target)
                    .or_insert_with(|| format!("src/{}:{line}", rel.display()));
            }
        }
    }
    assert!(
        edges.values().map(BTreeMap::len).sum::<usize>() > 20,
        "the import graph looks empty: {edges:?}"
    );

    let mut upward = Vec::new();
    for (from, targets) in &edges {
        for (to, at) in targets {
            let (lf, lt) = (layer_of[from], layer_of[to.as_str()]);
            if lt > lf {
                upward.push(format!(
                    "{at}: `{from}` ({}) imports `{to}` ({}), a higher layer",
                    LAYERS[lf].0, LAYERS[lt].0
                ));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports that go up:\n{}",
        upward.join("\n")
    );

    // No cycle within a layer either: repeatedly remove modules that import no remaining one.
    let mut left: BTreeSet<&str> = listed.clone();
    loop {
        let leaf = left.iter().copied().find(|m| {
            edges
                .get(m)
                .is_none_or(|t| t.keys().all(|to| !left.contains(to.as_str())))
        });
        match leaf {
            Some(m) => {
                left.remove(m);
            }
            None => break,
        }
    }
    assert!(
        left.is_empty(),
        "modules that import each other in a cycle: {left:?} ({:?})",
        left.iter()
            .map(|m| (m, edges.get(m).map(|t| t.keys().collect::<Vec<_>>())))
            .collect::<Vec<_>>()
    );
}

/// The parser finds a group's heads and a plain path, and skips comments.
#[test]
fn imports_are_read_from_groups_and_paths() {
    let text = without_comments(
        "use crate::{a, b::{c, d}, e::f};\nlet x = crate::g::h();\n// crate::hidden\n",
    );
    let found: Vec<String> = imports(&text).into_keys().collect();
    assert_eq!(found, ["a", "b", "e", "g"]);
}
