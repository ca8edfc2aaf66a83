//! `camforge fit-tissue`: identify the wall's viscoelastic and friction parameters from a
//! recorded single-slider force trace.

use std::path::PathBuf;

use camdesign::tissue::{FitOptions, ForceConvention, Recording, fit};
use serde::Serialize;

use crate::spec::SpecError;
use crate::sweep_cmd::BadArgument;

/// Options of `camforge fit-tissue`.
#[derive(Debug, clap::Args)]
pub struct FitTissueArgs {
    /// The recording: CSV with header `time_s,slider_displacement_m,force_n`.
    pub recording: PathBuf,
    /// Sign of the recorded force: `auto` (default), `wall-force` (+mu_k N while retracting)
    /// or `traction` (the paper's sign).
    #[arg(long, default_value = "auto")]
    pub convention: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// The `fit-tissue --json` report (spec units: the keys of `[wall]`).
#[derive(Debug, Serialize)]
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
    /// The sign convention used.
    pub convention: String,
}

/// Runs the subcommand.
pub fn run(a: &FitTissueArgs) -> anyhow::Result<()> {
    let convention = match a.convention.as_str() {
        "auto" => ForceConvention::Auto,
        "wall-force" => ForceConvention::WallForce,
        "traction" => ForceConvention::Traction,
        s => {
            return Err(BadArgument(format!(
                "--convention {s:?}: expected auto, wall-force or traction"
            ))
            .into());
        }
    };
    let bad = |message: String| SpecError {
        file: a.recording.clone(),
        at: None,
        key: None,
        message,
    };
    let text = std::fs::read_to_string(&a.recording)
        .map_err(|e| bad(format!("cannot read the recording: {e}")))?;
    let rec = Recording::from_csv(&text).map_err(|e| bad(e.to_string()))?;
    let f = fit(
        &rec,
        &FitOptions {
            convention,
            ..FitOptions::default()
        },
    )
    .map_err(|e| bad(e.to_string()))?;
    let p = &f.params;
    let r = FitReport {
        recording: a.recording.display().to_string(),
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
        convention: format!("{:?}", f.convention),
    };
    if a.json {
        crate::output::print(&(serde_json::to_string_pretty(&r)? + "\n"))?;
    } else {
        let t = format!(
            "camforge fit-tissue: {} ({} samples, dt {} s)\n\n\
             [wall]                       # fitted; paste into a spec\n\
             stiffness_n_per_m = {:.4}    # ± {:.4}\n\
             damping_n_s_per_m = {:.4}    # ± {:.4}\n\
             friction_limit_n = {:.5}\n\
             static_limit_n = {:.5}\n\
             tau_retract_s = {:.5}\n\
             tau_advance_s = {:.5}\n\n\
             re-simulated with the paper's model: RMSE {:.5} N, NRMSE {:.2} % of the force range ({} stick and {} slip samples used)\n",
            r.recording,
            rec.len(),
            f.dt_s,
            r.stiffness_n_per_m,
            r.stiffness_se_n_per_m,
            r.damping_n_s_per_m,
            r.damping_se_n_s_per_m,
            r.friction_limit_n,
            r.static_limit_n,
            r.tau_retract_s,
            r.tau_advance_s,
            r.rmse_n,
            r.nrmse_percent,
            r.stick_samples,
            r.slip_samples
        );
        crate::output::print(&t)?;
    }
    Ok(())
}
