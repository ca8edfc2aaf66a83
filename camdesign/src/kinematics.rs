//! Slider kinematics at constant cam speed, the phase of each slider, and its motion
//! (retract, advance, dwell) over the law.

use std::f64::consts::TAU;

use crate::arc::Bend;
use crate::curve::LiftCurve;
use crate::law::CamLaw;
use crate::line::FLAT_SLOPE;
use crate::segment::Segment;
use crate::smooth::SmoothSpan;

/// State of a slider following the law at constant cam speed `ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Displacement `x = h`, m (positive backward, towards the spring).
    pub displacement: f64,
    /// Velocity `ω dh/dθ`, m/s.
    pub velocity: f64,
    /// Acceleration `ω² d²h/dθ²`, m/s².
    pub acceleration: f64,
    /// Jerk `ω³ d³h/dθ³`, m/s³.
    pub jerk: f64,
}

/// Phase `φ_i = 2π i / n` of slider `i` (0-based) of `n`, rad: it sees `h(θ − φ_i)`.
pub fn slider_phase(i: usize, n: usize) -> f64 {
    TAU * i as f64 / n as f64
}

impl CamLaw {
    /// Kinematics of a slider at cam angle `theta` for cam speed `omega` (rad/s).
    pub fn kinematics(&self, theta: f64, omega: f64) -> Kinematics {
        let e = self.eval(theta);
        Kinematics {
            displacement: e.h,
            velocity: omega * e.dh,
            acceleration: omega * omega * e.d2h,
            jerk: omega * omega * omega * e.d3h,
        }
    }

    /// Kinematics of slider `i` of `n` at cam angle `theta`.
    pub fn slider_kinematics(&self, i: usize, n: usize, theta: f64, omega: f64) -> Kinematics {
        self.kinematics(theta - slider_phase(i, n), omega)
    }
}

/// The largest `|acceleration|` or `|jerk|` of a slider over a revolution, with where it is
/// reached (see [`CamLaw::peak_acceleration`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicPeak {
    /// The peak, m/s² (acceleration) or m/s³ (jerk), ≥ 0.
    pub value: f64,
    /// A cam angle where it is reached, rad in `[0, 2π)` (the first found, in order of θ).
    pub theta: f64,
}

impl CamLaw {
    /// Largest `|h''|` (1/m) and where of each segment, `None` for a segment whose sup is not
    /// known in closed form (an offset smooth span).
    fn segment_peaks(&self, jerk: bool) -> Option<Vec<(f64, f64)>> {
        self.segments()
            .iter()
            .map(|g| match g {
                Segment::Line(l) => Some((0.0, l.s0)),
                // |h''| = R²/q³ and |h'''| = 3R²|u|/q⁵ grow with |u| = |s − s_c|: the sup is
                // at the end farther from the centre
                Segment::Arc(a) => {
                    let s = if (a.s0 - a.cs).abs() >= (a.s1 - a.cs).abs() {
                        a.s0
                    } else {
                        a.s1
                    };
                    let v = if jerk { a.d3h(s) } else { a.d2h(s) };
                    Some((v.abs(), s))
                }
                Segment::Smooth(p) => {
                    if jerk {
                        p.peak_d3h()
                    } else {
                        p.peak_d2h()
                    }
                }
            })
            .collect()
    }

    /// True when `d²h/ds²` is continuous around the revolution: no sharp corner, and at every
    /// joint the two one-sided values agree within a relative 1e-9 of the law's largest
    /// `|h''|` (plus 1e-300 /m). A line meeting an arc, a harmonic piece meeting a dwell, or
    /// two arcs of different radii make it step.
    pub fn acceleration_is_continuous(&self) -> bool {
        if !self.corners().is_empty() {
            return false;
        }
        let Some(peaks) = self.segment_peaks(false) else {
            return false;
        };
        let scale = peaks.iter().map(|p| p.0).fold(0.0, f64::max);
        let segs = self.segments();
        let n = segs.len();
        (0..n).all(|j| {
            let (prev, cur) = (&segs[(j + n - 1) % n], &segs[j]);
            let step = cur.d2h(cur.start()) - prev.d2h(prev.end());
            step.abs() <= 1e-9 * scale + 1e-300
        })
    }

