//! Geometry of a law: slope (reversal) angles at a radius, radii of curvature, and the cam
//! surface as the exact offset of the pitch curve by the follower tip radius.

use crate::arc::{Arc, Bend};
use crate::curve::LiftCurve;
use crate::error::{LawError, reduce_deg};
use crate::law::{CamLaw, Corner, GEOMETRY_TOLERANCE};
use crate::line::Line;
use crate::segment::Segment;
use crate::smooth::{RADIUS_REL_TOLERANCE, SmoothError, SmoothSpan};

/// Smallest radii of curvature of a law in the developed plane.
///
/// A sharp corner counts as radius 0 of its kind (a crest corner is convex, a valley corner
/// concave). `None` where the law has neither an arc, a smooth piece nor a corner of that
/// kind. Arcs give their radius exactly; a smooth piece gives the proven lower bound of its
/// smallest radius ([`crate::Smooth::min_radius`] at [`RADIUS_REL_TOLERANCE`], within a
/// relative 1e-9 of the true minimum), moved by its offset (`r − δ` on its crests, `r + δ` in
/// its valleys), for each half of the piece the segment covers (a rise's first half is a
/// valley and its second a crest, a fall's the reverse).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadiusSummary {
    /// Smallest valley (concave, `h'' > 0`) radius, m.
    pub min_concave: Option<f64>,
    /// Smallest crest (convex, `h'' < 0`) radius, m.
    pub min_convex: Option<f64>,
    /// Number of sharp valley corners.
    pub sharp_concave: usize,
    /// Number of sharp crest corners.
    pub sharp_convex: usize,
}

/// A length in metres, written in mm for a message.
fn mm(metres: f64) -> String {
    LawError::format_mm(metres)
}

fn min_opt(a: Option<f64>, b: f64) -> Option<f64> {
    Some(a.map_or(b, |a| a.min(b)))
}

impl CamLaw {
    /// Slope (reversal, pressure) angle `β = atan((dh/dθ) / r)` at cam angle θ and contact
    /// radius `radius` (m), rad. Positive while the slider retracts.
    pub fn slope_angle(&self, theta: f64, radius: f64) -> f64 {
        (self.dh_dtheta(theta) / radius).atan()
    }

    /// Steepest slope angle of the rise (retraction) at `radius`, rad (0 if the law never rises).
    pub fn max_rise_angle(&self, radius: f64) -> f64 {
        let m = self
            .segments()
            .iter()
            .map(|g| g.max_rise_slope())
            .fold(0.0, f64::max);
        (self.pitch_radius() * m / radius).atan()
    }

    /// Steepest slope angle of the fall (advance) at `radius`, rad, as a positive angle.
    pub fn max_fall_angle(&self, radius: f64) -> f64 {
        let m = self
            .segments()
            .iter()
            .map(|g| g.max_fall_slope())
            .fold(0.0, f64::max);
        (self.pitch_radius() * m / radius).atan()
    }

    /// Smallest crest and valley radii, counting sharp corners as 0.
    pub fn radii(&self) -> RadiusSummary {
        let mut r = RadiusSummary {
            min_concave: None,
            min_convex: None,
            sharp_concave: 0,
            sharp_convex: 0,
        };
        for g in self.segments() {
            match g {
                Segment::Arc(a) => match a.bend {
                    Bend::Convex => r.min_convex = min_opt(r.min_convex, a.radius),
                    Bend::Concave => r.min_concave = min_opt(r.min_concave, a.radius),
                },
                Segment::Smooth(p) => {
                    let (crest, valley) = smooth_radii(p);
                    if let Some(c) = crest {
                        r.min_convex = min_opt(r.min_convex, c);
                    }
                    if let Some(v) = valley {
                        r.min_concave = min_opt(r.min_concave, v);
                    }
                }
                Segment::Line(_) => {}
            }
        }
        for c in self.corners() {
            if c.is_convex() {
                r.sharp_convex += 1;
                r.min_convex = Some(0.0);
            } else {
                r.sharp_concave += 1;
                r.min_concave = Some(0.0);
            }
        }
        r
    }

