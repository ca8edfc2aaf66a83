//! The spec file's serde shape, one struct per section (units in the key names).

use serde::Deserialize;

/// The spec file as written (mm, degrees, N), before validation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecFile {
    /// Optional name of the design.
    pub name: Option<String>,
    /// The capsule: slider count and radii.
    pub capsule: CapsuleSection,
    /// The lift law.
    pub law: LawSection,
    /// Wall friction per slider.
    #[serde(default)]
    pub wall: WallSection,
    /// The follower (slider tip).
    #[serde(default)]
    pub follower: FollowerSection,
    /// The cam and tip materials of the contact stress (optional: 7075-T6 on steel).
    pub materials: Option<MaterialsSection>,
    /// The return springs (required by `torque`).
    pub spring: Option<SpringSection>,
    /// The drive motor (optional).
    pub motor: Option<MotorSection>,
    /// The operating speed.
    #[serde(default)]
    pub drive: DriveSection,
    /// The load the free capsule pulls (used by `locomote`).
    #[serde(default)]
    pub load: LoadSection,
    /// What to optimise (used by `optimize` and `design`).
    pub optimize: Option<OptimizeSection>,
    /// The limits of the optimisation.
    pub limits: Option<LimitsSection>,
    /// The physical cam ring (used by `export` and `design`).
    pub cam_body: Option<CamBodySection>,
    /// Export settings.
    #[serde(default)]
    pub export: ExportSection,
}

/// `[cam_body]`: the physical cam ring.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CamBodySection {
    /// Bore radius, mm.
    pub inner_radius_mm: f64,
    /// Outer radius, mm.
    pub outer_radius_mm: f64,
    /// Solid height below the lowest point of the face, mm.
    pub base_height_mm: f64,
}

/// `[export]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExportSection {
    /// STL chordal tolerance, mm (default 0.002).
    pub chordal_tolerance_mm: f64,
    /// EDM wire (or cutter) radius, mm (default 0.125).
    pub wire_radius_mm: f64,
    /// Spark gap, mm (default 0.02).
    pub spark_gap_mm: f64,
    /// Largest step of θ between two rows of the machining table and moves of the G-code,
    /// degrees (default 10: the path tolerance sets the spacing).
    pub table_step_deg: f64,
    /// Largest distance of the G-code's straight moves (and the table's rows) from the exact
    /// offset path at r_p, mm (default 0.001).
    pub path_tolerance_mm: f64,
    /// Largest deviation of the arc splines (tangent-continuous lines and arcs) fitted to the
    /// smooth motion-law pieces, and to their offsets, for the DXF and the machining path, mm
    /// (default 0.0005).
    pub fit_tolerance_mm: f64,
    /// Feed of the G-code along the path at r_p, mm/min (default 20: a finishing pass of a
    /// 0.25 mm EDM wire through a 6 mm ring; set it for the machine).
    pub feed_mm_per_min: f64,
}

impl Default for ExportSection {
    fn default() -> Self {
        ExportSection {
            chordal_tolerance_mm: 0.002,
            wire_radius_mm: 0.125,
            spark_gap_mm: 0.02,
            table_step_deg: 10.0,
            path_tolerance_mm: 0.001,
            fit_tolerance_mm: 0.0005,
            feed_mm_per_min: 20.0,
        }
    }
}

/// The cam ring and export settings, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportSettings {
    /// Bore radius, m.
    pub inner_radius: f64,
    /// Outer radius, m.
    pub outer_radius: f64,
    /// Base height below the lowest point of the face, m.
    pub base_height: f64,
    /// STL chordal tolerance, m.
    pub chordal_tolerance: f64,
    /// Wire or cutter radius, m.
    pub wire_radius: f64,
    /// Spark gap, m.
    pub spark_gap: f64,
    /// Largest table step, rad.
    pub table_step: f64,
    /// Path tolerance of the table and the G-code, m.
    pub path_tolerance: f64,
    /// Arc-spline fit tolerance of the smooth pieces (DXF, machining path), m.
    pub fit_tolerance: f64,
    /// G-code feed along the path at r_p, m/s.
    pub feed: f64,
}

