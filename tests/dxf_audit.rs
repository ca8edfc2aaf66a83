//! An independent audit of the exported DXF, written from the DXF reference rather than with
//! the `dxf` crate that writes it: the group-code pairs are well formed, the sections open and
//! close, every handle is unique and below `$HANDSEED`, every TABLE head has a handle, the
//! owner 0 and its true entry count, every table entry a handle and its table as owner, the
//! version and units are right, every entity has a handle, every LINE/ARC/ELLIPSE carries its
//! defining groups, and every layer an entity uses is defined. And the content an R13+ reader
//! needs (ezdxf's "Minimal DXF Content, DXF R13/14 and later"): the sections HEADER, CLASSES,
//! TABLES, BLOCKS, ENTITIES, OBJECTS in this order; the nine tables with their required entries
//! (VPORT `*ACTIVE`; LTYPE ByBlock, ByLayer, Continuous; LAYER 0; STYLE and DIMSTYLE STANDARD;
//! APPID ACAD; BLOCK_RECORD `*MODEL_SPACE`, `*PAPER_SPACE`; VIEW and UCS possibly empty); the
//! blocks `*MODEL_SPACE` and `*PAPER_SPACE`, empty, BLOCK and ENDBLK owned by their block
//! record; the root dictionary (the first object, owner 0) with an entry ACAD_GROUP naming a
//! dictionary the root owns; every entity owned by the `*MODEL_SPACE` record.

use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::process::Command;

fn export(spec: &str) -> String {
    let out = std::env::temp_dir().join(format!(
        "camforge-audit-{}-{}",
        spec.replace('/', "_"),
        std::process::id()
    ));
    let run = Command::new(env!("CARGO_BIN_EXE_camforge"))
        .args(["export", spec, "--out", out.to_str().unwrap(), "--force"])
        .current_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")))
        .output()
        .expect("run camforge");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(out.join("cam.dxf")).expect("an ASCII DXF");
    std::fs::remove_dir_all(&out).unwrap();
    text
}

fn pairs(text: &str) -> Vec<(i32, String)> {
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines.len().is_multiple_of(2), "a DXF is pairs of lines");
    lines
        .chunks(2)
        .enumerate()
        .map(|(i, c)| {
            let code = c[0]
                .trim()
                .parse::<i32>()
                .unwrap_or_else(|_| panic!("pair {i}: group code {:?} is not an integer", c[0]));
            (code, c[1].trim().to_string())
        })
        .collect()
}

