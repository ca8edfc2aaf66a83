//! A small dense simplex method for the jump LPs: exact vertex solutions with their duals,
//! checked against the KKT conditions before they are returned.
//!
//! # The problem
//! `minimise qᵀx` subject to `a_iᵀx = b_i` (the first `n_eq` rows) and `a_iᵀx ≤ b_i` (the
//! others), `x` free. This is the form `lp.rs` poses to Clarabel; the jump LPs have
//! about 15 variables and 35 rows, where an interior-point solve costs far more than a few
//! simplex pivots.
//!
//! # Method
//! A condensed (Tucker) tableau: the row variables are the rows' slacks `s_i = b_i − a_iᵀx`,
//! the column variables start as the free `x`. Each free `x_j` is exchanged first into an
//! equality row, then into an inequality row (largest pivot), after which its row is dropped
//! (a free basic variable never limits a step) and so is every equality's column (its slack is
//! fixed at 0). What is left is a tableau in slacks only; phase 1 adds one artificial column
//! (the least-infeasibility start) and minimises it, phase 2 minimises `qᵀx`. Pivots follow
//! Dantzig's rule and switch to Bland's after a run of degenerate ones, so the method cannot
//! cycle.
//!
//! # What is returned
//! At the final basis the active rows (the equalities and the inequalities whose slack is a
//! column) are solved afresh, `A_W x = b_W` and `A_Wᵀ z_W = −q`, by Gaussian elimination with
//! partial pivoting, so the vertex carries the round-off of one small solve rather than of
//! every pivot. The answer is returned only if it meets every row to [`FEAS_TOL`] (relative to
//! the row's scale), every inequality dual is `≥ −`[`FEAS_TOL`] and the duality gap is small;
//! anything else is [`SimplexOutcome::Failed`], for the caller to hand to a general solver.
//! The duals follow Clarabel's convention: `q + Aᵀz = 0`, `z ≥ 0` on inequality rows, so
//! `z_i = −d(optimal value)/d b_i`.

/// Relative tolerance of the feasibility and optimality checks.
pub const FEAS_TOL: f64 = 1e-9;
/// Pivots smaller than this (relative to the largest coefficient) are refused.
const PIVOT_TOL: f64 = 1e-11;
/// Pivot budget of both phases together.
const MAX_PIVOTS: usize = 2000;
/// Degenerate pivots in a row after which Bland's rule takes over.
const DEGENERATE_RUN: usize = 20;

/// The outcome of a simplex solve.
#[derive(Debug, Clone, PartialEq)]
pub enum SimplexOutcome {
    /// An optimal vertex, KKT-checked.
    Optimal {
        /// The primal solution.
        x: Vec<f64>,
        /// The duals, one per row in row order (`q + Aᵀz = 0`).
        z: Vec<f64>,
        /// `qᵀx`.
        value: f64,
    },
    /// No point meets every row (phase 1 ended with a positive artificial).
    Infeasible,
    /// The objective decreases without bound on the feasible set.
    Unbounded,
    /// The method could not give a checked answer (singular or ill-conditioned rows, the
    /// pivot budget, a failed KKT check); the reason in words.
    Failed(&'static str),
}

/// A variable of the condensed tableau.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Var {
    /// The free variable `x_j`.
    X(usize),
    /// The slack of row `i`.
    Slack(usize),
    /// The phase-1 artificial.
    Art,
}

impl Var {
    /// Order for Bland's rule.
    fn rank(self, n: usize) -> usize {
        match self {
            Var::X(j) => j,
            Var::Slack(i) => n + i,
            Var::Art => usize::MAX,
        }
    }
}

/// The condensed tableau: `row_var[i] = t[i][ncol] + Σ_j t[i][j] · col_var[j]`.
struct Tableau {
    t: Vec<f64>,
    width: usize,
    rows: Vec<Var>,
    cols: Vec<Var>,
    row_live: Vec<bool>,
    col_live: Vec<bool>,
    /// Objective rows (phase 2, then phase 1): `f = o[ncol] + Σ_j o[j] · col_var[j]`.
    obj: [Vec<f64>; 2],
}

