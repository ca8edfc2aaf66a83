//! `torque`: forces, follower separation, motor torque with the springs' assist, the motor's
//! operating point and the rocking moment.

use camdesign::{DriveModel, rocking_moment_amplitude, slider_phase};

use crate::json::torque::*;
use crate::keys::{self, SpecKey};
use crate::spec::{Design, Spec};

/// What `camforge torque`'s flags set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueOptions {
    /// Cam speed, rpm (`None`: `[drive] speed_rpm`).
    pub rpm: Option<f64>,
    /// Samples per revolution of the torque trace (the command line takes 12 to 1 000 000).
    pub samples: usize,
}

impl Default for TorqueOptions {
    /// The command line's defaults: the spec's speed, 3600 samples.
    fn default() -> Self {
        TorqueOptions {
            rpm: None,
            samples: 3600,
        }
    }
}

/// The torque analysis of a spec (needs `[spring]`).
pub fn torque(spec: &Spec, options: &TorqueOptions) -> anyhow::Result<TorqueReport> {
    Ok(analyse(spec, &spec.design, options, false)?.0)
}

/// [`torque`] with the trace as CSV: θ, motor torque, each slider's contact force and torque.
pub fn torque_with_trace(
    spec: &Spec,
    options: &TorqueOptions,
) -> anyhow::Result<(TorqueReport, String)> {
    let (report, trace) = analyse(spec, &spec.design, options, true)?;
    Ok((report, trace.unwrap_or_default()))
}

fn rpm_of(omega: f64) -> f64 {
    omega * 60.0 / std::f64::consts::TAU
}

/// A drive-model error as a spec error at the key of the input it names ([`keys::INPUT_KEYS`]),
/// or an internal error when the table does not know the input.
pub fn drive_error(spec: &Spec, e: &camdesign::LawError) -> anyhow::Error {
    match keys::drive_error_key(e) {
        Some(key) => spec.error_at(key.as_str(), e.to_string()).into(),
        None => anyhow::anyhow!(
            "internal error: the drive model of {} refused an input camforge has no spec key for: {e}",
            spec.path.display()
        ),
    }
}

/// Runs the analysis of `d` (the spec's design, or the optimum that replaced its law) and
/// builds the report, and the trace CSV text when asked; errors are located in `spec`.
pub fn analyse(
    spec: &Spec,
    d: &Design,
    options: &TorqueOptions,
    want_trace: bool,
) -> anyhow::Result<(TorqueReport, Option<String>)> {
    let samples = options.samples;
    let loads = d.loads.ok_or_else(|| {
        spec.error_at(
            SpecKey::Spring.as_str(),
            "the torque analysis needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file",
        )
    })?;
    let rpm = d.speed(options.rpm)?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let model = DriveModel::new(&d.law, d.sliders, loads, d.bearing_loss, d.inner_radius)
        .map_err(|e| drive_error(spec, &e))?;
    let exact = model.torque_report(omega, samples);
    let t = &exact.series;
    let x = &exact.extremes;
    let sep = model.separation(omega);
    let motor = d.motor.map(|m| {
        let peak = m.operating_point(|w| model.peak_drive(w).value);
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
            gearhead_limit_nm: (m.max_output_torque < f64::MAX).then_some(m.max_output_torque),
            brake_nm: (-x.min.value).max(0.0),
        }
    });
    // exact, independent of `samples` (which sets only the plotted and traced series)
    let rocking = rocking_moment_amplitude(&d.law, d.sliders, loads.mass, omega)
        .map_err(|e| drive_error(spec, &e))?;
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
    // a contact model that refuses the law (a crest no rounder than the tip) leaves the torque
    // report whole: its reason goes to `contact_note`
    let (contact, contact_note) =
        match super::contact::contact_report(d, &model, rpm, t.theta.len()) {
            Ok(Some(c)) => (Some(c), None),
            Ok(None) => (None, d.contact.as_ref().err().cloned()),
            Err(e) => (None, Some(e.to_string())),
        };
    let report = TorqueReport {
        name: d.name.clone(),
        rpm,
        samples: t.theta.len(),
        torque: TorqueSummary {
            mean_nm: t.mean,
            min_nm: x.min.value,
            min_at_deg: x.min.at_theta.to_degrees(),
            max_nm: x.max.value,
            max_at_deg: x.max.at_theta.to_degrees(),
            rms_nm: t.rms,
            peak_without_assist_nm: x.peak_without_assist.value,
            peak_without_assist_at_deg: x.peak_without_assist.at_theta.to_degrees(),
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
            amplitude_nm: rocking.value.is_finite().then_some(rocking.value),
            at_deg: rocking.at_theta.to_degrees(),
            gap_nm: rocking.gap,
        },
        sharp_corners: d.law.corners().len(),
        contact,
        contact_note,
    };
    Ok((report, trace))
}
