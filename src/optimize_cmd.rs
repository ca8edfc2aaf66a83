//! `camforge optimize`: the best law under the spec's `[limits]`, verified, with the binding
//! limits and what relaxing each would buy; `--emit-spec` writes it as a polyline spec.

use std::path::{Path, PathBuf};

use optimizer::{JumpResult, OptimizeResult};
use serde::Serialize;

use crate::output;
use crate::spec::{self, Design, SpecError};

/// Options of `camforge optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    /// The TOML spec file (with `[optimize]` and `[limits]`).
    pub spec: PathBuf,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the optimum as a complete spec (`family = "polyline"`) that `analyze` reproduces.
    #[arg(long)]
    pub emit_spec: Option<PathBuf>,
    /// Sweep one limit from the unconstrained optimum's value down and write the front
    /// (objective against the limit) as CSV: `ripple` (`max_ripple_cv`) or `torque`
    /// (`max_motor_torque_mnm`).
    #[arg(long)]
    pub pareto: Option<String>,
    /// Points of the Pareto front (with `--pareto`).
    #[arg(long, default_value_t = 8, requires = "pareto", value_parser = clap::value_parser!(u32).range(2..=200))]
    pub points: u32,
    /// Write the Pareto CSV here (atomically) instead of standard output (with `--pareto`).
    #[arg(long, requires = "pareto")]
    pub out: Option<PathBuf>,
}

/// Which limit a Pareto front sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParetoLimit {
    /// `max_ripple_cv`.
    Ripple,
    /// `max_motor_torque_mnm`.
    Torque,
}

/// The value of the swept quantity for a verified optimum (cv, or peak torque in N·m).
fn pareto_metric(p: &optimizer::Problem, j: &JumpResult, which: ParetoLimit) -> Option<f64> {
    let law = j.law.as_ref()?;
    let c = &p.capsule;
    match which {
        ParetoLimit::Ripple => {
            camdesign::IdealThrust::new(law, c.sliders, c.loads.wall_friction, c.wall_loss)
                .ripple_cv()
        }
        ParetoLimit::Torque => {
            let loads = camdesign::SliderLoads {
                preload: j.preload,
                ..c.loads
            };
            camdesign::DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius)
                .ok()
                .map(|m| m.motor_torque(c.omega, 3600).max)
        }
    }
}

/// The Pareto front as CSV: the limit from the value of the optimum without it (where it does
/// not bind) down to 30 % of that value (torque) or 10 % (ripple), in `points` steps.
pub fn pareto_csv(
    p: &optimizer::Problem,
    which: ParetoLimit,
    points: usize,
) -> anyhow::Result<String> {
    let mut free = p.clone();
    match which {
        ParetoLimit::Ripple => free.limits.max_ripple_cv = None,
        ParetoLimit::Torque => free.limits.max_motor_torque = None,
    }
    let r0 = optimizer::optimize(&free)?;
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
    };
    let mut csv = format!("{key},status,value,jumps,asymmetry\n");
    for i in 0..points {
        let limit = m0 * (1.0 - (1.0 - low) * i as f64 / (points - 1) as f64);
        let mut q = p.clone();
        match which {
            ParetoLimit::Ripple => q.limits.max_ripple_cv = Some(limit),
            ParetoLimit::Torque => q.limits.max_motor_torque = Some(limit),
        }
        let r = optimizer::optimize(&q)?;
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

/// The optimum's law in spec units.
#[derive(Debug, Serialize)]
pub struct LawOut {
    /// Always `polyline`.
    pub family: &'static str,
    /// Corners `[theta_deg, h_mm]`.
    pub points: Vec<[f64; 2]>,
    /// One fillet radius per corner, mm.
    pub blends_mm: Vec<f64>,
}

/// A binding limit.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct BindingOut {
    /// Spec key.
    pub limit: String,
    /// `d objective / d limit value` per unit of the key (null when it could not be measured).
    pub gain_per_unit: Option<f64>,
    /// `dual` or `finite-difference`.
    pub source: &'static str,
}

