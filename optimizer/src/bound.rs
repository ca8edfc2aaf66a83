//! A proven upper bound on the duty asymmetry `Δd` that any law of the optimiser's family can
//! reach under the geometric limits, by branch and bound over the slope angles (lines) or in
//! closed form (smooth laws).
//!
//! # What is bounded
//! For one jump count `k`: every law of the family of [`crate::lp`] — per jump a dwell `Lw`, a
//! straight rise `(Lr, H)`, a fall of `m` straight pieces `(L_j, H_j)` with the chain's equal
//! shares `H_j = s_j H`, and a circular fillet at every corner — whose slope angles
//! `α_r = atan(H/Lr)`, `α_j = atan(H_j/L_j)` are **unknowns**, under the geometric limits
//! themselves (not the search's slack-shrunk copies): the period `P`, the stroke (exact or a
//! range), the steepest fall and rise slopes (`r_in tan β / r_p`), `min_blend` on every
//! fillet, the follower tip radius on the crest (and on every convex chain corner),
//! `min_dwell_fraction`, and every fillet fitting on its lines (the true line length
//! `sqrt(L² + H²)`, not the LP's linearisation). It **relaxes** (drops) what the outer search
//! adds: the fall's shape (any fall slopes up to the limit), the preload, the separation
//! margin, the motor and brake torques, the ripple and the rocking moment
//! ([`AsymmetryBound::relaxed`] lists those the problem sets).
//!
//! # The relaxation of one box of angles (lines)
//! Variables (mm, all `≥ 0` in every design): `Lw, Lr, H, L_j, H_j` and the fillets' tangent
//! lengths `t = ρ tan(turn/2)` — `t_A` (dwell → rise), `t_B` (crest), `t_Cj` (between fall
//! pieces `j`, `j+1`), `t_D` (fall → dwell) — instead of the radii: a fillet's two tangent
//! lengths are equal, so the fits carry no angle but the line length. With `a = α_r`,
//! `b = α_1`, `T = (a + b)/2` the crest's rows are
//! - stroke `H − g_B t_B` with `g_B = c_B / τ_B = 2 sin(a/2) sin(b/2) / sin T` (lp.rs's `c_B`
//!   over `τ_B = tan T`), increasing in `a` and in `b` (`∂g/∂a = (1 − cos b)/(2 sin²T)`);
//! - objective `P Δd = Lr + t_A + 2 k_B t_B − Σ L_j − t_D` with
//!   `k_B = κ_B / τ_B = sin((a − b)/2) / sin T`, increasing in `a`, decreasing in `b`
//!   (`∂k/∂a = sin b/(2 sin²T)`, `∂k/∂b = −sin a/(2 sin²T)`), so `|k_B| ≤ 1`.
//!
//! For a box `α_i ∈ [lo_i, hi_i]` every design with its angles in the box meets:
//! - `period` `Lw + Lr + Σ L_j = P`, `chain` `Σ H_j = H`, `H_j = s_j H` (angle free: kept);
//! - `stroke_max` `H − g_B,hi t_B ≤ S_max` and `stroke_min` `−H + g_B,lo t_B ≤ −S_min` (the
//!   exact stroke is both): as `t_B ≥ 0`, `−g_B t_B ≤ −g_B,lo t_B` and `≥ −g_B,hi t_B`;
//! - `max_fall_angle_deg` `H_j ≤ m_f L_j`, `max_rise_angle_deg` `H ≤ m_r Lr`;
//! - the box itself: `tan(lo_i) L ≤ H ≤ tan(hi_i) L` on the piece of angle `i` (the rows the
//!   root box's ends would give are implied by `H ≥ 0` and the slope limit, so left out);
//! - radii `ρ ≥ ρ_min` become `t ≥ τ_lo ρ_min` with `τ_lo = tan(turn_lo/2)` the least
//!   `tan(turn/2)` over the box (`turn` is `a`, `a + b`, `|α_{j+1} − α_j|`, `α_m`); the crest
//!   takes the larger of `min_blend` and the tip radius, a chain corner the tip radius only
//!   where the box makes it convex for sure;
//! - fits `t_start + t_end ≤ sqrt(L² + H²)` relaxed by `sqrt(L² + H²) ≤ (L cos μ + H sin μ) /
//!   cos ω` with `μ`, `ω` the box's mid angle and half width: `(L, H) = ‖·‖ (cos α, sin α)`
//!   and `cos(α − μ) ≥ cos ω` for `|α − μ| ≤ ω` (exact at a point box, error `O(ω²)`);
//!   dwell `t_A + t_D ≤ Lw` and `min_dwell_fraction` `t_A + t_D ≤ Lw − W` are angle free;
//! - objective: `2 k_B t_B ≤ 2 k_B,hi t_B`.
//!
//! So the LP's optimum is at least `P Δd` of every design in the box, and the largest over a
//! cover of the angle space bounds the family. The chain corners of a fall of `m ≥ 3` pieces
//! meet only their own radius rows and the fits of their two pieces, and the interior
//! pieces' angles nothing else: they are not branched on (their boxes stay the root's
//! `[0, atan m_f]`, where `τ_lo = 0` and the fits are weak but valid), so the walk branches on
//! the rise, the first and the last fall piece only — a relaxation of a relaxation is a
//! bound. The lines' LP of [`crate::lp`] also keeps `10⁻⁶ mm` of every line free and every
//! length above `10⁻⁶ mm`; the bound does not (a superset again).
//!
//! # From an LP solve to a proof
//! The dense simplex returns duals `z` with `q + Aᵀz = 0`, `z ≥ 0` on the `≤` rows. Clip
//! those to `z ≥ 0`, recompute `r = q + Aᵀz`; for every feasible `x` with `0 ≤ x ≤ U`
//! (weak duality) `−qᵀx ≤ zᵀb + Σ_j max(0, −r_j) U_j`, whatever the round-off in `z`. Every
//! design has `x ≤ U = P (1 + m_r + m_f)` in every variable (lengths `≤ P`, `H ≤ m_r P`, a
//! tangent length at most its line, `≤ L + H`). The coefficients are evaluated in floating
//! point to a few ulps (relative `≤ 10⁻¹⁵`: the angle functions are monotone products and
//! quotients of `sin`, `cos`, `tan` of box ends, with no cancellation), and each sum rounds
//! to `n u ≈ 10⁻¹⁴` relative; the bound adds [`CERT_REL`]` = 10⁻¹³` of the sums of absolute
//! values of every term, which covers both. An infeasible box is proven by a Farkas
//! certificate checked the same way: `y` (`≥ 0` on `≤` rows) with
//! `min over 0 ≤ x ≤ U of (Aᵀy)ᵀx > bᵀy` (plus the same allowance) — taken from a phase-1 LP
//! (`min σ`, every `≤` row relaxed by `σ`) whose duals are one, or from Clarabel's
//! certificate. A box whose answer cannot be certified keeps the trivial `Δd ≤ 1` and is
//! split first.
//!
//! # The walk
//! Best first: the box of the largest bound is split at the middle of its widest angle. The
//! lower end is the best design found: the sequential LP of [`crate::lp`] from the search's
//! start, and in every box the LP at the point angles of its relaxed solution (a point box
//! fixes `H = tan α L` on every piece, so its optimum is a design of the family, exact up to
//! round-off). Boxes whose bound is at most the best design are closed. The walk stops when
//! the bound is within [`BOUND_GAP`] of the best design, or after [`MAX_BOXES`] boxes
//! (deterministic: no clock), returning the largest bound left.
//!
//! # Smooth laws
//! With smooth rise and fall ([`crate::smooth_jump`]) there are no angles: `Δd ≤ (P − W −
//! 2 L_f)/P` at `H = S_min` with `L_f` the least fall length the fall slope (`c_f H ≤ m_f
//! L_f`, most permissive shape) and the radius need allow. The radius need is bisected on the
//! side that is not above the true least length: a length is ruled out only where even the
//! enclosure's upper end of the smallest radius is below the need. Like the solver, this
//! takes the smallest radius to grow with the length at a fixed height (and `L_f` to grow
//! with `H`), which holds for the laws and slopes a cam uses but is not proven here; the note
//! says so. Mixed laws (a line and a smooth piece) get no bound yet.

