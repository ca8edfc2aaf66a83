//! The hardening regression cases of `tests/cases/hardening/` (each spec's first line says
//! the command, what camforge did and what it should do), as end-to-end tests of the binary.
//! The slow cases check their outcome only, with no timing assert; their speed is measured by
//! hand in `docs/performance.md`.

use std::path::PathBuf;

mod common;
use common::*;

/// A case's path, relative to the workspace root (where `camforge` runs).
fn case(name: &str) -> String {
    format!("tests/cases/hardening/{name}.toml")
}

/// A scratch directory, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("camforge-hardening-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs camforge, requires exit code 2 without a panic, and returns standard error.
fn bad_input(args: &[&str]) -> String {
    let out = camforge(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// The case `name` with `from` replaced by `to`, written into `s`; its path.
fn variant(s: &Scratch, name: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(case(name)).unwrap();
    assert!(text.contains(from), "{name} has no {from:?}");
    let p = s.0.join(format!("{name}.toml"));
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn gcode_zero_feed_is_refused_and_the_slowest_feed_keeps_significant_digits() {
    // the case's 1e-7 mm/min: refused, naming the key and the range
    let err = bad_input(&["export", &case("gcode-zero-feed"), "--out", "unused"]);
    assert!(
        err.ends_with(
            ":33:1: key `export.feed_mm_per_min`: 1e-7 mm/min must lie in [0.01, 10000] mm/min, the feeds a machine cuts at\n"
        ),
        "{err}"
    );
    // above the range too
    let s = Scratch::new("feed");
    let fast = variant(
        &s,
        "gcode-zero-feed",
        "feed_mm_per_min = 1e-7",
        "feed_mm_per_min = 10001",
    );
    let err = bad_input(&["export", &fast, "--out", "unused"]);
    assert!(
        err.contains("key `export.feed_mm_per_min`: 10001 mm/min must lie in"),
        "{err}"
    );
    // the slowest feed taken: every F word keeps five significant digits
    let slow = variant(
        &s,
        "gcode-zero-feed",
        "feed_mm_per_min = 1e-7",
        "feed_mm_per_min = 0.01",
    );
    let out = s.0.join("o");
    camforge_ok(&["export", &slow, "--out", out.to_str().unwrap()]);
    let nc = std::fs::read_to_string(out.join("machining.nc")).unwrap();
    assert!(
        nc.contains("(feed 0.01 mm/min along the path at r_p"),
        "{nc}"
    );
    let mut words = 0;
    for f in nc.lines().filter_map(|l| l.split(" F").nth(1)) {
        let v: f64 = f.parse().unwrap();
        assert!(v > 0.0, "an F word rounds to zero: F{f}");
        // five significant digits: the word's digits after its leading zeros
        let digits = f.trim_start_matches(['0', '.']).len();
        assert!(digits >= 5, "F{f}");
        words += 1;
    }
    assert!(words > 700, "{words} F words");
}

#[test]
fn limits_stroke_subnormal_is_bad_input() {
    let err = bad_input(&["optimize", &case("limits-stroke-subnormal"), "--json"]);
    assert!(
        err.ends_with(":58:1: key `limits.stroke_mm`: 2.2250738585072014e-308 mm is below the smallest stroke camforge takes, 0.001 mm\n"),
        "{err}"
    );
}

#[test]
fn separation_margin_out_of_range_is_bad_input() {
    let err = bad_input(&["optimize", &case("separation-margin-negative"), "--json"]);
    assert!(
        err.contains(
            ":64:1: key `limits.min_separation_margin_n`: -1e300 N must be a finite number ≥ 0"
        ),
        "{err}"
    );
    // beyond the sanity limit: bad input (exit 2), not an infeasible design (exit 3)
    let s = Scratch::new("margin");
    let p = variant(&s, "separation-margin-negative", "= -1e300", "= 1e7");
    let err = bad_input(&["optimize", &p, "--json"]);
    assert!(
        err.contains("beyond the sanity limit of 1000000 N"),
        "{err}"
    );
}

#[test]
fn fall_segments_checked_for_the_oscar_family() {
    let err = bad_input(&["optimize", &case("fall-segments-unchecked"), "--json"]);
    assert!(
        err.contains(
            "key `optimize.fall_segments`: 9007199254740992 must be an integer from 2 to 12"
        ),
        "{err}"
    );
    let s = Scratch::new("segments");
    for (v, rule) in [
        ("0", "0 must be an integer from 2 to 12"),
        ("1", "1 must be an integer from 2 to 12"),
        ("90", "90 must be an integer from 2 to 12"),
        ("1e9", "expected an integer, found the number 1000000000"),
    ] {
        let p = variant(
            &s,
            "fall-segments-unchecked",
            "= 9007199254740992",
            &format!("= {v}"),
        );
        let err = bad_input(&["analyze", &p]);
        assert!(
            err.contains(&format!("key `optimize.fall_segments`: {rule}")),
            "{v}: {err}"
        );
    }
    let p = variant(&s, "fall-segments-unchecked", "= 9007199254740992", "= 12");
    camforge_ok(&["analyze", &p]);
}

#[test]
fn analyze_k360_smooth_proves_its_rocking_moment() {
    // 360 jumps on 12 sliders: the moment cancels exactly (every group of sliders on one
    // piece is the 12 of them, whose unit vectors sum to 0), proven within a small gap
    let v = json(&["analyze", &case("analyze-slow-k360-smooth"), "--json"]);
    let k = &v["kinematics"];
    let (value, gap) = (
        k["rocking_moment_nm"].as_f64().unwrap(),
        k["rocking_moment_gap_nm"].as_f64().unwrap(),
    );
    assert!(value < 1e-9 && gap < 1e-6, "{k}");
    assert!(k["rocking_samples"].as_u64().unwrap() < 10_000, "{k}");
}

#[test]
fn analyze_steep_smooth_polylines_finish() {
    for name in [
        "analyze-steep-smooth-100",
        "analyze-slow-steep-smooth-polyline",
    ] {
        let v = json(&["analyze", &case(name), "--json"]);
        let g = &v["geometry"];
        // 100 mm over fractions of a degree: slopes within a hair of 90°
        let fall = g["max_fall_angle_deg"].as_f64().unwrap();
        assert!(fall > 89.99 && fall < 90.0, "{name}: {g}");
    }
}
