//! What a capsule run returns: the summary, the last revolution's trace and its replay.

use serde::Serialize;

use camdesign::{CamLaw, slider_phase};

use super::samples::{SliderCursor, segment_starts};
use super::{SteadyState, Wall, WallContact, WallModel, WallSample};

/// Figures of a capsule run over its last revolution (forces in N, forward positive).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StickSlipSummary {
    /// Wall model run.
    pub model: WallModel,
    /// Whether a periodic steady state was reached (`status == converged`).
    pub converged: bool,
    /// How the run ended.
    pub status: SteadyState,
    /// Revolutions run.
    pub revolutions: usize,
    /// Number of sliders.
    pub sliders: usize,
    /// Cam speed, rad/s.
    pub omega_rad_s: f64,
    /// Steps per revolution.
    pub steps_per_rev: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Cycle mean of the capsule thrust `Σ_i F_wall,i`, N.
    pub mean_thrust_n: f64,
    /// Cycle mean of the traction on the wall, `−mean_thrust_n`, N.
    pub mean_wall_traction_n: f64,
    /// Cycle mean of `Σ_i F_slider,i`, N.
    pub mean_slider_force_n: f64,
    /// Cycle mean of `Σ_i k x_w,i`, N.
    pub mean_elastic_n: f64,
    /// Ripple: standard deviation over the magnitude of the mean of the capsule thrust trace,
    /// `std / |mean|` (≥ 0, as the ideal model's; NaN when the mean is 0: the cv is
    /// undefined).
    pub ripple_cv: f64,
    /// Half the peak-to-peak of the capsule thrust trace, N.
    pub ripple_half_p2p_n: f64,
    /// Share of slider-steps spent slipping, in `[0, 1]`.
    pub slip_fraction: f64,
    /// Change of the cycle mean thrust from the revolution before the last, N (NaN after
    /// fewer than two revolutions: there is nothing to compare).
    pub last_change_n: f64,
    /// Largest `|F_wall|` or `|k x_w|` of one slider over the last revolution, N.
    pub peak_force_n: f64,
    /// The runaway bound of the run, [`super::RUNAWAY_FACTOR`] `· (L_s + (c + k Δt) v_max)`, N: a
    /// `peak_force_n` above it is a [`SteadyState::Runaway`].
    pub runaway_bound_n: f64,
    /// Cycle mean thrust of the run this one was compared with, N: the check run at twice
    /// the steps per revolution, or after a refinement the run at half the steps (`None`
    /// without `step_check`, or when the run did not converge and was not checked).
    pub step_check_mean_n: Option<f64>,
    /// Difference of the cycle mean thrusts of the last two runs compared, finer minus
    /// coarser, N (`None` when `step_check_mean_n` is).
    pub step_change_n: Option<f64>,
}

/// The last revolution of a capsule run, sample by sample: the capsule sums (the per-slider
/// values are recomputed by [`StickSlip::for_each_sample`]).
///
/// Sample `j` (`0 ≤ j < steps`) is at `θ_j = 2π j / steps` and absolute time `t`; it reports
/// the step ending there (`paper`: the values at that sample; `kv-coulomb`: exact means over
/// the step).
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlipTrace {
    pub(super) theta: Vec<f64>,
    pub(super) time: Vec<f64>,
    pub(super) wall_sum: Vec<f64>,
    pub(super) slider_sum: Vec<f64>,
    pub(super) elastic_sum: Vec<f64>,
}

impl StickSlipTrace {
    /// Number of samples (steps per revolution).
    pub fn len(&self) -> usize {
        self.theta.len()
    }

    /// Whether the trace has no samples (never, for a trace from [`super::simulate_capsule`]).
    pub fn is_empty(&self) -> bool {
        self.theta.is_empty()
    }

    /// Cam angle of each sample, rad, in `[0, 2π)`.
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// Absolute time of each sample since the start of the run, s.
    pub fn time(&self) -> &[f64] {
        &self.time
    }

    /// Capsule thrust `Σ_i F_wall,i`, N, per sample.
    pub fn wall_sum(&self) -> &[f64] {
        &self.wall_sum
    }

    /// `Σ_i F_slider,i`, N, per sample.
    pub fn slider_sum(&self) -> &[f64] {
        &self.slider_sum
    }

    /// `Σ_i k x_w,i`, N, per sample.
    pub fn elastic_sum(&self) -> &[f64] {
        &self.elastic_sum
    }
}

/// One sample of the last revolution with every slider's contact
/// ([`StickSlip::for_each_sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow<'a> {
    /// Sample index `j` within the revolution.
    pub index: usize,
    /// Cam angle `θ_j`, rad, in `[0, 2π)`.
    pub theta: f64,
    /// Absolute time since the start of the run, s.
    pub time: f64,
    /// Each slider's contact over the step ending at this sample, by slider index.
    pub sliders: &'a [WallSample],
}

/// What [`StickSlip::for_each_sample`] needs to recompute the last revolution.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Replay {
    pub(super) law: CamLaw,
    /// The walls at the start of the last revolution.
    pub(super) start: Vec<Wall>,
    /// The last revolution is the first (its sample 0 is the initial state).
    pub(super) first_revolution: bool,
}

/// Result of [`super::simulate_capsule`]: the summary figures and the last revolution's trace.
#[derive(Debug, Clone, PartialEq)]
pub struct StickSlip {
    /// Figures over the last revolution.
    pub summary: StickSlipSummary,
    /// The last revolution's capsule sums, sample by sample.
    pub trace: StickSlipTrace,
    pub(super) replay: Replay,
}

impl StickSlip {
    /// Calls `f` with every sample of the last revolution in order, each with every slider's
    /// [`WallSample`], and stops at the first error `f` returns. The samples are recomputed
    /// from the walls' state at the start of that revolution, exactly as the run computed
    /// them (their sums are the trace's, bit for bit); the memory used is `O(sliders)`.
    pub fn for_each_sample<E>(
        &self,
        mut f: impl FnMut(TraceRow<'_>) -> Result<(), E>,
    ) -> Result<(), E> {
        let r = &self.replay;
        let n = r.start.len();
        let mut walls = r.start.clone();
        let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
        let starts = segment_starts(&r.law);
        let mut cursors = vec![SliderCursor::default(); n];
        let mut row = vec![WallSample::default(); n];
        for (j, (&theta, &time)) in self.trace.theta.iter().zip(&self.trace.time).enumerate() {
            // sample 0 of the run is the initial state
            if !(r.first_revolution && j == 0) {
                for (((s, w), c), &p) in row.iter_mut().zip(&mut walls).zip(&mut cursors).zip(&phi)
                {
                    *s = w.step(c.h(&r.law, &starts, theta - p));
                }
            }
            f(TraceRow {
                index: j,
                theta,
                time,
                sliders: &row,
            })?;
        }
        Ok(())
    }
}
