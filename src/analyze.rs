//! `camforge analyze`: the law's duty fractions, slope angles, radii and ideal thrust.

use std::path::Path;

use camdesign::{CamLaw, IdealThrust, SmoothedThrust};
use serde::Serialize;

use crate::spec::{self, Design, LawKind};

/// The analysis report; its JSON keys are a contract (keep them, add to them).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Report {
    /// Design name.
    pub name: String,
    /// Spec file.
    pub spec: String,
    /// Number of sliders.
    pub sliders: usize,
    /// Law summary.
    pub law: LawReport,
    /// Exact duty fractions.
    pub duty: DutyReport,
    /// Slope angles and radii (angles at the inner contact radius).
    pub geometry: GeometryReport,
    /// Cam surface touched by the follower tip.
    pub surface: SurfaceReport,
    /// Wall friction per slider, as used by the thrust models.
    pub wall: WallReport,
    /// Ideal friction-limited thrust.
    pub ideal: IdealReport,
}

/// Wall friction per slider.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct WallReport {
    /// Kinetic friction limit `mu_k N`, N.
    pub friction_limit_n: f64,
    /// Static friction limit `mu_s N`, N.
    pub static_limit_n: f64,
    /// Loss per slider `F_loss`, N.
    pub loss_n: f64,
}

/// Law summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LawReport {
    /// `oscar` or `polyline`.
    pub family: &'static str,
    /// Jumps per revolution (oscar only).
    pub jumps: Option<u32>,
    /// Stroke `max h − min h`, mm.
    pub stroke_mm: f64,
    /// Cycle mean lift, mm.
    pub mean_lift_mm: f64,
    /// Pitch radius, mm.
    pub pitch_radius_mm: f64,
    /// Number of line and arc segments.
    pub segments: usize,
    /// Number of sharp corners (unfilleted).
    pub sharp_corners: usize,
    /// The stroke the spec asked for (the sharp polyline's), mm; fillets cut corners, so
    /// `stroke_mm` may be smaller. Null when the family has no nominal stroke (polyline).
    pub nominal_stroke_mm: Option<f64>,
    /// How many of the sharp corners are crests (where a slider with mass leaves the cam at
    /// any speed).
    pub sharp_crest_corners: usize,
}

/// Duty fractions.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DutyReport {
    /// `d_ret`.
    pub retract: f64,
    /// `d_adv`.
    pub advance: f64,
    /// `d_dwell`.
    pub dwell: f64,
    /// `Δd = d_ret − d_adv`.
    pub asymmetry: f64,
}

/// Steepest slope angles at one radius.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SlopeAt {
    /// Contact radius, mm.
    pub radius_mm: f64,
    /// Steepest rise (retraction) angle, degrees.
    pub max_rise_angle_deg: f64,
    /// Steepest fall (advance) angle, degrees.
    pub max_fall_angle_deg: f64,
}

/// Geometry of the law (pitch curve).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GeometryReport {
    /// Steepest rise angle at the inner contact radius, degrees.
    pub max_rise_angle_deg: f64,
    /// Steepest fall angle at the inner contact radius, degrees.
    pub max_fall_angle_deg: f64,
    /// Smallest valley radius in the developed plane, mm (0 = sharp corner; null = none).
    pub min_concave_radius_mm: Option<f64>,
    /// Smallest crest radius, mm (0 = sharp corner; null = none).
    pub min_convex_radius_mm: Option<f64>,
    /// Angles at the inner, pitch and outer contact radii.
    pub slope_angles: [SlopeAt; 3],
}

/// The cam surface (law offset by the tip radius).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SurfaceReport {
    /// Follower tip radius, mm.
    pub tip_radius_mm: f64,
    /// Smallest valley radius of the surface, mm.
    pub min_concave_radius_mm: Option<f64>,
    /// Smallest crest radius of the surface, mm.
    pub min_convex_radius_mm: Option<f64>,
}

/// Ideal thrust, exact from the switching angles.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct IdealReport {
    /// Cycle mean capsule thrust, N: `n (mu_k N Δd − F_loss)`.
    pub mean_n: f64,
    /// Mean thrust / (n mu_k N); null when mu_k N = 0.
    pub mean_normalized: Option<f64>,
    /// Standard deviation over the cycle, N.
    pub std_n: f64,
    /// Coefficient of variation std / |mean|; null when the mean is 0.
    pub ripple_cv: Option<f64>,
    /// Highest minus lowest thrust, N.
    pub peak_to_peak_n: f64,
    /// Lowest thrust, N.
    pub min_n: f64,
    /// Highest thrust, N.
    pub max_n: f64,
    /// Local maxima of the thrust per revolution.
    pub peaks_per_rev: usize,
    /// Fewest sliders retracting at once.
    pub retracting_min: usize,
    /// Most sliders retracting at once.
    pub retracting_max: usize,
    /// Fewest sliders advancing at once.
    pub advancing_min: usize,
    /// Most sliders advancing at once.
    pub advancing_max: usize,
    /// The smoothed reversal `f(λ)` when `wall.smoothing_lambda > 0`.
    pub smoothed: Option<SmoothedReport>,
}

/// Ideal thrust with the paper's smoothed force reversal.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SmoothedReport {
    /// λ.
    pub lambda: f64,
    /// Exact cycle mean, N.
    pub mean_n: f64,
    /// Standard deviation (sampled at 36 000 points per revolution), N.
    pub std_n: f64,
    /// std / |mean|.
    pub ripple_cv: Option<f64>,
    /// Peak-to-peak (sampled), N.
    pub peak_to_peak_n: f64,
    /// Samples per revolution of the sampled figures.
    pub samples: usize,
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

