//! The nonlinear layer: a deterministic Nelder–Mead search (argmin) over the fall's shape and
//! the spring preload around the convex core, then verification of the winner from scratch.

use std::cell::RefCell;
use std::f64::consts::TAU;

use argmin::core::{CostFunction, Error as ArgminError, Executor, State};
use argmin::solver::neldermead::NelderMead;
use camdesign::stickslip::{StickSlipSettings, WallModel, simulate_capsule};
use camdesign::{CamLaw, DriveModel, IdealThrust, SliderLoads, polyline};
use serde::Serialize;

use crate::error::OptimizeError;
use crate::lp::{Angles, JumpLp, JumpSolution, LpOutcome, RowKind, solve_sequential};
use crate::problem::{Family, Objective, Problem};

/// Samples per revolution of the torque analysis during the search (as in the verification:
/// a coarser search lets narrow torque peaks through).
const SEARCH_SAMPLES: usize = 3600;
/// Samples per revolution when verifying.
const VERIFY_SAMPLES: usize = 3600;
/// Nelder–Mead iteration budget per jump count.
const MAX_ITERS: u64 = 300;

/// One verified limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// Spec key of the limit.
    pub limit: String,
    /// The design's value, in the key's unit.
    pub value: f64,
    /// The bound, in the key's unit.
    pub bound: f64,
    /// Tolerance allowed in the comparison, in the key's unit.
    pub tolerance: f64,
    /// Whether it holds.
    pub ok: bool,
}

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
    /// `optimal`, `infeasible` or `no-verified-design`.
    pub status: &'static str,
    /// Objective value (its natural unit: Δd, N, cv or N·m).
    pub value: Option<f64>,
    /// Why it is infeasible, naming the conflicting limits.
    pub message: Option<String>,
    /// The verified law.
    pub law: Option<CamLaw>,
    /// Its corners `(θ, h)`, rad and m.
    pub corners: Vec<(f64, f64)>,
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
    /// Why the outer search stopped.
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
    peak_torque: Option<f64>,
    min_margin: Option<f64>,
    visco: Option<f64>,
}

#[derive(Debug, Clone)]
struct Candidate {
    score: f64,
    preload: f64,
    solution: JumpSolution,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
}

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
}

fn mm(v: f64) -> f64 {
    v * 1e3
}

