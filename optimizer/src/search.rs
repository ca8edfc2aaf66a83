//! The nonlinear layer: a deterministic Nelder–Mead search (argmin) over the fall's shape and
//! the spring preload around the convex core, then verification of the winner from scratch.

use std::cell::RefCell;
use std::collections::HashMap;
use std::f64::consts::TAU;
use std::rc::Rc;

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use camdesign::stickslip::{StickSlipSettings, WallModel, simulate_capsule};
use camdesign::{
    CamLaw, DriveModel, IdealThrust, MotionLaw, SliderLoads, TorqueExtreme, polyline_with_laws,
};
use serde::Serialize;

use crate::error::OptimizeError;
use crate::lp::{Angles, JumpLp, JumpSolution, LpOutcome, RowKind, solve_sequential};
use crate::outcome::{JumpStatus, SearchStop, all_converged};
use crate::problem::{Family, Objective, Problem};
pub use crate::verify::{Check, verify};

/// Nelder–Mead iteration budget per jump count.
const MAX_ITERS: u64 = 300;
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
    /// Points the outer search evaluated.
    pub evaluations: usize,
    /// Why each run of the outer search stopped (one per start simplex), from argmin's
    /// termination status.
    pub stops: Vec<SearchStop>,
    /// True when at least one search ran and every run converged; false on an error, at the
    /// iteration budget, or when no search ran (an infeasible jump count).
    pub search_converged: bool,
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
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Metrics {
    asymmetry: f64,
    ideal_mean: f64,
    ripple_cv: f64,
    /// Exact peak drive torque, N·m.
    peak_torque: Option<TorqueExtreme>,
    /// Exact brake torque (magnitude of the most negative motor torque, ≥ 0), N·m.
    brake_torque: Option<TorqueExtreme>,
    min_margin: Option<f64>,
    visco: Option<f64>,
    /// Sampled rocking-moment amplitude, N·m (when the objective or a limit needs it).
    rocking: Option<f64>,
}

#[derive(Debug, Clone)]
struct Candidate {
    score: f64,
    preload: f64,
    solution: JumpSolution,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
}

/// A point of the outer space designed and analysed. Nothing here depends on the limits that
/// [`Search::violations`] checks against the metrics (the torque and ripple bounds), so the
/// re-optimisations that relax one of those share these with the first search.
#[derive(Debug, Clone)]
struct Evaluated {
    metrics: Metrics,
    preload: f64,
    solution: JumpSolution,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
}

/// Every point evaluated for one jump count, by the bits of its clamped outer point (`None`
/// where no law was built).
type Designs = Rc<RefCell<HashMap<Vec<u64>, Option<Evaluated>>>>;

/// A jump solution built into a law.
struct Built {
    solution: JumpSolution,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
    law: CamLaw,
}

struct Search<'a> {
    problem: &'a Problem,
    jumps: u32,
    base: JumpLp,
    best: RefCell<Option<Candidate>>,
    least_violating: RefCell<Option<(f64, Vec<String>)>>,
    evaluations: RefCell<usize>,
    /// Every design evaluated (shared with the searches of relaxed problems).
    designs: Designs,
}

fn mm(v: f64) -> f64 {
    v * 1e3
}

