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

/// The decimals `design.toml` tries for the optimum's corners (θ in degrees, h in mm), fillets
/// (mm) and preload (N), coarsest first. Six decimals are a nanometre and a micro-degree (0.17
/// nm at r_p = 10 mm): far below any machine's resolution, and coarse enough to drop the
/// optimiser's floating-point digits (`0.15000000015` reads `0.15`). A design at a bound (a
/// binding slope or torque limit) can cross it when rounded; then the next finer resolution is
/// tried, and the full precision kept only when none verifies.
pub const DESIGN_DECIMALS: [u32; 4] = [6, 7, 8, 9];

/// The optimum as `design.toml` writes it: rounded to the coarsest of [`DESIGN_DECIMALS`] at
/// which it still meets every limit, and verified again from scratch at that rounding.
#[derive(Debug, Clone)]
pub struct RoundedDesign {
    /// Corners `[θ deg, h mm]`, as written.
    pub points: Vec<[f64; 2]>,
    /// Fillet radius at each corner, mm, as written.
    pub blends_mm: Vec<f64>,
    /// The motion law of each piece (corner i to i + 1).
    pub laws: Vec<camdesign::MotionLaw>,
    /// Spring preload, N, as written.
    pub preload_n: f64,
    /// The decimals of the rounding (of degrees, mm and N); `None`: full precision (no rounding
    /// verified).
    pub decimals: Option<u32>,
    /// The law rebuilt from the written figures (`None` only when even the full-precision law
    /// fails to build, which a verified optimum never does).
    pub law: Option<camdesign::CamLaw>,
    /// The verification of the written figures against every limit.
    pub checks: Vec<optimizer::Check>,
}

impl RoundedDesign {
    /// Every limit holds for the written figures.
    pub fn verified(&self) -> bool {
        self.law.is_some() && self.checks.iter().all(|c| c.ok)
    }

    /// The corners in SI (θ rad, h m), as a spec reading `design.toml` gets them.
    pub fn corners(&self) -> Vec<(f64, f64)> {
        self.points
            .iter()
            .map(|p| (p[0].to_radians(), p[1] / 1000.0))
            .collect()
    }

    /// The fillets in m, as a spec reading `design.toml` gets them.
    pub fn fillets(&self) -> Vec<f64> {
        self.blends_mm.iter().map(|b| b / 1000.0).collect()
    }

    /// The rounding in words, for the report.
    pub fn resolution_text(&self) -> String {
        match self.decimals {
            Some(d) => format!(
                "design.toml gives the corners to {d} decimals of a degree and a millimetre, the \
                 fillets to {d} decimals of a millimetre and the preload to {d} of a newton (the \
                 coarsest of 6 to 9 decimals at which every limit still holds); this report \
                 analyses that rounded design"
            ),
            None => "design.toml gives the optimiser's figures in full precision: no rounding \
                     to 9 decimals or coarser met every limit"
                .into(),
        }
    }
}

fn round_to(v: f64, decimals: u32) -> f64 {
    let s = 10f64.powi(decimals as i32);
    let r = (v * s).round() / s;
    // shortest decimal text of the rounded value: `format!` then parse, so the TOML shows
    // the digits asked for and no binary tail
    format!("{r:.*}", decimals as usize).parse().unwrap_or(r) + 0.0
}

/// Rounds a verified optimum for `design.toml` and verifies it again (see [`RoundedDesign`]).
pub fn round_design(problem: &Problem, best: &JumpResult) -> RoundedDesign {
    let laws = piece_laws(best);
    let exact_points: Vec<[f64; 2]> = best
        .corners
        .iter()
        .map(|&(t, h)| [t.to_degrees(), h * 1e3])
        .collect();
    let exact_blends: Vec<f64> = best.fillets.iter().map(|r| r * 1e3).collect();
    let candidate = |decimals: Option<u32>| {
        let r = |v: f64| decimals.map_or(v, |d| round_to(v, d));
        let mut out = RoundedDesign {
            points: exact_points.iter().map(|p| [r(p[0]), r(p[1])]).collect(),
            blends_mm: exact_blends.iter().map(|&b| r(b)).collect(),
            laws: laws.clone(),
            preload_n: r(best.preload),
            decimals,
            law: None,
            checks: Vec::new(),
        };
        let (corners, fillets) = match decimals {
            Some(_) => (out.corners(), out.fillets()),
            None => (best.corners.clone(), best.fillets.clone()),
        };
        let (law, checks) = optimizer::verify(problem, &corners, &fillets, out.preload_n);
        out.law = law;
        out.checks = checks;
        out
    };
    for d in DESIGN_DECIMALS {
        let c = candidate(Some(d));
        if c.verified() {
            return c;
        }
    }
    let mut full = candidate(None);
    if full.law.is_none() {
        full.law = best.law.clone();
    }
    full
}

