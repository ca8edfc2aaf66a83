//! End to end: `camforge design` of the paper's cam with a line rise and a cycloidal fall
//! (issue 17, item 5), filleted where the line meets the smooth piece — with `min_blend_mm`
//! 0.15, and with a 0.3 mm follower tip — writes every file, and its verified optimum
//! reproduces from the emitted `design.toml`.

mod common;

use common::{camforge, json, stderr};

/// `examples/oscar-cycloidal.toml` with a line rise, and the follower's tip radius `tip_mm`
/// (none when 0).
fn spec(tip_mm: f64) -> String {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/oscar-cycloidal.toml"),
    )
    .unwrap();
    let text = text.replace("rise_law = \"cycloidal\"", "rise_law = \"line\"");
    assert!(text.contains("rise_law = \"line\"") && text.contains("min_blend_mm = 0.15"));
    if tip_mm > 0.0 {
        text.replace(
            "[follower]\n",
            &format!("[follower]\ntip_radius_mm = {tip_mm}\n"),
        )
    } else {
        text
    }
}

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
    "torque.json",
    "simulate.json",
];

fn design_writes_every_file(tip_mm: f64) {
    let dir = std::env::temp_dir().join(format!(
        "camforge-mixed-{}-{}",
        std::process::id(),
        (tip_mm * 1e3) as u32
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("line-cycloidal.toml");
    std::fs::write(&path, spec(tip_mm)).unwrap();
    let out_dir = dir.join("out");
    let out = camforge(&[
        "design",
        path.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--force",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    for f in FILES {
        let len = std::fs::metadata(out_dir.join(f))
            .unwrap_or_else(|e| panic!("{f}: {e}"))
            .len();
        assert!(len > 0, "{f} is empty");
    }
    let opt: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("optimize.json")).unwrap()).unwrap();
    assert_eq!(opt["verified"], true, "{opt}");
    assert_eq!(
        opt["law"]["laws"],
        serde_json::json!(["line", "cycloidal", "line"])
    );
    let checks = opt["checks"].as_array().unwrap();
    let check = |name: &str| {
        checks
            .iter()
            .find(|c| c["limit"] == name)
            .unwrap_or_else(|| panic!("no check {name}: {checks:?}"))
    };
    assert!(check("min_blend_mm")["value"].as_f64().unwrap() >= 0.15);
    assert!((check("stroke_mm")["value"].as_f64().unwrap() - 10.0).abs() <= 1e-6);
    if tip_mm > 0.0 {
        // the crest fillet keeps the default margin (0.01 mm) above the tip
        let c = check("min_radius_margin_mm");
        assert_eq!(c["ok"], true);
        assert!(c["value"].as_f64().unwrap() >= 0.01);
    }
    // no sharp corner: the fillets are in the law, and the emitted spec reproduces it
    let a = json(&[
        "analyze",
        out_dir.join("design.toml").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(a["law"]["sharp_corners"], 0, "{}", a["law"]);
    let dd = opt["asymmetry"].as_f64().unwrap();
    // the report analyses design.toml's rounding (6 to 9 decimals), which moves Δd by far less
    assert!((a["duty"]["asymmetry"].as_f64().unwrap() - dd).abs() < 1e-6);
    // the line rise with fillets loses little against the cycloidal one (0.8753)
    assert!(dd > 0.87 && dd < 0.93, "{dd}");
    let report = std::fs::read_to_string(out_dir.join("report.md")).unwrap();
    assert!(report.contains("cam.step") && report.contains("machining.nc"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_of_a_line_rise_and_a_cycloidal_fall_with_fillets_writes_every_file() {
    design_writes_every_file(0.0);
}

#[test]
fn design_of_a_line_rise_and_a_cycloidal_fall_with_a_tip_writes_every_file() {
    design_writes_every_file(0.3);
}
