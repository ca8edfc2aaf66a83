//! Tissue identification: fit Algorithm 1's wall parameters to a recorded single-slider force trace.
//!
//! # Input
//!
//! A [`Recording`] of one slider driven by the cam against the wall, sampled at a uniform
//! step `Δt`: time `t_j` (s), slider displacement `x_j` (m, positive backward = retraction,
//! DESIGN.md §1) and force `F_j` (N). As CSV ([`Recording::from_csv`]) it has the header
//! [`CSV_HEADER`] and one row per sample.
//!
//! Sign of the force ([`ForceConvention`]): Algorithm 1's `F_wall` (the
//! [`stickslip`](crate::stickslip) module) is positive backward on the wall, the forward
//! thrust on the capsule; it settles at `+mu_k N` while the slider retracts. The paper plots
//! the wall traction, its negative (`−0.14 N` while retracting). A recording may be either:
//! [`ForceConvention::Auto`] (the default) takes the sign of `Σ_j F_j sign(v_j)`, which is
//! positive for `F_wall` (the force follows the slider's direction, at the friction limit,
//! most of the time) and negative for the traction. The fitted parameters are
//! convention-free; the RMSE and [`model_force`] are in the recording's own convention.
//!
//! # The model fitted (Algorithm 1, [`PaperWall`](crate::stickslip::PaperWall))
//!
//! With `v_j = (x_j − x_{j−1})/Δt`, a *stroke* is a maximal run of samples moving one way
//! (retraction `v > 0`, advance `v < 0`) together with the hold (`v = 0`) before it. What
//! Algorithm 1 does in a stroke, and what the fit takes from it:
//!
//! ```text
//! reversal:  one slip step toward the new target (the contact then re-sticks)
//! chatter:   while |F| ≥ mu_s N the contact alternates stick and slip steps (a stick step
//!            with |F| ≥ mu_s N switches back at once) — on the OSCAR cams through the dwell
//!            and the first ~0.37 s of the retraction; left out of the fit
//! stick:     F_j = e_p + k (x_j − x_p) + c v_j          until |F| ≥ mu_s N
//! slip:      F_j = d mu_k N + A_p e^{−(t_j − t_p)/tau_d}  (d = +1, tau_ret retracting;
//!                                                        d = −1, tau_adv advancing)
//! ```
//!
//! The stick law is Algorithm 1's `F_wall = k x_wall + c v_wall` with the wall following the
//! slider from the elastic force `e_p = k x_wall` it had when the phase began; the slip law is
//! the exact solution of its relaxation `F_j = F_{j−1} + α (d mu_k N − F_{j−1})`,
//! `α = 1 − e^{−Δt/τ}`.
//!
//! # What is identifiable
//!
//! On the OSCAR cams (lines, no blend) the slider velocity is constant within every stick
//! part, and the dwell is chatter, not stick. So with a free intercept per stick part, `c v`
//! is absorbed by the intercept and `c` cannot be fitted from the stick parts alone. It is
//! identified by the *handover*: where a stick part starts right after a relaxed slip (every
//! advance stroke), the elastic force `e_p` it starts from is known: Algorithm 1 carries
//! `k x_wall` through the slip by `k x_w ← k x_w + α (F − k x_w)`, which the fit evaluates on
//! the recorded force. The force then steps from about `±mu_k N` to `e_p + c v` at the
//! reversal (0.118 N on the paper's cam at 10 rpm), which fixes `c`. Stick parts without a
//! handover (after chatter, or the first stroke of the recording) keep a free intercept and
//! inform `k` only.
//!
//! # Method ([`fit`])
//!
//! 1. Strokes from the displacement alone. The first [`FitOptions::guard_samples`] samples
//!    of a stroke (the reversal step) are left out, and so is a last stroke that the
//!    recording cuts off.
//! 2. Switches of each stroke from the force, by least squares with running sums (every
//!    candidate costs O(1)):
//!    - stick → slip `m`: the stick law (regressors `1`, `x`, `v`) on `[a, m)` plus the
//!      slip law (regressors `1`, `e^{−t/τ}`) on `[m, end)`, least in total; `τ` from a log
//!      grid refined by golden section (later passes: the fitted `τ`). Of fits equal to
//!      rounding the latest `m` is taken (the last stick sample lies on both laws);
//!    - chatter → stick `a`: the stick law fitted on `[a_0, a)` and `[a, m)` separately,
//!      taken only if it beats one law on `[a_0, m)` by the information criterion
//!      `4 ln(n) σ²` (σ: the noise, estimated from the force's second differences).
//!
//!    `guard_samples` on each side of `m` (and after a chatter) are left out of the fits.
//! 3. `tau_ret`, `tau_adv`, `mu_k N`: nonlinear least squares over all slip parts, the
//!    linear parameters (`mu_k N`, shared by both directions, and one amplitude `A_p` per
//!    part) eliminated in closed form (variable projection); Nelder–Mead (argmin) over
//!    `(ln tau_ret, ln tau_adv)`. The plateaus of each direction alone are reported too.
//! 4. `k_tissue`, `c_tissue`: one linear least-squares problem (faer QR) over all stick
//!    parts: handed-over parts as `F − e_p = k (x − x_p) + c v`, the others centred (the
//!    within estimator of a free intercept). The handover needs the slip before it to have
//!    forgotten its start (a share below [`HANDOVER_DECAY`] left); it is computed twice,
//!    the second time started from `F − c v` with the first round's `c`.
//! 5. `mu_s N`: Algorithm 1 leaves stick at the first sample with `|F| ≥ mu_s N`, whose force
//!    lies on both the stick line and the slip curve. Each phase's crossing of the two fitted
//!    curves, less half a stick step `k |v| Δt`, estimates `mu_s N`; the estimates are
//!    weighted by their propagated variance. Where the intervals `(d F̂_{m−2}, d F̂_{m−1}]`
//!    of all phases meet and agree with the crossings (noise-free data), their common part's
//!    midpoint is taken instead.
//! 6. Steps 2–3 are repeated with the fitted relaxation times until the switches or the
//!    relaxation times settle (at most [`MAX_PASSES`] passes); then steps 4–5.
//! 7. The model is re-simulated ([`simulate_series`], `paper`, from the unstretched wall at
//!    the first sample, as Algorithm 1 starts) on the recorded displacement; the report gives
//!    its RMSE and NRMSE (RMSE over the recorded force range, %) against the recording, as
//!    the paper does (paper, on colon tissue: RMSE 0.0101 N, NRMSE ≈ 3.6 %). A recording that
//!    does not start from a relaxed wall carries that start into its first stroke's error.
//!
//! ```
//! use std::f64::consts::TAU;
//! use camdesign::{oscar, MotionLaw, OscarParams};
//! use capsule::stickslip::{simulate_series, TargetSign, WallModel, WallParams};
//! use capsule::tissue::{fit, FitOptions, Recording};
//! // one revolution of the paper's single-jump cam at 10 rpm, sampled at 500 Hz
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
//!     rise_law: MotionLaw::Line, fall_law: MotionLaw::Line,
//! }).unwrap();
//! let time: Vec<f64> = (0..=3000).map(|j| j as f64 / 500.0).collect();
//! let x: Vec<f64> = time.iter().map(|t| law.h((TAU / 6.0 * t).rem_euclid(TAU))).collect();
//! let wall = simulate_series(WallModel::Paper, &WallParams::PAPER, 0.002,
//!     TargetSign::SliderVelocity, &x).unwrap();
//! let force = wall.iter().map(|s| s.wall).collect();
//! let rec = Recording::new(time, x, force).unwrap();
//! let found = fit(&rec, &FitOptions::default()).unwrap();
//! assert!((found.params.stiffness - 130.0).abs() < 1e-6);
//! assert!((found.params.damping - 6.0).abs() < 1e-6);
//! assert!((found.params.tau_advance - 0.02).abs() < 1e-6);
//! assert!(found.rmse_n < 1e-6);
//! ```
//!
//! The fit assumes one stick→slip switch per stroke, which Algorithm 1 produces when
//! `mu_s ≤ mu_k` (the paper's data); with `mu_s > mu_k` it can re-stick within a stroke.
//!
//! # Accuracy found
//!
//! Algorithm 1 with known parameters on the paper's single-jump cam at 10 rpm (the tests in
//! `capsule/tests/tissue.rs`). Relative errors of `k`, `c`, `mu_s N`, `mu_k N`, `tau_ret`, `tau_adv`:
//!
//! | recording | `k` | `c` | `mu_s N` | `mu_k N` | `tau_ret` | `tau_adv` |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | noise-free, 1 kHz, 3 rev (both walls), at most | 1e-15 | 2e-9 | 4e-4 | 2e-8 | 1.3e-6 | 1e-6 |
//! | 5 mN noise, 1 kHz, 3 rev: rms (worst) of 20 seeds, paper's wall | 0.4 % (0.7) | 0.3 % (0.8) | 1.0 % (2.2) | 0.04 % (0.1) | 0.9 % (2.0) | 5.6 % (12) |
//! | the same, other wall (`k` 180, `c` 4.5, `tau` 0.30 / 0.035 s) | 0.5 % (1.3) | 0.6 % (1.3) | 1.4 % (2.7) | 0.03 % (0.1) | 1.4 % (2.8) | 2.5 % (6.2) |
//! | 5 mN noise, 500 Hz, 2 rev (the shipped recording's setting) | 0.8 % (1.6) | 1.0 % (2.8) | 1.8 % (3.6) | 0.05 % (0.1) | 1.4 % (3.1) | 10 % (29) |
//!
//! Noise-free, `mu_s N` is pinned to within one stick step `k v Δt` (0.24 mN at 1 kHz) and
//! the re-simulation reproduces the trace to 1e-8 N; with noise the RMSE of the
//! re-simulation is the noise (4.93–5.12 mN for 5 mN), NRMSE about 1.6 %. `tau_adv` is the
//! least determined parameter: the advance slip relaxes in 20 ms, 20 samples at 1 kHz and 10
//! at 500 Hz, against a 60 mN step.

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use faer::Mat;
use faer::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::CapsuleError;
use crate::stickslip::{TargetSign, WallModel, WallParams, simulate_series};

