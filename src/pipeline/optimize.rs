//! `optimize`: the best law under the spec's `[limits]`, verified, with the binding limits and
//! what relaxing each would buy; the optimum as a polyline spec; the Pareto front of a limit.

use optimizer::{JumpResult, OptimizeResult, Problem};

use crate::error::{Infeasible, NoDesignFound};
use crate::json::optimize::*;
use crate::keys::SpecKey;
use crate::spec::Spec;

/// The spec's optimisation problem, or a clear error when it has no `[optimize]`.
pub fn problem(spec: &Spec) -> Result<Problem, crate::spec::SpecError> {
    spec.design.problem.clone().ok_or_else(|| {
        spec.error_at(
            SpecKey::Optimize.as_str(),
            "the optimisation needs an [optimize] section and its [limits]: add them, e.g. at the end of the file",
        )
    })
}

/// Runs the optimiser on a problem, mapping bad data to a spec error at `[limits]`.
pub fn solve(spec: &Spec, p: &Problem) -> anyhow::Result<OptimizeResult> {
    optimizer::optimize_with(p, &spec.design.search).map_err(|e| {
        spec.error_at(SpecKey::Limits.as_str(), e.to_string())
            .into()
    })
}

/// The optimisation of a spec: the report (`status` tells whether a design was found; an
/// infeasible problem is a report, not an error).
pub fn optimize(spec: &Spec) -> anyhow::Result<OptimizeReport> {
    Ok(optimize_run(spec)?.0)
}

/// [`optimize`] with the optimiser's result (the laws, for [`emitted_spec`]).
pub fn optimize_run(spec: &Spec) -> anyhow::Result<(OptimizeReport, OptimizeResult)> {
    let p = problem(spec)?;
    let result = solve(spec, &p)?;
    Ok((report(&p, &result), result))
}

/// The error of a result without a verified optimum: why each jump count failed —
/// [`Infeasible`] when every jump count is proven infeasible, else [`NoDesignFound`].
pub fn infeasible(spec: &Spec, result: &OptimizeResult) -> anyhow::Error {
    let why: Vec<String> = result
        .per_jumps
        .iter()
        .map(|j| format!("k = {}: {}", j.jumps, j.message.clone().unwrap_or_default()))
        .collect();
    if status(result) == OptimizeStatus::Infeasible {
        Infeasible(format!(
            "no design meets the limits of {}: {}",
            spec.path.display(),
            why.join("; ")
        ))
        .into()
    } else {
        NoDesignFound(format!(
            "the search found no design that meets the limits of {} (none is proven impossible): {}",
            spec.path.display(),
            why.join("; ")
        ))
        .into()
    }
}

/// The Pareto front of a spec as CSV (see [`pareto_csv`]); a torque front needs `[spring]`.
pub fn pareto(spec: &Spec, which: ParetoLimit, points: usize) -> anyhow::Result<String> {
    let p = problem(spec)?;
    if which == ParetoLimit::Torque && spec.design.loads.is_none() {
        return Err(spec
            .error_at(
                SpecKey::Spring.as_str(),
                "a torque front needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file",
            )
            .into());
    }
    if which == ParetoLimit::Rocking && !(p.capsule.loads.mass > 0.0) {
        return Err(spec
            .error_at(
                "follower.mass_g",
                "a rocking front needs the sliders' mass (the moment is mass times acceleration): give follower.mass_g",
            )
            .into());
    }
    pareto_csv(&p, &spec.design.search, which, points)
}

/// Which limit a Pareto front sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParetoLimit {
    /// `max_ripple_cv`.
    Ripple,
    /// `max_motor_torque_mnm`.
    Torque,
    /// `max_rocking_moment_mnm`.
    Rocking,
}

/// The value of the swept quantity for a verified optimum (cv, or peak torque in N·m).
fn pareto_metric(p: &Problem, j: &JumpResult, which: ParetoLimit) -> Option<f64> {
    let law = j.law.as_ref()?;
    let c = &p.capsule;
    match which {
        ParetoLimit::Ripple => {
            capsule::IdealThrust::new(law, c.sliders, c.loads.wall_friction, c.wall_loss)
                .ripple_cv()
        }
        ParetoLimit::Torque => {
            let loads = camdesign::SliderLoads {
                preload: j.preload,
                ..c.loads
            };
            camdesign::DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius)
                .ok()
                .map(|m| m.peak_drive(c.omega).value)
        }
        ParetoLimit::Rocking => {
            let r = optimizer::rocking_amplitude(law, c.sliders, c.loads.mass, c.omega);
            r.is_finite().then_some(r)
        }
    }
}

