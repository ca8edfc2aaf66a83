//! Ideal (friction-limited) capsule thrust, exact: the step function of the number of
//! retracting and advancing sliders, its mean, spread and ripple, and the paper's smoothed
//! force reversal `f(λ)`.
//!
//! # Model
//! Slider `i` of `n` sees `h(θ − φ_i)`, `φ_i = 2πi/n`, and pushes the capsule with
//! `+F_k` while it retracts (`dh/dθ > 0`), `−F_k` while it advances, 0 in dwell, minus a
//! constant loss `F_loss` (`F_k = mu_k N`). The capsule thrust
//! `T(θ) = F_k (n_ret(θ) − n_adv(θ)) − n F_loss` is piecewise constant.
//!
//! # Exact algorithm
//! `T` has period `P = 2π/n`: shifting θ by `P` permutes the sliders. Each motion boundary
//! `b` of the single-slider law (where its motion changes) is crossed by exactly one slider
//! inside `[0, P)`, at `b mod P`. So one period holds exactly as many switching events as the
//! law has boundaries; the counts at the first interval come from a direct look-up of every
//! slider, and each later event moves one slider from one motion to another. Mean, standard
//! deviation, extremes and peaks follow exactly from the steps; the revolution is `n`
//! copies of the period. Events closer than [`EVENT_TOLERANCE`] are merged, so coincident
//! switches (common when `n/k` is an integer) do not leave spurious slivers.

use std::f64::consts::{PI, TAU};

use camdesign::{CamLaw, DutyFractions, Motion, MotionPhase};

/// Switching events closer than this (rad) are one event.
pub const EVENT_TOLERANCE: f64 = 1e-11;

/// Ideal cycle-mean capsule thrust, N: `n (F_ret d_ret − F_adv d_adv − F_loss)` with
/// `F_ret = F_adv = mu_k N = friction_limit` (paper eq. "averageThrust").
pub fn ideal_mean_thrust(
    duty: &DutyFractions,
    sliders: usize,
    friction_limit: f64,
    loss: f64,
) -> f64 {
    sliders as f64 * (friction_limit * duty.asymmetry() - loss)
}

/// The slot of a motion in a `[retracting, advancing, dwelling]` count.
fn slot(m: Motion) -> usize {
    match m {
        Motion::Retract => 0,
        Motion::Advance => 1,
        Motion::Dwell => 2,
    }
}

fn motion_in(phases: &[MotionPhase], theta: f64) -> Motion {
    let t = theta.rem_euclid(TAU);
    let i = phases.partition_point(|p| p.start <= t).saturating_sub(1);
    phases[i].motion
}

/// One step of the capsule's ideal thrust: constant over `[start, end)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustStep {
    /// Start angle, rad.
    pub start: f64,
    /// End angle, rad.
    pub end: f64,
    /// Number of retracting sliders.
    pub retracting: usize,
    /// Number of advancing sliders.
    pub advancing: usize,
    /// Capsule thrust, N.
    pub thrust: f64,
}

/// The exact ideal thrust of a capsule: its steps over one period `2π/n` and their summary.
#[derive(Debug, Clone, PartialEq)]
pub struct IdealThrust {
    sliders: usize,
    friction_limit: f64,
    loss: f64,
    period_steps: Vec<ThrustStep>,
    /// Cycle mean, N.
    pub mean: f64,
    /// Standard deviation over the cycle, N.
    pub std: f64,
    /// Lowest thrust, N.
    pub min: f64,
    /// Highest thrust, N.
    pub max: f64,
    /// Fewest / most sliders retracting at once.
    pub retracting_range: (usize, usize),
    /// Fewest / most sliders advancing at once.
    pub advancing_range: (usize, usize),
    /// Local maxima of the step function per revolution.
    pub peaks_per_rev: usize,
}

impl IdealThrust {
    /// Exact ideal thrust of `sliders` phase-shifted copies of `law`, with kinetic limit
    /// `friction_limit` (N) and loss `loss` (N) per slider.
    pub fn new(law: &CamLaw, sliders: usize, friction_limit: f64, loss: f64) -> IdealThrust {
        IdealThrust::from_phases(&law.motion_phases(), sliders, friction_limit, loss)
    }

