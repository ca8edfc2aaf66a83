//! [`Smooth`]: a rise or fall of the developed plane following a [`MotionLaw`].

use crate::curve::{LiftCurve, SlopeSplit};
use crate::line::FLAT_SLOPE;

use super::error::SmoothError;
use super::law::{LawValue, MotionLaw};

/// Default relative width of the certified interval of [`Smooth::min_radius`].
pub const RADIUS_REL_TOLERANCE: f64 = 1e-9;

/// Evaluation budget of the branch and bound of [`Smooth::min_radius`].
const RADIUS_MAX_EVALUATIONS: usize = 400_000;

/// A piece `h(s) = h₀ + Δh f((s − s₀)/Δs)` from `(s0, h0)` to `(s1, h1)`, `s1 > s0`,
/// `Δh = h1 − h0` (a rise if positive, a fall if negative), `Δs = s1 − s0`, `f` a
/// [`MotionLaw`]. Every figure is closed form except [`Smooth::min_radius`], which is a
/// certified interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Smooth {
    /// Start abscissa, m.
    pub s0: f64,
    /// Lift at the start, m.
    pub h0: f64,
    /// End abscissa, m.
    pub s1: f64,
    /// Lift at the end, m.
    pub h1: f64,
    /// The normalised law.
    pub law: MotionLaw,
}

/// A node of the branch and bound of [`Smooth::min_radius`]: `g = |κ|` and `g'` at `u`, and
/// the law's `f'`, `|f''|`, `|f'''|` there (for the cell's own bound of `|κ_uu|`).
#[derive(Debug, Clone, Copy)]
struct Node {
    u: f64,
    g: f64,
    dg: f64,
    f1: f64,
    f2: f64,
    f3: f64,
}

/// A certified enclosure of the smallest radius of curvature of a piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadiusBound {
    /// Proven lower bound of the smallest radius, m (`INFINITY` for a straight piece).
    pub lower: f64,
    /// The smallest radius found at an evaluated point, an upper bound of the true minimum, m.
    pub upper: f64,
    /// Abscissa where `upper` was found (on the first half; the minimum repeats at the
    /// mirror point `s0 + s1 − s` with the opposite bend), m.
    pub s: f64,
}

impl Smooth {
    /// A checked piece: finite coordinates and `s1 > s0`.
    pub fn new(s0: f64, h0: f64, s1: f64, h1: f64, law: MotionLaw) -> Result<Smooth, SmoothError> {
        let piece = Smooth {
            s0,
            h0,
            s1,
            h1,
            law,
        };
        piece.validate()?;
        Ok(piece)
    }

    /// Checks what [`Smooth::new`] checks, for a piece built from its public fields.
    pub fn validate(&self) -> Result<(), SmoothError> {
        for (name, value) in [
            ("s0", self.s0),
            ("h0", self.h0),
            ("s1", self.s1),
            ("h1", self.h1),
        ] {
            if !value.is_finite() {
                return Err(SmoothError::InvalidInput {
                    name,
                    value,
                    rule: "must be finite",
                });
            }
        }
        if !(self.s1 > self.s0) {
            return Err(SmoothError::InvalidInput {
                name: "s1 - s0",
                value: self.s1 - self.s0,
                rule: "the piece must run forward in s (s1 > s0)",
            });
        }
        Ok(())
    }

    /// Height change `Δh = h1 − h0`, m.
    pub fn rise(&self) -> f64 {
        self.h1 - self.h0
    }

    /// Mean slope `Δh/Δs`.
    pub fn mean_slope(&self) -> f64 {
        self.rise() / (self.s1 - self.s0)
    }

    fn u(&self, s: f64) -> f64 {
        (s - self.s0) / (self.s1 - self.s0)
    }

    fn at(&self, s: f64) -> LawValue {
        self.law.eval(self.u(s))
    }

    /// The same piece moved by `ds` along `s`.
    pub fn shifted(&self, ds: f64) -> Smooth {
        Smooth {
            s0: self.s0 + ds,
            s1: self.s1 + ds,
            ..*self
        }
    }

    /// Steepest `|dh/ds|` over the piece, `c_v |Δh|/Δs` (exact), at `s = (s0 + s1)/2`.
    pub fn steepest_slope(&self) -> f64 {
        self.law.peak_velocity() * self.mean_slope().abs()
    }

    /// Largest `|d²h/ds²|`, `c_a |Δh|/Δs²` (exact).
    pub fn peak_d2h(&self) -> f64 {
        let l = self.s1 - self.s0;
        self.law.peak_acceleration() * self.rise().abs() / (l * l)
    }

