//! The JSON of `camforge locomote` and of `design`'s `locomotion.json`: keys are a contract.

use capsule::stickslip::SteadyState;
use serde::Serialize;

/// One point of the speed–load curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    /// The constant load, N (the spec's viscous drag kept).
    pub load_n: f64,
    /// Mean speed, mm/s; null when the gait did not settle.
    pub speed_mm_s: Option<f64>,
    /// The gait settled.
    pub converged: bool,
}

/// The cam speed a target capsule speed needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetSpeed {
    /// The cam speed found, rpm (null: the gait does not move forward).
    pub rpm: Option<f64>,
    /// The speed the gait gives there, mm/s.
    pub speed_mm_s: Option<f64>,
    /// The highest cam speed at which the motor covers the peak torque demand there, rpm
    /// (null without `[motor]` and `[spring]`, or when it stalls).
    pub motor_max_rpm: Option<f64>,
    /// The motor can give the cam speed found (null when unknown).
    pub within_motor: Option<bool>,
}

/// One wall model's free capsule: numbers are null when the gait did not settle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelLocomotion {
    /// A periodic gait was reached at the load.
    pub converged: bool,
    /// How the run ended (as `simulate`'s `status`).
    pub status: SteadyState,
    /// Revolutions run.
    pub revolutions: usize,
    /// Steps per revolution of the run reported (after refinement: the finest).
    pub steps_per_rev: usize,
    /// Mean speed, mm/s.
    pub speed_mm_s: Option<f64>,
    /// Distance per revolution, mm.
    pub mm_per_rev: Option<f64>,
    /// `speed / V_kin`.
    pub speed_ratio: Option<f64>,
    /// Share of slider-time in slip.
    pub slip_fraction: Option<f64>,
    /// Finer minus coarser distance per revolution of the step check, mm (null: none ran).
    pub step_change_mm_per_rev: Option<f64>,
    /// Mechanical power, mean load × speed, mW.
    pub power_mw: Option<f64>,
    /// Power over the motor's mean power at the cam (mean torque × ω, with the ideal wall in
    /// the torque model); null without `[spring]`.
    pub efficiency: Option<f64>,
    /// Time to travel `length_mm`, min (null: it does not move forward).
    pub traverse_time_min: Option<f64>,
    /// The constant load at which the mean speed is 0, N (null when its runs did not settle).
    pub stall_load_n: Option<f64>,
    /// Half the width of the stall load's last bracket, N.
    pub stall_tolerance_n: f64,
    /// The clamped capsule's mean thrust (`simulate`), N; null when it did not settle.
    pub clamped_thrust_n: Option<f64>,
    /// Speed against constant load, from 0 to the stall load (empty without `--curve`).
    pub curve: Vec<CurvePoint>,
    /// The cam speed for `--target-mm-s` (null without it).
    pub target: Option<TargetSpeed>,
}

/// Both wall models, keyed by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocomoteModels {
    /// The Kelvin–Voigt wall with Coulomb friction.
    #[serde(rename = "kv-coulomb")]
    pub kv_coulomb: ModelLocomotion,
    /// The paper's Algorithm 1.
    pub paper: ModelLocomotion,
}

/// The `locomote --json` report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocomoteReport {
    /// Design name.
    pub name: String,
    /// The constant load, N (`--load-n`, else `[load]` drag plus tether).
    pub load_n: f64,
    /// Viscous drag, N per mm/s.
    pub viscous_n_per_mm_s: f64,
    /// The capsule's mass, g.
    pub mass_g: f64,
    /// Cam speed, rpm.
    pub rpm: f64,
    /// Kinematic distance per revolution `R / d_ret`, mm.
    pub kinematic_mm_per_rev: f64,
    /// Kinematic speed `V_kin = R f / d_ret`, mm/s.
    pub kinematic_speed_mm_s: f64,
    /// The length `traverse_time_min` is for, mm.
    pub length_mm: f64,
    /// The free capsule with each wall model.
    pub models: LocomoteModels,
}
