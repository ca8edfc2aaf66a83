//! The command line's arguments (clap), with the value enums of the flags that pick one of a
//! few names.

use std::path::PathBuf;

use camforge::pipeline::ParetoLimit;
use capsule::stickslip::{TargetSign, WallModel};
use capsule::tissue::ForceConvention;

/// Options of `camforge design` and `camforge export`.
#[derive(Debug, clap::Args)]
pub struct DesignArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Output directory (created; must not exist unless `--force`).
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
}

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

/// Options of `camforge simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Wall model: `paper` (Algorithm 1, literally) or `kv-coulomb` (well posed).
    #[arg(long, value_enum, default_value_t = Model::Paper)]
    pub model: Model,
    /// Cam speed, rpm (default: `[drive] speed_rpm`).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Time steps per revolution to start from (sliders × steps at most 4 000 000): a run
    /// that settles is checked at twice the steps and, when the two means differ, the steps
    /// are doubled until two successive runs agree (within the same cap); the JSON's
    /// `steps_per_rev` is the count used. With `--no-refine`, the one count run.
    #[arg(long, default_value_t = 3600, value_parser = clap::value_parser!(u32).range(12..=1_000_000))]
    pub steps_per_rev: u32,
    /// Run Algorithm 1 literally at `--steps-per-rev`: no step check and no refinement (the
    /// result may depend on the step).
    #[arg(long)]
    pub no_refine: bool,
    /// Reading of Algorithm 1's `sign(v_wall(i))`: `slider-velocity` (default),
    /// `previous-wall-velocity` or `relative-velocity`.
    #[arg(long, value_enum, default_value_t = Target::SliderVelocity)]
    pub target_sign: Target,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the last revolution (θ, t, per-slider forces, sums) as CSV (streamed).
    #[arg(long)]
    pub trace: Option<PathBuf>,
}

