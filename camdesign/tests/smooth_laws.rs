//! Property tests of the smooth motion laws and the `Smooth` piece against their closed forms
//! and brute force (dense sampling, finite differences, quadrature).

use std::f64::consts::{PI, TAU};

use camdesign::LiftCurve;
use camdesign::smooth::{MotionLaw, RADIUS_REL_TOLERANCE, Smooth, SmoothError};
use proptest::prelude::*;

/// The laws with zero end slopes.
const SMOOTH: [MotionLaw; 6] = [
    MotionLaw::Cycloidal,
    MotionLaw::Harmonic,
    MotionLaw::Poly345,
    MotionLaw::Poly4567,
    MotionLaw::ModifiedSine,
    MotionLaw::ModifiedTrapezoid,
];

/// Every seam of any law: the knots of the piecewise ones and the mirror point.
const SEAMS: [f64; 5] = [0.125, 0.375, 0.5, 0.625, 0.875];

/// Dense grid for maxima checks.
const DENSE: usize = 200_000;

fn grid(n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| i as f64 / n as f64)
}

fn law_strategy() -> impl Strategy<Value = MotionLaw> {
    prop::sample::select(SMOOTH.to_vec())
}

#[test]
fn laws_parse_and_print_their_spec_names() {
    let names = [
        "line",
        "cycloidal",
        "harmonic",
        "poly345",
        "poly4567",
        "modified-sine",
        "modified-trapezoid",
    ];
    for (law, name) in MotionLaw::ALL.iter().zip(names) {
        assert_eq!(law.to_string(), name);
        assert_eq!(name.parse::<MotionLaw>().unwrap(), *law);
    }
    let e = "cycloid".parse::<MotionLaw>().unwrap_err();
    assert!(matches!(e, SmoothError::UnknownLaw { .. }));
    assert!(e.to_string().contains("modified-trapezoid"), "{e}");
    assert_eq!(MotionLaw::default(), MotionLaw::Line);
}

#[test]
fn laws_end_values_are_exact_and_join_dwells() {
    for law in SMOOTH {
        let (a, b) = (law.eval(0.0), law.eval(1.0));
        assert_eq!((a.f, a.f1), (0.0, 0.0), "{law} at u = 0");
        assert_eq!((b.f, b.f1), (1.0, 0.0), "{law} at u = 1");
        // Just outside, the law continues as the dwell it joins: h and h' are continuous.
        let (l, r) = (law.eval(-1e-300), law.eval(1.0 + f64::EPSILON));
        assert_eq!((l.f, l.f1, l.f2), (0.0, 0.0, 0.0));
        assert_eq!((r.f, r.f1, r.f2), (1.0, 0.0, 0.0));
        // h'' too, except for the harmonic, whose acceleration steps by π²/2 at a dwell.
        if law == MotionLaw::Harmonic {
            assert!((a.f2 - PI * PI / 2.0).abs() < 1e-15);
            assert!((b.f2 + PI * PI / 2.0).abs() < 1e-15);
        } else {
            assert!(
                a.f2.abs() < 1e-14 && b.f2.abs() < 1e-14,
                "{law}: f'' at the ends"
            );
        }
        // Just inside, the formulas leave the end values no faster than their bounds allow.
        let e = 1e-6;
        let (a, b) = (law.eval(e), law.eval(1.0 - e));
        let (cv, ca) = (law.peak_velocity(), law.peak_acceleration());
        let w = e * (1.0 + 1e-9);
        assert!(
            a.f <= cv * w && 1.0 - b.f <= cv * w,
            "{law}: f near the ends"
        );
        assert!(a.f1 <= ca * w && b.f1 <= ca * w, "{law}: f' near the ends");
        assert_eq!(law.area(), 0.5);
    }
    let l = MotionLaw::Line.eval(0.3);
    assert_eq!((l.f, l.f1, l.f2, l.f3), (0.3, 1.0, 0.0, 0.0));
    assert!(MotionLaw::Cycloidal.eval(f64::NAN).f.is_nan());
}

