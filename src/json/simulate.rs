//! The JSON of `camforge simulate`: keys are a contract.

use capsule::stickslip::{SteadyState, WallModel};
use serde::Serialize;

/// The `simulate --json` report: numbers are null when the run did not settle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulateReport {
    /// Design name.
    pub name: String,
    /// Wall model.
    pub model: WallModel,
    /// Cam speed, rpm.
    pub rpm: f64,
    /// A periodic steady state was reached.
    pub converged: bool,
    /// How the run ended (`converged`, `max-revolutions`, `non-finite`, `runaway`, `step-sensitive`, `step-cap-reached`).
    pub status: SteadyState,
    /// Revolutions run.
    pub revolutions: usize,
    /// Steps per revolution of the run reported (after refinement: the finest).
    pub steps_per_rev: usize,
    /// Mean capsule thrust `Σ F_wall` over the last revolution (forward positive), N.
    pub mean_thrust_n: Option<f64>,
    /// Mean traction on the wall (what a load cell on the wall sees), N.
    pub mean_wall_traction_n: Option<f64>,
    /// Mean of `Σ F_slider` (F_wall in stick, the friction target in slip), N.
    pub mean_slider_force_n: Option<f64>,
    /// Mean of `Σ k x_wall`, N.
    pub mean_elastic_n: Option<f64>,
    /// Ripple std / mean of the capsule thrust.
    pub ripple_cv: Option<f64>,
    /// Half the peak-to-peak of the capsule thrust, N.
    pub ripple_half_p2p_n: Option<f64>,
    /// Share of slider-time in slip.
    pub slip_fraction: Option<f64>,
    /// The ideal (friction-limited) mean for comparison, N.
    pub ideal_mean_n: f64,
    /// Change of the mean over the last revolution, N (null after a single revolution).
    pub last_change_n: Option<f64>,
    /// The mean of the finest run minus that of the run at half its steps (the step check, or
    /// the last refinement), N; null when no check ran.
    pub step_change_n: Option<f64>,
    /// Largest wall or elastic force of one slider over the last revolution, N.
    pub peak_force_n: Option<f64>,
    /// The runaway bound: a `peak_force_n` above it is a runaway, N.
    pub runaway_bound_n: Option<f64>,
}

impl Default for SimulateReport {
    /// An empty report of a run that did not start: the paper's model, no numbers.
    fn default() -> Self {
        SimulateReport {
            name: String::new(),
            model: WallModel::Paper,
            rpm: 0.0,
            converged: false,
            status: SteadyState::MaxRevolutions,
            revolutions: 0,
            steps_per_rev: 0,
            mean_thrust_n: None,
            mean_wall_traction_n: None,
            mean_slider_force_n: None,
            mean_elastic_n: None,
            ripple_cv: None,
            ripple_half_p2p_n: None,
            slip_fraction: None,
            ideal_mean_n: 0.0,
            last_change_n: None,
            step_change_n: None,
            peak_force_n: None,
            runaway_bound_n: None,
        }
    }
}

/// `simulate.json` of `design`: the report of each wall model, keyed by its name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSimulations {
    /// The paper's Algorithm 1.
    pub paper: SimulateReport,
    /// The Kelvin–Voigt wall with Coulomb friction.
    #[serde(rename = "kv-coulomb")]
    pub kv_coulomb: SimulateReport,
}
