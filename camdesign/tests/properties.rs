//! Property tests of exact cam laws: closure, C0/C1 joints, duty, periodicity, mean lift, surface.

use std::f64::consts::TAU;

use camdesign::{CamLaw, FLAT_SLOPE, LawError, LiftCurve, OscarParams, Segment, oscar, polyline};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// C0 tolerance of a joint, m.
const C0_TOL: f64 = 1e-9;
/// Tolerance on where consecutive segments meet along `s`, m.
const JOINT_S_TOL: f64 = 1e-12;
/// C1 tolerance where an arc is involved, rad of slope angle.
const C1_TOL: f64 = 1e-9;
/// Midpoint samples per revolution for the duty check (its sampling error is at most half a
/// sample per class change, < 25 changes here: < 6.3e-5).
const DENSE: usize = 200_000;
/// Midpoint samples per revolution for the mean-lift and extreme checks (their tolerances
/// scale with the sample spacing).
const DENSE_LIGHT: usize = 100_000;
/// Allowed gap between exact and sampled duty fractions.
const DUTY_SAMPLING_TOL: f64 = 1e-4;

type TestResult = Result<(), TestCaseError>;

// ---------------------------------------------------------------------------------------------
// Geometry the tests compute on their own (independent of the library's builders).
// ---------------------------------------------------------------------------------------------

/// Corner points of a closed polyline in the developed plane, with `(2π r_p, h_0)` implied.
fn points(r_p: f64, corners: &[(f64, f64)]) -> Vec<(f64, f64)> {
    corners.iter().map(|&(t, h)| (t * r_p, h)).collect()
}

/// For every corner `i`: `tan(|turn_i| / 2)` (tangent length per unit fillet radius), and
/// for every line `i` (corner `i` → corner `i + 1`, wrapping) its length.
fn corner_geometry(r_p: f64, corners: &[(f64, f64)]) -> (Vec<f64>, Vec<f64>) {
    let pts = points(r_p, corners);
    let m = pts.len();
    let period = TAU * r_p;
    let at = |i: isize| {
        let k = i.rem_euclid(m as isize) as usize;
        let wraps = i.div_euclid(m as isize) as f64;
        (pts[k].0 + wraps * period, pts[k].1)
    };
    let dir = |a: (f64, f64), b: (f64, f64)| {
        let (ds, dh) = (b.0 - a.0, b.1 - a.1);
        let l = ds.hypot(dh);
        (ds / l, dh / l, l)
    };
    let mut tau = Vec::with_capacity(m);
    let mut len = Vec::with_capacity(m);
    for i in 0..m as isize {
        let (ax, ay, _) = dir(at(i - 1), at(i));
        let (bx, by, l) = dir(at(i), at(i + 1));
        let turn = (ax * by - ay * bx).atan2(ax * bx + ay * by);
        tau.push((0.5 * turn.abs()).tan());
        len.push(l);
    }
    (tau, len)
}

/// Largest single blend radius that fits at every corner of a closed polyline:
/// `min_i l_i / (τ_i + τ_{i+1})`.
fn max_uniform_blend(r_p: f64, corners: &[(f64, f64)]) -> f64 {
    let (tau, len) = corner_geometry(r_p, corners);
    let m = tau.len();
    (0..m)
        .map(|i| len[i] / (tau[i] + tau[(i + 1) % m]))
        .fold(f64::INFINITY, f64::min)
}

/// The sharp OSCAR corners straight from the family's definition (DESIGN.md §2).
fn oscar_corners(p: &OscarParams) -> Vec<(f64, f64)> {
    let k = f64::from(p.jumps);
    let (a, w) = (p.advance_fraction, p.dwell_fraction);
    let mut c = Vec::new();
    for j in 0..p.jumps {
        let j = f64::from(j);
        c.push((TAU * j / k, 0.0));
        c.push((TAU * (j / k + 1.0 / k - a - w), p.stroke));
        if w > 0.0 {
            c.push((TAU * (j / k + 1.0 / k - w), 0.0));
        }
    }
    c
}

