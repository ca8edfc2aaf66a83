//! The relaxations of a box of slope angles (the forms of the module doc) and their
//! certificates: weak duality for a bound, Farkas for infeasibility.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};

use super::{CERT_REL, ROOT_WIDEN};
use crate::lp::{JumpLp, RowKind, csc_from_dense};
use crate::simplex::{self, SimplexOutcome};

/// The geometric data of a lines walk (mm).
pub(super) struct Geometry {
    pub(super) m: usize,
    pub(super) period: f64,
    pub(super) stroke: (f64, f64),
    pub(super) exact: bool,
    pub(super) m_f: f64,
    pub(super) m_r: f64,
    pub(super) share: Vec<f64>,
    pub(super) blend: f64,
    pub(super) crest: f64,
    pub(super) dwell: f64,
    /// Lower end of each angle (rise, then the fall pieces) in the root box.
    pub(super) root_lo: Vec<f64>,
    /// Upper end of each angle in the root box.
    pub(super) root_hi: Vec<f64>,
    /// Upper bound of every length, height and tangent length in every design.
    pub(super) upper: f64,
    /// Upper bound of every fillet radius in every design (the one-piece form's variables).
    pub(super) upper_radius: f64,
}

impl Geometry {
    pub(super) fn of(lp: &JumpLp) -> Geometry {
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
pub(super) struct Vars {
    pub(super) m: usize,
}

impl Vars {
    pub(super) const LW: usize = 0;
    pub(super) const LR: usize = 1;
    pub(super) const H: usize = 2;
    pub(super) fn l(self, j: usize) -> usize {
        3 + j
    }
    pub(super) fn hj(self, j: usize) -> usize {
        3 + self.m + j
    }
    pub(super) fn ta(self) -> usize {
        3 + 2 * self.m
    }
    pub(super) fn tb(self) -> usize {
        4 + 2 * self.m
    }
    /// Tangent length at the chain corner between fall pieces `j` and `j + 1`.
    pub(super) fn tc(self, j: usize) -> usize {
        5 + 2 * self.m + j
    }
    pub(super) fn td(self) -> usize {
        4 + 3 * self.m
    }
    pub(super) fn count(self) -> usize {
        5 + 3 * self.m
    }
    /// (length, height) variables of the piece of angle `i` (0 the rise, `1 + j` fall `j`).
    pub(super) fn piece(self, i: usize) -> (usize, usize) {
        if i == 0 {
            (Vars::LR, Vars::H)
        } else {
            (self.l(i - 1), self.hj(i - 1))
        }
    }
}

/// A sparse row: `(variable, coefficient)` pairs, right-hand side, kind (`None` for the box's
/// own rows).
pub(super) type SparseRow = (Vec<(usize, f64)>, f64, Option<RowKind>);

/// A posed relaxation: `min qᵀx`, rows `0..n_eq` equalities, the rest `≤`; `kinds[i]` names
/// row `i` (`None` for the box's own rows).
pub(super) struct Relaxation {
    pub(super) n: usize,
    pub(super) q: Vec<f64>,
    pub(super) rows: Vec<Vec<f64>>,
    pub(super) b: Vec<f64>,
    pub(super) n_eq: usize,
    pub(super) kinds: Vec<Option<RowKind>>,
    /// Upper bound of each variable in every design.
    pub(super) upper: Vec<f64>,
    /// The constant of the objective: `P Δd = offset − qᵀx`.
    pub(super) offset: f64,
}

/// `κ_B = sin((a − b)/2) / cos((a + b)/2)`: the crest apex's shift past the sharp corner per
/// unit radius (lp.rs's `κ_B`), increasing in `a`, decreasing in `b`.
pub(super) fn crest_kappa(a: f64, b: f64) -> f64 {
    (0.5 * (a - b)).sin() / (0.5 * (a + b)).cos()
}

/// `c_B = 2 sin(a/2) sin(b/2) / cos((a + b)/2)`: the crest's drop below the sharp corner per
/// unit radius (lp.rs's `c_B`), increasing in both.
pub(super) fn crest_c(a: f64, b: f64) -> f64 {
    2.0 * (0.5 * a).sin() * (0.5 * b).sin() / (0.5 * (a + b)).cos()
}

/// The relaxation of the box `lo ≤ α ≤ hi` (angles: rise, then the fall pieces) for a fall
/// chain (`m ≥ 2`, module doc "fall chains"); `point` poses both box rows on every piece (a
/// point box: the LP of a design at those angles). The variables are those of [`Vars`] with
/// `l(0)`, `hj(0)` the apex-to-`C_1` horizontal `u_1` and drop `v_1`, `tb()` the crest's
/// radius `ρ_B`, and the stroke `S` last.
pub(super) fn pose(g: &Geometry, lo: &[f64], hi: &[f64], point: bool) -> Relaxation {
    let m = g.m;
    let v = Vars { m };
    let (u1, v1, rho_b, s_var, drop) = (v.l(0), v.hj(0), v.tb(), v.count(), v.count() + 1);
    let n = v.count() + 2;
    let mut eq: Vec<SparseRow> = Vec::new();
    let mut le: Vec<SparseRow> = Vec::new();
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
    let mut upper = vec![g.upper; n];
    upper[rho_b] = g.upper_radius;
    upper[s_var] = g.stroke.1 * (1.0 + 1e-12);
    Relaxation::of_rows(n, q, eq, le, upper, g.period)
}

/// Variables of the one-piece (oscar) form: the straight parts `ℓ_w` (dwell left by the
/// fillets), `ℓ_r`, `ℓ_f` (horizontal), the radii `ρ_A`, `ρ_B`, `ρ_D` and the stroke `S`.
pub(super) struct OneVars;

impl OneVars {
    pub(super) const LW: usize = 0;
    pub(super) const LR: usize = 1;
    pub(super) const LF: usize = 2;
    pub(super) const RA: usize = 3;
    pub(super) const RB: usize = 4;
    pub(super) const RD: usize = 5;
    pub(super) const S: usize = 6;
    pub(super) const COUNT: usize = 7;
}

/// The relaxation of a box for a fall of one piece, in the curve's own terms: each side of
/// the crest depends on its own angle only (module doc, "one fall piece").
pub(super) fn pose_one(g: &Geometry, lo: &[f64], hi: &[f64]) -> Relaxation {
    use OneVars as V;
    let n = V::COUNT;
    let (a_lo, a_hi, b_lo, b_hi) = (lo[0], hi[0], lo[1], hi[1]);
    let (sa, sb) = ((a_lo.sin(), a_hi.sin()), (b_lo.sin(), b_hi.sin()));
    let (ca, cb) = (
        (1.0 - a_lo.cos(), 1.0 - a_hi.cos()),
        (1.0 - b_lo.cos(), 1.0 - b_hi.cos()),
    );
    let (ta, tb) = ((a_lo.tan(), a_hi.tan()), (b_lo.tan(), b_hi.tan()));
    let mut rows: Vec<SparseRow> = Vec::new();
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
    Relaxation::of_rows(n, q, Vec::new(), rows, upper, g.period)
}

/// The relaxation of a box in the form for its number of fall pieces.
pub(super) fn relaxation(g: &Geometry, lo: &[f64], hi: &[f64], point: bool) -> Relaxation {
    if g.m == 1 {
        pose_one(g, lo, hi)
    } else {
        pose(g, lo, hi, point)
    }
}

/// What one box's relaxation proves.
pub(super) enum BoxOutcome {
    /// `Δd ≤ bound` for every design in the box; `x` the relaxation's solution.
    Bounded { bound: f64, x: Vec<f64> },
    /// No design in the box: the row kinds of the certificate.
    Infeasible(Vec<RowKind>),
    /// Nothing certified.
    Unknown,
}

impl BoxOutcome {
    /// The bound on `Δd` it proves (`−∞` when infeasible, the trivial 1 when unknown).
    pub(super) fn bound(&self) -> f64 {
        match self {
            BoxOutcome::Bounded { bound, .. } => *bound,
            BoxOutcome::Infeasible(_) => f64::NEG_INFINITY,
            BoxOutcome::Unknown => 1.0,
        }
    }
}

impl Relaxation {
    /// The relaxation of `min qᵀx` over the equalities `eq` and the `≤` rows `le`.
    pub(super) fn of_rows(
        n: usize,
        q: Vec<f64>,
        eq: Vec<SparseRow>,
        le: Vec<SparseRow>,
        upper: Vec<f64>,
        offset: f64,
    ) -> Relaxation {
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
        Relaxation {
            n,
            q,
            rows,
            b,
            n_eq,
            kinds,
            upper,
            offset,
        }
    }

    pub(super) fn dense(&self) -> Vec<f64> {
        self.rows.iter().flatten().copied().collect()
    }

    /// The duals clipped to the cones (`≥ 0` on `≤` rows).
    pub(super) fn clip(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .enumerate()
            .map(|(i, &z)| if i < self.n_eq { z } else { z.max(0.0) })
            .collect()
    }

    /// A proven upper bound on `max −qᵀx` from any duals `z` (weak duality, module doc).
    pub(super) fn certified_max(&self, z: &[f64]) -> Option<f64> {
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
    pub(super) fn certified_infeasible(&self, y: &[f64]) -> Option<Vec<RowKind>> {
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
    pub(super) fn phase_one_certificate(&self) -> Option<Vec<RowKind>> {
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

    pub(super) fn clarabel(&self) -> (SolverStatus, Vec<f64>, Vec<f64>) {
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
    pub(super) fn outcome(&self, period: f64) -> BoxOutcome {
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
