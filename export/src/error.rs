//! Errors of the exports: bad input, geometry that cannot be made, and failed writes.

use camdesign::LawError;
use thiserror::Error;

/// What kind of quantity an [`ExportError::InvalidInput`] value is: the value is SI, the
/// message shows it in the designer's unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A length in metres, shown in millimetres.
    Length,
    /// An angle in radians, shown in degrees.
    Angle,
    /// A speed in metres per second, shown in millimetres per minute.
    Speed,
}

impl Quantity {
    /// `value` (SI) written in the designer's unit, rounded by
    /// [`LawError::format_number`]: `0.0001` m → `0.1 mm`, `π/360` rad → `0.5°`.
    pub fn show(self, value: f64) -> String {
        match self {
            Quantity::Length => format!("{} mm", LawError::format_mm(value)),
            Quantity::Angle => format!("{}°", LawError::format_number(value.to_degrees())),
            Quantity::Speed => format!("{} mm/min", LawError::format_number(value * 60e3)),
        }
    }
}

/// A number computed in mm, rounded for a message.
fn n(v: f64) -> String {
    LawError::format_number(v)
}

/// Why an export was refused or failed.
///
/// Fields are SI (metres, radians) unless their name carries a unit; messages are written in
/// millimetres and degrees, the units a designer reads, with numbers rounded by
/// [`LawError::format_number`] and cam angles reduced to `[0°, 360°)` by
/// [`LawError::format_theta`].
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The cam law, its offset surface or its tool path was refused by `camdesign`.
    #[error("cam geometry: {0}")]
    Law(#[from] LawError),
    /// A scalar input is outside its valid range.
    #[error("{name} = {}: {rule}", quantity.show(*value))]
    InvalidInput {
        /// Name of the offending input.
        name: &'static str,
        /// The value given (SI).
        value: f64,
        /// Its kind, which sets the unit of the message.
        quantity: Quantity,
        /// The rule it breaks, in words.
        rule: String,
    },
    /// The pitch law and the surface given together do not share one pitch radius.
    #[error(
        "the pitch law has r_p = {} mm but the surface was built on r_p = {} mm: pass the surface of this law (law.surface(tip_radius))",
        n(*law_mm),
        n(*surface_mm)
    )]
    PitchMismatch {
        /// Pitch radius of the law, mm.
        law_mm: f64,
        /// Pitch radius of the surface, mm.
        surface_mm: f64,
    },
    /// The cam body's base is so low that the top face reaches the bottom face `z = 0`.
    #[error(
        "base height {} mm is too low: the top face z = base + surface(θ) comes down to {} mm at θ = {}°, and the body must be at least {} mm thick everywhere; use a base height of at least {} mm",
        n(*base_mm),
        n(*lowest_mm),
        LawError::format_theta(*theta_deg),
        n(*min_wall_mm),
        n(*needed_mm)
    )]
    BaseTooLow {
        /// The base height given, mm.
        base_mm: f64,
        /// Lowest height of the top face, mm.
        lowest_mm: f64,
        /// Where the top face is lowest, degrees.
        theta_deg: f64,
        /// Thinnest body accepted, mm.
        min_wall_mm: f64,
        /// Smallest base height that works, mm.
        needed_mm: f64,
    },
    /// The tessellation would exceed the triangle limit.
    #[error(
        "tessellating to a tolerance of {} mm needs about {triangles} triangles, more than the limit of {limit}; use a coarser tolerance",
        n(*tolerance_mm)
    )]
    MeshTooLarge {
        /// Chordal tolerance asked for, mm.
        tolerance_mm: f64,
        /// Estimated triangle count.
        triangles: usize,
        /// The limit (the STL writer's `MAX_TRIANGLES`).
        limit: usize,
    },
    /// A mesh is not a closed, consistently oriented 2-manifold with non-degenerate faces.
    #[error("the mesh is not a valid closed solid: {reason}")]
    BadMesh {
        /// What is wrong, naming the face or edge.
        reason: String,
    },
    /// The tool would cut into the surface away from where it is meant to touch it.
    #[error(
        "gouge at θ = {}°: the centre of the tool of radius {} mm comes within {} mm of the surface (it must stay at least its radius away); the law has a slot or valley narrower than the tool: use a smaller tool or widen the valley",
        LawError::format_theta(*theta_deg),
        n(*tool_mm),
        n(*clearance_mm)
    )]
    Gouge {
        /// Where it happens, degrees.
        theta_deg: f64,
        /// Tool radius, mm.
        tool_mm: f64,
        /// Distance from the tool centre to the surface there, mm.
        clearance_mm: f64,
    },
    /// An offset of a smooth piece (the cam surface, or the tool's centre path) comes so
    /// close to a cusp that its smallest radius of curvature is below the tolerance it is
    /// drawn to: the exports would need without end more triangles or arcs there
    /// (refused before any fit or tessellation by the smooth stage's `check_near_cusp`).
    #[error(
        "near-cusp at θ = {}°: the {} of the {law} piece has a smallest radius of {} mm there (the law's certified {} mm less the offset {} mm), below the {} of {} mm; {}",
        LawError::format_theta(*theta_deg),
        if *tool { "tool's centre path" } else { "cam surface" },
        n(*radius_mm),
        n(*pitch_radius_mm),
        n(*offset_mm),
        if *tool { "path tolerance" } else { "chordal tolerance" },
        n(*tolerance_mm),
        if *tool {
            "use a smaller tool (export.wire_radius_mm, export.spark_gap_mm) or a law with rounder valleys"
        } else {
            "keep the law's crests further above the tip (limits.min_radius_margin_mm when optimising, or a smaller follower.tip_radius_mm), or use a finer export.chordal_tolerance_mm"
        }
    )]
    NearCusp {
        /// Where the offset is sharpest, degrees.
        theta_deg: f64,
        /// The motion law of the piece.
        law: &'static str,
        /// True for the tool's centre path, false for the cam surface.
        tool: bool,
        /// Certified smallest radius of curvature of the pitch piece, mm.
        pitch_radius_mm: f64,
        /// The offset's distance from the pitch curve, mm.
        offset_mm: f64,
        /// The offset's smallest radius (pitch radius less the offset), mm.
        radius_mm: f64,
        /// The tolerance it is below, mm.
        tolerance_mm: f64,
    },
    /// The arc-spline fit of a smooth motion-law piece failed (the fit is
    /// [`camdesign::smooth::fit_law`]).
    #[error("arc-spline fit of the smooth pieces: {0}")]
    SmoothFit(#[from] camdesign::smooth::LawFitError),
    /// The DXF writer failed.
    #[error("writing the DXF: {0}")]
    Dxf(#[from] ::dxf::DxfError),
    /// Writing the output failed.
    #[error("writing the output: {0}")]
    Io(#[from] std::io::Error),
}
