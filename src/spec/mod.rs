//! The TOML spec: its serde shape (units in key names), validation with precise messages,
//! and conversion to the SI [`Design`] the libraries work on.
//!
//! Each section is a struct of its own with `deny_unknown_fields`; adding a section is a new
//! struct, a field of [`SpecFile`] and a block in [`SpecFile::validate`].

pub mod locate;

use std::fmt;
use std::path::{Path, PathBuf};

use camdesign::{CamLaw, LawError, OscarParams};
use serde::Deserialize;

use self::locate::{duplicate_at, line_col, locate, path_at, path_string};

/// Largest slider count accepted (guards memory in later analyses).
pub const MAX_SLIDERS: usize = 1000;
/// Largest jump count accepted.
pub const MAX_JUMPS: u32 = 360;
/// Largest number of polyline corners accepted.
pub const MAX_CORNERS: usize = 10_000;

/// A spec that could not be read, parsed or validated: says where and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError {
    /// The spec file.
    pub file: PathBuf,
    /// 1-based line and column, when known.
    pub at: Option<(usize, usize)>,
    /// Dotted key path, when known.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((l, c)) = self.at {
            write!(f, ":{l}:{c}")?;
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            write!(f, "key `{k}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for SpecError {}

impl SpecError {
    /// An error about the dotted `key` of the spec file `path`, found after loading (by a
    /// command or an export): reads the file again to give the line and column of the key,
    /// else of its nearest section, else of the end of the file, where a missing section
    /// would be added (see [`locate::locate`]). Without a readable file, no position.
    pub fn at_key(path: &Path, key: &str, message: impl Into<String>) -> SpecError {
        SpecError {
            file: path.to_path_buf(),
            at: std::fs::read_to_string(path)
                .ok()
                .map(|src| locate(&src, key)),
            key: Some(key.to_string()),
            message: message.into(),
        }
    }
}

/// A validation failure before it is located in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted key path (`law.points[2]`).
    pub key: String,
    /// The rule broken, with the value.
    pub rule: String,
}

fn invalid(key: impl Into<String>, rule: impl Into<String>) -> Invalid {
    Invalid {
        key: key.into(),
        rule: rule.into(),
    }
}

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
    /// The return springs (required by `torque`).
    pub spring: Option<SpringSection>,
    /// The drive motor (optional).
    pub motor: Option<MotorSection>,
    /// The operating speed.
    #[serde(default)]
    pub drive: DriveSection,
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
    /// Machining-table step, degrees (default 0.5).
    pub table_step_deg: f64,
}