impl<'a> Search<'a> {
    #[cfg(test)]
    fn new(problem: &'a Problem, jumps: u32) -> Search<'a> {
        Search::with_designs(problem, jumps, Designs::default())
    }

    /// A search that looks designs up in (and adds them to) `designs`, which must come from
    /// searches of the same problem up to the torque and ripple bounds.
    fn with_designs(problem: &'a Problem, jumps: u32, designs: Designs) -> Search<'a> {
        let c = &problem.capsule;
        let l = &problem.limits;
        let period = mm(TAU * c.pitch_radius / jumps as f64);
        let (ratio, share) = match problem.family {
            Family::Oscar => (vec![1.0], vec![1.0]),
            Family::FallChain { segments } => {
                (vec![1.0; segments], vec![1.0 / segments as f64; segments])
            }
        };
        let slope = |angle: f64| c.inner_radius * angle.tan() / c.pitch_radius;
        let base = JumpLp {
            period,
            stroke: if l.stroke_min == l.stroke_max {
                (mm(l.stroke_min), mm(l.stroke_max))
            } else {
                (
                    mm(l.stroke_min) * (1.0 + GEOMETRY_SLACK),
                    mm(l.stroke_max) * (1.0 - GEOMETRY_SLACK),
                )
            },
            fall_slope_max: slope(l.max_fall_angle) * (1.0 - GEOMETRY_SLACK),
            rise_slope_max: slope(l.max_rise_angle) * (1.0 - GEOMETRY_SLACK),
            separation_bounds: vec![None; ratio.len()],
            fall_ratio: ratio,
            fall_share: share,
            min_blend: mm(l.min_blend) * (1.0 + GEOMETRY_SLACK),
            min_crest: mm(problem.min_crest_radius()) * (1.0 + GEOMETRY_SLACK),
            min_dwell: l.min_dwell_fraction * period * (1.0 + GEOMETRY_SLACK),
        };
        Search {
            problem,
            jumps,
            base,
            best: RefCell::new(None),
            least_violating: RefCell::new(None),
            evaluations: RefCell::new(0),
            designs,
        }
    }

    fn preload_of(&self, u: f64) -> f64 {
        let l = &self.problem.limits;
        l.preload_min + u.clamp(0.0, 1.0) * (l.preload_max - l.preload_min)
    }

    /// Whether the outer space has a third coordinate, the dwell: for the objectives that are
    /// not served by the LP's longest rise (min-ripple, min-peak-torque), more dwell than the
    /// least can be better, so the outer search chooses it.
    fn searches_dwell(&self) -> bool {
        matches!(
            self.problem.objective,
            Objective::MinRipple | Objective::MinPeakTorque | Objective::MinRocking
        )
    }

    /// The LP for a point of the outer space: fall shape, preload and dwell (`0` = the least
    /// dwell the limits allow, `1` = half the jump period).
    fn lp_for(&self, shape: f64, preload: f64, dwell: f64) -> JumpLp {
        let mut lp = self.base.clone();
        let shape = shape.clamp(0.0, 1.0);
        let extra = (0.5 * lp.period - lp.min_dwell).max(0.0);
        lp.min_dwell += dwell.clamp(0.0, 1.0) * extra;
        match self.problem.family {
            Family::Oscar => lp.fall_ratio = vec![0.15 + 0.85 * shape],
            Family::FallChain { segments } => {
                // slope ∝ (F0 + k h)^(−p), p = 3 (1 − shape): shape 1 is the straight fall
                let p = 3.0 * (1.0 - shape);
                let k = self.problem.capsule.loads.spring_rate;
                let h_top = self.problem.limits.stroke_max;
                let force =
                    |j: usize| preload + k * h_top * (1.0 - (j as f64 + 0.5) / segments as f64);
                let bottom = force(segments - 1);
                lp.fall_ratio = (0..segments)
                    .map(|j| (bottom / force(j)).powf(p).min(1.0))
                    .collect();
            }
        }
        lp
    }

    fn separation_bounds(
        &self,
        preload: f64,
        sol: Option<&JumpSolution>,
        a: &Angles,
        lp: &JumpLp,
    ) -> Vec<Option<f64>> {
        let c = &self.problem.capsule;
        let lim = &self.problem.limits;
        let m = lp.pieces();
        let mut out = vec![None; m];
        let (Some(margin), true) = (lim.min_separation_margin, c.loads.mass > 0.0) else {
            return out;
        };
        let l = &c.loads;
        let inertia = l.mass * c.omega * c.omega * c.pitch_radius * c.pitch_radius; // N·m
        let fr = l.wall_friction + l.guide_friction;
        let convex = JumpLp::convex_corners(a);
        // heights of the corners, m
        let (h_top, h_c): (f64, Vec<f64>) = match sol {
            Some(s) => {
                let mut h = s.h;
                let mut hc = Vec::new();
                for j in 0..m - 1 {
                    h -= s.hj[j];
                    hc.push(h / 1e3);
                }
                (s.h / 1e3, hc)
            }
            None => (
                lim.stroke_min,
                (1..m)
                    .map(|j| lim.stroke_min * (1.0 - j as f64 / m as f64))
                    .collect(),
            ),
        };
        let bound = |a_force: f64, cos_a: f64| {
            let avail = a_force - margin - MARGIN_SLACK;
            (avail > 0.0).then(|| mm(inertia / (cos_a.powi(3) * avail)))
        };
        // the crest: both tangent points (rise side retracting, fall side advancing)
        let rho_b = sol.map_or(lp.min_blend, |s| s.rho[1]) / 1e3;
        let top = h_top - rho_b * (1.0 - a.falls[0].cos().min(a.rise.cos()));
        let fall_side = bound(preload + l.spring_rate * top - fr, a.falls[0].cos());
        let rise_side = bound(preload + l.spring_rate * top + fr, a.rise.cos());
        out[0] = match (fall_side, rise_side) {
            (Some(x), Some(y)) => Some(x.max(y)),
            _ => None,
        };
        for j in 0..m - 1 {
            if convex[2 + j] {
                out[1 + j] = bound(preload + l.spring_rate * h_c[j] - fr, a.falls[j + 1].cos());
            }
        }
        out
    }

    /// Corners and fillets of the whole law (rad, m) from a jump solution.
    fn law_of(&self, s: &JumpSolution) -> (Vec<(f64, f64)>, Vec<f64>) {
        let r_p = self.problem.capsule.pitch_radius;
        let m = s.l.len();
        let mut corners = Vec::new();
        let mut fillets = Vec::new();
        let to = |x_mm: f64| x_mm / 1e3 / r_p;
        let no_dwell = s.lw < 1e-9;
        for j in 0..self.jumps {
            let o = j as f64 * self.base.period;
            corners.push((to(o), 0.0));
            fillets.push(
                if no_dwell {
                    s.rho[0].max(s.rho[m + 1])
                } else {
                    s.rho[0]
                } / 1e3,
            );
            let mut x = o + s.lr;
            let mut h = s.h;
            corners.push((to(x), h / 1e3));
            fillets.push(s.rho[1] / 1e3);
            for i in 0..m {
                x += s.l[i];
                h -= s.hj[i];
                if i + 1 < m {
                    corners.push((to(x), h / 1e3));
                    fillets.push(s.rho[2 + i] / 1e3);
                }
            }
            if !no_dwell {
                corners.push((to(x), 0.0));
                fillets.push(s.rho[m + 1] / 1e3);
            }
        }
        (corners, fillets)
    }

    fn metrics(&self, law: &CamLaw, preload: f64, steps_check: bool) -> Metrics {
        let p = self.problem;
        let c = &p.capsule;
        let duty = law.duty();
        let ideal = IdealThrust::new(law, c.sliders, c.loads.wall_friction, c.wall_loss);
        let loads = SliderLoads { preload, ..c.loads };
        let need_drive =
            p.limits.max_motor_torque.is_some() || p.objective == Objective::MinPeakTorque;
        let need_brake = p.limits.max_brake_torque.is_some();
        let need_sep = p.limits.min_separation_margin.is_some();
        let unbounded = TorqueExtreme {
            value: f64::INFINITY,
            at_theta: 0.0,
            gap: 0.0,
        };
        let (peak_torque, brake_torque, min_margin) =
            match DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius) {
                Ok(model) => {
                    let (drive, brake) = match (need_drive, need_brake) {
                        (true, true) => {
                            let (d, b) = model.peak_drive_and_brake(c.omega);
                            (Some(d), Some(b))
                        }
                        (true, false) => (Some(model.peak_drive(c.omega)), None),
                        (false, true) => (None, Some(model.peak_brake(c.omega))),
                        (false, false) => (None, None),
                    };
                    // the brake as a magnitude
                    let brake = brake.map(|b| TorqueExtreme {
                        value: (-b.value).max(0.0),
                        ..b
                    });
                    (
                        drive,
                        brake,
                        need_sep.then(|| model.separation(c.omega).min_margin),
                    )
                }
                Err(_) => (
                    need_drive.then_some(unbounded),
                    need_brake.then_some(unbounded),
                    need_sep.then_some(f64::NEG_INFINITY),
                ),
            };
        let visco = (p.objective == Objective::ViscoelasticThrust).then(|| {
            let mut s = StickSlipSettings::new(WallModel::KvCoulomb, c.sliders, c.omega);
            s.steps_per_rev = if steps_check { 3600 } else { 720 };
            s.step_check = steps_check;
            match simulate_capsule(law, &c.wall, &s) {
                Ok(run) if run.summary.converged => run.summary.mean_thrust_n,
                _ => f64::NEG_INFINITY,
            }
        });
        let rocking = (p.objective == Objective::MinRocking
            || p.limits.max_rocking_moment.is_some())
        .then(|| crate::rocking::rocking_amplitude(law, c.sliders, c.loads.mass, c.omega));
        Metrics {
            rocking,
            asymmetry: duty.asymmetry(),
            ideal_mean: ideal.mean,
            ripple_cv: ideal.ripple_cv().unwrap_or(f64::INFINITY),
            peak_torque,
            brake_torque,
            min_margin,
            visco,
        }
    }

    fn score(&self, m: &Metrics, preload: f64) -> f64 {
        let base = match self.problem.objective {
            Objective::Asymmetry => m.asymmetry,
            Objective::IdealThrust => m.ideal_mean,
            Objective::ViscoelasticThrust => m.visco.unwrap_or(f64::NEG_INFINITY),
            Objective::MinRipple => -m.ripple_cv,
            Objective::MinPeakTorque => -m.peak_torque.map_or(f64::INFINITY, |t| t.value),
            Objective::MinRocking => -m.rocking.unwrap_or(f64::INFINITY) / self.rocking_unit(),
        };
        // ties go to the lower preload (less torque, same geometry)
        base - 1e-9 * preload / self.problem.limits.preload_max.max(1.0)
    }

    /// The moment the rocking objective is scored in, N·m: `m ω² r_p H_max` (the sliders'
    /// mass at the speed over the pitch radius and the stroke), so that the search's cost is
    /// of order 1 whatever the units make of it (its convergence test is absolute).
    fn rocking_unit(&self) -> f64 {
        let c = &self.problem.capsule;
        let unit =
            c.loads.mass * c.omega * c.omega * c.pitch_radius * self.problem.limits.stroke_max;
        if unit > 0.0 { unit } else { 1.0 }
    }

    /// Nonlinear violations (normalised) with the limit names.
    fn violations(&self, m: &Metrics) -> (f64, Vec<String>) {
        let l = &self.problem.limits;
        let mut v = 0.0;
        let mut names = Vec::new();
        for (key, max, t) in [
            ("max_motor_torque_mnm", l.max_motor_torque, m.peak_torque),
            ("max_brake_torque_mnm", l.max_brake_torque, m.brake_torque),
        ] {
            if let (Some(max), Some(t)) = (max, t) {
                // the proven bound of the true extreme, against the limit less a slack
                let over = t.value + t.gap - max * (1.0 - TORQUE_SLACK);
                if over > 0.0 {
                    v += (over / max.max(1e-6)).min(1e6);
                    names.push(key.to_string());
                }
            }
        }
        if let Some(max) = l.max_ripple_cv
            && m.ripple_cv > max * (1.0 - GEOMETRY_SLACK)
        {
            v += (m.ripple_cv - max * (1.0 - GEOMETRY_SLACK)) / max.max(1e-6);
            names.push("max_ripple_cv".to_string());
        }
        if let (Some(max), Some(r)) = (l.max_rocking_moment, m.rocking)
            && r > max * (1.0 - TORQUE_SLACK)
        {
            v += ((r - max * (1.0 - TORQUE_SLACK)) / max).min(1e6);
            names.push("max_rocking_moment_mnm".to_string());
        }
        if let (Some(min), Some(g)) = (l.min_separation_margin, m.min_margin)
            && g < min + MARGIN_SLACK
        {
            v += (min + MARGIN_SLACK - g).min(1e6);
            names.push("min_separation_margin_n".to_string());
        }
        (v, names)
    }

    /// Solves the LP for an outer point and builds its law.
    fn design(&self, shape: f64, preload: f64, dwell: f64) -> Result<Built, Box<LpOutcome>> {
        let mut lp = self.lp_for(shape, preload, dwell);
        let cold = Angles {
            rise: (lp.stroke.0 / (0.8 * lp.period)).atan(),
            falls: lp
                .fall_ratio
                .iter()
                .map(|r| (r * lp.fall_slope_max).atan())
                .collect(),
        };
        // always the same start: the sequential LP can settle on different fixed points from
        // different starts, and a point of the outer space must give one design whatever was
        // evaluated before it (a warm start from the last point halves the LP rounds but makes
        // the design depend on the search's history)
        let start = cold;
        let lp_for_bounds = lp.clone();
        let laws = &self.problem.laws;
        let out = if laws.is_lines() {
            solve_sequential(&mut lp, start, |s, a| {
                self.separation_bounds(preload, s, a, &lp_for_bounds)
            })
            .0
        } else {
            crate::smooth_jump::solve(&lp, laws)
        };
        match out {
            LpOutcome::Solved(s) => {
                let (corners, fillets) = self.law_of(&s);
                let pieces = laws.for_pieces(&corners);
                match polyline_with_laws(
                    self.problem.capsule.pitch_radius,
                    &corners,
                    &fillets,
                    &pieces,
                ) {
                    Ok(law) => Ok(Built {
                        solution: s,
                        corners,
                        fillets,
                        law,
                    }),
                    Err(e) => Err(Box::new(LpOutcome::Failed(e.to_string()))),
                }
            }
            other => Err(Box::new(other)),
        }
    }

    fn evaluate(&self, u: &[f64]) -> f64 {
        *self.evaluations.borrow_mut() += 1;
        let outside: f64 = u.iter().map(|&x| (x - x.clamp(0.0, 1.0)).abs()).sum();
        // the design depends on the point clamped into the unit box only: points outside it
        // (the simplex steps out at the bounds) repeat designs, which are looked up
        let key: Vec<u64> = u.iter().map(|&x| x.clamp(0.0, 1.0).to_bits()).collect();
        let known = self.designs.borrow().get(&key).cloned();
        let point = match known {
            Some(p) => p,
            None => {
                let p = self.evaluate_design(u);
                self.designs.borrow_mut().insert(key, p.clone());
                p
            }
        };
        let Some(point) = point else {
            return 1e3 + outside;
        };
        let score = self.score(&point.metrics, point.preload);
        let (violation, broken) = self.violations(&point.metrics);
        if violation == 0.0 && outside == 0.0 && score.is_finite() {
            let better = self.best.borrow().as_ref().is_none_or(|b| score > b.score);
            if better {
                *self.best.borrow_mut() = Some(Candidate {
                    score,
                    preload: point.preload,
                    solution: point.solution,
                    corners: point.corners,
                    fillets: point.fillets,
                });
            }
        } else {
            let lv = self
                .least_violating
                .borrow()
                .as_ref()
                .is_none_or(|(v, _)| violation < *v);
            if lv {
                *self.least_violating.borrow_mut() = Some((violation, broken));
            }
        }
        let s = if score.is_finite() { score } else { -1e2 };
        -s + 10.0 * violation + 10.0 * outside
    }

    /// Designs and analyses the clamped point `u` (`None` when no law is built).
    fn evaluate_design(&self, u: &[f64]) -> Option<Evaluated> {
        let (shape, pu) = (u[0], u[1]);
        let dwell = u.get(2).copied().unwrap_or(0.0);
        let preload = self.preload_of(pu);
        let Built {
            solution,
            corners,
            fillets,
            law,
        } = self.design(shape, preload, dwell).ok()?;
        Some(Evaluated {
            metrics: self.metrics(&law, preload, false),
            preload,
            solution,
            corners,
            fillets,
        })
    }
}

/// The outer problem as argmin sees it.
struct OuterCost<'s, 'a>(&'s Search<'a>);

impl CostFunction for OuterCost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.0.evaluate(p))
    }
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

