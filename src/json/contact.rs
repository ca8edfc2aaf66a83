//! The `contact` object of `torque --json` and `analyze --json`: the Hertz contact stress
//! between the follower tip and the cam. Keys are a contract.

use serde::Serialize;

/// The contact stress of a design at the drive speed.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ContactJson {
    /// Largest Hertz peak pressure `p₀` over a revolution, MPa, exact (proven to within
    /// `gap_mpa`).
    pub max_pressure_mpa: f64,
    /// Cam angle of it for the slider at phase 0, degrees.
    pub max_pressure_at_deg: f64,
    /// Proven bound of the true largest pressure minus `max_pressure_mpa`, MPa.
    pub gap_mpa: f64,
    /// Half-width of the contact strip (line) or radius of the equivalent circle (point)
    /// there, µm.
    pub half_width_um: f64,
    /// Largest shear stress there, MPa (`0.30 p₀` line, `0.31 p₀` point, subsurface; `μ p₀`
    /// at the surface where that is larger).
    pub max_shear_mpa: f64,
    /// Its depth below the surface, µm (0 at the surface).
    pub shear_depth_um: f64,
    /// Tension at the trailing edge under sliding friction, `2 μ p₀`, MPa.
    pub surface_tension_mpa: f64,
    /// Normal force there, N.
    pub normal_force_n: f64,
    /// Effective radius `R*` there, mm.
    pub effective_radius_mm: f64,
    /// Radius of the cam surface there, mm: positive convex, negative concave; null straight.
    pub cam_radius_mm: Option<f64>,
    /// Contact modulus `E*`, GPa.
    pub contact_modulus_gpa: f64,
    /// Peak pressure at which the weaker material starts to yield, MPa.
    pub yield_onset_mpa: f64,
    /// Yield onset over the largest pressure (below 1: the flank yields).
    pub yield_margin: f64,
    /// True when the largest pressure exceeds the yield onset.
    pub yields: bool,
    /// The weaker material's allowable contact pressure at 5·10⁷ cycles, MPa.
    pub allowable_mpa: f64,
    /// Allowable over the largest pressure.
    pub fatigue_margin: f64,
    /// Estimated life of the most loaded contact, cycles (an S–N estimate, capped at 1e10).
    pub life_cycles: f64,
    /// The same in hours at the speed.
    pub life_hours: Option<f64>,
    /// Which part the life is of: `cam` or `tip`.
    pub life_part: String,
    /// True when the cap bounds the life.
    pub life_capped: bool,
    /// The drive speed of the figures, rpm.
    pub speed_rpm: f64,
    /// `cylinder` (line contact), `sphere` or `crowned-cylinder` (point contact).
    pub tip_shape: String,
    /// Tip radius, mm.
    pub tip_radius_mm: f64,
    /// Contact length of a cylinder tip, mm (null for a point contact).
    pub contact_length_mm: Option<f64>,
    /// The cam's material.
    pub cam_material: String,
    /// The tip's material.
    pub tip_material: String,
    /// Sample angles of the series, degrees.
    pub theta_deg: Vec<f64>,
    /// Peak pressure of the slider at phase 0 at the samples, MPa (0 off contact).
    pub pressure_mpa: Vec<f64>,
}
