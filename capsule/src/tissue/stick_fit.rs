//! The stick fit: stiffness and damping by one linear least-squares problem, the static limit from the switches.

use super::*;

/// What the stick fit found.
pub(super) struct StickFit {
    pub(super) k: f64,
    pub(super) c: f64,
    pub(super) k_se: f64,
    pub(super) c_se: f64,
    pub(super) mu_s: f64,
    pub(super) rmse: f64,
    pub(super) samples: usize,
    pub(super) anchored: usize,
}

/// One stick part of the linear fit.
pub(super) struct StickPart {
    pub(super) phase: usize,
    pub(super) a: usize,
    pub(super) b: usize,
    /// Displacement the regressor `x − x_ref` is taken from, m.
    pub(super) x_ref: f64,
    /// Elastic force `k x_wall` handed over from the slip before (anchored part), N.
    pub(super) anchor: Option<f64>,
    /// Means of `x − x_ref`, `v`, `F` over the part (unanchored part).
    pub(super) means: [f64; 3],
}

/// Elastic force `k x_wall` at the transition sample `p.start`, propagated through the slip
/// part of the stroke before by Algorithm 1's law `k x_w ← k x_w + α (F − k x_w)` driven by
/// the recorded force, from `F − c v` at the last stick sample (`c` a first estimate);
/// `None` unless that start value has decayed below [`HANDOVER_DECAY`].
pub(super) fn handover(
    data: &Data,
    prev: &ContactPhase,
    p: &ContactPhase,
    slip: &SlipFit,
    c: f64,
) -> Option<f64> {
    if prev.end != p.start || prev.slip_start == 0 {
        return None;
    }
    let alpha = |tau: f64| -(-data.dt / tau).exp_m1();
    let (ar, aa) = (alpha(slip.tau_ret), alpha(slip.tau_adv));
    let last = prev.slip_start - 1;
    let mut e = data.f[last] - c * data.v[last];
    let mut decay = 1.0;
    for j in prev.slip_start..=p.start {
        let a = if data.dir[j] >= 0 { ar } else { aa };
        e += a * (data.f[j] - e);
        decay *= 1.0 - a;
    }
    (decay <= HANDOVER_DECAY).then_some(e)
}

/// The stick fit, twice: the second round starts the handovers from the first round's `c`.
pub(super) fn fit_stick(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    slip: &SlipFit,
) -> Result<StickFit, TissueError> {
    let first = fit_stick_with(data, phases, opts, slip, 0.0)?;
    if first.anchored == 0 {
        return Ok(first);
    }
    fit_stick_with(data, phases, opts, slip, first.c)
}

