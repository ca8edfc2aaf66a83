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
//! use camdesign::{oscar, OscarParams};
//! use camdesign::stickslip::{simulate_series, TargetSign, WallModel, WallParams};
//! use camdesign::tissue::{fit, FitOptions, Recording};
//! // one revolution of the paper's single-jump cam at 10 rpm, sampled at 500 Hz
//! let law = oscar(0.010, &OscarParams {
//!     jumps: 1, stroke: 0.010, advance_fraction: 0.085, dwell_fraction: 0.005714, blend: 0.0,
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
//! Algorithm 1 with known parameters on the paper's single-jump cam at 10 rpm (the tests
//! below). Relative errors of `k`, `c`, `mu_s N`, `mu_k N`, `tau_ret`, `tau_adv`:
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

use crate::error::LawError;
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

/// Why a recording or a fit was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TissueError {
    /// The first non-blank line is not the expected CSV header.
    #[error("line {line}: the header must be `{CSV_HEADER}`, found `{found}`")]
    BadHeader {
        /// 1-based line number.
        line: usize,
        /// The line found.
        found: String,
    },
    /// A row does not have exactly three comma-separated fields.
    #[error(
        "line {line}: expected 3 comma-separated fields (time, displacement, force), found {found}"
    )]
    FieldCount {
        /// 1-based line number.
        line: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A field is not a finite number.
    #[error("line {line}, column `{column}`: `{text}` is not a finite number")]
    NotANumber {
        /// 1-based line number (for [`Recording::new`]: the sample's line in [`Recording::to_csv`]).
        line: usize,
        /// Name of the column.
        column: &'static str,
        /// The text or value found.
        text: String,
    },
    /// The recording has fewer samples than [`MIN_ROWS`].
    #[error("the recording has {found} samples: at least {min} are needed")]
    TooFewRows {
        /// Samples found.
        found: usize,
        /// Samples needed.
        min: usize,
    },
    /// The columns given to [`Recording::new`] differ in length.
    #[error("column lengths differ: time {time}, displacement {displacement}, force {force}")]
    LengthMismatch {
        /// Samples of time.
        time: usize,
        /// Samples of displacement.
        displacement: usize,
        /// Samples of force.
        force: usize,
    },
    /// Time does not increase strictly from one sample to the next.
    #[error("line {line}: time {time} s does not increase (previous sample at {previous} s)")]
    TimeNotIncreasing {
        /// 1-based line number of the later sample.
        line: usize,
        /// Its time, s.
        time: f64,
        /// The previous sample's time, s.
        previous: f64,
    },
    /// A time step differs from the mean step by more than [`DT_TOLERANCE`].
    #[error(
        "line {line}: time step {step} s differs from the mean step {mean} s by more than {}% (the model needs a uniform step)",
        DT_TOLERANCE * 100.0
    )]
    NonUniformStep {
        /// 1-based line number of the later sample of the step.
        line: usize,
        /// The step, s.
        step: f64,
        /// The mean step, s.
        mean: f64,
    },
    /// A fit option is outside its range.
    #[error("option {name} = {value}: {rule}")]
    InvalidOption {
        /// Name of the option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The recording holds too little of the motion to identify a parameter.
    #[error("cannot identify {parameter}: {reason}")]
    Unidentifiable {
        /// The parameter.
        parameter: &'static str,
        /// What the recording lacks.
        reason: String,
    },
    /// The relaxation-time optimisation failed.
    #[error("relaxation-time fit failed: {0}")]
    Optimizer(String),
    /// The wall model refused the fitted parameters or the step.
    #[error("the wall model refused the fit: {0}")]
    Model(#[from] LawError),
}

/// A single slider's force trace at a uniform time step (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recording {
    /// Time of each sample, s (strictly increasing, uniform step).
    pub time: Vec<f64>,
    /// Slider displacement, m (positive backward: retraction).
    pub displacement: Vec<f64>,
    /// Force, N, in the recording's [`ForceConvention`].
    pub force: Vec<f64>,
}

/// Line of sample `i` in [`Recording::to_csv`] (1-based, after the header).
fn csv_line(i: usize) -> usize {
    i + 2
}

impl Recording {
    /// A recording from its columns, checked as [`Recording::from_csv`] checks a file
    /// (errors name the line each sample has in [`Recording::to_csv`]).
    pub fn new(
        time: Vec<f64>,
        displacement: Vec<f64>,
        force: Vec<f64>,
    ) -> Result<Recording, TissueError> {
        let rec = Recording {
            time,
            displacement,
            force,
        };
        rec.validate()?;
        Ok(rec)
    }

    /// Checks what [`Recording::new`] checks: equal column lengths, finite values, at least
    /// [`MIN_ROWS`] samples, strictly increasing time at a uniform step (errors name the
    /// line each sample has in [`Recording::to_csv`]).
    pub fn validate(&self) -> Result<(), TissueError> {
        let (time, displacement, force) = (&self.time, &self.displacement, &self.force);
        if time.len() != displacement.len() || time.len() != force.len() {
            return Err(TissueError::LengthMismatch {
                time: time.len(),
                displacement: displacement.len(),
                force: force.len(),
            });
        }
        let columns = [
            ("time_s", time),
            ("slider_displacement_m", displacement),
            ("force_n", force),
        ];
        for (column, values) in columns {
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Err(TissueError::NotANumber {
                    line: csv_line(i),
                    column,
                    text: values[i].to_string(),
                });
            }
        }
        self.check_time(csv_line)
    }

    /// Parses CSV text: the header [`CSV_HEADER`] (fields may be padded with blanks), then
    /// one row `time_s, slider_displacement_m, force_n` per sample. Blank lines are skipped
    /// and `\r\n` line ends accepted. Errors name the 1-based line.
    pub fn from_csv(text: &str) -> Result<Recording, TissueError> {
        const COLUMNS: [&str; 3] = ["time_s", "slider_displacement_m", "force_n"];
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        let Some((line, header)) = lines.next() else {
            return Err(TissueError::TooFewRows {
                found: 0,
                min: MIN_ROWS,
            });
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        if names != COLUMNS {
            return Err(TissueError::BadHeader {
                line,
                found: header.to_string(),
            });
        }
        let (mut time, mut displacement, mut force) = (Vec::new(), Vec::new(), Vec::new());
        let mut line_of = Vec::new();
        for (line, row) in lines {
            let fields: Vec<&str> = row.split(',').map(str::trim).collect();
            if fields.len() != 3 {
                return Err(TissueError::FieldCount {
                    line,
                    found: fields.len(),
                });
            }
            let mut values = [0.0; 3];
            for (k, (field, column)) in fields.iter().zip(COLUMNS).enumerate() {
                values[k] = match field.parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => {
                        return Err(TissueError::NotANumber {
                            line,
                            column,
                            text: field.to_string(),
                        });
                    }
                };
            }
            time.push(values[0]);
            displacement.push(values[1]);
            force.push(values[2]);
            line_of.push(line);
        }
        let rec = Recording {
            time,
            displacement,
            force,
        };
        rec.check_time(|i| line_of[i])?;
        Ok(rec)
    }

    /// The recording as CSV text that [`Recording::from_csv`] reads back exactly.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(40 * (self.len() + 1));
        out.push_str(CSV_HEADER);
        out.push('\n');
        for j in 0..self.len() {
            out.push_str(&format!(
                "{},{},{}\n",
                self.time[j], self.displacement[j], self.force[j]
            ));
        }
        out
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the recording has no samples (never, once checked).
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Mean time step `(t_last − t_first)/(n − 1)`, s (NaN below two samples).
    pub fn dt(&self) -> f64 {
        match self.time.as_slice() {
            [first, .., last] => (last - first) / (self.len() - 1) as f64,
            _ => f64::NAN,
        }
    }

    /// Length, strictly increasing time and a uniform step.
    fn check_time(&self, line_of: impl Fn(usize) -> usize) -> Result<(), TissueError> {
        if self.len() < MIN_ROWS {
            return Err(TissueError::TooFewRows {
                found: self.len(),
                min: MIN_ROWS,
            });
        }
        for (j, w) in self.time.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(TissueError::TimeNotIncreasing {
                    line: line_of(j + 1),
                    time: w[1],
                    previous: w[0],
                });
            }
        }
        let mean = self.dt();
        for (j, w) in self.time.windows(2).enumerate() {
            let step = w[1] - w[0];
            if (step - mean).abs() > DT_TOLERANCE * mean {
                return Err(TissueError::NonUniformStep {
                    line: line_of(j + 1),
                    step,
                    mean,
                });
            }
        }
        Ok(())
    }
}

/// Sign convention of a recording's force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ForceConvention {
    /// Decide from the data by the sign of `Σ F_j sign(v_j)` (default).
    #[default]
    Auto,
    /// Algorithm 1's `F_wall`: positive backward on the wall, `+mu_k N` while retracting.
    WallForce,
    /// The wall traction `−F_wall` the paper plots: `−mu_k N` while retracting.
    Traction,
}

impl ForceConvention {
    /// The convention of `rec`'s force: `self` unless it is [`ForceConvention::Auto`].
    pub fn resolve(self, rec: &Recording) -> ForceConvention {
        match self {
            ForceConvention::Auto => {
                let v = displacement_steps(&rec.displacement);
                let s: f64 = rec.force.iter().zip(&v).map(|(f, v)| f * sign(*v)).sum();
                if s < 0.0 {
                    ForceConvention::Traction
                } else {
                    ForceConvention::WallForce
                }
            }
            c => c,
        }
    }

