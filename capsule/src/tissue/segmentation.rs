//! Segmentation of a recording into strokes and their stick and slip parts, by least squares with running sums.

use super::*;

/// `sign(x)` with `sign(0) = 0`.
pub(super) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Displacement steps `x_j − x_{j−1}` (0 for the first sample).
pub(super) fn displacement_steps(x: &[f64]) -> Vec<f64> {
    let mut v = Vec::with_capacity(x.len());
    v.push(0.0);
    v.extend(x.windows(2).map(|w| w[1] - w[0]));
    v
}

/// Direction of each step: `+1` retracting, `−1` advancing, 0 holding (steps below 1e-9 of
/// the largest are holds: rounding in a written recording).
pub(super) fn directions(steps: &[f64]) -> Vec<i8> {
    let vmax = steps.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let dead = 1e-9 * vmax;
    steps
        .iter()
        .map(|&v| {
            if v > dead {
                1
            } else if v < -dead {
                -1
            } else {
                0
            }
        })
        .collect()
}

/// Robust estimate of the force noise, N: the median absolute second difference scaled to a
/// standard deviation (`Var Δ²F = 6 σ²` for white noise), floored at 1e-9 of the force range.
pub(super) fn noise_estimate(f: &[f64]) -> f64 {
    let (lo, hi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let floor = (1e-9 * (hi - lo)).max(f64::MIN_POSITIVE);
    if f.len() < 3 {
        return floor;
    }
    let d2: Vec<f64> = f
        .windows(3)
        .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs())
        .collect();
    (1.4826 * median(d2) / 6.0_f64.sqrt()).max(floor)
}

pub(super) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median of `(value, weight)` pairs: the smallest value at which the cumulative weight
/// reaches half the total.
pub(super) fn weighted_median(mut v: Vec<(f64, f64)>) -> f64 {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half = 0.5 * v.iter().map(|p| p.1).sum::<f64>();
    let mut acc = 0.0;
    for &(x, w) in &v {
        acc += w;
        if acc >= half {
            return x;
        }
    }
    v.last().map_or(f64::NAN, |p| p.0)
}

/// The recording in `F_wall`'s convention.
pub(super) struct Data<'a> {
    pub(super) t: &'a [f64],
    pub(super) x: &'a [f64],
    pub(super) dir: Vec<i8>,
    /// Algorithm 1's slider velocity `(x_j − x_{j−1})/Δt`, m/s.
    pub(super) v: Vec<f64>,
    pub(super) f: Vec<f64>,
    pub(super) dt: f64,
}

/// A stroke before segmentation.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stroke {
    pub(super) retracting: bool,
    pub(super) start: usize,
    pub(super) motion_start: usize,
    pub(super) end: usize,
}

/// Complete strokes: runs of one direction of motion with the hold before them; a stroke
/// the recording cuts off (no sample of another direction after it) is dropped, and so is a
/// trailing hold.
pub(super) fn strokes(dir: &[i8]) -> Vec<Stroke> {
    let n = dir.len();
    let mut out = Vec::new();
    let mut j = 0;
    let mut hold_start: Option<usize> = None;
    while j < n {
        let d = dir[j];
        let mut e = j + 1;
        while e < n && dir[e] == d {
            e += 1;
        }
        if d == 0 {
            hold_start = Some(j);
        } else if e < n {
            out.push(Stroke {
                retracting: d > 0,
                start: hold_start.take().unwrap_or(j),
                motion_start: j,
                end: e,
            });
        } else {
            hold_start = None;
        }
        j = e;
    }
    out
}

/// Squared residual of the least-squares fit `y ≈ X β` from its normal equations: the lower
/// triangle of `g = XᵀX` (`g[r][c]`, `r ≥ c`), `b = Xᵀy`, `yy = yᵀy`. A regressor that is
/// (numerically) a combination of the previous ones is dropped: Cholesky, `SSE = yy − |L⁻¹b|²`.
pub(super) fn gram_sse<const P: usize>(g: &[[f64; P]; P], b: &[f64; P], yy: f64) -> f64 {
    let mut l = [[0.0; P]; P];
    let mut z = [0.0; P];
    let mut active = [false; P];
    for i in 0..P {
        let mut d = g[i][i];
        for k in 0..i {
            if active[k] {
                d -= l[i][k] * l[i][k];
            }
        }
        if !(g[i][i] > 0.0) || d <= PIVOT_TOLERANCE * g[i][i] {
            continue;
        }
        let p = d.sqrt();
        l[i][i] = p;
        active[i] = true;
        for r in i + 1..P {
            let mut s = g[r][i];
            for k in 0..i {
                if active[k] {
                    s -= l[r][k] * l[i][k];
                }
            }
            l[r][i] = s / p;
        }
        let mut s = b[i];
        for k in 0..i {
            if active[k] {
                s -= l[i][k] * z[k];
            }
        }
        z[i] = s / p;
    }
    (yy - z.iter().map(|z| z * z).sum::<f64>()).max(0.0)
}

