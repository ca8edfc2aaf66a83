//! camforge: design, analyse, optimise and export spring-loaded face cams driving
//! phase-shifted sliders. The binary is glue: argument parsing, spec loading and reports.

mod analyze;
mod design_cmd;
mod optimize_cmd;
mod output;
mod plots;
mod progress;
mod report;
mod simulate_cmd;
mod spec;
mod sweep_cmd;
mod tissue_cmd;
mod torque_cmd;

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    Design(design_cmd::DesignArgs),
    /// Export the spec's law as given: DXF, STL, machining table, plots and report.
    Export(design_cmd::DesignArgs),
    /// Analyse the law of a spec: duty fractions, slope angles, radii, ideal thrust.
    Analyze {
        /// The TOML spec file.
        spec: PathBuf,
        /// Print machine-readable JSON instead of the report.
        #[arg(long)]
        json: bool,
    },
    /// Forces, separation, motor torque with the springs' assist, motor operating point.
    Torque(torque_cmd::TorqueArgs),
    /// Viscoelastic stick–slip thrust of the capsule (the paper's model or kv-coulomb).
    Simulate(simulate_cmd::SimulateArgs),
    /// The best manufacturable law under the spec's limits, verified.
    Optimize(optimize_cmd::OptimizeArgs),
    /// Identify the wall (k, c, taus, friction limits) from a single-slider force recording.
    FitTissue(tissue_cmd::FitTissueArgs),
    /// Design-space maps of the ideal model (CSV).
    #[command(subcommand)]
    Sweep(sweep_cmd::SweepKind),
}

/// Exit codes: 0 success, 1 internal failure, 2 bad input, 3 infeasible design.
fn exit_code(err: &anyhow::Error) -> u8 {
    if err.downcast_ref::<spec::SpecError>().is_some()
        || err.downcast_ref::<sweep_cmd::BadArgument>().is_some()
        || err.downcast_ref::<output::OutputError>().is_some()
    {
        2
    } else if err.downcast_ref::<optimize_cmd::Infeasible>().is_some() {
        3
    } else {
        1
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Design(args) => design_cmd::run(&args, true),
        Command::Export(args) => design_cmd::run(&args, false),
        Command::Analyze { spec, json } => analyze::run(&spec, json),
        Command::Sweep(kind) => sweep_cmd::run(&kind),
        Command::Torque(args) => torque_cmd::run(&args),
        Command::Simulate(args) => simulate_cmd::run(&args),
        Command::Optimize(args) => optimize_cmd::run(&args),
        Command::FitTissue(args) => tissue_cmd::run(&args),
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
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