    /// Factor from `F_wall` to this convention: 1 for `WallForce` and `Auto`, −1 for
    /// `Traction`.
    pub fn sign(self) -> f64 {
        match self {
            ForceConvention::Traction => -1.0,
            _ => 1.0,
        }
    }
}

/// Settings of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Sign convention of the recorded force.
    pub convention: ForceConvention,
    /// Sign reading of Algorithm 1's slip target for the re-simulation.
    pub target_sign: TargetSign,
    /// Samples left out after each reversal and on each side of a detected switch (≥ 1).
    pub guard_samples: usize,
    /// Fewest samples a stick or slip part needs to enter the fits (≥ 3).
    pub min_part_samples: usize,
    /// Most Nelder–Mead iterations of the relaxation-time fit per pass (≥ 1).
    pub max_iters: u64,
}

impl FitOptions {
    /// Default [`FitOptions::guard_samples`].
    pub const DEFAULT_GUARD_SAMPLES: usize = 2;
    /// Default [`FitOptions::min_part_samples`].
    pub const DEFAULT_MIN_PART_SAMPLES: usize = 4;
    /// Default [`FitOptions::max_iters`].
    pub const DEFAULT_MAX_ITERS: u64 = 400;

    /// Checks every option's range.
    pub fn validate(&self) -> Result<(), TissueError> {
        if self.guard_samples == 0 {
            return Err(TissueError::InvalidOption {
                name: "guard_samples",
                value: 0.0,
                rule: "must be at least 1 (the reversal step is a slip step)",
            });
        }
        if self.min_part_samples < 3 {
            return Err(TissueError::InvalidOption {
                name: "min_part_samples",
                value: self.min_part_samples as f64,
                rule: "must be at least 3 (a stick part fits 3 regressors)",
            });
        }
        if self.max_iters == 0 {
            return Err(TissueError::InvalidOption {
                name: "max_iters",
                value: 0.0,
                rule: "must be at least 1",
            });
        }
        Ok(())
    }
}

impl Default for FitOptions {
    fn default() -> FitOptions {
        FitOptions {
            convention: ForceConvention::Auto,
            target_sign: TargetSign::SliderVelocity,
            guard_samples: FitOptions::DEFAULT_GUARD_SAMPLES,
            min_part_samples: FitOptions::DEFAULT_MIN_PART_SAMPLES,
            max_iters: FitOptions::DEFAULT_MAX_ITERS,
        }
    }
}

/// One stroke of the recording as the fit split it (sample indices, end exclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct ContactPhase {
    /// Whether the slider retracts (moves backward) in this stroke.
    pub retracting: bool,
    /// First sample of the stroke, the hold before it included.
    pub start: usize,
    /// First sample at which the slider moves.
    pub motion_start: usize,
    /// First sample taken to stick: `start + guard_samples`, or later where the stroke
    /// opens with Algorithm 1's stick–slip chatter (see the module docs).
    pub stick_start: usize,
    /// First sample detected slipping; `stick_start..slip_start` sticks.
    pub slip_start: usize,
    /// One past the last sample of the stroke.
    pub end: usize,
}

/// Result of [`fit`]: the identified wall and how well it reproduces the recording.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TissueFit {
    /// Identified parameters: `k_tissue`, `c_tissue`, `mu_s N`, `mu_k N`, `tau_ret`, `tau_adv`.
    pub params: WallParams,
    /// The recording's force convention ([`ForceConvention::Auto`] resolved).
    pub convention: ForceConvention,
    /// Standard error of `k_tissue` from the stick fit, N/m.
    pub stiffness_se: f64,
    /// Standard error of `c_tissue` from the stick fit, N·s/m.
    pub damping_se: f64,
    /// Plateau of the retraction slip parts alone (`F_wall → +this`), N.
    pub friction_limit_retract_n: f64,
    /// Plateau of the advance slip parts alone (`F_wall → −this`), N.
    pub friction_limit_advance_n: f64,
    /// RMS residual of the stick fit, N.
    pub stick_rmse_n: f64,
    /// RMS residual of the slip fit, N.
    pub slip_rmse_n: f64,
    /// RMSE of the re-simulated model against the recording, N.
    pub rmse_n: f64,
    /// RMSE as a share of the recorded force range, %.
    pub nrmse_percent: f64,
    /// Recorded force range `max F − min F`, N.
    pub force_range_n: f64,
    /// Noise of the recorded force estimated from its second differences, N.
    pub noise_n: f64,
    /// Samples in the stick fit.
    pub stick_samples: usize,
    /// Stick parts that start from an elastic force handed over by the slip before (these
    /// identify `c_tissue`).
    pub handover_phases: usize,
    /// Samples in the slip fit.
    pub slip_samples: usize,
    /// Strokes used, in order.
    pub phases: Vec<ContactPhase>,
    /// Segmentation passes run.
    pub passes: usize,
    /// Nelder–Mead iterations of the last pass.
    pub iterations: u64,
    /// Time step of the recording, s.
    pub dt_s: f64,
}

/// The force of Algorithm 1 with `params` on `rec`'s displacement, in the recording's
/// convention (`convention` resolved as in [`fit`]), starting from the unstretched wall.
pub fn model_force(
    rec: &Recording,
    params: &WallParams,
    convention: ForceConvention,
    target: TargetSign,
) -> Result<Vec<f64>, TissueError> {
    rec.validate()?;
    let s = convention.resolve(rec).sign();
    let out = simulate_series(
        WallModel::Paper,
        params,
        rec.dt(),
        target,
        &rec.displacement,
    )?;
    Ok(out.iter().map(|w| s * w.wall).collect())
}

/// Fits the wall parameters to `rec` (see the module docs).
pub fn fit(rec: &Recording, opts: &FitOptions) -> Result<TissueFit, TissueError> {
    opts.validate()?;
    rec.validate()?;
    let convention = opts.convention.resolve(rec);
    let sgn = convention.sign();
    let dt = rec.dt();
    let steps = displacement_steps(&rec.displacement);
    let data = Data {
        t: &rec.time,
        x: &rec.displacement,
        dir: directions(&steps),
        v: steps.iter().map(|s| s / dt).collect(),
        f: rec.force.iter().map(|f| sgn * f).collect(),
        dt,
    };
    let noise = noise_estimate(&data.f);
    let strokes = strokes(&data.dir);
    let (mut phases, mut slip) = fit_pass(&data, &strokes, opts, None, noise)?;
    let mut before: Option<Vec<ContactPhase>> = None;
    let mut passes = 1;
    while passes < MAX_PASSES {
        let taus = Some((slip.tau_ret, slip.tau_adv));
        let (next, next_slip) = fit_pass(&data, &strokes, opts, taus, noise)?;
        passes += 1;
        let moved = |a: f64, b: f64| (a / b - 1.0).abs() > TAU_SETTLED;
        // settled: the switches stay, or come back to those of two passes ago, or the
        // relaxation times no longer move
        let settled = next == phases
            || before.as_ref() == Some(&next)
            || !(moved(next_slip.tau_ret, slip.tau_ret) || moved(next_slip.tau_adv, slip.tau_adv));
        before = Some(std::mem::replace(&mut phases, next));
        slip = next_slip;
        if settled {
            break;
        }
    }
    let stick = fit_stick(&data, &phases, opts, &slip)?;
    let params = WallParams {
        stiffness: stick.k,
        damping: stick.c,
        static_limit: stick.mu_s,
        friction_limit: slip.mu,
        tau_retract: slip.tau_ret,
        tau_advance: slip.tau_adv,
    };
    let model = model_force(rec, &params, convention, opts.target_sign)?;
    let sse: f64 = model
        .iter()
        .zip(&rec.force)
        .map(|(m, f)| (m - f) * (m - f))
        .sum();
    let rmse = (sse / rec.len() as f64).sqrt();
    let (lo, hi) = rec
        .force
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &f| {
            (a.min(f), b.max(f))
        });
    let range = hi - lo;
    Ok(TissueFit {
        params,
        convention,
        stiffness_se: stick.k_se,
        damping_se: stick.c_se,
        friction_limit_retract_n: slip.mu_ret,
        friction_limit_advance_n: slip.mu_adv,
        stick_rmse_n: stick.rmse,
        slip_rmse_n: slip.rmse,
        rmse_n: rmse,
        nrmse_percent: if range > 0.0 {
            100.0 * rmse / range
        } else {
            f64::INFINITY
        },
        force_range_n: range,
        noise_n: noise,
        stick_samples: stick.samples,
        handover_phases: stick.anchored,
        slip_samples: slip.samples,
        phases,
        passes,
        iterations: slip.iterations,
        dt_s: dt,
    })
}

// -------------------------------------------------------------------------------------------
// internals
// -------------------------------------------------------------------------------------------

/// `sign(x)` with `sign(0) = 0`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Displacement steps `x_j − x_{j−1}` (0 for the first sample).
fn displacement_steps(x: &[f64]) -> Vec<f64> {
    let mut v = Vec::with_capacity(x.len());
    v.push(0.0);
    v.extend(x.windows(2).map(|w| w[1] - w[0]));
    v
}

/// Direction of each step: `+1` retracting, `−1` advancing, 0 holding (steps below 1e-9 of
/// the largest are holds: rounding in a written recording).
fn directions(steps: &[f64]) -> Vec<i8> {
    let vmax = steps.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let dead = 1e-9 * vmax;
    steps
        .iter()
        .map(|&v| {
            if v > dead {
                1
            } else if v < -dead {
                -1
            } else {
                0
            }
        })
        .collect()
}

