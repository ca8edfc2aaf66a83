//! A circular arc of lift law, with every derivative in closed form.

use crate::curve::{LiftCurve, SlopeSplit};

/// Which half of its circle an arc lies on, seen from the cam (below the curve).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Bend {
    /// Upper half, centre below the curve: a crest, `h'' < 0`.
    Convex,
    /// Lower half, centre above the curve: a valley, `h'' > 0`.
    Concave,
}

impl Bend {
    /// `+1` for a crest, `-1` for a valley: `h = h_c + sign · sqrt(R² - (s - s_c)²)`.
    pub fn sign(self) -> f64 {
        match self {
            Bend::Convex => 1.0,
            Bend::Concave => -1.0,
        }
    }
}

/// A circular arc `h(s) = h_c ± sqrt(R² − (s − s_c)²)` over `[s0, s1]`, with
/// `|s − s_c| < R` on the whole span (no vertical tangent).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Centre abscissa, m.
    pub cs: f64,
    /// Centre lift, m.
    pub ch: f64,
    /// Radius, m.
    pub radius: f64,
    /// Start abscissa, m.
    pub s0: f64,
    /// End abscissa, m.
    pub s1: f64,
    /// Crest or valley.
    pub bend: Bend,
}

impl Arc {
    /// An arc of the given centre, radius, span and bend.
    pub fn new(cs: f64, ch: f64, radius: f64, s0: f64, s1: f64, bend: Bend) -> Arc {
        Arc {
            cs,
            ch,
            radius,
            s0,
            s1,
            bend,
        }
    }

    /// `sqrt(R² − u²)` computed as `sqrt((R−u)(R+u))` for accuracy near the vertical.
    fn q(&self, s: f64) -> f64 {
        let u = s - self.cs;
        ((self.radius - u) * (self.radius + u)).max(0.0).sqrt()
    }

    /// The same arc moved by `ds` along `s`.
    pub fn shifted(&self, ds: f64) -> Arc {
        Arc {
            cs: self.cs + ds,
            s0: self.s0 + ds,
            s1: self.s1 + ds,
            ..*self
        }
    }

    /// Splits at `s` into two arcs of the same circle.
    pub fn split_at(&self, s: f64) -> (Arc, Arc) {
        (Arc { s1: s, ..*self }, Arc { s0: s, ..*self })
    }

    /// The parallel arc at distance `d` on the cam side (below the curve): radius `R − d` for
    /// a crest, `R + d` for a valley, same centre. `None` when the crest shrinks to a point
    /// (`R − d` at most `tol`): the offset curve then has a sharp edge at the centre.
    pub fn offset_down(&self, d: f64, tol: f64) -> Option<Arc> {
        let r = self.radius - self.bend.sign() * d;
        if r <= tol {
            return None;
        }
        let k = r / self.radius;
        Some(Arc {
            radius: r,
            s0: self.cs + (self.s0 - self.cs) * k,
            s1: self.cs + (self.s1 - self.cs) * k,
            ..*self
        })
    }

    /// True when the span stays strictly inside `(s_c − R, s_c + R)`.
    pub fn is_function_of_s(&self) -> bool {
        (self.s0 - self.cs).abs() < self.radius && (self.s1 - self.cs).abs() < self.radius
    }
}

