//! Torque-limited designs re-checked by brute force: `camforge optimize --emit-spec` on the
//! torque-limited example (the drive limit binds) and on the same spec with a brake limit as
//! well (the brake limit binds), the emitted spec loaded afresh, its motor torque sampled at
//! 10⁶ angles per revolution and refined by golden-section search around the best samples;
//! the brute-force peak drive and brake torques must meet the spec's limits with no
//! tolerance, agree with the emitted law's exact figures, and with the verification's to the
//! rounding of the emitted spec (a relative 1e-6).

mod common;

use std::f64::consts::TAU;
use std::path::Path;

use camdesign::{DriveModel, slider_phase};
use common::json;

/// Samples per revolution of the brute force.
const BRUTE: usize = 1_000_000;

/// The motor torque at `theta`: every slider's torque at its phase plus the bearing loss.
fn motor(model: &DriveModel<'_>, bearing: f64, omega: f64, theta: f64) -> f64 {
    let n = model.sliders();
    bearing
        + (0..n)
            .map(|i| model.slider_state(theta - slider_phase(i, n), omega).torque)
            .sum::<f64>()
}

/// The largest of `g` over a revolution: `BRUTE` samples, then golden-section search on the
/// two sample intervals around each of the 40 best local maxima of the samples.
fn brute_max(g: &dyn Fn(f64) -> f64) -> f64 {
    let h = TAU / BRUTE as f64;
    let s: Vec<f64> = (0..BRUTE).map(|j| g(h * j as f64)).collect();
    let mut peaks: Vec<usize> = (0..BRUTE)
        .filter(|&j| s[j] >= s[(j + BRUTE - 1) % BRUTE] && s[j] >= s[(j + 1) % BRUTE])
        .collect();
    peaks.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let mut best = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for &j in peaks.iter().take(40) {
        let (mut a, mut b) = (h * (j as f64 - 1.0), h * (j as f64 + 1.0));
        let mut c = b - phi * (b - a);
        let mut d = a + phi * (b - a);
        let (mut fc, mut fd) = (g(c), g(d));
        for _ in 0..80 {
            if fc >= fd {
                b = d;
                d = c;
                fd = fc;
                c = b - phi * (b - a);
                fc = g(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + phi * (b - a);
                fd = g(d);
            }
        }
        best = best.max(fc).max(fd);
    }
    best
}

/// The verification's check of `limit` from `optimize --json`: (value, bound, ok), mN·m.
fn check(v: &serde_json::Value, limit: &str) -> (f64, f64, bool) {
    let c = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["limit"] == limit)
        .unwrap_or_else(|| panic!("no check {limit}: {v}"));
    (
        c["value"].as_f64().unwrap(),
        c["bound"].as_f64().unwrap(),
        c["ok"].as_bool().unwrap(),
    )
}

/// Optimises `spec` (a k = 1 copy of the torque-limited example with `extra` under
/// `[limits]`), emits the design, re-checks it by brute force and returns the brute-force
/// peak drive and brake torques (mN·m) with the optimiser's JSON.
fn optimise_and_brute_force(tag: &str, extra: &str) -> (f64, f64, serde_json::Value) {
    let dir = std::env::temp_dir().join(format!("camforge-brute-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let example = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/oscar-torque-limited.toml"),
    )
    .unwrap();
    let spec = example.replace("jumps = [1, 2, 3]", "jumps = [1]").replace(
        "max_motor_torque_mnm = 300.0",
        &format!("max_motor_torque_mnm = 300.0\n{extra}"),
    );
    assert!(
        spec.contains("jumps = [1]\n"),
        "the example changed its [optimize] jumps"
    );
    let spec_path = dir.join("spec.toml");
    let emitted = dir.join("design.toml");
    std::fs::write(&spec_path, spec).unwrap();
    let v = json(&[
        "optimize",
        spec_path.to_str().unwrap(),
        "--emit-spec",
        emitted.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["status"].as_str(), Some("optimal"), "{v}");
    assert_eq!(v["verified"].as_bool(), Some(true), "{v}");
    let spec = camforge::Spec::load(&emitted).expect("the emitted spec loads");
    let d = &spec.design;
    let loads = d.loads.expect("the emitted spec keeps its spring");
    let omega = d.speed_rpm * TAU / 60.0;
    let model = DriveModel::new(&d.law, d.sliders, loads, d.bearing_loss, d.inner_radius)
        .expect("the emitted law drives");
    let drive = 1e3 * brute_max(&|t| motor(&model, d.bearing_loss, omega, t));
    let brake = 1e3 * brute_max(&|t| -motor(&model, d.bearing_loss, omega, t));
    // the emitted spec is the optimum rounded (to 6–9 decimals) and verified again: its own
    // exact extremes are what the brute force must reproduce, and they lie within the
    // rounding's reach of the optimiser's
    let (exact_drive, exact_brake) = model.peak_drive_and_brake(omega);
    let (exact_drive, exact_brake) = (1e3 * exact_drive.value, -1e3 * exact_brake.value);
    assert!(
        (drive - exact_drive).abs() <= 1e-8 * exact_drive,
        "drive: brute {drive} vs the emitted law's exact {exact_drive}"
    );
    assert!(
        (brake - exact_brake).abs() <= 1e-8 * exact_brake.abs().max(1.0),
        "brake: brute {brake} vs the emitted law's exact {exact_brake}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
    (drive, brake, v)
}

#[test]
fn torque_limited_design_meets_its_drive_limit_by_brute_force() {
    let (drive, _, v) = optimise_and_brute_force("drive", "");
    let (value, bound, ok) = check(&v, "max_motor_torque_mnm");
    assert!(ok && bound == 300.0);
    // the limit binds: the exact peak is the brute force's, and the brute force meets it
    assert!(drive <= 300.0, "brute-force peak {drive} mN·m > 300");
    assert!(
        (drive - value).abs() <= 1e-6 * value,
        "brute {drive} vs exact {value}"
    );
    assert!(value > 299.99, "the limit binds: {value}");
    assert!(
        v["asymmetry"].as_f64().unwrap() >= 0.82298,
        "{}",
        v["asymmetry"]
    );
}

#[test]
fn both_torque_limits_give_a_verified_design_that_meets_them_by_brute_force() {
    let (drive, brake, v) = optimise_and_brute_force("both", "max_brake_torque_mnm = 500.0");
    let (dv, db, dok) = check(&v, "max_motor_torque_mnm");
    let (bv, bb, bok) = check(&v, "max_brake_torque_mnm");
    assert!(dok && bok && db == 300.0 && bb == 500.0, "{v}");
    assert!(drive <= 300.0, "brute-force peak drive {drive} mN·m > 300");
    assert!(brake <= 500.0, "brute-force brake {brake} mN·m > 500");
    assert!(
        (drive - dv).abs() <= 1e-6 * dv,
        "drive: brute {drive} vs exact {dv}"
    );
    assert!(
        (brake - bv).abs() <= 1e-6 * bv,
        "brake: brute {brake} vs exact {bv}"
    );
    // the brake limit binds (the example's design brakes at about 640 mN·m)
    assert!(bv > 499.99, "{bv}");
}
