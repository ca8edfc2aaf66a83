//! The inertial rocking moment of the sliders and its exact amplitude over a revolution: a
//! branch and bound between the breakpoints with a proven bound of `|M''|`.
//!
//! # The moment
//! Slider `i` sits at the angular position `φ_i = 2πi/n` on the pitch radius `r_p` and carries
//! the axial inertial force `m a_i`, `a_i(θ) = ω² d²h/dθ²(θ − φ_i) = ω² r_p² h''(s_i)` with
//! `s_i = r_p (θ − φ_i)` (mod one revolution). Their transverse moment about the capsule
//! centre is `M(θ) = Σ_i m a_i(θ) r_p (sin φ_i, −cos φ_i)`; its amplitude is `max_θ |M(θ)|`.
//!
//! # Why one slider period is enough
//! The `n` sliders are identical and at `2πi/n`: turning the cam by `2π/n` moves slider `i`'s
//! motion to slider `i + 1`, so `M(θ + 2π/n)` is `M(θ)` turned by `2π/n` and
//! `|M(θ + 2π/n)| = |M(θ)|` exactly. The amplitude is the maximum over `[0, 2π/n]`.
//!
//! # The proof
//! The breakpoints are every slider's segment starts shifted by its phase (those within
//! 1e-12 of a revolution of each other are one: the copies of one joint that a law with
//! `k`-fold symmetry hands to several sliders, a few ulps apart, are taken to coincide, so no
//! round-off sliver puts those sliders on different segments). Between two of
//! them every slider stays on one segment and `M` is a closed form: a slider on a line
//! contributes 0, one on an arc `−σ R²/q³` (`q = √(R² − (s − s_c)²)`), one on a smooth piece
//! `Δh f''(u)/Δs²`. On a cell `[x, y]` inside such an interval, with `|M''| ≤ S`, the linear
//! interpolant `L` of `M(x)`, `M(y)` satisfies `|M(θ) − L(θ)| ≤ S (θ − x)(y − θ)/2`
//! (componentwise Peano bound, valid for a `C¹` vector function whose second derivative is
//! bounded almost everywhere), and `|L|` is convex, so
//! `max_[x,y] |M| ≤ max(|M(x)|, |M(y)|) + S (y − x)²/8`. `S = m ω² r_p⁵ Σ_g |U_g| sup|h''''_g|`
//! is summed over groups `g` of sliders whose accelerations are the same function of θ (the
//! same arc or smooth piece at the same cam angle: a law with `k`-fold symmetry and
//! `gcd(k, n) ≥ 2` puts `gcd(k, n)` sliders in one group), each with the sum `U_g` of its
//! sliders' unit vectors, so that exact cancellations (`U_g = 0`) cost nothing; the members'
//! positions may differ from their group's by round-off `δ`, which adds
//! `m ω² r_p³ δ sup|h'''|` per member to the cell's bound, as do a few ulps of every slider's
//! abscissa and `h''` (the round-off of `s = r_p θ − off` and of the closed form).
//! `sup|h''''|` comes from each segment kind's closed-form bounds (an arc's at the end of the cell farthest from its centre, a smooth
//! piece's law constant). A cell is dropped once its bound is within the tolerance of the best
//! value found, and bisected otherwise; the gap is the largest excess of a dropped cell's
//! bound (with its round-off terms) over the value.
//!
//! A law with sharp corners has velocity jumps: the accelerations are impulses there and the
//! amplitude is `+∞`. Without mass (or speed) it is 0.

use std::f64::consts::TAU;

use crate::curve::LiftCurve;
use crate::error::LawError;
use crate::law::CamLaw;
use crate::segment::Segment;

use super::exact::EXTREME_TOLERANCE;
use super::pieces::TorquePiece;

