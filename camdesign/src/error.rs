//! Errors of cam-law construction and geometry.

use thiserror::Error;

/// Why a cam law, a builder input or an offset surface was refused.
///
/// Fields are SI (metres, radians) unless their name carries a unit; messages are written in
/// millimetres and degrees, the units a designer reads, with the numbers rounded by
/// [`LawError::format_number`] and the cam angles reduced to `[0°, 360°)` by
/// [`LawError::format_theta`].
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LawError {
    /// A scalar input is outside its valid range.
    #[error("{name} = {}: {rule}", LawError::format_number(*value))]
    InvalidInput {
        /// Name of the offending input.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The rule it breaks, in words.
        rule: String,
    },
    /// The law has no segments.
    #[error("a cam law needs at least one segment")]
    Empty,
    /// A segment has zero or negative length, or its values are not finite.
    #[error(
        "segment {index} (θ = {theta_start_deg:.4}°..{theta_end_deg:.4}°) is degenerate: {reason}"
    )]
    DegenerateSegment {
        /// Index of the segment in the chain.
        index: usize,
        /// Start angle, degrees.
        theta_start_deg: f64,
        /// End angle, degrees.
        theta_end_deg: f64,
        /// What is wrong with it.
        reason: String,
    },
    /// Consecutive segments leave a gap or overlap in θ, or the chain does not span one revolution.
    #[error(
        "joint {joint} at θ = {}°: segments do not meet in θ (gap {gap_mm:.3e} mm in the developed plane)", LawError::format_theta(*theta_deg)
    )]
    Gap {
        /// Index of the joint (joint j starts segment j).
        joint: usize,
        /// Angle of the joint, degrees.
        theta_deg: f64,
        /// Gap along s, mm (negative = overlap).
        gap_mm: f64,
    },
    /// Consecutive segments disagree in lift (C0) by more than the tolerance.
    #[error(
        "joint {joint} at θ = {}°: lift jumps by {jump_mm:.3e} mm (C0 tolerance 1e-6 mm)", LawError::format_theta(*theta_deg)
    )]
    NotContinuous {
        /// Index of the joint (joint 0 is the closure at θ = 0 = 2π).
        joint: usize,
        /// Angle of the joint, degrees.
        theta_deg: f64,
        /// Lift jump, mm.
        jump_mm: f64,
    },
    /// An arc meets its neighbour with a kink (C1 broken) although arcs must be tangent.
    #[error(
        "joint {joint} at θ = {}°: the slope angle jumps by {jump:.3e} rad where an arc must be tangent (C1 tolerance 1e-9 rad plus the round-off of the arc's ends)",
        LawError::format_theta(*theta_deg)
    )]
    NotTangent {
        /// Index of the joint.
        joint: usize,
        /// Angle of the joint, degrees.
        theta_deg: f64,
        /// Jump of the slope angle, rad.
        jump: f64,
    },
    /// A segment reaches a vertical tangent, so the lift would not be a function of θ.
    #[error(
        "segment {index} (θ = {}°) reaches a vertical tangent: the slope angle must stay below 90°",
        LawError::format_theta(*theta_deg)
    )]
    VerticalTangent {
        /// Index of the segment.
        index: usize,
        /// Angle where it happens, degrees.
        theta_deg: f64,
    },
    /// A polyline corner list is malformed.
    #[error("corner {corner}: {rule}")]
    BadCorner {
        /// Index of the corner.
        corner: usize,
        /// The rule broken.
        rule: String,
    },
    /// Fillets do not fit on the line between two corners.
    #[error(
        "fillets at corner {first} (θ = {}°, radius {} mm) and corner {second} (θ = {}°, radius {} mm) need {needed_mm:.4} mm of the {available_mm:.4} mm line between them (over by {over_mm:.4} mm); they fit if scaled to {first_fit_mm:.4} mm and {second_fit_mm:.4} mm",
        LawError::format_theta(*first_theta_deg),
        LawError::format_number(*first_radius_mm),
        LawError::format_theta(*second_theta_deg),
        LawError::format_number(*second_radius_mm)
    )]
    FilletTooLarge {
        /// The corner at the start of the line.
        first: usize,
        /// Its angle, degrees.
        first_theta_deg: f64,
        /// Its fillet radius, mm.
        first_radius_mm: f64,
        /// The corner at the end of the line.
        second: usize,
        /// Its angle, degrees.
        second_theta_deg: f64,
        /// Its fillet radius, mm.
        second_radius_mm: f64,
        /// Tangent length both fillets need on the line, mm.
        needed_mm: f64,
        /// Length of the line, mm.
        available_mm: f64,
        /// Excess, mm.
        over_mm: f64,
        /// Largest radius of the first fillet that fits at the same ratio, mm.
        first_fit_mm: f64,
        /// Largest radius of the second fillet that fits at the same ratio, mm.
        second_fit_mm: f64,
    },
    /// The follower tip cannot follow the law: the cam surface would be undercut.
    #[error("undercut at θ = {}°: {reason}", LawError::format_theta(*theta_deg))]
    Undercut {
        /// Angle where it happens, degrees.
        theta_deg: f64,
        /// What makes the surface impossible.
        reason: String,
    },
    /// A named builder or model parameter is outside the range where its physics has meaning;
    /// `parameter` says which, so a caller can name the input it came from.
    #[error("{parameter} = {}: {rule}", LawError::format_given(*value))]
    BadParameter {
        /// Which parameter.
        parameter: Parameter,
        /// The value given (SI).
        value: f64,
        /// The rule it breaks, in words, with the bound the caller can act on.
        rule: String,
    },
}

