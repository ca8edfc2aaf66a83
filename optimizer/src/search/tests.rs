//! Tests of the outer search and the verification (brute forces and closed forms).

use super::*;
use crate::problem::{Capsule, Family, JumpLaws, Limits};
use crate::verify::verify;
use camdesign::{DriveModel, SliderLoads};
use camdesign::{OscarParams, oscar};
use capsule::IdealThrust;
use capsule::stickslip::{StickSlipSettings, WallModel, WallParams, simulate_capsule};

fn capsule(spring: f64, mass: f64) -> Capsule {
    Capsule {
        sliders: 12,
        pitch_radius: 0.010,
        inner_radius: 0.009,
        tip_radius: 0.0,
        loads: SliderLoads {
            mass,
            spring_rate: spring,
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

fn limits() -> Limits {
    Limits {
        stroke_min: 0.010,
        stroke_max: 0.010,
        max_fall_angle: 80f64.to_radians(),
        max_rise_angle: 45f64.to_radians(),
        min_blend: 0.0,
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
    }
}

fn problem(limits: Limits, jumps: Vec<u32>) -> Problem {
    Problem {
        capsule: capsule(5000.0, 0.0015),
        limits,
        objective: Objective::Asymmetry,
        family: Family::Oscar,
        laws: JumpLaws::default(),
        jumps,
    }
}

#[test]
fn optimize_loose_limits_give_the_analytic_straight_fall_optimum() {
    // sharp corners allowed, no dwell: Δd = 1 − 2 k L_f / (2π r_p), L_f = H / m_max
    let p = problem(limits(), vec![1, 2, 3]);
    let r = optimize(&p).unwrap();
    for j in &r.per_jumps {
        let k = j.jumps as f64;
        let m_max = 0.009 * 80f64.to_radians().tan() / 0.010;
        let expected = 1.0 - 2.0 * k * (0.010 / m_max) / (TAU * 0.010);
        let v = j.value.unwrap();
        assert!(j.verified, "{:?}", j.checks);
        assert!((v - expected).abs() < 1e-6, "k = {k}: {v} vs {expected}");
    }
    assert_eq!(r.best, Some(0));
}

#[test]
fn optimize_with_blends_and_dwell_beats_brute_force() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    let p = problem(l.clone(), vec![1]);
    let r = optimize(&p).unwrap();
    let best = &r.per_jumps[0];
    assert!(best.verified, "{:?}", best.checks);
    let v = best.value.unwrap();
    // brute force over the oscar family: advance, dwell, one blend
    let advances: Vec<f64> = (0..30).map(|i| 0.02 + 0.003 * i as f64).collect();
    let dwells: Vec<f64> = (0..8).map(|i| 0.004 + 0.001 * i as f64).collect();
    let (brute, _) = brute_force(&p, &advances, &dwells, &[0.0002, 0.0003, 0.0005], &[0.5]);
    assert!(brute > 0.0, "the grid found nothing feasible");
    assert!(v >= brute - 1e-6, "optimiser {v} < brute force {brute}");
}

/// The best oscar law of a grid (advance, dwell, blend, preload) meeting every limit, and
/// every grid design's peak torque; the sharp height is bisected so the filleted law has
/// exactly the stroke asked.
fn brute_force(
    p: &Problem,
    advances: &[f64],
    dwells: &[f64],
    blends: &[f64],
    preloads: &[f64],
) -> (f64, Vec<f64>) {
    let mut best = f64::NEG_INFINITY;
    let mut peaks = Vec::new();
    for &a in advances {
        for &w in dwells {
            for &blend in blends {
                let params = |h: f64| OscarParams {
                    jumps: 1,
                    stroke: h,
                    advance_fraction: a,
                    dwell_fraction: w,
                    blend,
                    rise_law: camdesign::MotionLaw::Line,
                    fall_law: camdesign::MotionLaw::Line,
                };
                let stroke_at = |h: f64| {
                    oscar(0.010, &params(h))
                        .map(|l| l.stroke())
                        .unwrap_or(f64::NAN)
                };
                let (mut lo, mut hi) = (0.010, 0.0105);
                if !(stroke_at(hi) >= 0.010) {
                    continue;
                }
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if stroke_at(mid) < 0.010 {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                let corners = params(hi).corners();
                for &f0 in preloads {
                    let (law, checks) = verify(p, &corners, &vec![blend; corners.len()], f0);
                    let Some(law) = law else { continue };
                    let loads = SliderLoads {
                        preload: f0,
                        ..p.capsule.loads
                    };
                    if let Ok(m) = DriveModel::new(&law, 12, loads, 0.0, 0.009) {
                        peaks.push(m.peak_drive_and_brake(p.capsule.omega).0.value);
                    }
                    if checks.iter().all(|c| c.ok) {
                        best = best.max(law.duty().asymmetry());
                    }
                }
            }
        }
    }
    (best, peaks)
}

#[test]
fn optimize_beats_brute_force_when_torque_binds() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    l.min_separation_margin = Some(0.1);
    let preloads = [0.5, 2.0, 5.0];
    let advances: Vec<f64> = (0..24).map(|i| 0.03 + 0.004 * i as f64).collect();
    let (dwells, blends) = ([0.004, 0.006, 0.01], [0.0002, 0.0004]);
    // a torque limit that half of the grid's designs break
    let (_, mut peaks) = brute_force(
        &problem(l.clone(), vec![1]),
        &advances,
        &dwells,
        &blends,
        &preloads,
    );
    peaks.sort_by(f64::total_cmp);
    l.max_motor_torque = Some(peaks[peaks.len() / 2]);
    let p = problem(l, vec![1]);
    let (brute, _) = brute_force(&p, &advances, &dwells, &blends, &preloads);
    assert!(brute > 0.0, "the grid found nothing feasible");
    let j = &optimize(&p).unwrap().per_jumps[0];
    assert!(j.verified, "{:?}", j.checks);
    let t = j
        .checks
        .iter()
        .find(|c| c.limit == "max_motor_torque_mnm")
        .unwrap();
    assert!(t.ok);
    assert!(
        j.value.unwrap() >= brute - 1e-6,
        "optimiser {:?} < brute force {brute}",
        j.value
    );
}

#[test]
fn fall_chain_search_beats_a_grid_of_its_outer_space() {
    // as examples/oscar-torque-limited.toml: the torque limit binds and the best fall is a
    // chain; the global search must reach the best point of a 25 × 25 grid over
    // the same outer space (fall shape, preload), every point meeting every limit
    let mut l = limits();
    l.min_blend = 0.0003;
    l.min_separation_margin = Some(0.1);
    l.max_motor_torque = Some(0.300);
    for k in [1, 2] {
        let p = Problem {
            family: Family::FallChain { segments: 3 },
            ..problem(l.clone(), vec![k])
        };
        let j = &optimize(&p).unwrap().per_jumps[0];
        assert!(j.verified, "k = {k}: {:?}", j.checks);
        let grid = Search::with_designs(&p, k, Designs::default());
        for a in 0..25 {
            for b in 0..25 {
                grid.point(&[a as f64 / 24.0, b as f64 / 24.0]);
            }
        }
        let best = grid.best_feasible(grid.active_limits(), 1);
        let brute = best.first().expect("the grid found a feasible point").score;
        let v = j.value.unwrap();
        assert!(v >= brute - 1e-6, "k = {k}: search {v} < grid {brute}");
    }
}

#[test]
fn optimize_rounds_every_crest_to_the_tip() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    let mut p = problem(l, vec![1, 2]);
    p.capsule.tip_radius = 0.0005;
    for j in optimize(&p).unwrap().per_jumps {
        assert!(j.verified, "{:?}", j.checks);
        let law = j.law.unwrap();
        assert!(law.radii().min_convex.unwrap() >= 0.0005 - 1e-12);
        assert!(law.surface(0.0005).is_ok());
        assert!(
            j.checks
                .iter()
                .any(|c| c.limit == "follower.tip_radius_mm" && c.ok)
        );
    }
}

#[test]
fn min_ripple_beats_a_grid_of_advance_and_dwell() {
    // min-ripple is not served by the LP's longest rise: the outer search also chooses the
    // dwell, and must reach the least ripple of a grid over the oscar family's advance and
    // dwell (sharp corners, so every grid law has exactly the stroke)
    let mut l = limits();
    l.min_dwell_fraction = 0.004;
    let mut p = problem(l, vec![1]);
    p.objective = Objective::MinRipple;
    let j = optimize(&p).unwrap().per_jumps[0].clone();
    assert!(j.verified, "{:?}", j.checks);
    let v = j.value.unwrap();
    let mut grid = f64::INFINITY;
    for ai in 0..60 {
        for wi in 0..40 {
            let (a, w) = (0.02 + 0.0025 * ai as f64, 0.004 + 0.0025 * wi as f64);
            let params = OscarParams {
                jumps: 1,
                stroke: 0.010,
                advance_fraction: a,
                dwell_fraction: w,
                blend: 0.0,
                rise_law: camdesign::MotionLaw::Line,
                fall_law: camdesign::MotionLaw::Line,
            };
            let corners = params.corners();
            let (law, checks) = verify(&p, &corners, &vec![0.0; corners.len()], 0.5);
            if let Some(law) = law
                && checks.iter().all(|c| c.ok)
            {
                let cv = IdealThrust::new(&law, 12, 0.14, 0.0).ripple_cv().unwrap();
                grid = grid.min(cv);
            }
        }
    }
    assert!(grid.is_finite(), "the grid found nothing feasible");
    assert!(v <= grid + 1e-9, "search cv {v} > grid {grid}");
}

#[test]
fn optimize_other_objectives_are_consistent() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    let base = problem(l, vec![1]);
    let asym = optimize(&base).unwrap().per_jumps[0].clone();
    let law_a = asym.law.clone().unwrap();
    let cv_a = IdealThrust::new(&law_a, 12, 0.14, 0.0).ripple_cv().unwrap();
    // min-ripple: never more ripple than the asymmetry optimum, and its value is the cv
    let mut p = base.clone();
    p.objective = Objective::MinRipple;
    let j = optimize(&p).unwrap().per_jumps[0].clone();
    assert!(j.verified);
    let cv = IdealThrust::new(j.law.as_ref().unwrap(), 12, 0.14, 0.0)
        .ripple_cv()
        .unwrap();
    assert!(
        (j.value.unwrap() - cv).abs() < 1e-12 && cv <= cv_a + 1e-12,
        "{cv} vs {cv_a}"
    );
    // ideal thrust: the same law as the asymmetry optimum, in newtons
    p.objective = Objective::IdealThrust;
    let j = optimize(&p).unwrap().per_jumps[0].clone();
    assert!((j.value.unwrap() - 12.0 * 0.14 * asym.value.unwrap()).abs() < 1e-9);
    // viscoelastic thrust: its value is the kv-coulomb mean of the verified law, re-simulated
    p.objective = Objective::ViscoelasticThrust;
    let j = optimize(&p).unwrap().per_jumps[0].clone();
    assert!(j.verified);
    let mut s = StickSlipSettings::new(WallModel::KvCoulomb, 12, p.capsule.omega);
    s.steps_per_rev = 3600;
    let run = simulate_capsule(j.law.as_ref().unwrap(), &p.capsule.wall, &s).unwrap();
    assert!(run.summary.converged);
    assert!(
        (j.value.unwrap() - run.summary.mean_thrust_n).abs() < 1e-6,
        "{:?} vs {}",
        j.value,
        run.summary.mean_thrust_n
    );
    assert!(
        j.value.unwrap() < 12.0 * 0.14 * j.asymmetry.unwrap(),
        "the wall lowers the ideal thrust"
    );
}

