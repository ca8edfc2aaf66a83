//! The fit of the wall parameters: options, result, the passes that run the segmentation and the two fits.

use super::*;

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
    let scales = Scales::of(rec);
    let unit = scales.normalise(rec);
    let force = model_force_unit(&unit, &scales.params_to_unit(params), convention, target)?;
    Ok(force.into_iter().map(|f| ldexp(f, scales.f)).collect())
}

/// [`model_force`] on a checked recording in the scaled units.
fn model_force_unit(
    rec: &Recording,
    params: &WallParams,
    convention: ForceConvention,
    target: TargetSign,
) -> Result<Vec<f64>, TissueError> {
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

/// Fits the wall parameters to `rec` (see the module docs). The fit runs on the recording
/// scaled by powers of two to a time step, displacement and force of order one, so it does
/// not depend on the recording's units: scaling the force by `a`, the displacement by `b`
/// and the time by `s` scales `k` by `a/b`, `c` by `a s/b`, the limits by `a` and the
/// relaxation times by `s` ([`TissueError::OutOfRange`] if a figure then leaves the range of
/// a double).
pub fn fit(rec: &Recording, opts: &FitOptions) -> Result<TissueFit, TissueError> {
    opts.validate()?;
    rec.validate()?;
    let scales = Scales::of(rec);
    let unit = fit_unit(&scales.normalise(rec), opts)?;
    scales.unscale(unit)
}

/// [`fit`] of a checked recording in the scaled units.
fn fit_unit(rec: &Recording, opts: &FitOptions) -> Result<TissueFit, TissueError> {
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
    let model = model_force_unit(rec, &params, convention, opts.target_sign)?;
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

pub(super) fn unidentifiable(parameter: &'static str, reason: impl Into<String>) -> TissueError {
    TissueError::Unidentifiable {
        parameter,
        reason: reason.into(),
    }
}

pub(super) fn optimizer(e: impl std::fmt::Display) -> TissueError {
    TissueError::Optimizer(e.to_string())
}

/// Segmentation and slip fit of one pass: the switches with `taus` per direction, or with a
/// grid per stroke when `None`.
pub(super) fn fit_pass(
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
