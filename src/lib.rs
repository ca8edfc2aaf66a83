//! camforge: design, analyse, optimise and export spring-loaded face cams driving
//! phase-shifted sliders (the OSCAR capsule robot and kin).
//!
//! The library owns the work; the `camforge` binary is its command line. A [`Spec`] is a
//! validated TOML spec (from a file or a string); each command is a function of the
//! [`pipeline`] returning the report the command line prints for `--json` ([`json`]):
//!
//! ```
//! let text = r#"
//! name = "k1"
//! [capsule]
//! sliders = 12
//! pitch_radius_mm = 10.0
//! contact_inner_radius_mm = 9.0
//! [law]
//! family = "oscar"
//! jumps = 1
//! stroke_mm = 1.0
//! advance_fraction = 0.2
//! dwell_fraction = 0.0
//! [optimize]
//! jumps = 1
//! [limits]
//! stroke_mm = 1.0
//! max_rise_angle_deg = 60.0
//! max_fall_angle_deg = 75.0
//! "#;
//! let spec = camforge::Spec::parse(std::path::Path::new("k1.toml"), text)?;
//! let before = camforge::analyze(&spec)?.duty.asymmetry;
//! let best = camforge::optimize(&spec)?;
//! assert_eq!(best.status, camforge::json::OptimizeStatus::Optimal);
//! let delta_d = best.asymmetry.expect("an optimum has its asymmetry");
//! assert!(delta_d > before, "Δd {delta_d} after, {before} before");
//! # Ok::<(), anyhow::Error>(())
//! ```
//!
//! Errors are [`anyhow::Error`]s whose cause is a [`spec::SpecError`] (with file, line,
//! column and key), an [`error::BadArgument`], an [`error::OutputError`] or an
//! [`error::Infeasible`]; [`error::ErrorClass::of`] tells them apart.

pub mod error;
pub mod format;
pub mod json;
pub mod keys;
pub mod output;
pub mod pipeline;
pub mod plots;
pub mod report;
pub mod spec;

pub use crate::pipeline::{
    analyze, design, export, fit_tissue, optimize, simulate, sweep, torque, write_design,
};
pub use crate::spec::{Spec, SpecError};