// ---------------------------------------------------------------------------------------------
// Strategies.
// ---------------------------------------------------------------------------------------------

#[derive(Debug, Clone)]
struct OscarCase {
    r_p: f64,
    params: OscarParams,
    /// `blend / (largest blend that fits)`.
    fill: f64,
}

/// OSCAR parameters with `a + w ≤ 0.9 / k`, and the blend the fraction `fill` of the largest
/// blend that fits.
fn oscar_case_with(fill: impl Strategy<Value = f64>) -> impl Strategy<Value = OscarCase> {
    (
        1u32..=6,
        0.005f64..0.02,
        0.001f64..0.02,
        0.02f64..0.6,
        prop::option::weighted(0.8, 0.005f64..0.3),
        fill,
    )
        .prop_map(|(jumps, r_p, stroke, fa, fw, fill)| {
            let per = 1.0 / f64::from(jumps);
            let mut params = OscarParams {
                jumps,
                stroke,
                advance_fraction: fa * per,
                dwell_fraction: fw.unwrap_or(0.0) * per,
                blend: 0.0,
                rise_law: camdesign::MotionLaw::Line,
                fall_law: camdesign::MotionLaw::Line,
            };
            params.blend = fill * max_uniform_blend(r_p, &oscar_corners(&params));
            OscarCase { r_p, params, fill }
        })
}

/// OSCAR laws whose blend always fits (`fill ≤ 0.98`), 20 % of them sharp.
fn oscar_case() -> impl Strategy<Value = OscarCase> {
    oscar_case_with(prop_oneof![1 => Just(0.0), 4 => 0.0f64..0.98])
}

/// Sharp OSCAR laws (blend 0).
fn sharp_oscar_case() -> impl Strategy<Value = OscarCase> {
    oscar_case_with(Just(0.0))
}

/// OSCAR laws with every corner filleted, and a tip radius below the blend.
fn blended_oscar_with_tip() -> impl Strategy<Value = (OscarCase, f64)> {
    (oscar_case_with(0.05f64..0.98), 0.05f64..0.95)
        .prop_map(|(c, v)| (c.clone(), v * c.params.blend))
}

/// Builds an OSCAR law whose blend fits: any error is a failure.
fn oscar_law(c: &OscarCase) -> Result<CamLaw, TestCaseError> {
    oscar(c.r_p, &c.params).map_err(|e| TestCaseError::fail(format!("oscar refused {c:?}: {e}")))
}

#[derive(Debug, Clone)]
struct PolyCase {
    r_p: f64,
    corners: Vec<(f64, f64)>,
    fillets: Vec<f64>,
}

/// 3..=12 corners, θ strictly increasing from 0, h in [0, 15 mm) with repeats (so flat
/// lines occur), 30 % sharp corners, the others a fillet that uses at most 95 % of half of
/// each adjacent line (so it always fits).
fn poly_case() -> impl Strategy<Value = PolyCase> {
    (3usize..=12)
        .prop_flat_map(|m| {
            (
                0.005f64..0.02,
                prop::collection::vec(0.2f64..1.0, m),
                prop::collection::vec(prop::option::weighted(0.75, 0.0f64..0.015), m),
                prop::collection::vec(prop::option::weighted(0.7, 0.0f64..0.95), m),
            )
        })
        .prop_map(|(r_p, gaps, hs, us)| {
            let total: f64 = gaps.iter().sum();
            let mut corners = Vec::with_capacity(gaps.len());
            let mut acc = 0.0;
            let mut h_prev = 0.0;
            for (g, h) in gaps.iter().zip(&hs) {
                let h = h.unwrap_or(h_prev);
                corners.push((TAU * acc / total, h));
                acc += g;
                h_prev = h;
            }
            let (tau, len) = corner_geometry(r_p, &corners);
            let m = corners.len();
            let fillets = (0..m)
                .map(|i| match us[i] {
                    None => 0.0,
                    Some(u) => {
                        let room = len[(i + m - 1) % m].min(len[i]);
                        if tau[i] > 0.0 {
                            (u * 0.5 * room / tau[i]).min(0.05)
                        } else {
                            u * 1e-3
                        }
                    }
                })
                .collect();
            PolyCase {
                r_p,
                corners,
                fillets,
            }
        })
}