/// Robust estimate of the force noise, N: the median absolute second difference scaled to a
/// standard deviation (`Var Δ²F = 6 σ²` for white noise), floored at 1e-9 of the force range.
fn noise_estimate(f: &[f64]) -> f64 {
    let (lo, hi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let floor = (1e-9 * (hi - lo)).max(f64::MIN_POSITIVE);
    if f.len() < 3 {
        return floor;
    }
    let d2: Vec<f64> = f
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    (1.4826 * median(d2) / 6.0_f64.sqrt()).max(floor)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median of `(value, weight)` pairs: the smallest value at which the cumulative weight
/// reaches half the total.
fn weighted_median(mut v: Vec<(f64, f64)>) -> f64 {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half = 0.5 * v.iter().map(|p| p.1).sum::<f64>();
    let mut acc = 0.0;
    for &(x, w) in &v {
        acc += w;
        if acc >= half {
            return x;
        }
    }
    v.last().map_or(f64::NAN, |p| p.0)
}

/// The recording in `F_wall`'s convention.
struct Data<'a> {
    t: &'a [f64],
    x: &'a [f64],
    dir: Vec<i8>,
    /// Algorithm 1's slider velocity `(x_j − x_{j−1})/Δt`, m/s.
    v: Vec<f64>,
    f: Vec<f64>,
    dt: f64,
}

/// A stroke before segmentation.
#[derive(Debug, Clone, Copy)]
struct Stroke {
    retracting: bool,
    start: usize,
    motion_start: usize,
    end: usize,
}

/// Complete strokes: runs of one direction of motion with the hold before them; a stroke
/// the recording cuts off (no sample of another direction after it) is dropped, and so is a
/// trailing hold.
fn strokes(dir: &[i8]) -> Vec<Stroke> {
    let n = dir.len();
    let mut out = Vec::new();
    let mut j = 0;
    let mut hold_start: Option<usize> = None;
    while j < n {
        let d = dir[j];
        let mut e = j + 1;
        while e < n && dir[e] == d {
            e += 1;
        }
        if d == 0 {
            hold_start = Some(j);
        } else if e < n {
            out.push(Stroke {
                retracting: d > 0,
                start: hold_start.take().unwrap_or(j),
                motion_start: j,
                end: e,
            });
        } else {
            hold_start = None;
        }
        j = e;
    }
    out
}

/// Squared residual of the least-squares fit `y ≈ X β` from its normal equations: the lower
/// triangle of `g = XᵀX` (`g[r][c]`, `r ≥ c`), `b = Xᵀy`, `yy = yᵀy`. A regressor that is
/// (numerically) a combination of the previous ones is dropped: Cholesky, `SSE = yy − |L⁻¹b|²`.
fn gram_sse<const P: usize>(g: &[[f64; P]; P], b: &[f64; P], yy: f64) -> f64 {
    let mut l = [[0.0; P]; P];
    let mut z = [0.0; P];
    let mut active = [false; P];
    for i in 0..P {
        let mut d = g[i][i];
        for k in 0..i {
            if active[k] {
                d -= l[i][k] * l[i][k];
            }
        }
        if !(g[i][i] > 0.0) || d <= PIVOT_TOLERANCE * g[i][i] {
            continue;
        }
        let p = d.sqrt();
        l[i][i] = p;
        active[i] = true;
        for r in i + 1..P {
            let mut s = g[r][i];
            for k in 0..i {
                if active[k] {
                    s -= l[r][k] * l[i][k];
                }
            }
            l[r][i] = s / p;
        }
        let mut s = b[i];
        for k in 0..i {
            if active[k] {
                s -= l[i][k] * z[k];
            }
        }
        z[i] = s / p;
    }
    (yy - z.iter().map(|z| z * z).sum::<f64>()).max(0.0)
}

/// Running sums of the slip law's regressors `1`, `E = e^{−t/τ}` and the centred force `y`.
#[derive(Default)]
struct ExpSums {
    n: f64,
    se: f64,
    see: f64,
    sy: f64,
    sey: f64,
    syy: f64,
}

impl ExpSums {
    #[inline]
    fn add(&mut self, e: f64, y: f64) {
        self.n += 1.0;
        self.se += e;
        self.see += e * e;
        self.sy += y;
        self.sey += e * y;
        self.syy += y * y;
    }

    /// Squared residual of the fit (what [`gram_sse`] gives for these two regressors).
    #[inline]
    fn sse(&self) -> f64 {
        let z0 = self.sy / self.n.sqrt();
        let mut sse = self.syy - z0 * z0;
        let l10 = self.se / self.n.sqrt();
        let d = self.see - l10 * l10;
        if self.see > 0.0 && d > PIVOT_TOLERANCE * self.see {
            let z1 = (self.sey - l10 * z0) / d.sqrt();
            sse -= z1 * z1;
        }
        sse.max(0.0)
    }
}

/// Centring and scaling of one stroke's regressors.
struct Frame {
    x0: f64,
    xs: f64,
    vs: f64,
    fbar: f64,
    /// Rounding level of a squared residual over the stroke: `1e-12 Σ (F − F̄)²`.
    tie: f64,
}

impl Frame {
    fn new(data: &Data, s0: usize, end: usize) -> Frame {
        let x0 = data.x[s0];
        let xs = data.x[s0..end]
            .iter()
            .fold(0.0_f64, |a, x| a.max((x - x0).abs()));
        let vs = data.v[s0..end].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let fbar = data.f[s0..end].iter().sum::<f64>() / (end - s0) as f64;
        let yy: f64 = data.f[s0..end].iter().map(|f| (f - fbar).powi(2)).sum();
        Frame {
            x0,
            xs: if xs > 0.0 { xs } else { 1.0 },
            vs: if vs > 0.0 { vs } else { 1.0 },
            fbar,
            tie: 1e-12 * yy,
        }
    }
}

/// `out[k]`: squared residual of the stick law (regressors 1, x, v) fitted to the first `k`
/// samples of `order`.
fn line_scan(data: &Data, fr: &Frame, order: impl Iterator<Item = usize>) -> Vec<f64> {
    let mut out = vec![0.0];
    let (mut g, mut b, mut yy) = ([[0.0; 3]; 3], [0.0; 3], 0.0);
    for j in order {
        let r = [1.0, (data.x[j] - fr.x0) / fr.xs, data.v[j] / fr.vs];
        let y = data.f[j] - fr.fbar;
        for p in 0..3 {
            for q in 0..=p {
                g[p][q] += r[p] * r[q];
            }
            b[p] += r[p] * y;
        }
        yy += y * y;
        out.push(gram_sse(&g, &b, yy));
    }
    out
}

/// `out[m − lo]`: least squared residual over `taus` of the slip law (regressors 1,
/// `e^{−t/τ}`) fitted to `[m, end)`, and the `τ` that gives it, for `m` in `lo..end`.
fn slip_scan(data: &Data, fr: &Frame, lo: usize, end: usize, taus: &[f64]) -> Vec<(f64, f64)> {
    let mut out = vec![(f64::INFINITY, taus[0]); end - lo];
    for &tau in taus {
        let mut sums = ExpSums::default();
        for j in (lo..end).rev() {
            sums.add((-(data.t[j] - data.t[lo]) / tau).exp(), data.f[j] - fr.fbar);
            let sse = sums.sse();
            let k = j - lo;
            if sse < out[k].0 {
                out[k] = (sse, tau);
            }
        }
    }
    out
}

/// Squared residual of the slip law with relaxation time `tau` fitted to `[m, end)`.
fn slip_sse(data: &Data, fr: &Frame, m: usize, end: usize, tau: f64) -> f64 {
    let mut sums = ExpSums::default();
    for j in m..end {
        sums.add((-(data.t[j] - data.t[m]) / tau).exp(), data.f[j] - fr.fbar);
    }
    sums.sse()
}

/// Relaxation time of the slip part `[m, end)` by golden-section search on `ln τ` around
/// `tau` (± one grid step and a half).
fn refine_tau(data: &Data, fr: &Frame, m: usize, end: usize, tau: f64, step: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let cost = |th: f64| slip_sse(data, fr, m, end, th.exp());
    let (mut a, mut b) = (tau.ln() - 1.5 * step, tau.ln() + 1.5 * step);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..24 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = cost(d);
        }
    }
    (0.5 * (a + b)).exp()
}

/// First slip sample `m` in `lo..=hi` and its relaxation time, stick fitted on `[a, m)` and
/// slip on `[m, end)`. With more than one candidate `τ` (a log grid), the best is refined
/// continuously and the switch searched again with it.
fn search_switch(
    data: &Data,
    fr: &Frame,
    a: usize,
    end: usize,
    (lo, hi): (usize, usize),
    taus: &[f64],
) -> (usize, f64) {
    let stick = line_scan(data, fr, a..hi);
    // Algorithm 1's last stick sample lies on both laws: of equal fits (to rounding) take
    // the latest switch
    let best = |slip: &[(f64, f64)]| {
        let total = |m: usize| stick[m - a] + slip[m - lo].0;
        let least = (lo..=hi).map(total).fold(f64::INFINITY, f64::min);
        let m = (lo..=hi)
            .rev()
            .find(|&m| total(m) <= least + fr.tie)
            .unwrap_or(lo);
        (m, slip[m - lo].1)
    };
    let (mut m, mut tau) = best(&slip_scan(data, fr, lo, end, taus));
    if taus.len() > 1 {
        let step = (taus[1] / taus[0]).ln();
        for _ in 0..4 {
            tau = refine_tau(data, fr, m, end, tau, step);
            let (m_new, _) = best(&slip_scan(data, fr, lo, end, &[tau]));
            if m_new == m {
                break;
            }
            m = m_new;
        }
    }
    (m, tau)
}