/// The parameters [`LawError::BadParameter`] names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Parameter {
    /// [`crate::Motor::stall_torque`].
    StallTorque,
    /// [`crate::Motor::no_load_speed`].
    NoLoadSpeed,
    /// [`crate::Motor::gear_ratio`].
    GearRatio,
    /// [`crate::Motor::gear_efficiency`].
    GearEfficiency,
    /// [`crate::Motor::max_output_torque`].
    MaxOutputTorque,
    /// [`crate::OscarParams::advance_fraction`].
    AdvanceFraction,
    /// [`crate::OscarParams::dwell_fraction`].
    DwellFraction,
}

impl std::fmt::Display for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Parameter::StallTorque => "stall torque",
            Parameter::NoLoadSpeed => "no-load speed",
            Parameter::GearRatio => "gear ratio",
            Parameter::GearEfficiency => "gear efficiency",
            Parameter::MaxOutputTorque => "max output torque",
            Parameter::AdvanceFraction => "advance fraction",
            Parameter::DwellFraction => "dwell fraction",
        })
    }
}

/// Significant digits of [`LawError::format_number`].
const SIGNIFICANT: i32 = 6;

impl LawError {
    /// A number the caller gave, for a message: as [`LawError::format_number`] where its six
    /// significant digits are the number itself, else with every digit (shortest round trip),
    /// so that `0.99999999999999` is not shown as `1`.
    pub fn format_given(v: f64) -> String {
        let short = LawError::format_number(v);
        if short.parse::<f64>() == Ok(v) || !v.is_finite() {
            short
        } else if (1e-4..1e9).contains(&v.abs()) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    /// A number for a message, rounded to 6 significant digits with the trailing zeros
    /// dropped: `100.02000000000001` → `100.02`, `0.12000000000000001` → `0.12`,
    /// `0.1500123` → `0.150012`, `4` → `4` (the integer digits are all kept:
    /// `125022058`). Magnitudes below 1e-6 or from 1e9 on are written
    /// in scientific notation (`1e-9`, `1.25e12`); non-finite values as Rust writes them.
    /// Every message of `camdesign` and `export` formats its lengths (in mm) and other
    /// computed numbers with it.
    pub fn format_number(v: f64) -> String {
        if v == 0.0 {
            return "0".into();
        }
        if !v.is_finite() {
            return format!("{v}");
        }
        let exp = v.abs().log10().floor() as i32;
        if (-6..9).contains(&exp) {
            let decimals = (SIGNIFICANT - 1 - exp).max(0) as usize;
            let s = format!("{v:.decimals$}");
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            };
            if s == "-0" { "0".into() } else { s }
        } else {
            let s = format!("{:.*e}", (SIGNIFICANT - 1) as usize, v);
            match s.split_once('e') {
                Some((mantissa, e)) if mantissa.contains('.') => {
                    format!(
                        "{}e{e}",
                        mantissa.trim_end_matches('0').trim_end_matches('.')
                    )
                }
                _ => s,
            }
        }
    }

    /// A length given in metres, written in millimetres by [`LawError::format_number`]
    /// (without the unit): `0.00012` → `0.12`.
    pub fn format_mm(metres: f64) -> String {
        LawError::format_number(metres * 1e3)
    }

    /// A cam angle given in degrees, reduced to `[0°, 360°)` and written with 4 decimals
    /// (without the unit): `363.03571` → `3.0357`, `-171.19062` → `188.8094`; a value that
    /// rounds to 360 is written `0.0000`.
    pub fn format_theta(deg: f64) -> String {
        if !deg.is_finite() {
            return format!("{deg}");
        }
        let r = reduce_deg(deg);
        let s = format!("{r:.4}");
        if s == "360.0000" { "0.0000".into() } else { s }
    }
}

/// Reduces an angle in degrees to `[0, 360)`.
pub(crate) fn reduce_deg(deg: f64) -> f64 {
    let r = deg.rem_euclid(360.0);
    if r >= 360.0 { 0.0 } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_for_messages() {
        let f = LawError::format_number;
        assert_eq!(f(100.02000000000001), "100.02");
        assert_eq!(f(0.12000000000000001), "0.12");
        assert_eq!(f(0.1500123), "0.150012");
        assert_eq!(f(4.0), "4");
        assert_eq!(f(-2.5), "-2.5");
        assert_eq!(f(9.9999996), "10");
        assert_eq!(f(125022058.0), "125022058");
        assert_eq!(f(1e-9), "1e-9");
        assert_eq!(f(1.25e12), "1.25e12");
        assert_eq!(f(0.0), "0");
        assert_eq!(f(-1e-12), "-1e-12");
        assert_eq!(LawError::format_mm(0.00012), "0.12");
        assert_eq!(LawError::format_mm(0.10002), "100.02");
    }

    #[test]
    fn angles_are_reduced_for_messages() {
        let t = LawError::format_theta;
        assert_eq!(t(363.03571), "3.0357");
        assert_eq!(t(-171.19062), "188.8094");
        assert_eq!(t(359.99999), "0.0000");
        assert_eq!(t(0.0347), "0.0347");
        assert_eq!(t(-1e-18), "0.0000");
        let e = LawError::Undercut {
            theta_deg: 363.0357,
            reason: "x".into(),
        };
        assert_eq!(e.to_string(), "undercut at θ = 3.0357°: x");
    }
}
