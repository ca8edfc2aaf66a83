//! Closed-form checks of the free capsule.

use super::*;
use crate::stickslip::SteadyState;
use crate::stickslip::{WallParams, simulate_capsule};
use camdesign::{CamLaw, MotionLaw, OscarParams, oscar};
use proptest::prelude::*;

fn rpm(r: f64) -> f64 {
    r * std::f64::consts::TAU / 60.0
}

fn law(jumps: u32, advance: f64, dwell: f64) -> CamLaw {
    oscar(
        0.010,
        &OscarParams {
            jumps,
            stroke: 0.010,
            advance_fraction: advance,
            dwell_fraction: dwell,
            blend: 0.0,
            rise_law: MotionLaw::Line,
            fall_law: MotionLaw::Line,
        },
    )
    .unwrap()
}

fn gait(law: &CamLaw, wall: &WallParams, load: f64, model: WallModel, r: f64) -> Gait {
    let s = LocomotionSettings::new(model, 12, rpm(r));
    locomote(law, wall, &Load::constant_n(load), &s).unwrap()
}

/// A nearly rigid wall (`k` = 1e9 N/m, no damping) with Coulomb friction and no load: the
/// retracting sliders hold (`n_ret L_s ≥ (n_adv + n_dwell) mu_k N`), so the capsule moves at
/// `V_kin = R f / d_ret`, `R / d_ret` per revolution, at every cam speed.
#[test]
fn gait_rigid_coulomb_wall_moves_at_the_kinematic_speed() {
    let rigid = WallParams {
        stiffness: 1e9,
        damping: 0.0,
        ..WallParams::PAPER
    };
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let d = law.duty();
    let per_rev = 0.010 / d.retract;
    let mut seen = vec![];
    for r in [1.0, 10.0, 60.0] {
        let g = gait(&law, &rigid, 0.0, WallModel::KvCoulomb, r);
        assert!(g.converged, "{g:?}");
        assert!((g.kinematic_per_rev_m - per_rev).abs() < 1e-12, "{g:?}");
        // the wall stretches 2 mu_k N / k = 0.28 nm: 3e-8 of the stroke
        assert!((g.speed_ratio - 1.0).abs() < 1e-6, "{r} rpm: {g:?}");
        seen.push(g.distance_per_rev_m);
    }
    // the same per revolution at any speed (rate independent)
    assert!((seen[0] - seen[2]).abs() < 1e-9 * seen[0], "{seen:?}");
}

/// The compliant wall in the quasi-static limit (derivation in docs/models.md): `n` sliders,
/// one falling at a time (`a = 1/n`, no dwell), Kelvin–Voigt–Coulomb wall without damping.
/// The faller unloads its patch from `F_old` to `−mu_k N` over `(F_old + mu_k N)/k` of its
/// fall, the capsule giving way by that over the `n − 1` holding sliders; each retractor so
/// gains `Δ = 2 (F_ext + n mu_k N)/(n (n − 1))` per period, the oldest ends at
/// `mu_k N + 2 F_ext/n`, and `V / V_kin = 1 − 2 (F_ext + n mu_k N)/(n k H)`:
/// at `F_ext = 0`, `1 − 2 mu_k N/(k H)` = 0.78462 for the paper's wall and a 10 mm stroke.
#[test]
fn gait_compliant_wall_matches_the_quasi_static_figure() {
    let w = WallParams {
        damping: 0.0,
        ..WallParams::PAPER
    };
    let law = law(1, 1.0 / 12.0, 0.0);
    let expected = 1.0 - 2.0 * w.friction_limit / (w.stiffness * 0.010);
    assert!((expected - 0.784_615).abs() < 1e-6);
    for r in [1.0, 10.0] {
        let g = gait(&law, &w, 0.0, WallModel::KvCoulomb, r);
        assert!(g.converged, "{g:?}");
        let err = (g.speed_ratio - expected).abs() / expected;
        assert!(err < 0.01, "{r} rpm: ratio {} vs {expected}", g.speed_ratio);
    }
    // with the paper's damping the figure holds in the quasi-static limit (c v ≪ mu_k N)
    let g = gait(&law, &WallParams::PAPER, 0.0, WallModel::KvCoulomb, 0.2);
    assert!(g.converged, "{g:?}");
    assert!((g.speed_ratio - expected).abs() / expected < 0.01, "{g:?}");
}

