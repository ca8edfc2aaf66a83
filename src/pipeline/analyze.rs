//! `analyze`: the law's duty fractions, slope angles, radii and ideal thrust.

use std::path::Path;

use camdesign::{CamLaw, LiftCurve, Segment};
use capsule::{IdealThrust, SmoothedThrust};

use crate::json::ContactJson;
use crate::json::analysis::*;
use crate::spec::{Design, LawKind, Spec};

/// The analysis of a spec's law as given (refused when the tip cannot follow it).
pub fn analyze(spec: &Spec) -> Result<AnalysisReport, crate::spec::SpecError> {
    spec.require_starting_surface()?;
    Ok(report(&spec.design, &spec.path))
}

/// Samples per revolution for the smoothed thrust.
const SMOOTHED_SAMPLES: usize = 36_000;

fn mm(v: f64) -> f64 {
    v * 1e3
}

fn slope_at(law: &CamLaw, r: f64) -> SlopeAt {
    SlopeAt {
        radius_mm: mm(r),
        max_rise_angle_deg: law.max_rise_angle(r).to_degrees(),
        max_fall_angle_deg: law.max_fall_angle(r).to_degrees(),
    }
}

/// The exact peaks of a slider's motion at cam speed `omega` (rad/s): see
/// [`KinematicPeaks`]. The peak acceleration and jerk are camdesign's
/// ([`CamLaw::peak_acceleration`], [`CamLaw::peak_jerk`]); the sup of a stepping acceleration
/// is the largest of every segment's closed-form sup of `|h''|` (0 on a line, `R²/q³` at an
/// arc's end farther from its centre, [`camdesign::SmoothSpan::peak_d2h`] on a smooth clip).
pub fn kinematic_peaks(law: &CamLaw, omega: f64) -> KinematicPeaks {
    let r = law.pitch_radius();
    let sup = law
        .segments()
        .iter()
        .map(|g| match g {
            Segment::Line(_) => Some(0.0),
            Segment::Arc(a) => {
                let s = if (a.s0 - a.cs).abs() >= (a.s1 - a.cs).abs() {
                    a.s0
                } else {
                    a.s1
                };
                Some(a.d2h(s).abs())
            }
            Segment::Smooth(p) => p.peak_d2h().map(|(v, _)| v),
        })
        .try_fold(0.0f64, |m, v| v.map(|v| m.max(v)));
    KinematicPeaks {
        continuous: law.acceleration_is_continuous(),
        acceleration: law.peak_acceleration(omega).map(|p| p.value),
        jerk: law.peak_jerk(omega).map(|p| p.value),
        acceleration_sup: sup
            .filter(|_| law.corners().is_empty())
            .map(|v| omega * omega * r * r * v),
    }
}

/// The peaks of a slider's motion, exact (closed form per segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicPeaks {
    /// No sharp corner and no step of `d²h/ds²` at any joint.
    pub continuous: bool,
    /// Peak `|acceleration|`, m/s², where it is continuous.
    pub acceleration: Option<f64>,
    /// Peak `|jerk|`, m/s³, where the acceleration is continuous.
    pub jerk: Option<f64>,
    /// Largest `|acceleration|` whether or not it steps, m/s²; `None` with sharp corners.
    pub acceleration_sup: Option<f64>,
}

/// The contact stress of a design at its speed, or why there is none (no `[spring]`, a knife
/// edge, a drive or contact model that refuses the design).
fn contact_of(d: &Design) -> (Option<ContactJson>, Option<String>) {
    let Some(loads) = d.loads else {
        return (
            None,
            Some(
                "the contact stress needs a [spring] section: the spring loads the contact".into(),
            ),
        );
    };
    let drive = match camdesign::DriveModel::new(
        &d.law,
        d.sliders,
        loads,
        d.bearing_loss,
        d.inner_radius,
    ) {
        Ok(m) => m,
        Err(e) => return (None, Some(e.to_string())),
    };
    match super::contact::contact_report(d, &drive, d.speed_rpm, super::contact::CONTACT_SAMPLES) {
        Ok(Some(c)) => (Some(c), None),
        Ok(None) => (None, d.contact.as_ref().err().cloned()),
        Err(e) => (None, Some(e.to_string())),
    }
}

