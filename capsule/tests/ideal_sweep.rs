//! The sweep's cells (`capsule::sweep::evaluate`) reduce the `k`-jump law on `n` sliders to
//! one jump on `n / gcd(k, n)` sliders (issue 10.10): the reduction agrees with the `k`-jump
//! law's own events and with brute-force sampling.

use std::f64::consts::TAU;

use camdesign::{Motion, MotionPhase};
use capsule::IdealThrust;
use capsule::sweep::{evaluate, jump_phases};
use proptest::prelude::*;

/// The cell without the reduction: the exact event evaluation of the `k`-jump law's `3k`
/// phases on all `n` sliders.
fn direct(k: u32, n: usize, r: f64, a: f64) -> IdealThrust {
    IdealThrust::from_phases(&jump_phases(k, r, a), n, 1.0, 0.0)
}

/// Motion of a slider at angle θ of the phases (brute force: a linear scan).
fn motion(phases: &[MotionPhase], theta: f64) -> Motion {
    let t = theta.rem_euclid(TAU);
    phases
        .iter()
        .find(|p| p.start <= t && t < p.end)
        .map_or(phases[phases.len() - 1].motion, |p| p.motion)
}

/// Thrust (mu_k N = 1) at `m` midpoints, every slider looked up.
fn sampled(k: u32, n: usize, r: f64, a: f64, m: usize) -> Vec<f64> {
    let ph = jump_phases(k, r, a);
    (0..m)
        .map(|j| {
            let th = TAU * (j as f64 + 0.5) / m as f64;
            (0..n)
                .map(|i| motion(&ph, th - TAU * i as f64 / n as f64).sign())
                .sum()
        })
        .collect()
}

fn check(k: u32, n: usize, r: f64, a: f64) -> Result<(), TestCaseError> {
    let p = evaluate(k, n, r, a);
    let t = direct(k, n, r, a);
    let nf = n as f64;
    prop_assert!(
        (p.mean_normalized - t.mean / nf).abs() <= 1e-12,
        "{p:?} vs {t:?}"
    );
    prop_assert!((p.mean_normalized - (r - a)).abs() <= 1e-12, "{p:?}");
    prop_assert!(
        (p.peak_to_peak_normalized - t.peak_to_peak() / nf).abs() <= 1e-12,
        "{p:?} vs {t:?}"
    );
    prop_assert!(
        (p.ripple_cv * p.mean_normalized.abs() - t.std / nf).abs() <= 1e-9
            || p.mean_normalized.abs() < 1e-9
    );
    prop_assert_eq!(p.peaks_per_rev, t.peaks_per_rev, "{:?} vs {:?}", p, t);
    Ok(())
}

#[test]
fn reduction_matches_the_k_jump_law_at_the_sweep_caps() {
    // the CLI's caps: k up to 360, n up to 13; and a few n with many common divisors
    for (k, n) in [
        (360, 13),
        (360, 12),
        (360, 1),
        (359, 13),
        (240, 10),
        (7, 7),
        (1, 13),
    ] {
        for (r, a) in [(0.6123, 0.3877), (0.5, 0.5), (0.91, 0.085), (0.3, 0.2)] {
            check(k, n, r, a).unwrap();
        }
    }
}

#[test]
fn reduction_matches_brute_force_sampling() {
    for (k, n, r, a) in [
        (12u32, 8usize, 0.61, 0.3),
        (5, 13, 0.7, 0.3),
        (6, 9, 0.5, 0.35),
    ] {
        let p = evaluate(k, n, r, a);
        let m = 400_000;
        let s = sampled(k, n, r, a, m);
        let mean = s.iter().sum::<f64>() / m as f64;
        let std = (s.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m as f64).sqrt();
        let (lo, hi) = s
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let nf = n as f64;
        assert!((p.mean_normalized - mean / nf).abs() < 1e-3, "{p:?} {mean}");
        assert!((p.ripple_cv - std / mean.abs()).abs() < 1e-2, "{p:?} {std}");
        assert_eq!(p.peak_to_peak_normalized, (hi - lo) / nf, "{p:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn reduction_matches_the_k_jump_law(
        k in 1u32..=400,
        n in 1usize..=40,
        r in 0.0f64..1.0,
        w in 0.0f64..1.0,
    ) {
        // d_adv on the rest, with dwell w of it left over
        let a = (1.0 - r) * (1.0 - w);
        check(k, n, r, a)?;
    }
}