    /// The same from motion phases covering `[0, 2π)` (for sweeps that skip building a law).
    pub fn from_phases(
        phases: &[MotionPhase],
        sliders: usize,
        friction_limit: f64,
        loss: f64,
    ) -> IdealThrust {
        let n = sliders.max(1);
        let period = TAU / n as f64;
        let m_ph = phases.len();
        // every boundary of the single-slider law, reduced into [0, P)
        let mut events: Vec<(f64, Motion, Motion)> = Vec::with_capacity(m_ph);
        for j in 0..m_ph {
            let (from, to) = (phases[(j + m_ph - 1) % m_ph].motion, phases[j].motion);
            if from != to {
                let mut p = phases[j].start.rem_euclid(period);
                if period - p < EVENT_TOLERANCE {
                    p = 0.0;
                }
                events.push((p, from, to));
            }
        }
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        // counts are signed so that the events of one cluster may be applied in any order
        let force = |c: &[i64; 3]| friction_limit * (c[0] - c[1]) as f64 - n as f64 * loss;
        let step = |s: f64, e: f64, c: &[i64; 3]| ThrustStep {
            start: s,
            end: e,
            retracting: c[0].max(0) as usize,
            advancing: c[1].max(0) as usize,
            thrust: force(c),
        };
        let q0 = events.first().map_or(0.0, |e| e.0);
        // end of the first cluster: events closer than the tolerance are one event
        let mut k = 0;
        while k < events.len() && events[k].0 - q0 < EVENT_TOLERANCE {
            k += 1;
        }
        let q1 = events.get(k).map_or(q0 + period, |e| e.0);
        let mid = 0.5 * (q0 + q1);
        let mut c = [0i64; 3];
        for i in 0..n {
            c[slot(motion_in(phases, mid - i as f64 * period))] += 1;
        }
        let mut steps = Vec::with_capacity(events.len() + 2);
        let mut start = q0;
        while k < events.len() {
            let q = events[k].0;
            steps.push(step(start, q, &c));
            while k < events.len() && events[k].0 - q < EVENT_TOLERANCE {
                let (_, from, to) = events[k];
                c[slot(from)] -= 1;
                c[slot(to)] += 1;
                k += 1;
            }
            start = q;
        }
        // the last step runs to q0 + P: its part beyond P is the first step [0, q0)
        steps.push(step(start, period, &c));
        if q0 > 0.0 {
            steps.push(step(0.0, q0, &c));
            steps.rotate_right(1);
        }
        steps.retain(|s| s.end > s.start);
        let mean = steps
            .iter()
            .map(|s| s.thrust * (s.end - s.start))
            .sum::<f64>()
            / period;
        let var = steps
            .iter()
            .map(|s| (s.thrust - mean).powi(2) * (s.end - s.start))
            .sum::<f64>()
            / period;
        let min = steps.iter().map(|s| s.thrust).fold(f64::INFINITY, f64::min);
        let max = steps
            .iter()
            .map(|s| s.thrust)
            .fold(f64::NEG_INFINITY, f64::max);
        let range = |f: fn(&ThrustStep) -> usize| {
            (
                steps.iter().map(f).min().unwrap_or(0),
                steps.iter().map(f).max().unwrap_or(0),
            )
        };
        let retracting_range = range(|s| s.retracting);
        let advancing_range = range(|s| s.advancing);
        let peaks_per_rev = peaks_per_period(&steps) * n;
        IdealThrust {
            sliders: n,
            friction_limit,
            loss,
            period_steps: steps,
            mean,
            std: var.max(0.0).sqrt(),
            min,
            max,
            retracting_range,
            advancing_range,
            peaks_per_rev,
        }
    }

    /// Ripple as the coefficient of variation `std / mean` (the paper's measure); `None` when
    /// the mean is 0.
    pub fn ripple_cv(&self) -> Option<f64> {
        (self.mean != 0.0).then(|| self.std / self.mean.abs())
    }

    /// Peak-to-peak thrust, N.
    pub fn peak_to_peak(&self) -> f64 {
        self.max - self.min
    }

    /// The normalising force `n mu_k N`, N.
    pub fn scale(&self) -> f64 {
        self.sliders as f64 * self.friction_limit
    }

    /// The steps of one period `[0, 2π/n)`.
    pub fn period_steps(&self) -> &[ThrustStep] {
        &self.period_steps
    }