impl<'a> Search<'a> {
    fn new(problem: &'a Problem, jumps: u32) -> Search<'a> {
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
            stroke: (mm(l.stroke_min), mm(l.stroke_max)),
            fall_slope_max: slope(l.max_fall_angle),
            rise_slope_max: slope(l.max_rise_angle),
            separation_bounds: vec![None; ratio.len()],
            fall_ratio: ratio,
            fall_share: share,
            min_blend: mm(l.min_blend),
            min_crest: mm(c.tip_radius),
            min_dwell: l.min_dwell_fraction * period,
        };
        Search {
            problem,
            jumps,
            base,
            best: RefCell::new(None),
            least_violating: RefCell::new(None),
            evaluations: RefCell::new(0),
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
            Objective::MinRipple | Objective::MinPeakTorque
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
            let avail = a_force - margin;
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

    fn metrics(&self, law: &CamLaw, preload: f64, samples: usize, steps_check: bool) -> Metrics {
        let p = self.problem;
        let c = &p.capsule;
        let duty = law.duty();
        let ideal = IdealThrust::new(law, c.sliders, c.loads.wall_friction, c.wall_loss);
        let loads = SliderLoads { preload, ..c.loads };
        let need_torque =
            p.limits.max_motor_torque.is_some() || p.objective == Objective::MinPeakTorque;
        let need_sep = p.limits.min_separation_margin.is_some();
        let (peak_torque, min_margin) =
            match DriveModel::new(law, c.sliders, loads, c.bearing_loss, c.inner_radius) {
                Ok(model) => (
                    need_torque.then(|| model.motor_torque(c.omega, samples).max),
                    need_sep.then(|| model.separation(c.omega).min_margin),
                ),
                Err(_) => (
                    need_torque.then_some(f64::INFINITY),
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
        Metrics {
            asymmetry: duty.asymmetry(),
            ideal_mean: ideal.mean,
            ripple_cv: ideal.ripple_cv().unwrap_or(f64::INFINITY),
            peak_torque,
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
            Objective::MinPeakTorque => -m.peak_torque.unwrap_or(f64::INFINITY),
        };
        // ties go to the lower preload (less torque, same geometry)
        base - 1e-9 * preload / self.problem.limits.preload_max.max(1.0)
    }

    /// Nonlinear violations (normalised) with the limit names.
    fn violations(&self, m: &Metrics) -> (f64, Vec<String>) {
        let l = &self.problem.limits;
        let mut v = 0.0;
        let mut names = Vec::new();
        if let (Some(max), Some(t)) = (l.max_motor_torque, m.peak_torque)
            && t > max
        {
            v += (t - max) / max.max(1e-6);
            names.push("max_motor_torque_mnm".to_string());
        }
        if let Some(max) = l.max_ripple_cv
            && m.ripple_cv > max
        {
            v += (m.ripple_cv - max) / max.max(1e-6);
            names.push("max_ripple_cv".to_string());
        }
        if let (Some(min), Some(g)) = (l.min_separation_margin, m.min_margin)
            && g < min
        {
            v += (min - g).min(1e6);
            names.push("min_separation_margin_n".to_string());
        }
        (v, names)
    }

    /// Solves the LP for an outer point and builds its law.
    fn design(&self, shape: f64, preload: f64, dwell: f64) -> Result<Built, Box<LpOutcome>> {
        let mut lp = self.lp_for(shape, preload, dwell);
        let start = Angles {
            rise: (lp.stroke.0 / (0.8 * lp.period)).atan(),
            falls: lp
                .fall_ratio
                .iter()
                .map(|r| (r * lp.fall_slope_max).atan())
                .collect(),
        };
        let lp_for_bounds = lp.clone();
        let (out, _) = solve_sequential(&mut lp, start, |s, a| {
            self.separation_bounds(preload, s, a, &lp_for_bounds)
        });
        match out {
            LpOutcome::Solved(s) => {
                let (corners, fillets) = self.law_of(&s);
                match polyline(self.problem.capsule.pitch_radius, &corners, &fillets) {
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
        let (shape, pu) = (u[0], u[1]);
        let dwell = u.get(2).copied().unwrap_or(0.0);
        let preload = self.preload_of(pu);
        let Ok(Built {
            solution: sol,
            corners,
            fillets,
            law,
        }) = self.design(shape, preload, dwell)
        else {
            return 1e3 + outside;
        };
        let m = self.metrics(&law, preload, SEARCH_SAMPLES, false);
        let score = self.score(&m, preload);
        let (viol, names) = self.violations(&m);
        if viol == 0.0 && outside == 0.0 && score.is_finite() {
            let better = self.best.borrow().as_ref().is_none_or(|b| score > b.score);
            if better {
                *self.best.borrow_mut() = Some(Candidate {
                    score,
                    preload,
                    solution: sol,
                    corners,
                    fillets,
                });
            }
        } else {
            let lv = self
                .least_violating
                .borrow()
                .as_ref()
                .is_none_or(|(v, _)| viol < *v);
            if lv {
                *self.least_violating.borrow_mut() = Some((viol, names));
            }
        }
        let s = if score.is_finite() { score } else { -1e2 };
        -s + 10.0 * viol + 10.0 * outside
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
    let fall = mm(l.stroke_min) / slope(l.max_fall_angle) * deg_per_mm;
    let rise = mm(l.stroke_min) / slope(l.max_rise_angle) * deg_per_mm;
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

/// Verifies a law from scratch against every limit.
pub fn verify(
    problem: &Problem,
    corners: &[(f64, f64)],
    fillets: &[f64],
    preload: f64,
) -> (Option<CamLaw>, Vec<Check>) {
    let c = &problem.capsule;
    let l = &problem.limits;
    let mut checks = Vec::new();
    let law = match polyline(c.pitch_radius, corners, fillets) {
        Ok(law) => law,
        Err(e) => {
            checks.push(Check {
                limit: format!("law builds ({e})"),
                value: 0.0,
                bound: 0.0,
                tolerance: 0.0,
                ok: false,
            });
            return (None, checks);
        }
    };
    let mut push = |limit: &str, value: f64, bound: f64, tolerance: f64, ok: bool| {
        checks.push(Check {
            limit: limit.to_string(),
            value,
            bound,
            tolerance,
            ok,
        });
    };
    let stroke = mm(law.stroke());
    if l.stroke_min == l.stroke_max {
        push(
            "stroke_mm",
            stroke,
            mm(l.stroke_min),
            1e-6,
            (stroke - mm(l.stroke_min)).abs() <= 1e-6,
        );
    } else {
        push(
            "stroke_min_mm",
            stroke,
            mm(l.stroke_min),
            1e-6,
            stroke >= mm(l.stroke_min) - 1e-6,
        );
        push(
            "stroke_max_mm",
            stroke,
            mm(l.stroke_max),
            1e-6,
            stroke <= mm(l.stroke_max) + 1e-6,
        );
    }
    let fall = law.max_fall_angle(c.inner_radius).to_degrees();
    push(
        "max_fall_angle_deg",
        fall,
        l.max_fall_angle.to_degrees(),
        1e-6,
        fall <= l.max_fall_angle.to_degrees() + 1e-6,
    );
    let rise = law.max_rise_angle(c.inner_radius).to_degrees();
    push(
        "max_rise_angle_deg",
        rise,
        l.max_rise_angle.to_degrees(),
        1e-6,
        rise <= l.max_rise_angle.to_degrees() + 1e-6,
    );
    let radii = law.radii();
    let smallest = radii
        .min_convex
        .unwrap_or(f64::INFINITY)
        .min(radii.min_concave.unwrap_or(f64::INFINITY));
    let smallest = if smallest.is_finite() {
        mm(smallest)
    } else {
        f64::INFINITY
    };
    push(
        "min_blend_mm",
        smallest,
        mm(l.min_blend),
        1e-6,
        smallest >= mm(l.min_blend) - 1e-6,
    );
    if c.tip_radius > 0.0 {
        let crest = radii.min_convex.map_or(f64::INFINITY, mm);
        let followed = law.surface(c.tip_radius).is_ok();
        push(
            "follower.tip_radius_mm",
            crest,
            mm(c.tip_radius),
            1e-6,
            followed && crest >= mm(c.tip_radius) - 1e-6,
        );
    }
    let dwell = law.duty().dwell;
    push(
        "min_dwell_fraction",
        dwell,
        l.min_dwell_fraction,
        1e-9,
        dwell >= l.min_dwell_fraction - 1e-9,
    );
    push(
        "preload_min_n",
        preload,
        l.preload_min,
        0.0,
        preload >= l.preload_min,
    );
    push(
        "preload_max_n",
        preload,
        l.preload_max,
        0.0,
        preload <= l.preload_max,
    );
    let loads = SliderLoads { preload, ..c.loads };
    match DriveModel::new(&law, c.sliders, loads, c.bearing_loss, c.inner_radius) {
        Ok(model) => {
            if let Some(min) = l.min_separation_margin {
                let g = model.separation(c.omega).min_margin;
                push("min_separation_margin_n", g, min, 1e-9, g >= min - 1e-9);
            }
            if let Some(max) = l.max_motor_torque {
                let t = model.motor_torque(c.omega, VERIFY_SAMPLES).max;
                push(
                    "max_motor_torque_mnm",
                    t * 1e3,
                    max * 1e3,
                    1e-6,
                    t <= max + 1e-9,
                );
            }
        }
        Err(e) => push(&format!("drive model ({e})"), 0.0, 0.0, 0.0, false),
    }
    if let Some(max) = l.max_ripple_cv {
        let cv = IdealThrust::new(&law, c.sliders, c.loads.wall_friction, c.wall_loss)
            .ripple_cv()
            .unwrap_or(f64::INFINITY);
        push("max_ripple_cv", cv, max, 1e-9, cv <= max + 1e-9);
    }
    (Some(law), checks)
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

fn optimize_jumps(problem: &Problem, jumps: u32) -> JumpResult {
    let search = Search::new(problem, jumps);
    let empty = |status, message: Option<String>, termination: String, evaluations| JumpResult {
        jumps,
        status,
        value: None,
        message,
        law: None,
        corners: Vec::new(),
        fillets: Vec::new(),
        preload: problem.limits.preload_min,
        asymmetry: None,
        binding: Vec::new(),
        checks: Vec::new(),
        verified: false,
        evaluations,
        termination,
    };
    // the most permissive point first: if its LP is infeasible, the limits conflict
    if let Err(out) = search.design(1.0, problem.limits.preload_max, 0.0)
        && let LpOutcome::Infeasible(rows) = *out
    {
        return empty(
            "infeasible",
            Some(explain_infeasible(problem, jumps, &rows)),
            "LP infeasible".into(),
            1,
        );
    }
    // Two deterministic starts: the straight, steepest fall at the smallest preload (the
    // optimum when nothing nonlinear binds) and the middle of the space (where torque-limited
    // shapes live); the best point meeting every limit over both runs wins.
    // Where the dwell is searched too, each simplex gains that coordinate (from the least
    // dwell, and from a quarter of the room) and a vertex that moves it.
    let mut starts = [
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
                Ok(res) => res
                    .state()
                    .get_termination_reason()
                    .map_or("stopped".to_string(), |r| r.to_string()),
                Err(e) => format!("search error: {e}"),
            },
            Err(e) => format!("search setup error: {e}"),
        };
        stops.push(stop);
    }
    let termination = stops.join("; ");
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
            "no-verified-design",
            Some(format!(
                "no point of the search met every limit for k = {jumps}; the closest still broke: {names}"
            )),
            termination,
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
        .map(|law| search.metrics(law, best.preload, VERIFY_SAMPLES, true));
    if let Some(m) = &m {
        let l = &problem.limits;
        if let (Some(max), Some(t)) = (l.max_motor_torque, m.peak_torque)
            && t > 0.97 * max
        {
            binding.push(Binding {
                limit: "max_motor_torque_mnm".into(),
                gain_per_unit: f64::NAN,
                source: "finite-difference",
            });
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
    }
    let value = m.map(|m| search.score(&m, 0.0));
    let value = value.map(|v| match problem.objective {
        Objective::MinRipple | Objective::MinPeakTorque => -v,
        _ => v,
    });
    JumpResult {
        jumps,
        status: if verified {
            "optimal"
        } else {
            "no-verified-design"
        },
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
        corners: spec_corners,
        fillets: spec_fillets,
        preload: best.preload,
        binding,
        checks,
        verified,
        evaluations,
        termination,
    }
}

/// Optimises every jump count of the problem. Finite-difference gains of binding nonlinear
/// limits are filled by re-optimising with the limit relaxed by 2 %.
pub fn optimize(problem: &Problem) -> Result<OptimizeResult, OptimizeError> {
    problem.validate()?;
    let mut per_jumps: Vec<JumpResult> = problem
        .jumps
        .iter()
        .map(|&k| optimize_jumps(problem, k))
        .collect();
    for r in per_jumps.iter_mut() {
        let Some(v0) = r.value else { continue };
        for b in r
            .binding
            .iter_mut()
            .filter(|b| b.source == "finite-difference")
        {
            let mut relaxed = problem.clone();
            let step = match b.limit.as_str() {
                "max_motor_torque_mnm" => {
                    let max = problem
                        .limits
                        .max_motor_torque
                        .expect("binding torque limit");
                    relaxed.limits.max_motor_torque = Some(max * 1.02);
                    max * 0.02 * 1e3
                }
                _ => {
                    let max = problem.limits.max_ripple_cv.expect("binding ripple limit");
                    relaxed.limits.max_ripple_cv = Some(max * 1.02);
                    max * 0.02
                }
            };
            if let Some(v1) = optimize_jumps(&relaxed, r.jumps).value {
                b.gain_per_unit = (v1 - v0) / step;
            }
        }
    }
    let better = |a: f64, b: f64| match problem.objective {
        Objective::MinRipple | Objective::MinPeakTorque => a < b,
        _ => a > b,
    };
    let mut best: Option<usize> = None;
    for (i, r) in per_jumps.iter().enumerate() {
        if let Some(v) = r.value
            && best.is_none_or(|b| better(v, per_jumps[b].value.expect("best has a value")))
        {
            best = Some(i);
        }
    }
    Ok(OptimizeResult { per_jumps, best })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Capsule, Limits};
    use camdesign::stickslip::WallParams;
    use camdesign::{OscarParams, oscar};

    fn capsule(spring: f64, mass: f64) -> Capsule {
        Capsule {
            sliders: 12,
            pitch_radius: 0.010,
            inner_radius: 0.009,
            tip_radius: 0.0,
            loads: SliderLoads {
                mass,
                spring_rate: spring,
                preload: 2.0,
                wall_friction: 0.14,
                guide_friction: 0.02,
                contact_friction: 0.0,
            },
            bearing_loss: 0.0,
            wall_loss: 0.0,
            omega: 10.0 * TAU / 60.0,
            wall: WallParams::PAPER,
        }
    }

    fn limits() -> Limits {
        Limits {
            stroke_min: 0.010,
            stroke_max: 0.010,
            max_fall_angle: 80f64.to_radians(),
            max_rise_angle: 45f64.to_radians(),
            min_blend: 0.0,
            min_dwell_fraction: 0.0,
            preload_min: 0.5,
            preload_max: 10.0,
            max_motor_torque: None,
            max_ripple_cv: None,
            min_separation_margin: None,
        }
    }

    fn problem(limits: Limits, jumps: Vec<u32>) -> Problem {
        Problem {
            capsule: capsule(5000.0, 0.0015),
            limits,
            objective: Objective::Asymmetry,
            family: Family::Oscar,
            jumps,
        }
    }

    #[test]
    fn optimize_loose_limits_give_the_analytic_straight_fall_optimum() {
        // sharp corners allowed, no dwell: Δd = 1 − 2 k L_f / (2π r_p), L_f = H / m_max
        let p = problem(limits(), vec![1, 2, 3]);
        let r = optimize(&p).unwrap();
        for j in &r.per_jumps {
            let k = j.jumps as f64;
            let m_max = 0.009 * 80f64.to_radians().tan() / 0.010;
            let expected = 1.0 - 2.0 * k * (0.010 / m_max) / (TAU * 0.010);
            let v = j.value.unwrap();
            assert!(j.verified, "{:?}", j.checks);
            assert!((v - expected).abs() < 1e-6, "k = {k}: {v} vs {expected}");
        }
        assert_eq!(r.best, Some(0));
    }

    #[test]
    fn optimize_with_blends_and_dwell_beats_brute_force() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        let p = problem(l.clone(), vec![1]);
        let r = optimize(&p).unwrap();
        let best = &r.per_jumps[0];
        assert!(best.verified, "{:?}", best.checks);
        let v = best.value.unwrap();
        // brute force over the oscar family: advance, dwell, one blend
        let advances: Vec<f64> = (0..30).map(|i| 0.02 + 0.003 * i as f64).collect();
        let dwells: Vec<f64> = (0..8).map(|i| 0.004 + 0.001 * i as f64).collect();
        let (brute, _) = brute_force(&p, &advances, &dwells, &[0.0002, 0.0003, 0.0005], &[0.5]);
        assert!(brute > 0.0, "the grid found nothing feasible");
        assert!(v >= brute - 1e-6, "optimiser {v} < brute force {brute}");
    }

    /// The best oscar law of a grid (advance, dwell, blend, preload) meeting every limit, and
    /// every grid design's peak torque; the sharp height is bisected so the filleted law has
    /// exactly the stroke asked.
    fn brute_force(
        p: &Problem,
        advances: &[f64],
        dwells: &[f64],
        blends: &[f64],
        preloads: &[f64],
    ) -> (f64, Vec<f64>) {
        let mut best = f64::NEG_INFINITY;
        let mut peaks = Vec::new();
        for &a in advances {
            for &w in dwells {
                for &blend in blends {
                    let params = |h: f64| OscarParams {
                        jumps: 1,
                        stroke: h,
                        advance_fraction: a,
                        dwell_fraction: w,
                        blend,
                    };
                    let stroke_at = |h: f64| {
                        oscar(0.010, &params(h))
                            .map(|l| l.stroke())
                            .unwrap_or(f64::NAN)
                    };
                    let (mut lo, mut hi) = (0.010, 0.0105);
                    if !(stroke_at(hi) >= 0.010) {
                        continue;
                    }
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if stroke_at(mid) < 0.010 {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    let corners = params(hi).corners();
                    for &f0 in preloads {
                        let (law, checks) = verify(p, &corners, &vec![blend; corners.len()], f0);
                        let Some(law) = law else { continue };
                        let loads = SliderLoads {
                            preload: f0,
                            ..p.capsule.loads
                        };
                        if let Ok(m) = DriveModel::new(&law, 12, loads, 0.0, 0.009) {
                            peaks.push(m.motor_torque(p.capsule.omega, 3600).max);
                        }
                        if checks.iter().all(|c| c.ok) {
                            best = best.max(law.duty().asymmetry());
                        }
                    }
                }
            }
        }
        (best, peaks)
    }

    #[test]
    fn optimize_beats_brute_force_when_torque_binds() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        l.min_separation_margin = Some(0.1);
        let preloads = [0.5, 2.0, 5.0];
        let advances: Vec<f64> = (0..24).map(|i| 0.03 + 0.004 * i as f64).collect();
        let (dwells, blends) = ([0.004, 0.006, 0.01], [0.0002, 0.0004]);
        // a torque limit that half of the grid's designs break
        let (_, mut peaks) = brute_force(
            &problem(l.clone(), vec![1]),
            &advances,
            &dwells,
            &blends,
            &preloads,
        );
        peaks.sort_by(f64::total_cmp);
        l.max_motor_torque = Some(peaks[peaks.len() / 2]);
        let p = problem(l, vec![1]);
        let (brute, _) = brute_force(&p, &advances, &dwells, &blends, &preloads);
        assert!(brute > 0.0, "the grid found nothing feasible");
        let j = &optimize(&p).unwrap().per_jumps[0];
        assert!(j.verified, "{:?}", j.checks);
        let t = j
            .checks
            .iter()
            .find(|c| c.limit == "max_motor_torque_mnm")
            .unwrap();
        assert!(t.ok);
        assert!(
            j.value.unwrap() >= brute - 1e-6,
            "optimiser {:?} < brute force {brute}",
            j.value
        );
    }

    #[test]
    fn fall_chain_search_beats_a_grid_of_its_outer_space() {
        // as examples/oscar-torque-limited.toml: the torque limit binds and the best fall is a
        // chain; the two Nelder–Mead starts must reach the best point of a 25 × 25 grid over
        // the same outer space (fall shape, preload), every point meeting every limit
        let mut l = limits();
        l.min_blend = 0.0003;
        l.min_separation_margin = Some(0.1);
        l.max_motor_torque = Some(0.300);
        for k in [1, 2] {
            let p = Problem {
                family: Family::FallChain { segments: 3 },
                ..problem(l.clone(), vec![k])
            };
            let j = &optimize(&p).unwrap().per_jumps[0];
            assert!(j.verified, "k = {k}: {:?}", j.checks);
            let grid = Search::new(&p, k);
            for a in 0..25 {
                for b in 0..25 {
                    grid.evaluate(&[a as f64 / 24.0, b as f64 / 24.0]);
                }
            }
            let best = grid.best.borrow().as_ref().map(|c| c.score);
            let brute = best.expect("the grid found a feasible point");
            let v = j.value.unwrap();
            assert!(v >= brute - 1e-6, "k = {k}: search {v} < grid {brute}");
        }
    }

    #[test]
    fn optimize_rounds_every_crest_to_the_tip() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        let mut p = problem(l, vec![1, 2]);
        p.capsule.tip_radius = 0.0005;
        for j in optimize(&p).unwrap().per_jumps {
            assert!(j.verified, "{:?}", j.checks);
            let law = j.law.unwrap();
            assert!(law.radii().min_convex.unwrap() >= 0.0005 - 1e-12);
            assert!(law.surface(0.0005).is_ok());
            assert!(
                j.checks
                    .iter()
                    .any(|c| c.limit == "follower.tip_radius_mm" && c.ok)
            );
        }
    }

    #[test]
    fn min_ripple_beats_a_grid_of_advance_and_dwell() {
        // min-ripple is not served by the LP's longest rise: the outer search also chooses the
        // dwell, and must reach the least ripple of a grid over the oscar family's advance and
        // dwell (sharp corners, so every grid law has exactly the stroke)
        let mut l = limits();
        l.min_dwell_fraction = 0.004;
        let mut p = problem(l, vec![1]);
        p.objective = Objective::MinRipple;
        let j = optimize(&p).unwrap().per_jumps[0].clone();
        assert!(j.verified, "{:?}", j.checks);
        let v = j.value.unwrap();
        let mut grid = f64::INFINITY;
        for ai in 0..60 {
            for wi in 0..40 {
                let (a, w) = (0.02 + 0.0025 * ai as f64, 0.004 + 0.0025 * wi as f64);
                let params = OscarParams {
                    jumps: 1,
                    stroke: 0.010,
                    advance_fraction: a,
                    dwell_fraction: w,
                    blend: 0.0,
                };
                let corners = params.corners();
                let (law, checks) = verify(&p, &corners, &vec![0.0; corners.len()], 0.5);
                if let Some(law) = law
                    && checks.iter().all(|c| c.ok)
                {
                    let cv = IdealThrust::new(&law, 12, 0.14, 0.0).ripple_cv().unwrap();
                    grid = grid.min(cv);
                }
            }
        }
        assert!(grid.is_finite(), "the grid found nothing feasible");
        assert!(v <= grid + 1e-9, "search cv {v} > grid {grid}");
    }

    #[test]
    fn optimize_other_objectives_are_consistent() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        let base = problem(l, vec![1]);
        let asym = optimize(&base).unwrap().per_jumps[0].clone();
        let law_a = asym.law.clone().unwrap();
        let cv_a = IdealThrust::new(&law_a, 12, 0.14, 0.0).ripple_cv().unwrap();
        // min-ripple: never more ripple than the asymmetry optimum, and its value is the cv
        let mut p = base.clone();
        p.objective = Objective::MinRipple;
        let j = optimize(&p).unwrap().per_jumps[0].clone();
        assert!(j.verified);
        let cv = IdealThrust::new(j.law.as_ref().unwrap(), 12, 0.14, 0.0)
            .ripple_cv()
            .unwrap();
        assert!(
            (j.value.unwrap() - cv).abs() < 1e-12 && cv <= cv_a + 1e-12,
            "{cv} vs {cv_a}"
        );
        // ideal thrust: the same law as the asymmetry optimum, in newtons
        p.objective = Objective::IdealThrust;
        let j = optimize(&p).unwrap().per_jumps[0].clone();
        assert!((j.value.unwrap() - 12.0 * 0.14 * asym.value.unwrap()).abs() < 1e-9);
        // viscoelastic thrust: its value is the kv-coulomb mean of the verified law, re-simulated
        p.objective = Objective::ViscoelasticThrust;
        let j = optimize(&p).unwrap().per_jumps[0].clone();
        assert!(j.verified);
        let mut s = StickSlipSettings::new(WallModel::KvCoulomb, 12, p.capsule.omega);
        s.steps_per_rev = 3600;
        let run = simulate_capsule(j.law.as_ref().unwrap(), &p.capsule.wall, &s).unwrap();
        assert!(run.summary.converged);
        assert!(
            (j.value.unwrap() - run.summary.mean_thrust_n).abs() < 1e-6,
            "{:?} vs {}",
            j.value,
            run.summary.mean_thrust_n
        );
        assert!(
            j.value.unwrap() < 12.0 * 0.14 * j.asymmetry.unwrap(),
            "the wall lowers the ideal thrust"
        );
    }

    #[test]
    fn optimize_reports_named_conflict_when_infeasible() {
        let mut l = limits();
        l.max_fall_angle = 30f64.to_radians();
        l.max_rise_angle = 10f64.to_radians();
        let p = problem(l, vec![3]);
        let r = optimize(&p).unwrap();
        let j = &r.per_jumps[0];
        assert_eq!(j.status, "infeasible");
        let msg = j.message.as_ref().unwrap();
        assert!(
            msg.contains("stroke 10 mm cannot be reached with max_fall_angle_deg = 30"),
            "{msg}"
        );
        assert!(msg.contains("max_rise_angle_deg"), "{msg}");
        assert!(r.best.is_none());
    }

    #[test]
    fn optimize_fall_angle_gain_matches_finite_difference() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        let p = problem(l.clone(), vec![1]);
        let r = optimize(&p).unwrap();
        let j = &r.per_jumps[0];
        let g = j
            .binding
            .iter()
            .find(|b| b.limit == "max_fall_angle_deg")
            .expect("the fall angle binds")
            .gain_per_unit;
        let mut l2 = l.clone();
        l2.max_fall_angle += 0.01f64.to_radians();
        let v2 = optimize(&problem(l2, vec![1])).unwrap().per_jumps[0]
            .value
            .unwrap();
        let fd = (v2 - j.value.unwrap()) / 0.01;
        // the duals hold the fillet coefficients at the converged angles: agreement to 5 %
        assert!(
            (g - fd).abs() < 0.05 * fd.abs() + 1e-6,
            "dual {g} vs fd {fd}"
        );
        let gb = j
            .binding
            .iter()
            .find(|b| b.limit == "min_blend_mm")
            .expect("min blend binds")
            .gain_per_unit;
        let mut l3 = l.clone();
        l3.min_blend += 0.00001;
        let v3 = optimize(&problem(l3, vec![1])).unwrap().per_jumps[0]
            .value
            .unwrap();
        let fdb = (v3 - j.value.unwrap()) / 0.01;
        assert!(
            gb < 0.0 && (gb - fdb).abs() < 0.05 * fdb.abs() + 1e-6,
            "dual {gb} vs fd {fdb}"
        );
    }

    #[test]
    fn optimize_torque_limit_is_met_and_verified() {
        let mut l = limits();
        l.min_blend = 0.0002;
        l.min_dwell_fraction = 0.004;
        l.min_separation_margin = Some(0.1);
        let free = optimize(&problem(l.clone(), vec![1])).unwrap().per_jumps[0].clone();
        // ask for 80 % of the unconstrained design's peak torque
        let model_peak = {
            let law = free.law.as_ref().unwrap();
            let loads = SliderLoads {
                preload: free.preload,
                ..capsule(5000.0, 0.0015).loads
            };
            DriveModel::new(law, 12, loads, 0.0, 0.009)
                .unwrap()
                .motor_torque(10.0 * TAU / 60.0, 3600)
                .max
        };
        l.max_motor_torque = Some(0.8 * model_peak);
        for family in [Family::Oscar, Family::FallChain { segments: 3 }] {
            let mut p = problem(l.clone(), vec![1]);
            p.family = family;
            let r = optimize(&p).unwrap();
            let j = &r.per_jumps[0];
            if j.status == "optimal" {
                assert!(j.verified);
                let t = j
                    .checks
                    .iter()
                    .find(|c| c.limit == "max_motor_torque_mnm")
                    .unwrap();
                assert!(t.ok && t.value <= t.bound + 1e-6);
                assert!(
                    j.value.unwrap() <= free.value.unwrap() + 1e-9,
                    "a limit cannot help"
                );
            } else {
                assert!(
                    j.message.as_ref().unwrap().contains("max_motor_torque_mnm"),
                    "{:?}",
                    j.message
                );
            }
        }
    }
}
