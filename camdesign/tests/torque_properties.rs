//! Property tests of the exact torque figures on random oscar laws — filleted lines, or (half
//! of them) rises and falls of random motion laws (smooth pieces, sharp where one meets a
//! sloped line) — half of them with falls steeper than 85° at the inner contact radius:
//! - the extremes (min, max, peak without assist, separation margin) against a brute force of
//!   10⁶ samples per revolution refined by golden-section search around the best samples;
//! - the mean, assist energy and work per revolution against the test's own quadrature (Gauss–
//!   Legendre on panels graded towards each arc's steep end, in the arc angle) and, without
//!   tip friction, against the closed form `n F · TV(h) / 2π`;
//! - the rms of one slider against the test's own quadrature, of all against the 10⁶-sample
//!   midpoint rule.

use std::f64::consts::{FRAC_PI_2, TAU};

use camdesign::{
    Bend, CamLaw, ContactState, DriveModel, LiftCurve, MotionLaw, OscarParams, Segment,
    SliderLoads, oscar, slider_phase,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Samples per revolution of the brute force.
const BRUTE: usize = 1_000_000;
/// Relative agreement asked of the extremes (the library proves 2e-10).
const EXTREME_REL: f64 = 1e-9;

/// A random capsule: the law and what loads it.
#[derive(Debug, Clone)]
struct Case {
    law: CamLaw,
    jumps: u32,
    sliders: usize,
    loads: SliderLoads,
    bearing: f64,
    inner: f64,
    omega: f64,
}

impl Case {
    fn model(&self) -> Option<DriveModel<'_>> {
        DriveModel::new(
            &self.law,
            self.sliders,
            self.loads,
            self.bearing,
            self.inner,
        )
        .ok()
    }
}

prop_compose! {
    /// A filleted oscar law; when `steep`, its fall is 85.5°–89.5° steep at the inner radius.
    fn law_strategy(only_smooth: bool)(
        jumps in 1u32..=4,
        r_p in 0.006f64..0.012,
        inner_ratio in 0.6f64..0.95,
        stroke in 0.003f64..0.010,
        steep in any::<bool>(),
        fall_deg in 85.5f64..89.5,
        advance_share in 0.1f64..0.5,
        dwell_share in 0.0f64..0.15,
        blend in 0.000_02f64..0.000_5,
        smooth in any::<bool>(),
        rise_pick in 0usize..7,
        fall_pick in 0usize..7,
    ) -> Option<(CamLaw, u32, f64)> {
        let inner = inner_ratio * r_p;
        let period = 1.0 / jumps as f64;
        let smooth = smooth || only_smooth;
        let (rise_law, fall_law) = if smooth {
            (MotionLaw::ALL[rise_pick], MotionLaw::ALL[fall_pick])
        } else {
            (MotionLaw::Line, MotionLaw::Line)
        };
        let advance = if steep {
            let slope = fall_deg.to_radians().tan() * r_p / inner;
            fall_law.peak_velocity() * stroke / slope / (TAU * r_p)
        } else {
            advance_share * period
        };
        let dwell = dwell_share * period;
        if period - advance - dwell < 0.1 * period {
            return None;
        }
        let params = OscarParams {
            jumps,
            stroke,
            advance_fraction: advance,
            dwell_fraction: dwell,
            blend,
            rise_law,
            fall_law,
        };
        // a smooth piece tighter than the blend (or a fillet that does not fit next to one):
        // the same law with sharp slope corners
        let law = oscar(r_p, &params)
            .or_else(|_| if smooth { oscar(r_p, &OscarParams { blend: 0.0, ..params }) } else { Err(camdesign::LawError::Empty) })
            .ok()?;
        Some((law, jumps, inner))
    }
}

