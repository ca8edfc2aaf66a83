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
//! For a box `α_i ∈ [lo_i, hi_i]` (rise, fall pieces) the angles become parameters of an LP in
//! nonnegative lengths, heights and radii whose every row holds for every design with its
//! angles in the box: a coefficient of a nonnegative variable in a `≤` row is replaced by its
//! least value over the box, an equality with an angle in it is split into the two relaxing
//! inequalities, and the objective takes each coefficient at its most favourable end. Every
//! coefficient is a monotone function of the box's ends, so its ends are exact values (up to
//! round-off, below). The root box is `atan(s_i S_min / P) ≤ α_i ≤ atan(m_i)` (a piece's sharp
//! height is at least its share of the stroke, over at most the period), the upper ends
//! widened by [`ROOT_WIDEN`]. So the LP's optimum is at least `P Δd` of every design in the
//! box, and the largest over a cover of the root box bounds the family.
//!
//! The forms below measure the fall from the crest's apex, which makes the objective free of
//! angles: `P Δd = P − ℓ_w − 2 advance` (the period spends on the rise what the dwell `ℓ_w`
//! and the fall leave), and the advance from the apex down depends on the fall's angles only.
//! The family is flat along the rise angle (a steeper rise with a larger dwell fillet `A` has
//! the same `Δd`), and this form's relaxation loses nothing along it; the sharp-corner form
//! of [`crate::lp`] with interval coefficients does (its crest terms `κ_B ρ_B` and `c_B ρ_B`
//! cancel exactly in the family but not in a relaxation), and did not converge in 200 000
//! boxes.
//!
//! ## One fall piece (oscar)
//! Variables: the straight parts `ℓ_w` (dwell left by the fillets), `ℓ_r`, `ℓ_f` (horizontal),
//! the radii `ρ_A`, `ρ_B`, `ρ_D` and the stroke `S`; with `a` the rise, `b` the fall angle:
//! - `period`: `ℓ_w + ℓ_r + ℓ_f + ρ_A sin a + ρ_B (sin a + sin b) + ρ_D sin b = P` (both ways);
//! - the rise climbs the stroke, `(ρ_A + ρ_B)(1 − cos a) + ℓ_r tan a = S`, and so does the fall
//!   with `ρ_B`, `ρ_D`, `ℓ_f`, `b` (both ways; the upper ends carry the slope limits);
//! - `stroke` `S_min ≤ S ≤ S_max`, `min_dwell_fraction` `ℓ_w ≥ W`, `min_blend` and the tip
//!   radius on the radii, the fits `ℓ ≥ 0` (a fillet fits iff a straight part is left);
//! - objective `P − ℓ_w − 2 (ℓ_f + (ρ_B + ρ_D) sin b)`, with `sin b_lo`.
//!
//! ## Fall chains (`m ≥ 2` pieces)
//! Variables as in [`crate::lp`] (`Lw, Lr, H, L_j, H_j`) with the first piece measured from the
//! apex — its horizontal `u_1` and drop `v_1` to the sharp corner `C_1` — the crest's radius
//! `ρ_B`, its drop `w = c_B ρ_B` below the sharp corner, the stroke `S`, and the tangent lengths
//! `t = ρ tan(turn/2)` of the other fillets (`t_A`, `t_Cj`, `t_D`; a fillet's two tangent
//! lengths are equal, so a fit carries no angle but its line's length). With `a = α_r`,
//! `b = α_1`, `T = (a + b)/2`: `c_B = 2 sin(a/2) sin(b/2) / cos T` (increasing in `a`, `b`)
//! and `κ_B = sin((a − b)/2) / cos T` (increasing in `a`, decreasing in `b`) are lp.rs's.
//! - `period`: `Lw + Lr + u_1 + κ_B ρ_B + Σ_{j≥2} L_j = P` (both ways);
//! - `c_B,lo ρ_B ≤ w ≤ c_B,hi ρ_B`, `H = S + w`, `S` in the stroke's range;
//! - `chain`: `v_1 + w = s_1 H`, `H_j = s_j H` (no angle left in them);
//! - the first piece: `v_1 = u_1 tan b − ρ_B (sec b − 1)` (both ways) and its straight part
//!   `u_1 − ρ_B sin b − t_C1 cos b ≥ 0`;
//! - slope limits `H_j ≤ m_f L_j`, `H ≤ m_r Lr`; box rows `tan(lo) L ≤ H ≤ tan(hi) L` on the
//!   rise and the pieces `j ≥ 2`;
//! - radii `ρ_B ≥ max(min_blend, tip)`, `t ≥ τ_lo ρ_min` with `τ_lo = tan(turn_lo/2)` the
//!   least over the box (`turn` is `a`, `|α_{j+1} − α_j|`, `α_m`; a chain corner takes the tip
//!   radius only where the box makes it convex for sure); the crest's `t_B = tan T ρ_B` on
//!   the rise's fit with `tan T_lo`;
//! - fits `t_start + t_end ≤ sqrt(L² + H²)` relaxed by `sqrt(L² + H²) ≤ (L cos μ + H sin μ) /
//!   cos ω` with `μ`, `ω` the box's mid angle and half width: `(L, H) = ‖·‖ (cos α, sin α)`
//!   and `cos(α − μ) ≥ cos ω` for `|α − μ| ≤ ω` (exact at a point box, error `O(ω²)`);
//!   dwell `t_A + t_D ≤ Lw` and `min_dwell_fraction` `t_A + t_D ≤ Lw − W`;
//! - objective `P − (Lw − t_A − t_D) − 2 (u_1 + Σ_{j≥2} L_j + t_D)`: no angle.
//!
//! The walk branches on the rise, the first and the last fall piece only. An interior
//! piece's angle enters only the fits of its own line, the radius rows of its two corners
//! and its box rows; left at the root box, its box rows are those of the limits, its
//! corners' `τ_lo` is 0 wherever the neighbouring intervals overlap (radius rows `t ≥ 0`) and
//! its fit takes the root's wide secant — each a weaker row, so still a bound, and at a straight
//! fall (equal angles, the family's optimum when nothing else binds) the dropped rows cost
//! nothing. Where an interior corner does bind (a follower tip radius on a convex chain
//! corner) the relaxation stays loose there and the walk stops at its budget with the gap in
//! [`AsymmetryBound::note`] and `converged` false: still a bound, not a tight one. The lines' LP of [`crate::lp`] also keeps `10⁻⁶ mm` of every line free and every
//! length above `10⁻⁶ mm`; the bound does not (a superset again).
//!
//! # From an LP solve to a proof
//! The dense simplex returns duals `z` with `q + Aᵀz = 0`, `z ≥ 0` on the `≤` rows. Clip
//! those to `z ≥ 0`, recompute `r = q + Aᵀz`; for every feasible `x` with `0 ≤ x ≤ U`
//! (weak duality) `−qᵀx ≤ zᵀb + Σ_j max(0, −r_j) U_j`, whatever the round-off in `z`. Every
//! design has `x ≤ U`: lengths `≤ P`, heights `≤ m_r P`, a tangent length at most its line,
//! `≤ L + H ≤ P (1 + m_r + m_f)`, a radius `ρ ≤ S_max / (1 − cos α_min)` (its fillet's climb
//! is at most the stroke), `S ≤ S_max`. The coefficients are evaluated in floating point to
//! a few ulps (relative `≤ 10⁻¹⁵`: monotone products and quotients of `sin`, `cos`, `tan` of
//! box ends, written without cancellation, e.g. `c_B` from `sin(a/2) sin(b/2)`), and each sum
//! rounds to `n u ≈ 10⁻¹⁴` relative; the bound adds [`CERT_REL`]` = 10⁻¹³` of the sums of
//! absolute values of every term, which covers both. An infeasible box is proven by a Farkas
//! certificate checked the same way: `y` (`≥ 0` on `≤` rows) with
//! `min over 0 ≤ x ≤ U of (Aᵀy)ᵀx > bᵀy` (plus the same allowance) — taken from a phase-1 LP
//! (`min σ`, every `≤` row relaxed by `σ`), or from Clarabel's certificate. A box whose answer
//! cannot be certified keeps the trivial `Δd ≤ 1` and is split first.
//!
//! # The walk
//! Best first: the box of the largest bound is split at the middle of one angle, chosen by
//! strong branching (every angle is tried and the split whose worse half bounds least is
//! kept, the widest on a tie: along the flat rise angle a split buys nothing). The lower end
//! is the best design found: the sequential LP of [`crate::lp`] from the search's start, and
//! in every promising box the LP at point angles from its relaxed solution (a point box fixes
//! every angle, so its optimum is a design of the family, exact up to round-off). Boxes whose
//! bound is at most the best design are closed. The walk stops when the bound is within
//! [`BOUND_GAP`] of the best design, or after [`MAX_BOXES`] box LPs (deterministic: no
//! clock), returning the largest bound left.
//!
//! # Smooth laws
//! With smooth rise and fall (the closed form of `smooth_jump.rs`) there are no angles:
//! `Δd ≤ (P − W − 2 L_f)/P` at `H = S_min` with `L_f` the least fall length the fall slope
//! (`c_f H ≤ m_f L_f`, most permissive shape) and the radius need allow. The radius need is
//! bisected on the side that is not above the true least length: a length is ruled out only
//! where even the enclosure's upper end of the smallest radius is below the need. Like the
//! solver, this takes the smallest radius to grow with the length at a fixed height (and
//! `L_f` to grow with `H`), which holds for the laws and slopes a cam uses but is not proven
//! here; the note says so where the radius binds, and no infeasibility is claimed on it (only
//! slopes that cannot share the period are a proof). Mixed laws (a line and a smooth piece)
//! get no bound yet.
//!
use std::f64::consts::TAU;

