//! The motor torque between its breakpoints: a sweep over every slider's pieces, proven
//! extremes (branch and bound with a bound of the second derivative) and exact integrals.

use std::f64::consts::TAU;

use super::pieces::{Forces, SliderPiece};
use crate::quad::integrate_all;

/// Relative tolerance to which an extreme is proven (the gap between the reported value,
/// which is attained, and the proven bound of the true extreme).
pub const EXTREME_TOLERANCE: f64 = 2e-10;

/// Relative allowance (of the extreme's magnitude) every gap includes for
/// round-off: the breakpoints where contact is lost or regained are roots found in floating
/// point, and a misplaced root puts the wrong branch of one slider's torque on the few ulps
/// between the true and the computed root. The brute-force property tests
/// (`tests/torque_properties.rs`) have seen up to 2e-11 of it on falls near 88° with inertia.
const ROUNDING_ALLOWANCE: f64 = 1e-10;

/// An extreme of the motor torque, proven to `EXTREME_TOLERANCE`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueExtreme {
    /// The value, N·m: attained at (or, at a jump, approached towards) `at_theta`.
    pub value: f64,
    /// Cam angle of it, rad, in `[0, 2π)`.
    pub at_theta: f64,
    /// Proven bound of `|true extreme − value|`, N·m.
    pub gap: f64,
}

/// The exact extremes of the motor torque over a revolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueExtremes {
    /// Smallest motor torque (most negative: the springs drive the cam), N·m.
    pub min: TorqueExtreme,
    /// Largest motor torque (peak drive torque with the assist), N·m.
    pub max: TorqueExtreme,
    /// Largest drive torque without the assist (slider torques clipped at 0), N·m.
    pub peak_without_assist: TorqueExtreme,
}

/// The slider on a curved piece during one θ-piece: its piece and offset (`s = r_p θ − off`).
#[derive(Debug, Clone, Copy)]
struct OnCurve {
    piece: usize,
    off: f64,
}

/// An interval of θ on which every slider stays on one piece.
#[derive(Debug, Clone)]
struct ThetaPiece {
    a: f64,
    b: f64,
    /// Affine part (sliders on lines, bearing loss) as value at `a` and slope: `T(θ) =
    /// lin[0] + lin[1] (θ − a)`; `clin` the same over the driving sliders only.
    lin: [f64; 2],
    clin: [f64; 2],
    curved: Vec<OnCurve>,
}

/// One slider on a line piece: its torque `v + d (θ − t)` (and the clipped counterpart).
#[derive(Debug, Clone, Copy, Default)]
struct OnLine {
    t: f64,
    v: f64,
    d: f64,
    clipped: bool,
}

/// Relative width (of the abscissae involved) within which `s = r θ − off` is taken to be a
/// piece's end.
const END_SNAP: f64 = 4.0 * f64::EPSILON;

/// The abscissa `s = rθ − off` of a slider on piece `p`, clamped to the piece, and a piece end
/// where it comes within a few ulps of it: `rθ − off` carries the round-off of both terms
/// (about an ulp of `s`), and next to a steep end of a small fillet with inertia `|dτ/ds|`
/// reaches 1e11 N·m/m, so one ulp there moves a 700 N·m torque by 1e-9 of itself. A slider
/// that enters or leaves a piece at a breakpoint is then at that end exactly (its one-sided
/// value there), as are sliders whose breakpoints fall within a few ulps of it.
fn on_piece(p: &SliderPiece, r_theta: f64, off: f64) -> f64 {
    let s = r_theta - off;
    let tol = END_SNAP * r_theta.abs().max(off.abs()).max(p.s1.abs());
    let (d0, d1) = ((s - p.s0).abs(), (s - p.s1).abs());
    if d0 <= tol && d0 <= d1 {
        p.s0
    } else if d1 <= tol {
        p.s1
    } else {
        s.clamp(p.s0, p.s1)
    }
}

/// The motor torque of `n` sliders on one set of pieces, between its breakpoints.
pub(crate) struct TorqueSweep<'a> {
    pieces: &'a [SliderPiece],
    forces: Forces,
    pieces_theta: Vec<ThetaPiece>,
    /// Periods of the motor torque per revolution (the slider count).
    periods: usize,
}