#[test]
fn laws_are_continuous_through_third_derivative_at_knots_and_mid() {
    // One-sided values a distance e either side of a seam differ by at most 2e times the
    // bound of the next derivative (mean-value theorem) where the function is continuous;
    // a jump would exceed that. The seams: the listed knots and u = ½, where the mirror
    // starts.
    let e = 1e-7;
    for law in SMOOTH {
        let (cv, ca, cj, c4) = (
            law.peak_velocity(),
            law.peak_acceleration(),
            law.peak_jerk(),
            law.fourth_derivative_bound(),
        );
        for &k in law.knots().iter().chain([0.5].iter()) {
            let (a, b) = (law.eval(k - e), law.eval(k + e));
            let w = 2.0 * e * (1.0 + 1e-6);
            assert!((a.f - b.f).abs() <= w * cv + 1e-15, "{law} f at {k}");
            assert!((a.f1 - b.f1).abs() <= w * ca + 1e-14, "{law} f1 at {k}");
            assert!((a.f2 - b.f2).abs() <= w * cj + 1e-12, "{law} f2 at {k}");
            assert!((a.f3 - b.f3).abs() <= w * c4 + 1e-10, "{law} f3 at {k}");
        }
    }
    assert_eq!(MotionLaw::ModifiedSine.knots(), &[0.125, 0.875]);
    assert_eq!(
        MotionLaw::ModifiedTrapezoid.knots(),
        &[0.125, 0.375, 0.625, 0.875]
    );
    assert!(MotionLaw::Cycloidal.knots().is_empty());
}

#[test]
fn piecewise_laws_match_nortons_tabulated_coefficients() {
    // Norton, Cam Design and Manufacturing Handbook, modified sine:
    // 0.43990085 u − 0.0350062 sin 4πu on [0, 1/8],
    // 0.28004957 + 0.43990085 u − 0.31505577 sin(π/3 + 4πu/3) on [1/8, 7/8].
    let ms = MotionLaw::ModifiedSine;
    for u in [0.03, 0.1, 0.125] {
        let norton = 0.43990085 * u - 0.0350062 * (4.0 * PI * u).sin();
        assert!((ms.f(u) - norton).abs() < 1e-7, "modified sine at {u}");
    }
    for u in [0.2, 0.5, 0.7, 0.85] {
        let norton =
            0.28004957 + 0.43990085 * u - 0.31505577 * (PI / 3.0 + 4.0 * PI * u / 3.0).sin();
        assert!((ms.f(u) - norton).abs() < 1e-7, "modified sine at {u}");
    }
    // Modified trapezoid: 0.38898448 u − 0.0309544 sin 4πu on [0, 1/8],
    // 2.44406184 u² − 0.22203097 u + 0.00723407 on [1/8, 3/8].
    let mt = MotionLaw::ModifiedTrapezoid;
    for u in [0.05, 0.1] {
        let norton = 0.38898448 * u - 0.0309544 * (4.0 * PI * u).sin();
        assert!((mt.f(u) - norton).abs() < 1e-7, "modified trapezoid at {u}");
    }
    for u in [0.2, 0.3] {
        let norton = 2.44406184 * u * u - 0.22203097 * u + 0.00723407;
        assert!((mt.f(u) - norton).abs() < 1e-7, "modified trapezoid at {u}");
    }
    // and, by the point symmetry, 1 − (the same at 1 − u) on [5/8, 7/8]
    let w = 1.0 - 0.7;
    let norton = 1.0 - (2.44406184 * w * w - 0.22203097 * w + 0.00723407);
    assert!((mt.f(0.7) - norton).abs() < 1e-7);
}

