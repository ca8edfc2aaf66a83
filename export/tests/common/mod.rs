//! Shared by the smooth-law tests: fixtures with smooth motion-law pieces, and an exact-law
//! distance that knows nothing of the arc-spline fitter (dense sampling of the pieces' closed
//! forms and a golden-section refinement of the best bracket).

#![allow(dead_code)]

use std::f64::consts::TAU;

use camdesign::smooth::{MotionLaw, Smooth, SmoothSpan};
use camdesign::{Arc, Bend, CamLaw, LiftCurve, Line, Segment};

/// Pitch radius of the fixtures, m.
pub const RP: f64 = 0.01;
/// Stroke of the fixtures, m.
pub const STROKE: f64 = 0.004;

/// Dwell, a `rise` piece over 50 % of the turn, dwell, a `fall` piece over 30 %, dwell; at
/// r_p = 10 mm and a 4 mm stroke.
pub fn dwell_rise_dwell_fall(rise: MotionLaw, fall: MotionLaw) -> CamLaw {
    let l = TAU * RP;
    let (a, b, c, d) = (0.05 * l, 0.55 * l, 0.60 * l, 0.90 * l);
    CamLaw::new(
        RP,
        vec![
            Segment::Line(Line::new(0.0, 0.0, a, 0.0)),
            Segment::Smooth(SmoothSpan::new(
                Smooth::new(a, 0.0, b, STROKE, rise).unwrap(),
            )),
            Segment::Line(Line::new(b, STROKE, c, STROKE)),
            Segment::Smooth(SmoothSpan::new(
                Smooth::new(c, STROKE, d, 0.0, fall).unwrap(),
            )),
            Segment::Line(Line::new(d, 0.0, l, 0.0)),
        ],
    )
    .unwrap()
}

/// The same law with its fall piece across θ = 0: a rise over 40 %, a dwell, and a fall from
/// 80 % of the turn to 10 % past the seam (two clips of one piece), then a dwell.
pub fn fall_across_the_seam(rise: MotionLaw, fall: MotionLaw) -> CamLaw {
    let l = TAU * RP;
    let rise_piece = Smooth::new(0.2 * l, 0.0, 0.6 * l, STROKE, rise).unwrap();
    let fall_piece = Smooth::new(0.8 * l, STROKE, 1.1 * l, 0.0, fall).unwrap();
    let head = SmoothSpan {
        s0: 0.8 * l,
        s1: l,
        ..SmoothSpan::new(fall_piece)
    };
    let tail = SmoothSpan {
        s0: 0.0,
        s1: 0.1 * l,
        ..SmoothSpan::new(fall_piece.shifted(-l))
    };
    CamLaw::new(
        RP,
        vec![
            Segment::Smooth(tail),
            Segment::Line(Line::new(0.1 * l, 0.0, 0.2 * l, 0.0)),
            Segment::Smooth(SmoothSpan::new(rise_piece)),
            Segment::Line(Line::new(0.6 * l, STROKE, 0.8 * l, STROKE)),
            Segment::Smooth(head),
        ],
    )
    .unwrap()
}