    /// The cam surface touched by a round follower tip of radius `tip_radius` (m) whose centre
    /// follows this law (the pitch curve): the exact offset of every segment by `tip_radius`
    /// towards the cam, in the developed plane of the pitch radius. Lines stay lines; a crest
    /// arc of radius `R` becomes `R − ρ`, a valley `R + ρ`; at a sharp valley the offset lines
    /// are trimmed at their intersection. A crest sharper than the tip (a sharp crest corner,
    /// or a crest arc with `R < ρ`) cannot be followed: [`LawError::Undercut`] with its angle.
    /// A crest with `R = ρ` becomes a sharp edge of the surface. A smooth piece becomes its
    /// exact parallel curve ([`SmoothSpan`] with the offset), refused where the tip does not
    /// fit its certified smallest crest radius ([`crate::Smooth::check_offset`]); at a sharp
    /// valley between a smooth piece and a line the smooth side is continued along its
    /// horizontal end tangent to the trimmed point (see `join_smooth_corner`).
    pub fn surface(&self, tip_radius: f64) -> Result<CamLaw, LawError> {
        if !(tip_radius.is_finite() && tip_radius >= 0.0) {
            return Err(LawError::InvalidInput {
                name: "tip radius",
                value: tip_radius,
                rule: "must be a finite radius ≥ 0".into(),
            });
        }
        if tip_radius == 0.0 {
            return Ok(self.clone());
        }
        let deg = |s: f64| reduce_deg(self.theta_of(s).to_degrees());
        let rho = tip_radius;
        for c in self.corners() {
            if c.is_convex() {
                return Err(LawError::Undercut {
                    theta_deg: deg(c.s),
                    reason: format!(
                        "a tip of radius {} mm cannot follow a sharp crest of the law; fillet it with a radius of at least {} mm",
                        mm(rho),
                        mm(rho)
                    ),
                });
            }
        }
        let mut off: Vec<Option<Segment>> = Vec::with_capacity(self.segments().len());
        for g in self.segments() {
            off.push(match g {
                Segment::Line(l) => Some(Segment::Line(l.offset_down(rho))),
                Segment::Smooth(p) => Some(Segment::Smooth(offset_smooth(p, rho, &deg)?)),
                Segment::Arc(a) => {
                    if a.bend == Bend::Convex && a.radius < rho - GEOMETRY_TOLERANCE {
                        return Err(LawError::Undercut {
                            theta_deg: deg(0.5 * (a.s0 + a.s1)),
                            reason: format!(
                                "crest radius {} mm is smaller than the tip radius {} mm",
                                mm(a.radius),
                                mm(rho)
                            ),
                        });
                    }
                    a.offset_down(rho, GEOMETRY_TOLERANCE).map(Segment::Arc)
                }
            });
        }
        let n = off.len();
        let period = self.period();
        // Trim the offset lines at every sharp valley (every sharp corner left: crests were
        // refused above) where they meet, at distance ρ below both flanks.
        let mut extra: Vec<Option<Segment>> = vec![None; n];
        for c in self.corners() {
            let j = c.joint;
            let i = (j + n - 1) % n;
            let wrap = if j == 0 { period } else { 0.0 };
            let ch = self.segments()[j].h_start();
            if let (Some(Segment::Line(a)), Some(Segment::Line(b))) = (off[i], off[j]) {
                let p = offset_corner((c.s, ch), a.down_normal(), b.down_normal(), rho);
                trim_at(&mut off, i, j, a, b, p, wrap);
            } else {
                join_smooth_corner(&mut off, &mut extra, i, j, c, ch, rho, wrap, &deg)?;
            }
        }
        let mut segs: Vec<Segment> = Vec::with_capacity(n + 2);
        for (x, g) in extra.into_iter().zip(off) {
            segs.extend(x);
            segs.extend(g);
        }
        if segs.is_empty() {
            return Err(LawError::Undercut {
                theta_deg: 0.0,
                reason: "nothing of the law survives the offset".into(),
            });
        }
        for g in &segs {
            if !(g.length() > 1e-13) {
                return Err(LawError::Undercut {
                    theta_deg: deg(g.start()),
                    reason: format!(
                        "the tip of radius {} mm does not fit in the valley here",
                        mm(rho)
                    ),
                });
            }
        }
        // Re-wrap the chain onto [0, 2π r_p).
        wrap_onto_period(&mut segs, period);
        snap_ends(&mut segs, period);
        CamLaw::new(self.pitch_radius(), segs).map_err(|e| LawError::Undercut {
            theta_deg: 0.0,
            reason: format!(
                "the surface offset by the tip radius {} mm is not a valid law: {e}",
                mm(rho)
            ),
        })
    }