#[test]
fn laws_peak_factors_are_the_maxima_of_dense_samples() {
    // Brute force on a grid of step hg that contains the ends: no sample exceeds a factor,
    // and the largest sample is within (bound of the next derivative) · hg/2 of it (the
    // extremum is at most hg/2 from a node).
    let brief_cv = [2.0, PI / 2.0, 1.875, 2.1875, 1.76, 2.0];
    let hg = 1.0 / DENSE as f64;
    for (law, cv) in SMOOTH.iter().zip(brief_cv) {
        let (mut v, mut a, mut j) = (0.0f64, 0.0f64, 0.0f64);
        let mut prev = law.eval(0.0);
        let mut fd4 = 0.0f64;
        for (i, u) in grid(DENSE).enumerate().skip(1) {
            let x = law.eval(u);
            assert!(x.f1 >= 0.0, "{law}: f' < 0 at {u}");
            // strictly increasing inside (f near 1 may round to 1: compare with ≥ there)
            assert!(x.f >= prev.f, "{law}: f decreases at {u}");
            if i < DENSE {
                assert!(x.f1 > 0.0, "{law}: f' = 0 inside, at {u}");
            }
            v = v.max(x.f1);
            a = a.max(x.f2.abs());
            j = j.max(x.f3.abs());
            fd4 = fd4.max(((x.f3 - prev.f3) / hg).abs());
            prev = x;
        }
        let (cv_x, ca_x, cj_x, c4) = (
            law.peak_velocity(),
            law.peak_acceleration(),
            law.peak_jerk(),
            law.fourth_derivative_bound(),
        );
        let up = 1.0 + 1e-12;
        assert!(
            v <= cv_x * up && v >= cv_x - ca_x * hg / 2.0,
            "{law} c_v {v}"
        );
        assert!(
            a <= ca_x * up && a >= ca_x - cj_x * hg / 2.0,
            "{law} c_a {a}"
        );
        assert!(j <= cj_x * up && j >= cj_x - c4 * hg / 2.0, "{law} c_j {j}");
        assert!(
            (cv_x - cv).abs() < 5e-3,
            "{law}: c_v {cv_x} vs the brief's {cv}"
        );
        // attained where the law says
        assert!((law.eval(law.peak_velocity_at()).f1 - cv_x).abs() < 1e-12);
        let at = law.eval(law.peak_acceleration_at()).f2.abs();
        assert!(
            (at - ca_x).abs() < 1e-12 * ca_x,
            "{law}: c_a attained: {at} vs {ca_x}"
        );
        // Mean-value theorem: every difference quotient of f''' is within sup |f''''|, and
        // the bound is the supremum (attained at the ends or a knot).
        assert!(
            fd4 <= c4 * (1.0 + 1e-6),
            "{law}: |f''''| {fd4} > bound {c4}"
        );
        assert!(fd4 >= 0.999 * c4, "{law}: bound {c4} far above {fd4}");
    }
}

/// Composite Gauss–Legendre (3 points) over `n` cells, exact for quintics per cell.
fn quad(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let (x1, w0, w1) = ((0.6f64).sqrt(), 8.0 / 9.0, 5.0 / 9.0);
    let h = (b - a) / n as f64;
    (0..n)
        .map(|i| {
            let c = a + (i as f64 + 0.5) * h;
            0.5 * h * (w0 * f(c) + w1 * (f(c - 0.5 * h * x1) + f(c + 0.5 * h * x1)))
        })
        .sum()
}

#[test]
fn laws_area_is_one_half() {
    for law in SMOOTH {
        // Cells aligned with the knots (multiples of 1/8).
        let area = quad(|u| law.f(u), 0.0, 1.0, 8 * 512);
        assert!((area - law.area()).abs() < 1e-13, "{law}: ∫f = {area}");
    }
}

