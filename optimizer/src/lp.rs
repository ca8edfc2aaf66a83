//! The convex core: one jump of the law as a linear programme, with the slope angles of the
//! pieces fixed at a linearisation point (sequential LP), solved by the dense simplex method
//! of [`crate::simplex`] (Clarabel where the simplex gives no checked optimum).
//!
//! # Variables (mm, per jump of horizontal length `P = 2π r_p / k` in the developed plane)
//! `Lw` (dwell line), `Lr` (rise line), `H` (sharp-corner height), `L_j`, `H_j` (the `m` fall
//! pieces, top to bottom), and the fillet radii `ρ_A` (dwell → rise), `ρ_B` (crest),
//! `ρ_Cj` (between fall pieces), `ρ_D` (fall → dwell).
//!
//! # Rows
//! With the slope angles `α` fixed, every quantity is affine in the variables:
//! - `period`: `Lw + Lr + Σ L_j = P`; `chain`: `Σ H_j = H`, `H_j = s_j H` (shares of the fall);
//! - `stroke`: the crest fillet lowers the top by `c_B ρ_B`, `c_B = (sin α_r + sin α_1)/sin(α_r + α_1) − 1`,
//!   so the stroke is `H − c_B ρ_B` (exact, or a range);
//! - `max_fall_angle_deg`: `H_j ≤ r_j m_max L_j` with `m_max = r_in tan β_fall / r_p` (the angle
//!   limit at the inner radius; `r_j ≤ 1` is the shape the outer layer imposes);
//!   `max_rise_angle_deg`: `H ≤ (r_in tan β_rise / r_p) Lr`;
//! - `min_blend_mm`: `ρ ≥ ρ_min` (crests also `ρ ≥` the follower tip radius); fits: the two tangent lengths `ρ tan(|turn|/2)` on each line
//!   at most its length, linearised as `L cos α + H sin α` (a lower bound of `sqrt(L² + H²)`,
//!   so conservative, and exact at the converged angles);
//! - `min_dwell_fraction`: the dwell left by the valley fillets `Lw − τ_A ρ_A − τ_D ρ_D ≥ w P`;
//! - `min_separation_margin_n`: a lower bound on the radius of each convex corner from
//!   `F0 + k_s h − F_wall − F_guide − m ω² r_p² / (ρ cos³ α) ≥ margin`.
//!
//! Objective: maximise `Δd = (retract − advance) / P` with retract `Lr + τ_A ρ_A + κ_B ρ_B`
//! and advance `Σ L_j − κ_B ρ_B + τ_D ρ_D` (`κ_B` places the crest apex), exact for fixed
//! angles. The angles are then updated from the solution and the LP re-solved until they settle.
//! Duals become `d objective / d limit` in the limit's unit; Clarabel's primal infeasibility certificate names the
//! conflicting rows.

use crate::simplex::SimplexOutcome;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};

/// The spec names of the limits a row comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RowKind {
    /// The jump's period (geometry, not a limit).
    Period,
    /// Chain shares (shape imposed by the outer layer).
    Chain,
    /// `stroke_mm` (exact).
    Stroke,
    /// `stroke_min_mm`.
    StrokeMin,
    /// `stroke_max_mm`.
    StrokeMax,
    /// `max_fall_angle_deg`.
    FallAngle,
    /// A fall slope below the limit imposed by the outer layer's shape.
    FallShape,
    /// `max_rise_angle_deg`.
    RiseAngle,
    /// `min_blend_mm`.
    MinBlend,
    /// `follower.tip_radius_mm`: a crest at least as round as the tip.
    TipRadius,
    /// Fillets fit on their lines (geometry).
    Fit,
    /// `min_dwell_fraction`.
    MinDwell,
    /// `min_separation_margin_n`.
    Separation,
    /// Positive lengths (geometry).
    Positive,
}

impl RowKind {
    /// The spec key (or a geometric description).
    pub fn name(self) -> &'static str {
        match self {
            RowKind::Period => "the period of a jump",
            RowKind::Chain => "the fall-chain shape",
            RowKind::Stroke => "stroke_mm",
            RowKind::StrokeMin => "stroke_min_mm",
            RowKind::StrokeMax => "stroke_max_mm",
            RowKind::FallAngle => "max_fall_angle_deg",
            RowKind::FallShape => "the fall shape",
            RowKind::RiseAngle => "max_rise_angle_deg",
            RowKind::MinBlend => "min_blend_mm",
            RowKind::TipRadius => "follower.tip_radius_mm",
            RowKind::Fit => "fillets fitting on their lines",
            RowKind::MinDwell => "min_dwell_fraction",
            RowKind::Separation => "min_separation_margin_n",
            RowKind::Positive => "positive lengths",
        }
    }
}

