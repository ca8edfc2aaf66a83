//! Tests of the bound: closed forms, the sequential LP's optimum, designs at sampled angles
//! rebuilt as laws, infeasibility proofs, smooth laws and the examples' settings.

use super::*;
use crate::lp::tests::paper_lp;
use crate::problem::{Capsule, Limits, Objective};
use approx::assert_relative_eq;
use camdesign::smooth::RADIUS_REL_TOLERANCE;
use camdesign::{MotionLaw, SliderLoads, Smooth, polyline};
use capsule::stickslip::WallParams;

const CYCLOIDAL: JumpLaws = JumpLaws {
    rise: MotionLaw::Cycloidal,
    fall: MotionLaw::Cycloidal,
};

/// `Δd` of the sequential LP of [`crate::lp`] (straight fall, no separation) from the
/// search's cold start, where it converges.
fn slp_value(lp: &JumpLp) -> Option<f64> {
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
    // after its 60 rounds the sequential LP returns its last solution, whose linearisation
    // angles need not be its own: only a converged one is a design
    match solve_sequential(&mut lp, start, |_, _| vec![None; m]) {
        (LpOutcome::Solved(s), rounds) if rounds < 60 => Some(s.asymmetry),
        _ => None,
    }
}

/// A jump LP of random-ish limits (mm): `k` jumps on `r_p = 10 mm`.
#[allow(clippy::too_many_arguments)]
fn jump(
    k: u32,
    pieces: usize,
    fall_deg: f64,
    rise_deg: f64,
    stroke: f64,
    blend: f64,
    tip: f64,
    dwell: f64,
) -> JumpLp {
    let period = TAU * 10.0 / k as f64;
    JumpLp {
        period,
        stroke: (stroke, stroke),
        fall_slope_max: 0.9 * fall_deg.to_radians().tan(),
        rise_slope_max: 0.9 * rise_deg.to_radians().tan(),
        fall_ratio: vec![1.0; pieces],
        fall_share: vec![1.0 / pieces as f64; pieces],
        min_blend: blend,
        min_crest: tip,
        min_dwell: dwell * period,
        separation_bounds: vec![None; pieces],
    }
}

/// The law of `k` jumps of a point-box design `x` at `angles` (rise, falls), built by
/// camdesign from its corners and fillet radii `ρ = t / tan(turn/2)` (shrunk by `shrink` so that
/// a line the fillets use up keeps a straight part for the builder), and the radii.
fn law_of(
    g: &Geometry,
    x: &[f64],
    angles: &[f64],
    k: u32,
    shrink: f64,
) -> (Result<camdesign::CamLaw, camdesign::LawError>, Vec<f64>) {
    let x = &t_form(g, x, angles);
    let m = g.m;
    let v = Vars { m };
    let radius = |t: f64, turn: f64| {
        let tau = (0.5 * turn).tan();
        if tau > 1e-12 { t / tau } else { 0.0 }
    };
    let rho_a = radius(x[v.ta()], angles[0]);
    let rho_b = radius(x[v.tb()], angles[0] + angles[1]);
    let rho_c: Vec<f64> = (0..m - 1)
        .map(|j| radius(x[v.tc(j)], (angles[2 + j] - angles[1 + j]).abs()))
        .collect();
    let rho_d = radius(x[v.td()], angles[m]);
    let r_p = g.period * k as f64 / TAU; // mm
    let mut corners = Vec::new();
    let mut fillets = Vec::new();
    let shrink = 1.0 - shrink;
    for jump in 0..k {
        let mut s = jump as f64 * g.period;
        corners.push((s / r_p, 0.0));
        fillets.push(rho_a * shrink / 1e3);
        s += x[Vars::LR];
        let mut h = x[Vars::H];
        corners.push((s / r_p, h / 1e3));
        fillets.push(rho_b * shrink / 1e3);
        for j in 0..m {
            s += x[v.l(j)];
            h -= x[v.hj(j)];
            if j + 1 < m {
                corners.push((s / r_p, h / 1e3));
                fillets.push(rho_c[j] * shrink / 1e3);
            }
        }
        corners.push((s / r_p, 0.0));
        fillets.push(rho_d * shrink / 1e3);
    }
    let law = polyline(r_p / 1e3, &corners, &fillets);
    let mut radii = vec![rho_a, rho_b];
    radii.extend(rho_c);
    radii.push(rho_d);
    (law, radii)
}

