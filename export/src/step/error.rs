//! Errors of the STEP export.

use camdesign::LawError;
use thiserror::Error;

use crate::error::ExportError;

/// A number computed in mm, rounded for a message.
fn n(v: f64) -> String {
    LawError::format_number(v)
}

/// Why the STEP export was refused.
///
/// Fields carry their unit in their name; messages are in millimetres and degrees.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum StepError {
    /// The cam body or the surface was refused by the checks the STL and DXF share
    /// (radii, base height against the lowest point of the surface).
    #[error("{0}")]
    Body(#[from] ExportError),
    /// The fit tolerance is not a finite length in the accepted range.
    #[error(
        "STEP fit tolerance = {} mm: must be a finite length from {} mm to {} mm",
        n(*tolerance_mm),
        n(*min_mm),
        n(*max_mm)
    )]
    BadTolerance {
        /// The tolerance given, mm.
        tolerance_mm: f64,
        /// Finest accepted, mm ([`crate::step::MIN_FIT_TOLERANCE`]).
        min_mm: f64,
        /// Coarsest accepted, mm ([`crate::step::MAX_FIT_TOLERANCE`]).
        max_mm: f64,
    },
    /// A law piece is too short to be a face of its own.
    #[error(
        "law segment {index} (θ = {}° to {}°) is only {} mm long along the pitch circle: a face that narrow is below what CAD programs resolve ({} mm at least); remove or merge the vanishing segment",
        LawError::format_theta(*theta_start_deg),
        LawError::format_theta(*theta_end_deg),
        n(*length_mm),
        n(*min_mm)
    )]
    PieceTooShort {
        /// Index of the segment in the law.
        index: usize,
        /// Start of the segment, degrees.
        theta_start_deg: f64,
        /// End of the segment, degrees.
        theta_end_deg: f64,
        /// Its length along `s = r_p θ`, mm.
        length_mm: f64,
        /// The shortest accepted, mm.
        min_mm: f64,
    },
    /// The B-spline fit of a law piece did not reach the tolerance within the span limit.
    #[error(
        "the B-spline fit of law segment {index} does not reach {} mm near θ = {}° (still {} mm after {spans} spans): the segment's lift is not smooth enough there (nearly vertical?); use a coarser tolerance or a less steep segment",
        n(*tolerance_mm),
        LawError::format_theta(*theta_deg),
        n(*error_mm),
    )]
    FitFailed {
        /// Index of the segment in the law.
        index: usize,
        /// Where the fit is worst, degrees.
        theta_deg: f64,
        /// The tolerance asked for, mm.
        tolerance_mm: f64,
        /// The error reached there, mm.
        error_mm: f64,
        /// Spans used on the segment when it gave up.
        spans: usize,
    },
}