prop_compose! {
    fn case_strategy(only_smooth: bool)(
        law in law_strategy(only_smooth),
        sliders in 2usize..=13,
        heavy in any::<bool>(),
        mass in 0.000_2f64..0.003,
        spring_rate in 1000.0f64..8000.0,
        preload in 0.5f64..5.0,
        wall in 0.0f64..0.3,
        guide in 0.0f64..0.05,
        rough in any::<bool>(),
        mu in 0.02f64..0.3,
        bearing in 0.0f64..0.005,
        omega in 0.3f64..10.0,
    ) -> Option<Case> {
        let (law, jumps, inner) = law?;
        Some(Case {
            law,
            jumps,
            sliders,
            loads: SliderLoads {
                mass: if heavy { mass } else { 0.0 },
                spring_rate,
                preload,
                wall_friction: wall,
                guide_friction: guide,
                contact_friction: if rough { mu } else { 0.0 },
            },
            bearing,
            inner,
            omega,
        })
    }
}

/// Slider 0's states at `θ_j = 2πj/m`, `m` a multiple of `n`.
fn single(model: &DriveModel<'_>, omega: f64, m: usize) -> Vec<ContactState> {
    (0..m)
        .map(|j| model.slider_state(TAU * j as f64 / m as f64, omega))
        .collect()
}

/// `bearing + Σ_i g(slider i)` at every sample (slider `i` is slider 0 shifted by `2πi/n`).
fn totals(
    one: &[ContactState],
    n: usize,
    bearing: f64,
    g: impl Fn(&ContactState) -> f64,
) -> Vec<f64> {
    let m = one.len();
    let per = m / n;
    let vals: Vec<f64> = one.iter().map(g).collect();
    let mut out = vec![bearing; m];
    for i in 0..n {
        let shift = i * per;
        for (j, o) in out.iter_mut().enumerate() {
            *o += vals[(j + m - shift) % m];
        }
    }
    out
}

/// The largest of `g`: the best samples that are local maxima, each refined by golden-section
/// search over one sample spacing either side.
fn brute_max(samples: &[f64], g: &dyn Fn(f64) -> f64) -> f64 {
    let m = samples.len();
    let w = TAU / m as f64;
    let mut peaks: Vec<usize> = (0..m)
        .filter(|&j| samples[j] >= samples[(j + m - 1) % m] && samples[j] >= samples[(j + 1) % m])
        .collect();
    peaks.sort_by(|&a, &b| samples[b].total_cmp(&samples[a]));
    let mut best = f64::NEG_INFINITY;
    for &j in peaks.iter().take(6) {
        let t = TAU * j as f64 / m as f64;
        let (mut lo, mut hi) = (t - w, t + w);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        let (mut f1, mut f2) = (g(x1), g(x2));
        for _ in 0..70 {
            if f1 < f2 {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + phi * (hi - lo);
                f2 = g(x2);
            } else {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - phi * (hi - lo);
                f1 = g(x1);
            }
            best = best.max(f1).max(f2);
        }
        best = best.max(samples[j]);
    }
    best
}

/// What a search in θ can resolve of `g` near `theta` where it reaches `value`: the largest
/// change over 8 ulps of θ either side (where `g` is steep, doubles cannot place θ closer).
fn resolution(g: &dyn Fn(f64) -> f64, theta: f64, value: f64) -> f64 {
    let ulp = f64::EPSILON * theta.abs().max(1.0);
    (-8..=8)
        .map(|k| (g(theta + k as f64 * ulp) - value).abs())
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max)
}

/// Motor torque at θ from the public per-slider state, optionally clipped at 0 per slider.
fn motor(model: &DriveModel<'_>, case: &Case, theta: f64, clip: bool) -> f64 {
    let n = case.sliders;
    case.bearing
        + (0..n)
            .map(|i| {
                let t = model
                    .slider_state(theta - slider_phase(i, n), case.omega)
                    .torque;
                if clip { t.max(0.0) } else { t }
            })
            .sum::<f64>()
}

