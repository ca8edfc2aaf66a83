//! Adaptive Gauss–Kronrod (7–15) quadrature with an error estimate, over many integrals at
//! once (one global error budget, the worst interval bisected first, as QUADPACK's `qag`).

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Kronrod nodes on [−1, 1] (positive half, the last is 0).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights of the 7-point rule, at the Kronrod nodes 1, 3, 5 and 7.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Most intervals the global refinement holds before it stops (then its error estimate is
/// reported as it is, above the target).
const MAX_INTERVALS: usize = 20_000;

/// One 15-point rule on `[a, b]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rule {
    /// Kronrod estimate of `∫ f`.
    pub value: f64,
    /// Error estimate: `|K15 − G7|` plus a round-off allowance `50 ε ∫|f|`.
    pub error: f64,
    /// Kronrod estimate of `∫ |f|`.
    pub abs: f64,
}

/// One 15-point Kronrod estimate of `∫_a^b f` with its error estimate.
pub(crate) fn gauss_kronrod(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> Rule {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    let mut abs = WGK[7] * fc.abs();
    for j in 0..7 {
        let (f1, f2) = (f(c - h * XGK[j]), f(c + h * XGK[j]));
        k += WGK[j] * (f1 + f2);
        abs += WGK[j] * (f1.abs() + f2.abs());
        if j % 2 == 1 {
            g += WG[j / 2] * (f1 + f2);
        }
    }
    let abs = (abs * h).abs();
    Rule {
        value: k * h,
        error: ((k - g) * h).abs() + 50.0 * f64::EPSILON * abs,
        abs,
    }
}

/// An interval in the refinement heap, ordered by its error estimate.
struct Interval {
    item: usize,
    a: f64,
    b: f64,
    rule: Rule,
}

impl PartialEq for Interval {
    fn eq(&self, o: &Self) -> bool {
        self.rule.error.total_cmp(&o.rule.error) == Ordering::Equal
    }
}
impl Eq for Interval {}
impl PartialOrd for Interval {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Interval {
    fn cmp(&self, o: &Self) -> Ordering {
        self.rule.error.total_cmp(&o.rule.error)
    }
}

/// The integrals `∫_{a_i}^{b_i} f(i, x) dx` of every span, refined together until the summed
/// error estimate is at most `rel` times the summed `∫|f|` (the gross integral): the interval
/// with the largest estimate is bisected first. Returns the values and the summed error
/// estimate (above the target only if [`MAX_INTERVALS`] is reached or an interval reaches
/// round-off width; the caller reports it either way).
pub(crate) fn integrate_all(
    spans: &[(f64, f64)],
    f: &dyn Fn(usize, f64) -> f64,
    rel: f64,
) -> (Vec<f64>, f64) {
    let mut heap = BinaryHeap::new();
    let (mut err, mut gross) = (0.0, 0.0);
    for (item, &(a, b)) in spans.iter().enumerate() {
        if b > a {
            let rule = gauss_kronrod(&|x| f(item, x), a, b);
            err += rule.error;
            gross += rule.abs;
            heap.push(Interval { item, a, b, rule });
        }
    }
    let mut done: Vec<Interval> = Vec::new();
    while heap.len() + done.len() < MAX_INTERVALS {
        if err <= rel * gross {
            // the running sums drift by round-off of the first, large estimates: re-sum
            let all = || heap.iter().chain(done.iter());
            err = all().map(|iv| iv.rule.error).sum();
            gross = all().map(|iv| iv.rule.abs).sum();
            if err <= rel * gross {
                break;
            }
        }
        let Some(top) = heap.pop() else { break };
        let m = 0.5 * (top.a + top.b);
        if !(m > top.a && m < top.b) {
            done.push(top);
            continue;
        }
        let g = |x: f64| f(top.item, x);
        let (l, r) = (gauss_kronrod(&g, top.a, m), gauss_kronrod(&g, m, top.b));
        err += l.error + r.error - top.rule.error;
        gross += l.abs + r.abs - top.rule.abs;
        heap.push(Interval {
            item: top.item,
            a: top.a,
            b: m,
            rule: l,
        });
        heap.push(Interval {
            item: top.item,
            a: m,
            b: top.b,
            rule: r,
        });
    }
    let mut values = vec![0.0; spans.len()];
    let mut total_err = 0.0;
    for iv in heap.into_iter().chain(done) {
        values[iv.item] += iv.rule.value;
        total_err += iv.rule.error;
    }
    (values, total_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_is_exact_on_polynomials_and_adapts_to_peaks() {
        let r = gauss_kronrod(&|x: f64| x.powi(20), 0.0, 2.0);
        assert!(
            (r.value - 2f64.powi(21) / 21.0).abs() < 1e-13 * r.value,
            "{r:?}"
        );
        assert!(
            r.error > 50.0 * f64::EPSILON * r.abs,
            "K15 − G7 sees degree 20"
        );
        // a narrow peak and a near-singular end: ∫ 1/(ε² + x²) over [−1, 1] = 2 atan(1/ε)/ε,
        // ∫_0^1 1/sqrt(1 + δ − x) = 2 (sqrt(1 + δ) − sqrt(δ))
        let eps: f64 = 1e-4;
        let delta: f64 = 1e-9;
        let exact = [
            2.0 * (1.0 / eps).atan() / eps,
            2.0 * ((1.0 + delta).sqrt() - delta.sqrt()),
        ];
        let f = |i: usize, x: f64| match i {
            0 => 1.0 / (eps * eps + x * x),
            _ => 1.0 / (1.0 + delta - x).sqrt(),
        };
        let (v, e) = integrate_all(&[(-1.0, 1.0), (0.0, 1.0)], &f, 1e-13);
        let gross = exact[0] + exact[1];
        assert!(e <= 1e-13 * gross * 1.001, "{e}");
        for (v, x) in v.iter().zip(exact) {
            assert!((v - x).abs() <= e, "{v} vs {x} (estimate {e})");
        }
    }
}
