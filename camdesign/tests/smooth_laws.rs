//! Property tests of the smooth motion laws, the `Smooth` piece and the biarc fitter against
//! their closed forms, finite differences, quadrature and an independent check of the fit.

use std::f64::consts::{PI, TAU};

use camdesign::smooth::{
    DEFAULT_FIT_TOLERANCE, MotionLaw, RADIUS_REL_TOLERANCE, Smooth, SmoothError, fit_arc_spline,
};
use camdesign::{CamLaw, LiftCurve, Line, Segment, TANGENT_TOLERANCE};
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

/// Knots of the piecewise laws (where their pieces meet).
const KNOTS: [f64; 5] = [0.125, 0.375, 0.5, 0.625, 0.875];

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
fn laws_end_values_and_slopes_from_the_formulas() {
    // Evaluate just inside the span: the formulas, not the dwell continuation.
    let e = 1e-9;
    for law in SMOOTH {
        let a = law.eval(e);
        let b = law.eval(1.0 - e);
        assert!(a.f.abs() < 1e-8 && (1.0 - b.f).abs() < 1e-8, "{law}: f ends");
        assert!(a.f1.abs() < 1e-7 && b.f1.abs() < 1e-7, "{law}: f' ends");
    }
    let l = MotionLaw::Line.eval(0.3);
    assert_eq!((l.f, l.f1, l.f2, l.f3), (0.3, 1.0, 0.0, 0.0));
}

#[test]
fn piecewise_laws_are_continuous_through_third_derivative_at_knots() {
    let e = 1e-10;
    for law in [MotionLaw::ModifiedSine, MotionLaw::ModifiedTrapezoid] {
        for k in KNOTS {
            let (a, b) = (law.eval(k - e), law.eval(k + e));
            assert!((a.f - b.f).abs() < 1e-9, "{law} f at {k}");
            assert!((a.f1 - b.f1).abs() < 1e-8, "{law} f' at {k}");
            assert!((a.f2 - b.f2).abs() < 1e-7, "{law} f'' at {k}");
            assert!((a.f3 - b.f3).abs() < 1e-6, "{law} f''' at {k}");
        }
    }
    // Norton's modified-trapezoid coefficients: 0.38898448 u − 0.0309544 sin 4πu on [0, 1/8].
    let u = 0.1;
    let norton = 0.38898448 * u - 0.0309544 * (4.0 * PI * u).sin();
    assert!((MotionLaw::ModifiedTrapezoid.f(u) - norton).abs() < 1e-7);
    // and 2.44406184 u² − 0.22203097 u + 0.00723407 on [1/8, 3/8]
    let u = 0.3;
    let norton = 2.44406184 * u * u - 0.22203097 * u + 0.00723407;
    assert!((MotionLaw::ModifiedTrapezoid.f(u) - norton).abs() < 1e-7);
}

#[test]
fn laws_peak_factors_are_the_maxima() {
    let brief_cv = [2.0, PI / 2.0, 1.875, 2.1875, 1.76, 2.0];
    for (law, cv) in SMOOTH.iter().zip(brief_cv) {
        let (mut v, mut a, mut j) = (0.0f64, 0.0f64, 0.0f64);
        let mut prev = law.eval(0.0);
        let mut fd4 = 0.0f64;
        let h = 1.0 / DENSE as f64;
        for u in grid(DENSE).skip(1).take(DENSE - 1) {
            let x = law.eval(u);
            assert!(x.f1 >= 0.0, "{law}: f' < 0 at {u}");
            assert!(x.f >= prev.f, "{law}: f decreases at {u}");
            v = v.max(x.f1);
            a = a.max(x.f2.abs());
            j = j.max(x.f3.abs());
            if u > h {
                fd4 = fd4.max(((x.f3 - prev.f3) / h).abs());
            }
            prev = x;
        }
        let (cv_x, ca_x, cj_x) = (law.peak_velocity(), law.peak_acceleration(), law.peak_jerk());
        assert!(v <= cv_x * (1.0 + 1e-12) && v >= cv_x * (1.0 - 1e-9), "{law} c_v");
        assert!((law.eval(law.peak_velocity_at()).f1 - cv_x).abs() < 1e-12);
        assert!((cv_x - cv).abs() < 5e-3, "{law}: c_v {cv_x} vs the brief's {cv}");
        assert!(a <= ca_x * (1.0 + 1e-12) && a >= ca_x * (1.0 - 1e-8), "{law} c_a {a}");
        let at = law.eval(law.peak_acceleration_at() + 1e-15).f2.abs();
        assert!((at - ca_x).abs() < 1e-9 * ca_x, "{law}: c_a attained: {at} vs {ca_x}");
        assert!(j <= cj_x * (1.0 + 1e-12) && j >= cj_x * (1.0 - 1e-8), "{law} c_j {j}");
        // Mean-value theorem: every difference quotient of f''' is within sup |f''''|.
        let c4 = law.fourth_derivative_bound();
        assert!(fd4 <= c4 * (1.0 + 1e-6), "{law}: |f''''| {fd4} > bound {c4}");
        assert!(fd4 >= 0.99 * c4, "{law}: bound {c4} far above {fd4}");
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
        assert!((area - 0.5).abs() < 1e-13, "{law}: ∫f = {area}");
    }
}

