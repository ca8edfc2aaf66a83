//! The JSON of `camforge optimize` (`optimize.json` of `design`): keys are a contract.

use serde::Serialize;

/// The optimum's law in spec units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LawOut {
    /// Always `polyline`.
    pub family: &'static str,
    /// Corners `[theta_deg, h_mm]`.
    pub points: Vec<[f64; 2]>,
    /// One fillet radius per corner, mm.
    pub blends_mm: Vec<f64>,
    /// The motion law of each piece (piece `i` from corner `i` to corner `i + 1`, the last
    /// closing to 360°): `line` for lines and fillets, else the smooth law's name.
    pub laws: Vec<&'static str>,
}

/// A binding limit.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct BindingOut {
    /// Spec key.
    pub limit: String,
    /// `d objective / d limit value` per unit of the key (null when it could not be measured).
    pub gain_per_unit: Option<f64>,
    /// `dual` or `finite-difference`.
    pub source: &'static str,
}

/// A verification check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckOut {
    /// Spec key.
    pub limit: String,
    /// The design's value.
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// Tolerance of the comparison.
    pub tolerance: f64,
    /// Whether it holds.
    pub ok: bool,
}

/// One jump count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PerJumps {
    /// k.
    pub jumps: u32,
    /// `optimal`, `infeasible` or `no-verified-design`.
    pub status: &'static str,
    /// Objective value.
    pub value: Option<f64>,
    /// Duty asymmetry.
    pub asymmetry: Option<f64>,
    /// Why not, when not.
    pub message: Option<String>,
    /// Outer-search evaluations.
    pub evaluations: usize,
    /// Why the outer search stopped.
    pub termination: String,
    /// True when the outer search converged; false when it stopped at its iteration budget
    /// (the design is still verified, but a better one may exist).
    pub search_converged: bool,
}

/// The `optimize --json` report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimizeReport {
    /// `optimal` or `infeasible`.
    pub status: OptimizeStatus,
    /// Objective name.
    pub objective: &'static str,
    /// Best value.
    pub value: Option<f64>,
    /// Its jump count.
    pub jumps: Option<u32>,
    /// Its duty asymmetry.
    pub asymmetry: Option<f64>,
    /// Its law.
    pub law: Option<LawOut>,
    /// Its preload, N.
    pub preload_n: Option<f64>,
    /// Binding limits.
    pub binding: Vec<BindingOut>,
    /// Whether every check holds.
    pub verified: bool,
    /// The checks.
    pub checks: Vec<CheckOut>,
    /// Every jump count.
    pub per_jumps: Vec<PerJumps>,
}

/// Whether the optimiser found a verified design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OptimizeStatus {
    /// A verified optimum for at least one jump count.
    Optimal,
    /// No jump count has one.
    Infeasible,
}

impl OptimizeStatus {
    /// `optimal` or `infeasible`.
    pub fn as_str(self) -> &'static str {
        match self {
            OptimizeStatus::Optimal => "optimal",
            OptimizeStatus::Infeasible => "infeasible",
        }
    }
}
