//! The oscar family with smooth rise and fall laws: the optimum against its closed form, a
//! binding radius, and the rocking objective and limit against a brute-force grid.
//!
//! # The closed form (k jumps, no dwell)
//! A smooth piece of height `H` over the span `L` (mm on the pitch circle) has the steepest
//! slope `c_v H / L` (`c_v` = [`MotionLaw::peak_velocity`], 2 for the cycloidal law). The
//! fall-angle limit `β_f` holds at the inner contact radius `r_in`, where a slope `dh/ds` at
//! `r_p` reads `(r_p / r_in) dh/ds`, so `c_f H / L_f ≤ r_in tan β_f / r_p` and the fall's share
//! of a revolution is at least `a_min = L_f / (2π r_p) = c_f H / (2π r_in tan β_f)`. The duty
//! asymmetry is `Δd = d_ret − d_adv = 1 − 2 k a − k w` (a smooth piece retracts or advances
//! over its whole span): with no dwell it is largest at `a = a_min`, so
//! `Δd* = 1 − 2 k a_min` — provided the other limits are slack there:
//! - the rise, over `1/k − a_min` of a revolution: `c_r H / (2π r_in (1/k − a_min)) ≤ tan β_r`;
//! - the smallest radius of curvature of the fall (certified) at least `min_blend_mm`, and of
//!   the rise too (it is longer, so larger);
//! - no torque, ripple, separation or rocking limit.

use std::f64::consts::TAU;

use camdesign::{MotionLaw, OscarParams, SliderLoads, Smooth, oscar};
use capsule::stickslip::WallParams;
use optimizer::{
    Capsule, Family, JumpLaws, Limits, Objective, Problem, optimize, rocking_amplitude,
};

const R_P: f64 = 0.010;
const R_IN: f64 = 0.009;
const H: f64 = 0.010;

fn problem(laws: JumpLaws, jumps: u32, min_blend: f64) -> Problem {
    Problem {
        capsule: Capsule {
            sliders: 12,
            pitch_radius: R_P,
            inner_radius: R_IN,
            tip_radius: 0.0,
            loads: SliderLoads {
                mass: 0.0015,
                spring_rate: 5000.0,
                preload: 2.0,
                wall_friction: 0.14,
                guide_friction: 0.0,
                contact_friction: 0.0,
            },
            bearing_loss: 0.0,
            wall_loss: 0.0,
            omega: 10.0 * TAU / 60.0,
            wall: WallParams::PAPER,
            contact: None,
        },
        limits: Limits {
            stroke_min: H,
            stroke_max: H,
            max_fall_angle: 80f64.to_radians(),
            max_rise_angle: 45f64.to_radians(),
            min_blend,
            min_radius_margin: 0.0,
            min_dwell_fraction: 0.0,
            preload_min: 0.5,
            preload_max: 10.0,
            max_motor_torque: None,
            max_brake_torque: None,
            max_ripple_cv: None,
            min_separation_margin: None,
            max_rocking_moment: None,
            max_contact_stress: None,
            min_yield_margin: None,
        },
        objective: Objective::Asymmetry,
        family: Family::Oscar,
        laws,
        jumps: vec![jumps],
    }
}

fn both(law: MotionLaw) -> JumpLaws {
    JumpLaws {
        rise: law,
        fall: law,
    }
}

/// The certified smallest radius of a smooth piece of height `H` over `share` of a revolution.
fn radius_of(law: MotionLaw, share: f64) -> f64 {
    Smooth::new(0.0, 0.0, TAU * R_P * share, H, law)
        .unwrap()
        .min_radius(1e-9)
        .lower
}