impl Tableau {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.t[i * self.width + j]
    }

    fn rhs(&self, i: usize) -> f64 {
        self.t[i * self.width + self.width - 1]
    }

    /// Exchanges row variable `r` with column variable `c`.
    fn pivot(&mut self, r: usize, c: usize) {
        let w = self.width;
        let p = self.t[r * w + c];
        // the new row r: col_var[c] = (row_var − rhs − Σ_{j≠c} t_rj v_j) / p
        let inv = 1.0 / p;
        for j in 0..w {
            self.t[r * w + j] = if j == c {
                inv
            } else {
                -self.t[r * w + j] * inv
            };
        }
        let (head, rest) = self.t.split_at_mut(r * w);
        let (prow, tail) = rest.split_at_mut(w);
        let update = |row: &mut [f64]| {
            let f = row[c];
            if f != 0.0 {
                for j in 0..w {
                    if j == c {
                        row[j] = f * prow[c];
                    } else if prow[j] != 0.0 {
                        row[j] += f * prow[j];
                    }
                }
            }
        };
        for (i, row) in head.chunks_exact_mut(w).enumerate() {
            if self.row_live[i] {
                update(row);
            }
        }
        for (k, row) in tail.chunks_exact_mut(w).enumerate() {
            if self.row_live[r + 1 + k] {
                update(row);
            }
        }
        for o in self.obj.iter_mut() {
            update(o);
        }
        std::mem::swap(&mut self.rows[r], &mut self.cols[c]);
    }
}

/// Solves `min qᵀx` over `a_iᵀx = b_i` (rows `0..n_eq`) and `a_iᵀx ≤ b_i` (the rest); `a` is
/// row-major, `rows × q.len()`.
pub fn solve(q: &[f64], a: &[f64], b: &[f64], n_eq: usize) -> SimplexOutcome {
    let n = q.len();
    let m = b.len();
    if a.len() != m * n || n_eq > m {
        return SimplexOutcome::Failed("inconsistent dimensions");
    }
    if q.iter().chain(a).chain(b).any(|v| !v.is_finite()) {
        return SimplexOutcome::Failed("a coefficient is not finite");
    }
    let amax = a.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(1e-300);
    let bmax = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let piv_tol = PIVOT_TOL * amax;
    // one column per free variable, the artificial and the right-hand side
    let width = n + 2;
    let art = n;
    let mut t = vec![0.0; m * width];
    for i in 0..m {
        for j in 0..n {
            t[i * width + j] = -a[i * n + j];
        }
        t[i * width + width - 1] = b[i];
    }
    let mut obj = [vec![0.0; width], vec![0.0; width]];
    obj[0][..n].copy_from_slice(q);
    let mut tab = Tableau {
        t,
        width,
        rows: (0..m).map(Var::Slack).collect(),
        cols: (0..n).map(Var::X).chain([Var::Art]).collect(),
        row_live: vec![true; m],
        col_live: (0..=n).map(|j| j < n).collect(),
        obj,
    };
    // exchange every free variable into a row: equalities first, then inequalities
    let best_free = |tab: &Tableau, i: usize| -> Option<usize> {
        (0..n)
            .filter(|&j| matches!(tab.cols[j], Var::X(_)))
            .map(|j| (j, tab.at(i, j).abs()))
            .filter(|&(_, v)| v > piv_tol)
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(j, _)| j)
    };
    for i in 0..n_eq {
        match best_free(&tab, i) {
            Some(j) => {
                tab.pivot(i, j);
                // x_j is basic and free: its row no longer limits anything; the equality's
                // slack (now column j) is fixed at 0
                tab.row_live[i] = false;
                tab.col_live[j] = false;
            }
            None => {
                // a combination of the earlier equalities (or empty): consistent only if its
                // residual vanishes
                let scale = 1.0 + bmax;
                if tab.rhs(i).abs() > FEAS_TOL * scale {
                    return SimplexOutcome::Infeasible;
                }
                tab.row_live[i] = false;
            }
        }
    }
    for j in 0..n {
        if !matches!(tab.cols[j], Var::X(_)) {
            continue;
        }
        let r = (n_eq..m)
            .filter(|&i| tab.row_live[i])
            .map(|i| (i, tab.at(i, j).abs()))
            .filter(|&(_, v)| v > piv_tol)
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(i, _)| i);
        let Some(r) = r else {
            return SimplexOutcome::Failed("a variable no row determines");
        };
        tab.pivot(r, j);
        tab.row_live[r] = false;
    }
    let live_rows: Vec<usize> = (0..m).filter(|&i| tab.row_live[i]).collect();
    let feas = FEAS_TOL * (1.0 + bmax);
    let mut pivots = 0;
    // phase 1: one artificial added to every live row, entered where the row is most violated
    let worst = live_rows
        .iter()
        .copied()
        .min_by(|&x, &y| tab.rhs(x).total_cmp(&tab.rhs(y)));
    if let Some(r) = worst
        && tab.rhs(r) < -feas
    {
        for &i in &live_rows {
            tab.t[i * width + art] = 1.0;
        }
        tab.col_live[art] = true;
        tab.obj[1][art] = 1.0;
        tab.pivot(r, art);
        match run(&mut tab, &live_rows, 1, n, piv_tol, &mut pivots) {
            Step::Optimal => {}
            Step::Unbounded => return SimplexOutcome::Failed("phase 1 unbounded"),
            Step::Budget => return SimplexOutcome::Failed("pivot budget"),
        }
        if tab.obj[1][width - 1] > feas {
            return SimplexOutcome::Infeasible;
        }
        // the artificial leaves (at 0) if it is still basic
        if let Some(r) = live_rows.iter().copied().find(|&i| tab.rows[i] == Var::Art) {
            let c = (0..n)
                .filter(|&j| tab.col_live[j])
                .map(|j| (j, tab.at(r, j).abs()))
                .filter(|&(_, v)| v > piv_tol)
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .map(|(j, _)| j);
            match c {
                Some(c) => tab.pivot(r, c),
                // the row is the artificial alone: drop it
                None => tab.row_live[r] = false,
            }
        }
        if let Some(c) = tab.cols.iter().position(|&v| v == Var::Art) {
            tab.col_live[c] = false;
        }
    }
    let live_rows: Vec<usize> = (0..m).filter(|&i| tab.row_live[i]).collect();
    match run(&mut tab, &live_rows, 0, n, piv_tol, &mut pivots) {
        Step::Optimal => {}
        Step::Unbounded => return SimplexOutcome::Unbounded,
        Step::Budget => return SimplexOutcome::Failed("pivot budget"),
    }
    // the active rows: equalities and the inequalities whose slack is a (non-basic) column
    let mut active: Vec<usize> = (0..n_eq).collect();
    for (j, v) in tab.cols.iter().enumerate() {
        if let (true, Var::Slack(i)) = (tab.col_live[j], *v) {
            active.push(i);
        }
    }
    active.sort_unstable();
    active.dedup();
    // dependent equalities were dropped (their slack never left its row)
    active.retain(|&i| i >= n_eq || tab.cols.contains(&Var::Slack(i)));
    if active.len() != n {
        return SimplexOutcome::Failed("the final basis is not a vertex");
    }
    match vertex(q, a, b, n_eq, &active) {
        Ok(v) => v,
        Err(why) => SimplexOutcome::Failed(why),
    }
}

