//! The nonlinear layer: a global search over the outer variables (the fall's shape, the
//! spring preload and, for the objectives the LP's longest rise does not serve, the dwell)
//! around the convex core, then verification of the winner from scratch.
//!
//! - `point`: one outer point — its jump LP, its law, the law's exact figures and how far
//!   they are from each nonlinear limit, cached by the point's bits and shared by every run.
//! - `global`: space-filling starts evaluated in parallel, Nelder–Mead refinements (argmin)
//!   from the best of them under the problem's limits, under none and under each set with one
//!   limit dropped, and a final polish — deterministic for any thread count.
//! - The result is the best design of everything evaluated that meets every limit and
//!   passes its verification.

mod global;
mod point;

use std::f64::consts::TAU;
use std::sync::Arc;

use camdesign::{CamLaw, MotionLaw};
use serde::Serialize;

use crate::bound::{AsymmetryBound, asymmetry_bound};
use crate::error::OptimizeError;
use crate::lp::{JumpSolution, RowKind};
use crate::outcome::{JumpStatus, SearchStop, all_converged};
use crate::problem::{Objective, Problem};
pub use crate::verify::{Check, verify};
pub use global::{DEFAULT_STARTS, DEFAULT_STARTS_PEAK_TORQUE};
use point::{Designs, Search};

/// Relative slack by which the search keeps the exact torque extremes inside their limits, so
/// that the law rebuilt from the spec's rounded corners verifies against the bound itself.
const TORQUE_SLACK: f64 = 1e-9;
/// Slack by which the search keeps the exact separation margin above its limit, N.
const MARGIN_SLACK: f64 = 1e-9;
/// Relative slack by which the LP keeps the geometric limits (stroke range, slope angles,
/// fillet radii, dwell) and the search the ripple inside their bounds: the verification
/// compares the exact figures of the rebuilt law with the bounds themselves, with no
/// tolerance, and the LP's vertex and the law's rebuild each round off a few ulps.
const GEOMETRY_SLACK: f64 = 1e-9;
/// Metres to millimetres.
fn mm(v: f64) -> f64 {
    v * 1e3
}

/// Designs tried, best first, until one passes its verification.
const VERIFY_TRIES: usize = 8;

/// A limit that binds and what relaxing it buys.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Binding {
    /// Spec key of the limit.
    pub limit: String,
    /// `d objective / d limit value` per unit of the limit's key (positive: raising the limit
    /// helps; negative: raising it costs).
    pub gain_per_unit: f64,
    /// How it was found: `dual` (of the LP) or `finite-difference` (re-optimisation).
    pub source: &'static str,
}

/// A proven bound on the objective over every design of the family for one jump count (or
/// over every jump count asked): the best value any design could reach.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectiveBound {
    /// An upper bound for the maximised objectives, a lower bound for the minimised ones, in
    /// the objective's unit; `None` where none is computed ([`Self::note`] says why).
    pub value: Option<f64>,
    /// What the bound relaxes, or why there is none.
    pub note: String,
}

impl ObjectiveBound {
    /// The distance from `value` (a design's objective) to the bound, `≥ 0` up to round-off
    /// (`None` without a bound).
    pub fn gap(&self, value: f64, minimises: bool) -> Option<f64> {
        let b = self.value?;
        Some(if minimises { value - b } else { b - value })
    }

