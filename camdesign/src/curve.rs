//! The capability traits every segment kind implements ([`LiftCurve`]) and the split of a
//! segment by the sign of its slope ([`SlopeSplit`]).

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