/// Running sums of the slip law's regressors `1`, `E = e^{−t/τ}` and the centred force `y`.
#[derive(Default)]
pub(super) struct ExpSums {
    pub(super) n: f64,
    pub(super) se: f64,
    pub(super) see: f64,
    pub(super) sy: f64,
    pub(super) sey: f64,
    pub(super) syy: f64,
}

impl ExpSums {
    #[inline]
    pub(super) fn add(&mut self, e: f64, y: f64) {
        self.n += 1.0;
        self.se += e;
        self.see += e * e;
        self.sy += y;
        self.sey += e * y;
        self.syy += y * y;
    }

    /// Squared residual of the fit (what [`gram_sse`] gives for these two regressors).
    #[inline]
    pub(super) fn sse(&self) -> f64 {
        let z0 = self.sy / self.n.sqrt();
        let mut sse = self.syy - z0 * z0;
        let l10 = self.se / self.n.sqrt();
        let d = self.see - l10 * l10;
        if self.see > 0.0 && d > PIVOT_TOLERANCE * self.see {
            let z1 = (self.sey - l10 * z0) / d.sqrt();
            sse -= z1 * z1;
        }
        sse.max(0.0)
    }
}

/// Centring and scaling of one stroke's regressors.
pub(super) struct Frame {
    pub(super) x0: f64,
    pub(super) xs: f64,
    pub(super) vs: f64,
    pub(super) fbar: f64,
    /// Rounding level of a squared residual over the stroke: `1e-12 Σ (F − F̄)²`.
    pub(super) tie: f64,
}

impl Frame {
    pub(super) fn new(data: &Data, s0: usize, end: usize) -> Frame {
        let x0 = data.x[s0];
        let xs = data.x[s0..end]
            .iter()
            .fold(0.0_f64, |a, x| a.max((x - x0).abs()));
        let vs = data.v[s0..end].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        let fbar = data.f[s0..end].iter().sum::<f64>() / (end - s0) as f64;
        let yy: f64 = data.f[s0..end].iter().map(|f| (f - fbar).powi(2)).sum();
        Frame {
            x0,
            xs: if xs > 0.0 { xs } else { 1.0 },
            vs: if vs > 0.0 { vs } else { 1.0 },
            fbar,
            tie: 1e-12 * yy,
        }
    }
}

/// `out[k]`: squared residual of the stick law (regressors 1, x, v) fitted to the first `k`
/// samples of `order`.
pub(super) fn line_scan(data: &Data, fr: &Frame, order: impl Iterator<Item = usize>) -> Vec<f64> {
    let mut out = vec![0.0];
    let (mut g, mut b, mut yy) = ([[0.0; 3]; 3], [0.0; 3], 0.0);
    for j in order {
        let r = [1.0, (data.x[j] - fr.x0) / fr.xs, data.v[j] / fr.vs];
        let y = data.f[j] - fr.fbar;
        for p in 0..3 {
            for q in 0..=p {
                g[p][q] += r[p] * r[q];
            }
            b[p] += r[p] * y;
        }
        yy += y * y;
        out.push(gram_sse(&g, &b, yy));
    }
    out
}

/// `out[m − lo]`: least squared residual over `taus` of the slip law (regressors 1,
/// `e^{−t/τ}`) fitted to `[m, end)`, and the `τ` that gives it, for `m` in `lo..end`.
pub(super) fn slip_scan(
    data: &Data,
    fr: &Frame,
    lo: usize,
    end: usize,
    taus: &[f64],
) -> Vec<(f64, f64)> {
    let mut out = vec![(f64::INFINITY, taus[0]); end - lo];
    for &tau in taus {
        let mut sums = ExpSums::default();
        for j in (lo..end).rev() {
            sums.add((-(data.t[j] - data.t[lo]) / tau).exp(), data.f[j] - fr.fbar);
            let sse = sums.sse();
            let k = j - lo;
            if sse < out[k].0 {
                out[k] = (sse, tau);
            }
        }
    }
    out
}

/// Squared residual of the slip law with relaxation time `tau` fitted to `[m, end)`.
pub(super) fn slip_sse(data: &Data, fr: &Frame, m: usize, end: usize, tau: f64) -> f64 {
    let mut sums = ExpSums::default();
    for j in m..end {
        sums.add((-(data.t[j] - data.t[m]) / tau).exp(), data.f[j] - fr.fbar);
    }
    sums.sse()
}

