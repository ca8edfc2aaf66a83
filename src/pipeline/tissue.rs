//! `fit-tissue`: the wall's viscoelastic and friction parameters identified from a recorded
//! single-slider force trace.

use std::path::Path;

use capsule::tissue::{FitOptions, ForceConvention, Recording, fit};

use crate::json::FitReport;
use crate::spec::SpecError;

/// Reads a recording (CSV with header `time_s,slider_displacement_m,force_n`) and fits it.
pub fn fit_tissue(recording: &Path, convention: ForceConvention) -> Result<FitReport, SpecError> {
    let text = std::fs::read_to_string(recording).map_err(|e| {
        bad(
            recording,
            format!("cannot read the recording: {}", crate::format::io_words(&e)),
        )
    })?;
    fit_tissue_text(recording, &text, convention)
}

/// Fits a recording given as CSV text; `recording` names it in the report and the messages.
pub fn fit_tissue_text(
    recording: &Path,
    text: &str,
    convention: ForceConvention,
) -> Result<FitReport, SpecError> {
    let rec = Recording::from_csv(text).map_err(|e| bad(recording, e.to_string()))?;
    let f = fit(
        &rec,
        &FitOptions {
            convention,
            ..FitOptions::default()
        },
    )
    .map_err(|e| bad(recording, e.to_string()))?;
    let p = &f.params;
    Ok(FitReport {
        recording: recording.display().to_string(),
        stiffness_n_per_m: p.stiffness,
        stiffness_se_n_per_m: f.stiffness_se,
        damping_n_s_per_m: p.damping,
        damping_se_n_s_per_m: f.damping_se,
        friction_limit_n: p.friction_limit,
        static_limit_n: p.static_limit,
        tau_retract_s: p.tau_retract,
        tau_advance_s: p.tau_advance,
        rmse_n: f.rmse_n,
        nrmse_percent: f.nrmse_percent,
        stick_samples: f.stick_samples,
        slip_samples: f.slip_samples,
        convention: f.convention,
        samples: rec.len(),
        dt_s: f.dt_s,
    })
}

fn bad(recording: &Path, message: String) -> SpecError {
    SpecError {
        file: recording.to_path_buf(),
        at: None,
        key: None,
        message,
    }
}
