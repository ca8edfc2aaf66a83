//! Quintic Hermite fits of a law piece and of the unit circle, as C² B-splines over θ.
//!
//! A piece of the top face is `σ(u, θ) = r(u) (cos θ, sin θ, 0) + (0, 0, base + h(r_p θ))`,
//! `r(u) = R_in + u (R_out − R_in)`. Its three functions of θ — `cos θ`, `sin θ` and
//! `z(θ) = base + h(r_p θ)` — are each replaced on every span `[a, b]` of a set of breakpoints by
//! the quintic that matches the value, first and second derivative at both ends (the
//! derivatives of `z` are `r_p h'` and `r_p² h''` from [`LiftCurve`], so any segment kind fits
//! with nothing new). The spans join C², so the three are one quintic B-spline with interior
//! knots of multiplicity 3, and the surface with control rows `R_in c_i + z_i e_z` and
//! `R_out c_i + z_i e_z` is exactly ruled along the radial lines, like the exact face.
//!
//! Error at the same (u, θ): `|σ − σ_exact| ≤ R_out |c − (cos, sin)| + |z − z_exact|`.
//! - the circle: the Hermite remainder `f⁽⁶⁾(ξ) (t − a)³ (t − b)³ / 6!` with `|f⁽⁶⁾| ≤ 1`
//!   bounds each component by `Δ⁶ / 46080`, so `R_out √2 Δ⁶ / 46080` (proven), kept below
//!   1 % of the tolerance by the longest span allowed;
//! - the lift: the same remainder with a bound on `|z⁽⁶⁾|` over the span when the piece
//!   gives one ([`sixth_derivative_bound`]: 0 on a line, closed form on an arc), plus the end
//!   mismatch (the value basis functions of the quintic lie in [0, 1]); and, for every kind,
//!   the error measured at [`CHECK_POINTS`] points inside every span. Spans are halved until
//!   both are at most half the tolerance beyond the mismatch; the reported error is the proven
//!   bound where there is one (the tests measure it again at other, denser points).

use camdesign::{LiftCurve, Segment};

/// Bound on `|d⁶z/dθ⁶|` over `[a, b]` (rad) of `z(θ) = base + h(r_p θ)` for a segment of a law
/// of pitch radius `rp`, or `None` if none is known.
///
/// A line has none (0). An arc `h = c_h ± g(s − c_s)` with `g(x) = √(R² − x²)` has
/// `g⁽⁶⁾(x) = −45 R² (R⁴ + 12 R² x² + 8 x⁴) / (R² − x²)^{11/2}`; `−g` has non-negative Taylor
/// coefficients at 0 (beyond the constant) and `g` is even, so `|g⁽⁶⁾|` grows with `|x|`
/// and its largest value on the span is at the end farther from the centre. Times `r_p⁶`.
pub fn sixth_derivative_bound(segment: &Segment, rp: f64, a: f64, b: f64) -> Option<f64> {
    match segment {
        Segment::Line(_) => Some(0.0),
        // not derived for smooth pieces (the solid draws their arc-spline fits instead)
        Segment::Smooth(_) => None,
        Segment::Arc(arc) => {
            let r = arc.radius;
            let x = (rp * a - arc.cs).abs().max((rp * b - arc.cs).abs());
            let q = r * r - x * x;
            if !(q > 0.0) {
                return None;
            }
            let (r2, x2) = (r * r, x * x);
            let g6 = 45.0 * r2 * (r2 * r2 + 12.0 * r2 * x2 + 8.0 * x2 * x2) / q.powf(5.5);
            Some(rp.powi(6) * g6)
        }
    }
}

/// Sample points inside each span at which the lift fit is checked.
pub const CHECK_POINTS: usize = 16;

/// Most spans one law piece may take before the fit gives up.
pub const MAX_SPANS: usize = 1 << 14;

/// Degree of the B-splines.
pub const DEGREE: usize = 5;

/// Value, first and second derivative of a function of θ.
pub(crate) type Jet = [f64; 3];

