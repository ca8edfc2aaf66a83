//! [`MotionLaw`]: the normalised motion laws `f(u)`, `u ∈ [0, 1]`, with closed-form derivatives.

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;

use super::error::SmoothError;

/// Value and first three derivatives of a normalised law at one `u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawValue {
    /// `f(u)`.
    pub f: f64,
    /// `f'(u)`.
    pub f1: f64,
    /// `f''(u)`.
    pub f2: f64,
    /// `f'''(u)`.
    pub f3: f64,
}

/// Peak factor of the modified sine: `1 / (4 + π)` scales its pieces.
const MS: f64 = 1.0 / (4.0 + PI);
/// Peak acceleration of the modified trapezoid, `A = 8π / (2 + π)`.
const MT_A: f64 = 8.0 * PI / (2.0 + PI);

/// A normalised motion law: `f: [0, 1] → [0, 1]`, `f(0) = 0`, `f(1) = 1`, nondecreasing.
///
/// Every law except [`MotionLaw::Line`] has `f'(0) = f'(1) = 0`, and every law is point
/// symmetric, `f(u) + f(1 − u) = 1`, so `∫₀¹ f du = ½` exactly. A rise of `Δh` over `Δs` is
/// `h = h₀ + Δh f((s − s₀)/Δs)`: its slope is `Δh f'/Δs`, its `h''` is `Δh f''/Δs²`, its
/// `h'''` is `Δh f'''/Δs³`. The constants (standard cam-design definitions, e.g. Norton,
/// *Cam Design and Manufacturing Handbook*, ch. 3; checked by the tests):
///
/// | law | `c_v = max f'` | `c_a = max |f''|` | `c_j = max |f'''|` | `sup |f''''|` (bound) |
/// |---|---|---|---|---|
/// | line | 1 | 0 | 0 | 0 |
/// | cycloidal | 2 | 2π ≈ 6.2832 | 4π² ≈ 39.478 | 8π³ |
/// | harmonic | π/2 ≈ 1.5708 | π²/2 ≈ 4.9348 | π³/2 ≈ 15.503 | π⁴/2 |
/// | 3-4-5 | 15/8 = 1.875 | 10√3/3 ≈ 5.7735 | 60 | 360 |
/// | 4-5-6-7 | 35/16 = 2.1875 | 84√5/25 ≈ 7.5132 | 52.5 | 840 |
/// | modified sine | 4π/(4+π) ≈ 1.7596 | 4π²/(4+π) ≈ 5.5280 | 16π³/(4+π) ≈ 69.466 | 64π⁴/(4+π) |
/// | modified trapezoid | 2 | 8π/(2+π) ≈ 4.8881 | 32π²/(2+π) ≈ 61.425 | 128π³/(2+π) |
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub enum MotionLaw {
    /// `f = u`: constant velocity (the line of lines-and-arcs laws; `f'(0) = 1`).
    #[default]
    Line,
    /// Cycloidal: `f = u − sin(2πu)/(2π)`, `f' = 1 − cos 2πu`, `f'' = 2π sin 2πu`,
    /// `f''' = 4π² cos 2πu`. Acceleration zero at both ends.
    Cycloidal,
    /// Simple harmonic: `f = (1 − cos πu)/2`, `f' = (π/2) sin πu`, `f'' = (π²/2) cos πu`,
    /// `f''' = −(π³/2) sin πu`. Its acceleration steps by `π²/2` at a dwell.
    Harmonic,
    /// 3-4-5 polynomial: `f = 10u³ − 15u⁴ + 6u⁵`, `f' = 30u²(1 − u)²`,
    /// `f'' = 60u(1 − u)(1 − 2u)`, `f''' = 60 − 360u + 360u²`.
    Poly345,
    /// 4-5-6-7 polynomial: `f = 35u⁴ − 84u⁵ + 70u⁶ − 20u⁷`, `f' = 140u³(1 − u)³`,
    /// `f'' = 420u²(1 − u)²(1 − 2u)`, `f''' = 840u(1 − u)(1 − 5u + 5u²)`. Jerk zero at the ends.
    Poly4567,
    /// Modified sine (Norton): with `k = 1/(4 + π)`, on `[0, ⅛]`
    /// `f = k(πu − ¼ sin 4πu)`, on `[⅛, ½]` `f = k(2 + πu − (9/4) sin(π(1 + 4u)/3))`, and
    /// `f(u) = 1 − f(1 − u)` on `[½, 1]`; acceleration peak `4π²k` at `u = ⅛`.
    ModifiedSine,
    /// Modified trapezoid (Norton): acceleration `A sin 4πu` on `[0, ⅛]`, `A` on `[⅛, ⅜]`,
    /// `A cos 4π(u − ⅜)` on `[⅜, ½]`, mirrored (odd about `u = ½`) on `[½, 1]`, with
    /// `A = 8π/(2 + π)` so that `f(1) = 1`; `f` is its double integral from `f(0) = f'(0) = 0`.
    ModifiedTrapezoid,
}