/// Inputs of one jump LP (mm, rad, N).
#[derive(Debug, Clone, PartialEq)]
pub struct JumpLp {
    /// Jump period `P`, mm.
    pub period: f64,
    /// Stroke range, mm.
    pub stroke: (f64, f64),
    /// Steepest fall slope `dh/ds` allowed (at `r_p`, from the angle at `r_in`).
    pub fall_slope_max: f64,
    /// Steepest rise slope allowed.
    pub rise_slope_max: f64,
    /// Fall slope ratios `r_j ≤ 1` (top to bottom).
    pub fall_ratio: Vec<f64>,
    /// Fall height shares `s_j` (sum 1).
    pub fall_share: Vec<f64>,
    /// Smallest fillet, mm.
    pub min_blend: f64,
    /// Smallest crest (convex) fillet, mm: the follower tip radius.
    pub min_crest: f64,
    /// Smallest dwell, mm per jump.
    pub min_dwell: f64,
    /// Lower bounds of the convex corners' radii from separation, mm (`ρ_B`, then the chain
    /// corners), `None` where not limited; recomputed by the caller per iteration.
    pub separation_bounds: Vec<Option<f64>>,
}

/// Slope angles of the pieces: the linearisation point.
#[derive(Debug, Clone, PartialEq)]
pub struct Angles {
    /// Rise angle in the developed plane at `r_p`, rad.
    pub rise: f64,
    /// Fall angles, rad (positive numbers), top to bottom.
    pub falls: Vec<f64>,
}

/// A solved jump.
#[derive(Debug, Clone, PartialEq)]
pub struct JumpSolution {
    /// Dwell line length, mm.
    pub lw: f64,
    /// Rise line length, mm.
    pub lr: f64,
    /// Sharp height, mm.
    pub h: f64,
    /// Fall piece lengths, mm.
    pub l: Vec<f64>,
    /// Fall piece heights, mm.
    pub hj: Vec<f64>,
    /// Fillets `A, B, C_1.., D`, mm.
    pub rho: Vec<f64>,
    /// `Δd` predicted by the LP.
    pub asymmetry: f64,
    /// Rows with their kind and dual value (`d Δd / d b`).
    pub duals: Vec<(RowKind, usize, f64)>,
    /// Angles the LP was linearised at.
    pub angles: Angles,
}

/// Outcome of a jump LP.
#[derive(Debug, Clone, PartialEq)]
pub enum LpOutcome {
    /// Solved.
    Solved(JumpSolution),
    /// Primal infeasible: the row kinds the certificate involves.
    Infeasible(Vec<RowKind>),
    /// Another solver status.
    Failed(String),
}

/// One row: its coefficients `(variable, value)`, right-hand side, kind and index.
type Row = (Vec<(usize, f64)>, f64, RowKind, usize);

struct Rows {
    eq: Vec<Row>,
    le: Vec<Row>,
}

/// Per-corner coefficients at the linearisation point.
struct Coeffs {
    tau: Vec<f64>,
    c_b: f64,
    kappa_b: f64,
    convex: Vec<bool>,
}

fn coeffs(a: &Angles) -> Coeffs {
    let m = a.falls.len();
    let mut tau = Vec::with_capacity(m + 2);
    let mut convex = Vec::with_capacity(m + 2);
    tau.push((0.5 * a.rise).tan());
    convex.push(false);
    let turn_b = a.rise + a.falls[0];
    tau.push((0.5 * turn_b).tan());
    convex.push(true);
    for j in 0..m - 1 {
        let d = a.falls[j + 1] - a.falls[j];
        tau.push((0.5 * d.abs()).tan());
        convex.push(d > 0.0);
    }
    tau.push((0.5 * a.falls[m - 1]).tan());
    convex.push(false);
    let c_b = (a.rise.sin() + a.falls[0].sin()) / turn_b.sin() - 1.0;
    let kappa_b = (a.falls[0].cos() - a.rise.cos()) / turn_b.sin();
    Coeffs {
        tau,
        c_b,
        kappa_b,
        convex,
    }
}

impl JumpLp {
    /// Number of fall pieces.
    pub fn pieces(&self) -> usize {
        self.fall_ratio.len()
    }

