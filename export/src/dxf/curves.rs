//! The developed curves as DXF entities: exact LINEs and ARCs at the pitch radius, LINEs and
//! ARCs fitted within [`ARC_FIT_TOLERANCE`] to the elliptical arcs of other radii.
//!
//! # From the law's segments to entities
//!
//! 1. Pieces of one line or one circle that the law's re-wraps split (at θ = 0, or where an
//!    offset carried the pitch curve's seam into the surface) are drawn as one entity; one
//!    across θ = 0 runs from the last segment's start to past `x = 2π r`.
//! 2. In the developed plane of `r = k r_p` a line stays a line and an arc of radius `R`
//!    becomes an elliptical arc of semi-axes `k R` (x) and `R` (y). FreeCAD's default DXF
//!    importer draws an ELLIPSE whole, whatever its start and end parameters, so the ellipse
//!    is written as ARCs: each through three points of the ellipse (its ends and the middle of
//!    its parameter span), halved until its error bound is at most the tolerance.
//!    The bound: with `P(φ) = (k (c_s + R cos φ), c_h + R sin φ)` and the fitted circle
//!    `(C, ρ)`, `f(φ) = |P − C|² − ρ²` is a trigonometric polynomial,
//!    `α + β cos φ + γ sin φ + δ cos 2φ`, so `|f''| ≤ |β| + |γ| + 4|δ|`; sampled at
//!    [`FIT_SAMPLES`] + 1 points `h` apart, `max |f| ≤ max_samples |f| + |f''|max h² / 8`
//!    (the error of linear interpolation), and the distance of the ellipse from the circle is
//!    `|d| ≤ max |f| / ρ` (from `f = d (d + 2ρ)`, `d ≥ −ρ`).
//! 3. An entity shorter than [`MIN_ENTITY_LENGTH`] (a vanishing dwell of an optimised law) is
//!    left out; a neighbouring LINE is stretched over it, so the chain stays closed (when both
//!    neighbours are arcs, a gap of less than that length is left).

use camdesign::{Arc, Bend, CamLaw, LiftCurve, Line, Segment};

use crate::plane::arc_span;

/// Largest distance of a fitted ARC from the exact elliptical arc, m (0.1 µm).
pub const ARC_FIT_TOLERANCE: f64 = 1e-7;

/// Shortest entity written, m (1e-4 mm).
pub const MIN_ENTITY_LENGTH: f64 = 1e-7;

/// Samples per fitted piece in the error bound.
pub const FIT_SAMPLES: usize = 16;

/// Most halvings of one elliptical arc.
const MAX_DEPTH: u32 = 30;

/// One drawn entity of a developed curve, m: a line, or a circular arc counter-clockwise
/// from `start` to `end` (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Drawn {
    /// From `p0` to `p1`.
    Line { p0: [f64; 2], p1: [f64; 2] },
    /// Centre, radius, start and end angle (counter-clockwise), and which end comes first
    /// along the curve (`reversed`: the curve runs from `end` to `start`).
    Arc {
        centre: [f64; 2],
        radius: f64,
        start: f64,
        end: f64,
        reversed: bool,
    },
}

impl Drawn {
    /// First and last point along the curve (growing x).
    pub(crate) fn ends(&self) -> ([f64; 2], [f64; 2]) {
        match *self {
            Drawn::Line { p0, p1 } => (p0, p1),
            Drawn::Arc {
                centre,
                radius,
                start,
                end,
                reversed,
            } => {
                let at = |t: f64| [centre[0] + radius * t.cos(), centre[1] + radius * t.sin()];
                if reversed {
                    (at(end), at(start))
                } else {
                    (at(start), at(end))
                }
            }
        }
    }

    /// Length, m.
    pub(crate) fn length(&self) -> f64 {
        match *self {
            Drawn::Line { p0, p1 } => (p1[0] - p0[0]).hypot(p1[1] - p0[1]),
            Drawn::Arc {
                radius, start, end, ..
            } => radius * (end - start),
        }
    }
}