impl MotionLaw {
    /// Every law, in the order of the spec names.
    pub const ALL: [MotionLaw; 7] = [
        MotionLaw::Line,
        MotionLaw::Cycloidal,
        MotionLaw::Harmonic,
        MotionLaw::Poly345,
        MotionLaw::Poly4567,
        MotionLaw::ModifiedSine,
        MotionLaw::ModifiedTrapezoid,
    ];

    /// The spec name: `line`, `cycloidal`, `harmonic`, `poly345`, `poly4567`,
    /// `modified-sine`, `modified-trapezoid`.
    pub fn name(self) -> &'static str {
        match self {
            MotionLaw::Line => "line",
            MotionLaw::Cycloidal => "cycloidal",
            MotionLaw::Harmonic => "harmonic",
            MotionLaw::Poly345 => "poly345",
            MotionLaw::Poly4567 => "poly4567",
            MotionLaw::ModifiedSine => "modified-sine",
            MotionLaw::ModifiedTrapezoid => "modified-trapezoid",
        }
    }

    /// True for every law with zero slope at both ends (all but [`MotionLaw::Line`]).
    pub fn has_flat_ends(self) -> bool {
        self != MotionLaw::Line
    }

    /// Peak velocity factor `c_v = max f'` (exact): the steepest slope of a piece is
    /// `c_v Δh/Δs`.
    pub fn peak_velocity(self) -> f64 {
        match self {
            MotionLaw::Line => 1.0,
            MotionLaw::Cycloidal => 2.0,
            MotionLaw::Harmonic => PI / 2.0,
            MotionLaw::Poly345 => 1.875,
            MotionLaw::Poly4567 => 2.1875,
            MotionLaw::ModifiedSine => 4.0 * PI * MS,
            MotionLaw::ModifiedTrapezoid => 2.0,
        }
    }

    /// Where `f'` peaks (exact): `u = ½` for every law (any `u` for the line).
    pub fn peak_velocity_at(self) -> f64 {
        0.5
    }

    /// Peak acceleration factor `c_a = max |f''|` (exact).
    pub fn peak_acceleration(self) -> f64 {
        match self {
            MotionLaw::Line => 0.0,
            MotionLaw::Cycloidal => 2.0 * PI,
            MotionLaw::Harmonic => PI * PI / 2.0,
            MotionLaw::Poly345 => 10.0 * 3f64.sqrt() / 3.0,
            MotionLaw::Poly4567 => 84.0 * 5f64.sqrt() / 25.0,
            MotionLaw::ModifiedSine => 4.0 * PI * PI * MS,
            MotionLaw::ModifiedTrapezoid => MT_A,
        }
    }

    /// A `u ∈ [0, ½]` where `|f''|` reaches [`MotionLaw::peak_acceleration`] (exact; the
    /// trapezoid's plateau `[⅛, ⅜]` is represented by `⅛`).
    pub fn peak_acceleration_at(self) -> f64 {
        match self {
            MotionLaw::Line => 0.0,
            MotionLaw::Cycloidal => 0.25,
            MotionLaw::Harmonic => 0.0,
            MotionLaw::Poly345 => 0.5 - 3f64.sqrt() / 6.0,
            MotionLaw::Poly4567 => 0.5 - 0.5 / 5f64.sqrt(),
            MotionLaw::ModifiedSine | MotionLaw::ModifiedTrapezoid => 0.125,
        }
    }

    /// Peak jerk factor `c_j = max |f'''|` over `(0, 1)` (exact).
    pub fn peak_jerk(self) -> f64 {
        match self {
            MotionLaw::Line => 0.0,
            MotionLaw::Cycloidal => 4.0 * PI * PI,
            MotionLaw::Harmonic => PI.powi(3) / 2.0,
            MotionLaw::Poly345 => 60.0,
            MotionLaw::Poly4567 => 52.5,
            MotionLaw::ModifiedSine => 16.0 * PI.powi(3) * MS,
            MotionLaw::ModifiedTrapezoid => 4.0 * PI * MT_A,
        }
    }

    /// An upper bound of `|f''''|` over `(0, 1)` where it exists (it is piecewise continuous
    /// for every law): the constant the curvature bounds of [`crate::smooth::Smooth`] use.
    /// Exact suprema: cycloidal `8π³`, harmonic `π⁴/2`, 3-4-5 `360`, 4-5-6-7 `840`,
    /// modified sine `64π⁴/(4+π)`, modified trapezoid `16π² A`.
    pub fn fourth_derivative_bound(self) -> f64 {
        match self {
            MotionLaw::Line => 0.0,
            MotionLaw::Cycloidal => 8.0 * PI.powi(3),
            MotionLaw::Harmonic => PI.powi(4) / 2.0,
            MotionLaw::Poly345 => 360.0,
            MotionLaw::Poly4567 => 840.0,
            MotionLaw::ModifiedSine => 64.0 * PI.powi(4) * MS,
            MotionLaw::ModifiedTrapezoid => 16.0 * PI * PI * MT_A,
        }
    }

    /// `f, f', f'', f'''` at `u` (closed form). On the closed interval `[0, 1]` these are
    /// the law's own formulas (at `u = 0` and `u = 1` their one-sided limits, e.g. the
    /// harmonic's `f''(0) = π²/2`); every law is evaluated on `[0, ½]` and mirrored by
    /// `f(u) = 1 − f(1 − u)`, so `f(0) = 0`, `f(1) = 1` and `f'(0) = f'(1) = 0` hold exactly
    /// in `f64`. Outside `[0, 1]` the line continues linearly and the other laws continue as
    /// the dwell they join (`f = 0` or `1`, derivatives 0), their C1 extension. A NaN `u`
    /// gives NaN values.
    pub fn eval(self, u: f64) -> LawValue {
        let half: fn(f64) -> LawValue = match self {
            MotionLaw::Line => {
                return LawValue {
                    f: u,
                    f1: 1.0,
                    f2: 0.0,
                    f3: 0.0,
                };
            }
            MotionLaw::Cycloidal => cycloidal_half,
            MotionLaw::Harmonic => harmonic_half,
            MotionLaw::Poly345 => poly345_half,
            MotionLaw::Poly4567 => poly4567_half,
            MotionLaw::ModifiedSine => modified_sine_half,
            MotionLaw::ModifiedTrapezoid => modified_trapezoid_half,
        };
        if u.is_nan() {
            return LawValue {
                f: f64::NAN,
                f1: f64::NAN,
                f2: f64::NAN,
                f3: f64::NAN,
            };
        }
        if !(0.0..=1.0).contains(&u) {
            let f = if u < 0.0 { 0.0 } else { 1.0 };
            return LawValue {
                f,
                f1: 0.0,
                f2: 0.0,
                f3: 0.0,
            };
        }
        symmetric(u, half)
    }

    /// `f(u)`.
    pub fn f(self, u: f64) -> f64 {
        self.eval(u).f
    }

    /// Exact `∫₀¹ f du`: `½` for every law (point symmetry `f(u) + f(1 − u) = 1`; for the
    /// line, `∫ u du`). The mean lift of a piece is `h₀ + ½ Δh`.
    pub fn area(self) -> f64 {
        0.5
    }

    /// Exact `F(u) = ∫₀ᵘ f(v) dv` (closed form): the area under a clipped part of a piece
    /// is `h₀ (x₁ − x₀) + Δh Δs (F(u₁) − F(u₀))`. Evaluated on `[0, ½]` and mirrored by
    /// `F(u) = (u − ½) + F(1 − u)` (from `f(u) = 1 − f(1 − u)`), so `F(1) = ½` exactly.
    /// Outside `[0, 1]` it integrates the continuation of [`MotionLaw::eval`]: `0` before,
    /// `½ + (u − 1)` after (the line: `u²/2` everywhere). A NaN `u` gives NaN.
    pub fn integral(self, u: f64) -> f64 {
        if self == MotionLaw::Line {
            return 0.5 * u * u;
        }
        if u.is_nan() {
            return f64::NAN;
        }
        if u <= 0.0 {
            return 0.0;
        }
        if u >= 1.0 {
            return 0.5 + (u - 1.0);
        }
        let half = |u: f64| match self {
            MotionLaw::Line => 0.5 * u * u,
            MotionLaw::Cycloidal => {
                // (cos 2πu − 1) = −2 sin² πu
                let sn = (PI * u).sin();
                0.5 * u * u - 2.0 * sn * sn / (4.0 * PI * PI)
            }
            MotionLaw::Harmonic => 0.5 * u - (PI * u).sin() / (2.0 * PI),
            MotionLaw::Poly345 => u.powi(4) * (2.5 + u * (-3.0 + u)),
            MotionLaw::Poly4567 => u.powi(5) * (7.0 + u * (-14.0 + u * (10.0 - 2.5 * u))),
            MotionLaw::ModifiedSine => modified_sine_integral(u),
            MotionLaw::ModifiedTrapezoid => modified_trapezoid_integral(u),
        };
        if u <= 0.5 {
            half(u)
        } else {
            (u - 0.5) + half(1.0 - u)
        }
    }

    /// The points `u ∈ [0, 1]` between which `|f''|` is monotone (exact): `0`, `1`, `½`, the
    /// zeros of `f'''` (`u_a` = [`MotionLaw::peak_acceleration_at`] and `1 − u_a`, plus the
    /// trapezoid's plateau ends) and the knots, sorted. The largest `|f''|` over any
    /// `[u₀, u₁]` is at `u₀`, `u₁` or one of these inside.
    pub fn acceleration_breaks(self) -> Vec<f64> {
        let ua = self.peak_acceleration_at();
        let mut u = vec![0.0, ua, 0.5, 1.0 - ua, 1.0];
        u.extend_from_slice(self.knots());
        sorted(u)
    }

    /// The points `u ∈ [0, 1]` between which `|f'''|` is monotone (exact): `0`, `1`, `½`, the
    /// zeros of `f''''` and the knots (where `f''''` jumps), sorted: cycloidal `0, ½, 1`;
    /// 4-5-6-7 also `½ ± √15/10` (`f'''' = 840 (1 − 2u)(1 − 10u + 10u²)`); the others have
    /// `f''''` of one sign on each half between knots (harmonic `−(π⁴/2) cos πu`, 3-4-5
    /// `720u − 360`, modified sine and trapezoid piecewise sines and cosines that keep their
    /// sign inside a knot interval). The largest `|f'''|` over any `[u₀, u₁]` is at `u₀`, `u₁`
    /// or one of these inside.
    pub fn jerk_breaks(self) -> Vec<f64> {
        let mut u = vec![0.0, 0.5, 1.0];
        if self == MotionLaw::Poly4567 {
            let d = 15f64.sqrt() / 10.0;
            u.push(0.5 - d);
            u.push(0.5 + d);
        }
        u.extend_from_slice(self.knots());
        sorted(u)
    }

    /// The inner knots of a piecewise law, where its formula changes (its `f''''` jumps
    /// there; `f` to `f'''` are continuous): modified sine `⅛, ⅞`; modified trapezoid
    /// `⅛, ⅜, ⅝, ⅞`; none for the others.
    pub fn knots(self) -> &'static [f64] {
        match self {
            MotionLaw::ModifiedSine => &[0.125, 0.875],
            MotionLaw::ModifiedTrapezoid => &[0.125, 0.375, 0.625, 0.875],
            _ => &[],
        }
    }
}