proptest! {
    #[test]
    fn laws_are_point_symmetric(law in law_strategy(), u in 0.0f64..1.0) {
        let (a, b) = (law.eval(u), law.eval(1.0 - u));
        prop_assert!((a.f + b.f - 1.0).abs() < 1e-14);
        prop_assert!((a.f1 - b.f1).abs() < 1e-12);
        prop_assert!((a.f2 + b.f2).abs() < 1e-10);
        prop_assert!((a.f3 - b.f3).abs() < 1e-8);
    }

    #[test]
    fn laws_derivatives_match_finite_differences(law in law_strategy(), u in 0.001f64..0.999) {
        prop_assume!(SEAMS.iter().all(|k| (u - k).abs() > 1e-4));
        let e = 1e-6;
        let (m, p, c) = (law.eval(u - e), law.eval(u + e), law.eval(u));
        prop_assert!(((p.f - m.f) / (2.0 * e) - c.f1).abs() < 1e-7);
        prop_assert!(((p.f1 - m.f1) / (2.0 * e) - c.f2).abs() < 1e-6);
        prop_assert!(((p.f2 - m.f2) / (2.0 * e) - c.f3).abs() < 1e-5 * (1.0 + c.f3.abs()));
    }

    #[test]
    fn piece_derivatives_curvature_area_and_duty(
        law in law_strategy(),
        s0 in -0.01f64..0.05,
        len in 0.002f64..0.05,
        h0 in 0.0f64..0.01,
        dh in -0.012f64..0.012,
        u in 0.01f64..0.99,
    ) {
        prop_assume!(dh.abs() > 1e-5);
        prop_assume!(SEAMS.iter().all(|k| (u - k).abs() > 1e-3));
        let p = Smooth::new(s0, h0, s0 + len, h0 + dh, law).unwrap();
        let s = s0 + u * len;
        let e = 1e-6 * len;
        let fd = |g: &dyn Fn(f64) -> f64| (g(s + e) - g(s - e)) / (2.0 * e);
        let sc = |x: f64| 1e-6 * (1.0 + x.abs());
        prop_assert!((fd(&|x| p.h(x)) - p.dh(s)).abs() < sc(p.dh(s)));
        prop_assert!((fd(&|x| p.dh(x)) - p.d2h(s)).abs() < sc(p.d2h(s)) * 1e2);
        prop_assert!((fd(&|x| p.d2h(x)) - p.d3h(s)).abs() < 1e-5 * (1.0 + p.d3h(s).abs()));
        // curvature: turn of the tangent angle per arc length
        let (a, b) = (s - e, s + e);
        let turn = p.dh(b).atan() - p.dh(a).atan();
        let arc = ((b - a).powi(2) + (p.h(b) - p.h(a)).powi(2)).sqrt();
        let k = p.curvature(s);
        prop_assert!((turn / arc - k).abs() < 1e-5 * (1.0 + k.abs()), "{} vs {}", turn / arc, k);
        // ends
        prop_assert!((p.h(s0) - h0).abs() < 1e-15 && (p.h(s0 + len) - (h0 + dh)).abs() < 1e-15);
        prop_assert_eq!(p.dh(s0), 0.0);
        prop_assert_eq!(p.dh(s0 + len), 0.0);
        // Duty and steepest slope by brute force: every inner sample moves the way Δh does,
        // and the largest |h'| sampled is within (peak |h''|)·step/2 of the closed form.
        let n = 4000;
        let step = len / n as f64;
        let mut steepest = 0.0f64;
        for i in 1..n {
            let d = p.dh(s0 + i as f64 * step);
            prop_assert!(d * dh > 0.0, "h' = {} at sample {}", d, i);
            steepest = steepest.max(d.abs());
        }
        prop_assert!(steepest <= p.steepest_slope() * (1.0 + 1e-12));
        prop_assert!(steepest >= p.steepest_slope() - p.peak_d2h() * step / 2.0);
        let mid = s0 + 0.5 * len;
        prop_assert!((p.dh(mid).abs() - p.steepest_slope()).abs() < 1e-12 * p.steepest_slope());
        let split = p.slope_split();
        prop_assert_eq!(split.total(), p.length());
        if dh > 0.0 {
            prop_assert_eq!(split.rising, p.length());
            prop_assert_eq!(p.max_rise_slope(), p.steepest_slope());
            prop_assert_eq!(p.max_fall_slope(), 0.0);
        } else {
            prop_assert_eq!(split.falling, p.length());
            prop_assert_eq!(p.max_fall_slope(), p.steepest_slope());
            prop_assert_eq!(p.max_rise_slope(), 0.0);
        }
        // area (mean lift) against quadrature
        let q = quad(|x| p.h(x), s0, s0 + len, 8 * 256);
        prop_assert!((q - p.area()).abs() < 1e-13 * (1.0 + p.area().abs()) + 1e-18);
    }

    #[test]
    fn piece_min_radius_encloses_the_sampled_minimum(
        law in law_strategy(),
        len in 0.002f64..0.05,
        dh in -0.012f64..0.012,
    ) {
        prop_assume!(dh.abs() > 1e-5);
        let p = Smooth::new(0.0, 0.0, len, dh, law).unwrap();
        let r = p.min_radius(RADIUS_REL_TOLERANCE);
        let sampled = grid(20_000)
            .map(|u| 1.0 / p.curvature(u * len).abs())
            .fold(f64::INFINITY, f64::min);
        prop_assert!(r.lower <= sampled, "lower {} above a sampled radius {}", r.lower, sampled);
        prop_assert!(r.upper <= sampled * (1.0 + 1e-9), "upper {} vs sampled {}", r.upper, sampled);
        prop_assert!(r.upper - r.lower <= 2e-9 * r.upper, "{:?}", r);
        prop_assert!((1.0 / p.curvature(r.s).abs() - r.upper).abs() <= 1e-12 * r.upper);
    }
}