/// `b` following `a` (with `b` shifted by `shift` along s) as one segment, when they are
/// pieces of one line or one circle that meet.
fn join(a: &Segment, b: &Segment, shift: f64) -> Option<Segment> {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-12;
    match (a, b) {
        (Segment::Line(a), Segment::Line(b))
            if close(a.s1, b.s0 + shift) && close(a.h1, b.h0) && close(a.slope(), b.slope()) =>
        {
            Some(Segment::Line(Line::new(a.s0, a.h0, b.s1 + shift, b.h1)))
        }
        (Segment::Arc(a), Segment::Arc(b))
            if a.bend == b.bend
                && close(a.s1, b.s0 + shift)
                && close(a.radius, b.radius)
                && close(a.cs, b.cs + shift)
                && close(a.ch, b.ch) =>
        {
            Some(Segment::Arc(Arc::new(
                a.cs,
                a.ch,
                a.radius,
                a.s0,
                b.s1 + shift,
                a.bend,
            )))
        }
        _ => None,
    }
}

/// The segments to draw: the law's, with the pieces of one line or one arc joined again —
/// where the law's re-wraps split them, at θ = 0 or where an offset carried a split of the
/// pitch curve's seam; a piece across θ = 0 runs past the end of the period.
pub(crate) fn seam_joined(law: &CamLaw) -> Vec<Segment> {
    let mut segs: Vec<Segment> = Vec::with_capacity(law.segments().len());
    for g in law.segments() {
        match segs.last().and_then(|last| join(last, g, 0.0)) {
            Some(j) => *segs.last_mut().expect("a last segment") = j,
            None => segs.push(*g),
        }
    }
    let p = law.period();
    while segs.len() >= 2 {
        let Some(j) = join(&segs[segs.len() - 1], &segs[0], p) else {
            break;
        };
        let n = segs.len();
        segs[n - 1] = j;
        segs.remove(0);
    }
    segs
}

/// The exact ARC of a circular arc of the pitch plane (m, rad).
fn exact_arc(a: &Arc) -> Drawn {
    let (lo, hi) = arc_span(a);
    let turn = if a.bend == Bend::Concave {
        std::f64::consts::TAU
    } else {
        0.0
    };
    Drawn::Arc {
        centre: [a.cs, a.ch],
        radius: a.radius,
        start: lo + turn,
        end: hi + turn,
        // a crest runs from its right end (the start angle) to its left: reversed
        reversed: a.bend == Bend::Convex,
    }
}

/// The point of the arc `a` at circle angle `phi`, scaled along x by `k`.
fn ellipse_point(a: &Arc, k: f64, phi: f64) -> [f64; 2] {
    [
        k * (a.cs + a.radius * phi.cos()),
        a.ch + a.radius * phi.sin(),
    ]
}

