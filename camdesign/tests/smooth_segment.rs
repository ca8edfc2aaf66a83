//! `Segment::Smooth`: clipped and offset smooth pieces inside a `CamLaw` (issue 13).

use std::f64::consts::TAU;

use camdesign::{CamLaw, LiftCurve, Line, MotionLaw, Segment, Smooth, SmoothSpan};

const R: f64 = 0.010;
const SMOOTH: [MotionLaw; 6] = [
    MotionLaw::Cycloidal,
    MotionLaw::Harmonic,
    MotionLaw::Poly345,
    MotionLaw::Poly4567,
    MotionLaw::ModifiedSine,
    MotionLaw::ModifiedTrapezoid,
];

/// Composite Gauss–Legendre (8 points) on `n` panels.
fn gl(a: f64, b: f64, n: usize, f: &dyn Fn(f64) -> f64) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let h = (b - a) / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        let c = a + (i as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            sum += w * (f(c - 0.5 * h * x) + f(c + 0.5 * h * x));
        }
    }
    0.5 * h * sum
}

#[test]
fn law_integral_is_the_antiderivative_of_f() {
    for law in MotionLaw::ALL {
        assert!((law.integral(1.0) - 0.5).abs() < 1e-15, "{law}");
        assert_eq!(law.integral(0.0), 0.0);
        for k in 1..40 {
            let u = k as f64 / 40.0 + 0.003;
            // panels split at the knots (f'''' jumps there)
            let mut cuts = vec![0.0];
            cuts.extend(law.knots().iter().copied().filter(|&k| k < u));
            cuts.push(u);
            let exact: f64 = cuts
                .windows(2)
                .map(|w| gl(w[0], w[1], 16, &|v| law.f(v)))
                .sum();
            assert!(
                (law.integral(u) - exact).abs() < 1e-14,
                "{law} at u = {u}: {} vs {exact}",
                law.integral(u)
            );
        }
        if law == MotionLaw::Line {
            assert_eq!(law.integral(-0.5), 0.125);
        } else {
            // the continuation as the dwells it joins
            assert!((law.integral(1.5) - 1.0).abs() < 1e-15);
            assert_eq!(law.integral(-0.5), 0.0);
        }
    }
}

/// Dwell, smooth rise, dwell, smooth fall: flat ends meet the dwells tangentially.
fn rise_fall(rise: MotionLaw, fall: MotionLaw) -> CamLaw {
    let l = TAU * R;
    let (a, b, c) = (0.1 * l, 0.6 * l, 0.7 * l);
    let d = 0.9 * l;
    CamLaw::new(
        R,
        vec![
            Segment::Line(Line::new(0.0, 0.0, a, 0.0)),
            Smooth::new(a, 0.0, b, 0.01, rise).unwrap().into(),
            Segment::Line(Line::new(b, 0.01, c, 0.01)),
            Smooth::new(c, 0.01, d, 0.0, fall).unwrap().into(),
            Segment::Line(Line::new(d, 0.0, l, 0.0)),
        ],
    )
    .unwrap()
}

#[test]
fn smooth_law_has_exact_duty_area_and_no_corners() {
    for law in SMOOTH {
        let cam = rise_fall(law, law);
        assert!(cam.corners().is_empty(), "{law}");
        let d = cam.duty();
        assert!((d.retract - 0.5).abs() < 1e-15);
        assert!((d.advance - 0.2).abs() < 1e-15);
        assert!((d.dwell - 0.3).abs() < 1e-15);
        // mean lift: 0.1 of the period at 10 mm plus half of the rise and fall spans
        assert!((cam.mean_lift() - 0.01 * (0.1 + 0.5 * 0.7)).abs() < 1e-15);
        let l = TAU * R;
        let fall = cam.max_fall_angle(R).tan() / R * R;
        assert!((fall - law.peak_velocity() * 0.01 / (0.2 * l)).abs() < 1e-15);
    }
}

#[test]
fn split_and_shift_keep_the_piece() {
    let p = Smooth::new(0.01, 0.002, 0.03, 0.012, MotionLaw::ModifiedSine).unwrap();
    let whole = SmoothSpan::new(p);
    let (a, b) = whole.split_at(0.017);
    assert_eq!(a.h(0.015), whole.h(0.015));
    assert_eq!(b.dh(0.02), whole.dh(0.02));
    assert!((a.area() + b.area() - whole.area()).abs() < 1e-18);
    let moved = b.shifted(-0.05);
    assert!((moved.h(0.02 - 0.05) - b.h(0.02)).abs() < 1e-16);
    assert_eq!(moved.start(), 0.017 - 0.05);
    // the steepest slope of a clip away from the middle is at its end nearest the middle
    assert_eq!(a.steepest_slope(), p.dh(0.017));
    assert_eq!(b.steepest_slope(), p.steepest_slope());
    assert!(SmoothSpan { s1: 0.04, ..whole }.validate().is_err());
}