/// The Pareto front as CSV: the limit from the value of the optimum without it (where it does
/// not bind) down to 30 % of that value (torque) or 10 % (ripple, rocking), in `points` steps.
pub fn pareto_csv(
    p: &Problem,
    search: &optimizer::SearchSettings,
    which: ParetoLimit,
    points: usize,
) -> anyhow::Result<String> {
    let mut free = p.clone();
    match which {
        ParetoLimit::Ripple => free.limits.max_ripple_cv = None,
        ParetoLimit::Torque => free.limits.max_motor_torque = None,
        ParetoLimit::Rocking => free.limits.max_rocking_moment = None,
    }
    let r0 = optimizer::optimize_with(&free, search)?;
    let Some(b0) = r0.best else {
        return Err(Infeasible(
            "the problem is infeasible even without the swept limit: no Pareto front".into(),
        )
        .into());
    };
    let m0 = pareto_metric(&free, &r0.per_jumps[b0], which)
        .ok_or_else(|| Infeasible("the free optimum has no value of the swept quantity".into()))?;
    let (key, scale, low) = match which {
        ParetoLimit::Ripple => ("max_ripple_cv", 1.0, 0.1),
        ParetoLimit::Torque => ("max_motor_torque_mnm", 1e3, 0.3),
        ParetoLimit::Rocking => ("max_rocking_moment_mnm", 1e3, 0.1),
    };
    let mut csv = format!("{key},status,value,jumps,asymmetry\n");
    for i in 0..points {
        // the first point a hair above the free optimum's figure, which the search keeps a
        // relative 1e-9 inside its limits: so the front starts at the free optimum itself
        let limit = m0 * (1.0 - (1.0 - low) * i as f64 / (points - 1) as f64)
            + if i == 0 { m0 * 1e-6 } else { 0.0 };
        let mut q = p.clone();
        match which {
            ParetoLimit::Ripple => q.limits.max_ripple_cv = Some(limit),
            ParetoLimit::Torque => q.limits.max_motor_torque = Some(limit),
            ParetoLimit::Rocking => q.limits.max_rocking_moment = Some(limit),
        }
        let r = optimizer::optimize_with(&q, search)?;
        match r.best.map(|b| &r.per_jumps[b]) {
            Some(j) => {
                csv += &format!(
                    "{:.9},optimal,{:.9},{},{:.9}\n",
                    limit * scale,
                    j.value.unwrap_or(f64::NAN),
                    j.jumps,
                    j.asymmetry.unwrap_or(f64::NAN)
                )
            }
            None => csv += &format!("{:.9},infeasible,,,\n", limit * scale),
        }
    }
    Ok(csv)
}

fn law_out(j: &JumpResult) -> LawOut {
    LawOut {
        family: "polyline",
        points: j
            .corners
            .iter()
            .map(|&(t, h)| [t.to_degrees(), h * 1e3])
            .collect(),
        blends_mm: j.fillets.iter().map(|r| r * 1e3).collect(),
        laws: piece_laws(j).iter().map(|l| l.name()).collect(),
    }
}

/// The motion law of each piece of a result (lines where the optimiser gave none).
fn piece_laws(j: &JumpResult) -> Vec<camdesign::MotionLaw> {
    if j.laws.len() == j.corners.len() {
        j.laws.clone()
    } else {
        vec![camdesign::MotionLaw::Line; j.corners.len()]
    }
}