#[test]
fn cycloidal_rise_and_fall_reach_the_analytic_optimum() {
    for (law, k, blend) in [
        (MotionLaw::Cycloidal, 1, 0.0),
        (MotionLaw::Cycloidal, 1, 0.00015),
        (MotionLaw::Cycloidal, 2, 0.0),
        (MotionLaw::ModifiedSine, 1, 0.0),
        (MotionLaw::Poly345, 2, 0.0),
    ] {
        let p = problem(both(law), k, blend);
        let l = &p.limits;
        let c = law.peak_velocity();
        let a_min = c * H / (TAU * R_IN * l.max_fall_angle.tan());
        // the conditions of the closed form
        let per = 1.0 / k as f64;
        assert!(c * H / (TAU * R_IN * (per - a_min)) < l.max_rise_angle.tan());
        assert!(radius_of(law, a_min) > blend, "{law}: radius binds");
        let expected = 1.0 - 2.0 * k as f64 * a_min;
        let r = optimize(&p).unwrap();
        let j = &r.per_jumps[0];
        assert!(j.verified, "{law} k = {k}: {:?} {:?}", j.message, j.checks);
        let v = j.value.unwrap();
        assert!(
            (v - expected).abs() < 1e-9,
            "{law} k = {k}: Δd {v}, analytic {expected}"
        );
        assert!((j.asymmetry.unwrap() - expected).abs() < 1e-9);
        // the proven bound meets the closed form: the optimum is within 1e-6 of the best possible
        let gap = j.bound.gap(v, false).expect("a bound for smooth laws");
        assert!((-1e-9..=1e-6).contains(&gap), "{law} k = {k}: gap {gap}");
        let overall = r.bound.gap(v, false).expect("an overall bound");
        assert!(
            (-1e-9..=1e-6).contains(&overall),
            "{law} k = {k}: gap {overall}"
        );
        // the verified law: no corner, the steepest fall at the limit, the laws per piece
        let law_out = j.law.as_ref().unwrap();
        assert!(law_out.corners().is_empty());
        let fall = law_out.max_fall_angle(R_IN);
        assert!((fall - l.max_fall_angle).abs() < 1e-9, "{fall}");
        assert_eq!(j.laws, [law, law].repeat(k as usize));
        // the fall-angle dual: Δd* = 1 − 2k c H / (2π r_in tan β) differentiated in β (per °)
        let exact_gain =
            2.0 * k as f64 * a_min / l.max_fall_angle.tan() / l.max_fall_angle.cos().powi(2) * TAU
                / 360.0;
        let g = j
            .binding
            .iter()
            .find(|b| b.limit == "max_fall_angle_deg")
            .expect("the fall angle binds")
            .gain_per_unit;
        assert!(
            (g - exact_gain).abs() < 1e-9 * exact_gain.max(1.0),
            "{law}: gain {g}, exact {exact_gain}"
        );
    }
}

#[test]
fn a_binding_radius_sets_the_fall_and_is_met_exactly() {
    let law = MotionLaw::Cycloidal;
    let free = problem(both(law), 1, 0.0);
    let a_min = 2.0 * H / (TAU * R_IN * free.limits.max_fall_angle.tan());
    let blend = 1.5 * radius_of(law, a_min);
    let p = problem(both(law), 1, blend);
    let j = &optimize(&p).unwrap().per_jumps[0];
    assert!(j.verified, "{:?}", j.checks);
    let v = j.value.unwrap();
    assert!(v < 1.0 - 2.0 * a_min - 1e-4, "the radius must cost Δd: {v}");
    // the fall share the radius allows, Δd = 1 − 2a: its radius is the blend
    let a = (1.0 - v) / 2.0;
    let r = radius_of(law, a);
    assert!(r >= blend * (1.0 - 1e-9), "{r} < {blend}");
    assert!((r - blend).abs() < 1e-6 * blend, "{r} vs {blend}");
    assert!(
        j.binding.iter().any(|b| b.limit == "min_blend_mm"),
        "{:?}",
        j.binding
    );
}

