//! The import graph of every library crate, file by file, has no circle.
//!
//! Each source file of a crate (found by following its `mod` declarations from `lib.rs`) is a
//! node. An arrow runs from a file to the module that a `crate::…` or `super::…` path in it
//! names, in a `use` line or inline in the code (its tests included): the longest prefix of the
//! path that is a module file. A re-export is not followed (`use crate::Arc` is an arrow to
//! `lib.rs`), and a module naming its own submodules (`mod x; pub use x::Y;`) is containment,
//! not an arrow. With those rules the circles the code had (`error.rs` ↔ `stickslip/mod.rs`,
//! `thrust.rs` ↔ `torque/`, `lp.rs` ↔ `simplex.rs`; in `export`, `gcode.rs` ↔ `toolpath/`,
//! `plane.rs` ↔ `smooth.rs` and the ring `error.rs` → `stl/` → `body.rs` → `error.rs`) show
//! up, and must not come back.
//!
//! Run `cargo test --test architecture -- --nocapture` to print each crate's arrows.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// A module path inside its crate (`""` is the crate root, `"torque::pieces"` a submodule).
type Module = String;

/// One arrow with the place that makes it: target module, then `file:line: path`.
type Graph = BTreeMap<Module, BTreeMap<Module, Vec<String>>>;

/// The crates checked, by the folder of their `src/` (relative to the workspace root).
const CHECKED: &[&str] = &["camdesign", "capsule", "optimizer", "export", "."];

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn crates_have_no_import_circle() {
    let mut failures = Vec::new();
    for dir in CHECKED {
        let src = workspace().join(dir).join("src");
        let graph = crate_graph(&src);
        print_graph(dir, &graph);
        for circle in circles(&graph) {
            failures.push(describe(dir, &graph, &circle));
        }
    }
    assert!(
        failures.is_empty(),
        "import circles:\n{}",
        failures.join("\n")
    );
}

/// The rooms (top-level modules) of `camdesign`, `capsule` and `export` by floor, lowest first: an arrow
/// runs to its own floor or below, never up (`lib.rs`, the facade, is on no floor). A new room
/// is given its floor here.
const FLOORS: &[(&str, &[&[&str]])] = &[
    (
        "camdesign",
        &[
            // the errors, the capability traits of a segment kind, the shared numerics
            &["error", "curve", "quad"],
            // the segment kinds and the enum of them
            &["segment", "line", "arc", "smooth"],
            // the law: a closed chain of segments
            &["law"],
            // what a law is and does: builders, geometry, kinematics and motion, duty
            &["builders", "geometry", "kinematics", "duty"],
            // the forces on the cam
            &["torque", "motor", "contact"],
        ],
    ),
    (
        "capsule",
        &[
            &["error"],
            &["thrust", "stickslip"],
            &["sweep", "tissue", "locomotion"],
        ],
    ),
    (
        "export",
        &[
            // the errors, the part frame, the tool-centre path
            &["error", "frame", "tool"],
            // the cam ring, the smooth pieces' checks and bounds
            &["body", "smooth"],
            // developed-plane distances
            &["plane"],
            // the manufacturing geometry: every fit, once
            &["geometry"],
            // the writers of the geometry
            &["dxf", "stl", "step", "toolpath"],
            // the writer of the table
            &["gcode"],
            // every file of a design
            &["files"],
        ],
    ),
];

/// Arrows up a floor that stay, each with its reason.
const KNOWN_UP: &[(&str, &str, &str)] = &[(
    "smooth::fit_law",
    "law",
    "the arc-spline fit of a whole law (`camdesign::smooth::fit_law`, which export calls) \
     lives with the smooth pieces it fits",
)];

