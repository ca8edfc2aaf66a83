//! Errors of the capsule's wall models, runs and fits' inputs.

use std::fmt;

use camdesign::LawError;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a stick–slip run or a wall model refused its input (a tissue fit wraps it in its
/// `TissueError::Model`).
///
/// Messages write their numbers with [`LawError::format_number`], as every message of
/// `camdesign` does.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CapsuleError {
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
    /// A wall parameter of a stick–slip run is outside its valid range (the parameter is
    /// named, so that a caller can point at its own key for it).
    #[error("{parameter} = {}: {rule}", LawError::format_number(*value))]
    InvalidWallParameter {
        /// Which wall parameter.
        parameter: WallParameter,
        /// The value given, SI.
        value: f64,
        /// The rule it breaks, in words.
        rule: String,
    },
}

/// One field of the stick–slip model's `WallParams`, as named in a
/// [`CapsuleError::InvalidWallParameter`]; it lives here, below the models, so that the error
/// type names its own crate's concepts only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum WallParameter {
    /// `WallParams::stiffness`.
    Stiffness,
    /// `WallParams::damping`.
    Damping,
    /// `WallParams::static_limit`.
    StaticLimit,
    /// `WallParams::friction_limit`.
    FrictionLimit,
    /// `WallParams::tau_retract`.
    TauRetract,
    /// `WallParams::tau_advance`.
    TauAdvance,
}

impl WallParameter {
    /// The parameter in words, as messages name it (`wall stiffness`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            WallParameter::Stiffness => "wall stiffness",
            WallParameter::Damping => "wall damping",
            WallParameter::StaticLimit => "static friction limit",
            WallParameter::FrictionLimit => "kinetic friction limit",
            WallParameter::TauRetract => "retraction relaxation time",
            WallParameter::TauAdvance => "advance relaxation time",
        }
    }
}

impl fmt::Display for WallParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