/// A symmetric law (`Δd = 0`: rise and fall of half a revolution each) goes nowhere with a
/// wall that treats both directions alike: `kv-coulomb`, and `paper` with `tau_ret = tau_adv`
/// (with the paper's 0.45 s and 0.02 s the advance relaxes faster and the capsule backs).
#[test]
fn gait_symmetric_law_has_zero_mean_speed() {
    let law = law(1, 0.5, 0.0);
    assert!(law.duty().asymmetry().abs() < 1e-12);
    let even = WallParams {
        tau_advance: 0.45,
        ..WallParams::PAPER
    };
    for (model, wall) in [
        (WallModel::KvCoulomb, WallParams::PAPER),
        (WallModel::Paper, even),
    ] {
        let g = gait(&law, &wall, 0.0, model, 10.0);
        assert!(g.converged, "{g:?}");
        let kin = g.kinematic_per_rev_m;
        match model {
            WallModel::KvCoulomb => assert!(g.distance_per_rev_m.abs() < 1e-6 * kin, "{g:?}"),
            // Algorithm 1 is first order in the step: 0.25 % of V_kin at 3600 steps, less
            // than half of it at 7200
            WallModel::Paper => {
                assert!(g.distance_per_rev_m.abs() < 0.01 * kin, "{g:?}");
                let fine = g.step_check_per_rev_m.unwrap();
                assert!(fine.abs() < 0.5 * g.distance_per_rev_m.abs(), "{g:?}");
            }
        }
    }
    let backs = gait(&law, &WallParams::PAPER, 0.0, WallModel::Paper, 10.0);
    assert!(backs.distance_per_rev_m < 0.0, "{backs:?}");
}

/// The balance holds at every step (to rounding) and the mean wall force is the load.
#[test]
fn gait_balances_the_load() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    for model in WallModel::ALL {
        let g = gait(&law, &WallParams::PAPER, 0.3, model, 10.0);
        assert!(g.max_residual_n < 1e-12, "{model}: {g:?}");
        assert!((g.mean_wall_force_n - 0.3).abs() < 1e-12, "{model}: {g:?}");
        assert!((g.mean_load_n - 0.3).abs() < 1e-12, "{model}: {g:?}");
    }
}

/// A constant load beyond what every slider can hold (`n L_s`) has no balance: a runaway.
#[test]
fn gait_overload_is_a_runaway() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let g = gait(&law, &WallParams::PAPER, 2.0, WallModel::KvCoulomb, 10.0);
    assert_eq!(g.status, SteadyState::Runaway, "{g:?}");
    assert!(!g.converged);
}

/// The rigid Coulomb wall's speed–load line, derived window by window for the paper's k = 1
/// cam (n = 12; per slider period `P`: 11 retracting and 1 falling for 0.911 P, 10
/// retracting, 1 falling, 1 in dwell for `w/P` = 0.0686 P, 10 retracting and 2 falling for
/// `a/P − 1` = 0.02 P). A window holds the capsule at `V_kin` while its retractors can carry
/// the load, `F ≤ (n_ret − n_fall − n_dwell) L_s`; past that a slider that does not retract
/// sticks and sets the speed: 0 with one in dwell, `−v_fall` (`v_fall/V_kin = d_ret/a`)
/// with a falling one. Below 8 × 0.14 = 1.12 N the capsule moves at `V_kin`; from 1.12 N to
/// 1.4 N at `V_kin (1 − 0.0686 − 0.02 (1 + d_ret/a))` = 0.6975 `V_kin`; above 10 × 0.14 =
/// 1.4 N the main window drives it back: the stall load is 1.4 N, 1.1 % above the clamped
/// (ideal) mean of 1.385 N.
#[test]
fn stall_load_of_a_rigid_wall_is_the_main_window_capacity() {
    let rigid = WallParams {
        stiffness: 1e9,
        damping: 0.0,
        ..WallParams::PAPER
    };
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let d = law.duty();
    let below = gait(&law, &rigid, 1.11, WallModel::KvCoulomb, 10.0);
    // within a step of the events: 4e-6 at 3600 steps
    assert!((below.speed_ratio - 1.0).abs() < 1e-5, "{below:?}");
    let dwell = 0.005714 * 12.0;
    let double = 0.085 * 12.0 - 1.0;
    let mid = 1.0 - dwell - double * (1.0 + d.retract / d.advance);
    assert!((mid - 0.6975).abs() < 1e-4, "{mid}");
    let g = gait(&law, &rigid, 1.3, WallModel::KvCoulomb, 10.0);
    assert!((g.speed_ratio - mid).abs() < 2e-3, "{mid}: {g:?}");
    let mut s = LocomotionSettings::new(WallModel::KvCoulomb, 12, rpm(10.0));
    s.run.steps_per_rev = 1800;
    let stall = stall_load(&law, &rigid, &Load::NONE, &s, 1e-3).unwrap();
    assert!(stall.converged, "{stall:?}");
    assert!((stall.load_n - 10.0 * 0.14).abs() < 2e-3, "{stall:?}");
    let ideal = crate::IdealThrust::new(&law, 12, 0.14, 0.0);
    assert!(
        (stall.load_n / ideal.mean - 1.011).abs() < 2e-3,
        "{stall:?}"
    );
}

