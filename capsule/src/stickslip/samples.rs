//! The sliders' displacement samples: each slider walks the law's segments in order.

use std::f64::consts::TAU;

use camdesign::{CamLaw, LiftCurve};

/// One slider's place on the law: the segment its last sample fell on. Sampled at
/// increasing angles (wrapping once per revolution), the slider walks the segments in order
/// instead of searching them; every value is [`CamLaw::h`]'s, bit for bit (the same
/// reduction of θ, the same segment, the same evaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct SliderCursor {
    segment: usize,
}

/// The law's segment starts (`s`, m), as [`CamLaw::locate`] searches them.
pub(crate) fn segment_starts(law: &CamLaw) -> Vec<f64> {
    law.segments().iter().map(|g| g.start()).collect()
}

impl SliderCursor {
    /// Lift `h(θ)`, m, for `θ` in `(−2π, 2π)` (any other angle is reduced by
    /// `rem_euclid`, as `CamLaw::h` does). `starts` is [`segment_starts`] of `law`.
    #[inline]
    pub(crate) fn h(&mut self, law: &CamLaw, starts: &[f64], theta: f64) -> f64 {
        // θ.rem_euclid(2π) without the division: for |θ| < 2π, θ % 2π = θ exactly
        let t = if theta.abs() < TAU {
            if theta < 0.0 { theta + TAU } else { theta }
        } else {
            theta.rem_euclid(TAU)
        };
        let mut s = t * law.pitch_radius();
        if s >= law.period() {
            s = 0.0;
        }
        // the last segment starting at or before s (partition_point − 1, saturating)
        let mut i = self.segment;
        if i >= starts.len() || !(starts[i] <= s) {
            i = 0;
        }
        while i + 1 < starts.len() && starts[i + 1] <= s {
            i += 1;
        }
        self.segment = i;
        law.segments()[i].h(s)
    }
}

/// One revolution of every slider's displacement, sample-major:
/// `x[j · n + i] = h(θ_j − φ_i)` at the angles `theta` (increasing) and phases `phi` (`n` of
/// them), each slider walking the segments in order.
pub(crate) fn displacement_table(law: &CamLaw, theta: &[f64], phi: &[f64]) -> Vec<f64> {
    let starts = segment_starts(law);
    let n = phi.len();
    let mut cursors = vec![SliderCursor::default(); n];
    let mut xs = Vec::with_capacity(theta.len() * n);
    for &th in theta {
        for (c, &p) in cursors.iter_mut().zip(phi) {
            xs.push(c.h(law, &starts, th - p));
        }
    }
    xs
}