    /// Checks that a tool (cutter or EDM wire plus spark gap) of radius `tool_radius` (m) can
    /// cut this law as a surface: every valley arc at least `tool_radius`, every smooth
    /// piece's certified smallest valley radius above it, no sharp valley corner when
    /// `tool_radius > 0`.
    pub fn check_tool(&self, tool_radius: f64) -> Result<(), LawError> {
        if tool_radius <= 0.0 {
            return Ok(());
        }
        for g in self.segments() {
            if let Segment::Smooth(p) = g
                && let (_, Some(valley)) = smooth_radii(p)
                && valley <= tool_radius
            {
                return Err(LawError::Undercut {
                    theta_deg: reduce_deg(self.theta_of(0.5 * (p.s0 + p.s1)).to_degrees()),
                    reason: format!(
                        "the smallest valley radius of the {} piece is {} mm (a proven lower bound), not above the tool radius {} mm",
                        p.piece.law.name(),
                        mm(valley),
                        mm(tool_radius)
                    ),
                });
            }
            if let Segment::Arc(a) = g
                && a.bend == Bend::Concave
                && a.radius < tool_radius - GEOMETRY_TOLERANCE
            {
                return Err(LawError::Undercut {
                    theta_deg: reduce_deg(self.theta_of(0.5 * (a.s0 + a.s1)).to_degrees()),
                    reason: format!(
                        "valley radius {} mm is smaller than the tool radius {} mm",
                        mm(a.radius),
                        mm(tool_radius)
                    ),
                });
            }
        }
        if let Some(c) = self.corners().iter().find(|c| !c.is_convex()) {
            return Err(LawError::Undercut {
                theta_deg: reduce_deg(self.theta_of(c.s).to_degrees()),
                reason: format!(
                    "a tool of radius {} mm cannot cut a sharp valley",
                    mm(tool_radius)
                ),
            });
        }
        Ok(())
    }

