//! [`CamLaw`]: a closed chain of segments over one revolution, validated on construction.

use std::f64::consts::TAU;

use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::line::Line;
use crate::segment::Segment;

/// C0 tolerance of a law's joints and of its closure, m.
pub const GEOMETRY_TOLERANCE: f64 = 1e-9;

/// C1 tolerance where an arc meets a neighbour: the largest kink in slope angle, rad (plus the
/// round-off of the arc's end slope, which [`CamLaw::new`] allows for steep, small arcs).
pub const TANGENT_TOLERANCE: f64 = 1e-9;

/// A sharp corner of the law: a joint with a kink between two segments that are not arcs (two
/// lines, or a smooth piece and a line or another smooth piece).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Index of the segment that starts at the corner.
    pub joint: usize,
    /// Position along the developed plane, m.
    pub s: f64,
    /// Slope before the corner, `dh/ds`.
    pub slope_in: f64,
    /// Slope after the corner, `dh/ds`.
    pub slope_out: f64,
}

impl Corner {
    /// A crest corner (slope drops): convex, radius 0.
    pub fn is_convex(&self) -> bool {
        self.slope_out < self.slope_in
    }
}

/// The lift law of a cam: segments covering `s ∈ [0, 2π r_p)` exactly once, closed
/// (`h(0) = h(2π)`), C0 within [`GEOMETRY_TOLERANCE`], tangent within
/// [`TANGENT_TOLERANCE`] wherever an arc meets a neighbour, and free of vertical tangents.
/// Two lines, or a smooth piece and a line or another smooth piece, may meet at a sharp corner
/// (fillet radius 0), which is recorded in [`CamLaw::corners`]; a smooth piece with flat ends
/// meets a dwell tangentially (no corner).
///
/// ```
/// use camdesign::{oscar, MotionLaw, OscarParams};
/// let law = oscar(0.010, &OscarParams {
///     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
///     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
/// }).unwrap();
/// let duty = law.duty();
/// assert!((duty.asymmetry() - (1.0 - 2.0 * 0.085 - 0.005714)).abs() < 1e-12);
/// assert!((law.h(law.theta_of(law.corners()[1].s)) - 0.010).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CamLaw {
    pitch_radius: f64,
    segments: Vec<Segment>,
    starts: Vec<f64>,
    corners: Vec<Corner>,
}

/// Lift and its θ-derivatives at one cam angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftState {
    /// Lift `h`, m.
    pub h: f64,
    /// `dh/dθ`, m/rad.
    pub dh: f64,
    /// `d²h/dθ²`, m/rad².
    pub d2h: f64,
    /// `d³h/dθ³`, m/rad³.
    pub d3h: f64,
}

fn deg(rad: f64) -> f64 {
    rad.to_degrees()
}