#[test]
fn harmonic_min_radius_closed_form() {
    // Harmonic: κ = a (π²/2) cos πu / (1 + m² f'²)^{3/2} decreases on [0, ½]: its maximum is
    // at u = 0, where f' = 0, so r_min = 2 Δs² / (π² |Δh|) exactly.
    let (len, dh) = (0.02, -0.004);
    let p = Smooth::new(0.0, 0.01, len, 0.01 + dh, MotionLaw::Harmonic).unwrap();
    let exact = 2.0 * len * len / (PI * PI * dh.abs());
    let r = p.min_radius(1e-12);
    assert!(r.lower <= exact && exact <= r.upper, "{r:?} vs {exact}");
    assert!(r.upper - r.lower < 1e-10 * exact);
    // A straight piece has no finite radius.
    let l = Smooth::new(0.0, 0.0, 1.0, 1.0, MotionLaw::Line).unwrap();
    assert_eq!(l.min_radius(1e-9).lower, f64::INFINITY);
}

#[test]
fn piece_min_radius_of_steep_pieces_is_certified_tight() {
    // 100 mm over 0.2° at r_p = 10 mm (mean slope 2865) and 10 mm over 1.75 µm (a 360-jump
    // cam's fall): the curvature peaks near u ~ 1/m, where f'' is small; the enclosure must
    // still close to its tolerance (a global bound of κ_uu left it open at the evaluation
    // budget)
    for (len, dh) in [(0.2f64.to_radians() * 0.01, 0.1), (1.745e-6, -0.01)] {
        for law in SMOOTH {
            let p = Smooth::new(0.0, 0.0, len, dh, law).unwrap();
            let r = p.min_radius(RADIUS_REL_TOLERANCE);
            assert!(r.upper - r.lower <= 2e-9 * r.upper, "{law}: {r:?}");
            // a grid dense near both ends, where the steep piece bends most
            let sampled = (1..=20_000)
                .flat_map(|i| {
                    let u = 0.5 * (i as f64 / 20_000.0).powi(4);
                    [u, 1.0 - u]
                })
                .map(|u| 1.0 / p.curvature(u * len).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                r.lower <= sampled,
                "{law}: lower {} above {sampled}",
                r.lower
            );
            assert!(
                r.upper <= sampled * (1.0 + 1e-9),
                "{law}: {} vs {sampled}",
                r.upper
            );
        }
    }
}

