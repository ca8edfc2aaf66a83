//! camdesign: exact cam laws of lines, circular arcs and smooth motion-law pieces (cycloidal,
//! polynomial, …: [`smooth`]), their kinematics, duty fractions and geometry, and the forces on
//! the cam (torque, follower separation, motor), for spring-loaded face cams driving
//! phase-shifted sliders. The capsule on the wall (thrust, stick–slip, tissue, sweeps) is the
//! `capsule` crate.
//!
//! Conventions (DESIGN.md §1): SI units, `θ ∈ [0, 2π)`, slider `i` of `n` sees
//! `h(θ − 2π i / n)`, lift `h ≥ 0` is the slider's backward displacement (rising lift =
//! retraction), thrust is positive forward. A law lives in the developed plane of the pitch
//! cylinder, `s = r_p θ`, where its segments are true lines, arcs and motion-law pieces.
//!
//! ```
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! // The paper's single-jump cam: n = 12, stroke 10 mm, r_p = 10 mm.
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//!     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let duty = law.duty();
//! assert!((duty.asymmetry() - 0.824286).abs() < 1e-6);
//! // steepest reversal angle at the inner contact radius 9 mm
//! assert!(law.max_fall_angle(0.009).to_degrees() > 64.0);
//! ```

mod arc;
mod builders;
mod contact;
mod curve;
mod duty;
mod error;
mod geometry;
mod kinematics;
mod law;
mod line;
mod motor;
mod quad;
mod segment;
pub mod smooth;
mod torque;

pub use crate::arc::{Arc, Bend};
pub use crate::builders::{MIN_FILLET_RADIUS, OscarParams, oscar, polyline, polyline_with_laws};
pub use crate::contact::hertz::{self, HertzStress};
pub use crate::contact::materials::{MATERIALS, Material, MaterialEntry};
pub use crate::contact::{
    CONTACT_TOLERANCE, ContactExtreme, ContactMaterials, ContactModel, ContactPoint, ContactReport,
    FatigueLife, LIFE_CAP_CYCLES, LIFE_EXPONENT, LIFE_REFERENCE_CYCLES, TipGeometry, TipShape,
};
pub use crate::curve::{LiftCurve, SlopeSplit};
pub use crate::duty::DutyFractions;
pub use crate::error::{LawError, Parameter};
pub use crate::geometry::RadiusSummary;
pub use crate::kinematics::{KinematicPeak, Kinematics, Motion, MotionPhase, slider_phase};
pub use crate::law::{CamLaw, Corner, GEOMETRY_TOLERANCE, LiftState, TANGENT_TOLERANCE};
pub use crate::line::{FLAT_SLOPE, Line};
pub use crate::motor::{Motor, OperatingPoint};
pub use crate::segment::Segment;
pub use crate::smooth::{MotionLaw, Smooth, SmoothSpan};
pub use crate::torque::{
    ContactState, DriveModel, EXTREME_TOLERANCE, FollowerSeparation, MotorTorque, RockingAmplitude,
    SliderLoads, TorqueExtreme, TorqueExtremes, TorqueReport, rocking_moment_amplitude,
    rocking_moment_at,
};
