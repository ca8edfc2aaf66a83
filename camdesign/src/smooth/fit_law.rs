//! [`fit_law`]: a law with smooth segments replaced by their arc-spline fits, a law of lines
//! and arcs only, for the exports that draw lines and arcs (DXF, machining path, STEP).
//!
//! # Offsets are fitted directly
//!
//! Every [`SmoothSpan`] is fitted at its own offset: a pitch span with [`fit_arc_spline`] at
//! offset 0, a cam-surface span (`law.surface(ρ)`) at offset `ρ`, a tool-path span
//! (`surface.offset_up(d)`) at `ρ − d`. Each fit carries its own certificate against the exact
//! curve it replaces, so the deviation of a fitted law from its exact law is the largest
//! certified deviation of its pieces, with no argument about offsets of fitted curves. (An
//! offset of the fitted pitch law would also stay within the pitch fit's vertical deviation
//! `ε` of the exact offset — the region above a graph within `ε` of another lies inside that
//! region shifted by `ε`, and Minkowski sums with a disc keep inclusions and commute with
//! shifts — but its arcs' radii could fall below the tip or tool radius where the exact
//! curve's do not, so the direct fit is used.)
//!
//! # Clips
//!
//! A span is a clip `[s0, s1)` of its piece (a piece the seam θ = 0 splits, or one a rotation
//! cut). The whole piece is fitted once, in the frame where the piece starts at `s = 0` (so
//! the two clips of a piece split at the seam are cut from the same primitives), the
//! primitives are moved back, and those that overlap the clip are kept, the first and last
//! split at the clip's ends ([`Segment::split_at`], exact: a split line or arc is the same
//! curve). A clip end within [`SLIVER`] of a primitive's joint is snapped onto the joint
//! instead of leaving a sliver. The deviation of a clip is at most that of its whole piece,
//! which is what is reported.

use std::f64::consts::TAU;

use thiserror::Error;

use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::law::CamLaw;
use crate::line::Line;
use crate::segment::Segment;

use super::biarc::fit_arc_spline_with_breaks;
use super::error::SmoothError;
use super::span::SmoothSpan;

/// A clip end this close (m) to a joint of the fitted primitives moves onto the joint instead
/// of splitting a primitive into a sliver (far inside the laws' 1e-9 m joint tolerance).
pub const SLIVER: f64 = 1e-12;

/// A law of lines and arcs fitted to a law with smooth segments ([`fit_law`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LawFit {
    /// The fitted law: the exact law's lines and arcs, and each smooth segment replaced by
    /// the lines and arcs of its clipped arc-spline fit.
    pub law: CamLaw,
    /// Largest certified deviation of a fitted curve from its exact one, m (the vertical
    /// distance, which bounds the normal one; see [`super::ArcFit::deviation`]); `None` when
    /// the law has no smooth segment (the fitted law is then the law itself).
    pub deviation: Option<f64>,
    /// Largest deviation measured at the certificate's grid points, m (sampled: a lower bound
    /// of the vertical deviation); `None` without smooth segments.
    pub sampled_deviation: Option<f64>,
    /// Number of smooth segments replaced.
    pub smooth_segments: usize,
    /// Number of lines and arcs they were replaced by.
    pub primitives: usize,
}

/// Why a law could not be fitted.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LawFitError {
    /// The arc-spline fit of one smooth segment failed (a tolerance not positive, or one it
    /// cannot certify within its budget, or an offset that folds).
    #[error("smooth segment {index} (θ = {theta_start_deg:.4}° to {theta_end_deg:.4}°): {source}")]
    Fit {
        /// Index of the segment in the exact law.
        index: usize,
        /// Start angle of the segment, degrees.
        theta_start_deg: f64,
        /// End angle, degrees.
        theta_end_deg: f64,
        /// What the fit said.
        source: SmoothError,
    },
    /// A smooth segment meets its neighbour at a sharp corner: a law of lines and arcs can
    /// only hold a kink between two lines, and a fit may start with an arc.
    #[error(
        "sharp corner at θ = {theta_deg:.4}° next to a smooth piece: a law of lines and arcs cannot keep a kink beside an arc of the fit; meet the smooth piece with a dwell or a fillet"
    )]
    SmoothCorner {
        /// Where the corner is, degrees in [0°, 360°).
        theta_deg: f64,
    },
    /// The fitted chain is not a valid law (should not happen: the fits join their
    /// neighbours in value and tangent up to rounding).
    #[error("the fitted law is not valid: {0}")]
    Law(#[from] LawError),
}

