//! `analyze`: the law's duty fractions, slope angles, radii and ideal thrust.

use std::path::Path;

use camdesign::{CamLaw, IdealThrust, LiftCurve, Segment, SmoothedThrust};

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
/// [`KinematicPeaks`].
pub fn kinematic_peaks(law: &CamLaw, omega: f64) -> KinematicPeaks {
    let r = law.pitch_radius();
    let sharp = !law.corners().is_empty();
    // sup |h''| and |h'''| (1/m, 1/m²) of each segment, closed form: 0 on a line; on an arc
    // `|h''| = R²/q³` and `|h'''| = 3R²|u|/q⁵` grow with the distance `|u|` from its centre, so
    // both peak at its farther end; a smooth piece's `c_a |Δh|/Δs²` and `c_j |Δh|/Δs³` (every
    // clip of a pitch law is part of a piece the law holds whole, so the largest over the
    // segments is the law's)
    let peaks: Vec<(f64, f64)> = law
        .segments()
        .iter()
        .map(|g| match g {
            Segment::Line(_) => (0.0, 0.0),
            Segment::Arc(a) => {
                let s = if (a.s0 - a.cs).abs() >= (a.s1 - a.cs).abs() {
                    a.s0
                } else {
                    a.s1
                };
                (a.d2h(s).abs(), a.d3h(s).abs())
            }
            Segment::Smooth(p) => (p.piece.peak_d2h(), p.piece.peak_d3h()),
        })
        .collect();
    let acc = peaks.iter().map(|p| p.0).fold(0.0, f64::max);
    let jerk = peaks.iter().map(|p| p.1).fold(0.0, f64::max);
    let segs = law.segments();
    let n = segs.len();
    let continuous = !sharp
        && (0..n).all(|j| {
            let (prev, cur) = (&segs[(j + n - 1) % n], &segs[j]);
            (cur.d2h(cur.start()) - prev.d2h(prev.end())).abs() <= 1e-9 * acc + 1e-300
        });
    let (a2, a3) = (omega * omega * r * r, (omega * r).abs().powi(3));
    KinematicPeaks {
        continuous,
        acceleration: continuous.then_some(a2 * acc),
        jerk: continuous.then_some(a3 * jerk),
        acceleration_sup: (!sharp).then_some(a2 * acc),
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
    AnalysisReport {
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
            let rocking = optimizer::rocking_amplitude(law, d.sliders, mass, omega);
            KinematicsReport {
                speed_rpm: d.speed_rpm,
                acceleration_continuous: k.continuous,
                max_acceleration_m_s2: k.acceleration,
                max_jerk_m_s3: k.jerk,
                acceleration_sup_m_s2: k.acceleration_sup,
                rocking_moment_nm: rocking.is_finite().then_some(rocking),
                rocking_samples: optimizer::rocking_samples(d.sliders),
            }
        },
    }
}
