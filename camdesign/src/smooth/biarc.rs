//! Arc splines: tangent-continuous biarcs fitted to a [`Smooth`] piece or to its offset, with
//! a certified deviation.

use crate::arc::{Arc, Bend};
use crate::curve::LiftCurve;
use crate::line::Line;
use crate::segment::Segment;

use super::error::SmoothError;
use super::piece::{RadiusBound, Smooth};

/// Default fit tolerance, m (0.0005 mm, the issue's `[export] fit_tolerance_mm`).
pub const DEFAULT_FIT_TOLERANCE: f64 = 0.0005e-3;

/// Largest number of primitives (arcs and lines) a fit may produce before it gives up.
pub const MAX_FIT_PIECES: usize = 200_000;

/// A primitive whose tangent turns by less than this (rad) over its chord is written as a
/// [`Line`]: its ends then differ from the exact tangent by at most half of it, well inside
/// [`crate::TANGENT_TOLERANCE`], and no arc of huge radius (whose centre form loses digits)
/// is produced.
const LINE_TURN: f64 = 5e-10;

/// Forced joints ([`fit_arc_spline_with_breaks`]) this close (m) to another joint are merged
/// into it: the law's clips snap onto a joint within [`crate::smooth::SLIVER`] anyway.
pub const BREAK_MERGE: f64 = 1e-12;

/// Grid cells per primitive beyond which the primitive is split instead of certified.
const MAX_CELLS: usize = 4096;

/// The result of [`fit_arc_spline`].
#[derive(Debug, Clone, PartialEq)]
pub struct ArcFit {
    /// Lines and arcs in order of `s`, joined C0 and C1 up to rounding: they replace the piece
    /// (or its offset) in a [`crate::CamLaw`].
    pub segments: Vec<Segment>,
    /// Certified upper bound of the deviation, m: the largest vertical distance
    /// `|g(x) − Y(x)|` between the spline `g` and the exact curve `Y`, both graphs over the
    /// same abscissa, which bounds their Hausdorff (normal) distance from above.
    pub deviation: f64,
    /// Largest `|g − Y|` at the certification grid points, m (sampled: a lower bound of the
    /// vertical deviation, to show how tight `deviation` is).
    pub sampled_deviation: f64,
    /// The piece's certified smallest pitch radius (infinite for a line).
    pub radius: RadiusBound,
}

#[derive(Debug, Clone, Copy)]
struct Point {
    x: f64,
    y: f64,
}

/// Fits tangent-continuous biarcs to the piece offset by the signed distance `offset` (m,
/// towards the cam positive, see [`Smooth::offset_point`]: `0` for the pitch curve, `ρ` for
/// the cam surface of a tip of radius `ρ`, `ρ − d` for the centre path of a tool of radius
/// `d` cutting that surface) within `tolerance` (m, e.g. [`DEFAULT_FIT_TOLERANCE`]).
///
/// Method: the parameter span (pitch abscissa `σ`) is split at `u = ½` and then halved until
/// every part passes. On a part `[σa, σb]` the exact end points and unit tangents of the
/// curve give the equal-tangent-length biarc (control points `Q0 = P0 + d T0`,
/// `Q1 = P1 − d T1`, `|Q1 − Q0| = 2d`, joint `J = (Q0 + Q1)/2`), so consecutive parts share
/// points and tangents exactly. Certificate: on each primitive's abscissa span the error
/// `e(x) = g(x) − Y(x)` has `e' = g' − h'(σ(x))` and `|e''| ≤ M = sup|g''| + sup|Y''|`, with
/// `sup|g''| = R²/q³` at the span end farthest from the centre (`q = √(R² − u²)`) and
/// `sup|Y''| = c_a |Δh|/Δs² / (1 − |δ|/r_min)` (`Y'' = h''/(1 + δκ)`, `r_min` the certified
/// lower radius). On a grid of step `w` with `M w²/8 ≤ tolerance/4`,
/// `|e| ≤ max(|e_k| + |e'_k| w/2, |e_{k+1}| + |e'_{k+1}| w/2) + M w²/8` on each cell (Taylor
/// from the nearer node); the part passes when that bound is within `tolerance`. The figure
/// holds up to `f64` rounding (about 1e-15 m here). Dense sampling alone is not used as
/// evidence: the samples only feed this bound.
///
/// A [`crate::smooth::MotionLaw::Line`] piece returns its exact (offset) line.
pub fn fit_arc_spline(piece: &Smooth, offset: f64, tolerance: f64) -> Result<ArcFit, SmoothError> {
    fit_arc_spline_with_breaks(piece, offset, tolerance, &[])
}