fn sorted(mut u: Vec<f64>) -> Vec<f64> {
    u.sort_by(f64::total_cmp);
    u.dedup();
    u
}

fn cycloidal_half(u: f64) -> LawValue {
    let (sn, cs) = (2.0 * PI * u).sin_cos();
    LawValue {
        f: u - sn / (2.0 * PI),
        f1: 1.0 - cs,
        f2: 2.0 * PI * sn,
        f3: 4.0 * PI * PI * cs,
    }
}

fn harmonic_half(u: f64) -> LawValue {
    let (sn, cs) = (PI * u).sin_cos();
    LawValue {
        f: 0.5 * (1.0 - cs),
        f1: 0.5 * PI * sn,
        f2: 0.5 * PI * PI * cs,
        f3: -0.5 * PI.powi(3) * sn,
    }
}

fn poly345_half(u: f64) -> LawValue {
    let w = 1.0 - u;
    LawValue {
        f: u * u * u * (10.0 - 15.0 * u + 6.0 * u * u),
        f1: 30.0 * u * u * w * w,
        f2: 60.0 * u * w * (1.0 - 2.0 * u),
        f3: 60.0 - 360.0 * u + 360.0 * u * u,
    }
}

fn poly4567_half(u: f64) -> LawValue {
    let w = 1.0 - u;
    let u3 = u * u * u;
    LawValue {
        f: u3 * u * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u))),
        f1: 140.0 * u3 * w * w * w,
        f2: 420.0 * u * u * w * w * (1.0 - 2.0 * u),
        f3: 840.0 * u * w * (1.0 - 5.0 * u + 5.0 * u * u),
    }
}