/// A design's variables in the tangent-length form (`Vars`): the one-piece form converted.
fn t_form(g: &Geometry, x: &[f64], angles: &[f64]) -> Vec<f64> {
    if g.m > 1 {
        // the first piece from its sharp corner B, the crest's tangent length; S dropped
        let v = Vars { m: g.m };
        let (a, b) = (angles[0], angles[1]);
        let mut t = x[..v.count()].to_vec();
        t[v.l(0)] = x[v.l(0)] + crest_kappa(a, b) * x[v.tb()];
        t[v.hj(0)] = x[v.hj(0)] + crest_c(a, b) * x[v.tb()];
        t[v.tb()] = x[v.tb()] * (0.5 * (a + b)).tan();
        return t;
    }
    use OneVars as V;
    let (a, b) = (angles[0], angles[1]);
    let t_a = x[V::RA] * (0.5 * a).tan();
    let t_b = x[V::RB] * (0.5 * (a + b)).tan();
    let t_d = x[V::RD] * (0.5 * b).tan();
    let rise = t_a + x[V::LR] / a.cos() + t_b;
    let fall = t_b + x[V::LF] / b.cos() + t_d;
    vec![
        x[V::LW] + t_a + t_d,
        rise * a.cos(),
        rise * a.sin(),
        fall * b.cos(),
        fall * b.sin(),
        t_a,
        t_b,
        t_d,
    ]
}

fn capsule() -> Capsule {
    Capsule {
        sliders: 12,
        pitch_radius: 0.010,
        inner_radius: 0.009,
        tip_radius: 0.0,
        loads: SliderLoads {
            mass: 0.0015,
            spring_rate: 5000.0,
            preload: 2.0,
            wall_friction: 0.14,
            guide_friction: 0.02,
            contact_friction: 0.0,
        },
        bearing_loss: 0.0,
        wall_loss: 0.0,
        omega: 10.0 * TAU / 60.0,
        wall: WallParams::PAPER,
        contact: None,
    }
}

/// The problems of `examples/oscar-optimize.toml` (`Family::Oscar`, no torque limit) and
/// `examples/oscar-torque-limited.toml` (a 3-piece fall chain, 300 mN·m).
fn example(family: Family, torque: Option<f64>) -> Problem {
    Problem {
        capsule: capsule(),
        limits: Limits {
            stroke_min: 0.010,
            stroke_max: 0.010,
            max_fall_angle: 80f64.to_radians(),
            max_rise_angle: 45f64.to_radians(),
            min_blend: 0.0003,
            min_radius_margin: 0.0,
            min_dwell_fraction: 0.0,
            preload_min: 0.5,
            preload_max: 10.0,
            max_motor_torque: torque,
            max_brake_torque: None,
            max_ripple_cv: None,
            min_separation_margin: Some(0.1),
            max_rocking_moment: None,
            max_contact_stress: None,
            min_yield_margin: None,
        },
        objective: Objective::Asymmetry,
        family,
        laws: JumpLaws::default(),
        jumps: vec![1, 2, 3],
    }
}

#[test]
fn bound_crest_functions_match_the_lp_coefficients_and_are_monotone() {
    let n = 40;
    let grid = |i: usize| 1e-3 + 1.5 * i as f64 / n as f64;
    for i in 0..=n {
        for j in 0..=n {
            let (a, b) = (grid(i), grid(j));
            let c = coeffs_at(a, b);
            assert_relative_eq!(crest_c(a, b), c.0, max_relative = 1e-9, epsilon = 1e-13);
            assert_relative_eq!(crest_kappa(a, b), c.1, max_relative = 1e-9, epsilon = 1e-13);
            if i > 0 {
                let a0 = grid(i - 1);
                assert!(crest_c(a, b) >= crest_c(a0, b));
                assert!(crest_kappa(a, b) >= crest_kappa(a0, b));
            }
            if j > 0 {
                let b0 = grid(j - 1);
                assert!(crest_c(a, b) >= crest_c(a, b0));
                assert!(crest_kappa(a, b) <= crest_kappa(a, b0));
            }
        }
    }
}

/// lp.rs's `c_B` and `κ_B` at the angles `a` (rise) and `b` (fall), written out again.
fn coeffs_at(a: f64, b: f64) -> (f64, f64) {
    let c_b = (a.sin() + b.sin()) / (a + b).sin() - 1.0;
    let kappa_b = (b.cos() - a.cos()) / (a + b).sin();
    (c_b, kappa_b)
}

