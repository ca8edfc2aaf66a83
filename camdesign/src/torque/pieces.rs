//! The pieces of one slider's law on which its force balance and torque are smooth, and what
//! each segment kind must answer about them (cuts, derivative bounds, integration).

use crate::arc::Arc;
use crate::curve::LiftCurve;
use crate::kinematics::{Motion, motion_of_slope, smooth_motion};
use crate::line::Line;
use crate::segment::Segment;
use crate::smooth::SmoothSpan;

use super::SliderLoads;

/// Rigorous bounds of a segment's lift and derivatives over a sub-span `[a, b]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DerivativeBounds {
    /// `sup |h|`, m.
    pub h: f64,
    /// `sup h'` (signed: the steepest rise), for the friction denominator `1 − μ h'`.
    pub d1_max: f64,
    /// `sup |h'|`.
    pub d1: f64,
    /// `sup |h''|`, 1/m.
    pub d2: f64,
    /// `sup |h'''|`, 1/m².
    pub d3: f64,
    /// `sup |h''''|`, 1/m³.
    pub d4: f64,
}

/// What the exact torque analysis needs of a segment kind beyond [`LiftCurve`].
///
/// A new segment kind implements this next to its [`LiftCurve`] impl and adds one arm to the
/// `Segment` impl below; nothing else in the torque analysis depends on the kind.
pub(crate) trait TorquePiece: LiftCurve {
    /// Abscissae strictly inside the span at which it must be cut so that, between cuts,
    /// `h'` has one sign (one motion), `h' + μ` has one sign (one torque sign) and `h` and `h''`
    /// are monotone in the same sense, so that the force balance `A + k h + c h''` is monotone
    /// for every `k, c ≥ 0` (it then has at most one root, found by bisection).
    fn cuts(&self, mu: f64) -> Vec<f64>;
    /// Bounds of `|h|`, `h'`, `|h'|`, … `|h''''|` over `[a, b]` (inside the span).
    fn bounds(&self, a: f64, b: f64) -> DerivativeBounds;
    /// The parameter in which the kind is smooth over `[a, b]` (inside the span), for
    /// quadrature: `∫_a^b f(s) ds = ∫_{t0}^{t1} f(s(t)) s'(t) dt`.
    fn smooth_param(&self, a: f64, b: f64) -> SmoothParam;
}

/// A change of variable `s = s(t)` on `[t0, t1]` in which an integrand is smooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SmoothParam {
    /// Parameter range.
    pub t0: f64,
    /// Parameter range.
    pub t1: f64,
    /// The map.
    pub kind: ParamKind,
}

/// The maps of [`SmoothParam`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ParamKind {
    /// `s = t`.
    Identity,
    /// `s = c + R sin t` (an arc's angle from its apex).
    Angle {
        /// Centre abscissa, m.
        c: f64,
        /// Radius, m.
        r: f64,
        /// Span, clamped to, m.
        lo: f64,
        /// Span, clamped to, m.
        hi: f64,
    },
}

impl SmoothParam {
    /// `(s(t), s'(t))`.
    pub(crate) fn map(&self, t: f64) -> (f64, f64) {
        match self.kind {
            ParamKind::Identity => (t, 1.0),
            ParamKind::Angle { c, r, lo, hi } => ((c + r * t.sin()).clamp(lo, hi), r * t.cos()),
        }
    }
}

impl TorquePiece for Line {
    fn cuts(&self, _mu: f64) -> Vec<f64> {
        Vec::new()
    }
    fn bounds(&self, a: f64, b: f64) -> DerivativeBounds {
        let m = self.slope();
        DerivativeBounds {
            h: self.h(a).abs().max(self.h(b).abs()),
            d1_max: m,
            d1: m.abs(),
            d2: 0.0,
            d3: 0.0,
            d4: 0.0,
        }
    }
    fn smooth_param(&self, a: f64, b: f64) -> SmoothParam {
        SmoothParam {
            t0: a,
            t1: b,
            kind: ParamKind::Identity,
        }
    }
}