use std::f64::consts::TAU;

use camdesign::smooth::RADIUS_REL_TOLERANCE;
use camdesign::{MotionLaw, Smooth};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};

use crate::lp::{Angles, JumpLp, LpOutcome, RowKind, csc_from_dense, solve_sequential};
use crate::problem::{Family, JumpLaws, Problem};
use crate::simplex::{self, SimplexOutcome};

/// The walk stops when the bound is within this of the best design found (`Δd`).
pub const BOUND_GAP: f64 = 1e-7;
/// Box budget of one walk.
pub const MAX_BOXES: usize = 2000;
/// Relative allowance for the floating-point evaluation of a certificate (see the module doc).
pub const CERT_REL: f64 = 1e-13;
/// The root box's upper angles are `atan(m)` widened by this (relative), so a design at the
/// slope limit is inside whatever the last bit of `atan`.
const ROOT_WIDEN: f64 = 1e-12;

/// A proven upper bound on `Δd` over every design of the family for one jump count.
#[derive(Debug, Clone, PartialEq)]
pub struct AsymmetryBound {
    /// The upper bound on `Δd` (`None` when the family is infeasible or no bound is known).
    pub value: Option<f64>,
    /// The best `Δd` of a design of the family found on the way (a lower end of the optimum).
    pub design: Option<f64>,
    /// Proof that no design of the family meets the geometric limits: the kinds of the rows
    /// the certificates combine (every box infeasible).
    pub infeasible: Option<Vec<RowKind>>,
    /// Spec keys of the limits the problem sets that the bound ignores.
    pub relaxed: Vec<&'static str>,
    /// Boxes of angles solved (0 for smooth laws).
    pub boxes: usize,
    /// True when the bound is within [`BOUND_GAP`] of [`Self::design`] (or exact).
    pub converged: bool,
    /// How the bound was found, in words.
    pub note: String,
}

impl AsymmetryBound {
    /// `value − design` where both are known.
    pub fn gap(&self) -> Option<f64> {
        Some(self.value? - self.design?)
    }
}

/// The bound on `Δd` of `problem`'s family for `jumps` jumps per revolution under its
/// geometric limits ([`geometric_lp`]), with the relaxed limits it sets listed.
pub fn asymmetry_bound(problem: &Problem, jumps: u32) -> AsymmetryBound {
    let lp = geometric_lp(problem, jumps);
    let mut bound = if problem.family != Family::Oscar && !problem.laws.is_lines() {
        no_bound("smooth laws belong to the oscar family: no bound for this combination")
    } else {
        jump_bound(&lp, &problem.laws)
    };
    bound.relaxed = relaxed_keys(problem);
    bound
}

/// The jump LP of the geometric limits themselves (mm, no slack): the straight fall shape
/// (`fall_ratio` 1), the family's equal shares, no separation bounds.
pub fn geometric_lp(problem: &Problem, jumps: u32) -> JumpLp {
    let c = &problem.capsule;
    let l = &problem.limits;
    let mm = |v: f64| v * 1e3;
    let period = mm(TAU * c.pitch_radius / jumps.max(1) as f64);
    let m = match problem.family {
        Family::Oscar => 1,
        Family::FallChain { segments } => segments.max(1),
    };
    let slope = |angle: f64| c.inner_radius * angle.tan() / c.pitch_radius;
    JumpLp {
        period,
        stroke: (mm(l.stroke_min), mm(l.stroke_max)),
        fall_slope_max: slope(l.max_fall_angle),
        rise_slope_max: slope(l.max_rise_angle),
        fall_ratio: vec![1.0; m],
        fall_share: vec![1.0 / m as f64; m],
        min_blend: mm(l.min_blend),
        min_crest: mm(c.tip_radius),
        min_dwell: l.min_dwell_fraction * period,
        separation_bounds: vec![None; m],
    }
}

/// The bound on `Δd` over the family of the geometric rows of `lp` (its `period`, `stroke`,
/// slope limits, `fall_share`, `min_blend`, `min_crest`, `min_dwell`; its `fall_ratio` and
/// `separation_bounds` are relaxed) with the motion laws `laws`: branch and bound over the
/// angles for lines, closed form for smooth laws, none for mixed laws.
pub fn jump_bound(lp: &JumpLp, laws: &JumpLaws) -> AsymmetryBound {
    if laws.is_lines() {
        lines_bound(lp)
    } else if laws.is_smooth() && lp.pieces() == 1 {
        smooth_bound(lp, laws)
    } else {
        no_bound("no bound for mixed laws yet (a line meeting a smooth piece)")
    }
}

fn no_bound(note: &str) -> AsymmetryBound {
    AsymmetryBound {
        value: None,
        design: None,
        infeasible: None,
        relaxed: Vec::new(),
        boxes: 0,
        converged: false,
        note: note.into(),
    }
}

/// The spec keys of the limits the problem sets that the bound ignores; the preload range
/// only where a limit that depends on it (separation, torques) is set.
fn relaxed_keys(problem: &Problem) -> Vec<&'static str> {
    let l = &problem.limits;
    let mut keys = Vec::new();
    let sep = l.min_separation_margin.is_some();
    let drive = l.max_motor_torque.is_some();
    let brake = l.max_brake_torque.is_some();
    if sep {
        keys.push("min_separation_margin_n");
    }
    if drive {
        keys.push("max_motor_torque_mnm");
    }
    if brake {
        keys.push("max_brake_torque_mnm");
    }
    if l.max_ripple_cv.is_some() {
        keys.push("max_ripple_cv");
    }
    if l.max_rocking_moment.is_some() {
        keys.push("max_rocking_moment_mnm");
    }
    if sep || drive || brake {
        keys.push("preload_min_n");
        keys.push("preload_max_n");
    }
    keys
}