    /// Largest `|d³h/ds³|` inside the span, `c_j |Δh|/Δs³` (exact).
    pub fn peak_d3h(&self) -> f64 {
        let l = self.s1 - self.s0;
        self.law.peak_jerk() * self.rise().abs() / (l * l * l)
    }

    /// The curvature in the variable `u` and its `u`-derivative: with `a = Δh/Δs²`,
    /// `m = Δh/Δs`, `q = 1 + m² f'²`: `κ = a f'' q^{-3/2}`,
    /// `dκ/du = a (f''' q^{-3/2} − 3 m² f' f''² q^{-5/2})`.
    fn kappa_u(&self, u: f64) -> (f64, f64, LawValue) {
        let l = self.s1 - self.s0;
        let m = self.rise() / l;
        let a = m / l;
        let v = self.law.eval(u);
        let q = 1.0 + m * m * v.f1 * v.f1;
        let q15 = q * q.sqrt();
        (
            a * v.f2 / q15,
            a * (v.f3 / q15 - 3.0 * m * m * v.f1 * v.f2 * v.f2 / (q15 * q)),
            v,
        )
    }

    /// Bound of `|d²κ/du²|` (a.e.) on a cell `[a, b] ⊂ [0, ½]`. Differentiating `dκ/du`,
    /// `κ_uu = a (f'''' q^{-3/2} − 9 m² f' f'' f''' q^{-5/2} − 3 m² f''³ q^{-5/2}
    /// + 15 m⁴ f'² f''³ q^{-7/2})`. On `[0, ½]` `f'' ≥ 0`, so `f' ≥ 0` grows: `f' ≤ F1 = f'(b)`
    /// and `q ≥ Q = 1 + m² f'(a)²`; with `F2`, `F3` bounds of `|f''|`, `|f'''|` on the cell,
    /// `c₄` = [`MotionLaw::fourth_derivative_bound`] and `m² f'² ≤ q`,
    /// `|κ_uu| ≤ |a| (c₄ Q^{-3/2} + 9 F2 F3 min(m² F1 Q^{-5/2}, |m| Q^{-2}) + 18 m² F2³ Q^{-5/2})`.
    /// With `Q = 1` and the law's global constants this is the piece's global bound; the local
    /// one is far smaller on a steep piece, whose curvature peaks where `f''` is small.
    fn kappa_uu_bound(&self, f1_min: f64, f1_max: f64, f2_max: f64, f3_max: f64) -> f64 {
        let l = self.s1 - self.s0;
        let m = self.rise() / l;
        let a = m / l;
        let c4 = self.law.fourth_derivative_bound();
        let q = 1.0 + m * m * f1_min * f1_min;
        let q15 = q * q.sqrt();
        let q25 = q15 * q;
        let cross = (m * m * f1_max / q25).min(m.abs() / (q * q));
        a.abs() * (c4 / q15 + 9.0 * f2_max * f3_max * cross + 18.0 * m * m * f2_max.powi(3) / q25)
    }