/// A verification check.
#[derive(Debug, Serialize)]
pub struct CheckOut {
    /// Spec key.
    pub limit: String,
    /// The design's value.
    pub value: f64,
    /// The bound.
    pub bound: f64,
    /// Tolerance of the comparison.
    pub tolerance: f64,
    /// Whether it holds.
    pub ok: bool,
}

/// One jump count.
#[derive(Debug, Serialize)]
pub struct PerJumps {
    /// k.
    pub jumps: u32,
    /// `optimal`, `infeasible` or `no-verified-design`.
    pub status: &'static str,
    /// Objective value.
    pub value: Option<f64>,
    /// Duty asymmetry.
    pub asymmetry: Option<f64>,
    /// Why not, when not.
    pub message: Option<String>,
    /// Outer-search evaluations.
    pub evaluations: usize,
    /// Why the outer search stopped.
    pub termination: String,
    /// True when the outer search converged; false when it stopped at its iteration budget
    /// (the design is still verified, but a better one may exist).
    pub search_converged: bool,
}

/// The `optimize --json` report.
#[derive(Debug, Serialize)]
pub struct OptimizeReport {
    /// `optimal` or `infeasible`.
    pub status: &'static str,
    /// Objective name.
    pub objective: &'static str,
    /// Best value.
    pub value: Option<f64>,
    /// Its jump count.
    pub jumps: Option<u32>,
    /// Its duty asymmetry.
    pub asymmetry: Option<f64>,
    /// Its law.
    pub law: Option<LawOut>,
    /// Its preload, N.
    pub preload_n: Option<f64>,
    /// Binding limits.
    pub binding: Vec<BindingOut>,
    /// Whether every check holds.
    pub verified: bool,
    /// The checks.
    pub checks: Vec<CheckOut>,
    /// Every jump count.
    pub per_jumps: Vec<PerJumps>,
}

/// A design the limits do not allow (exit code 3).
#[derive(Debug)]
pub struct Infeasible(pub String);

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Infeasible {}

fn law_out(j: &JumpResult) -> LawOut {
    LawOut {
        family: "polyline",
        points: j
            .corners
            .iter()
            .map(|&(t, h)| [t.to_degrees(), h * 1e3])
            .collect(),
        blends_mm: j.fillets.iter().map(|r| r * 1e3).collect(),
    }
}