/// [`fit_arc_spline`] with joints forced at the pitch abscissae `breaks` (m, inside the
/// piece): the spline passes through the exact curve's point there with its exact tangent,
/// so a clip of the piece cut at a break ends on the exact curve. That is where a fillet
/// meets the piece at a slope corner (the piece is clipped at the tangent point `σ`): the
/// fillet arc ends exactly on the curve, and so does the fitted clip. Breaks within
/// [`BREAK_MERGE`] of the piece's ends, of its midpoint (always a joint) or of each other are
/// merged into those. Without breaks this is [`fit_arc_spline`].
pub fn fit_arc_spline_with_breaks(
    piece: &Smooth,
    offset: f64,
    tolerance: f64,
    breaks: &[f64],
) -> Result<ArcFit, SmoothError> {
    let rho = offset;
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(SmoothError::InvalidInput {
            name: "fit tolerance",
            value: tolerance,
            rule: "must be a finite length above 0",
        });
    }
    let radius = piece.check_offset(rho)?;
    if !piece.law.has_flat_ends() || piece.peak_d2h() == 0.0 {
        let line = Line::new(piece.s0, piece.h0, piece.s1, piece.h1);
        let line = if rho != 0.0 {
            line.offset_down(rho)
        } else {
            line
        };
        return Ok(ArcFit {
            segments: vec![Segment::Line(line)],
            deviation: 0.0,
            sampled_deviation: 0.0,
            radius,
        });
    }
    let ypp = if rho != 0.0 {
        piece.peak_d2h() / (1.0 - rho.abs() / radius.lower)
    } else {
        piece.peak_d2h()
    };
    let fitter = Fitter {
        piece,
        rho,
        tol: tolerance,
        ypp,
    };
    let mid = 0.5 * (piece.s0 + piece.s1);
    let mut out = ArcFit {
        segments: Vec::new(),
        deviation: 0.0,
        sampled_deviation: 0.0,
        radius,
    };
    // Depth-first, left part first, so the output is in order of s.
    let mut joints = vec![piece.s0, mid, piece.s1];
    for &b in breaks {
        if b.is_finite() && joints.iter().all(|&j| (j - b).abs() > BREAK_MERGE) {
            joints.push(b);
        }
    }
    joints.retain(|&j| j >= piece.s0 && j <= piece.s1);
    joints.sort_by(f64::total_cmp);
    let mut stack: Vec<(f64, f64)> = joints.windows(2).rev().map(|w| (w[0], w[1])).collect();
    let fail = || SmoothError::FitFailed {
        law: piece.law.name(),
        s0: piece.s0,
        s1: piece.s1,
        tolerance,
        pieces: MAX_FIT_PIECES,
    };
    while let Some((a, b)) = stack.pop() {
        if out.segments.len() + stack.len() > MAX_FIT_PIECES || b - a <= 1e-15 * (1.0 + b.abs()) {
            return Err(fail());
        }
        match fitter.part(a, b) {
            Some((segs, dev, sampled)) => {
                out.segments.extend(segs);
                out.deviation = out.deviation.max(dev);
                out.sampled_deviation = out.sampled_deviation.max(sampled);
            }
            None => {
                let m = 0.5 * (a + b);
                stack.push((m, b));
                stack.push((a, m));
            }
        }
    }
    Ok(out)
}

struct Fitter<'a> {
    piece: &'a Smooth,
    rho: f64,
    tol: f64,
    ypp: f64,
}