    /// The bound of one jump count from the bound on its `Δd`.
    pub fn of_jumps(problem: &Problem, b: &AsymmetryBound) -> ObjectiveBound {
        let relaxed = if b.relaxed.is_empty() {
            String::new()
        } else {
            format!("; it relaxes {}", b.relaxed.join(", "))
        };
        let c = &problem.capsule;
        let asym = |scale: f64, offset: f64, what: &str| ObjectiveBound {
            value: b.value.map(|v| scale * v - offset),
            note: match b.value {
                Some(_) => format!("{what}: {}{relaxed}", b.note),
                None => b.note.clone(),
            },
        };
        match problem.objective {
            Objective::Asymmetry => asym(1.0, 0.0, "Δd"),
            Objective::IdealThrust => {
                let n = c.sliders as f64;
                asym(
                    n * c.loads.wall_friction,
                    n * c.wall_loss,
                    "n μk N Δd − n F_loss",
                )
            }
            Objective::MinRipple => ObjectiveBound {
                value: Some(0.0),
                note: "the ripple cv cannot be negative; no tighter bound is computed".into(),
            },
            Objective::MinRocking => ObjectiveBound {
                value: Some(0.0),
                note: "the rocking amplitude cannot be negative; no tighter bound is computed"
                    .into(),
            },
            Objective::MinPeakTorque => ObjectiveBound {
                value: None,
                note: "no bound on the peak torque is computed".into(),
            },
            Objective::ViscoelasticThrust => ObjectiveBound {
                value: None,
                note: "no bound on the viscoelastic thrust is computed (a simulated figure)".into(),
            },
        }
    }
}

/// The result for one jump count.
#[derive(Debug, Clone)]
pub struct JumpResult {
    /// Jump count.
    pub jumps: u32,
    /// The status.
    pub outcome: JumpStatus,
    /// The status as its report name (`outcome.as_str()`).
    #[deprecated(note = "use `outcome` (typed); `outcome.as_str()` gives this name")]
    pub status: &'static str,
    /// Objective value (its natural unit: Δd, N, cv or N·m).
    pub value: Option<f64>,
    /// Why it is infeasible, naming the conflicting limits.
    pub message: Option<String>,
    /// The verified law.
    pub law: Option<CamLaw>,
    /// Its corners `(θ, h)`, rad and m.
    pub corners: Vec<(f64, f64)>,
    /// The motion law of each piece (piece `i` from corner `i` to `i + 1`); all lines for the
    /// lines-and-fillets laws.
    pub laws: Vec<MotionLaw>,
    /// Its fillet radius per corner, m.
    pub fillets: Vec<f64>,
    /// The chosen preload, N.
    pub preload: f64,
    /// Duty asymmetry of the verified law.
    pub asymmetry: Option<f64>,
    /// Binding limits with their gains.
    pub binding: Vec<Binding>,
    /// Every check of the verification.
    pub checks: Vec<Check>,
    /// True when every check holds.
    pub verified: bool,
    /// Distinct outer points the search designed and analysed.
    pub evaluations: usize,
    /// Space-filling starts of the global search (with the outer box's corners and centre).
    pub starts: usize,
    /// Nelder–Mead refinement runs of the global search.
    pub refinements: usize,
    /// Why each refinement of the outer search stopped, from argmin's termination status.
    pub stops: Vec<SearchStop>,
    /// True when at least one search ran and every run converged; false on an error, at the
    /// iteration budget, or when no search ran (an infeasible jump count).
    pub search_converged: bool,
    /// The proven bound on the objective over the family for this jump count.
    pub bound: ObjectiveBound,
    /// The stops in words, joined by `; `.
    #[deprecated(note = "use `stops` (typed) and `search_converged`")]
    pub termination: String,
}

/// The result over every jump count.
#[derive(Debug, Clone)]
pub struct OptimizeResult {
    /// Per jump count, in the order asked.
    pub per_jumps: Vec<JumpResult>,
    /// Index of the best verified result.
    pub best: Option<usize>,
    /// The proven bound over every jump count asked (the best of theirs; `None` when one
    /// that is not proven infeasible has none).
    pub bound: ObjectiveBound,
}

