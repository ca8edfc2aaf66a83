//! The spec's ranges and sanity limits, and the checks of one number against them.

use super::error::{Invalid, invalid};
use crate::format::show;

/// Largest slider count accepted (guards memory in later analyses).
pub const MAX_SLIDERS: usize = 1000;
/// Largest jump count accepted.
pub const MAX_JUMPS: u32 = 360;
/// Largest number of polyline corners accepted.
pub const MAX_CORNERS: usize = 10_000;

/// Sanity limit of every number in the spec, in its key's unit.
pub const MAX_VALUE: f64 = 1e6;
/// Largest length in the spec, mm (a cam of a metre is already beyond this tool's purpose).
pub const MAX_LENGTH_MM: f64 = 1000.0;
/// Smallest radius of the capsule and the cam body, mm.
pub const MIN_RADIUS_MM: f64 = 0.01;
/// Finest STL chordal tolerance, mm: the export's [`export::stl::MIN_TOLERANCE`] (0.1 µm).
pub const MIN_CHORDAL_TOLERANCE_MM: f64 = 0.0001;
/// Coarsest STL chordal tolerance, mm.
pub const MAX_CHORDAL_TOLERANCE_MM: f64 = 1.0;
/// Finest machining-table step, degrees: the export's [`export::toolpath::MIN_STEP`].
pub const MIN_TABLE_STEP_DEG: f64 = 0.001;
/// Coarsest machining-table step, degrees.
pub const MAX_TABLE_STEP_DEG: f64 = 10.0;
/// Finest path tolerance, mm: the export's [`export::toolpath::MIN_PATH_TOLERANCE`].
pub const MIN_PATH_TOLERANCE_MM: f64 = 0.0001;
/// Coarsest path tolerance, mm: the export's [`export::toolpath::MAX_PATH_TOLERANCE`].
pub const MAX_PATH_TOLERANCE_MM: f64 = 0.1;
/// Finest arc-spline fit tolerance, mm: the export's [`export::smooth::MIN_FIT_TOLERANCE`].
pub const MIN_FIT_TOLERANCE_MM: f64 = 0.000001;
/// Coarsest arc-spline fit tolerance, mm: the export's [`export::smooth::MAX_FIT_TOLERANCE`].
pub const MAX_FIT_TOLERANCE_MM: f64 = 0.1;
/// Slowest feed, mm/min: below it a wire EDM or a mill is not cutting but standing (and the
/// G-code's inverse-time words would need more digits than a control reads).
pub const MIN_FEED_MM_PER_MIN: f64 = 0.01;
/// Fastest feed, mm/min: 10 m/min, beyond any cutting feed on a part this size.
pub const MAX_FEED_MM_PER_MIN: f64 = 10_000.0;

/// Smallest stroke, mm (1 µm): no tool cuts less, and a smaller one (down to a subnormal
/// number) leaves the optimiser's figures without meaning.
pub const MIN_STROKE_MM: f64 = 0.001;

/// A stroke in mm: from [`MIN_STROKE_MM`] to [`MAX_LENGTH_MM`].
pub(crate) fn stroke_mm(key: &str, v: f64) -> Result<f64, Invalid> {
    let v = positive(key, v, "mm")?;
    if v < MIN_STROKE_MM {
        return Err(invalid(
            key,
            format!(
                "{} mm is below the smallest stroke camforge takes, {MIN_STROKE_MM} mm",
                show(v)
            ),
        ));
    }
    Ok(v)
}

/// `v` with its unit for a message (`0.5 mm`, or `0` for a number without a unit).
fn quantity(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        show(v)
    } else {
        format!("{} {unit}", show(v))
    }
}

pub(crate) fn finite_at_least(key: &str, v: f64, min: f64, unit: &str) -> Result<f64, Invalid> {
    if !v.is_finite() || v < min {
        return Err(invalid(
            key,
            format!("{} must be a finite number ≥ {min}", quantity(v, unit)),
        ));
    }
    let cap = if unit == "mm" {
        MAX_LENGTH_MM
    } else {
        MAX_VALUE
    };
    if v > cap {
        return Err(invalid(
            key,
            format!(
                "{} is beyond the sanity limit of {}",
                quantity(v, unit),
                quantity(cap, unit)
            ),
        ));
    }
    Ok(v)
}

/// A radius in mm: from `MIN_RADIUS_MM` to `MAX_LENGTH_MM`.
pub(crate) fn radius_mm(key: &str, v: f64) -> Result<f64, Invalid> {
    let v = positive(key, v, "mm")?;
    if v < MIN_RADIUS_MM {
        return Err(invalid(
            key,
            format!(
                "{} mm is below the smallest radius camforge takes, {MIN_RADIUS_MM} mm",
                show(v)
            ),
        ));
    }
    Ok(v)
}

pub(crate) fn positive(key: &str, v: f64, unit: &str) -> Result<f64, Invalid> {
    if !v.is_finite() || v <= 0.0 {
        return Err(invalid(
            key,
            format!("{} must be a finite number above 0", quantity(v, unit)),
        ));
    }
    finite_at_least(key, v, 0.0, unit)
}

/// mm → m. Division by 1000 (not multiplication by 1e-3) keeps decimal inputs such as 9.0
/// mm correctly rounded (0.009 m, not 0.009000000000000001).
pub(crate) fn m(mm: f64) -> f64 {
    mm / 1000.0
}
