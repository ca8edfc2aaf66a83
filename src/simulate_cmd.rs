//! `camforge simulate`: the viscoelastic stick–slip thrust of the capsule at a cam speed.

use std::path::PathBuf;

use camdesign::IdealThrust;
use camdesign::stickslip::{StickSlip, StickSlipSettings, TargetSign, WallModel, simulate_capsule};
use serde::Serialize;

use crate::output;
use crate::spec::{self, Design, SpecError};
use crate::sweep_cmd::BadArgument;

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
    /// Time steps per revolution.
    #[arg(long, default_value_t = 3600, value_parser = clap::value_parser!(u32).range(12..=1_000_000))]
    pub steps_per_rev: u32,
    /// Reading of Algorithm 1's `sign(v_wall(i))`: `slider-velocity` (default),
    /// `previous-wall-velocity` or `relative-velocity`.
    #[arg(long, default_value = "slider-velocity")]
    pub target_sign: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the last revolution (θ, t, per-slider forces, sums) as CSV.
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
    /// Change of the mean over the last revolution, N.
    pub last_change_n: Option<f64>,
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

/// Runs a simulation of a design: the report and the run (with its last-revolution trace).
pub fn simulate(
    d: &Design,
    spec_path: &std::path::Path,
    model: WallModel,
    rpm: f64,
    steps: usize,
    target: TargetSign,
) -> anyhow::Result<(SimulateReport, StickSlip)> {
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let mut settings = StickSlipSettings::new(model, d.sliders, omega);
    settings.steps_per_rev = steps;
    settings.target_sign = target;
    let wall = d.wall_params();
    let run = simulate_capsule(&d.law, &wall, &settings).map_err(|e| SpecError {
        file: spec_path.to_path_buf(),
        at: None,
        key: Some("wall".into()),
        message: e.to_string(),
    })?;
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
    };
    Ok((report, run))
}

/// The last revolution as CSV: θ, t, each slider's wall and slider force and slip, the sums.
pub fn trace_csv(run: &StickSlip) -> String {
    let t = &run.trace;
    let n = t.sliders();
    let mut out = String::from("theta_deg,time_s");
    for i in 0..n {
        out += &format!(",wall_force_{i}_n,slider_force_{i}_n,slip_{i}");
    }
    out += ",wall_sum_n,slider_sum_n,elastic_sum_n\n";
    for j in 0..t.len() {
        out += &format!("{:.6},{:.9}", t.theta()[j].to_degrees(), t.time()[j]);
        for i in 0..n {
            out += &format!(
                ",{:.9},{:.9},{}",
                t.wall_force(i)[j],
                t.slider_force(i)[j],
                t.slip(i)[j]
            );
        }
        out += &format!(
            ",{:.9},{:.9},{:.9}\n",
            t.wall_sum()[j],
            t.slider_sum()[j],
            t.elastic_sum()[j]
        );
    }
    out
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
        o += &format!(
            "NOT CONVERGED ({}) after {} revolutions: no mean is reported. The paper's Algorithm 1 drifts at higher speeds; try --model kv-coulomb.\n",
            r.status, r.revolutions
        );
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
        output::write_atomic(p, trace_csv(&run).as_bytes())?;
    }
    if a.json {
        crate::output::print(&(serde_json::to_string_pretty(&report)? + "\n"))?;
    } else {
        crate::output::print(&render(&report))?;
    }
    Ok(())
}
