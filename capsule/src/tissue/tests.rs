//! Tests of the fit's internals: the running-sum least squares, the noise estimate, strokes.

use super::*;
use std::f64::consts::TAU;

/// splitmix64: a tiny deterministic generator for test noise.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal: Box–Muller, the cosine branch of each pair of uniforms.
    fn gauss(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
    }
}

#[test]
fn gram_sse_matches_closed_form_and_drops_dependent_regressors() {
    // y = 2 + 3 s + noise at s = 0, 1, 2, 3 with residuals (+1, −1, −1, +1)/2: SSE = 1
    let (s, r) = ([0.0, 1.0, 2.0, 3.0], [0.5, -0.5, -0.5, 0.5]);
    let (mut g, mut b, mut yy) = ([[0.0; 3]; 3], [0.0; 3], 0.0);
    for i in 0..4 {
        // the third regressor duplicates the second
        let x = [1.0, s[i], s[i]];
        let y = 2.0 + 3.0 * s[i] + r[i];
        for p in 0..3 {
            for q in 0..=p {
                g[p][q] += x[p] * x[q];
            }
            b[p] += x[p] * y;
        }
        yy += y * y;
    }
    assert!((gram_sse(&g, &b, yy) - 1.0).abs() < 1e-12);
    let mut sums = ExpSums::default();
    for i in 0..4 {
        sums.add(s[i], 2.0 + 3.0 * s[i] + r[i]);
    }
    assert!((sums.sse() - 1.0).abs() < 1e-12);
    // a constant second regressor is dropped: the fit of a mean
    let mut sums = ExpSums::default();
    for y in [1.0, 2.0, 3.0] {
        sums.add(0.5, y);
    }
    assert!((sums.sse() - 2.0).abs() < 1e-12);
}

#[test]
fn noise_estimate_reads_white_noise_under_a_smooth_signal() {
    let mut rng = SplitMix(5);
    let f: Vec<f64> = (0..20000)
        .map(|j| 0.1 * (j as f64 * 1e-3).sin() + 0.004 * rng.gauss())
        .collect();
    let s = noise_estimate(&f);
    assert!((s / 0.004 - 1.0).abs() < 0.03, "{s}");
    let clean: Vec<f64> = (0..100).map(|j| 1e-3 * j as f64).collect();
    assert!(noise_estimate(&clean) < 1e-9 * 0.1 + 1e-15);
    assert_eq!(
        weighted_median(vec![(3.0, 1.0), (1.0, 1.0), (2.0, 5.0)]),
        2.0
    );
    assert_eq!(
        weighted_median(vec![(3.0, 1.0), (1.0, 10.0), (2.0, 5.0)]),
        1.0
    );
}

#[test]
fn strokes_split_at_reversals_and_take_the_hold_before() {
    // hold, retract ×3, advance ×2, hold ×2, retract ×2, advance (cut off)
    let dir = [0, 1, 1, 1, -1, -1, 0, 0, 1, 1, -1];
    let s = strokes(&dir);
    let got: Vec<(bool, usize, usize, usize)> = s
        .iter()
        .map(|s| (s.retracting, s.start, s.motion_start, s.end))
        .collect();
    assert_eq!(got, [(true, 0, 1, 4), (false, 4, 4, 6), (true, 6, 8, 10)]);
    let steps = [0.0, 1e-3, 1e-3, 1e-13, -1e-13, -2e-3];
    assert_eq!(directions(&steps), [0, 1, 1, 0, 0, -1]);
}
