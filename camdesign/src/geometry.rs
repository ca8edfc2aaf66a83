//! Geometry of a law: slope (reversal) angles at a radius, radii of curvature, and the cam
//! surface as the exact offset of the pitch curve by the follower tip radius.

use crate::error::LawError;
use crate::law::CamLaw;
use crate::segment::{LiftCurve, Segment};
use crate::{Bend, GEOMETRY_TOLERANCE, Line};

/// Smallest radii of curvature of a law in the developed plane.
///
/// A sharp corner counts as radius 0 of its kind (a crest corner is convex, a valley corner
/// concave). `None` where the law has neither an arc nor a corner of that kind.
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
            if let Segment::Arc(a) = g {
                match a.bend {
                    Bend::Convex => r.min_convex = min_opt(r.min_convex, a.radius),
                    Bend::Concave => r.min_concave = min_opt(r.min_concave, a.radius),
                }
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
    /// A crest with `R = ρ` becomes a sharp edge of the surface.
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
        let deg = |s: f64| self.theta_of(s).to_degrees();
        let rho = tip_radius;
        for c in self.corners() {
            if c.is_convex() {
                return Err(LawError::Undercut {
                    theta_deg: deg(c.s),
                    reason: format!(
                        "a tip of radius {} mm cannot follow a sharp crest of the law; fillet it with a radius of at least {} mm",
                        rho * 1e3,
                        rho * 1e3
                    ),
                });
            }
        }
        let mut off: Vec<Option<Segment>> = Vec::with_capacity(self.segments().len());
        for g in self.segments() {
            off.push(match g {
                Segment::Line(l) => Some(Segment::Line(l.offset_down(rho))),
                Segment::Arc(a) => {
                    if a.bend == Bend::Convex && a.radius < rho - GEOMETRY_TOLERANCE {
                        return Err(LawError::Undercut {
                            theta_deg: deg(0.5 * (a.s0 + a.s1)),
                            reason: format!(
                                "crest radius {:.4} mm is smaller than the tip radius {} mm",
                                a.radius * 1e3,
                                rho * 1e3
                            ),
                        });
                    }
                    a.offset_down(rho, GEOMETRY_TOLERANCE).map(Segment::Arc)
                }
            });
        }
        let n = off.len();
        let period = self.period();
        // Trim the offset lines at every sharp valley to their intersection.
        for c in self.corners() {
            let j = c.joint;
            let i = (j + n - 1) % n;
            let wrap = if j == 0 { period } else { 0.0 };
            if let (Some(Segment::Line(a)), Some(Segment::Line(b))) = (off[i], off[j]) {
                let a0 = a.shifted(-wrap);
                let (ps, ph) = intersect(&a0, &b);
                off[i] = Some(Segment::Line(Line::new(a.s0, a.h0, ps + wrap, ph)));
                off[j] = Some(Segment::Line(Line::new(ps, ph, b.s1, b.h1)));
            }
        }
        let mut segs: Vec<Segment> = off.into_iter().flatten().collect();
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
                        rho * 1e3
                    ),
                });
            }
        }
        // Re-wrap the chain onto [0, 2π r_p).
        let first = segs[0].start();
        if first > 0.0 {
            let k = segs
                .iter()
                .position(|g| g.end() > period)
                .unwrap_or(segs.len() - 1);
            let mut head = Vec::new();
            let g = segs[k];
            if g.start() < period {
                let (x, y) = g.split_at(period);
                segs[k] = x;
                head.push(y.shifted(-period));
            } else {
                head.push(g.shifted(-period));
            }
            head.extend(segs.drain(k + 1..).map(|g| g.shifted(-period)));
            if g.start() >= period {
                segs.remove(k);
            }
            head.extend(segs);
            segs = head;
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
        snap_ends(&mut segs, period);
        CamLaw::new(self.pitch_radius(), segs).map_err(|e| LawError::Undercut {
            theta_deg: 0.0,
            reason: format!(
                "the surface offset by the tip radius {} mm is not a valid law: {e}",
                rho * 1e3
            ),
        })
    }

    /// Checks that a tool (cutter or EDM wire plus spark gap) of radius `tool_radius` (m) can
    /// cut this law as a surface: every valley arc at least `tool_radius`, no sharp valley
    /// corner when `tool_radius > 0`.
    pub fn check_tool(&self, tool_radius: f64) -> Result<(), LawError> {
        if tool_radius <= 0.0 {
            return Ok(());
        }
        for g in self.segments() {
            if let Segment::Arc(a) = g
                && a.bend == Bend::Concave
                && a.radius < tool_radius - GEOMETRY_TOLERANCE
            {
                return Err(LawError::Undercut {
                    theta_deg: self.theta_of(0.5 * (a.s0 + a.s1)).to_degrees(),
                    reason: format!(
                        "valley radius {:.4} mm is smaller than the tool radius {} mm",
                        a.radius * 1e3,
                        tool_radius * 1e3
                    ),
                });
            }
        }
        if let Some(c) = self.corners().iter().find(|c| !c.is_convex()) {
            return Err(LawError::Undercut {
                theta_deg: self.theta_of(c.s).to_degrees(),
                reason: format!(
                    "a tool of radius {} mm cannot cut a sharp valley",
                    tool_radius * 1e3
                ),
            });
        }
        Ok(())
    }
}

/// Intersection of the infinite lines through two segments.
fn intersect(a: &Line, b: &Line) -> (f64, f64) {
    let (ma, mb) = (a.slope(), b.slope());
    // h = a.h0 + ma (s − a.s0) = b.h0 + mb (s − b.s0)
    let s = (b.h0 - a.h0 + ma * a.s0 - mb * b.s0) / (ma - mb);
    (s, a.h0 + ma * (s - a.s0))
}

/// Makes the chain start at exactly 0, end at exactly the period, and joints meet exactly.
fn snap_ends(segs: &mut [Segment], period: f64) {
    let set_start = |g: &mut Segment, s: f64| match g {
        Segment::Line(l) => l.s0 = s,
        Segment::Arc(a) => a.s0 = s,
    };
    let set_end = |g: &mut Segment, s: f64| match g {
        Segment::Line(l) => l.s1 = s,
        Segment::Arc(a) => a.s1 = s,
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

    #[test]
    fn tool_check_flags_small_valleys() {
        let law = blended(0.0002);
        assert!(law.check_tool(0.0001).is_ok());
        assert!(law.check_tool(0.0003).is_err());
        assert!(blended(0.0).check_tool(0.0001).is_err());
    }
}
