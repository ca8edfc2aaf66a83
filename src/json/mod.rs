//! The JSON contract: the report of each command, as `--json` prints it and `design` writes it.
//! Keys are a contract: keep them, add to them. Every pipeline function returns one of these.

pub mod analysis;
pub mod contact;
pub mod design;
pub mod fit;
pub mod locomote;
pub mod optimize;
pub mod simulate;
pub mod torque;

pub use self::analysis::*;
pub use self::contact::ContactJson;
pub use self::design::{DesignSummary, WrittenFile};
pub use self::fit::FitReport;
pub use self::locomote::LocomoteReport;
pub use self::optimize::*;
pub use self::simulate::SimulateReport;
pub use self::torque::*;

/// Pretty JSON with a final line break, as the command line prints it.
pub fn to_pretty(value: &impl serde::Serialize) -> serde_json::Result<String> {
    Ok(serde_json::to_string_pretty(value)? + "\n")
}