pub(super) fn fit_stick_with(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    slip: &SlipFit,
    c_start: f64,
) -> Result<StickFit, TissueError> {
    let (g, min) = (opts.guard_samples, opts.min_part_samples);
    let mut parts = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        let clean = p.stick_start == p.start + g;
        let a = if clean {
            p.stick_start
        } else {
            p.stick_start + g
        };
        let b = p.slip_start - g;
        if b < a + min {
            continue;
        }
        let anchor = if clean && i > 0 {
            handover(data, &phases[i - 1], p, slip, c_start)
        } else {
            None
        };
        let x_ref = if anchor.is_some() {
            data.x[p.start]
        } else {
            data.x[a]
        };
        let n = (b - a) as f64;
        let means = [
            (a..b).map(|j| data.x[j] - x_ref).sum::<f64>() / n,
            data.v[a..b].iter().sum::<f64>() / n,
            data.f[a..b].iter().sum::<f64>() / n,
        ];
        parts.push(StickPart {
            phase: i,
            a,
            b,
            x_ref,
            anchor,
            means,
        });
    }
    if parts.is_empty() {
        return Err(unidentifiable(
            "k_tissue",
            format!("no stick part has {min} samples or more"),
        ));
    }
    // rows: anchored parts F − e = k (x − x_ref) + c v; the others centred (the within
    // estimator of a free intercept per part)
    let rows: Vec<(usize, usize)> = parts
        .iter()
        .enumerate()
        .flat_map(|(i, p)| (p.a..p.b).map(move |j| (i, j)))
        .collect();
    let nr = rows.len();
    let reg = |i: usize, j: usize| {
        let p = &parts[i];
        let (x, v, f) = (data.x[j] - p.x_ref, data.v[j], data.f[j]);
        match p.anchor {
            Some(e) => [x, v, f - e],
            None => [x - p.means[0], v - p.means[1], f - p.means[2]],
        }
    };
    let a_mat = Mat::<f64>::from_fn(nr, 2, |r, col| {
        let (i, j) = rows[r];
        reg(i, j)[col]
    });
    let y = Mat::<f64>::from_fn(nr, 1, |r, _| {
        let (i, j) = rows[r];
        reg(i, j)[2]
    });
    let qr = a_mat.qr();
    let beta = qr.solve_lstsq(&y);
    let (k, c) = (beta[(0, 0)], beta[(1, 0)]);
    let rr = qr.thin_R();
    let (ra, rb, rd) = (rr[(0, 0)].abs(), rr[(0, 1)], rr[(1, 1)].abs());
    let raw = |f: &dyn Fn(usize, usize) -> f64| {
        rows.iter()
            .map(|&(i, j)| f(i, j).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let x_norm = raw(&|i, j| data.x[j] - parts[i].x_ref);
    let v_norm = raw(&|_, j| data.v[j]);
    if !(ra > 1e-9 * x_norm) {
        return Err(unidentifiable(
            "k_tissue",
            "the slider does not move in any stick part",
        ));
    }
    if !(rd > 1e-6 * v_norm) {
        return Err(unidentifiable(
            "c_tissue",
            "the slider velocity is constant within every stick part and no stick part starts \
             from a relaxed slip, so c v is taken up by the free intercepts",
        ));
    }
    let sse: f64 = (0..nr)
        .map(|r| (y[(r, 0)] - k * a_mat[(r, 0)] - c * a_mat[(r, 1)]).powi(2))
        .sum();
    let free = parts.iter().filter(|p| p.anchor.is_none()).count();
    let dof = nr.saturating_sub(free + 2).max(1) as f64;
    let s2 = sse / dof;
    let k_se = (s2 * (1.0 + (rb / rd).powi(2)) / (ra * ra)).sqrt();
    let c_se = (s2 / (rd * rd)).sqrt();
    // mu_s: Algorithm 1 leaves stick at the first sample with |F| ≥ mu_s N
    let line = |p: &StickPart, j: usize| {
        let (x, v) = (data.x[j] - p.x_ref, data.v[j]);
        match p.anchor {
            Some(e) => e + k * x + c * v,
            None => p.means[2] + k * (x - p.means[0]) + c * (v - p.means[1]),
        }
    };
    let intervals: Vec<(f64, f64)> = parts
        .iter()
        .map(|p| {
            let ph = &phases[p.phase];
            let d = if ph.retracting { 1.0 } else { -1.0 };
            let m = ph.slip_start;
            let (lo, hi) = (d * line(p, m - 2), d * line(p, m - 1));
            (lo.min(hi), lo.max(hi))
        })
        .collect();
    // a chatter ends at the first stick step inside the band: |F(a)| < mu_s N ≤ |F(a − 2)|
    // (a − 2 the last chatter stick step, a − 1 a slip step)
    let onsets = parts.iter().filter_map(|p| {
        let ph = &phases[p.phase];
        let a = ph.stick_start;
        (a > ph.start + g && a >= ph.start + 2).then(|| {
            let d = if ph.retracting { 1.0 } else { -1.0 };
            let (lo, hi) = (-d * line(p, a), -d * data.f[a - 2]);
            (lo.min(hi), lo.max(hi))
        })
    });
    let (lo, hi) = intervals
        .iter()
        .copied()
        .chain(onsets)
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), iv| {
            (lo.max(iv.0), hi.min(iv.1))
        });
    // where the stick line meets the slip curve: Algorithm 1's last stick sample lies on
    // both, and its force is mu_s N plus up to one stick step k |v| Δt
    let stick_rmse = (sse / nr as f64).sqrt().max(1e-15);
    let slip_rmse = slip.rmse.max(1e-15);
    let mut crossings = Vec::new(); // (estimate, its standard error, half a stick step)
    for p in &parts {
        let ph = &phases[p.phase];
        let Some((t0, amp, n_slip)) = slip.curves[p.phase] else {
            continue;
        };
        let d = if ph.retracting { 1.0 } else { -1.0 };
        let tau = if ph.retracting {
            slip.tau_ret
        } else {
            slip.tau_adv
        };
        let curve = |j: usize| d * slip.mu + amp * (-(data.t[j] - t0) / tau).exp();
        let gap = |j: usize| d * (line(p, j) - curve(j));
        let reach = ((10.0 * tau / data.dt) as usize).max(4);
        let (lo_j, hi_j) = (
            p.a.max(ph.slip_start.saturating_sub(reach)),
            (ph.end - 1).min(ph.slip_start + reach),
        );
        let m = ph.slip_start;
        let Some(j) = (lo_j..hi_j)
            .filter(|&j| (gap(j) <= 0.0) != (gap(j + 1) <= 0.0))
            .min_by_key(|&j| j.abs_diff(m))
        else {
            continue;
        };
        let (g0, g1) = (gap(j), gap(j + 1));
        let w = -g0 / (g1 - g0);
        let force = d * (line(p, j) + w * (line(p, j + 1) - line(p, j)));
        let step = (k * data.v[j + 1] * data.dt).abs();
        let s_line = step / data.dt;
        let s_curve = (amp / tau * (-(data.t[j] - t0) / tau).exp()).abs();
        let e_line = 2.0 * stick_rmse / ((p.b - p.a) as f64).sqrt();
        let e_curve = slip_rmse / (n_slip as f64).min(tau / data.dt).max(1.0).sqrt();
        let se = (e_line * s_curve).hypot(e_curve * s_line) / (s_line - s_curve).abs().max(1e-300);
        crossings.push((force - 0.5 * step, se, 0.5 * step));
    }
    let wsum: f64 = crossings.iter().map(|c| c.1.powi(-2)).sum();
    let crossing = (wsum > 0.0 && wsum.is_finite())
        .then(|| crossings.iter().map(|c| c.0 * c.1.powi(-2)).sum::<f64>() / wsum);
    let consistent = |mid: f64| {
        crossings
            .iter()
            .all(|c| (c.0 - mid).abs() <= 3.0 * c.1 + 2.0 * c.2 + 1e-12)
    };
    let mu_s = match crossing {
        _ if lo <= hi && consistent(0.5 * (lo + hi)) => 0.5 * (lo + hi),
        Some(c) => c,
        None => weighted_median(
            intervals
                .iter()
                .map(|iv| {
                    (
                        0.5 * (iv.0 + iv.1),
                        (iv.1 - iv.0).max(f64::MIN_POSITIVE).powi(-2),
                    )
                })
                .collect(),
        ),
    };
    Ok(StickFit {
        k,
        c,
        k_se,
        c_se,
        mu_s,
        rmse: (sse / nr as f64).sqrt(),
        samples: nr,
        anchored: parts.len() - free,
    })
}