    /// Certified smallest radius of curvature of the piece in the developed plane, with the
    /// enclosure of relative width about `rel_tol` ([`RADIUS_REL_TOLERANCE`] by default).
    ///
    /// Every law is point symmetric, so `κ(s0 + s1 − s) = −κ(s)`: the crest and the valley
    /// have the same smallest radius, and on the first half `κ` has the sign of `Δh`
    /// (`f'' ≥ 0` on `[0, ½]`). The maximum of `g = |κ|` on `u ∈ [0, ½]` is found by branch
    /// and bound: on a cell `[a, b]` of width `w`, with `M` the cell's bound of
    /// `|κ_uu|` above (from `f'`, `|f''|`, `|f'''|` at its ends and the law's breaks inside),
    /// `g ≤ max(g(a) + max(g'(a), 0) w/2, g(b) + max(−g'(b), 0) w/2) + M w²/8`
    /// (Taylor from the nearer end), so cells whose bound is below the best value found are
    /// discarded and the rest halved. The result holds up to the rounding of the `f64`
    /// evaluation (relative ~1e-15). Returns an infinite radius for a straight piece.
    pub fn min_radius(&self, rel_tol: f64) -> RadiusBound {
        let l = self.s1 - self.s0;
        if self.law.peak_acceleration() == 0.0 || self.rise() == 0.0 {
            return RadiusBound {
                lower: f64::INFINITY,
                upper: f64::INFINITY,
                s: self.s0,
            };
        }
        let rel = if rel_tol.is_finite() && rel_tol > 0.0 {
            rel_tol.max(1e-14)
        } else {
            RADIUS_REL_TOLERANCE
        };
        let sign = self.rise().signum();
        let node = |u: f64| {
            let (k, dk, v) = self.kappa_u(u);
            Node {
                u,
                g: sign * k,
                dg: sign * dk,
                f1: v.f1,
                f2: v.f2.abs(),
                f3: v.f3.abs(),
            }
        };
        // the largest |f''| (|f'''|) over a cell is at an end or at one of the law's breaks
        // inside it, where it stops being monotone (`acceleration_breaks`, `jerk_breaks`)
        let inner = |u: f64| u > 0.0 && u < 0.5;
        let f2_breaks: Vec<(f64, f64)> = (self.law.acceleration_breaks().into_iter())
            .filter(|&u| inner(u))
            .map(|u| (u, self.law.eval(u).f2.abs()))
            .collect();
        let f3_breaks: Vec<(f64, f64)> = (self.law.jerk_breaks().into_iter())
            .filter(|&u| inner(u))
            .map(|u| (u, self.law.eval(u).f3.abs()))
            .collect();
        let cell_max = |breaks: &[(f64, f64)], a: f64, b: f64, ends: f64| {
            breaks
                .iter()
                .filter(|(u, _)| *u > a && *u < b)
                .fold(ends, |m, (_, v)| m.max(*v))
        };
        let n0 = 64usize;
        let mut best = (0.0f64, 0.0f64);
        let mut pts = Vec::with_capacity(n0 + 1);
        for i in 0..=n0 {
            let v = node(0.5 * i as f64 / n0 as f64);
            if v.g > best.0 {
                best = (v.g, v.u);
            }
            pts.push(v);
        }
        let mut stack: Vec<(Node, Node)> = pts.windows(2).map(|w| (w[0], w[1])).collect();
        let bound = |a: &Node, b: &Node| {
            let w = b.u - a.u;
            let f2 = cell_max(&f2_breaks, a.u, b.u, a.f2.max(b.f2));
            let f3 = cell_max(&f3_breaks, a.u, b.u, a.f3.max(b.f3));
            let big_m = self.kappa_uu_bound(a.f1.max(0.0), b.f1.max(a.f1), f2, f3);
            let left = a.g + a.dg.max(0.0) * 0.5 * w;
            let right = b.g + (-b.dg).max(0.0) * 0.5 * w;
            left.max(right) + big_m * w * w / 8.0
        };
        let mut pruned_max = 0.0f64;
        let mut evaluations = n0 + 1;
        while let Some((a, b)) = stack.pop() {
            let ub = bound(&a, &b);
            if ub <= best.0 * (1.0 + rel) {
                pruned_max = pruned_max.max(ub);
                continue;
            }
            if evaluations >= RADIUS_MAX_EVALUATIONS || b.u - a.u <= f64::EPSILON {
                pruned_max = pruned_max.max(ub);
                continue;
            }
            let vm = node(0.5 * (a.u + b.u));
            evaluations += 1;
            if vm.g > best.0 {
                best = (vm.g, vm.u);
            }
            stack.push((a, vm));
            stack.push((vm, b));
        }
        let upper_kappa = pruned_max.max(best.0);
        RadiusBound {
            lower: 1.0 / upper_kappa,
            upper: 1.0 / best.0,
            s: self.s0 + best.1 * l,
        }
    }

    /// The point of the pitch curve at `s` moved by the signed distance `offset` along the
    /// unit normal to the cam side, `n = (h', −1)/√(1 + h'²)` (exact): with `offset = ρ` the
    /// cam surface of a tip of radius `ρ`; with `offset = ρ − d` the centre path of a tool of
    /// radius `d` cutting that surface from the follower side (the surface offset up by `d`,
    /// as [`crate::CamLaw::offset_up`]); a negative offset lies above the pitch curve.
    pub fn offset_point(&self, s: f64, offset: f64) -> (f64, f64) {
        let d1 = self.dh(s);
        let n = 1.0 / (1.0 + d1 * d1).sqrt();
        (s + offset * d1 * n, self.h(s) - offset * n)
    }

    /// Signed curvature of the offset curve at the point [`Smooth::offset_point`] of `s`:
    /// `κ / (1 + δ κ)`, `δ` the offset (for `δ > 0` the crest radius shrinks by `δ` and the
    /// valley radius grows by `δ`; the reverse for `δ < 0`). Infinite or of the wrong sign
    /// where `1 + δκ ≤ 0` (the offset folds).
    pub fn offset_curvature(&self, s: f64, offset: f64) -> f64 {
        let k = self.curvature(s);
        k / (1.0 + offset * k)
    }

