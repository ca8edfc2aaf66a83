//! The JSON of `camforge analyze` (`analysis.json` of `design`): keys are a contract.

use serde::Serialize;

/// The analysis report; its JSON keys are a contract (keep them, add to them).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct AnalysisReport {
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
    /// A slider's acceleration and jerk, and the capsule's rocking moment, at the spec's
    /// speed.
    pub kinematics: KinematicsReport,
    /// The Hertz contact stress at the spec's speed (with a `[spring]` and a round tip);
    /// null otherwise (see `contact_note`).
    pub contact: Option<super::ContactJson>,
    /// Why `contact` is null; null with it.
    pub contact_note: Option<String>,
}

/// Peaks of a slider's motion at `[drive] speed_rpm`.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct KinematicsReport {
    /// The cam speed, rpm.
    pub speed_rpm: f64,
    /// True when the acceleration is continuous around the revolution: no sharp corner and no
    /// step of `d²h/ds²` at any joint (lines meeting arcs, arcs of different radii and a
    /// harmonic piece meeting a dwell make it step).
    pub acceleration_continuous: bool,
    /// Exact peak `|acceleration|` of a slider, m/s²; null where the acceleration steps (see
    /// `acceleration_continuous`).
    pub max_acceleration_m_s2: Option<f64>,
    /// Exact peak `|jerk|` of a slider (counting its one-sided values at the joints, where it
    /// may step), m/s³; null where the acceleration steps (the jerk is then impulsive).
    pub max_jerk_m_s3: Option<f64>,
    /// Exact largest `|acceleration|` whether or not it steps (for lines and arcs, the value it
    /// steps to at a fillet's steep end), m/s²; null with sharp corners (impulses).
    pub acceleration_sup_m_s2: Option<f64>,
    /// Amplitude of the rocking moment of the sliders' inertial forces (`follower.mass_g`),
    /// N·m, exact: the largest `|M(θ)|` over a revolution, proven to within
    /// `rocking_moment_gap_nm` (the figure `optimize` minimises and bounds); null with sharp
    /// corners (impulses); 0 without a mass.
    pub rocking_moment_nm: Option<f64>,
    /// Cam angle of `rocking_moment_nm`, degrees, in `[0, 360/n)` (the amplitude repeats every
    /// `360/n`; the first sharp corner's angle when it is null).
    pub rocking_moment_at_deg: f64,
    /// Proven bound of the true amplitude minus `rocking_moment_nm`, N·m.
    pub rocking_moment_gap_nm: f64,
    /// Angles at which the exact computation evaluated the moment (the breakpoints of one
    /// slider period and the branch and bound's midpoints): a cost figure, not a resolution.
    pub rocking_samples: usize,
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
    pub family: LawFamily,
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

/// The family a law was given in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LawFamily {
    /// The OSCAR family.
    #[default]
    Oscar,
    /// A polyline of corners.
    Polyline,
}

impl LawFamily {
    /// `oscar` or `polyline`.
    pub fn as_str(self) -> &'static str {
        match self {
            LawFamily::Oscar => "oscar",
            LawFamily::Polyline => "polyline",
        }
    }
}

impl std::fmt::Display for LawFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