/// On the paper's wall (`kv-coulomb`) the free capsule still moves under a load equal to the
/// clamped thrust: the stall load lies above it (the set-valued friction of a
/// rate-independent wall makes the clamped capsule one point of the set at `V = 0`).
#[test]
fn gait_at_the_clamped_thrust_still_moves_on_the_paper_wall() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let wall = WallParams::PAPER;
    let clamped = simulate_capsule(
        &law,
        &wall,
        &crate::stickslip::StickSlipSettings::new(WallModel::KvCoulomb, 12, rpm(10.0)),
    )
    .unwrap();
    let thrust = clamped.summary.mean_thrust_n;
    let g = gait(&law, &wall, thrust, WallModel::KvCoulomb, 10.0);
    assert!(g.converged, "{g:?}");
    assert!(
        g.speed_ratio > 0.1 && g.speed_ratio < 0.3,
        "{thrust} N: {g:?}"
    );
}

/// Mass: a light capsule moves as the quasi-static one.
#[test]
fn gait_light_capsule_is_quasi_static() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let mut s = LocomotionSettings::new(WallModel::KvCoulomb, 12, rpm(10.0));
    let q = locomote(&law, &WallParams::PAPER, &Load::NONE, &s).unwrap();
    s.mass = 0.005; // 5 g
    let m = locomote(&law, &WallParams::PAPER, &Load::NONE, &s).unwrap();
    assert!(m.converged, "{m:?}");
    let rel = (m.distance_per_rev_m - q.distance_per_rev_m).abs() / q.distance_per_rev_m;
    assert!(rel < 0.01, "{rel}: {m:?} vs {q:?}");
}

#[test]
fn load_capstan_and_viscous_parts() {
    let l = Load {
        drag: 0.1,
        viscous: 2.0,
        tether_base: 0.05,
        tether_wrap: std::f64::consts::PI,
        tether_friction: 0.2,
    };
    let tether = 0.05 * (0.2 * std::f64::consts::PI).exp();
    assert!((l.constant() - (0.1 + tether)).abs() < 1e-15);
    assert!((l.at(0.003) - (0.1 + tether + 0.006)).abs() < 1e-15);
    assert!(l.validate().is_ok());
    let bad = Load { viscous: -1.0, ..l };
    assert!(bad.validate().is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// More load, less speed (both models, coarse steps, no step check).
    #[test]
    fn gait_speed_falls_with_load(f1 in 0.0f64..1.0, df in 0.02f64..0.4, paper in any::<bool>()) {
        let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
        let model = if paper { WallModel::Paper } else { WallModel::KvCoulomb };
        let mut s = LocomotionSettings::new(model, 12, rpm(10.0));
        s.run.steps_per_rev = 720;
        s.run.step_check = false;
        let at = |f: f64| locomote(&law, &WallParams::PAPER, &Load::constant_n(f), &s).unwrap();
        let (a, b) = (at(f1), at(f1 + df));
        prop_assert!(b.distance_per_rev_m < a.distance_per_rev_m,
            "{} N: {} m, {} N: {} m", f1, a.distance_per_rev_m, f1 + df, b.distance_per_rev_m);
    }
}