impl TorquePiece for Arc {
    /// The apex (`h' = 0`) and the point where `h' = −μ` (`u = σ μ R / √(1 + μ²)`). On either
    /// side of the apex `h` and `h''` both fall away from it on a crest and both rise on a
    /// valley: `h = h_c + σ R cos α`, `h'' = −σ / (R cos³ α)` with `u = R sin α`.
    fn cuts(&self, mu: f64) -> Vec<f64> {
        let sigma = self.bend.sign();
        let u_torque = sigma * mu * self.radius / (1.0 + mu * mu).sqrt();
        [self.cs, self.cs + u_torque]
            .into_iter()
            .filter(|&c| c > self.s0 && c < self.s1)
            .collect()
    }
    /// Every `|h^(j)|`, `j ≥ 1`, grows with `|u| = |s − s_c|` (`|h'| = |u|/q`, `|h''| = R²/q³`,
    /// `|h'''| = 3R²|u|/q⁵`, `|h''''| = 3R²(q² + 5u²)/q⁷`, `q = √(R² − u²)`), so its sup is at
    /// the end of `[a, b]` farthest from the centre; `h'` is monotone, `h` monotone on each side
    /// of the apex.
    fn bounds(&self, a: f64, b: f64) -> DerivativeBounds {
        let r2 = self.radius * self.radius;
        let u = (a - self.cs).abs().max((b - self.cs).abs());
        let q = {
            let v = (self.radius - u) * (self.radius + u);
            v.max(0.0).sqrt()
        };
        let mut h = self.h(a).abs().max(self.h(b).abs());
        if self.cs > a && self.cs < b {
            h = h.max(self.h(self.cs).abs());
        }
        DerivativeBounds {
            h,
            d1_max: self.dh(a).max(self.dh(b)),
            d1: u / q,
            d2: r2 / (q * q * q),
            d3: 3.0 * r2 * u / q.powi(5),
            d4: 3.0 * r2 * (q * q + 5.0 * u * u) / q.powi(7),
        }
    }
    /// The angle `α` (`s = s_c + R sin α`, `ds = R cos α dα`), in which the arc is analytic
    /// and its derivatives stay bounded up to the steepest end.
    fn smooth_param(&self, a: f64, b: f64) -> SmoothParam {
        let r = self.radius;
        let alpha = |s: f64| ((s - self.cs) / r).clamp(-1.0, 1.0).asin();
        SmoothParam {
            t0: alpha(a),
            t1: alpha(b),
            kind: ParamKind::Angle {
                c: self.cs,
                r,
                lo: a,
                hi: b,
            },
        }
    }
}

