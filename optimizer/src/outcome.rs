//! Typed outcomes of an optimisation: the status of a jump count and why each outer search
//! stopped. Strings appear only through [`JumpStatus::as_str`] and [`SearchStop::text`], for
//! the JSON and text reports.

use std::fmt;

use argmin::core::{TerminationReason, TerminationStatus};
use serde::Serialize;

/// The status of one jump count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum JumpStatus {
    /// A design met every limit and passed its verification.
    Optimal,
    /// Proven: no law of the family meets the geometric limits (the bound's infeasibility
    /// certificates cover every slope angle).
    Infeasible,
    /// The search found no design that meets every limit, and none is proven impossible.
    NoDesignFound,
    /// Designs met every limit but none of them passed its verification from scratch.
    NoVerifiedDesign,
}

impl JumpStatus {
    /// The report name: `optimal`, `infeasible`, `no-design-found` or `no-verified-design`.
    pub fn as_str(self) -> &'static str {
        match self {
            JumpStatus::Optimal => "optimal",
            JumpStatus::Infeasible => "infeasible",
            JumpStatus::NoDesignFound => "no-design-found",
            JumpStatus::NoVerifiedDesign => "no-verified-design",
        }
    }
}

impl fmt::Display for JumpStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Why one run of the outer search stopped, from argmin's termination status.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "reason", content = "detail")]
pub enum SearchStop {
    /// The simplex converged (its cost spread fell below the tolerance).
    Converged,
    /// The iteration budget ran out first (the design is still verified, but a better one
    /// may exist).
    MaxIters,
    /// A target cost was reached.
    TargetCost,
    /// Interrupted by a signal.
    Interrupted,
    /// A time limit was reached.
    Timeout,
    /// The solver stopped for its own reason.
    SolverExit(String),
    /// The executor returned without a termination status.
    NotTerminated,
    /// The search failed with an error (or could not be set up).
    Error(String),
    /// No search ran: the limits are proven infeasible.
    LpInfeasible,
}

impl SearchStop {
    /// The stop of a finished argmin run.
    pub fn from_status(status: &TerminationStatus) -> SearchStop {
        match status {
            TerminationStatus::NotTerminated => SearchStop::NotTerminated,
            TerminationStatus::Terminated(r) => match r {
                TerminationReason::SolverConverged => SearchStop::Converged,
                TerminationReason::MaxItersReached => SearchStop::MaxIters,
                TerminationReason::TargetCostReached => SearchStop::TargetCost,
                TerminationReason::Interrupt => SearchStop::Interrupted,
                TerminationReason::Timeout => SearchStop::Timeout,
                TerminationReason::SolverExit(s) => SearchStop::SolverExit(s.clone()),
            },
        }
    }

    /// True only for a converged search: an error, a budget stop or any other reason is not
    /// convergence.
    pub fn converged(&self) -> bool {
        matches!(self, SearchStop::Converged)
    }

    /// In words, for the text report.
    pub fn text(&self) -> String {
        match self {
            SearchStop::Converged => "Solver converged".into(),
            SearchStop::MaxIters => "Maximum number of iterations reached".into(),
            SearchStop::TargetCost => "Target cost value reached".into(),
            SearchStop::Interrupted => "Interrupt".into(),
            SearchStop::Timeout => "Timeout reached".into(),
            SearchStop::SolverExit(s) => s.clone(),
            SearchStop::NotTerminated => "stopped".into(),
            SearchStop::Error(e) => format!("search error: {e}"),
            SearchStop::LpInfeasible => "proven infeasible".into(),
        }
    }
}

impl fmt::Display for SearchStop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text())
    }
}

/// True when at least one search ran and every one converged.
pub fn all_converged(stops: &[SearchStop]) -> bool {
    !stops.is_empty() && stops.iter().all(SearchStop::converged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_converged_status_counts_as_convergence() {
        let done = TerminationStatus::Terminated(TerminationReason::SolverConverged);
        assert!(SearchStop::from_status(&done).converged());
        for s in [
            TerminationStatus::NotTerminated,
            TerminationStatus::Terminated(TerminationReason::MaxItersReached),
            TerminationStatus::Terminated(TerminationReason::Timeout),
            TerminationStatus::Terminated(TerminationReason::SolverExit("x".into())),
        ] {
            assert!(!SearchStop::from_status(&s).converged(), "{s:?}");
        }
        assert!(!SearchStop::Error("cost failed".into()).converged());
        assert!(all_converged(&[
            SearchStop::Converged,
            SearchStop::Converged
        ]));
        assert!(!all_converged(&[
            SearchStop::Converged,
            SearchStop::MaxIters
        ]));
        assert!(!all_converged(&[SearchStop::LpInfeasible]));
        assert!(!all_converged(&[]));
    }

    #[test]
    fn statuses_and_stops_have_their_report_names() {
        for s in [
            JumpStatus::Optimal,
            JumpStatus::Infeasible,
            JumpStatus::NoDesignFound,
            JumpStatus::NoVerifiedDesign,
        ] {
            assert_eq!(
                serde_json::to_value(s).unwrap(),
                serde_json::Value::from(s.as_str())
            );
        }
        assert_eq!(
            serde_json::to_string(&SearchStop::MaxIters).unwrap(),
            r#"{"reason":"max-iters"}"#
        );
    }
}
