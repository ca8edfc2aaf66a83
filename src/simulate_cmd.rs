//! `camforge simulate`: the viscoelastic stick–slip thrust of the capsule at a cam speed.

use std::fmt::Write as _;
use std::path::PathBuf;

use camdesign::IdealThrust;
use camdesign::stickslip::{
    MAX_SLIDER_STEPS, StickSlip, StickSlipSettings, TargetSign, WallModel, simulate_capsule,
};
use serde::Serialize;

use crate::spec::{self, Design, SpecError};
use crate::sweep_cmd::{BadArgument, Sink};

/// Options of `camforge simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Wall model: `paper` (Algorithm 1, literally) or `kv-coulomb` (well posed).
    #[arg(long, default_value = "paper")]
    pub model: String,
    /// Cam speed, rpm (default: `[drive] speed_rpm`).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Time steps per revolution (sliders × steps at most 4 000 000).
    #[arg(long, default_value_t = 3600, value_parser = clap::value_parser!(u32).range(12..=1_000_000))]
    pub steps_per_rev: u32,
    /// Reading of Algorithm 1's `sign(v_wall(i))`: `slider-velocity` (default),
    /// `previous-wall-velocity` or `relative-velocity`.
    #[arg(long, default_value = "slider-velocity")]
    pub target_sign: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the last revolution (θ, t, per-slider forces, sums) as CSV (streamed).
    #[arg(long)]
    pub trace: Option<PathBuf>,
}

/// The `simulate --json` report: numbers are null when the run did not settle.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SimulateReport {
    /// Design name.
    pub name: String,
    /// Wall model.
    pub model: String,
    /// Cam speed, rpm.
    pub rpm: f64,
    /// A periodic steady state was reached.
    pub converged: bool,
    /// How the run ended (`converged`, `max-revolutions`, `non-finite`, `runaway`, `step-sensitive`).
    pub status: String,
    /// Revolutions run.
    pub revolutions: usize,
    /// Steps per revolution.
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
    /// Largest wall or elastic force of one slider over the last revolution, N.
    pub peak_force_n: Option<f64>,
    /// The runaway bound: a `peak_force_n` above it is a runaway, N.
    pub runaway_bound_n: Option<f64>,
}

fn parse_model(s: &str) -> Result<WallModel, BadArgument> {
    s.parse()
        .map_err(|_| BadArgument(format!("--model {s:?}: expected `paper` or `kv-coulomb`")))
}

