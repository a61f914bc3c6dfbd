//! The module layering of `mace-sim`: no module uses one above it, so there is no import
//! circle, and `ARCHITECTURE.md` lists the layers as they are.
//!
//! Read from the sources: every `crate::` path (code and doc links alike, tests aside) names
//! the top-level module it leads to, a name re-exported at the crate root counting as the
//! module it comes from. `ARCHITECTURE.md` holds the layers, lowest first, in the fenced block
//! after the line `mace-sim layers`; a module may use only modules on lower lines.

use petgraph::algo::tarjan_scc;
use petgraph::graphmap::DiGraphMap;
use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Module → the modules its `crate::` paths lead to (itself left out).
type Uses = BTreeMap<String, BTreeSet<String>>;

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `text` without its inline test modules (`#[cfg(test)]` then `mod name {` at the start of
/// a line, up to the `}` that closes it at the start of a line), and the names of test
/// modules it declares as files (`#[cfg(test)]` then `mod name;`).
fn without_tests(text: &str) -> (String, Vec<String>) {
    let mut kept = String::new();
    let mut test_files = Vec::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        if line == "#[cfg(test)]"
            && let Some(next) = lines.peek().copied()
        {
            if let Some(name) = next.strip_prefix("mod ").and_then(|s| s.strip_suffix(';')) {
                test_files.push(name.trim().to_string());
                lines.next();
                continue;
            }
            if next.starts_with("mod ") && next.ends_with('{') {
                for inner in lines.by_ref() {
                    if inner == "}" {
                        break;
                    }
                }
                continue;
            }
        }
        kept.push_str(line);
        kept.push('\n');
    }
    (kept, test_files)
}

/// The first path segment after each `crate::` in `text` (each item of a `crate::{…}`
/// group, nested groups included only by their own first segment).
fn crate_paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(k) = rest.find("crate::") {
        let before = rest[..k].chars().next_back();
        rest = &rest[k + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // `mace_sim_crate::` or the like
        }
        if let Some(group) = rest.strip_prefix('{') {
            // Each item's first segment: the word before its first `::`, `,` or `}`.
            let mut depth = 0usize;
            let mut item = String::new();
            let mut reading = true;
            for c in group.chars() {
                if depth == 0 && reading && (c.is_alphanumeric() || c == '_') {
                    item.push(c);
                    continue;
                }
                if !item.is_empty() {
                    out.push(std::mem::take(&mut item));
                }
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => reading = true,
                    c if c.is_whitespace() => {}
                    _ if depth == 0 => reading = false,
                    _ => {}
                }
            }
        } else {
            let name: String =
                rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !name.is_empty() {
                out.push(name);
            }
        }
    }
    out
}

/// Names re-exported at the crate root (`pub use module::{A, B};`) → their module.
fn root_reexports(lib: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    let mut text = lib;
    while let Some(k) = text.find("pub use ") {
        text = &text[k + "pub use ".len()..];
        let end = text.find(';').unwrap();
        let stmt: String = text[..end].split_whitespace().collect();
        let (module, names) = stmt.split_once("::").unwrap();
        let names = names.trim_start_matches('{').trim_end_matches('}');
        for name in names.split(',').filter(|n| !n.is_empty()) {
            let last = name.rsplit("::").next().unwrap();
            map.insert(last.to_string(), module.to_string());
        }
    }
    map
}

/// Each top-level module of the crate and the modules it uses.
fn module_uses() -> Uses {
    let src = src_dir();
    let lib = fs::read_to_string(src.join("lib.rs")).unwrap();
    let reexports = root_reexports(&lib);
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut test_files: BTreeSet<PathBuf> = BTreeSet::new();
    let mut uses = Uses::new();
    let module_of = |path: &Path| -> String {
        let rel = path.strip_prefix(&src).unwrap();
        let first = rel.components().next().unwrap().as_os_str().to_string_lossy().to_string();
        first.trim_end_matches(".rs").to_string()
    };
    let mut sources = Vec::new();
    for path in &files {
        let text = fs::read_to_string(path).unwrap();
        let (kept, tests) = without_tests(&text);
        let dir = if path.file_name().unwrap() == "mod.rs" || path.parent() == Some(&src) {
            path.parent().unwrap().to_path_buf()
        } else {
            path.with_extension("")
        };
        for name in tests {
            test_files.insert(dir.join(format!("{name}.rs")));
            test_files.insert(dir.join(&name).join("mod.rs"));
        }
        sources.push((path.clone(), kept));
    }
    for (path, text) in sources {
        if path == src.join("lib.rs") || test_files.contains(&path) {
            continue;
        }
        let module = module_of(&path);
        let entry = uses.entry(module.clone()).or_default();
        for name in crate_paths(&text) {
            let target = if src.join(format!("{name}.rs")).exists() || src.join(&name).is_dir() {
                name
            } else if let Some(m) = reexports.get(&name) {
                m.clone()
            } else {
                panic!(
                    "{}: `crate::{name}` is neither a module nor a root re-export",
                    path.display()
                )
            };
            if target != module {
                entry.insert(target);
            }
        }
    }
    uses
}