fn poly_law(c: &PolyCase) -> Result<CamLaw, TestCaseError> {
    polyline(c.r_p, &c.corners, &c.fillets)
        .map_err(|e| TestCaseError::fail(format!("polyline refused {c:?}: {e}")))
}

// ---------------------------------------------------------------------------------------------
// Checks shared by both law families.
// ---------------------------------------------------------------------------------------------

/// Closure, C0 at every joint (wrap included), C1 wherever an arc meets a neighbour, and the
/// recorded corners are exactly the kinked line–line joints.
fn check_chain(law: &CamLaw) -> TestResult {
    let segs = law.segments();
    let n = segs.len();
    prop_assert!(n > 0);
    prop_assert!(
        segs[0].start().abs() <= JOINT_S_TOL,
        "chain starts at s = {}",
        segs[0].start()
    );
    prop_assert!(
        (segs[n - 1].end() - law.period()).abs() <= JOINT_S_TOL,
        "chain ends at s = {}, period {}",
        segs[n - 1].end(),
        law.period()
    );
    let mut kinks = Vec::new();
    for j in 0..n {
        let prev = &segs[(j + n - 1) % n];
        let cur = &segs[j];
        prop_assert!(
            cur.length() > 0.0,
            "segment {j} has length {}",
            cur.length()
        );
        if j > 0 {
            prop_assert!(
                (cur.start() - prev.end()).abs() <= JOINT_S_TOL,
                "joint {j}: end {} vs start {}",
                prev.end(),
                cur.start()
            );
        }
        let jump = cur.h_start() - prev.h_end();
        prop_assert!(jump.abs() <= C0_TOL, "joint {j}: lift jumps by {jump}");
        let kink = cur.dh(cur.start()).atan() - prev.dh(prev.end()).atan();
        let arc = matches!(cur, Segment::Arc(_)) || matches!(prev, Segment::Arc(_));
        if arc {
            prop_assert!(kink.abs() <= C1_TOL, "joint {j}: arc kinks by {kink} rad");
        } else if kink.abs() > C1_TOL {
            kinks.push(j);
        }
        // the law's own evaluation is continuous across the joint
        let t = law.theta_of(cur.start());
        let (below, above) = (law.h(t - 1e-13), law.h(t + 1e-13));
        prop_assert!(
            (below - above).abs() <= C0_TOL,
            "joint {j}: h = {below} just below, {above} just above"
        );
    }
    let wrap = law.h(0.0) - law.h(TAU - 1e-13);
    prop_assert!(wrap.abs() <= C0_TOL, "wrap joint: h jumps by {wrap}");
    let recorded: Vec<usize> = law.corners().iter().map(|c| c.joint).collect();
    prop_assert_eq!(recorded, kinks, "recorded corners vs kinked joints");
    Ok(())
}

fn check_duty_sums(law: &CamLaw) -> TestResult {
    let d = law.duty();
    for (name, v) in [
        ("retract", d.retract),
        ("advance", d.advance),
        ("dwell", d.dwell),
    ] {
        prop_assert!((0.0..=1.0).contains(&v), "{name} = {v}");
    }
    let sum = d.retract + d.advance + d.dwell;
    prop_assert!((sum - 1.0).abs() <= 1e-12, "duty sums to {sum}");
    Ok(())
}

/// Statistics of `n` midpoint samples over one revolution.
struct Dense {
    rising: f64,
    falling: f64,
    flat: f64,
    mean_h: f64,
    h_lo: f64,
    h_hi: f64,
    dh_lo: f64,
    dh_hi: f64,
}

