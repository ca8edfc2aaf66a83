//! Docs that cannot drift: the command line, the spec keys, the JSON keys and the timings that
//! README.md and docs/*.md name are checked against the binary's `-h` output, the spec's serde
//! structs (`src/spec/sections.rs`), the JSON the commands print, and the rule that a timing
//! carries its command and date.
//!
//! Each check is a pure function returning the drift it finds (one line each); the `*_docs_*`
//! tests run it on the real files and require none, the `checker_*` tests run it on a drifted
//! text and require that it finds the drift, so no check passes vacuously.

use std::collections::{BTreeMap, BTreeSet};

mod common;
use common::*;

// ---------------------------------------------------------------------------------------------
// reading the docs

/// README.md and docs/*.md: (path, text), in a fixed order.
fn doc_files() -> Vec<(String, String)> {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut names = vec!["README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(format!("{root}/docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|n| {
            let text = std::fs::read_to_string(format!("{root}/{n}")).unwrap();
            (n, text)
        })
        .collect()
}

fn doc(name: &str) -> String {
    std::fs::read_to_string(format!("{}/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// A piece of code in Markdown: an inline span (`…`, joined over line breaks) or one line of a
/// fenced block (continuation lines, indented, joined to the line before).
#[derive(Debug, Clone)]
struct Code {
    line: usize,
    text: String,
    /// The fence's language (`""` for a plain fence); `None` for an inline span.
    fence: Option<String>,
}

fn code_pieces(text: &str) -> Vec<Code> {
    let mut out = Vec::new();
    let mut fence: Option<String> = None;
    // the inline span being read: (start line, text)
    let mut inline: Option<(usize, String)> = None;
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix("```") {
            fence = match fence {
                None => Some(rest.trim().to_string()),
                Some(_) => None,
            };
            continue;
        }
        if let Some(lang) = &fence {
            let continues = line.starts_with(' ') && t.starts_with('[');
            match out.last_mut() {
                Some(Code {
                    fence: Some(l),
                    text,
                    ..
                }) if continues && l == lang => {
                    text.push(' ');
                    text.push_str(t);
                }
                _ => out.push(Code {
                    line: n,
                    text: line.to_string(),
                    fence: Some(lang.clone()),
                }),
            }
            continue;
        }
        for (j, part) in line.split('`').enumerate() {
            if j > 0 {
                // a backtick: open or close a span
                inline = match inline.take() {
                    None => Some((n, String::new())),
                    Some((start, text)) => {
                        out.push(Code {
                            line: start,
                            text,
                            fence: None,
                        });
                        None
                    }
                };
            }
            if let Some((_, text)) = &mut inline {
                text.push_str(part);
            }
        }
        if let Some((_, text)) = &mut inline {
            text.push(' ');
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// (a) the command line

/// The command line as its help shows it: each command (`sweep ripple` for a nested one) with
/// its long flags (without `--help`, `--version`) and each flag's possible values.
#[derive(Debug, Default, Clone)]
struct CliTree {
    commands: BTreeMap<String, BTreeMap<String, Vec<String>>>,
}

/// The commands a `-h` text lists (not `help`).
fn help_commands(help: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut on = false;
    for line in help.lines() {
        if line.starts_with("Commands:") {
            on = true;
        } else if on {
            let Some(rest) = line.strip_prefix("  ") else {
                break;
            };
            let name = rest.split_whitespace().next().unwrap_or("");
            if !name.is_empty() && name != "help" && !rest.starts_with(' ') {
                out.push(name.to_string());
            }
        }
    }
    out
}

/// The long flags a `-h` text lists, with their possible values.
fn help_flags(help: &str) -> BTreeMap<String, Vec<String>> {
    let mut out = BTreeMap::new();
    let mut on = false;
    for line in help.lines() {
        if line.starts_with("Options:") {
            on = true;
            continue;
        }
        if !on {
            continue;
        }
        let t = line.trim_start();
        let t = match t.strip_prefix('-') {
            Some(r) if !r.starts_with('-') => r.split_once(", ").map_or(t, |(_, r)| r),
            _ => t,
        };
        let Some(flag) = t.strip_prefix("--") else {
            continue;
        };
        let name: String = flag
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
            .collect();
        if name == "help" || name == "version" {
            continue;
        }
        let values = line
            .split_once("[possible values: ")
            .map(|(_, v)| {
                v.split(']')
                    .next()
                    .unwrap()
                    .split(", ")
                    .map(String::from)
                    .collect()
            })
            .unwrap_or_default();
        out.insert(name, values);
    }
    out
}

fn help(args: &[&str]) -> String {
    let mut a = args.to_vec();
    a.push("-h");
    String::from_utf8(camforge_ok(&a).stdout).unwrap()
}

/// The binary's tree, from `camforge -h`, `camforge SUB -h` and `camforge SUB SUB -h`.
fn cli_tree() -> CliTree {
    let mut tree = CliTree::default();
    for sub in help_commands(&help(&[])) {
        let text = help(&[&sub]);
        let nested = help_commands(&text);
        if nested.is_empty() {
            tree.commands.insert(sub.clone(), help_flags(&text));
        }
        for inner in nested {
            let flags = help_flags(&help(&[&sub, &inner]));
            tree.commands.insert(format!("{sub} {inner}"), flags);
        }
    }
    tree
}

/// Programs whose flags are not camforge's.
const FOREIGN: &[&str] = &[
    "cargo", "pip", "python3", "jq", "sed", "maturin", "git", "rm", "cd", "mkdir", "for", "echo",
    "perf", "cat", "ls", "diff", "cmp", "grep", "head", "tail", "sort", "uniq", "wc",
];

/// One command line read from the docs.
#[derive(Debug, Clone, PartialEq)]
struct Invocation {
    /// `Some(command)` when it names one (`camforge sweep ripple …`, or a line that starts
    /// with a command's name); the command may not exist.
    command: Option<String>,
    /// Its tokens after the command.
    args: Vec<String>,
}

fn clean(token: &str) -> &str {
    token
        .trim_start_matches(['[', '(', '{'])
        .trim_end_matches([']', ')', '}', ',', '.', ':', ';'])
}

/// The camforge command lines in a piece of code: its segments between `;`, ` | ` and `&&`,
/// less those of other programs. A segment that starts with neither `camforge` nor a
/// command's name is kept without a command (its flags must exist somewhere).
fn invocations(code: &str, commands: &BTreeSet<String>) -> Vec<Invocation> {
    let mut out = Vec::new();
    let code = code.replace("&&", ";").replace(" | ", ";");
    for seg in code.split(';') {
        let mut tokens: Vec<&str> = seg.split_whitespace().collect();
        // `time`, `do`, `then`, `$` and variable assignments before the program
        while let Some(t) = tokens.first() {
            let assignment = t.contains('=') && t.starts_with(|c: char| c.is_ascii_uppercase());
            if ["time", "do", "then", "$"].contains(t) || assignment {
                tokens.remove(0);
            } else {
                break;
            }
        }
        let Some(&first) = tokens.first() else {
            continue;
        };
        // `cargo run --release -- ARGS` runs camforge with ARGS
        if first == "cargo" && tokens.get(1) == Some(&"run") {
            if let Some(i) = tokens.iter().position(|t| *t == "--") {
                tokens.drain(..i);
                tokens[0] = "camforge";
            } else {
                continue;
            }
        } else if FOREIGN.contains(&first) || first == "--" {
            continue;
        }
        let first = tokens[0];
        let (command, rest) = if first == "camforge" || first.ends_with("/camforge") {
            let Some(sub) = tokens.get(1) else {
                continue;
            };
            // `camforge …`, `camforge (binary)`: no command named
            if !sub.starts_with(|c: char| c.is_ascii_lowercase() || c == '-') {
                continue;
            }
            let sub = clean(sub);
            if sub.starts_with('-') || sub.is_empty() {
                (None, &tokens[1..])
            } else {
                match tokens.get(2).map(|t| clean(t)) {
                    Some(inner) if commands.contains(&format!("{sub} {inner}")) => {
                        (Some(format!("{sub} {inner}")), &tokens[3..])
                    }
                    _ => (Some(sub.to_string()), &tokens[2..]),
                }
            }
        } else if commands.contains(first)
            || commands.iter().any(|c| c.split(' ').next() == Some(first))
        {
            match tokens.get(1).map(|t| clean(t)) {
                Some(inner) if commands.contains(&format!("{first} {inner}")) => {
                    (Some(format!("{first} {inner}")), &tokens[2..])
                }
                _ => (Some(first.to_string()), &tokens[1..]),
            }
        } else {
            (None, &tokens[..])
        };
        out.push(Invocation {
            command,
            args: rest.iter().map(|t| t.to_string()).collect(),
        });
    }
    out
}

/// The long flags among some tokens (`--name`, `[--name`, `--name=value`).
fn flags_of(args: &[String]) -> Vec<String> {
    args.iter()
        .map(|t| clean(t))
        .filter_map(|t| t.strip_prefix("--"))
        .filter(|t| t.starts_with(|c: char| c.is_ascii_lowercase()))
        .map(|t| t.split('=').next().unwrap().to_string())
        .collect()
}

/// The drift between the docs and the command line: commands and flags the docs name that do
/// not exist, and commands and flags that exist but no doc names (with its command). The
/// README's CLI block (its first fence after `## CLI`) must list every command, and each flag
/// that takes one of a few values followed by all of them (`--model paper|kv-coulomb`).
fn cli_drift(docs: &[(String, String)], cli: &CliTree) -> Vec<String> {
    let mut drift = Vec::new();
    let names: BTreeSet<String> = cli.commands.keys().cloned().collect();
    // `camforge --help`, `camforge --version` and every command's flags
    let top = ["help".to_string(), "version".to_string()];
    let every_flag: BTreeSet<&String> = cli
        .commands
        .values()
        .flat_map(|f| f.keys())
        .chain(&top)
        .collect();
    // `sweep` of `sweep ripple`: a group, with no flags of its own
    let groups: BTreeSet<&str> = cli
        .commands
        .keys()
        .filter_map(|c| c.split_once(' '))
        .map(|(g, _)| g)
        .collect();
    let mut documented: BTreeSet<(String, String)> = BTreeSet::new();
    let mut in_cli_block: BTreeSet<String> = BTreeSet::new();
    for (file, text) in docs {
        // the lines of README.md's CLI block: inside the first fence after `## CLI`
        let block_lines = (file == "README.md")
            .then(|| {
                let lines: Vec<&str> = text.lines().collect();
                let head = lines.iter().position(|l| l.trim() == "## CLI")?;
                let open = head + lines[head..].iter().position(|l| l.starts_with("```"))?;
                let close = open
                    + 1
                    + lines[open + 1..]
                        .iter()
                        .position(|l| l.starts_with("```"))?;
                Some(open + 2..close + 1)
            })
            .flatten()
            .unwrap_or(0..0);
        for code in code_pieces(text) {
            if matches!(code.fence.as_deref(), Some("toml" | "python" | "rust")) {
                continue;
            }
            let block = code.fence.is_some() && block_lines.contains(&code.line);
            for inv in invocations(&code.text, &names) {
                let at = format!("{file}:{}", code.line);
                let flags = flags_of(&inv.args);
                match &inv.command {
                    Some(c) if groups.contains(c.as_str()) && flags.is_empty() => {}
                    Some(c) if !cli.commands.contains_key(c) => {
                        drift.push(format!(
                            "{at}: `camforge {c}` is no command (`{}`)",
                            code.text.trim()
                        ));
                    }
                    Some(c) => {
                        if block {
                            in_cli_block.insert(c.clone());
                        }
                        let known = &cli.commands[c];
                        for f in &flags {
                            if known.contains_key(f) {
                                documented.insert((c.clone(), f.clone()));
                            } else {
                                drift.push(format!("{at}: `{c}` has no flag `--{f}`"));
                            }
                        }
                        if block {
                            drift.extend(values_drift(&at, c, &inv.args, known));
                        }
                    }
                    None => {
                        for f in flags.iter().filter(|f| !every_flag.contains(f)) {
                            drift.push(format!("{at}: no command has a flag `--{f}`"));
                        }
                    }
                }
            }
        }
    }
    for (c, flags) in &cli.commands {
        if !in_cli_block.contains(c) {
            drift.push(format!("README.md's CLI block lists no `camforge {c}`"));
        }
        for f in flags.keys() {
            if !documented.contains(&(c.clone(), f.clone())) {
                drift.push(format!("`camforge {c} --{f}` is documented nowhere"));
            }
        }
    }
    drift
}

/// In the CLI block: a flag that takes one of a few values must be followed by all of them,
/// `|`-separated.
fn values_drift(
    at: &str,
    command: &str,
    args: &[String],
    known: &BTreeMap<String, Vec<String>>,
) -> Vec<String> {
    let mut drift = Vec::new();
    for (i, t) in args.iter().enumerate() {
        let Some(f) = clean(t).strip_prefix("--") else {
            continue;
        };
        let Some(values) = known.get(f).filter(|v| !v.is_empty()) else {
            continue;
        };
        let given: BTreeSet<&str> = args
            .get(i + 1)
            .map(|v| clean(v).split('|').collect())
            .unwrap_or_default();
        let want: BTreeSet<&str> = values.iter().map(String::as_str).collect();
        if given != want {
            drift.push(format!(
                "{at}: `{command} --{f}` lists {given:?}, the command line takes {want:?}"
            ));
        }
    }
    drift
}

#[test]
fn cli_docs_name_every_command_and_flag_and_only_those() {
    let cli = cli_tree();
    assert!(cli.commands.contains_key("sweep ripple"), "{cli:?}");
    assert!(cli.commands["simulate"].contains_key("steps-per-rev"));
    let drift = cli_drift(&doc_files(), &cli);
    assert!(
        drift.is_empty(),
        "the docs drifted from the CLI:\n{}",
        drift.join("\n")
    );
}

fn toy_cli() -> CliTree {
    let mut tree = CliTree::default();
    let mut flags = BTreeMap::new();
    flags.insert("json".to_string(), vec![]);
    flags.insert(
        "model".to_string(),
        vec!["paper".to_string(), "kv-coulomb".to_string()],
    );
    tree.commands.insert("simulate".to_string(), flags);
    let mut flags = BTreeMap::new();
    flags.insert("grid".to_string(), vec![]);
    tree.commands.insert("sweep ripple".to_string(), flags);
    tree
}

const TOY_README: &str = "# x\n\n## CLI\n\n```\ncamforge simulate SPEC [--model paper|kv-coulomb]\n                  [--json]\ncamforge sweep ripple [--grid N]\n```\n";

#[test]
fn checker_cli_accepts_a_complete_toy() {
    let docs = vec![("README.md".to_string(), TOY_README.to_string())];
    assert_eq!(cli_drift(&docs, &toy_cli()), Vec::<String>::new());
}

#[test]
fn checker_cli_finds_each_kind_of_drift() {
    let drifted = |readme: &str, extra: &str| {
        let docs = vec![
            ("README.md".to_string(), readme.to_string()),
            ("docs/x.md".to_string(), extra.to_string()),
        ];
        cli_drift(&docs, &toy_cli())
    };
    // a flag the command does not have, a command that does not exist, a flag no command has
    let d = drifted(TOY_README, "Run `camforge simulate SPEC --rpm 3`.\n");
    assert!(d.iter().any(|l| l.contains("no flag `--rpm`")), "{d:?}");
    let d = drifted(TOY_README, "`camforge design/export --json`\n");
    assert!(
        d.iter()
            .any(|l| l.contains("`camforge design/export` is no command")),
        "{d:?}"
    );
    let d = drifted(TOY_README, "with `--no-refine`\n");
    assert!(
        d.iter()
            .any(|l| l.contains("no command has a flag `--no-refine`")),
        "{d:?}"
    );
    // flags of other programs are not camforge's
    let d = drifted(
        TOY_README,
        "`cargo bench -p x -- --warm-up-time 1` and `cargo test --workspace`\n",
    );
    assert!(d.is_empty(), "{d:?}");
    // an undocumented flag, a command missing from the block, a value missing from a list
    let d = drifted(&TOY_README.replace("\n                  [--json]", ""), "");
    assert!(
        d.iter()
            .any(|l| l.contains("`camforge simulate --json` is documented nowhere")),
        "{d:?}"
    );
    let d = drifted(
        &TOY_README.replace("camforge sweep ripple [--grid N]\n", ""),
        "`sweep ripple --grid 3`",
    );
    assert!(
        d.iter()
            .any(|l| l.contains("lists no `camforge sweep ripple`")),
        "{d:?}"
    );
    let d = drifted(&TOY_README.replace("paper|kv-coulomb", "paper"), "");
    assert!(
        d.iter().any(|l| l.contains("`simulate --model` lists")),
        "{d:?}"
    );
}

#[test]
fn checker_cli_reads_help_text() {
    let text = "x\n\nUsage: camforge <COMMAND>\n\nCommands:\n  design      The main job\n  fit-tissue  Identify\n              more text\n  help        Print\n\nOptions:\n  -h, --help     Print help\n";
    assert_eq!(help_commands(text), ["design", "fit-tissue"]);
    let text = "Options:\n      --model <MODEL>  Wall [default: paper] [possible values: paper, kv-coulomb]\n      --no-refine      Run\n  -h, --help           Print help\n";
    let flags = help_flags(text);
    assert_eq!(flags.keys().collect::<Vec<_>>(), ["model", "no-refine"]);
    assert_eq!(flags["model"], ["paper", "kv-coulomb"]);
}

// ---------------------------------------------------------------------------------------------
// (b) the spec keys

/// The keys of docs/spec.md's TOML block: (section, key) → whether it is only in a comment
/// (`# points = …`); the section of the top-level keys is `""`.
fn documented_spec_keys(spec_md: &str) -> (String, BTreeMap<(String, String), bool>) {
    let block = code_pieces(spec_md)
        .into_iter()
        .filter(|c| c.fence.as_deref() == Some("toml"))
        .map(|c| c.text)
        .collect::<Vec<_>>()
        .join("\n");
    let mut keys = BTreeMap::new();
    let mut section = String::new();
    for line in block.lines() {
        let t = line.trim();
        if let Some(s) = t.strip_prefix('[') {
            section = s.split(']').next().unwrap().to_string();
            continue;
        }
        let (t, commented) = match t.strip_prefix('#') {
            Some(r) => (r.trim_start(), true),
            None => (t, false),
        };
        let Some((key, _)) = t.split_once('=') else {
            continue;
        };
        let key = key.trim();
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_lowercase() || c == '_') {
            continue;
        }
        let slot = keys
            .entry((section.clone(), key.to_string()))
            .or_insert(commented);
        *slot &= commented;
    }
    (block, keys)
}

/// The block with its commented keys uncommented where the section does not already set
/// them: every documented key, once.
fn every_key_spec(block: &str, keys: &BTreeMap<(String, String), bool>) -> String {
    let mut out = String::new();
    let mut section = String::new();
    let mut seen: BTreeSet<(String, String)> = BTreeSet::new();
    for line in block.lines() {
        let t = line.trim();
        if let Some(s) = t.strip_prefix('[') {
            section = s.split(']').next().unwrap().to_string();
        }
        if let Some(r) = t.strip_prefix('#') {
            if let Some((key, _)) = r.trim_start().split_once('=') {
                let k = (section.clone(), key.trim().to_string());
                if keys.get(&k) == Some(&true) && seen.insert(k) {
                    out += r.trim_start();
                    out += "\n";
                }
            }
            continue;
        }
        out += line;
        out += "\n";
    }
    out
}

/// The spec's keys from the serde structs' source (`src/spec/sections.rs`): (section, key),
/// the top level's section `""`. A struct is a section when `SpecFile` has a field of its type.
fn struct_spec_keys(source: &str) -> BTreeSet<(String, String)> {
    // struct name → its fields (serde names)
    let mut structs: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    let mut current: Option<String> = None;
    let mut rename: Option<String> = None;
    for line in source.lines() {
        let t = line.trim();
        if let Some(r) = t.strip_prefix("pub struct ") {
            if t.ends_with('{') {
                current = Some(r.split_whitespace().next().unwrap().to_string());
                structs.insert(current.clone().unwrap(), vec![]);
            }
            continue;
        }
        if t == "}" {
            current = None;
            continue;
        }
        let Some(name) = &current else { continue };
        if let Some(r) = t.strip_prefix("#[serde(rename = \"") {
            rename = r.split('"').next().map(String::from);
        }
        if let Some((field, ty)) = t.strip_prefix("pub ").and_then(|r| r.split_once(':')) {
            let ty = ty.trim().trim_end_matches(',');
            let ty = ty
                .strip_prefix("Option<")
                .map_or(ty, |t| t.trim_end_matches('>'));
            let key = rename.take().unwrap_or_else(|| field.trim().to_string());
            structs.get_mut(name).unwrap().push((key, ty.to_string()));
        }
    }
    let mut keys = BTreeSet::new();
    for (key, ty) in &structs["SpecFile"] {
        match structs.get(ty) {
            Some(fields) => {
                for (k, _) in fields {
                    keys.insert((key.clone(), k.clone()));
                }
            }
            None => {
                keys.insert((String::new(), key.clone()));
            }
        }
    }
    keys
}

/// The drift between docs/spec.md and the structs: keys the structs have that the block does
/// not name, keys the block names that the structs lack, and the serde parse of the block
/// with every key uncommented (it refuses an unknown key: `deny_unknown_fields`).
fn spec_drift(spec_md: &str, sections_rs: &str) -> Vec<String> {
    let mut drift = Vec::new();
    let (block, documented) = documented_spec_keys(spec_md);
    let have = struct_spec_keys(sections_rs);
    let named = |(s, k): &(String, String)| {
        if s.is_empty() {
            k.clone()
        } else {
            format!("{s}.{k}")
        }
    };
    for k in &have {
        if !documented.contains_key(k) {
            drift.push(format!(
                "`{}` is accepted but not in docs/spec.md's block",
                named(k)
            ));
        }
    }
    for k in documented.keys() {
        if !have.contains(k) {
            drift.push(format!(
                "`{}` is in docs/spec.md but no spec struct has it",
                named(k)
            ));
        }
    }
    let every = every_key_spec(&block, &documented);
    if let Err(e) = toml::from_str::<camforge::spec::SpecFile>(&every) {
        drift.push(format!(
            "docs/spec.md's block with every key does not parse: {e}"
        ));
    }
    drift
}

#[test]
fn spec_docs_name_every_key_and_only_accepted_ones() {
    let spec_md = doc("docs/spec.md");
    let drift = spec_drift(&spec_md, &doc("src/spec/sections.rs"));
    assert!(
        drift.is_empty(),
        "docs/spec.md drifted:\n{}",
        drift.join("\n")
    );
    // the block as written (its commented alternatives left out) is a valid spec
    let (block, _) = documented_spec_keys(&spec_md);
    if let Err(e) = camforge::Spec::parse(std::path::Path::new("docs/spec.md"), &block) {
        panic!("docs/spec.md's block is not a valid spec: {e:#}");
    }
}

const TOY_SECTIONS: &str = "pub struct SpecFile {\n    pub name: Option<String>,\n    pub capsule: CapsuleSection,\n    pub drive: DriveSection,\n}\npub struct CapsuleSection {\n    pub sliders: i64,\n    #[serde(rename = \"r_mm\")]\n    pub radius_mm: f64,\n}\npub struct DriveSection {\n    pub speed_rpm: f64,\n}\n";

#[test]
fn checker_spec_reads_struct_fields() {
    let keys = struct_spec_keys(TOY_SECTIONS);
    let want: BTreeSet<(String, String)> = [
        ("", "name"),
        ("capsule", "sliders"),
        ("capsule", "r_mm"),
        ("drive", "speed_rpm"),
    ]
    .iter()
    .map(|(s, k)| (s.to_string(), k.to_string()))
    .collect();
    assert_eq!(keys, want);
}

#[test]
fn checker_spec_finds_missing_unknown_and_misspelt_keys() {
    let spec_md = doc("docs/spec.md");
    let sections = doc("src/spec/sections.rs");
    // a key the structs have that the docs lose
    let lost = spec_md.replace("preload_max_n = 10.0", "");
    let d = spec_drift(&lost, &sections);
    assert!(
        d.iter()
            .any(|l| l.contains("`limits.preload_max_n` is accepted but not")),
        "{d:?}"
    );
    // a key the docs invent (also refused by the parser)
    let invented = spec_md.replace(
        "speed_rpm = 10.0                        #",
        "speed_rpm = 10.0\nrpm_max = 3 #",
    );
    let d = spec_drift(&invented, &sections);
    assert!(
        d.iter()
            .any(|l| l.contains("`drive.rpm_max` is in docs/spec.md but no")),
        "{d:?}"
    );
    assert!(d.iter().any(|l| l.contains("does not parse")), "{d:?}");
    // a commented alternative counts, and is parsed too
    let misspelt = spec_md.replace("# blends_mm = [", "# blend_radii_mm = [");
    let d = spec_drift(&misspelt, &sections);
    assert!(
        d.iter()
            .any(|l| l.contains("`law.blends_mm` is accepted but not")),
        "{d:?}"
    );
    assert!(
        d.iter()
            .any(|l| l.contains("unknown field `blend_radii_mm`")),
        "{d:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// (c) the JSON keys

/// Every object key of a JSON value (at any depth, inside arrays too), with a path to it.
fn json_keys(v: &serde_json::Value, path: &str, out: &mut BTreeMap<String, String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                out.entry(k.clone()).or_insert_with(|| p.clone());
                json_keys(x, &p, out);
            }
        }
        serde_json::Value::Array(a) => {
            for x in a {
                json_keys(x, &format!("{path}[]"), out);
            }
        }
        _ => {}
    }
}

/// The words of the code spans of docs/json.md's section whose heading starts with `heading`
/// (up to the next `## `).
fn section_code_words(json_md: &str, heading: &str) -> Option<BTreeSet<String>> {
    let start = json_md.find(heading)?;
    let rest = &json_md[start + heading.len()..];
    let end = rest.find("\n## ").unwrap_or(rest.len());
    let words = code_pieces(&rest[..end])
        .iter()
        .flat_map(|c| {
            c.text
                .split(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_' || ch == '-'))
                .filter(|w| !w.is_empty())
                .map(String::from)
                .collect::<Vec<_>>()
        })
        .collect();
    Some(words)
}

/// The keys of some reports that docs/json.md's section does not name in code. Each key is
/// looked up by its own name within its command's section (`law.*` then lists `family`, …).
fn json_drift(json_md: &str, heading: &str, reports: &[serde_json::Value]) -> Vec<String> {
    let Some(words) = section_code_words(json_md, heading) else {
        return vec![format!("docs/json.md has no section `{heading}`")];
    };
    let mut keys = BTreeMap::new();
    for r in reports {
        json_keys(r, "", &mut keys);
    }
    keys.iter()
        .filter(|(k, _)| !words.contains(*k))
        .map(|(_, path)| format!("{heading}: `{path}` is not in docs/json.md"))
        .collect()
}

fn with_smoothing() -> String {
    let dir = std::env::temp_dir().join(format!("camforge-docs-drift-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text =
        doc("examples/oscar-k1.toml").replacen("[wall]\n", "[wall]\nsmoothing_lambda = 0.1\n", 1);
    assert!(text.contains("smoothing_lambda = 0.1"));
    let path = dir.join("smoothed.toml");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn json_docs_name_every_key_the_reports_have() {
    let json_md = doc("docs/json.md");
    let smoothed = with_smoothing();
    let mut analyses: Vec<serde_json::Value> =
        std::fs::read_dir(format!("{}/examples", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
            .map(|e| format!("examples/{}", e.unwrap().file_name().to_str().unwrap()))
            .filter(|p| p.ends_with(".toml"))
            .map(|p| json(&["analyze", &p, "--json"]))
            .collect();
    analyses.push(json(&["analyze", &smoothed, "--json"]));
    analyses.push(json(&[
        "analyze",
        "tests/specs/filleted-polyline.toml",
        "--json",
    ]));
    assert!(analyses.iter().any(|a| a["ideal"]["smoothed"].is_object()));
    let torques = [
        json(&[
            "torque",
            "examples/oscar-torque.toml",
            "--json",
            "--samples",
            "36",
        ]),
        json(&[
            "torque",
            "examples/oscar-k1.toml",
            "--json",
            "--samples",
            "36",
        ]),
    ];
    let torques = [
        torques[0].clone(),
        torques[1].clone(),
        json(&[
            "torque",
            "examples/oscar-contact.toml",
            "--json",
            "--samples",
            "36",
        ]),
    ];
    assert!(torques[0]["motor"].is_object());
    assert!(torques[2]["contact"].is_object());
    let simulations = [
        json(&[
            "simulate",
            "examples/oscar-k1.toml",
            "--json",
            "--steps-per-rev",
            "720",
        ]),
        json(&[
            "simulate",
            "examples/oscar-k1.toml",
            "--json",
            "--model",
            "kv-coulomb",
            "--steps-per-rev",
            "720",
        ]),
    ];
    let locomotions = [json(&[
        "locomote",
        "examples/oscar-k1.toml",
        "--json",
        "--steps-per-rev",
        "360",
        "--curve",
        "2",
        "--target-mm-s",
        "3",
    ])];
    assert!(locomotions[0]["models"]["kv-coulomb"]["curve"][0].is_object());
    let optima = [json(&["optimize", "examples/oscar-k1.toml", "--json"])];
    assert!(optima[0]["law"].is_object());
    let fits = [json(&[
        "fit-tissue",
        "tests/data/tissue-paper-10rpm.csv",
        "--json",
    ])];
    let mut drift = Vec::new();
    drift.extend(json_drift(&json_md, "## `analyze --json`", &analyses));
    drift.extend(json_drift(&json_md, "## `torque --json`", &torques));
    drift.extend(json_drift(&json_md, "## `simulate --json`", &simulations));
    drift.extend(json_drift(&json_md, "## `locomote --json`", &locomotions));
    drift.extend(json_drift(&json_md, "## `optimize --json`", &optima));
    drift.extend(json_drift(&json_md, "## `fit-tissue --json`", &fits));
    assert!(
        drift.is_empty(),
        "docs/json.md drifted:\n{}",
        drift.join("\n")
    );
    let _ = std::fs::remove_file(smoothed);
}

#[test]
fn checker_json_finds_an_undocumented_key() {
    let md = "# x\n\n## `analyze --json`\n\n| `duty.retract` | `law.*` | family |\n\n## `torque --json`\n\n`name`\n";
    let report: serde_json::Value =
        serde_json::json!({"duty": {"retract": 0.5}, "name": "k1", "law": {"family": "oscar"}});
    let d = json_drift(md, "## `analyze --json`", &[report]);
    // `name` is documented only in another command's section; `family` only outside code
    assert_eq!(
        d,
        [
            "## `analyze --json`: `law.family` is not in docs/json.md",
            "## `analyze --json`: `name` is not in docs/json.md"
        ]
    );
    let nested = serde_json::json!({"per_jumps": [{"starts": 4}]});
    let d = json_drift(md, "## `torque --json`", &[nested]);
    assert_eq!(d.len(), 2, "{d:?}");
    assert!(d[1].contains("`per_jumps[].starts`"), "{d:?}");
}

// ---------------------------------------------------------------------------------------------
// (d) the timings

/// Whether a text holds a time: a number followed by `ns`, `µs`, `ms`, `s` or `min` and then
/// no letter.
fn has_timing(text: &str) -> bool {
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if chars[i].is_ascii_digit() {
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            let mut j = i;
            while j < chars.len() && chars[j] == ' ' {
                j += 1;
            }
            let rest: String = chars[j..].iter().take(4).collect();
            for unit in ["ns", "µs", "ms", "min", "s"] {
                if let Some(after) = rest.strip_prefix(unit)
                    && !after.starts_with(|c: char| c.is_alphabetic())
                {
                    return true;
                }
            }
        } else {
            i += 1;
        }
    }
    false
}

fn has_date(text: &str) -> bool {
    let b = text.as_bytes();
    b.windows(10).any(|w| {
        w.iter().enumerate().all(|(i, c)| match i {
            4 | 7 => *c == b'-',
            _ => c.is_ascii_digit(),
        }) && w.starts_with(b"20")
    })
}

/// Whether a text holds the command that measures: a code span that runs `cargo bench`,
/// `cargo test`, `time …` or camforge.
fn has_command(text: &str) -> bool {
    code_pieces(text).iter().any(|c| {
        let t = c.text.trim();
        t.starts_with("cargo bench")
            || t.starts_with("cargo test")
            || t.starts_with("time ")
            || t.contains("camforge ")
    })
}

/// Whether the lines of a fenced block run a measuring command (`time …`, `cargo bench`,
/// camforge).
fn fence_has_command(block: &str) -> bool {
    block
        .lines()
        .map(str::trim)
        .any(|t| t.starts_with("time ") || t.starts_with("cargo bench") || t.contains("camforge "))
}

/// The blocks of a page with a timing that lack a command or a date. A block is a paragraph,
/// a list item or a table row; a table row's command may be its first cell or that of the last
/// row above with one; a fenced block of commands serves the blocks after it up to the next
/// heading; a date may be in the block or in the nearest heading above.
fn timing_drift(file: &str, text: &str) -> Vec<String> {
    struct Context {
        heading: String,
        table_command: String,
        fenced_command: bool,
    }
    let mut drift = Vec::new();
    let mut cx = Context {
        heading: String::new(),
        table_command: String::new(),
        fenced_command: false,
    };
    let mut block = String::new();
    let mut block_line = 0;
    let mut fence: Option<String> = None;
    let check = |block: &str, line: usize, cx: &Context, table: bool, drift: &mut Vec<String>| {
        if !has_timing(block) {
            return;
        }
        let above = table && has_command(&cx.table_command);
        if !(has_command(block) || above || cx.fenced_command) {
            drift.push(format!(
                "{file}:{line}: a timing without the command that measures it"
            ));
        }
        if !(has_date(block) || has_date(&cx.heading)) {
            drift.push(format!("{file}:{line}: a timing without a date"));
        }
    };
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with("```") {
            match fence.take() {
                Some(f) => cx.fenced_command |= fence_has_command(&f),
                None => fence = Some(String::new()),
            }
            continue;
        }
        if let Some(f) = &mut fence {
            f.push_str(t);
            f.push('\n');
            continue;
        }
        let new_block =
            t.is_empty() || t.starts_with('#') || t.starts_with('|') || t.starts_with("- ");
        if new_block && !block.is_empty() {
            check(&block, block_line, &cx, false, &mut drift);
            block.clear();
        }
        if t.starts_with('#') {
            cx.heading = t.to_string();
            cx.table_command.clear();
            cx.fenced_command = false;
        } else if t.starts_with('|') {
            let first = t
                .trim_start_matches('|')
                .split('|')
                .next()
                .unwrap_or("")
                .trim();
            if first.starts_with("---") {
                continue;
            }
            if !first.is_empty() {
                cx.table_command = first.to_string();
            }
            check(t, i + 1, &cx, true, &mut drift);
        } else if !t.is_empty() {
            if block.is_empty() {
                block_line = i + 1;
            }
            block.push_str(t);
            block.push('\n');
        } else {
            cx.table_command.clear();
        }
    }
    if !block.is_empty() {
        check(&block, block_line, &cx, false, &mut drift);
    }
    drift
}

#[test]
fn performance_docs_give_every_timing_its_command_and_date() {
    let drift = timing_drift("docs/performance.md", &doc("docs/performance.md"));
    assert!(
        drift.is_empty(),
        "docs/performance.md drifted:\n{}",
        drift.join("\n")
    );
}

#[test]
fn checker_timing_finds_a_bare_timing() {
    let ok = "# P\n\n## Benchmarks (measured 2026-12-18)\n\n| command | benchmark | time |\n|---|---|---|\n| `cargo bench -p x` | a | 8 µs |\n| | b | 9 ms |\n\nOn 2026-12-22, `time ./target/release/camforge design x --out y`: 1.7 s.\n";
    assert_eq!(timing_drift("p.md", ok), Vec::<String>::new());
    // a paragraph without its command, one without a date, a row of a table without dates
    let d = timing_drift(
        "p.md",
        &ok.replace(
            "`time ./target/release/camforge design x --out y`",
            "the main job",
        ),
    );
    assert_eq!(
        d,
        ["p.md:10: a timing without the command that measures it"]
    );
    let undated = "# P\n\n`time ./target/release/camforge design x --out y`: 1.7 s.\n";
    let d = timing_drift("p.md", undated);
    assert_eq!(d, ["p.md:3: a timing without a date"]);
    let d = timing_drift("p.md", &ok.replace(" (measured 2026-12-18)", ""));
    assert_eq!(
        d,
        [
            "p.md:7: a timing without a date",
            "p.md:8: a timing without a date"
        ]
    );
    // a fenced block of commands serves its section, not the next one
    let fenced = "## A (2026-12-22)\n\n```sh\ntime ./target/release/camforge design x --out y\n```\n\n| case | time |\n|---|---|\n| x | 1.3 s |\n\n## B (2026-12-22)\n\n| case | time |\n|---|---|\n| x | 1.3 s |\n";
    assert_eq!(
        timing_drift("p.md", fenced),
        ["p.md:15: a timing without the command that measures it"]
    );
    assert!(!has_timing("9.4 M cells, 12 sliders, 2 cores"));
    assert!(
        has_timing("took 4.0–4.5 min")
            && has_timing("(0.16 s with")
            && has_timing("3.8 ns per step")
    );
}