#[test]
fn rooms_only_look_down() {
    let mut failures = Vec::new();
    for (krate, floors) in FLOORS {
        let floor_of = |m: &str| {
            let room = m.split("::").next().unwrap();
            floors.iter().position(|f| f.contains(&room))
        };
        let graph = crate_graph(&workspace().join(krate).join("src"));
        for (from, arrows) in &graph {
            if from.is_empty() {
                continue;
            }
            let Some(here) = floor_of(from) else {
                failures.push(format!(
                    "  {krate}: room of `{from}` is on no floor (add it to FLOORS)"
                ));
                continue;
            };
            for (to, places) in arrows {
                let up = !to.is_empty() && floor_of(to).is_some_and(|there| there > here);
                let known = KNOWN_UP.iter().any(|k| k.0 == from && k.1 == to);
                if up && !known {
                    failures.push(format!(
                        "  {krate}: {from} → {to} runs up a floor: {}",
                        places[0]
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "arrows up a floor:\n{}",
        failures.join("\n")
    );
}

#[test]
fn circles_finds_a_ring_and_passes_a_tree() {
    fn arrow(graph: &mut Graph, a: &str, b: &str) {
        graph
            .entry(a.into())
            .or_default()
            .entry(b.into())
            .or_default()
            .push(String::new());
        graph.entry(b.into()).or_default();
    }
    let mut graph = Graph::new();
    // a tree with a shared lower module: no circle
    arrow(&mut graph, "torque", "law");
    arrow(&mut graph, "thrust", "law");
    arrow(&mut graph, "law", "segment");
    arrow(&mut graph, "thrust", "segment");
    assert!(circles(&graph).is_empty());
    // segment → torque closes torque → law → segment → torque; error ↔ stickslip a second one
    arrow(&mut graph, "segment", "torque");
    arrow(&mut graph, "error", "stickslip");
    arrow(&mut graph, "stickslip", "error");
    let found = circles(&graph);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found.contains(&vec!["law".into(), "segment".into(), "torque".into()]));
    assert!(found.contains(&vec!["error".into(), "stickslip".into()]));
    let path = cycle_path(&graph, &found[0]);
    assert_eq!(path.first(), path.last());
    assert!(path.len() >= 3);
}

#[test]
fn parser_reads_use_trees_super_and_inline_paths() {
    let text = r#"
        //! links [`crate::law::CamLaw`] (an arrow) and says crate (none)
        // crate::motor in a plain comment (none)
        use crate::{law::CamLaw, segment::{LiftCurve, Segment}, Arc};
        use super::{pieces::Forces, SliderLoads};
        pub(crate) use self::child::Thing;
        fn f() -> f64 { let s = "crate::not_a_path"; crate::torque::smooth_motion(s) + '{' as f64 }
        #[cfg(test)]
        mod tests {
            use super::*;
            use crate::{oscar, polyline};
        }
    "#;
    let modules: BTreeSet<Module> = [
        "",
        "law",
        "segment",
        "torque",
        "torque::pieces",
        "torque::exact",
        "torque::exact::child",
    ]
    .into_iter()
    .map(String::from)
    .collect();
    let arrows: BTreeSet<Module> = file_arrows(text, "torque::exact", &modules)
        .into_iter()
        .map(|(target, _, _)| target)
        .collect();
    let expected: BTreeSet<Module> = ["", "law", "segment", "torque", "torque::pieces"]
        .into_iter()
        .map(String::from)
        .collect();
    assert_eq!(arrows, expected);
}

/// The crate's module files, by module path, following `mod` declarations from `lib.rs`.
fn module_files(src: &Path) -> BTreeMap<Module, PathBuf> {
    let mut found = BTreeMap::new();
    let mut todo = vec![(String::new(), src.join("lib.rs"), src.to_path_buf())];
    while let Some((module, file, dir)) = todo.pop() {
        let text = fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        for child in declared_modules(&strip(&text)) {
            let path = if module.is_empty() {
                child.clone()
            } else {
                format!("{module}::{child}")
            };
            let flat = dir.join(format!("{child}.rs"));
            let (child_file, child_dir) = if flat.exists() {
                (flat, dir.join(&child))
            } else {
                (dir.join(&child).join("mod.rs"), dir.join(&child))
            };
            assert!(
                child_file.exists(),
                "{}: no file for `mod {child}`",
                file.display()
            );
            todo.push((path, child_file, child_dir));
        }
        found.insert(module, file);
    }
    found
}

/// The graph of one crate.
fn crate_graph(src: &Path) -> Graph {
    let files = module_files(src);
    let modules: BTreeSet<Module> = files.keys().cloned().collect();
    let mut graph = Graph::new();
    for (module, file) in &files {
        let text = fs::read_to_string(file).unwrap();
        let shown = file
            .strip_prefix(workspace())
            .unwrap_or(file)
            .display()
            .to_string();
        let arrows = graph.entry(module.clone()).or_default();
        for (target, line, path) in file_arrows(&text, module, &modules) {
            arrows
                .entry(target)
                .or_default()
                .push(format!("{shown}:{line}: {path}"));
        }
    }
    graph
}

/// The modules a file names: (target, line, the path as written), arrows to itself and to its
/// own submodules left out.
fn file_arrows(
    text: &str,
    module: &str,
    modules: &BTreeSet<Module>,
) -> Vec<(Module, usize, String)> {
    let tokens = tokens(&strip(text));
    let mut out = Vec::new();
    // inline modules (`mod tests { … }`): their name and the brace depth they close at
    let mut scopes: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    while i < tokens.len() {
        let here: Vec<String> = std::iter::once(module.to_string())
            .chain(scopes.iter().map(|s| s.0.clone()))
            .filter(|s| !s.is_empty())
            .collect();
        let here = here.join("::");
        let (t, line) = (&tokens[i].0, tokens[i].1);
        match t.as_str() {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if scopes.last().is_some_and(|s| s.1 == depth) {
                    scopes.pop();
                }
            }
            "mod" if tokens.get(i + 2).is_some_and(|n| n.0 == "{") => {
                scopes.push((tokens[i + 1].0.clone(), depth));
                depth += 1;
                i += 3;
                continue;
            }
            "use" => {
                let end = (i..tokens.len())
                    .find(|&j| tokens[j].0 == ";")
                    .unwrap_or(tokens.len());
                for path in use_paths(&tokens[i + 1..end]) {
                    if let Some(target) = resolve(&path, &here, modules) {
                        out.push((target, line, path.join("::")));
                    }
                }
                i = end + 1;
                continue;
            }
            "crate" | "super" if tokens.get(i + 1).is_some_and(|n| n.0 == "::") => {
                let mut path = vec![t.clone()];
                let mut j = i + 1;
                while tokens.get(j).is_some_and(|n| n.0 == "::")
                    && tokens.get(j + 1).is_some_and(|n| is_ident(&n.0))
                {
                    path.push(tokens[j + 1].0.clone());
                    j += 2;
                }
                if let Some(target) = resolve(&path, &here, modules) {
                    out.push((target, line, path.join("::")));
                }
                i = j;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out.retain(|(target, _, _)| {
        target != module && !(module.is_empty() || target.starts_with(&format!("{module}::")))
    });
    out
}

/// The module a path starting with `crate` or `super` names, seen from module `here`.
fn resolve(path: &[String], here: &str, modules: &BTreeSet<Module>) -> Option<Module> {
    let mut base: Vec<&str> = here.split("::").filter(|s| !s.is_empty()).collect();
    let mut rest = path;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
        }
        Some("super") => {
            while rest.first().is_some_and(|s| s == "super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        _ => return None,
    }
    let mut full: Vec<&str> = base;
    full.extend(
        rest.iter()
            .map(String::as_str)
            .filter(|s| *s != "*" && *s != "self"),
    );
    (0..=full.len())
        .rev()
        .map(|n| full[..n].join("::"))
        .find(|m| modules.contains(m))
}

/// The paths of a use tree (the tokens between `use` and `;`), each from its first segment.
fn use_paths(tokens: &[(String, usize)]) -> Vec<Vec<String>> {
    fn tree(
        tokens: &[(String, usize)],
        i: &mut usize,
        prefix: &[String],
        out: &mut Vec<Vec<String>>,
    ) {
        let mut path = prefix.to_vec();
        while let Some(t) = tokens.get(*i) {
            match t.0.as_str() {
                "::" => *i += 1,
                "{" => {
                    *i += 1;
                    while tokens.get(*i).is_some_and(|t| t.0 != "}") {
                        tree(tokens, i, &path, out);
                        if tokens.get(*i).is_some_and(|t| t.0 == ",") {
                            *i += 1;
                        }
                    }
                    *i += 1;
                    return;
                }
                "," | "}" => break,
                "as" => *i += 2,
                s => {
                    path.push(s.to_string());
                    *i += 1;
                }
            }
        }
        out.push(path);
    }
    let mut i = 0;
    let mut out = Vec::new();
    tree(tokens, &mut i, &[], &mut out);
    out.retain(|p| !p.is_empty());
    out
}

/// The names of the file modules a (stripped) file declares: `mod x;` outside inline modules.
fn declared_modules(text: &str) -> Vec<String> {
    let tokens = tokens(text);
    tokens
        .windows(3)
        .filter(|w| w[0].0 == "mod" && is_ident(&w[1].0) && w[2].0 == ";")
        .map(|w| w[1].0.clone())
        .collect()
}

fn is_ident(s: &str) -> bool {
    s.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
}

/// Identifiers, `::` and single punctuation characters, with their line numbers.
fn tokens(text: &str) -> Vec<(String, usize)> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    while i < chars.len() {
        let c = chars[i];
        if c == '\n' {
            line += 1;
            i += 1;
        } else if c.is_whitespace() {
            i += 1;
        } else if c.is_alphanumeric() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push((chars[start..i].iter().collect(), line));
        } else if c == ':' && chars.get(i + 1) == Some(&':') {
            out.push(("::".into(), line));
            i += 2;
        } else {
            out.push((c.to_string(), line));
            i += 1;
        }
    }
    out
}

/// The text with comments, strings and character literals blanked out (lines kept).
fn strip(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let blank = |out: &mut String, s: &[char]| {
        out.extend(s.iter().map(|&ch| if ch == '\n' { '\n' } else { ' ' }));
    };
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            let end = (i..c.len()).find(|&j| c[j] == '\n').unwrap_or(c.len());
            let comment = &c[i..end];
            if matches!(comment.get(2), Some('/' | '!')) {
                // a doc comment: keep the paths it links to (`[`crate::lp`]`), blank the rest
                keep_paths(&mut out, comment);
            } else {
                blank(&mut out, comment);
            }
            i = end;
        } else if c[i] == '/' && next == Some('*') {
            let (mut j, mut nest) = (i + 2, 1);
            while j < c.len() && nest > 0 {
                if c[j] == '/' && c.get(j + 1) == Some(&'*') {
                    nest += 1;
                    j += 2;
                } else if c[j] == '*' && c.get(j + 1) == Some(&'/') {
                    nest -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            blank(&mut out, &c[i..j]);
            i = j;
        } else if c[i] == 'r' && (next == Some('"') || next == Some('#')) && !prev_ident(&c, i) {
            // raw string r"…" or r#"…"#
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            blank(&mut out, &c[i..j]);
            i = j;
        } else if c[i] == '"' {
            let mut j = i + 1;
            while j < c.len() && c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            let j = (j + 1).min(c.len());
            blank(&mut out, &c[i..j]);
            i = j;
        } else if c[i] == '\'' {
            // a character literal ('x', '\n', '\u{..}'), or a lifetime ('a) left as is
            let end = if next == Some('\\') {
                (i + 2..c.len()).find(|&j| c[j] == '\'').map(|j| j + 1)
            } else if c.get(i + 2) == Some(&'\'') {
                Some(i + 3)
            } else {
                None
            };
            match end {
                Some(j) => {
                    blank(&mut out, &c[i..j]);
                    i = j;
                }
                None => {
                    out.push(c[i]);
                    i += 1;
                }
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Writes a doc comment as blanks except the `crate::…` and `super::…` paths in it.
fn keep_paths(out: &mut String, comment: &[char]) {
    let ident = |ch: char| ch.is_alphanumeric() || ch == '_';
    let mut kept = vec![false; comment.len()];
    let mut i = 0;
    while i < comment.len() {
        let rest: String = comment[i..].iter().take(7).collect();
        let starts =
            (rest.starts_with("crate::") || rest.starts_with("super::")) && !prev_ident(comment, i);
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        loop {
            while j < comment.len() && ident(comment[j]) {
                j += 1;
            }
            let more = comment.get(j) == Some(&':')
                && comment.get(j + 1) == Some(&':')
                && comment.get(j + 2).is_some_and(|&ch| ident(ch));
            if !more {
                break;
            }
            j += 2;
        }
        kept[i..j].iter_mut().for_each(|k| *k = true);
        i = j;
    }
    // a kept path ends with a separator, so that two paths never join
    for (k, &ch) in kept.iter().zip(comment) {
        out.push(if *k { ch } else { ' ' });
    }
}

fn prev_ident(c: &[char], i: usize) -> bool {
    i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_')
}

/// The circles of a graph: its strongly connected parts of more than one module, each sorted.
fn circles(graph: &Graph) -> Vec<Vec<Module>> {
    // Tarjan's algorithm
    struct Walk<'a> {
        graph: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        out: Vec<Vec<Module>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, v: &'a str) {
        let n = w.index.len();
        w.index.insert(v, n);
        w.low.insert(v, n);
        w.stack.push(v);
        w.on_stack.insert(v);
        for u in w.graph.get(v).into_iter().flat_map(|a| a.keys()) {
            let u = u.as_str();
            if !w.index.contains_key(u) {
                visit(w, u);
                let low = w.low[v].min(w.low[u]);
                w.low.insert(v, low);
            } else if w.on_stack.contains(u) {
                let low = w.low[v].min(w.index[u]);
                w.low.insert(v, low);
            }
        }
        if w.low[v] == w.index[v] {
            let mut part = Vec::new();
            loop {
                let u = w.stack.pop().unwrap();
                w.on_stack.remove(u);
                part.push(u.to_string());
                if u == v {
                    break;
                }
            }
            if part.len() > 1 {
                part.sort();
                w.out.push(part);
            }
        }
    }
    let mut w = Walk {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !w.index.contains_key(v.as_str()) {
            visit(&mut w, v);
        }
    }
    w.out
}

/// One closed walk through a circle, starting and ending at its first module.
fn cycle_path(graph: &Graph, circle: &[Module]) -> Vec<Module> {
    let inside: BTreeSet<&str> = circle.iter().map(String::as_str).collect();
    let start = circle[0].as_str();
    // breadth-first from start's successors back to start, inside the circle
    let mut came_from: BTreeMap<&str, &str> = BTreeMap::new();
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for u in graph[v]
            .keys()
            .map(String::as_str)
            .filter(|u| inside.contains(u))
        {
            if u == start {
                let mut path = vec![start.to_string()];
                let mut at = v;
                while at != start {
                    path.push(at.to_string());
                    at = came_from[at];
                }
                path.push(start.to_string());
                path.reverse();
                return path;
            }
            if !came_from.contains_key(u) {
                came_from.insert(u, v);
                queue.push_back(u);
            }
        }
    }
    unreachable!("a strongly connected part has a cycle through each of its modules")
}

fn name(module: &str) -> &str {
    if module.is_empty() {
        "(lib.rs)"
    } else {
        module
    }
}

fn describe(krate: &str, graph: &Graph, circle: &[Module]) -> String {
    let path = cycle_path(graph, circle);
    let mut s = format!(
        "  {krate}: {}\n    e.g. {}",
        circle
            .iter()
            .map(|m| name(m))
            .collect::<Vec<_>>()
            .join(", "),
        path.iter().map(|m| name(m)).collect::<Vec<_>>().join(" → ")
    );
    for pair in path.windows(2) {
        let places = &graph[&pair[0]][&pair[1]];
        s += &format!(
            "\n      {} → {}: {}",
            name(&pair[0]),
            name(&pair[1]),
            places[0]
        );
    }
    s
}

fn print_graph(krate: &str, graph: &Graph) {
    let arrows: usize = graph.values().map(BTreeMap::len).sum();
    println!("{krate}: {} files, {arrows} arrows", graph.len());
    for (from, to) in graph {
        if !to.is_empty() {
            let to: Vec<&str> = to.keys().map(|m| name(m)).collect();
            println!("  {} → {}", name(from), to.join(", "));
        }
    }
}
