//! The OSCAR family: [`OscarParams`] and [`oscar`].

use std::f64::consts::TAU;

use super::polyline_with_laws;
use crate::error::{LawError, Parameter};
use crate::law::{CamLaw, GEOMETRY_TOLERANCE};
use crate::segment::Segment;
use crate::smooth::{MotionLaw, RADIUS_REL_TOLERANCE};

/// Parameters of the OSCAR family (SI; fractions of one revolution, per jump).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscarParams {
    /// Number of identical jumps per revolution, `k ≥ 1`.
    pub jumps: u32,
    /// Stroke `H`, m.
    pub stroke: f64,
    /// Advance (fall) fraction `a` per jump, of one revolution, measured on the sharp polyline.
    pub advance_fraction: f64,
    /// Dwell fraction `w` per jump, of one revolution.
    pub dwell_fraction: f64,
    /// Fillet radius at every corner with a kink, m (0 = sharp): between two lines, and at a
    /// slope corner between a smooth piece and a sloped line (see [`polyline_with_laws`]).
    /// It is the least radius of curvature the law may have: every smooth piece's certified
    /// smallest radius ([`Smooth::min_radius`](crate::smooth::Smooth::min_radius)) must be at
    /// least `blend`; where a smooth piece meets a dwell or another smooth piece it needs no
    /// fillet.
    pub blend: f64,
    /// Motion law of every rise (retraction); [`MotionLaw::Line`] for the linear rise.
    pub rise_law: MotionLaw,
    /// Motion law of every fall (advance); [`MotionLaw::Line`] for the linear fall.
    pub fall_law: MotionLaw,
}

impl OscarParams {
    /// The paper's cam with `jumps` jumps and fillet radius `blend` (m): stroke 10 mm, advance
    /// fraction 0.085 (the paper's measured share) and dwell 0.005714 = 4/700 per jump (the
    /// least-squares fit to its asymmetries; see `examples/oscar-k1.toml`). The fixture of the
    /// examples, tests and benchmarks.
    pub fn paper(jumps: u32, blend: f64) -> OscarParams {
        OscarParams {
            jumps,
            stroke: 0.010,
            advance_fraction: 0.085,
            dwell_fraction: 0.005714,
            blend,
            rise_law: MotionLaw::Line,
            fall_law: MotionLaw::Line,
        }
    }

    /// The motion law of every piece of [`OscarParams::corners`], in order: per jump the rise,
    /// the fall and (when `w > 0`) the dwell line.
    pub fn laws(&self) -> Vec<MotionLaw> {
        let per_jump: &[MotionLaw] = if self.dwell_fraction > 0.0 {
            &[self.rise_law, self.fall_law, MotionLaw::Line]
        } else {
            &[self.rise_law, self.fall_law]
        };
        per_jump
            .iter()
            .copied()
            .cycle()
            .take(per_jump.len() * self.jumps as usize)
            .collect()
    }

    /// Steepest slope `dh/ds` of the rise and of the fall (as a positive number) at
    /// `pitch_radius` (m), exact: `c_v H / L` with `L` the piece's span on the pitch circle
    /// and `c_v` its law's [`MotionLaw::peak_velocity`] (1 for a line). Before any fillet: a
    /// fillet only rounds the corners of a line, so it does not change its slope.
    pub fn steepest_slopes(&self, pitch_radius: f64) -> (f64, f64) {
        let per = 1.0 / self.jumps as f64;
        let rise = TAU * pitch_radius * (per - self.advance_fraction - self.dwell_fraction);
        let fall = TAU * pitch_radius * self.advance_fraction;
        (
            self.rise_law.peak_velocity() * self.stroke / rise,
            self.fall_law.peak_velocity() * self.stroke / fall,
        )
    }

    /// Sharp corners `(θ, h)` of the law (rad, m): per jump `j`, `(j/k, 0)`,
    /// `(j/k + 1/k − a − w, H)` and `(j/k + 1/k − w, 0)` in revolutions, the last dropped
    /// when `w = 0`.
    pub fn corners(&self) -> Vec<(f64, f64)> {
        let k = self.jumps as f64;
        let (a, w, hh) = (self.advance_fraction, self.dwell_fraction, self.stroke);
        let mut c = Vec::with_capacity(3 * self.jumps as usize);
        for j in 0..self.jumps {
            let j = j as f64;
            c.push((TAU * (j / k), 0.0));
            c.push((TAU * (j / k + 1.0 / k - a - w), hh));
            if w > 0.0 {
                c.push((TAU * (j / k + 1.0 / k - w), 0.0));
            }
        }
        c
    }

