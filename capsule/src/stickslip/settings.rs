//! Settings of a capsule run and how a run ended.

use std::f64::consts::TAU;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::CapsuleError;

use super::{MAX_SLIDER_STEPS, TargetSign, WallModel, check_ranges, invalid};

/// Settings of a capsule stick–slip run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickSlipSettings {
    /// Wall model.
    pub model: WallModel,
    /// Number of sliders `n` (≥ 1), at phases `φ_i = 2π i/n`.
    pub sliders: usize,
    /// Cam speed `ω`, rad/s (> 0).
    pub omega: f64,
    /// Steps per revolution (≥ 8, and `sliders × steps_per_rev ≤` [`MAX_SLIDER_STEPS`]);
    /// `Δt = 2π/(ω steps_per_rev)`.
    pub steps_per_rev: usize,
    /// Largest number of revolutions run (≥ 2).
    pub max_revolutions: usize,
    /// Absolute tolerance on the change of a cycle mean between revolutions, N.
    pub abs_tol: f64,
    /// Relative tolerance on the change of a cycle mean between revolutions.
    pub rel_tol: f64,
    /// Sign reading of Algorithm 1's `F_target` (`paper` only).
    pub target_sign: TargetSign,
    /// Repeat a converged run at twice the steps per revolution and refuse a result that
    /// depends on the step (see [`super::simulate_capsule`]). Triples the cost.
    pub step_check: bool,
    /// Allowed change of the cycle mean in the step check, as a share of the friction
    /// capacity `n L_s`.
    pub step_tol: f64,
    /// When the step check fails, double the steps per revolution until two successive runs
    /// agree (within `max_slider_steps`) instead of reporting
    /// [`SteadyState::StepSensitive`] (see [`super::simulate_capsule`]). Each doubling costs
    /// twice the run before it.
    pub refine: bool,
    /// Cap on `sliders × steps_per_rev` of the requested run and of every refinement run
    /// (≥ 1, at most [`MAX_SLIDER_STEPS`]).
    pub max_slider_steps: usize,
}

impl StickSlipSettings {
    /// Default steps per revolution (0.1° per step).
    pub const DEFAULT_STEPS_PER_REV: usize = 3600;
    /// Default cap on revolutions.
    pub const DEFAULT_MAX_REVOLUTIONS: usize = 200;
    /// Default absolute tolerance, N.
    pub const DEFAULT_ABS_TOL: f64 = 1e-6;
    /// Default relative tolerance.
    pub const DEFAULT_REL_TOL: f64 = 1e-6;
    /// Default step-check tolerance, share of `n L_s`.
    pub const DEFAULT_STEP_TOL: f64 = 0.01;

    /// Settings with the defaults: 3600 steps per revolution, at most 200 revolutions,
    /// tolerance `1e-6 N + 1e-6 |mean|`, `F_target` by the slider velocity, step check on
    /// with tolerance `0.01 n L_s` and refinement up to [`MAX_SLIDER_STEPS`] slider-steps.
    pub fn new(model: WallModel, sliders: usize, omega: f64) -> StickSlipSettings {
        StickSlipSettings {
            model,
            sliders,
            omega,
            steps_per_rev: Self::DEFAULT_STEPS_PER_REV,
            max_revolutions: Self::DEFAULT_MAX_REVOLUTIONS,
            abs_tol: Self::DEFAULT_ABS_TOL,
            rel_tol: Self::DEFAULT_REL_TOL,
            target_sign: TargetSign::default(),
            step_check: true,
            step_tol: Self::DEFAULT_STEP_TOL,
            refine: true,
            max_slider_steps: MAX_SLIDER_STEPS,
        }
    }

    /// Time step `Δt = 2π/(ω steps_per_rev)`, s.
    pub fn dt(&self) -> f64 {
        TAU / (self.omega * self.steps_per_rev as f64)
    }

    /// Checks every setting's range.
    pub fn validate(&self) -> Result<(), CapsuleError> {
        if self.sliders == 0 {
            return Err(invalid("sliders", 0.0, "must be at least 1"));
        }
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return Err(invalid(
                "cam speed",
                self.omega,
                "must be a finite speed above 0 rad/s",
            ));
        }
        if self.steps_per_rev < 8 {
            return Err(invalid(
                "steps per revolution",
                self.steps_per_rev as f64,
                "must be at least 8",
            ));
        }
        if self.max_slider_steps == 0 || self.max_slider_steps > MAX_SLIDER_STEPS {
            return Err(invalid(
                "slider-step cap",
                self.max_slider_steps as f64,
                &format!("must be at least 1 and at most {MAX_SLIDER_STEPS}"),
            ));
        }
        let cap = self.max_slider_steps;
        let work = self.sliders.checked_mul(self.steps_per_rev);
        if work.is_none_or(|w| w > cap) {
            return Err(invalid(
                "sliders × steps per revolution",
                self.sliders as f64 * self.steps_per_rev as f64,
                &format!("must be at most {cap}"),
            ));
        }
        if self.max_revolutions < 2 {
            return Err(invalid(
                "max revolutions",
                self.max_revolutions as f64,
                "must be at least 2 (convergence compares consecutive revolutions)",
            ));
        }
        check_ranges(&[
            (
                "absolute tolerance",
                self.abs_tol,
                false,
                "must be a finite force ≥ 0 N",
            ),
            (
                "relative tolerance",
                self.rel_tol,
                false,
                "must be finite and ≥ 0",
            ),
            (
                "step-check tolerance",
                self.step_tol,
                false,
                "must be finite and ≥ 0",
            ),
        ])?;
        if !(self.abs_tol > 0.0 || self.rel_tol > 0.0) {
            return Err(invalid(
                "tolerance",
                0.0,
                "the absolute or the relative tolerance must be above 0",
            ));
        }
        Ok(())
    }
}

/// How a capsule run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyState {
    /// The cycle means settled within the tolerance.
    Converged,
    /// `max_revolutions` ran without the means settling.
    MaxRevolutions,
    /// A force or displacement became NaN or infinite.
    NonFinite,
    /// A force left `RUNAWAY_FACTOR` times the run's force scale.
    Runaway,
    /// The run settled, but the check run at half the step did not settle or gave another
    /// cycle mean, and refinement was off: the result is an artefact of the step.
    StepSensitive,
    /// The run settled, but refinement reached the cap on `sliders × steps per revolution`
    /// before two successive runs agreed: the figures (of the finest run) still depend on
    /// the step.
    StepCapReached,
}

impl SteadyState {
    /// The status's name: `converged`, `max-revolutions`, `non-finite`, `runaway`,
    /// `step-sensitive` or `step-cap-reached`.
    pub fn as_str(self) -> &'static str {
        match self {
            SteadyState::Converged => "converged",
            SteadyState::MaxRevolutions => "max-revolutions",
            SteadyState::NonFinite => "non-finite",
            SteadyState::Runaway => "runaway",
            SteadyState::StepSensitive => "step-sensitive",
            SteadyState::StepCapReached => "step-cap-reached",
        }
    }
}

impl fmt::Display for SteadyState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}