/// A number for messages: at most 6 decimals, trailing zeros dropped.
fn num(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

fn explain_infeasible(problem: &Problem, jumps: u32, rows: &[RowKind]) -> String {
    let l = &problem.limits;
    let c = &problem.capsule;
    let names: Vec<&str> = rows
        .iter()
        .filter(|k| {
            !matches!(
                k,
                RowKind::Positive | RowKind::Chain | RowKind::Period | RowKind::Fit
            )
        })
        .filter(|k| !(**k == RowKind::MinBlend && l.min_blend == 0.0))
        .filter(|k| !(**k == RowKind::MinDwell && l.min_dwell_fraction == 0.0))
        .map(|k| k.name())
        .collect();
    let deg_per_mm = 360.0 / (TAU * mm(c.pitch_radius));
    let slope = |a: f64| c.inner_radius * a.tan() / c.pitch_radius;
    // a smooth piece is c_v times longer than a line of the same steepest slope
    let (c_f, c_r) = (
        problem.laws.fall.peak_velocity(),
        problem.laws.rise.peak_velocity(),
    );
    let fall = c_f * mm(l.stroke_min) / slope(l.max_fall_angle) * deg_per_mm;
    let rise = c_r * mm(l.stroke_min) / slope(l.max_rise_angle) * deg_per_mm;
    let per_jump = 360.0 / jumps as f64;
    let dwell = l.min_dwell_fraction * per_jump;
    let stroke = if l.stroke_min == l.stroke_max {
        format!("stroke {} mm", num(mm(l.stroke_min)))
    } else {
        format!("a stroke of at least {} mm", num(mm(l.stroke_min)))
    };
    format!(
        "{stroke} cannot be reached with max_fall_angle_deg = {}, max_rise_angle_deg = {} and k = {jumps}: the fall needs at least {fall:.2}°, the rise {rise:.2}° and the dwell {dwell:.2}° of the {per_jump:.2}° per jump, plus the fillets' room (min_blend_mm = {}); conflicting limits: {}",
        num(l.max_fall_angle.to_degrees()),
        num(l.max_rise_angle.to_degrees()),
        num(mm(l.min_blend)),
        if names.is_empty() {
            "the geometry of a jump".to_string()
        } else {
            names.join(", ")
        }
    )
}

/// Gains of the linear limits from the LP's duals, in the objective's unit per limit unit.
fn dual_gains(problem: &Problem, s: &JumpSolution, objective_scale: f64) -> Vec<Binding> {
    let c = &problem.capsule;
    let l = &problem.limits;
    let mut gain = std::collections::BTreeMap::<&'static str, f64>::new();
    let ratio = c.inner_radius / c.pitch_radius;
    for &(kind, idx, z) in &s.duals {
        // z = d Δd / d b_row, b in mm (rows are in mm)
        let g = match kind {
            RowKind::Stroke => z,
            RowKind::StrokeMin => -z,
            RowKind::StrokeMax => z,
            RowKind::MinBlend | RowKind::TipRadius => -z,
            RowKind::MinDwell => -z * jump_period(s),
            RowKind::FallAngle => {
                let sec2 = 1.0 / l.max_fall_angle.cos().powi(2);
                z * ratio * sec2 * s.l[idx] * std::f64::consts::PI / 180.0
            }
            RowKind::RiseAngle => {
                let sec2 = 1.0 / l.max_rise_angle.cos().powi(2);
                z * ratio * sec2 * s.lr * std::f64::consts::PI / 180.0
            }
            _ => continue,
        };
        *gain.entry(kind.name()).or_default() += g * objective_scale;
    }
    gain.into_iter()
        .filter(|(_, g)| g.abs() > 1e-7)
        .map(|(k, g)| Binding {
            limit: k.to_string(),
            gain_per_unit: g,
            source: "dual",
        })
        .collect()
}

/// The jump period in mm from a solution (sum of its horizontal lengths).
fn jump_period(s: &JumpSolution) -> f64 {
    s.lw + s.lr + s.l.iter().sum::<f64>()
}

/// What the search is allowed to spend.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SearchSettings {
    /// Space-filling starts per jump count (`[optimize] starts`), besides the box's corners
    /// and centre; `None` for the default ([`DEFAULT_STARTS`], [`DEFAULT_STARTS_PEAK_TORQUE`] for
    /// `min-peak-torque`).
    pub starts: Option<usize>,
}