    /// Which fillets are convex at these angles (`A, B, C.., D`).
    pub fn convex_corners(a: &Angles) -> Vec<bool> {
        coeffs(a).convex
    }

    /// Solves the LP at the given angles: by the dense simplex method ([`crate::simplex`]),
    /// whose vertex is KKT-checked; Clarabel decides whatever the simplex does not answer
    /// with a checked optimum (an infeasible LP, whose certificate names the conflicting rows,
    /// or a failed check).
    pub fn solve(&self, a: &Angles) -> LpOutcome {
        self.solve_hinted(a, &mut None)
    }

    /// [`Self::solve`], trying the active rows of an earlier optimum first (`hint`, updated
    /// to this solve's): see [`crate::simplex::solve_hinted`]. A hint changes nothing but the
    /// work where it is still the optimum's active set.
    pub fn solve_hinted(&self, a: &Angles, hint: &mut Option<Vec<usize>>) -> LpOutcome {
        let posed = self.pose(a);
        let n = posed.q.len();
        let mut dense = vec![0.0; posed.rows.len() * n];
        for (k, row) in posed.rows.iter().enumerate() {
            dense[k * n..(k + 1) * n].copy_from_slice(row);
        }
        let (out, active) =
            crate::simplex::solve_hinted(&posed.q, &dense, &posed.b, posed.n_eq, hint.as_deref());
        *hint = active;
        match out {
            SimplexOutcome::Optimal { x, z, .. } => {
                LpOutcome::Solved(posed.solution(&x, &z, self.period, a))
            }
            _ => posed.solve_clarabel(self.period, a),
        }
    }

    /// Solves the LP at the given angles with Clarabel alone (the reference of [`Self::solve`]).
    pub fn solve_clarabel(&self, a: &Angles) -> LpOutcome {
        self.pose(a).solve_clarabel(self.period, a)
    }