/// One jump count or a list of them.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum JumpsSpec {
    /// A single `k`.
    One(i64),
    /// Several.
    Many(Vec<i64>),
}

/// `[optimize]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeSection {
    /// `asymmetry` (default), `ideal-thrust`, `viscoelastic-thrust`, `min-ripple`,
    /// `min-peak-torque`, `min-rocking`.
    #[serde(default = "default_objective")]
    pub objective: String,
    /// `oscar` (default) or `fall-chain`.
    #[serde(default = "default_family")]
    pub family: String,
    /// Fall segments of `fall-chain` (default 3).
    #[serde(default = "default_segments")]
    pub fall_segments: i64,
    /// Jump counts to try (default `[1, 2, 3]`).
    pub jumps: Option<JumpsSpec>,
    /// Space-filling starts of the global search per jump count (default 256).
    pub starts: Option<i64>,
}

fn default_objective() -> String {
    "asymmetry".into()
}
fn default_family() -> String {
    "oscar".into()
}
fn default_segments() -> i64 {
    3
}

/// `[limits]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    /// Exact stroke, mm.
    pub stroke_mm: Option<f64>,
    /// Smallest stroke, mm.
    pub stroke_min_mm: Option<f64>,
    /// Largest stroke, mm.
    pub stroke_max_mm: Option<f64>,
    /// Steepest fall angle at the inner contact radius, degrees.
    pub max_fall_angle_deg: f64,
    /// Steepest rise angle at the inner contact radius, degrees (default 45).
    #[serde(default = "default_rise")]
    pub max_rise_angle_deg: f64,
    /// Smallest fillet radius, mm (default 0).
    #[serde(default)]
    pub min_blend_mm: f64,
    /// Margin of every crest above the follower tip radius, mm (default
    /// [`optimizer::DEFAULT_RADIUS_MARGIN`], 0.01 mm; unused without a tip).
    #[serde(default = "default_radius_margin")]
    pub min_radius_margin_mm: f64,
    /// Smallest dwell fraction (default 0).
    #[serde(default)]
    pub min_dwell_fraction: f64,
    /// Preload range, N (default: the `[spring]` preload, or 0).
    pub preload_min_n: Option<f64>,
    /// Preload range, N.
    pub preload_max_n: Option<f64>,
    /// Operating speed for separation and torque, rpm (default `[drive] speed_rpm`).
    pub speed_rpm: Option<f64>,
    /// Peak drive torque at the cam, mN·m (default: what the `[motor]` offers at the speed).
    pub max_motor_torque_mnm: Option<f64>,
    /// Largest torque the springs may drive the cam with (the most negative motor torque, as a
    /// magnitude), mN·m (default: the gearhead's `max_output_torque_mnm`, else none).
    pub max_brake_torque_mnm: Option<f64>,
    /// Largest ideal ripple cv.
    pub max_ripple_cv: Option<f64>,
    /// Smallest follower contact margin at the speed, N.
    pub min_separation_margin_n: Option<f64>,
    /// Largest amplitude of the sliders' rocking moment at the speed (exact), mN·m.
    pub max_rocking_moment_mnm: Option<f64>,
    /// Largest Hertz peak contact pressure between tip and cam at the speed (exact), MPa.
    pub max_contact_stress_mpa: Option<f64>,
    /// Smallest yield margin (yield-onset pressure over the largest contact pressure).
    pub min_yield_margin: Option<f64>,
}

fn default_rise() -> f64 {
    45.0
}

fn default_radius_margin() -> f64 {
    optimizer::DEFAULT_RADIUS_MARGIN * 1e3
}