/// Round-off, in ulps, the gap allows for each slider's abscissa `s = r_p θ − off` (of the
/// revolution's length) and for its `h''` (of itself): at the steep end of a small fillet
/// `|h'''/h''| = 3|u|/q²` reaches `2e7`/m (0.15 mm fillet on an 88° fall), so an ulp of `s`
/// moves a slider's acceleration by about 1e-10 of itself; each cell's bound adds
/// `ROUNDING_ULPS ε (L sup|h'''| + sup|h''|)` per slider (`L = 2π r_p`).
const ROUNDING_ULPS: f64 = 8.0;

/// Absolute floor of the tolerance, relative to the gross moment `Σ_i m |a_i| r_p` (what
/// balanced designs, whose moment cancels to round-off, are resolved to).
const GROSS_FLOOR: f64 = 1e-13;

/// Relative width (of one revolution) within which two sliders' segments count as the same
/// function of θ, and two breakpoints as one.
const SAME_POSITION: f64 = 1e-12;

/// Cells the branch and bound may evaluate before it stops refining (the gap then says how
/// far the bound is; no law of the tests comes near it).
const MAX_EVALUATIONS: usize = 1_000_000;

/// The amplitude of the rocking moment over a revolution, proven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockingAmplitude {
    /// Largest `|M|` over a revolution, N·m: attained at (or, where an acceleration steps,
    /// approached towards) `at_theta`; `+∞` with sharp corners.
    pub value: f64,
    /// Cam angle of it, rad, in `[0, 2π/n)` (the amplitude repeats every `2π/n`).
    pub at_theta: f64,
    /// Proven bound of `true amplitude − value` (≥ 0), N·m.
    pub gap: f64,
    /// Angles at which `M` was evaluated: the breakpoints of one slider period and the branch
    /// and bound's midpoints (a cost figure).
    pub evaluations: usize,
}

/// Rocking moment `M(θ) = Σ_i m a_i r_p (sin φ_i, −cos φ_i)` of `sliders` sliders of mass
/// `mass` (kg) on `law` at cam speed `omega` (rad/s) and cam angle `theta`, N·m (x, y). At a
/// joint each slider takes the segment that starts there.
pub fn rocking_moment_at(
    law: &CamLaw,
    sliders: usize,
    mass: f64,
    omega: f64,
    theta: f64,
) -> (f64, f64) {
    let n = sliders.max(1);
    let r = law.pitch_radius();
    let (mut mx, mut my) = (0.0, 0.0);
    for i in 0..n {
        let phi = crate::slider_phase(i, n);
        let f = mass * omega * omega * law.eval(theta - phi).d2h * r;
        mx += f * phi.sin();
        my -= f * phi.cos();
    }
    (mx, my)
}

/// The exact amplitude `max_θ |M(θ)|` of the rocking moment (see [`rocking_moment_at`]) over a
/// revolution, proven to [`EXTREME_TOLERANCE`] (relative) by branch and bound between the
/// breakpoints of one slider period (the module docs give the bound). Sharp corners give
/// `+∞` (at the first corner); no mass or no speed gives 0. Refuses a law with offset smooth
/// pieces (a surface or tool path, not a pitch law).
pub fn rocking_moment_amplitude(
    law: &CamLaw,
    sliders: usize,
    mass: f64,
    omega: f64,
) -> Result<RockingAmplitude, LawError> {
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(LawError::InvalidInput {
            name: "mass",
            value: mass,
            rule: "must be a finite number ≥ 0".into(),
        });
    }
    if !omega.is_finite() {
        return Err(LawError::InvalidInput {
            name: "cam speed",
            value: omega,
            rule: "must be finite".into(),
        });
    }
    if let Some(g) = law
        .segments()
        .iter()
        .find(|g| matches!(g, Segment::Smooth(p) if p.offset != 0.0))
    {
        return Err(LawError::InvalidInput {
            name: "cam law",
            value: law.theta_of(g.start()).to_degrees(),
            rule: "the rocking moment takes a pitch law, not an offset surface or tool path (the value is the offset piece's start, in degrees)".into(),
        });
    }
    let zero = RockingAmplitude {
        value: 0.0,
        at_theta: 0.0,
        gap: 0.0,
        evaluations: 0,
    };
    if mass == 0.0 || omega == 0.0 {
        return Ok(zero);
    }
    if let Some(c) = law.corners().first() {
        return Ok(RockingAmplitude {
            value: f64::INFINITY,
            at_theta: (c.s / law.pitch_radius()).rem_euclid(TAU),
            ..zero
        });
    }
    Ok(RockingSweep::new(law, sliders, mass * omega * omega).amplitude())
}

