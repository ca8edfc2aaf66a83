//! `camforge torque`: forces, follower separation, motor torque with the springs' assist, the
//! motor's operating point and the rocking moment.

use std::path::{Path, PathBuf};

use camdesign::{DriveModel, rocking_moment_amplitude, slider_phase};
use serde::Serialize;

use crate::output;
use crate::spec::{self, Design, SpecError};

/// Options of `camforge torque`.
#[derive(Debug, clap::Args)]
pub struct TorqueArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Cam speed, rpm (default: `[drive] speed_rpm`).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Samples per revolution of the torque trace.
    #[arg(long, default_value_t = 3600, value_parser = clap::value_parser!(u32).range(12..=1_000_000))]
    pub samples: u32,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the trace (θ, motor torque, each slider's contact force and torque) as CSV.
    #[arg(long)]
    pub trace: Option<PathBuf>,
}

/// Torque summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TorqueSummary {
    /// Exact mean motor torque (work per revolution / 2π), N·m.
    pub mean_nm: f64,
    /// Smallest sampled torque, N·m.
    pub min_nm: f64,
    /// Largest sampled torque (peak drive with the assist), N·m.
    pub max_nm: f64,
    /// Root mean square, N·m.
    pub rms_nm: f64,
    /// Peak drive torque if the falling sliders gave nothing back, N·m.
    pub peak_without_assist_nm: f64,
    /// Energy returned by the falling sliders per revolution, J.
    pub assist_energy_j: f64,
    /// Motor work per revolution, J.
    pub work_per_rev_j: f64,
}

/// Separation summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SeparationReport {
    /// Smallest contact force balance at the speed, N (negative: the slider leaves the cam).
    pub min_margin_n: f64,
    /// Where, degrees.
    pub at_deg: f64,
    /// Highest cam speed with contact everywhere, rpm; null = no limit.
    pub max_safe_rpm: Option<f64>,
    /// Why.
    pub reason: String,
}

/// Motor summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct MotorReport {
    /// Cam speed where the motor covers the peak demand (conservative), rpm; null = stalls.
    pub operating_rpm: Option<f64>,
    /// True when the motor cannot cover the peak demand even at standstill.
    pub stalls: bool,
    /// Peak demand at that speed, N·m.
    pub peak_demand_nm: f64,
    /// Available output torque there, N·m.
    pub available_nm: f64,
    /// Demand minus available at standstill when it stalls, N·m.
    pub deficit_nm: f64,
    /// Cam speed where the motor covers the mean demand (inertia smoothing the ripple), rpm.
    pub operating_rpm_mean: Option<f64>,
    /// True when even the mean demand stalls it.
    pub stalls_mean: bool,
    /// Available output torque at the spec's speed, N·m.
    pub available_at_speed_nm: f64,
}

/// Rocking summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RockingReport {
    /// Largest transverse moment of the sliders' inertial forces, N·m.
    pub amplitude_nm: f64,
}

/// The `torque --json` report.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TorqueReport {
    /// Design name.
    pub name: String,
    /// Cam speed, rpm.
    pub rpm: f64,
    /// Samples per revolution.
    pub samples: usize,
    /// Torque summary.
    pub torque: TorqueSummary,
    /// Sample angles, degrees.
    pub theta_deg: Vec<f64>,
    /// Motor torque at the samples, N·m.
    pub torque_nm: Vec<f64>,
    /// Follower separation.
    pub separation: SeparationReport,
    /// Motor operating point; null without `[motor]`.
    pub motor: Option<MotorReport>,
    /// Rocking moment.
    pub rocking: RockingReport,
    /// Sharp corners of the law, whose impulses the torque leaves out.
    pub sharp_corners: usize,
}

fn rpm_of(omega: f64) -> f64 {
    omega * 60.0 / std::f64::consts::TAU
}

/// The spec key a drive-model error comes from.
pub fn drive_error_key(e: &camdesign::LawError) -> &'static str {
    match e {
        camdesign::LawError::InvalidInput { name, .. } => match *name {
            "mass" => "follower.mass_g",
            "spring rate" => "spring.rate_n_per_mm",
            "preload" => "spring.preload_n",
            "wall friction" => "wall.friction_limit_n",
            "guide friction" => "follower.guide_friction_n",
            "bearing loss" => "motor.bearing_loss_mnm",
            _ => "follower.contact_friction",
        },
        _ => "law",
    }
}

fn bad(path: &Path, key: &str, message: String) -> SpecError {
    SpecError::at_key(path, key, message)
}