#[test]
fn bound_certificate_holds_for_any_duals_and_is_tight_at_the_optimal_ones() {
    for pieces in [1, 3] {
        let lp = jump(1, pieces, 80.0, 45.0, 10.0, 0.3, 0.5, 0.02);
        let g = Geometry::of(&lp);
        let mut a = slp_angles(&lp).expect("solves");
        a[1] = a[1].min(g.m_f.atan());
        let rel = relaxation(&g, &a, &a, true);
        let SimplexOutcome::Optimal { z, value, .. } =
            simplex::solve(&rel.q, &rel.dense(), &rel.b, rel.n_eq)
        else {
            panic!("the point LP solves")
        };
        let optimum = rel.offset - value;
        let tight = rel.certified_max(&z).unwrap();
        assert!(
            tight >= optimum && tight - optimum <= 1e-9 * rel.offset,
            "{tight} {optimum}"
        );
        // weak duality holds for any duals, if loosely: none, scaled, perturbed
        let zero = vec![0.0; z.len()];
        let scaled: Vec<f64> = z.iter().map(|v| 0.5 * v).collect();
        let noisy: Vec<f64> = z
            .iter()
            .enumerate()
            .map(|(i, v)| v + 1e-3 * ((i % 7) as f64 - 3.0))
            .collect();
        for duals in [zero, scaled, noisy] {
            assert!(rel.certified_max(&duals).unwrap() >= optimum);
        }
        // and a Farkas certificate is refused where the rows are feasible
        assert!(rel.certified_infeasible(&z).is_none());
    }
}

#[test]
fn bound_of_the_paper_lp_is_the_sequential_lp_optimum() {
    for blend in [0.3, 1.0] {
        let lp = paper_lp(blend);
        let slp = slp_value(&lp).expect("the paper LP solves");
        let b = jump_bound(&lp, &JumpLaws::default());
        let v = b.value.expect("a bound");
        assert!(b.converged, "{b:?}");
        assert!(v >= slp, "bound {v} below the SLP's {slp}");
        assert!(v - slp <= 1e-6, "bound {v}, SLP {slp}");
        assert!(b.design.unwrap() >= slp - 1e-12 && b.design.unwrap() <= v);
        assert!(b.infeasible.is_none());
    }
}

#[test]
fn bound_of_sharp_oscar_is_the_closed_form() {
    for k in 1..=3u32 {
        for w in [0.0, 0.02] {
            let mut lp = paper_lp(0.0);
            lp.period /= k as f64;
            lp.min_dwell = w * lp.period;
            let closed = 1.0 - w - 2.0 * 10.0 / (lp.fall_slope_max * lp.period);
            let b = jump_bound(&lp, &JumpLaws::default());
            let v = b.value.expect("a bound");
            assert!(v >= closed, "k {k}: bound {v} below {closed}");
            assert!(
                v - closed <= 1e-9,
                "k {k} w {w}: bound {v}, closed form {closed}"
            );
        }
    }
}

#[test]
fn bound_proves_infeasible_limits_naming_stroke_and_angles() {
    let mut lp = paper_lp(0.0);
    // each slope alone fits the period, both together do not
    lp.fall_slope_max = 30f64.to_radians().tan() * 0.9;
    lp.rise_slope_max = 25f64.to_radians().tan() * 0.9;
    lp.period /= 2.0;
    assert!(10.0 / lp.fall_slope_max < lp.period && 10.0 / lp.rise_slope_max < lp.period);
    assert!(slp_value(&lp).is_none());
    let b = jump_bound(&lp, &JumpLaws::default());
    assert_eq!(b.value, None);
    let rows = b.infeasible.expect("a proof");
    assert!(rows.contains(&RowKind::Stroke), "{rows:?}");
    assert!(rows.contains(&RowKind::FallAngle), "{rows:?}");
    assert!(rows.contains(&RowKind::RiseAngle), "{rows:?}");
    // a fillet too large for any line is proven too
    let b = jump_bound(&paper_lp(200.0), &JumpLaws::default());
    let rows = b.infeasible.expect("a proof");
    assert!(rows.contains(&RowKind::MinBlend), "{rows:?}");
}