impl Default for ExportSection {
    fn default() -> Self {
        ExportSection {
            chordal_tolerance_mm: 0.002,
            wire_radius_mm: 0.125,
            spark_gap_mm: 0.02,
            table_step_deg: 0.5,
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
    /// Table step, rad.
    pub table_step: f64,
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
    /// `asymmetry` (default), `ideal-thrust`, `viscoelastic-thrust`, `min-ripple`, `min-peak-torque`.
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
    /// Largest ideal ripple cv.
    pub max_ripple_cv: Option<f64>,
    /// Smallest follower contact margin at the speed, N.
    pub min_separation_margin_n: Option<f64>,
}

fn default_rise() -> f64 {
    45.0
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

/// The tissue (Kelvin–Voigt wall) parameters, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tissue {
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N·s/m.
    pub damping: f64,
    /// Relaxation time while retracting, s.
    pub tau_retract: f64,
    /// Relaxation time while advancing, s.
    pub tau_advance: f64,
}

/// How the law was specified (for reports).
#[derive(Debug, Clone, PartialEq)]
pub enum LawKind {
    /// The OSCAR family with its parameters (SI).
    Oscar(OscarParams),
    /// A polyline with this many corners.
    Polyline {
        /// Number of corners.
        corners: usize,
    },
}

/// A validated design in SI units.
#[derive(Debug, Clone)]
pub struct Design {
    /// Name from the spec, or the file stem.
    pub name: String,
    /// Number of sliders `n`.
    pub sliders: usize,
    /// Pitch radius, m.
    pub pitch_radius: f64,
    /// Inner contact radius, m.
    pub inner_radius: f64,
    /// Outer contact radius, m.
    pub outer_radius: f64,
    /// The lift law (pitch curve of the tip centre).
    pub law: CamLaw,
    /// How the law was given.
    pub law_kind: LawKind,
    /// Kinetic friction limit per slider `mu_k N`, N.
    pub friction_limit: f64,
    /// Static friction limit per slider `mu_s N`, N.
    pub static_limit: f64,
    /// Loss per slider, N.
    pub loss: f64,
    /// Smoothing λ of the ideal force reversal.
    pub smoothing: f64,
    /// Follower tip radius, m.
    pub tip_radius: f64,
    /// Tissue parameters of the wall.
    pub tissue: Tissue,
    /// Loads of each slider, when a `[spring]` is given.
    pub loads: Option<camdesign::SliderLoads>,
    /// The motor, when given.
    pub motor: Option<camdesign::Motor>,
    /// Bearing loss at the cam, N·m.
    pub bearing_loss: f64,
    /// Operating cam speed as given, rpm.
    pub speed_rpm: f64,
    /// Why the starting law cannot be followed by the tip, when `[optimize]` will replace it.
    pub starting_undercut: Option<String>,
    /// The optimisation problem, when `[optimize]` is given.
    pub problem: Option<optimizer::Problem>,
    /// Cam ring and export settings, when `[cam_body]` is given.
    pub export: Option<ExportSettings>,
    /// Cam surface touched by the tip (equal to the law for a knife edge).
    pub surface: CamLaw,
}

/// Sanity limit of every number in the spec, in its key's unit.
pub const MAX_VALUE: f64 = 1e6;
/// Largest length in the spec, mm (a cam of a metre is already beyond this tool's purpose).
pub const MAX_LENGTH_MM: f64 = 1000.0;
/// Smallest radius of the capsule and the cam body, mm.
pub const MIN_RADIUS_MM: f64 = 0.01;
/// Finest STL chordal tolerance, mm: the export's [`export::stl::MIN_TOLERANCE`] (0.1 µm).
pub const MIN_CHORDAL_TOLERANCE_MM: f64 = 0.0001;
/// Coarsest STL chordal tolerance, mm.
pub const MAX_CHORDAL_TOLERANCE_MM: f64 = 1.0;
/// Finest machining-table step, degrees: the export's [`export::toolpath::MIN_STEP`].
pub const MIN_TABLE_STEP_DEG: f64 = 0.001;
/// Coarsest machining-table step, degrees.
pub const MAX_TABLE_STEP_DEG: f64 = 10.0;

fn finite_at_least(key: &str, v: f64, min: f64, unit: &str) -> Result<f64, Invalid> {
    if !v.is_finite() || v < min {
        return Err(invalid(
            key,
            format!("{} {unit} must be a finite number ≥ {min}", show(v)),
        ));
    }
    let cap = if unit == "mm" {
        MAX_LENGTH_MM
    } else {
        MAX_VALUE
    };
    if v > cap {
        return Err(invalid(
            key,
            format!(
                "{} {unit} is beyond the sanity limit of {cap} {unit}",
                show(v)
            ),
        ));
    }
    Ok(v)
}

/// A number as the spec gives it, for a message: as written (shortest round trip), in
/// scientific notation when tiny or huge (`1e-9`, `1e308`, not 309 digits).
fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A radius in mm: from `MIN_RADIUS_MM` to `MAX_LENGTH_MM`.
fn radius_mm(key: &str, v: f64) -> Result<f64, Invalid> {
    let v = positive(key, v, "mm")?;
    if v < MIN_RADIUS_MM {
        return Err(invalid(
            key,
            format!(
                "{} mm is below the smallest radius camforge takes, {MIN_RADIUS_MM} mm",
                show(v)
            ),
        ));
    }
    Ok(v)
}

fn positive(key: &str, v: f64, unit: &str) -> Result<f64, Invalid> {
    if !v.is_finite() || v <= 0.0 {
        return Err(invalid(
            key,
            format!("{} {unit} must be a finite number above 0", show(v)),
        ));
    }
    finite_at_least(key, v, 0.0, unit)
}

/// mm → m. Division by 1000 (not multiplication by 1e-3) keeps decimal inputs such as 9.0
/// mm correctly rounded (0.009 m, not 0.009000000000000001).
fn m(mm: f64) -> f64 {
    mm / 1000.0
}

impl SpecFile {
    /// Checks every value and builds the SI design. `stem` names a design without `name`.
    pub fn validate(&self, stem: &str) -> Result<Design, Invalid> {
        let c = &self.capsule;
        if c.sliders < 1 || c.sliders as u64 > MAX_SLIDERS as u64 {
            return Err(invalid(
                "capsule.sliders",
                format!("{} must be an integer from 1 to {MAX_SLIDERS}", c.sliders),
            ));
        }
        let rp = radius_mm("capsule.pitch_radius_mm", c.pitch_radius_mm)?;
        let r_in = match c.contact_inner_radius_mm {
            Some(v) => radius_mm("capsule.contact_inner_radius_mm", v)?,
            None => rp,
        };
        let r_out = match c.contact_outer_radius_mm {
            Some(v) => radius_mm("capsule.contact_outer_radius_mm", v)?,
            None => rp,
        };
        if r_in > rp {
            return Err(invalid(
                "capsule.contact_inner_radius_mm",
                format!(
                    "{} mm must not exceed the pitch radius {} mm",
                    show(r_in),
                    show(rp)
                ),
            ));
        }
        if r_out < rp {
            return Err(invalid(
                "capsule.contact_outer_radius_mm",
                format!(
                    "{} mm must not be below the pitch radius {} mm",
                    show(r_out),
                    show(rp)
                ),
            ));
        }
        let w = &self.wall;
        let friction_limit =
            finite_at_least("wall.friction_limit_n", w.friction_limit_n, 0.0, "N")?;
        let static_limit = finite_at_least("wall.static_limit_n", w.static_limit_n, 0.0, "N")?;
        let loss = finite_at_least("wall.loss_n", w.loss_n, 0.0, "N")?;
        let smoothing = w.smoothing_lambda;
        if !(0.0..=1.0).contains(&smoothing) {
            return Err(invalid(
                "wall.smoothing_lambda",
                format!("{} must lie in [0, 1]", show(smoothing)),
            ));
        }
        let tip = m(finite_at_least(
            "follower.tip_radius_mm",
            self.follower.tip_radius_mm,
            0.0,
            "mm",
        )?);
        let tissue = Tissue {
            stiffness: finite_at_least("wall.stiffness_n_per_m", w.stiffness_n_per_m, 0.0, "N/m")?,
            damping: finite_at_least("wall.damping_n_s_per_m", w.damping_n_s_per_m, 0.0, "N·s/m")?,
            tau_retract: positive("wall.tau_retract_s", w.tau_retract_s, "s")?,
            tau_advance: positive("wall.tau_advance_s", w.tau_advance_s, "s")?,
        };
        let f = &self.follower;
        let mass = finite_at_least("follower.mass_g", f.mass_g, 0.0, "g")? / 1000.0;
        let contact_friction =
            finite_at_least("follower.contact_friction", f.contact_friction, 0.0, "")?;
        let guide_friction =
            finite_at_least("follower.guide_friction_n", f.guide_friction_n, 0.0, "N")?;
        let loads = match &self.spring {
            None => None,
            Some(sp) => Some(camdesign::SliderLoads {
                mass,
                spring_rate: finite_at_least(
                    "spring.rate_n_per_mm",
                    sp.rate_n_per_mm,
                    0.0,
                    "N/mm",
                )? * 1000.0,
                preload: finite_at_least("spring.preload_n", sp.preload_n, 0.0, "N")?,
                wall_friction: friction_limit,
                guide_friction,
                contact_friction,
            }),
        };
        let (motor, bearing_loss) = match &self.motor {
            None => (None, 0.0),
            Some(mo) => {
                let motor = camdesign::Motor {
                    stall_torque: positive("motor.stall_torque_mnm", mo.stall_torque_mnm, "mN·m")?
                        / 1000.0,
                    no_load_speed: positive("motor.no_load_rpm", mo.no_load_rpm, "rpm")?
                        * std::f64::consts::TAU
                        / 60.0,
                    gear_ratio: positive("motor.gear_ratio", mo.gear_ratio, "")?,
                    gear_efficiency: {
                        let e = mo.gear_efficiency;
                        if !(e > 0.0 && e <= 1.0) {
                            return Err(invalid(
                                "motor.gear_efficiency",
                                format!("{} must lie in (0, 1]", show(e)),
                            ));
                        }
                        e
                    },
                    max_output_torque: match mo.max_output_torque_mnm {
                        Some(v) => positive("motor.max_output_torque_mnm", v, "mN·m")? / 1000.0,
                        None => f64::MAX,
                    },
                };
                (
                    Some(motor),
                    finite_at_least("motor.bearing_loss_mnm", mo.bearing_loss_mnm, 0.0, "mN·m")?
                        / 1000.0,
                )
            }
        };
        let speed = self.drive.speed_rpm;
        if !(speed.is_finite() && speed > 0.0 && speed <= 100_000.0) {
            return Err(invalid(
                "drive.speed_rpm",
                format!("{} rpm must lie in (0, 100000]", show(speed)),
            ));
        }
        let pitch_radius = m(rp);
        let (law, law_kind) = self.law.build(pitch_radius)?;
        // With [optimize], the starting law is only a start: an undercut there is reported by
        // the commands that use it as given, not by those that replace it.
        let (surface, starting_undercut) = match law.surface(tip) {
            Ok(surface) => (surface, None),
            Err(e) if self.optimize.is_some() => (law.clone(), Some(e.to_string())),
            Err(e) => return Err(invalid("follower.tip_radius_mm", e.to_string())),
        };
        Ok(Design {
            name: self.name.clone().unwrap_or_else(|| stem.to_string()),
            sliders: c.sliders as usize,
            pitch_radius,
            inner_radius: m(r_in),
            outer_radius: m(r_out),
            law,
            law_kind,
            friction_limit,
            static_limit,
            loss,
            smoothing,
            tip_radius: tip,
            surface,
            tissue,
            loads,
            motor,
            bearing_loss,
            speed_rpm: speed,
            starting_undercut,
            problem: None,
            export: None,
        })
        .and_then(|mut d| {
            d.problem = self.problem(&d)?;
            d.export = self.export_settings(&d)?;
            Ok(d)
        })
    }
}

impl Design {
    /// The viscoelastic wall of the spec: `[wall]` friction limits and tissue parameters.
    pub fn wall_params(&self) -> camdesign::stickslip::WallParams {
        camdesign::stickslip::WallParams {
            stiffness: self.tissue.stiffness,
            damping: self.tissue.damping,
            static_limit: self.static_limit,
            friction_limit: self.friction_limit,
            tau_retract: self.tissue.tau_retract,
            tau_advance: self.tissue.tau_advance,
        }
    }

    /// Refuses to use the spec's law as given when the follower tip cannot follow it.
    pub fn require_starting_surface(&self, path: &Path) -> Result<(), SpecError> {
        match &self.starting_undercut {
            None => Ok(()),
            Some(why) => Err(SpecError::at_key(
                path,
                "follower.tip_radius_mm",
                format!("the [law] as given: {why} (`optimize` and `design` replace it)"),
            )),
        }
    }

    /// The cam speed: `--rpm` when given (checked), else `[drive] speed_rpm`.
    pub fn speed(&self, rpm: Option<f64>) -> Result<f64, crate::sweep_cmd::BadArgument> {
        match rpm {
            None => Ok(self.speed_rpm),
            Some(r) if r.is_finite() && r > 0.0 && r <= 100_000.0 => Ok(r),
            Some(r) => Err(crate::sweep_cmd::BadArgument(format!(
                "--rpm {r}: must lie in (0, 100000]"
            ))),
        }
    }
}

impl SpecFile {
    fn export_settings(&self, d: &Design) -> Result<Option<ExportSettings>, Invalid> {
        let e = &self.export;
        let tol = e.chordal_tolerance_mm;
        if !(tol.is_finite()
            && (MIN_CHORDAL_TOLERANCE_MM..=MAX_CHORDAL_TOLERANCE_MM).contains(&tol))
        {
            return Err(invalid(
                "export.chordal_tolerance_mm",
                format!(
                    "{} mm must lie from {MIN_CHORDAL_TOLERANCE_MM} mm to {MAX_CHORDAL_TOLERANCE_MM} mm{}",
                    show(tol),
                    if tol < MIN_CHORDAL_TOLERANCE_MM {
                        " (an STL stores f32 millimetres: a finer tolerance is noise)"
                    } else {
                        ""
                    }
                ),
            ));
        }
        let wire = finite_at_least("export.wire_radius_mm", e.wire_radius_mm, 0.0, "mm")?;
        let gap = finite_at_least("export.spark_gap_mm", e.spark_gap_mm, 0.0, "mm")?;
        let step = e.table_step_deg;
        if !(step.is_finite() && (MIN_TABLE_STEP_DEG..=MAX_TABLE_STEP_DEG).contains(&step)) {
            return Err(invalid(
                "export.table_step_deg",
                format!(
                    "{}° must lie from {MIN_TABLE_STEP_DEG}° to {MAX_TABLE_STEP_DEG}°",
                    show(step)
                ),
            ));
        }
        let Some(b) = &self.cam_body else {
            return Ok(None);
        };
        let ri = radius_mm("cam_body.inner_radius_mm", b.inner_radius_mm)?;
        let ro = radius_mm("cam_body.outer_radius_mm", b.outer_radius_mm)?;
        if ro <= ri {
            return Err(invalid(
                "cam_body.outer_radius_mm",
                format!(
                    "{} mm must exceed the bore radius {} mm",
                    show(ro),
                    show(ri)
                ),
            ));
        }
        let (cin, cout) = (d.inner_radius * 1000.0, d.outer_radius * 1000.0);
        let footprint = format!(
            "the sliders' contact footprint {}–{} mm",
            LawError::format_number(cin),
            LawError::format_number(cout)
        );
        if ri > cin + 1e-9 {
            return Err(invalid(
                "cam_body.inner_radius_mm",
                format!("{} mm: the bore must not cut into {footprint}", show(ri)),
            ));
        }
        if ro < cout - 1e-9 {
            return Err(invalid(
                "cam_body.outer_radius_mm",
                format!("{} mm: the ring must reach beyond {footprint}", show(ro)),
            ));
        }
        let base = positive("cam_body.base_height_mm", b.base_height_mm, "mm")?;
        // The STL export's check, here, so that `analyze` already refuses it: the top face
        // `base + surface(θ)` must stay `MIN_WALL` above the bottom. With [optimize] and a
        // starting law the tip cannot follow, the surface is not known: the law lowered by
        // the tip radius stands for it.
        let lowered = if d.starting_undercut.is_some() {
            d.tip_radius
        } else {
            0.0
        };
        let body = export::CamBody {
            inner_radius: m(ri),
            outer_radius: m(ro),
            base_height: m(base) - lowered,
        };
        if let Err(export::ExportError::BaseTooLow {
            lowest_mm,
            theta_deg,
            min_wall_mm,
            needed_mm,
            ..
        }) = body.check_surface(&d.surface)
        {
            let f = LawError::format_number;
            return Err(invalid(
                "cam_body.base_height_mm",
                format!(
                    "{} mm is too low: the cam face comes down to {} mm above the bottom of the ring at θ = {}°, and the ring must be at least {} mm thick everywhere; use a base height of at least {} mm",
                    show(base),
                    f(lowest_mm),
                    LawError::format_theta(theta_deg),
                    f(min_wall_mm),
                    f(needed_mm + lowered * 1000.0)
                ),
            ));
        }
        Ok(Some(ExportSettings {
            inner_radius: m(ri),
            outer_radius: m(ro),
            base_height: m(base),
            // the bounds agree with the export's up to the last bit of the conversion
            chordal_tolerance: m(tol).max(export::stl::MIN_TOLERANCE),
            wire_radius: m(wire),
            spark_gap: m(gap),
            table_step: step.to_radians().max(export::toolpath::MIN_STEP),
        }))
    }

    /// The optimisation problem of `[optimize]` and `[limits]`, if asked.
    fn problem(&self, d: &Design) -> Result<Option<optimizer::Problem>, Invalid> {
        let Some(o) = &self.optimize else {
            return Ok(None);
        };
        let l = self
            .limits
            .as_ref()
            .ok_or_else(|| invalid("optimize", "needs a [limits] section"))?;
        let objective = match o.objective.as_str() {
            "asymmetry" => optimizer::Objective::Asymmetry,
            "ideal-thrust" => optimizer::Objective::IdealThrust,
            "viscoelastic-thrust" => optimizer::Objective::ViscoelasticThrust,
            "min-ripple" => optimizer::Objective::MinRipple,
            "min-peak-torque" => optimizer::Objective::MinPeakTorque,
            other => {
                return Err(invalid(
                    "optimize.objective",
                    format!(
                        "unknown objective \"{other}\": expected asymmetry, ideal-thrust, viscoelastic-thrust, min-ripple or min-peak-torque"
                    ),
                ));
            }
        };
        let family = match o.family.as_str() {
            "oscar" => optimizer::Family::Oscar,
            "fall-chain" => {
                if !(2..=12).contains(&o.fall_segments) {
                    return Err(invalid(
                        "optimize.fall_segments",
                        format!("{} must lie in 2..=12", o.fall_segments),
                    ));
                }
                optimizer::Family::FallChain {
                    segments: o.fall_segments as usize,
                }
            }
            other => {
                return Err(invalid(
                    "optimize.family",
                    format!("unknown family \"{other}\": expected oscar or fall-chain"),
                ));
            }
        };
        let jumps: Vec<i64> = match &o.jumps {
            None => vec![1, 2, 3],
            Some(JumpsSpec::One(k)) => vec![*k],
            Some(JumpsSpec::Many(v)) => v.clone(),
        };
        if jumps.is_empty() || jumps.iter().any(|&k| !(1..=MAX_JUMPS as i64).contains(&k)) {
            return Err(invalid(
                "optimize.jumps",
                format!("{jumps:?}: give jump counts from 1 to {MAX_JUMPS}"),
            ));
        }
        let (smin, smax) = match (l.stroke_mm, l.stroke_min_mm, l.stroke_max_mm) {
            (Some(s), None, None) => (positive("limits.stroke_mm", s, "mm")?, s),
            (None, Some(a), Some(b)) => {
                let a = positive("limits.stroke_min_mm", a, "mm")?;
                let b = positive("limits.stroke_max_mm", b, "mm")?;
                if b < a {
                    return Err(invalid(
                        "limits.stroke_max_mm",
                        format!(
                            "{} mm must not be below stroke_min_mm = {} mm",
                            show(b),
                            show(a)
                        ),
                    ));
                }
                (a, b)
            }
            _ => {
                return Err(invalid(
                    "limits",
                    "give either stroke_mm, or both stroke_min_mm and stroke_max_mm",
                ));
            }
        };
        let angle = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 && v < 90.0 {
                Ok(v.to_radians())
            } else {
                Err(invalid(
                    key,
                    format!("{}° must lie strictly between 0 and 90", show(v)),
                ))
            }
        };
        let max_fall = angle("limits.max_fall_angle_deg", l.max_fall_angle_deg)?;
        let max_rise = angle("limits.max_rise_angle_deg", l.max_rise_angle_deg)?;
        let min_blend = m(finite_at_least(
            "limits.min_blend_mm",
            l.min_blend_mm,
            0.0,
            "mm",
        )?);
        let w = finite_at_least("limits.min_dwell_fraction", l.min_dwell_fraction, 0.0, "")?;
        if w >= 1.0 {
            return Err(invalid(
                "limits.min_dwell_fraction",
                format!("{} must be below 1", show(w)),
            ));
        }
        let preload0 = d.loads.map_or(0.0, |x| x.preload);
        let pmin = finite_at_least(
            "limits.preload_min_n",
            l.preload_min_n.unwrap_or(preload0),
            0.0,
            "N",
        )?;
        let pmax = finite_at_least(
            "limits.preload_max_n",
            l.preload_max_n.unwrap_or(pmin.max(preload0)),
            0.0,
            "N",
        )?;
        if pmax < pmin {
            return Err(invalid(
                "limits.preload_max_n",
                format!(
                    "{} N must not be below preload_min_n = {} N",
                    show(pmax),
                    show(pmin)
                ),
            ));
        }
        let rpm = l.speed_rpm.unwrap_or(d.speed_rpm);
        if !(rpm.is_finite() && rpm > 0.0 && rpm <= 100_000.0) {
            return Err(invalid(
                "limits.speed_rpm",
                format!("{} rpm must lie in (0, 100000]", show(rpm)),
            ));
        }
        let omega = rpm * std::f64::consts::TAU / 60.0;
        let torque = match l.max_motor_torque_mnm {
            Some(t) => Some(positive("limits.max_motor_torque_mnm", t, "mN·m")? / 1000.0),
            None => d.motor.map(|mo| mo.available(omega)),
        };
        let ripple = match l.max_ripple_cv {
            Some(v) => Some(positive("limits.max_ripple_cv", v, "")?),
            None => None,
        };
        let margin = match l.min_separation_margin_n {
            Some(v) if v.is_finite() => Some(v),
            Some(v) => {
                return Err(invalid(
                    "limits.min_separation_margin_n",
                    format!("{} N must be finite", show(v)),
                ));
            }
            None => None,
        };
        let needs_spring = torque.is_some()
            || margin.is_some()
            || objective == optimizer::Objective::MinPeakTorque;
        if needs_spring && d.loads.is_none() {
            return Err(invalid(
                "limits",
                "the torque and separation limits need a [spring] section",
            ));
        }
        let loads = d.loads.unwrap_or(camdesign::SliderLoads {
            mass: 0.0,
            spring_rate: 0.0,
            preload: 0.0,
            wall_friction: d.friction_limit,
            guide_friction: 0.0,
            contact_friction: 0.0,
        });
        Ok(Some(optimizer::Problem {
            capsule: optimizer::Capsule {
                sliders: d.sliders,
                pitch_radius: d.pitch_radius,
                inner_radius: d.inner_radius,
                tip_radius: d.tip_radius,
                loads,
                bearing_loss: d.bearing_loss,
                wall_loss: d.loss,
                omega,
                wall: d.wall_params(),
            },
            limits: optimizer::Limits {
                stroke_min: m(smin),
                stroke_max: m(smax),
                max_fall_angle: max_fall,
                max_rise_angle: max_rise,
                min_blend,
                min_dwell_fraction: w,
                preload_min: pmin,
                preload_max: pmax,
                max_motor_torque: torque,
                max_ripple_cv: ripple,
                min_separation_margin: margin,
            },
            objective,
            family,
            jumps: jumps.into_iter().map(|k| k as u32).collect(),
        }))
    }
}

impl LawSection {
    fn reject_keys(&self, family: &str, keys: &[(&str, bool)]) -> Result<(), Invalid> {
        if let Some((k, _)) = keys.iter().find(|(_, present)| *present) {
            return Err(invalid(
                format!("law.{k}"),
                format!("is not a key of family \"{family}\""),
            ));
        }
        Ok(())
    }

