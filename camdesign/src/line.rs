//! A straight segment of lift law.

use crate::curve::{LiftCurve, SlopeSplit};

/// Slopes with `|dh/ds|` at most this are flat (a dwell).
pub const FLAT_SLOPE: f64 = 1e-12;

/// A straight segment from `(s0, h0)` to `(s1, h1)` in the developed plane, `s1 > s0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Start abscissa, m.
    pub s0: f64,
    /// Lift at the start, m.
    pub h0: f64,
    /// End abscissa, m.
    pub s1: f64,
    /// Lift at the end, m.
    pub h1: f64,
}

impl Line {
    /// A line between two points of the developed plane.
    pub fn new(s0: f64, h0: f64, s1: f64, h1: f64) -> Line {
        Line { s0, h0, s1, h1 }
    }

    /// Constant slope `dh/ds`.
    pub fn slope(&self) -> f64 {
        (self.h1 - self.h0) / (self.s1 - self.s0)
    }

    /// The same line moved by `ds` along `s`.
    pub fn shifted(&self, ds: f64) -> Line {
        Line::new(self.s0 + ds, self.h0, self.s1 + ds, self.h1)
    }

    /// Splits at `s` into two lines.
    pub fn split_at(&self, s: f64) -> (Line, Line) {
        let h = self.h(s);
        (
            Line::new(self.s0, self.h0, s, h),
            Line::new(s, h, self.s1, self.h1),
        )
    }

    /// The line moved by `d` along its unit normal pointing down (into the cam, `-h` side).
    pub fn offset_down(&self, d: f64) -> Line {
        let (ns, nh) = self.down_normal();
        Line::new(
            self.s0 + d * ns,
            self.h0 + d * nh,
            self.s1 + d * ns,
            self.h1 + d * nh,
        )
    }

    /// Unit normal pointing to the cam side (`h` decreasing).
    pub fn down_normal(&self) -> (f64, f64) {
        let (ds, dh) = (self.s1 - self.s0, self.h1 - self.h0);
        let len = ds.hypot(dh);
        (dh / len, -ds / len)
    }
}

impl LiftCurve for Line {
    fn start(&self) -> f64 {
        self.s0
    }
    fn end(&self) -> f64 {
        self.s1
    }
    fn h(&self, s: f64) -> f64 {
        let t = (s - self.s0) / (self.s1 - self.s0);
        self.h0 + (self.h1 - self.h0) * t
    }
    fn dh(&self, _s: f64) -> f64 {
        self.slope()
    }
    fn d2h(&self, _s: f64) -> f64 {
        0.0
    }
    fn d3h(&self, _s: f64) -> f64 {
        0.0
    }
    fn curvature(&self, _s: f64) -> f64 {
        0.0
    }
    fn slope_split(&self) -> SlopeSplit {
        let len = self.length();
        let m = self.slope();
        if m.abs() <= FLAT_SLOPE {
            SlopeSplit {
                flat: len,
                ..Default::default()
            }
        } else if m > 0.0 {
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
        let m = self.slope();
        if m > FLAT_SLOPE { m } else { 0.0 }
    }
    fn max_fall_slope(&self) -> f64 {
        let m = self.slope();
        if m < -FLAT_SLOPE { -m } else { 0.0 }
    }
    fn area(&self) -> f64 {
        0.5 * (self.h0 + self.h1) * self.length()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_values_and_derivatives() {
        let l = Line::new(1.0, 2.0, 3.0, 6.0);
        assert_eq!(l.h(1.0), 2.0);
        assert_eq!(l.h(3.0), 6.0);
        assert!((l.h(2.5) - 5.0).abs() < 1e-15);
        assert_eq!(l.dh(2.0), 2.0);
        assert_eq!(l.d2h(2.0), 0.0);
        assert_eq!(l.d3h(2.0), 0.0);
        assert_eq!(l.curvature(2.0), 0.0);
        assert!((l.area() - 8.0).abs() < 1e-15);
    }

    #[test]
    fn line_slope_split_by_sign() {
        assert_eq!(Line::new(0.0, 0.0, 2.0, 1.0).slope_split().rising, 2.0);
        assert_eq!(Line::new(0.0, 1.0, 2.0, 0.0).slope_split().falling, 2.0);
        assert_eq!(Line::new(0.0, 1.0, 2.0, 1.0).slope_split().flat, 2.0);
        assert_eq!(Line::new(0.0, 1.0, 2.0, 0.0).max_fall_slope(), 0.5);
        assert_eq!(Line::new(0.0, 1.0, 2.0, 0.0).max_rise_slope(), 0.0);
    }

    #[test]
    fn line_offset_is_parallel_at_distance() {
        let l = Line::new(0.0, 0.0, 1.0, 1.0);
        let o = l.offset_down(0.5);
        assert!((o.slope() - 1.0).abs() < 1e-15);
        // distance from (0,0) to the offset line x - y - c = 0
        let d = (o.s0 - o.h0).abs() / 2f64.sqrt();
        assert!((d - 0.5).abs() < 1e-15);
        assert!(o.h0 < 0.0, "offset goes to the cam side");
    }

    #[test]
    fn line_split_keeps_points() {
        let (a, b) = Line::new(0.0, 0.0, 4.0, 2.0).split_at(1.0);
        assert_eq!(a.s1, 1.0);
        assert!((a.h1 - 0.5).abs() < 1e-15);
        assert_eq!(b.s0, 1.0);
        assert_eq!(b.h1, 2.0);
    }
}