    /// The path of the centre of a round tool of radius `d` (m) that cuts this law as a cam
    /// surface: the exact offset of every segment by `d` UP, away from the material (the cam
    /// lies below the curve), normal to the curve in the developed plane of the pitch radius.
    /// For an EDM wire `d` is the wire radius plus the spark gap.
    ///
    /// Lines stay lines (moved by `d` along their upward normal); a crest (convex) arc of
    /// radius `R` becomes `R + d`, a valley (concave) arc `R − d`, same centre. At a sharp crest
    /// corner the tool centre rolls around the corner on an arc of radius `d` centred at it
    /// (inserted); at a sharp valley corner the two offset lines are trimmed at their
    /// intersection, so the tool leaves its own radius as a fillet there. A valley arc with
    /// `R = d` shrinks to a point: the path has a sharp valley there. A valley arc with `R < d`
    /// cannot be cut: [`LawError::Undercut`] with its angle. A smooth piece becomes its exact
    /// parallel curve, refused where the tool does not fit its certified smallest valley
    /// radius; at a sharp corner between a smooth piece and a line the tool rolls around a
    /// crest, and at a valley the offset line and the offset curve are trimmed at their
    /// crossing (bisection where their difference is monotone). The chain is re-wrapped onto
    /// `[0, 2π r_p)` as [`CamLaw::surface`] does.
    ///
    /// The offset is local (segment by segment, with its neighbours): it does not look for the
    /// tool reaching across to a distant part of the law (a slot narrower than the tool);
    /// callers that cut a surface check clearance on the result.
    pub fn offset_up(&self, d: f64) -> Result<CamLaw, LawError> {
        if !(d.is_finite() && d >= 0.0) {
            return Err(LawError::InvalidInput {
                name: "tool radius",
                value: d,
                rule: "must be a finite radius ≥ 0".into(),
            });
        }
        if d == 0.0 {
            return Ok(self.clone());
        }
        let deg = |s: f64| reduce_deg(self.theta_of(s).to_degrees());
        let n = self.segments().len();
        let period = self.period();
        let mut off: Vec<Option<Segment>> = Vec::with_capacity(n);
        for g in self.segments() {
            off.push(match g {
                // `offset_down` is linear in its distance: a negative one moves up.
                Segment::Line(l) => Some(Segment::Line(l.offset_down(-d))),
                Segment::Smooth(p) => Some(Segment::Smooth(offset_smooth(p, -d, &deg)?)),
                Segment::Arc(a) => {
                    if a.bend == Bend::Concave && a.radius < d - GEOMETRY_TOLERANCE {
                        return Err(LawError::Undercut {
                            theta_deg: deg(0.5 * (a.s0 + a.s1)),
                            reason: format!(
                                "the tool of radius {} mm does not fit the valley of radius {} mm; use a tool of radius at most {} mm or blend the valley with a radius of at least {} mm",
                                mm(d),
                                mm(a.radius),
                                mm(a.radius),
                                mm(d)
                            ),
                        });
                    }
                    a.offset_down(-d, GEOMETRY_TOLERANCE).map(Segment::Arc)
                }
            });
        }
        // Sharp corners: roll around a crest, trim at a valley.
        let mut rolls: Vec<Option<Segment>> = vec![None; n];
        for c in self.corners() {
            let j = c.joint;
            let i = (j + n - 1) % n;
            let wrap = if j == 0 { period } else { 0.0 };
            let (cs, ch) = (c.s, self.segments()[j].h_start());
            let (Some(Segment::Line(a)), Some(Segment::Line(b))) = (off[i], off[j]) else {
                join_smooth_corner(&mut off, &mut rolls, i, j, c, ch, -d, wrap, &deg)?;
                continue;
            };
            if c.is_convex() {
                let (s0, s1) = (a.s1 - wrap, b.s0);
                if s1 - s0 > 1e-12 {
                    rolls[j] = Some(Segment::Arc(Arc::new(cs, ch, d, s0, s1, Bend::Convex)));
                } else {
                    // a kink of ~1e-9 rad: the offset lines meet within 1e-12 m
                    off[j] = Some(Segment::Line(Line::new(s0, a.h1, b.s1, b.h1)));
                }
            } else {
                let p = offset_corner((cs, ch), up_normal(&a), up_normal(&b), d);
                trim_at(&mut off, i, j, a, b, p, wrap);
            }
        }
        let mut segs: Vec<Segment> = Vec::with_capacity(n + rolls.len());
        for (roll, g) in rolls.into_iter().zip(off) {
            segs.extend(roll);
            segs.extend(g);
        }
        for g in &segs {
            if !(g.length() > 1e-13) {
                return Err(LawError::Undercut {
                    theta_deg: deg(g.start()),
                    reason: format!(
                        "the tool of radius {} mm does not fit in the valley here: the offsets of its flanks cross beyond their ends",
                        mm(d)
                    ),
                });
            }
        }
        wrap_onto_period(&mut segs, period);
        snap_ends(&mut segs, period);
        CamLaw::new(self.pitch_radius(), segs).map_err(|e| LawError::Undercut {
            theta_deg: 0.0,
            reason: format!(
                "the path of a tool of radius {} mm is not a valid law: {e}",
                mm(d)
            ),
        })
    }
}

/// The unit normal towards the cam (`h` decreasing) of a direction of slope `m`.
fn down_normal_of_slope(m: f64) -> (f64, f64) {
    let w = m.hypot(1.0);
    (m / w, -1.0 / w)
}