/// The layers in `ARCHITECTURE.md`, lowest first.
fn documented_layers() -> Vec<Vec<String>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../ARCHITECTURE.md");
    let text = fs::read_to_string(&path).unwrap();
    let start = text.find("mace-sim layers").expect("ARCHITECTURE.md has no `mace-sim layers`");
    let block = &text[start..];
    let open = block.find("```").unwrap();
    let body = &block[open + 3..];
    let body = &body[body.find('\n').unwrap() + 1..];
    let body = &body[..body.find("```").unwrap()];
    body.lines()
        .map(|line| line.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        .filter(|layer| !layer.is_empty())
        .collect()
}

#[test]
fn no_module_uses_one_that_uses_it_back() {
    let uses = module_uses();
    let mut graph = DiGraphMap::<&str, ()>::new();
    for (m, targets) in &uses {
        graph.add_node(m);
        for t in targets {
            graph.add_edge(m, t, ());
        }
    }
    let circles: Vec<String> = tarjan_scc(&graph)
        .into_iter()
        .filter(|scc| scc.len() > 1)
        .map(|scc| {
            let edges: Vec<String> = scc
                .iter()
                .flat_map(|a| {
                    uses[*a]
                        .iter()
                        .filter(|b| scc.contains(&b.as_str()))
                        .map(move |b| format!("{a} → {b}"))
                })
                .collect();
            edges.join(", ")
        })
        .collect();
    assert!(circles.is_empty(), "import circles in mace-sim: {}", circles.join("; "));
}

/// The layering that puts each module on the lowest line it can take (one above the highest
/// module it uses), as `ARCHITECTURE.md` would list it; `None` when there is a circle.
fn lowest_layers(uses: &Uses) -> Option<String> {
    fn depth<'u>(
        m: &'u str,
        uses: &'u Uses,
        memo: &mut BTreeMap<&'u str, usize>,
        on_path: &mut BTreeSet<&'u str>,
    ) -> Option<usize> {
        if let Some(&d) = memo.get(m) {
            return Some(d);
        }
        if !on_path.insert(m) {
            return None;
        }
        let mut d = 0;
        for t in uses.get(m).into_iter().flatten() {
            d = d.max(depth(t, uses, memo, on_path)? + 1);
        }
        on_path.remove(m);
        memo.insert(m, d);
        Some(d)
    }
    let mut memo = BTreeMap::new();
    let mut layers: Vec<Vec<&str>> = Vec::new();
    for m in uses.keys() {
        let d = depth(m, uses, &mut memo, &mut BTreeSet::new())?;
        if layers.len() <= d {
            layers.resize(d + 1, Vec::new());
        }
        layers[d].push(m);
    }
    Some(layers.iter().map(|l| l.join(" ")).collect::<Vec<_>>().join("\n"))
}

#[test]
fn architecture_lists_the_layers_as_they_are() {
    let uses = module_uses();
    let hint = lowest_layers(&uses).unwrap_or_else(|| "(none: there is a circle)".into());
    let layers = documented_layers();
    let mut layer_of = BTreeMap::new();
    for (k, layer) in layers.iter().enumerate() {
        for m in layer {
            assert!(layer_of.insert(m.clone(), k).is_none(), "ARCHITECTURE.md lists `{m}` twice");
        }
    }
    let listed: BTreeSet<&String> = layer_of.keys().collect();
    let actual: BTreeSet<&String> = uses.keys().collect();
    assert_eq!(
        listed, actual,
        "ARCHITECTURE.md's mace-sim layers and the modules of src/; a layering that holds:\n{hint}"
    );
    let mut upward = Vec::new();
    for (m, targets) in &uses {
        for t in targets {
            if layer_of[t] >= layer_of[m] {
                upward.push(format!("{m} uses {t}"));
            }
        }
    }
    assert!(
        upward.is_empty(),
        "each module may use only modules on lower lines of ARCHITECTURE.md's mace-sim layers: {}\n\
         a layering that holds:\n{hint}",
        upward.join(", ")
    );
}

#[test]
fn the_path_reader_sees_groups_and_skips_tests() {
    let text = "use crate::{a::{B, C}, d, e::F};\n/// [`crate::g::h`]\n#[cfg(test)]\nmod tests {\n    use crate::x;\n}\nfn f() { crate::i::j(); }\n";
    let (kept, _) = without_tests(text);
    assert_eq!(crate_paths(&kept), ["a", "d", "e", "g", "i"]);
    let (_, files) = without_tests("#[cfg(test)]\nmod tests;\n");
    assert_eq!(files, ["tests"]);
}