/// Runs the analysis and builds the report (and the trace CSV text when asked).
pub fn analyse(
    d: &Design,
    path: &Path,
    rpm: Option<f64>,
    samples: usize,
    want_trace: bool,
) -> anyhow::Result<(TorqueReport, Option<String>)> {
    let loads = d.loads.ok_or_else(|| {
        bad(
            path,
            "spring",
            "the torque analysis needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file".into(),
        )
    })?;
    let rpm = d.speed(rpm)?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let model = DriveModel::new(&d.law, d.sliders, loads, d.bearing_loss, d.inner_radius)
        .map_err(|e| bad(path, drive_error_key(&e), e.to_string()))?;
    let t = model.motor_torque(omega, samples);
    let sep = model.separation(omega);
    let motor = d.motor.map(|m| {
        let peak = m.operating_point(|w| model.motor_torque(w, samples).max);
        let mean = m.operating_point(|w| model.motor_torque(w, 12).mean);
        MotorReport {
            operating_rpm: peak.speed.map(rpm_of),
            stalls: peak.stalls,
            peak_demand_nm: peak.demand,
            available_nm: peak.available,
            deficit_nm: peak.deficit,
            operating_rpm_mean: mean.speed.map(rpm_of),
            stalls_mean: mean.stalls,
            available_at_speed_nm: m.available(omega),
        }
    });
    let rocking = rocking_moment_amplitude(&d.law, d.sliders, loads.mass, omega, samples);
    let trace = want_trace.then(|| {
        let mut s = String::from("theta_deg,motor_torque_nm");
        for i in 0..d.sliders {
            s += &format!(",contact_force_{i}_n,torque_{i}_nm");
        }
        s.push('\n');
        for (th, tq) in t.theta.iter().zip(&t.torque) {
            s += &format!("{:.6},{:.9}", th.to_degrees(), tq);
            for i in 0..d.sliders {
                let st = model.slider_state(th - slider_phase(i, d.sliders), omega);
                s += &format!(",{:.9},{:.9}", st.contact, st.torque);
            }
            s.push('\n');
        }
        s
    });
    let report = TorqueReport {
        name: d.name.clone(),
        rpm,
        samples: t.theta.len(),
        torque: TorqueSummary {
            mean_nm: t.mean,
            min_nm: t.min,
            max_nm: t.max,
            rms_nm: t.rms,
            peak_without_assist_nm: t.peak_without_assist,
            assist_energy_j: t.assist_energy,
            work_per_rev_j: t.work_per_rev,
        },
        theta_deg: t.theta.iter().map(|v| v.to_degrees()).collect(),
        torque_nm: t.torque.clone(),
        separation: SeparationReport {
            min_margin_n: sep.min_margin,
            at_deg: sep.at_theta.to_degrees(),
            max_safe_rpm: sep.max_safe_omega.map(rpm_of),
            reason: sep.reason,
        },
        motor,
        rocking: RockingReport {
            amplitude_nm: rocking,
        },
        sharp_corners: d.law.corners().len(),
    };
    Ok((report, trace))
}

fn render(r: &TorqueReport) -> String {
    let mn = |v: f64| format!("{:.2} mN·m", v * 1e3);
    let t = &r.torque;
    let mut o = format!(
        "camforge torque: {} at {} rpm ({} samples)\n\n",
        r.name, r.rpm, r.samples
    );
    o += &format!(
        "motor torque at the cam    mean {} (exact: work per revolution / 2π)\n",
        mn(t.mean_nm)
    );
    o += &format!(
        "                           min {}, max {}, rms {}\n",
        mn(t.min_nm),
        mn(t.max_nm),
        mn(t.rms_nm)
    );
    o += &format!(
        "peak drive torque          {} with the springs' assist, {} without it\n",
        mn(t.max_nm),
        mn(t.peak_without_assist_nm)
    );
    o += &format!(
        "assist energy              {:.4} J per revolution returned by the falling sliders (motor work {:.4} J)\n",
        t.assist_energy_j, t.work_per_rev_j
    );
    if r.sharp_corners > 0 {
        o += &format!(
            "note                       {} sharp corners: their impulses are outside the rigid model and not in the torque\n",
            r.sharp_corners
        );
    }
    let s = &r.separation;
    o += &format!(
        "\nfollower contact           smallest margin {:.4} N at θ = {:.3}°\n",
        s.min_margin_n, s.at_deg
    );
    o += &format!(
        "                           highest safe speed {} ({})\n",
        s.max_safe_rpm
            .map_or("unlimited".to_string(), |v| format!("{v:.1} rpm")),
        s.reason
    );
    if let Some(m) = &r.motor {
        o += "\nmotor\n";
        match m.operating_rpm {
            Some(v) => {
                o += &format!(
                    "  covers the peak demand up to {v:.2} rpm (demand {}, available {})\n",
                    mn(m.peak_demand_nm),
                    mn(m.available_nm)
                )
            }
            None => {
                o += &format!(
                    "  STALLS on the peak demand: short by {} at standstill\n",
                    mn(m.deficit_nm)
                )
            }
        }
        match m.operating_rpm_mean {
            Some(v) => {
                o += &format!(
                    "  covers the mean demand up to {v:.2} rpm (with inertia smoothing the ripple)\n"
                )
            }
            None => o += "  stalls even on the mean demand\n",
        }
        o += &format!(
            "  available at {} rpm: {}\n",
            r.rpm,
            mn(m.available_at_speed_nm)
        );
    }
    o += &format!(
        "\nrocking moment amplitude   {:.4} mN·m (inertial forces of the sliders)\n",
        r.rocking.amplitude_nm * 1e3
    );
    o
}

/// Runs the subcommand.
pub fn run(a: &TorqueArgs) -> anyhow::Result<()> {
    let d = spec::load(&a.spec)?;
    let (report, trace) = analyse(&d, &a.spec, a.rpm, a.samples as usize, a.trace.is_some())?;
    if let (Some(path), Some(text)) = (&a.trace, &trace) {
        output::write_atomic(path, text.as_bytes())?;
    }
    if a.json {
        crate::output::print(&(serde_json::to_string_pretty(&report)? + "\n"))?;
    } else {
        crate::output::print(&render(&report))?;
    }
    Ok(())
}