/// Like [`solve`], and also the active rows of the optimum (equalities and the inequalities at
/// their bound, ascending), for the next solve of a problem with the same rows; `hint`, the
/// active rows of such an earlier optimum, is tried first: where its vertex passes the same
/// KKT check as [`solve`]'s answer it is returned without a pivot (the sequential LP's rounds
/// change the coefficients a little and keep the active set), otherwise the full method runs.
pub fn solve_hinted(
    q: &[f64],
    a: &[f64],
    b: &[f64],
    n_eq: usize,
    hint: Option<&[usize]>,
) -> (SimplexOutcome, Option<Vec<usize>>) {
    let n = q.len();
    let m = b.len();
    if let Some(h) = hint
        && h.len() == n
        && a.len() == m * n
        && n_eq <= m
        && (0..n_eq).all(|i| h.contains(&i))
        && h.iter().all(|&i| i < m)
        && h.windows(2).all(|w| w[0] < w[1])
        && q.iter().chain(a).chain(b).all(|v| v.is_finite())
        && let Ok(v) = vertex(q, a, b, n_eq, h)
    {
        return (v, Some(h.to_vec()));
    }
    let out = solve(q, a, b, n_eq);
    let active = match &out {
        SimplexOutcome::Optimal { x, z, .. } => Some(active_of(a, b, n_eq, x, z, n)),
        _ => None,
    };
    (out, active)
}