#[test]
fn optimize_reports_named_conflict_when_infeasible() {
    let mut l = limits();
    l.max_fall_angle = 30f64.to_radians();
    l.max_rise_angle = 10f64.to_radians();
    let p = problem(l, vec![3]);
    let r = optimize(&p).unwrap();
    let j = &r.per_jumps[0];
    assert_eq!(j.outcome, JumpStatus::Infeasible);
    assert!(!j.search_converged);
    let msg = j.message.as_ref().unwrap();
    assert!(
        msg.contains("stroke 10 mm cannot be reached with max_fall_angle_deg = 30"),
        "{msg}"
    );
    assert!(msg.contains("max_rise_angle_deg"), "{msg}");
    assert!(r.best.is_none());
}

#[test]
fn optimize_fall_angle_gain_matches_finite_difference() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    let p = problem(l.clone(), vec![1]);
    let r = optimize(&p).unwrap();
    let j = &r.per_jumps[0];
    let g = j
        .binding
        .iter()
        .find(|b| b.limit == "max_fall_angle_deg")
        .expect("the fall angle binds")
        .gain_per_unit;
    let mut l2 = l.clone();
    l2.max_fall_angle += 0.01f64.to_radians();
    let v2 = optimize(&problem(l2, vec![1])).unwrap().per_jumps[0]
        .value
        .unwrap();
    let fd = (v2 - j.value.unwrap()) / 0.01;
    // the duals hold the fillet coefficients at the converged angles: agreement to 5 %
    assert!(
        (g - fd).abs() < 0.05 * fd.abs() + 1e-6,
        "dual {g} vs fd {fd}"
    );
    let gb = j
        .binding
        .iter()
        .find(|b| b.limit == "min_blend_mm")
        .expect("min blend binds")
        .gain_per_unit;
    let mut l3 = l.clone();
    l3.min_blend += 0.00001;
    let v3 = optimize(&problem(l3, vec![1])).unwrap().per_jumps[0]
        .value
        .unwrap();
    let fdb = (v3 - j.value.unwrap()) / 0.01;
    assert!(
        gb < 0.0 && (gb - fdb).abs() < 0.05 * fdb.abs() + 1e-6,
        "dual {gb} vs fd {fdb}"
    );
}