fn check_extremes(case: &Case) -> Result<(), TestCaseError> {
    let model = case.model();
    prop_assume!(model.is_some(), "the cam self-locks");
    let model = model.expect("assumed");
    let n = case.sliders;
    let m = BRUTE.div_ceil(n) * n;
    let one = single(&model, case.omega, m);
    let ex = model.torque_extremes(case.omega);
    let all = totals(&one, n, case.bearing, |s| s.torque);
    let clipped = totals(&one, n, case.bearing, |s| s.torque.max(0.0));
    let scale = all.iter().fold(0.0f64, |a, t| a.max(t.abs())).max(1e-9);
    let floor = 1e-12 * scale;
    let max = brute_max(&all, &|t| motor(&model, case, t, false));
    let neg: Vec<f64> = all.iter().map(|t| -t).collect();
    let min = -brute_max(&neg, &|t| -motor(&model, case, t, false));
    let peak = brute_max(&clipped, &|t| motor(&model, case, t, true));
    for (name, exact, brute) in [
        ("max", ex.max, max),
        ("min", ex.min, min),
        ("peak without assist", ex.peak_without_assist, peak),
    ] {
        let (sign, b) = if name == "min" {
            (-1.0, -brute)
        } else {
            (1.0, brute)
        };
        let v = sign * exact.value;
        // nothing the brute force finds beats the proven bound
        prop_assert!(
            b <= v + exact.gap + floor,
            "{name}: brute {brute} beyond exact {} + gap {}",
            exact.value,
            exact.gap
        );
        // and the exact figure is attained: the refined brute force reaches it (up to what a
        // search in θ can resolve: the change of the torque over a few ulps of θ there)
        let clip = name == "peak without assist";
        let resolution = resolution(
            &|t| motor(&model, case, t, clip),
            exact.at_theta,
            exact.value,
        );
        prop_assert!(
            v - b <= EXTREME_REL * v.abs() + floor + resolution,
            "{name}: exact {} vs brute {brute} ({:e} rel)",
            exact.value,
            (v - b) / v.abs()
        );
        prop_assert!(exact.gap <= 2e-10 * v.abs() + 1e-14 * scale + floor);
        prop_assert!((0.0..TAU).contains(&exact.at_theta));
        // its angle gives it (or, at a jump of the torque, approaches it from one side: a few
        // ulps and up to 1e-13 rad away)
        let th = exact.at_theta;
        let mut offsets = vec![0.0, 1e-13, -1e-13, 1e-12, -1e-12];
        for k in 1..=4 {
            let ulp = f64::EPSILON * th.abs().max(1.0) * k as f64;
            offsets.extend([ulp, -ulp]);
        }
        let closest = offsets
            .iter()
            .map(|d| (motor(&model, case, th + d, clip) - exact.value).abs())
            .fold(f64::INFINITY, f64::min);
        prop_assert!(
            closest <= 1e-6 * exact.value.abs() + floor,
            "{name} at {th}: {} vs {}",
            motor(&model, case, th, clip),
            exact.value
        );
    }
    // separation: the smallest force balance of one slider
    let sep = model.separation(case.omega);
    let bal: Vec<f64> = one.iter().map(|s| -s.balance).collect();
    let brute = -brute_max(&bal, &|t| -model.slider_state(t, case.omega).balance);
    let bscale = bal.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    prop_assert!(
        brute >= sep.min_margin - 1e-12 * bscale,
        "{brute} < {}",
        sep.min_margin
    );
    let resolution = resolution(
        &|t| model.slider_state(t, case.omega).balance,
        sep.at_theta,
        sep.min_margin,
    );
    prop_assert!(
        brute - sep.min_margin <= EXTREME_REL * sep.min_margin.abs() + 1e-12 * bscale + resolution,
        "separation: exact {} vs brute {brute}",
        sep.min_margin
    );
    Ok(())
}

/// 8-point Gauss–Legendre nodes and weights on [−1, 1] (positive half).
const GL8_X: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL8_W: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_3,
];

