//! Errors of the optimiser: bad problem data (an `Err`), as opposed to outcomes such as
//! infeasibility, which are part of the result.

use thiserror::Error;

/// Why a problem could not be posed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// A limit or fixed datum is out of range.
    #[error("{name} = {value}: {rule}")]
    InvalidInput {
        /// Name of the input, as in the spec.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The rule it breaks.
        rule: String,
    },
    /// The convex solver failed numerically (not an infeasibility).
    #[error("the LP solver stopped with status {status} for k = {jumps}")]
    Solver {
        /// Clarabel's status, in words.
        status: String,
        /// Jump count.
        jumps: u32,
    },
}