impl TorquePiece for SmoothSpan {
    /// Where `h' = −μ` on a fall (`f'` rises to its peak at `u = ½` and falls back: at most
    /// one root on each side, by bisection to round-off), the peak slope `u = ½`, where `|h''|`
    /// peaks, and the law's knots: between them `h'` and `h''` are monotone.
    fn cuts(&self, mu: f64) -> Vec<f64> {
        let p = &self.piece;
        let l = p.s1 - p.s0;
        let mut u: Vec<f64> = vec![0.5];
        let ua = p.law.peak_acceleration_at();
        if ua > 0.0 && ua < 0.5 {
            u.push(ua);
            u.push(1.0 - ua);
        }
        u.extend_from_slice(p.law.knots());
        let mut cuts: Vec<f64> = u.iter().map(|&u| p.s0 + u * l).collect();
        if p.rise() < 0.0 && mu > 0.0 && p.steepest_slope() > mu {
            // h' = Δh f'/Δs = −μ ⇔ f' = μ Δs/|Δh|, on each monotone half of f'
            let target = mu * l / p.rise().abs();
            for (lo, hi, rising) in [(0.0, 0.5, true), (0.5, 1.0, false)] {
                let (mut a, mut b) = (lo, hi);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if m <= a || m >= b {
                        break;
                    }
                    if (p.law.eval(m).f1 < target) == rising {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                cuts.push(p.s0 + 0.5 * (a + b) * l);
            }
        }
        cuts.retain(|&c| c > self.s0 && c < self.s1);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        cuts
    }
    /// `h` is monotone and `|h'|` unimodal (peak at the midpoint), so their sups are at an
    /// end or the midpoint; `|h''|`, `|h'''|` are bounded by their value at an end plus the
    /// next derivative's global bound times half the width (Taylor from the nearer end,
    /// tightening as the span shrinks); `|h''''|` by the law's
    /// [`crate::MotionLaw::fourth_derivative_bound`]. An offset curve gives infinite bounds
    /// (the torque analysis runs on the pitch law).
    fn bounds(&self, a: f64, b: f64) -> DerivativeBounds {
        let p = &self.piece;
        // callers clip a sub-span to the piece: at round-off it may come out reversed
        let (a, b) = (a.min(b), a.max(b));
        if self.offset != 0.0 {
            return DerivativeBounds {
                h: f64::INFINITY,
                d1_max: f64::INFINITY,
                d1: f64::INFINITY,
                d2: f64::INFINITY,
                d3: f64::INFINITY,
                d4: f64::INFINITY,
            };
        }
        let l = p.s1 - p.s0;
        let dh = p.rise().abs();
        let (c3, c4) = (
            p.law.peak_jerk() * dh / (l * l * l),
            p.law.fourth_derivative_bound() * dh / (l * l * l * l),
        );
        let half = 0.5 * (b - a);
        let mid = (0.5 * (p.s0 + p.s1)).clamp(a, b);
        let d1 = p.dh(a).abs().max(p.dh(b).abs()).max(p.dh(mid).abs());
        let d1_max = p.dh(a).max(p.dh(b)).max(p.dh(mid));
        let d2 = (p.d2h(a).abs().max(p.d2h(b).abs()) + c3 * half).min(p.peak_d2h());
        let d3 = (p.d3h(a).abs().max(p.d3h(b).abs()) + c4 * half).min(c3);
        DerivativeBounds {
            h: p.h(a).abs().max(p.h(b).abs()),
            d1_max,
            d1,
            d2,
            d3,
            d4: c4,
        }
    }
    /// `s = t`: the closed forms are analytic between the knots.
    fn smooth_param(&self, a: f64, b: f64) -> SmoothParam {
        SmoothParam {
            t0: a,
            t1: b,
            kind: ParamKind::Identity,
        }
    }
}

impl TorquePiece for Segment {
    fn cuts(&self, mu: f64) -> Vec<f64> {
        match self {
            Segment::Line(g) => g.cuts(mu),
            Segment::Arc(g) => g.cuts(mu),
            Segment::Smooth(g) => g.cuts(mu),
        }
    }
    fn bounds(&self, a: f64, b: f64) -> DerivativeBounds {
        match self {
            Segment::Line(g) => g.bounds(a, b),
            Segment::Arc(g) => g.bounds(a, b),
            Segment::Smooth(g) => g.bounds(a, b),
        }
    }
    fn smooth_param(&self, a: f64, b: f64) -> SmoothParam {
        match self {
            Segment::Line(g) => g.smooth_param(a, b),
            Segment::Arc(g) => g.smooth_param(a, b),
            Segment::Smooth(g) => g.smooth_param(a, b),
        }
    }
}

/// A piece of one slider's law: one segment between two cuts, with one motion, one torque
/// sign, and contact either everywhere or nowhere on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SliderPiece {
    /// The segment.
    pub seg: Segment,
    /// Span start, m.
    pub s0: f64,
    /// Span end, m.
    pub s1: f64,
    /// The motion (sets the wall and guide friction's sign).
    pub motion: Motion,
    /// True where the force balance is ≥ 0 on the whole piece.
    pub contact: bool,
    /// True where the slider's torque is ≥ 0 (counted by the clipped "without assist" sum).
    pub drives: bool,
    /// True on a line: the torque is affine in `s`.
    pub straight: bool,
}

/// The fixed coefficients of one slider's force balance and torque at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Forces {
    /// Preload, N.
    pub preload: f64,
    /// Wall plus guide friction, N.
    pub friction: f64,
    /// Spring rate, N/m.
    pub k: f64,
    /// `m ω² r_p²`, N·m (multiplies `h''` in 1/m).
    pub c: f64,
    /// Tip friction `μ_c`.
    pub mu: f64,
    /// Pitch radius, m.
    pub r: f64,
}

impl Forces {
    pub(crate) fn new(loads: &SliderLoads, omega: f64, r: f64) -> Forces {
        Forces {
            preload: loads.preload,
            friction: loads.wall_friction + loads.guide_friction,
            k: loads.spring_rate,
            c: loads.mass * omega * omega * r * r,
            mu: loads.contact_friction,
            r,
        }
    }