/// Extends a law given on `[0, ½]` to `[0, 1]` by `f(u) = 1 − f(1 − u)`.
fn symmetric(u: f64, half: fn(f64) -> LawValue) -> LawValue {
    if u <= 0.5 {
        half(u)
    } else {
        let v = half(1.0 - u);
        LawValue {
            f: 1.0 - v.f,
            f1: v.f1,
            f2: -v.f2,
            f3: v.f3,
        }
    }
}

fn modified_sine_half(u: f64) -> LawValue {
    if u <= 0.125 {
        let (sn, cs) = (4.0 * PI * u).sin_cos();
        LawValue {
            f: MS * (PI * u - 0.25 * sn),
            f1: MS * PI * (1.0 - cs),
            f2: MS * 4.0 * PI * PI * sn,
            f3: MS * 16.0 * PI.powi(3) * cs,
        }
    } else {
        let (sn, cs) = (PI * (1.0 + 4.0 * u) / 3.0).sin_cos();
        LawValue {
            f: MS * (2.0 + PI * u - 2.25 * sn),
            f1: MS * PI * (1.0 - 3.0 * cs),
            f2: MS * 4.0 * PI * PI * sn,
            f3: MS * 16.0 * PI.powi(3) / 3.0 * cs,
        }
    }
}

