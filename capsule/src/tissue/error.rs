//! Why a recording or a tissue fit was refused.

use super::*;

/// Why a recording or a fit was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TissueError {
    /// The first non-blank line is not the expected CSV header.
    #[error("line {line}: the header must be `{CSV_HEADER}`, found `{found}`")]
    BadHeader {
        /// 1-based line number.
        line: usize,
        /// The line found.
        found: String,
    },
    /// A row does not have exactly three comma-separated fields.
    #[error(
        "line {line}: expected 3 comma-separated fields (time, displacement, force), found {found}"
    )]
    FieldCount {
        /// 1-based line number.
        line: usize,
        /// Number of fields found.
        found: usize,
    },
    /// A field is not a finite number.
    #[error("line {line}, column `{column}`: `{text}` is not a finite number")]
    NotANumber {
        /// 1-based line number (for [`Recording::new`]: the sample's line in [`Recording::to_csv`]).
        line: usize,
        /// Name of the column.
        column: &'static str,
        /// The text or value found.
        text: String,
    },
    /// The recording has fewer samples than [`MIN_ROWS`].
    #[error("the recording has {found} samples: at least {min} are needed")]
    TooFewRows {
        /// Samples found.
        found: usize,
        /// Samples needed.
        min: usize,
    },
    /// The columns given to [`Recording::new`] differ in length.
    #[error("column lengths differ: time {time}, displacement {displacement}, force {force}")]
    LengthMismatch {
        /// Samples of time.
        time: usize,
        /// Samples of displacement.
        displacement: usize,
        /// Samples of force.
        force: usize,
    },
    /// Time does not increase strictly from one sample to the next.
    #[error("line {line}: time {time} s does not increase (previous sample at {previous} s)")]
    TimeNotIncreasing {
        /// 1-based line number of the later sample.
        line: usize,
        /// Its time, s.
        time: f64,
        /// The previous sample's time, s.
        previous: f64,
    },
    /// A time step differs from the mean step by more than [`DT_TOLERANCE`].
    #[error(
        "line {line}: time step {step} s differs from the mean step {mean} s by more than {}% (the model needs a uniform step)",
        DT_TOLERANCE * 100.0
    )]
    NonUniformStep {
        /// 1-based line number of the later sample of the step.
        line: usize,
        /// The step, s.
        step: f64,
        /// The mean step, s.
        mean: f64,
    },
    /// A fit option is outside its range.
    #[error("option {name} = {value}: {rule}")]
    InvalidOption {
        /// Name of the option.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The recording holds too little of the motion to identify a parameter.
    #[error("cannot identify {parameter}: {reason}")]
    Unidentifiable {
        /// The parameter.
        parameter: &'static str,
        /// What the recording lacks.
        reason: String,
    },
    /// A fitted figure is too large or too small for a double in the recording's units
    /// (the fit itself runs in units where the recording is of order one).
    #[error(
        "{quantity} is about 1e{log10:.0} in the recording's units, beyond the range of a double: write the recording in other units"
    )]
    OutOfRange {
        /// The figure.
        quantity: &'static str,
        /// Its base-10 logarithm.
        log10: f64,
    },
    /// The relaxation-time optimisation failed.
    #[error("relaxation-time fit failed: {0}")]
    Optimizer(String),
    /// The wall model refused the fitted parameters or the step.
    #[error("the wall model refused the fit: {0}")]
    Model(#[from] CapsuleError),
}
