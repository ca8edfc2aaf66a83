//! The verification table: each limit of the design, its value, its bound and the verdict.

use crate::json::{BindingOut, OptimizeReport};

/// How a value must relate to its bound.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Relation {
    /// `value ≤ bound`.
    #[default]
    AtMost,
    /// `value ≥ bound`.
    AtLeast,
    /// `value = bound` (within the checker's tolerance).
    Equal,
    /// A condition without numbers (e.g. "the law builds"): value and bound are not shown.
    Condition,
}

impl Relation {
    /// The symbol: `≤`, `≥` or `=`.
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::AtMost => "≤",
            Relation::AtLeast => "≥",
            Relation::Equal => "=",
            Relation::Condition => "",
        }
    }
}

/// One verified limit. `ok` is the checker's verdict, reported as given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Check {
    /// What is limited, e.g. `steepest fall angle at r_in`.
    pub limit: String,
    /// The design's value.
    pub value: f64,
    /// The limit's bound.
    pub bound: f64,
    /// How the value must relate to the bound.
    pub relation: Relation,
    /// Unit of value and bound (`°`, `mm`, `mN·m`, or empty).
    pub unit: String,
    /// The limit holds.
    pub ok: bool,
}

impl Check {
    /// A check of the optimiser's verification (`optimize --json` `checks[]`), whose limit
    /// is a spec key of `[limits]` with value and bound in the key's unit: the relation comes
    /// from the key (`max_…` or `…_max_…` is ≤, `min_…` or `…_min_…` is ≥, `stroke_mm` is =;
    /// a key with none of these, such as `law builds (…)`, is a [`Relation::Condition`]) and
    /// the unit from its suffix (`_deg` °, `_mm` mm, `_mnm` mN·m, `_n` N).
    pub fn from_limit_key(limit: &str, value: f64, bound: f64, ok: bool) -> Check {
        let relation = if limit.starts_with("max_") || limit.contains("_max_") {
            Relation::AtMost
        } else if limit.starts_with("min_") || limit.contains("_min_") {
            Relation::AtLeast
        } else if limit == "stroke_mm" {
            Relation::Equal
        } else {
            Relation::Condition
        };
        let unit = if relation == Relation::Condition {
            ""
        } else if limit.ends_with("_deg") {
            "°"
        } else if limit.ends_with("_mm") {
            "mm"
        } else if limit.ends_with("_mnm") {
            "mN·m"
        } else if limit.ends_with("_n") {
            "N"
        } else {
            ""
        };
        Check {
            limit: limit.to_string(),
            value,
            bound,
            relation,
            unit: unit.to_string(),
            ok,
        }
    }
}

/// The verification of a design's limits.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Verification {
    /// Who checked and how, e.g. `re-analysed from scratch after optimisation`.
    pub source: String,
    /// The objective the design was optimised for (empty when it was not optimised).
    pub objective: String,
    /// The checks, in the order to show them (empty = no limits were set).
    pub checks: Vec<Check>,
    /// The limits that bind at the optimum (empty = none, or not optimised).
    pub binding: Vec<BindingOut>,
    /// How far the optimum is from the best possible: its value against the proven bound, in
    /// words (empty when it was not optimised).
    pub optimality: String,
}

impl Verification {
    /// Every check holds (true for no checks).
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.ok)
    }
}

impl Verification {
    /// The checks and binding limits of `camforge optimize`'s report.
    pub fn from_optimize(r: &OptimizeReport) -> Verification {
        Verification {
            source: format!(
                "the optimiser, re-analysing its result from scratch (status `{}`)",
                r.status.as_str()
            ),
            objective: r.objective.to_string(),
            checks: r
                .checks
                .iter()
                .map(|c| Check::from_limit_key(&c.limit, c.value, c.bound, c.ok))
                .collect(),
            binding: r.binding.clone(),
            optimality: optimality(r),
        }
    }
}

/// The optimum against its proven bound, in words.
fn optimality(r: &OptimizeReport) -> String {
    let Some(v) = r.value else {
        return String::new();
    };
    let fig = |x: f64| crate::format::fixed(x, 6);
    match (r.upper_bound.or(r.lower_bound), r.gap) {
        (Some(b), Some(g)) => format!(
            "the optimum's {} {} against a proven bound of {} over every law of the family \
             (gap {}); the bound: {}",
            r.objective,
            fig(v),
            fig(b),
            crate::format::significant(g.max(0.0)),
            r.bound_note.trim_end_matches('.')
        ),
        _ => format!(
            "the optimum's {} {}; no proven bound ({})",
            r.objective,
            fig(v),
            r.bound_note.trim_end_matches('.')
        ),
    }
}