/// Builds the report of a validated design.
pub fn report(d: &Design, spec_path: &Path) -> AnalysisReport {
    let law = &d.law;
    let duty = law.duty();
    let radii = law.radii();
    let sradii = d.surface.radii();
    let (family, jumps, nominal_stroke_mm) = match &d.law_kind {
        LawKind::Oscar(p) => (LawFamily::Oscar, Some(p.jumps), Some(mm(p.stroke))),
        LawKind::Polyline { .. } => (LawFamily::Polyline, None, None),
    };
    let ideal = IdealThrust::new(law, d.sliders, d.friction_limit, d.loss);
    let scale = ideal.scale();
    let smoothed = (d.smoothing > 0.0).then(|| {
        let s = SmoothedThrust::new(
            law,
            d.sliders,
            d.friction_limit,
            d.loss,
            d.smoothing,
            SMOOTHED_SAMPLES,
        );
        SmoothedReport {
            lambda: s.lambda,
            mean_n: s.exact_mean,
            std_n: s.std,
            ripple_cv: (s.exact_mean != 0.0).then(|| s.std / s.exact_mean.abs()),
            peak_to_peak_n: s.peak_to_peak,
            samples: SMOOTHED_SAMPLES,
        }
    });
    let (contact, contact_note) = contact_of(d);
    AnalysisReport {
        contact,
        contact_note,
        name: d.name.clone(),
        spec: spec_path.display().to_string(),
        sliders: d.sliders,
        law: LawReport {
            family,
            jumps,
            stroke_mm: mm(law.stroke()),
            mean_lift_mm: mm(law.mean_lift()),
            pitch_radius_mm: mm(d.pitch_radius),
            segments: law.segments().len(),
            sharp_corners: law.corners().len(),
            nominal_stroke_mm,
            sharp_crest_corners: radii.sharp_convex,
        },
        duty: DutyReport {
            retract: duty.retract,
            advance: duty.advance,
            dwell: duty.dwell,
            asymmetry: duty.asymmetry(),
        },
        geometry: GeometryReport {
            max_rise_angle_deg: law.max_rise_angle(d.inner_radius).to_degrees(),
            max_fall_angle_deg: law.max_fall_angle(d.inner_radius).to_degrees(),
            min_concave_radius_mm: radii.min_concave.map(mm),
            min_convex_radius_mm: radii.min_convex.map(mm),
            slope_angles: [
                slope_at(law, d.inner_radius),
                slope_at(law, d.pitch_radius),
                slope_at(law, d.outer_radius),
            ],
        },
        surface: SurfaceReport {
            tip_radius_mm: mm(d.tip_radius),
            min_concave_radius_mm: sradii.min_concave.map(mm),
            min_convex_radius_mm: sradii.min_convex.map(mm),
        },
        wall: WallReport {
            friction_limit_n: d.friction_limit,
            static_limit_n: d.static_limit,
            loss_n: d.loss,
        },
        ideal: IdealReport {
            mean_n: ideal.mean,
            mean_normalized: (scale > 0.0).then(|| ideal.mean / scale),
            std_n: ideal.std,
            ripple_cv: ideal.ripple_cv(),
            peak_to_peak_n: ideal.peak_to_peak(),
            min_n: ideal.min,
            max_n: ideal.max,
            peaks_per_rev: ideal.peaks_per_rev,
            retracting_min: ideal.retracting_range.0,
            retracting_max: ideal.retracting_range.1,
            advancing_min: ideal.advancing_range.0,
            advancing_max: ideal.advancing_range.1,
            smoothed,
        },
        kinematics: {
            let omega = d.speed_rpm * std::f64::consts::TAU / 60.0;
            let k = kinematic_peaks(law, omega);
            let mass = d.mass;
            // the exact amplitude (the optimiser's `rocking_amplitude` is its value); a pitch
            // law always has one, so an error leaves the figure null
            let rocking = camdesign::rocking_moment_amplitude(law, d.sliders, mass, omega).ok();
            let value = rocking.map(|r| r.value).filter(|v| v.is_finite());
            KinematicsReport {
                speed_rpm: d.speed_rpm,
                acceleration_continuous: k.continuous,
                max_acceleration_m_s2: k.acceleration,
                max_jerk_m_s3: k.jerk,
                acceleration_sup_m_s2: k.acceleration_sup,
                rocking_moment_nm: value,
                rocking_moment_at_deg: rocking.map_or(0.0, |r| r.at_theta.to_degrees()),
                rocking_moment_gap_nm: rocking.map_or(0.0, |r| r.gap),
                rocking_samples: rocking.map_or(0, |r| r.evaluations),
            }
        },
    }
}