    fn pose(&self, a: &Angles) -> Posed {
        let m = self.pieces();
        let (lw, lr, h) = (0usize, 1usize, 2usize);
        let l = |j: usize| 3 + j;
        let hj = |j: usize| 3 + m + j;
        let rho = |i: usize| 3 + 2 * m + i; // A = 0, B = 1, C_j = 1 + j, D = m + 1
        let nvar = 3 + 2 * m + m + 2;
        let c = coeffs(a);
        let mut r = Rows {
            eq: Vec::new(),
            le: Vec::new(),
        };
        // period
        let mut row = vec![(lw, 1.0), (lr, 1.0)];
        row.extend((0..m).map(|j| (l(j), 1.0)));
        r.eq.push((row, self.period, RowKind::Period, 0));
        // chain
        let mut row: Vec<(usize, f64)> = (0..m).map(|j| (hj(j), 1.0)).collect();
        row.push((h, -1.0));
        r.eq.push((row, 0.0, RowKind::Chain, 0));
        for j in 0..m.saturating_sub(1) {
            r.eq.push((
                vec![(hj(j), 1.0), (h, -self.fall_share[j])],
                0.0,
                RowKind::Chain,
                j + 1,
            ));
        }
        // stroke
        let stroke_row = vec![(h, 1.0), (rho(1), -c.c_b)];
        if (self.stroke.1 - self.stroke.0).abs() <= 1e-12 * self.stroke.0.max(1.0) {
            r.eq.push((stroke_row, self.stroke.0, RowKind::Stroke, 0));
        } else {
            r.le.push((
                stroke_row.iter().map(|&(i, v)| (i, -v)).collect(),
                -self.stroke.0,
                RowKind::StrokeMin,
                0,
            ));
            r.le.push((stroke_row, self.stroke.1, RowKind::StrokeMax, 0));
        }
        // slopes
        for j in 0..m {
            let kind = if self.fall_ratio[j] >= 1.0 {
                RowKind::FallAngle
            } else {
                RowKind::FallShape
            };
            r.le.push((
                vec![
                    (hj(j), 1.0),
                    (l(j), -self.fall_ratio[j] * self.fall_slope_max),
                ],
                0.0,
                kind,
                j,
            ));
        }
        r.le.push((
            vec![(h, 1.0), (lr, -self.rise_slope_max)],
            0.0,
            RowKind::RiseAngle,
            0,
        ));
        // fillets
        for i in 0..m + 2 {
            if c.convex[i] && self.min_crest > self.min_blend {
                r.le.push((vec![(rho(i), -1.0)], -self.min_crest, RowKind::TipRadius, i));
            } else {
                r.le.push((vec![(rho(i), -1.0)], -self.min_blend, RowKind::MinBlend, i));
            }
        }
        for (k, b) in self.separation_bounds.iter().enumerate() {
            if let Some(b) = b {
                // k = 0: ρ_B, k ≥ 1: chain corner C_k
                r.le.push((vec![(rho(1 + k), -1.0)], -b, RowKind::Separation, k));
            }
        }
        const SAFETY: f64 = 1e-6; // mm kept free on every line against round-off
        r.le.push((
            vec![
                (rho(0), c.tau[0]),
                (rho(1), c.tau[1]),
                (lr, -a.rise.cos()),
                (h, -a.rise.sin()),
            ],
            -SAFETY,
            RowKind::Fit,
            0,
        ));
        for j in 0..m {
            let (cs, ce) = (1 + j, 2 + j);
            r.le.push((
                vec![
                    (rho(cs), c.tau[cs]),
                    (rho(ce), c.tau[ce]),
                    (l(j), -a.falls[j].cos()),
                    (hj(j), -a.falls[j].sin()),
                ],
                -SAFETY,
                RowKind::Fit,
                j + 1,
            ));
        }
        r.le.push((
            vec![(rho(m + 1), c.tau[m + 1]), (rho(0), c.tau[0]), (lw, -1.0)],
            -SAFETY,
            RowKind::Fit,
            m + 1,
        ));
        r.le.push((
            vec![(lw, -1.0), (rho(0), c.tau[0]), (rho(m + 1), c.tau[m + 1])],
            -self.min_dwell,
            RowKind::MinDwell,
            0,
        ));
        let eps = 1e-6;
        r.le.push((vec![(lr, -1.0)], -eps, RowKind::Positive, 0));
        for j in 0..m {
            r.le.push((vec![(l(j), -1.0)], -eps, RowKind::Positive, 1 + j));
            r.le.push((vec![(hj(j), -1.0)], 0.0, RowKind::Positive, 1 + m + j));
        }
        // objective: minimise −(retract − advance) (+ a tiny pull on the fillets that the
        // objective ignores, so the choice is unique)
        let mut q = vec![0.0; nvar];
        q[lr] = -1.0;
        for j in 0..m {
            q[l(j)] = 1.0;
        }
        q[rho(0)] = -c.tau[0];
        q[rho(1)] = -2.0 * c.kappa_b;
        q[rho(m + 1)] = c.tau[m + 1];
        for i in 0..m + 2 {
            q[rho(i)] += 1e-5;
        }
        let n_eq = r.eq.len();
        let all: Vec<_> = r.eq.iter().chain(r.le.iter()).collect();
        let mut dense = vec![vec![0.0; nvar]; all.len()];
        let mut b = Vec::with_capacity(all.len());
        for (k, (coefs, rhs, _, _)) in all.iter().enumerate() {
            for &(i, v) in coefs {
                dense[k][i] += v;
            }
            b.push(*rhs);
        }
        Posed {
            q,
            rows: dense,
            b,
            n_eq,
            kinds: all.iter().map(|(_, _, k, i)| (*k, *i)).collect(),
            m,
            c,
        }
    }
}

/// One jump LP as data: `min qᵀx`, rows `0..n_eq` equalities, the rest `≤`.
struct Posed {
    q: Vec<f64>,
    rows: Vec<Vec<f64>>,
    b: Vec<f64>,
    n_eq: usize,
    kinds: Vec<(RowKind, usize)>,
    m: usize,
    c: Coeffs,
}

impl Posed {
    /// The jump solution of a primal `x` and duals `z` (`q + Aᵀz = 0`).
    fn solution(&self, x: &[f64], z: &[f64], period: f64, a: &Angles) -> JumpSolution {
        let m = self.m;
        let c = &self.c;
        let (lw, lr, h) = (0usize, 1usize, 2usize);
        let l = |j: usize| 3 + j;
        let hj = |j: usize| 3 + m + j;
        let rho = |i: usize| 3 + 2 * m + i;
        let retract = x[lr] + c.tau[0] * x[rho(0)] + c.kappa_b * x[rho(1)];
        let advance: f64 = (0..m).map(|j| x[l(j)]).sum::<f64>() - c.kappa_b * x[rho(1)]
            + c.tau[m + 1] * x[rho(m + 1)];
        let duals = self
            .kinds
            .iter()
            .zip(z.iter())
            .map(|(&(k, i), &z)| (k, i, z / period))
            .collect();
        JumpSolution {
            lw: x[lw],
            lr: x[lr],
            h: x[h],
            l: (0..m).map(|j| x[l(j)]).collect(),
            hj: (0..m).map(|j| x[hj(j)]).collect(),
            rho: (0..m + 2).map(|i| x[rho(i)].max(0.0)).collect(),
            asymmetry: (retract - advance) / period,
            duals,
            angles: a.clone(),
        }
    }