/// `[capsule]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleSection {
    /// Number of sliders `n`.
    pub sliders: i64,
    /// Pitch radius `r_p`, mm: where the slider tip meets the cam.
    pub pitch_radius_mm: f64,
    /// Inner edge of the tip footprint, mm (default `r_p`).
    pub contact_inner_radius_mm: Option<f64>,
    /// Outer edge of the tip footprint, mm (default `r_p`).
    pub contact_outer_radius_mm: Option<f64>,
    /// The capsule's mass, g (default 0: the free capsule is quasi-static).
    pub mass_g: Option<f64>,
}

/// Law families.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// `k` identical jumps of rise, fall and dwell.
    Oscar,
    /// An explicit closed polyline of corners with fillets.
    Polyline,
}

/// `[law]`: keys for both families; validation says which belong to which.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawSection {
    /// `oscar` or `polyline`.
    pub family: Family,
    /// oscar: jumps per revolution `k`.
    pub jumps: Option<i64>,
    /// oscar: stroke `H`, mm.
    pub stroke_mm: Option<f64>,
    /// oscar: advance fraction `a` per jump, of a revolution.
    pub advance_fraction: Option<f64>,
    /// oscar: dwell fraction `w` per jump (default 0).
    pub dwell_fraction: Option<f64>,
    /// Fillet radius at every corner, mm (default 0).
    pub blend_mm: Option<f64>,
    /// polyline: one fillet radius per corner, mm.
    pub blends_mm: Option<Vec<f64>>,
    /// polyline: corners `[theta_deg, h_mm]` (read as lists of any length so that a corner
    /// of one or three numbers gets a message naming it).
    pub points: Option<Vec<Vec<f64>>>,
    /// polyline: the motion law of every piece, piece `i` from corner `i` to corner `i + 1`
    /// (the last closes to 360°): `line` (default), `cycloidal`, `harmonic`, `poly345`,
    /// `poly4567`, `modified-sine`, `modified-trapezoid`.
    pub laws: Option<Vec<String>>,
    /// oscar: the motion law of every rise (default `line`).
    pub rise_law: Option<String>,
    /// oscar: the motion law of every fall (default `line`).
    pub fall_law: Option<String>,
}

/// `[wall]`: friction limits per slider.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallSection {
    /// Kinetic friction limit `mu_k N`, N (default 0.14, the paper).
    pub friction_limit_n: f64,
    /// Static friction limit `mu_s N`, N (default 0.08, the paper's measured stick threshold).
    pub static_limit_n: f64,
    /// Internal loss per slider `F_loss`, N (default 0).
    pub loss_n: f64,
    /// The paper's smoothing parameter λ ∈ [0, 1] of the force reversal (default 0 = sharp).
    pub smoothing_lambda: f64,
    /// Tissue elongation stiffness `k_tissue`, N/m (default 130, the paper).
    pub stiffness_n_per_m: f64,
    /// Tissue damping `c_tissue`, N·s/m (default 6, the paper).
    pub damping_n_s_per_m: f64,
    /// Relaxation time while the slider retracts, s (default 0.45, the paper).
    pub tau_retract_s: f64,
    /// Relaxation time while the slider advances, s (default 0.02, the paper).
    pub tau_advance_s: f64,
}

impl Default for WallSection {
    fn default() -> Self {
        WallSection {
            friction_limit_n: 0.14,
            static_limit_n: 0.08,
            loss_n: 0.0,
            smoothing_lambda: 0.0,
            stiffness_n_per_m: 130.0,
            damping_n_s_per_m: 6.0,
            tau_retract_s: 0.45,
            tau_advance_s: 0.02,
        }
    }
}