/// First stick sample of `[s0, m)`: `s0`, unless two stick laws (`[s0, a)` and `[a, m)`)
/// fit better than one by more than the information criterion `4 ln(n) σ²` (or the
/// rounding level): what Algorithm 1's chatter after a reversal leaves at the start of a
/// stroke.
fn search_onset(data: &Data, fr: &Frame, s0: usize, m: usize, min: usize, noise2: f64) -> usize {
    let len = m - s0;
    if len < 2 * min {
        return s0;
    }
    let fwd = line_scan(data, fr, s0..m);
    let bwd = line_scan(data, fr, (s0..m).rev());
    let mut best = (s0, fwd[len]);
    for a in s0 + min..=m - min {
        let total = fwd[a - s0] + bwd[m - a];
        if total < best.1 {
            best = (a, total);
        }
    }
    if fwd[len] - best.1 > (4.0 * (len as f64).ln() * noise2).max(fr.tie) {
        best.0
    } else {
        s0
    }
}

/// Stick onset, switch and relaxation time `(a, m, τ)` of one stroke, or `None` when it is
/// too short.
fn segment(
    data: &Data,
    s: &Stroke,
    (g, min): (usize, usize),
    taus: &[f64],
    noise2: f64,
) -> Option<(usize, usize, f64)> {
    let s0 = s.start + g;
    let hi = s.end.checked_sub(min + g)?;
    let lo = s0 + min + g;
    if lo > hi {
        return None;
    }
    let fr = Frame::new(data, s0, s.end);
    let mut a = s0;
    let (mut m, mut tau) = search_switch(data, &fr, a, s.end, (lo, hi), taus);
    for _ in 0..4 {
        let a_new = search_onset(data, &fr, s0, m - g, min, noise2);
        let lo_new = (a_new + min + 2 * g).max(lo);
        if a_new == a || lo_new > hi {
            break;
        }
        a = a_new;
        // the grid, if any, narrowed to the neighbours of the best τ so far
        let near: Vec<f64> = if taus.len() > 1 {
            [1.0 / 1.15, 1.0, 1.15].iter().map(|r| r * tau).collect()
        } else {
            taus.to_vec()
        };
        (m, tau) = search_switch(data, &fr, a, s.end, (lo_new, hi), &near);
    }
    Some((a, m, tau))
}

/// Log-spaced relaxation times for a stroke of `duration` s.
fn tau_grid(dt: f64, duration: f64) -> Vec<f64> {
    let lo = (0.5 * dt).max(duration / TAU_GRID_SPAN);
    let hi = duration.max(lo);
    let r = (hi / lo).ln();
    (0..TAU_GRID)
        .map(|i| lo * (r * i as f64 / (TAU_GRID - 1) as f64).exp())
        .collect()
}

/// One slip part of the nonlinear fit.
struct SlipPart {
    /// Index of the phase.
    phase: usize,
    /// `+1` retracting, `−1` advancing.
    d: f64,
    /// Time since the part's first sample, s.
    t: Vec<f64>,
    f: Vec<f64>,
    n: f64,
    sf: f64,
    sff: f64,
}

/// The slip fit: relaxation times by Nelder–Mead, the rest eliminated in closed form.
///
/// Requirements on the optimization problem: a cost only ([`CostFunction`]); the parameter
/// is `(ln tau_ret, ln tau_adv)`, clamped to `ln_tau` with a quadratic penalty outside.
struct SlipProblem {
    parts: Vec<SlipPart>,
    /// Bounds of `ln τ`.
    ln_tau: (f64, f64),
    /// Total squared deviation of the slip samples from their mean (cost scale).
    scale: f64,
}

/// The slip fit's linear parameters and residual at given relaxation times.
struct SlipProfile {
    sse: f64,
    /// Amplitude `A_p` of each part.
    amplitudes: Vec<f64>,
    mu: f64,
    mu_ret: f64,
    mu_adv: f64,
}

impl SlipProblem {
    fn profile(&self, tau_ret: f64, tau_adv: f64) -> SlipProfile {
        // per part: F = d mu + A E; A eliminated: A = (S_EF − d mu S_E)/S_EE
        let mut acc = [[0.0; 2]; 3]; // [shared, retract, advance] × [num, den]
        let mut terms = Vec::with_capacity(self.parts.len());
        for p in &self.parts {
            let tau = if p.d > 0.0 { tau_ret } else { tau_adv };
            let (mut se, mut see, mut sef) = (0.0, 0.0, 0.0);
            for (t, f) in p.t.iter().zip(&p.f) {
                let e = (-t / tau).exp();
                se += e;
                see += e * e;
                sef += e * f;
            }
            let (se, see, sef) = if see > 1e-280 {
                (se, see, sef)
            } else {
                (0.0, 1.0, 0.0)
            };
            let num = p.d * (p.sf - se * sef / see);
            let den = p.n - se * se / see;
            let k = if p.d > 0.0 { 1 } else { 2 };
            for i in [0, k] {
                acc[i][0] += num;
                acc[i][1] += den;
            }
            terms.push((se, see, sef));
        }
        let solve = |a: [f64; 2]| if a[1] > 0.0 { a[0] / a[1] } else { 0.0 };
        let mu = solve(acc[0]);
        let mut sse = 0.0;
        let mut amplitudes = Vec::with_capacity(self.parts.len());
        for (p, (se, see, sef)) in self.parts.iter().zip(terms) {
            let r = sef - p.d * mu * se;
            sse += p.sff - 2.0 * p.d * mu * p.sf + mu * mu * p.n - r * r / see;
            amplitudes.push(r / see);
        }
        SlipProfile {
            sse: sse.max(0.0),
            amplitudes,
            mu,
            mu_ret: solve(acc[1]),
            mu_adv: solve(acc[2]),
        }
    }

    fn clamp(&self, th: f64) -> f64 {
        th.clamp(self.ln_tau.0, self.ln_tau.1)
    }
}

impl CostFunction for SlipProblem {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, ArgminError> {
        let (a, b) = (self.clamp(p[0]), self.clamp(p[1]));
        let penalty = (p[0] - a).powi(2) + (p[1] - b).powi(2);
        Ok(self.profile(a.exp(), b.exp()).sse / self.scale + penalty)
    }
}

/// What the slip fit found.
struct SlipFit {
    tau_ret: f64,
    tau_adv: f64,
    /// Per phase: the fitted slip curve's time origin (s), amplitude `A_p` (N) and samples.
    curves: Vec<Option<(f64, f64, usize)>>,
    mu: f64,
    mu_ret: f64,
    mu_adv: f64,
    rmse: f64,
    samples: usize,
    iterations: u64,
}

/// What the stick fit found.
struct StickFit {
    k: f64,
    c: f64,
    k_se: f64,
    c_se: f64,
    mu_s: f64,
    rmse: f64,
    samples: usize,
    anchored: usize,
}

fn unidentifiable(parameter: &'static str, reason: impl Into<String>) -> TissueError {
    TissueError::Unidentifiable {
        parameter,
        reason: reason.into(),
    }
}

fn optimizer(e: impl std::fmt::Display) -> TissueError {
    TissueError::Optimizer(e.to_string())
}

/// Segmentation and slip fit of one pass: the switches with `taus` per direction, or with a
/// grid per stroke when `None`.
fn fit_pass(
    data: &Data,
    strokes: &[Stroke],
    opts: &FitOptions,
    taus: Option<(f64, f64)>,
    noise: f64,
) -> Result<(Vec<ContactPhase>, SlipFit), TissueError> {
    let (g, min) = (opts.guard_samples, opts.min_part_samples);
    let mut phases = Vec::new();
    let mut guesses = [Vec::new(), Vec::new()];
    for s in strokes {
        let grid = match taus {
            Some((r, a)) => vec![if s.retracting { r } else { a }],
            None => tau_grid(data.dt, data.t[s.end - 1] - data.t[s.start]),
        };
        let Some((a, m, tau)) = segment(data, s, (g, min), &grid, noise * noise) else {
            continue;
        };
        guesses[usize::from(!s.retracting)].push(tau.ln());
        phases.push(ContactPhase {
            retracting: s.retracting,
            start: s.start,
            motion_start: s.motion_start,
            stick_start: a,
            slip_start: m,
            end: s.end,
        });
    }
    if phases.is_empty() {
        return Err(unidentifiable(
            "the stick-slip switches",
            format!("no complete stroke has {} samples or more", 2 * min + 3 * g),
        ));
    }
    let med = |v: &Vec<f64>| {
        if v.is_empty() {
            data.dt.ln()
        } else {
            median(v.clone())
        }
    };
    let start = [med(&guesses[0]), med(&guesses[1])];
    let slip = fit_slip(data, &phases, opts, start)?;
    Ok((phases, slip))
}

