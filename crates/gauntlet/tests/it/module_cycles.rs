//! No module of the workspace imports a module that imports it back (directly or round a
//! longer circle). A module's children and ancestors are its own (a `mod.rs` and the files it
//! declares are one unit); every other edge counts: a `use` or a path through `crate::`,
//! `super::` or a child, resolved through `pub use` re-exports to the module that defines the
//! name. Test modules are left out (they look at everything).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module's absolute path inside its crate: `["scenarios", "dual_arm", "config"]`.
type Module = Vec<String>;

struct Crate {
    name: String,
    /// Every module and its source text (comments and test modules removed).
    modules: BTreeMap<Module, String>,
}

/// The module path of a source file under `src`.
fn module_of(src: &Path, file: &Path) -> Option<Module> {
    let rel = file.strip_prefix(src).ok()?;
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop()?;
    let stem = last.strip_suffix(".rs")?;
    match stem {
        "lib" | "main" if parts.is_empty() => {}
        "mod" => {}
        s => parts.push(s.to_owned()),
    }
    Some(parts)
}

/// Source without comments and without `#[cfg(test)]` items (a test module's body).
fn code(text: &str) -> String {
    let mut out = String::new();
    let mut skip_depth: Option<i32> = None;
    let mut depth = 0i32;
    let mut cfg_test = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("//") {
            continue;
        }
        if t.starts_with("#[cfg(test)]") {
            cfg_test = true;
            continue;
        }
        let opens = line.matches('{').count() as i32;
        let closes = line.matches('}').count() as i32;
        if cfg_test {
            cfg_test = false;
            // `#[cfg(test)] mod tests;` (a file) or an inline block.
            if t.ends_with(';') {
                continue;
            }
            skip_depth = Some(depth);
        }
        depth += opens - closes;
        if let Some(d) = skip_depth {
            if depth <= d {
                skip_depth = None;
            }
            continue;
        }
        let line = line.split("//").next().unwrap_or("");
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn read_crate(dir: &Path) -> Option<Crate> {
    let src = dir.join("src");
    // A library's root, or a binary's.
    if !src.join("lib.rs").exists() && !src.join("main.rs").exists() {
        return None;
    }
    let name = format!("{}", dir.file_name()?.to_string_lossy());
    let mut modules = BTreeMap::new();
    let mut stack = vec![src.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).ok()? {
            let p = e.ok()?.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs")
                && p.file_name() != Some("main.rs".as_ref())
            {
                let m = module_of(&src, &p)?;
                // A file that only tests (`tests.rs`, `tests/…`) is a test module.
                if m.iter().any(|s| s == "tests") {
                    continue;
                }
                let text = std::fs::read_to_string(&p).ok()?;
                modules.insert(m, code(&text));
            }
        }
    }
    Some(Crate { name, modules })
}