fn dense(law: &CamLaw, n: usize) -> Dense {
    // the library calls |dh/ds| ≤ FLAT_SLOPE flat; dh/dθ = r_p dh/ds
    let flat_tol = law.pitch_radius() * FLAT_SLOPE;
    let (mut rising, mut falling, mut flat) = (0usize, 0usize, 0usize);
    let mut sum = 0.0;
    let (mut h_lo, mut h_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut dh_lo, mut dh_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        let t = TAU * (i as f64 + 0.5) / n as f64;
        let h = law.h(t);
        let d = law.dh_dtheta(t);
        if d.abs() <= flat_tol {
            flat += 1;
        } else if d > 0.0 {
            rising += 1;
        } else {
            falling += 1;
        }
        sum += h;
        h_lo = h_lo.min(h);
        h_hi = h_hi.max(h);
        dh_lo = dh_lo.min(d);
        dh_hi = dh_hi.max(d);
    }
    let nf = n as f64;
    Dense {
        rising: rising as f64 / nf,
        falling: falling as f64 / nf,
        flat: flat as f64 / nf,
        mean_h: sum / nf,
        h_lo,
        h_hi,
        dh_lo,
        dh_hi,
    }
}

fn check_duty_dense(law: &CamLaw) -> TestResult {
    let d = law.duty();
    let s = dense(law, DENSE);
    prop_assert!(
        (d.retract - s.rising).abs() <= DUTY_SAMPLING_TOL,
        "retract {} vs sampled {}",
        d.retract,
        s.rising
    );
    prop_assert!(
        (d.advance - s.falling).abs() <= DUTY_SAMPLING_TOL,
        "advance {} vs sampled {}",
        d.advance,
        s.falling
    );
    prop_assert!(
        (d.dwell - s.flat).abs() <= DUTY_SAMPLING_TOL,
        "dwell {} vs sampled {}",
        d.dwell,
        s.flat
    );
    Ok(())
}

fn check_periodic(law: &CamLaw, theta: f64, m: i32) -> TestResult {
    let shifted = theta + TAU * f64::from(m);
    let (a, b) = (law.eval(theta), law.eval(shifted));
    prop_assert!(
        (a.h - b.h).abs() <= 1e-12,
        "h({theta}) = {} but h({shifted}) = {}",
        a.h,
        b.h
    );
    prop_assert!(
        (a.dh - b.dh).abs() <= 1e-9 * (1.0 + a.dh.abs()),
        "dh/dθ({theta}) = {} but dh/dθ({shifted}) = {}",
        a.dh,
        b.dh
    );
    Ok(())
}

/// Total variation of `dh/ds` over the revolution (inside segments and across joints).
fn slope_variation(law: &CamLaw) -> f64 {
    let segs = law.segments();
    let n = segs.len();
    (0..n)
        .map(|j| {
            let g = &segs[j];
            let prev = &segs[(j + n - 1) % n];
            (g.dh(g.end()) - g.dh(g.start())).abs() + (g.dh(g.start()) - prev.dh(prev.end())).abs()
        })
        .sum()
}

fn check_mean_lift(law: &CamLaw) -> TestResult {
    let s = dense(law, DENSE_LIGHT);
    let exact = law.mean_lift();
    // Midpoint rule: each cell of width c errs by at most c²/4 times the variation of the
    // slope inside it, so the mean errs by at most V c² / (4 period).
    let c = law.period() / DENSE_LIGHT as f64;
    let tol = 1e-9 * exact.abs() + slope_variation(law) * c * c / (4.0 * law.period()) + 1e-15;
    prop_assert!(
        (exact - s.mean_h).abs() <= tol,
        "mean lift {exact} vs quadrature {} (tolerance {tol})",
        s.mean_h
    );
    Ok(())
}