/// The geometric data of a lines walk (mm).
struct Geometry {
    m: usize,
    period: f64,
    stroke: (f64, f64),
    exact: bool,
    m_f: f64,
    m_r: f64,
    share: Vec<f64>,
    blend: f64,
    crest: f64,
    dwell: f64,
    /// Lower end of each angle (rise, then the fall pieces) in the root box.
    root_lo: Vec<f64>,
    /// Upper end of each angle in the root box.
    root_hi: Vec<f64>,
    /// Upper bound of every length, height and tangent length in every design.
    upper: f64,
    /// Upper bound of every fillet radius in every design (the one-piece form's variables).
    upper_radius: f64,
}

impl Geometry {
    fn of(lp: &JumpLp) -> Geometry {
        let m = lp.pieces();
        let (m_f, m_r) = (lp.fall_slope_max, lp.rise_slope_max);
        let widen = |s: f64| (s.atan() * (1.0 + ROOT_WIDEN)).min(std::f64::consts::FRAC_PI_2);
        let mut root_hi = vec![widen(m_r)];
        root_hi.extend(std::iter::repeat_n(widen(m_f), m));
        // every piece's sharp height is at least its share of the stroke (the crest's drop
        // only adds) over a length at most the period
        let least = |share: f64| (share * lp.stroke.0 / lp.period).atan() * (1.0 - ROOT_WIDEN);
        let mut root_lo = vec![least(1.0)];
        root_lo.extend(lp.fall_share.iter().map(|&s| least(s)));
        let upper = lp.period * (1.0 + m_r + m_f) * (1.0 + 1e-12);
        let lowest = root_lo.iter().copied().fold(f64::INFINITY, f64::min);
        // a fillet's rise `ρ (1 − cos α)` is at most the stroke
        let upper_radius = (lp.stroke.1 / (1.0 - lowest.cos()) * (1.0 + 1e-9)).max(upper);
        Geometry {
            m,
            period: lp.period,
            stroke: lp.stroke,
            exact: (lp.stroke.1 - lp.stroke.0).abs() <= 1e-12 * lp.stroke.0.max(1.0),
            m_f,
            m_r,
            share: lp.fall_share.clone(),
            blend: lp.min_blend,
            crest: lp.min_crest.max(lp.min_blend),
            dwell: lp.min_dwell,
            root_lo,
            root_hi,
            upper,
            upper_radius,
        }
    }
}

/// Variable indices of the relaxation.
#[derive(Clone, Copy)]
struct Vars {
    m: usize,
}

impl Vars {
    const LW: usize = 0;
    const LR: usize = 1;
    const H: usize = 2;
    fn l(self, j: usize) -> usize {
        3 + j
    }
    fn hj(self, j: usize) -> usize {
        3 + self.m + j
    }
    fn ta(self) -> usize {
        3 + 2 * self.m
    }
    fn tb(self) -> usize {
        4 + 2 * self.m
    }
    /// Tangent length at the chain corner between fall pieces `j` and `j + 1`.
    fn tc(self, j: usize) -> usize {
        5 + 2 * self.m + j
    }
    fn td(self) -> usize {
        4 + 3 * self.m
    }
    fn count(self) -> usize {
        5 + 3 * self.m
    }
    /// (length, height) variables of the piece of angle `i` (0 the rise, `1 + j` fall `j`).
    fn piece(self, i: usize) -> (usize, usize) {
        if i == 0 {
            (Vars::LR, Vars::H)
        } else {
            (self.l(i - 1), self.hj(i - 1))
        }
    }
}

/// A posed relaxation: `min qᵀx`, rows `0..n_eq` equalities, the rest `≤`; `kinds[i]` names
/// row `i` (`None` for the box's own rows).
struct Relaxation {
    n: usize,
    q: Vec<f64>,
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    n_eq: usize,
    kinds: Vec<Option<RowKind>>,
    /// Upper bound of each variable in every design.
    upper: Vec<f64>,
    /// The constant of the objective: `P Δd = offset − qᵀx`.
    offset: f64,
}

/// `κ_B = sin((a − b)/2) / cos((a + b)/2)`: the crest apex's shift past the sharp corner per
/// unit radius (lp.rs's `κ_B`), increasing in `a`, decreasing in `b`.
fn crest_kappa(a: f64, b: f64) -> f64 {
    (0.5 * (a - b)).sin() / (0.5 * (a + b)).cos()
}

/// `c_B = 2 sin(a/2) sin(b/2) / cos((a + b)/2)`: the crest's drop below the sharp corner per
/// unit radius (lp.rs's `c_B`), increasing in both.
fn crest_c(a: f64, b: f64) -> f64 {
    2.0 * (0.5 * a).sin() * (0.5 * b).sin() / (0.5 * (a + b)).cos()
}

