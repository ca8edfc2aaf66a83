//! Errors of cam-law construction and geometry.

use thiserror::Error;

/// Why a cam law, a builder input or an offset surface was refused.
///
/// Fields are SI (metres, radians); messages are written in millimetres and degrees, the
/// units a designer reads.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LawError {
    /// A scalar input is outside its valid range.
    #[error("{name} = {value}: {rule}")]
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
        "joint {joint} at θ = {theta_deg:.4}°: segments do not meet in θ (gap {gap_mm:.3e} mm in the developed plane)"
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
        "joint {joint} at θ = {theta_deg:.4}°: lift jumps by {jump_mm:.3e} mm (C0 tolerance 1e-6 mm)"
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
        "joint {joint} at θ = {theta_deg:.4}°: the slope angle jumps by {jump:.3e} rad where an arc must be tangent (C1 tolerance 1e-9 rad plus the round-off of the arc's ends)"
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
        "segment {index} (θ = {theta_deg:.4}°) reaches a vertical tangent: the slope angle must stay below 90°"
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
        "fillets at corner {first} (θ = {first_theta_deg:.4}°, radius {first_radius_mm} mm) and corner {second} (θ = {second_theta_deg:.4}°, radius {second_radius_mm} mm) need {needed_mm:.4} mm of the {available_mm:.4} mm line between them (over by {over_mm:.4} mm); they fit if scaled to {first_fit_mm:.4} mm and {second_fit_mm:.4} mm"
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
    #[error("undercut at θ = {theta_deg:.4}°: {reason}")]
    Undercut {
        /// Angle where it happens, degrees.
        theta_deg: f64,
        /// What makes the surface impossible.
        reason: String,
    },
}
