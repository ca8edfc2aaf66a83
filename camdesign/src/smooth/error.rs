//! [`SmoothError`]: what can go wrong with a smooth piece, its offset or its arc fit.

use thiserror::Error;

use crate::error::LawError;

/// An error of a smooth motion-law piece, its offset or its arc-spline fit.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SmoothError {
    /// A motion-law name that is not one of the spec names.
    #[error(
        "unknown motion law {name:?}: expected one of line, cycloidal, harmonic, poly345, poly4567, modified-sine, modified-trapezoid"
    )]
    UnknownLaw {
        /// The name given.
        name: String,
    },
    /// A scalar input outside its valid range.
    #[error("{name} = {}: {rule}", LawError::format_number(*value))]
    InvalidInput {
        /// Name of the input.
        name: &'static str,
        /// Value given (SI).
        value: f64,
        /// What would be right.
        rule: &'static str,
    },
    /// The offset of a piece folds over itself: its distance reaches the smallest radius of
    /// the pitch curve on the side it moves towards (crests for an offset towards the cam,
    /// valleys for one away from it).
    #[error(
        "undercut at s = {} mm: the smallest {side} radius of the {law} piece is {} mm (certified at least {} mm), not above the offset {} mm; lengthen the piece or use a smaller tip or tool",
        LawError::format_mm(*s),
        LawError::format_mm(*radius),
        LawError::format_mm(*radius_lower),
        LawError::format_mm(*offset)
    )]
    Undercut {
        /// Motion law of the piece (spec name).
        law: &'static str,
        /// `crest` or `valley`: the side where the offset folds.
        side: &'static str,
        /// Abscissa of the smallest radius on that side, m.
        s: f64,
        /// Smallest radius found, m.
        radius: f64,
        /// Certified lower bound of the smallest radius, m.
        radius_lower: f64,
        /// The signed offset asked (towards the cam positive), m.
        offset: f64,
    },
    /// The arc fit could not certify the tolerance within its piece budget.
    #[error(
        "arc fit of the {law} piece from s = {} mm to {} mm: tolerance {} mm not certified within {pieces} arcs; raise the tolerance",
        LawError::format_mm(*s0),
        LawError::format_mm(*s1),
        LawError::format_mm(*tolerance),
    )]
    FitFailed {
        /// Motion law of the piece (spec name).
        law: &'static str,
        /// Start of the piece, m.
        s0: f64,
        /// End of the piece, m.
        s1: f64,
        /// Tolerance asked, m.
        tolerance: f64,
        /// Arc budget that was exhausted.
        pieces: usize,
    },
}