/// `[follower]`: the slider tip and its guide.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FollowerSection {
    /// Tip radius `rho`, mm (0 = knife edge): the cam surface is the law offset by it.
    pub tip_radius_mm: f64,
    /// Moving mass per slider, g (default 0: no inertia).
    pub mass_g: f64,
    /// Tip–cam friction coefficient `mu_c` (default 0: a roller or a lubricated tip).
    pub contact_friction: f64,
    /// Constant friction in the slider guide, N (default 0).
    pub guide_friction_n: f64,
    /// Contact shape of the tip for the contact stress: `cylinder` (default: a radial
    /// cylinder of `tip_radius_mm`, a line contact over the contact band) or `sphere` (a
    /// point contact).
    pub tip_shape: TipShapeName,
    /// Crown radius of a crowned cylinder tip, mm (a point contact; default none).
    pub crown_radius_mm: Option<f64>,
}

/// `[follower] tip_shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TipShapeName {
    /// A radial cylinder: a line contact.
    #[default]
    Cylinder,
    /// A sphere: a point contact.
    Sphere,
}

/// `[materials]`: the cam and the tip, by name from the built-in table
/// ([`camdesign::MATERIALS`]) and/or by explicit figures (which override the named ones).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialsSection {
    /// The cam's material (default `7075-T6`).
    pub cam: Option<String>,
    /// The tip's material (default `steel`).
    pub tip: Option<String>,
    /// The cam's Young's modulus, GPa.
    pub cam_youngs_modulus_gpa: Option<f64>,
    /// The cam's Poisson ratio.
    pub cam_poisson: Option<f64>,
    /// The cam's yield strength, MPa.
    pub cam_yield_mpa: Option<f64>,
    /// The cam's allowable contact pressure at 5·10⁷ cycles, MPa.
    pub cam_allowable_contact_mpa: Option<f64>,
    /// The tip's Young's modulus, GPa.
    pub tip_youngs_modulus_gpa: Option<f64>,
    /// The tip's Poisson ratio.
    pub tip_poisson: Option<f64>,
    /// The tip's yield strength, MPa.
    pub tip_yield_mpa: Option<f64>,
    /// The tip's allowable contact pressure at 5·10⁷ cycles, MPa.
    pub tip_allowable_contact_mpa: Option<f64>,
}

/// `[spring]`: one return spring per slider.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSection {
    /// Rate `k_s`, N/mm.
    pub rate_n_per_mm: f64,
    /// Preload `F0` at `h = 0`, N (default 0).
    #[serde(default)]
    pub preload_n: f64,
}

/// `[motor]`: a DC motor with gearhead.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// Stall torque at the motor shaft, mN·m.
    pub stall_torque_mnm: f64,
    /// No-load speed at the motor shaft, rpm.
    pub no_load_rpm: f64,
    /// Gear ratio (default 1).
    #[serde(default = "one")]
    pub gear_ratio: f64,
    /// Gearhead efficiency in (0, 1] (default 1).
    #[serde(default = "one")]
    pub gear_efficiency: f64,
    /// Gearhead output torque limit, mN·m (default: no limit).
    pub max_output_torque_mnm: Option<f64>,
    /// Constant drag at the cam (bearings), mN·m (default 0).
    #[serde(default)]
    pub bearing_loss_mnm: f64,
}

fn one() -> f64 {
    1.0
}

/// `[drive]`: how fast the cam turns.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriveSection {
    /// Cam speed, rpm (default 10).
    pub speed_rpm: f64,
}

impl Default for DriveSection {
    fn default() -> Self {
        DriveSection { speed_rpm: 10.0 }
    }
}

/// `[load]`: what the free capsule pulls (`locomote`); every part defaults to 0.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoadSection {
    /// Constant drag, N (any finite force; negative pushes the capsule on).
    pub drag_n: f64,
    /// Viscous drag, N per mm/s of capsule speed (≥ 0).
    pub viscous_n_per_mm_s: f64,
    /// Tether tension at its free end `F_0`, N (≥ 0).
    pub tether_base_n: f64,
    /// Angle the tether wraps over the bends, degrees (≥ 0).
    pub tether_wrap_deg: f64,
    /// Tether–wall friction coefficient `μ_t` (≥ 0): `F = F_0 e^{μ_t θ}`.
    pub tether_friction: f64,
}