/// Joins the offsets (by `delta`, towards the cam positive) of the two sides of the sharp
/// corner `c` when one side is a smooth piece (the other is then a line: two flat ends make
/// no corner). `i`, `j` index the segments before and after the corner; `wrap` is the period
/// when the corner is the chain's seam (the segment before it lies a period on); `ch` is the
/// corner's lift; a segment to insert between them goes to `extra[j]`, in the frame of `j`.
///
/// - A crest offset up (a tool path): the tool centre rolls around the corner on an arc of
///   radius `|δ|` centred at it, from the end of one offset to the start of the other.
/// - A valley offset down (a tip surface): the offsets leave a gap; the smooth side is
///   continued along its (horizontal) end tangent to where it meets the offset line, the point
///   at distance `δ` from both tangents at the corner ([`offset_corner`]); the line is trimmed
///   there.
/// - A valley offset up: the offsets overlap; they are trimmed at their crossing, found by
///   bisection on the offset abscissa where `D(x) = L(x) − Y(x)` (the offset line minus the
///   offset curve) is monotone — `D′ = m_L − h′(σ)` keeps one sign from the corner up to where
///   `h′` reaches the line's slope (solved on the monotone half of `f′`) or over the whole
///   piece. No sign change there: the tool does not fit, [`LawError::Undercut`].
#[allow(clippy::too_many_arguments)]
fn join_smooth_corner(
    off: &mut [Option<Segment>],
    extra: &mut [Option<Segment>],
    i: usize,
    j: usize,
    c: &Corner,
    ch: f64,
    delta: f64,
    wrap: f64,
    deg: &dyn Fn(f64) -> f64,
) -> Result<(), LawError> {
    let (Some(prev), Some(cur)) = (off[i], off[j]) else {
        return Ok(());
    };
    let prev = prev.shifted(-wrap); // both in the frame of `cur`
    let undercut = |reason: String| LawError::Undercut {
        theta_deg: deg(c.s),
        reason,
    };
    if c.is_convex() {
        if delta > 0.0 {
            return Err(undercut(format!(
                "a tip of radius {} mm cannot follow a sharp crest of the law",
                mm(delta)
            )));
        }
        let (s0, s1) = (prev.end(), cur.start());
        if s1 - s0 > 1e-12 {
            extra[j] = Some(Segment::Arc(Arc::new(
                c.s,
                ch,
                -delta,
                s0,
                s1,
                Bend::Convex,
            )));
        }
        return Ok(());
    }
    if delta > 0.0 {
        // valley, tip: continue the smooth side along its end tangent to the trimmed point
        let p = offset_corner(
            (c.s, ch),
            down_normal_of_slope(c.slope_in),
            down_normal_of_slope(c.slope_out),
            delta,
        );
        match (prev, cur) {
            (Segment::Smooth(a), Segment::Line(b)) => {
                let end = (a.s1, a.h(a.s1));
                if p.0 - end.0 > 1e-13 {
                    extra[j] = Some(Segment::Line(Line::new(end.0, end.1, p.0, p.1)));
                }
                off[j] = Some(Segment::Line(Line::new(p.0, p.1, b.s1, b.h1)));
            }
            (Segment::Line(a), Segment::Smooth(b)) => {
                let start = (b.s0, b.h(b.s0));
                if start.0 - p.0 > 1e-13 {
                    extra[j] = Some(Segment::Line(Line::new(p.0, p.1, start.0, start.1)));
                }
                off[i] = Some(Segment::Line(Line::new(a.s0 + wrap, a.h0, p.0 + wrap, p.1)));
            }
            _ => {}
        }
        return Ok(());
    }
    // valley, tool: trim at the crossing of the offset line and the offset curve
    let (line, span, smooth_first) = match (prev, cur) {
        (Segment::Smooth(a), Segment::Line(b)) => (b, a, true),
        (Segment::Line(a), Segment::Smooth(b)) => (a, b, false),
        _ => return Ok(()),
    };
    let q = &span.piece;
    let len = q.s1 - q.s0;
    let m = line.slope();
    // the far end of the monotone region, on the pitch abscissa
    let far = {
        let whole = if smooth_first { q.s0 } else { q.s1 };
        if (q.rise() > 0.0) != (m > 0.0) || m.abs() >= q.steepest_slope() {
            whole
        } else {
            // |h'| = |Δh| f'(u)/Δs = |m| on the half next to the corner
            let target = m.abs() * len / q.rise().abs();
            let (mut lo, mut hi) = if smooth_first { (0.5, 1.0) } else { (0.0, 0.5) };
            for _ in 0..200 {
                let u = 0.5 * (lo + hi);
                if u <= lo || u >= hi {
                    break;
                }
                // f' falls on [½, 1] and rises on [0, ½]
                if (q.law.eval(u).f1 > target) == smooth_first {
                    lo = u;
                } else {
                    hi = u;
                }
            }
            q.s0 + 0.5 * (lo + hi) * len
        }
    };
    let x_far = q.offset_point(far, span.offset).0;
    let (x_near, x_far) = if smooth_first {
        (span.s1, x_far.max(span.s0))
    } else {
        (span.s0, x_far.min(span.s1))
    };
    let d = |x: f64| line.h(x) - span.h(x);
    let (d_near, d_far) = (d(x_near), d(x_far));
    if (d_near >= 0.0) == (d_far >= 0.0) {
        return Err(undercut(format!(
            "the tool of radius {} mm does not fit the valley between the {} piece and the line here",
            mm(-delta),
            q.law
        )));
    }
    let (mut a, mut b) = (x_far, x_near);
    for _ in 0..200 {
        let x = 0.5 * (a + b);
        if x == a || x == b {
            break;
        }
        if (d(x) >= 0.0) == (d_far >= 0.0) {
            a = x;
        } else {
            b = x;
        }
    }
    let x = 0.5 * (a + b);
    let y = span.h(x);
    if smooth_first {
        off[i] = Some(Segment::Smooth(SmoothSpan { s1: x, ..span }.shifted(wrap)));
        off[j] = Some(Segment::Line(Line::new(x, y, line.s1, line.h1)));
    } else {
        off[i] = Some(Segment::Line(Line::new(
            line.s0 + wrap,
            line.h0,
            x + wrap,
            y,
        )));
        off[j] = Some(Segment::Smooth(SmoothSpan { s0: x, ..span }));
    }
    Ok(())
}

