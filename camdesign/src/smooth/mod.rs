//! Smooth motion laws (cycloidal, harmonic, polynomial, modified sine and trapezoid) as exact
//! pieces of the developed plane, and their arc-spline fits for DXF and machining.

mod biarc;
mod error;
mod fit_law;
mod law;
mod piece;
mod span;

pub use biarc::{
    ArcFit, BREAK_MERGE, DEFAULT_FIT_TOLERANCE, MAX_FIT_PIECES, fit_arc_spline,
    fit_arc_spline_with_breaks,
};
pub use error::SmoothError;
pub use fit_law::{LawFit, LawFitError, SLIVER, fit_law};
pub use law::{LawValue, MotionLaw};
pub use piece::{RADIUS_REL_TOLERANCE, RadiusBound, Smooth};
pub use span::SmoothSpan;
