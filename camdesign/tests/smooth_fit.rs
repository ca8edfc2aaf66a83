//! The arc-spline fit of smooth pieces and their offsets, checked by an independent measure:
//! the Euclidean distance from dense samples of the exact curve to the spline's lines and
//! arcs (by geometry: circle centre and angular range), and from dense samples of the spline
//! to the exact curve (nearest parameter by scan and golden section), both ways.

use std::f64::consts::TAU;

use camdesign::smooth::{
    ArcFit, DEFAULT_FIT_TOLERANCE, MotionLaw, RADIUS_REL_TOLERANCE, Smooth, SmoothError,
    fit_arc_spline,
};
use camdesign::{Bend, CamLaw, LiftCurve, Line, Segment, TANGENT_TOLERANCE};

const SMOOTH: [MotionLaw; 6] = [
    MotionLaw::Cycloidal,
    MotionLaw::Harmonic,
    MotionLaw::Poly345,
    MotionLaw::Poly4567,
    MotionLaw::ModifiedSine,
    MotionLaw::ModifiedTrapezoid,
];

/// Distance from `(px, py)` to the end point of a primitive.
fn to_point(px: f64, py: f64, x: f64, y: f64) -> f64 {
    (px - x).hypot(py - y)
}

/// Euclidean distance from a point to one primitive, from its geometry alone: a line segment,
/// or the part of its circle on the arc's half with abscissa in its span (the nearest point
/// of the circle if it lies there, else the nearer end, as the distance along a circle grows
/// monotonically away from the nearest point).
fn distance_to_primitive(g: &Segment, px: f64, py: f64) -> f64 {
    match g {
        Segment::Smooth(_) => panic!("a fit or fixture holds lines and arcs only"),
        Segment::Line(l) => {
            let (dx, dy) = (l.s1 - l.s0, l.h1 - l.h0);
            let t = (((px - l.s0) * dx + (py - l.h0) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
            to_point(px, py, l.s0 + t * dx, l.h0 + t * dy)
        }
        Segment::Arc(a) => {
            let (dx, dy) = (px - a.cs, py - a.ch);
            let r = dx.hypot(dy);
            let (qx, qy) = (a.cs + a.radius * dx / r, dy / r);
            let on_half = match a.bend {
                Bend::Convex => qy >= 0.0,
                Bend::Concave => qy <= 0.0,
            };
            if on_half && qx >= a.s0 && qx <= a.s1 {
                (r - a.radius).abs()
            } else {
                to_point(px, py, a.s0, a.h(a.s0)).min(to_point(px, py, a.s1, a.h(a.s1)))
            }
        }
    }
}

/// Distance from a point to the spline: the primitive over its abscissa and its neighbours.
fn distance_to_spline(segs: &[Segment], px: f64, py: f64) -> f64 {
    let k = segs.partition_point(|g| g.end() < px).min(segs.len() - 1);
    (k.saturating_sub(1)..(k + 2).min(segs.len()))
        .map(|i| distance_to_primitive(&segs[i], px, py))
        .fold(f64::INFINITY, f64::min)
}

/// The exact offset curve sampled at `n + 1` uniform pitch abscissae σ.
struct Exact<'a> {
    piece: &'a Smooth,
    offset: f64,
    sigma: Vec<f64>,
    pts: Vec<(f64, f64)>,
}

impl<'a> Exact<'a> {
    fn new(piece: &'a Smooth, offset: f64, n: usize) -> Exact<'a> {
        let sigma: Vec<f64> = (0..=n)
            .map(|i| piece.s0 + (piece.s1 - piece.s0) * i as f64 / n as f64)
            .collect();
        let pts = sigma
            .iter()
            .map(|&s| piece.offset_point(s, offset))
            .collect();
        Exact {
            piece,
            offset,
            sigma,
            pts,
        }
    }

    /// Distance from a point to the exact curve: the nearest sample among those whose
    /// abscissa is within `reach` of the point's, then golden section on the parameter over
    /// the two sample steps around it (the squared distance is unimodal there, the point
    /// being far closer to the curve than its radius of curvature).
    fn distance(&self, px: f64, py: f64, reach: f64) -> f64 {
        let lo = self
            .pts
            .partition_point(|p| p.0 < px - reach)
            .saturating_sub(2);
        let hi = (self.pts.partition_point(|p| p.0 <= px + reach) + 2).min(self.pts.len());
        let best = (lo..hi)
            .min_by(|&i, &j| {
                let di = to_point(px, py, self.pts[i].0, self.pts[i].1);
                let dj = to_point(px, py, self.pts[j].0, self.pts[j].1);
                di.total_cmp(&dj)
            })
            .unwrap();
        let mut a = self.sigma[best.saturating_sub(1)];
        let mut b = self.sigma[(best + 1).min(self.sigma.len() - 1)];
        let d = |s: f64| {
            let (x, y) = self.piece.offset_point(s, self.offset);
            to_point(px, py, x, y)
        };
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut e) = (b - g * (b - a), a + g * (b - a));
        let (mut dc, mut de) = (d(c), d(e));
        for _ in 0..90 {
            if dc < de {
                b = e;
                e = c;
                de = dc;
                c = b - g * (b - a);
                dc = d(c);
            } else {
                a = c;
                c = e;
                dc = de;
                e = a + g * (b - a);
                de = d(e);
            }
        }
        dc.min(de)
    }
}

/// Hausdorff distance between the exact offset curve and the spline, both ways: from every
/// exact sample to the spline, and from samples of every primitive (its ends and interior)
/// to the exact curve.
fn hausdorff(piece: &Smooth, offset: f64, segs: &[Segment], reach: f64) -> (f64, f64) {
    let exact = Exact::new(piece, offset, 20_000);
    let to_spline = exact
        .pts
        .iter()
        .map(|&(x, y)| distance_to_spline(segs, x, y))
        .fold(0.0, f64::max);
    let per = 24;
    let to_exact = segs
        .iter()
        .flat_map(|g| {
            (0..=per).map(move |i| {
                let x = g.start() + g.length() * i as f64 / per as f64;
                (x, g.h(x))
            })
        })
        .map(|(x, y)| exact.distance(x, y, reach))
        .fold(0.0, f64::max);
    (to_spline, to_exact)
}

/// Fits and checks: the deviation is within the tolerance, the independent Hausdorff distance
/// within the deviation, the joints C0 and C1, the ends those of the exact curve with its
/// horizontal end tangents.
fn check_fit(p: &Smooth, offset: f64, tol: f64) -> ArcFit {
    let fit = fit_arc_spline(p, offset, tol).unwrap();
    assert!(fit.deviation <= tol, "{}: {} > {tol}", p.law, fit.deviation);
    assert!(fit.sampled_deviation <= fit.deviation);
    let segs = &fit.segments;
    let (x0, y0) = p.offset_point(p.s0, offset);
    let (x1, y1) = p.offset_point(p.s1, offset);
    assert!((segs[0].start() - x0).abs() < 1e-15);
    assert!((segs[0].h_start() - y0).abs() < 1e-12);
    assert!(segs[0].dh(segs[0].start()).abs() < 1e-9);
    let last = segs.last().unwrap();
    assert!((last.end() - x1).abs() < 1e-15 && (last.h_end() - y1).abs() < 1e-12);
    assert!(last.dh(last.end()).abs() < 1e-9);
    for w in segs.windows(2) {
        assert!(w[0].end() > w[0].start());
        assert!((w[0].end() - w[1].start()).abs() < 1e-15);
        assert!((w[0].h_end() - w[1].h_start()).abs() < 1e-11, "C0");
        let kink = (w[0].dh(w[0].end()).atan() - w[1].dh(w[1].start()).atan()).abs();
        assert!(kink < TANGENT_TOLERANCE, "{}: kink {kink}", p.law);
    }
    let (to_spline, to_exact) = hausdorff(p, offset, segs, 10.0 * tol + 1e-6);
    let slack = 1e-12;
    assert!(
        to_spline <= fit.deviation + slack && to_exact <= fit.deviation + slack,
        "{} offset {offset}: Hausdorff {to_spline}, {to_exact} above the deviation {}",
        p.law,
        fit.deviation
    );
    fit
}

/// The paper cam's scale at r_p = 10 mm: a 10 mm rise over 57.6 mm and a fall over 5.2 mm.
fn paper_pieces(law: MotionLaw) -> [Smooth; 2] {
    [
        Smooth::new(0.0, 0.0, 0.0576, 0.010, law).unwrap(),
        Smooth::new(0.0576, 0.010, 0.0628, 0.0, law).unwrap(),
    ]
}

#[test]
fn biarc_fits_every_law_and_offset_within_tolerance_by_an_independent_measure() {
    assert_eq!(DEFAULT_FIT_TOLERANCE, 5e-7);
    for law in SMOOTH {
        for p in paper_pieces(law) {
            let r = p.min_radius(RADIUS_REL_TOLERANCE).lower;
            let tip = 0.4 * r.min(0.002);
            // pitch curve, the cam surface of the tip, the path of a tool smaller than the
            // tip (offset ρ − d > 0) and of one larger (ρ − d < 0, above the pitch curve)
            for offset in [0.0, tip, tip - 0.5 * tip, tip - 2.0 * tip] {
                let f = check_fit(&p, offset, DEFAULT_FIT_TOLERANCE);
                eprintln!(
                    "{law:<18} {:<4} offset {:>+.3e} m (r_min {r:.3e} m): {:>3} primitives, certified {:.3e} m",
                    if p.rise() > 0.0 { "rise" } else { "fall" },
                    offset,
                    f.segments.len(),
                    f.deviation
                );
                assert!(
                    f.segments.len() >= 4,
                    "{law}: {} primitives",
                    f.segments.len()
                );
            }
        }
    }
}

#[test]
fn biarc_deviation_is_tight_and_arc_count_grows_as_the_cube_root() {
    // Biarcs interpolating end points and tangents have approximation order 3: the error of a
    // part of length ℓ is O(ℓ³), so the count grows as tol^(−1/3), about 10× per 1000× in
    // tolerance (the halving of parts makes it coarser than that, within a factor 2).
    for law in SMOOTH {
        let p = paper_pieces(law)[1];
        let mut counts = Vec::new();
        for tol in [1e-5, 1e-6, 1e-7, 1e-8] {
            let f = check_fit(&p, 0.0, tol);
            eprintln!(
                "{law:<18} fall, tol {tol:.0e} m: {:>4} primitives, certified {:.3e} m, sampled {:.3e} m",
                f.segments.len(),
                f.deviation,
                f.sampled_deviation
            );
            // the certificate is not loose: a sample reaches a good part of it
            assert!(f.sampled_deviation >= 0.1 * f.deviation, "{law}: {f:?}");
            counts.push(f.segments.len());
        }
        assert!(counts.windows(2).all(|w| w[1] >= w[0]), "{law}: {counts:?}");
        let growth = counts[3] as f64 / counts[0] as f64;
        assert!((4.0..=25.0).contains(&growth), "{law}: {counts:?}");
    }
}

#[test]
fn biarc_fit_refuses_bad_input() {
    let p = Smooth::new(0.0, 0.0, 0.01, 0.01, MotionLaw::Cycloidal).unwrap();
    for tol in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            fit_arc_spline(&p, 0.0, tol),
            Err(SmoothError::InvalidInput { .. })
        ));
    }
    let r = p.min_radius(1e-9).upper;
    for off in [1.5 * r, -1.5 * r] {
        assert!(matches!(
            fit_arc_spline(&p, off, 1e-6),
            Err(SmoothError::Undercut { .. })
        ));
    }
    // a piece built from its fields is checked too
    let backwards = Smooth {
        s0: 0.01,
        s1: 0.0,
        ..p
    };
    assert!(matches!(
        fit_arc_spline(&backwards, 0.0, 1e-6),
        Err(SmoothError::InvalidInput { .. })
    ));
    // a line law or a flat piece is its own exact fit
    let l = Smooth::new(0.0, 0.0, 0.01, 0.01, MotionLaw::Line).unwrap();
    let f = fit_arc_spline(&l, 0.001, 1e-6).unwrap();
    assert_eq!(
        f.segments,
        vec![Segment::Line(
            Line::new(0.0, 0.0, 0.01, 0.01).offset_down(0.001)
        )]
    );
    assert_eq!(f.deviation, 0.0);
    let flat = Smooth::new(0.0, 0.002, 0.01, 0.002, MotionLaw::Poly345).unwrap();
    let f = fit_arc_spline(&flat, 0.001, 1e-6).unwrap();
    assert_eq!(
        f.segments,
        vec![Segment::Line(Line::new(0.0, 0.001, 0.01, 0.001))]
    );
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
    segs.extend(
        fit_arc_spline(&rise, 0.0, DEFAULT_FIT_TOLERANCE)
            .unwrap()
            .segments,
    );
    segs.push(Segment::Line(Line::new(s2, 0.01, s3, 0.01)));
    segs.extend(
        fit_arc_spline(&fall, 0.0, DEFAULT_FIT_TOLERANCE)
            .unwrap()
            .segments,
    );
    let law = CamLaw::new(r_p, segs).unwrap();
    assert!(law.corners().is_empty(), "{:?}", law.corners());
    // the exact figures of the pieces agree with the fitted law's
    let d = law.duty();
    let exact_adv = fall.slope_split().falling / l;
    assert!(
        (d.advance - exact_adv).abs() < 1e-12,
        "{} vs {exact_adv}",
        d.advance
    );
    let mean = (0.0 * s1 + rise.area() + 0.01 * (s3 - s2) + fall.area()) / l;
    assert!((law.mean_lift() - mean).abs() < DEFAULT_FIT_TOLERANCE);
}