    fn solve_clarabel(&self, period: f64, a: &Angles) -> LpOutcome {
        let nvar = self.q.len();
        let n_eq = self.n_eq;
        let n_le = self.b.len() - n_eq;
        let a_mat = csc_from_dense(&self.rows, nvar);
        let p = CscMatrix::zeros((nvar, nvar));
        let cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(n_eq), NonnegativeConeT(n_le)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .build()
            .expect("valid settings");
        let mut solver = match DefaultSolver::new(&p, &self.q, &a_mat, &self.b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return LpOutcome::Failed(format!("{e:?}")),
        };
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                LpOutcome::Solved(self.solution(&sol.x, &sol.z, period, a))
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                let zmax = sol.z.iter().fold(0.0f64, |m, z| m.max(z.abs()));
                let mut named: Vec<RowKind> = Vec::new();
                for (&(k, _), &z) in self.kinds.iter().zip(sol.z.iter()) {
                    if z.abs() > 1e-6 * zmax && !named.contains(&k) {
                        named.push(k);
                    }
                }
                LpOutcome::Infeasible(named)
            }
            s => LpOutcome::Failed(format!("{s:?}")),
        }
    }
}

pub(crate) fn csc_from_dense(rows: &[Vec<f64>], ncols: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for c in 0..ncols {
        for (r, row) in rows.iter().enumerate() {
            if row[c] != 0.0 {
                rowval.push(r);
                nzval.push(row[c]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), ncols, colptr, rowval, nzval)
}

/// Solves the jump LP by sequential linearisation: angles from the solution, re-solve, until
/// the angles move less than `1e-12` rad (at most 60 rounds). `bounds` recomputes the
/// separation bounds from the current solution (`None` for the first round).
pub fn solve_sequential(
    lp: &mut JumpLp,
    start: Angles,
    mut bounds: impl FnMut(Option<&JumpSolution>, &Angles) -> Vec<Option<f64>>,
) -> (LpOutcome, usize) {
    let mut angles = start;
    let mut last: Option<JumpSolution> = None;
    // the rounds change the coefficients a little: the last optimum's active rows are tried
    // first (a pure function of this call's rounds, so the answer does not depend on
    // anything evaluated before)
    let mut hint = None;
    for round in 1..=60 {
        lp.separation_bounds = bounds(last.as_ref(), &angles);
        match lp.solve_hinted(&angles, &mut hint) {
            LpOutcome::Solved(s) => {
                let next = Angles {
                    rise: (s.h / s.lr).atan(),
                    falls: s.l.iter().zip(&s.hj).map(|(l, h)| (h / l).atan()).collect(),
                };
                let moved = (next.rise - angles.rise).abs().max(
                    next.falls
                        .iter()
                        .zip(&angles.falls)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max),
                );
                angles = next;
                last = Some(s);
                if moved < 1e-12 {
                    return (LpOutcome::Solved(last.expect("just set")), round);
                }
            }
            other => return (other, round),
        }
    }
    match last {
        Some(s) => (LpOutcome::Solved(s), 60),
        None => (LpOutcome::Failed("no solution".into()), 60),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use std::f64::consts::TAU;

    /// The paper's jump LP (r_in 9 mm, r_p 10 mm, fall ≤ 80°, rise ≤ 45°, stroke 10 mm).
    pub(crate) fn paper_lp(min_blend: f64) -> JumpLp {
        let r_in: f64 = 9.0;
        let r_p = 10.0;
        JumpLp {
            period: TAU * r_p,
            stroke: (10.0, 10.0),
            fall_slope_max: r_in * 80f64.to_radians().tan() / r_p,
            rise_slope_max: r_in * 45f64.to_radians().tan() / r_p,
            fall_ratio: vec![1.0],
            fall_share: vec![1.0],
            min_blend,
            min_crest: 0.0,
            min_dwell: 0.0,
            separation_bounds: vec![None],
        }
    }

    #[test]
    fn lp_sharp_optimum_is_steepest_fall_and_no_dwell() {
        let mut lp = paper_lp(0.0);
        let (out, _) = solve_sequential(
            &mut lp,
            Angles {
                rise: 0.2,
                falls: vec![1.2],
            },
            |_, _| vec![None],
        );
        let LpOutcome::Solved(s) = out else {
            panic!("{out:?}")
        };
        let lf = 10.0 / lp.fall_slope_max;
        assert_relative_eq!(s.l[0], lf, max_relative = 1e-6);
        assert!(s.lw < 1e-4, "dwell {} {:?}", s.lw, s);
        assert_relative_eq!(
            s.asymmetry,
            (lp.period - 2.0 * lf) / lp.period,
            max_relative = 1e-6
        );
    }

    #[test]
    fn lp_infeasible_names_stroke_and_angles() {
        let mut lp = paper_lp(0.0);
        lp.fall_slope_max = 30f64.to_radians().tan() * 0.9;
        lp.rise_slope_max = 10f64.to_radians().tan() * 0.9;
        lp.period /= 3.0;
        let (out, _) = solve_sequential(
            &mut lp,
            Angles {
                rise: 0.2,
                falls: vec![0.5],
            },
            |_, _| vec![None],
        );
        let LpOutcome::Infeasible(rows) = out else {
            panic!("{out:?}")
        };
        assert!(rows.contains(&RowKind::Stroke), "{rows:?}");
        assert!(rows.contains(&RowKind::FallAngle), "{rows:?}");
        assert!(rows.contains(&RowKind::RiseAngle), "{rows:?}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// The simplex answers every jump LP Clarabel solves, with a checked vertex of the
        /// same objective (the optimum is unique only up to Clarabel's tolerance, so the
        /// objective and `Δd` are compared, not the variables), and agrees where it is
        /// infeasible.
        #[test]
        fn lp_simplex_matches_clarabel_on_random_jumps(
            pieces in 1usize..=4,
            k in 1u32..=4,
            fall_deg in 40.0..85.0f64,
            rise_deg in 10.0..60.0f64,
            stroke in 2.0..14.0f64,
            blend in 0.0..1.0f64,
            dwell in 0.0..0.1f64,
            ratios in proptest::collection::vec(0.2..1.0f64, 4),
            rise in 0.05..0.8f64,
            falls in proptest::collection::vec(0.3..1.45f64, 4),
            sep in proptest::collection::vec(proptest::option::of(0.0..2.0f64), 4),
        ) {
            let r_p: f64 = 10.0;
            let period = TAU * r_p / k as f64;
            let lp = JumpLp {
                period,
                stroke: (stroke, stroke),
                fall_slope_max: 0.9 * fall_deg.to_radians().tan(),
                rise_slope_max: 0.9 * rise_deg.to_radians().tan(),
                fall_ratio: ratios[..pieces].to_vec(),
                fall_share: vec![1.0 / pieces as f64; pieces],
                min_blend: blend,
                min_crest: 0.0,
                min_dwell: dwell * period,
                separation_bounds: sep[..pieces].to_vec(),
            };
            let angles = Angles { rise, falls: falls[..pieces].to_vec() };
            let posed = lp.pose(&angles);
            let n = posed.q.len();
            let dense: Vec<f64> = posed.rows.iter().flatten().copied().collect();
            let simplex = crate::simplex::solve(&posed.q, &dense, &posed.b, posed.n_eq);
            match (lp.solve_clarabel(&angles), simplex) {
                (LpOutcome::Solved(c), SimplexOutcome::Optimal { x, z, value }) => {
                    let cx: Vec<f64> = (0..n).map(|i| match i {
                        0 => c.lw, 1 => c.lr, 2 => c.h,
                        i if i < 3 + pieces => c.l[i - 3],
                        i if i < 3 + 2 * pieces => c.hj[i - 3 - pieces],
                        i => c.rho[i - 3 - 2 * pieces],
                    }).collect();
                    let cv: f64 = posed.q.iter().zip(&cx).map(|(a, b)| a * b).sum();
                    proptest::prop_assert!((value - cv).abs() <= 1e-8 * (1.0 + cv.abs()),
                        "objective: simplex {value}, clarabel {cv}");
                    let s = posed.solution(&x, &z, period, &angles);
                    proptest::prop_assert!((s.asymmetry - c.asymmetry).abs() <= 1e-8,
                        "Δd: simplex {}, clarabel {}", s.asymmetry, c.asymmetry);
                }
                (LpOutcome::Infeasible(_), SimplexOutcome::Infeasible) => {}
                (c, s) => proptest::prop_assert!(false, "clarabel {c:?}, simplex {s:?}"),
            }
        }
    }
}
