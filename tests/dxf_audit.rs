//! An independent audit of the exported DXF, written from the DXF reference rather than with
//! the `dxf` crate that writes it: the group-code pairs are well formed, the sections open and
//! close, every handle is unique and below `$HANDSEED`, the version and units are right, every
//! LINE/ARC/ELLIPSE carries its defining groups, and every layer an entity uses is defined.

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
    for s in ["HEADER", "TABLES", "ENTITIES"] {
        assert!(
            sections.iter().any(|x| x == s),
            "section {s} missing: {sections:?}"
        );
    }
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
    assert!(
        pairs(&text).iter().any(|(c, v)| *c == 0 && v == "ELLIPSE"),
        "arcs at r_in/r_out are ellipses"
    );
}

#[test]
fn dxf_audit_catches_broken_files() {
    let text = export("examples/oscar-k1.toml");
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
    ];
    for (i, b) in broken.iter().enumerate() {
        assert_ne!(b, &text, "mutation {i} did not apply");
        let caught = std::panic::catch_unwind(|| audit(b)).is_err();
        assert!(caught, "mutation {i} passed the audit");
    }
}