/// The circle through three points, or `None` when they are (nearly) collinear.
fn circumcircle(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> Option<([f64; 2], f64)> {
    let (bx, by) = (q[0] - p[0], q[1] - p[1]);
    let (cx, cy) = (r[0] - p[0], r[1] - p[1]);
    let d = 2.0 * (bx * cy - by * cx);
    if !(d.abs() > 1e-300) {
        return None;
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    let centre = [p[0] + ux, p[1] + uy];
    let radius = ux.hypot(uy);
    radius.is_finite().then_some((centre, radius))
}

/// Proven bound on the distance between the elliptical arc `a` (scaled by `k`) over
/// `[φ0, φ1]` and the circle `(c, ρ)` (see the [module docs](self)).
pub(crate) fn fit_bound(a: &Arc, k: f64, phi0: f64, phi1: f64, c: [f64; 2], rho: f64) -> f64 {
    let (ea, eb) = (k * a.radius, a.radius);
    let (ex, ey) = (k * a.cs - c[0], a.ch - c[1]);
    let f = |phi: f64| {
        let p = ellipse_point(a, k, phi);
        (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) - rho * rho
    };
    // f = α + 2 a e_x cos φ + 2 b e_y sin φ + (a² − b²)/2 cos 2φ
    let f2 = 2.0 * ea * ex.abs() + 2.0 * eb * ey.abs() + 2.0 * (ea * ea - eb * eb).abs();
    let h = (phi1 - phi0) / FIT_SAMPLES as f64;
    let sampled = (0..=FIT_SAMPLES)
        .map(|j| f(phi0 + h * j as f64).abs())
        .fold(0.0, f64::max);
    let fmax = sampled + f2 * h * h / 8.0;
    let d = fmax / rho;
    if d <= 0.5 * rho { d } else { f64::INFINITY }
}

/// ARCs within `tol` of the arc `a` scaled along x by `k`, in order along the curve.
pub(crate) fn fitted_arcs(a: &Arc, k: f64, tol: f64) -> Vec<Drawn> {
    let (lo, hi) = arc_span(a);
    let mut out = Vec::new();
    // (φ0, φ1, depth), in order of s: a crest runs from hi down to lo
    let mut stack = vec![(lo, hi, 0u32)];
    let mut pieces: Vec<(f64, f64)> = Vec::new();
    while let Some((p0, p1, depth)) = stack.pop() {
        let pm = 0.5 * (p0 + p1);
        let fit = circumcircle(
            ellipse_point(a, k, p0),
            ellipse_point(a, k, pm),
            ellipse_point(a, k, p1),
        );
        let good = fit.is_some_and(|(c, r)| fit_bound(a, k, p0, p1, c, r) <= tol);
        if good || depth >= MAX_DEPTH {
            pieces.push((p0, p1));
        } else {
            // lo-side half popped first
            stack.push((pm, p1, depth + 1));
            stack.push((p0, pm, depth + 1));
        }
    }
    for (p0, p1) in pieces {
        let (s, m, e) = (
            ellipse_point(a, k, p0),
            ellipse_point(a, k, 0.5 * (p0 + p1)),
            ellipse_point(a, k, p1),
        );
        let Some((c, r)) = circumcircle(s, m, e) else {
            out.push(Drawn::Line { p0: s, p1: e });
            continue;
        };
        // the ellipse runs counter-clockwise with φ; so does the fitted circle through its
        // points (the same side of the chord)
        let ang = |p: [f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
        let start = ang(s);
        let mut end = ang(e);
        while end <= start {
            end += std::f64::consts::TAU;
        }
        out.push(Drawn::Arc {
            centre: c,
            radius: r,
            start,
            end,
            reversed: a.bend == Bend::Convex,
        });
    }
    if a.bend == Bend::Convex {
        out.reverse();
    }
    out
}

/// The entities of `law` in the developed plane of `k r_p`, in order along the curve, with
/// the seam joined and vanishing pieces left out (see the [module docs](self)).
pub(crate) fn developed_entities(law: &CamLaw, k: f64) -> Vec<Drawn> {
    let mut all: Vec<Drawn> = Vec::new();
    for g in seam_joined(law) {
        match g {
            Segment::Line(l) => all.push(Drawn::Line {
                p0: [k * l.s0, l.h0],
                p1: [k * l.s1, l.h1],
            }),
            // `drawing` draws the arc-spline fit (`drawn_laws`): never here
            Segment::Smooth(p) => all.push(Drawn::Line {
                p0: [k * p.s0, p.h(p.s0)],
                p1: [k * p.s1, p.h(p.s1)],
            }),
            Segment::Arc(a) if k == 1.0 => all.push(exact_arc(&a)),
            Segment::Arc(a) => all.extend(fitted_arcs(&a, k, ARC_FIT_TOLERANCE)),
        }
    }
    drop_vanishing(all)
}

/// Leaves out entities shorter than [`MIN_ENTITY_LENGTH`], stretching a neighbouring line
/// over each.
fn drop_vanishing(all: Vec<Drawn>) -> Vec<Drawn> {
    let mut out: Vec<Drawn> = Vec::with_capacity(all.len());
    let mut pending_start: Option<[f64; 2]> = None;
    for e in all {
        let e = match (pending_start.take(), e) {
            (Some(p), Drawn::Line { p1, .. }) => Drawn::Line { p0: p, p1 },
            (_, e) => e,
        };
        if e.length() >= MIN_ENTITY_LENGTH {
            out.push(e);
            continue;
        }
        let (s, t) = e.ends();
        match out.last_mut() {
            Some(Drawn::Line { p1, .. }) => *p1 = t,
            _ => pending_start = Some(s),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use camdesign::{LiftCurve, OscarParams, oscar};

    #[test]
    fn fitted_arcs_keep_to_the_ellipse_and_meet_end_to_end() {
        for (radius, k, bend) in [
            (0.004, 0.8, Bend::Convex),
            (0.004, 1.25, Bend::Concave),
            (0.0002, 0.9, Bend::Convex),
            (0.05, 1.1, Bend::Concave),
        ] {
            let a = Arc::new(
                0.02,
                0.003,
                radius,
                0.02 - 0.7 * radius,
                0.02 + 0.6 * radius,
                bend,
            );
            let arcs = fitted_arcs(&a, k, ARC_FIT_TOLERANCE);
            // ends: the ellipse's, in order of growing x, chained
            let first = arcs[0].ends().0;
            let last = arcs[arcs.len() - 1].ends().1;
            assert!((first[0] - k * a.s0).abs() < 1e-15 && (first[1] - a.h(a.s0)).abs() < 1e-15);
            assert!((last[0] - k * a.s1).abs() < 1e-15 && (last[1] - a.h(a.s1)).abs() < 1e-15);
            for w in arcs.windows(2) {
                let (p, q) = (w[0].ends().1, w[1].ends().0);
                assert!((p[0] - q[0]).hypot(p[1] - q[1]) < 1e-15);
            }
            // every point of every fitted arc within the tolerance of the ellipse (dense)
            for d in &arcs {
                let Drawn::Arc {
                    centre,
                    radius: r,
                    start,
                    end,
                    ..
                } = *d
                else {
                    panic!("an arc")
                };
                for j in 0..=200 {
                    let t = start + (end - start) * j as f64 / 200.0;
                    let (x, y) = (centre[0] + r * t.cos(), centre[1] + r * t.sin());
                    // distance to the ellipse: minimise over its circle angle, a grid and
                    // then a golden-section search around the best grid point
                    let (lo, hi) = arc_span(&a);
                    let dist = |phi: f64| {
                        let p = ellipse_point(&a, k, phi);
                        (p[0] - x).hypot(p[1] - y)
                    };
                    let m = 2000;
                    let step = (hi - lo) / m as f64;
                    let i = (0..=m)
                        .min_by(|&i, &j| {
                            dist(lo + step * i as f64).total_cmp(&dist(lo + step * j as f64))
                        })
                        .unwrap();
                    let (mut u, mut v) =
                        (lo + step * (i as f64 - 1.0), lo + step * (i as f64 + 1.0));
                    let g = 0.5 * (5f64.sqrt() - 1.0);
                    for _ in 0..100 {
                        let (c, e) = (v - g * (v - u), u + g * (v - u));
                        if dist(c) < dist(e) {
                            v = e;
                        } else {
                            u = c;
                        }
                    }
                    let best = dist((0.5 * (u + v)).clamp(lo, hi))
                        .min(dist(lo))
                        .min(dist(hi));
                    assert!(
                        best <= ARC_FIT_TOLERANCE + 1e-10,
                        "R {radius} k {k}: {best:e}"
                    );
                }
            }
            assert!(arcs.len() < 200, "{} arcs", arcs.len());
        }
    }

    #[test]
    fn seam_split_arc_is_one_entity() {
        // a tip radius puts a crest blend across θ = 0 in the surface
        let law = oscar(0.010, &OscarParams::paper(1, 0.0003)).unwrap();
        let surface = law.surface(0.0002).unwrap();
        let (first, last) = (surface.segments()[0], *surface.segments().last().unwrap());
        let split = matches!((first, last), (Segment::Arc(_), Segment::Arc(_)));
        let joined = seam_joined(&surface);
        if split {
            assert!(joined.len() < surface.segments().len());
            assert!(joined.last().unwrap().end() > surface.period());
        }
        // no two neighbours left that are one curve
        for w in joined.windows(2) {
            assert!(join(&w[0], &w[1], 0.0).is_none());
        }
        assert!(join(&joined[joined.len() - 1], &joined[0], surface.period()).is_none());
        assert!(
            split,
            "the test law has a crest across θ = 0: {:?}",
            surface.segments()
        );
    }

    #[test]
    fn vanishing_pieces_are_left_out_and_lines_close_the_gap() {
        let l = |x0: f64, x1: f64| Drawn::Line {
            p0: [x0, 0.0],
            p1: [x1, 0.0],
        };
        let out = drop_vanishing(vec![l(0.0, 1.0), l(1.0, 1.0 + 1e-9), l(1.0 + 1e-9, 2.0)]);
        assert_eq!(out, vec![l(0.0, 1.0 + 1e-9), l(1.0 + 1e-9, 2.0)]);
        let out = drop_vanishing(vec![l(0.0, 1e-9), l(1e-9, 2.0)]);
        assert_eq!(out, vec![l(0.0, 2.0)]);
    }
}