/// Stroke and the steepest slope angles against dense samples.
fn check_extremes(law: &CamLaw, radius: f64) -> TestResult {
    let s = dense(law, DENSE_LIGHT);
    let r_p = law.pitch_radius();
    // The extremes sit on lines (a fillet's slope lies between those of its lines), which
    // are longer than a sample cell, so samples reach them; but a fillet's end slope may
    // differ from its line's by the C1 tolerance (in the developed-plane slope angle), which
    // maps to at most max(k, 1/k) times that at `radius`, with k = r_p / radius.
    let rise = law.max_rise_angle(radius);
    let fall = law.max_fall_angle(radius);
    let sampled_rise = (s.dh_hi.max(0.0) / radius).atan();
    let sampled_fall = ((-s.dh_lo).max(0.0) / radius).atan();
    let k = r_p / radius;
    let tol = C1_TOL * k.max(1.0 / k) + 1e-12;
    prop_assert!(
        (rise - sampled_rise).abs() <= tol,
        "max rise angle {rise} vs sampled {sampled_rise} (tolerance {tol})"
    );
    prop_assert!(
        (fall - sampled_fall).abs() <= tol,
        "max fall angle {fall} vs sampled {sampled_fall} (tolerance {tol})"
    );
    // stroke: samples lie inside the exact range, and within half a cell times the
    // steepest slope of each extreme
    let stroke = law.stroke();
    let sampled = s.h_hi - s.h_lo;
    let (lo, hi) = law.lift_range();
    prop_assert!(
        s.h_lo >= lo - 1e-15 && s.h_hi <= hi + 1e-15,
        "samples [{}, {}] outside the exact lift range [{lo}, {hi}]",
        s.h_lo,
        s.h_hi
    );
    let steepest = s.dh_hi.abs().max(s.dh_lo.abs()) / r_p; // dh/ds
    let c = law.period() / DENSE_LIGHT as f64;
    let tol = c * steepest + 1e-15;
    prop_assert!(
        stroke - sampled <= tol && sampled <= stroke + 1e-15,
        "stroke {stroke} vs sampled range {sampled} (tolerance {tol})"
    );
    Ok(())
}

/// Distance from a point of the developed plane to a segment (closed form).
fn distance_to(g: &Segment, p: (f64, f64)) -> f64 {
    match g {
        Segment::Smooth(_) => panic!("a fit or fixture holds lines and arcs only"),
        Segment::Line(l) => {
            let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
            let t = (((p.0 - l.s0) * ds + (p.1 - l.h0) * dh) / (ds * ds + dh * dh)).clamp(0.0, 1.0);
            (p.0 - l.s0 - t * ds).hypot(p.1 - l.h0 - t * dh)
        }
        Segment::Arc(a) => {
            let end = |s: f64| (s, a.h(s));
            let (e0, e1) = (end(a.s0), end(a.s1));
            let ang = |q: (f64, f64)| (q.1 - a.ch).atan2(q.0 - a.cs);
            let (a0, a1) = (ang(e0), ang(e1));
            let b = ang(p);
            if b >= a0.min(a1) && b <= a0.max(a1) {
                ((p.0 - a.cs).hypot(p.1 - a.ch) - a.radius).abs()
            } else {
                (p.0 - e0.0)
                    .hypot(p.1 - e0.1)
                    .min((p.0 - e1.0).hypot(p.1 - e1.1))
            }
        }
    }
}

/// Distance from a point to the periodic pitch curve.
fn distance_to_law(law: &CamLaw, p: (f64, f64)) -> f64 {
    let period = law.period();
    law.segments()
        .iter()
        .flat_map(|g| [-period, 0.0, period].map(|k| distance_to(g, (p.0 + k, p.1))))
        .fold(f64::INFINITY, f64::min)
}