fn audit(text: &str) {
    let p = pairs(text);
    assert_eq!(
        p.last().map(|(c, v)| (*c, v.as_str())),
        Some((0, "EOF")),
        "the file ends with EOF"
    );
    // sections
    let mut sections = Vec::new();
    let mut open = false;
    for w in p.windows(2) {
        if w[0] == (0, "SECTION".into()) {
            assert!(!open, "a SECTION opens inside another");
            open = true;
            assert_eq!(w[1].0, 2);
            sections.push(w[1].1.clone());
        }
        if w[0] == (0, "ENDSEC".into()) {
            assert!(open, "ENDSEC without SECTION");
            open = false;
        }
    }
    assert!(!open, "a SECTION is not closed");
    assert_eq!(
        sections,
        [
            "HEADER", "CLASSES", "TABLES", "BLOCKS", "ENTITIES", "OBJECTS"
        ],
        "the sections of an R13+ file, in order"
    );
    // header variables
    let var = |name: &str| -> Vec<(i32, String)> {
        let i = p
            .iter()
            .position(|(c, v)| *c == 9 && v == name)
            .unwrap_or_else(|| panic!("{name} missing"));
        p[i + 1..]
            .iter()
            .take_while(|(c, _)| *c != 9 && *c != 0)
            .cloned()
            .collect()
    };
    assert_eq!(var("$ACADVER")[0].1, "AC1015", "R2000");
    assert_eq!(var("$INSUNITS")[0].1, "4", "millimetres");
    let seed = u64::from_str_radix(&var("$HANDSEED")[0].1, 16).expect("hex $HANDSEED");
    // handles (after the HEADER, whose `$HANDSEED` value is itself written with group code 5)
    let header_end = p
        .iter()
        .position(|(c, v)| *c == 0 && v == "ENDSEC")
        .expect("the HEADER closes");
    let mut seen = HashSet::new();
    for (c, v) in &p[header_end..] {
        if *c == 5 || *c == 105 {
            let h =
                u64::from_str_radix(v, 16).unwrap_or_else(|_| panic!("handle {v:?} is not hex"));
            assert!(seen.insert(h), "handle {v} used twice");
            assert!(h < seed, "handle {v} not below $HANDSEED {seed:x}");
        }
    }
    // symbol tables: every head has one handle, the owner 0 and the number of its entries in
    // its 70; every entry starts with its handle (group 105 in a DIMSTYLE, whose group 5 is
    // DIMBLK) and, after any `102 {…}` groups, names its table as owner (330)
    let tables = p
        .iter()
        .position(|(c, v)| *c == 2 && v == "TABLES")
        .expect("a TABLES section");
    let next_zero = |i: usize| {
        i + p[i..]
            .iter()
            .position(|(c, _)| *c == 0)
            .expect("a 0 group follows")
    };
    let mut names = Vec::new();
    // per table: its handle and its entries' (upper-case name, handle)
    let mut table_entries: HashMap<String, (String, Vec<(String, String)>)> = HashMap::new();
    let mut i = tables + 1;
    while p[i] != (0, "ENDSEC".into()) {
        assert_eq!(p[i], (0, "TABLE".into()), "pair {i}: a TABLE expected");
        let head_end = next_zero(i + 1);
        let head = &p[i + 1..head_end];
        let group = |code: i32| -> Vec<&str> {
            head.iter()
                .filter(|(c, _)| *c == code)
                .map(|(_, v)| v.as_str())
                .collect()
        };
        let name = group(2).first().expect("a table name").to_string();
        let handle = match group(5)[..] {
            [h] => h.to_string(),
            ref h => panic!("table {name} has {} handles", h.len()),
        };
        assert!(
            u64::from_str_radix(&handle, 16).is_ok_and(|h| h != 0),
            "table {name}: handle {handle:?}"
        );
        assert_eq!(group(330), ["0"], "table {name}: owner");
        let count: usize = match group(70)[..] {
            [n] => n.parse().expect("an entry count"),
            _ => panic!("table {name} has no single entry count (70)"),
        };
        let mut j = head_end;
        let mut entries = 0;
        let mut listed = Vec::new();
        while p[j] != (0, "ENDTAB".into()) {
            assert_eq!(p[j].0, 0);
            assert_eq!(p[j].1, name, "an entry of table {name}");
            let end = next_zero(j + 1);
            let e = &p[j + 1..end];
            let code = if name == "DIMSTYLE" { 105 } else { 5 };
            assert_eq!(e[0].0, code, "{name} entry at pair {j}: handle group");
            let mut k = 1;
            while e[k].0 == 102 && e[k].1.starts_with('{') {
                k += 1 + e[k..].iter().position(|x| *x == (102, "}".into())).unwrap();
            }
            assert_eq!(
                e[k],
                (330, handle.clone()),
                "{name} entry {} at pair {j}: owner",
                e[0].1
            );
            let entry_name = e.iter().find(|(c, _)| *c == 2).map_or("", |(_, v)| v);
            listed.push((entry_name.to_uppercase(), e[0].1.clone()));
            entries += 1;
            j = end;
        }
        assert_eq!(
            count, entries,
            "table {name}: 70 = {count}, {entries} entries"
        );
        assert!(
            table_entries
                .insert(name.clone(), (handle, listed))
                .is_none(),
            "table {name} twice"
        );
        names.push(name);
        i = j + 1;
    }
    // the nine tables of an R13+ file and the entries each needs (VIEW and UCS may be empty)
    for (t, required) in [
        ("VPORT", &["*ACTIVE"][..]),
        ("LTYPE", &["BYBLOCK", "BYLAYER", "CONTINUOUS"]),
        ("LAYER", &["0"]),
        ("STYLE", &["STANDARD"]),
        ("VIEW", &[]),
        ("UCS", &[]),
        ("APPID", &["ACAD"]),
        ("DIMSTYLE", &["STANDARD"]),
        ("BLOCK_RECORD", &["*MODEL_SPACE", "*PAPER_SPACE"]),
    ] {
        let (_, listed) = table_entries
            .get(t)
            .unwrap_or_else(|| panic!("table {t} missing: {names:?}"));
        for r in required {
            assert!(
                listed.iter().any(|(n, _)| n == r),
                "table {t} has no entry {r}: {listed:?}"
            );
        }
    }
    let record = |name: &str| -> String {
        let (_, records) = &table_entries["BLOCK_RECORD"];
        let found: Vec<&String> = records
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, h)| h)
            .collect();
        assert_eq!(found.len(), 1, "one block record {name}: {records:?}");
        found[0].clone()
    };
    let (model, paper) = (record("*MODEL_SPACE"), record("*PAPER_SPACE"));
    // the objects of a section: from each 0 pair up to the next (the section's own pairs left out)
    let section_objects = |name: &str| -> Vec<&[(i32, String)]> {
        let start = 1 + p
            .windows(2)
            .position(|w| w[0] == (0, "SECTION".into()) && w[1] == (2, name.into()))
            .unwrap_or_else(|| panic!("no {name} section"));
        let end = start
            + p[start..]
                .iter()
                .position(|x| *x == (0, "ENDSEC".into()))
                .unwrap();
        let mut objects = Vec::new();
        let mut k = start + 1;
        while k < end {
            let next = k
                + 1
                + p[k + 1..end]
                    .iter()
                    .position(|(c, _)| *c == 0)
                    .unwrap_or(end - k - 1);
            objects.push(&p[k..next]);
            k = next;
        }
        objects
    };
    let owner = |o: &[(i32, String)]| -> Option<String> {
        // after the handle and any `102 {…}` groups
        let mut k = 1 + usize::from(o.get(1).is_some_and(|(c, _)| *c == 5));
        while o
            .get(k)
            .is_some_and(|(c, v)| *c == 102 && v.starts_with('{'))
        {
            k += 1 + o[k..].iter().position(|x| *x == (102, "}".into())).unwrap();
        }
        o.get(k).filter(|(c, _)| *c == 330).map(|(_, v)| v.clone())
    };
    let group_of = |o: &[(i32, String)], code: i32| -> Option<String> {
        o.iter().find(|(c, _)| *c == code).map(|(_, v)| v.clone())
    };
    // BLOCKS: *MODEL_SPACE and *PAPER_SPACE, each an empty BLOCK … ENDBLK with handles, owned
    // by its block record
    let blocks = section_objects("BLOCKS");
    for (name, rec) in [("*MODEL_SPACE", &model), ("*PAPER_SPACE", &paper)] {
        let at = blocks
            .iter()
            .position(|b| {
                b[0] == (0, "BLOCK".into())
                    && group_of(b, 2).is_some_and(|n| n.eq_ignore_ascii_case(name))
            })
            .unwrap_or_else(|| panic!("no block {name}"));
        let end = blocks.get(at + 1).expect("ENDBLK");
        assert_eq!(
            end[0],
            (0, "ENDBLK".into()),
            "block {name} is empty and closed"
        );
        for (part, o) in [("BLOCK", blocks[at]), ("ENDBLK", *end)] {
            assert_eq!(o[1].0, 5, "{name} {part}: handle");
            assert_eq!(owner(o).as_ref(), Some(rec), "{name} {part}: owner");
        }
    }
    // OBJECTS: the root dictionary first, owner 0, with ACAD_GROUP naming a dictionary it owns
    let objects = section_objects("OBJECTS");
    let root = objects.first().expect("an object: the root dictionary");
    assert_eq!(
        root[0],
        (0, "DICTIONARY".into()),
        "the root dictionary first"
    );
    assert_eq!(
        owner(root).as_deref(),
        Some("0"),
        "the root dictionary's owner"
    );
    let group = root
        .windows(2)
        .find(|w| w[0] == (3, "ACAD_GROUP".into()) && (w[1].0 == 350 || w[1].0 == 360))
        .map(|w| w[1].1.clone())
        .expect("the root dictionary has an entry ACAD_GROUP");
    let target = objects
        .iter()
        .find(|o| o[0].0 == 0 && o.get(1) == Some(&(5, group.clone())))
        .unwrap_or_else(|| panic!("ACAD_GROUP names {group}, which is no object"));
    assert_eq!(
        target[0],
        (0, "DICTIONARY".into()),
        "ACAD_GROUP is a dictionary"
    );
    assert_eq!(
        owner(target),
        Some(root[1].1.clone()),
        "ACAD_GROUP's owner is the root"
    );
    // layers defined in the LAYER table
    let mut layers = HashSet::new();
    let mut in_layer = false;
    for (c, v) in &p {
        if *c == 0 {
            in_layer = v == "LAYER";
        } else if in_layer && *c == 2 {
            layers.insert(v.clone());
        }
    }
    // entities
    let start = p
        .iter()
        .position(|(c, v)| *c == 2 && v == "ENTITIES")
        .unwrap();
    let end = start
        + p[start..]
            .iter()
            .position(|(c, v)| *c == 0 && v == "ENDSEC")
            .unwrap();
    let mut counts: HashMap<String, usize> = HashMap::new();
    let mut i = start + 1;
    while i < end {
        let kind = p[i].1.clone();
        let j = i
            + 1
            + p[i + 1..end]
                .iter()
                .position(|(c, _)| *c == 0)
                .unwrap_or(end - i - 1);
        let codes: HashMap<i32, &str> = p[i + 1..j].iter().map(|(c, v)| (*c, v.as_str())).collect();
        assert!(codes.contains_key(&5), "{kind} at pair {i} has no handle");
        assert_eq!(
            owner(&p[i..j]).as_ref(),
            Some(&model),
            "{kind} at pair {i}: owner, the *MODEL_SPACE record"
        );
        let need: &[i32] = match kind.as_str() {
            "LINE" => &[8, 10, 20, 11, 21],
            "ARC" => &[8, 10, 20, 40, 50, 51],
            "ELLIPSE" => &[8, 10, 20, 11, 21, 40, 41, 42],
            "CIRCLE" => &[8, 10, 20, 40],
            "TEXT" => &[8, 10, 20, 40, 1],
            _ => &[8],
        };
        for code in need {
            assert!(
                codes.contains_key(code),
                "{kind} at pair {i} lacks group {code}"
            );
        }
        for code in [10, 20, 11, 21, 40, 50, 51] {
            if let Some(v) = codes.get(&code) {
                assert!(
                    v.parse::<f64>().is_ok_and(f64::is_finite),
                    "{kind} group {code} = {v:?}"
                );
            }
        }
        assert!(
            layers.contains(codes[&8]),
            "{kind} on undefined layer {}",
            codes[&8]
        );
        *counts.entry(kind).or_default() += 1;
        i = j;
    }
    assert!(counts.get("LINE").copied().unwrap_or(0) > 0, "{counts:?}");
    assert!(
        !counts.contains_key("LWPOLYLINE") && !counts.contains_key("SPLINE"),
        "no approximated curves: {counts:?}"
    );
}

