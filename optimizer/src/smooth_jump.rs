//! The convex core of the oscar family when its rise or fall follows a smooth motion law: one
//! jump of a dwell `Lw`, a rise `Lr` and a fall `Lf` of height `H` (mm, developed plane),
//! solved in closed form.
//!
//! A smooth piece runs from corner to corner with no fillet (it meets a dwell or another
//! smooth piece tangentially; a line next to it meets it at a slope corner, whose exact fillet
//! `solve_mixed` adds, with the line's valley fillet, when `min_blend > 0` or there is a
//! tip). With the slope factors `c_f`, `c_r` ([`camdesign::MotionLaw::peak_velocity`], 1 for
//! a line) the rows are those of the lines' LP without fillets:
//!
//! - `period`: `Lw + Lr + Lf = P`; `stroke`: `H` exact or in `[H_min, H_max]`;
//! - `max_fall_angle_deg`: `c_f H ≤ r m_f Lf` (`r ≤ 1` the outer layer's shape);
//!   `max_rise_angle_deg`: `c_r H ≤ m_r Lr`; `min_dwell_fraction`: `Lw ≥ W`;
//! - `min_blend_mm` and the follower tip radius: the certified smallest radius of curvature
//!   ([`Smooth::min_radius`]'s lower bound) of each smooth piece at least `min_blend` and above
//!   the tip radius plus its margin (`min_crest`) — not linear, but a piece's radius grows
//!   with its length at a fixed height, so it is a lower bound on `Lf` (and `Lr`) found by
//!   bisection.
//!
//! `Δd = (Lr − Lf)/P` grows as `Lf` and `Lw` shrink and `Lr` takes the rest, and every lower
//! bound on `Lf` grows with `H`: the optimum is `H = H_min`, `Lw = W`, `Lf` its least value,
//! `Lr = P − W − Lf`, feasible when `Lr` meets its own bounds. The duals (`d Δd / d b` of each
//! row written `a·x ≤ b`, as the lines' LP gives them) are closed form where the slope binds
//! and central differences of the bisection where the radius does.
//!
//! The radius's growth with the length is what the bisection assumes (it holds for every law
//! at the slopes a cam uses; the verification checks the certified radius of the result, so a
//! law where it failed would give a conservative fall, never an unverified one).

use camdesign::Smooth;
use camdesign::smooth::RADIUS_REL_TOLERANCE;

use crate::lp::{Angles, JumpLp, JumpSolution, LpOutcome, RowKind};
use crate::problem::JumpLaws;

/// Bisection steps on a length (mm): to the last bits of a double.
const BISECTION_STEPS: usize = 200;
/// Relative step of the central differences of the radius-bound duals.
const FD_STEP: f64 = 1e-6;

/// The least radius the smooth pieces must reach: `min_blend` (≥) and the tip radius (>).
#[derive(Debug, Clone, Copy)]
struct RadiusNeed {
    blend: f64,
    tip: f64,
}

impl RadiusNeed {
    fn any(&self) -> bool {
        self.blend > 0.0 || self.tip > 0.0
    }

    /// True when a smooth piece of `law` over `length` and `height` (mm) has a certified
    /// smallest radius meeting the need.
    fn met(&self, law: camdesign::MotionLaw, length: f64, height: f64) -> bool {
        if !law.has_flat_ends() || !self.any() {
            return true;
        }
        let Ok(piece) = Smooth::new(0.0, 0.0, length, height, law) else {
            return false;
        };
        let r = piece.min_radius(RADIUS_REL_TOLERANCE).lower;
        r >= self.blend && (self.tip == 0.0 || r > self.tip)
    }

    /// The row kind that binds: the tip radius where it is the larger need.
    fn kind(&self) -> RowKind {
        if self.tip > self.blend {
            RowKind::TipRadius
        } else {
            RowKind::MinBlend
        }
    }
}

