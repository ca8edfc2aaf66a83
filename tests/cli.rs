//! End-to-end tests of the `camforge` binary: reports, JSON keys, and bad specs.
//!
//! Every `tests/bad/NAME.toml` must make `camforge analyze` exit with code 2 and print
//! exactly `tests/bad/NAME.stderr`. After a reviewed change of a message, regenerate them with
//! `CAMFORGE_BLESS=1 cargo test --test cli`.

use std::path::Path;

mod common;
use common::*;

#[test]
fn analyze_json_has_contract_keys_and_paper_values() {
    let v = json(&["analyze", "examples/oscar-k1.toml", "--json"]);
    for key in ["retract", "advance", "dwell", "asymmetry"] {
        assert!(v["duty"][key].is_f64(), "duty.{key}");
    }
    for key in ["max_rise_angle_deg", "max_fall_angle_deg"] {
        assert!(v["geometry"][key].is_f64(), "geometry.{key}");
    }
    for key in ["min_concave_radius_mm", "min_convex_radius_mm"] {
        assert!(v["geometry"].get(key).is_some(), "geometry.{key}");
    }
    let d = &v["duty"];
    let sum = d["retract"].as_f64().unwrap()
        + d["advance"].as_f64().unwrap()
        + d["dwell"].as_f64().unwrap();
    assert!((sum - 1.0).abs() < 1e-12);
    let asym = d["asymmetry"].as_f64().unwrap();
    assert!((asym - 0.82).abs() < 0.01, "paper: Δd ≈ 0.82, got {asym}");
    let mean = v["ideal"]["mean_n"].as_f64().unwrap();
    assert!((mean - 12.0 * 0.14 * asym).abs() < 1e-12);
    assert!((mean - 1.38).abs() < 0.02, "paper: ≈ 1.38 N, got {mean}");
    let ideal = &v["ideal"];
    for key in ["mean_normalized", "std_n", "ripple_cv", "peak_to_peak_n"] {
        assert!(ideal[key].is_f64(), "ideal.{key}");
    }
    for key in [
        "peaks_per_rev",
        "retracting_min",
        "retracting_max",
        "advancing_min",
        "advancing_max",
    ] {
        assert!(ideal[key].is_u64(), "ideal.{key}");
    }
    assert_eq!(
        ideal["peaks_per_rev"].as_u64(),
        Some(12),
        "the paper: 12 ripple peaks for k = 1, n = 12"
    );
    assert!((ideal["mean_normalized"].as_f64().unwrap() - asym).abs() < 1e-12);
    // the exact step function, derived here: with a = 0.085, w = 0.005714 and n = 12, 11 − 1
    // sliders push for frac(12 (1 − a − w)) of the time, 10 − 2 for frac(12 a), 10 − 1 (one in
    // dwell) for frac(12 w)
    let (a, w) = (0.085f64, 0.005714f64);
    let levels = [
        (10.0 * 0.14, (12.0 * (1.0 - a - w)).fract()),
        (8.0 * 0.14, (12.0 * a).fract()),
        (9.0 * 0.14, (12.0 * w).fract()),
    ];
    let mean: f64 = levels.iter().map(|(v, p)| v * p).sum();
    let std = levels
        .iter()
        .map(|(v, p)| (v - mean).powi(2) * p)
        .sum::<f64>()
        .sqrt();
    assert!((ideal["mean_n"].as_f64().unwrap() - mean).abs() < 1e-12);
    assert!((ideal["std_n"].as_f64().unwrap() - std).abs() < 1e-9);
    assert!((ideal["ripple_cv"].as_f64().unwrap() - std / mean).abs() < 1e-9);
    assert!((ideal["peak_to_peak_n"].as_f64().unwrap() - 2.0 * 0.14).abs() < 1e-12);
    // sharp corners: radius 0, angle at the inner radius steeper than at the pitch radius
    assert_eq!(v["geometry"]["min_convex_radius_mm"].as_f64(), Some(0.0));
    let inner = v["geometry"]["max_fall_angle_deg"].as_f64().unwrap();
    let pitch = v["geometry"]["slope_angles"][1]["max_fall_angle_deg"]
        .as_f64()
        .unwrap();
    assert!(inner > pitch);
    let expected = (10.0 / (std::f64::consts::TAU * 0.085) / 9.0f64)
        .atan()
        .to_degrees();
    assert!((inner - expected).abs() < 1e-9);
}