    /// The steps over a whole revolution `[0, 2π)`.
    pub fn steps(&self) -> Vec<ThrustStep> {
        let p = TAU / self.sliders as f64;
        (0..self.sliders)
            .flat_map(|k| {
                self.period_steps.iter().map(move |s| ThrustStep {
                    start: s.start + k as f64 * p,
                    end: s.end + k as f64 * p,
                    ..*s
                })
            })
            .collect()
    }

    /// The step at cam angle θ.
    pub fn at(&self, theta: f64) -> ThrustStep {
        let p = TAU / self.sliders as f64;
        let t = theta.rem_euclid(p);
        let i = self
            .period_steps
            .partition_point(|s| s.start <= t)
            .saturating_sub(1);
        self.period_steps[i]
    }

    /// Kinetic limit per slider, N.
    pub fn friction_limit(&self) -> f64 {
        self.friction_limit
    }

    /// Loss per slider, N.
    pub fn loss(&self) -> f64 {
        self.loss
    }
}

/// Local maxima of a cyclic step function, counting a plateau once.
fn peaks_per_period(steps: &[ThrustStep]) -> usize {
    let mut vals: Vec<f64> = Vec::with_capacity(steps.len());
    for s in steps {
        if vals.last() != Some(&s.thrust) {
            vals.push(s.thrust);
        }
    }
    while vals.len() > 1 && vals.first() == vals.last() {
        vals.pop();
    }
    let m = vals.len();
    if m < 2 {
        return 0;
    }
    (0..m)
        .filter(|&j| vals[j] > vals[(j + m - 1) % m] && vals[j] > vals[(j + 1) % m])
        .count()
}

/// The paper's smoothed force reversal `f(λ)`, with one documented shape.
///
/// At every motion boundary of a slider, its force moves from the old level (`+F_k`, `−F_k`
/// or 0) to the new one along a raised cosine `S(u) = (1 − cos πu)/2`, `u = (θ − θ_b) / W`,
/// over the window `W = λ L` where `L` is the angular length of the phase being entered:
/// `λ = 0` is the instant reversal of the ideal model, `λ = 1` spreads the reversal over the
/// whole new phase. The force lags the motion (the wall needs time to reverse the traction),
/// so the mean is lower than the ideal one by exactly `Σ_b (F_new − F_old) W_b / 2` per
/// slider per revolution (over 2π), which [`SmoothedThrust::exact_mean`] gives; the trace and
/// its spread are sampled. A phase that wraps through θ = 0 is taken as its two pieces (the
/// window of the piece after 0 uses that piece's length): exact for laws whose θ = 0 is a
/// motion boundary, as every oscar law's is; a polyline that starts mid-phase gets a slightly
/// shorter window there.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothedThrust {
    /// The smoothing parameter λ ∈ [0, 1].
    pub lambda: f64,
    /// Capsule thrust at `samples` equally spaced angles `2πj/samples`, N.
    pub trace: Vec<f64>,
    /// Exact cycle mean, N.
    pub exact_mean: f64,
    /// Sampled mean, N.
    pub mean: f64,
    /// Sampled standard deviation, N.
    pub std: f64,
    /// Sampled peak-to-peak, N.
    pub peak_to_peak: f64,
}