use crate::lp::{Angles, JumpLp, LpOutcome, RowKind, solve_sequential};
use crate::problem::{Family, JumpLaws, Problem};
use crate::simplex::{self, SimplexOutcome};

mod relax;
mod smooth;

use self::relax::*;
use self::smooth::smooth_bound;

/// The walk stops when the bound is within this of the best design found (`Δd`).
pub const BOUND_GAP: f64 = 1e-7;
/// Box budget of one walk.
pub const MAX_BOXES: usize = 2000;
/// Relative allowance for the floating-point evaluation of a certificate (see the module doc).
pub const CERT_REL: f64 = 1e-13;
/// The root box's upper angles are `atan(m)` widened by this (relative), so a design at the
/// slope limit is inside whatever the last bit of `atan`.
pub const ROOT_WIDEN: f64 = 1e-12;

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
    /// Spec keys of the limits the problem sets that the bound ignores (the fall shape of the
    /// outer search, not a spec key, is always relaxed: any fall slopes up to the limit).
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
    let contact = l.max_contact_stress.is_some() || l.min_yield_margin.is_some();
    if l.max_contact_stress.is_some() {
        keys.push("max_contact_stress_mpa");
    }
    if l.min_yield_margin.is_some() {
        keys.push("min_yield_margin");
    }
    if sep || drive || brake || contact {
        keys.push("preload_min_n");
        keys.push("preload_max_n");
    }
    keys
}

/// The two halves of a split box with what each proves.
type Split = [(Vec<f64>, Vec<f64>, BoxOutcome); 2];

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
        let mut best: Option<(f64, f64, Split)> = None;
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
            "branch and bound over the slope angles, {boxes} boxes: within {} of a design of the family",
            times_ten(gap)
        ),
        (_, Some(gap)) => format!(
            "branch and bound over the slope angles stopped at its budget of {MAX_BOXES} boxes, {} above the best design found",
            times_ten(gap)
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

/// A gap for the bound's note: two significant digits, plain from 10⁻³ up, else as
/// `9.8 × 10⁻⁸` (never the machine's `9.8e-8`).
fn times_ten(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() >= 1e-3 && v.abs() < 1e6 {
        let mag = v.abs().log10().floor() as i32;
        return format!("{v:.*}", (1 - mag).max(0) as usize);
    }
    let s = format!("{v:.1e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let sup: String = e
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect();
    format!("{m} × 10{sup}")
}

#[cfg(test)]
mod tests;
