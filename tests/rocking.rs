//! End-to-end tests of the rocking moment: `torque --json`'s `rocking.amplitude_nm` is the
//! exact amplitude, the same whatever `--samples`, the same as `analyze`'s
//! `kinematics.rocking_moment_nm`, and above every sample of a dense series (hardening case
//! `tests/cases/torque-rocking-depends-on-samples.toml`: 0.15 mm fillets, where the former
//! 7200-sample figure was 35 % below the dense value).

use std::f64::consts::TAU;

use camdesign::{OscarParams, oscar, rocking_moment_at};

mod common;
use common::*;

const CASE: &str = "tests/cases/torque-rocking-depends-on-samples.toml";

#[test]
fn torque_rocking_amplitude_does_not_depend_on_samples() {
    let rocking = |samples: &str| {
        let v = json(&["torque", CASE, "--json", "--samples", samples]);
        assert_eq!(v["samples"].as_u64().unwrap().to_string(), samples);
        v["rocking"].clone()
    };
    let few = rocking("360");
    let many = rocking("7200");
    assert_eq!(few, many, "--samples changed the rocking figures");
    assert_eq!(rocking("12"), many);
    let amp = many["amplitude_nm"].as_f64().unwrap();
    let at = many["at_deg"].as_f64().unwrap();
    let gap = many["gap_nm"].as_f64().unwrap();
    assert!(gap >= 0.0 && gap <= 1e-9 * amp, "{many}");
    assert!((0.0..30.0).contains(&at), "one slider period of 12: {many}");
    // analyze reports the same figure
    let k = json(&["analyze", CASE, "--json"])["kinematics"].clone();
    assert_eq!(k["rocking_moment_nm"].as_f64(), Some(amp));
    assert_eq!(k["rocking_moment_at_deg"].as_f64(), Some(at));
    assert_eq!(k["rocking_moment_gap_nm"].as_f64(), Some(gap));
    assert!(k["rocking_samples"].as_u64().unwrap() > 0);

    // the case's law (oscar k = 1, 0.15 mm fillets, 12 sliders of 1.5 g at 10 rpm) sampled
    // densely: no sample above the amplitude plus its gap, the best within 1e-3 below it, and
    // the 7200-sample figure (what `optimize` used to bound) clearly below it
    let law = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
    let (m, w) = (0.0015, 10.0 * TAU / 60.0);
    let sampled = |steps: usize| {
        (0..steps)
            .map(|j| {
                let (x, y) = rocking_moment_at(&law, 12, m, w, TAU * j as f64 / steps as f64);
                x.hypot(y)
            })
            .fold(0.0, f64::max)
    };
    let dense = sampled(1_000_000);
    assert!(
        dense <= amp + gap + 1e-15 * amp,
        "dense {dense} > {amp} + {gap}"
    );
    assert!(dense >= amp * (1.0 - 1e-3), "dense {dense} vs {amp}");
    assert!(
        sampled(7200) < 0.8 * amp,
        "7200 samples {} vs {amp}",
        sampled(7200)
    );
    // attained at its angle: there the falling slider leaves its fillet's steep end for the
    // line, so the amplitude is the one-sided limit (|M| moves by about 2e5 of itself per
    // radian next to it)
    let here = [-1e-11, 0.0, 1e-11]
        .iter()
        .map(|d| {
            let (x, y) = rocking_moment_at(&law, 12, m, w, at.to_radians() + d);
            x.hypot(y)
        })
        .fold(0.0, f64::max);
    assert!(
        (here - amp).abs() <= 1e-5 * amp,
        "|M| next to {at}° = {here}"
    );
}

#[test]
fn torque_rocking_is_null_with_sharp_corners() {
    // the paper's cam as drawn has sharp corners: impulsive accelerations, no figure
    let v = json(&["torque", "examples/oscar-k1.toml", "--json", "--rpm", "10"]);
    assert!(v["rocking"]["amplitude_nm"].is_null(), "{}", v["rocking"]);
    assert!(v["sharp_corners"].as_u64().unwrap() > 0);
}