#[test]
fn analyze_examples_match_paper_asymmetries() {
    for (k, paper) in [(1, 0.82), (2, 0.64), (3, 0.48)] {
        let v = json(&["analyze", &format!("examples/oscar-k{k}.toml"), "--json"]);
        let asym = v["duty"]["asymmetry"].as_f64().unwrap();
        assert!(
            (asym - paper).abs() < 0.01,
            "k = {k}: Δd = {asym}, paper {paper}"
        );
        let mean = v["ideal"]["mean_n"].as_f64().unwrap();
        assert!((mean - 12.0 * 0.14 * asym).abs() < 1e-12, "k = {k}");
        assert_eq!(v["law"]["jumps"].as_u64(), Some(k));
    }
}

#[test]
fn analyze_report_is_readable() {
    let out = camforge(&["analyze", "examples/oscar-k1.toml"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("OSCAR single-jump cam"));
    assert!(text.contains("0.824286"), "{text}");
    assert!(text.contains("mean 1.3848 N"), "{text}");
    assert!(
        text.contains("smallest crest    0 mm (1 sharp corner)"),
        "{text}"
    );
}

#[test]
fn analyze_missing_file_is_bad_input() {
    let out = camforge(&["analyze", "tests/bad/does-not-exist.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    // in plain words, without the system's "(os error 2)"
    assert_eq!(
        err,
        "error: tests/bad/does-not-exist.toml: cannot read the spec: no such file or directory\n"
    );
}

#[test]
fn analyze_bad_specs_exit_2_with_exact_messages() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let bless = std::env::var_os("CAMFORGE_BLESS").is_some();
    let mut specs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    specs.sort();
    assert!(specs.len() >= 10, "the bad-spec corpus went missing");
    let mut failures = Vec::new();
    for spec in specs {
        let rel = format!("tests/bad/{}", spec.file_name().unwrap().to_string_lossy());
        let out = camforge(&["analyze", &rel]);
        let stderr = String::from_utf8(out.stderr).unwrap();
        if out.status.code() != Some(2) {
            failures.push(format!(
                "{rel}: exit {:?}, stderr {stderr}",
                out.status.code()
            ));
            continue;
        }
        if stderr.contains("panicked") {
            failures.push(format!("{rel}: panic: {stderr}"));
        }
        let expected_path = spec.with_extension("stderr");
        if bless {
            std::fs::write(&expected_path, &stderr).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if expected != stderr {
            failures.push(format!(
                "{rel}:\n  expected: {expected}  got:      {stderr}"
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{}\n(rerun with CAMFORGE_BLESS=1 after reviewing)",
        failures.join("\n")
    );
}

#[test]
fn cli_usage_error_exits_2() {
    let out = camforge(&["analyze"]);
    assert_eq!(out.status.code(), Some(2));
    let out = camforge(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    // options of the Pareto sweep are refused without it, not silently ignored
    for extra in [&["--out", "p.csv"][..], &["--points", "5"][..]] {
        let mut args = vec!["optimize", "examples/oscar-optimize.toml"];
        args.extend_from_slice(extra);
        let out = camforge(&args);
        assert_eq!(out.status.code(), Some(2), "{extra:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--pareto"));
    }
}

#[test]
fn closed_or_full_standard_output_is_not_a_panic() {
    let commands: [&[&str]; 4] = [
        &["analyze", "examples/oscar-k1.toml"],
        &["analyze", "--json", "examples/oscar-k1.toml"],
        &["torque", "--json", "examples/oscar-torque.toml"],
        &["sweep", "ripple", "--sliders", "12", "--jumps", "1"],
    ];
    for args in commands {
        // a reader that went away (`… | head`): the output is dropped quietly, exit 0
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let out = camforge_to(args, writer.into());
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?} into a closed pipe: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        // a full disk: a clear error, exit 2
        let full = std::fs::File::create("/dev/full").expect("/dev/full");
        let out = camforge_to(args, full.into());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?} into /dev/full: {err}");
        assert!(err.contains("cannot write to standard output"), "{err}");
    }
}

#[test]
fn torque_json_has_contract_keys_and_honest_numbers() {
    let v = json(&["torque", "examples/oscar-torque.toml", "--json"]);
    assert_eq!(v["rpm"].as_f64(), Some(10.0));
    assert_eq!(v["samples"].as_u64(), Some(3600));
    let t = &v["torque"];
    for key in [
        "mean_nm",
        "min_nm",
        "max_nm",
        "rms_nm",
        "peak_without_assist_nm",
        "assist_energy_j",
    ] {
        assert!(t[key].is_f64(), "torque.{key}");
    }
    assert_eq!(v["theta_deg"].as_array().unwrap().len(), 3600);
    assert_eq!(v["torque_nm"].as_array().unwrap().len(), 3600);
    // frictionless tip: the mean is the wall and guide friction work, 12 (0.14 + 0.02) 2H / 2π,
    // while the springs swing the torque by hundreds of mN·m
    let stroke = json(&["analyze", "examples/oscar-torque.toml", "--json"])["law"]["stroke_mm"]
        .as_f64()
        .unwrap()
        / 1e3;
    let expected = 12.0 * 0.16 * 2.0 * stroke / std::f64::consts::TAU;
    assert!(
        (t["mean_nm"].as_f64().unwrap() - expected).abs() < 1e-9 * expected.max(1.0),
        "{t}"
    );
    assert!(t["max_nm"].as_f64().unwrap() > 0.3 && t["min_nm"].as_f64().unwrap() < -0.3);
    let sep = &v["separation"];
    for key in ["min_margin_n", "at_deg", "max_safe_rpm"] {
        assert!(sep[key].is_f64(), "separation.{key}");
    }
    let m = &v["motor"];
    for key in ["peak_demand_nm", "available_nm"] {
        assert!(m[key].is_f64(), "motor.{key}");
    }
    // the assumed motor's gearhead is capped at 100 mN·m: it cannot cover the ~0.49 N·m peak,
    // so it stalls with the deficit peak − cap, and has no operating speed
    assert_eq!(m["stalls"].as_bool(), Some(true));
    assert!(m["operating_rpm"].is_null());
    let deficit = m["deficit_nm"].as_f64().unwrap();
    assert!(
        (deficit - (m["peak_demand_nm"].as_f64().unwrap() - 0.1)).abs() < 1e-9,
        "{m}"
    );
    assert!(v["rocking"]["amplitude_nm"].is_f64());
    assert!(v["rocking"]["at_deg"].is_f64() && v["rocking"]["gap_nm"].is_f64());
}

#[test]
fn torque_trace_is_written_atomically() {
    let dir = std::env::temp_dir().join(format!("camforge-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("torque.csv");
    camforge_ok(&[
        "torque",
        "examples/oscar-torque.toml",
        "--samples",
        "360",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&trace).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("theta_deg,motor_torque_nm,contact_force_0_n,torque_0_nm")
    );
    assert_eq!(lines.count(), 360);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn torque_without_spring_is_bad_input() {
    let out = camforge(&["torque", "examples/oscar-k2.toml"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        err,
        "error: examples/oscar-k2.toml:43:1: key `spring`: the torque analysis needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file\n"
    );
    let out = camforge(&["torque", "examples/oscar-torque.toml", "--rpm", "-3"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn sweep_ripple_csv() {
    let out = camforge(&[
        "sweep",
        "ripple",
        "--grid",
        "5",
        "--jumps",
        "1",
        "--sliders",
        "12",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 6);
    assert!(
        rows[0].starts_with("jumps,sliders,retract,advance,asymmetry,mean_normalized,ripple_cv")
    );
    // Δd = 0: zero mean, no cv
    let mid: Vec<&str> = rows[3].split(',').collect();
    assert_eq!(mid[4], "0.000000");
    assert_eq!(mid[6], "");
    let out = camforge(&["sweep", "duty-map", "--sliders", "0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn simulate_json_contract_and_honest_non_convergence() {
    let v = json(&["simulate", "examples/oscar-k1.toml", "--json"]);
    assert_eq!(v["model"].as_str(), Some("paper"));
    assert_eq!(v["rpm"].as_f64(), Some(10.0));
    assert_eq!(v["converged"].as_bool(), Some(true));
    assert!(v["revolutions"].as_u64().unwrap() >= 2);
    for key in [
        "mean_thrust_n",
        "mean_wall_traction_n",
        "mean_slider_force_n",
        "mean_elastic_n",
        "ripple_cv",
        "ripple_half_p2p_n",
        "slip_fraction",
    ] {
        assert!(v[key].is_f64(), "{key}");
    }
    let thrust = v["mean_thrust_n"].as_f64().unwrap();
    assert_eq!(v["mean_wall_traction_n"].as_f64(), Some(-thrust));
    // the viscoelastic wall lowers the ideal mean (paper: 1.38 → 1.13 N)
    assert!(thrust > 0.5 && thrust < v["ideal_mean_n"].as_f64().unwrap());
    // the printed algorithm runs away at 60 rpm: no number, converged false
    let v = json(&[
        "simulate",
        "examples/oscar-k1.toml",
        "--rpm",
        "60",
        "--json",
    ]);
    assert_eq!(v["converged"].as_bool(), Some(false));
    assert!(v["mean_thrust_n"].is_null());
    // the well-posed model settles there, bounded by the ideal thrust
    let v = json(&[
        "simulate",
        "examples/oscar-k1.toml",
        "--rpm",
        "60",
        "--model",
        "kv-coulomb",
        "--json",
    ]);
    assert_eq!(v["converged"].as_bool(), Some(true));
    let t = v["mean_thrust_n"].as_f64().unwrap();
    assert!(t > 0.5 && t <= 12.0 * 0.14, "{t}");
    let out = camforge(&["simulate", "examples/oscar-k1.toml", "--model", "maxwell"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn optimize_json_contract_verified_and_emitted_spec_reproduces() {
    let dir = std::env::temp_dir().join(format!("camforge-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let emitted = dir.join("best.toml");
    let v = json(&[
        "optimize",
        "examples/oscar-optimize.toml",
        "--json",
        "--emit-spec",
        emitted.to_str().unwrap(),
    ]);
    assert_eq!(v["status"].as_str(), Some("optimal"));
    assert_eq!(v["objective"].as_str(), Some("asymmetry"));
    assert_eq!(v["jumps"].as_u64(), Some(1));
    assert_eq!(v["verified"].as_bool(), Some(true));
    assert_eq!(v["law"]["family"].as_str(), Some("polyline"));
    let points = v["law"]["points"].as_array().unwrap();
    assert_eq!(
        points.len(),
        v["law"]["blends_mm"].as_array().unwrap().len()
    );
    assert!(v["preload_n"].is_f64());
    assert!(
        v["checks"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["ok"].as_bool() == Some(true))
    );
    let binding: Vec<&str> = v["binding"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["limit"].as_str().unwrap())
        .collect();
    assert!(
        binding.contains(&"max_fall_angle_deg") && binding.contains(&"min_blend_mm"),
        "{binding:?}"
    );
    assert_eq!(v["per_jumps"].as_array().unwrap().len(), 3);
    // the per-k values fall with k, as the paper's cams do
    let vals: Vec<f64> = v["per_jumps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert!(vals[0] > vals[1] && vals[1] > vals[2], "{vals:?}");
    // analyze reproduces the optimum from the emitted spec
    let a = json(&["analyze", emitted.to_str().unwrap(), "--json"]);
    let value = v["value"].as_f64().unwrap();
    assert!((a["duty"]["asymmetry"].as_f64().unwrap() - value).abs() < 1e-9);
    assert!((a["geometry"]["max_fall_angle_deg"].as_f64().unwrap() - 80.0).abs() < 1e-6);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn optimize_conflicting_limits_exit_3_with_names() {
    let out = camforge(&["optimize", "tests/specs/infeasible.toml"]);
    assert_eq!(out.status.code(), Some(3));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("stroke 10 mm cannot be reached with max_fall_angle_deg = 30, max_rise_angle_deg = 10 and k = 3"),
        "{err}"
    );
    assert!(
        err.contains("conflicting limits: stroke_mm, max_rise_angle_deg (proven"),
        "{err}"
    );
    // a spec without [optimize] is bad input for optimize
    let out = camforge(&["optimize", "examples/oscar-k2.toml"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn optimize_torque_limited_example_meets_its_limit() {
    let v = json(&["optimize", "examples/oscar-torque-limited.toml", "--json"]);
    assert_eq!(v["status"].as_str(), Some("optimal"));
    let t = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["limit"] == "max_motor_torque_mnm")
        .unwrap()
        .clone();
    assert!(t["value"].as_f64().unwrap() <= 300.0 + 1e-6 && t["ok"].as_bool().unwrap());
    // the fall chain's slopes grow towards the bottom of the fall (the spring is weaker there)
    let pts: Vec<(f64, f64)> = v["law"]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    let slopes: Vec<f64> = pts[1..]
        .windows(2)
        .map(|w| (w[0].1 - w[1].1) / (w[1].0 - w[0].0))
        .collect();
    assert!(slopes.windows(2).all(|s| s[1] > s[0]), "{slopes:?}");
}

#[test]
fn fit_tissue_recovers_the_shipped_recording() {
    let v = json(&["fit-tissue", "tests/data/tissue-paper-10rpm.csv", "--json"]);
    // generated by the paper's model with k = 130, c = 6, mu_k N = 0.14, tau_ret = 0.45 plus noise
    let close = |key: &str, truth: f64, rel: f64| {
        let got = v[key].as_f64().unwrap();
        assert!(
            (got - truth).abs() <= rel * truth,
            "{key}: {got} vs {truth}"
        );
    };
    close("stiffness_n_per_m", 130.0, 0.02);
    close("damping_n_s_per_m", 6.0, 0.025);
    close("friction_limit_n", 0.14, 0.002);
    close("static_limit_n", 0.08, 0.05);
    close("tau_retract_s", 0.45, 0.045);
    close("tau_advance_s", 0.02, 0.25);
    assert!(
        v["nrmse_percent"].as_f64().unwrap() < 3.6,
        "the paper's own fit reached 3.6 %"
    );
    let out = camforge(&["fit-tissue", "README.md"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .starts_with("error: README.md: line 1: the header must be")
    );
}

#[test]
fn design_writes_every_file_and_never_a_partial_directory() {
    let dir = std::env::temp_dir().join(format!("camforge-design-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("k1");
    camforge_ok(&[
        "design",
        "examples/oscar-k1.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in [
        "design.toml",
        "optimize.json",
        "analysis.json",
        "torque.json",
        "report.md",
        "cam.dxf",
        "cam.stl",
        "cam.step",
        "machining.csv",
        "machining.nc",
        "kinematics.svg",
        "slope.svg",
        "thrust.svg",
        "torque.svg",
        "duty-map.svg",
        "ripple-map.svg",
        "locomotion.json",
        "speed-load.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    // the main example is a design that works: every limit and the drive (issue 19.1)
    assert!(
        report.contains("**Verification: ✓ all 10 limits hold, and the drive works at 10.00 rpm")
            && !report.contains("✗"),
        "{report}"
    );
    // it links every file it writes (issue 19.2)
    for f in std::fs::read_dir(&out).unwrap() {
        let name = f.unwrap().file_name().into_string().unwrap();
        if name == "report.md" || name.starts_with('.') {
            continue;
        }
        assert!(report.contains(&format!("]({name})")), "{name} not linked");
    }
    for section in [
        "## Law",
        "### Chosen by the optimiser",
        "## Files",
        "## Caveats",
    ] {
        assert!(report.contains(section), "{section}");
    }
    // file statistics sit under the files, not among the caveats
    let caveats = &report[report.find("## Caveats").unwrap()..];
    assert!(!caveats.contains("STL:") && report.contains("- STL: "));
    // the written design is what the report analyses, and it reproduces the optimum to the
    // rounding of design.toml
    let opt: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimize.json")).unwrap()).unwrap();
    let analysis: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("analysis.json")).unwrap()).unwrap();
    let again = json(&[
        "analyze",
        out.join("design.toml").to_str().unwrap(),
        "--json",
    ]);
    let asymmetry = again["duty"]["asymmetry"].as_f64().unwrap();
    assert_eq!(asymmetry, analysis["duty"]["asymmetry"].as_f64().unwrap());
    assert!((asymmetry - opt["value"].as_f64().unwrap()).abs() < 1e-6);
    let toml = std::fs::read_to_string(out.join("design.toml")).unwrap();
    assert!(toml.starts_with("# Written by `camforge design`"), "{toml}");
    // an existing directory is not clobbered without --force
    let again = camforge(&[
        "design",
        "examples/oscar-k1.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        camforge(&[
            "design",
            "examples/oscar-k1.toml",
            "--out",
            out.to_str().unwrap(),
            "--force"
        ])
        .status
        .success()
    );
    // a failing design (conflicting limits) exits 3 and leaves nothing behind
    let bad = dir.join("bad");
    let run = camforge(&[
        "design",
        "tests/specs/infeasible.toml",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(3));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("k1")], "{left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn optimize_pareto_front_is_monotone() {
    let out = camforge_ok(&[
        "optimize",
        "examples/oscar-torque-limited.toml",
        "--pareto",
        "torque",
        "--points",
        "3",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3);
    // a tighter torque limit can only cost asymmetry
    let values: Vec<f64> = rows
        .iter()
        .filter(|r| r[1] == "optimal")
        .map(|r| r[2].parse().unwrap())
        .collect();
    assert!(values.windows(2).all(|w| w[1] <= w[0] + 1e-9), "{values:?}");
    let limits: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(limits.windows(2).all(|w| w[1] < w[0]));
}

#[test]
fn export_makes_missing_parents_like_the_readme_command() {
    let dir = std::env::temp_dir().join(format!("camforge-nested-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.join("out/oscar-k2");
    camforge_ok(&[
        "export",
        "examples/oscar-k2.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(out.join("report.md").is_file() && out.join("cam.dxf").is_file());
    // a parent that is a file is refused before any work
    let file = dir.join("afile");
    std::fs::write(&file, b"x").unwrap();
    let run = camforge(&[
        "export",
        "examples/oscar-k2.toml",
        "--out",
        file.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 10.7 and 10.8: a recording with a byte-order mark (as spreadsheets write it) is the
/// same recording, and one written in other units gives the same wall in SI.
#[test]
fn fit_tissue_takes_a_byte_order_mark_and_any_units() {
    let dir = std::env::temp_dir().join(format!("camforge-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("tests/data/tissue-paper-10rpm.csv").unwrap();
    let plain = json(&["fit-tissue", "tests/data/tissue-paper-10rpm.csv", "--json"]);
    let bom = dir.join("bom.csv");
    std::fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let mut with_bom = json(&["fit-tissue", bom.to_str().unwrap(), "--json"]);
    let mut plain_fit = plain.clone();
    // the same fit; only the recording's name differs
    with_bom.as_object_mut().unwrap().remove("recording");
    plain_fit.as_object_mut().unwrap().remove("recording");
    assert_eq!(with_bom, plain_fit);
    // displacement and force both × 1e-200: k = force/displacement is unchanged
    let mut scaled = String::from("time_s,slider_displacement_m,force_n\n");
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        scaled += &format!("{},{:e},{:e}\n", v[0], v[1] * 1e-200, v[2] * 1e-200);
    }
    let tiny = dir.join("tiny.csv");
    std::fs::write(&tiny, scaled).unwrap();
    let v = json(&["fit-tissue", tiny.to_str().unwrap(), "--json"]);
    let k = v["stiffness_n_per_m"].as_f64().unwrap();
    let k0 = plain["stiffness_n_per_m"].as_f64().unwrap();
    assert!((k - k0).abs() <= 1e-6 * k0, "k {k} vs {k0}");
    for key in ["stiffness_se_n_per_m", "damping_se_n_s_per_m"] {
        assert!(v[key].is_f64(), "{key}: {}", v[key]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_steps_per_rev_is_a_start_and_no_refine_runs_it_literally() {
    // the paper's model on the straight-fall optimum of the main example's geometric limits
    // (its drive limits lifted) does not agree with itself at 3600 and 7200 steps: the steps
    // are doubled (to 115 200, docs/models.md); `--no-refine` runs exactly the steps asked
    let dir = std::env::temp_dir().join(format!("camforge-refine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let straight = dir.join("straight.toml");
    let text = std::fs::read_to_string("examples/oscar-k1.toml")
        .unwrap()
        .replace("family = \"fall-chain\"", "family = \"oscar\"")
        .replace(
            "min_separation_margin_n = 0.1\n",
            "min_separation_margin_n = 0.1\nmax_motor_torque_mnm = 1000.0\nmax_brake_torque_mnm = 3000.0\n",
        );
    std::fs::write(&straight, text).unwrap();
    let best = dir.join("best.toml");
    let best = best.to_str().unwrap();
    camforge_ok(&["optimize", straight.to_str().unwrap(), "--emit-spec", best]);
    let refined = json(&["simulate", best, "--steps-per-rev", "3600", "--json"]);
    let used = refined["steps_per_rev"].as_u64().unwrap();
    assert!(used > 3600 && used.is_multiple_of(3600), "{used}");
    assert!(refined["step_change_n"].is_f64());
    for steps in ["3600", "7200"] {
        let literal = json(&[
            "simulate",
            best,
            "--steps-per-rev",
            steps,
            "--no-refine",
            "--json",
        ]);
        assert_eq!(
            literal["steps_per_rev"].as_u64(),
            Some(steps.parse().unwrap())
        );
        assert!(literal["step_change_n"].is_null(), "no step check ran");
        assert_eq!(literal["converged"].as_bool(), Some(true));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