/// The law `law` with every smooth segment replaced by its arc-spline fit within `tolerance`
/// (m, e.g. [`super::DEFAULT_FIT_TOLERANCE`]), clipped to the segment's span; see the
/// module docs of `smooth/fit_law.rs`. A law without smooth segments comes back as it is, with
/// `deviation: None`.
///
/// Errors: a tolerance that is not finite and positive, a fit that fails
/// ([`LawFitError::Fit`]), a sharp corner next to a smooth segment
/// ([`LawFitError::SmoothCorner`]).
pub fn fit_law(law: &CamLaw, tolerance: f64) -> Result<LawFit, LawFitError> {
    let segs = law.segments();
    let n = segs.len();
    let smooth_segments = segs
        .iter()
        .filter(|g| matches!(g, Segment::Smooth(_)))
        .count();
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(LawFitError::Fit {
            index: 0,
            theta_start_deg: 0.0,
            theta_end_deg: 0.0,
            source: SmoothError::InvalidInput {
                name: "fit tolerance",
                value: tolerance,
                rule: "must be a finite length above 0",
            },
        });
    }
    if smooth_segments == 0 {
        return Ok(LawFit {
            law: law.clone(),
            deviation: None,
            sampled_deviation: None,
            smooth_segments: 0,
            primitives: 0,
        });
    }
    let deg = |s: f64| law.theta_of(s).to_degrees().rem_euclid(360.0);
    for c in law.corners() {
        let prev = &segs[(c.joint + n - 1) % n];
        let cur = &segs[c.joint];
        if matches!(prev, Segment::Smooth(_)) || matches!(cur, Segment::Smooth(_)) {
            return Err(LawFitError::SmoothCorner {
                theta_deg: deg(c.s),
            });
        }
    }
    // Clip ends where the neighbour is not another clip of the same piece (a fillet meeting
    // the piece at a slope corner, clipped at its tangent point): forced joints of the fit,
    // so the fitted clip ends on the exact curve where the fillet does.
    let canonical_of = |span: &SmoothSpan| SmoothSpan {
        piece: span.piece.shifted(-span.piece.s0),
        s0: 0.0,
        s1: 0.0,
        offset: span.offset,
    };
    let same_piece = |g: &Segment, key: &SmoothSpan| matches!(g, Segment::Smooth(other) if canonical_of(other) == *key);
    let mut breaks: Vec<(SmoothSpan, Vec<f64>)> = Vec::new();
    for (index, g) in segs.iter().enumerate() {
        let Segment::Smooth(span) = g else {
            continue;
        };
        let key = canonical_of(span);
        let mut at = Vec::new();
        if !same_piece(&segs[(index + n - 1) % n], &key) {
            at.push(span.sigma(span.s0) - span.piece.s0);
        }
        if !same_piece(&segs[(index + 1) % n], &key) {
            at.push(span.sigma(span.s1) - span.piece.s0);
        }
        match breaks.iter_mut().find(|(k, _)| *k == key) {
            Some((_, b)) => b.extend(at),
            None => breaks.push((key, at)),
        }
    }
    let mut out: Vec<Segment> = Vec::with_capacity(n);
    let mut deviation = 0.0f64;
    let mut sampled = 0.0f64;
    let mut primitives = 0usize;
    // The last piece fitted, in its own frame: the two clips of a piece split at the seam are
    // the last and the first segment, so a cache of one would miss them; keep them all.
    let mut cache: Vec<(SmoothSpan, Vec<Segment>, f64, f64)> = Vec::new();
    for (index, g) in segs.iter().enumerate() {
        let Segment::Smooth(span) = g else {
            out.push(*g);
            continue;
        };
        let origin = span.piece.s0;
        let canonical = SmoothSpan {
            piece: span.piece.shifted(-origin),
            s0: 0.0,
            s1: 0.0,
            offset: span.offset,
        };
        let found = cache.iter().position(|(k, ..)| *k == canonical);
        let at = match found {
            Some(i) => i,
            None => {
                let forced = breaks
                    .iter()
                    .find(|(k, _)| *k == canonical)
                    .map_or(&[][..], |(_, b)| &b[..]);
                let fit =
                    fit_arc_spline_with_breaks(&canonical.piece, span.offset, tolerance, forced)
                        .map_err(|source| LawFitError::Fit {
                            index,
                            theta_start_deg: deg(span.s0),
                            theta_end_deg: deg(span.s1),
                            source,
                        })?;
                cache.push((
                    canonical,
                    fit.segments,
                    fit.deviation,
                    fit.sampled_deviation,
                ));
                cache.len() - 1
            }
        };
        let (_, prims, dev, samp) = &cache[at];
        deviation = deviation.max(*dev);
        sampled = sampled.max(*samp);
        let clipped = clip(prims, origin, span.s0, span.s1);
        primitives += clipped.len();
        out.extend(clipped);
    }
    snap_joints(&mut out, TAU * law.pitch_radius());
    let fitted = CamLaw::new(law.pitch_radius(), out)?;
    Ok(LawFit {
        law: fitted,
        deviation: Some(deviation),
        sampled_deviation: Some(sampled),
        smooth_segments,
        primitives,
    })
}