#[test]
fn dxf_audit_oscar_k1() {
    audit(&export("examples/oscar-k1.toml"));
}

#[test]
fn dxf_audit_filleted_polyline() {
    let text = export("tests/specs/filleted-polyline.toml");
    audit(&text);
    assert!(
        pairs(&text).iter().any(|(c, v)| *c == 0 && v == "ARC"),
        "fillets are true arcs"
    );
    // FreeCAD's default importer draws an ELLIPSE whole: the arcs at r_in/r_out are ARCs
    assert!(
        !pairs(&text).iter().any(|(c, v)| *c == 0 && v == "ELLIPSE"),
        "no ELLIPSE"
    );
    let p = pairs(&text);
    // 3 exact arcs on each of PITCH and SURFACE, and more fitted ones at r_in and r_out
    let arcs = p.iter().filter(|(c, v)| *c == 0 && v == "ARC").count();
    assert!(arcs > 6 + 2 * 3, "{arcs} ARCs");
    // every TEXT line fits 80 characters
    for (c, v) in &p {
        if *c == 1 {
            assert!(v.chars().count() <= 80, "{v:?}");
        }
    }
}

/// The pairs written back as the `dxf` crate writes them.
fn join(pairs: &[(i32, String)]) -> String {
    pairs
        .iter()
        .map(|(c, v)| format!("{c:>3}\r\n{v}\r\n"))
        .collect()
}

