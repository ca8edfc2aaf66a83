//! The bound for smooth rise and fall laws: the closed form of `smooth_jump.rs` at the
//! straightest fall, its radius need bisected from below.

use camdesign::smooth::RADIUS_REL_TOLERANCE;
use camdesign::{MotionLaw, Smooth};

use super::{AsymmetryBound, no_bound};
use crate::lp::{JumpLp, LpOutcome, RowKind};
use crate::problem::JumpLaws;

/// The least radius the smooth pieces need: `min_blend` and the tip radius, mm.
#[derive(Debug, Clone, Copy)]
struct Need {
    blend: f64,
    tip: f64,
}

impl Need {
    fn any(self) -> bool {
        self.blend > 0.0 || self.tip > 0.0
    }

    /// False only when no piece of `law` over `length` and `height` can meet the need: even
    /// the upper end of the enclosure of its smallest radius is below it.
    fn possible(self, law: MotionLaw, length: f64, height: f64) -> bool {
        if !law.has_flat_ends() || !self.any() {
            return true;
        }
        match Smooth::new(0.0, 0.0, length, height, law) {
            Ok(piece) => {
                let r = piece.min_radius(RADIUS_REL_TOLERANCE).upper;
                r >= self.blend && r >= self.tip
            }
            Err(_) => false,
        }
    }
}

/// The largest length in `[lo, hi]` that is ruled out (`!ok`), by bisection, given `!ok(lo)`
/// and `ok(hi)`: every length up to it is ruled out where `ok` grows with the length.
fn longest_ruled_out(mut lo: f64, mut hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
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
    lo
}

pub(super) fn smooth_bound(lp: &JumpLp, laws: &JumpLaws) -> AsymmetryBound {
    let p = lp.period;
    let (h_min, h_max) = lp.stroke;
    let exact = (h_max - h_min).abs() <= 1e-12 * h_min.max(1.0);
    let stroke_kind = if exact {
        RowKind::Stroke
    } else {
        RowKind::StrokeMin
    };
    let (m_f, m_r) = (lp.fall_slope_max, lp.rise_slope_max);
    if !(h_min > 0.0 && m_f > 0.0 && m_r > 0.0 && p > 0.0) {
        return no_bound("the jump needs a period, a stroke and slope limits > 0");
    }
    let h = h_min;
    let (c_f, c_r) = (laws.fall.peak_velocity(), laws.rise.peak_velocity());
    let w = lp.min_dwell;
    let room = p - w;
    let need = Need {
        blend: lp.min_blend,
        tip: lp.min_crest,
    };
    let infeasible = |kinds: Vec<RowKind>, why: &str| AsymmetryBound {
        value: None,
        design: None,
        infeasible: Some(kinds),
        relaxed: Vec::new(),
        boxes: 0,
        converged: true,
        note: why.into(),
    };
    let slope_lf = c_f * h / m_f;
    let slope_lr = c_r * h / m_r;
    if slope_lf + slope_lr > room * (1.0 + 1e-12) {
        return infeasible(
            vec![
                stroke_kind,
                RowKind::FallAngle,
                RowKind::RiseAngle,
                RowKind::MinDwell,
                RowKind::Period,
            ],
            "no design: the fall and rise slopes need more than the period less the dwell",
        );
    }
    let longest_fall = room - slope_lr;
    let ok_fall = |l: f64| need.possible(laws.fall, l, h);
    let lf = if ok_fall(slope_lf) {
        slope_lf
    } else if ok_fall(longest_fall) {
        longest_ruled_out(slope_lf, longest_fall, ok_fall)
    } else {
        return no_bound(
            "no design found: no fall the rise leaves room for is as round as the radius need; a proof of infeasibility would need the smallest radius to grow with the length, which is assumed, not proven, so none is claimed",
        );
    };
    if !need.possible(laws.rise, room - lf, h) {
        return no_bound(
            "no design found: no rise the fall leaves room for is as round as the radius need; a proof of infeasibility would need the smallest radius to grow with the length, which is assumed, not proven, so none is claimed",
        );
    }
    let lf = lf * (1.0 - 1e-14);
    let value = (room - 2.0 * lf) / p;
    let value = value + 1e-15 * (1.0 + value.abs());
    let radius = lf > slope_lf;
    let straight = JumpLp {
        fall_ratio: vec![1.0],
        ..lp.clone()
    };
    let design = match crate::smooth_jump::solve(&straight, laws) {
        LpOutcome::Solved(s) => Some(s.asymmetry),
        _ => None,
    };
    AsymmetryBound {
        value: Some(value),
        design,
        infeasible: None,
        relaxed: Vec::new(),
        boxes: 0,
        converged: true,
        note: if radius {
            "closed form of the smooth jump at the straightest fall shape, the radius need bisected from below (taking the smallest radius to grow with the length)".into()
        } else {
            "closed form of the smooth jump at the straightest fall shape (the slope limit binds)"
                .into()
        },
    }
}