fn parse_target(s: &str) -> Result<TargetSign, BadArgument> {
    match s {
        "slider-velocity" => Ok(TargetSign::SliderVelocity),
        "previous-wall-velocity" => Ok(TargetSign::PreviousWallVelocity),
        "relative-velocity" => Ok(TargetSign::RelativeVelocity),
        _ => Err(BadArgument(format!(
            "--target-sign {s:?}: expected `slider-velocity`, `previous-wall-velocity` or `relative-velocity`"
        ))),
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Refuses a run beyond [`MAX_SLIDER_STEPS`] slider-steps per revolution, naming the argument.
fn check_work(sliders: usize, steps: usize) -> Result<(), BadArgument> {
    let work = sliders as u64 * steps as u64;
    if work > MAX_SLIDER_STEPS as u64 {
        return Err(BadArgument(format!(
            "--steps-per-rev {steps}: {sliders} sliders × {steps} steps = {work} slider-steps per \
             revolution, more than the limit of {MAX_SLIDER_STEPS}; with {sliders} sliders use at \
             most {} steps per revolution",
            MAX_SLIDER_STEPS / sliders.max(1)
        )));
    }
    Ok(())
}

/// Runs a simulation of a design: the report and the run (with its last-revolution trace).
/// A bad input error (exit 2) when `sliders × steps` exceeds [`MAX_SLIDER_STEPS`].
pub fn simulate(
    d: &Design,
    spec_path: &std::path::Path,
    model: WallModel,
    rpm: f64,
    steps: usize,
    target: TargetSign,
) -> anyhow::Result<(SimulateReport, StickSlip)> {
    check_work(d.sliders, steps)?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let mut settings = StickSlipSettings::new(model, d.sliders, omega);
    settings.steps_per_rev = steps;
    settings.target_sign = target;
    let wall = d.wall_params();
    let run = simulate_capsule(&d.law, &wall, &settings)
        .map_err(|e| SpecError::at_key(spec_path, "wall", e.to_string()))?;
    let s = &run.summary;
    let ok = s.converged;
    let keep = |v: f64| if ok { finite(v) } else { None };
    let ideal = IdealThrust::new(&d.law, d.sliders, d.friction_limit, d.loss).mean;
    let report = SimulateReport {
        name: d.name.clone(),
        model: model.as_str().to_string(),
        rpm,
        converged: ok,
        status: s.status.as_str().to_string(),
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

/// Why a run did not settle, in words.
fn why_not_converged(r: &SimulateReport) -> String {
    let n = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4} N"));
    let revs = |k: usize| if k == 1 { "revolution" } else { "revolutions" };
    let mut o = format!(
        "NOT CONVERGED ({}) after {} {}: no mean is reported. ",
        r.status,
        r.revolutions,
        revs(r.revolutions)
    );
    o += &match r.status.as_str() {
        "runaway" => format!(
            "A slider's wall force reached {}, beyond the {} that friction and one step's \
             jump can account for.",
            n(r.peak_force_n),
            n(r.runaway_bound_n)
        ),
        "max-revolutions" => format!(
            "The cycle mean still changed by {} in the last revolution.",
            r.last_change_n
                .map_or("—".to_string(), |v| format!("{v:.2e} N"))
        ),
        "non-finite" => "A force became NaN or infinite.".to_string(),
        "step-sensitive" => "The check run at twice the steps per revolution gave another mean \
             or did not settle: the result is an artefact of the step."
            .to_string(),
        _ => String::new(),
    };
    if r.model == "paper" {
        o += " The paper's Algorithm 1 drags the wall with its stick steps at higher speeds and \
               when mu_k N is small beside mu_s N; try --model kv-coulomb.";
    }
    o + "\n"
}

fn render(r: &SimulateReport) -> String {
    let n = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.4} N"));
    let mut o = format!(
        "camforge simulate: {} — model {}, {} rpm, {} steps per revolution\n\n",
        r.name, r.model, r.rpm, r.steps_per_rev
    );
    if r.converged {
        o += &format!("steady state after {} revolutions\n", r.revolutions);
    } else {
        o += &why_not_converged(r);
    }
    o += &format!("capsule thrust Σ F_wall      {}\n", n(r.mean_thrust_n));
    o += &format!(
        "wall traction                {}\n",
        n(r.mean_wall_traction_n)
    );
    o += &format!(
        "Σ F_slider                   {}\n",
        n(r.mean_slider_force_n)
    );
    o += &format!("Σ k x_wall                   {}\n", n(r.mean_elastic_n));
    o += &format!(
        "ripple                       cv {}, half peak-to-peak {}\n",
        r.ripple_cv.map_or("—".into(), |v| format!("{v:.4}")),
        n(r.ripple_half_p2p_n)
    );
    o += &format!(
        "slip fraction                {}\n",
        r.slip_fraction.map_or("—".into(), |v| format!("{v:.4}"))
    );
    o += &format!("ideal (friction-limited)     {:.4} N\n", r.ideal_mean_n);
    o
}

/// Runs the subcommand.
pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    let model = parse_model(&a.model)?;
    let target = parse_target(&a.target_sign)?;
    let d = spec::load(&a.spec)?;
    let rpm = d.speed(a.rpm)?;
    let spinner = crate::progress::Spinner::start("simulating");
    let (report, run) = simulate(&d, &a.spec, model, rpm, a.steps_per_rev as usize, target)?;
    drop(spinner);
    if let Some(p) = &a.trace {
        let mut sink = Sink::open(Some(p))?;
        write_trace(&run, &mut sink)?;
        sink.finish()?;
    }
    if a.json {
        crate::output::print(&(serde_json::to_string_pretty(&report)? + "\n"))?;
    } else {
        crate::output::print(&render(&report))?;
    }
    Ok(())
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

    #[test]
    fn non_convergence_is_explained() {
        let r = SimulateReport {
            model: "paper".into(),
            status: "runaway".into(),
            revolutions: 1,
            peak_force_n: Some(0.8578),
            runaway_bound_n: Some(0.8076),
            ..SimulateReport::default()
        };
        let text = why_not_converged(&r);
        assert!(
            text.starts_with("NOT CONVERGED (runaway) after 1 revolution: "),
            "{text}"
        );
        assert!(
            text.contains("reached 0.8578 N, beyond the 0.8076 N"),
            "{text}"
        );
        assert!(text.contains("try --model kv-coulomb"));
        let r = SimulateReport {
            model: "kv-coulomb".into(),
            status: "max-revolutions".into(),
            revolutions: 200,
            last_change_n: Some(2e-5),
            ..SimulateReport::default()
        };
        let text = why_not_converged(&r);
        assert!(text.contains("after 200 revolutions"), "{text}");
        assert!(text.contains("still changed by 2.00e-5 N"), "{text}");
        assert!(!text.contains("kv-coulomb;"));
    }
}