#[test]
fn offset_span_is_at_its_distance_and_composes() {
    let p = Smooth::new(0.0, 0.0, 0.03, 0.01, MotionLaw::Cycloidal).unwrap();
    let rho = 0.0005;
    let o = SmoothSpan::offset_of(p, rho);
    o.validate().unwrap();
    for k in 0..=50 {
        let x = 0.03 * k as f64 / 50.0;
        let y = o.h(x);
        // the nearest pitch point is at distance ρ, along the normal at σ
        let sigma = o.sigma(x);
        let (px, py) = p.offset_point(sigma, rho);
        assert!((px - x).abs() < 1e-15 && (py - y).abs() < 1e-15);
        assert!((o.dh(x) - p.dh(sigma)).abs() < 1e-15);
        // Y'' by finite differences of Y'
        if (3..48).contains(&k) {
            let e = 1e-6;
            let fd = (o.dh(x + e) - o.dh(x - e)) / (2.0 * e);
            assert!(
                (fd - o.d2h(x)).abs() < 1e-5 * (1.0 + o.d2h(x).abs()),
                "{fd} vs {}",
                o.d2h(x)
            );
            let fd3 = (o.d2h(x + e) - o.d2h(x - e)) / (2.0 * e);
            assert!(
                (fd3 - o.d3h(x)).abs() < 1e-4 * (1.0 + o.d3h(x).abs()),
                "{fd3} vs {}",
                o.d3h(x)
            );
        }
    }
    // the offset area: the pitch area minus ρ times the arc length (flat ends: no turning)
    let length = gl(0.0, 0.03, 256, &|s| (1.0 + p.dh(s).powi(2)).sqrt());
    let (area, err) = o.area_with_error();
    assert!(
        (area - (p.area() - rho * length)).abs() < 1e-15,
        "{area} {err}"
    );
    assert!(err < 1e-15);
    // back up by the same distance: the pitch curve again
    let back = o.offset_by(-rho);
    assert_eq!(back.offset, 0.0);
    assert!((back.h(0.011) - p.h(0.011)).abs() < 1e-18);
}

#[test]
fn surface_of_a_smooth_law_is_at_tip_distance() {
    let cam = rise_fall(MotionLaw::Poly345, MotionLaw::Cycloidal);
    let rho = 0.0005;
    let surf = cam.surface(rho).unwrap();
    assert!(
        surf.segments()
            .iter()
            .any(|g| matches!(g, Segment::Smooth(_)))
    );
    let pitch: Vec<(f64, f64)> = (0..40_000)
        .map(|i| i as f64 / 40_000.0 * cam.period())
        .map(|s| (s, cam.h(cam.theta_of(s))))
        .collect();
    for k in 0..400 {
        let s = (k as f64 + 0.37) / 400.0 * surf.period();
        let h = surf.h(surf.theta_of(s));
        let d = pitch
            .iter()
            .map(|&(ps, ph)| (ps - s).hypot(ph - h))
            .fold(f64::INFINITY, f64::min);
        assert!((d - rho).abs() < 3e-6, "distance {d} at s = {s}");
    }
    let path = surf.offset_up(rho).unwrap();
    for k in 0..997 {
        let th = TAU * k as f64 / 997.0;
        assert!((path.h(th) - cam.h(th)).abs() < 1e-12, "θ = {th}");
    }
    // radii: the smooth pieces' proven bounds, moved by the offset
    let r = cam.radii();
    let rs = surf.radii();
    assert!((rs.min_convex.unwrap() - (r.min_convex.unwrap() - rho)).abs() < 1e-15);
    assert!((rs.min_concave.unwrap() - (r.min_concave.unwrap() + rho)).abs() < 1e-15);
    // a tip above the smallest crest radius is an undercut
    let too_big = 1.01 * r.min_convex.unwrap();
    assert!(cam.surface(too_big).is_err());
}