    fn build(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        match self.family {
            Family::Oscar => self.build_oscar(pitch_radius),
            Family::Polyline => self.build_polyline(pitch_radius),
        }
    }

    fn build_oscar(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        self.reject_keys(
            "oscar",
            &[
                ("points", self.points.is_some()),
                ("blends_mm", self.blends_mm.is_some()),
            ],
        )?;
        let jumps = self
            .jumps
            .ok_or_else(|| invalid("law.jumps", "is required for family \"oscar\""))?;
        if jumps < 1 || jumps > MAX_JUMPS as i64 {
            return Err(invalid(
                "law.jumps",
                format!("{jumps} must be an integer from 1 to {MAX_JUMPS}"),
            ));
        }
        let stroke = positive(
            "law.stroke_mm",
            self.stroke_mm
                .ok_or_else(|| invalid("law.stroke_mm", "is required for family \"oscar\""))?,
            "mm",
        )?;
        let per = 1.0 / jumps as f64;
        let a = self
            .advance_fraction
            .ok_or_else(|| invalid("law.advance_fraction", "is required for family \"oscar\""))?;
        if !(a.is_finite() && a > 0.0 && a < per) {
            return Err(invalid(
                "law.advance_fraction",
                format!(
                    "{} must lie strictly between 0 and 1/jumps = {per:.6} of a revolution",
                    show(a)
                ),
            ));
        }
        let w = finite_at_least(
            "law.dwell_fraction",
            self.dwell_fraction.unwrap_or(0.0),
            0.0,
            "",
        )?;
        if a + w >= per {
            return Err(invalid(
                "law.dwell_fraction",
                format!(
                    "{}: advance + dwell = {} leaves no rise in a jump of 1/jumps = {per:.6} revolution",
                    show(w),
                    LawError::format_number(a + w)
                ),
            ));
        }
        let blend = finite_at_least("law.blend_mm", self.blend_mm.unwrap_or(0.0), 0.0, "mm")?;
        let p = OscarParams {
            jumps: jumps as u32,
            stroke: m(stroke),
            advance_fraction: a,
            dwell_fraction: w,
            blend: m(blend),
        };
        let law =
            camdesign::oscar(pitch_radius, &p).map_err(|e| law_error(e, "law.blend_mm", None))?;
        Ok((law, LawKind::Oscar(p)))
    }

