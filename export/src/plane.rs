//! Geometry in a developed plane: exact distances to segments, and the developed plane of
//! another radius (the pitch plane scaled along `s`).
//!
//! A face cam has the same `h(θ)` at every radius `r`, so its developed plane at `r`,
//! `x = r θ`, is the pitch plane `s = r_p θ` scaled along `s` by `k = r / r_p`: lines stay
//! lines and a circular arc of radius `R` becomes an elliptical arc of semi-axes `k R` (along
//! x) and `R` (along h).

use std::f64::consts::TAU;

use camdesign::smooth::SmoothSpan;
use camdesign::{Arc, Bend, CamLaw, LiftCurve, Segment};

/// Circle angle of the point of `a` at abscissa `s`, rad: in `(0, π)` on a crest, in
/// `(−π, 0)` in a valley.
pub(crate) fn arc_angle(a: &Arc, s: f64) -> f64 {
    (a.h(s) - a.ch).atan2(s - a.cs)
}

/// The arc's angular span `(lo, hi)`, rad, with `lo < hi`, counter-clockwise from `lo` to `hi`.
pub(crate) fn arc_span(a: &Arc) -> (f64, f64) {
    let (p0, p1) = (arc_angle(a, a.s0), arc_angle(a, a.s1));
    match a.bend {
        // crest: s grows as the angle falls
        Bend::Convex => (p1, p0),
        Bend::Concave => (p0, p1),
    }
}

/// Exact distance from `(x, y)` to a segment of the pitch plane.
pub(crate) fn distance_to_segment(g: &Segment, x: f64, y: f64) -> f64 {
    match g {
        Segment::Line(l) => {
            let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
            let t = (((x - l.s0) * ds + (y - l.h0) * dh) / (ds * ds + dh * dh)).clamp(0.0, 1.0);
            (x - l.s0 - t * ds).hypot(y - l.h0 - t * dh)
        }
        // minimised numerically over the clip (to ~1e-13 of its length)
        Segment::Smooth(p) => distance_to_smooth(p, 1.0, x, y),
        Segment::Arc(a) => {
            let (lo, hi) = arc_span(a);
            let psi = (y - a.ch).atan2(x - a.cs);
            if psi >= lo && psi <= hi {
                ((x - a.cs).hypot(y - a.ch) - a.radius).abs()
            } else {
                let (h0, h1) = (a.h(a.s0), a.h(a.s1));
                (x - a.s0).hypot(y - h0).min((x - a.s1).hypot(y - h1))
            }
        }
    }
}

/// Distance from `(x, y)` to the curve of a law in the developed plane of radius `k r_p`
/// (`k = 1`: the pitch plane, exact on lines and arcs; otherwise lines are exact and the
/// elliptical arcs are minimised numerically to ~1e-12 of their size; smooth segments are
/// minimised numerically at every `k`), over the periodic copies of the law.
///
/// O(log n + m) for a law of n segments, m of which lie within the answer of `x` along the
/// abscissa: a binary search finds the segment above `x`, and the walk outwards in both
/// directions (across the seam onto the periodic copies) stops at the first segment whose span
/// along x is already farther than the nearest distance found, since the spans are sorted.
pub(crate) fn distance_to_law(law: &CamLaw, k: f64, x: f64, y: f64) -> f64 {
    let segs = law.segments();
    let n = segs.len() as i64;
    let period = k * law.period();
    let turns = (x / period).floor();
    let xr = x - turns * period;
    let i0 = segs
        .partition_point(|g| k * g.end() <= xr)
        .min(segs.len() - 1) as i64;
    let mut best = f64::INFINITY;
    // returns false once the segment's span along x is farther than `best`
    let mut visit = |idx: i64| -> bool {
        let copy = idx.div_euclid(n);
        let g = &segs[idx.rem_euclid(n) as usize];
        let wrap = (turns + copy as f64) * period;
        let (x0, x1) = (k * g.start() + wrap, k * g.end() + wrap);
        let gap = if x < x0 {
            x0 - x
        } else if x > x1 {
            x - x1
        } else {
            0.0
        };
        if gap >= best {
            return false;
        }
        let d = if k == 1.0 {
            distance_to_segment(&g.shifted(wrap), x, y)
        } else {
            match g {
                Segment::Line(l) => {
                    let scaled = camdesign::Line::new(k * l.s0 + wrap, l.h0, k * l.s1 + wrap, l.h1);
                    distance_to_segment(&Segment::Line(scaled), x, y)
                }
                Segment::Arc(a) => distance_to_ellipse_arc(a, k, x - wrap, y),
                Segment::Smooth(p) => distance_to_smooth(&p.shifted(wrap / k), k, x, y),
            }
        };
        best = best.min(d);
        true
    };
    for j in 0..=n {
        if !visit(i0 + j) {
            break;
        }
    }
    for j in 1..=n {
        if !visit(i0 - j) {
            break;
        }
    }
    best
}