#[test]
fn bound_tip_radius_lengthens_the_crest() {
    let mut lp = paper_lp(0.3);
    let loose = jump_bound(&lp, &JumpLaws::default()).value.unwrap();
    lp.min_crest = 3.0;
    let b = jump_bound(&lp, &JumpLaws::default());
    let tight = b.value.unwrap();
    assert!(tight < loose - 1e-4, "tip {tight}, blend only {loose}");
    let slp = slp_value(&lp).unwrap();
    assert!(tight >= slp && tight - slp <= 1e-6, "{tight} vs {slp}");
}

#[test]
fn bound_of_random_cases_meets_the_sequential_lp() {
    // (k, pieces, fall°, rise°, stroke, blend, tip, dwell)
    let cases = [
        (2, 1, 70.0, 40.0, 6.0, 0.5, 0.8, 0.03),
        (3, 1, 60.0, 30.0, 4.0, 0.2, 0.0, 0.0),
        (1, 2, 80.0, 45.0, 10.0, 0.3, 0.0, 0.0),
        (2, 3, 75.0, 35.0, 5.0, 0.4, 0.6, 0.01),
    ];
    for (k, pieces, fall, rise, stroke, blend, tip, dwell) in cases {
        let lp = jump(k, pieces, fall, rise, stroke, blend, tip, dwell);
        let slp = slp_value(&lp).expect("solves");
        let b = jump_bound(&lp, &JumpLaws::default());
        let v = b.value.expect("a bound");
        assert!(b.converged, "{b:?}");
        assert!(
            v >= slp && v - slp <= 1e-6,
            "case {k} {pieces}: bound {v}, SLP {slp}"
        );
    }
}

#[test]
fn bound_smooth_laws_equal_the_closed_form_optimum() {
    let free = paper_lp(0.0);
    let s = crate::smooth_jump::solve(&free, &CYCLOIDAL);
    let LpOutcome::Solved(s) = s else {
        panic!("{s:?}")
    };
    // a blend twice the free fall's smallest radius binds
    let r0 = Smooth::new(0.0, 0.0, s.l[0], 10.0, MotionLaw::Cycloidal)
        .unwrap()
        .min_radius(RADIUS_REL_TOLERANCE)
        .lower;
    for blend in [0.0, 2.0 * r0] {
        let lp = paper_lp(blend);
        let LpOutcome::Solved(opt) = crate::smooth_jump::solve(&lp, &CYCLOIDAL) else {
            panic!()
        };
        let b = jump_bound(&lp, &CYCLOIDAL);
        let v = b.value.expect("a bound");
        assert!(v >= opt.asymmetry, "bound {v}, optimum {}", opt.asymmetry);
        assert!(
            v - opt.asymmetry <= 1e-9,
            "blend {blend}: bound {v}, optimum {}",
            opt.asymmetry
        );
    }
    // too round a need has no design, but no proof is claimed (it would rest on the radius's
    // growth with the length); slopes that cannot fit the period are proven
    let b = jump_bound(&paper_lp(500.0), &CYCLOIDAL);
    assert_eq!((b.value, b.infeasible.as_ref()), (None, None), "{b:?}");
    let mut lp = paper_lp(0.0);
    lp.period /= 6.0;
    let rows = jump_bound(&lp, &CYCLOIDAL).infeasible.expect("a proof");
    assert!(rows.contains(&RowKind::FallAngle) && rows.contains(&RowKind::RiseAngle));
}

#[test]
fn bound_mixed_laws_have_none_yet() {
    let laws = JumpLaws {
        rise: MotionLaw::Line,
        fall: MotionLaw::Cycloidal,
    };
    let b = jump_bound(&paper_lp(0.0), &laws);
    assert_eq!((b.value, b.infeasible.as_ref()), (None, None));
    assert!(b.note.contains("mixed"), "{}", b.note);
}

#[test]
fn bound_relaxes_only_the_limits_the_problem_sets() {
    let p = example(Family::FallChain { segments: 3 }, Some(0.3));
    let b = asymmetry_bound(&p, 1);
    assert_eq!(
        b.relaxed,
        vec![
            "min_separation_margin_n",
            "max_motor_torque_mnm",
            "preload_min_n",
            "preload_max_n"
        ]
    );
    let mut p = example(Family::Oscar, None);
    p.limits.min_separation_margin = None;
    assert!(asymmetry_bound(&p, 1).relaxed.is_empty());
}