    /// `F0 + F_friction sign(v)` of a motion, N.
    pub(crate) fn a0(&self, m: Motion) -> f64 {
        self.preload + self.friction * m.sign()
    }

    /// The force balance of a segment at `s` for a motion, N.
    pub(crate) fn balance(&self, g: &Segment, s: f64, m: Motion) -> f64 {
        self.a0(m) + self.k * g.h(s) + self.c * g.d2h(s)
    }

    /// `tan(β + φ_c) = (h' + μ)/(1 − μ h')`.
    pub(crate) fn tan_friction(&self, slope: f64) -> f64 {
        (slope + self.mu) / (1.0 - self.mu * slope)
    }

    /// Torque `τ = r_p B tan(β + φ)` of a piece at `s` and its derivative `dτ/ds`, N·m and N.
    pub(crate) fn torque(&self, p: &SliderPiece, s: f64) -> (f64, f64) {
        if !p.contact {
            return (0.0, 0.0);
        }
        let g = &p.seg;
        let (h1, h2, h3) = (g.dh(s), g.d2h(s), g.d3h(s));
        let b = self.a0(p.motion) + self.k * g.h(s) + self.c * h2;
        let bs = self.k * h1 + self.c * h3;
        let den = 1.0 - self.mu * h1;
        let t = (h1 + self.mu) / den;
        let dt = (1.0 + self.mu * self.mu) / (den * den);
        (self.r * b * t, self.r * (bs * t + b * dt * h2))
    }

    /// A bound of `|d²τ/ds²|` of a piece over `[a, b]`, N/m, from the kind's derivative bounds:
    /// `τ_ss = r (B_ss g + 2 B_s g' h'' + B g'' h''² + B g' h''')` with `g = tan(β + φ)` as a
    /// function of `h'`, `g' = (1 + μ²)/(1 − μh')²`, `g'' = 2μ(1 + μ²)/(1 − μh')³`.
    pub(crate) fn torque_curvature_bound(&self, p: &SliderPiece, a: f64, b: f64) -> f64 {
        if !p.contact || p.straight {
            return 0.0;
        }
        let d = p.seg.bounds(a.max(p.s0), b.min(p.s1));
        let bmax = self.a0(p.motion).abs() + self.k * d.h + self.c * d.d2;
        let bs = self.k * d.d1 + self.c * d.d3;
        let bss = self.k * d.d2 + self.c * d.d4;
        let den = 1.0 - self.mu * d.d1_max.max(0.0);
        if !(den > 0.0) {
            return f64::INFINITY;
        }
        let mu1 = 1.0 + self.mu * self.mu;
        let g0 = (d.d1 + self.mu) / den;
        let g1 = mu1 / (den * den);
        let g2 = 2.0 * self.mu * mu1 / (den * den * den);
        self.r * (bss * g0 + 2.0 * bs * g1 * d.d2 + bmax * g2 * d.d2 * d.d2 + bmax * g1 * d.d3)
    }
}

/// Most cells of one smooth piece's branch and bound (roots or minimum of the balance).
const MAX_CELLS: usize = 200_000;

/// Relative tolerance of the smallest force balance on a smooth piece (of the larger of it
/// and the balance at the piece's ends). Each halving of a cell quarters its sag, so this costs
/// a few cells more than a looser one; the property tests compare the separation margin to
/// 1e-12 of the largest balance.
const BALANCE_TOLERANCE: f64 = 1e-14;

impl Forces {
    /// `d/ds` of the force balance, N/m.
    fn balance_slope(&self, g: &Segment, s: f64) -> f64 {
        self.k * g.dh(s) + self.c * g.d3h(s)
    }

    /// A bound of `|d²B/ds²| = |k h'' + c h''''|` over `[a, b]`, N/m².
    fn balance_curvature_bound(&self, g: &Segment, a: f64, b: f64) -> f64 {
        let d = g.bounds(a, b);
        self.k * d.d2 + self.c * d.d4
    }