// ---------------------------------------------------------------------------------------------
// Properties.
// ---------------------------------------------------------------------------------------------

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn oscar_chain_is_closed_continuous_and_tangent(c in oscar_case()) {
        let law = oscar_law(&c)?;
        check_chain(&law)?;
        if c.params.blend >= camdesign::MIN_FILLET_RADIUS {
            prop_assert!(law.corners().is_empty(), "blended law has sharp corners");
        }
    }

    #[test]
    fn polyline_chain_is_closed_continuous_and_tangent(c in poly_case()) {
        check_chain(&poly_law(&c)?)?;
    }

    #[test]
    fn oscar_duty_fractions_sum_to_one(c in oscar_case()) {
        check_duty_sums(&oscar_law(&c)?)?;
    }

    #[test]
    fn polyline_duty_fractions_sum_to_one(c in poly_case()) {
        check_duty_sums(&poly_law(&c)?)?;
    }

    #[test]
    fn oscar_duty_matches_dense_sampling(c in oscar_case()) {
        check_duty_dense(&oscar_law(&c)?)?;
    }

    #[test]
    fn polyline_duty_matches_dense_sampling(c in poly_case()) {
        check_duty_dense(&poly_law(&c)?)?;
    }

    #[test]
    fn oscar_eval_is_periodic(c in oscar_case(), theta in 0.0f64..TAU, m in -3i32..=3) {
        check_periodic(&oscar_law(&c)?, theta, m)?;
    }

    #[test]
    fn polyline_eval_is_periodic(c in poly_case(), theta in 0.0f64..TAU, m in -3i32..=3) {
        check_periodic(&poly_law(&c)?, theta, m)?;
    }

    #[test]
    fn oscar_mean_lift_matches_quadrature(c in oscar_case()) {
        check_mean_lift(&oscar_law(&c)?)?;
    }

    #[test]
    fn polyline_mean_lift_matches_quadrature(c in poly_case()) {
        check_mean_lift(&poly_law(&c)?)?;
    }

    #[test]
    fn oscar_extremes_match_dense_samples(c in oscar_case(), radius in 0.002f64..0.03) {
        let law = oscar_law(&c)?;
        check_extremes(&law, radius)?;
        if c.params.blend < camdesign::MIN_FILLET_RADIUS {
            prop_assert!((law.stroke() - c.params.stroke).abs() <= 1e-15);
        } else {
            prop_assert!(law.stroke() < c.params.stroke);
        }
    }

    #[test]
    fn polyline_extremes_match_dense_samples(c in poly_case(), radius in 0.002f64..0.03) {
        check_extremes(&poly_law(&c)?, radius)?;
    }

    #[test]
    fn oscar_sharp_duty_is_closed_form(c in sharp_oscar_case()) {
        let law = oscar_law(&c)?;
        let k = f64::from(c.params.jumps);
        let (a, w) = (c.params.advance_fraction, c.params.dwell_fraction);
        let d = law.duty();
        prop_assert!((d.retract - (1.0 - k * (a + w))).abs() <= 1e-12, "retract {}", d.retract);
        prop_assert!((d.advance - k * a).abs() <= 1e-12, "advance {}", d.advance);
        prop_assert!((d.dwell - k * w).abs() <= 1e-12, "dwell {}", d.dwell);
        // the sharp law passes through its corners
        for &(t, h) in &oscar_corners(&c.params) {
            prop_assert!((law.h(t) - h).abs() <= 1e-12, "h({t}) = {} not {h}", law.h(t));
        }
        let expected = if w > 0.0 { 3 } else { 2 } * c.params.jumps as usize;
        prop_assert_eq!(law.corners().len(), expected);
    }

    #[test]
    fn oscar_blend_is_accepted_iff_it_fits(
        c in oscar_case_with(prop_oneof![
            0.0f64..0.98,
            0.999f64..0.9999,
            1.0001f64..1.001,
            1.02f64..1.5,
        ]),
    ) {
        match oscar(c.r_p, &c.params) {
            Ok(_) => prop_assert!(c.fill < 1.0, "accepted a blend {} × too large: {c:?}", c.fill),
            Err(LawError::FilletTooLarge { over_mm, first_fit_mm, .. }) => {
                prop_assert!(c.fill > 1.0, "refused a blend that fits: {c:?}");
                prop_assert!(over_mm > 0.0);
                prop_assert!(first_fit_mm < c.params.blend * 1e3);
            }
            Err(e) => prop_assert!(false, "unexpected error {e} for {c:?}"),
        }
    }

    #[test]
    fn polyline_sharp_corners_are_interpolated(c in poly_case()) {
        let law = poly_law(&c)?;
        let (tau, _) = corner_geometry(c.r_p, &c.corners);
        let mut sharp = 0;
        for (i, &(t, h)) in c.corners.iter().enumerate() {
            if c.fillets[i] < camdesign::MIN_FILLET_RADIUS {
                prop_assert!((law.h(t) - h).abs() <= 1e-12, "corner {i}: h = {} not {h}", law.h(t));
                if tau[i] > 1e-6 {
                    sharp += 1;
                }
            }
        }
        prop_assert_eq!(law.corners().len(), sharp);
        // fillets cut inside the corners: the lift stays within the corners' range
        let lo = c.corners.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let hi = c.corners.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        let (l_lo, l_hi) = law.lift_range();
        prop_assert!(l_lo >= lo - 1e-12 && l_hi <= hi + 1e-12,
            "lift range [{l_lo}, {l_hi}] outside the corners' [{lo}, {hi}]");
    }

    #[test]
    fn oscar_surface_is_at_tip_distance_below_pitch((c, tip) in blended_oscar_with_tip()) {
        let law = oscar_law(&c)?;
        let surf = law.surface(tip).map_err(|e| TestCaseError::fail(format!(
            "surface({tip}) refused for {c:?}: {e}")))?;
        check_chain(&surf)?;
        prop_assert!(surf.corners().is_empty(), "surface of a blended law has corners");
        let samples = 400;
        for i in 0..samples {
            let t = TAU * (i as f64 + 0.37) / f64::from(samples);
            let h = surf.h(t);
            let p = (t * c.r_p, h);
            let d = distance_to_law(&law, p);
            prop_assert!((d - tip).abs() <= 1e-9,
                "surface point at θ = {t} is {d} from the pitch curve, tip {tip}");
            prop_assert!(h <= law.h(t) - tip + 1e-12,
                "surface {h} not a tip radius below the pitch {} at θ = {t}", law.h(t));
        }
    }
}