/// The relaxation of the box `lo ≤ α ≤ hi` (angles: rise, then the fall pieces) for a fall
/// chain (`m ≥ 2`, module doc "fall chains"); `point` poses both box rows on every piece (a
/// point box: the LP of a design at those angles). The variables are those of [`Vars`] with
/// `l(0)`, `hj(0)` the apex-to-`C_1` horizontal `u_1` and drop `v_1`, `tb()` the crest's
/// radius `ρ_B`, and the stroke `S` last.
fn pose(g: &Geometry, lo: &[f64], hi: &[f64], point: bool) -> Relaxation {
    let m = g.m;
    let v = Vars { m };
    let (u1, v1, rho_b, s_var, drop) = (v.l(0), v.hj(0), v.tb(), v.count(), v.count() + 1);
    let n = v.count() + 2;
    let mut eq: Vec<(Vec<(usize, f64)>, f64, Option<RowKind>)> = Vec::new();
    let mut le: Vec<(Vec<(usize, f64)>, f64, Option<RowKind>)> = Vec::new();
    let (a_lo, a_hi, b_lo, b_hi) = (lo[0], hi[0], lo[1], hi[1]);
    let (k_lo, k_hi) = (crest_kappa(a_lo, b_hi), crest_kappa(a_hi, b_lo));
    let (c_lo, c_hi) = (crest_c(a_lo, b_lo), crest_c(a_hi, b_hi));
    // period: Lw + Lr + u_1 + κ_B ρ_B + Σ_{j≥1} L_j = P, both ways
    for (k, sign) in [(k_lo, 1.0), (k_hi, -1.0)] {
        let mut row = vec![
            (Vars::LW, sign),
            (Vars::LR, sign),
            (u1, sign),
            (rho_b, sign * k),
        ];
        row.extend((1..m).map(|j| (v.l(j), sign)));
        le.push((row, sign * g.period, Some(RowKind::Period)));
    }
    // the crest's drop w = c_B ρ_B (both ways), the sharp height H = S + w, S in its range
    let (min_kind, max_kind) = if g.exact {
        (RowKind::Stroke, RowKind::Stroke)
    } else {
        (RowKind::StrokeMin, RowKind::StrokeMax)
    };
    le.push((vec![(drop, 1.0), (rho_b, -c_hi)], 0.0, None));
    le.push((vec![(drop, -1.0), (rho_b, c_lo)], 0.0, None));
    eq.push((
        vec![(Vars::H, 1.0), (s_var, -1.0), (drop, -1.0)],
        0.0,
        Some(min_kind),
    ));
    le.push((vec![(s_var, -1.0)], -g.stroke.0, Some(min_kind)));
    le.push((vec![(s_var, 1.0)], g.stroke.1, Some(max_kind)));
    // chain shares of the sharp heights: H_1 = v_1 + w = s_1 H, H_j = s_j H — in the apex's
    // terms no angle is left in them
    eq.push((
        vec![(v1, 1.0), (s_var, -g.share[0]), (drop, 1.0 - g.share[0])],
        0.0,
        Some(RowKind::Chain),
    ));
    let last_share = 1.0 - g.share[..m - 1].iter().sum::<f64>();
    for j in 1..m {
        let share = if j + 1 == m { last_share } else { g.share[j] };
        eq.push((
            vec![(v.hj(j), 1.0), (s_var, -share), (drop, -share)],
            0.0,
            Some(RowKind::Chain),
        ));
    }
    // slope limits (the first piece's through its box, below)
    for j in 1..m {
        le.push((
            vec![(v.hj(j), 1.0), (v.l(j), -g.m_f)],
            0.0,
            Some(RowKind::FallAngle),
        ));
    }
    le.push((
        vec![(Vars::H, 1.0), (Vars::LR, -g.m_r)],
        0.0,
        Some(RowKind::RiseAngle),
    ));
    // the box: the first piece from the apex, v_1 = u_1 tan b − ρ_B (sec b − 1), both ways
    le.push((
        vec![
            (v1, 1.0),
            (u1, -b_hi.tan()),
            (rho_b, 1.0 / b_lo.cos() - 1.0),
        ],
        0.0,
        Some(RowKind::FallAngle),
    ));
    le.push((
        vec![
            (v1, -1.0),
            (u1, b_lo.tan()),
            (rho_b, 1.0 - 1.0 / b_hi.cos()),
        ],
        0.0,
        None,
    ));
    for i in (0..=m).filter(|&i| i != 1) {
        let (len, ht) = v.piece(i);
        if point || lo[i] > g.root_lo[i] {
            le.push((vec![(len, lo[i].tan()), (ht, -1.0)], 0.0, None));
        }
        if point || hi[i] < g.root_hi[i] {
            le.push((vec![(ht, 1.0), (len, -hi[i].tan())], 0.0, None));
        }
    }
    // radii: the crest's itself, the others as tangent lengths t ≥ τ_lo ρ_min
    let tan_half = |turn: f64| (0.5 * turn).tan();
    let crest_kind = if g.crest > g.blend {
        RowKind::TipRadius
    } else {
        RowKind::MinBlend
    };
    le.push((
        vec![(v.ta(), -1.0)],
        -tan_half(a_lo) * g.blend,
        Some(RowKind::MinBlend),
    ));
    le.push((vec![(rho_b, -1.0)], -g.crest, Some(crest_kind)));
    for j in 0..m - 1 {
        let d_min = lo[2 + j] - hi[1 + j];
        let d_max = hi[2 + j] - lo[1 + j];
        let turn_lo = if d_min > 0.0 {
            d_min
        } else if d_max < 0.0 {
            -d_max
        } else {
            0.0
        };
        let (need, kind) = if d_min > 0.0 && g.crest > g.blend {
            (g.crest, RowKind::TipRadius)
        } else {
            (g.blend, RowKind::MinBlend)
        };
        le.push((vec![(v.tc(j), -1.0)], -tan_half(turn_lo) * need, Some(kind)));
    }
    le.push((
        vec![(v.td(), -1.0)],
        -tan_half(lo[m]) * g.blend,
        Some(RowKind::MinBlend),
    ));
    // fits: tangent lengths on each line at most its length, relaxed by the box's secant
    let secant = |i: usize, row: &mut Vec<(usize, f64)>| {
        let (len, ht) = v.piece(i);
        let (mu, om) = (0.5 * (lo[i] + hi[i]), 0.5 * (hi[i] - lo[i]));
        let c = om.cos();
        row.push((len, -mu.cos() / c));
        row.push((ht, -mu.sin() / c));
    };
    let mut row = vec![(v.ta(), 1.0), (rho_b, tan_half(a_lo + b_lo))];
    secant(0, &mut row);
    le.push((row, 0.0, Some(RowKind::Fit)));
    // the first piece's straight part from the crest's arc to C_1's: u_1 − ρ_B sin b − t_C1 cos b
    le.push((
        vec![(rho_b, b_lo.sin()), (v.tc(0), b_hi.cos()), (u1, -1.0)],
        0.0,
        Some(RowKind::Fit),
    ));
    for j in 1..m {
        let end = if j + 1 == m { v.td() } else { v.tc(j) };
        let mut row = vec![(v.tc(j - 1), 1.0), (end, 1.0)];
        secant(1 + j, &mut row);
        le.push((row, 0.0, Some(RowKind::Fit)));
    }
    le.push((
        vec![(v.ta(), 1.0), (v.td(), 1.0), (Vars::LW, -1.0)],
        0.0,
        Some(RowKind::Fit),
    ));
    le.push((
        vec![(v.ta(), 1.0), (v.td(), 1.0), (Vars::LW, -1.0)],
        -g.dwell,
        Some(RowKind::MinDwell),
    ));
    for i in 0..n {
        le.push((vec![(i, -1.0)], 0.0, Some(RowKind::Positive)));
    }
    // objective: P Δd = P − ℓ_w − 2 advance, ℓ_w = Lw − t_A − t_D, advance = u_1 + Σ_{j≥1} L_j
    // + t_D — no angle in it
    let mut q = vec![0.0; n];
    q[Vars::LW] = 1.0;
    q[v.ta()] = -1.0;
    q[v.td()] = 1.0;
    q[u1] = 2.0;
    for j in 1..m {
        q[v.l(j)] = 2.0;
    }
    let n_eq = eq.len();
    let mut rows = Vec::with_capacity(eq.len() + le.len());
    let mut b = Vec::with_capacity(rows.capacity());
    let mut kinds = Vec::with_capacity(rows.capacity());
    for (coefs, rhs, kind) in eq.into_iter().chain(le) {
        let mut dense = vec![0.0; n];
        for (i, c) in coefs {
            dense[i] += c;
        }
        rows.push(dense);
        b.push(rhs);
        kinds.push(kind);
    }
    let mut upper = vec![g.upper; n];
    upper[rho_b] = g.upper_radius;
    upper[s_var] = g.stroke.1 * (1.0 + 1e-12);
    Relaxation {
        n,
        q,
        rows,
        b,
        n_eq,
        kinds,
        upper,
        offset: g.period,
    }
}

