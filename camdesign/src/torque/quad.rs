//! Adaptive Gauss–Kronrod (7–15) quadrature with an error estimate.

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

/// One 15-point Kronrod estimate of `∫_a^b f` and `|K15 − G7|`.
pub(crate) fn gauss_kronrod(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let (x1, x2) = (c - h * XGK[j], c + h * XGK[j]);
        let s = f(x1) + f(x2);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// `∫_a^b f` by adaptive bisection of 7–15 Gauss–Kronrod until the summed error estimate is
/// below `tol` (absolute; each half gets half the budget). Returns the value and the summed
/// error estimate (which may exceed `tol` only when an interval reaches round-off width).
pub(crate) fn adaptive_gauss_kronrod(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    tol: f64,
) -> (f64, f64) {
    if !(b > a) {
        return (0.0, 0.0);
    }
    let mut total = 0.0;
    let mut err = 0.0;
    let mut stack = vec![(a, b, tol.max(0.0), gauss_kronrod(f, a, b))];
    while let Some((x, y, t, (v, e))) = stack.pop() {
        let m = 0.5 * (x + y);
        if e <= t || m <= x || m >= y || stack.len() > 200 {
            total += v;
            err += e;
            continue;
        }
        stack.push((x, m, 0.5 * t, gauss_kronrod(f, x, m)));
        stack.push((m, y, 0.5 * t, gauss_kronrod(f, m, y)));
    }
    (total, err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_is_exact_on_polynomials_and_adapts_to_peaks() {
        let (v, e) = gauss_kronrod(&|x: f64| x.powi(20), 0.0, 2.0);
        assert!((v - 2f64.powi(21) / 21.0).abs() < 1e-13 * v, "{v}");
        assert!(e > 0.0, "K15 − G7 sees degree 20");
        // a narrow peak: ∫ 1/(ε² + x²) over [−1, 1] = 2 atan(1/ε)/ε
        let eps: f64 = 1e-4;
        let exact = 2.0 * (1.0 / eps).atan() / eps;
        let (v, e) =
            adaptive_gauss_kronrod(&|x| 1.0 / (eps * eps + x * x), -1.0, 1.0, 1e-12 * exact);
        assert!((v - exact).abs() < 1e-11 * exact, "{v} vs {exact}");
        assert!(e < 1e-12 * exact);
    }
}
