//! The validated design in SI units that the libraries work on.

use camdesign::{CamLaw, OscarParams};

use super::ExportSettings;
use crate::error::BadArgument;

/// The tissue (Kelvin–Voigt wall) parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tissue {
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N·s/m.
    pub damping: f64,
    /// Relaxation time while retracting, s.
    pub tau_retract: f64,
    /// Relaxation time while advancing, s.
    pub tau_advance: f64,
}

/// How the law was specified (for reports).
#[derive(Debug, Clone, PartialEq)]
pub enum LawKind {
    /// The OSCAR family with its parameters (SI).
    Oscar(OscarParams),
    /// A polyline with this many corners.
    Polyline {
        /// Number of corners.
        corners: usize,
    },
}

/// A validated design in SI units.
#[derive(Debug, Clone)]
pub struct Design {
    /// Name from the spec, or the file stem.
    pub name: String,
    /// Number of sliders `n`.
    pub sliders: usize,
    /// Pitch radius, m.
    pub pitch_radius: f64,
    /// Inner contact radius, m.
    pub inner_radius: f64,
    /// Outer contact radius, m.
    pub outer_radius: f64,
    /// The lift law (pitch curve of the tip centre).
    pub law: CamLaw,
    /// How the law was given.
    pub law_kind: LawKind,
    /// Kinetic friction limit per slider `mu_k N`, N.
    pub friction_limit: f64,
    /// Static friction limit per slider `mu_s N`, N.
    pub static_limit: f64,
    /// Loss per slider, N.
    pub loss: f64,
    /// Smoothing λ of the ideal force reversal.
    pub smoothing: f64,
    /// Follower tip radius, m.
    pub tip_radius: f64,
    /// Tissue parameters of the wall.
    pub tissue: Tissue,
    /// Loads of each slider, when a `[spring]` is given.
    pub loads: Option<camdesign::SliderLoads>,
    /// Moving mass per slider (`follower.mass_g`), kg, with or without a `[spring]`.
    pub mass: f64,
    /// The motor, when given.
    pub motor: Option<camdesign::Motor>,
    /// Bearing loss at the cam, N·m.
    pub bearing_loss: f64,
    /// Operating cam speed as given, rpm.
    pub speed_rpm: f64,
    /// The load the free capsule pulls (`[load]`), SI.
    pub load: capsule::locomotion::Load,
    /// The capsule's mass (`[capsule] mass_g`), kg (0: quasi-static).
    pub capsule_mass: f64,
    /// Why the starting law cannot be followed by the tip, when `[optimize]` will replace it.
    pub starting_undercut: Option<String>,
    /// The optimisation problem, when `[optimize]` is given.
    pub problem: Option<optimizer::Problem>,
    /// The optimiser's search budget (`[optimize] starts`).
    pub search: optimizer::SearchSettings,
    /// Cam ring and export settings, when `[cam_body]` is given.
    pub export: Option<ExportSettings>,
    /// Cam surface touched by the tip (equal to the law for a knife edge).
    pub surface: CamLaw,
    /// The contact-stress inputs (tip shape, materials), or why there are none (a knife
    /// edge, a cylinder without a contact band).
    pub contact: Result<super::ContactSpec, String>,
}

impl Design {
    /// The viscoelastic wall of the spec: `[wall]` friction limits and tissue parameters.
    pub fn wall_params(&self) -> capsule::stickslip::WallParams {
        capsule::stickslip::WallParams {
            stiffness: self.tissue.stiffness,
            damping: self.tissue.damping,
            static_limit: self.static_limit,
            friction_limit: self.friction_limit,
            tau_retract: self.tissue.tau_retract,
            tau_advance: self.tissue.tau_advance,
        }
    }

    /// The cam speed: `--rpm` when given (checked), else `[drive] speed_rpm`.
    pub fn speed(&self, rpm: Option<f64>) -> Result<f64, BadArgument> {
        match rpm {
            None => Ok(self.speed_rpm),
            Some(r) if rpm_ok(r) => Ok(r),
            Some(r) => Err(BadArgument(format!("--rpm {r}: {RPM_RULE}"))),
        }
    }
}

/// The rule of a cam speed given as an argument (`--rpm`, or `rpm=` in Python).
pub const RPM_RULE: &str = "must lie in (0, 100000]";

/// Whether a cam speed given as an argument meets [`RPM_RULE`].
pub fn rpm_ok(rpm: f64) -> bool {
    rpm.is_finite() && rpm > 0.0 && rpm <= 100_000.0
}