/// Relaxation time of the slip part `[m, end)` by golden-section search on `ln τ` around
/// `tau` (± one grid step and a half).
pub(super) fn refine_tau(
    data: &Data,
    fr: &Frame,
    m: usize,
    end: usize,
    tau: f64,
    step: f64,
) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let cost = |th: f64| slip_sse(data, fr, m, end, th.exp());
    let (mut a, mut b) = (tau.ln() - 1.5 * step, tau.ln() + 1.5 * step);
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..24 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = cost(d);
        }
    }
    (0.5 * (a + b)).exp()
}

/// First slip sample `m` in `lo..=hi` and its relaxation time, stick fitted on `[a, m)` and
/// slip on `[m, end)`. With more than one candidate `τ` (a log grid), the best is refined
/// continuously and the switch searched again with it.
pub(super) fn search_switch(
    data: &Data,
    fr: &Frame,
    a: usize,
    end: usize,
    (lo, hi): (usize, usize),
    taus: &[f64],
) -> (usize, f64) {
    let stick = line_scan(data, fr, a..hi);
    // Algorithm 1's last stick sample lies on both laws: of equal fits (to rounding) take
    // the latest switch
    let best = |slip: &[(f64, f64)]| {
        let total = |m: usize| stick[m - a] + slip[m - lo].0;
        let least = (lo..=hi).map(total).fold(f64::INFINITY, f64::min);
        let m = (lo..=hi)
            .rev()
            .find(|&m| total(m) <= least + fr.tie)
            .unwrap_or(lo);
        (m, slip[m - lo].1)
    };
    let (mut m, mut tau) = best(&slip_scan(data, fr, lo, end, taus));
    if taus.len() > 1 {
        let step = (taus[1] / taus[0]).ln();
        for _ in 0..4 {
            tau = refine_tau(data, fr, m, end, tau, step);
            let (m_new, _) = best(&slip_scan(data, fr, lo, end, &[tau]));
            if m_new == m {
                break;
            }
            m = m_new;
        }
    }
    (m, tau)
}

/// First stick sample of `[s0, m)`: `s0`, unless two stick laws (`[s0, a)` and `[a, m)`)
/// fit better than one by more than the information criterion `4 ln(n) σ²` (or the
/// rounding level): what Algorithm 1's chatter after a reversal leaves at the start of a
/// stroke.
pub(super) fn search_onset(
    data: &Data,
    fr: &Frame,
    s0: usize,
    m: usize,
    min: usize,
    noise2: f64,
) -> usize {
    let len = m - s0;
    if len < 2 * min {
        return s0;
    }
    let fwd = line_scan(data, fr, s0..m);
    let bwd = line_scan(data, fr, (s0..m).rev());
    let mut best = (s0, fwd[len]);
    for a in s0 + min..=m - min {
        let total = fwd[a - s0] + bwd[m - a];
        if total < best.1 {
            best = (a, total);
        }
    }
    if fwd[len] - best.1 > (4.0 * (len as f64).ln() * noise2).max(fr.tie) {
        best.0
    } else {
        s0
    }
}

/// Stick onset, switch and relaxation time `(a, m, τ)` of one stroke, or `None` when it is
/// too short.
pub(super) fn segment(
    data: &Data,
    s: &Stroke,
    (g, min): (usize, usize),
    taus: &[f64],
    noise2: f64,
) -> Option<(usize, usize, f64)> {
    let s0 = s.start + g;
    let hi = s.end.checked_sub(min + g)?;
    let lo = s0 + min + g;
    if lo > hi {
        return None;
    }
    let fr = Frame::new(data, s0, s.end);
    let mut a = s0;
    let (mut m, mut tau) = search_switch(data, &fr, a, s.end, (lo, hi), taus);
    for _ in 0..4 {
        let a_new = search_onset(data, &fr, s0, m - g, min, noise2);
        let lo_new = (a_new + min + 2 * g).max(lo);
        if a_new == a || lo_new > hi {
            break;
        }
        a = a_new;
        // the grid, if any, narrowed to the neighbours of the best τ so far
        let near: Vec<f64> = if taus.len() > 1 {
            [1.0 / 1.15, 1.0, 1.15].iter().map(|r| r * tau).collect()
        } else {
            taus.to_vec()
        };
        (m, tau) = search_switch(data, &fr, a, s.end, (lo_new, hi), &near);
    }
    Some((a, m, tau))
}

/// Log-spaced relaxation times for a stroke of `duration` s.
pub(super) fn tau_grid(dt: f64, duration: f64) -> Vec<f64> {
    let lo = (0.5 * dt).max(duration / TAU_GRID_SPAN);
    let hi = duration.max(lo);
    let r = (hi / lo).ln();
    (0..TAU_GRID)
        .map(|i| lo * (r * i as f64 / (TAU_GRID - 1) as f64).exp())
        .collect()
}
