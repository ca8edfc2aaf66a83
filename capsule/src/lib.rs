//! capsule: the OSCAR capsule on the wall — the exact ideal (friction-limited) thrust of
//! phase-shifted sliders ([`IdealThrust`]), the viscoelastic stick–slip models
//! ([`stickslip`]), tissue identification from a recorded force trace ([`tissue`]) and the
//! design-space sweeps ([`sweep`]). The cam and the forces on it are the `camdesign` crate,
//! which this crate builds on and which knows nothing of it.
//!
//! Conventions (DESIGN.md §1): SI units, `θ ∈ [0, 2π)`, slider `i` of `n` sees
//! `h(θ − 2π i / n)`, rising lift = retraction, thrust positive forward.
//!
//! ```
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! use capsule::ideal_mean_thrust;
//! // The paper's single-jump cam: n = 12, stroke 10 mm, r_p = 10 mm.
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//!     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let thrust = ideal_mean_thrust(&law.duty(), 12, 0.14, 0.0);
//! assert!((thrust - 1.3848).abs() < 1e-4);
//! ```

mod error;
pub mod locomotion;
pub mod stickslip;
pub mod sweep;
mod thrust;
pub mod tissue;

pub use crate::error::{CapsuleError, WallParameter};
pub use crate::stickslip::{
    KvCoulombWall, PaperWall, SteadyState, StickSlip, StickSlipSettings, StickSlipSummary,
    StickSlipTrace, TargetSign, WallContact, WallModel, WallParams, WallSample, simulate_capsule,
};
pub use crate::thrust::{
    EVENT_TOLERANCE, IdealThrust, SmoothedThrust, ThrustStep, ideal_mean_thrust,
};