impl<'a> TorqueSweep<'a> {
    /// Builds every θ-piece of one period `[0, 2π/n)`: the motor torque of `n` identical
    /// sliders at the phases `2πi/n` repeats every `2π/n` exactly, so its extremes over a
    /// revolution are those of one period (where each of the law's breakpoints is crossed by
    /// exactly one slider), found at their first occurrence. The breakpoints are the starts of
    /// every slider's pieces shifted by its phase `2πi/n`. Each slider on a line contributes an affine term referred to the
    /// angle where it entered the line (so no extrapolation over the revolution cancels
    /// digits); the affine part of a θ-piece is summed afresh at its start (`O(n)` per piece).
    /// Sliders on curves are listed.
    pub(crate) fn new(
        pieces: &'a [SliderPiece],
        forces: Forces,
        sliders: usize,
        bearing: f64,
    ) -> TorqueSweep<'a> {
        let r = forces.r;
        let period = TAU * r;
        let n = sliders.max(1);
        let mut events: Vec<(f64, usize, usize)> = Vec::with_capacity(n * pieces.len());
        for i in 0..n {
            let phi = crate::kinematics::slider_phase(i, n);
            for (j, p) in pieces.iter().enumerate() {
                let mut t = (p.s0 / r + phi).rem_euclid(TAU);
                if t >= TAU {
                    t = 0.0;
                }
                events.push((t, i, j));
            }
        }
        events.sort_by(|x, y| x.0.total_cmp(&y.0));
        let starts: Vec<f64> = pieces.iter().map(|p| p.s0).collect();
        let mut line: Vec<Option<OnLine>> = vec![None; n];
        let mut slots: Slots = (vec![None; n], Vec::new());
        // slider i enters piece j at angle t with s(θ) = r θ − off
        type Slots = (Vec<Option<usize>>, Vec<(usize, OnCurve)>);
        let set = |i: usize,
                   j: usize,
                   t: f64,
                   off: f64,
                   line: &mut Vec<Option<OnLine>>,
                   (slot, curved): &mut Slots| {
            if let Some(k) = slot[i].take() {
                curved.swap_remove(k);
                if k < curved.len() {
                    slot[curved[k].0] = Some(k);
                }
            }
            let p = &pieces[j];
            line[i] = None;
            if !p.contact {
                return;
            }
            if p.straight {
                let s = (r * t - off).clamp(p.s0, p.s1);
                let (v, ds) = forces.torque(p, s);
                line[i] = Some(OnLine {
                    t,
                    v,
                    d: ds * r,
                    clipped: p.drives,
                });
            } else {
                slot[i] = Some(curved.len());
                curved.push((i, OnCurve { piece: j, off }));
            }
        };
        for i in 0..n {
            let s = (-crate::kinematics::slider_phase(i, n) * r).rem_euclid(period);
            let s = if s >= period { 0.0 } else { s };
            let j = starts.partition_point(|&st| st <= s).saturating_sub(1);
            set(i, j, 0.0, -s, &mut line, &mut slots);
        }
        let affine = |line: &[Option<OnLine>], a: f64| {
            let mut acc = [bearing, 0.0, bearing, 0.0];
            for l in line.iter().flatten() {
                let v = l.v + l.d * (a - l.t);
                acc[0] += v;
                acc[1] += l.d;
                if l.clipped {
                    acc[2] += v;
                    acc[3] += l.d;
                }
            }
            acc
        };
        let mut out = Vec::new();
        let mut cur = 0.0;
        let mut e = 0;
        let end = TAU / n as f64;
        loop {
            let next = events.get(e).map_or(end, |ev| ev.0).min(end);
            if next > cur {
                let acc = affine(&line, cur);
                out.push(ThetaPiece {
                    a: cur,
                    b: next,
                    lin: [acc[0], acc[1]],
                    clin: [acc[2], acc[3]],
                    curved: slots.1.iter().map(|c| c.1).collect(),
                });
                cur = next;
            }
            if e == events.len() || cur >= end {
                break;
            }
            // apply every event at this angle
            while e < events.len() && events[e].0 <= cur {
                let (t, i, j) = events[e];
                set(i, j, t, r * t - pieces[j].s0, &mut line, &mut slots);
                e += 1;
            }
        }
        TorqueSweep {
            pieces,
            forces,
            pieces_theta: out,
            periods: n,
        }
    }

    /// Number of θ-pieces.
    pub(crate) fn len(&self) -> usize {
        self.pieces_theta.len()
    }

    /// Torque and `dT/dθ` on a θ-piece at θ (clipped: only driving sliders).
    fn eval(&self, tp: &ThetaPiece, theta: f64, clip: bool) -> (f64, f64) {
        let lin = if clip { tp.clin } else { tp.lin };
        let r = self.forces.r;
        let mut t = lin[0] + lin[1] * (theta - tp.a);
        let mut d = lin[1];
        for c in &tp.curved {
            let p = &self.pieces[c.piece];
            if clip && !p.drives {
                continue;
            }
            let (v, dv) = self.forces.torque(p, on_piece(p, r * theta, c.off));
            t += v;
            d += r * dv;
        }
        (t, d)
    }

    /// Bound of `|d²T/dθ²|` over `[x, y]` of a θ-piece.
    fn curvature_bound(&self, tp: &ThetaPiece, x: f64, y: f64, clip: bool) -> f64 {
        let r = self.forces.r;
        let mut m = 0.0;
        for c in &tp.curved {
            let p = &self.pieces[c.piece];
            if clip && !p.drives {
                continue;
            }
            m += r
                * r
                * self
                    .forces
                    .torque_curvature_bound(p, r * x - c.off, r * y - c.off);
        }
        m
    }

    /// The largest of `sign · T` (clipped or not), proven: every θ-piece's ends are evaluated;
    /// on a piece with sliders on curves an interval `[x, y]` is discarded once
    /// `max(g(x), g(y)) + M (y − x)²/8 ≤ best + tol` (the interpolation error bound of a
    /// function with `|g''| ≤ M`), or once `g` is monotone on it (`g'(x) ≥ M (y − x)` or
    /// `g'(y) ≤ −M (y − x)`), and bisected otherwise.
    pub(crate) fn extreme(&self, sign: f64, clip: bool) -> TorqueExtreme {
        let mut best = f64::NEG_INFINITY;
        let mut at = 0.0;
        let mut scale: f64 = 0.0;
        for tp in &self.pieces_theta {
            for th in [tp.a, tp.b] {
                let v = sign * self.eval(tp, th, clip).0;
                scale = scale.max(v.abs());
                if v > best {
                    best = v;
                    at = th;
                }
            }
        }
        let tol_of = |best: f64| EXTREME_TOLERANCE * best.abs() + 1e-14 * scale;
        let mut gap: f64 = 0.0;
        for tp in self.pieces_theta.iter().filter(|tp| !tp.curved.is_empty()) {
            let ev = |th: f64| {
                let (v, d) = self.eval(tp, th, clip);
                (sign * v, sign * d)
            };
            let (fa, da) = ev(tp.a);
            let (fb, db) = ev(tp.b);
            let mut stack = vec![(tp.a, fa, da, tp.b, fb, db)];
            while let Some((x, fx, dx, y, fy, dy)) = stack.pop() {
                let w = y - x;
                let m = self.curvature_bound(tp, x, y, clip);
                let ub = if dx >= m * w {
                    fy
                } else if dy <= -m * w {
                    fx
                } else {
                    fx.max(fy) + m * w * w / 8.0
                };
                if ub <= best + tol_of(best) {
                    gap = gap.max(ub - best);
                    continue;
                }
                let mid = 0.5 * (x + y);
                if mid <= x || mid >= y {
                    gap = gap.max(ub - best);
                    continue;
                }
                let (fm, dm) = ev(mid);
                if fm > best {
                    best = fm;
                    at = mid;
                }
                stack.push((x, fx, dx, mid, fm, dm));
                stack.push((mid, fm, dm, y, fy, dy));
            }
        }
        TorqueExtreme {
            value: sign * best,
            at_theta: if at >= TAU { 0.0 } else { at },
            gap: gap.max(0.0) + ROUNDING_ALLOWANCE * best.abs(),
        }
    }

    /// Proven maximum (peak drive) and minimum (the most negative: brake).
    pub(crate) fn drive_and_brake(&self) -> (TorqueExtreme, TorqueExtreme) {
        (self.extreme(1.0, false), self.extreme(-1.0, false))
    }

    /// Proven minimum, maximum and clipped maximum.
    pub(crate) fn extremes(&self) -> TorqueExtremes {
        TorqueExtremes {
            min: self.extreme(-1.0, false),
            max: self.extreme(1.0, false),
            peak_without_assist: self.extreme(1.0, true),
        }
    }

    /// `∫_0^{2π} T² dθ` (`n` times the integral over the period): closed form on affine θ-pieces (`w (f_a² + f_a f_b + f_b²)/3`),
    /// global adaptive Gauss–Kronrod on the others, refined until the summed error estimate is
    /// below `1e-13` of their gross `∫ T²`. Returns the value and the error estimate.
    pub(crate) fn square_integral(&self) -> (f64, f64) {
        let mut affine = 0.0;
        let mut spans = Vec::new();
        let mut which = Vec::new();
        for tp in &self.pieces_theta {
            if tp.curved.is_empty() {
                let fa = self.eval(tp, tp.a, false).0;
                let fb = self.eval(tp, tp.b, false).0;
                affine += (tp.b - tp.a) * (fa * fa + fa * fb + fb * fb) / 3.0;
            } else {
                spans.push((tp.a, tp.b));
                which.push(tp);
            }
        }
        let f = |i: usize, th: f64| self.eval(which[i], th, false).0.powi(2);
        let (values, err) = integrate_all(&spans, &f, 1e-13);
        let k = self.periods as f64;
        (k * (affine + values.iter().sum::<f64>()), k * err)
    }
}