/// The active rows of a checked optimum: the equalities and the inequalities with a nonzero
/// dual or, where fewer than `n` are, at their bound; `n` of them (the rows [`vertex`] solved).
fn active_of(a: &[f64], b: &[f64], n_eq: usize, x: &[f64], z: &[f64], n: usize) -> Vec<usize> {
    let m = b.len();
    // rank the inequalities by how tight they are, nonzero duals first
    let mut ineq: Vec<(bool, f64, usize)> = (n_eq..m)
        .map(|i| {
            let row = &a[i * n..(i + 1) * n];
            let ax: f64 = row.iter().zip(x).map(|(u, v)| u * v).sum();
            let scale =
                1.0 + b[i].abs() + row.iter().zip(x).map(|(u, v)| (u * v).abs()).sum::<f64>();
            (z[i] == 0.0, (b[i] - ax).abs() / scale, i)
        })
        .collect();
    ineq.sort_by(|p, q| p.0.cmp(&q.0).then(p.1.total_cmp(&q.1)).then(p.2.cmp(&q.2)));
    let mut active: Vec<usize> = (0..n_eq).collect();
    active.extend(ineq.iter().take(n.saturating_sub(n_eq)).map(|t| t.2));
    active.sort_unstable();
    active
}

/// The vertex of the active rows `active` (`n` of them, ascending, the equalities among them):
/// `A_W x = b_W`, `A_Wᵀ z_W = −q`, returned only if it meets every row, every inequality dual
/// is nonnegative and the duality gap is small (each to [`FEAS_TOL`]).
fn vertex(
    q: &[f64],
    a: &[f64],
    b: &[f64],
    n_eq: usize,
    active: &[usize],
) -> Result<SimplexOutcome, &'static str> {
    let n = q.len();
    let m = b.len();
    let qmax = q.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let mut sys = vec![0.0; n * n];
    let mut rhs = vec![0.0; n];
    for (k, &i) in active.iter().enumerate() {
        sys[k * n..(k + 1) * n].copy_from_slice(&a[i * n..(i + 1) * n]);
        rhs[k] = b[i];
    }
    // one factorisation for both solves
    let Some(lu) = Lu::new(sys, n) else {
        return Err("singular active rows");
    };
    let x = lu.solve(&rhs);
    let minus_q: Vec<f64> = q.iter().map(|v| -v).collect();
    let zw = lu.solve_transposed(&minus_q);
    let mut z = vec![0.0; m];
    for (k, &i) in active.iter().enumerate() {
        z[i] = zw[k];
    }
    // KKT check: primal feasibility of every row, dual signs, duality gap
    for i in 0..m {
        let row = &a[i * n..(i + 1) * n];
        let ax: f64 = row.iter().zip(&x).map(|(u, v)| u * v).sum();
        let scale: f64 =
            1.0 + b[i].abs() + row.iter().zip(&x).map(|(u, v)| (u * v).abs()).sum::<f64>();
        let r = ax - b[i];
        let bad = if i < n_eq {
            r.abs() > FEAS_TOL * scale
        } else {
            r > FEAS_TOL * scale
        };
        if bad {
            return Err("the vertex breaks a row");
        }
    }
    let zmax = z.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let dual_tol = FEAS_TOL * (1.0 + qmax + zmax);
    if z[n_eq..].iter().any(|&v| v < -dual_tol) {
        return Err("a negative inequality dual");
    }
    let value: f64 = q.iter().zip(&x).map(|(u, v)| u * v).sum();
    let dual_value: f64 = -b.iter().zip(&z).map(|(u, v)| u * v).sum::<f64>();
    let gap_scale = 1.0 + value.abs() + b.iter().zip(&z).map(|(u, v)| (u * v).abs()).sum::<f64>();
    if (value - dual_value).abs() > FEAS_TOL * gap_scale {
        return Err("a duality gap");
    }
    Ok(SimplexOutcome::Optimal { x, z, value })
}

enum Step {
    Optimal,
    Unbounded,
    Budget,
}