    /// Checks every parameter's range.
    pub fn validate(&self) -> Result<(), LawError> {
        let bad = |name, value, rule: &str| {
            Err(LawError::InvalidInput {
                name,
                value,
                rule: rule.into(),
            })
        };
        if self.jumps == 0 {
            return bad("jumps", 0.0, "must be at least 1");
        }
        let per = 1.0 / self.jumps as f64;
        if !(self.stroke.is_finite() && self.stroke > 0.0) {
            return bad("stroke", self.stroke, "must be a finite length above 0");
        }
        if !(self.advance_fraction.is_finite()
            && self.advance_fraction > 0.0
            && self.advance_fraction < per)
        {
            return Err(LawError::InvalidInput {
                name: "advance fraction",
                value: self.advance_fraction,
                rule: format!("must lie in (0, 1/k) = (0, {per:.6}) of a revolution"),
            });
        }
        if !(self.dwell_fraction.is_finite() && self.dwell_fraction >= 0.0) {
            return bad("dwell fraction", self.dwell_fraction, "must be ≥ 0");
        }
        let rise = per - self.advance_fraction - self.dwell_fraction;
        if !(rise > 0.0) {
            return Err(LawError::InvalidInput {
                name: "dwell fraction",
                value: self.dwell_fraction,
                rule: format!(
                    "advance + dwell = {:.6} leaves no rise in a jump of 1/k = {per:.6} revolution",
                    self.advance_fraction + self.dwell_fraction
                ),
            });
        }
        if !(self.blend.is_finite() && self.blend >= 0.0) {
            return bad("blend", self.blend, "must be a finite radius ≥ 0");
        }
        Ok(())
    }
}

impl OscarParams {
    /// The least advance, dwell (unless 0) and rise fraction at `pitch_radius` (m): the
    /// fraction of a revolution whose arc on the pitch circle is
    /// [`crate::GEOMETRY_TOLERANCE`] long, `GEOMETRY_TOLERANCE / (2π r_p)`.
    pub fn min_fraction(pitch_radius: f64) -> f64 {
        GEOMETRY_TOLERANCE / (TAU * pitch_radius)
    }

    /// Refuses a rise, fall or dwell of the computed corners shorter than half the geometry
    /// tolerance (the other half is left to the round-off of the corner angles, so that a
    /// fraction of [`OscarParams::min_fraction`] passes).
    fn check_runs(&self, pitch_radius: f64, corners: &[(f64, f64)]) -> Result<(), LawError> {
        let least = OscarParams::min_fraction(pitch_radius);
        // shown rounded up, so that the value written passes
        let shown = LawError::format_number(least * (1.0 + 1e-5));
        let per = 1.0 / self.jumps as f64;
        let (a, w) = (self.advance_fraction, self.dwell_fraction);
        let len_mm = |run: f64| LawError::format_mm(run * pitch_radius);
        let tol_mm = LawError::format_mm(GEOMETRY_TOLERANCE);
        let r_mm = LawError::format_mm(pitch_radius);
        let n = corners.len();
        let per_jump = if w > 0.0 { 3 } else { 2 };
        // the rule on the fractions as given, then on the corners as computed
        let given = [
            (1, a),
            (2, if w > 0.0 { w } else { f64::INFINITY }),
            (0, per - a - w),
        ]
        .into_iter()
        .find(|&(_, f)| f < least)
        .map(|(kind, f)| (kind, TAU * f));
        let computed = (0..n).find_map(|i| {
            let t1 = if i + 1 < n { corners[i + 1].0 } else { TAU };
            let run = t1 - corners[i].0;
            (run * pitch_radius < 0.5 * GEOMETRY_TOLERANCE).then_some((i % per_jump, run))
        });
        if let Some((kind, run)) = given.or(computed) {
            let err = |parameter, value, rule| {
                Err(LawError::BadParameter {
                    parameter,
                    value,
                    rule,
                })
            };
            return match kind {
                1 => err(
                    Parameter::AdvanceFraction,
                    a,
                    format!(
                        "the fall of a jump spans {} mm of the pitch circle (radius {r_mm} mm), less than the geometry tolerance of {tol_mm} mm, so it cannot be told from a corner: the advance fraction must be at least {shown} at this radius",
                        len_mm(run)
                    ),
                ),
                2 => err(
                    Parameter::DwellFraction,
                    w,
                    format!(
                        "the dwell of a jump spans {} mm of the pitch circle (radius {r_mm} mm), less than the geometry tolerance of {tol_mm} mm, so it cannot be told from a corner: the dwell fraction must be 0 or at least {shown} at this radius",
                        len_mm(run)
                    ),
                ),
                _ => {
                    let (parameter, value) = if a > per - least || w == 0.0 {
                        (Parameter::AdvanceFraction, a)
                    } else {
                        (Parameter::DwellFraction, w)
                    };
                    err(
                        parameter,
                        value,
                        format!(
                            "the rise of a jump spans {} mm of the pitch circle (radius {r_mm} mm), less than the geometry tolerance of {tol_mm} mm: advance + dwell = {} must be at most 1/k − {shown} = {}",
                            len_mm(run),
                            LawError::format_given(a + w),
                            LawError::format_given(per - least * (1.0 + 1e-5))
                        ),
                    )
                }
            };
        }
        Ok(())
    }
}

