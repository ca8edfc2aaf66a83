//! The slip fit: relaxation times by variable projection and Nelder–Mead, the friction plateau in closed form.

use super::*;

/// One slip part of the nonlinear fit.
pub(super) struct SlipPart {
    /// Index of the phase.
    pub(super) phase: usize,
    /// `+1` retracting, `−1` advancing.
    pub(super) d: f64,
    /// Time since the part's first sample, s.
    pub(super) t: Vec<f64>,
    pub(super) f: Vec<f64>,
    pub(super) n: f64,
    pub(super) sf: f64,
    pub(super) sff: f64,
}

/// The slip fit: relaxation times by Nelder–Mead, the rest eliminated in closed form.
///
/// Requirements on the optimization problem: a cost only ([`CostFunction`]); the parameter
/// is `(ln tau_ret, ln tau_adv)`, clamped to `ln_tau` with a quadratic penalty outside.
pub(super) struct SlipProblem {
    pub(super) parts: Vec<SlipPart>,
    /// Bounds of `ln τ`.
    pub(super) ln_tau: (f64, f64),
    /// Total squared deviation of the slip samples from their mean (cost scale).
    pub(super) scale: f64,
}

/// The slip fit's linear parameters and residual at given relaxation times.
pub(super) struct SlipProfile {
    pub(super) sse: f64,
    /// Amplitude `A_p` of each part.
    pub(super) amplitudes: Vec<f64>,
    pub(super) mu: f64,
    pub(super) mu_ret: f64,
    pub(super) mu_adv: f64,
}

impl SlipProblem {
    pub(super) fn profile(&self, tau_ret: f64, tau_adv: f64) -> SlipProfile {
        // per part: F = d mu + A E; A eliminated: A = (S_EF − d mu S_E)/S_EE
        let mut acc = [[0.0; 2]; 3]; // [shared, retract, advance] × [num, den]
        let mut terms = Vec::with_capacity(self.parts.len());
        for p in &self.parts {
            let tau = if p.d > 0.0 { tau_ret } else { tau_adv };
            let (mut se, mut see, mut sef) = (0.0, 0.0, 0.0);
            for (t, f) in p.t.iter().zip(&p.f) {
                let e = (-t / tau).exp();
                se += e;
                see += e * e;
                sef += e * f;
            }
            let (se, see, sef) = if see > 1e-280 {
                (se, see, sef)
            } else {
                (0.0, 1.0, 0.0)
            };
            let num = p.d * (p.sf - se * sef / see);
            let den = p.n - se * se / see;
            let k = if p.d > 0.0 { 1 } else { 2 };
            for i in [0, k] {
                acc[i][0] += num;
                acc[i][1] += den;
            }
            terms.push((se, see, sef));
        }
        let solve = |a: [f64; 2]| if a[1] > 0.0 { a[0] / a[1] } else { 0.0 };
        let mu = solve(acc[0]);
        let mut sse = 0.0;
        let mut amplitudes = Vec::with_capacity(self.parts.len());
        for (p, (se, see, sef)) in self.parts.iter().zip(terms) {
            let r = sef - p.d * mu * se;
            sse += p.sff - 2.0 * p.d * mu * p.sf + mu * mu * p.n - r * r / see;
            amplitudes.push(r / see);
        }
        SlipProfile {
            sse: sse.max(0.0),
            amplitudes,
            mu,
            mu_ret: solve(acc[1]),
            mu_adv: solve(acc[2]),
        }
    }

    pub(super) fn clamp(&self, th: f64) -> f64 {
        th.clamp(self.ln_tau.0, self.ln_tau.1)
    }
}

impl CostFunction for SlipProblem {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, ArgminError> {
        let (a, b) = (self.clamp(p[0]), self.clamp(p[1]));
        let penalty = (p[0] - a).powi(2) + (p[1] - b).powi(2);
        Ok(self.profile(a.exp(), b.exp()).sse / self.scale + penalty)
    }
}