/// Every path a `use` statement names (`a::{b, c::d as e}` gives `a::b` and `a::c::d`), with
/// the name it binds and whether it is `pub` (a re-export).
fn use_paths(text: &str) -> Vec<(Vec<String>, String, bool)> {
    fn tree(s: &str, prefix: &[String], out: &mut Vec<(Vec<String>, String)>) {
        let s = s.trim();
        if let Some(open) = s.find('{') {
            let head: Vec<String> = s[..open]
                .split("::")
                .map(str::trim)
                .filter(|x| !x.is_empty())
                .map(str::to_owned)
                .collect();
            let mut p = prefix.to_vec();
            p.extend(head);
            let inner = &s[open + 1..s.rfind('}').unwrap_or(s.len())];
            // Split at top-level commas.
            let (mut level, mut start) = (0, 0);
            for (i, c) in inner.char_indices() {
                match c {
                    '{' => level += 1,
                    '}' => level -= 1,
                    ',' if level == 0 => {
                        tree(&inner[start..i], &p, out);
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            tree(&inner[start..], &p, out);
        } else if !s.is_empty() {
            let (path, alias) = match s.split_once(" as ") {
                Some((p, a)) => (p, Some(a.trim().to_owned())),
                None => (s, None),
            };
            let mut p = prefix.to_vec();
            p.extend(
                path.split("::")
                    .map(str::trim)
                    .filter(|x| !x.is_empty())
                    .map(str::to_owned),
            );
            if p.last().is_some_and(|l| l == "self") {
                p.pop();
            }
            let name = alias.unwrap_or_else(|| p.last().cloned().unwrap_or_default());
            out.push((p, name));
        }
    }
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("use ") {
        let before = &rest[..i];
        let line_start = before.rfind('\n').map_or(0, |n| n + 1);
        let lead = before[line_start..].trim();
        let is_use = lead.is_empty() || lead.starts_with("pub");
        let after = &rest[i + 4..];
        let Some(end) = after.find(';') else { break };
        if is_use && (i == 0 || !rest.as_bytes()[i - 1].is_ascii_alphanumeric()) {
            let mut paths = Vec::new();
            tree(&after[..end], &[], &mut paths);
            let public = lead.starts_with("pub") && !lead.starts_with("pub(super)");
            out.extend(paths.into_iter().map(|(p, n)| (p, n, public)));
        }
        rest = &after[end..];
    }
    out
}

/// Paths written inline: `crate::a::b`, `super::c`, `self::d`.
fn inline_paths(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for start in ["crate::", "super::", "self::"] {
        let mut rest = text;
        while let Some(i) = rest.find(start) {
            let ok = i == 0 || {
                let c = rest.as_bytes()[i - 1];
                !(c.is_ascii_alphanumeric() || c == b'_' || c == b':')
            };
            let tail = &rest[i..];
            let end = tail
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(tail.len());
            if ok {
                let p: Vec<String> = tail[..end]
                    .split("::")
                    .filter(|s| !s.is_empty())
                    .map(str::to_owned)
                    .collect();
                out.push(p);
            }
            rest = &rest[i + start.len()..];
        }
    }
    out
}

/// The module a path used in `from` reaches, following re-exports; `None` outside the crate.
fn resolve(
    c: &Crate,
    exports: &BTreeMap<Module, BTreeMap<String, Vec<String>>>,
    from: &Module,
    path: &[String],
    depth: usize,
) -> Option<Module> {
    if depth > 16 || path.is_empty() {
        return None;
    }
    let mut at: Module = match path[0].as_str() {
        "crate" => Vec::new(),
        "super" => {
            let mut m = from.clone();
            m.pop();
            m
        }
        "self" => from.clone(),
        first => {
            let mut child = from.clone();
            child.push(first.to_owned());
            // A child module, or else an outside crate or a name imported here: not a path.
            if !c.modules.contains_key(&child) {
                return None;
            }
            from.clone()
        }
    };
    let rest = if matches!(path[0].as_str(), "crate" | "super" | "self") {
        &path[1..]
    } else {
        path
    };
    let mut rest = rest.to_vec();
    // `super::super::…`
    while rest.first().is_some_and(|s| s == "super") {
        at.pop();
        rest.remove(0);
    }
    for (k, seg) in rest.iter().enumerate() {
        let mut next = at.clone();
        next.push(seg.clone());
        if c.modules.contains_key(&next) {
            at = next;
            continue;
        }
        // A name the module re-exports: where it comes from.
        if let Some(target) = exports.get(&at).and_then(|e| e.get(seg)) {
            let mut full = target.clone();
            full.extend(rest[k + 1..].iter().cloned());
            return resolve(c, exports, &at, &full, depth + 1).or(Some(at));
        }
        break;
    }
    Some(at)
}

fn is_ancestor(a: &Module, b: &Module) -> bool {
    a.len() <= b.len() && b[..a.len()] == a[..]
}

/// The module graph of a crate: edges between modules that are not each other's ancestors.
fn edges(c: &Crate) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut exports: BTreeMap<Module, BTreeMap<String, Vec<String>>> = BTreeMap::new();
    for (m, text) in &c.modules {
        for (path, name, public) in use_paths(text) {
            if public && name != "*" {
                exports.entry(m.clone()).or_default().insert(name, path);
            }
        }
    }
    let mut g: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (m, text) in &c.modules {
        let mut paths: Vec<Vec<String>> = use_paths(text).into_iter().map(|p| p.0).collect();
        paths.extend(inline_paths(text));
        for p in paths {
            // A glob (`use super::*`) reaches the module it names.
            let p: Vec<String> = p.into_iter().filter(|s| s != "*").collect();
            if let Some(to) = resolve(c, &exports, m, &p, 0)
                && !is_ancestor(&to, m)
                && !is_ancestor(m, &to)
            {
                g.entry(m.clone()).or_default().insert(to);
            }
        }
    }
    g
}

/// Every circle of the graph, each once (its members, sorted), by the strongly connected
/// components that have more than one module.
fn circles(g: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    // Tarjan's algorithm.
    struct T<'a> {
        g: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<Module, usize>,
        low: BTreeMap<Module, usize>,
        stack: Vec<Module>,
        on: BTreeSet<Module>,
        out: Vec<Vec<Module>>,
    }
    fn visit(t: &mut T, v: &Module) {
        let i = t.index.len();
        t.index.insert(v.clone(), i);
        t.low.insert(v.clone(), i);
        t.stack.push(v.clone());
        t.on.insert(v.clone());
        let next: Vec<Module> =
            t.g.get(v)
                .map(|s| s.iter().cloned().collect())
                .unwrap_or_default();
        for w in next {
            if !t.index.contains_key(&w) {
                visit(t, &w);
                let lw = t.low[&w];
                let lv = t.low[v];
                t.low.insert(v.clone(), lv.min(lw));
            } else if t.on.contains(&w) {
                let iw = t.index[&w];
                let lv = t.low[v];
                t.low.insert(v.clone(), lv.min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(&w);
                let done = &w == v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    let nodes: Vec<Module> = g.keys().cloned().collect();
    for v in nodes {
        if !t.index.contains_key(&v) {
            visit(&mut t, &v);
        }
    }
    t.out
}

fn show(m: &Module) -> String {
    if m.is_empty() {
        "(root)".into()
    } else {
        m.join("::")
    }
}

#[test]
fn no_module_imports_a_module_that_imports_it_back() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .expect("crates")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    dirs.sort();
    let mut found = Vec::new();
    let mut crates = 0;
    for d in dirs {
        let Some(c) = read_crate(&d) else { continue };
        crates += 1;
        let g = edges(&c);
        for circle in circles(&g) {
            // The edges inside the circle: what to cut.
            let inside: Vec<String> = circle
                .iter()
                .flat_map(|a| {
                    g.get(a)
                        .into_iter()
                        .flatten()
                        .filter(|b| circle.contains(b))
                        .map(move |b| format!("{} → {}", show(a), show(b)))
                })
                .collect();
            found.push(format!("{}: {}", c.name, inside.join(", ")));
        }
    }
    assert!(crates > 10, "{crates} crates");
    assert!(found.is_empty(), "module circles:\n{}", found.join("\n"));
}

#[test]
fn the_circle_check_finds_a_circle() {
    let c = Crate {
        name: "example".into(),
        modules: [
            (vec![], "mod a;\nmod b;\nmod c;\npub use c::Thing;\n".into()),
            (vec!["a".into()], "use crate::b::B;\n".into()),
            (
                vec!["b".into()],
                "pub struct B;\nfn f() { crate::Thing::new(); }\n".into(),
            ),
            (
                vec!["c".into()],
                "pub struct Thing;\nuse super::a;\n".into(),
            ),
        ]
        .into_iter()
        .collect(),
    };
    let found = circles(&edges(&c));
    assert_eq!(
        found,
        vec![vec![
            vec!["a".to_owned()],
            vec!["b".into()],
            vec!["c".into()]
        ]]
    );
}