/// Builds the report of a result.
pub fn report(problem: &Problem, r: &OptimizeResult) -> OptimizeReport {
    let best = r.best.map(|i| &r.per_jumps[i]);
    let minimises = problem.objective.minimises();
    let bounds = |b: &optimizer::ObjectiveBound, value: Option<f64>| {
        let (upper, lower) = if minimises {
            (None, b.value)
        } else {
            (b.value, None)
        };
        let gap = value.and_then(|v| b.gap(v, minimises)).map(|g| g.max(0.0));
        (upper, lower, gap, b.note.clone())
    };
    let (upper_bound, lower_bound, gap, bound_note) = bounds(&r.bound, best.and_then(|b| b.value));
    OptimizeReport {
        status: status(r),
        objective: problem.objective.as_str(),
        value: best.and_then(|b| b.value),
        jumps: best.map(|b| b.jumps),
        asymmetry: best.and_then(|b| b.asymmetry),
        law: best.map(law_out),
        preload_n: best.map(|b| b.preload),
        binding: best
            .map(|b| {
                b.binding
                    .iter()
                    .map(|x| BindingOut {
                        limit: x.limit.clone(),
                        gain_per_unit: x.gain_per_unit.is_finite().then_some(x.gain_per_unit),
                        source: x.source,
                    })
                    .collect()
            })
            .unwrap_or_default(),
        verified: best.is_some_and(|b| b.verified),
        checks: best
            .map(|b| {
                b.checks
                    .iter()
                    .map(|c| CheckOut {
                        limit: c.limit.clone(),
                        value: c.value,
                        bound: c.bound,
                        tolerance: c.tolerance,
                        ok: c.ok,
                    })
                    .collect()
            })
            .unwrap_or_default(),
        upper_bound,
        lower_bound,
        gap,
        bound_note,
        per_jumps: r
            .per_jumps
            .iter()
            .map(|j| {
                let (upper_bound, lower_bound, gap, bound_note) = bounds(&j.bound, j.value);
                PerJumps {
                    jumps: j.jumps,
                    status: j.outcome.as_str(),
                    value: j.value,
                    asymmetry: j.asymmetry,
                    message: j.message.clone(),
                    evaluations: j.evaluations,
                    termination: j
                        .stops
                        .iter()
                        .map(|s| s.text())
                        .collect::<Vec<_>>()
                        .join("; "),
                    search_converged: j.search_converged,
                    starts: j.starts,
                    refinements: j.refinements,
                    upper_bound,
                    lower_bound,
                    gap,
                    bound_note,
                }
            })
            .collect(),
    }
}

/// The status of a result: optimal with a verified design, infeasible only when every jump
/// count is proven so, else no design found.
pub fn status(r: &OptimizeResult) -> OptimizeStatus {
    if r.best.is_some() {
        OptimizeStatus::Optimal
    } else if r
        .per_jumps
        .iter()
        .all(|j| j.outcome == optimizer::JumpStatus::Infeasible)
    {
        OptimizeStatus::Infeasible
    } else {
        OptimizeStatus::NoDesignFound
    }
}

/// The optimum as a complete spec: the original with `[law]` replaced by the polyline, the
/// chosen preload, and `[optimize]` removed (so `analyze` and `design` take the law as given).
pub fn emitted_spec(src: &str, best: &JumpResult) -> anyhow::Result<String> {
    let mut doc: toml::Table = src.parse()?;
    let mut law = toml::Table::new();
    law.insert("family".into(), "polyline".into());
    let points: Vec<toml::Value> = best
        .corners
        .iter()
        .map(|&(t, h)| toml::Value::Array(vec![t.to_degrees().into(), (h * 1e3).into()]))
        .collect();
    law.insert("points".into(), toml::Value::Array(points));
    law.insert(
        "blends_mm".into(),
        toml::Value::Array(best.fillets.iter().map(|r| (r * 1e3).into()).collect()),
    );
    let laws = piece_laws(best);
    if laws.iter().any(|l| l.has_flat_ends()) {
        law.insert(
            "laws".into(),
            toml::Value::Array(laws.iter().map(|l| l.name().into()).collect()),
        );
    }
    doc.insert("law".into(), toml::Value::Table(law));
    doc.remove("optimize");
    if let Some(toml::Value::Table(spring)) = doc.get_mut("spring") {
        spring.insert("preload_n".into(), best.preload.into());
    }
    let head = "# Written by `camforge optimize`: the verified optimum as a polyline law.\n";
    Ok(format!("{head}{}", toml::to_string(&doc)?))
}