fn to_line(l: &Line, k: f64, x: f64, y: f64) -> f64 {
    let (x0, x1) = (k * l.s0, k * l.s1);
    let (dx, dy) = (x1 - x0, l.h1 - l.h0);
    let t = (((x - x0) * dx + (y - l.h0) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (x - x0 - t * dx).hypot(y - l.h0 - t * dy)
}

fn to_arc(a: &Arc, x: f64, y: f64) -> f64 {
    let (dx, dy) = (x - a.cs, y - a.ch);
    let r = dx.hypot(dy);
    let (qx, qy) = (a.cs + a.radius * dx / r, dy / r);
    let on_half = match a.bend {
        Bend::Convex => qy >= 0.0,
        Bend::Concave => qy <= 0.0,
    };
    if on_half && qx >= a.s0 && qx <= a.s1 {
        (r - a.radius).abs()
    } else {
        (x - a.s0)
            .hypot(y - a.h(a.s0))
            .min((x - a.s1).hypot(y - a.h(a.s1)))
    }
}

/// Samples of the exact smooth segment scaled by `k` along x: `n + 1` points at uniform pitch
/// abscissae σ over the clip, from the piece's closed form offset point.
pub fn smooth_points(p: &SmoothSpan, k: f64, n: usize) -> Vec<(f64, f64, f64)> {
    let (lo, hi) = (p.sigma(p.s0), p.sigma(p.s1));
    (0..=n)
        .map(|i| {
            let s = lo + (hi - lo) * i as f64 / n as f64;
            let (x, y) = p.piece.offset_point(s, p.offset);
            (s, k * x, y)
        })
        .collect()
}

/// Distance from `(x, y)` to the exact smooth segment scaled by `k`: the nearest of 400
/// samples, refined by golden section on its two neighbouring intervals (the squared distance
/// is unimodal there for the points measured, within far less than a radius of curvature of
/// the curve).
fn to_smooth(p: &SmoothSpan, k: f64, x: f64, y: f64) -> f64 {
    let pts = smooth_points(p, k, 400);
    let d2 = |s: f64| {
        let (px, py) = p.piece.offset_point(s, p.offset);
        (k * px - x).powi(2) + (py - y).powi(2)
    };
    let (mut best, mut i) = (f64::INFINITY, 0);
    for (j, &(_, px, py)) in pts.iter().enumerate() {
        let d = (px - x).powi(2) + (py - y).powi(2);
        if d < best {
            (best, i) = (d, j);
        }
    }
    let (mut a, mut b) = (
        pts[i.saturating_sub(1)].0,
        pts[(i + 1).min(pts.len() - 1)].0,
    );
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (d2(c), d2(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            (d, fd) = (c, fc);
            c = b - g * (b - a);
            fc = d2(c);
        } else {
            a = c;
            (c, fc) = (d, fd);
            d = a + g * (b - a);
            fd = d2(d);
        }
    }
    best.min(fc).min(fd).sqrt()
}

/// Distance from `(x, y)` to one exact segment scaled by `k` (arcs only at `k = 1`).
pub fn distance_to_segment(g: &Segment, k: f64, x: f64, y: f64) -> f64 {
    match g {
        Segment::Line(l) => to_line(l, k, x, y),
        Segment::Arc(a) => {
            assert_eq!(k, 1.0, "the fixtures' arcs are measured at r_p only");
            to_arc(a, x, y)
        }
        Segment::Smooth(s) => to_smooth(s, k, x, y),
    }
}

/// Distance from `(x, y)` to the exact law in the developed plane of `k r_p` (arcs only at
/// `k = 1`), over the copies one period either side.
pub fn distance_to_exact(law: &CamLaw, k: f64, x: f64, y: f64) -> f64 {
    let p = law.period();
    let mut best = f64::INFINITY;
    for w in [-p, 0.0, p] {
        for g in law.segments() {
            let g = g.shifted(w);
            let gap = if x < k * g.start() {
                k * g.start() - x
            } else if x > k * g.end() {
                x - k * g.end()
            } else {
                0.0
            };
            if gap >= best {
                continue;
            }
            best = best.min(distance_to_segment(&g, k, x, y));
        }
    }
    best
}

/// Points of the exact law (scaled by `k`) at which to measure the other way: every line's
/// ends and 64 points between, 4000 samples of each smooth segment.
pub fn exact_points(law: &CamLaw, k: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for g in law.segments() {
        match g {
            Segment::Smooth(p) => out.extend(smooth_points(p, k, 4000).iter().map(|q| (q.1, q.2))),
            g => {
                for j in 0..=64 {
                    let s = g.start() + g.length() * j as f64 / 64.0;
                    out.push((k * s, g.h(s)));
                }
            }
        }
    }
    out
}