/// `∫₀ᵘ f` of the modified sine on `[0, ½]`.
fn modified_sine_integral(u: f64) -> f64 {
    // ∫ k(πv − ¼ sin 4πv) = k(πv²/2 + (cos 4πv − 1)/(16π)), cos x − 1 = −2 sin²(x/2)
    let first = |u: f64| {
        let sn = (2.0 * PI * u).sin();
        MS * (0.5 * PI * u * u - 2.0 * sn * sn / (16.0 * PI))
    };
    if u <= 0.125 {
        return first(u);
    }
    // ∫ k(2 + πv − (9/4) sin(π(1 + 4v)/3)) = k(2v + πv²/2 + (27/(16π)) cos(π(1 + 4v)/3))
    let g = |u: f64| {
        MS * (2.0 * u + 0.5 * PI * u * u + 27.0 / (16.0 * PI) * (PI * (1.0 + 4.0 * u) / 3.0).cos())
    };
    first(0.125) + g(u) - g(0.125)
}

/// `∫₀ᵘ f` of the modified trapezoid on `[0, ½]` (the triple integral of its acceleration).
fn modified_trapezoid_integral(u: f64) -> f64 {
    let a = MT_A;
    let k = 4.0 * PI;
    let v1 = a / k;
    let f1 = a / k * (0.125 - 1.0 / k);
    let v2 = v1 + 0.25 * a;
    let f2 = f1 + 0.25 * v1 + 0.5 * a * 0.0625;
    // F at the knots: ∫₀^⅛ (a/k)(v − sin(kv)/k) = (a/k)(1/128 + (cos(π/2) − 1)/k²)
    let big1 = a / k * (1.0 / 128.0 - 1.0 / (k * k));
    let big2 = big1 + 0.25 * f1 + v1 / 32.0 + a / 384.0;
    if u <= 0.125 {
        let sn = (0.5 * k * u).sin();
        a / k * (0.5 * u * u - 2.0 * sn * sn / (k * k))
    } else if u <= 0.375 {
        let t = u - 0.125;
        big1 + t * (f1 + t * (0.5 * v1 + t * a / 6.0))
    } else {
        let t = u - 0.375;
        big2 + f2 * t + 0.5 * v2 * t * t + a * (t / (k * k) - (k * t).sin() / (k * k * k))
    }
}