/// The smallest crest and valley radii of a smooth segment (proven lower bounds, offset
/// included), `None` for a side the segment does not cover or for a straight piece.
fn smooth_radii(p: &SmoothSpan) -> (Option<f64>, Option<f64>) {
    let r = p.piece.min_radius(RADIUS_REL_TOLERANCE).lower;
    if !r.is_finite() {
        return (None, None);
    }
    let mid = 0.5 * (p.piece.s0 + p.piece.s1);
    let (a, b) = (p.sigma(p.s0), p.sigma(p.s1));
    let (first, second) = (a < mid, b > mid);
    let (crest_side, valley_side) = if p.piece.rise() > 0.0 {
        (second, first)
    } else {
        (first, second)
    };
    (
        crest_side.then_some((r - p.offset).max(0.0)),
        valley_side.then_some((r + p.offset).max(0.0)),
    )
}

/// The segment offset by `delta` more (towards the cam positive), checked regular.
fn offset_smooth(
    p: &SmoothSpan,
    delta: f64,
    deg: &dyn Fn(f64) -> f64,
) -> Result<SmoothSpan, LawError> {
    let o = p.offset_by(delta);
    o.validate().map_err(|e| {
        let s = match e {
            SmoothError::Undercut { s, .. } => s,
            _ => 0.5 * (p.s0 + p.s1),
        };
        LawError::Undercut {
            theta_deg: deg(s),
            reason: e.to_string(),
        }
    })?;
    Ok(o)
}