/// What the slip fit found.
pub(super) struct SlipFit {
    pub(super) tau_ret: f64,
    pub(super) tau_adv: f64,
    /// Per phase: the fitted slip curve's time origin (s), amplitude `A_p` (N) and samples.
    pub(super) curves: Vec<Option<(f64, f64, usize)>>,
    pub(super) mu: f64,
    pub(super) mu_ret: f64,
    pub(super) mu_adv: f64,
    pub(super) rmse: f64,
    pub(super) samples: usize,
    pub(super) iterations: u64,
}

pub(super) fn fit_slip(
    data: &Data,
    phases: &[ContactPhase],
    opts: &FitOptions,
    start: [f64; 2],
) -> Result<SlipFit, TissueError> {
    let (g, min) = (opts.guard_samples, opts.min_part_samples);
    let mut parts = Vec::new();
    for (i, p) in phases.iter().enumerate() {
        let (a, b) = (p.slip_start + g, p.end);
        if b >= a + min {
            let f: Vec<f64> = data.f[a..b].to_vec();
            parts.push(SlipPart {
                phase: i,
                d: if p.retracting { 1.0 } else { -1.0 },
                t: data.t[a..b].iter().map(|t| t - data.t[a]).collect(),
                n: f.len() as f64,
                sf: f.iter().sum(),
                sff: f.iter().map(|f| f * f).sum(),
                f,
            });
        }
    }
    for (d, name, stroke) in [(1.0, "tau_ret", "retraction"), (-1.0, "tau_adv", "advance")] {
        if !parts.iter().any(|p| p.d == d) {
            return Err(unidentifiable(
                name,
                format!("no {stroke} stroke has a slip part of {min} samples or more"),
            ));
        }
    }
    let samples: usize = parts.iter().map(|p| p.f.len()).sum();
    let mean = parts.iter().map(|p| p.sf).sum::<f64>() / samples as f64;
    let scale = parts
        .iter()
        .flat_map(|p| p.f.iter())
        .map(|f| (f - mean).powi(2))
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let span = parts
        .iter()
        .map(|p| p.t[p.t.len() - 1])
        .fold(data.dt, f64::max);
    let problem = SlipProblem {
        parts,
        ln_tau: ((0.25 * data.dt).ln(), (100.0 * span).ln()),
        scale,
    };
    let s = [problem.clamp(start[0]), problem.clamp(start[1])];
    let h = 0.2;
    let simplex = vec![vec![s[0], s[1]], vec![s[0] + h, s[1]], vec![s[0], s[1] + h]];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-15)
        .map_err(optimizer)?;
    let res = Executor::new(problem, solver)
        .configure(|st| st.max_iters(opts.max_iters))
        .run()
        .map_err(optimizer)?;
    let best = res
        .state()
        .get_best_param()
        .cloned()
        .ok_or_else(|| optimizer("no best point"))?;
    let iterations = res.state().get_iter();
    let problem = res
        .problem
        .problem
        .as_ref()
        .ok_or_else(|| optimizer("the problem was not returned"))?;
    let (tau_ret, tau_adv) = (problem.clamp(best[0]).exp(), problem.clamp(best[1]).exp());
    let prof = problem.profile(tau_ret, tau_adv);
    let mut curves = vec![None; phases.len()];
    for (p, a) in problem.parts.iter().zip(&prof.amplitudes) {
        let first = phases[p.phase].slip_start + opts.guard_samples;
        curves[p.phase] = Some((data.t[first], *a, p.f.len()));
    }
    Ok(SlipFit {
        tau_ret,
        tau_adv,
        curves,
        mu: prof.mu,
        mu_ret: prof.mu_ret,
        mu_adv: prof.mu_adv,
        rmse: (prof.sse / samples as f64).sqrt(),
        samples,
        iterations,
    })
}