/// Largest deviation of `path`'s distance to `law` from `d` (sampled: 60 000 points of the
/// law, 2000 of the path; for a surface, away from the law's sharp valleys), checking that it
/// never comes closer than `d` and stays on its side (above the law for a tool path, below for
/// a tip surface).
fn distance_error(law: &CamLaw, path: &CamLaw, d: f64, up: bool) -> f64 {
    let pts: Vec<(f64, f64)> = (0..60_000)
        .map(|i| i as f64 / 60_000.0 * law.period())
        .map(|s| (s, law.h(law.theta_of(s))))
        .collect();
    let p = law.period();
    let mut worst = 0.0f64;
    for k in 0..2000 {
        let s = (k as f64 + 0.31) / 2000.0 * p;
        let h = path.h(path.theta_of(s));
        let dist = pts
            .iter()
            .map(|&(ps, ph)| {
                let ds = (ps - s).abs().min(p - (ps - s).abs());
                ds.hypot(ph - h)
            })
            .fold(f64::INFINITY, f64::min);
        // the tip never comes closer than d; at a trimmed valley of the surface it stays
        // farther (the surface's sharp valley lies d / cos(kink/2) below the pitch corner)
        assert!(dist >= d - 3e-6, "closer than d at s = {s}: {dist}");
        let near_valley = !up
            && law
                .corners()
                .iter()
                .any(|c| (c.s - s).abs().min(p - (c.s - s).abs()) < 3.0 * d);
        if !near_valley {
            worst = worst.max((dist - d).abs());
        }
        let below = law.h(law.theta_of(s));
        if up {
            assert!(h >= below + d - 1e-12, "path below the law + d at s = {s}");
        } else {
            assert!(
                h <= below - d + 1e-12,
                "surface above the law − d at s = {s}"
            );
        }
    }
    worst
}

#[test]
fn offsets_around_sharp_corners_next_to_smooth_pieces() {
    // a cycloidal rise into a line fall: a sharp crest (the tool rolls) and a sharp valley
    // at θ = 0 (the offsets are trimmed at their crossing)
    let cam = camdesign::polyline_with_laws(
        R,
        &[(0.0, 0.0), (4.0, 0.01)],
        &[0.0, 0.0],
        &[MotionLaw::Cycloidal, MotionLaw::Line],
    )
    .unwrap();
    assert_eq!(cam.corners().len(), 2);
    assert!(
        cam.surface(0.0003).is_err(),
        "a tip cannot follow a sharp crest"
    );
    for d in [0.0001, 0.0004] {
        let path = cam.offset_up(d).unwrap();
        let e = distance_error(&cam, &path, d, true);
        assert!(e < 3e-6, "d = {d}: off by {e}");
        assert!(path.segments().iter().any(|g| matches!(g, Segment::Arc(_))));
    }
    // valleys only next to smooth pieces (the line crest filleted): the tip surface continues
    // the smooth side along its flat end to the trimmed point
    let cam = camdesign::polyline_with_laws(
        R,
        &[(0.0, 0.01), (2.0, 0.0), (3.5, 0.01), (4.5, 0.002)],
        &[0.0, 0.0, 0.002, 0.0],
        &[
            MotionLaw::Poly345,
            MotionLaw::Line,
            MotionLaw::Line,
            MotionLaw::ModifiedSine,
        ],
    )
    .unwrap();
    assert_eq!(cam.corners().len(), 2);
    assert!(cam.corners().iter().all(|c| !c.is_convex()));
    let rho = 0.0004;
    let surf = cam.surface(rho).unwrap();
    assert!(distance_error(&cam, &surf, rho, false) < 3e-6);
    let path = cam.offset_up(0.0003).unwrap();
    assert!(distance_error(&cam, &path, 0.0003, true) < 3e-6);
    // a tool smaller than the tip, on the surface
    let tool = surf.offset_up(0.0002).unwrap();
    assert!(distance_error(&surf, &tool, 0.0002, true) < 3e-6);
}

#[test]
fn filleted_slope_corners_offset_exactly() {
    // a cycloidal rise filleted into a line fall (crest and valley arcs against clipped
    // smooth spans): the surface and the tool path stay at their distance, tangent everywhere
    let cam = camdesign::oscar(
        R,
        &camdesign::OscarParams {
            rise_law: MotionLaw::Cycloidal,
            dwell_fraction: 0.02,
            ..camdesign::OscarParams::paper(1, 0.0008)
        },
    )
    .unwrap();
    assert!(cam.corners().is_empty());
    assert!(
        cam.segments()
            .iter()
            .any(|g| matches!(g, Segment::Smooth(p) if !p.is_whole()))
    );
    let rho = 0.0003;
    let surf = cam.surface(rho).unwrap();
    assert!(surf.corners().is_empty());
    assert!(distance_error(&cam, &surf, rho, false) < 3e-6);
    let path = surf.offset_up(0.0005).unwrap();
    assert!(distance_error(&surf, &path, 0.0005, true) < 3e-6);
    // and the tool path is the pitch law offset by ρ − d, up to round-off
    let direct = cam.offset_up(0.0002).unwrap();
    for k in 0..997 {
        let th = TAU * k as f64 / 997.0;
        assert!((direct.h(th) - path.h(th)).abs() < 1e-12, "θ = {th}");
    }
}
