//! Smooth motion laws end to end: the exact kinematic peaks against a brute-force sampling,
//! `analyze --json`'s kinematics keys, and the optimiser's smooth oscar family through the
//! binary (the emitted spec reproduces the optimum; the rocking front trades Δd).

use std::f64::consts::TAU;

use camdesign::{CamLaw, MotionLaw, OscarParams, oscar};
use camforge::pipeline::analyze::kinematic_peaks;

mod common;
use common::*;

fn law(rise: MotionLaw, fall: MotionLaw, blend: f64, w: f64) -> CamLaw {
    oscar(
        0.010,
        &OscarParams {
            rise_law: rise,
            fall_law: fall,
            dwell_fraction: w,
            blend,
            ..OscarParams::paper(1, 0.0)
        },
    )
    .unwrap()
}

/// The largest |a| and |j| of a slider over `n` uniform angles plus the segments' ends.
fn sampled(law: &CamLaw, omega: f64, n: usize) -> (f64, f64) {
    let mut t: Vec<f64> = (0..n).map(|i| TAU * i as f64 / n as f64).collect();
    let r = law.pitch_radius();
    for g in law.segments() {
        use camdesign::LiftCurve;
        t.push(g.start() / r + 1e-12);
        t.push(g.end() / r - 1e-12);
    }
    t.iter().fold((0.0f64, 0.0f64), |(a, j), &th| {
        let k = law.kinematics(th, omega);
        (a.max(k.acceleration.abs()), j.max(k.jerk.abs()))
    })
}

#[test]
fn exact_peaks_bound_and_meet_a_brute_force_sampling() {
    let omega = TAU * 10.0 / 60.0;
    for (rise, fall, w) in [
        (MotionLaw::Cycloidal, MotionLaw::Cycloidal, 0.005714),
        (MotionLaw::Poly345, MotionLaw::ModifiedSine, 0.0),
        (MotionLaw::Poly4567, MotionLaw::ModifiedTrapezoid, 0.02),
    ] {
        let l = law(rise, fall, 0.0, w);
        let p = kinematic_peaks(&l, omega);
        assert!(p.continuous, "{rise} {fall}");
        let (a, j) = (p.acceleration.unwrap(), p.jerk.unwrap());
        let (sa, sj) = sampled(&l, omega, 400_000);
        assert!(
            sa <= a * (1.0 + 1e-12) && sa >= a * (1.0 - 1e-6),
            "{rise} {fall}: {sa} vs {a}"
        );
        assert!(
            sj <= j * (1.0 + 1e-12) && sj >= j * (1.0 - 1e-6),
            "{rise} {fall}: {sj} vs {j}"
        );
        assert_eq!(p.acceleration_sup, p.acceleration);
    }
    // lines and arcs: the acceleration steps, its sup is the arcs' steep ends
    let l = law(MotionLaw::Line, MotionLaw::Line, 0.0005, 0.02);
    let p = kinematic_peaks(&l, omega);
    assert!(!p.continuous && p.acceleration.is_none() && p.jerk.is_none());
    let (sa, _) = sampled(&l, omega, 400_000);
    let sup = p.acceleration_sup.unwrap();
    assert!(
        sa <= sup * (1.0 + 1e-12) && sa >= sup * (1.0 - 1e-6),
        "{sa} vs {sup}"
    );
    // a harmonic piece steps its acceleration at the dwell; sharp corners have no figure
    let p = kinematic_peaks(
        &law(MotionLaw::Harmonic, MotionLaw::Harmonic, 0.0, 0.02),
        omega,
    );
    assert!(!p.continuous && p.acceleration.is_none() && p.acceleration_sup.is_some());
    let p = kinematic_peaks(&law(MotionLaw::Line, MotionLaw::Line, 0.0, 0.02), omega);
    assert!(p.acceleration_sup.is_none());
}

#[test]
fn analyze_json_has_the_kinematics_keys() {
    let v = json(&["analyze", "examples/oscar-cycloidal.toml", "--json"]);
    let k = &v["kinematics"];
    assert_eq!(k["speed_rpm"], 10.0);
    assert_eq!(k["acceleration_continuous"], true);
    // the cycloidal fall of 0.085 rev at 10 rpm: ω² r_p² 2π H / L_f²
    let omega = TAU * 10.0 / 60.0;
    let lf = TAU * 0.010 * 0.085;
    let a = omega * omega * 1e-4 * TAU * 0.010 / (lf * lf);
    let got = k["max_acceleration_m_s2"].as_f64().unwrap();
    assert!((got - a).abs() <= 1e-12 * a, "{got} vs {a}");
    let j = omega.powi(3) * 1e-6 * 4.0 * std::f64::consts::PI.powi(2) * 0.010 / lf.powi(3);
    let got = k["max_jerk_m_s3"].as_f64().unwrap();
    assert!((got - j).abs() <= 1e-12 * j, "{got} vs {j}");
    let rocking = k["rocking_moment_nm"].as_f64().unwrap();
    assert!(rocking > 0.0);
    assert!(k["rocking_moment_gap_nm"].as_f64().unwrap() <= 1e-9 * rocking);
    assert!((0.0..30.0).contains(&k["rocking_moment_at_deg"].as_f64().unwrap()));
    assert!(k["rocking_samples"].as_u64().unwrap() > 0);
    // the paper's cam has sharp corners: no figure
    let v = json(&["analyze", "examples/oscar-k1.toml", "--json"]);
    let k = &v["kinematics"];
    assert_eq!(k["acceleration_continuous"], false);
    assert!(k["max_acceleration_m_s2"].is_null() && k["max_jerk_m_s3"].is_null());
    assert!(k["acceleration_sup_m_s2"].is_null() && k["rocking_moment_nm"].is_null());
}

#[test]
fn the_smooth_optimum_reproduces_from_its_spec_and_the_rocking_front_trades_asymmetry() {
    let dir = std::env::temp_dir().join(format!("camforge-smooth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let emitted = dir.join("best.toml");
    let v = json(&[
        "optimize",
        "examples/oscar-cycloidal.toml",
        "--json",
        "--emit-spec",
        emitted.to_str().unwrap(),
    ]);
    assert_eq!(v["status"], "optimal");
    assert_eq!(
        v["law"]["laws"],
        serde_json::json!(["cycloidal", "cycloidal"])
    );
    let best = v["asymmetry"].as_f64().unwrap();
    let a = json(&["analyze", emitted.to_str().unwrap(), "--json"]);
    assert!((a["duty"]["asymmetry"].as_f64().unwrap() - best).abs() < 1e-9);
    assert!((a["geometry"]["max_fall_angle_deg"].as_f64().unwrap() - 80.0).abs() < 1e-6);
    let out = camforge_ok(&[
        "optimize",
        "examples/oscar-cycloidal.toml",
        "--pareto",
        "rocking",
        "--points",
        "3",
    ]);
    let csv = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(csv.starts_with("max_rocking_moment_mnm,status,value,jumps,asymmetry"));
    assert_eq!(rows.len(), 3);
    let dd: Vec<f64> = rows.iter().map(|r| r[2].parse().unwrap()).collect();
    assert!((dd[0] - best).abs() < 1e-6, "{dd:?}");
    assert!(dd[0] > dd[1] && dd[1] > dd[2], "{dd:?}");
    std::fs::remove_dir_all(&dir).ok();
}
