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
    /// `optimal`, `infeasible` (proven), `no-design-found` or `no-verified-design`.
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
    /// Space-filling starts of the global search (with the outer box's corners and centre).
    pub starts: usize,
    /// Refinement runs of the global search.
    pub refinements: usize,
    /// Proven upper bound on the objective over every law of the family with this jump count
    /// (maximised objectives; null for the minimised ones, or where none is computed).
    pub upper_bound: Option<f64>,
    /// Proven lower bound (minimised objectives; null otherwise).
    pub lower_bound: Option<f64>,
    /// `|bound − value|`: how far the design is from the best possible (null without both).
    pub gap: Option<f64>,
    /// What the bound relaxes, or why there is none.
    pub bound_note: String,
}

/// The `optimize --json` report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimizeReport {
    /// `optimal`, `infeasible` (proven for every jump count) or `no-design-found`.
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
    /// Proven upper bound on the objective over every law of the family and every jump count
    /// asked (maximised objectives; null for the minimised ones, or where none is computed).
    pub upper_bound: Option<f64>,
    /// Proven lower bound (minimised objectives; null otherwise).
    pub lower_bound: Option<f64>,
    /// `|bound − value|` of the best design (null without both).
    pub gap: Option<f64>,
    /// What the bound relaxes, or why there is none.
    pub bound_note: String,
    /// Every jump count.
    pub per_jumps: Vec<PerJumps>,
}

/// Whether the optimiser found a verified design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OptimizeStatus {
    /// A verified optimum for at least one jump count.
    Optimal,
    /// Proven: no jump count has a design that meets the limits.
    Infeasible,
    /// No jump count has a verified design, and not every one is proven infeasible.
    NoDesignFound,
}

impl OptimizeStatus {
    /// `optimal`, `infeasible` or `no-design-found`.
    pub fn as_str(self) -> &'static str {
        match self {
            OptimizeStatus::Optimal => "optimal",
            OptimizeStatus::Infeasible => "infeasible",
            OptimizeStatus::NoDesignFound => "no-design-found",
        }
    }
}