fn fit_slip(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    start: [f64; 2],
) -> Result<SlipFit, TissueError> {
    let (g, min) = (opts.guard_samples, opts.min_part_samples);
    let mut parts = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        let (a, b) = (p.slip_start + g, p.end);
        if b >= a + min {
            let f: Vec<f64> = data.f[a..b].to_vec();
            parts.push(SlipPart {
                phase: i,
                d: if p.retracting { 1.0 } else { -1.0 },
                t: data.t[a..b].iter().map(|t| t - data.t[a]).collect(),
                n: f.len() as f64,
                sf: f.iter().sum(),
                sff: f.iter().map(|f| f * f).sum(),
                f,
            });
        }
    }
    for (d, name, stroke) in [(1.0, "tau_ret", "retraction"), (-1.0, "tau_adv", "advance")] {
        if !parts.iter().any(|p| p.d == d) {
            return Err(unidentifiable(
                name,
                format!("no {stroke} stroke has a slip part of {min} samples or more"),
            ));
        }
    }
    let samples: usize = parts.iter().map(|p| p.f.len()).sum();
    let mean = parts.iter().map(|p| p.sf).sum::<f64>() / samples as f64;
    let scale = parts
        .iter()
        .flat_map(|p| p.f.iter())
        .map(|f| (f - mean).powi(2))
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let span = parts
        .iter()
        .map(|p| p.t[p.t.len() - 1])
        .fold(data.dt, f64::max);
    let problem = SlipProblem {
        parts,
        ln_tau: ((0.25 * data.dt).ln(), (100.0 * span).ln()),
        scale,
    };
    let s = [problem.clamp(start[0]), problem.clamp(start[1])];
    let h = 0.2;
    let simplex = vec![vec![s[0], s[1]], vec![s[0] + h, s[1]], vec![s[0], s[1] + h]];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-15)
        .map_err(optimizer)?;
    let res = Executor::new(problem, solver)
        .configure(|st| st.max_iters(opts.max_iters))
        .run()
        .map_err(optimizer)?;
    let best = res
        .state()
        .get_best_param()
        .cloned()
        .ok_or_else(|| optimizer("no best point"))?;
    let iterations = res.state().get_iter();
    let problem = res
        .problem
        .problem
        .as_ref()
        .ok_or_else(|| optimizer("the problem was not returned"))?;
    let (tau_ret, tau_adv) = (problem.clamp(best[0]).exp(), problem.clamp(best[1]).exp());
    let prof = problem.profile(tau_ret, tau_adv);
    let mut curves = vec![None; phases.len()];
    for (p, a) in problem.parts.iter().zip(&prof.amplitudes) {
        let first = phases[p.phase].slip_start + opts.guard_samples;
        curves[p.phase] = Some((data.t[first], *a, p.f.len()));
    }
    Ok(SlipFit {
        tau_ret,
        tau_adv,
        curves,
        mu: prof.mu,
        mu_ret: prof.mu_ret,
        mu_adv: prof.mu_adv,
        rmse: (prof.sse / samples as f64).sqrt(),
        samples,
        iterations,
    })
}

/// One stick part of the linear fit.
struct StickPart {
    phase: usize,
    a: usize,
    b: usize,
    /// Displacement the regressor `x − x_ref` is taken from, m.
    x_ref: f64,
    /// Elastic force `k x_wall` handed over from the slip before (anchored part), N.
    anchor: Option<f64>,
    /// Means of `x − x_ref`, `v`, `F` over the part (unanchored part).
    means: [f64; 3],
}

/// Elastic force `k x_wall` at the transition sample `p.start`, propagated through the slip
/// part of the stroke before by Algorithm 1's law `k x_w ← k x_w + α (F − k x_w)` driven by
/// the recorded force, from `F − c v` at the last stick sample (`c` a first estimate);
/// `None` unless that start value has decayed below [`HANDOVER_DECAY`].
fn handover(
    data: &Data,
    prev: &ContactPhase,
    p: &ContactPhase,
    slip: &SlipFit,
    c: f64,
) -> Option<f64> {
    if prev.end != p.start || prev.slip_start == 0 {
        return None;
    }
    let alpha = |tau: f64| -(-data.dt / tau).exp_m1();
    let (ar, aa) = (alpha(slip.tau_ret), alpha(slip.tau_adv));
    let last = prev.slip_start - 1;
    let mut e = data.f[last] - c * data.v[last];
    let mut decay = 1.0;
    for j in prev.slip_start..=p.start {
        let a = if data.dir[j] >= 0 { ar } else { aa };
        e += a * (data.f[j] - e);
        decay *= 1.0 - a;
    }
    (decay <= HANDOVER_DECAY).then_some(e)
}

/// The stick fit, twice: the second round starts the handovers from the first round's `c`.
fn fit_stick(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    slip: &SlipFit,
) -> Result<StickFit, TissueError> {
    let first = fit_stick_with(data, phases, opts, slip, 0.0)?;
    if first.anchored == 0 {
        return Ok(first);
    }
    fit_stick_with(data, phases, opts, slip, first.c)
}

