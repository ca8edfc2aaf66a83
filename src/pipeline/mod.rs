//! The pipeline: one function per command, each returning the report struct the command line
//! prints for `--json` ([`crate::json`]), with an options struct for what its flags set.

pub mod analyze;
pub mod contact;
pub mod design;
pub mod locomote;
pub mod optimize;
pub mod simulate;
pub mod sweep;
pub mod tissue;
pub mod torque;

pub use self::analyze::analyze;
pub use self::design::{DesignOutput, design, export, write_design};
pub use self::locomote::{LocomoteOptions, locomote};
pub use self::optimize::{ParetoLimit, emitted_spec, optimize, optimize_run, pareto};
pub use self::simulate::{SimulateOptions, simulate, simulate_run, write_trace};
pub use self::sweep::{SweepMap, SweepOptions, sweep};
pub use self::tissue::{fit_tissue, fit_tissue_text};
pub use self::torque::{TorqueOptions, torque, torque_with_trace};