/// Sliders whose accelerations are one function of θ on an interval: the representative's
/// segment and offset (`s = r_p θ − off`), the sum of the members' unit vectors, and what the
/// members' functions may differ from the representative's by round-off: a shift along `s`
/// (m) and a relative scale of `h''`.
#[derive(Debug, Clone, Copy)]
struct Group {
    seg: Segment,
    off: f64,
    u: (f64, f64),
    spread: f64,
    shape: f64,
    members: usize,
}

impl Group {
    /// Where the segment's acceleration function sits along `s + off` (`None` on a line).
    fn position(seg: &Segment, off: f64) -> Option<f64> {
        match seg {
            Segment::Line(_) => None,
            Segment::Arc(a) => Some(a.cs + off),
            Segment::Smooth(p) => Some(p.piece.s0 + off),
        }
    }

    /// Whether `b` has the shape of `a` (an arc of the same radius and bend, a piece of the
    /// same law, rise and length within [`SAME_POSITION`] relative), with what its `h''` may
    /// differ by: `(shift, scale)` such that `|h''_b − h''_a| ≤ shift sup|h'''| + scale
    /// sup|h''|` at equal positions. A smooth piece's `h'' = Δh f''((s − s₀)/Δs)/Δs²` moves by
    /// `|δΔh/Δh| + 2|δΔs/Δs|` of itself (3 allows for the second order) and its argument by at
    /// most `|δΔs|` along `s`. Arcs must have bitwise the same radius (at a steep end `h''` is
    /// too sensitive to it).
    fn likeness(a: &Segment, b: &Segment) -> Option<(f64, f64)> {
        match (a, b) {
            (Segment::Arc(x), Segment::Arc(y)) => {
                (x.radius == y.radius && x.bend == y.bend).then_some((0.0, 0.0))
            }
            (Segment::Smooth(x), Segment::Smooth(y)) if x.piece.law == y.piece.law => {
                let (rx, ry) = (x.piece.rise(), y.piece.rise());
                let (lx, ly) = (x.piece.s1 - x.piece.s0, y.piece.s1 - y.piece.s0);
                let (dr, dl) = ((rx - ry).abs() / rx.abs(), (lx - ly).abs() / lx);
                (dr <= SAME_POSITION && dl <= SAME_POSITION)
                    .then_some(((lx - ly).abs(), dr + 3.0 * dl))
            }
            _ => None,
        }
    }

    /// `s` of the representative at θ, clamped to its segment.
    fn s(&self, r: f64, theta: f64) -> f64 {
        (r * theta - self.off).clamp(self.seg.start(), self.seg.end())
    }
}

/// One interval between breakpoints and its groups of sliders on curved segments.
#[derive(Debug, Clone)]
struct Interval {
    a: f64,
    b: f64,
    groups: Vec<Group>,
}

/// The rocking moment between its breakpoints over one slider period.
struct RockingSweep {
    r: f64,
    /// One slider period `2π/n`, rad.
    span: f64,
    /// `m ω² r_p³`: the moment per unit `h''` (1/m) and unit vector, N·m².
    scale: f64,
    intervals: Vec<Interval>,
}