/// Optimises one jump count from the two fixed start simplexes, with the designs evaluated so
/// far for it (by searches of the same problem up to its torque and ripple bounds).
fn optimize_jumps(problem: &Problem, jumps: u32, designs: &Designs) -> JumpResult {
    let search = Search::with_designs(problem, jumps, Rc::clone(designs));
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
    // the most permissive point first: if its LP is infeasible, the limits conflict
    if let Err(out) = search.design(1.0, problem.limits.preload_max, 0.0)
        && let LpOutcome::Infeasible(rows) = *out
    {
        return empty(
            JumpStatus::Infeasible,
            Some(explain_infeasible(problem, jumps, &rows)),
            vec![SearchStop::LpInfeasible],
            1,
        );
    }
    // Two deterministic starts: the straight, steepest fall at the smallest preload (the
    // optimum when nothing nonlinear binds) and the middle of the space (where torque-limited
    // shapes live); the best point meeting every limit over both runs wins.
    // Where the dwell is searched too, each simplex gains that coordinate (from the least
    // dwell, and from a quarter of the room) and a vertex that moves it.
    let mut starts = vec![
        vec![vec![1.0, 0.0], vec![0.8, 0.0], vec![1.0, 0.25]],
        vec![vec![0.5, 0.5], vec![0.3, 0.5], vec![0.5, 0.75]],
    ];
    if search.searches_dwell() {
        for (simplex, dwell) in starts.iter_mut().zip([0.0, 0.25]) {
            for v in simplex.iter_mut() {
                v.push(dwell);
            }
            let mut moved = simplex[0].clone();
            moved[2] = dwell + 0.2;
            simplex.push(moved);
        }
    }
    let mut stops = Vec::new();
    for simplex in starts {
        let stop = match NelderMead::new(simplex).with_sd_tolerance(1e-10) {
            Ok(nm) => match Executor::new(OuterCost(&search), nm)
                .configure(|s| s.max_iters(MAX_ITERS))
                .run()
            {
                Ok(res) => SearchStop::from_status(res.state().get_termination_status()),
                Err(e) => SearchStop::Error(e.to_string()),
            },
            Err(e) => SearchStop::Error(format!("setup: {e}")),
        };
        stops.push(stop);
    }
    let evaluations = *search.evaluations.borrow();
    let Some(best) = search.best.borrow().clone() else {
        let names = search
            .least_violating
            .borrow()
            .as_ref()
            .map(|(_, n)| n.join(", "))
            .filter(|n| !n.is_empty())
            .unwrap_or_else(|| "no point even built a law (the stroke, angle, fillet and dwell limits leave no room)".into());
        return empty(
            JumpStatus::NoVerifiedDesign,
            Some(format!(
                "no point of the search met every limit for k = {jumps}; the closest still broke: {names}"
            )),
            stops,
            evaluations,
        );
    };
    // verify exactly what a spec would carry: degrees and millimetres, converted back
    let spec_corners: Vec<(f64, f64)> = best
        .corners
        .iter()
        .map(|&(t, h)| (t.to_degrees().to_radians(), (h * 1e3) / 1000.0))
        .collect();
    let spec_fillets: Vec<f64> = best.fillets.iter().map(|&r| (r * 1e3) / 1000.0).collect();
    let (law, checks) = verify(problem, &spec_corners, &spec_fillets, best.preload);
    let verified = law.is_some() && checks.iter().all(|c| c.ok);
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
    let outcome = if verified {
        JumpStatus::Optimal
    } else {
        JumpStatus::NoVerifiedDesign
    };
    JumpResult {
        value: if verified { value } else { None },
        message: (!verified).then(|| {
            let failed: Vec<String> = checks
                .iter()
                .filter(|c| !c.ok)
                .map(|c| c.limit.clone())
                .collect();
            format!(
                "the best design found fails its verification: {}",
                failed.join(", ")
            )
        }),
        asymmetry: law.as_ref().map(|l| l.duty().asymmetry()),
        law: if verified { law } else { None },
        laws: problem.laws.for_pieces(&spec_corners),
        corners: spec_corners,
        fillets: spec_fillets,
        preload: best.preload,
        binding,
        checks,
        verified,
        evaluations,
        ..result(outcome, stops)
    }
}