fn gl8(a: f64, b: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    (0..4)
        .map(|k| GL8_W[k] * (f(c - h * GL8_X[k]) + f(c + h * GL8_X[k])))
        .sum::<f64>()
        * h
}

/// One slider's torque at `s` of segment `g`, with the motion given by `dir` (the sign of the
/// velocity: the test's own model, DESIGN.md §4).
fn slider_torque(case: &Case, g: &Segment, s: f64, dir: f64) -> f64 {
    let l = &case.loads;
    let r = case.law.pitch_radius();
    let (h, d1, d2) = (g.h(s), g.dh(s), g.d2h(s));
    let b = l.preload
        + l.spring_rate * h
        + (l.wall_friction + l.guide_friction) * dir
        + l.mass * case.omega * case.omega * r * r * d2;
    let mu = l.contact_friction;
    r * b.max(0.0) * (d1 + mu) / (1.0 - mu * d1)
}

/// `∫ φ(τ) dθ` of one slider over every piece of its law, by the test's own quadrature:
/// lines in one 8-point rule (exact: `τ` is linear there, `φ` at most quadratic); arcs split at
/// the apex and where `h' = −μ`, each part in `t = ln(π/2 − |α|)` on 48 uniform panels
/// (panels graded towards the steep end in `α`).
fn own_pieces(case: &Case, phi: &dyn Fn(f64) -> f64) -> Vec<f64> {
    let r = case.law.pitch_radius();
    let mu = case.loads.contact_friction;
    let mut out = Vec::new();
    for g in case.law.segments() {
        match g {
            Segment::Smooth(p) => {
                // cut at the knots, the steepest point and where h' = −μ (bisection on each
                // monotone half of h'), then 64 panels per part
                let q = &p.piece;
                let len = q.s1 - q.s0;
                let mut cuts = vec![p.s0, p.s1, q.s0 + 0.5 * len];
                cuts.extend(q.law.knots().iter().map(|u| q.s0 + u * len));
                for (lo, hi) in [(q.s0, q.s0 + 0.5 * len), (q.s0 + 0.5 * len, q.s1)] {
                    let f = |s: f64| q.dh(s) + mu;
                    if f(lo) * f(hi) < 0.0 {
                        let (mut a, mut b) = (lo, hi);
                        for _ in 0..100 {
                            let m = 0.5 * (a + b);
                            if f(m) * f(a) > 0.0 { a = m } else { b = m }
                        }
                        cuts.push(0.5 * (a + b));
                    }
                }
                cuts.retain(|&c| c >= p.s0 && c <= p.s1);
                cuts.sort_by(f64::total_cmp);
                let dir = q.rise().signum();
                for w in cuts.windows(2) {
                    let panels = 64;
                    let dw = (w[1] - w[0]) / panels as f64;
                    let v: f64 = (0..panels)
                        .map(|k| {
                            let a = w[0] + k as f64 * dw;
                            gl8(a, a + dw, &|s| phi(slider_torque(case, g, s, dir)))
                        })
                        .sum();
                    out.push(v / r);
                }
            }
            Segment::Line(l) => {
                let m = l.slope();
                let dir = if m.abs() <= camdesign::FLAT_SLOPE {
                    0.0
                } else {
                    m.signum()
                };
                out.push(gl8(l.s0, l.s1, &|s| phi(slider_torque(case, g, s, dir))) / r);
            }
            Segment::Arc(a) => {
                let sigma = if a.bend == Bend::Convex { 1.0 } else { -1.0 };
                let mut cuts = vec![a.s0, a.s1];
                for c in [a.cs, a.cs + sigma * mu * a.radius / (1.0 + mu * mu).sqrt()] {
                    if c > a.s0 && c < a.s1 {
                        cuts.push(c);
                    }
                }
                cuts.sort_by(f64::total_cmp);
                for w in cuts.windows(2) {
                    let mid = 0.5 * (w[0] + w[1]);
                    let dir = g.dh(mid).signum();
                    let alpha = |s: f64| ((s - a.cs) / a.radius).clamp(-1.0, 1.0).asin();
                    let (a0, a1) = (alpha(w[0]), alpha(w[1]));
                    // one side of the apex: |α| runs over [lo, hi] with the sign `side`
                    let side = if a0 + a1 >= 0.0 { 1.0 } else { -1.0 };
                    let (lo, hi) = (a0.abs().min(a1.abs()), a0.abs().max(a1.abs()));
                    let (t_hi, t_lo) = ((FRAC_PI_2 - lo).ln(), (FRAC_PI_2 - hi).ln());
                    let panels = 48;
                    let dt = (t_hi - t_lo) / panels as f64;
                    let f = |t: f64| {
                        let d = t.exp();
                        let al = side * (FRAC_PI_2 - d);
                        let s = (a.cs + a.radius * al.sin()).clamp(w[0], w[1]);
                        // ds = R cos α dα, |dα| = d dt
                        phi(slider_torque(case, g, s, dir)) * a.radius * al.cos() * d
                    };
                    let v: f64 = (0..panels)
                        .map(|p| gl8(t_lo + p as f64 * dt, t_lo + (p + 1) as f64 * dt, &f))
                        .sum();
                    out.push(v / r);
                }
            }
        }
    }
    out
}