impl Fitter<'_> {
    fn point(&self, s: f64) -> (Point, Point) {
        let (x, y) = self.piece.offset_point(s, self.rho);
        let d1 = self.piece.dh(s);
        let n = 1.0 / (1.0 + d1 * d1).sqrt();
        (Point { x, y }, Point { x: n, y: d1 * n })
    }

    /// The biarc of `[a, b]` if it is certified within the tolerance: its primitives, the
    /// certified and the sampled deviation.
    fn part(&self, a: f64, b: f64) -> Option<(Vec<Segment>, f64, f64)> {
        let (p0, t0) = self.point(a);
        let (p1, t1) = self.point(b);
        let v = Point {
            x: p1.x - p0.x,
            y: p1.y - p0.y,
        };
        let t = Point {
            x: t0.x + t1.x,
            y: t0.y + t1.y,
        };
        let vv = v.x * v.x + v.y * v.y;
        let vt = v.x * t.x + v.y * t.y;
        let qa = 2.0 * (t0.x * t1.x + t0.y * t1.y - 1.0);
        // The positive root of `qa d² − 2 vt d + vv = 0` (`|Q1 − Q0| = 2d`), in the form
        // without cancellation; `qa = 2 (T0·T1 − 1) ≤ 0`.
        let d = vv / (vt + (vt * vt - qa * vv).max(0.0).sqrt());
        if !(d.is_finite() && d > 0.0) {
            return None;
        }
        let q0 = Point {
            x: p0.x + d * t0.x,
            y: p0.y + d * t0.y,
        };
        let q1 = Point {
            x: p1.x - d * t1.x,
            y: p1.y - d * t1.y,
        };
        let j = Point {
            x: 0.5 * (q0.x + q1.x),
            y: 0.5 * (q0.y + q1.y),
        };
        let len = (q1.x - q0.x).hypot(q1.y - q0.y);
        let tj = Point {
            x: (q1.x - q0.x) / len,
            y: (q1.y - q0.y) / len,
        };
        if !(p0.x < j.x && j.x < p1.x && tj.x > 0.0) {
            return None;
        }
        let first = primitive(p0, t0, j)?;
        let second = primitive(j, tj, p1)?;
        let mut dev = 0.0f64;
        let mut sampled = 0.0f64;
        for g in [&first, &second] {
            let (dv, sp) = self.certify(g)?;
            dev = dev.max(dv);
            sampled = sampled.max(sp);
        }
        if dev <= self.tol {
            Some((vec![first, second], dev, sampled))
        } else {
            None
        }
    }

    /// Certified and sampled vertical deviation of one primitive from the exact curve.
    fn certify(&self, g: &Segment) -> Option<(f64, f64)> {
        let (xa, xb) = (g.start(), g.end());
        let gpp = match g {
            Segment::Arc(a) => {
                let u = (xa - a.cs).abs().max((xb - a.cs).abs());
                let q2 = (a.radius - u) * (a.radius + u);
                if !(q2 > 0.0) {
                    return None;
                }
                a.radius * a.radius / (q2 * q2.sqrt())
            }
            _ => 0.0,
        };
        let m = gpp + self.ypp;
        let span = xb - xa;
        let cells = (span * (m / (2.0 * self.tol)).sqrt()).ceil().max(2.0);
        if !(cells <= MAX_CELLS as f64) {
            return None;
        }
        let n = cells as usize;
        let w = span / n as f64;
        let err = |x: f64| {
            let (_, y, dy) = self.piece.offset_graph(x, self.rho);
            (g.h(x) - y, g.dh(x) - dy)
        };
        let mut prev = err(xa);
        let mut sampled = prev.0.abs();
        let mut bound = 0.0f64;
        for k in 1..=n {
            let x = if k == n { xb } else { xa + k as f64 * w };
            let cur = err(x);
            sampled = sampled.max(cur.0.abs());
            let cell = (prev.0.abs() + prev.1.abs() * 0.5 * w)
                .max(cur.0.abs() + cur.1.abs() * 0.5 * w)
                + m * w * w / 8.0;
            bound = bound.max(cell);
            prev = cur;
        }
        Some((bound, sampled))
    }
}

/// The circle (or line) from `p` with unit tangent `t` through `e`, as a camdesign segment
/// over `[p.x, e.x]`: signed curvature `k = 2 N·(e − p)/|e − p|²`, `N` the left normal.
fn primitive(p: Point, t: Point, e: Point) -> Option<Segment> {
    let (dx, dy) = (e.x - p.x, e.y - p.y);
    let c2 = dx * dx + dy * dy;
    let k = 2.0 * (-t.y * dx + t.x * dy) / c2;
    if !k.is_finite() {
        return None;
    }
    if k.abs() * c2.sqrt() <= LINE_TURN {
        return Some(Segment::Line(Line::new(p.x, p.y, e.x, e.y)));
    }
    let r = 1.0 / k.abs();
    let (cs, ch) = (p.x - t.y / k, p.y + t.x / k);
    let bend = if k > 0.0 { Bend::Concave } else { Bend::Convex };
    let arc = Arc::new(cs, ch, r, p.x, e.x, bend);
    if !arc.is_function_of_s() {
        return None;
    }
    Some(Segment::Arc(arc))
}