/// Optimises one jump count by the global search (`global`), with the designs evaluated so
/// far for it (by searches of the same problem up to its torque, ripple and rocking bounds).
fn optimize_jumps(
    problem: &Problem,
    jumps: u32,
    designs: &Designs,
    settings: &SearchSettings,
    asym_bound: &AsymmetryBound,
    reach: global::Reach,
) -> JumpResult {
    let search = Search::with_designs(problem, jumps, Arc::clone(designs));
    let result = |outcome: JumpStatus, stops: Vec<SearchStop>| -> JumpResult {
        #[allow(deprecated)]
        JumpResult {
            jumps,
            outcome,
            status: outcome.as_str(),
            value: None,
            message: None,
            law: None,
            corners: Vec::new(),
            laws: Vec::new(),
            fillets: Vec::new(),
            preload: problem.limits.preload_min,
            asymmetry: None,
            binding: Vec::new(),
            checks: Vec::new(),
            verified: false,
            evaluations: 0,
            starts: 0,
            refinements: 0,
            bound: ObjectiveBound {
                value: None,
                note: String::new(),
            },
            search_converged: all_converged(&stops),
            termination: stops
                .iter()
                .map(SearchStop::text)
                .collect::<Vec<_>>()
                .join("; "),
            stops,
        }
    };
    let empty =
        |outcome, message: Option<String>, stops: Vec<SearchStop>, evaluations| JumpResult {
            message,
            evaluations,
            ..result(outcome, stops)
        };
    // the proven bound first: where it proves that no design meets the geometric limits, the
    // jump count is infeasible (and only then)
    let bound = ObjectiveBound::of_jumps(problem, asym_bound);
    if let Some(rows) = &asym_bound.infeasible {
        return JumpResult {
            bound,
            ..empty(
                JumpStatus::Infeasible,
                Some(format!(
                    "{} (proven: no law of the family meets these limits)",
                    explain_infeasible(problem, jumps, rows)
                )),
                vec![SearchStop::LpInfeasible],
                0,
            )
        };
    }
    let run = global::run(&search, settings.starts, reach);
    let stops = run.stops.clone();
    let evaluations = designs.lock().expect("no panic holds the lock").len();
    let active = search.active_limits();
    // the best designs met, in order: the first that verifies wins (a design whose rebuild
    // from the spec's rounded numbers misses a bound by round-off gives way to the next)
    let candidates = search.best_feasible(active, VERIFY_TRIES);
    let with_run = |r: JumpResult| JumpResult {
        starts: run.starts,
        refinements: run.refinements,
        bound: bound.clone(),
        ..r
    };
    if candidates.is_empty() {
        let names = match search.nearest_miss(active) {
            Some((_, misses)) if !misses.is_empty() => misses
                .iter()
                .map(|m| {
                    format!(
                        "{} ({} {} against {})",
                        m.key,
                        num(m.value),
                        m.unit,
                        num(m.bound)
                    )
                })
                .collect::<Vec<_>>()
                .join(", "),
            _ => "no point even built a law (the stroke, angle, fillet and dwell limits leave no room)".into(),
        };
        return with_run(empty(
            JumpStatus::NoDesignFound,
            Some(format!(
                "no design of the search met every limit for k = {jumps} (none is proven impossible); the nearest miss: {names}"
            )),
            stops,
            evaluations,
        ));
    }
    let mut chosen = None;
    let mut first_failure = None;
    for cand in &candidates {
        let best = &cand.design;
        // verify exactly what a spec would carry: degrees and millimetres, converted back
        let spec_corners: Vec<(f64, f64)> = best
            .corners
            .iter()
            .map(|&(t, h)| (t.to_degrees().to_radians(), (h * 1e3) / 1000.0))
            .collect();
        let spec_fillets: Vec<f64> = best.fillets.iter().map(|&r| (r * 1e3) / 1000.0).collect();
        let (law, checks) = verify(problem, &spec_corners, &spec_fillets, best.preload);
        let verified = law.is_some() && checks.iter().all(|c| c.ok);
        if verified {
            chosen = Some((best.clone(), spec_corners, spec_fillets, law, checks));
            break;
        }
        if first_failure.is_none() {
            first_failure = Some((best.clone(), spec_corners, spec_fillets, checks));
        }
    }
    let Some((best, spec_corners, spec_fillets, law, checks)) = chosen else {
        let (best, spec_corners, spec_fillets, checks) = first_failure.expect("a candidate");
        let failed: Vec<String> = checks
            .iter()
            .filter(|c| !c.ok)
            .map(|c| c.limit.clone())
            .collect();
        return with_run(JumpResult {
            message: Some(format!(
                "the best design found fails its verification: {}",
                failed.join(", ")
            )),
            laws: problem.laws.for_pieces(&spec_corners),
            corners: spec_corners,
            fillets: spec_fillets,
            preload: best.preload,
            checks,
            evaluations,
            ..result(JumpStatus::NoVerifiedDesign, stops)
        });
    };
    let objective_scale = match problem.objective {
        Objective::IdealThrust => {
            problem.capsule.sliders as f64 * problem.capsule.loads.wall_friction
        }
        _ => 1.0,
    };
    let mut binding = if matches!(
        problem.objective,
        Objective::Asymmetry | Objective::IdealThrust
    ) {
        dual_gains(problem, &best.solution, objective_scale)
    } else {
        Vec::new()
    };
    // nonlinear limits close to their bound
    let m = law
        .as_ref()
        .map(|law| search.metrics(law, best.preload, true));
    if let Some(m) = &m {
        let l = &problem.limits;
        for (key, max, t) in [
            ("max_motor_torque_mnm", l.max_motor_torque, m.peak_torque),
            ("max_brake_torque_mnm", l.max_brake_torque, m.brake_torque),
        ] {
            if let (Some(max), Some(t)) = (max, t)
                && t.value > 0.97 * max
            {
                binding.push(Binding {
                    limit: key.into(),
                    gain_per_unit: f64::NAN,
                    source: "finite-difference",
                });
            }
        }
        if let Some(max) = l.max_ripple_cv
            && m.ripple_cv > 0.97 * max
        {
            binding.push(Binding {
                limit: "max_ripple_cv".into(),
                gain_per_unit: f64::NAN,
                source: "finite-difference",
            });
        }
        if let Some(Some(f)) = m.contact {
            if let Some(max) = l.max_contact_stress
                && f.bound > 0.97 * max
            {
                binding.push(Binding {
                    limit: "max_contact_stress_mpa".into(),
                    gain_per_unit: f64::NAN,
                    source: "finite-difference",
                });
            }
            if let Some(min) = l.min_yield_margin
                && f.yield_margin() < min / 0.97
            {
                binding.push(Binding {
                    limit: "min_yield_margin".into(),
                    gain_per_unit: f64::NAN,
                    source: "finite-difference",
                });
            }
        }
        if let (Some(max), Some(r)) = (l.max_rocking_moment, m.rocking)
            && r > 0.97 * max
        {
            binding.push(Binding {
                limit: "max_rocking_moment_mnm".into(),
                gain_per_unit: f64::NAN,
                source: "finite-difference",
            });
        }
    }
    let unit = if problem.objective == Objective::MinRocking {
        search.rocking_unit()
    } else {
        1.0
    };
    let value = m.map(|m| search.score(&m, 0.0) * unit);
    let value = value.map(|v| if problem.objective.minimises() { -v } else { v });
    with_run(JumpResult {
        value,
        message: None,
        asymmetry: law.as_ref().map(|l| l.duty().asymmetry()),
        law,
        laws: problem.laws.for_pieces(&spec_corners),
        corners: spec_corners,
        fillets: spec_fillets,
        preload: best.preload,
        binding,
        checks,
        verified: true,
        evaluations,
        ..result(JumpStatus::Optimal, stops)
    })
}