/// `∫ τ dθ` of one slider over the revolution and the part where `τ < 0` (each piece has one
/// sign of `τ`).
fn own_work(case: &Case) -> (f64, f64) {
    let w = own_pieces(case, &|t| t);
    (w.iter().sum(), w.iter().map(|x| (-x).max(0.0)).sum())
}

/// Lowest and highest lift, from the segments' ends and the apexes inside their spans.
fn lift_range(law: &CamLaw) -> (f64, f64) {
    let mut pts = Vec::new();
    for g in law.segments() {
        pts.push(g.h(g.start()));
        pts.push(g.h(g.end()));
        if let Segment::Arc(a) = g
            && a.cs > a.s0
            && a.cs < a.s1
        {
            pts.push(g.h(a.cs));
        }
    }
    pts.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &h| {
            (lo.min(h), hi.max(h))
        })
}

fn check_integrals(case: &Case) -> Result<(), TestCaseError> {
    let model = case.model();
    prop_assume!(model.is_some(), "the cam self-locks");
    let model = model.expect("assumed");
    // the closed forms and the test's quadrature assume contact everywhere
    prop_assume!(model.separation(case.omega).min_margin > 0.0);
    let n = case.sliders as f64;
    let rep = model.torque_report(case.omega, 360);
    let t = &rep.series;
    let (w1, a1) = own_work(case);
    let work = n * w1 + case.bearing * TAU;
    let l = &case.loads;
    let friction = l.wall_friction + l.guide_friction;
    let tv = 2.0 * case.jumps as f64 * case.law.stroke();
    // gross scale of the work: what the springs swing per revolution
    let gross = n * (l.preload + l.spring_rate * case.law.stroke() + friction) * tv + work.abs();
    prop_assert!(
        (t.work_per_rev - work).abs() <= 1e-11 * gross,
        "work {} vs own quadrature {work} ({:e} of gross)",
        t.work_per_rev,
        (t.work_per_rev - work).abs() / gross
    );
    prop_assert!((t.mean - t.work_per_rev / TAU).abs() <= 1e-15 * gross);
    prop_assert!(
        (t.assist_energy - n * a1).abs() <= 1e-11 * gross,
        "assist {} vs {}",
        t.assist_energy,
        n * a1
    );
    prop_assert!(
        rep.work_error <= 1e-12 * gross,
        "estimate {}",
        rep.work_error
    );
    if l.contact_friction == 0.0 {
        // only the wall and guide friction do net work; each fall returns
        // (F0 − F)(h_max − h_min) + k (h_max² − h_min²)/2 per slider
        let exact = n * friction * tv + case.bearing * TAU;
        prop_assert!(
            (t.work_per_rev - exact).abs() <= 1e-12 * gross,
            "work {} vs closed form {exact}",
            t.work_per_rev
        );
        let (lo, hi) = lift_range(&case.law);
        let fall = (l.preload - friction) * (hi - lo) + 0.5 * l.spring_rate * (hi * hi - lo * lo);
        let assist = n * case.jumps as f64 * fall;
        prop_assert!(
            (t.assist_energy - assist).abs() <= 1e-12 * gross,
            "assist {} vs closed form {assist}",
            t.assist_energy
        );
    }
    // rms of one slider alone against the test's own quadrature of (bearing + τ)²
    let single = DriveModel::new(&case.law, 1, case.loads, case.bearing, case.inner)
        .expect("the same loads and law");
    let one = single.torque_report(case.omega, 12);
    let square: f64 = own_pieces(case, &|t| (case.bearing + t).powi(2))
        .iter()
        .sum();
    let exact = one.series.rms.powi(2) * TAU;
    prop_assert!(
        (exact - square).abs() <= 1e-11 * square,
        "∫T² of one slider {exact} vs own quadrature {square}"
    );
    prop_assert!(one.square_error <= 1e-12 * square);
    // and of every slider against the midpoint rule of 10⁶ samples (a sanity check: near the
    // steep ends of small fillets the torque changes over less than a sample, and the friction
    // and inertial jumps leave O(h))
    let m = BRUTE.div_ceil(case.sliders) * case.sliders;
    let states: Vec<ContactState> = (0..m)
        .map(|j| model.slider_state(TAU * (j as f64 + 0.5) / m as f64, case.omega))
        .collect();
    let all = totals(&states, case.sliders, case.bearing, |s| s.torque);
    let rms = (all.iter().map(|x| x * x).sum::<f64>() / m as f64).sqrt();
    prop_assert!(
        (t.rms - rms).abs() <= 1e-3 * rms,
        "rms {} vs sampled {rms}",
        t.rms
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    #[test]
    fn extremes_match_a_refined_brute_force(case in case_strategy(false)) {
        prop_assume!(case.is_some());
        check_extremes(&case.unwrap())?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn integrals_match_closed_forms_and_own_quadrature(case in case_strategy(false)) {
        prop_assume!(case.is_some());
        check_integrals(&case.unwrap())?;
    }
}

/// The speed limit of a law without corners: contact holds just below it and is lost just
/// above it (the smallest balance over a smooth piece is a certified minimum at each speed).
fn check_speed_limit(case: &Case) -> Result<(), TestCaseError> {
    let model = case.model();
    prop_assume!(model.is_some(), "the cam self-locks");
    let model = model.expect("assumed");
    prop_assume!(case.law.corners().is_empty() && case.loads.mass > 0.0);
    let sep = model.separation(case.omega);
    if let Some(w) = sep.max_safe_omega {
        prop_assume!(w > 0.0);
        let below = model.separation(w * (1.0 - 1e-6)).min_margin;
        let above = model.separation(w * (1.0 + 1e-4)).min_margin;
        prop_assert!(below >= -1e-9, "margin {below} just below the limit {w}");
        prop_assert!(above < 0.0, "margin {above} just above the limit {w}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn smooth_extremes_match_a_refined_brute_force(case in case_strategy(true)) {
        prop_assume!(case.is_some());
        check_extremes(&case.unwrap())?;
    }

    #[test]
    fn smooth_integrals_match_own_quadrature(case in case_strategy(true)) {
        prop_assume!(case.is_some());
        check_integrals(&case.unwrap())?;
    }

    #[test]
    fn smooth_speed_limit_is_where_contact_is_lost(case in case_strategy(true)) {
        prop_assume!(case.is_some());
        check_speed_limit(&case.unwrap())?;
    }
}
