//! Builders: a filleted closed polyline, and the OSCAR family of `k` identical jumps.

use std::f64::consts::TAU;

use crate::arc::{Arc, Bend};
use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::law::CamLaw;
use crate::line::Line;
use crate::segment::Segment;
use crate::smooth::{MotionLaw, Smooth, SmoothSpan};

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

mod oscar;
#[cfg(test)]
mod tests;

pub use oscar::{OscarParams, oscar};
