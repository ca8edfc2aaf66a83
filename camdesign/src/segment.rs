//! The capability traits every segment kind implements, and the [`Segment`] enum.

use crate::smooth::SmoothSpan;
use crate::{Arc, Line};

/// Lengths (along `s`, metres) of the parts of a segment where the lift rises, falls or is flat.
///
/// Rising lift is retraction, falling lift is advance, flat lift is dwell (DESIGN.md §1).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SlopeSplit {
    /// Length with `dh/ds > 0`, m.
    pub rising: f64,
    /// Length with `dh/ds < 0`, m.
    pub falling: f64,
    /// Length with `dh/ds = 0`, m.
    pub flat: f64,
}

impl SlopeSplit {
    /// Total length, m.
    pub fn total(&self) -> f64 {
        self.rising + self.falling + self.flat
    }
}

impl std::ops::Add for SlopeSplit {
    type Output = SlopeSplit;
    fn add(self, o: SlopeSplit) -> SlopeSplit {
        SlopeSplit {
            rising: self.rising + o.rising,
            falling: self.falling + o.falling,
            flat: self.flat + o.flat,
        }
    }
}

/// A piece of lift law `h(s)` over a span `[start, end)` of the developed plane `s = r_p θ`.
///
/// Every method is closed form. `s` outside the span is evaluated on the analytic
/// continuation where one exists; callers locate the segment first.
pub trait LiftCurve {
    /// Start of the span, m.
    fn start(&self) -> f64;
    /// End of the span, m.
    fn end(&self) -> f64;
    /// Length of the span, m.
    fn length(&self) -> f64 {
        self.end() - self.start()
    }
    /// Lift `h(s)`, m.
    fn h(&self, s: f64) -> f64;
    /// Slope `dh/ds` (dimensionless).
    fn dh(&self, s: f64) -> f64;
    /// `d²h/ds²`, 1/m.
    fn d2h(&self, s: f64) -> f64;
    /// `d³h/ds³`, 1/m².
    fn d3h(&self, s: f64) -> f64;
    /// Signed curvature `h'' / (1 + h'²)^{3/2}` of the curve in the developed plane, 1/m.
    /// Positive where the curve bends upward (concave, a valley), negative on a crest.
    fn curvature(&self, s: f64) -> f64 {
        let d1 = self.dh(s);
        self.d2h(s) / (1.0 + d1 * d1).powf(1.5)
    }
    /// Exact split of the span into rising, falling and flat length.
    fn slope_split(&self) -> SlopeSplit;
    /// Largest `dh/ds` over the span where it is positive (0 if it never rises).
    fn max_rise_slope(&self) -> f64;
    /// Largest `-dh/ds` over the span where the lift falls (0 if it never falls).
    fn max_fall_slope(&self) -> f64;
    /// Exact `∫ h ds` over the span, m².
    fn area(&self) -> f64;
}

/// One segment of a cam law in the developed plane: a true line, a true circular arc, or a
/// (part of a) smooth motion-law piece, possibly offset exactly by a tip or tool radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// A straight segment (a dwell is a line of zero slope).
    Line(Line),
    /// A circular arc.
    Arc(Arc),
    /// A smooth motion-law piece (cycloidal, polynomial, …), whole or clipped, on the pitch
    /// curve or offset from it: see [`SmoothSpan`].
    Smooth(SmoothSpan),
}

macro_rules! delegate {
    ($self:ident, $seg:ident => $e:expr) => {
        match $self {
            Segment::Line($seg) => $e,
            Segment::Arc($seg) => $e,
            Segment::Smooth($seg) => $e,
        }
    };
}

impl LiftCurve for Segment {
    fn start(&self) -> f64 {
        delegate!(self, g => g.start())
    }
    fn end(&self) -> f64 {
        delegate!(self, g => g.end())
    }
    fn h(&self, s: f64) -> f64 {
        delegate!(self, g => g.h(s))
    }
    fn dh(&self, s: f64) -> f64 {
        delegate!(self, g => g.dh(s))
    }
    fn d2h(&self, s: f64) -> f64 {
        delegate!(self, g => g.d2h(s))
    }
    fn d3h(&self, s: f64) -> f64 {
        delegate!(self, g => g.d3h(s))
    }
    fn curvature(&self, s: f64) -> f64 {
        delegate!(self, g => g.curvature(s))
    }
    fn slope_split(&self) -> SlopeSplit {
        delegate!(self, g => g.slope_split())
    }
    fn max_rise_slope(&self) -> f64 {
        delegate!(self, g => g.max_rise_slope())
    }
    fn max_fall_slope(&self) -> f64 {
        delegate!(self, g => g.max_fall_slope())
    }
    fn area(&self) -> f64 {
        delegate!(self, g => g.area())
    }
}

impl Segment {
    /// The same segment moved by `ds` along `s` (used to wrap a chain across θ = 0).
    pub fn shifted(&self, ds: f64) -> Segment {
        match self {
            Segment::Line(l) => Segment::Line(l.shifted(ds)),
            Segment::Arc(a) => Segment::Arc(a.shifted(ds)),
            Segment::Smooth(p) => Segment::Smooth(p.shifted(ds)),
        }
    }

    /// Splits the segment at `s` (strictly inside the span) into two of the same kind (a
    /// smooth segment into two clips of the same piece).
    pub fn split_at(&self, s: f64) -> (Segment, Segment) {
        match self {
            Segment::Line(l) => {
                let (a, b) = l.split_at(s);
                (Segment::Line(a), Segment::Line(b))
            }
            Segment::Arc(a) => {
                let (x, y) = a.split_at(s);
                (Segment::Arc(x), Segment::Arc(y))
            }
            Segment::Smooth(p) => {
                let (x, y) = p.split_at(s);
                (Segment::Smooth(x), Segment::Smooth(y))
            }
        }
    }

    /// Lift at the start of the span, m.
    pub fn h_start(&self) -> f64 {
        match self {
            Segment::Line(l) => l.h0,
            Segment::Arc(a) => a.h(a.s0),
            Segment::Smooth(p) => p.h(p.s0),
        }
    }

    /// Lift at the end of the span, m.
    pub fn h_end(&self) -> f64 {
        match self {
            Segment::Line(l) => l.h1,
            Segment::Arc(a) => a.h(a.s1),
            Segment::Smooth(p) => p.h(p.s1),
        }
    }
}

impl From<crate::smooth::Smooth> for Segment {
    /// The whole piece on the pitch curve.
    fn from(piece: crate::smooth::Smooth) -> Segment {
        Segment::Smooth(SmoothSpan::new(piece))
    }
}