#[test]
fn optimize_torque_limit_is_met_and_verified() {
    let mut l = limits();
    l.min_blend = 0.0002;
    l.min_dwell_fraction = 0.004;
    l.min_separation_margin = Some(0.1);
    let free = optimize(&problem(l.clone(), vec![1])).unwrap().per_jumps[0].clone();
    // ask for 80 % of the unconstrained design's peak torque
    let model_peak = {
        let law = free.law.as_ref().unwrap();
        let loads = SliderLoads {
            preload: free.preload,
            ..capsule(5000.0, 0.0015).loads
        };
        DriveModel::new(law, 12, loads, 0.0, 0.009)
            .unwrap()
            .peak_drive_and_brake(10.0 * TAU / 60.0)
            .0
            .value
    };
    l.max_motor_torque = Some(0.8 * model_peak);
    for family in [Family::Oscar, Family::FallChain { segments: 3 }] {
        let mut p = problem(l.clone(), vec![1]);
        p.family = family;
        let r = optimize(&p).unwrap();
        let j = &r.per_jumps[0];
        if j.outcome == JumpStatus::Optimal {
            assert!(j.verified);
            let t = j
                .checks
                .iter()
                .find(|c| c.limit == "max_motor_torque_mnm")
                .unwrap();
            assert!(t.ok && t.value <= t.bound + 1e-6);
            assert!(
                j.value.unwrap() <= free.value.unwrap() + 1e-9,
                "a limit cannot help"
            );
        } else {
            assert!(
                j.message.as_ref().unwrap().contains("max_motor_torque_mnm"),
                "{:?}",
                j.message
            );
        }
    }
}