/// Variables of the one-piece (oscar) form: the straight parts `ℓ_w` (dwell left by the
/// fillets), `ℓ_r`, `ℓ_f` (horizontal), the radii `ρ_A`, `ρ_B`, `ρ_D` and the stroke `S`.
struct OneVars;

impl OneVars {
    const LW: usize = 0;
    const LR: usize = 1;
    const LF: usize = 2;
    const RA: usize = 3;
    const RB: usize = 4;
    const RD: usize = 5;
    const S: usize = 6;
    const COUNT: usize = 7;
}

/// The relaxation of a box for a fall of one piece, in the curve's own terms: each side of
/// the crest depends on its own angle only (module doc, "one fall piece").
fn pose_one(g: &Geometry, lo: &[f64], hi: &[f64]) -> Relaxation {
    use OneVars as V;
    let n = V::COUNT;
    let (a_lo, a_hi, b_lo, b_hi) = (lo[0], hi[0], lo[1], hi[1]);
    let (sa, sb) = ((a_lo.sin(), a_hi.sin()), (b_lo.sin(), b_hi.sin()));
    let (ca, cb) = (
        (1.0 - a_lo.cos(), 1.0 - a_hi.cos()),
        (1.0 - b_lo.cos(), 1.0 - b_hi.cos()),
    );
    let (ta, tb) = ((a_lo.tan(), a_hi.tan()), (b_lo.tan(), b_hi.tan()));
    let mut rows: Vec<(Vec<(usize, f64)>, f64, Option<RowKind>)> = Vec::new();
    // period, both ways: ℓ_w + ℓ_r + ℓ_f + ρ_A sin a + ρ_B (sin a + sin b) + ρ_D sin b = P
    let period = |s_a: f64, s_b: f64, sign: f64| {
        vec![
            (V::LW, sign),
            (V::LR, sign),
            (V::LF, sign),
            (V::RA, sign * s_a),
            (V::RB, sign * (s_a + s_b)),
            (V::RD, sign * s_b),
        ]
    };
    rows.push((period(sa.0, sb.0, 1.0), g.period, Some(RowKind::Period)));
    rows.push((period(sa.1, sb.1, -1.0), -g.period, Some(RowKind::Period)));
    // the rise and the fall each climb the stroke: (ρ + ρ')(1 − cos α) + ℓ tan α = S
    for (len, r0, r1, c, t, kind) in [
        (V::LR, V::RA, V::RB, ca, ta, RowKind::RiseAngle),
        (V::LF, V::RB, V::RD, cb, tb, RowKind::FallAngle),
    ] {
        rows.push((
            vec![(r0, c.0), (r1, c.0), (len, t.0), (V::S, -1.0)],
            0.0,
            None,
        ));
        rows.push((
            vec![(r0, -c.1), (r1, -c.1), (len, -t.1), (V::S, 1.0)],
            0.0,
            Some(kind),
        ));
    }
    let (min_kind, max_kind) = if g.exact {
        (RowKind::Stroke, RowKind::Stroke)
    } else {
        (RowKind::StrokeMin, RowKind::StrokeMax)
    };
    rows.push((vec![(V::S, -1.0)], -g.stroke.0, Some(min_kind)));
    rows.push((vec![(V::S, 1.0)], g.stroke.1, Some(max_kind)));
    rows.push((vec![(V::LW, -1.0)], -g.dwell, Some(RowKind::MinDwell)));
    let crest_kind = if g.crest > g.blend {
        RowKind::TipRadius
    } else {
        RowKind::MinBlend
    };
    rows.push((vec![(V::RA, -1.0)], -g.blend, Some(RowKind::MinBlend)));
    rows.push((vec![(V::RB, -1.0)], -g.crest, Some(crest_kind)));
    rows.push((vec![(V::RD, -1.0)], -g.blend, Some(RowKind::MinBlend)));
    for (i, kind) in [
        (V::LW, RowKind::Fit),
        (V::LR, RowKind::Fit),
        (V::LF, RowKind::Fit),
        (V::RA, RowKind::Positive),
        (V::RB, RowKind::Positive),
        (V::RD, RowKind::Positive),
        (V::S, RowKind::Positive),
    ] {
        rows.push((vec![(i, -1.0)], 0.0, Some(kind)));
    }
    // P Δd = P − ℓ_w − 2 (ℓ_f + (ρ_B + ρ_D) sin b): the period spends what the fall does not
    let mut q = vec![0.0; n];
    q[V::LW] = 1.0;
    q[V::LF] = 2.0;
    q[V::RB] = 2.0 * sb.0;
    q[V::RD] = 2.0 * sb.0;
    let mut upper = vec![g.upper; n];
    for i in [V::RA, V::RB, V::RD] {
        upper[i] = g.upper_radius;
    }
    upper[V::S] = g.stroke.1 * (1.0 + 1e-12);
    let mut dense_rows = Vec::with_capacity(rows.len());
    let mut b = Vec::with_capacity(rows.len());
    let mut kinds = Vec::with_capacity(rows.len());
    for (coefs, rhs, kind) in rows {
        let mut dense = vec![0.0; n];
        for (i, c) in coefs {
            dense[i] += c;
        }
        dense_rows.push(dense);
        b.push(rhs);
        kinds.push(kind);
    }
    Relaxation {
        n,
        q,
        rows: dense_rows,
        b,
        n_eq: 0,
        kinds,
        upper,
        offset: g.period,
    }
}

/// The relaxation of a box in the form for its number of fall pieces.
fn relaxation(g: &Geometry, lo: &[f64], hi: &[f64], point: bool) -> Relaxation {
    if g.m == 1 {
        pose_one(g, lo, hi)
    } else {
        pose(g, lo, hi, point)
    }
}

/// What one box's relaxation proves.
enum BoxOutcome {
    /// `Δd ≤ bound` for every design in the box; `x` the relaxation's solution.
    Bounded { bound: f64, x: Vec<f64> },
    /// No design in the box: the row kinds of the certificate.
    Infeasible(Vec<RowKind>),
    /// Nothing certified.
    Unknown,
}

