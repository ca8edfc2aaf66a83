//! Interval enclosures with first derivatives: what the contact-stress branch and bound needs
//! to bound a function and its slope over a cell of the law.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A closed interval `[lo, hi]` (`lo ≤ hi`); `[−∞, ∞]` where nothing is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Iv {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Iv {
    /// The interval of one number.
    pub(crate) fn point(v: f64) -> Iv {
        Iv { lo: v, hi: v }
    }

    /// `centre ± radius` (`radius ≥ 0`).
    pub(crate) fn around(centre: f64, radius: f64) -> Iv {
        Iv {
            lo: centre - radius,
            hi: centre + radius,
        }
    }

    /// Everything.
    pub(crate) fn entire() -> Iv {
        Iv {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }

    fn of(a: f64, b: f64, c: f64, d: f64) -> Iv {
        let lo = a.min(b).min(c).min(d);
        let hi = a.max(b).max(c).max(d);
        if lo.is_nan() || hi.is_nan() {
            Iv::entire()
        } else {
            Iv { lo, hi }
        }
    }

    /// `√x` over the non-negative part (a negative part is round-off of a quantity ≥ 0).
    pub(crate) fn sqrt(self) -> Iv {
        Iv {
            lo: self.lo.max(0.0).sqrt(),
            hi: self.hi.max(0.0).sqrt(),
        }
    }

    fn contains_zero(self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }
}

impl Add for Iv {
    type Output = Iv;
    fn add(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo + o.lo,
            hi: self.hi + o.hi,
        }
    }
}

impl Sub for Iv {
    type Output = Iv;
    fn sub(self, o: Iv) -> Iv {
        Iv {
            lo: self.lo - o.hi,
            hi: self.hi - o.lo,
        }
    }
}

impl Neg for Iv {
    type Output = Iv;
    fn neg(self) -> Iv {
        Iv {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Iv {
    type Output = Iv;
    fn mul(self, o: Iv) -> Iv {
        if self.lo == self.hi && o.lo == o.hi {
            return Iv::point(self.lo * o.lo);
        }
        Iv::of(
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        )
    }
}

impl Div for Iv {
    type Output = Iv;
    fn div(self, o: Iv) -> Iv {
        if o.contains_zero() {
            return Iv::entire();
        }
        if self.lo == self.hi && o.lo == o.hi {
            return Iv::point(self.lo / o.lo);
        }
        self * Iv::of(1.0 / o.lo, 1.0 / o.hi, 1.0 / o.lo, 1.0 / o.hi)
    }
}

/// A value and its derivative, each enclosed by an interval (forward-mode differentiation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual {
    /// The value.
    pub v: Iv,
    /// Its derivative.
    pub d: Iv,
}

impl Dual {
    /// A variable with value `v` and derivative `d`.
    pub(crate) fn new(v: Iv, d: Iv) -> Dual {
        Dual { v, d }
    }

    /// A constant.
    pub(crate) fn constant(c: f64) -> Dual {
        Dual {
            v: Iv::point(c),
            d: Iv::point(0.0),
        }
    }

    /// `√x`, `(√x)' = x' / (2 √x)`.
    pub(crate) fn sqrt(self) -> Dual {
        let r = self.v.sqrt();
        Dual {
            v: r,
            d: self.d / (Iv::point(2.0) * r),
        }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.v + o.v, self.d + o.d)
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.v - o.v, self.d - o.d)
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.v * o.v, self.d * o.v + self.v * o.d)
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let q = self.v / o.v;
        Dual::new(q, (self.d - q * o.d) / o.v)
    }
}

impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, c: f64) -> Dual {
        Dual::new(self.v * Iv::point(c), self.d * Iv::point(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_encloses_a_quotient_and_its_slope() {
        // f(t) = √(1 + t²) / (1 − t/2) on t ∈ [0.1, 0.2]
        let t = Dual::new(Iv { lo: 0.1, hi: 0.2 }, Iv::point(1.0));
        let f = (Dual::constant(1.0) + t * t).sqrt() / (Dual::constant(1.0) - t * 0.5);
        for j in 0..=100 {
            let x = 0.1 + 0.1 * j as f64 / 100.0;
            let v = (1.0 + x * x).sqrt() / (1.0 - 0.5 * x);
            let e = 1e-7;
            let g = |x: f64| (1.0 + x * x).sqrt() / (1.0 - 0.5 * x);
            let d = (g(x + e) - g(x - e)) / (2.0 * e);
            assert!(f.v.lo <= v && v <= f.v.hi);
            assert!(f.d.lo <= d + 1e-6 && d - 1e-6 <= f.d.hi);
        }
    }

    #[test]
    fn iv_division_by_an_interval_with_zero_is_entire() {
        let q = Iv::point(1.0) / Iv { lo: -1.0, hi: 1.0 };
        assert_eq!(q, Iv::entire());
    }
}