impl LiftCurve for Arc {
    fn start(&self) -> f64 {
        self.s0
    }
    fn end(&self) -> f64 {
        self.s1
    }
    fn h(&self, s: f64) -> f64 {
        self.ch + self.bend.sign() * self.q(s)
    }
    fn dh(&self, s: f64) -> f64 {
        -self.bend.sign() * (s - self.cs) / self.q(s)
    }
    fn d2h(&self, s: f64) -> f64 {
        let q = self.q(s);
        -self.bend.sign() * self.radius * self.radius / (q * q * q)
    }
    fn d3h(&self, s: f64) -> f64 {
        let q = self.q(s);
        -self.bend.sign() * 3.0 * self.radius * self.radius * (s - self.cs) / q.powi(5)
    }
    fn curvature(&self, _s: f64) -> f64 {
        -self.bend.sign() / self.radius
    }
    fn slope_split(&self) -> SlopeSplit {
        // dh/ds changes sign only at the apex s = cs.
        let apex = self.cs.clamp(self.s0, self.s1);
        let (before, after) = (apex - self.s0, self.s1 - apex);
        match self.bend {
            Bend::Convex => SlopeSplit {
                rising: before,
                falling: after,
                flat: 0.0,
            },
            Bend::Concave => SlopeSplit {
                rising: after,
                falling: before,
                flat: 0.0,
            },
        }
    }
    fn max_rise_slope(&self) -> f64 {
        // dh/ds is monotone along an arc: its extremes are at the ends.
        self.dh(self.s0).max(self.dh(self.s1)).max(0.0)
    }
    fn max_fall_slope(&self) -> f64 {
        (-self.dh(self.s0)).max(-self.dh(self.s1)).max(0.0)
    }
    fn area(&self) -> f64 {
        let r = self.radius;
        let prim = |s: f64| {
            let u = s - self.cs;
            0.5 * (u * self.q(s) + r * r * (u / r).clamp(-1.0, 1.0).asin())
        };
        self.ch * self.length() + self.bend.sign() * (prim(self.s1) - prim(self.s0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn crest() -> Arc {
        Arc::new(0.0, 0.0, 2.0, -1.0, 1.5, Bend::Convex)
    }

    #[test]
    fn arc_value_slope_curvature_closed_form() {
        let a = crest();
        // at u = 1: q = sqrt(3)
        let q = 3f64.sqrt();
        assert_relative_eq!(a.h(1.0), q, epsilon = 1e-15);
        assert_relative_eq!(a.dh(1.0), -1.0 / q, epsilon = 1e-15);
        assert_relative_eq!(a.d2h(1.0), -4.0 / (q * q * q), epsilon = 1e-14);
        assert_relative_eq!(a.d3h(1.0), -12.0 / q.powi(5), epsilon = 1e-14);
        assert_relative_eq!(a.curvature(1.0), -0.5, epsilon = 1e-15);
        // generic curvature formula agrees with the closed form
        let d1 = a.dh(0.7);
        assert_relative_eq!(
            a.d2h(0.7) / (1.0 + d1 * d1).powf(1.5),
            -0.5,
            epsilon = 1e-14
        );
        let v = Arc {
            bend: Bend::Concave,
            ..a
        };
        assert_relative_eq!(v.h(1.0), -q, epsilon = 1e-15);
        assert_relative_eq!(v.dh(1.0), 1.0 / q, epsilon = 1e-15);
        assert_relative_eq!(v.curvature(0.0), 0.5, epsilon = 1e-15);
    }

    #[test]
    fn arc_derivatives_match_finite_differences() {
        let a = crest();
        let e = 1e-5;
        for &s in &[-0.9, -0.3, 0.0, 0.4, 1.2] {
            let fd1 = (a.h(s + e) - a.h(s - e)) / (2.0 * e);
            let fd2 = (a.dh(s + e) - a.dh(s - e)) / (2.0 * e);
            let fd3 = (a.d2h(s + e) - a.d2h(s - e)) / (2.0 * e);
            assert_relative_eq!(a.dh(s), fd1, epsilon = 1e-8);
            assert_relative_eq!(a.d2h(s), fd2, epsilon = 1e-7);
            assert_relative_eq!(a.d3h(s), fd3, epsilon = 1e-6);
        }
    }

    #[test]
    fn arc_apex_split() {
        let a = crest();
        let sp = a.slope_split();
        assert_relative_eq!(sp.rising, 1.0, epsilon = 1e-15);
        assert_relative_eq!(sp.falling, 1.5, epsilon = 1e-15);
        assert_eq!(sp.flat, 0.0);
        let v = Arc {
            bend: Bend::Concave,
            ..a
        };
        assert_relative_eq!(v.slope_split().rising, 1.5, epsilon = 1e-15);
        // apex outside the span: all on one side
        let right = Arc::new(0.0, 0.0, 2.0, 0.5, 1.5, Bend::Convex);
        assert_relative_eq!(right.slope_split().falling, 1.0, epsilon = 1e-15);
        assert_eq!(right.slope_split().rising, 0.0);
    }

    #[test]
    fn arc_extreme_slopes_at_ends() {
        let a = crest();
        assert_relative_eq!(a.max_rise_slope(), 1.0 / 3f64.sqrt(), epsilon = 1e-15);
        let q = (4.0f64 - 2.25).sqrt();
        assert_relative_eq!(a.max_fall_slope(), 1.5 / q, epsilon = 1e-15);
    }

    #[test]
    fn arc_area_matches_quadrature() {
        let a = Arc::new(0.3, 1.0, 2.0, -1.2, 1.7, Bend::Concave);
        let n = 200_000;
        let h = a.length() / n as f64;
        let quad: f64 = (0..n).map(|i| a.h(a.s0 + (i as f64 + 0.5) * h) * h).sum();
        assert_relative_eq!(a.area(), quad, epsilon = 1e-9);
    }

    #[test]
    fn arc_offset_radii() {
        let a = crest();
        let o = a.offset_down(0.5, 1e-12).unwrap();
        assert_eq!(o.radius, 1.5);
        assert_relative_eq!(o.s0, -0.75, epsilon = 1e-15);
        assert!(a.offset_down(2.0, 1e-12).is_none());
        let v = Arc {
            bend: Bend::Concave,
            ..a
        }
        .offset_down(0.5, 1e-12)
        .unwrap();
        assert_eq!(v.radius, 2.5);
    }
}