/// The point of a smooth segment at the pitch abscissa `sigma`, scaled along x by `k`.
fn scaled_point(p: &SmoothSpan, k: f64, sigma: f64) -> (f64, f64) {
    let (x, y) = p.piece.offset_point(sigma, p.offset);
    (k * x, y)
}

/// Distance from `(x, y)` to a smooth segment scaled along its abscissa by `k`, by sampling
/// its pitch parameter σ over the clip and refining the best bracket with a golden-section
/// search (to about 1e-13 of the clip), as for the elliptical arcs: numerical, not a bound.
pub(crate) fn distance_to_smooth(p: &SmoothSpan, k: f64, x: f64, y: f64) -> f64 {
    let (lo, hi) = (p.sigma(p.s0), p.sigma(p.s1));
    let d2 = |sigma: f64| {
        let (px, py) = scaled_point(p, k, sigma);
        (px - x).powi(2) + (py - y).powi(2)
    };
    min_distance(lo, hi, 32, d2)
}

/// Distance from `(x, y)` to the arc `a` scaled along `s` by `k`, by sampling its circle angle
/// and refining the best bracket with a golden-section search.
fn distance_to_ellipse_arc(a: &Arc, k: f64, x: f64, y: f64) -> f64 {
    let (lo, hi) = arc_span(a);
    let d2 = |phi: f64| {
        let px = k * (a.cs + a.radius * phi.cos());
        let py = a.ch + a.radius * phi.sin();
        (px - x).powi(2) + (py - y).powi(2)
    };
    min_distance(lo, hi, 24, d2)
}

/// `sqrt(min d2)` over `[lo, hi]`: the best of `n + 1` equally spaced samples, its bracket
/// refined by a golden-section search to about 1e-13 of the span (numerical, not a bound).
pub(crate) fn min_distance(lo: f64, hi: f64, n: usize, d2: impl Fn(f64) -> f64) -> f64 {
    let at = |j: usize| lo + (hi - lo) * j as f64 / n as f64;
    let (mut jbest, mut vbest) = (0, d2(lo));
    for j in 1..=n {
        let v = d2(at(j));
        if v < vbest {
            (jbest, vbest) = (j, v);
        }
    }
    let (mut a0, mut b0) = (at(jbest.saturating_sub(1)), at((jbest + 1).min(n)));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b0 - g * (b0 - a0), a0 + g * (b0 - a0));
    let (mut fc, mut fd) = (d2(c), d2(d));
    while b0 - a0 > 1e-13 * (1.0 + (hi - lo).abs()) {
        if fc < fd {
            b0 = d;
            (d, fd) = (c, fc);
            c = b0 - g * (b0 - a0);
            fc = d2(c);
        } else {
            a0 = c;
            (c, fc) = (d, fd);
            d = a0 + g * (b0 - a0);
            fd = d2(d);
        }
    }
    vbest.min(fc).min(fd).sqrt()
}

/// The segments of `surface` that overlap the band `[a, b]` (rad), with the overlap in `s`.
pub(crate) fn overlapping(
    surface: &CamLaw,
    a: f64,
    b: f64,
) -> impl Iterator<Item = (&Segment, f64, f64)> {
    let rp = surface.pitch_radius();
    let (sa, sb) = (a * rp, b * rp);
    let (first, _) = surface.locate(a);
    surface.segments()[first..]
        .iter()
        .take_while(move |g| g.start() < sb)
        .map(move |g| (g, sa.max(g.start()), sb.min(g.end())))
}