fn fit_stick_with(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    slip: &SlipFit,
    c_start: f64,
) -> Result<StickFit, TissueError> {
    let (g, min) = (opts.guard_samples, opts.min_part_samples);
    let mut parts = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        let clean = p.stick_start == p.start + g;
        let a = if clean {
            p.stick_start
        } else {
            p.stick_start + g
        };
        let b = p.slip_start - g;
        if b < a + min {
            continue;
        }
        let anchor = if clean && i > 0 {
            handover(data, &phases[i - 1], p, slip, c_start)
        } else {
            None
        };
        let x_ref = if anchor.is_some() {
            data.x[p.start]
        } else {
            data.x[a]
        };
        let n = (b - a) as f64;
        let means = [
            (a..b).map(|j| data.x[j] - x_ref).sum::<f64>() / n,
            data.v[a..b].iter().sum::<f64>() / n,
            data.f[a..b].iter().sum::<f64>() / n,
        ];
        parts.push(StickPart {
            phase: i,
            a,
            b,
            x_ref,
            anchor,
            means,
        });
    }
    if parts.is_empty() {
        return Err(unidentifiable(
            "k_tissue",
            format!("no stick part has {min} samples or more"),
        ));
    }
    // rows: anchored parts F − e = k (x − x_ref) + c v; the others centred (the within
    // estimator of a free intercept per part)
    let rows: Vec<(usize, usize)> = parts
        .iter()
        .enumerate()
        .flat_map(|(i, p)| (p.a..p.b).map(move |j| (i, j)))
        .collect();
    let nr = rows.len();
    let reg = |i: usize, j: usize| {
        let p = &parts[i];
        let (x, v, f) = (data.x[j] - p.x_ref, data.v[j], data.f[j]);
        match p.anchor {
            Some(e) => [x, v, f - e],
            None => [x - p.means[0], v - p.means[1], f - p.means[2]],
        }
    };
    let a_mat = Mat::<f64>::from_fn(nr, 2, |r, col| {
        let (i, j) = rows[r];
        reg(i, j)[col]
    });
    let y = Mat::<f64>::from_fn(nr, 1, |r, _| {
        let (i, j) = rows[r];
        reg(i, j)[2]
    });
    let qr = a_mat.qr();
    let beta = qr.solve_lstsq(&y);
    let (k, c) = (beta[(0, 0)], beta[(1, 0)]);
    let rr = qr.thin_R();
    let (ra, rb, rd) = (rr[(0, 0)].abs(), rr[(0, 1)], rr[(1, 1)].abs());
    let raw = |f: &dyn Fn(usize, usize) -> f64| {
        rows.iter()
            .map(|&(i, j)| f(i, j).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let x_norm = raw(&|i, j| data.x[j] - parts[i].x_ref);
    let v_norm = raw(&|_, j| data.v[j]);
    if !(ra > 1e-9 * x_norm) {
        return Err(unidentifiable(
            "k_tissue",
            "the slider does not move in any stick part",
        ));
    }
    if !(rd > 1e-6 * v_norm) {
        return Err(unidentifiable(
            "c_tissue",
            "the slider velocity is constant within every stick part and no stick part starts \
             from a relaxed slip, so c v is taken up by the free intercepts",
        ));
    }
    let sse: f64 = (0..nr)
        .map(|r| (y[(r, 0)] - k * a_mat[(r, 0)] - c * a_mat[(r, 1)]).powi(2))
        .sum();
    let free = parts.iter().filter(|p| p.anchor.is_none()).count();
    let dof = nr.saturating_sub(free + 2).max(1) as f64;
    let s2 = sse / dof;
    let k_se = (s2 * (1.0 + (rb / rd).powi(2)) / (ra * ra)).sqrt();
    let c_se = (s2 / (rd * rd)).sqrt();
    // mu_s: Algorithm 1 leaves stick at the first sample with |F| ≥ mu_s N
    let line = |p: &StickPart, j: usize| {
        let (x, v) = (data.x[j] - p.x_ref, data.v[j]);
        match p.anchor {
            Some(e) => e + k * x + c * v,
            None => p.means[2] + k * (x - p.means[0]) + c * (v - p.means[1]),
        }
    };
    let intervals: Vec<(f64, f64)> = parts
        .iter()
        .map(|p| {
            let ph = &phases[p.phase];
            let d = if ph.retracting { 1.0 } else { -1.0 };
            let m = ph.slip_start;
            let (lo, hi) = (d * line(p, m - 2), d * line(p, m - 1));
            (lo.min(hi), lo.max(hi))
        })
        .collect();
    // a chatter ends at the first stick step inside the band: |F(a)| < mu_s N ≤ |F(a − 2)|
    // (a − 2 the last chatter stick step, a − 1 a slip step)
    let onsets = parts.iter().filter_map(|p| {
        let ph = &phases[p.phase];
        let a = ph.stick_start;
        (a > ph.start + g && a >= ph.start + 2).then(|| {
            let d = if ph.retracting { 1.0 } else { -1.0 };
            let (lo, hi) = (-d * line(p, a), -d * data.f[a - 2]);
            (lo.min(hi), lo.max(hi))
        })
    });
    let (lo, hi) = intervals
        .iter()
        .copied()
        .chain(onsets)
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), iv| {
            (lo.max(iv.0), hi.min(iv.1))
        });
    // where the stick line meets the slip curve: Algorithm 1's last stick sample lies on
    // both, and its force is mu_s N plus up to one stick step k |v| Δt
    let stick_rmse = (sse / nr as f64).sqrt().max(1e-15);
    let slip_rmse = slip.rmse.max(1e-15);
    let mut crossings = Vec::new(); // (estimate, its standard error, half a stick step)
    for p in &parts {
        let ph = &phases[p.phase];
        let Some((t0, amp, n_slip)) = slip.curves[p.phase] else {
            continue;
        };
        let d = if ph.retracting { 1.0 } else { -1.0 };
        let tau = if ph.retracting {
            slip.tau_ret
        } else {
            slip.tau_adv
        };
        let curve = |j: usize| d * slip.mu + amp * (-(data.t[j] - t0) / tau).exp();
        let gap = |j: usize| d * (line(p, j) - curve(j));
        let reach = ((10.0 * tau / data.dt) as usize).max(4);
        let (lo_j, hi_j) = (
            p.a.max(ph.slip_start.saturating_sub(reach)),
            (ph.end - 1).min(ph.slip_start + reach),
        );
        let m = ph.slip_start;
        let Some(j) = (lo_j..hi_j)
            .filter(|&j| (gap(j) <= 0.0) != (gap(j + 1) <= 0.0))
            .min_by_key(|&j| j.abs_diff(m))
        else {
            continue;
        };
        let (g0, g1) = (gap(j), gap(j + 1));
        let w = -g0 / (g1 - g0);
        let force = d * (line(p, j) + w * (line(p, j + 1) - line(p, j)));
        let step = (k * data.v[j + 1] * data.dt).abs();
        let s_line = step / data.dt;
        let s_curve = (amp / tau * (-(data.t[j] - t0) / tau).exp()).abs();
        let e_line = 2.0 * stick_rmse / ((p.b - p.a) as f64).sqrt();
        let e_curve = slip_rmse / (n_slip as f64).min(tau / data.dt).max(1.0).sqrt();
        let se = (e_line * s_curve).hypot(e_curve * s_line) / (s_line - s_curve).abs().max(1e-300);
        crossings.push((force - 0.5 * step, se, 0.5 * step));
    }
    let wsum: f64 = crossings.iter().map(|c| c.1.powi(-2)).sum();
    let crossing = (wsum > 0.0 && wsum.is_finite())
        .then(|| crossings.iter().map(|c| c.0 * c.1.powi(-2)).sum::<f64>() / wsum);
    let consistent = |mid: f64| {
        crossings
            .iter()
            .all(|c| (c.0 - mid).abs() <= 3.0 * c.1 + 2.0 * c.2 + 1e-12)
    };
    let mu_s = match crossing {
        _ if lo <= hi && consistent(0.5 * (lo + hi)) => 0.5 * (lo + hi),
        Some(c) => c,
        None => weighted_median(
            intervals
                .iter()
                .map(|iv| {
                    (
                        0.5 * (iv.0 + iv.1),
                        (iv.1 - iv.0).max(f64::MIN_POSITIVE).powi(-2),
                    )
                })
                .collect(),
        ),
    };
    Ok(StickFit {
        k,
        c,
        k_se,
        c_se,
        mu_s,
        rmse: (sse / nr as f64).sqrt(),
        samples: nr,
        anchored: parts.len() - free,
    })
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::CamLaw;
    use crate::stickslip::WallSample;
    use crate::{OscarParams, oscar};
    use std::f64::consts::TAU;

    /// The shipped recording (see `tests/data/tissue-paper-10rpm.md`).
    const SHIPPED: &str = include_str!("../../tests/data/tissue-paper-10rpm.csv");
    /// Its generation: rate, revolutions, noise, seed.
    const SHIPPED_RATE_HZ: f64 = 500.0;
    const SHIPPED_REVS: f64 = 2.0;
    const SHIPPED_NOISE_N: f64 = 0.005;
    const SHIPPED_SEED: u64 = 2026;

    /// A second wall, unlike the paper's in every parameter.
    const OTHER: WallParams = WallParams {
        stiffness: 180.0,
        damping: 4.5,
        static_limit: 0.07,
        friction_limit: 0.12,
        tau_retract: 0.30,
        tau_advance: 0.035,
    };

    /// splitmix64: a tiny deterministic generator for test noise.
    struct SplitMix(u64);

    impl SplitMix {
        fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }

        /// Uniform in (0, 1].
        fn uniform(&mut self) -> f64 {
            ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
        }

        /// Standard normal: Box–Muller, the cosine branch of each pair of uniforms.
        fn gauss(&mut self) -> f64 {
            let (u1, u2) = (self.uniform(), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
        }
    }

    fn cam(dwell: f64) -> CamLaw {
        oscar(
            0.010,
            &OscarParams {
                jumps: 1,
                stroke: 0.010,
                advance_fraction: 0.085,
                dwell_fraction: dwell,
                blend: 0.0,
            },
        )
        .unwrap()
    }

    /// The paper's single-jump cam.
    fn paper_cam() -> CamLaw {
        cam(0.005714)
    }

    /// Algorithm 1 (`TargetSign::SliderVelocity`) on `law` at 10 rpm from θ = 0, sampled at
    /// `rate_hz` for `revs` revolutions, `F_wall` plus Gaussian noise of `noise_n` N.
    fn synth(
        law: &CamLaw,
        wall: &WallParams,
        revs: f64,
        rate_hz: f64,
        noise_n: f64,
        seed: u64,
    ) -> (Recording, Vec<WallSample>) {
        let omega = 10.0 * TAU / 60.0;
        let n = (revs * 6.0 * rate_hz).round() as usize + 1;
        let time: Vec<f64> = (0..n).map(|j| j as f64 / rate_hz).collect();
        let x: Vec<f64> = time
            .iter()
            .map(|t| law.h((omega * t).rem_euclid(TAU)))
            .collect();
        let out = simulate_series(
            WallModel::Paper,
            wall,
            1.0 / rate_hz,
            TargetSign::SliderVelocity,
            &x,
        )
        .unwrap();
        let mut rng = SplitMix(seed);
        let force = out.iter().map(|s| s.wall + noise_n * rng.gauss()).collect();
        (Recording::new(time, x, force).unwrap(), out)
    }

    /// The shipped recording's text, as its generator writes it.
    fn shipped_text() -> String {
        let (rec, _) = synth(
            &paper_cam(),
            &WallParams::PAPER,
            SHIPPED_REVS,
            SHIPPED_RATE_HZ,
            SHIPPED_NOISE_N,
            SHIPPED_SEED,
        );
        let mut out = format!("{CSV_HEADER}\n");
        for j in 0..rec.len() {
            out.push_str(&format!(
                "{:.3},{:.9},{:.6}\n",
                rec.time[j], rec.displacement[j], rec.force[j]
            ));
        }
        out
    }

    /// Relative errors `[k, c, mu_s, mu_k, tau_ret, tau_adv]` of `p` against `w`.
    fn errors(p: &WallParams, w: &WallParams) -> [f64; 6] {
        [
            p.stiffness / w.stiffness - 1.0,
            p.damping / w.damping - 1.0,
            p.static_limit / w.static_limit - 1.0,
            p.friction_limit / w.friction_limit - 1.0,
            p.tau_retract / w.tau_retract - 1.0,
            p.tau_advance / w.tau_advance - 1.0,
        ]
    }

    const NAMES: [&str; 6] = ["k", "c", "mu_s N", "mu_k N", "tau_ret", "tau_adv"];

    /// Prints a fit's errors (seen with `--nocapture`).
    fn report(what: &str, f: &TissueFit, w: &WallParams) {
        eprintln!(
            "{what}: {:?}\n  errors {:?}\n  rmse {:.3e} N, nrmse {:.3} %, passes {}, iterations {}",
            f.params,
            errors(&f.params, w).map(|e| format!("{e:+.2e}")),
            f.rmse_n,
            f.nrmse_percent,
            f.passes,
            f.iterations
        );
    }

    fn assert_within(p: &WallParams, w: &WallParams, tol: [f64; 6], what: &str) {
        let e = errors(p, w);
        for i in 0..6 {
            assert!(
                e[i].abs() <= tol[i],
                "{what}: {} off by {:.3e} (tolerance {:.1e}): {p:?}",
                NAMES[i],
                e[i],
                tol[i]
            );
        }
    }

    /// Tolerances on noise-free traces: `mu_s N` is known to within one stick step.
    const EXACT: [f64; 6] = [1e-12, 1e-8, 1e-3, 1e-7, 1e-5, 1e-5];
    /// Tolerances at 1 kHz, 3 revolutions, 5 mN noise: about 1.5 × the worst error over 20
    /// seeds (`fit_accuracy_survey_over_seeds`), rounded up.
    const NOISY_1KHZ: [f64; 6] = [0.02, 0.025, 0.05, 0.002, 0.045, 0.18];
    /// Tolerances at 500 Hz, 2 revolutions, 5 mN noise (the shipped recording's setting).
    const NOISY_500HZ: [f64; 6] = [0.025, 0.045, 0.06, 0.002, 0.05, 0.45];

    // ---------------------------------------------------------------------------------------
    // recordings
    // ---------------------------------------------------------------------------------------

    fn rows(n: usize) -> String {
        let mut s = format!("{CSV_HEADER}\n");
        for j in 0..n {
            s.push_str(&format!(
                "{},{},{}\n",
                j as f64 * 0.01,
                1e-4 * j as f64,
                0.1
            ));
        }
        s
    }

    #[test]
    fn recording_csv_round_trips_exactly() {
        let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 0.1, 200.0, 0.005, 1);
        let back = Recording::from_csv(&rec.to_csv()).unwrap();
        assert_eq!(back, rec);
        assert_eq!(rec.len(), 121);
        assert!(!rec.is_empty());
        assert!((rec.dt() - 0.005).abs() < 1e-15);
    }

    #[test]
    fn recording_from_csv_accepts_padding_blank_lines_and_crlf() {
        let text = rows(20)
            .replace(',', " , ")
            .replace('\n', "\r\n")
            .replacen("\r\n", "\r\n\r\n", 3);
        let rec = Recording::from_csv(&format!("\n{text}\n\n")).unwrap();
        assert_eq!(rec.len(), 20);
        assert_eq!(rec.time[19], 19.0 * 0.01);
        assert_eq!(rec.force[7], 0.1);
    }

    #[test]
    fn recording_from_csv_rejects_bad_input_with_line_numbers() {
        let err = |text: &str| Recording::from_csv(text).unwrap_err();
        assert_eq!(
            err("time,x,f\n0,0,0\n"),
            TissueError::BadHeader {
                line: 1,
                found: "time,x,f".into()
            }
        );
        assert_eq!(
            err(""),
            TissueError::TooFewRows {
                found: 0,
                min: MIN_ROWS
            }
        );
        let good = rows(20);
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        let with = |lines: &[String], i: usize, row: &str| {
            let mut l = lines.to_vec();
            l[i] = row.into();
            l.join("\n")
        };
        assert_eq!(
            err(&with(&lines, 4, "0.03,0.0003")),
            TissueError::FieldCount { line: 5, found: 2 }
        );
        assert_eq!(
            err(&with(&lines, 6, "0.05,abc,0.1")),
            TissueError::NotANumber {
                line: 7,
                column: "slider_displacement_m",
                text: "abc".into()
            }
        );
        assert!(matches!(
            err(&with(&lines, 6, "0.05,0.0005,NaN")),
            TissueError::NotANumber {
                line: 7,
                column: "force_n",
                ..
            }
        ));
        assert!(matches!(
            err(&with(&lines, 9, "0.07,0.0008,0.1")),
            TissueError::TimeNotIncreasing { line: 10, .. }
        ));
        // 0.0805 instead of 0.08: a step 5 % long, then one 5 % short
        let e = err(&with(&lines, 9, "0.0805,0.0008,0.1"));
        assert!(
            matches!(e, TissueError::NonUniformStep { line: 10, .. }),
            "{e:?}"
        );
        assert!(e.to_string().contains("line 10"), "{e}");
        lines.truncate(MIN_ROWS);
        assert_eq!(
            err(&lines.join("\n")),
            TissueError::TooFewRows {
                found: MIN_ROWS - 1,
                min: MIN_ROWS
            }
        );
        // a blank line keeps the numbering of the lines after it
        let blank = good.replacen("\n", "\n\n", 1).replace("0.05,", "0.05x,");
        assert!(matches!(
            err(&blank),
            TissueError::NotANumber {
                line: 8,
                column: "time_s",
                ..
            }
        ));
    }

    #[test]
    fn recording_new_rejects_bad_columns() {
        let t: Vec<f64> = (0..20).map(|j| j as f64).collect();
        let ok = || (t.clone(), vec![0.0; 20], vec![0.0; 20]);
        let (a, b, _) = ok();
        assert_eq!(
            Recording::new(a, b, vec![0.0; 19]).unwrap_err(),
            TissueError::LengthMismatch {
                time: 20,
                displacement: 20,
                force: 19
            }
        );
        let (a, mut b, c) = ok();
        b[3] = f64::INFINITY;
        assert!(matches!(
            Recording::new(a, b, c).unwrap_err(),
            TissueError::NotANumber {
                line: 5,
                column: "slider_displacement_m",
                ..
            }
        ));
        let (mut a, b, c) = ok();
        a[10] = 9.0;
        assert!(matches!(
            Recording::new(a, b, c).unwrap_err(),
            TissueError::TimeNotIncreasing { line: 12, .. }
        ));
        let (a, b, c) = ok();
        let mut rec = Recording::new(a, b, c).unwrap();
        rec.force.pop();
        assert!(matches!(
            fit(&rec, &FitOptions::default()),
            Err(TissueError::LengthMismatch { .. })
        ));
    }

    // ---------------------------------------------------------------------------------------
    // internals
    // ---------------------------------------------------------------------------------------

    #[test]
    fn gram_sse_matches_closed_form_and_drops_dependent_regressors() {
        // y = 2 + 3 s + noise at s = 0, 1, 2, 3 with residuals (+1, −1, −1, +1)/2: SSE = 1
        let (s, r) = ([0.0, 1.0, 2.0, 3.0], [0.5, -0.5, -0.5, 0.5]);
        let (mut g, mut b, mut yy) = ([[0.0; 3]; 3], [0.0; 3], 0.0);
        for i in 0..4 {
            // the third regressor duplicates the second
            let x = [1.0, s[i], s[i]];
            let y = 2.0 + 3.0 * s[i] + r[i];
            for p in 0..3 {
                for q in 0..=p {
                    g[p][q] += x[p] * x[q];
                }
                b[p] += x[p] * y;
            }
            yy += y * y;
        }
        assert!((gram_sse(&g, &b, yy) - 1.0).abs() < 1e-12);
        let mut sums = ExpSums::default();
        for i in 0..4 {
            sums.add(s[i], 2.0 + 3.0 * s[i] + r[i]);
        }
        assert!((sums.sse() - 1.0).abs() < 1e-12);
        // a constant second regressor is dropped: the fit of a mean
        let mut sums = ExpSums::default();
        for y in [1.0, 2.0, 3.0] {
            sums.add(0.5, y);
        }
        assert!((sums.sse() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn noise_estimate_reads_white_noise_under_a_smooth_signal() {
        let mut rng = SplitMix(5);
        let f: Vec<f64> = (0..20000)
            .map(|j| 0.1 * (j as f64 * 1e-3).sin() + 0.004 * rng.gauss())
            .collect();
        let s = noise_estimate(&f);
        assert!((s / 0.004 - 1.0).abs() < 0.03, "{s}");
        let clean: Vec<f64> = (0..100).map(|j| 1e-3 * j as f64).collect();
        assert!(noise_estimate(&clean) < 1e-9 * 0.1 + 1e-15);
        assert_eq!(
            weighted_median(vec![(3.0, 1.0), (1.0, 1.0), (2.0, 5.0)]),
            2.0
        );
        assert_eq!(
            weighted_median(vec![(3.0, 1.0), (1.0, 10.0), (2.0, 5.0)]),
            1.0
        );
    }

    #[test]
    fn strokes_split_at_reversals_and_take_the_hold_before() {
        // hold, retract ×3, advance ×2, hold ×2, retract ×2, advance (cut off)
        let dir = [0, 1, 1, 1, -1, -1, 0, 0, 1, 1, -1];
        let s = strokes(&dir);
        let got: Vec<(bool, usize, usize, usize)> = s
            .iter()
            .map(|s| (s.retracting, s.start, s.motion_start, s.end))
            .collect();
        assert_eq!(got, [(true, 0, 1, 4), (false, 4, 4, 6), (true, 6, 8, 10)]);
        let steps = [0.0, 1e-3, 1e-3, 1e-13, -1e-13, -2e-3];
        assert_eq!(directions(&steps), [0, 1, 1, 0, 0, -1]);
    }

    // ---------------------------------------------------------------------------------------
    // fits
    // ---------------------------------------------------------------------------------------

    #[test]
    fn fit_recovers_paper_wall_from_noise_free_trace() {
        let (rec, out) = synth(&paper_cam(), &WallParams::PAPER, 3.0, 1000.0, 0.0, 0);
        let f = fit(&rec, &FitOptions::default()).unwrap();
        report("paper, noise-free", &f, &WallParams::PAPER);
        assert_within(&f.params, &WallParams::PAPER, EXACT, "paper, noise-free");
        // mu_s N within one retraction stick step k v Δt = 0.24 mN
        assert!((f.params.static_limit - 0.08).abs() < 2.4e-4);
        assert!(f.rmse_n < 1e-7, "{}", f.rmse_n);
        assert_eq!(f.convention, ForceConvention::WallForce);
        // 3 revolutions: 3 retractions and 3 advances (the trailing dwell is dropped); every
        // advance starts from a relaxed retraction slip
        assert_eq!(f.phases.len(), 6);
        assert_eq!(f.handover_phases, 3);
        // the switches are Algorithm 1's: stick from the onset to the switch, then slip
        for p in &f.phases {
            let run = &out[p.stick_start..p.end];
            let first_slip = run.iter().position(|s| s.slip == 1.0).unwrap() + p.stick_start;
            assert_eq!(p.slip_start, first_slip, "{p:?}");
            assert!(out[p.slip_start..p.end].iter().all(|s| s.slip == 1.0));
            // the onset: no chatter step left in the stick part
            assert!(p.stick_start < p.slip_start);
            if p.retracting && p.start > 0 {
                // chatter through the dwell and into the retraction; found to the sample
                let onset = (p.start..p.slip_start)
                    .rev()
                    .find(|&j| out[j].slip == 1.0)
                    .unwrap()
                    + 1;
                assert_eq!(p.stick_start, onset, "{p:?}");
                assert!(p.stick_start > p.motion_start + 300);
            } else {
                assert_eq!(p.stick_start, p.start + FitOptions::DEFAULT_GUARD_SAMPLES);
            }
        }
    }

    #[test]
    fn fit_recovers_other_wall_from_noise_free_trace() {
        let (rec, _) = synth(&paper_cam(), &OTHER, 3.0, 1000.0, 0.0, 0);
        let f = fit(&rec, &FitOptions::default()).unwrap();
        report("other, noise-free", &f, &OTHER);
        assert_within(&f.params, &OTHER, EXACT, "other, noise-free");
        assert!(f.rmse_n < 1e-7, "{}", f.rmse_n);
    }

    #[test]
    fn fit_recovers_paper_wall_from_noisy_trace() {
        for seed in [11, 12] {
            let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 3.0, 1000.0, 0.005, seed);
            let f = fit(&rec, &FitOptions::default()).unwrap();
            report("paper, 5 mN", &f, &WallParams::PAPER);
            assert_within(&f.params, &WallParams::PAPER, NOISY_1KHZ, "paper, 5 mN");
            // the re-simulation is as good as the noise
            assert!((f.rmse_n / 0.005 - 1.0).abs() < 0.05, "{}", f.rmse_n);
            assert!((f.noise_n / 0.005 - 1.0).abs() < 0.1, "{}", f.noise_n);
            let range = rec.force.iter().cloned().fold(f64::MIN, f64::max)
                - rec.force.iter().cloned().fold(f64::MAX, f64::min);
            assert!((f.force_range_n - range).abs() < 1e-15);
            assert!((f.nrmse_percent - 100.0 * f.rmse_n / range).abs() < 1e-12);
            // the standard errors are of the size of the errors
            let (ek, ec) = (f.params.stiffness - 130.0, f.params.damping - 6.0);
            assert!(
                ek.abs() < 4.0 * f.stiffness_se,
                "{ek} vs {}",
                f.stiffness_se
            );
            assert!(ec.abs() < 4.0 * f.damping_se, "{ec} vs {}", f.damping_se);
            assert!(f.stiffness_se < 0.01 * 130.0 && f.damping_se < 0.01 * 6.0);
            // both plateaus agree with the shared mu_k N
            for mu in [f.friction_limit_retract_n, f.friction_limit_advance_n] {
                assert!((mu / 0.14 - 1.0).abs() < 0.005, "{mu}");
            }
        }
    }

    #[test]
    fn fit_recovers_other_wall_from_noisy_trace() {
        let (rec, _) = synth(&paper_cam(), &OTHER, 3.0, 1000.0, 0.005, 21);
        let f = fit(&rec, &FitOptions::default()).unwrap();
        report("other, 5 mN", &f, &OTHER);
        assert_within(&f.params, &OTHER, NOISY_1KHZ, "other, 5 mN");
        assert!((f.rmse_n / 0.005 - 1.0).abs() < 0.05, "{}", f.rmse_n);
    }

    #[test]
    fn fit_reads_the_traction_convention() {
        let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 1.0, 500.0, 0.005, 3);
        let wall = fit(&rec, &FitOptions::default()).unwrap();
        let traction = Recording {
            force: rec.force.iter().map(|f| -f).collect(),
            ..rec.clone()
        };
        let auto = fit(&traction, &FitOptions::default()).unwrap();
        assert_eq!(auto.convention, ForceConvention::Traction);
        assert_eq!(auto.params, wall.params);
        assert_eq!(auto.rmse_n, wall.rmse_n);
        let told = FitOptions {
            convention: ForceConvention::Traction,
            ..FitOptions::default()
        };
        assert_eq!(fit(&traction, &told).unwrap().params, wall.params);
        // the model trace is in the recording's convention
        let m = model_force(
            &traction,
            &auto.params,
            ForceConvention::Auto,
            TargetSign::default(),
        )
        .unwrap();
        let w = model_force(
            &rec,
            &auto.params,
            ForceConvention::WallForce,
            TargetSign::default(),
        )
        .unwrap();
        assert!(m.iter().zip(&w).all(|(a, b)| *a == -*b));
        assert!(
            m.iter()
                .zip(&traction.force)
                .all(|(a, b)| (a - b).abs() < 0.03)
        );
    }

    #[test]
    fn fit_refuses_damping_without_a_handover() {
        // tau_ret = 5 s: the retraction slip (4.5 s) does not relax before the advance, so
        // no stick part starts from a known elastic force, and every stick part moves at one
        // velocity
        let slow = WallParams {
            tau_retract: 5.0,
            ..WallParams::PAPER
        };
        let (rec, _) = synth(&paper_cam(), &slow, 2.0, 500.0, 0.0, 0);
        match fit(&rec, &FitOptions::default()) {
            Err(TissueError::Unidentifiable { parameter, reason }) => {
                assert_eq!(parameter, "c_tissue");
                assert!(reason.contains("relaxed slip"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn fit_refuses_a_recording_without_strokes() {
        let t: Vec<f64> = (0..100).map(|j| j as f64 * 0.01).collect();
        let still = Recording::new(t, vec![0.001; 100], vec![0.05; 100]).unwrap();
        assert!(matches!(
            fit(&still, &FitOptions::default()),
            Err(TissueError::Unidentifiable {
                parameter: "the stick-slip switches",
                ..
            })
        ));
    }

    #[test]
    fn fit_options_reject_bad_input() {
        let ok = FitOptions::default();
        assert!(ok.validate().is_ok());
        let name = |o: FitOptions| match o.validate() {
            Err(TissueError::InvalidOption { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            name(FitOptions {
                guard_samples: 0,
                ..ok
            }),
            "guard_samples"
        );
        assert_eq!(
            name(FitOptions {
                min_part_samples: 2,
                ..ok
            }),
            "min_part_samples"
        );
        assert_eq!(name(FitOptions { max_iters: 0, ..ok }), "max_iters");
    }

    // ---------------------------------------------------------------------------------------
    // the shipped recording
    // ---------------------------------------------------------------------------------------

    #[test]
    fn shipped_recording_recovers_paper_wall() {
        let rec = Recording::from_csv(SHIPPED).unwrap();
        assert_eq!(rec.len(), 6001);
        let f = fit(&rec, &FitOptions::default()).unwrap();
        report("shipped", &f, &WallParams::PAPER);
        assert_within(&f.params, &WallParams::PAPER, NOISY_500HZ, "shipped");
        assert!(
            (f.rmse_n / SHIPPED_NOISE_N - 1.0).abs() < 0.05,
            "{}",
            f.rmse_n
        );
        assert!(f.nrmse_percent < 2.0, "{}", f.nrmse_percent);
    }

    #[test]
    fn shipped_recording_matches_its_generator() {
        let file = Recording::from_csv(SHIPPED).unwrap();
        let made = Recording::from_csv(&shipped_text()).unwrap();
        assert_eq!(file.len(), made.len());
        for j in 0..file.len() {
            assert!((file.time[j] - made.time[j]).abs() < 1e-12, "row {j}");
            let dx = (file.displacement[j] - made.displacement[j]).abs();
            assert!(dx <= 1.01e-9, "row {j}: {dx}");
            let df = (file.force[j] - made.force[j]).abs();
            assert!(df <= 1.01e-6, "row {j}: {df}");
        }
        assert!(SHIPPED.len() < 200_000);
    }

    /// Writes `tests/data/tissue-paper-10rpm.csv`: `cargo test -p camdesign --lib
    /// tissue::tests::write_shipped_recording -- --ignored`.
    #[test]
    #[ignore]
    fn write_shipped_recording() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/data/tissue-paper-10rpm.csv"
        );
        std::fs::write(path, shipped_text()).unwrap();
    }

    /// The survey behind the noisy tolerances: 20 seeds per setting (slow in debug:
    /// `cargo test --release -p camdesign --lib tissue::tests::fit_accuracy -- --ignored
    /// --nocapture`).
    #[test]
    #[ignore]
    fn fit_accuracy_survey_over_seeds() {
        let law = paper_cam();
        let settings = [
            (
                "paper, 1 kHz, 3 rev",
                WallParams::PAPER,
                1000.0,
                3.0,
                NOISY_1KHZ,
            ),
            ("other, 1 kHz, 3 rev", OTHER, 1000.0, 3.0, NOISY_1KHZ),
            (
                "paper, 500 Hz, 2 rev",
                WallParams::PAPER,
                500.0,
                2.0,
                NOISY_500HZ,
            ),
        ];
        for (name, wall, rate, revs, tol) in settings {
            let mut worst = [0.0_f64; 6];
            let mut rms = [0.0_f64; 6];
            let mut rmse = (f64::INFINITY, 0.0_f64);
            for seed in 1..=20 {
                let (rec, _) = synth(&law, &wall, revs, rate, 0.005, seed);
                let f = fit(&rec, &FitOptions::default()).unwrap();
                let e = errors(&f.params, &wall);
                for i in 0..6 {
                    worst[i] = worst[i].max(e[i].abs());
                    rms[i] += e[i] * e[i] / 20.0;
                }
                rmse = (rmse.0.min(f.rmse_n), rmse.1.max(f.rmse_n));
            }
            let rms = rms.map(f64::sqrt);
            eprintln!(
                "{name}: rms {rms:.4?}\n    worst {worst:.4?}\n    rmse {:.5}..{:.5} N",
                rmse.0, rmse.1
            );
            for i in 0..6 {
                assert!(worst[i] <= tol[i], "{name}: {} {}", NAMES[i], worst[i]);
            }
        }
    }
}