/// Primal simplex on the live rows and columns with objective row `which`.
fn run(
    tab: &mut Tableau,
    live_rows: &[usize],
    which: usize,
    n: usize,
    piv_tol: f64,
    pivots: &mut usize,
) -> Step {
    let w = tab.width;
    let cols = w - 1;
    let omax = |tab: &Tableau| {
        tab.obj[which][..cols]
            .iter()
            .fold(0.0f64, |s, v| s.max(v.abs()))
    };
    let mut degenerate = 0usize;
    loop {
        let opt_tol = 1e-13 * (1.0 + omax(tab));
        let bland = degenerate >= DEGENERATE_RUN;
        // entering column: a live one whose increase lowers the objective
        let mut enter: Option<(usize, f64)> = None;
        for j in 0..cols {
            if !tab.col_live[j] {
                continue;
            }
            let d = tab.obj[which][j];
            if d >= -opt_tol {
                continue;
            }
            let better = match enter {
                None => true,
                Some((e, de)) => {
                    if bland {
                        tab.cols[j].rank(n) < tab.cols[e].rank(n)
                    } else {
                        d < de
                    }
                }
            };
            if better {
                enter = Some((j, d));
            }
        }
        let Some((c, _)) = enter else {
            return Step::Optimal;
        };
        // ratio test over the live rows whose variable falls as column c grows
        let mut leave: Option<(usize, f64, f64)> = None;
        for &i in live_rows {
            if !tab.row_live[i] {
                continue;
            }
            let e = tab.at(i, c);
            if e >= -piv_tol {
                continue;
            }
            let ratio = tab.rhs(i).max(0.0) / -e;
            let better = match leave {
                None => true,
                Some((l, lr, le)) => {
                    let tie = (ratio - lr).abs() <= 1e-12 * (1.0 + lr.abs());
                    if !tie {
                        ratio < lr
                    } else if which == 1 && tab.rows[i] == Var::Art {
                        true
                    } else if which == 1 && tab.rows[l] == Var::Art {
                        false
                    } else if bland {
                        tab.rows[i].rank(n) < tab.rows[l].rank(n)
                    } else {
                        -e > -le
                    }
                }
            };
            if better {
                leave = Some((i, ratio, e));
            }
        }
        let Some((r, ratio, _)) = leave else {
            return Step::Unbounded;
        };
        *pivots += 1;
        if *pivots > MAX_PIVOTS {
            return Step::Budget;
        }
        if ratio <= 0.0 {
            degenerate += 1;
        } else {
            degenerate = 0;
        }
        tab.pivot(r, c);
    }
}

/// `P M = L U` of a dense `n × n` row-major `M` by Gaussian elimination with partial pivoting
/// (`L` unit lower, its multipliers stored below the diagonal of `lu`).
struct Lu {
    lu: Vec<f64>,
    /// Row `k` of `P M` is row `perm[k]` of `M`.
    perm: Vec<usize>,
    n: usize,
}

impl Lu {
    /// The factors; `None` when a pivot vanishes (relative to the largest entry).
    fn new(mut m: Vec<f64>, n: usize) -> Option<Lu> {
        let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            return None;
        }
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let p = (k..n).max_by(|&x, &z| m[x * n + k].abs().total_cmp(&m[z * n + k].abs()))?;
            if m[p * n + k].abs() <= 1e-14 * scale {
                return None;
            }
            if p != k {
                for j in 0..n {
                    m.swap(k * n + j, p * n + j);
                }
                perm.swap(k, p);
            }
            let piv = m[k * n + k];
            for i in k + 1..n {
                let f = m[i * n + k] / piv;
                m[i * n + k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        m[i * n + j] -= f * m[k * n + j];
                    }
                }
            }
        }
        Some(Lu { lu: m, perm, n })
    }

    /// `y` with `M y = r`.
    fn solve(&self, r: &[f64]) -> Vec<f64> {
        let (n, m) = (self.n, &self.lu);
        let mut y: Vec<f64> = self.perm.iter().map(|&i| r[i]).collect();
        for i in 0..n {
            let s: f64 = (0..i).map(|j| m[i * n + j] * y[j]).sum();
            y[i] -= s;
        }
        for k in (0..n).rev() {
            let s: f64 = (k + 1..n).map(|j| m[k * n + j] * y[j]).sum();
            y[k] = (y[k] - s) / m[k * n + k];
        }
        y
    }

    /// `y` with `Mᵀ y = r`: `Uᵀ w = r`, `Lᵀ v = w`, `y = Pᵀ v`.
    fn solve_transposed(&self, r: &[f64]) -> Vec<f64> {
        let (n, m) = (self.n, &self.lu);
        let mut w = r.to_vec();
        for i in 0..n {
            let s: f64 = (0..i).map(|j| m[j * n + i] * w[j]).sum();
            w[i] = (w[i] - s) / m[i * n + i];
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| m[j * n + i] * w[j]).sum();
            w[i] -= s;
        }
        let mut y = vec![0.0; n];
        for (k, &i) in self.perm.iter().enumerate() {
            y[i] = w[k];
        }
        y
    }
}