impl CamLaw {
    /// Builds and validates a law from its segments, in order from θ = 0, on the developed
    /// plane of the pitch radius `pitch_radius` (m).
    pub fn new(pitch_radius: f64, segments: Vec<Segment>) -> Result<CamLaw, LawError> {
        if !(pitch_radius.is_finite() && pitch_radius > 0.0) {
            return Err(LawError::InvalidInput {
                name: "pitch radius",
                value: pitch_radius,
                rule: "must be a finite length above 0".into(),
            });
        }
        if segments.is_empty() {
            return Err(LawError::Empty);
        }
        // A smooth piece of the line law on the pitch curve is the line it is: stored as one,
        // so that everything downstream sees lines as `Segment::Line`.
        let segments: Vec<Segment> = segments
            .into_iter()
            .map(|g| match g {
                Segment::Smooth(p)
                    if p.piece.law == crate::smooth::MotionLaw::Line && p.offset == 0.0 =>
                {
                    Segment::Line(Line::new(p.s0, p.h(p.s0), p.s1, p.h(p.s1)))
                }
                g => g,
            })
            .collect();
        let len = TAU * pitch_radius;
        let th = |s: f64| deg(s / pitch_radius);
        for (index, seg) in segments.iter().enumerate() {
            let bad = |reason: &str| LawError::DegenerateSegment {
                index,
                theta_start_deg: th(seg.start()),
                theta_end_deg: th(seg.end()),
                reason: reason.into(),
            };
            let finite = match seg {
                Segment::Line(l) => [l.s0, l.h0, l.s1, l.h1].iter().all(|v| v.is_finite()),
                Segment::Arc(a) => [a.cs, a.ch, a.radius, a.s0, a.s1]
                    .iter()
                    .all(|v| v.is_finite()),
                Segment::Smooth(p) => {
                    if let Err(e) = p.validate() {
                        return Err(bad(&format!("its smooth piece is invalid: {e}")));
                    }
                    true
                }
            };
            if !finite {
                return Err(bad("a coordinate is not finite"));
            }
            if !(seg.length() > 0.0) {
                return Err(bad("its length along θ is not positive"));
            }
            if let Segment::Arc(a) = seg {
                if !(a.radius > 0.0) {
                    return Err(bad("its radius is not positive"));
                }
                if !a.is_function_of_s() {
                    let s = if (a.s0 - a.cs).abs() >= a.radius {
                        a.s0
                    } else {
                        a.s1
                    };
                    return Err(LawError::VerticalTangent {
                        index,
                        theta_deg: th(s),
                    });
                }
            }
        }
        let first = segments[0].start();
        if first.abs() > GEOMETRY_TOLERANCE {
            return Err(LawError::Gap {
                joint: 0,
                theta_deg: 0.0,
                gap_mm: first * 1e3,
            });
        }
        let last = segments[segments.len() - 1].end();
        if (last - len).abs() > GEOMETRY_TOLERANCE {
            return Err(LawError::Gap {
                joint: 0,
                theta_deg: 360.0,
                gap_mm: (len - last) * 1e3,
            });
        }
        let n = segments.len();
        let mut corners = Vec::new();
        for j in 0..n {
            let cur = &segments[j];
            let prev = &segments[(j + n - 1) % n];
            if j > 0 {
                let gap = cur.start() - prev.end();
                if gap.abs() > GEOMETRY_TOLERANCE {
                    return Err(LawError::Gap {
                        joint: j,
                        theta_deg: th(cur.start()),
                        gap_mm: gap * 1e3,
                    });
                }
            }
            let jump = cur.h_start() - prev.h_end();
            if jump.abs() > GEOMETRY_TOLERANCE {
                return Err(LawError::NotContinuous {
                    joint: j,
                    theta_deg: th(cur.start()),
                    jump_mm: jump * 1e3,
                });
            }
            let (m_in, m_out) = (prev.dh(prev.end()), cur.dh(cur.start()));
            let kink = (m_out.atan() - m_in.atan()).abs();
            // The slope at an arc's end is `u / sqrt(R² − u²)` from abscissae of size ~len:
            // their rounding (a few ulps of `len`) moves the slope angle by about that over
            // `sqrt(R² − u²)`, which near a steep tangent of a small arc exceeds 1e-9 rad.
            let conditioning = |g: &Segment, s: f64| match g {
                Segment::Arc(a) => {
                    let u = s - a.cs;
                    64.0 * f64::EPSILON * len / ((a.radius - u) * (a.radius + u)).max(0.0).sqrt()
                }
                // A smooth piece's slopes are closed form in `u = (s − s0)/Δs`: no
                // cancellation beyond a few ulps.
                Segment::Line(_) | Segment::Smooth(_) => 0.0,
            };
            let allowed =
                TANGENT_TOLERANCE + conditioning(prev, prev.end()) + conditioning(cur, cur.start());
            if kink > TANGENT_TOLERANCE {
                if matches!(cur, Segment::Arc(_)) || matches!(prev, Segment::Arc(_)) {
                    if kink <= allowed {
                        continue;
                    }
                    return Err(LawError::NotTangent {
                        joint: j,
                        theta_deg: th(cur.start()),
                        jump: kink,
                    });
                }
                corners.push(Corner {
                    joint: j,
                    s: cur.start(),
                    slope_in: m_in,
                    slope_out: m_out,
                });
            }
        }
        let starts = segments.iter().map(|s| s.start()).collect();
        Ok(CamLaw {
            pitch_radius,
            segments,
            starts,
            corners,
        })
    }

    /// Pitch radius `r_p`, m: the radius of the developed plane `s = r_p θ`.
    pub fn pitch_radius(&self) -> f64 {
        self.pitch_radius
    }

    /// Length of one revolution in the developed plane, `2π r_p`, m.
    pub fn period(&self) -> f64 {
        TAU * self.pitch_radius
    }

    /// The segments in order from θ = 0.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The sharp corners (kinks between two segments that are not arcs), in order.
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// Cam angle of a developed-plane abscissa, rad.
    pub fn theta_of(&self, s: f64) -> f64 {
        s / self.pitch_radius
    }

    /// Reduces θ modulo 2π and returns the index of its segment and its abscissa `s`.
    /// Binary search over the segment starts: O(log segments).
    pub fn locate(&self, theta: f64) -> (usize, f64) {
        let t = theta.rem_euclid(TAU);
        let mut s = t * self.pitch_radius;
        if s >= self.period() {
            s = 0.0;
        }
        let i = self.starts.partition_point(|&st| st <= s).saturating_sub(1);
        (i, s)
    }

    /// Lift and its θ-derivatives at cam angle `theta` (any real; reduced modulo 2π).
    /// At a sharp corner the derivatives are those of the segment that starts there.
    pub fn eval(&self, theta: f64) -> LiftState {
        let (i, s) = self.locate(theta);
        let g = &self.segments[i];
        let r = self.pitch_radius;
        LiftState {
            h: g.h(s),
            dh: r * g.dh(s),
            d2h: r * r * g.d2h(s),
            d3h: r * r * r * g.d3h(s),
        }
    }

    /// Lift `h(θ)`, m.
    pub fn h(&self, theta: f64) -> f64 {
        let (i, s) = self.locate(theta);
        self.segments[i].h(s)
    }

