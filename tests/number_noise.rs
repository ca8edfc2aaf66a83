//! Issue 19.3: no human-facing number shows the machine's float noise. Every text output of
//! every example — `report.md`, `design.toml`, the terminal texts of `design`/`export`,
//! `analyze`, `torque`, `optimize` and `simulate`, and the SVG plots' text labels — is scanned
//! for digit runs (`0000000`, `9999999`), the machine's exponent notation (`9.16e0`,
//! `2.3e-23`), negative zeros (`-0.0`, `-0`) and, in the plots, integers written as
//! `12.0`.

mod common;

use std::path::Path;

use common::{camforge, camforge_ok};

/// The noise found in `text` (from `source`), one line per hit with its context.
fn noise(source: &str, text: &str, plot: bool) -> Vec<String> {
    let b = text.as_bytes();
    let digit = |i: usize| i < b.len() && b[i].is_ascii_digit();
    let mut hits = Vec::new();
    let mut hit = |i: usize, len: usize, what: &str| {
        let mut lo = i.saturating_sub(40);
        while !text.is_char_boundary(lo) {
            lo -= 1;
        }
        let mut hi = (i + len + 30).min(text.len());
        while !text.is_char_boundary(hi) {
            hi += 1;
        }
        hits.push(format!(
            "{source}: {what}: …{}…",
            text[lo..hi].replace('\n', " ")
        ));
    };
    for run in ["0000000", "9999999"] {
        for (i, _) in text.match_indices(run) {
            hit(i, run.len(), "a digit run");
        }
    }
    for i in 0..b.len() {
        // `1e-9`, `9.16e0`, `2.3E+5`: a digit, e, an optional sign, a digit
        if (b[i] == b'e' || b[i] == b'E') && i > 0 && digit(i - 1) {
            let j = if i + 1 < b.len() && (b[i + 1] == b'-' || b[i + 1] == b'+') {
                i + 2
            } else {
                i + 1
            };
            if digit(j) {
                hit(i, 2, "exponent notation");
            }
        }
        // a negative zero: `-0`, `-0.0`, `-0.000` not followed by another digit
        if b[i] == b'-' && digit(i + 1) && b[i + 1] == b'0' && !(i > 0 && digit(i - 1)) {
            let mut j = i + 2;
            if j < b.len() && b[j] == b'.' {
                j += 1;
                while j < b.len() && b[j] == b'0' {
                    j += 1;
                }
            }
            if !(digit(j) || j < b.len() && b[j] == b'.') {
                hit(i, j - i, "a negative zero");
            }
        }
        // in a plot, an integer tick or count written as `12.0`
        if plot && b[i] == b'.' && i > 0 && digit(i - 1) && i + 1 < b.len() && b[i + 1] == b'0' {
            let mut k = i;
            while k > 0 && digit(k - 1) {
                k -= 1;
            }
            let before_ok = k == 0 || !(b[k - 1] == b'.' || digit(k - 1));
            if before_ok && !digit(i + 2) && !(i + 2 < b.len() && b[i + 2] == b'.') {
                hit(k, i + 2 - k, "an integer written with .0");
            }
        }
    }
    hits
}

/// The text labels of an SVG.
fn svg_text(svg: &str) -> String {
    let mut out = String::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let Some(open) = rest.find('>') else { break };
        let Some(close) = rest.find("</text>") else {
            break;
        };
        out.push_str(&rest[open + 1..close]);
        out.push('\n');
        rest = &rest[close..];
    }
    out
}

fn stdout_of(args: &[&str]) -> String {
    String::from_utf8(camforge_ok(args).stdout).unwrap()
}

#[test]
fn noise_detector_finds_what_it_should() {
    let found = |t: &str, plot: bool| !noise("t", t, plot).is_empty();
    for bad in [
        "blends_mm = [0.15000000015]",
        "347.97248198327344 and 0.3999999999",
        "difference 9.16e0 mm³",
        "within 2.3e-23 mm",
        "tolerance -0.000000029999999884925615",
        "a tick -0.0 here",
        "-0 mm",
    ] {
        assert!(found(bad, false), "{bad}");
    }
    assert!(found("12.0", true) && found("-600000.0", true));
    for good in [
        "-0.05 N",
        "10.0070309",
        "θ = 359.2109965",
        "1.6 × 10⁻⁸",
        "0.15",
        "v1.0.2",
        "12 sliders",
        "E-6 wire",
        "10.0",
    ] {
        assert!(!found(good, false), "{good}");
    }
    assert!(!found("0.5", true) && !found("10.05", true));
}

#[test]
fn example_outputs_show_no_float_noise() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scratch = std::env::temp_dir().join(format!("camforge-noise-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let mut examples: Vec<String> = std::fs::read_dir(root.join("examples"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    examples.sort();
    assert!(examples.len() >= 7, "{examples:?}");
    let mut hits = Vec::new();
    for name in &examples {
        let spec = format!("examples/{name}");
        let text = std::fs::read_to_string(root.join(&spec)).unwrap();
        let optimised = text.contains("\n[optimize]");
        let out = scratch.join(name.trim_end_matches(".toml"));
        let command = if optimised { "design" } else { "export" };
        let written = stdout_of(&[command, &spec, "--out", out.to_str().unwrap()]);
        hits.extend(noise(&format!("{command} {name}"), &written, false));
        for f in std::fs::read_dir(&out).unwrap() {
            let path = f.unwrap().path();
            let file = path.file_name().unwrap().to_str().unwrap().to_string();
            let source = format!("{name}: {file}");
            match path.extension().and_then(|e| e.to_str()) {
                Some("md") | Some("toml") => hits.extend(noise(
                    &source,
                    &std::fs::read_to_string(&path).unwrap(),
                    false,
                )),
                // the G-code's comments (its words are machine data)
                Some("nc") => {
                    let comments: String = std::fs::read_to_string(&path)
                        .unwrap()
                        .lines()
                        .filter(|l| l.starts_with('('))
                        .map(|l| format!("{l}\n"))
                        .collect();
                    hits.extend(noise(&source, &comments, false))
                }
                Some("svg") => hits.extend(noise(
                    &source,
                    &svg_text(&std::fs::read_to_string(&path).unwrap()),
                    true,
                )),
                _ => {}
            }
        }
        let mut terminal = vec![vec!["analyze", &spec]];
        if text.contains("\n[spring]") {
            terminal.push(vec!["torque", &spec]);
        }
        if optimised {
            terminal.push(vec!["optimize", &spec]);
        }
        terminal.push(vec!["simulate", &spec, "--steps-per-rev", "720"]);
        for args in terminal {
            let run = camforge(&args);
            let text = String::from_utf8_lossy(&run.stdout).to_string()
                + &String::from_utf8_lossy(&run.stderr);
            hits.extend(noise(&args.join(" "), &text, false));
        }
    }
    std::fs::remove_dir_all(&scratch).unwrap();
    assert!(
        hits.is_empty(),
        "float noise in the outputs:\n{}",
        hits.join("\n")
    );
}