/// The Bézier control values of the quintic on `[a, b]` matching `f0` at `a` and `f1` at `b`.
pub(crate) fn hermite_bezier(a: f64, b: f64, f0: Jet, f1: Jet) -> [f64; 6] {
    let d = b - a;
    [
        f0[0],
        f0[0] + d * f0[1] / 5.0,
        f0[0] + 2.0 * d * f0[1] / 5.0 + d * d * f0[2] / 20.0,
        f1[0] - 2.0 * d * f1[1] / 5.0 + d * d * f1[2] / 20.0,
        f1[0] - d * f1[1] / 5.0,
        f1[0],
    ]
}

/// Value of a Bézier polynomial on `[a, b]` at `t`, and its derivative (de Casteljau).
pub(crate) fn bezier_eval(bez: &[f64; 6], a: f64, b: f64, t: f64) -> (f64, f64) {
    let tau = (t - a) / (b - a);
    let mut p = *bez;
    for level in 1..DEGREE {
        for i in 0..=DEGREE - level {
            p[i] = (1.0 - tau) * p[i] + tau * p[i + 1];
        }
    }
    let value = (1.0 - tau) * p[0] + tau * p[1];
    let slope = DEGREE as f64 * (p[1] - p[0]) / (b - a);
    (value, slope)
}

/// The blossom of a Bézier polynomial on `[a, b]` at the arguments `u`.
fn blossom(bez: &[f64; 6], a: f64, b: f64, u: &[f64]) -> f64 {
    let mut p = *bez;
    for (level, &ui) in u.iter().enumerate() {
        let tau = (ui - a) / (b - a);
        for i in 0..DEGREE - level {
            p[i] = (1.0 - tau) * p[i] + tau * p[i + 1];
        }
    }
    p[0]
}

/// Where a fit falls short: the θ of the worst sample, its error (m) and the spans used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Shortfall {
    pub theta: f64,
    pub error: f64,
    pub spans: usize,
}

/// One law piece fitted over `[θ_start, θ_end]`: breakpoints and, per span, the Bézier control
/// values of `cos θ`, `sin θ` and `z(θ)` (m).
#[derive(Debug, Clone, PartialEq)]
pub struct PieceFit {
    breaks: Vec<f64>,
    spans: Vec<[[f64; 6]; 3]>,
    lift_error: f64,
    circle_factor: f64,
}

/// The end data of a piece: θ, and the exact vertex values `(cos, sin, z)` there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct End {
    pub theta: f64,
    pub point: [f64; 3],
}