impl BoxOutcome {
    /// The bound on `Δd` it proves (`−∞` when infeasible, the trivial 1 when unknown).
    fn bound(&self) -> f64 {
        match self {
            BoxOutcome::Bounded { bound, .. } => *bound,
            BoxOutcome::Infeasible(_) => f64::NEG_INFINITY,
            BoxOutcome::Unknown => 1.0,
        }
    }
}

impl Relaxation {
    fn dense(&self) -> Vec<f64> {
        self.rows.iter().flatten().copied().collect()
    }

    /// The duals clipped to the cones (`≥ 0` on `≤` rows).
    fn clip(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .enumerate()
            .map(|(i, &z)| if i < self.n_eq { z } else { z.max(0.0) })
            .collect()
    }

    /// A proven upper bound on `max −qᵀx` from any duals `z` (weak duality, module doc).
    fn certified_max(&self, z: &[f64]) -> Option<f64> {
        let z = self.clip(z);
        let mut value = self.offset;
        let mut size = 0.0;
        for (zi, bi) in z.iter().zip(&self.b) {
            value += zi * bi;
            size += (zi * bi).abs();
        }
        for j in 0..self.n {
            let mut r = self.q[j];
            let mut s = self.q[j].abs();
            for (zi, row) in z.iter().zip(&self.rows) {
                r += zi * row[j];
                s += (zi * row[j]).abs();
            }
            value += (-r).max(0.0) * self.upper[j];
            size += s * self.upper[j];
        }
        let bound = value + CERT_REL * (size + self.offset.abs());
        bound.is_finite().then_some(bound)
    }

    /// The row kinds of a Farkas certificate `y` when it proves that no `0 ≤ x ≤ U` meets
    /// the rows (module doc).
    fn certified_infeasible(&self, y: &[f64]) -> Option<Vec<RowKind>> {
        let y = self.clip(y);
        let mut rhs = 0.0;
        let mut size = 0.0;
        for (yi, bi) in y.iter().zip(&self.b) {
            rhs += yi * bi;
            size += (yi * bi).abs();
        }
        let mut least = 0.0;
        for j in 0..self.n {
            let mut r = 0.0;
            for (yi, row) in y.iter().zip(&self.rows) {
                r += yi * row[j];
                size += (yi * row[j]).abs() * self.upper[j];
            }
            least += r.min(0.0) * self.upper[j];
        }
        if !(least > rhs + CERT_REL * size) {
            return None;
        }
        let ymax = y.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let mut kinds = Vec::new();
        for (k, yi) in self.kinds.iter().zip(&y) {
            if let Some(k) = k
                && yi.abs() > 1e-9 * ymax
                && !kinds.contains(k)
            {
                kinds.push(*k);
            }
        }
        Some(kinds)
    }

    /// A Farkas certificate from the phase-1 LP `min σ`, every `≤` row relaxed by `σ ≥ 0`.
    fn phase_one_certificate(&self) -> Option<Vec<RowKind>> {
        let n1 = self.n + 1;
        let mut a = Vec::with_capacity((self.rows.len() + 1) * n1);
        for (i, row) in self.rows.iter().enumerate() {
            a.extend_from_slice(row);
            a.push(if i < self.n_eq { 0.0 } else { -1.0 });
        }
        a.extend(std::iter::repeat_n(0.0, self.n));
        a.push(-1.0);
        let mut b = self.b.clone();
        b.push(0.0);
        let mut q = vec![0.0; n1];
        q[self.n] = 1.0;
        match simplex::solve(&q, &a, &b, self.n_eq) {
            SimplexOutcome::Optimal { z, value, .. } if value > 0.0 => {
                self.certified_infeasible(&z[..self.rows.len()])
            }
            _ => None,
        }
    }

    fn clarabel(&self) -> (SolverStatus, Vec<f64>, Vec<f64>) {
        let a = csc_from_dense(&self.rows, self.n);
        let p = CscMatrix::zeros((self.n, self.n));
        let cones: Vec<SupportedConeT<f64>> = vec![
            ZeroConeT(self.n_eq),
            NonnegativeConeT(self.b.len() - self.n_eq),
        ];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .build()
            .expect("valid settings");
        match DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, settings) {
            Ok(mut s) => {
                s.solve();
                let sol = &s.solution;
                (sol.status, sol.x.clone(), sol.z.clone())
            }
            Err(_) => (SolverStatus::Unsolved, Vec::new(), Vec::new()),
        }
    }

    /// Solves and certifies: the simplex first, Clarabel where the simplex's answer does not
    /// certify.
    fn outcome(&self, period: f64) -> BoxOutcome {
        let to_dd = |v: f64| v / period + 1e-15 * v.abs() / period;
        match simplex::solve(&self.q, &self.dense(), &self.b, self.n_eq) {
            SimplexOutcome::Optimal { x, z, .. } => {
                if let Some(v) = self.certified_max(&z) {
                    return BoxOutcome::Bounded { bound: to_dd(v), x };
                }
            }
            SimplexOutcome::Infeasible => {
                if let Some(k) = self.phase_one_certificate() {
                    return BoxOutcome::Infeasible(k);
                }
            }
            _ => {}
        }
        let (status, x, z) = self.clarabel();
        match status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                self.certified_max(&z)
                    .map_or(BoxOutcome::Unknown, |v| BoxOutcome::Bounded {
                        bound: to_dd(v),
                        x,
                    })
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => self
                .certified_infeasible(&z)
                .map_or(BoxOutcome::Unknown, BoxOutcome::Infeasible),
            _ => BoxOutcome::Unknown,
        }
    }
}

/// `Δd` of the best design at the point angles `angles` (rise, then every fall piece): the
/// point box's LP, whose solution is a design of the family (to round-off).
fn design_at(g: &Geometry, angles: &[f64]) -> Option<f64> {
    design_point(g, angles).map(|(v, _, _)| v)
}

/// The best design at the point angles (clamped into the limits): `Δd`, its variables and
/// the angles used.
fn design_point(g: &Geometry, angles: &[f64]) -> Option<(f64, Vec<f64>, Vec<f64>)> {
    let clamped: Vec<f64> = angles
        .iter()
        .enumerate()
        .map(|(i, &a)| {
            let top = if i == 0 { g.m_r.atan() } else { g.m_f.atan() };
            a.max(g.root_lo[i]).min(top)
        })
        .collect();
    if (0..clamped.len()).any(|i| clamped[i] < g.root_lo[i]) {
        return None;
    }
    let rel = relaxation(g, &clamped, &clamped, true);
    match simplex::solve(&rel.q, &rel.dense(), &rel.b, rel.n_eq) {
        SimplexOutcome::Optimal { value, x, .. } => {
            Some(((rel.offset - value) / g.period, x, clamped))
        }
        _ => None,
    }
}