    /// The exact peak `ω² r_p² max |d²h/ds²|` of a slider's acceleration at cam speed `omega`
    /// (rad/s), m/s², and a cam angle where it is reached: the largest of every segment's sup
    /// (closed form: 0 on lines, `R²/q³` at an arc's end farther from its centre, a smooth
    /// piece at its clip ends or its law's [`crate::MotionLaw::acceleration_breaks`]).
    ///
    /// `None` where the acceleration steps ([`CamLaw::acceleration_is_continuous`] false): a
    /// sharp corner (an impulse), or a joint with a curvature step (a line meeting an arc, a
    /// harmonic piece meeting a dwell), where a peak of the continuous acceleration would hide
    /// the step that matters; and for a law of offset smooth spans (a surface or tool path,
    /// not a pitch law).
    pub fn peak_acceleration(&self, omega: f64) -> Option<KinematicPeak> {
        if !self.acceleration_is_continuous() {
            return None;
        }
        let r = self.pitch_radius();
        self.peak_of(false, omega * omega * r * r)
    }

    /// The exact peak `ω³ r_p³ max |d³h/ds³|` of a slider's jerk at cam speed `omega` (rad/s),
    /// m/s³, and where: as [`CamLaw::peak_acceleration`] with
    /// [`crate::MotionLaw::jerk_breaks`] (on an arc `3R²|u|/q⁵` at the end farther from its
    /// centre), counting the one-sided values at the joints (the jerk may step where the
    /// acceleration is continuous, e.g. a cycloidal piece against a dwell). `None` where the
    /// acceleration steps (the jerk is then impulsive) or for offset spans.
    pub fn peak_jerk(&self, omega: f64) -> Option<KinematicPeak> {
        if !self.acceleration_is_continuous() {
            return None;
        }
        let r = self.pitch_radius();
        self.peak_of(true, (omega * r).abs().powi(3))
    }

    fn peak_of(&self, jerk: bool, factor: f64) -> Option<KinematicPeak> {
        let peaks = self.segment_peaks(jerk)?;
        let (v, s) = peaks
            .into_iter()
            .fold((0.0, 0.0), |best, p| if p.0 > best.0 { p } else { best });
        Some(KinematicPeak {
            value: factor * v,
            theta: self.theta_of(s).rem_euclid(TAU),
        })
    }
}

/// What a slider does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Rising lift: backward, pushes the capsule forward.
    Retract,
    /// Falling lift: forward.
    Advance,
    /// Flat lift.
    Dwell,
}

impl Motion {
    /// Ideal force factor: +1, −1, 0.
    pub fn sign(self) -> f64 {
        match self {
            Motion::Retract => 1.0,
            Motion::Advance => -1.0,
            Motion::Dwell => 0.0,
        }
    }
}

/// A maximal interval `[start, end)` of cam angle (rad) with one motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionPhase {
    /// Start angle, rad.
    pub start: f64,
    /// End angle, rad.
    pub end: f64,
    /// The motion.
    pub motion: Motion,
}

/// Motion of a slope `dh/ds` (`|dh/ds| ≤ FLAT_SLOPE` is a dwell).
pub(crate) fn motion_of_slope(m: f64) -> Motion {
    if m.abs() <= FLAT_SLOPE {
        Motion::Dwell
    } else if m > 0.0 {
        Motion::Retract
    } else {
        Motion::Advance
    }
}