    /// The sign changes of the force balance of a smooth segment over `[x, y]` for `motion`,
    /// sorted: branch and bound with `|B''| ≤ M` on each cell of width `w` — a cell is free of
    /// roots when `min(B(a), B(b)) − M w²/8 > 0` (or the same for `−B`), holds exactly one when
    /// `B` changes sign and `|B'(a)| > M w` (then `B` is monotone on it: bisection to
    /// round-off), and is halved otherwise; a cell that reaches round-off width unresolved (a
    /// tangency of the balance with 0) gives its midpoint.
    pub(crate) fn smooth_balance_roots(&self, g: &Segment, x: f64, y: f64, m: Motion) -> Vec<f64> {
        let b = |s: f64| self.balance(g, s, m);
        let mut roots = Vec::new();
        let mut stack = vec![(x, b(x), y, b(y))];
        let mut cells = 0usize;
        while let Some((a, ba, c, bc)) = stack.pop() {
            cells += 1;
            let w = c - a;
            let big_m = self.balance_curvature_bound(g, a, c);
            let sag = big_m * w * w / 8.0;
            if (ba > 0.0 && bc > 0.0 && ba.min(bc) > sag)
                || (ba < 0.0 && bc < 0.0 && (-ba).min(-bc) > sag)
            {
                continue;
            }
            let mid = 0.5 * (a + c);
            let changes = (ba >= 0.0) != (bc >= 0.0);
            let monotone = self.balance_slope(g, a).abs() > big_m * w;
            if changes && monotone {
                let (mut lo, mut hi) = (a, c);
                for _ in 0..200 {
                    let t = 0.5 * (lo + hi);
                    if t <= lo || t >= hi {
                        break;
                    }
                    if (b(t) >= 0.0) == (ba >= 0.0) {
                        lo = t;
                    } else {
                        hi = t;
                    }
                }
                roots.push(hi);
                continue;
            }
            if monotone || mid <= a || mid >= c || cells >= MAX_CELLS {
                // monotone without a sign change: no root; unresolved at round-off: a touch
                if !monotone && (changes || ba.abs().min(bc.abs()) <= sag) {
                    roots.push(mid);
                }
                continue;
            }
            let bm = b(mid);
            stack.push((mid, bm, c, bc));
            stack.push((a, ba, mid, bm));
        }
        roots.sort_by(f64::total_cmp);
        roots.dedup();
        roots
    }

    /// A lower bound of the balance over the cell `[a, c]` from its end values: the smaller end
    /// where the slope at `a` exceeds what the curvature bound `M` allows to turn within the
    /// cell (monotone), else `min(B(a), B(c)) − M w²/8`.
    fn balance_cell_lower(&self, g: &Segment, (a, ba): (f64, f64), (c, bc): (f64, f64)) -> f64 {
        let w = c - a;
        let big_m = self.balance_curvature_bound(g, a, c);
        if self.balance_slope(g, a).abs() > big_m * w {
            ba.min(bc)
        } else {
            ba.min(bc) - big_m * w * w / 8.0
        }
    }

    /// Whether the force balance of a smooth segment stays ≥ 0 over `[x, y]` for `motion`,
    /// proven by branch and bound as [`Forces::smooth_balance_min`] but stopping at the first
    /// negative value (false) or once every cell's lower bound is ≥ 0 (true); a cell left
    /// unresolved at round-off width or past the cell budget counts as not proven (false).
    pub(crate) fn smooth_balance_holds(&self, g: &Segment, x: f64, y: f64, m: Motion) -> bool {
        let b = |s: f64| self.balance(g, s, m);
        let (bx, by) = (b(x), b(y));
        if bx < 0.0 || by < 0.0 {
            return false;
        }
        let mut stack = vec![(x, bx, y, by)];
        let mut cells = 0usize;
        while let Some((a, ba, c, bc)) = stack.pop() {
            cells += 1;
            let lower = self.balance_cell_lower(g, (a, ba), (c, bc));
            if lower >= 0.0 {
                continue;
            }
            let mid = 0.5 * (a + c);
            if mid <= a || mid >= c || cells >= MAX_CELLS {
                return false;
            }
            let bm = b(mid);
            if bm < 0.0 {
                return false;
            }
            stack.push((mid, bm, c, bc));
            stack.push((a, ba, mid, bm));
        }
        true
    }