    fn build_polyline(&self, pitch_radius: f64) -> Result<(CamLaw, LawKind), Invalid> {
        self.reject_keys(
            "polyline",
            &[
                ("jumps", self.jumps.is_some()),
                ("stroke_mm", self.stroke_mm.is_some()),
                ("advance_fraction", self.advance_fraction.is_some()),
                ("dwell_fraction", self.dwell_fraction.is_some()),
            ],
        )?;
        let pts = self
            .points
            .as_ref()
            .ok_or_else(|| invalid("law.points", "is required for family \"polyline\""))?;
        if pts.len() < 2 || pts.len() > MAX_CORNERS {
            return Err(invalid(
                "law.points",
                format!(
                    "has {} corners; a closed polyline needs 2 to {MAX_CORNERS}",
                    pts.len()
                ),
            ));
        }
        if let Some(i) = pts.iter().position(|p| p.len() != 2) {
            return Err(invalid(
                format!("law.points[{i}]"),
                format!(
                    "corner {i} has {} number{}: a corner is two numbers, [θ in degrees, h in mm]",
                    pts[i].len(),
                    if pts[i].len() == 1 { "" } else { "s" }
                ),
            ));
        }
        let blends: Vec<f64> = match (&self.blend_mm, &self.blends_mm) {
            (Some(_), Some(_)) => {
                return Err(invalid(
                    "law.blends_mm",
                    "give either blend_mm or blends_mm, not both",
                ));
            }
            (Some(b), None) => vec![finite_at_least("law.blend_mm", *b, 0.0, "mm")?; pts.len()],
            (None, Some(v)) => {
                if v.len() != pts.len() {
                    return Err(invalid(
                        "law.blends_mm",
                        format!(
                            "has {} radii but law.points has {} corners: give one per corner",
                            v.len(),
                            pts.len()
                        ),
                    ));
                }
                v.iter()
                    .enumerate()
                    .map(|(i, &b)| finite_at_least(&format!("law.blends_mm[{i}]"), b, 0.0, "mm"))
                    .collect::<Result<_, _>>()?
            }
            (None, None) => vec![0.0; pts.len()],
        };
        if let Some(i) = pts.iter().position(|p| p[1] > MAX_LENGTH_MM) {
            return Err(invalid(
                format!("law.points[{i}]"),
                format!(
                    "h = {} mm is beyond the sanity limit of {MAX_LENGTH_MM} mm",
                    pts[i][1]
                ),
            ));
        }
        let corners: Vec<(f64, f64)> = pts.iter().map(|p| (p[0].to_radians(), m(p[1]))).collect();
        let fillets: Vec<f64> = blends.iter().map(|&b| m(b)).collect();
        let blend_key = if self.blends_mm.is_some() {
            "law.blends_mm"
        } else {
            "law.blend_mm"
        };
        let law = camdesign::polyline(pitch_radius, &corners, &fillets)
            .map_err(|e| law_error(e, blend_key, Some("law.points")))?;
        Ok((law, LawKind::Polyline { corners: pts.len() }))
    }
}

/// Attaches a builder error to the spec key it comes from.
fn law_error(e: LawError, blend_key: &str, points_key: Option<&str>) -> Invalid {
    let key = match (&e, points_key) {
        (
            LawError::FilletTooLarge {
                first,
                second,
                first_radius_mm,
                ..
            },
            _,
        ) => {
            if blend_key.ends_with("blends_mm") {
                let c = if *first_radius_mm > 0.0 {
                    first
                } else {
                    second
                };
                format!("{blend_key}[{c}]")
            } else {
                blend_key.to_string()
            }
        }
        (LawError::BadCorner { corner, .. }, Some(p)) => format!("{p}[{corner}]"),
        (_, Some(p)) => p.to_string(),
        (_, None) => "law".to_string(),
    };
    invalid(key, e.to_string())
}

/// Reads, parses and validates a spec file.
pub fn load(path: &Path) -> Result<Design, SpecError> {
    let src = std::fs::read_to_string(path).map_err(|e| SpecError {
        file: path.to_path_buf(),
        at: None,
        key: None,
        message: format!("cannot read the spec: {e}"),
    })?;
    let stem = path.file_stem().map_or_else(
        || "design".to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    parse(path, &src, &stem)
}

/// Parses and validates spec text (`path` only names it in messages).
pub fn parse(path: &Path, src: &str, stem: &str) -> Result<Design, SpecError> {
    let spec: SpecFile = toml::from_str(src).map_err(|e| toml_error(path, src, &e))?;
    spec.validate(stem).map_err(|inv| SpecError {
        file: path.to_path_buf(),
        at: Some(locate(src, &inv.key)),
        key: Some(inv.key),
        message: inv.rule,
    })
}

/// A TOML or serde error of the spec, with its position and, wherever the span or the
/// message tells it, the key: a duplicated key or section is read from the text at the span
/// (the document does not parse, so no key path is known), and a missing field is named as
/// the key it is (`capsule.pitch_radius_mm`, or the section `capsule`).
fn toml_error(path: &Path, src: &str, e: &toml::de::Error) -> SpecError {
    let span = e.span();
    let message = e.message().trim();
    let mut at = span.as_ref().map(|s| line_col(src, s.start));
    let parent = span
        .as_ref()
        .map(|s| path_at(src, s))
        .filter(|p| !p.is_empty())
        .map(|p| path_string(&p));
    let (key, message) = if message == "duplicate key"
        && let Some(dup) = span.as_ref().and_then(|s| duplicate_at(src, s.start))
    {
        let first = dup
            .first_line
            .map_or(String::new(), |l| format!(" (first at line {l})"));
        let message = if dup.section {
            format!(
                "duplicate section: [{}] is given a second time here{first}; give each section once",
                dup.key
            )
        } else {
            format!("duplicate key: it is given a second time here{first}; give each key once")
        };
        (Some(dup.key), message)
    } else if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        // a field missing from the document itself comes with the empty span 0..0; one
        // missing from a table, with the span of the table's header
        let root = span.as_ref().is_none_or(|s| s.is_empty());
        match parent.filter(|_| !root) {
            Some(p) => (
                Some(format!("{p}.{field}")),
                format!("is required in [{p}] but missing"),
            ),
            None => {
                at = Some(locate(src, field));
                (
                    Some(field.to_string()),
                    format!("the [{field}] section is required but missing: add it"),
                )
            }
        }
    } else if parent.is_some() {
        (parent, message.to_string())
    } else {
        (None, format!("invalid TOML: {message}"))
    };
    SpecError {
        file: path.to_path_buf(),
        at: at.or_else(|| Some(line_col(src, src.len()))),
        key,
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const K1: &str = r#"
name = "t"
[capsule]
sliders = 12
pitch_radius_mm = 10.0
contact_inner_radius_mm = 9.0
[law]
family = "oscar"
jumps = 1
stroke_mm = 10.0
advance_fraction = 0.085
dwell_fraction = 0.005714
"#;

    fn err(src: &str) -> SpecError {
        parse(Path::new("s.toml"), src, "s").unwrap_err()
    }

    #[test]
    fn spec_parses_and_converts_units() {
        let d = parse(Path::new("s.toml"), K1, "s").unwrap();
        assert_eq!(d.sliders, 12);
        assert_eq!(d.pitch_radius, 0.01);
        assert_eq!(d.inner_radius, 0.009);
        assert_eq!(d.outer_radius, 0.01);
        assert!((d.law.stroke() - 0.01).abs() < 1e-15);
        assert_eq!(d.friction_limit, 0.14);
    }

    #[test]
    fn spec_range_errors_name_line_and_key() {
        let e = err(&K1.replace("advance_fraction = 0.085", "advance_fraction = 1.2"));
        assert_eq!(e.key.as_deref(), Some("law.advance_fraction"));
        assert_eq!(e.at, Some((11, 1)));
        let e = err(&K1.replace("sliders = 12", "sliders = 0"));
        assert_eq!(e.key.as_deref(), Some("capsule.sliders"));
        assert_eq!(e.at, Some((4, 1)));
    }

    #[test]
    fn spec_serde_errors_name_key() {
        let e = err(&K1.replace("sliders = 12", "sliders = 12\nslidres = 3"));
        assert_eq!(e.key.as_deref(), Some("capsule.slidres"));
        assert_eq!(e.at.unwrap().0, 5);
        assert!(e.message.contains("unknown field"), "{}", e.message);
        let e = err(&K1.replace("stroke_mm = 10.0", "stroke_mm = \"ten\""));
        assert_eq!(e.key.as_deref(), Some("law.stroke_mm"));
        let e = err(&K1.replace("[law]", "[law"));
        assert!(e.at.is_some());
    }

    proptest! {
        #![proptest_config(proptest::test_runner::Config::with_cases(400))]
        /// Any number in any numeric slot, or any line deleted: an answer, never a panic.
        #[test]
        fn spec_never_panics_on_mutated_numbers(
            slot in 0usize..8,
            value in prop_oneof![
                any::<f64>().prop_map(|v| format!("{v:?}")),
                (-1_000_000i64..1_000_000).prop_map(|v| v.to_string()),
                Just("nan".to_string()),
                Just("-inf".to_string()),
                Just("1e308".to_string()),
                "[a-z\\[\\]\"=., 0-9]{0,12}",
            ],
            drop_line in 0usize..20,
        ) {
            let numbers = ["12", "10.0", "9.0", "1", "10.0", "0.085", "0.005714", "0.0"];
            let keys = ["sliders", "pitch_radius_mm", "contact_inner_radius_mm", "jumps", "stroke_mm",
                "advance_fraction", "dwell_fraction", "blend_mm"];
            let mut src = K1.to_string() + "blend_mm = 0.0\n";
            let from = format!("{} = {}", keys[slot], numbers[slot]);
            src = src.replace(&from, &format!("{} = {value}", keys[slot]));
            let dropped: Vec<&str> = src.lines().enumerate().filter(|(i, _)| *i != drop_line).map(|(_, l)| l).collect();
            for text in [src.clone(), dropped.join("\n")] {
                if let Err(e) = parse(Path::new("s.toml"), &text, "s") {
                    prop_assert!(!e.message.is_empty());
                    prop_assert!(e.at.is_some(), "no line for {e} in\n{text}");
                }
            }
        }
    }

    const BODY: &str =
        "[cam_body]\ninner_radius_mm = 6.0\nouter_radius_mm = 12.0\nbase_height_mm = 4.0\n";

    #[test]
    fn spec_export_settings_are_checked_at_load_in_spec_units() {
        let with = |extra: &str| format!("{K1}{BODY}{extra}");
        let d = parse(Path::new("s.toml"), &with(""), "s").unwrap();
        let ex = d.export.unwrap();
        assert_eq!(ex.table_step, 0.5f64.to_radians());
        // the bounds pass the export's own checks
        let src = with("[export]\ntable_step_deg = 0.001\nchordal_tolerance_mm = 0.0001\n");
        let ex = parse(Path::new("s.toml"), &src, "s")
            .unwrap()
            .export
            .unwrap();
        assert!(ex.table_step >= export::toolpath::MIN_STEP);
        assert!(ex.chordal_tolerance >= export::stl::MIN_TOLERANCE);
        let e = err(&with("[export]\ntable_step_deg = 0.0005\n"));
        assert_eq!(e.key.as_deref(), Some("export.table_step_deg"));
        assert_eq!(e.at, Some((18, 1)));
        assert_eq!(e.message, "0.0005° must lie from 0.001° to 10°");
        let e = err(&with("[export]\ntable_step_deg = 10.5\n"));
        assert_eq!(e.message, "10.5° must lie from 0.001° to 10°");
        let e = err(&with("[export]\nchordal_tolerance_mm = 1e-9\n"));
        assert_eq!(e.key.as_deref(), Some("export.chordal_tolerance_mm"));
        assert!(
            e.message
                .starts_with("1e-9 mm must lie from 0.0001 mm to 1 mm ("),
            "{e}"
        );
        let e = err(&with("[export]\nchordal_tolerance_mm = 1.5\n"));
        assert_eq!(e.message, "1.5 mm must lie from 0.0001 mm to 1 mm");
        let e = err(&with("").replace("base_height_mm = 4.0", "base_height_mm = 1e-9"));
        assert_eq!(e.key.as_deref(), Some("cam_body.base_height_mm"));
        assert_eq!(e.at, Some((16, 1)));
        assert!(e.message.starts_with("1e-9 mm is too low"), "{e}");
        assert!(
            e.message
                .ends_with("use a base height of at least 0.001 mm"),
            "{e}"
        );
        // a rounded tip lowers the surface below h = 0 by its radius
        let e = err(&with("[follower]\ntip_radius_mm = 0.5\n")
            .replace("base_height_mm = 4.0", "base_height_mm = 0.4")
            .replace(
                "dwell_fraction = 0.005714",
                "dwell_fraction = 0.005714\nblend_mm = 0.5",
            ));
        assert!(e.message.contains("comes down to -0.1 mm"), "{e}");
        assert!(e.message.ends_with("at least 0.501 mm"), "{e}");
        let e = err(&with("").replace("inner_radius_mm = 6.0", "inner_radius_mm = 9.5"));
        assert_eq!(e.key.as_deref(), Some("cam_body.inner_radius_mm"));
        assert_eq!(
            e.message,
            "9.5 mm: the bore must not cut into the sliders' contact footprint 9–10 mm"
        );
        let e = err(&with("").replace("outer_radius_mm = 12.0", "outer_radius_mm = 9.8"));
        assert_eq!(e.key.as_deref(), Some("cam_body.outer_radius_mm"));
    }

    #[test]
    fn spec_toml_errors_name_the_key() {
        let e = err(&K1.replace("sliders = 12", "sliders = 12\nsliders = 13"));
        assert_eq!(e.key.as_deref(), Some("capsule.sliders"));
        assert_eq!(e.at, Some((5, 1)));
        assert_eq!(
            e.message,
            "duplicate key: it is given a second time here (first at line 4); give each key once"
        );
        let e = err(&format!("{K1}[capsule]\nsliders = 3\n"));
        assert_eq!(e.key.as_deref(), Some("capsule"));
        assert_eq!(e.at, Some((13, 2)));
        assert!(e.message.starts_with("duplicate section: [capsule]"), "{e}");
        let e = err("");
        assert_eq!(e.key.as_deref(), Some("capsule"));
        assert_eq!(e.at, Some((1, 1)));
        assert_eq!(
            e.message,
            "the [capsule] section is required but missing: add it"
        );
        let e = err(&K1.replace("pitch_radius_mm = 10.0\n", ""));
        assert_eq!(e.key.as_deref(), Some("capsule.pitch_radius_mm"));
        assert_eq!(e.message, "is required in [capsule] but missing");
    }

    #[test]
    fn spec_numbers_in_messages_are_readable() {
        assert_eq!(show(1e-9), "1e-9");
        assert_eq!(show(1e308), "1e308");
        assert_eq!(show(0.5), "0.5");
        assert_eq!(show(-9.0), "-9");
        assert_eq!(show(0.0), "0");
        let e = err(&K1.replace("stroke_mm = 10.0", "stroke_mm = 1e308"));
        assert_eq!(e.message, "1e308 mm is beyond the sanity limit of 1000 mm");
    }

    #[test]
    fn spec_at_key_locates_or_points_at_the_end() {
        let dir = std::env::temp_dir().join(format!("camforge-at-key-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("s.toml");
        std::fs::write(&f, K1).unwrap();
        let e = SpecError::at_key(&f, "law.stroke_mm", "x");
        assert_eq!(e.at, Some((10, 1)));
        let e = SpecError::at_key(&f, "spring", "x");
        assert_eq!(e.at, Some((13, 1)));
        let e = SpecError::at_key(&dir.join("missing.toml"), "spring", "x");
        assert_eq!(e.at, None);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn spec_polyline_corners_are_two_numbers() {
        let poly = K1
            .replace(
                "jumps = 1\nstroke_mm = 10.0\nadvance_fraction = 0.085\ndwell_fraction = 0.005714\n",
                "points = [[0.0, 0.0, 1.0], [300.0, 10.0], [330.0, 0.0]]\n",
            )
            .replace("family = \"oscar\"", "family = \"polyline\"");
        let e = err(&poly);
        assert_eq!(e.key.as_deref(), Some("law.points[0]"));
        assert_eq!(e.at, Some((9, 11)));
        assert_eq!(
            e.message,
            "corner 0 has 3 numbers: a corner is two numbers, [θ in degrees, h in mm]"
        );
        let e = err(&poly.replace("[0.0, 0.0, 1.0], [300.0, 10.0]", "[0.0, 0.0], [300.0]"));
        assert_eq!(e.key.as_deref(), Some("law.points[1]"));
        assert!(e.message.starts_with("corner 1 has 1 number:"), "{e}");
    }

    #[test]
    fn spec_polyline_and_family_keys() {
        let poly = K1.replace(
            "jumps = 1\nstroke_mm = 10.0\nadvance_fraction = 0.085\ndwell_fraction = 0.005714\n",
            "points = [[0.0, 0.0], [300.0, 10.0], [330.0, 0.0]]\nblends_mm = [0.0, 0.3, 0.2]\n",
        )
        .replace("family = \"oscar\"", "family = \"polyline\"");
        let d = parse(Path::new("s.toml"), &poly, "s").unwrap();
        assert!(matches!(d.law_kind, LawKind::Polyline { corners: 3 }));
        let e = err(&poly.replace(
            "blends_mm = [0.0, 0.3, 0.2]",
            "blends_mm = [0.0, 30.0, 0.2]",
        ));
        assert_eq!(e.key.as_deref(), Some("law.blends_mm[1]"));
        let e = err(&poly.replace("[300.0, 10.0]", "[300.0, -1.0]"));
        assert_eq!(e.key.as_deref(), Some("law.points[1]"));
        let e = err(&K1.replace("jumps = 1", "jumps = 1\npoints = [[0.0, 0.0], [1.0, 1.0]]"));
        assert_eq!(e.key.as_deref(), Some("law.points"));
        assert!(e.message.contains("not a key of family"));
    }
}
