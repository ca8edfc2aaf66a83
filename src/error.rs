//! The errors of the pipeline besides [`SpecError`](crate::spec::SpecError), and the class of
//! any error (what the command line maps to its exit code).
//!
//! The pipeline returns [`anyhow::Error`]; its cause is one of these types, a
//! [`SpecError`](crate::spec::SpecError), or an internal failure: [`ErrorClass::of`] tells which.

use std::fmt;

/// A bad option value (a command-line flag, or a keyword argument of a binding).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BadArgument(pub String);

/// An output path that cannot be written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputError(pub String);

/// A design the limits do not allow, proven: no law of the family meets them for any jump
/// count asked.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Infeasible(pub String);

/// The optimiser's search found no design that meets the limits, and not every jump count is
/// proven infeasible: a design may exist that the search did not find (the message names the
/// nearest miss).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoDesignFound(pub String);

macro_rules! message_error {
    ($t:ty) => {
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(&self.0)
            }
        }
        impl std::error::Error for $t {}
    };
}
message_error!(BadArgument);
message_error!(OutputError);
message_error!(Infeasible);
message_error!(NoDesignFound);

/// What kind of failure an error of the pipeline is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorClass {
    /// Bad input: the spec, an option, or an output path ([`SpecError`](crate::spec::SpecError),
    /// [`BadArgument`], [`OutputError`]).
    BadInput,
    /// The design is infeasible under its limits, proven ([`Infeasible`]).
    Infeasible,
    /// The search found no design, and none is proven impossible ([`NoDesignFound`]).
    NoDesignFound,
    /// Anything else: a failure of camforge itself.
    Internal,
}

impl ErrorClass {
    /// The class of an error returned by the pipeline.
    pub fn of(err: &anyhow::Error) -> ErrorClass {
        if err.downcast_ref::<crate::spec::SpecError>().is_some()
            || err.downcast_ref::<BadArgument>().is_some()
            || err.downcast_ref::<OutputError>().is_some()
        {
            ErrorClass::BadInput
        } else if err.downcast_ref::<Infeasible>().is_some() {
            ErrorClass::Infeasible
        } else if err.downcast_ref::<NoDesignFound>().is_some() {
            ErrorClass::NoDesignFound
        } else {
            ErrorClass::Internal
        }
    }
}
