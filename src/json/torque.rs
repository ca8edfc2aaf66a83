//! The JSON of `camforge torque` (`torque.json` of `design`): keys are a contract.

use serde::Serialize;

/// Torque summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TorqueSummary {
    /// Exact mean motor torque (work per revolution / 2π), N·m.
    pub mean_nm: f64,
    /// Smallest motor torque (exact; negative: the springs drive the cam, its magnitude the
    /// brake torque), N·m.
    pub min_nm: f64,
    /// Where, degrees.
    pub min_at_deg: f64,
    /// Largest motor torque (exact: the peak drive with the assist), N·m.
    pub max_nm: f64,
    /// Where, degrees.
    pub max_at_deg: f64,
    /// Root mean square (exact: an integral), N·m.
    pub rms_nm: f64,
    /// Peak drive torque if the falling sliders gave nothing back (exact), N·m.
    pub peak_without_assist_nm: f64,
    /// Where, degrees.
    pub peak_without_assist_at_deg: f64,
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
    /// The gearhead's limit on its output torque, N·m; null when `[motor]` gives none.
    pub gearhead_limit_nm: Option<f64>,
    /// The largest torque the springs drive the cam with (the most negative motor torque, as a
    /// magnitude; 0 when the motor always drives), exact, N·m.
    pub brake_nm: f64,
}

/// Rocking summary: the exact amplitude of the sliders' inertial rocking moment.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RockingReport {
    /// Largest transverse moment `|Σ m a_i r_p (sin φ_i, −cos φ_i)|` of the sliders' inertial
    /// forces over a revolution, N·m, exact (proven to within `gap_nm`, independent of
    /// `--samples`); null with sharp corners (impulses); 0 without a mass.
    pub amplitude_nm: Option<f64>,
    /// Cam angle of the amplitude, degrees, in `[0, 360/n)` (it repeats every `360/n`; the
    /// first sharp corner's angle when the amplitude is null).
    pub at_deg: f64,
    /// Proven bound of the true amplitude minus `amplitude_nm`, N·m.
    pub gap_nm: f64,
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
    /// The Hertz contact stress at the speed; null without a round tip (see `contact_note`).
    pub contact: Option<super::ContactJson>,
    /// Why `contact` is null (a knife edge, a cylinder without a contact band); null with it.
    pub contact_note: Option<String>,
}