/// `text` with the pairs changed by `f`.
fn edit(text: &str, f: impl FnOnce(&mut Vec<(i32, String)>)) -> String {
    let mut p = pairs(text);
    f(&mut p);
    join(&p)
}

/// Removes the pairs from `p[i]` through the next `(0, end)`.
fn cut(p: &mut Vec<(i32, String)>, i: usize, end: &str) {
    let j = find(p, i + 1, 0, end);
    p.drain(i..=j);
}

/// Index of the `0 TABLE` of the table `name`.
fn table_at(p: &[(i32, String)], name: &str) -> usize {
    find(p, 0, 2, name) - 1
}

/// Index of the first pair `(code, value)` at or after `from`.
fn find(p: &[(i32, String)], from: usize, code: i32, value: &str) -> usize {
    from + p[from..]
        .iter()
        .position(|(c, v)| *c == code && v == value)
        .unwrap_or_else(|| panic!("no ({code}, {value}) after pair {from}"))
}

#[test]
fn dxf_audit_catches_broken_files() {
    let text = export("examples/oscar-k1.toml");
    // the mutations below rewrite the pairs (values trimmed): unmutated, that passes
    audit(&join(&pairs(&text)));
    // the file has CRLF line ends
    let broken = [
        text.replacen("\r\nAC1015\r\n", "\r\nAC1009\r\n", 1),
        text.replacen("\r\n  8\r\nPITCH\r\n", "\r\n  8\r\nNOPE\r\n", 1),
        {
            // the first LINE loses its end point's x (group 11 becomes 12)
            let i = text.find("\r\nLINE\r\n").unwrap();
            let j = i + text[i..].find("\r\n 11\r\n").unwrap();
            format!("{}\r\n 12\r\n{}", &text[..j], &text[j + 7..])
        },
        text.replacen("\r\n  5\r\n17\r\n", "\r\n  5\r\n18\r\n", 1),
        text.trim_end()
            .trim_end_matches("EOF")
            .trim_end()
            .to_string(),
        // the first TABLE head loses its handle (as the dxf crate writes it)
        edit(&text, |p| {
            let i = find(p, 0, 0, "TABLE");
            let h = i + p[i..].iter().position(|(c, _)| *c == 5).unwrap();
            p.remove(h);
        }),
        // a TABLE head's owner is not 0
        edit(&text, |p| {
            let i = find(p, find(p, 0, 0, "TABLE"), 330, "0");
            p[i].1 = "1".into();
        }),
        // the LAYER table counts one entry too few
        edit(&text, |p| {
            let t = find(p, 0, 2, "LAYER");
            let i = t + p[t..].iter().position(|(c, _)| *c == 70).unwrap();
            let n: usize = p[i].1.parse().unwrap();
            assert!(n > 0);
            p[i].1 = format!("{:>6}", n - 1);
        }),
        // the first LAYER entry names another owner than its table
        edit(&text, |p| {
            let i = find(p, find(p, 0, 2, "LAYER"), 0, "LAYER");
            let o = i + p[i..].iter().position(|(c, _)| *c == 330).unwrap();
            p[o].1 = "1".into();
        }),
        // a LAYER entry without its owner
        edit(&text, |p| {
            let i = find(p, find(p, 0, 2, "LAYER"), 0, "LAYER");
            let o = i + p[i..].iter().position(|(c, _)| *c == 330).unwrap();
            p.remove(o);
        }),
        // a DIMSTYLE entry's handle with group code 5 (DIMBLK in a DIMSTYLE)
        edit(&text, |p| {
            let i = find(p, 0, 0, "DIMSTYLE");
            assert_eq!(p[i + 1].0, 105);
            p[i + 1].0 = 5;
        }),
        // a table head's handle used again by an entity
        edit(&text, |p| {
            let i = find(p, 0, 0, "TABLE");
            let h = i + p[i..].iter().position(|(c, _)| *c == 5).unwrap();
            let e = find(p, find(p, 0, 2, "ENTITIES"), 0, "LINE");
            p[e + 1].1 = p[h].1.clone();
        }),
    ];
    // R13+ content: a file missing each piece of it
    let mut missing: Vec<(String, String)> = Vec::new();
    for section in ["CLASSES", "BLOCKS", "OBJECTS"] {
        missing.push((
            edit(&text, |p| {
                let i = find(p, 0, 2, section) - 1;
                cut(p, i, "ENDSEC");
            }),
            "the sections of an R13+ file, in order".into(),
        ));
    }
    // the sections out of order: OBJECTS before ENTITIES
    missing.push((
        edit(&text, |p| {
            let o = find(p, 0, 2, "OBJECTS") - 1;
            let objects: Vec<_> = p.drain(o..find(p, o, 0, "ENDSEC") + 1).collect();
            let e = find(p, 0, 2, "ENTITIES") - 1;
            p.splice(e..e, objects);
        }),
        "the sections of an R13+ file, in order".into(),
    ));
    for table in [
        "VPORT",
        "LTYPE",
        "LAYER",
        "STYLE",
        "VIEW",
        "UCS",
        "APPID",
        "DIMSTYLE",
        "BLOCK_RECORD",
    ] {
        missing.push((
            edit(&text, |p| {
                let i = table_at(p, table);
                cut(p, i, "ENDTAB");
            }),
            format!("table {table} missing"),
        ));
    }
    // a required entry renamed (the entry stays, so its table's count stays right)
    for (table, entry) in [
        ("VPORT", "*ACTIVE"),
        ("LTYPE", "BYBLOCK"),
        ("LTYPE", "BYLAYER"),
        ("LTYPE", "CONTINUOUS"),
        ("LAYER", "0"),
        ("STYLE", "STANDARD"),
        ("APPID", "ACAD"),
        ("DIMSTYLE", "STANDARD"),
        ("BLOCK_RECORD", "*MODEL_SPACE"),
        ("BLOCK_RECORD", "*PAPER_SPACE"),
    ] {
        missing.push((
            edit(&text, |p| {
                let i = find(p, table_at(p, table), 2, entry);
                assert!(
                    i < find(p, table_at(p, table), 0, "ENDTAB"),
                    "{entry} in {table}"
                );
                p[i].1 = "OTHER".into();
            }),
            format!("table {table} has no entry {entry}"),
        ));
    }
    for block in ["*MODEL_SPACE", "*PAPER_SPACE"] {
        // the block missing
        missing.push((
            edit(&text, |p| {
                let i = find(p, find(p, 0, 2, "BLOCKS"), 2, block);
                let b = (0..i).rev().find(|&k| p[k] == (0, "BLOCK".into())).unwrap();
                cut(p, b, "ENDBLK");
                let e = b + p[b..].iter().position(|(c, _)| *c == 0).unwrap();
                p.drain(b..e);
            }),
            format!("no block {block}"),
        ));
        // its BLOCK, then its ENDBLK, owned by the other record
        for part in ["BLOCK", "ENDBLK"] {
            missing.push((
                edit(&text, |p| {
                    let i = find(p, find(p, 0, 2, "BLOCKS"), 2, block);
                    let b = (0..i).rev().find(|&k| p[k] == (0, "BLOCK".into())).unwrap();
                    let at = find(p, b, 0, part);
                    let o = at + p[at..].iter().position(|(c, _)| *c == 330).unwrap();
                    let other = if block == "*MODEL_SPACE" {
                        "*PAPER_SPACE"
                    } else {
                        "*MODEL_SPACE"
                    };
                    let r = find(p, find(p, 0, 2, "BLOCK_RECORD") + 1, 2, other);
                    let h = (0..r).rev().find(|&k| p[k].0 == 5).unwrap();
                    p[o].1 = p[h].1.clone();
                }),
                format!("{block} {part}: owner"),
            ));
        }
    }
    // the root dictionary: its owner 0 missing; no ACAD_GROUP entry; ACAD_GROUP names a
    // missing object; the ACAD_GROUP dictionary owned by another object
    missing.push((
        edit(&text, |p| {
            let i = find(p, find(p, 0, 2, "OBJECTS"), 330, "0");
            p.remove(i);
        }),
        "the root dictionary's owner".into(),
    ));
    missing.push((
        edit(&text, |p| {
            let i = find(p, 0, 3, "ACAD_GROUP");
            p[i].1 = "ACAD_OTHER".into();
        }),
        "has an entry ACAD_GROUP".into(),
    ));
    missing.push((
        edit(&text, |p| {
            let i = find(p, 0, 3, "ACAD_GROUP") + 1;
            p[i].1 = "FFFF".into();
        }),
        "which is no object".into(),
    ));
    missing.push((
        edit(&text, |p| {
            let o = find(p, 0, 2, "OBJECTS");
            let second = find(p, find(p, o, 0, "DICTIONARY") + 1, 0, "DICTIONARY");
            let i = find(
                p,
                second,
                330,
                &p[find(p, o, 0, "DICTIONARY") + 1].1.clone(),
            );
            p[i].1 = "0".into();
        }),
        "ACAD_GROUP's owner is the root".into(),
    ));
    // an entity without its owner, and one in the paper space's record
    missing.push((
        edit(&text, |p| {
            let e = find(p, find(p, 0, 2, "ENTITIES"), 0, "LINE");
            assert_eq!(p[e + 2].0, 330);
            p.remove(e + 2);
        }),
        "owner, the *MODEL_SPACE record".into(),
    ));
    missing.push((
        edit(&text, |p| {
            let r = find(p, find(p, 0, 2, "BLOCK_RECORD") + 1, 2, "*PAPER_SPACE");
            let h = (0..r).rev().find(|&k| p[k].0 == 5).unwrap();
            let e = find(p, find(p, 0, 2, "ENTITIES"), 0, "CIRCLE");
            p[e + 2].1 = p[h].1.clone();
        }),
        "owner, the *MODEL_SPACE record".into(),
    ));
    for (i, b) in broken.iter().enumerate() {
        assert_ne!(b, &text, "mutation {i} did not apply");
        let caught = std::panic::catch_unwind(|| audit(b)).is_err();
        assert!(caught, "mutation {i} passed the audit");
    }
    // each caught by the check meant for it
    for (b, why) in &missing {
        assert_ne!(b, &text, "mutation {why:?} did not apply");
        let message = match std::panic::catch_unwind(|| audit(b)) {
            Ok(()) => panic!("mutation {why:?} passed the audit"),
            Err(e) => e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default(),
        };
        assert!(
            message.contains(why.as_str()),
            "{why:?} caught as: {message}"
        );
    }
}