/// The primitives `prims` (in the piece's own frame, moved by `origin`) that cover the clip
/// `[a, b]`, split or snapped at its ends.
fn clip(prims: &[Segment], origin: f64, a: f64, b: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    for p in prims {
        let g = p.shifted(origin);
        if g.end() <= a + SLIVER || g.start() >= b - SLIVER {
            continue;
        }
        let mut g = g;
        if g.start() < a - SLIVER {
            g = g.split_at(a).1;
        }
        if g.end() > b + SLIVER {
            g = g.split_at(b).0;
        }
        out.push(g);
    }
    if let Some(first) = out.first_mut() {
        set_start(first, a);
    }
    if let Some(last) = out.last_mut() {
        set_end(last, b);
    }
    out
}

/// Moves the start of a line or arc along its own curve to `s`.
fn set_start(g: &mut Segment, s: f64) {
    match g {
        Segment::Line(l) => *l = Line::new(s, l.h(s), l.s1, l.h1),
        Segment::Arc(a) => a.s0 = s,
        Segment::Smooth(p) => p.s0 = s,
    }
}

/// Moves the end of a line or arc along its own curve to `s`.
fn set_end(g: &mut Segment, s: f64) {
    match g {
        Segment::Line(l) => *l = Line::new(l.s0, l.h0, s, l.h(s)),
        Segment::Arc(a) => a.s1 = s,
        Segment::Smooth(p) => p.s1 = s,
    }
}