impl PieceFit {
    /// Fits `z(θ) = base + piece.h(r_p θ)` and the unit circle between the ends
    /// `[start, end]` (the piece's own derivatives; the end values are the shared vertices',
    /// which differ from the piece's own by at most the law's joint tolerance). `sixth` bounds
    /// `|z⁽⁶⁾|` over a span, if it can ([`sixth_derivative_bound`]). Spans are at most
    /// `max_span` (rad) and halved until the lift error (proven where `sixth` gives a bound,
    /// and sampled) is at most `tol / 2` beyond the end mismatch.
    pub(crate) fn fit<C: LiftCurve + ?Sized>(
        piece: &C,
        sixth: &dyn Fn(f64, f64) -> Option<f64>,
        pitch_radius: f64,
        base: f64,
        [start, end]: [End; 2],
        tol: f64,
        max_span: f64,
    ) -> Result<PieceFit, Shortfall> {
        let rp = pitch_radius;
        let z = |t: f64| -> Jet {
            let s = rp * t;
            [base + piece.h(s), rp * piece.dh(s), rp * rp * piece.d2h(s)]
        };
        let z_at = |t: f64, e: &End| -> Jet {
            let mut j = z(t);
            j[0] = e.point[2];
            j
        };
        let (a0, b0) = (start.theta, end.theta);
        let mismatch = (z(a0)[0] - start.point[2])
            .abs()
            .max((z(b0)[0] - end.point[2]).abs());
        let allowed = 0.5 * tol + mismatch;
        let jet_at = |t: f64| {
            if t == a0 {
                z_at(t, &start)
            } else if t == b0 {
                z_at(t, &end)
            } else {
                z(t)
            }
        };
        let n0 = ((b0 - a0) / max_span).ceil().max(1.0) as usize;
        let mut pending: Vec<(f64, f64)> = (0..n0)
            .rev()
            .map(|k| {
                let lo = if k == 0 {
                    a0
                } else {
                    a0 + (b0 - a0) * k as f64 / n0 as f64
                };
                let hi = if k + 1 == n0 {
                    b0
                } else {
                    a0 + (b0 - a0) * (k + 1) as f64 / n0 as f64
                };
                (lo, hi)
            })
            .collect();
        let mut breaks = vec![a0];
        let mut lift_error: f64 = 0.0;
        let mut count = n0;
        while let Some((a, b)) = pending.pop() {
            let bez = hermite_bezier(a, b, jet_at(a), jet_at(b));
            let (mut worst, mut at) = (0.0f64, a);
            for k in 1..=CHECK_POINTS {
                let t = a + (b - a) * k as f64 / (CHECK_POINTS + 1) as f64;
                let e = (bezier_eval(&bez, a, b, t).0 - z(t)[0]).abs();
                if !(e <= worst) {
                    (worst, at) = (e, t);
                }
            }
            // the proven bound, where the piece gives one
            let proven = sixth(a, b).map(|m| m * (b - a).powi(6) / 46080.0 + mismatch);
            let mid = 0.5 * (a + b);
            let good = worst <= allowed && proven.is_none_or(|p| p <= allowed);
            if good || !(mid > a && mid < b) || count >= MAX_SPANS {
                if !good {
                    return Err(Shortfall {
                        theta: at,
                        error: proven.map_or(worst, |p| p.max(worst)),
                        spans: count,
                    });
                }
                lift_error = lift_error.max(proven.unwrap_or(worst));
                breaks.push(b);
            } else {
                count += 1;
                pending.push((mid, b));
                pending.push((a, mid));
            }
        }
        let circle = |t: f64, e: Option<&End>| -> [Jet; 2] {
            let (s, c) = t.sin_cos();
            let (x, y) = e.map_or((c, s), |e| (e.point[0], e.point[1]));
            [[x, -s, -c], [y, c, -s]]
        };
        let ends = |t: f64| {
            if t == a0 {
                Some(&start)
            } else if t == b0 {
                Some(&end)
            } else {
                None
            }
        };
        let spans: Vec<[[f64; 6]; 3]> = breaks
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let (ca, cb) = (circle(a, ends(a)), circle(b, ends(b)));
                [
                    hermite_bezier(a, b, ca[0], cb[0]),
                    hermite_bezier(a, b, ca[1], cb[1]),
                    hermite_bezier(a, b, jet_at(a), jet_at(b)),
                ]
            })
            .collect();
        let longest = breaks.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        Ok(PieceFit {
            breaks,
            spans,
            lift_error,
            circle_factor: std::f64::consts::SQRT_2 * longest.powi(6) / 46080.0,
        })
    }

    /// The breakpoints, rad: the distinct knots of the B-splines.
    pub fn breaks(&self) -> &[f64] {
        &self.breaks
    }

    /// Knot multiplicities matching [`PieceFit::breaks`]: 6 at the ends, 3 inside (C²).
    pub fn multiplicities(&self) -> Vec<usize> {
        let n = self.breaks.len();
        (0..n)
            .map(|i| if i == 0 || i + 1 == n { DEGREE + 1 } else { 3 })
            .collect()
    }

    /// The largest lift error, m: the proven bound where the segment gives one (lines, arcs),
    /// else the largest error found at the check points.
    pub fn lift_error(&self) -> f64 {
        self.lift_error
    }

    /// Proven bound on the distance of the fitted circle of radius `r` from the true one, m.
    pub fn circle_error(&self, r: f64) -> f64 {
        r * self.circle_factor
    }

    /// The B-spline control points of the fitted curve at radius `r` (m):
    /// `(r cos, r sin, z)`, `3 (spans) + 3` of them.
    pub fn control_points(&self, r: f64) -> Vec<[f64; 3]> {
        let knots = self.knot_vector();
        let nctrl = knots.len() - DEGREE - 1;
        // the polynomial piece (span index) of each non-empty knot interval
        let mut piece_of = vec![usize::MAX; knots.len()];
        let mut k = 0;
        for m in 0..knots.len() - 1 {
            if knots[m] < knots[m + 1] {
                piece_of[m] = k;
                k += 1;
            }
        }
        (0..nctrl)
            .map(|i| {
                let m = (i..=i + DEGREE)
                    .find(|&m| piece_of[m] != usize::MAX)
                    .expect("every control point's support holds a span");
                let k = piece_of[m];
                let (a, b) = (self.breaks[k], self.breaks[k + 1]);
                let u = &knots[i + 1..=i + DEGREE];
                let [cx, cy, z] = &self.spans[k];
                [
                    r * blossom(cx, a, b, u),
                    r * blossom(cy, a, b, u),
                    blossom(z, a, b, u),
                ]
            })
            .collect()
    }

    /// The full knot vector (each break repeated by its multiplicity).
    fn knot_vector(&self) -> Vec<f64> {
        self.breaks
            .iter()
            .zip(self.multiplicities())
            .flat_map(|(&t, m)| std::iter::repeat_n(t, m))
            .collect()
    }

    /// The fitted `(cos, sin, z)` and their θ-derivatives at `t` (inside the piece).
    pub(crate) fn eval(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let k = self
            .breaks
            .partition_point(|&b| b <= t)
            .clamp(1, self.spans.len())
            - 1;
        let (a, b) = (self.breaks[k], self.breaks[k + 1]);
        let mut v = [0.0; 3];
        let mut d = [0.0; 3];
        for c in 0..3 {
            (v[c], d[c]) = bezier_eval(&self.spans[k][c], a, b, t);
        }
        (v, d)
    }

    /// `∫ z (x y' − y x') dθ` over the piece, m, exact for the fitted polynomials (Gauss–Legendre
    /// with 8 points per span integrates degree 15; the integrand has degree 14).
    pub(crate) fn swept_moment(&self) -> f64 {
        let mut sum = 0.0;
        for w in self.breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
            for (x, wt) in GAUSS8 {
                let (v, d) = self.eval(mid + half * x);
                sum += wt * half * v[2] * (v[0] * d[1] - v[1] * d[0]);
            }
        }
        sum
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_48),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{Arc, Bend, Line};

    /// de Boor evaluation of a B-spline with full knot vector `t` at `x`.
    fn de_boor(t: &[f64], c: &[f64], x: f64) -> f64 {
        let p = DEGREE;
        let mut k = p;
        while k + 1 < c.len() && t[k + 1] <= x {
            k += 1;
        }
        let mut d: Vec<f64> = (0..=p).map(|j| c[j + k - p]).collect();
        for r in 1..=p {
            for j in (r..=p).rev() {
                let i = j + k - p;
                let alpha = (x - t[i]) / (t[i + 1 + p - r] - t[i]);
                d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
            }
        }
        d[p]
    }

    fn end(theta: f64, z: f64) -> End {
        End {
            theta,
            point: [theta.cos(), theta.sin(), z],
        }
    }

    #[test]
    fn piecefit_bspline_equals_the_hermite_pieces() {
        let arc = Arc::new(0.004, 0.0, 0.003, 0.002, 0.006, Bend::Convex);
        let (a, b) = (0.2, 0.6);
        let rp = 0.01;
        let seg = Segment::Arc(arc);
        let fit = PieceFit::fit(
            &arc,
            &|a, b| sixth_derivative_bound(&seg, rp, a, b),
            rp,
            0.004,
            [end(a, 0.004 + arc.h(rp * a)), end(b, 0.004 + arc.h(rp * b))],
            1e-9,
            0.05,
        )
        .unwrap();
        assert!(fit.breaks().len() > 9, "{:?}", fit.breaks());
        let knots = fit.knot_vector();
        let pts = fit.control_points(0.012);
        assert_eq!(pts.len(), knots.len() - DEGREE - 1);
        for c in 0..3 {
            let vals: Vec<f64> = pts.iter().map(|p| p[c]).collect();
            for k in 0..=400 {
                let x = a + (b - a) * k as f64 / 400.0;
                let (v, _) = fit.eval(x);
                let scale = if c < 2 { 0.012 } else { 1.0 };
                let want = v[c] * scale;
                assert!(
                    (de_boor(&knots, &vals, x) - want).abs() < 1e-15,
                    "c {c} x {x}"
                );
            }
        }
        for k in 0..=1000 {
            let x = a + (b - a) * k as f64 / 1000.0;
            let (v, _) = fit.eval(x);
            assert!((v[2] - 0.004 - arc.h(rp * x)).abs() <= 1e-9);
            assert!((v[0] - x.cos()).abs() <= fit.circle_error(1.0));
            assert!((v[1] - x.sin()).abs() <= fit.circle_error(1.0));
        }
    }

    #[test]
    fn piecefit_of_a_line_is_exact_on_one_span() {
        let line = Line::new(0.0, 0.001, 0.05, 0.006);
        let rp = 0.01;
        let fit = PieceFit::fit(
            &line,
            &|_, _| Some(0.0),
            rp,
            0.0,
            [end(0.0, 0.001), end(0.1, line.h(0.001))],
            1e-9,
            1.0,
        )
        .unwrap();
        assert_eq!(fit.breaks(), &[0.0, 0.1]);
        assert!(fit.lift_error() < 1e-18);
        // the swept moment of a flat disc sector of height z: z (b − a) up to the circle fit
        let flat = Line::new(0.0, 0.002, 0.05, 0.002);
        let fit = PieceFit::fit(
            &flat,
            &|_, _| Some(0.0),
            rp,
            0.0,
            [end(0.0, 0.002), end(0.5, 0.002)],
            1e-9,
            0.1,
        )
        .unwrap();
        let m = fit.swept_moment();
        // the unit circle's fit on spans of 0.1 rad is within 0.1⁶ / 46080 ≈ 2e-11
        assert!((m - 0.002 * 0.5).abs() < 0.001 * 1e-10, "{m}");
    }

    /// A cycloidal rise of `lift` over `[0, len]`: a segment kind the law does not have.
    struct Cycloid {
        len: f64,
        lift: f64,
    }

    impl LiftCurve for Cycloid {
        fn start(&self) -> f64 {
            0.0
        }
        fn end(&self) -> f64 {
            self.len
        }
        fn h(&self, s: f64) -> f64 {
            let x = s / self.len;
            self.lift * (x - (TAU * x).sin() / TAU)
        }
        fn dh(&self, s: f64) -> f64 {
            self.lift / self.len * (1.0 - (TAU * s / self.len).cos())
        }
        fn d2h(&self, s: f64) -> f64 {
            self.lift * TAU / (self.len * self.len) * (TAU * s / self.len).sin()
        }
        fn d3h(&self, s: f64) -> f64 {
            self.lift * TAU * TAU / self.len.powi(3) * (TAU * s / self.len).cos()
        }
        fn slope_split(&self) -> camdesign::SlopeSplit {
            camdesign::SlopeSplit {
                rising: self.len,
                falling: 0.0,
                flat: 0.0,
            }
        }
        fn max_rise_slope(&self) -> f64 {
            2.0 * self.lift / self.len
        }
        fn max_fall_slope(&self) -> f64 {
            0.0
        }
        fn area(&self) -> f64 {
            self.lift * self.len / 2.0
        }
    }

    use std::f64::consts::TAU;

    #[test]
    fn piecefit_fits_a_new_segment_kind_from_its_derivatives() {
        let rp = 0.01;
        let c = Cycloid {
            len: 0.02,
            lift: 0.008,
        };
        let b = c.len / rp;
        let fit = PieceFit::fit(
            &c,
            &|_, _| None,
            rp,
            0.003,
            [end(0.0, 0.003), end(b, 0.011)],
            1e-9,
            0.3,
        )
        .unwrap();
        for k in 0..=5000 {
            let t = b * k as f64 / 5000.0;
            assert!(
                (fit.eval(t).0[2] - 0.003 - c.h(rp * t)).abs() <= 1e-9,
                "t {t}"
            );
        }
    }

    #[test]
    fn piecefit_reports_a_shortfall_beyond_the_span_limit() {
        // a ripple of 10⁴ rad per metre of s needs about 5e4 spans for 1 nm
        struct Ripple;
        impl LiftCurve for Ripple {
            fn start(&self) -> f64 {
                0.0
            }
            fn end(&self) -> f64 {
                1.0
            }
            fn h(&self, s: f64) -> f64 {
                1e-3 * (1e4 * s).sin()
            }
            fn dh(&self, s: f64) -> f64 {
                10.0 * (1e4 * s).cos()
            }
            fn d2h(&self, s: f64) -> f64 {
                -1e5 * (1e4 * s).sin()
            }
            fn d3h(&self, s: f64) -> f64 {
                -1e9 * (1e4 * s).cos()
            }
            fn slope_split(&self) -> camdesign::SlopeSplit {
                camdesign::SlopeSplit::default()
            }
            fn max_rise_slope(&self) -> f64 {
                10.0
            }
            fn max_fall_slope(&self) -> f64 {
                10.0
            }
            fn area(&self) -> f64 {
                1e-7 * (1.0 - 1e4f64.cos())
            }
        }
        let b = 1.0;
        let e = PieceFit::fit(
            &Ripple,
            &|_, _| None,
            1.0,
            0.0,
            [end(0.0, 0.0), end(b, Ripple.h(b))],
            1e-9,
            0.3,
        )
        .unwrap_err();
        assert!(e.error > 0.5e-9 && e.spans == MAX_SPANS, "{e:?}");
    }

    #[test]
    fn sixth_derivative_bound_closed_form_and_monotone() {
        let r = 0.002;
        let arc = Arc::new(0.01, 0.0, r, 0.01 - 0.9 * r, 0.01 + 0.9 * r, Bend::Convex);
        let seg = Segment::Arc(arc);
        // at the centre: 6! times the x⁶ coefficient of √(R² − x²), −1 / (16 R⁵)
        let at_centre = sixth_derivative_bound(&seg, 1.0, 0.01, 0.01).unwrap();
        assert!((at_centre - 720.0 / (16.0 * r.powi(5))).abs() < 1e-9 * at_centre);
        // against a finite difference of h (step R / 200) at x = 0.6 R
        let x0 = 0.01 + 0.6 * r;
        let d = r / 200.0;
        let coef = [1.0, -6.0, 15.0, -20.0, 15.0, -6.0, 1.0];
        let fd: f64 = coef
            .iter()
            .enumerate()
            .map(|(k, c)| c * arc.h(x0 + (k as f64 - 3.0) * d))
            .sum::<f64>()
            / d.powi(6);
        let bound = sixth_derivative_bound(&seg, 1.0, x0, x0).unwrap();
        assert!((fd.abs() - bound).abs() < 0.01 * bound, "{fd} vs {bound}");
        // larger away from the centre, and the farther end decides
        let near = sixth_derivative_bound(&seg, 1.0, 0.01, 0.01 + 0.3 * r).unwrap();
        let far = sixth_derivative_bound(&seg, 1.0, 0.01 - 0.5 * r, 0.01 + 0.3 * r).unwrap();
        assert!(far > near && near > at_centre);
        assert_eq!(sixth_derivative_bound(&seg, 1.0, 0.0, 1.0), None);
        let line = Segment::Line(Line::new(0.0, 0.0, 1.0, 1.0));
        assert_eq!(sixth_derivative_bound(&line, 0.01, 0.0, 1.0), Some(0.0));
    }
}