/// The OSCAR family: `k` identical jumps of a rise (retraction) of `1/k − a − w`, a fall
/// (advance) of `a` and a dwell of `w` per jump, lift 0 → H → 0, one fillet radius at every
/// corner. The rise and fall follow [`OscarParams::rise_law`] and [`OscarParams::fall_law`]
/// (linear by default); θ = 0 is the corner where the dwell ends and the first rise starts.
///
/// With a smooth rise or fall, `blend` is the least radius of curvature (see
/// [`OscarParams::blend`]): a smooth piece whose certified smallest radius is below it is a
/// [`LawError::BadParameter`] naming the advance fraction (fall) or the dwell fraction (rise:
/// its span is what the advance and dwell leave); at a corner between a smooth piece and a
/// sloped line `blend` is the exact fillet tangent to both.
///
/// Each rise, fall and dwell must span at least [`crate::GEOMETRY_TOLERANCE`] of the pitch
/// circle: a shorter run cannot be told from a corner (and a fraction below the round-off of
/// the corner angles drops out of them altogether). [`OscarParams::min_fraction`] is the
/// least fraction that does at `pitch_radius`; a fraction below it is a
/// [`LawError::BadParameter`] naming the advance or the dwell fraction.
pub fn oscar(pitch_radius: f64, p: &OscarParams) -> Result<CamLaw, LawError> {
    p.validate()?;
    let corners = p.corners();
    if pitch_radius.is_finite() && pitch_radius > 0.0 {
        p.check_runs(pitch_radius, &corners)?;
    }
    let fillets = vec![p.blend; corners.len()];
    let law = polyline_with_laws(pitch_radius, &corners, &fillets, &p.laws())?;
    if p.blend > 0.0 {
        p.check_smooth_radii(&law)?;
    }
    Ok(law)
}

impl OscarParams {
    /// Refuses a smooth piece of `law` whose certified smallest radius is below the blend.
    fn check_smooth_radii(&self, law: &CamLaw) -> Result<(), LawError> {
        for g in law.segments() {
            let Segment::Smooth(p) = g else { continue };
            let r = p.piece.min_radius(RADIUS_REL_TOLERANCE);
            if r.lower < self.blend {
                let fall = p.piece.rise() < 0.0;
                let (parameter, value, what) = if fall {
                    (Parameter::AdvanceFraction, self.advance_fraction, "fall")
                } else {
                    (Parameter::DwellFraction, self.dwell_fraction, "rise")
                };
                return Err(LawError::BadParameter {
                    parameter,
                    value,
                    rule: format!(
                        "the {} {what}'s smallest radius of curvature is {} mm (certified at least {} mm), below the blend radius {} mm: lengthen the {what}, lower the stroke or the blend",
                        p.piece.law,
                        LawError::format_mm(r.upper),
                        LawError::format_mm(r.lower),
                        LawError::format_mm(self.blend)
                    ),
                });
            }
        }
        Ok(())
    }
}