/// Largest vertical gap between `h(θ)` and its chord over `[a, b]`, m: on every segment at
/// the ends of its overlap, and on an arc also where it runs parallel to the chord (exact);
/// on a smooth segment an upper bound, the larger end gap plus `M w²/8` (`w` the overlap,
/// `M` the proven bound of `|h''|`, [`crate::smooth::second_derivative_bound`]: the gap less
/// its linear interpolation between the ends has that remainder).
pub(crate) fn chord_gap(surface: &CamLaw, a: f64, b: f64) -> f64 {
    let rp = surface.pitch_radius();
    let (sa, sb) = (a * rp, b * rp);
    let (ha, hb) = (surface.h(a), surface.h(b.min(TAU - 1e-15)));
    let m = (hb - ha) / (sb - sa);
    let gap = |g: &Segment, s: f64| (g.h(s) - (ha + m * (s - sa))).abs();
    overlapping(surface, a, b)
        .map(|(g, s0, s1)| {
            let mut e = gap(g, s0).max(gap(g, s1));
            if let Segment::Smooth(p) = g {
                let w = s1 - s0;
                e += crate::smooth::second_derivative_bound(p) * w * w / 8.0;
            }
            if let Segment::Arc(arc) = g {
                // h' = m where s − s_c = −sign · m R / √(1 + m²)
                let s = arc.cs - arc.bend.sign() * m * arc.radius / m.hypot(1.0);
                if s > s0 && s < s1 {
                    e = e.max(gap(g, s));
                }
            }
            e
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn distance_to_arc_and_line_closed_form() {
        let a = Arc::new(0.0, 0.0, 1.0, -0.5, 0.5, Bend::Convex);
        let g = Segment::Arc(a);
        assert_relative_eq!(distance_to_segment(&g, 0.0, 2.0), 1.0, epsilon = 1e-15);
        assert_relative_eq!(distance_to_segment(&g, 0.0, 0.25), 0.75, epsilon = 1e-15);
        // beyond the span: distance to the nearer end
        let end: (f64, f64) = (0.5, 0.75f64.sqrt());
        assert_relative_eq!(
            distance_to_segment(&g, 3.0, 0.0),
            (3.0 - end.0).hypot(end.1),
            epsilon = 1e-15
        );
        let v = Arc::new(0.0, 0.0, 1.0, -0.5, 0.5, Bend::Concave);
        assert_relative_eq!(
            distance_to_segment(&Segment::Arc(v), 0.0, -3.0),
            2.0,
            epsilon = 1e-15
        );
        let (lo, hi) = arc_span(&v);
        assert!(lo < hi && hi < 0.0);
        let l = Segment::Line(camdesign::Line::new(0.0, 0.0, 1.0, 1.0));
        assert_relative_eq!(
            distance_to_segment(&l, 1.0, 0.0),
            0.5f64.sqrt(),
            epsilon = 1e-15
        );
        assert_relative_eq!(distance_to_segment(&l, 2.0, 1.0), 1.0, epsilon = 1e-15);
    }

    /// The walk from the located segment against every segment of three periods.
    #[test]
    fn distance_to_law_matches_brute_force() {
        let law = camdesign::oscar(0.010, &camdesign::OscarParams::paper(2, 0.0002)).unwrap();
        let p = law.period();
        for k in [1.0, 0.9, 1.1] {
            for i in 0..400 {
                let x = -0.3 * p + 1.6 * p * (i as f64 / 400.0) * k;
                let y = 0.012 * ((i * 7919) % 400) as f64 / 400.0 - 0.001;
                let mut brute = f64::INFINITY;
                for wrap in [-2.0 * p, -p, 0.0, p, 2.0 * p] {
                    for g in law.segments() {
                        let d = match g {
                            Segment::Line(l) => distance_to_segment(
                                &Segment::Line(camdesign::Line::new(
                                    k * l.s0 + k * wrap,
                                    l.h0,
                                    k * l.s1 + k * wrap,
                                    l.h1,
                                )),
                                x,
                                y,
                            ),
                            Segment::Arc(a) => distance_to_ellipse_arc(a, k, x - k * wrap, y),
                            other => panic!("the fixture has lines and arcs only: {other:?}"),
                        };
                        brute = brute.min(d);
                    }
                }
                let got = distance_to_law(&law, k, x, y);
                assert!(
                    (got - brute).abs() < 1e-12,
                    "k {k}, ({x}, {y}): {got} vs {brute}"
                );
            }
        }
    }

    #[test]
    fn distance_to_scaled_arc_matches_circle_at_unit_scale() {
        let a = Arc::new(0.3, 0.1, 0.2, 0.2, 0.45, Bend::Convex);
        for &(x, y) in &[(0.3, 0.5), (0.25, 0.2), (0.5, 0.4), (0.0, 0.0)] {
            assert_relative_eq!(
                distance_to_ellipse_arc(&a, 1.0, x, y),
                distance_to_segment(&Segment::Arc(a), x, y),
                epsilon = 1e-12
            );
        }
        // scaled by 2 along s, the apex (0.6, 0.3) is 0.2 below (0.6, 0.5)
        assert_relative_eq!(
            distance_to_ellipse_arc(&a, 2.0, 0.6, 0.5),
            0.2,
            epsilon = 1e-12
        );
    }
}