/// Fillets far below any manufacturable radius fit, so the builders must accept them. They
/// used to fail their own C1 check with `NotTangent`: an arc's slope
/// `−(s − s_c)/√(R² − (s − s_c)²)` is evaluated from absolute abscissae (~1e-2 m, rounding
/// ~1e-17 m) and loses ~ulp / (R cos ψ) of slope angle near a steep tangent point. Fillets
/// below `MIN_FILLET_RADIUS` (1 µm) are now sharp corners.
#[test]
fn builders_accept_tiny_fillets() {
    let paper = OscarParams::paper(1, 5e-9);
    let steep = OscarParams {
        jumps: 6,
        stroke: 0.020,
        advance_fraction: 0.0034,
        dwell_fraction: 0.01 / 6.0,
        blend: 1e-7,
        rise_law: camdesign::MotionLaw::Line,
        fall_law: camdesign::MotionLaw::Line,
    };
    for (r_p, p) in [(0.010, paper), (0.005, steep)] {
        if let Err(e) = oscar(r_p, &p) {
            panic!("oscar refused a fitting blend of {} m: {e}", p.blend);
        }
    }
    if let Err(e) = polyline(0.01, &[(0.0, 0.0), (3.0, 0.01)], &[1e-9, 1e-9]) {
        panic!("polyline refused fitting 1 nm fillets: {e}");
    }
    // below MIN_FILLET_RADIUS a fillet is a sharp corner; at and above it a true arc that
    // passes the C1 check, even on a steep (89.7°) fall
    let sharp = oscar(
        0.005,
        &OscarParams {
            blend: 0.99 * camdesign::MIN_FILLET_RADIUS,
            ..steep
        },
    )
    .unwrap();
    assert_eq!(sharp.corners().len(), 18);
    for f in [1.0, 1.5, 3.0, 10.0] {
        let b = f * camdesign::MIN_FILLET_RADIUS;
        for (r_p, p) in [(0.010, paper), (0.005, steep)] {
            let law = oscar(r_p, &OscarParams { blend: b, ..p })
                .unwrap_or_else(|e| panic!("blend {b}: {e}"));
            assert!(law.corners().is_empty());
        }
    }
}
