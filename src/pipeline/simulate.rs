//! `simulate`: the viscoelastic stick–slip thrust of the capsule at a cam speed.

use std::fmt::Write as _;

use capsule::IdealThrust;
use capsule::stickslip::{
    MAX_SLIDER_STEPS, StickSlip, StickSlipSettings, TargetSign, WallModel, simulate_capsule,
};

use crate::error::BadArgument;
use crate::json::SimulateReport;
use crate::output::Sink;
use crate::spec::{Design, Spec};

/// What `camforge simulate`'s flags set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulateOptions {
    /// Wall model (the command line's default: the paper's).
    pub model: WallModel,
    /// Cam speed, rpm (`None`: `[drive] speed_rpm`).
    pub rpm: Option<f64>,
    /// Time steps per revolution (sliders × steps at most [`MAX_SLIDER_STEPS`]).
    pub steps_per_rev: usize,
    /// Reading of Algorithm 1's `sign(v_wall(i))`.
    pub target_sign: TargetSign,
    /// Check a settled run at twice its steps and double the steps until two successive
    /// runs agree (the default; `steps_per_rev` is then a starting point). `false`: the
    /// literal fixed-step Algorithm 1, one run at exactly `steps_per_rev` and no step check
    /// (`--no-refine`).
    pub refine: bool,
}

impl Default for SimulateOptions {
    /// The command line's defaults: the paper's model at the spec's speed, 3600 steps per
    /// revolution as the start of the refinement, the slider velocity's sign.
    fn default() -> Self {
        SimulateOptions {
            model: WallModel::Paper,
            rpm: None,
            steps_per_rev: 3600,
            target_sign: TargetSign::SliderVelocity,
            refine: true,
        }
    }
}

/// The simulation of a spec: the report.
pub fn simulate(spec: &Spec, options: &SimulateOptions) -> anyhow::Result<SimulateReport> {
    Ok(simulate_run(spec, options)?.0)
}

/// [`simulate`] with the run itself (its last revolution, for [`write_trace`]).
pub fn simulate_run(
    spec: &Spec,
    options: &SimulateOptions,
) -> anyhow::Result<(SimulateReport, StickSlip)> {
    let d = &spec.design;
    let rpm = d.speed(options.rpm)?;
    run(
        spec,
        d,
        options.model,
        rpm,
        options.steps_per_rev,
        options.target_sign,
        options.refine,
    )
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Refuses a run beyond [`MAX_SLIDER_STEPS`] slider-steps per revolution, naming the argument.
pub fn check_work(sliders: usize, steps: usize) -> Result<(), BadArgument> {
    match work_excess(sliders, steps) {
        Some(why) => Err(BadArgument(format!("--steps-per-rev {steps}: {why}"))),
        None => Ok(()),
    }
}

/// Why a run of `sliders × steps` slider-steps per revolution is refused (beyond
/// [`MAX_SLIDER_STEPS`]), without the argument's name; `None` when it is not.
pub fn work_excess(sliders: usize, steps: usize) -> Option<String> {
    let work = sliders as u64 * steps as u64;
    (work > MAX_SLIDER_STEPS as u64).then(|| {
        format!(
            "{sliders} sliders × {steps} steps = {work} slider-steps per revolution, more than \
             the limit of {MAX_SLIDER_STEPS}; with {sliders} sliders use at most {} steps per \
             revolution",
            MAX_SLIDER_STEPS / sliders.max(1)
        )
    })
}

/// Runs a simulation of a design: the report and the run (with its last-revolution trace).
/// `refine` as [`SimulateOptions::refine`]: with it `steps` is where the step check and its
/// refinement start, without it the one run's steps. A bad input error (exit 2) when
/// `sliders × steps` exceeds [`MAX_SLIDER_STEPS`].
pub fn run(
    spec: &Spec,
    d: &Design,
    model: WallModel,
    rpm: f64,
    steps: usize,
    target: TargetSign,
    refine: bool,
) -> anyhow::Result<(SimulateReport, StickSlip)> {
    check_work(d.sliders, steps)?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let mut settings = StickSlipSettings::new(model, d.sliders, omega);
    settings.steps_per_rev = steps;
    settings.target_sign = target;
    // without refinement: Algorithm 1 at the steps asked, literally (no step check either,
    // which would refuse a step-sensitive result instead of reporting it)
    settings.step_check = refine;
    settings.refine = refine;
    let wall = d.wall_params();
    let run = simulate_capsule(&d.law, &wall, &settings)
        .map_err(|e| spec.error_at(crate::keys::wall_error_key(&e).as_str(), e.to_string()))?;
    let s = &run.summary;
    let ok = s.converged;
    let keep = |v: f64| if ok { finite(v) } else { None };
    let ideal = IdealThrust::new(&d.law, d.sliders, d.friction_limit, d.loss).mean;
    let report = SimulateReport {
        name: d.name.clone(),
        model,
        rpm,
        converged: ok,
        status: s.status,
        revolutions: s.revolutions,
        steps_per_rev: s.steps_per_rev,
        mean_thrust_n: keep(s.mean_thrust_n),
        mean_wall_traction_n: keep(s.mean_wall_traction_n),
        mean_slider_force_n: keep(s.mean_slider_force_n),
        mean_elastic_n: keep(s.mean_elastic_n),
        ripple_cv: keep(s.ripple_cv),
        ripple_half_p2p_n: keep(s.ripple_half_p2p_n),
        slip_fraction: keep(s.slip_fraction),
        ideal_mean_n: ideal,
        last_change_n: finite(s.last_change_n),
        step_change_n: s.step_change_n.and_then(finite),
        peak_force_n: finite(s.peak_force_n),
        runaway_bound_n: finite(s.runaway_bound_n),
    };
    Ok((report, run))
}

/// Streams the last revolution as CSV to `sink`: θ, t, each slider's wall and slider force
/// and slip, the sums; one row at a time (memory `O(sliders)`).
pub fn write_trace(run: &StickSlip, sink: &mut Sink) -> anyhow::Result<()> {
    let t = &run.trace;
    let n = run.summary.sliders;
    let mut line = String::from("theta_deg,time_s");
    for i in 0..n {
        write!(line, ",wall_force_{i}_n,slider_force_{i}_n,slip_{i}")?;
    }
    line += ",wall_sum_n,slider_sum_n,elastic_sum_n\n";
    sink.write_all(line.as_bytes())?;
    run.for_each_sample(|row| -> anyhow::Result<()> {
        let j = row.index;
        line.clear();
        write!(line, "{:.6},{:.9}", row.theta.to_degrees(), row.time)?;
        for s in row.sliders {
            write!(line, ",{:.9},{:.9},{}", s.wall, s.slider, s.slip)?;
        }
        writeln!(
            line,
            ",{:.9},{:.9},{:.9}",
            t.wall_sum()[j],
            t.slider_sum()[j],
            t.elastic_sum()[j]
        )?;
        sink.write_all(line.as_bytes())?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn work_per_revolution_is_bounded() {
        assert!(check_work(1000, 4000).is_ok());
        assert!(check_work(12, 333_333).is_ok());
        let e = check_work(1000, 4001).unwrap_err().to_string();
        assert!(
            e.starts_with("--steps-per-rev 4001: 1000 sliders × 4001 steps"),
            "{e}"
        );
        assert!(check_work(12, 333_334).is_err());
    }
}