    /// `dh/dθ`, m/rad.
    pub fn dh_dtheta(&self, theta: f64) -> f64 {
        let (i, s) = self.locate(theta);
        self.pitch_radius * self.segments[i].dh(s)
    }

    /// Signed curvature of the law in the developed plane at θ, 1/m (negative on a crest).
    pub fn curvature(&self, theta: f64) -> f64 {
        let (i, s) = self.locate(theta);
        self.segments[i].curvature(s)
    }

    /// Radius of curvature in the developed plane at θ, m (`f64::INFINITY` on a line).
    pub fn radius_of_curvature(&self, theta: f64) -> f64 {
        1.0 / self.curvature(theta).abs()
    }

    /// Lowest and highest lift over the revolution, m (exact: segment ends and arc apexes).
    pub fn lift_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for g in &self.segments {
            let mut take = |v: f64| {
                lo = lo.min(v);
                hi = hi.max(v);
            };
            take(g.h_start());
            take(g.h_end());
            if let Segment::Arc(a) = g
                && a.cs > a.s0
                && a.cs < a.s1
            {
                take(a.h(a.cs));
            }
        }
        (lo, hi)
    }

    /// Stroke `max h − min h`, m.
    pub fn stroke(&self) -> f64 {
        let (lo, hi) = self.lift_range();
        hi - lo
    }

    /// Cycle mean of the lift, `(1/2π)∫h dθ`, m (exact).
    pub fn mean_lift(&self) -> f64 {
        self.segments.iter().map(|g| g.area()).sum::<f64>() / self.period()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Arc, Bend, Line};

    fn triangle(r: f64) -> Vec<Segment> {
        let l = TAU * r;
        vec![
            Segment::Line(Line::new(0.0, 0.0, 0.75 * l, 0.01)),
            Segment::Line(Line::new(0.75 * l, 0.01, l, 0.0)),
        ]
    }

    #[test]
    fn camlaw_accepts_closed_chain_and_records_corners() {
        let law = CamLaw::new(0.01, triangle(0.01)).unwrap();
        assert_eq!(law.corners().len(), 2);
        assert!(law.corners()[1].is_convex());
        assert!(!law.corners()[0].is_convex());
        assert_eq!(law.stroke(), 0.01);
        assert!((law.mean_lift() - 0.005).abs() < 1e-15);
    }

    #[test]
    fn camlaw_eval_is_periodic_and_uses_right_segment() {
        let law = CamLaw::new(0.01, triangle(0.01)).unwrap();
        let t = 1.234;
        assert_eq!(law.h(t), law.h(t + TAU));
        assert!((law.h(t) - law.h(t - 3.0 * TAU)).abs() < 1e-15);
        assert!(law.dh_dtheta(0.1) > 0.0);
        assert!(law.dh_dtheta(0.8 * TAU) < 0.0);
        assert_eq!(law.locate(TAU).0, 0);
    }

    #[test]
    fn camlaw_rejects_gap_jump_and_kinked_arc() {
        let r = 0.01;
        let l = TAU * r;
        let mut segs = triangle(r);
        segs[1] = Segment::Line(Line::new(0.76 * l, 0.01, l, 0.0));
        assert!(matches!(
            CamLaw::new(r, segs),
            Err(LawError::Gap { joint: 1, .. })
        ));
        let mut segs = triangle(r);
        segs[1] = Segment::Line(Line::new(0.75 * l, 0.011, l, 0.0));
        assert!(matches!(
            CamLaw::new(r, segs),
            Err(LawError::NotContinuous { joint: 1, .. })
        ));
        let mut segs = triangle(r);
        segs[1] = Segment::Line(Line::new(0.75 * l, 0.01, l, 0.001));
        assert!(matches!(
            CamLaw::new(r, segs),
            Err(LawError::NotContinuous { joint: 0, .. })
        ));
        // an arc meeting a line with a kink
        let a = Arc::new(0.5 * l, 0.0, 0.5 * l, 0.25 * l, 0.75 * l, Bend::Convex);
        let segs = vec![
            Segment::Line(Line::new(0.0, a.h(0.25 * l), 0.25 * l, a.h(0.25 * l))),
            Segment::Arc(a),
            Segment::Line(Line::new(0.75 * l, a.h(0.75 * l), l, a.h(0.25 * l))),
        ];
        assert!(matches!(
            CamLaw::new(r, segs),
            Err(LawError::NotTangent { joint: 1, .. })
        ));
        // vertical tangent
        let a = Arc::new(0.5 * l, 0.0, 0.5 * l, 0.0, l, Bend::Convex);
        assert!(matches!(
            CamLaw::new(r, vec![Segment::Arc(a)]),
            Err(LawError::VerticalTangent { .. })
        ));
        assert!(matches!(CamLaw::new(r, vec![]), Err(LawError::Empty)));
        assert!(matches!(
            CamLaw::new(-1.0, triangle(r)),
            Err(LawError::InvalidInput { .. })
        ));
    }
}
