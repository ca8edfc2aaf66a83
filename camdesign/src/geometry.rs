//! Geometry of a law: slope (reversal) angles at a radius, radii of curvature, and the cam
//! surface as the exact offset of the pitch curve by the follower tip radius.

use crate::error::{LawError, reduce_deg};
use crate::law::CamLaw;
use crate::segment::{LiftCurve, Segment};
use crate::smooth::{RADIUS_REL_TOLERANCE, SmoothError, SmoothSpan};
use crate::{Bend, GEOMETRY_TOLERANCE, Line};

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
                    rolls[j] = Some(Segment::Arc(crate::Arc::new(
                        cs,
                        ch,
                        d,
                        s0,
                        s1,
                        Bend::Convex,
                    )));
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
    c: &crate::Corner,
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
            extra[j] = Some(Segment::Arc(crate::Arc::new(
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
mod tests {
    use super::*;
    use crate::{OscarParams, oscar, polyline};
    use approx::assert_relative_eq;
    use std::f64::consts::TAU;

    const R: f64 = 0.01;

    fn blended(blend: f64) -> CamLaw {
        oscar(
            R,
            &OscarParams {
                jumps: 1,
                stroke: 0.01,
                advance_fraction: 0.085,
                dwell_fraction: 0.03,
                blend,
                rise_law: crate::MotionLaw::Line,
                fall_law: crate::MotionLaw::Line,
            },
        )
        .unwrap()
    }

    #[test]
    fn slope_angles_of_sharp_oscar_closed_form() {
        let law = blended(0.0);
        let rise = 0.01 / (TAU * (1.0 - 0.085 - 0.03));
        let fall = 0.01 / (TAU * 0.085);
        assert_relative_eq!(
            law.max_rise_angle(0.009),
            (rise / 0.009).atan(),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            law.max_fall_angle(0.009),
            (fall / 0.009).atan(),
            epsilon = 1e-14
        );
        assert_relative_eq!(
            law.slope_angle(0.1, 0.011),
            (rise / 0.011).atan(),
            epsilon = 1e-14
        );
        assert!(law.max_fall_angle(0.009) > law.max_fall_angle(0.011));
        let r = law.radii();
        assert_eq!((r.min_convex, r.min_concave), (Some(0.0), Some(0.0)));
        assert_eq!(r.sharp_convex, 1);
        assert_eq!(r.sharp_concave, 2);
    }

    #[test]
    fn radii_of_blended_law() {
        let law = blended(0.0004);
        let r = law.radii();
        assert_eq!(r.min_convex, Some(0.0004));
        assert_eq!(r.min_concave, Some(0.0004));
        assert_eq!(r.sharp_convex + r.sharp_concave, 0);
        // a crest arc reports its radius of curvature exactly
        let a = law
            .segments()
            .iter()
            .find_map(|g| {
                if let Segment::Arc(a) = g {
                    Some(*a)
                } else {
                    None
                }
            })
            .unwrap();
        let th = law.theta_of(0.5 * (a.s0 + a.s1));
        assert_relative_eq!(law.radius_of_curvature(th), 0.0004, epsilon = 1e-15);
        let lines = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.0]).unwrap();
        assert!(lines.radius_of_curvature(1.0).is_infinite());
    }

    #[test]
    fn surface_is_at_tip_distance_from_pitch_curve() {
        let law = blended(0.001);
        let rho = 0.0005;
        let surf = law.surface(rho).unwrap();
        // every sampled surface point is at distance ρ from the pitch curve (closest point)
        let pitch: Vec<(f64, f64)> = (0..40_000)
            .map(|i| i as f64 / 40_000.0 * law.period())
            .map(|s| (s, law.h(law.theta_of(s))))
            .collect();
        for k in 0..500 {
            let s = (k as f64 + 0.37) / 500.0 * surf.period();
            let h = surf.h(surf.theta_of(s));
            let d = pitch
                .iter()
                .map(|&(ps, ph)| {
                    let ds = (ps - s).abs().min(law.period() - (ps - s).abs());
                    ds.hypot(ph - h)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((d - rho).abs() < 3e-6, "distance {d} at s = {s}");
            assert!(
                h <= law.h(surf.theta_of(s)) + 1e-12,
                "surface below the pitch curve"
            );
        }
        let r = surf.radii();
        assert_relative_eq!(r.min_convex.unwrap(), 0.0005, epsilon = 1e-15);
        assert_relative_eq!(r.min_concave.unwrap(), 0.0015, epsilon = 1e-15);
    }

    #[test]
    fn surface_of_flat_dwell_is_shifted_down() {
        let law = blended(0.001);
        let surf = law.surface(0.0005).unwrap();
        // in the dwell just before θ = 2π the pitch is 0 and the surface is −ρ
        let th = TAU * (1.0 - 0.002);
        assert_relative_eq!(surf.h(th), -0.0005, epsilon = 1e-15);
        assert_eq!(law.surface(0.0).unwrap(), law);
    }

    #[test]
    fn surface_undercut_detection() {
        assert!(matches!(
            blended(0.0).surface(0.0005),
            Err(LawError::Undercut { .. })
        ));
        let e = blended(0.0003).surface(0.0005).unwrap_err();
        assert!(e.to_string().contains("smaller than the tip radius"), "{e}");
        // crest radius equal to the tip: a sharp surface edge, still valid
        let s = blended(0.0005).surface(0.0005).unwrap();
        assert_eq!(s.radii().sharp_convex, 1);
        // sharp valleys with a tip are fine (offset lines are trimmed)
        let v = polyline(
            R,
            &[(0.0, 0.002), (1.0, 0.0), (3.0, 0.01)],
            &[0.0, 0.0, 0.003],
        )
        .unwrap();
        let sv = v.surface(0.0005).unwrap();
        assert_eq!(sv.corners().iter().filter(|c| !c.is_convex()).count(), 2);
    }

    /// Perpendicular distance from a point to the infinite line through a segment.
    fn line_distance(l: &Line, p: (f64, f64)) -> f64 {
        let (ns, nh) = l.down_normal();
        ((p.0 - l.s0) * ns + (p.1 - l.h0) * nh).abs()
    }

    #[test]
    fn surface_trims_nearly_collinear_valley_at_tip_distance() {
        // valleys down to a kink of 1e-7 rad (the law counts a corner above 1e-9): the trimmed
        // joint stays ρ from both flanks and on the bisector to 1e-15 m
        let rho = 0.0005;
        for kink in [1e-3, 1e-5, 1e-7] {
            let v = polyline(
                R,
                &[
                    (0.0, 0.0),
                    (2.0, 0.001),
                    (4.0, 0.002 + kink * 0.02),
                    (5.0, 0.0),
                ],
                &[0.0, 0.0, 0.002, 0.0],
            )
            .unwrap();
            let Segment::Line(a) = v.segments()[0] else {
                panic!("line expected")
            };
            let Segment::Line(b) = v.segments()[1] else {
                panic!("line expected")
            };
            let surf = v.surface(rho).unwrap();
            let j = surf
                .segments()
                .iter()
                .position(|g| (g.start() - a.s1).abs() < 1e-4)
                .expect("the trimmed joint near the valley");
            let p = (surf.segments()[j].start(), surf.segments()[j].h_start());
            for l in [&a, &b] {
                let e = line_distance(l, p) - rho;
                assert!(e.abs() < 1e-15, "kink {kink}: distance off by {e:e} m");
            }
            // and it lies on the bisector at ρ / cos(δ/2) from the corner, δ the kink: along
            // the flanks is where intersecting nearly parallel lines goes wrong
            let (na, nb) = (a.down_normal(), b.down_normal());
            let delta = (na.0 * nb.1 - na.1 * nb.0).atan2(na.0 * nb.0 + na.1 * nb.1);
            let e = (p.0 - a.s1).hypot(p.1 - a.h1) - rho / (0.5 * delta).cos();
            assert!(e.abs() < 1e-15, "kink {kink}: off the bisector by {e:e} m");
        }
    }

    #[test]
    fn tool_check_flags_small_valleys() {
        let law = blended(0.0002);
        assert!(law.check_tool(0.0001).is_ok());
        assert!(law.check_tool(0.0003).is_err());
        assert!(blended(0.0).check_tool(0.0001).is_err());
    }

    /// Exact distance from `(s, h)` to the law's curve, over its periodic copies.
    fn distance_to(law: &CamLaw, s: f64, h: f64) -> f64 {
        let mut best = f64::INFINITY;
        for wrap in [-law.period(), 0.0, law.period()] {
            for g in law.segments() {
                let d = match g.shifted(wrap) {
                    Segment::Smooth(_) => panic!("the fixtures have lines and arcs only"),
                    Segment::Line(l) => {
                        let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
                        let t = (((s - l.s0) * ds + (h - l.h0) * dh) / (ds * ds + dh * dh))
                            .clamp(0.0, 1.0);
                        (s - l.s0 - t * ds).hypot(h - l.h0 - t * dh)
                    }
                    Segment::Arc(a) => {
                        let ang = |s: f64, h: f64| (h - a.ch).atan2(s - a.cs);
                        let (p0, p1) = ((a.s0, a.h(a.s0)), (a.s1, a.h(a.s1)));
                        let (lo, hi) = match a.bend {
                            Bend::Convex => (ang(p1.0, p1.1), ang(p0.0, p0.1)),
                            Bend::Concave => (ang(p0.0, p0.1), ang(p1.0, p1.1)),
                        };
                        let psi = ang(s, h);
                        if psi >= lo && psi <= hi {
                            ((s - a.cs).hypot(h - a.ch) - a.radius).abs()
                        } else {
                            (s - p0.0).hypot(h - p0.1).min((s - p1.0).hypot(h - p1.1))
                        }
                    }
                };
                best = best.min(d);
            }
        }
        best
    }

    /// Samples every segment of `path` and checks it is at distance `d` from `surf` and the
    /// surface below each path point lies at least `d` lower.
    fn assert_tool_path(surf: &CamLaw, path: &CamLaw, d: f64) {
        for g in path.segments() {
            for k in 0..=16 {
                let s = g.start() + g.length() * k as f64 / 16.0;
                let h = g.h(s);
                let dist = distance_to(surf, s, h);
                assert!(
                    (dist - d).abs() < 1e-9,
                    "distance {dist} ≠ {d} at s = {s}, h = {h}"
                );
                let below = surf.h(surf.theta_of(s));
                assert!(
                    below <= h - d + 1e-12,
                    "surface {below} not below {h} − {d}"
                );
            }
        }
    }

    #[test]
    fn offset_up_of_sharp_triangle_rolls_crest_and_trims_valley() {
        let law = polyline(R, &[(0.0, 0.0), (4.0, 0.01)], &[0.0, 0.0]).unwrap();
        let d = 0.0003;
        let path = law.offset_up(d).unwrap();
        // rise line, roll arc of radius d at the crest, fall line (the valley at θ = 0 is trimmed)
        let arcs: Vec<_> = path
            .segments()
            .iter()
            .filter_map(|g| match g {
                Segment::Arc(a) => Some(*a),
                _ => None,
            })
            .collect();
        assert_eq!(arcs.len(), 1);
        let a = arcs[0];
        assert_eq!(a.bend, Bend::Convex);
        assert_eq!(a.radius, d);
        assert_relative_eq!(a.cs, 4.0 * R, epsilon = 1e-15);
        assert_relative_eq!(a.ch, 0.01, epsilon = 1e-15);
        // the trimmed valley sits where both offset lines meet, d from both flanks
        let v = path.corners();
        assert_eq!(v.len(), 1);
        assert!(!v[0].is_convex());
        let (vs, vh) = (v[0].s, path.segments()[v[0].joint].h_start());
        let rise = Line::new(0.0, 0.0, 4.0 * R, 0.01);
        let fall = Line::new(4.0 * R - law.period(), 0.01, 0.0, 0.0);
        let dist = |l: &Line| {
            let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
            ((vs - l.s0) * dh - (vh - l.h0) * ds).abs() / ds.hypot(dh)
        };
        assert_relative_eq!(dist(&rise), d, epsilon = 1e-15);
        assert_relative_eq!(dist(&fall), d, epsilon = 1e-15);
        assert_tool_path(&law, &path, d);
        // a dwell moves straight up by d
        let flat = blended(0.0).offset_up(d).unwrap();
        assert_relative_eq!(flat.h(TAU * (1.0 - 0.01)), d, epsilon = 1e-15);
        assert_eq!(law.offset_up(0.0).unwrap(), law);
    }

    #[test]
    fn offset_up_of_blends_changes_radii_by_tool() {
        let law = blended(0.0005);
        let d = 0.0002;
        let path = law.offset_up(d).unwrap();
        let r = path.radii();
        assert_relative_eq!(r.min_convex.unwrap(), 0.0007, epsilon = 1e-15);
        assert_relative_eq!(r.min_concave.unwrap(), 0.0003, epsilon = 1e-15);
        assert_eq!(r.sharp_convex + r.sharp_concave, 0);
        assert_tool_path(&law, &path, d);
        // offsetting back down by the same radius returns the law
        let back = path.surface(d).unwrap();
        for k in 0..997 {
            let th = TAU * k as f64 / 997.0;
            assert!((back.h(th) - law.h(th)).abs() < 1e-12, "θ = {th}");
        }
    }

    #[test]
    fn offset_up_valley_smaller_than_tool_is_an_error() {
        let e = blended(0.0002).offset_up(0.0003).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("the tool of radius 0.3 mm does not fit the valley of radius 0.2 mm"),
            "{msg}"
        );
        assert!(matches!(e, LawError::Undercut { theta_deg, .. } if theta_deg > 0.0));
        // a valley exactly the tool's radius gives a sharp valley of the path
        let path = blended(0.0003).offset_up(0.0003).unwrap();
        assert_eq!(path.radii().sharp_concave, 2);
        assert_tool_path(&blended(0.0003), &path, 0.0003);
        assert!(blended(0.0003).offset_up(f64::NAN).is_err());
        assert!(blended(0.0003).offset_up(-1e-3).is_err());
    }

    #[test]
    fn offset_up_wraps_across_theta_zero() {
        // a crest at θ = 0 and the fillet of corner 0 split across the seam
        let crest = polyline(R, &[(0.0, 0.01), (3.0, 0.0)], &[0.0, 0.0]).unwrap();
        let path = crest.offset_up(0.0004).unwrap();
        assert_eq!(path.segments()[0].start(), 0.0);
        assert_eq!(path.segments().last().unwrap().end(), path.period());
        assert_relative_eq!(path.h(0.0), 0.0104, epsilon = 1e-15);
        assert_tool_path(&crest, &path, 0.0004);
        let split = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.002, 0.001]).unwrap();
        let path = split.offset_up(0.0005).unwrap();
        assert_tool_path(&split, &path, 0.0005);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn offset_up_path_is_at_tool_distance_above_surface(
            jumps in 1u32..4,
            stroke in 0.002f64..0.012,
            adv in 0.05f64..0.6,
            dwell in 0.02f64..0.2,
            blend_choice in 0usize..3,
            blend_scale in 1.0f64..4.0,
            d in 0.00002f64..0.0003,
        ) {
            let per = 1.0 / jumps as f64;
            let (adv, dwell) = (adv * per, dwell * per);
            let blend = [0.0, d, d * blend_scale][blend_choice];
            let law = oscar(R, &OscarParams {
                jumps, stroke, advance_fraction: adv, dwell_fraction: dwell, blend,
                rise_law: crate::MotionLaw::Line,
                fall_law: crate::MotionLaw::Line,
            });
            proptest::prop_assume!(law.is_ok());
            let law = law.unwrap();
            let path = law.offset_up(d).unwrap();
            assert_tool_path(&law, &path, d);
        }
    }
}