/// Builds the report of a result.
pub fn report(problem: &optimizer::Problem, r: &OptimizeResult) -> OptimizeReport {
    let best = r.best.map(|i| &r.per_jumps[i]);
    OptimizeReport {
        status: if best.is_some() {
            "optimal"
        } else {
            "infeasible"
        },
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
        per_jumps: r
            .per_jumps
            .iter()
            .map(|j| PerJumps {
                jumps: j.jumps,
                status: j.status,
                value: j.value,
                asymmetry: j.asymmetry,
                message: j.message.clone(),
                evaluations: j.evaluations,
                termination: j.termination.clone(),
                search_converged: !j.termination.contains("Maximum number of iterations"),
            })
            .collect(),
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
    doc.insert("law".into(), toml::Value::Table(law));
    doc.remove("optimize");
    if let Some(toml::Value::Table(spring)) = doc.get_mut("spring") {
        spring.insert("preload_n".into(), best.preload.into());
    }
    let head = "# Written by `camforge optimize`: the verified optimum as a polyline law.\n";
    Ok(format!("{head}{}", toml::to_string(&doc)?))
}

fn render(r: &OptimizeReport, d: &Design) -> String {
    let mut o = format!(
        "camforge optimize: {} — objective {}\n\n",
        d.name, r.objective
    );
    o += "k    status               value        asymmetry   evaluations  stop\n";
    for j in &r.per_jumps {
        o += &format!(
            "{:<4} {:<20} {:<12} {:<11} {:<12} {}\n",
            j.jumps,
            j.status,
            j.value.map_or("—".into(), |v| format!("{v:.6}")),
            j.asymmetry.map_or("—".into(), |v| format!("{v:.6}")),
            j.evaluations,
            j.termination
        );
        if let Some(m) = &j.message {
            o += &format!("     {m}\n");
        }
    }
    if let (Some(k), Some(law)) = (r.jumps, &r.law) {
        o += &format!(
            "\nbest: k = {k}, value {:.6}, preload {:.4} N\n",
            r.value.unwrap_or(f64::NAN),
            r.preload_n.unwrap_or(0.0)
        );
        o += "corners (θ deg, h mm, fillet mm):\n";
        for (p, b) in law.points.iter().zip(&law.blends_mm) {
            o += &format!("  {:>12.6} {:>10.6} {:>9.6}\n", p[0], p[1], b);
        }
        if !r.binding.is_empty() {
            o += "binding limits (d objective / d limit, per unit of the key: + where raising the limit helps, − where it costs):\n";
            for b in &r.binding {
                o += &format!(
                    "  {:<26} {} ({})\n",
                    b.limit,
                    b.gain_per_unit
                        .map_or("not measured".into(), |g| format!("{g:+.6}")),
                    b.source
                );
            }
        }
        o += &format!(
            "verification ({}):\n",
            if r.verified {
                "every limit holds"
            } else {
                "FAILED"
            }
        );
        for c in &r.checks {
            o += &format!(
                "  {} {:<26} {:.6} vs {:.6} (tolerance {})\n",
                if c.ok { "ok  " } else { "FAIL" },
                c.limit,
                c.value,
                c.bound,
                c.tolerance
            );
        }
    }
    o
}

/// Loads a spec with its problem, or a clear error.
pub fn load(path: &Path) -> anyhow::Result<(Design, optimizer::Problem)> {
    let d = spec::load(path)?;
    let p = d.problem.clone().ok_or_else(|| {
        SpecError::at_key(
            path,
            "optimize",
            "the optimisation needs an [optimize] section and its [limits]: add them, e.g. at the end of the file",
        )
    })?;
    Ok((d, p))
}

/// Runs the optimiser on a problem, mapping bad data to a spec error.
pub fn solve(path: &Path, p: &optimizer::Problem) -> anyhow::Result<OptimizeResult> {
    optimizer::optimize(p).map_err(|e| SpecError::at_key(path, "limits", e.to_string()).into())
}

/// Runs the subcommand.
pub fn run(a: &OptimizeArgs) -> anyhow::Result<()> {
    let (d, p) = load(&a.spec)?;
    if let Some(which) = &a.pareto {
        let which = match which.as_str() {
            "ripple" => ParetoLimit::Ripple,
            "torque" => ParetoLimit::Torque,
            other => {
                return Err(crate::sweep_cmd::BadArgument(format!(
                    "--pareto {other:?}: expected `ripple` or `torque`"
                ))
                .into());
            }
        };
        if which == ParetoLimit::Torque && d.loads.is_none() {
            return Err(SpecError::at_key(
                &a.spec,
                "spring",
                "a torque front needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file",
            )
            .into());
        }
        let spinner = crate::progress::Spinner::start("sweeping the Pareto front");
        let csv = pareto_csv(&p, which, a.points as usize)?;
        drop(spinner);
        return output::emit(a.out.as_deref(), &csv);
    }
    let spinner = crate::progress::Spinner::start("optimising");
    let result = solve(&a.spec, &p)?;
    drop(spinner);
    let rep = report(&p, &result);
    if a.json {
        crate::output::print(&(serde_json::to_string_pretty(&rep)? + "\n"))?;
    } else {
        crate::output::print(&render(&rep, &d))?;
    }
    match result.best {
        Some(i) => {
            if let Some(out) = &a.emit_spec {
                let src = std::fs::read_to_string(&a.spec)?;
                output::write_atomic(out, emitted_spec(&src, &result.per_jumps[i])?.as_bytes())?;
            }
            Ok(())
        }
        None => {
            let why: Vec<String> = result
                .per_jumps
                .iter()
                .map(|j| format!("k = {}: {}", j.jumps, j.message.clone().unwrap_or_default()))
                .collect();
            Err(Infeasible(format!(
                "no design meets the limits of {}: {}",
                a.spec.display(),
                why.join("; ")
            ))
            .into())
        }
    }
}
