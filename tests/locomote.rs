//! `camforge locomote` end to end: the JSON contract of issue 21, the curve, the stall load
//! beside the clamped thrust, and bad input.

mod common;
use common::*;

#[test]
fn locomote_json_contract_curve_and_stall() {
    let v = json(&[
        "locomote",
        "examples/oscar-k1.toml",
        "--json",
        "--steps-per-rev",
        "720",
        "--curve",
        "4",
    ]);
    assert_eq!(v["load_n"].as_f64(), Some(0.0));
    assert_eq!(v["rpm"].as_f64(), Some(10.0));
    let kin = v["kinematic_mm_per_rev"].as_f64().unwrap();
    // R / d_ret = 10 mm / 0.909286
    assert!((kin - 10.0 / 0.909286).abs() < 1e-4, "{kin}");
    let kv = &v["models"]["kv-coulomb"];
    for key in [
        "speed_mm_s",
        "mm_per_rev",
        "speed_ratio",
        "slip_fraction",
        "stall_load_n",
        "clamped_thrust_n",
    ] {
        assert!(kv[key].is_f64(), "{key}: {kv}");
    }
    assert_eq!(kv["converged"].as_bool(), Some(true));
    let ratio = kv["speed_ratio"].as_f64().unwrap();
    assert!((ratio - 0.770).abs() < 0.005, "{ratio}");
    let per_rev = kv["mm_per_rev"].as_f64().unwrap();
    assert!((kv["speed_mm_s"].as_f64().unwrap() - per_rev / 6.0).abs() < 1e-9);
    // the free capsule under the clamped thrust still moves: the stall load lies above it
    let stall = kv["stall_load_n"].as_f64().unwrap();
    let clamped = kv["clamped_thrust_n"].as_f64().unwrap();
    assert!(stall > clamped && stall < 1.385, "{stall} vs {clamped}");
    let curve = kv["curve"].as_array().unwrap();
    assert_eq!(curve.len(), 4);
    let speeds: Vec<f64> = curve
        .iter()
        .map(|p| p["speed_mm_s"].as_f64().unwrap())
        .collect();
    assert!(speeds.windows(2).all(|w| w[1] < w[0]), "{speeds:?}");
    assert_eq!(curve[0]["load_n"].as_f64(), Some(0.0));
    assert!((curve[3]["load_n"].as_f64().unwrap() - stall).abs() < 1e-12);
    // at the stall load the speed is within the stall bracket's worth of 0
    assert!(speeds[3].abs() < 0.05 * speeds[0], "{speeds:?}");
    // the paper's model is reported, settled or not, with the same keys
    let keys = |m: &serde_json::Value| m.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&v["models"]["paper"]), keys(kv));
}

#[test]
fn locomote_target_speed_and_traverse_time() {
    let v = json(&[
        "locomote",
        "examples/oscar-k1.toml",
        "--json",
        "--steps-per-rev",
        "720",
        "--target-mm-s",
        "3.08",
        "--length-mm",
        "1000",
    ]);
    let kv = &v["models"]["kv-coulomb"];
    let t = &kv["target"];
    let rpm = t["rpm"].as_f64().unwrap();
    assert!(
        (t["speed_mm_s"].as_f64().unwrap() - 3.08).abs() < 0.01,
        "{t}"
    );
    // the kv-coulomb distance per revolution hardly depends on the speed
    let per_rev = kv["mm_per_rev"].as_f64().unwrap();
    assert!((rpm - 60.0 * 3.08 / per_rev).abs() < 0.05 * rpm, "{rpm}");
    let minutes = kv["traverse_time_min"].as_f64().unwrap();
    let speed = kv["speed_mm_s"].as_f64().unwrap();
    assert!((minutes - 1000.0 / speed / 60.0).abs() < 1e-9);
}

#[test]
fn locomote_bad_input_exits_2_with_the_reason() {
    for (args, says) in [
        (
            vec!["locomote", "examples/oscar-k1.toml", "--load-n", "inf"],
            "--load-n inf: must be a finite force",
        ),
        (
            vec!["locomote", "examples/oscar-k1.toml", "--target-mm-s=-1"],
            "--target-mm-s -1: must be a speed above 0",
        ),
        (
            vec!["locomote", "examples/oscar-k1.toml", "--length-mm", "0"],
            "--length-mm 0: must be a length above 0",
        ),
    ] {
        let out = camforge(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(says), "{}", stderr(&out));
    }
    let dir = std::env::temp_dir().join(format!("camforge-locomote-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = std::fs::read_to_string(format!(
        "{}/examples/oscar-k1.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    for (extra, key, says) in [
        (
            "[load]\nviscous_n_per_mm_s = -2.0\n",
            "load.viscous_n_per_mm_s",
            "≥ 0",
        ),
        (
            "[load]\ntether_base_n = 1.0\ntether_wrap_deg = 3600\ntether_friction = 0.5\n",
            "load.tether_wrap_deg",
            "more than 1000 N",
        ),
        ("[load]\ndrag = 1.0\n", "load", "drag"),
    ] {
        let path = dir.join("bad.toml");
        std::fs::write(&path, format!("{spec}\n{extra}")).unwrap();
        let out = camforge(&["locomote", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{extra}");
        let err = stderr(&out);
        assert!(
            err.contains("bad.toml:") && err.contains(key) && err.contains(says),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// `design` writes the free capsule of the optimum: `locomotion.json` is `locomote --json
/// --curve 8` of the written `design.toml`, the plot exists and the report has its line.
#[test]
fn design_writes_the_locomotion_of_the_optimum() {
    let dir = std::env::temp_dir().join(format!("camforge-locodesign-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out");
    camforge_ok(&[
        "design",
        "examples/oscar-k1.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("locomotion.json")).unwrap())
            .unwrap();
    let again = json(&[
        "locomote",
        out.join("design.toml").to_str().unwrap(),
        "--json",
        "--curve",
        "8",
    ]);
    let kv = |v: &serde_json::Value, k: &str| v["models"]["kv-coulomb"][k].clone();
    // the written spec rounds the optimum's corners: the same figures to far below the step
    // check's tolerance
    for k in ["speed_mm_s", "stall_load_n"] {
        let (a, b) = (
            kv(&written, k).as_f64().unwrap(),
            kv(&again, k).as_f64().unwrap(),
        );
        assert!((a - b).abs() <= 1e-4 * a.abs(), "{k}: {a} vs {b}");
    }
    assert_eq!(kv(&written, "curve").as_array().unwrap().len(), 8);
    let svg = std::fs::read_to_string(out.join("speed-load.svg")).unwrap();
    assert!(
        svg.contains("kv-coulomb (simulated; stall"),
        "{}",
        &svg[..200]
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("Free capsule at 10.00 rpm") && report.contains("(speed-load.svg)"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
