//! The [`Segment`] enum: one segment of a law, of any kind, delegating to its kind by `match`.

use crate::arc::Arc;
use crate::curve::{LiftCurve, SlopeSplit};
use crate::line::Line;
use crate::smooth::SmoothSpan;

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