/// Solves `M y = r` (or `Mᵀ y = r`) for a dense `n × n` row-major `M` by Gaussian elimination
/// with partial pivoting; `None` when a pivot vanishes. The tests' reference for [`Lu`].
#[cfg(test)]
fn lu_solve(mat: &[f64], r: &[f64], n: usize, transpose: bool) -> Option<Vec<f64>> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = if transpose {
                mat[j * n + i]
            } else {
                mat[i * n + j]
            };
        }
    }
    let mut y = r.to_vec();
    let scale = m.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    if scale == 0.0 {
        return None;
    }
    for k in 0..n {
        let p = (k..n).max_by(|&x, &z| m[x * n + k].abs().total_cmp(&m[z * n + k].abs()))?;
        if m[p * n + k].abs() <= 1e-14 * scale {
            return None;
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            y.swap(k, p);
        }
        let piv = m[k * n + k];
        for i in k + 1..n {
            let f = m[i * n + k] / piv;
            if f != 0.0 {
                for j in k..n {
                    m[i * n + j] -= f * m[k * n + j];
                }
                y[i] -= f * y[k];
            }
        }
    }
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k * n + j] * y[j]).sum();
        y[k] = (y[k] - s) / m[k * n + k];
    }
    Some(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
        SupportedConeT, ZeroConeT,
    };
    use proptest::prelude::*;

    /// Clarabel's answer: `Some(value)` when solved, `None` when primal infeasible.
    fn clarabel(q: &[f64], a: &[f64], b: &[f64], n_eq: usize) -> Option<f64> {
        let n = q.len();
        let m = b.len();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        for j in 0..n {
            for i in 0..m {
                if a[i * n + j] != 0.0 {
                    rowval.push(i);
                    nzval.push(a[i * n + j]);
                }
            }
            colptr.push(rowval.len());
        }
        let a_mat = CscMatrix::new(m, n, colptr, rowval, nzval);
        let p = CscMatrix::zeros((n, n));
        let cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(n_eq), NonnegativeConeT(m - n_eq)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .build()
            .unwrap();
        let mut s = DefaultSolver::new(&p, q, &a_mat, b, &cones, settings).unwrap();
        s.solve();
        match s.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                Some(q.iter().zip(&s.solution.x).map(|(u, v)| u * v).sum())
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => None,
            st => panic!("clarabel: {st:?}"),
        }
    }

    /// The least `qᵀx` over every vertex (every `n` rows solved as equalities, kept when the
    /// point meets every row): the brute-force optimum of an LP whose feasible set is bounded.
    fn vertex_enumeration(q: &[f64], a: &[f64], b: &[f64], n_eq: usize) -> Option<f64> {
        let n = q.len();
        let m = b.len();
        let mut best: Option<f64> = None;
        let mut pick: Vec<usize> = (0..n).collect();
        if n > m {
            return None;
        }
        loop {
            let mut sys = Vec::with_capacity(n * n);
            for &i in &pick {
                sys.extend_from_slice(&a[i * n..(i + 1) * n]);
            }
            let rhs: Vec<f64> = pick.iter().map(|&i| b[i]).collect();
            if let Some(x) = lu_solve(&sys, &rhs, n, false) {
                let ok = (0..m).all(|i| {
                    let ax: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
                    if i < n_eq {
                        (ax - b[i]).abs() <= 1e-9 * (1.0 + b[i].abs())
                    } else {
                        ax <= b[i] + 1e-9 * (1.0 + b[i].abs())
                    }
                });
                if ok {
                    let v: f64 = q.iter().zip(&x).map(|(u, v)| u * v).sum();
                    best = Some(best.map_or(v, |b: f64| b.min(v)));
                }
            }
            // the next n-subset of the rows
            let mut i = n;
            loop {
                if i == 0 {
                    return best;
                }
                i -= 1;
                if pick[i] < m - n + i {
                    pick[i] += 1;
                    for j in i + 1..n {
                        pick[j] = pick[j - 1] + 1;
                    }
                    break;
                }
            }
        }
    }

    /// A random bounded LP, feasible at `x*` (a share of its inequalities tight there, so
    /// that degenerate vertices are common), with the box `|x_j| ≤ 10` among its rows.
    fn lp_strategy() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, usize)> {
        (1usize..=5, 0usize..=2, 0usize..=8).prop_flat_map(|(n, n_eq, n_le)| {
            let n_eq = n_eq.min(n - 1);
            let rows = n_eq + n_le;
            let coef = prop_oneof![Just(0.0), Just(1.0), Just(-1.0), -3.0..3.0f64];
            (
                proptest::collection::vec(-2.0..2.0f64, n),
                proptest::collection::vec(coef, rows * n),
                proptest::collection::vec(-5.0..5.0f64, n),
                proptest::collection::vec(prop_oneof![Just(0.0), 0.0..2.0f64], n_le),
                Just((n, n_eq)),
            )
                .prop_map(|(q, mut a, xs, slack, (n, n_eq))| {
                    let rows = a.len() / n;
                    let mut b: Vec<f64> = (0..rows)
                        .map(|i| (0..n).map(|j| a[i * n + j] * xs[j]).sum::<f64>())
                        .collect();
                    for (i, s) in slack.iter().enumerate() {
                        b[n_eq + i] += s;
                    }
                    for j in 0..n {
                        for sign in [1.0, -1.0] {
                            let mut row = vec![0.0; n];
                            row[j] = sign;
                            a.extend(row);
                            b.push(10.0);
                        }
                    }
                    (q, a, b, n_eq)
                })
        })
    }

    fn check_kkt(q: &[f64], a: &[f64], b: &[f64], n_eq: usize, x: &[f64], z: &[f64]) {
        let n = q.len();
        for i in 0..b.len() {
            let ax: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
            if i < n_eq {
                assert!((ax - b[i]).abs() < 1e-9, "row {i}: {ax} ≠ {}", b[i]);
            } else {
                assert!(ax <= b[i] + 1e-9, "row {i}: {ax} > {}", b[i]);
                assert!(z[i] >= -1e-9, "dual {i} = {}", z[i]);
                assert!((z[i] * (b[i] - ax)).abs() < 1e-8, "complementarity {i}");
            }
        }
        for j in 0..n {
            let g = q[j] + (0..b.len()).map(|i| a[i * n + j] * z[i]).sum::<f64>();
            assert!(g.abs() < 1e-9, "stationarity {j}: {g}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        #[test]
        fn simplex_matches_vertex_enumeration_and_clarabel((q, a, b, n_eq) in lp_strategy()) {
            let brute = vertex_enumeration(&q, &a, &b, n_eq).expect("feasible by construction");
            let reference = clarabel(&q, &a, &b, n_eq).expect("feasible by construction");
            match solve(&q, &a, &b, n_eq) {
                SimplexOutcome::Optimal { x, z, value } => {
                    check_kkt(&q, &a, &b, n_eq, &x, &z);
                    prop_assert!((value - brute).abs() <= 1e-9 * (1.0 + brute.abs()),
                        "simplex {value} vs vertices {brute}");
                    prop_assert!((value - reference).abs() <= 1e-7 * (1.0 + brute.abs()),
                        "simplex {value} vs clarabel {reference}");
                }
                other => prop_assert!(false, "{other:?}"),
            }
        }

        #[test]
        fn simplex_finds_infeasibility_as_clarabel_does(
            (q, mut a, mut b, n_eq) in lp_strategy(), gap in 0.01..3.0f64, pick in 0usize..5,
        ) {
            // two opposite rows that leave no room: aᵀx ≤ c and −aᵀx ≤ −c − gap
            let n = q.len();
            let row: Vec<f64> = a[(pick % (b.len())) * n..][..n].to_vec();
            if row.iter().all(|&v| v == 0.0) {
                return Ok(());
            }
            let c = b[pick % b.len()];
            a.extend(row.iter().copied());
            b.push(c);
            a.extend(row.iter().map(|v| -v));
            b.push(-c - gap);
            prop_assert_eq!(clarabel(&q, &a, &b, n_eq), None);
            prop_assert_eq!(solve(&q, &a, &b, n_eq), SimplexOutcome::Infeasible);
        }
    }

    #[test]
    fn lu_factors_solve_both_ways_as_elimination_does() {
        // a fixed, well-conditioned but unsymmetric system that needs row exchanges
        let n = 5;
        let m: Vec<f64> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == (j + 2) % n { 9.0 } else { 0.0 }
            })
            .collect();
        let r: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.5).collect();
        let lu = Lu::new(m.clone(), n).expect("nonsingular");
        for (transpose, y) in [(false, lu.solve(&r)), (true, lu.solve_transposed(&r))] {
            let reference = lu_solve(&m, &r, n, transpose).expect("nonsingular");
            for (a, b) in y.iter().zip(&reference) {
                assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
            }
            // and the residual itself
            for i in 0..n {
                let row: f64 = (0..n)
                    .map(|j| if transpose { m[j * n + i] } else { m[i * n + j] } * y[j])
                    .sum();
                assert!((row - r[i]).abs() <= 1e-12, "row {i}: {row} vs {}", r[i]);
            }
        }
        assert!(
            Lu::new(vec![1.0, 2.0, 2.0, 4.0], 2).is_none(),
            "a singular matrix is refused"
        );
    }

    #[test]
    fn a_hint_that_is_the_optimum_needs_no_pivot_and_gives_the_same_vertex() {
        // min −x − y over x + 2y ≤ 4, 3x + y ≤ 6, x, y ≥ 0: the vertex (8/5, 6/5)
        let q = [-1.0, -1.0];
        let a = [1.0, 2.0, 3.0, 1.0, -1.0, 0.0, 0.0, -1.0];
        let b = [4.0, 6.0, 0.0, 0.0];
        let (cold, active) = solve_hinted(&q, &a, &b, 0, None);
        assert_eq!(active.as_deref(), Some(&[0, 1][..]));
        let (warm, again) = solve_hinted(&q, &a, &b, 0, active.as_deref());
        assert_eq!(cold, warm);
        assert_eq!(again, active);
        // a wrong hint (a vertex that is not optimal) falls back to the method
        let (fallback, fixed) = solve_hinted(&q, &a, &b, 0, Some(&[2, 3]));
        assert_eq!(fallback, cold);
        assert_eq!(fixed, active);
        let SimplexOutcome::Optimal { x, .. } = cold else {
            panic!("optimal")
        };
        assert!((x[0] - 1.6).abs() < 1e-12 && (x[1] - 1.2).abs() < 1e-12);
    }

    #[test]
    fn simplex_reports_an_unbounded_objective() {
        // min −x0 − x1 over x0 ≥ 0, x1 ≥ 0, x0 − x1 ≤ 1
        let out = solve(
            &[-1.0, -1.0],
            &[-1.0, 0.0, 0.0, -1.0, 1.0, -1.0],
            &[0.0, 0.0, 1.0],
            0,
        );
        assert_eq!(out, SimplexOutcome::Unbounded);
    }

    #[test]
    fn simplex_closed_form_with_an_equality() {
        // min x0 + 2 x1 over x0 + x1 = 3, x0 ≤ 2, x1 ≥ 0: x = (2, 1), value 4, duals
        // z_eq = −2 (the equality's price) and z(x0 ≤ 2) = 1
        let q = [1.0, 2.0];
        let a = [1.0, 1.0, 1.0, 0.0, 0.0, -1.0];
        let b = [3.0, 2.0, 0.0];
        let SimplexOutcome::Optimal { x, z, value } = solve(&q, &a, &b, 1) else {
            panic!()
        };
        assert!(
            (x[0] - 2.0).abs() < 1e-14 && (x[1] - 1.0).abs() < 1e-14,
            "{x:?}"
        );
        assert!((value - 4.0).abs() < 1e-14);
        assert!((z[0] + 2.0).abs() < 1e-14 && (z[1] - 1.0).abs() < 1e-14 && z[2].abs() < 1e-14);
    }

    #[test]
    fn simplex_refuses_bad_input() {
        assert!(matches!(
            solve(&[1.0], &[1.0, 2.0], &[1.0], 0),
            SimplexOutcome::Failed(_)
        ));
        assert!(matches!(
            solve(&[f64::NAN], &[1.0], &[1.0], 0),
            SimplexOutcome::Failed(_)
        ));
        // x0 appears in no row: nothing determines it
        assert!(matches!(
            solve(&[0.0, 1.0], &[0.0, -1.0], &[0.0], 0),
            SimplexOutcome::Failed(_)
        ));
    }
}