/// The bound over every jump count: the best of the jump counts' bounds, over those not
/// proven infeasible (`None` when one of them has none).
fn overall_bound(problem: &Problem, per_jumps: &[JumpResult]) -> ObjectiveBound {
    let open: Vec<&JumpResult> = per_jumps
        .iter()
        .filter(|j| j.outcome != JumpStatus::Infeasible)
        .collect();
    if open.is_empty() {
        return ObjectiveBound {
            value: None,
            note: "every jump count is proven infeasible".into(),
        };
    }
    let mut value: Option<f64> = None;
    for j in &open {
        let Some(b) = j.bound.value else {
            return ObjectiveBound {
                value: None,
                note: format!("k = {}: {}", j.jumps, j.bound.note),
            };
        };
        value = Some(match value {
            None => b,
            Some(v) if problem.objective.minimises() => v.min(b),
            Some(v) => v.max(b),
        });
    }
    let notes: Vec<&str> = open.iter().map(|j| j.bound.note.as_str()).collect();
    let note = if notes.windows(2).all(|w| w[0] == w[1]) {
        notes[0].to_string()
    } else {
        open.iter()
            .map(|j| format!("k = {}: {}", j.jumps, j.bound.note))
            .collect::<Vec<_>>()
            .join("; ")
    };
    ObjectiveBound { value, note }
}