impl CamLaw {
    /// The law's motion phases covering `[0, 2π)` in order, consecutive phases differing in
    /// motion (the first and last may share one across θ = 0). Exact: lines by their slope,
    /// arcs split at their apex, a smooth piece (monotone) one phase.
    pub fn motion_phases(&self) -> Vec<MotionPhase> {
        let r = self.pitch_radius();
        let mut out: Vec<MotionPhase> = Vec::new();
        let mut push = |s0: f64, s1: f64, motion: Motion| {
            if s1 <= s0 {
                return;
            }
            let (start, end) = (s0 / r, s1 / r);
            match out.last_mut() {
                Some(p) if p.motion == motion => p.end = end,
                _ => out.push(MotionPhase { start, end, motion }),
            }
        };
        for g in self.segments() {
            match g {
                Segment::Line(l) => push(l.s0, l.s1, motion_of_slope(l.slope())),
                Segment::Arc(a) => {
                    let apex = a.cs.clamp(a.s0, a.s1);
                    let (before, after) = match a.bend {
                        Bend::Convex => (Motion::Retract, Motion::Advance),
                        Bend::Concave => (Motion::Advance, Motion::Retract),
                    };
                    push(a.s0, apex, before);
                    push(apex, a.s1, after);
                }
                // monotone: one motion over the whole clip
                Segment::Smooth(p) => push(p.s0, p.s1, smooth_motion(p)),
            }
        }
        if let Some(first) = out.first_mut() {
            first.start = 0.0;
        }
        if let Some(last) = out.last_mut() {
            last.end = TAU;
        }
        out
    }

    /// Motion at cam angle θ (any real); a smooth piece's one motion over its whole span.
    pub fn motion_at(&self, theta: f64) -> Motion {
        let (i, s) = self.locate(theta);
        match &self.segments()[i] {
            // one motion over the whole span, flat ends included
            Segment::Smooth(p) => smooth_motion(p),
            g => motion_of_slope(g.dh(s)),
        }
    }
}

/// The one motion of a smooth segment.
pub(crate) fn smooth_motion(p: &SmoothSpan) -> Motion {
    let split = p.slope_split();
    if split.rising > 0.0 {
        Motion::Retract
    } else if split.falling > 0.0 {
        Motion::Advance
    } else {
        Motion::Dwell
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Segment;
    use approx::assert_relative_eq;

    #[test]
    fn kinematics_are_time_derivatives_on_an_arc() {
        let p = crate::OscarParams {
            jumps: 1,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.0,
            blend: 0.003,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        };
        let law = crate::oscar(0.01, &p).unwrap();
        let arc = law
            .segments()
            .iter()
            .find_map(|g| match g {
                Segment::Arc(a) if a.bend == crate::Bend::Convex => Some(*a),
                _ => None,
            })
            .unwrap();
        let th = 0.5 * (arc.s0 + arc.s1) / 0.01;
        let omega = 3.0;
        let dt = 1e-6;
        let at = |t: f64| law.kinematics(th + omega * t, omega);
        let k = at(0.0);
        assert_relative_eq!(
            k.velocity,
            (at(dt).displacement - at(-dt).displacement) / (2.0 * dt),
            epsilon = 1e-9
        );
        assert_relative_eq!(
            k.acceleration,
            (at(dt).velocity - at(-dt).velocity) / (2.0 * dt),
            max_relative = 1e-6
        );
        assert_relative_eq!(
            k.jerk,
            (at(dt).acceleration - at(-dt).acceleration) / (2.0 * dt),
            max_relative = 1e-5
        );
        assert!(k.acceleration < 0.0, "a crest decelerates the retraction");
    }

    #[test]
    fn kinematics_of_a_ramp() {
        let law = crate::polyline(0.01, &[(0.0, 0.0), (4.0, 0.008)], &[0.0, 0.0]).unwrap();
        let k = law.kinematics(1.0, 2.0);
        assert_relative_eq!(k.displacement, 0.002, epsilon = 1e-15);
        assert_relative_eq!(k.velocity, 2.0 * 0.008 / 4.0, epsilon = 1e-15);
        assert_eq!(k.acceleration, 0.0);
        assert_eq!(k.jerk, 0.0);
        let k3 = law.slider_kinematics(3, 12, 1.0 + slider_phase(3, 12), 2.0);
        assert_relative_eq!(k3.displacement, k.displacement, epsilon = 1e-15);
    }
}