fn modified_trapezoid_half(u: f64) -> LawValue {
    let a = MT_A;
    let k = 4.0 * PI;
    // State at the knots u = 1/8 and u = 3/8 (double integrals of the acceleration).
    let v1 = a / k;
    let f1 = a / k * (0.125 - 1.0 / k);
    let v2 = v1 + 0.25 * a;
    let f2 = f1 + 0.25 * v1 + 0.5 * a * 0.0625;
    if u <= 0.125 {
        let (sn, cs) = (k * u).sin_cos();
        LawValue {
            f: a / k * (u - sn / k),
            f1: a / k * (1.0 - cs),
            f2: a * sn,
            f3: k * a * cs,
        }
    } else if u <= 0.375 {
        let t = u - 0.125;
        LawValue {
            f: f1 + v1 * t + 0.5 * a * t * t,
            f1: v1 + a * t,
            f2: a,
            f3: 0.0,
        }
    } else {
        let t = u - 0.375;
        let (sn, cs) = (k * t).sin_cos();
        LawValue {
            f: f2 + v2 * t + a * (1.0 - cs) / (k * k),
            f1: v2 + a * sn / k,
            f2: a * cs,
            f3: -k * a * sn,
        }
    }
}

impl fmt::Display for MotionLaw {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MotionLaw {
    type Err = SmoothError;
    fn from_str(s: &str) -> Result<MotionLaw, SmoothError> {
        MotionLaw::ALL
            .iter()
            .copied()
            .find(|l| l.name() == s)
            .ok_or_else(|| SmoothError::UnknownLaw { name: s.to_owned() })
    }
}