    /// Checks that the offset by the signed distance `offset` (m) is regular,
    /// `1 + δκ > 0` everywhere: `|δ|` must be below the certified smallest radius, of the
    /// crests for `δ > 0` and of the valleys for `δ < 0` (the same figure: the laws are point
    /// symmetric). Where the enclosure straddles `|δ|` the piece is refused too (the bound
    /// cannot prove it regular). Returns the radius enclosure on success.
    pub fn check_offset(&self, offset: f64) -> Result<RadiusBound, SmoothError> {
        self.validate()?;
        if !offset.is_finite() {
            return Err(SmoothError::InvalidInput {
                name: "offset",
                value: offset,
                rule: "must be finite",
            });
        }
        let r = self.min_radius(RADIUS_REL_TOLERANCE);
        if offset != 0.0 && r.lower <= offset.abs() {
            // `r.s` lies on the first half, where κ has the sign of Δh: a valley of a rise,
            // a crest of a fall. The crest of a rise (and the valley of a fall) is its mirror.
            let crest_first = self.rise() < 0.0;
            let s = if (offset > 0.0) == crest_first {
                r.s
            } else {
                self.s0 + self.s1 - r.s
            };
            return Err(SmoothError::Undercut {
                law: self.law.name(),
                side: if offset > 0.0 { "crest" } else { "valley" },
                s,
                radius: r.upper,
                radius_lower: r.lower,
                offset,
            });
        }
        Ok(r)
    }

    /// The offset curve as a graph over its own abscissa `x`: returns `(σ, Y(x), Y'(x))`
    /// with `σ` the pitch abscissa whose offset point has abscissa `x`. `x(σ) = σ + δ h'/√(1+h'²)`
    /// increases (`dx/dσ = 1 + δκ > 0` when [`Smooth::check_offset`] passed), so `σ` is found
    /// by a safeguarded Newton iteration to full precision; `Y' = h'(σ)`. For `offset = 0`
    /// this is the pitch curve itself. Meant for the flat-ended laws, whose offset spans
    /// exactly `[s0, s1]` (the search stays in that span).
    pub fn offset_graph(&self, x: f64, offset: f64) -> (f64, f64, f64) {
        let rho = offset;
        if rho == 0.0 {
            return (x, self.h(x), self.dh(x));
        }
        let xo = |s: f64| self.offset_point(s, rho).0;
        let (mut lo, mut hi) = (self.s0, self.s1);
        // The ends of a flat-ended law are fixed points of the offset map.
        let mut s = x.clamp(lo, hi);
        for _ in 0..100 {
            let fx = xo(s) - x;
            if fx == 0.0 {
                break;
            }
            if fx > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            let d = 1.0 + rho * self.curvature(s);
            let mut next = s - fx / d;
            let inside = next > lo && next < hi;
            if !inside || !d.is_finite() || d <= 0.0 {
                next = 0.5 * (lo + hi);
            }
            if (next - s).abs() <= 1e-17 * (1.0 + s.abs()) || hi - lo <= 0.0 {
                s = next;
                break;
            }
            s = next;
        }
        let (_, y) = self.offset_point(s, rho);
        (s, y, self.dh(s))
    }
}

impl LiftCurve for Smooth {
    fn start(&self) -> f64 {
        self.s0
    }
    fn end(&self) -> f64 {
        self.s1
    }
    fn h(&self, s: f64) -> f64 {
        self.h0 + self.rise() * self.at(s).f
    }
    fn dh(&self, s: f64) -> f64 {
        self.mean_slope() * self.at(s).f1
    }
    fn d2h(&self, s: f64) -> f64 {
        let l = self.s1 - self.s0;
        self.rise() / (l * l) * self.at(s).f2
    }
    fn d3h(&self, s: f64) -> f64 {
        let l = self.s1 - self.s0;
        self.rise() / (l * l * l) * self.at(s).f3
    }
    fn slope_split(&self) -> SlopeSplit {
        // f' > 0 on (0, 1) for every law: the whole span rises or falls (the zero slope at
        // the two ends has no length).
        let len = self.length();
        if self.steepest_slope() <= FLAT_SLOPE {
            SlopeSplit {
                flat: len,
                ..Default::default()
            }
        } else if self.rise() > 0.0 {
            SlopeSplit {
                rising: len,
                ..Default::default()
            }
        } else {
            SlopeSplit {
                falling: len,
                ..Default::default()
            }
        }
    }
    fn max_rise_slope(&self) -> f64 {
        let m = self.steepest_slope();
        if self.rise() > 0.0 && m > FLAT_SLOPE {
            m
        } else {
            0.0
        }
    }
    fn max_fall_slope(&self) -> f64 {
        let m = self.steepest_slope();
        if self.rise() < 0.0 && m > FLAT_SLOPE {
            m
        } else {
            0.0
        }
    }
    fn area(&self) -> f64 {
        // ∫₀¹ f = ½ by the point symmetry f(u) + f(1 − u) = 1.
        0.5 * (self.h0 + self.h1) * self.length()
    }
}