/// The header line of a recording's CSV text.
pub const CSV_HEADER: &str = "time_s,slider_displacement_m,force_n";

/// Fewest samples a recording may have.
pub const MIN_ROWS: usize = 16;

/// Largest deviation of one time step from the mean step, as a share of the mean step.
pub const DT_TOLERANCE: f64 = 0.01;

/// Most passes of segmentation and fit (see the module docs, step 6).
pub const MAX_PASSES: usize = 5;

/// Largest share of its start value a handed-over elastic force may keep (module docs, step 4).
pub const HANDOVER_DECAY: f64 = 1e-3;

/// Passes stop when neither relaxation time changes by more than this share.
const TAU_SETTLED: f64 = 1e-3;

/// Number of relaxation times tried per stroke when locating the switch in the first pass.
const TAU_GRID: usize = 32;

/// Largest `duration / τ` of the grid: keeps `e^{−2t/τ}` a normal number.
const TAU_GRID_SPAN: f64 = 300.0;

/// Relative pivot below which a regressor is taken as a combination of the previous ones.
const PIVOT_TOLERANCE: f64 = 1e-10;

mod error;
mod fit;
mod recording;
mod scale;
mod segmentation;
mod slip_fit;
mod stick_fit;
#[cfg(test)]
mod tests;

pub use self::error::TissueError;
use self::fit::*;
pub use self::fit::{ContactPhase, FitOptions, TissueFit, fit, model_force};
pub use self::recording::{ForceConvention, Recording};
use self::scale::*;
use self::segmentation::*;
use self::slip_fit::*;
use self::stick_fit::*;