/// Work of one slider over its pieces, `∫ τ dθ = ∫ B tan(β + φ) ds` per piece, J. Without tip
/// friction in closed form for any kind (`∫ B h' ds = A Δh + k Δ(h²)/2 + c Δ(h'²)/2` while in
/// contact); with it closed form on lines and global adaptive Gauss–Kronrod in each kind's
/// smooth parameter elsewhere (an arc's angle), the summed error estimate below `1e-13` of the
/// gross work `Σ ∫|τ| dθ` of those pieces.
/// Returns the work of every piece and the summed error estimate.
pub(crate) fn piece_work(pieces: &[SliderPiece], f: &Forces) -> (Vec<f64>, f64) {
    use crate::curve::LiftCurve;

    use super::pieces::TorquePiece;
    let closed = |p: &SliderPiece| -> Option<f64> {
        if !p.contact {
            return Some(0.0);
        }
        let g = &p.seg;
        let a = f.a0(p.motion);
        if f.mu == 0.0 {
            let (h0, h1) = (g.h(p.s0), g.h(p.s1));
            let (d0, d1) = (g.dh(p.s0), g.dh(p.s1));
            return Some(
                a * (h1 - h0) + 0.5 * f.k * (h1 * h1 - h0 * h0) + 0.5 * f.c * (d1 * d1 - d0 * d0),
            );
        }
        if p.straight {
            let t = f.tan_friction(g.dh(p.s0));
            let b0 = f.balance(g, p.s0, p.motion);
            let b1 = f.balance(g, p.s1, p.motion);
            return Some(t * 0.5 * (b0 + b1) * (p.s1 - p.s0));
        }
        None
    };
    let mut work: Vec<f64> = Vec::with_capacity(pieces.len());
    let mut open = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        match closed(p) {
            Some(w) => work.push(w),
            None => {
                work.push(0.0);
                open.push((i, p.seg.smooth_param(p.s0, p.s1)));
            }
        }
    }
    let spans: Vec<(f64, f64)> = open.iter().map(|(_, m)| (m.t0, m.t1)).collect();
    let integrand = |k: usize, t: f64| {
        let (i, m) = &open[k];
        let (s, ds) = m.map(t);
        f.torque(&pieces[*i], s).0 / f.r * ds
    };
    let (values, err) = integrate_all(&spans, &integrand, 1e-13);
    for ((i, _), v) in open.iter().zip(values) {
        work[*i] = v;
    }
    (work, err)
}