proptest! {
    #[test]
    fn laws_are_point_symmetric(law in law_strategy(), u in 0.0f64..1.0) {
        let (a, b) = (law.eval(u), law.eval(1.0 - u));
        prop_assert!((a.f + b.f - 1.0).abs() < 1e-14);
        prop_assert!((a.f1 - b.f1).abs() < 1e-12);
        prop_assert!((a.f2 + b.f2).abs() < 1e-10);
    }

    #[test]
    fn laws_derivatives_match_finite_differences(law in law_strategy(), u in 0.001f64..0.999) {
        prop_assume!(KNOTS.iter().all(|k| (u - k).abs() > 1e-4));
        let e = 1e-6;
        let (m, p, c) = (law.eval(u - e), law.eval(u + e), law.eval(u));
        prop_assert!(((p.f - m.f) / (2.0 * e) - c.f1).abs() < 1e-7);
        prop_assert!(((p.f1 - m.f1) / (2.0 * e) - c.f2).abs() < 1e-6);
        prop_assert!(((p.f2 - m.f2) / (2.0 * e) - c.f3).abs() < 1e-5 * (1.0 + c.f3.abs()));
    }

    #[test]
    fn piece_derivatives_curvature_and_area(
        law in law_strategy(),
        s0 in -0.01f64..0.05,
        len in 0.002f64..0.05,
        h0 in 0.0f64..0.01,
        dh in -0.012f64..0.012,
        u in 0.01f64..0.99,
    ) {
        prop_assume!(dh.abs() > 1e-5);
        prop_assume!(KNOTS.iter().all(|k| (u - k).abs() > 1e-3));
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
        // ends and extremes
        prop_assert!((p.h(s0) - h0).abs() < 1e-15 && (p.h(s0 + len) - (h0 + dh)).abs() < 1e-15);
        prop_assert_eq!(p.dh(s0), 0.0);
        let mid = 0.5 * (2.0 * s0 + len);
        prop_assert!((p.dh(mid).abs() - p.steepest_slope()).abs() < 1e-12 * p.steepest_slope());
        let split = p.slope_split();
        if dh > 0.0 {
            prop_assert_eq!(split.rising, p.length());
            prop_assert_eq!(p.max_rise_slope(), p.steepest_slope());
            prop_assert_eq!(p.max_fall_slope(), 0.0);
        } else {
            prop_assert_eq!(split.falling, p.length());
            prop_assert_eq!(p.max_fall_slope(), p.steepest_slope());
        }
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
fn offset_is_normal_at_distance_rho_and_undercut_is_refused() {
    for law in SMOOTH {
        let p = Smooth::new(0.01, 0.01, 0.016, 0.0, law).unwrap();
        let r = p.min_radius(RADIUS_REL_TOLERANCE);
        let rho = 0.5 * r.lower;
        for u in [0.1, 0.3, 0.5, 0.77] {
            let s = 0.01 + 0.006 * u;
            let (x, y) = p.offset_point(s, rho);
            let (dx, dy) = (x - s, y - p.h(s));
            assert!((dx.hypot(dy) - rho).abs() < 1e-15, "{law}: distance");
            assert!((dx + dy * p.dh(s)).abs() < 1e-15, "{law}: not normal");
            assert!(dy < 0.0, "{law}: offset goes to the cam side");
            // offset curvature against finite differences of the offset curve
            let e = 1e-7;
            let (xa, ya) = p.offset_point(s - e, rho);
            let (xb, yb) = p.offset_point(s + e, rho);
            let turn = p.dh(s + e).atan() - p.dh(s - e).atan();
            let k = turn / (xb - xa).hypot(yb - ya);
            let exact = p.offset_curvature(s, rho);
            assert!((k - exact).abs() < 1e-5 * (1.0 + exact.abs()), "{law}: {k} vs {exact}");
            // the graph view inverts the abscissa
            let (sigma, yy, slope) = p.offset_graph(x, rho);
            assert!((sigma - s).abs() < 1e-15 && (yy - y).abs() < 1e-15);
            assert_eq!(slope, p.dh(sigma));
        }
        assert!(p.check_offset(0.99 * r.lower).is_ok());
        match p.check_offset(1.01 * r.upper) {
            Err(SmoothError::Undercut { s, radius, .. }) => {
                // a fall: the crest is on the first half
                assert!(s < 0.013 && p.curvature(s) < 0.0, "{law}: crest at {s}");
                assert!((radius - r.upper).abs() < 1e-15);
            }
            other => panic!("{law}: expected undercut, got {other:?}"),
        }
    }
    let p = Smooth::new(0.0, 0.0, 1.0, 1.0, MotionLaw::Cycloidal).unwrap();
    assert!(matches!(
        p.check_offset(-1.0),
        Err(SmoothError::InvalidInput { .. })
    ));
    assert!(Smooth::new(1.0, 0.0, 1.0, 1.0, MotionLaw::Cycloidal).is_err());
    assert!(Smooth::new(0.0, f64::NAN, 1.0, 1.0, MotionLaw::Cycloidal).is_err());
}

/// Checks a fit against the exact curve independently: the joints are C0 and C1, the ends
/// match the curve's, and on a dense grid of the curve's own parameter the vertical distance to
/// the spline stays within the certified deviation.
fn check_fit(p: &Smooth, rho: f64, tol: f64) -> camdesign::smooth::ArcFit {
    let fit = fit_arc_spline(p, rho, tol).unwrap();
    assert!(fit.deviation <= tol, "{}: {} > {tol}", p.law, fit.deviation);
    assert!(fit.sampled_deviation <= fit.deviation);
    let segs = &fit.segments;
    let (x0, y0) = p.offset_point(p.s0, rho);
    let (x1, y1) = p.offset_point(p.s1, rho);
    assert!((segs[0].start() - x0).abs() < 1e-15);
    assert!((segs[0].h_start() - y0).abs() < 1e-12);
    assert!(segs[0].dh(segs[0].start()).abs() < 1e-9);
    let last = segs.last().unwrap();
    assert!((last.end() - x1).abs() < 1e-15 && (last.h_end() - y1).abs() < 1e-12);
    for w in segs.windows(2) {
        assert!((w[0].end() - w[1].start()).abs() < 1e-15);
        assert!((w[0].h_end() - w[1].h_start()).abs() < 1e-11, "C0");
        let kink = (w[0].dh(w[0].end()).atan() - w[1].dh(w[1].start()).atan()).abs();
        assert!(kink < TANGENT_TOLERANCE, "{}: kink {kink}", p.law);
    }
    let n = 40_000;
    let mut k = 0;
    for i in 0..=n {
        let s = p.s0 + (p.s1 - p.s0) * i as f64 / n as f64;
        let (x, y) = p.offset_point(s, rho);
        while k + 1 < segs.len() && segs[k].end() < x {
            k += 1;
        }
        let d = (segs[k].h(x) - y).abs();
        assert!(d <= fit.deviation + 1e-13, "{}: {d} at s = {s}", p.law);
    }
    fit
}

#[test]
fn biarc_fits_every_law_within_tolerance_and_c1() {
    for law in SMOOTH {
        // The paper cam's fall scale: 10 mm over 5.3 mm at r_p = 10 mm, and a rise.
        let fall = Smooth::new(0.0576, 0.010, 0.0628, 0.0, law).unwrap();
        let rise = Smooth::new(0.0, 0.0, 0.0576, 0.010, law).unwrap();
        for p in [fall, rise] {
            let f0 = check_fit(&p, 0.0, DEFAULT_FIT_TOLERANCE);
            let rho = 0.4 * f0.radius.lower.min(0.001);
            let f1 = check_fit(&p, rho, DEFAULT_FIT_TOLERANCE);
            assert!(f0.segments.len() >= 4 && f1.segments.len() >= 4);
        }
    }
    let p = Smooth::new(0.0, 0.0, 0.01, 0.01, MotionLaw::Cycloidal).unwrap();
    assert!(matches!(
        fit_arc_spline(&p, 0.0, 0.0),
        Err(SmoothError::InvalidInput { .. })
    ));
    let r = p.min_radius(1e-9).upper;
    assert!(matches!(
        fit_arc_spline(&p, 1.5 * r, 1e-6),
        Err(SmoothError::Undercut { .. })
    ));
}

#[test]
fn biarc_fit_builds_a_cam_law() {
    // dwell – cycloidal rise – dwell – modified-sine fall, at r_p = 10 mm.
    let r_p = 0.01;
    let l = TAU * r_p;
    let (s1, s2, s3) = (0.05 * l, 0.80 * l, 0.82 * l);
    let rise = Smooth::new(s1, 0.0, s2, 0.01, MotionLaw::Cycloidal).unwrap();
    let fall = Smooth::new(s3, 0.01, l, 0.0, MotionLaw::ModifiedSine).unwrap();
    let mut segs = vec![Segment::Line(Line::new(0.0, 0.0, s1, 0.0))];
    segs.extend(fit_arc_spline(&rise, 0.0, DEFAULT_FIT_TOLERANCE).unwrap().segments);
    segs.push(Segment::Line(Line::new(s2, 0.01, s3, 0.01)));
    segs.extend(fit_arc_spline(&fall, 0.0, DEFAULT_FIT_TOLERANCE).unwrap().segments);
    let law = CamLaw::new(r_p, segs).unwrap();
    assert!(law.corners().is_empty(), "{:?}", law.corners());
    // the exact figures of the pieces agree with the fitted law's
    let d = law.duty();
    let exact_adv = fall.slope_split().falling / l;
    assert!((d.advance - exact_adv).abs() < 1e-12, "{} vs {exact_adv}", d.advance);
    let mean = (0.0 * s1 + rise.area() + 0.01 * (s3 - s2) + fall.area()) / l;
    assert!((law.mean_lift() - mean).abs() < DEFAULT_FIT_TOLERANCE);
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