#[test]
fn offset_is_normal_at_signed_distance_and_folds_are_refused() {
    for law in SMOOTH {
        // a fall: its crest is on the first half, its valley on the second
        let p = Smooth::new(0.01, 0.01, 0.016, 0.0, law).unwrap();
        let r = p.min_radius(RADIUS_REL_TOLERANCE);
        for off in [0.5 * r.lower, -0.5 * r.lower] {
            for u in [0.1, 0.3, 0.5, 0.77] {
                let s = 0.01 + 0.006 * u;
                let (x, y) = p.offset_point(s, off);
                let (dx, dy) = (x - s, y - p.h(s));
                assert!((dx.hypot(dy) - off.abs()).abs() < 1e-15, "{law}: distance");
                assert!((dx + dy * p.dh(s)).abs() < 1e-15, "{law}: not normal");
                assert!(
                    dy * off < 0.0,
                    "{law}: a positive offset goes to the cam side"
                );
                // offset curvature against finite differences of the offset curve
                let e = 1e-7;
                let (xa, ya) = p.offset_point(s - e, off);
                let (xb, yb) = p.offset_point(s + e, off);
                let turn = p.dh(s + e).atan() - p.dh(s - e).atan();
                let k = turn / (xb - xa).hypot(yb - ya);
                let exact = p.offset_curvature(s, off);
                assert!(
                    (k - exact).abs() < 1e-5 * (1.0 + exact.abs()),
                    "{law}: {k} vs {exact}"
                );
                // the graph view inverts the abscissa
                let (sigma, yy, slope) = p.offset_graph(x, off);
                assert!((sigma - s).abs() < 1e-15 && (yy - y).abs() < 1e-15);
                assert_eq!(slope, p.dh(sigma));
            }
        }
        assert!(p.check_offset(0.99 * r.lower).is_ok());
        assert!(p.check_offset(-0.99 * r.lower).is_ok());
        for (off, crest) in [(1.01 * r.upper, true), (-1.01 * r.upper, false)] {
            match p.check_offset(off) {
                Err(SmoothError::Undercut {
                    s, radius, side, ..
                }) => {
                    let on_first_half = s < 0.013;
                    assert_eq!(on_first_half, crest, "{law}: {side} at {s}");
                    assert_eq!(p.curvature(s) < 0.0, crest, "{law}: {side} at {s}");
                    assert_eq!(side, if crest { "crest" } else { "valley" });
                    assert!((radius - r.upper).abs() < 1e-15);
                    assert!((1.0 / p.curvature(s).abs() - r.upper).abs() < 1e-12 * r.upper);
                }
                other => panic!("{law}: expected undercut, got {other:?}"),
            }
        }
    }
    let p = Smooth::new(0.0, 0.0, 1.0, 1.0, MotionLaw::Cycloidal).unwrap();
    assert!(matches!(
        p.check_offset(f64::NAN),
        Err(SmoothError::InvalidInput { .. })
    ));
    assert!(Smooth::new(1.0, 0.0, 1.0, 1.0, MotionLaw::Cycloidal).is_err());
    assert!(Smooth::new(0.0, f64::NAN, 1.0, 1.0, MotionLaw::Cycloidal).is_err());
}

/// The analytic optimum: k = 1, cycloidal rise and fall, no dwell, loose limits except
/// the fall angle at `r_in`. The fall over the share `a` of the revolution has the arc length
/// `2π r_in a` at `r_in`, so its steepest slope there is `c_v H / (2π r_in a)`; the limit
/// `≤ tan β_fall` gives `a ≥ a_min = c_v H / (2π r_in tan β_fall) = 2 H / (2π r_in tan β)`, and
/// `Δd = (1 − a) − a` is largest at `a = a_min`: `Δd = 1 − 2 a_min`.
#[test]
fn cycloidal_oscar_optimum_is_one_minus_two_a_min() {
    let (h, r_in, beta) = (0.010, 0.009, 64.0f64.to_radians());
    let period = TAU * r_in;
    let a_min = 2.0 * h / (TAU * r_in * beta.tan());
    let build = |a: f64| {
        let sf = (1.0 - a) * period;
        (
            Smooth::new(0.0, 0.0, sf, h, MotionLaw::Cycloidal).unwrap(),
            Smooth::new(sf, h, period, 0.0, MotionLaw::Cycloidal).unwrap(),
        )
    };
    let delta_d = |a: f64| {
        let (r, f) = build(a);
        let s = r.slope_split() + f.slope_split();
        (s.rising - s.falling) / period
    };
    let feasible = |a: f64| build(a).1.max_fall_slope() <= beta.tan() * (1.0 + 1e-12);
    // At a_min the fall is exactly at the limit, and Δd = 1 − 2 a_min.
    let (_, f) = build(a_min);
    assert!((f.max_fall_slope() - beta.tan()).abs() < 1e-12 * beta.tan());
    assert!((delta_d(a_min) - (1.0 - 2.0 * a_min)).abs() < 1e-12);
    // Brute force over a grid of fall shares: the best feasible Δd is within a step of it.
    let n = 100_000;
    let best = (1..n)
        .map(|i| 0.5 * i as f64 / n as f64)
        .filter(|&a| feasible(a))
        .map(delta_d)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(best <= 1.0 - 2.0 * a_min + 1e-12);
    assert!(best >= 1.0 - 2.0 * a_min - 2.0 * 0.5 / n as f64);
    // Against the line fall of the same limit, the cycloidal fall needs c_v = 2 times the share.
    let a_line = h / (TAU * r_in * beta.tan());
    assert!((a_min - 2.0 * a_line).abs() < 1e-15);
}