impl SmoothedThrust {
    /// Samples the smoothed capsule thrust at `n · ceil(samples / n)` angles.
    pub fn new(
        law: &CamLaw,
        sliders: usize,
        friction_limit: f64,
        loss: f64,
        lambda: f64,
        samples: usize,
    ) -> SmoothedThrust {
        let n = sliders.max(1);
        let lambda = lambda.clamp(0.0, 1.0);
        let phases = law.motion_phases();
        let per = samples.div_ceil(n).max(1);
        let m = per * n;
        let m_phases = phases.len();
        let level = |mo: Motion| friction_limit * mo.sign();
        // single-slider force at angle θ
        let single = |theta: f64| -> f64 {
            let t = theta.rem_euclid(TAU);
            let j = phases.partition_point(|p| p.start <= t).saturating_sub(1);
            let ph = phases[j];
            let prev = phases[(j + m_phases - 1) % m_phases];
            let (f_new, f_old) = (level(ph.motion), level(prev.motion));
            let w = lambda * (ph.end - ph.start);
            let u = if w > 0.0 { (t - ph.start) / w } else { 1.0 };
            let s = if u >= 1.0 {
                1.0
            } else {
                0.5 * (1.0 - (PI * u).cos())
            };
            f_old + (f_new - f_old) * s - loss
        };
        let f: Vec<f64> = (0..m).map(|j| single(TAU * j as f64 / m as f64)).collect();
        let trace: Vec<f64> = (0..m)
            .map(|j| (0..n).map(|i| f[(j + m - i * per) % m]).sum())
            .collect();
        let mean = trace.iter().sum::<f64>() / m as f64;
        let std = (trace.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m as f64).sqrt();
        let hi = trace.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = trace.iter().copied().fold(f64::INFINITY, f64::min);
        let sharp = n as f64 * (friction_limit * law.duty().asymmetry() - loss);
        let deficit: f64 = (0..m_phases)
            .map(|j| {
                let ph = phases[j];
                let prev = phases[(j + m_phases - 1) % m_phases];
                (level(ph.motion) - level(prev.motion)) * lambda * (ph.end - ph.start) / 2.0
            })
            .sum();
        SmoothedThrust {
            lambda,
            trace,
            exact_mean: sharp - n as f64 * deficit / TAU,
            mean,
            std,
            peak_to_peak: hi - lo,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use camdesign::{OscarParams, oscar, polyline};

    fn paper(k: u32, blend: f64) -> CamLaw {
        oscar(0.010, &OscarParams::paper(k, blend)).unwrap()
    }

    /// Brute force: thrust at `m` midpoints by direct look-up of every slider.
    fn sampled(law: &CamLaw, n: usize, fk: f64, loss: f64, m: usize) -> Vec<f64> {
        (0..m)
            .map(|j| {
                let th = TAU * (j as f64 + 0.5) / m as f64;
                (0..n)
                    .map(|i| fk * law.motion_at(th - camdesign::slider_phase(i, n)).sign() - loss)
                    .sum()
            })
            .collect()
    }

    #[test]
    fn ideal_mean_of_paper_k1() {
        let d = DutyFractions {
            retract: 0.91,
            advance: 0.09,
            dwell: 0.0,
        };
        assert!((ideal_mean_thrust(&d, 12, 0.14, 0.0) - 12.0 * 0.14 * 0.82).abs() < 1e-12);
        assert!(
            (ideal_mean_thrust(&d, 12, 0.14, 0.01) - 12.0 * (0.14 * 0.82 - 0.01)).abs() < 1e-12
        );
    }

    #[test]
    fn ideal_thrust_mean_matches_duty_formula() {
        for k in 1..=3 {
            for blend in [0.0, 0.0001] {
                let law = paper(k, blend);
                for n in [3usize, 5, 12, 13] {
                    let t = IdealThrust::new(&law, n, 0.14, 0.003);
                    let formula = ideal_mean_thrust(&law.duty(), n, 0.14, 0.003);
                    assert_relative_eq!(t.mean, formula, max_relative = 1e-12);
                }
            }
        }
    }

    #[test]
    fn ideal_thrust_paper_k1_has_12_peaks() {
        let law = paper(1, 0.0);
        let t = IdealThrust::new(&law, 12, 0.14, 0.0);
        assert_relative_eq!(t.mean, 12.0 * 0.14 * 0.824286, max_relative = 1e-12);
        assert_eq!(t.peaks_per_rev, 12);
        assert_eq!(t.retracting_range, (10, 11));
        assert!(t.ripple_cv().unwrap() > 0.0);
    }

    #[test]
    fn ideal_thrust_k1_distribution_closed_form() {
        // n = 12, r = 1 − a − w = 10.91 slider spacings: 11 retract for frac(12 r) of the time,
        // else 10; 2 advance for frac(12 a); 1 dwells for frac(12 w); the three cases tile.
        let (a, w) = (0.085, 0.005714);
        let r: f64 = 1.0 - a - w;
        let (f11, f_adv2, f_dw) = ((12.0 * r).fract(), (12.0 * a).fract(), (12.0 * w).fract());
        assert_relative_eq!(f11 + f_adv2 + f_dw, 1.0, epsilon = 1e-12);
        let levels = [(10.0 * 0.14, f11), (8.0 * 0.14, f_adv2), (9.0 * 0.14, f_dw)];
        let mean: f64 = levels.iter().map(|(v, p)| v * p).sum();
        let std = levels
            .iter()
            .map(|(v, p)| (v - mean).powi(2) * p)
            .sum::<f64>()
            .sqrt();
        let t = IdealThrust::new(&paper(1, 0.0), 12, 0.14, 0.0);
        assert_relative_eq!(t.mean, mean, max_relative = 1e-12);
        assert_relative_eq!(t.std, std, max_relative = 1e-9);
        assert_relative_eq!(t.peak_to_peak(), 2.0 * 0.14, max_relative = 1e-12);
        assert_eq!(t.advancing_range, (1, 2));
    }

    #[test]
    fn ideal_thrust_exact_agrees_with_dense_sampling() {
        for (k, blend, n) in [(1, 0.0, 12), (2, 0.0001, 12), (3, 0.0, 5), (3, 0.0002, 24)] {
            let law = paper(k, blend);
            let t = IdealThrust::new(&law, n, 0.14, 0.0);
            let m = 400_000;
            let s = sampled(&law, n, 0.14, 0.0, m);
            let mean = s.iter().sum::<f64>() / m as f64;
            let std = (s.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m as f64).sqrt();
            assert_relative_eq!(t.mean, mean, epsilon = 2e-4);
            assert_relative_eq!(t.std, std, epsilon = 2e-3);
            let (lo, hi) = s
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            assert_relative_eq!(t.min, lo, epsilon = 1e-12);
            assert_relative_eq!(t.max, hi, epsilon = 1e-12);
            // the step function itself agrees at the samples
            for j in (0..m).step_by(997) {
                let th = TAU * (j as f64 + 0.5) / m as f64;
                assert_relative_eq!(t.at(th).thrust, s[j], epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn ideal_thrust_mean_independent_of_n_and_k_at_fixed_asymmetry() {
        // same Δd for k = 1, 2, 3: a and w scale with 1/k
        let means: Vec<f64> = (1..=3u32)
            .flat_map(|k| {
                let law = oscar(
                    0.01,
                    &OscarParams {
                        jumps: k,
                        stroke: 0.01,
                        advance_fraction: 0.1 / k as f64,
                        dwell_fraction: 0.02 / k as f64,
                        blend: 0.0,
                        rise_law: camdesign::MotionLaw::Line,
                        fall_law: camdesign::MotionLaw::Line,
                    },
                )
                .unwrap();
                [4usize, 12, 17].map(|n| IdealThrust::new(&law, n, 0.14, 0.0).mean / n as f64)
            })
            .collect();
        for m in &means {
            assert_relative_eq!(*m, 0.14 * (1.0 - 0.2 - 0.02), max_relative = 1e-12);
        }
    }

    #[test]
    fn ideal_thrust_steps_cover_the_revolution() {
        let t = IdealThrust::new(&paper(3, 0.0001), 12, 0.14, 0.0);
        let steps = t.steps();
        assert_eq!(steps[0].start, 0.0);
        assert_relative_eq!(steps.last().unwrap().end, TAU, epsilon = 1e-12);
        for w in steps.windows(2) {
            assert_relative_eq!(w[0].end, w[1].start, epsilon = 1e-12);
        }
    }

    #[test]
    fn ideal_thrust_constant_when_slider_phases_tile() {
        // n = 10 sliders on a law whose advance is exactly one slider spacing and no dwell:
        // exactly one slider advances at every instant
        let law = polyline(0.01, &[(0.0, 0.0), (TAU * 0.9, 0.01)], &[0.0, 0.0]).unwrap();
        let t = IdealThrust::new(&law, 10, 0.14, 0.0);
        assert_eq!(t.retracting_range, (9, 9));
        assert_eq!(t.advancing_range, (1, 1));
        assert_eq!(t.peaks_per_rev, 0);
        assert!(t.std < 1e-12);
        assert_relative_eq!(t.mean, 0.14 * 8.0, max_relative = 1e-12);
    }

    #[test]
    fn smoothed_thrust_reduces_to_sharp_and_mean_is_exact() {
        let law = paper(1, 0.0);
        let sharp = IdealThrust::new(&law, 12, 0.14, 0.0);
        let s0 = SmoothedThrust::new(&law, 12, 0.14, 0.0, 0.0, 120_000);
        assert_relative_eq!(s0.exact_mean, sharp.mean, max_relative = 1e-12);
        assert_relative_eq!(s0.mean, sharp.mean, epsilon = 1e-3);
        for lambda in [0.2, 0.6, 1.0] {
            let s = SmoothedThrust::new(&law, 12, 0.14, 0.0, lambda, 240_000);
            assert_relative_eq!(s.mean, s.exact_mean, epsilon = 1e-4);
            assert!(s.exact_mean < sharp.mean);
        }
    }
}
