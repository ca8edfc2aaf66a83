//! camforge: design, analyse, optimise and export spring-loaded face cams driving
//! phase-shifted sliders. The binary is glue over the `camforge` library: argument parsing,
//! terminal output, progress and exit codes.

mod cli;

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use camforge::error::ErrorClass;
use clap::{Parser, Subcommand};

use cli::args::{
    DesignArgs, FitTissueArgs, LocomoteArgs, OptimizeArgs, SimulateArgs, SweepKind, TorqueArgs,
};
use cli::commands;

/// Spring-loaded face cams for phase-shifted sliders (OSCAR capsule robots and kin).
#[derive(Debug, Parser)]
#[command(name = "camforge", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The main job: optimise (when the spec has [optimize]), analyse, export, plot, report.
    Design(DesignArgs),
    /// Export the spec's law as given: DXF, STL, machining table, plots and report.
    Export(DesignArgs),
    /// Analyse the law of a spec: duty fractions, slope angles, radii, ideal thrust.
    Analyze {
        /// The TOML spec file.
        spec: PathBuf,
        /// Print machine-readable JSON instead of the report.
        #[arg(long)]
        json: bool,
    },
    /// Forces, separation, motor torque with the springs' assist, motor operating point.
    Torque(TorqueArgs),
    /// Viscoelastic stick–slip thrust of the capsule (the paper's model or kv-coulomb).
    Simulate(SimulateArgs),
    /// The free capsule: its speed at the load, the speed–load curve and the stall load.
    Locomote(LocomoteArgs),
    /// The best manufacturable law under the spec's limits, verified.
    Optimize(OptimizeArgs),
    /// Identify the wall (k, c, taus, friction limits) from a single-slider force recording.
    FitTissue(FitTissueArgs),
    /// Design-space maps of the ideal model (CSV).
    #[command(subcommand)]
    Sweep(SweepKind),
}

/// Exit codes: 0 success, 1 internal failure, 2 bad input, 3 infeasible design (proven),
/// 4 no design found (none proven impossible).
fn exit_code(err: &anyhow::Error) -> u8 {
    match ErrorClass::of(err) {
        ErrorClass::BadInput => 2,
        ErrorClass::Infeasible => 3,
        ErrorClass::NoDesignFound => 4,
        _ => 1,
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Design(args) => commands::design(&args, true),
        Command::Export(args) => commands::design(&args, false),
        Command::Analyze { spec, json } => commands::analyze(&spec, json),
        Command::Sweep(kind) => commands::sweep(&kind),
        Command::Torque(args) => commands::torque(&args),
        Command::Simulate(args) => commands::simulate(&args),
        Command::Locomote(args) => commands::locomote(&args),
        Command::Optimize(args) => commands::optimize(&args),
        Command::FitTissue(args) => commands::fit_tissue(&args),
    }
}

/// The allocator: the optimiser's LP solves allocate and free many small dense matrices, which
/// the system allocator serves several times slower.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // SIGINT and SIGTERM remove the temporaries of outputs being written; without the handler
    // (a system that refuses it) a stale temporary is still removed by the next run
    let _ = camforge::output::cleanup::remove_on_signals();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // not `eprintln!`, which panics when standard error cannot be written
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(exit_code(&e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_app() {
        Cli::command().debug_assert();
    }
}