/// Makes every joint meet exactly along `s` (a fitted chain's ends are the exact law's
/// joints up to rounding), and the chain start at 0 and end at `period`.
fn snap_joints(segs: &mut [Segment], period: f64) {
    if let Some(g) = segs.first_mut()
        && g.start() != 0.0
        && g.start().abs() <= SLIVER
    {
        set_start(g, 0.0);
    }
    if let Some(g) = segs.last_mut()
        && g.end() != period
        && (g.end() - period).abs() <= SLIVER
    {
        set_end(g, period);
    }
    for k in 1..segs.len() {
        let e = segs[k - 1].end();
        if segs[k].start() != e && (segs[k].start() - e).abs() <= SLIVER {
            set_start(&mut segs[k], e);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::smooth::{DEFAULT_FIT_TOLERANCE, MotionLaw, Smooth};

    const RP: f64 = 0.01;

    /// A cycloidal rise, a dwell, and a modified-sine fall across θ = 0 (two clips).
    fn seam_law() -> CamLaw {
        let l = TAU * RP;
        let rise = Smooth::new(0.2 * l, 0.0, 0.6 * l, 0.004, MotionLaw::Cycloidal).unwrap();
        let fall = Smooth::new(0.8 * l, 0.004, 1.1 * l, 0.0, MotionLaw::ModifiedSine).unwrap();
        CamLaw::new(
            RP,
            vec![
                Segment::Smooth(SmoothSpan {
                    s0: 0.0,
                    s1: 0.1 * l,
                    ..SmoothSpan::new(fall.shifted(-l))
                }),
                Segment::Line(Line::new(0.1 * l, 0.0, 0.2 * l, 0.0)),
                Segment::Smooth(SmoothSpan::new(rise)),
                Segment::Line(Line::new(0.6 * l, 0.004, 0.8 * l, 0.004)),
                Segment::Smooth(SmoothSpan {
                    s0: 0.8 * l,
                    s1: l,
                    ..SmoothSpan::new(fall)
                }),
            ],
        )
        .unwrap()
    }

    /// Largest vertical gap between the fitted and the exact law over 20 000 angles.
    fn vertical_gap(exact: &CamLaw, fitted: &CamLaw) -> f64 {
        (0..20_000)
            .map(|i| {
                let th = TAU * i as f64 / 20_000.0;
                (exact.h(th) - fitted.h(th)).abs()
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn fit_law_keeps_lines_and_fits_the_clips_within_the_tolerance() {
        let law = seam_law();
        for tip in [0.0, 0.0005] {
            let exact = law.surface(tip).unwrap();
            let fit = fit_law(&exact, DEFAULT_FIT_TOLERANCE).unwrap();
            let dev = fit.deviation.unwrap();
            assert!(dev > 0.0 && dev <= DEFAULT_FIT_TOLERANCE, "{dev:e}");
            assert!(fit.sampled_deviation.unwrap() <= dev);
            // (the surface's re-wrap may cut one more clip)
            assert!(fit.smooth_segments >= 3, "{}", fit.smooth_segments);
            assert!(
                fit.law
                    .segments()
                    .iter()
                    .all(|g| !matches!(g, Segment::Smooth(_)))
            );
            assert!(fit.law.corners().is_empty(), "{:?}", fit.law.corners());
            let gap = vertical_gap(&exact, &fit.law);
            assert!(
                gap <= dev * (1.0 + 1e-9) && gap > 0.1 * dev,
                "{gap:e} vs {dev:e}"
            );
            // the two clips of the fall are cut from the same primitives: the chain's seam
            // joint is exact
            let segs = fit.law.segments();
            let (first, last) = (segs[0], segs[segs.len() - 1]);
            assert!((first.h_start() - last.h_end()).abs() < 1e-15);
            assert_eq!(first.start(), 0.0);
            assert_eq!(last.end(), TAU * RP);
            // the lines of the exact law are kept as they are
            let lines: Vec<&Segment> = exact
                .segments()
                .iter()
                .filter(|g| matches!(g, Segment::Line(_)))
                .collect();
            for l in lines {
                assert!(segs.contains(l), "{l:?}");
            }
        }
    }

    /// Largest lift step between consecutive segments of a law (the closing joint too), m.
    fn largest_joint_step(law: &CamLaw) -> f64 {
        let segs = law.segments();
        let n = segs.len();
        (0..n)
            .map(|k| (segs[k].h_end() - segs[(k + 1) % n].h_start()).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn fit_law_ends_clips_at_slope_corner_fillets_on_the_exact_curve() {
        // a line rise and a cycloidal fall (and the reverse), filleted at their slope
        // corners: the fitted clips end where the fillets do, C0 within 1e-9 mm
        let corners = [
            (0.0, 0.0),
            (300f64.to_radians(), 0.01),
            (340f64.to_radians(), 0.0),
        ];
        let fillets = [0.00015; 3];
        for laws in [
            [MotionLaw::Line, MotionLaw::Cycloidal, MotionLaw::Line],
            [MotionLaw::Cycloidal, MotionLaw::Line, MotionLaw::Line],
        ] {
            let law = crate::polyline_with_laws(RP, &corners, &fillets, &laws).unwrap();
            assert!(law.corners().is_empty(), "{:?}", law.corners());
            for tip in [0.0, 0.0001] {
                let exact = law.surface(tip).unwrap();
                let fit = fit_law(&exact, DEFAULT_FIT_TOLERANCE).unwrap();
                let dev = fit.deviation.unwrap();
                assert!(dev <= DEFAULT_FIT_TOLERANCE, "{dev:e}");
                let step = largest_joint_step(&fit.law);
                assert!(step <= 1e-12, "{laws:?} tip {tip}: {step:e}");
                let gap = vertical_gap(&exact, &fit.law);
                assert!(gap <= dev * (1.0 + 1e-9), "{gap:e} vs {dev:e}");
            }
        }
    }

    #[test]
    fn fit_law_of_lines_and_arcs_is_the_law_itself() {
        let law = crate::oscar(0.010, &crate::OscarParams::paper(2, 0.0002)).unwrap();
        let fit = fit_law(&law, DEFAULT_FIT_TOLERANCE).unwrap();
        assert_eq!(fit.law, law);
        assert_eq!((fit.deviation, fit.sampled_deviation), (None, None));
        assert_eq!((fit.smooth_segments, fit.primitives), (0, 0));
    }

    #[test]
    fn fit_law_refuses_bad_tolerances_and_corners_beside_smooth_pieces() {
        let law = seam_law();
        for bad in [0.0, -1e-6, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                fit_law(&law, bad),
                Err(LawFitError::Fit {
                    source: SmoothError::InvalidInput { .. },
                    ..
                })
            ));
        }
        // a cycloidal rise straight into a sloped line: a sharp corner at its end
        let l = TAU * RP;
        let rise = Smooth::new(0.0, 0.0, 0.5 * l, 0.004, MotionLaw::Cycloidal).unwrap();
        let kinked = CamLaw::new(
            RP,
            vec![
                Segment::Smooth(SmoothSpan::new(rise)),
                Segment::Line(Line::new(0.5 * l, 0.004, l, 0.0)),
            ],
        )
        .unwrap();
        assert!(!kinked.corners().is_empty());
        let e = fit_law(&kinked, DEFAULT_FIT_TOLERANCE).unwrap_err();
        // the corners at θ = 0 (line into the rise) and 180° (rise into the line)
        assert!(
            matches!(e, LawFitError::SmoothCorner { theta_deg }
                if theta_deg.abs() < 1e-9 || (theta_deg - 180.0).abs() < 1e-9),
            "{e}"
        );
        assert!(e.to_string().contains("next to a smooth piece"), "{e}");
        // a tolerance the fitter cannot certify within its budget names the segment
        let e = fit_law(&law, 1e-300).unwrap_err();
        assert!(matches!(e, LawFitError::Fit { .. }), "{e}");
    }
}