/// Options of `camforge locomote`.
#[derive(Debug, clap::Args)]
pub struct LocomoteArgs {
    /// The TOML spec file.
    pub spec: PathBuf,
    /// Constant load on the capsule, N (default: `[load]` drag plus tether; the viscous drag
    /// is kept).
    #[arg(long)]
    pub load_n: Option<f64>,
    /// Points of the speed–load curve from 0 to the stall load (2 to 200; default none).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..=200))]
    pub curve: Option<u32>,
    /// Find the cam speed at which the capsule moves at this speed, mm/s.
    #[arg(long)]
    pub target_mm_s: Option<f64>,
    /// Length to travel for the time reported, mm (the paper's colon: 1600).
    #[arg(long, default_value_t = 1600.0)]
    pub length_mm: f64,
    /// Cam speed, rpm (default: `[drive] speed_rpm`).
    #[arg(long)]
    pub rpm: Option<f64>,
    /// Time steps per revolution to start the step check from (as `simulate`'s).
    #[arg(long, default_value_t = 3600, value_parser = clap::value_parser!(u32).range(12..=1_000_000))]
    pub steps_per_rev: u32,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `camforge optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    /// The TOML spec file (with `[optimize]` and `[limits]`).
    pub spec: PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the optimum as a complete spec (`family = "polyline"`) that `analyze` reproduces.
    #[arg(long)]
    pub emit_spec: Option<PathBuf>,
    /// Sweep one limit from the unconstrained optimum's value down and write the front
    /// (objective against the limit) as CSV: `ripple` (`max_ripple_cv`), `torque`
    /// (`max_motor_torque_mnm`) or `rocking` (`max_rocking_moment_mnm`, exact).
    #[arg(long, value_enum)]
    pub pareto: Option<Pareto>,
    /// Points of the Pareto front (with `--pareto`).
    #[arg(long, default_value_t = 8, requires = "pareto", value_parser = clap::value_parser!(u32).range(2..=200))]
    pub points: u32,
    /// Write the Pareto CSV here (atomically) instead of standard output (with `--pareto`).
    #[arg(long, requires = "pareto")]
    pub out: Option<PathBuf>,
}

/// Options of `camforge fit-tissue`.
#[derive(Debug, clap::Args)]
pub struct FitTissueArgs {
    /// The recording: CSV with header `time_s,slider_displacement_m,force_n`.
    pub recording: PathBuf,
    /// Sign of the recorded force: `auto` (default), `wall-force` (+mu_k N while retracting)
    /// or `traction` (the paper's sign).
    #[arg(long, value_enum, default_value_t = Convention::Auto)]
    pub convention: Convention,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Which map.
#[derive(Debug, clap::Subcommand)]
pub enum SweepKind {
    /// Mean normalised thrust over the (d_ret, d_adv) triangle (paper Fig. 5a).
    DutyMap(SweepArgs),
    /// Ripple cv over Δd (no dwell) × k × n (paper Fig. 5b); `--full-grid` sweeps the whole
    /// (d_ret, d_adv) triangle instead.
    Ripple(RippleArgs),
}

/// Common sweep options.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {
    /// Grid points per axis.
    #[arg(long, default_value_t = 101, value_parser = clap::value_parser!(u32).range(2..=2001))]
    pub grid: u32,
    /// Jump counts k (1 to 360): a list such as `1,2,3` or a range `1..3`.
    #[arg(long, default_value = "1,2,3")]
    pub jumps: String,
    /// Slider counts n (1 to 1000): a list such as `5,12` or a range `3..24`.
    #[arg(long, default_value = "12")]
    pub sliders: String,
    /// Write the CSV here (streamed to a temporary file, renamed when complete) instead of
    /// standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the heat map as SVG (the first k and n of the sweep).
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// Ripple sweep options.
#[derive(Debug, clap::Args)]
pub struct RippleArgs {
    /// Common options.
    #[command(flatten)]
    pub common: SweepArgs,
    /// Sweep the whole (d_ret, d_adv) triangle, not only the dwell-free line.
    #[arg(long)]
    pub full_grid: bool,
}

/// `--model`: the wall model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// The paper's Algorithm 1, literally.
    Paper,
    /// Kelvin–Voigt wall with Coulomb friction (well posed).
    KvCoulomb,
}

impl From<Model> for WallModel {
    fn from(m: Model) -> WallModel {
        match m {
            Model::Paper => WallModel::Paper,
            Model::KvCoulomb => WallModel::KvCoulomb,
        }
    }
}

/// `--target-sign`: the reading of Algorithm 1's `sign(v_wall(i))`.
// the value names are the documented `--target-sign` values, all velocities
#[allow(clippy::enum_variant_names)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// The slider's velocity.
    SliderVelocity,
    /// The wall's velocity of the previous step.
    PreviousWallVelocity,
    /// The slider's velocity relative to the wall.
    RelativeVelocity,
}

impl From<Target> for TargetSign {
    fn from(t: Target) -> TargetSign {
        match t {
            Target::SliderVelocity => TargetSign::SliderVelocity,
            Target::PreviousWallVelocity => TargetSign::PreviousWallVelocity,
            Target::RelativeVelocity => TargetSign::RelativeVelocity,
        }
    }
}

/// `--pareto`: the limit a Pareto front sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Pareto {
    /// `max_ripple_cv`.
    Ripple,
    /// `max_motor_torque_mnm`.
    Torque,
    /// `max_rocking_moment_mnm` (the sliders' rocking moment, exact).
    Rocking,
}

impl From<Pareto> for ParetoLimit {
    fn from(p: Pareto) -> ParetoLimit {
        match p {
            Pareto::Ripple => ParetoLimit::Ripple,
            Pareto::Torque => ParetoLimit::Torque,
            Pareto::Rocking => ParetoLimit::Rocking,
        }
    }
}

/// `--convention`: the sign of the recorded force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Convention {
    /// Decided from the recording.
    Auto,
    /// `+mu_k N` while retracting.
    WallForce,
    /// The paper's sign.
    Traction,
}

impl From<Convention> for ForceConvention {
    fn from(c: Convention) -> ForceConvention {
        match c {
            Convention::Auto => ForceConvention::Auto,
            Convention::WallForce => ForceConvention::WallForce,
            Convention::Traction => ForceConvention::Traction,
        }
    }
}