/// The angles of a relaxed solution `x` (rise, then every fall piece) in the box `lo..hi`;
/// for one fall piece, whose form has no angle in its variables, the middle rise and the
/// steepest fall of the box.
fn angles_of(g: &Geometry, x: &[f64], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    if g.m == 1 {
        return vec![0.5 * (lo[0] + hi[0]), hi[1]];
    }
    let v = Vars { m: g.m };
    (0..=g.m)
        .map(|i| {
            let (len, ht) = v.piece(i);
            if i == 1 {
                hi[1]
            } else if x[len] > 0.0 {
                (x[ht] / x[len]).atan()
            } else {
                0.5 * g.root_hi[i]
            }
        })
        .collect()
}

/// The converged angles of the sequential LP of [`crate::lp`] from the search's cold start.
fn slp_angles(lp: &JumpLp) -> Option<Vec<f64>> {
    let m = lp.pieces();
    let mut lp = JumpLp {
        fall_ratio: vec![1.0; m],
        separation_bounds: vec![None; m],
        ..lp.clone()
    };
    let start = Angles {
        rise: (lp.stroke.0 / (0.8 * lp.period)).atan(),
        falls: vec![lp.fall_slope_max.atan(); m],
    };
    match solve_sequential(&mut lp, start, |_, _| vec![None; m]).0 {
        LpOutcome::Solved(s) => {
            let mut a = vec![(s.h / s.lr).atan()];
            a.extend(s.l.iter().zip(&s.hj).map(|(l, h)| (h / l).atan()));
            Some(a)
        }
        _ => None,
    }
}

struct OpenBox {
    lo: Vec<f64>,
    hi: Vec<f64>,
    bound: f64,
}

/// The state of one branch-and-bound walk.
struct Walk<'a> {
    g: &'a Geometry,
    open: Vec<OpenBox>,
    /// The largest bound of the boxes closed by the best design.
    closed: f64,
    best_design: f64,
    kinds: Vec<RowKind>,
    boxes: usize,
}

impl Walk<'_> {
    fn offer(&mut self, value: Option<f64>) {
        if let Some(v) = value
            && v > self.best_design
        {
            self.best_design = v;
            let best = self.best_design;
            let mut closed = self.closed;
            self.open.retain(|b| {
                let keep = b.bound > best;
                if !keep {
                    closed = closed.max(b.bound);
                }
                keep
            });
            self.closed = closed;
        }
    }

    fn solve(&mut self, lo: &[f64], hi: &[f64]) -> BoxOutcome {
        self.boxes += 1;
        relaxation(self.g, lo, hi, false).outcome(self.g.period)
    }

    fn visit(&mut self, lo: Vec<f64>, hi: Vec<f64>) {
        let outcome = self.solve(&lo, &hi);
        self.absorb(lo, hi, outcome);
    }

    fn absorb(&mut self, lo: Vec<f64>, hi: Vec<f64>, outcome: BoxOutcome) {
        match outcome {
            BoxOutcome::Bounded { bound, x } => {
                if bound > self.best_design + BOUND_GAP {
                    let a = angles_of(self.g, &x, &lo, &hi);
                    self.offer(design_at(self.g, &a));
                }
                if bound > self.best_design {
                    self.open.push(OpenBox { lo, hi, bound });
                } else {
                    self.closed = self.closed.max(bound);
                }
            }
            BoxOutcome::Infeasible(kinds) => {
                for k in kinds {
                    if !self.kinds.contains(&k) {
                        self.kinds.push(k);
                    }
                }
            }
            BoxOutcome::Unknown => self.open.push(OpenBox { lo, hi, bound: 1.0 }),
        }
    }

    fn top(&self) -> Option<usize> {
        (0..self.open.len()).max_by(|&i, &j| self.open[i].bound.total_cmp(&self.open[j].bound))
    }
}

fn lines_bound(lp: &JumpLp) -> AsymmetryBound {
    let valid = lp.period > 0.0
        && lp.stroke.0 > 0.0
        && lp.stroke.1 >= lp.stroke.0
        && lp.fall_slope_max > 0.0
        && lp.rise_slope_max > 0.0
        && lp.pieces() >= 1
        && lp.fall_share.len() == lp.pieces();
    if !valid {
        return no_bound("the jump needs a period, a stroke and slope limits > 0");
    }
    let g = Geometry::of(lp);
    let m = g.m;
    if let Some(i) = (0..=m).find(|&i| g.root_lo[i] >= g.root_hi[i]) {
        // a piece of sharp height ≥ s_i S_min over a length ≤ P is steeper than its limit
        let stroke = if g.exact {
            RowKind::Stroke
        } else {
            RowKind::StrokeMin
        };
        let slope = if i == 0 {
            RowKind::RiseAngle
        } else {
            RowKind::FallAngle
        };
        return AsymmetryBound {
            value: None,
            design: None,
            infeasible: Some(vec![RowKind::Period, stroke, slope]),
            relaxed: Vec::new(),
            boxes: 0,
            converged: true,
            note: "no design of the family: a piece's share of the stroke over the whole period is already steeper than its slope limit".into(),
        };
    }
    let dims: Vec<usize> = if m == 1 { vec![0, 1] } else { vec![0, 1, m] };
    let mut walk = Walk {
        g: &g,
        open: Vec::new(),
        closed: f64::NEG_INFINITY,
        best_design: f64::NEG_INFINITY,
        kinds: Vec::new(),
        boxes: 0,
    };
    if let Some(a) = slp_angles(lp) {
        walk.offer(design_at(&g, &a));
    }
    walk.visit(g.root_lo.clone(), g.root_hi.clone());
    let mut converged = false;
    while let Some(i) = walk.top() {
        let best = walk.open[i].bound.max(walk.closed);
        if best - walk.best_design <= BOUND_GAP {
            converged = true;
            break;
        }
        if walk.boxes >= MAX_BOXES {
            break;
        }
        let node = walk.open.swap_remove(i);
        // strong branching: split every angle, keep the split whose worse half bounds least
        // (the widest on a tie); an angle the bound does not depend on is not split in vain
        let mut best: Option<(f64, f64, [(Vec<f64>, Vec<f64>, BoxOutcome); 2])> = None;
        for &d in &dims {
            let mid = 0.5 * (node.lo[d] + node.hi[d]);
            if !(mid > node.lo[d] && mid < node.hi[d]) {
                continue;
            }
            let mut left_hi = node.hi.clone();
            left_hi[d] = mid;
            let mut right_lo = node.lo.clone();
            right_lo[d] = mid;
            let left = walk.solve(&node.lo, &left_hi);
            let right = walk.solve(&right_lo, &node.hi);
            let score = left.bound().max(right.bound());
            let width = node.hi[d] - node.lo[d];
            let better = best
                .as_ref()
                .is_none_or(|(s, w, _)| score < *s - 1e-15 || (score <= *s + 1e-15 && width > *w));
            if better {
                best = Some((
                    score,
                    width,
                    [
                        (node.lo.clone(), left_hi, left),
                        (right_lo, node.hi.clone(), right),
                    ],
                ));
            }
        }
        match best {
            Some((_, _, halves)) => {
                for (lo, hi, outcome) in halves {
                    walk.absorb(lo, hi, outcome);
                }
            }
            // as narrow as a double allows: its bound stands
            None => walk.closed = walk.closed.max(node.bound),
        }
    }
    let open_max = walk
        .open
        .iter()
        .map(|b| b.bound)
        .fold(f64::NEG_INFINITY, f64::max);
    let value = open_max.max(walk.closed);
    let design = walk.best_design.is_finite().then_some(walk.best_design);
    let boxes = walk.boxes;
    if value == f64::NEG_INFINITY {
        let mut kinds = walk.kinds;
        kinds.sort_by_key(|k| *k as u8);
        return AsymmetryBound {
            value: None,
            design: None,
            infeasible: Some(kinds),
            relaxed: Vec::new(),
            boxes,
            converged: true,
            note: format!(
                "no design of the family meets the geometric limits: every one of {boxes} boxes of slope angles is infeasible (checked Farkas certificates)"
            ),
        };
    }
    let gap = design.map(|d| value - d);
    let note = match (converged, gap) {
        (true, Some(gap)) => format!(
            "branch and bound over the slope angles, {boxes} boxes: within {gap:.1e} of a design of the family"
        ),
        (_, Some(gap)) => format!(
            "branch and bound over the slope angles stopped at its budget of {MAX_BOXES} boxes, {gap:.1e} above the best design found"
        ),
        (_, None) => format!(
            "branch and bound over the slope angles, {boxes} boxes; no design of the family found"
        ),
    };
    AsymmetryBound {
        value: Some(value),
        design,
        infeasible: None,
        relaxed: Vec::new(),
        boxes,
        converged,
        note,
    }
}

