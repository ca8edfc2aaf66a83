//! Monotonicity of the optimum in its limits, over random limit sets (proptest; CI fixes the
//! seed): relaxing one limit never makes the optimum worse by more than 1e-6, and adding a
//! limit that the optimum already meets never changes it by more than 1e-6 — for the
//! asymmetry, min-ripple and min-rocking objectives. Every value also lies within its proven
//! bound where the objective has one.
//!
//! Not yet for `min-peak-torque`: its objective is a maximum over the revolution of a law with
//! searched fillets, a rugged function of the outer point, and these tests still find
//! relaxations that cost it up to 0.7 % (the search is not global enough for it yet;
//! docs/models.md says so).

use std::f64::consts::TAU;

use camdesign::SliderLoads;
use capsule::stickslip::WallParams;
use optimizer::{
    Capsule, Family, JumpLaws, Limits, Objective, OptimizeResult, Problem, optimize, verify,
};
use proptest::prelude::*;

const TOL: f64 = 1e-6;

fn problem(objective: Objective, limits: Limits) -> Problem {
    Problem {
        capsule: Capsule {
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
        },
        limits,
        objective,
        family: Family::Oscar,
        laws: JumpLaws::default(),
        jumps: vec![1],
    }
}

fn value(r: &OptimizeResult) -> Option<f64> {
    r.best.and_then(|i| r.per_jumps[i].value)
}

/// `a` at least as good as `b` (within [`TOL`]) for the objective's sense.
fn no_worse(min: bool, a: f64, b: f64) -> bool {
    if min { a <= b + TOL } else { a >= b - TOL }
}

fn objective(i: usize) -> Objective {
    [
        Objective::Asymmetry,
        Objective::MinRipple,
        Objective::MinRocking,
    ][i]
}

/// One random limit set: slopes, fillet, dwell, preload range and, for some, a torque limit.
fn limits(
    fall: f64,
    rise: f64,
    blend: f64,
    dwell: f64,
    preload: (f64, f64),
    torque: Option<f64>,
) -> Limits {
    Limits {
        stroke_min: 0.010,
        stroke_max: 0.010,
        max_fall_angle: fall.to_radians(),
        max_rise_angle: rise.to_radians(),
        min_blend: blend * 1e-3,
        min_radius_margin: 0.0,
        min_dwell_fraction: dwell,
        preload_min: preload.0,
        preload_max: preload.0 + preload.1,
        max_motor_torque: torque.map(|t| t * 1e-3),
        max_brake_torque: None,
        max_ripple_cv: None,
        min_separation_margin: None,
        max_rocking_moment: None,
        max_contact_stress: None,
        min_yield_margin: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8))]

    /// Relaxing one limit (a steeper fall or rise allowed, a smaller fillet, a wider preload
    /// range, a higher torque limit) never makes the optimum worse.
    #[test]
    fn relaxing_a_limit_never_makes_the_optimum_worse(
        obj in 0usize..3,
        fall in 60.0..82.0f64,
        rise in 30.0..60.0f64,
        blend in 0.15..0.6f64,
        dwell in 0.0..0.02f64,
        preload in (0.5..3.0f64, 0.0..4.0f64),
        torque in proptest::option::of(300.0..900.0f64),
        which in 0usize..5,
        by in 0.05..0.3f64,
    ) {
        let objective = objective(obj);
        let a = limits(fall, rise, blend, dwell, preload, torque);
        let mut b = a.clone();
        match which {
            0 => b.max_fall_angle = (fall * (1.0 + 0.05 * by)).min(85.0).to_radians(),
            1 => b.max_rise_angle = (rise * (1.0 + by)).to_radians(),
            2 => b.min_blend *= 1.0 - by,
            3 => b.preload_max += 2.0 * by,
            _ => b.max_motor_torque = b.max_motor_torque.map(|t| t * (1.0 + by)),
        }
        let (pa, pb) = (problem(objective, a), problem(objective, b));
        let (ra, rb) = (optimize(&pa).unwrap(), optimize(&pb).unwrap());
        if let Some(va) = value(&ra) {
            let vb = value(&rb);
            prop_assert!(vb.is_some(), "{objective:?}: the looser limits found nothing ({va} before)");
            let vb = vb.unwrap();
            prop_assert!(
                no_worse(objective.minimises(), vb, va),
                "{objective:?}, relaxing limit {which}: {va} -> {vb}"
            );
            for (r, v) in [(&ra, va), (&rb, vb)] {
                if let Some(g) = r.bound.gap(v, objective.minimises()) {
                    prop_assert!(g >= -1e-9, "{objective:?}: {v} beyond its bound (gap {g})");
                }
            }
        }
    }

    /// Adding a torque limit that the optimum already meets (5 % above its peak drive
    /// torque) never changes the optimum.
    #[test]
    fn adding_a_met_limit_never_changes_the_optimum(
        obj in 0usize..3,
        fall in 60.0..82.0f64,
        rise in 30.0..60.0f64,
        blend in 0.15..0.6f64,
        dwell in 0.0..0.02f64,
        preload in (0.5..3.0f64, 0.0..4.0f64),
        margin in 1.01..1.5f64,
    ) {
        let objective = objective(obj);
        let a = limits(fall, rise, blend, dwell, preload, None);
        let pa = problem(objective, a.clone());
        let ra = optimize(&pa).unwrap();
        let Some(va) = value(&ra) else { return Ok(()) };
        let best = &ra.per_jumps[ra.best.unwrap()];
        // the optimum's exact peak drive torque, from a verification with a loose torque limit
        let mut probe = pa.clone();
        probe.limits.max_motor_torque = Some(1e3);
        let (_, checks) = verify(&probe, &best.corners, &best.fillets, best.preload);
        let peak = checks
            .iter()
            .find(|c| c.limit == "max_motor_torque_mnm")
            .map(|c| c.value - c.tolerance)
            .unwrap();
        let mut b = a;
        b.max_motor_torque = Some(peak * margin * 1e-3);
        let pb = problem(objective, b);
        let (_, checks) = verify(&pb, &best.corners, &best.fillets, best.preload);
        prop_assume!(checks.iter().all(|c| c.ok));
        let rb = optimize(&pb).unwrap();
        let vb = value(&rb);
        prop_assert!(vb.is_some(), "{objective:?}: a met limit made it infeasible");
        let vb = vb.unwrap();
        prop_assert!(
            (va - vb).abs() <= TOL,
            "{objective:?}: adding a met torque limit ({:.1} mN·m) changed {va} -> {vb}",
            peak * margin
        );
    }
}