/// Optimises every jump count of the problem. Finite-difference gains of binding nonlinear
/// limits are filled by re-optimising with the limit relaxed by 2 %.
pub fn optimize(problem: &Problem) -> Result<OptimizeResult, OptimizeError> {
    problem.validate()?;
    // the designs of each jump count: a relaxed re-optimisation below differs from the problem
    // only in a torque or ripple bound, which no design or metric depends on, so it reuses
    // every point the first search evaluated (the same values, looked up instead of recomputed)
    let designs: Vec<Designs> = problem.jumps.iter().map(|_| Designs::default()).collect();
    let mut per_jumps: Vec<JumpResult> = problem
        .jumps
        .iter()
        .zip(&designs)
        .map(|(&k, d)| optimize_jumps(problem, k, d))
        .collect();
    for (r, designs) in per_jumps.iter_mut().zip(&designs) {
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
                _ => None,
            }
            .map(|(max, unit)| {
                let step = *max * 0.02;
                *max += step;
                step * unit
            });
            let Some(step) = step else { continue };
            if let Some(v1) = optimize_jumps(&relaxed, r.jumps, designs).value {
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
    Ok(OptimizeResult {
        per_jumps,
        best: best.map(|(i, _)| i),
    })
}

#[cfg(test)]
mod tests;