#[test]
fn a_line_next_to_a_smooth_piece_gets_its_fillets() {
    let laws = JumpLaws {
        rise: MotionLaw::Line,
        fall: MotionLaw::Cycloidal,
    };
    // sharp corners: a = 2H / (2π r_in tan β_f) still, the rise a line of slope H / L_r
    let j = &optimize(&problem(laws, 1, 0.0)).unwrap().per_jumps[0];
    assert!(j.verified, "{:?}", j.checks);
    let a_min = 2.0 * H / (TAU * R_IN * 80f64.to_radians().tan());
    let sharp = 1.0 - 2.0 * a_min;
    assert!((j.value.unwrap() - sharp).abs() < 1e-9);
    // 0.2 mm fillets at the slope corner (crest) and the valley: verified, the law filleted
    // (no sharp corner), within a little of the sharp optimum
    let j = &optimize(&problem(laws, 1, 0.0002)).unwrap().per_jumps[0];
    assert!(j.verified, "{:?}", j.checks);
    let law = j.law.as_ref().unwrap();
    assert!(law.corners().is_empty(), "{:?}", law.corners());
    assert!(
        j.fillets.iter().filter(|&&r| r > 0.0).count() >= 2,
        "{:?}",
        j.fillets
    );
    assert!(
        (j.value.unwrap() - sharp).abs() < 2e-3,
        "{} vs {sharp}",
        j.value.unwrap()
    );
}

/// Rocking amplitude of a k = 1 oscar law with the given shares.
fn rocking_of(p: &Problem, a: f64, w: f64) -> Option<f64> {
    let law = oscar(
        R_P,
        &OscarParams {
            jumps: 1,
            stroke: H,
            advance_fraction: a,
            dwell_fraction: w,
            blend: 0.0,
            rise_law: p.laws.rise,
            fall_law: p.laws.fall,
        },
    )
    .ok()?;
    let l = &p.limits;
    let ok = law.max_fall_angle(R_IN) <= l.max_fall_angle
        && law.max_rise_angle(R_IN) <= l.max_rise_angle;
    let c = &p.capsule;
    ok.then(|| rocking_amplitude(&law, c.sliders, c.loads.mass, c.omega))
}

#[test]
fn min_rocking_beats_a_grid_and_the_rocking_limit_binds() {
    let mut p = problem(both(MotionLaw::Cycloidal), 1, 0.0);
    p.objective = Objective::MinRocking;
    let j = &optimize(&p).unwrap().per_jumps[0];
    assert!(j.verified, "{:?}", j.checks);
    let best = j.value.unwrap();
    let law = j.law.as_ref().unwrap();
    let c = &p.capsule;
    assert!((best - rocking_amplitude(law, c.sliders, c.loads.mass, c.omega)).abs() <= 1e-15);
    // the search's space: fall slope from 15 % to 100 % of the limit, dwell up to half a jump
    let a_min = 2.0 * H / (TAU * R_IN * p.limits.max_fall_angle.tan());
    let mut grid = f64::INFINITY;
    for i in 0..=12 {
        let a = a_min / (0.15 + 0.85 * i as f64 / 12.0);
        for m in 0..=6 {
            let w = 0.5 * m as f64 / 6.0;
            if let Some(r) = rocking_of(&p, a, w) {
                grid = grid.min(r);
            }
        }
    }
    assert!(grid.is_finite());
    assert!(best <= grid * (1.0 + 1e-6), "search {best} > grid {grid}");
    // Δd's optimum rocks more; a rocking limit halfway trades Δd for it
    let fast = problem(both(MotionLaw::Cycloidal), 1, 0.0);
    let j0 = &optimize(&fast).unwrap().per_jumps[0];
    let r0 = rocking_amplitude(j0.law.as_ref().unwrap(), c.sliders, c.loads.mass, c.omega);
    assert!(r0 > best);
    let mut limited = fast.clone();
    limited.limits.max_rocking_moment = Some(0.5 * (r0 + best));
    let j1 = &optimize(&limited).unwrap().per_jumps[0];
    assert!(j1.verified, "{:?}", j1.checks);
    let r1 = rocking_amplitude(j1.law.as_ref().unwrap(), c.sliders, c.loads.mass, c.omega);
    assert!(r1 <= 0.5 * (r0 + best));
    assert!(j1.value.unwrap() < j0.value.unwrap());
    assert!(
        j1.binding
            .iter()
            .any(|b| b.limit == "max_rocking_moment_mnm" && b.gain_per_unit.is_finite()),
        "{:?}",
        j1.binding
    );
}
