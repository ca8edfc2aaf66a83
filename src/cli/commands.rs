//! Each command: load the spec, call the library's pipeline, print its report (text or JSON)
//! and write the files the flags ask for.

use std::io::IsTerminal;
use std::path::Path;

use camforge::Spec;
use camforge::json::to_pretty;
use camforge::output::{self, Sink};
use camforge::pipeline::optimize as opt;
use camforge::pipeline::sweep::parse_list;
use camforge::pipeline::{self, SimulateOptions, SweepMap, SweepOptions, TorqueOptions};
use indicatif::{ProgressBar, ProgressStyle};

use super::args::*;
use super::progress::Spinner;
use super::text;

/// `design` (`optimise = true`) or `export` (`false`).
pub fn design(a: &DesignArgs, optimise: bool) -> anyhow::Result<()> {
    // the output directory is checked before any work
    output::check_out(&a.out, a.force)?;
    let spinner = Spinner::start("loading the spec");
    let spec = Spec::load(&a.spec)?;
    let summary =
        pipeline::write_design(&spec, &a.out, a.force, optimise, &|step| spinner.say(step))?;
    drop(spinner);
    output::print(&text::design(&summary))
}

/// `analyze`.
pub fn analyze(path: &Path, json: bool) -> anyhow::Result<()> {
    let spec = Spec::load(path)?;
    let r = pipeline::analyze(&spec)?;
    if json {
        output::print(&to_pretty(&r)?)
    } else {
        output::print(&text::analyze(&r, &spec.design))
    }
}

/// `torque`.
pub fn torque(a: &TorqueArgs) -> anyhow::Result<()> {
    let spec = Spec::load(&a.spec)?;
    let options = TorqueOptions {
        rpm: a.rpm,
        samples: a.samples as usize,
    };
    let report = match &a.trace {
        Some(path) => {
            let (report, trace) = pipeline::torque_with_trace(&spec, &options)?;
            output::write_atomic(path, trace.as_bytes())?;
            report
        }
        None => pipeline::torque(&spec, &options)?,
    };
    if a.json {
        output::print(&to_pretty(&report)?)
    } else {
        output::print(&text::torque(&report))
    }
}

/// `simulate`.
pub fn simulate(a: &SimulateArgs) -> anyhow::Result<()> {
    let spec = Spec::load(&a.spec)?;
    let options = SimulateOptions {
        model: a.model.into(),
        rpm: a.rpm,
        steps_per_rev: a.steps_per_rev as usize,
        target_sign: a.target_sign.into(),
        refine: !a.no_refine,
    };
    let spinner = Spinner::start("simulating");
    let (report, run) = pipeline::simulate_run(&spec, &options)?;
    drop(spinner);
    if let Some(p) = &a.trace {
        let mut sink = Sink::open(Some(p))?;
        pipeline::write_trace(&run, &mut sink)?;
        sink.finish()?;
    }
    if a.json {
        output::print(&to_pretty(&report)?)
    } else {
        output::print(&text::simulate(&report))
    }
}

/// `locomote`.
pub fn locomote(a: &LocomoteArgs) -> anyhow::Result<()> {
    let spec = Spec::load(&a.spec)?;
    let options = pipeline::LocomoteOptions {
        load_n: a.load_n,
        curve: a.curve.map_or(0, |c| c as usize),
        target_mm_s: a.target_mm_s,
        length_mm: a.length_mm,
        rpm: a.rpm,
        steps_per_rev: a.steps_per_rev as usize,
    };
    let spinner = Spinner::start("running the free capsule");
    let report = pipeline::locomote(&spec, &options)?;
    drop(spinner);
    if a.json {
        output::print(&to_pretty(&report)?)
    } else {
        output::print(&text::locomote(&report))
    }
}

/// `optimize`: the report, then the emitted spec; an infeasible problem exits 3 after its
/// report is printed.
pub fn optimize(a: &OptimizeArgs) -> anyhow::Result<()> {
    let spec = Spec::load(&a.spec)?;
    let problem = opt::problem(&spec)?;
    if let Some(which) = a.pareto {
        let spinner = Spinner::start("sweeping the Pareto front");
        let csv = pipeline::pareto(&spec, which.into(), a.points as usize)?;
        drop(spinner);
        return output::emit(a.out.as_deref(), &csv);
    }
    let spinner = Spinner::start("optimising");
    let result = opt::solve(&spec, &problem)?;
    drop(spinner);
    let rep = opt::report(&problem, &result);
    if a.json {
        output::print(&to_pretty(&rep)?)?;
    } else {
        output::print(&text::optimize(&rep, &spec.design))?;
    }
    let Some(i) = result.best else {
        return Err(opt::infeasible(&spec, &result));
    };
    if let Some(out) = &a.emit_spec {
        let rounded = opt::round_design(&problem, &result.per_jumps[i]);
        let text = opt::emitted_spec(&spec.source, &rounded, "optimize")?;
        output::write_atomic(out, text.as_bytes())?;
    }
    Ok(())
}

/// `fit-tissue`.
pub fn fit_tissue(a: &FitTissueArgs) -> anyhow::Result<()> {
    let r = pipeline::fit_tissue(&a.recording, a.convention.into())?;
    if a.json {
        output::print(&to_pretty(&r)?)
    } else {
        output::print(&text::fit(&r))
    }
}

/// `sweep duty-map` and `sweep ripple`, with a progress bar on a terminal.
pub fn sweep(kind: &SweepKind) -> anyhow::Result<()> {
    let (common, map, full_grid) = match kind {
        SweepKind::DutyMap(a) => (a, SweepMap::DutyMap, true),
        SweepKind::Ripple(r) => (&r.common, SweepMap::Ripple, r.full_grid),
    };
    let options = SweepOptions {
        map,
        grid: common.grid as usize,
        jumps: parse_list("jumps", &common.jumps, 1, 360)?
            .into_iter()
            .map(|v| v as u32)
            .collect(),
        sliders: parse_list("sliders", &common.sliders, 1, 1000)?
            .into_iter()
            .map(|v| v as usize)
            .collect(),
        full_grid,
    };
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::hidden();
        b.set_style(
            ProgressStyle::with_template("{msg} {bar:40} {pos}/{len} ({eta})")
                .expect("valid template"),
        );
        b.set_message(match map {
            SweepMap::Ripple => "ripple sweep",
            SweepMap::DutyMap => "duty map",
        });
        b
    });
    let progress = |done: usize, total: u64| {
        if let Some(b) = &bar {
            if b.is_hidden() {
                b.set_length(total);
                b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
            b.set_position(done as u64);
        }
    };
    let result = pipeline::sweep(
        &options,
        common.out.as_deref(),
        common.svg.as_deref(),
        &progress,
    );
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    result
}