#[test]
fn bound_of_the_examples_converges_for_one_to_three_jumps() {
    for (family, torque) in [
        (Family::Oscar, None),
        (Family::FallChain { segments: 3 }, Some(0.3)),
    ] {
        let p = example(family, torque);
        for k in 1..=3 {
            let b = asymmetry_bound(&p, k);
            let (v, d) = (b.value.unwrap(), b.design.unwrap());
            assert!(
                b.converged && v >= d && v - d <= BOUND_GAP,
                "{family:?} k {k}: {b:?}"
            );
            let slp = slp_value(&geometric_lp(&p, k)).unwrap();
            assert!(
                v >= slp && v - slp <= 1e-6,
                "{family:?} k {k}: {v} vs {slp}"
            );
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Designs of the family at random angles (the point box's LP, rebuilt by camdesign as a
    /// law whose exact duty, stroke, slopes and radii are checked) never beat the bound; nor
    /// does the sequential LP, and a family with a design is never called infeasible.
    #[test]
    fn bound_holds_over_designs_at_sampled_angles(
        k in 1u32..=3,
        pieces in 1usize..=3,
        fall_deg in 40.0..85.0f64,
        rise_deg in 15.0..60.0f64,
        stroke in 2.0..12.0f64,
        blend in 0.0..0.8f64,
        tip in proptest::option::of(0.0..1.5f64),
        dwell in 0.01..0.1f64,
        angles in proptest::collection::vec(0.0..1.0f64, 4),
    ) {
        let blend = if blend < 0.01 { 0.0 } else { blend };
        let lp = jump(k, pieces, fall_deg, rise_deg, stroke, blend, tip.unwrap_or(0.0), dwell);
        let b = jump_bound(&lp, &JumpLaws::default());
        let g = Geometry::of(&lp);
        if let Some(slp) = slp_value(&lp) {
            let v = b.value.expect("a family with a design has a bound");
            proptest::prop_assert!(b.infeasible.is_none());
            proptest::prop_assert!(slp <= v, "SLP {slp} above the bound {v}");
        }
        let a: Vec<f64> = (0..=pieces)
            .map(|i| angles[i] * if i == 0 { g.m_r.atan() } else { g.m_f.atan() })
            .collect();
        if let Some((dd, x, a)) = design_point(&g, &a) {
            let v = b.value.expect("a design exists, so a bound");
            proptest::prop_assert!(b.infeasible.is_none());
            proptest::prop_assert!(dd <= v + 1e-12, "design {dd} above the bound {v}");
            // a line the fillets use up keeps a straight part of `shrink` times their tangent
            // lengths; where that is too short for the builder's tangency check, more
            let (law, radii, shrink) = match law_of(&g, &x, &a, k, 1e-6) {
                (Ok(law), radii) => (law, radii, 1e-6),
                _ => {
                    let (law, radii) = law_of(&g, &x, &a, k, 1e-4);
                    (law.expect("the design builds"), radii, 1e-4)
                }
            };
            let x = t_form(&g, &x, &a);
            let exact = law.duty().asymmetry();
            // the shrunk fillets move Δd by at most 2 × their tangent lengths × shrink / P; the
            // builder leaves a fillet below MIN_FILLET_RADIUS (1e-3 mm) sharp, which moves it
            // by more: those laws are not the design
            let tiny = radii.iter().any(|&r| r > 0.0 && r < 2e-3);
            proptest::prop_assert!(
                tiny || (exact - dd).abs() <= 3.0 * shrink,
                "law Δd {exact}, LP {dd}"
            );
            proptest::prop_assert!((law.stroke() * 1e3 - stroke).abs() <= shrink * stroke);
            proptest::prop_assert!(x[Vars::H] <= g.m_r * x[Vars::LR] * (1.0 + 1e-12));
            let v_ = Vars { m: pieces };
            for j in 0..pieces {
                proptest::prop_assert!(x[v_.hj(j)] <= g.m_f * x[v_.l(j)] * (1.0 + 1e-12));
            }
            for (i, r) in radii.iter().enumerate() {
                // chain corners with no turn need no radius
                let flat = i >= 2 && i < 1 + pieces && (a[i] - a[i - 1]).abs() < 1e-9;
                proptest::prop_assert!(flat || *r >= blend * (1.0 - 1e-9), "radius {i}: {r}");
            }
            proptest::prop_assert!(radii[1] >= g.crest * (1.0 - 1e-9));
        }
    }
}