/// The least radius the smooth pieces need: `min_blend` and the tip radius, mm.
#[derive(Debug, Clone, Copy)]
struct Need {
    blend: f64,
    tip: f64,
}

impl Need {
    fn any(self) -> bool {
        self.blend > 0.0 || self.tip > 0.0
    }

    /// False only when no piece of `law` over `length` and `height` can meet the need: even
    /// the upper end of the enclosure of its smallest radius is below it.
    fn possible(self, law: MotionLaw, length: f64, height: f64) -> bool {
        if !law.has_flat_ends() || !self.any() {
            return true;
        }
        match Smooth::new(0.0, 0.0, length, height, law) {
            Ok(piece) => {
                let r = piece.min_radius(RADIUS_REL_TOLERANCE).upper;
                r >= self.blend && r >= self.tip
            }
            Err(_) => false,
        }
    }

    fn kind(self) -> RowKind {
        if self.tip > self.blend {
            RowKind::TipRadius
        } else {
            RowKind::MinBlend
        }
    }
}

/// The largest length in `[lo, hi]` that is ruled out (`!ok`), by bisection, given `!ok(lo)`
/// and `ok(hi)`: every length up to it is ruled out where `ok` grows with the length.
fn longest_ruled_out(mut lo: f64, mut hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    lo
}

fn smooth_bound(lp: &JumpLp, laws: &JumpLaws) -> AsymmetryBound {
    let p = lp.period;
    let (h_min, h_max) = lp.stroke;
    let exact = (h_max - h_min).abs() <= 1e-12 * h_min.max(1.0);
    let stroke_kind = if exact {
        RowKind::Stroke
    } else {
        RowKind::StrokeMin
    };
    let (m_f, m_r) = (lp.fall_slope_max, lp.rise_slope_max);
    if !(h_min > 0.0 && m_f > 0.0 && m_r > 0.0 && p > 0.0) {
        return no_bound("the jump needs a period, a stroke and slope limits > 0");
    }
    let h = h_min;
    let (c_f, c_r) = (laws.fall.peak_velocity(), laws.rise.peak_velocity());
    let w = lp.min_dwell;
    let room = p - w;
    let need = Need {
        blend: lp.min_blend,
        tip: lp.min_crest,
    };
    let infeasible = |kinds: Vec<RowKind>, why: &str| AsymmetryBound {
        value: None,
        design: None,
        infeasible: Some(kinds),
        relaxed: Vec::new(),
        boxes: 0,
        converged: true,
        note: why.into(),
    };
    let slope_lf = c_f * h / m_f;
    let slope_lr = c_r * h / m_r;
    if slope_lf + slope_lr > room * (1.0 + 1e-12) {
        return infeasible(
            vec![
                stroke_kind,
                RowKind::FallAngle,
                RowKind::RiseAngle,
                RowKind::MinDwell,
                RowKind::Period,
            ],
            "no design: the fall and rise slopes need more than the period less the dwell",
        );
    }
    let longest_fall = room - slope_lr;
    let ok_fall = |l: f64| need.possible(laws.fall, l, h);
    let lf = if ok_fall(slope_lf) {
        slope_lf
    } else if ok_fall(longest_fall) {
        longest_ruled_out(slope_lf, longest_fall, ok_fall)
    } else {
        return infeasible(
            vec![
                need.kind(),
                stroke_kind,
                RowKind::FallAngle,
                RowKind::RiseAngle,
                RowKind::MinDwell,
            ],
            "no design: no fall the rise leaves room for is as round as the radius need (taking the smallest radius to grow with the length)",
        );
    };
    if !need.possible(laws.rise, room - lf, h) {
        return infeasible(
            vec![
                need.kind(),
                stroke_kind,
                RowKind::FallAngle,
                RowKind::MinDwell,
            ],
            "no design: no rise the fall leaves room for is as round as the radius need (taking the smallest radius to grow with the length)",
        );
    }
    let lf = lf * (1.0 - 1e-14);
    let value = (room - 2.0 * lf) / p;
    let value = value + 1e-15 * (1.0 + value.abs());
    let radius = lf > slope_lf;
    let straight = JumpLp {
        fall_ratio: vec![1.0],
        ..lp.clone()
    };
    let design = match crate::smooth_jump::solve(&straight, laws) {
        LpOutcome::Solved(s) => Some(s.asymmetry),
        _ => None,
    };
    AsymmetryBound {
        value: Some(value),
        design,
        infeasible: None,
        relaxed: Vec::new(),
        boxes: 0,
        converged: true,
        note: if radius {
            "closed form of the smooth jump at the straightest fall shape, the radius need bisected from below (taking the smallest radius to grow with the length)".into()
        } else {
            "closed form of the smooth jump at the straightest fall shape (the slope limit binds)"
                .into()
        },
    }
}

#[cfg(test)]
mod tests;