/// Optimises every jump count of the problem. Finite-difference gains of binding nonlinear
/// limits are filled by re-optimising with the limit relaxed by 2 % (a local polish from the
/// first search's designs, which the relaxed problem shares).
pub fn optimize(problem: &Problem) -> Result<OptimizeResult, OptimizeError> {
    optimize_with(problem, &SearchSettings::default())
}

/// [`optimize`] with the search's budget.
pub fn optimize_with(
    problem: &Problem,
    settings: &SearchSettings,
) -> Result<OptimizeResult, OptimizeError> {
    problem.validate()?;
    // the designs of each jump count: a relaxed re-optimisation below differs from the problem
    // only in a torque or ripple bound, which no design or metric depends on, so it reuses
    // every point the first search evaluated (the same values, looked up instead of recomputed)
    let designs: Vec<Designs> = problem.jumps.iter().map(|_| Designs::default()).collect();
    // the bounds depend on the geometric limits only: one per jump count, for the relaxed
    // re-optimisations too
    let bounds: Vec<AsymmetryBound> = problem
        .jumps
        .iter()
        .map(|&k| asymmetry_bound(problem, k))
        .collect();
    let mut per_jumps: Vec<JumpResult> = problem
        .jumps
        .iter()
        .zip(&designs)
        .zip(&bounds)
        .map(|((&k, d), b)| optimize_jumps(problem, k, d, settings, b, global::Reach::Global))
        .collect();
    for ((r, designs), asym_bound) in per_jumps.iter_mut().zip(&designs).zip(&bounds) {
        let Some(v0) = r.value else { continue };
        for b in r
            .binding
            .iter_mut()
            .filter(|b| b.source == "finite-difference")
        {
            let mut relaxed = problem.clone();
            let l = &mut relaxed.limits;
            let step = match b.limit.as_str() {
                "max_motor_torque_mnm" => l.max_motor_torque.as_mut().map(|m| (m, 1e3)),
                "max_brake_torque_mnm" => l.max_brake_torque.as_mut().map(|m| (m, 1e3)),
                "max_ripple_cv" => l.max_ripple_cv.as_mut().map(|m| (m, 1.0)),
                "max_rocking_moment_mnm" => l.max_rocking_moment.as_mut().map(|m| (m, 1e3)),
                "max_contact_stress_mpa" => l.max_contact_stress.as_mut().map(|m| (m, 1e-6)),
                // a lower bound: relaxing it lowers it
                "min_yield_margin" => l.min_yield_margin.as_mut().map(|m| (m, -1.0)),
                _ => None,
            }
            .map(|(max, unit): (&mut f64, f64)| {
                let step = *max * 0.02 * unit.signum();
                *max += step;
                step * unit
            });
            let Some(step) = step else { continue };
            if let Some(v1) = optimize_jumps(
                &relaxed,
                r.jumps,
                designs,
                settings,
                asym_bound,
                global::Reach::Local,
            )
            .value
            {
                b.gain_per_unit = (v1 - v0) / step;
            }
        }
    }
    let better = |a: f64, b: f64| {
        if problem.objective.minimises() {
            a < b
        } else {
            a > b
        }
    };
    let mut best: Option<(usize, f64)> = None;
    for (i, r) in per_jumps.iter().enumerate() {
        if let Some(v) = r.value
            && best.is_none_or(|(_, b)| better(v, b))
        {
            best = Some((i, v));
        }
    }
    let bound = overall_bound(problem, &per_jumps);
    Ok(OptimizeResult {
        per_jumps,
        best: best.map(|(i, _)| i),
        bound,
    })
}

#[cfg(test)]
mod tests;