    /// The smallest force balance of a smooth segment over `[x, y]` for `motion`, N, and where:
    /// branch and bound as [`Forces::smooth_balance_roots`], a cell discarded once
    /// `min(B(a), B(b)) − M w²/8` (or, where `B` is monotone, its lower end value) is within
    /// [`BALANCE_TOLERANCE`] of the best value found (relative to the larger of it and the
    /// balance at the ends, plus 1e-15 N): the value is attained and no more than that above
    /// the true minimum.
    pub(crate) fn smooth_balance_min(&self, g: &Segment, x: f64, y: f64, m: Motion) -> (f64, f64) {
        let b = |s: f64| self.balance(g, s, m);
        let (bx, by) = (b(x), b(y));
        let mut best = if bx <= by { (bx, x) } else { (by, y) };
        let scale = bx.abs().max(by.abs());
        let mut stack = vec![(x, bx, y, by)];
        let mut cells = 0usize;
        while let Some((a, ba, c, bc)) = stack.pop() {
            cells += 1;
            let lower = self.balance_cell_lower(g, (a, ba), (c, bc));
            let tol = BALANCE_TOLERANCE * best.0.abs().max(scale) + 1e-15;
            let mid = 0.5 * (a + c);
            if lower >= best.0 - tol || mid <= a || mid >= c || cells >= MAX_CELLS {
                continue;
            }
            let bm = b(mid);
            if bm < best.0 {
                best = (bm, mid);
            }
            stack.push((mid, bm, c, bc));
            stack.push((a, ba, mid, bm));
        }
        best
    }
}

/// The motion of a segment between two cuts, from its slope at `s` (lines: a slope within
/// [`crate::FLAT_SLOPE`] is a dwell; curves change sign only at their cuts).
pub(crate) fn motion_of(g: &Segment, s: f64) -> Motion {
    let m = g.dh(s);
    match g {
        Segment::Line(_) => motion_of_slope(m),
        // monotone: the slider moves the whole span (its slope is below FLAT_SLOPE only
        // within a hair of the flat ends, where it still moves)
        Segment::Smooth(p) => smooth_motion(p),
        _ if m > 0.0 => Motion::Retract,
        _ if m < 0.0 => Motion::Advance,
        _ => Motion::Dwell,
    }
}

/// Every piece of one slider's law, in order of `s` over `[0, 2π r_p)`: each segment cut by
/// [`TorquePiece::cuts`] and where the force balance changes sign (contact lost or regained;
/// the balance is monotone on a cut piece, so one bisection to round-off finds the root).
pub(crate) fn slider_pieces(segments: &[Segment], f: &Forces) -> Vec<SliderPiece> {
    let mut out = Vec::new();
    for g in segments {
        let mut cuts = g.cuts(f.mu);
        cuts.push(g.start());
        cuts.push(g.end());
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let straight = matches!(g, Segment::Line(_));
        for w in cuts.windows(2) {
            let (x, y) = (w[0], w[1]);
            if !(y > x) {
                continue;
            }
            let mid = 0.5 * (x + y);
            let motion = motion_of(g, mid);
            let drives = f.tan_friction(g.dh(mid)) >= 0.0;
            let piece = |s0, s1, contact| SliderPiece {
                seg: *g,
                s0,
                s1,
                motion,
                contact,
                drives,
                straight,
            };
            let (bx, by) = (f.balance(g, x, motion), f.balance(g, y, motion));
            if let Segment::Smooth(_) = g {
                // the balance of a smooth piece need not be monotone between the cuts: its
                // sign changes by branch and bound
                let mut ends = vec![x];
                ends.extend(f.smooth_balance_roots(g, x, y, motion));
                ends.push(y);
                for e in ends.windows(2) {
                    if e[1] > e[0] {
                        let mid = 0.5 * (e[0] + e[1]);
                        out.push(piece(e[0], e[1], f.balance(g, mid, motion) >= 0.0));
                    }
                }
                continue;
            }
            if (bx >= 0.0) == (by >= 0.0) {
                out.push(piece(x, y, bx >= 0.0));
                continue;
            }
            // one root: bisect to round-off
            let (mut lo, mut hi) = (x, y);
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if m <= lo || m >= hi {
                    break;
                }
                if (f.balance(g, m, motion) >= 0.0) == (bx >= 0.0) {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            out.push(piece(x, hi, bx >= 0.0));
            out.push(piece(hi, y, by >= 0.0));
        }
    }
    out
}