/// The least length in `[lo, hi]` (mm) at which `ok` holds, by bisection, given `ok(hi)`.
fn least_length(mut lo: f64, mut hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(lo) {
        return lo;
    }
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Solves one jump of the oscar family with the motion laws `laws` (at least one smooth) on
/// the rows of `lp` (its `fall_ratio[0]` is the shape, its fillet rows become the radius
/// bounds; separation bounds are not used: the outer search checks separation exactly).
/// A line next to a smooth piece gets its fillets ([`solve_mixed`]).
pub(crate) fn solve(lp: &JumpLp, laws: &JumpLaws) -> LpOutcome {
    if !laws.is_smooth() && (lp.min_blend > 0.0 || lp.min_crest > 0.0) {
        return solve_mixed(lp, laws);
    }
    solve_sharp(lp, laws)
}

/// Rounds of the fixed point of [`solve_mixed`] (it settles in a few).
const MIXED_ROUNDS: usize = 40;
/// Flat the dwell line keeps beyond `min_dwell` and the valley fillet's tangent length, mm
/// (10 nm, a change of Δd of 1.6e-7 on the paper's cam): a dwell the fillet ate to a sliver
/// (1e-14 m) is merged away by the builder, which moves the fillet's start off its tangent
/// point by the sliver, and on a tool path that offsets a 0.15 mm fillet to 0.005 mm that is a
/// slope step of 2.5e-9 rad, beyond the laws' C1 tolerance.
const DWELL_FLAT_MM: f64 = 1e-5;

/// One jump with a line next to a smooth piece (a line rise with a smooth fall, or the
/// reverse), with the exact fillets of the builder ([`camdesign::polyline_with_laws`]):
///
/// - the crest is a *slope corner* (the line meets the smooth piece's flat end); its fillet
///   `ρ_B = max(min_blend, min_crest)` is the circle tangent to the line and to the curve;
/// - the valley between the line and the dwell is a line-line fillet `ρ_V = min_blend`, whose
///   tangent length `ρ_V tan(α/2)` (`α` the line's slope angle) the dwell line gets on top of
///   `min_dwell` (and a flat of [`DWELL_FLAT_MM`], also with `ρ_V = 0`), so the dwell left is
///   at least `min_dwell` and the smooth piece meets the dwell tangentially at its other end
///   (no slope corner in the valley, even with `min_dwell = 0`);
/// - the smooth piece's certified smallest radius meets `min_blend` and the crest need, as in
///   [`solve_sharp`] (which also makes the crest fillet fit on the curve's side).
///
/// The crest fillet lowers the top: the sharp height `H` is raised until the built law's
/// stroke ([`camdesign::CamLaw::stroke`], exact) is the stroke the limits ask for, and the
/// dwell line follows the line's angle; both by a fixed point on [`solve_sharp`] at that
/// height and dwell, to round-off (the drop moves by a small fraction of any change of `H`).
/// The slopes are unchanged by the fillets (an arc's slope lies between those of its
/// tangents) and the radii are bounded as above, so every row holds for the filleted law;
/// `Δd` is the built law's exact duty. The duals are those of the sharp model at the
/// converged height (the fillets held fixed).
fn solve_mixed(lp: &JumpLp, laws: &JumpLaws) -> LpOutcome {
    let target = lp.stroke.0;
    let crest = lp.min_blend.max(lp.min_crest);
    let valley = lp.min_blend;
    let line_rises = laws.rise == camdesign::MotionLaw::Line;
    // first guess of the dwell: the line at its steepest
    let steepest = if line_rises {
        lp.rise_slope_max
    } else {
        lp.fall_ratio.first().copied().unwrap_or(1.0).min(1.0) * lp.fall_slope_max
    };
    // with no valley fillet (a tip but `min_blend = 0`) the flat still keeps a dwell line
    // between the line and the smooth piece: a sharp corner there would be a slope corner,
    // which the exports cannot fit; a sharp corner between the line and the dwell they can
    let dwell_for = |angle: f64| lp.min_dwell + valley * (0.5 * angle).tan() + DWELL_FLAT_MM;
    let mut h = target;
    let mut lw = dwell_for(steepest.atan());
    let mut last = None;
    for _ in 0..MIXED_ROUNDS {
        let mut at = lp.clone();
        at.stroke = (h, lp.stroke.1 + (h - target));
        at.min_dwell = lw;
        let mut sol = match solve_sharp(&at, laws) {
            LpOutcome::Solved(s) => s,
            LpOutcome::Infeasible(mut rows) => {
                rows.push(if lp.min_crest > lp.min_blend {
                    RowKind::TipRadius
                } else {
                    RowKind::MinBlend
                });
                return LpOutcome::Infeasible(rows);
            }
            other => return other,
        };
        let line_angle = if line_rises {
            sol.angles.rise
        } else {
            sol.angles.falls[0]
        };
        sol.rho = if line_rises {
            vec![valley, crest, 0.0]
        } else {
            vec![0.0, crest, valley]
        };
        let Some((stroke, asymmetry)) = one_jump(&sol, laws) else {
            return LpOutcome::Failed(
                "the filleted jump of a line and a smooth piece does not build".into(),
            );
        };
        sol.asymmetry = asymmetry;
        let lw_next = dwell_for(line_angle);
        let miss = target - stroke;
        let settled = miss.abs() <= 1e-12 * target && (lw_next - lw).abs() <= 1e-15 * lp.period;
        if settled {
            return LpOutcome::Solved(sol);
        }
        last = Some(sol);
        h += miss;
        lw = lw_next;
    }
    // not settled to round-off: the last round, which the verification judges
    match last {
        Some(sol) => LpOutcome::Solved(sol),
        None => LpOutcome::Failed("the filleted jump did not settle".into()),
    }
}

/// The stroke (mm) and exact duty asymmetry of one jump of `s` built as the search builds
/// it (corners `(0, 0)`, `(Lr, H)`, `(Lr + Lf, 0)`, a dwell to the period), on the pitch
/// radius whose revolution is one jump (the developed plane is the same).
fn one_jump(s: &JumpSolution, laws: &JumpLaws) -> Option<(f64, f64)> {
    let period = s.lw + s.lr + s.l[0];
    let r = period / std::f64::consts::TAU / 1e3;
    let to = |x: f64| x / 1e3 / r;
    let (corners, fillets) = if s.lw < 1e-9 {
        (
            vec![(0.0, 0.0), (to(s.lr), s.h / 1e3)],
            vec![s.rho[0].max(s.rho[2]) / 1e3, s.rho[1] / 1e3],
        )
    } else {
        (
            vec![(0.0, 0.0), (to(s.lr), s.h / 1e3), (to(s.lr + s.l[0]), 0.0)],
            s.rho.iter().map(|x| x / 1e3).collect(),
        )
    };
    let pieces = laws.for_pieces(&corners);
    let law = camdesign::polyline_with_laws(r, &corners, &fillets, &pieces).ok()?;
    let d = law.duty();
    Some((law.stroke() * 1e3, d.retract - d.advance))
}

/// [`solve`] with every corner sharp (no fillet anywhere): the closed form of the module
/// docs.
fn solve_sharp(lp: &JumpLp, laws: &JumpLaws) -> LpOutcome {
    let p = lp.period;
    let (h_min, h_max) = lp.stroke;
    let exact = (h_max - h_min).abs() <= 1e-12 * h_min.max(1.0);
    let h = h_min;
    let ratio = lp.fall_ratio.first().copied().unwrap_or(1.0).min(1.0);
    let fall_kind = if ratio >= 1.0 {
        RowKind::FallAngle
    } else {
        RowKind::FallShape
    };
    let m_f = ratio * lp.fall_slope_max;
    let m_r = lp.rise_slope_max;
    let (c_f, c_r) = (laws.fall.peak_velocity(), laws.rise.peak_velocity());
    let w = lp.min_dwell;
    let need = RadiusNeed {
        blend: lp.min_blend,
        tip: lp.min_crest,
    };
    let stroke_kinds = if exact {
        vec![RowKind::Stroke]
    } else {
        vec![RowKind::StrokeMin]
    };
    let infeasible = |extra: &[RowKind]| {
        let mut rows = stroke_kinds.clone();
        rows.extend_from_slice(extra);
        LpOutcome::Infeasible(rows)
    };
    if !(h > 0.0 && m_f > 0.0 && m_r > 0.0 && p > 0.0) {
        return LpOutcome::Failed("the jump LP needs a stroke, slopes and a period > 0".into());
    }
    let room = p - w;
    // the least fall length at a height, and the room the rise leaves it
    let lf_max = |h: f64| room - c_r * h / m_r;
    let lf_at = |h: f64, need: RadiusNeed| -> Option<f64> {
        let slope = c_f * h / m_f;
        let hi = lf_max(h);
        if !(hi >= slope) {
            return None;
        }
        let ok = |l: f64| need.met(laws.fall, l, h);
        if !ok(hi) {
            return None;
        }
        Some(least_length(slope, hi, ok))
    };
    let slope_lf = c_f * h / m_f;
    if !(lf_max(h) >= slope_lf) {
        return infeasible(&[fall_kind, RowKind::RiseAngle, RowKind::MinDwell]);
    }
    let Some(lf) = lf_at(h, need) else {
        return infeasible(&[
            need.kind(),
            fall_kind,
            RowKind::RiseAngle,
            RowKind::MinDwell,
        ]);
    };
    let lr = room - lf;
    if !need.met(laws.rise, lr, h) {
        return infeasible(&[need.kind(), RowKind::MinDwell]);
    }
    // duals, d Δd / d b per row `a·x ≤ b`
    let radius_binds = lf > slope_lf;
    let fd = |f: &dyn Fn(f64) -> Option<f64>, x: f64| -> f64 {
        let dx = FD_STEP * x.abs().max(1e-9);
        match (f(x + dx), f(x - dx)) {
            (Some(a), Some(b)) => (a - b) / (2.0 * dx),
            _ => f64::NAN,
        }
    };
    let dlf_dh = if radius_binds {
        fd(&|hh: f64| lf_at(hh, need), h)
    } else {
        c_f / m_f
    };
    let dd_dh = -2.0 / p * dlf_dh;
    let mut duals = Vec::new();
    if exact {
        duals.push((RowKind::Stroke, 0, dd_dh));
    } else {
        duals.push((RowKind::StrokeMin, 0, -dd_dh));
        duals.push((RowKind::StrokeMax, 0, 0.0));
    }
    if radius_binds {
        let kind = need.kind();
        let dlf_dr = if kind == RowKind::TipRadius {
            fd(&|t: f64| lf_at(h, RadiusNeed { tip: t, ..need }), need.tip)
        } else {
            fd(
                &|b: f64| lf_at(h, RadiusNeed { blend: b, ..need }),
                need.blend,
            )
        };
        // row −ρ ≤ −ρ_min: d Δd / d(−ρ_min) = (2/P) dLf/dρ_min
        duals.push((kind, 0, 2.0 / p * dlf_dr));
        duals.push((fall_kind, 0, 0.0));
    } else {
        // row c_f H − m_f Lf ≤ b: Lf shrinks by b/m_f and Lr grows by as much
        duals.push((fall_kind, 0, 2.0 / (m_f * p)));
    }
    duals.push((RowKind::RiseAngle, 0, 0.0));
    duals.push((RowKind::MinDwell, 0, 1.0 / p));
    LpOutcome::Solved(JumpSolution {
        lw: w,
        lr,
        h,
        l: vec![lf],
        hj: vec![h],
        rho: vec![0.0; 3],
        asymmetry: (lr - lf) / p,
        duals,
        angles: Angles {
            rise: (c_r * h / lr).atan(),
            falls: vec![(c_f * h / lf).atan()],
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use camdesign::MotionLaw;

    fn lp(min_blend: f64) -> JumpLp {
        crate::lp::tests::paper_lp(min_blend)
    }

    const CYCLOIDAL: JumpLaws = JumpLaws {
        rise: MotionLaw::Cycloidal,
        fall: MotionLaw::Cycloidal,
    };

    fn solved(out: LpOutcome) -> JumpSolution {
        match out {
            LpOutcome::Solved(s) => s,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_slope_bound_gives_the_closed_form() {
        let lp = lp(0.0);
        let s = solved(solve(&lp, &CYCLOIDAL));
        let lf = 2.0 * 10.0 / lp.fall_slope_max;
        assert_relative_eq!(s.l[0], lf, max_relative = 1e-15);
        assert_eq!(s.lw, 0.0);
        assert_relative_eq!(
            s.asymmetry,
            1.0 - 2.0 * lf / lp.period,
            max_relative = 1e-15
        );
        // the fall-angle dual is the derivative of Δd in the slope limit
        let z = s
            .duals
            .iter()
            .find(|d| d.0 == RowKind::FallAngle)
            .unwrap()
            .2;
        let mut up = lp.clone();
        let dm = 1e-6 * lp.fall_slope_max;
        up.fall_slope_max += dm;
        let s1 = solved(solve(&up, &CYCLOIDAL));
        assert_relative_eq!(
            (s1.asymmetry - s.asymmetry) / dm,
            z * s.l[0],
            max_relative = 1e-5
        );
    }

    #[test]
    fn a_binding_radius_lengthens_the_fall_to_exactly_the_radius() {
        let free = solved(solve(&lp(0.0), &CYCLOIDAL));
        let r0 = Smooth::new(0.0, 0.0, free.l[0], 10.0, MotionLaw::Cycloidal)
            .unwrap()
            .min_radius(RADIUS_REL_TOLERANCE)
            .lower;
        let blend = 2.0 * r0;
        let s = solved(solve(&lp(blend), &CYCLOIDAL));
        assert!(s.l[0] > free.l[0]);
        let r = Smooth::new(0.0, 0.0, s.l[0], 10.0, MotionLaw::Cycloidal)
            .unwrap()
            .min_radius(RADIUS_REL_TOLERANCE);
        assert!(r.lower >= blend);
        assert_relative_eq!(r.lower, blend, max_relative = 1e-8);
        // the min-blend dual against a re-solve
        let z = s.duals.iter().find(|d| d.0 == RowKind::MinBlend).unwrap().2;
        let s1 = solved(solve(&lp(blend * (1.0 + 1e-4)), &CYCLOIDAL));
        assert_relative_eq!(
            (s1.asymmetry - s.asymmetry) / (blend * 1e-4),
            -z,
            max_relative = 1e-3
        );
    }

    /// One jump of `s` built as the search builds it (see [`one_jump`]).
    fn built(s: &JumpSolution, laws: &JumpLaws) -> camdesign::CamLaw {
        let r = (s.lw + s.lr + s.l[0]) / std::f64::consts::TAU / 1e3;
        let to = |x: f64| x / 1e3 / r;
        let corners = [(0.0, 0.0), (to(s.lr), s.h / 1e3), (to(s.lr + s.l[0]), 0.0)];
        let fillets: Vec<f64> = s.rho.iter().map(|x| x / 1e3).collect();
        camdesign::polyline_with_laws(r, &corners, &fillets, &laws.for_pieces(&corners)).unwrap()
    }

    #[test]
    fn mixed_laws_get_exact_fillets_at_the_exact_stroke() {
        // a line rise with a cycloidal fall, and the reverse; fillets of 0.15 mm, and a crest
        // of 0.31 mm (a 0.3 mm tip with its margin); a least dwell of 0.5 mm and none
        for (rise, fall) in [
            (MotionLaw::Line, MotionLaw::Cycloidal),
            (MotionLaw::Cycloidal, MotionLaw::Line),
        ] {
            let laws = JumpLaws { rise, fall };
            for (blend, crest, dwell) in [
                (0.15, 0.0, 0.0),
                (0.15, 0.31, 0.0),
                (0.15, 0.31, 0.5),
                (0.0, 0.31, 0.0),
            ] {
                let mut lp = lp(blend);
                lp.min_crest = crest;
                lp.min_dwell = dwell;
                let sharp = solved(solve_sharp(&lp, &laws));
                let s = solved(solve(&lp, &laws));
                let law = built(&s, &laws);
                let what = format!("{rise:?}/{fall:?} blend {blend} crest {crest} dwell {dwell}");
                // the crest fillet lowers the top: the sharp height is raised to keep it
                assert!(s.h > 10.0, "{what}: {}", s.h);
                assert!((law.stroke() * 1e3 - 10.0).abs() <= 1e-9, "{what}");
                // every corner filleted (with no blend, only the one between the line and the
                // dwell is sharp): none sharp next to the smooth piece
                if blend > 0.0 {
                    assert!(law.corners().is_empty(), "{what}: {:?}", law.corners());
                } else {
                    assert_eq!(law.corners().len(), 1, "{what}: {:?}", law.corners());
                }
                let segs = law.segments();
                for c in law.corners() {
                    let n = segs.len();
                    for g in [&segs[c.joint], &segs[(c.joint + n - 1) % n]] {
                        assert!(!matches!(g, camdesign::Segment::Smooth(_)), "{what}");
                    }
                }
                let radii = law.radii();
                if blend > 0.0 {
                    let least = radii.min_convex.unwrap().min(radii.min_concave.unwrap()) * 1e3;
                    assert!(least >= blend, "{what}: {least}");
                }
                assert!(
                    radii.min_convex.unwrap() * 1e3 >= blend.max(crest),
                    "{what}"
                );
                // slopes within the lp's (at r_p, to round-off: the paper lp has no slack)
                let r_p = 0.01;
                let fall_slope = law.max_fall_angle(r_p).tan();
                assert!(fall_slope <= lp.fall_slope_max * (1.0 + 1e-12), "{what}");
                let rise_slope = law.max_rise_angle(r_p).tan();
                assert!(rise_slope <= lp.rise_slope_max * (1.0 + 1e-12), "{what}");
                let d = law.duty();
                assert!(
                    d.dwell * lp.period >= dwell,
                    "{what}: {}",
                    d.dwell * lp.period
                );
                // Δd is the built law's, within 0.02 of the sharp corners' (a steep line
                // fall's two fillets add 0.12 mm (0.15 mm fillets) to 0.19 mm of fall each:
                // −0.008 to −0.012; a line rise's crest fillet moves the apex into the smooth
                // fall's flat start: +0.0004)
                assert_relative_eq!(s.asymmetry, d.retract - d.advance, max_relative = 1e-12);
                assert!(
                    (s.asymmetry - sharp.asymmetry).abs() < 2e-2,
                    "{what}: {} vs {}",
                    s.asymmetry,
                    sharp.asymmetry
                );
            }
        }
    }

    #[test]
    fn no_room_is_infeasible_naming_the_rows() {
        let mut lp = lp(0.0);
        lp.stroke = (60.0, 60.0);
        let LpOutcome::Infeasible(rows) = solve(&lp, &CYCLOIDAL) else {
            panic!()
        };
        assert!(rows.contains(&RowKind::Stroke) && rows.contains(&RowKind::RiseAngle));
        let LpOutcome::Infeasible(rows) = solve(&self::lp(50.0), &CYCLOIDAL) else {
            panic!()
        };
        assert!(rows.contains(&RowKind::MinBlend), "{rows:?}");
    }
}