impl RockingSweep {
    /// The breakpoints of `[0, 2π/n]` (each of the law's segment starts is crossed by exactly
    /// one slider in a period) and, on each interval, the sliders off the lines, grouped.
    fn new(law: &CamLaw, sliders: usize, m_omega2: f64) -> RockingSweep {
        let n = sliders.max(1);
        let r = law.pitch_radius();
        let period = law.period();
        let end = TAU / n as f64;
        let segs = law.segments();
        let starts: Vec<f64> = segs.iter().map(|g| g.start()).collect();
        let mut cuts = vec![0.0, end];
        for i in 0..n {
            let phi = crate::slider_phase(i, n);
            for &s0 in &starts {
                let t = (s0 / r + phi).rem_euclid(TAU);
                if t > 0.0 && t < end {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        // one joint crossed by several sliders (a law with k-fold symmetry) gives breakpoints
        // a few ulps apart: merged, so that no interval is a sliver of round-off on which
        // those sliders sit on different segments
        let merge = SAME_POSITION * TAU;
        let mut kept: Vec<f64> = Vec::with_capacity(cuts.len());
        for t in cuts {
            match kept.last_mut() {
                Some(last) if t - *last <= merge => {
                    if t == end {
                        *last = end;
                    }
                }
                _ => kept.push(t),
            }
        }
        let cuts = kept;
        let mut intervals = Vec::with_capacity(cuts.len());
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mid = 0.5 * (a + b);
            let mut groups: Vec<Group> = Vec::new();
            for i in 0..n {
                let phi = crate::slider_phase(i, n);
                let turns = ((r * (mid - phi)) / period).floor();
                let off = r * phi + turns * period;
                let s = r * mid - off;
                let j = starts.partition_point(|&st| st <= s).saturating_sub(1);
                let seg = segs[j];
                let Some(pos) = Group::position(&seg, off) else {
                    continue;
                };
                let u = (phi.sin(), -phi.cos());
                let tol = SAME_POSITION * period;
                let found = groups.iter_mut().find_map(|g| {
                    let p = Group::position(&g.seg, g.off)?;
                    let (shift, scale) = Group::likeness(&g.seg, &seg)?;
                    ((p - pos).abs() <= tol).then_some((g, (p - pos).abs() + shift, scale))
                });
                match found {
                    Some((g, shift, scale)) => {
                        g.u.0 += u.0;
                        g.u.1 += u.1;
                        g.spread += shift;
                        g.shape += scale;
                        g.members += 1;
                    }
                    None => groups.push(Group {
                        seg,
                        off,
                        u,
                        spread: 0.0,
                        shape: 0.0,
                        members: 1,
                    }),
                }
            }
            intervals.push(Interval { a, b, groups });
        }
        RockingSweep {
            r,
            span: end,
            scale: m_omega2 * r * r * r,
            intervals,
        }
    }

    /// `M` at θ on an interval, and the gross moment `Σ |U_g| |h''_g|` scaled.
    fn eval(&self, iv: &Interval, theta: f64) -> ((f64, f64), f64) {
        let (mut x, mut y, mut gross) = (0.0, 0.0, 0.0);
        for g in &iv.groups {
            let s = g.s(self.r, theta);
            let a = match &g.seg {
                // a pitch span's h'' is its piece's (the span's own form also finds the offset
                // point and the other derivatives)
                Segment::Smooth(p) => p.piece.d2h(s),
                seg => seg.d2h(s),
            };
            x += a * g.u.0;
            y += a * g.u.1;
            gross += a.abs() * g.u.0.hypot(g.u.1);
        }
        ((self.scale * x, self.scale * y), self.scale * gross)
    }

    /// Over `[x, y]` of an interval: a bound of `|M''|` (θ), and a bound of the difference
    /// between the true `M` and the computed one (each member's round-off difference from its
    /// group's representative, [`Group::likeness`], and [`ROUNDING_ULPS`] of its abscissa and
    /// its `h''`, times `sup|h'''|` and `sup|h''|`).
    fn cell_bounds(&self, iv: &Interval, x: f64, y: f64) -> (f64, f64) {
        let len = TAU * self.r;
        let (mut curv, mut err) = (0.0, 0.0);
        for g in &iv.groups {
            let b = g.seg.bounds(g.s(self.r, x), g.s(self.r, y));
            curv += g.u.0.hypot(g.u.1) * b.d4;
            let k = g.members as f64 * ROUNDING_ULPS * f64::EPSILON;
            err += (g.spread + k * len) * b.d3 + (g.shape + k) * b.d2;
        }
        (curv * self.scale * self.r * self.r, err * self.scale)
    }

    /// The amplitude by branch and bound (see the module docs).
    fn amplitude(&self) -> RockingAmplitude {
        let mut best = 0.0f64;
        let mut at = 0.0;
        let mut gross = 0.0f64;
        let mut evaluations = 0usize;
        let mut ends = Vec::with_capacity(self.intervals.len());
        for iv in &self.intervals {
            let (ma, ga) = self.eval(iv, iv.a);
            let (mb, gb) = self.eval(iv, iv.b);
            evaluations += 2;
            gross = gross.max(ga).max(gb);
            let (fa, fb) = (ma.0.hypot(ma.1), mb.0.hypot(mb.1));
            for (f, th) in [(fa, iv.a), (fb, iv.b)] {
                if f > best {
                    best = f;
                    at = th;
                }
            }
            ends.push((ma, mb));
        }
        let tol_of = |best: f64, gross: f64| EXTREME_TOLERANCE * best + GROSS_FLOOR * gross;
        let mut gap = 0.0f64;
        for (iv, &(ma, mb)) in self.intervals.iter().zip(&ends) {
            if iv.groups.is_empty() {
                continue; // every slider on a line: M = 0
            }
            let mut stack = vec![(iv.a, ma, iv.b, mb)];
            while let Some((x, mx, y, my)) = stack.pop() {
                let w = y - x;
                let (curv, err) = self.cell_bounds(iv, x, y);
                let ub = mx.0.hypot(mx.1).max(my.0.hypot(my.1)) + curv * w * w / 8.0;
                let mid = 0.5 * (x + y);
                if ub <= best + tol_of(best, gross)
                    || mid <= x
                    || mid >= y
                    || evaluations >= MAX_EVALUATIONS
                {
                    gap = gap.max(ub + err - best);
                    continue;
                }
                let (mm, gm) = self.eval(iv, mid);
                evaluations += 1;
                gross = gross.max(gm);
                let fm = mm.0.hypot(mm.1);
                if fm > best {
                    best = fm;
                    at = mid;
                }
                stack.push((x, mx, mid, mm));
                stack.push((mid, mm, y, my));
            }
        }
        RockingAmplitude {
            value: best,
            // the period's end is its start
            at_theta: if at >= self.span { 0.0 } else { at },
            gap: gap.max(0.0),
            evaluations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::smooth::{MotionLaw, Smooth, SmoothSpan};
    use crate::{OscarParams, oscar};
    use approx::assert_relative_eq;

    /// The paper's capsule with dwell 0.02 (room for a 0.8 mm fillet).
    fn paper(jumps: u32, blend: f64, rise: MotionLaw, fall: MotionLaw) -> CamLaw {
        oscar(
            0.010,
            &OscarParams {
                rise_law: rise,
                fall_law: fall,
                dwell_fraction: 0.02,
                ..OscarParams::paper(jumps, blend)
            },
        )
        .unwrap()
    }

    fn norm(m: (f64, f64)) -> f64 {
        m.0.hypot(m.1)
    }

    /// The largest `|M|` over `steps` angles of a revolution (and a hair either side of each
    /// breakpoint the samples may straddle is not needed: the bound is checked, not the value).
    fn dense_max(law: &CamLaw, n: usize, mass: f64, omega: f64, steps: usize) -> (f64, f64) {
        (0..steps)
            .map(|j| {
                let th = TAU * j as f64 / steps as f64;
                (norm(rocking_moment_at(law, n, mass, omega, th)), th)
            })
            .fold((0.0, 0.0), |b, v| if v.0 > b.0 { v } else { b })
    }

    #[test]
    fn rocking_one_slider_is_its_peak_acceleration() {
        // one slider: |M| = m |a| r_p, whose sup is the law's closed-form sup of |h''|
        // (an arc's steep end, R²/q³)
        let law = paper(1, 0.00015, MotionLaw::Line, MotionLaw::Line);
        let (m, w) = (0.0015, 1.047);
        let amp = rocking_moment_amplitude(&law, 1, m, w).unwrap();
        let r = law.pitch_radius();
        let sup = law
            .segments()
            .iter()
            .map(|g| match g {
                Segment::Arc(a) => a.d2h(a.s0).abs().max(a.d2h(a.s1).abs()),
                _ => 0.0,
            })
            .fold(0.0, f64::max);
        let exact = m * w * w * r * r * r * sup;
        assert!(
            amp.value <= exact && exact <= amp.value + amp.gap,
            "{amp:?} {exact}"
        );
        assert_relative_eq!(amp.value, exact, max_relative = 1e-9);
        // a cycloidal law: sup |h''| = 2π |Δh| / Δs², at u = ¼ of the fall or the rise
        let law = paper(1, 0.0, MotionLaw::Cycloidal, MotionLaw::Cycloidal);
        let sup = law
            .segments()
            .iter()
            .filter_map(|g| match g {
                Segment::Smooth(p) => Some(p.piece.peak_d2h()),
                _ => None,
            })
            .fold(0.0, f64::max);
        let amp = rocking_moment_amplitude(&law, 1, m, w).unwrap();
        let exact = m * w * w * r * r * r * sup;
        assert!(
            amp.value <= exact && exact <= amp.value + amp.gap,
            "{amp:?} {exact}"
        );
        assert!(amp.gap <= 3e-10 * exact, "{amp:?}");
    }

    #[test]
    fn rocking_of_a_sinusoid_is_constant_closed_form() {
        // two harmonic pieces (rise over [0, π], fall over [π, 2π]) make h = H (1 − cos θ)/2
        // over the whole revolution, d²h/dθ² = (H/2) cos θ: for n ≥ 3 sliders
        // M = m ω² r_p (H/2) Σ cos(θ − φ_i) (sin φ_i, −cos φ_i) = m ω² r_p H (n/4) (sin θ, −cos θ),
        // of constant length; one slider gives m ω² r_p H/2, two m ω² r_p H
        let (r, big) = (0.01, 0.006);
        let half = std::f64::consts::PI * r;
        let law = CamLaw::new(
            r,
            vec![
                Segment::from(Smooth::new(0.0, 0.0, half, big, MotionLaw::Harmonic).unwrap()),
                Segment::from(Smooth::new(half, big, TAU * r, 0.0, MotionLaw::Harmonic).unwrap()),
            ],
        )
        .unwrap();
        let (m, w) = (0.002, 3.0);
        for (n, factor) in [(1, 0.5), (2, 1.0), (3, 0.75), (12, 3.0), (13, 3.25)] {
            let amp = rocking_moment_amplitude(&law, n, m, w).unwrap();
            let exact = m * w * w * r * big * factor;
            assert!(
                amp.value <= exact * (1.0 + 1e-12),
                "n = {n}: {amp:?} {exact}"
            );
            assert!(exact <= amp.value + amp.gap, "n = {n}: {amp:?} {exact}");
            assert!(amp.gap <= 1e-9 * exact, "n = {n}: {amp:?}");
            let at = norm(rocking_moment_at(&law, n, m, w, amp.at_theta));
            assert_relative_eq!(at, amp.value, max_relative = 1e-12);
        }
    }

    #[test]
    fn rocking_bounds_every_dense_sample_and_is_attained() {
        for (law, n) in [
            (paper(1, 0.00015, MotionLaw::Line, MotionLaw::Line), 12),
            (paper(1, 0.0008, MotionLaw::Line, MotionLaw::Line), 7),
            (
                paper(1, 0.0, MotionLaw::Cycloidal, MotionLaw::ModifiedSine),
                12,
            ),
            (
                paper(2, 0.0, MotionLaw::Poly345, MotionLaw::ModifiedTrapezoid),
                5,
            ),
        ] {
            let (m, w) = (0.0015, 1.047);
            let amp = rocking_moment_amplitude(&law, n, m, w).unwrap();
            let (dense, _) = dense_max(&law, n, m, w, 200_000);
            assert!(dense <= amp.value + amp.gap, "{dense} > {amp:?}");
            assert!(amp.value >= dense * (1.0 - 1e-3), "{dense} vs {amp:?}");
            let e = 1e-12;
            let here = [-e, 0.0, e]
                .iter()
                .map(|d| norm(rocking_moment_at(&law, n, m, w, amp.at_theta + d)))
                .fold(0.0, f64::max);
            assert_relative_eq!(here, amp.value, max_relative = 1e-6);
        }
    }

    #[test]
    fn rocking_cancels_when_the_jumps_share_a_divisor_with_the_sliders() {
        let m1 = rocking_moment_amplitude(
            &paper(1, 0.0008, MotionLaw::Line, MotionLaw::Line),
            12,
            0.0015,
            10.0,
        )
        .unwrap();
        for (k, blend, rise, fall) in [
            (2, 0.0008, MotionLaw::Line, MotionLaw::Line),
            (3, 0.0008, MotionLaw::Line, MotionLaw::Line),
            (2, 0.0, MotionLaw::Cycloidal, MotionLaw::ModifiedSine),
            (3, 0.0, MotionLaw::Poly345, MotionLaw::Cycloidal),
            (4, 0.0, MotionLaw::ModifiedTrapezoid, MotionLaw::Poly4567),
        ] {
            let mk =
                rocking_moment_amplitude(&paper(k, blend, rise, fall), 12, 0.0015, 10.0).unwrap();
            assert!(
                mk.value + mk.gap < 1e-9 * m1.value,
                "k = {k}: {mk:?} vs {m1:?}"
            );
            assert!(mk.evaluations < 1000, "{mk:?}");
        }
    }

    #[test]
    fn rocking_sharp_corners_no_mass_and_offset_laws() {
        let sharp = paper(1, 0.0, MotionLaw::Line, MotionLaw::Line);
        let a = rocking_moment_amplitude(&sharp, 12, 0.0015, 1.0).unwrap();
        assert_eq!(a.value, f64::INFINITY);
        assert_eq!(
            rocking_moment_amplitude(&sharp, 12, 0.0, 1.0)
                .unwrap()
                .value,
            0.0
        );
        let smooth = paper(1, 0.0, MotionLaw::Cycloidal, MotionLaw::Cycloidal);
        assert_eq!(
            rocking_moment_amplitude(&smooth, 12, 0.0015, 0.0)
                .unwrap()
                .value,
            0.0
        );
        let r = 0.01;
        let p = Smooth::new(0.0, 0.0, 0.02, 0.004, MotionLaw::Cycloidal).unwrap();
        let q = Smooth::new(0.02, 0.004, TAU * r, 0.0, MotionLaw::Cycloidal).unwrap();
        let off = CamLaw::new(
            r,
            vec![
                Segment::Smooth(SmoothSpan::offset_of(p, 0.0005)),
                Segment::Smooth(SmoothSpan::offset_of(q, 0.0005)),
            ],
        )
        .unwrap();
        assert!(rocking_moment_amplitude(&off, 12, 0.0015, 1.0).is_err());
        assert!(rocking_moment_amplitude(&smooth, 12, -1.0, 1.0).is_err());
    }
}