/// Builds the report of a validated design.
pub fn report(d: &Design, spec_path: &Path) -> Report {
    let law = &d.law;
    let duty = law.duty();
    let radii = law.radii();
    let sradii = d.surface.radii();
    let (family, jumps, nominal_stroke_mm) = match &d.law_kind {
        LawKind::Oscar(p) => ("oscar", Some(p.jumps), Some(mm(p.stroke))),
        LawKind::Polyline { .. } => ("polyline", None, None),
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
    Report {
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
    }
}

fn radius_text(r: Option<f64>, sharp: usize) -> String {
    match r {
        None => "none".into(),
        Some(0.0) => format!(
            "0 mm ({sharp} sharp corner{})",
            if sharp == 1 { "" } else { "s" }
        ),
        Some(v) => format!("{v:.4} mm"),
    }
}

/// Human-readable report.
pub fn render(r: &Report, d: &Design) -> String {
    let radii = d.law.radii();
    let mut o = String::new();
    o += &format!("camforge analyze: {} ({})\n\n", r.name, r.spec);
    let jumps = r.law.jumps.map_or(String::new(), |k| format!(", k = {k}"));
    o += &format!(
        "law        {}{jumps}, stroke {:.4} mm, mean lift {:.4} mm, r_p {:.3} mm, {} segments, {} sharp corners\n",
        r.law.family,
        r.law.stroke_mm,
        r.law.mean_lift_mm,
        r.law.pitch_radius_mm,
        r.law.segments,
        r.law.sharp_corners
    );
    if let Some(nominal) = r.law.nominal_stroke_mm
        && (r.law.stroke_mm - nominal).abs() > 1e-9
    {
        o += &format!(
            "note       the fillets cut the corners: the stroke is {:.4} mm, not the {:.4} mm of the sharp polyline\n",
            r.law.stroke_mm, nominal
        );
    }
    o += &format!("sliders    {}\n\n", r.sliders);
    o += "duty       retract    advance    dwell      asymmetry\n";
    o += &format!(
        "           {:<10.6} {:<10.6} {:<10.6} {:.6}\n\n",
        r.duty.retract, r.duty.advance, r.duty.dwell, r.duty.asymmetry
    );
    o += "slope angle (deg)   radius (mm)   steepest rise   steepest fall\n";
    for (label, s) in ["inner", "pitch", "outer"]
        .iter()
        .zip(&r.geometry.slope_angles)
    {
        o += &format!(
            "  {label:<17} {:<13.3} {:<15.3} {:.3}\n",
            s.radius_mm, s.max_rise_angle_deg, s.max_fall_angle_deg
        );
    }
    o += "\nradii of the law (developed plane at r_p)\n";
    o += &format!(
        "  smallest crest    {}\n",
        radius_text(r.geometry.min_convex_radius_mm, radii.sharp_convex)
    );
    o += &format!(
        "  smallest valley   {}\n",
        radius_text(r.geometry.min_concave_radius_mm, radii.sharp_concave)
    );
    if d.tip_radius > 0.0 {
        let sr = d.surface.radii();
        o += &format!(
            "cam surface for a tip of radius {:.4} mm\n",
            r.surface.tip_radius_mm
        );
        o += &format!(
            "  smallest crest    {}\n",
            radius_text(r.surface.min_convex_radius_mm, sr.sharp_convex)
        );
        o += &format!(
            "  smallest valley   {}\n",
            radius_text(r.surface.min_concave_radius_mm, sr.sharp_concave)
        );
    }
    o += &format!(
        "\nideal thrust (friction-limited)\n  mean {:.4} N = {} × ({} N × {:.6} − {} N)\n",
        r.ideal.mean_n, r.sliders, d.friction_limit, r.duty.asymmetry, d.loss
    );
    let i = &r.ideal;
    if let Some(nm) = i.mean_normalized {
        o += &format!("  normalised mean thrust / (n mu_k N) = {nm:.6}\n");
    }
    o += &format!(
        "  std {:.4} N, ripple cv {}, range {:.4}..{:.4} N (peak-to-peak {:.4} N), {} peaks per revolution\n",
        i.std_n,
        i.ripple_cv.map_or("n/a".to_string(), |c| format!("{c:.4}")),
        i.min_n,
        i.max_n,
        i.peak_to_peak_n,
        i.peaks_per_rev
    );
    o += &format!(
        "  sliders retracting {}..{}, advancing {}..{}\n",
        i.retracting_min, i.retracting_max, i.advancing_min, i.advancing_max
    );
    if let Some(sm) = &i.smoothed {
        o += &format!(
            "  smoothed reversal f(λ = {}): mean {:.4} N, std {:.4} N, peak-to-peak {:.4} N\n",
            sm.lambda, sm.mean_n, sm.std_n, sm.peak_to_peak_n
        );
    }
    o
}

/// Runs the subcommand.
pub fn run(path: &Path, json: bool) -> anyhow::Result<()> {
    let design = spec::load(path)?;
    design.require_starting_surface(path)?;
    let r = report(&design, path);
    if json {
        crate::output::print(&(serde_json::to_string_pretty(&r)? + "\n"))?;
    } else {
        crate::output::print(&render(&r, &design))?;
    }
    Ok(())
}