/// Unit normal of a line pointing away from the cam (`h` increasing).
fn up_normal(l: &Line) -> (f64, f64) {
    let (ns, nh) = l.down_normal();
    (-ns, -nh)
}

/// Rotates a contiguous chain that covers one period starting anywhere in `(−period, period)`
/// onto `[0, period)`: the part before 0 moves to the end, the part past the period to the
/// front, splitting the segment that straddles the seam.
fn wrap_onto_period(segs: &mut Vec<Segment>, period: f64) {
    let first = match segs.first() {
        Some(g) => g.start(),
        None => return,
    };
    if first.abs() <= 1e-12 {
        return; // `snap_ends` sets it to 0
    }
    if first > 0.0 {
        let k = segs
            .iter()
            .position(|g| g.end() > period)
            .unwrap_or(segs.len() - 1);
        let g = segs[k];
        let mut head = Vec::new();
        let mut tail_from = k + 1;
        if g.start() < period {
            let (x, y) = g.split_at(period);
            segs[k] = x;
            head.push(y.shifted(-period));
        } else {
            tail_from = k;
        }
        head.extend(segs.drain(tail_from..).map(|g| g.shifted(-period)));
        head.append(segs);
        *segs = head;
    } else if first < 0.0 {
        let k = segs.iter().position(|g| g.end() > 0.0).unwrap_or(0);
        let mut tail: Vec<Segment> = segs.drain(..k).map(|g| g.shifted(period)).collect();
        let g = segs[0];
        if g.start() < 0.0 {
            let (x, y) = g.split_at(0.0);
            segs[0] = y;
            tail.push(x.shifted(period));
        }
        segs.extend(tail);
    }
}

/// The point at distance `d` from both flanks of a sharp corner at `c`, on the side of their
/// unit normals `na`, `nb`: `c + d (na + nb) / (1 + na · nb)`, well conditioned for any kink
/// (no division by the difference of the slopes). [`CamLaw::surface`] (tip, down) and
/// [`CamLaw::offset_up`] (tool, up) trim their sharp corners with it.
fn offset_corner(c: (f64, f64), na: (f64, f64), nb: (f64, f64), d: f64) -> (f64, f64) {
    let k = d / (1.0 + na.0 * nb.0 + na.1 * nb.1);
    (c.0 + k * (na.0 + nb.0), c.1 + k * (na.1 + nb.1))
}

/// Trims the offset flanks `a` (segment `i`) and `b` (segment `j`) of a sharp corner to meet
/// at `p`; `wrap` is the period when the corner is the chain's seam (`a` lies a period on).
fn trim_at(
    off: &mut [Option<Segment>],
    i: usize,
    j: usize,
    a: Line,
    b: Line,
    p: (f64, f64),
    wrap: f64,
) {
    off[i] = Some(Segment::Line(Line::new(a.s0, a.h0, p.0 + wrap, p.1)));
    off[j] = Some(Segment::Line(Line::new(p.0, p.1, b.s1, b.h1)));
}

/// Makes the chain start at exactly 0, end at exactly the period, and joints meet exactly.
fn snap_ends(segs: &mut [Segment], period: f64) {
    let set_start = |g: &mut Segment, s: f64| match g {
        Segment::Line(l) => l.s0 = s,
        Segment::Arc(a) => a.s0 = s,
        Segment::Smooth(p) => p.s0 = s,
    };
    let set_end = |g: &mut Segment, s: f64| match g {
        Segment::Line(l) => l.s1 = s,
        Segment::Arc(a) => a.s1 = s,
        Segment::Smooth(p) => p.s1 = s,
    };
    if let Some(g) = segs.first_mut()
        && g.start().abs() < 1e-12
    {
        set_start(g, 0.0);
    }
    if let Some(g) = segs.last_mut()
        && (g.end() - period).abs() < 1e-12
    {
        set_end(g, period);
    }
    for k in 1..segs.len() {
        let e = segs[k - 1].end();
        if (segs[k].start() - e).abs() < 1e-12 {
            set_start(&mut segs[k], e);
        }
    }
}

#[cfg(test)]
mod tests;
