//! Regression cases of issue 17, item 6 (`tests/specs/hardening/`, copied from the shared
//! hardening cases; each file's first line says what camforge did and what it should do):
//! a verified optimum with a follower tip must export, and a near-cusp is refused at once.
//! They check the outcome, not the time; the speed is measured by hand (docs/performance.md,
//! "Margins that export").

mod common;

use common::{camforge, stderr};

/// Files every `design` with a `[cam_body]` writes.
const FILES: &[&str] = &[
    "report.md",
    "design.toml",
    "cam.step",
    "cam.dxf",
    "cam.stl",
    "machining.nc",
    "machining.csv",
    "analysis.json",
    "optimize.json",
];

fn out_dir(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("camforge-hardening-{}-{name}", std::process::id()))
}

/// Runs `design` on the case `name` and requires every file and a verified optimum whose
/// crests keep the margin above the tip.
fn designs_and_exports(name: &str) {
    let spec = format!("tests/specs/hardening/{name}.toml");
    let out = out_dir(name);
    let run = camforge(&["design", &spec, "--out", out.to_str().unwrap(), "--force"]);
    assert!(run.status.success(), "{name}: {}", stderr(&run));
    for f in FILES {
        let len = std::fs::metadata(out.join(f))
            .unwrap_or_else(|e| panic!("{name}: {f}: {e}"))
            .len();
        assert!(len > 0, "{name}: {f} is empty");
    }
    let opt: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("optimize.json")).unwrap()).unwrap();
    assert_eq!(opt["verified"], true, "{name}");
    let margin = opt["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["limit"] == "min_radius_margin_mm")
        .unwrap_or_else(|| panic!("{name}: no margin check"));
    assert_eq!(margin["ok"], true, "{name}: {margin}");
    assert!(
        margin["value"].as_f64().unwrap() >= 0.01,
        "{name}: {margin}"
    );
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn a_cycloidal_rise_and_harmonic_fall_with_a_tip_exports_at_the_default_settings() {
    designs_and_exports("design-tip-cusp-default-export");
}

#[test]
fn a_harmonic_fall_with_a_tip_and_fine_tolerances_exports() {
    designs_and_exports("design-tip-cusp-harmonic");
}

#[test]
fn a_modified_trapezoid_law_with_a_half_millimetre_tip_exports() {
    designs_and_exports("design-slow-modtrap");
}

#[test]
fn a_poly4567_rise_and_harmonic_fall_with_a_large_tip_exports() {
    designs_and_exports("design-slow-poly4567-harmonic");
}

#[test]
fn without_the_margin_the_near_cusp_is_refused_naming_the_angle_and_the_keys() {
    // the same case with the margin off: the optimum's crest is the tip radius to rounding,
    // and the export refuses it before fitting or tessellating anything (exit 2)
    let text = std::fs::read_to_string("tests/specs/hardening/design-tip-cusp-default-export.toml")
        .unwrap();
    let text = text.replace(
        "min_blend_mm = 0.15",
        "min_blend_mm = 0.15\nmin_radius_margin_mm = 0.0",
    );
    let out = out_dir("no-margin");
    std::fs::create_dir_all(&out).unwrap();
    let spec = out.join("no-margin.toml");
    std::fs::write(&spec, text).unwrap();
    let target = out.join("o");
    let run = camforge(&[
        "design",
        spec.to_str().unwrap(),
        "--out",
        target.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2), "{}", stderr(&run));
    let e = stderr(&run);
    assert!(
        e.contains("key `follower.tip_radius_mm`: near-cusp at θ = 337."),
        "{e}"
    );
    assert!(e.contains("the cam surface of the harmonic piece"), "{e}");
    assert!(e.contains("limits.min_radius_margin_mm"), "{e}");
    assert!(!target.exists(), "nothing is written");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
#[ignore = "a 16.5 M-triangle STL (800 MB): minutes in a debug build; run with `cargo test --release --test hardening -- --ignored` (13 s, docs/performance.md)"]
fn a_steep_three_corner_law_exports() {
    // poly345 and modified-sine pieces of 100 mm over 20°, a 0.01 mm tip: before, killed
    // after 45 s; a large but valid mesh under the 20 M cap
    let out = out_dir("steep");
    let run = camforge(&[
        "export",
        "tests/specs/hardening/export-slow-steep-3-corners.toml",
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    for f in ["cam.stl", "cam.step", "cam.dxf", "machining.nc"] {
        assert!(std::fs::metadata(out.join(f)).unwrap().len() > 0, "{f}");
    }
    std::fs::remove_dir_all(&out).ok();
}
