//! Builders: a filleted closed polyline, and the OSCAR family of `k` identical jumps.

use std::f64::consts::TAU;

use crate::error::{LawError, Parameter};
use crate::law::CamLaw;
use crate::smooth::{MotionLaw, RADIUS_REL_TOLERANCE, Smooth, SmoothSpan};
use crate::{Arc, Bend, LiftCurve, Line, Segment};

/// Lines shorter than this (m) left between two fillets that use them up are dropped.
const MIN_LINE: f64 = 1e-13;

/// Fillet radii below this (m, 1 µm) are sharp corners: no cutter or wire makes them, and the
/// tangency of so small an arc cannot be verified to [`crate::TANGENT_TOLERANCE`] in floating
/// point (the slope at its ends is a ratio of differences of ~1e-17 m).
pub const MIN_FILLET_RADIUS: f64 = 1e-6;

#[derive(Clone, Copy)]
struct P {
    s: f64,
    h: f64,
}

struct Fillet {
    t1: P,
    t2: P,
    centre: P,
    radius: f64,
    bend: Bend,
}

/// Every digit of `v` (the shortest text that reads back as `v`), in scientific notation
/// outside `[1e-4, 1e9)`.
fn all_digits(v: f64) -> String {
    if v == 0.0 || (1e-4..1e9).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The fillet of radius `rho` at the corner `c` between the smooth piece `piece` (ending at `c`
/// when `at_end`, else starting there, with a flat end) and a line of slope `m` through `c`:
/// the circle tangent to both, its centre on the piece's exact offset by `δ = ±ρ` (below for a
/// crest, above for a valley) at distance `ρ` from the line on the same side.
///
/// With `n` the line's unit normal towards the centre, `F(σ) = n · (O(σ) − c) − ρ`, `O(σ)` the
/// offset point of `σ`: `F = ρ/√(1 + m²) − ρ < 0` at the corner, and
/// `F′ = (1 + δκ)(m − h′)/(√(1 + m²)√(1 + h′²))` keeps one sign from the corner up to where `h′`
/// reaches `m` (solved on the monotone half of `f′`) or over the whole piece; `F` is bisected
/// there to round-off. Returns the tangent point's `σ`, the centre and the tangent point on the
/// line, or why there is no such fillet.
fn smooth_line_fillet(
    piece: &Smooth,
    at_end: bool,
    c: P,
    m: f64,
    rho: f64,
    crest: bool,
) -> Result<(f64, P, P), String> {
    let delta = if crest { rho } else { -rho };
    piece.check_offset(delta).map_err(|e| {
        format!(
            "the fillet does not fit the {} piece's curvature ({e})",
            piece.law
        )
    })?;
    let w = m.hypot(1.0);
    let n = if crest {
        (m / w, -1.0 / w)
    } else {
        (-m / w, 1.0 / w)
    };
    let f = |sigma: f64| {
        let (x, y) = piece.offset_point(sigma, delta);
        n.0 * (x - c.s) + n.1 * (y - c.h) - rho
    };
    let len = piece.s1 - piece.s0;
    let far = if (piece.rise() > 0.0) != (m > 0.0) || m.abs() >= piece.steepest_slope() {
        if at_end { piece.s0 } else { piece.s1 }
    } else {
        let target = m.abs() * len / piece.rise().abs();
        let (mut lo, mut hi) = if at_end { (0.5, 1.0) } else { (0.0, 0.5) };
        for _ in 0..200 {
            let u = 0.5 * (lo + hi);
            if u <= lo || u >= hi {
                break;
            }
            if (piece.law.eval(u).f1 > target) == at_end {
                lo = u;
            } else {
                hi = u;
            }
        }
        piece.s0 + 0.5 * (lo + hi) * len
    };
    let near = if at_end { piece.s1 } else { piece.s0 };
    if !(f(far) > 0.0) {
        return Err(format!(
            "the fillet is too large for the {} piece: it would reach past where the piece is as steep as the line",
            piece.law
        ));
    }
    let (mut a, mut b) = (near, far); // F(a) < 0 < F(b)
    for _ in 0..200 {
        let x = 0.5 * (a + b);
        if x == a || x == b {
            break;
        }
        if f(x) < 0.0 {
            a = x;
        } else {
            b = x;
        }
    }
    let sigma = 0.5 * (a + b);
    let (ox, oy) = piece.offset_point(sigma, delta);
    let foot = P {
        s: ox - rho * n.0,
        h: oy - rho * n.1,
    };
    Ok((sigma, P { s: ox, h: oy }, foot))
}

/// A closed polyline law with a tangent circular fillet at each corner.
///
/// `corners` are `(θ, h)` in rad and m: the first at θ = 0, θ strictly increasing and below
/// 2π, `h ≥ 0`; the law closes from the last corner back to `(2π, h_0)`. `fillets` holds one
/// radius per corner, m, in the developed plane of `pitch_radius` (0, or anything below
/// [`MIN_FILLET_RADIUS`], = sharp corner). Each
/// fillet is the circle tangent to both lines at the corner, solved exactly; a fillet that
/// does not fit on its lines (together with the fillet at the other end of the line) is a
/// [`LawError::FilletTooLarge`] naming both corners and the excess.
pub fn polyline(
    pitch_radius: f64,
    corners: &[(f64, f64)],
    fillets: &[f64],
) -> Result<CamLaw, LawError> {
    polyline_with_laws(
        pitch_radius,
        corners,
        fillets,
        &vec![MotionLaw::Line; corners.len()],
    )
}

/// A closed polyline law whose pieces follow motion laws: piece `i` runs from corner `i` to
/// corner `i + 1` (the last closes to `(2π, h_0)`) as `laws[i]`, one law per corner.
///
/// [`MotionLaw::Line`] is the straight line of [`polyline`] (which is this builder with every
/// piece a line); any other law is the [`Smooth`] piece from one corner to the next, with zero
/// slope at both ends (a piece between equal heights is a dwell line). Fillets as in
/// [`polyline`], with these rules at a corner next to a smooth piece:
///
/// - A smooth piece meets a dwell or another smooth piece with no kink (both slopes are 0):
///   the corner is tangent, needs no fillet, and its fillet radius is ignored.
/// - A smooth piece meeting a sloped line makes a *slope corner* (a kink from 0 to the line's
///   slope). Its fillet is the circle tangent to the line and to the smooth curve, solved to
///   round-off: its centre lies on the curve's exact offset by the radius and at the radius
///   from the line (bisection where that distance is monotone, see `smooth_line_fillet`); the
///   smooth piece keeps its closed form and is clipped at the tangent point
///   ([`SmoothSpan`]). Refused with a [`LawError::BadCorner`] naming the corner when the
///   radius exceeds the piece's certified smallest radius on that side, reaches past where the
///   piece is as steep as the line, or overlaps the fillet at the piece's other end; a fillet
///   too long for the line is a [`LawError::FilletTooLarge`] as in [`polyline`]. A radius 0
///   (or below [`MIN_FILLET_RADIUS`]) leaves the corner sharp in [`CamLaw::corners`].
pub fn polyline_with_laws(
    pitch_radius: f64,
    corners: &[(f64, f64)],
    fillets: &[f64],
    laws: &[MotionLaw],
) -> Result<CamLaw, LawError> {
    if !(pitch_radius.is_finite() && pitch_radius > 0.0) {
        return Err(LawError::InvalidInput {
            name: "pitch radius",
            value: pitch_radius,
            rule: "must be a finite length above 0".into(),
        });
    }
    let m = corners.len();
    if m < 2 {
        return Err(LawError::BadCorner {
            corner: m,
            rule: "a closed polyline needs at least 2 corners".into(),
        });
    }
    if fillets.len() != m {
        return Err(LawError::InvalidInput {
            name: "fillet radii",
            value: fillets.len() as f64,
            rule: format!("there must be one fillet radius per corner ({m})"),
        });
    }
    for (i, &(t, h)) in corners.iter().enumerate() {
        let bad = |rule: String| Err(LawError::BadCorner { corner: i, rule });
        if !t.is_finite() || !h.is_finite() {
            return bad("θ and h must be finite numbers".into());
        }
        if i == 0 && t != 0.0 {
            return bad(format!(
                "the first corner must be at θ = 0, not {:.6}°",
                t.to_degrees()
            ));
        }
        if i > 0 && t <= corners[i - 1].0 {
            let prev = corners[i - 1].0;
            return bad(if t == prev {
                format!(
                    "θ must increase strictly: θ = {}° coincides with corner {}'s θ (they are one number in radians)",
                    all_digits(t.to_degrees()),
                    i - 1
                )
            } else {
                format!(
                    "θ must increase strictly: θ = {}° follows corner {}'s θ = {}°, {}° before it",
                    all_digits(t.to_degrees()),
                    i - 1,
                    all_digits(prev.to_degrees()),
                    LawError::format_number((prev - t).to_degrees())
                )
            });
        }
        if t >= TAU {
            return bad(format!("θ = {:.6}° must be below 360°", t.to_degrees()));
        }
        if h < 0.0 {
            return bad(format!(
                "lift h = {} mm must not be negative",
                LawError::format_mm(h)
            ));
        }
    }
    if laws.len() != m {
        return Err(LawError::InvalidInput {
            name: "motion laws",
            value: laws.len() as f64,
            rule: format!("there must be one motion law per piece, i.e. per corner ({m})"),
        });
    }
    for (i, &r) in fillets.iter().enumerate() {
        if !(r.is_finite() && r >= 0.0) {
            return Err(LawError::BadCorner {
                corner: i,
                rule: format!(
                    "fillet radius {} mm must be a finite length ≥ 0",
                    LawError::format_mm(r)
                ),
            });
        }
    }
    let len = TAU * pitch_radius;
    let pts: Vec<P> = corners
        .iter()
        .map(|&(t, h)| P {
            s: t * pitch_radius,
            h,
        })
        .collect();
    let at = |i: isize| -> P {
        let mi = m as isize;
        let k = i.rem_euclid(mi) as usize;
        let wraps = i.div_euclid(mi) as f64;
        P {
            s: pts[k].s + wraps * len,
            h: pts[k].h,
        }
    };
    let unit = |a: P, b: P| {
        let (ds, dh) = (b.s - a.s, b.h - a.h);
        let l = ds.hypot(dh);
        (ds / l, dh / l, l)
    };
    // A smooth piece between two corners of different heights; a line otherwise.
    let smooth = |i: usize| laws[i].has_flat_ends() && at(i as isize).h != at(i as isize + 1).h;
    // Tangent length and fillet at every corner.
    // tangent lengths along the line after (`out`) and before (`into`) each corner
    let mut tangent_out = vec![0.0; m];
    let mut tangent_in = vec![0.0; m];
    let mut arcs: Vec<Option<Fillet>> = Vec::with_capacity(m);
    for i in 0..m {
        let (p, prev, next) = (at(i as isize), at(i as isize - 1), at(i as isize + 1));
        let (into, out) = ((i + m - 1) % m, i);
        // the direction of a smooth piece at its ends is horizontal
        let (ax, ay) = if smooth(into) {
            (1.0, 0.0)
        } else {
            let (x, y, _) = unit(prev, p);
            (x, y)
        };
        let (bx, by) = if smooth(out) {
            (1.0, 0.0)
        } else {
            let (x, y, _) = unit(p, next);
            (x, y)
        };
        let turn = (ax * by - ay * bx).atan2(ax * bx + ay * by);
        let rho = fillets[i];
        if rho < MIN_FILLET_RADIUS || turn.abs() < 1e-15 {
            arcs.push(None);
            continue;
        }
        if smooth(into) || smooth(out) {
            // a slope corner: the circle tangent to the line and the smooth curve
            let at_end = smooth(into);
            let (a, b) = if at_end { (prev, p) } else { (p, next) };
            let which = if at_end { into } else { out };
            let piece =
                Smooth::new(a.s, a.h, b.s, b.h, laws[which]).map_err(|e| LawError::BadCorner {
                    corner: i,
                    rule: format!("the {} piece {which}: {e}", laws[which]),
                })?;
            let slope = if at_end { by / bx } else { ay / ax };
            let crest = turn < 0.0;
            let (sigma, centre, foot) = smooth_line_fillet(&piece, at_end, p, slope, rho, crest)
                .map_err(|why| LawError::BadCorner {
                    corner: i,
                    rule: format!(
                        "fillet radius {} mm at the slope corner between the {} piece {which} and the line: {why}",
                        LawError::format_mm(rho),
                        laws[which]
                    ),
                })?;
            let on_curve = P {
                s: sigma,
                h: piece.h(sigma),
            };
            let t_line = (foot.s - p.s).hypot(foot.h - p.h);
            let (t1, t2) = if at_end {
                tangent_out[i] = t_line;
                (on_curve, foot)
            } else {
                tangent_in[i] = t_line;
                (foot, on_curve)
            };
            arcs.push(Some(Fillet {
                t1,
                t2,
                centre,
                radius: rho,
                bend: if crest { Bend::Convex } else { Bend::Concave },
            }));
            continue;
        }
        let t = rho * (0.5 * turn.abs()).tan();
        tangent_out[i] = t;
        tangent_in[i] = t;
        let t1 = P {
            s: p.s - t * ax,
            h: p.h - t * ay,
        };
        let t2 = P {
            s: p.s + t * bx,
            h: p.h + t * by,
        };
        // centre on the inner side: left normal for a left turn (valley), right for a crest
        let (nx, ny, bend) = if turn > 0.0 {
            (-ay, ax, Bend::Concave)
        } else {
            (ay, -ax, Bend::Convex)
        };
        let centre = P {
            s: t1.s + rho * nx,
            h: t1.h + rho * ny,
        };
        arcs.push(Some(Fillet {
            t1,
            t2,
            centre,
            radius: rho,
            bend,
        }));
    }
    // Fillets must fit on the line between consecutive corners, and on a smooth piece the two
    // fillets' tangent points must stay in order.
    for i in 0..m {
        let j = (i + 1) % m;
        if smooth(i) {
            let a = arcs[i].as_ref().map_or(pts[i].s, |f| f.t2.s);
            let wrap = if j == 0 { len } else { 0.0 };
            let b = arcs[j]
                .as_ref()
                .map_or(at(i as isize + 1).s, |f| f.t1.s + wrap);
            if !(b - a > MIN_LINE) {
                return Err(LawError::BadCorner {
                    corner: j,
                    rule: format!(
                        "the fillets at corners {i} and {j} overlap on the {} piece between them: make them smaller",
                        laws[i]
                    ),
                });
            }
            continue;
        }
        let (_, _, l) = unit(at(i as isize), at(i as isize + 1));
        let need = tangent_out[i] + tangent_in[j];
        if need > l * (1.0 + 1e-12) + 1e-15 {
            let f = l / need;
            return Err(LawError::FilletTooLarge {
                first: i,
                first_theta_deg: corners[i].0.to_degrees(),
                first_radius_mm: fillets[i] * 1e3,
                second: j,
                second_theta_deg: corners[j].0.to_degrees(),
                second_radius_mm: fillets[j] * 1e3,
                needed_mm: need * 1e3,
                available_mm: l * 1e3,
                over_mm: (need - l) * 1e3,
                first_fit_mm: fillets[i] * f * 1e3,
                second_fit_mm: fillets[j] * f * 1e3,
            });
        }
    }
    let arc_of = |f: &Fillet| Arc::new(f.centre.s, f.centre.h, f.radius, f.t1.s, f.t2.s, f.bend);
    let mut segs = Vec::with_capacity(2 * m + 1);
    // corner 0 straddles θ = 0: its fillet is split, the part after 0 first, the rest last.
    if let Some(f) = &arcs[0] {
        let a = arc_of(f);
        segs.push(Segment::Arc(Arc { s0: 0.0, ..a }));
    }
    for i in 0..m {
        if i > 0
            && let Some(f) = &arcs[i]
        {
            segs.push(Segment::Arc(arc_of(f)));
        }
        let start = arcs[i].as_ref().map_or(pts[i], |f| f.t2);
        let end = if i + 1 < m {
            arcs[i + 1].as_ref().map_or(pts[i + 1], |f| f.t1)
        } else {
            arcs[0].as_ref().map_or(
                P {
                    s: len,
                    h: pts[0].h,
                },
                |f| P {
                    s: f.t1.s + len,
                    h: f.t1.h,
                },
            )
        };
        if smooth(i) {
            // the whole piece from corner to corner, clipped to the fillets' tangent points
            let (c0, c1) = (at(i as isize), at(i as isize + 1));
            let piece =
                Smooth::new(c0.s, c0.h, c1.s, c1.h, laws[i]).map_err(|e| LawError::BadCorner {
                    corner: i,
                    rule: format!("the {} piece from here: {e}", laws[i]),
                })?;
            segs.push(Segment::Smooth(SmoothSpan {
                s0: start.s,
                s1: end.s,
                ..SmoothSpan::new(piece)
            }));
        } else if end.s - start.s > MIN_LINE {
            segs.push(Segment::Line(Line::new(start.s, start.h, end.s, end.h)));
        }
    }
    if let Some(f) = &arcs[0] {
        let a = arc_of(f).shifted(len);
        segs.push(Segment::Arc(Arc { s1: len, ..a }));
    }
    CamLaw::new(pitch_radius, segs)
}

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
    /// smallest radius ([`Smooth::min_radius`]) must be at least `blend`; where a smooth piece
    /// meets a dwell or another smooth piece it needs no fillet.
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
        crate::GEOMETRY_TOLERANCE / (TAU * pitch_radius)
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
        let tol_mm = LawError::format_mm(crate::GEOMETRY_TOLERANCE);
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
            (run * pitch_radius < 0.5 * crate::GEOMETRY_TOLERANCE).then_some((i % per_jump, run))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::LiftCurve;
    use approx::assert_relative_eq;

    const R: f64 = 0.010;

    #[test]
    fn polyline_sharp_triangle_exact() {
        let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.0]).unwrap();
        assert_eq!(law.segments().len(), 2);
        assert_relative_eq!(law.h(1.5), 0.005, epsilon = 1e-15);
        assert_relative_eq!(law.dh_dtheta(1.0), 0.01 / 3.0, epsilon = 1e-15);
    }

    #[test]
    fn polyline_fillet_is_tangent_with_right_radius() {
        let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.002, 0.001]).unwrap();
        // corner 0 is split across θ = 0: arc, line, arc, line, arc
        assert_eq!(law.segments().len(), 5);
        let mut arcs = 0;
        for g in law.segments() {
            if let Segment::Arc(a) = g {
                arcs += 1;
                // the centre is at distance R from both adjacent lines
                assert!(a.radius == 0.002 || a.radius == 0.001);
            }
        }
        assert_eq!(arcs, 3);
        assert!(law.corners().is_empty(), "every corner filleted");
        // the crest arc apex lies below the sharp corner
        let (_, hi) = law.lift_range();
        assert!(hi < 0.01 && hi > 0.0099);
    }

    #[test]
    fn polyline_fillet_centre_distance_to_lines() {
        // one corner at (θ=3, h=10 mm); line from origin and line to (2π·R, 0)
        let law = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.002]).unwrap();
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
        let dist = |s0: f64, h0: f64, s1: f64, h1: f64| {
            let (ds, dh) = (s1 - s0, h1 - h0);
            ((a.cs - s0) * dh - (a.ch - h0) * ds).abs() / ds.hypot(dh)
        };
        assert_relative_eq!(dist(0.0, 0.0, 3.0 * R, 0.01), 0.002, epsilon = 1e-15);
        assert_relative_eq!(dist(3.0 * R, 0.01, TAU * R, 0.0), 0.002, epsilon = 1e-15);
        assert_eq!(a.bend, Bend::Convex);
    }

    #[test]
    fn polyline_fillet_too_large_names_corners() {
        let err = polyline(
            R,
            &[(0.0, 0.0), (0.1, 0.001), (3.0, 0.01)],
            &[0.0, 0.05, 0.05],
        )
        .unwrap_err();
        match err {
            LawError::FilletTooLarge {
                first,
                second,
                over_mm,
                first_fit_mm,
                ..
            } => {
                assert_eq!((first, second), (0, 1));
                assert!(over_mm > 0.0);
                assert!(first_fit_mm == 0.0);
            }
            e => panic!("wrong error {e}"),
        }
        // the suggested radii fit
        if let Err(LawError::FilletTooLarge {
            first_fit_mm,
            second_fit_mm,
            ..
        }) = polyline(
            R,
            &[(0.0, 0.0), (2.0, 0.01), (2.1, 0.0)],
            &[0.0, 0.01, 0.01],
        ) {
            let ok = polyline(
                R,
                &[(0.0, 0.0), (2.0, 0.01), (2.1, 0.0)],
                &[
                    0.0,
                    first_fit_mm * 1e-3 * 0.999,
                    second_fit_mm * 1e-3 * 0.999,
                ],
            );
            assert!(ok.is_ok(), "{ok:?}");
        } else {
            panic!("expected a fillet error");
        }
    }

    #[test]
    fn polyline_rejects_bad_corners() {
        assert!(matches!(
            polyline(R, &[(0.1, 0.0), (1.0, 0.01)], &[0.0; 2]),
            Err(LawError::BadCorner { corner: 0, .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0), (0.0, 0.01)], &[0.0; 2]),
            Err(LawError::BadCorner { corner: 1, .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0), (7.0, 0.01)], &[0.0; 2]),
            Err(LawError::BadCorner { corner: 1, .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0), (1.0, -0.01)], &[0.0; 2]),
            Err(LawError::BadCorner { corner: 1, .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0)], &[0.0]),
            Err(LawError::BadCorner { .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0), (1.0, 0.01)], &[0.0]),
            Err(LawError::InvalidInput { .. })
        ));
        assert!(matches!(
            polyline(R, &[(0.0, 0.0), (1.0, 0.01)], &[0.0, -1.0]),
            Err(LawError::BadCorner { corner: 1, .. })
        ));
    }

    /// Issue 10.6: corners one ulp apart were "0.000000° follows 0.000000°".
    #[test]
    fn polyline_close_corners_show_their_difference() {
        let t = 0.5_f64;
        let next = f64::from_bits(t.to_bits() + 1);
        let e = polyline(R, &[(0.0, 0.0), (next, 0.01), (t, 0.0)], &[0.0; 3]).unwrap_err();
        let msg = e.to_string();
        let (a, b) = (all_digits(next.to_degrees()), all_digits(t.to_degrees()));
        assert_ne!(a, b);
        assert!(msg.contains(&a) && msg.contains(&b), "{msg}");
        let e = polyline(R, &[(0.0, 0.0), (t, 0.01), (t, 0.0)], &[0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("coincides with corner 1"), "{e}");
    }

    fn fraction_error(p: &OscarParams) -> Option<Parameter> {
        match oscar(R, p) {
            Err(LawError::BadParameter { parameter, .. }) => Some(parameter),
            Ok(_) => None,
            Err(e) => panic!("{p:?}: not a parameter error: {e}"),
        }
    }

    /// Issue 10.6: fractions too small for distinct corners gave messages about corners
    /// (θ = 360°) or joints (a lift jump of 10 mm) that the user never wrote.
    #[test]
    fn oscar_refuses_fractions_below_the_geometry_tolerance() {
        let least = OscarParams::min_fraction(R);
        for k in [1u32, 2, 7, 360] {
            let per = 1.0 / k as f64;
            let ok = OscarParams {
                advance_fraction: 0.3 * per,
                dwell_fraction: 0.0,
                ..OscarParams::paper(k, 0.0)
            };
            for w in [1e-300, 1e-20, 1e-17, 1e-12, 0.9 * least] {
                let p = OscarParams {
                    dwell_fraction: w,
                    ..ok
                };
                assert_eq!(
                    fraction_error(&p),
                    Some(Parameter::DwellFraction),
                    "k {k}, w {w:e}"
                );
            }
            for a in [
                1e-300,
                1e-17,
                1e-12,
                0.9 * least,
                per - 1e-14,
                per - 0.9 * least,
            ] {
                let p = OscarParams {
                    advance_fraction: a,
                    ..ok
                };
                assert_eq!(
                    fraction_error(&p),
                    Some(Parameter::AdvanceFraction),
                    "k {k}, a {a:e}"
                );
            }
            // a dwell that leaves no room for the rise names the dwell
            let p = OscarParams {
                dwell_fraction: per - 0.3 * per - 0.5 * least,
                ..ok
            };
            assert_eq!(fraction_error(&p), Some(Parameter::DwellFraction), "k {k}");
            // the least fraction shown in the message passes
            let shown = least * (1.0 + 1e-5);
            for p in [
                OscarParams {
                    advance_fraction: shown,
                    ..ok
                },
                OscarParams {
                    dwell_fraction: shown,
                    ..ok
                },
                OscarParams {
                    advance_fraction: per - shown,
                    ..ok
                },
            ] {
                assert_eq!(fraction_error(&p), None, "{p:?}");
            }
        }
        let e = oscar(
            R,
            &OscarParams {
                advance_fraction: 1e-12,
                ..OscarParams::paper(1, 0.0)
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("advance fraction = 1e-12: the fall of a jump spans")
                && e.contains("must be at least 1.59157e-8"),
            "{e}"
        );
    }

    #[test]
    fn oscar_sharp_law_matches_definition() {
        let p = OscarParams {
            jumps: 2,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.01,
            blend: 0.0,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        };
        let law = oscar(R, &p).unwrap();
        assert_eq!(law.segments().len(), 6);
        let d = law.duty();
        assert_relative_eq!(d.retract, 2.0 * (0.5 - 0.085 - 0.01), epsilon = 1e-12);
        assert_relative_eq!(d.advance, 0.17, epsilon = 1e-12);
        assert_relative_eq!(d.dwell, 0.02, epsilon = 1e-12);
        assert_relative_eq!(law.stroke(), 0.01, epsilon = 1e-15);
        // the top of the first rise
        assert_relative_eq!(law.h(TAU * (0.5 - 0.095)), 0.01, epsilon = 1e-15);
        // w = 0 drops the closing corner
        let p0 = OscarParams {
            dwell_fraction: 0.0,
            ..p
        };
        assert_eq!(p0.corners().len(), 4);
        assert_eq!(oscar(R, &p0).unwrap().segments().len(), 4);
    }

    #[test]
    fn oscar_blended_law_is_tangent_everywhere() {
        let p = OscarParams::paper(3, 0.0002);
        let law = oscar(R, &p).unwrap();
        assert!(law.corners().is_empty());
        for w in law.segments().windows(2) {
            assert_relative_eq!(w[0].end(), w[1].start(), epsilon = 1e-12);
            assert_relative_eq!(w[0].h_end(), w[1].h_start(), epsilon = 1e-12);
            assert_relative_eq!(
                w[0].dh(w[0].end()).atan(),
                w[1].dh(w[1].start()).atan(),
                epsilon = 1e-9
            );
        }
    }

    #[test]
    fn oscar_small_fillets_on_steep_falls_are_tangent() {
        // slopes of ~160 with a 1 µm fillet: the arc ends' round-off is allowed for
        for (k, a) in [(1u32, 0.002), (360, 0.001)] {
            let p = OscarParams {
                jumps: k,
                stroke: 0.01,
                advance_fraction: a,
                dwell_fraction: 0.0,
                blend: 1e-6,
                rise_law: crate::MotionLaw::Line,
                fall_law: crate::MotionLaw::Line,
            };
            let law = oscar(R, &p).unwrap_or_else(|e| panic!("k = {k}: {e}"));
            assert!(law.corners().is_empty());
        }
    }

    #[test]
    fn polyline_with_line_laws_is_polyline() {
        let c = [(0.0, 0.0), (2.0, 0.01), (3.0, 0.002)];
        let f = [0.001, 0.002, 0.0005];
        assert_eq!(
            polyline_with_laws(R, &c, &f, &[MotionLaw::Line; 3]).unwrap(),
            polyline(R, &c, &f).unwrap()
        );
        assert!(matches!(
            polyline_with_laws(R, &c, &f, &[MotionLaw::Line; 2]),
            Err(LawError::InvalidInput { .. })
        ));
    }

    #[test]
    fn polyline_smooth_pieces_run_corner_to_corner() {
        // smooth rise, dwell, smooth fall, dwell: every corner tangent, fillets ignored
        let c = [(0.0, 0.0), (2.0, 0.01), (3.0, 0.01), (4.0, 0.0)];
        let laws = [
            MotionLaw::Poly345,
            MotionLaw::Line,
            MotionLaw::Cycloidal,
            MotionLaw::Line,
        ];
        let law = polyline_with_laws(R, &c, &[0.001; 4], &laws).unwrap();
        assert!(law.corners().is_empty());
        assert_eq!(law.segments().len(), 4);
        let d = law.duty();
        assert_relative_eq!(d.retract, 2.0 / TAU, epsilon = 1e-15);
        assert_relative_eq!(d.advance, 1.0 / TAU, epsilon = 1e-15);
        // steepest fall c_v Δh / Δs, rise likewise
        assert_relative_eq!(
            law.max_fall_angle(R).tan(),
            2.0 * 0.01 / R,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            law.max_rise_angle(R).tan(),
            1.875 * 0.01 / (2.0 * R),
            max_relative = 1e-14
        );
        assert_relative_eq!(law.h(1.0), 0.005, epsilon = 1e-15);
    }

    #[test]
    fn polyline_slope_corner_next_to_a_smooth_piece() {
        // smooth rise into a sloped line fall: a sharp crest corner at corner 1, a sharp
        // valley at corner 0 (the fall line meets the rise's flat start)
        let c = [(0.0, 0.0), (4.0, 0.01)];
        let laws = [MotionLaw::Cycloidal, MotionLaw::Line];
        let law = polyline_with_laws(R, &c, &[0.0; 2], &laws).unwrap();
        assert_eq!(law.corners().len(), 2);
        assert!(law.corners()[1].is_convex());
        assert_eq!(law.corners()[1].slope_in, 0.0);
        // below the fillet threshold is sharp
        assert_eq!(
            polyline_with_laws(R, &c, &[1e-7, 1e-7], &laws)
                .unwrap()
                .corners()
                .len(),
            2
        );
        // the exact fillets: tangent to the line and the curve, at their radius from both
        for f in [[0.0, 0.001], [0.0005, 0.002], [0.003, 0.0002]] {
            let law = polyline_with_laws(R, &c, &f, &laws).unwrap();
            assert_eq!(law.corners().len(), usize::from(f[0] == 0.0));
            let rise = Smooth::new(0.0, 0.0, 4.0 * R, 0.01, MotionLaw::Cycloidal).unwrap();
            let fall = Line::new(4.0 * R, 0.01, TAU * R, 0.0);
            for g in law.segments() {
                let Segment::Arc(a) = g else { continue };
                assert!(a.radius == f[0] || a.radius == f[1]);
                // the centre of the fillet split at θ = 0 may lie a period on: both copies
                let (ns, nh) = fall.down_normal();
                let to_line = [0.0, -TAU * R]
                    .map(|w| {
                        let l = fall.shifted(w);
                        ((l.s0 - a.cs) * ns + (l.h0 - a.ch) * nh).abs()
                    })
                    .into_iter()
                    .fold(f64::INFINITY, f64::min);
                assert_relative_eq!(to_line, a.radius, max_relative = 1e-9);
                let to_curve = (0..=200_000)
                    .map(|k| 4.0 * R * k as f64 / 200_000.0)
                    .flat_map(|s| [0.0, TAU * R].map(|w| (s + w - a.cs).hypot(rise.h(s) - a.ch)))
                    .fold(f64::INFINITY, f64::min);
                assert_relative_eq!(to_curve, a.radius, max_relative = 1e-6);
            }
            // the rise keeps its closed form on its clip
            let span = law
                .segments()
                .iter()
                .find_map(|g| match g {
                    Segment::Smooth(p) => Some(*p),
                    _ => None,
                })
                .unwrap();
            assert_eq!(span.piece, rise);
            assert!(span.s0 >= 0.0 && span.s1 < 4.0 * R);
        }
        // larger than the curve allows at the crest: refused naming the corner
        let rmin = Smooth::new(0.0, 0.0, 4.0 * R, 0.01, MotionLaw::Cycloidal)
            .unwrap()
            .min_radius(RADIUS_REL_TOLERANCE)
            .lower;
        let e = polyline_with_laws(R, &c, &[0.0, 1.1 * rmin], &laws).unwrap_err();
        assert!(matches!(e, LawError::BadCorner { corner: 1, .. }), "{e}");
        assert!(e.to_string().contains("cycloidal piece 0"), "{e}");
    }

    #[test]
    fn oscar_smooth_rise_and_fall() {
        for (rise, fall) in [
            (MotionLaw::Cycloidal, MotionLaw::Cycloidal),
            (MotionLaw::Poly4567, MotionLaw::ModifiedSine),
            (MotionLaw::ModifiedTrapezoid, MotionLaw::Harmonic),
        ] {
            for w in [0.0, 0.02] {
                let p = OscarParams {
                    rise_law: rise,
                    fall_law: fall,
                    dwell_fraction: w,
                    ..OscarParams::paper(2, 0.0)
                };
                let law = oscar(R, &p).unwrap();
                assert!(law.corners().is_empty(), "{rise} {fall} {w}");
                let d = law.duty();
                assert_relative_eq!(d.advance, 2.0 * 0.085, epsilon = 1e-14);
                assert_relative_eq!(d.dwell, 2.0 * w, epsilon = 1e-14);
                let (sr, sf) = p.steepest_slopes(R);
                assert_relative_eq!(law.max_fall_angle(R).tan(), sf, max_relative = 1e-14);
                assert_relative_eq!(law.max_rise_angle(R).tan(), sr, max_relative = 1e-14);
                assert_relative_eq!(
                    sf,
                    fall.peak_velocity() * 0.01 / (TAU * R * 0.085),
                    max_relative = 1e-15
                );
                // blend bounds the smallest radius of curvature
                let rmin = law.radii().min_convex.unwrap();
                let fine = OscarParams {
                    blend: 0.99 * rmin,
                    ..p
                };
                assert_eq!(oscar(R, &fine).unwrap(), law);
                let coarse = OscarParams {
                    blend: 1.01 * rmin,
                    ..p
                };
                assert!(matches!(
                    oscar(R, &coarse),
                    Err(LawError::BadParameter { .. })
                ));
            }
        }
        // a smooth rise meeting a line fall: sharp, or filleted exactly
        let p = OscarParams {
            rise_law: MotionLaw::Cycloidal,
            ..OscarParams::paper(1, 0.0)
        };
        assert_eq!(oscar(R, &p).unwrap().corners().len(), 2);
        let blended = oscar(R, &OscarParams { blend: 2e-4, ..p }).unwrap();
        assert!(blended.corners().is_empty());
        assert_eq!(blended.radii().min_convex, Some(2e-4));
        // the fillets' falling parts lengthen the advance a little, as with lines
        let adv = blended.duty().advance;
        assert!(adv > 0.085 && adv < 0.09, "{adv}");
    }

    #[test]
    fn oscar_rejects_out_of_range() {
        let ok = OscarParams {
            jumps: 1,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.0,
            blend: 0.0,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        };
        assert!(oscar(R, &OscarParams { jumps: 0, ..ok }).is_err());
        assert!(
            oscar(
                R,
                &OscarParams {
                    advance_fraction: 1.2,
                    ..ok
                }
            )
            .is_err()
        );
        assert!(
            oscar(
                R,
                &OscarParams {
                    advance_fraction: 0.0,
                    ..ok
                }
            )
            .is_err()
        );
        assert!(
            oscar(
                R,
                &OscarParams {
                    dwell_fraction: 0.95,
                    ..ok
                }
            )
            .is_err()
        );
        assert!(oscar(R, &OscarParams { stroke: -1.0, ..ok }).is_err());
        assert!(
            oscar(
                R,
                &OscarParams {
                    blend: f64::NAN,
                    ..ok
                }
            )
            .is_err()
        );
        assert!(matches!(
            oscar(R, &OscarParams { blend: 0.5, ..ok }),
            Err(LawError::FilletTooLarge { .. })
        ));
    }
}
