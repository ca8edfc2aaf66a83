//! The JSON of `camforge fit-tissue`: keys are a contract.

use capsule::tissue::ForceConvention;
use serde::Serialize;

/// The `fit-tissue --json` report (spec units: the keys of `[wall]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FitReport {
    /// The recording.
    pub recording: String,
    /// `k_tissue`, N/m.
    pub stiffness_n_per_m: f64,
    /// Its standard error, N/m.
    pub stiffness_se_n_per_m: f64,
    /// `c_tissue`, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Its standard error, N·s/m.
    pub damping_se_n_s_per_m: f64,
    /// `mu_k N`, N.
    pub friction_limit_n: f64,
    /// `mu_s N`, N.
    pub static_limit_n: f64,
    /// `tau_ret`, s.
    pub tau_retract_s: f64,
    /// `tau_adv`, s.
    pub tau_advance_s: f64,
    /// RMSE of the re-simulated model against the recording, N.
    pub rmse_n: f64,
    /// RMSE over the force range, %.
    pub nrmse_percent: f64,
    /// Samples used as stick / slip.
    pub stick_samples: usize,
    /// Samples used as slip.
    pub slip_samples: usize,
    /// The sign convention used (written as its Rust name: `WallForce`, `Traction`).
    #[serde(serialize_with = "debug_name")]
    pub convention: ForceConvention,
    /// Samples in the recording (not in the JSON).
    #[serde(skip)]
    pub samples: usize,
    /// The recording's time step, s (not in the JSON).
    #[serde(skip)]
    pub dt_s: f64,
}

fn debug_name<S: serde::Serializer>(c: &ForceConvention, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&format!("{c:?}"))
}
