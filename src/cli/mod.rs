//! The command line: arguments, the commands, their terminal text and the spinner.

pub mod args;
pub mod commands;
pub mod progress;
pub mod text;