/// The optimum as a complete spec: the original with `[law]` replaced by the polyline of the
/// rounded design, its preload, and `[optimize]` removed (so `analyze` and `design` take the
/// law as given). `command` names the command that wrote it (`design`, `optimize`).
pub fn emitted_spec(src: &str, best: &RoundedDesign, command: &str) -> anyhow::Result<String> {
    let mut doc: toml::Table = src.parse()?;
    let mut law = toml::Table::new();
    law.insert("family".into(), "polyline".into());
    let points: Vec<toml::Value> = best
        .points
        .iter()
        .map(|p| toml::Value::Array(vec![p[0].into(), p[1].into()]))
        .collect();
    law.insert("points".into(), toml::Value::Array(points));
    law.insert(
        "blends_mm".into(),
        toml::Value::Array(best.blends_mm.iter().map(|&r| r.into()).collect()),
    );
    if best.laws.iter().any(|l| l.has_flat_ends()) {
        law.insert(
            "laws".into(),
            toml::Value::Array(best.laws.iter().map(|l| l.name().into()).collect()),
        );
    }
    doc.insert("law".into(), toml::Value::Table(law));
    doc.remove("optimize");
    if let Some(toml::Value::Table(spring)) = doc.get_mut("spring") {
        spring.insert("preload_n".into(), best.preload_n.into());
    }
    let rounding = match best.decimals {
        Some(d) => format!(
            "# Corners, fillets and preload rounded to {d} decimals (of °, mm and N) and verified again.\n"
        ),
        None => "# Corners, fillets and preload in full precision (no coarser rounding met every limit).\n".into(),
    };
    let head = format!(
        "# Written by `camforge {command}`: the verified optimum as a polyline law.\n{rounding}"
    );
    Ok(format!("{head}{}", toml::to_string(&doc)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_design_is_verified_and_free_of_float_noise() {
        let spec = Spec::load(std::path::Path::new("examples/oscar-optimize.toml")).unwrap();
        let p = problem(&spec).unwrap();
        let r = solve(&spec, &p).unwrap();
        let best = &r.per_jumps[r.best.unwrap()];
        let rounded = round_design(&p, best);
        assert!(rounded.verified(), "{:?}", rounded.checks);
        let d = rounded.decimals.expect("a rounding verifies");
        assert!(DESIGN_DECIMALS.contains(&d));
        // every written figure has at most `d` decimals, and the text shows no binary tail
        let text = emitted_spec(&spec.source, &rounded, "design").unwrap();
        assert!(text.starts_with("# Written by `camforge design`"), "{text}");
        for v in rounded
            .points
            .iter()
            .flatten()
            .chain(&rounded.blends_mm)
            .chain([&rounded.preload_n])
        {
            let s = format!("{v}");
            let decimals = s.split_once('.').map_or(0, |(_, f)| f.len());
            assert!(decimals <= d as usize, "{s}");
        }
        assert!(
            !text.contains("0000000") && !text.contains("9999999"),
            "{text}"
        );
        // the rounding moves the optimum by no more than it may
        let law = rounded.law.as_ref().unwrap();
        let asymmetry = law.duty().asymmetry();
        assert!((asymmetry - best.value.unwrap()).abs() < 1e-6);
        // the spec it writes reads back to the same law
        let again = Spec::parse(std::path::Path::new("design.toml"), text.clone()).unwrap();
        assert_eq!(again.design.law.duty().asymmetry(), asymmetry);
    }
}
