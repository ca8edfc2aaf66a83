//! The capsule runner: steady states, the step check and its refinement, the trace and its
//! replay, the settings.

use std::f64::consts::TAU;

use camdesign::{CamLaw, OscarParams, oscar, polyline};
use capsule::stickslip::{
    MAX_SLIDER_STEPS, PaperWall, SteadyState, StickSlip, StickSlipSettings, StickSlipSummary,
    TargetSign, WallContact, WallModel, WallParams, WallSample, simulate_capsule,
};
use capsule::{CapsuleError, ideal_mean_thrust};

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The paper's single-jump cam (k = 1, Δd ≈ 0.824, a short dwell after the fall).
fn paper_cam() -> CamLaw {
    oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap()
}

/// The same cam without its dwell; its corners fall on the samples at 3600 steps.
fn no_dwell_cam() -> CamLaw {
    oscar(
        0.010,
        &OscarParams {
            jumps: 1,
            stroke: 0.010,
            advance_fraction: 0.085,
            dwell_fraction: 0.0,
            blend: 0.0,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap()
}

fn rpm(r: f64) -> f64 {
    r * TAU / 60.0
}

fn run(
    law: &CamLaw,
    model: WallModel,
    wall: &WallParams,
    speed_rpm: f64,
    steps: usize,
    step_check: bool,
) -> StickSlip {
    let mut s = StickSlipSettings::new(model, 12, rpm(speed_rpm));
    s.steps_per_rev = steps;
    s.step_check = step_check;
    simulate_capsule(law, wall, &s).unwrap()
}

/// Friction capacity of the 12-slider capsule with the paper's wall, `n L_s`, N.
const CAPACITY: f64 = 12.0 * 0.14;

#[test]
fn paper_capsule_rigid_instant_wall_gives_ideal_mean() {
    // k huge, c = 0, τ tiny (α = 1): every step slips at mu_k N sign(v_s)
    let wall = WallParams {
        stiffness: 1e6,
        damping: 0.0,
        tau_retract: 1e-9,
        tau_advance: 1e-9,
        ..WallParams::PAPER
    };
    for (law, tol) in [(paper_cam(), 1e-3), (no_dwell_cam(), 1e-9)] {
        let ideal = ideal_mean_thrust(&law.duty(), 12, 0.14, 0.0);
        let r = run(&law, WallModel::Paper, &wall, 10.0, 3600, true);
        assert!(r.summary.converged, "{:?}", r.summary.status);
        // paper cam 1.384172 N against the ideal 1.384800 N: the corners fall between
        // samples; the no-dwell cam's corners are sampled and it gives 1.3944 N exactly
        assert!(
            (r.summary.mean_thrust_n - ideal).abs() < tol * ideal,
            "{} vs {ideal}",
            r.summary.mean_thrust_n
        );
        assert_eq!(r.summary.slip_fraction, 1.0);
        r.for_each_sample(|row| {
            for f in row.sliders.iter().map(|s| s.slider) {
                assert!(
                    f == 0.0 || (f.abs() - 0.14).abs() < 1e-15,
                    "slider force {f} is not 0 or ±mu_k N"
                );
            }
            Ok::<(), ()>(())
        })
        .unwrap();
    }
}

#[test]
fn paper_capsule_paper_numbers_at_10_rpm() {
    // Found (3600 steps/rev): Σ F_wall = 0.9635 N (wall traction −0.9635 N),
    // Σ F_slider = 1.1099 N, Σ k x_w = 0.8927 N, slip fraction 0.848, ripple cv 0.066,
    // half peak-to-peak 0.107 N; the 7200-step check gives 0.9631 N.
    // The paper reports 1.13 N capsule thrust and 1.05 N wall traction at an unknown
    // speed: the slider-force mean is within 2 % of the former.
    let r = run(
        &paper_cam(),
        WallModel::Paper,
        &WallParams::PAPER,
        10.0,
        3600,
        true,
    );
    let s = r.summary;
    assert!(s.converged, "{:?}", s.status);
    assert!(s.revolutions <= 10);
    assert!(
        (0.90..1.05).contains(&s.mean_thrust_n),
        "{}",
        s.mean_thrust_n
    );
    assert_eq!(s.mean_wall_traction_n, -s.mean_thrust_n);
    assert!(
        (s.mean_slider_force_n - 1.13).abs() < 0.05,
        "{}",
        s.mean_slider_force_n
    );
    assert!(s.mean_elastic_n < s.mean_thrust_n);
    assert!(s.mean_slider_force_n < ideal_mean_thrust(&paper_cam().duty(), 12, 0.14, 0.0));
    assert!(
        (0.80..0.90).contains(&s.slip_fraction),
        "{}",
        s.slip_fraction
    );
    assert!((0.03..0.12).contains(&s.ripple_cv), "{}", s.ripple_cv);
    assert!((s.step_check_mean_n.unwrap() - s.mean_thrust_n).abs() < 1e-3);
}

#[test]
fn paper_capsule_at_60_rpm_is_never_silently_wrong() {
    let law = paper_cam();
    // Found: at 60 rpm Algorithm 1 runs away at 900–7200 steps (Σ F_wall ≈ −24 N after
    // 4 revolutions at 3600 steps); at 50 steps it settles at 1.016 N but the 100-step
    // check runs away: step-sensitive.
    for steps in [50, 900, 3600, 7200] {
        let r = run(
            &law,
            WallModel::Paper,
            &WallParams::PAPER,
            60.0,
            steps,
            true,
        );
        let s = r.summary;
        if s.converged {
            let fine = run(
                &law,
                WallModel::Paper,
                &WallParams::PAPER,
                60.0,
                4 * steps,
                false,
            );
            assert!(fine.summary.converged);
            assert!(
                (fine.summary.mean_thrust_n - s.mean_thrust_n).abs() < 0.02 * CAPACITY,
                "{steps} steps: converged at {} but {} at 4× the steps",
                s.mean_thrust_n,
                fine.summary.mean_thrust_n
            );
        } else {
            assert_ne!(s.status, SteadyState::Converged);
        }
    }
    let d = simulate_capsule(
        &law,
        &WallParams::PAPER,
        &StickSlipSettings::new(WallModel::Paper, 12, rpm(60.0)),
    )
    .unwrap()
    .summary;
    assert!(!d.converged);
    assert_eq!(d.status, SteadyState::Runaway);
    // the runaway is reported, not hidden: beyond what friction can transmit
    assert!(d.mean_thrust_n < -CAPACITY, "{}", d.mean_thrust_n);
}

#[test]
fn paper_capsule_step_check_flags_step_artefacts() {
    // A rigid wall relaxing in 0.1 ms: after the dwell the relaxed wall re-sticks and the
    // next stick step costs k Δx, a force set by the step: 18 N at 3600 steps.
    let wall = WallParams {
        stiffness: 1e6,
        damping: 0.0,
        tau_retract: 1e-4,
        tau_advance: 1e-4,
        ..WallParams::PAPER
    };
    let mut settings = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
    settings.refine = false;
    let s = simulate_capsule(&paper_cam(), &wall, &settings)
        .unwrap()
        .summary;
    assert_eq!(s.status, SteadyState::StepSensitive);
    assert!(!s.converged);
    assert!(s.mean_thrust_n > 2.0 * CAPACITY, "{}", s.mean_thrust_n);
    let fine = s.step_check_mean_n.unwrap();
    assert!((fine - s.mean_thrust_n).abs() > 0.01 * CAPACITY);
    // without the check the same run claims convergence
    let unchecked = run(&paper_cam(), WallModel::Paper, &wall, 10.0, 3600, false).summary;
    assert!(unchecked.converged);
    assert_eq!(unchecked.step_check_mean_n, None);
}

#[test]
fn paper_target_sign_readings_differ() {
    let law = paper_cam();
    let at = |t: TargetSign| {
        let mut s = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
        s.target_sign = t;
        simulate_capsule(&law, &WallParams::PAPER, &s)
            .unwrap()
            .summary
    };
    let slider = at(TargetSign::SliderVelocity);
    assert_eq!(TargetSign::default(), TargetSign::SliderVelocity);
    // Found at 10 rpm: v_s − v_w(i−1) settles at Σ F_wall = 0.9673 N (Σ F_slider
    // 1.0627 N); the lagged v_w(i−1) runs away (the sign lags the reversals).
    let relative = at(TargetSign::RelativeVelocity);
    assert!(relative.converged);
    assert!((relative.mean_thrust_n - slider.mean_thrust_n).abs() < 0.02);
    assert!((relative.mean_slider_force_n - slider.mean_slider_force_n).abs() > 0.02);
    let lagged = at(TargetSign::PreviousWallVelocity);
    assert!(!lagged.converged, "{:?}", lagged.status);
}

#[test]
fn kv_capsule_bounded_at_high_speed_and_coarse_steps() {
    let law = paper_cam();
    for (speed, steps) in [
        (60.0, 3600),
        (60.0, 50),
        (10.0, 50),
        (600.0, 50),
        (600.0, 3600),
    ] {
        let r = run(
            &law,
            WallModel::KvCoulomb,
            &WallParams::PAPER,
            speed,
            steps,
            false,
        );
        assert!(r.summary.converged, "{speed} rpm, {steps} steps");
        r.for_each_sample(|row| {
            assert!(row.sliders.iter().all(|s| s.wall.abs() <= 0.14 + 1e-15));
            Ok::<(), ()>(())
        })
        .unwrap();
        assert!(r.trace.wall_sum().iter().all(|f| f.abs() <= CAPACITY));
        // Found: 1.2566 N (60 rpm), 1.2061 N (60 rpm, 50 steps), 1.0621 N (10 rpm, 50
        // steps), 1.3899 N (600 rpm): above the ideal 1.3848 N, since the wall cannot
        // follow the 8.5 ms fall and the dwell carries a forward force.
        let m = r.summary.mean_thrust_n;
        assert!(m > 0.9 && m < CAPACITY, "{speed} rpm, {steps} steps: {m}");
    }
}

#[test]
fn kv_capsule_converges_to_ideal_as_stiffness_grows() {
    let at = |law: &CamLaw, k: f64| {
        let wall = WallParams {
            stiffness: k,
            ..WallParams::PAPER
        };
        let s = run(law, WallModel::KvCoulomb, &wall, 10.0, 3600, true).summary;
        assert!(s.converged);
        s.mean_thrust_n
    };
    // no dwell: the error n mu_k N · O(mu_k N / (k H)) falls tenfold per decade of k:
    // 0.0039, 0.00038, 0.000038 N
    let law = no_dwell_cam();
    let ideal = ideal_mean_thrust(&law.duty(), 12, 0.14, 0.0);
    let err: Vec<f64> = [1e4, 1e5, 1e6]
        .iter()
        .map(|&k| (at(&law, k) - ideal).abs())
        .collect();
    assert!(err[1] < 0.15 * err[0] && err[2] < 0.15 * err[1], "{err:?}");
    assert!(err[2] < 1e-4 * ideal);
    // a dwell after the fall holds the last friction force (−mu_k N) where the ideal model
    // says 0: the rigid mean is n mu_k N (Δd − d_dwell) = 1.3752 N (found 1.374765 N)
    let law = paper_cam();
    let d = law.duty();
    let held = 12.0 * 0.14 * (d.asymmetry() - d.dwell);
    let m = at(&law, 1e6);
    assert!((m - held).abs() < 1e-3 * held, "{m} vs {held}");
    assert!((m - ideal_mean_thrust(&d, 12, 0.14, 0.0)).abs() < 12.0 * 0.14 * d.dwell + 1e-3);
}

#[test]
fn kv_capsule_nearly_speed_independent_at_low_speed() {
    // Found: 1.07717 N at 2 rpm, 1.07820 N at 5 rpm, 1.08191 N at 10 rpm (slip fraction
    // 0.783, 0.788, 0.796); the damper stiffens the wall as the speed grows: 1.2566 N at
    // 60 rpm, 1.3765 N at 120 rpm.
    let law = paper_cam();
    let at = |r: f64| {
        let s = run(
            &law,
            WallModel::KvCoulomb,
            &WallParams::PAPER,
            r,
            3600,
            true,
        )
        .summary;
        assert!(s.converged);
        s.mean_thrust_n
    };
    let (m2, m5, m10, m60) = (at(2.0), at(5.0), at(10.0), at(60.0));
    let lo = m2.min(m5).min(m10);
    let hi = m2.max(m5).max(m10);
    assert!(hi - lo < 0.01 * lo, "{m2} {m5} {m10}");
    assert!(m2 < m5 && m5 < m10 && m10 < m60);
    assert!((1.07..1.09).contains(&m10), "{m10}");
}

#[test]
fn kv_capsule_step_size_converges() {
    let law = paper_cam();
    let at = |r: f64, steps: usize| {
        let s = run(
            &law,
            WallModel::KvCoulomb,
            &WallParams::PAPER,
            r,
            steps,
            false,
        )
        .summary;
        assert!(s.converged);
        s.mean_thrust_n
    };
    // 10 rpm: 1.081997 (900), 1.081913 (3600), 1.081880 N (14400)
    let (a, b, c) = (at(10.0, 1800), at(10.0, 3600), at(10.0, 7200));
    assert!((a - b).abs() < 1e-4 && (b - c).abs() < 1e-4, "{a} {b} {c}");
    // 60 rpm: 1.25529 (900), 1.25662 (3600), 1.25738 N (14400)
    let (a, b) = (at(60.0, 1800), at(60.0, 3600));
    assert!((a - b).abs() < 2e-3, "{a} {b}");
}

#[test]
fn kv_capsule_elastic_mean_equals_thrust_mean() {
    // over a periodic revolution ∫ c ẋ_w dt = 0, and the massless wall passes the slider
    // force on unchanged
    let r = run(
        &paper_cam(),
        WallModel::KvCoulomb,
        &WallParams::PAPER,
        10.0,
        3600,
        true,
    );
    let s = r.summary;
    assert!(s.converged);
    assert!((s.mean_elastic_n - s.mean_thrust_n).abs() < 1e-9);
    assert_eq!(s.mean_slider_force_n, s.mean_thrust_n);
    // Found: slip fraction 0.7955, ripple cv 0.061, half peak-to-peak 0.116 N
    assert!(
        (0.75..0.85).contains(&s.slip_fraction),
        "{}",
        s.slip_fraction
    );
}

// ---------------------------------------------------------------------------------------
// capsule run, settings and names
// ---------------------------------------------------------------------------------------

#[test]
fn capsule_trace_matches_summary() {
    let mut st = StickSlipSettings::new(WallModel::KvCoulomb, 3, rpm(10.0));
    st.steps_per_rev = 360;
    let r = simulate_capsule(&paper_cam(), &WallParams::PAPER, &st).unwrap();
    let (s, t) = (&r.summary, &r.trace);
    assert_eq!((t.len(), t.is_empty()), (360, false));
    let dt = st.dt();
    assert_eq!(s.dt_s, dt);
    let mut slip = 0.0;
    let mut rows = 0;
    r.for_each_sample(|row| {
        let j = row.index;
        assert_eq!(j, rows);
        rows += 1;
        assert_eq!((row.theta, row.time), (t.theta()[j], t.time()[j]));
        assert!((t.theta()[j] - TAU * j as f64 / 360.0).abs() < 1e-15);
        assert_eq!(row.sliders.len(), 3);
        // recomputed exactly as the run computed them: the sums agree bit for bit
        let sum = |f: fn(&WallSample) -> f64| row.sliders.iter().map(f).fold(0.0, |a, v| a + v);
        assert_eq!(t.wall_sum()[j], sum(|s| s.wall));
        assert_eq!(t.slider_sum()[j], sum(|s| s.slider));
        assert_eq!(t.elastic_sum()[j], sum(|s| s.elastic));
        assert!(row.sliders.iter().all(|s| (0.0..=1.0).contains(&s.slip)));
        slip += sum(|s| s.slip);
        Ok::<(), ()>(())
    })
    .unwrap();
    assert_eq!(rows, 360);
    // the callback's error stops the replay
    let mut seen = 0;
    assert_eq!(
        r.for_each_sample(|row| {
            seen += 1;
            if row.index == 9 {
                Err(row.index)
            } else {
                Ok(())
            }
        }),
        Err(9)
    );
    assert_eq!(seen, 10);
    assert!(t.theta().iter().all(|&th| (0.0..TAU).contains(&th)));
    let t_last = (s.revolutions * 360 - 1) as f64 * dt;
    assert!((t.time()[359] - t_last).abs() < 1e-9);
    assert!((t.time()[1] - t.time()[0] - dt).abs() < 1e-12);
    let m = mean(t.wall_sum());
    assert!((s.mean_thrust_n - m).abs() < 1e-15);
    assert!((s.mean_elastic_n - mean(t.elastic_sum())).abs() < 1e-15);
    let (lo, hi) = t
        .wall_sum()
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &f| (a.min(f), b.max(f)));
    assert!((s.ripple_half_p2p_n - 0.5 * (hi - lo)).abs() < 1e-15);
    let sd = (t.wall_sum().iter().map(|f| (f - m) * (f - m)).sum::<f64>() / 360.0).sqrt();
    assert!((s.ripple_cv - sd / m).abs() < 1e-12);
    assert!((s.slip_fraction - slip / 1080.0).abs() < 1e-12);
}

#[test]
fn settings_reject_bad_input() {
    let law = paper_cam();
    let ok = StickSlipSettings::new(WallModel::Paper, 12, 1.0);
    let bad = |s: StickSlipSettings| match simulate_capsule(&law, &WallParams::PAPER, &s) {
        Err(CapsuleError::InvalidInput { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert!(ok.validate().is_ok());
    assert_eq!(bad(StickSlipSettings { sliders: 0, ..ok }), "sliders");
    assert_eq!(bad(StickSlipSettings { omega: 0.0, ..ok }), "cam speed");
    assert_eq!(
        bad(StickSlipSettings {
            omega: f64::NAN,
            ..ok
        }),
        "cam speed"
    );
    assert_eq!(
        bad(StickSlipSettings {
            steps_per_rev: 4,
            ..ok
        }),
        "steps per revolution"
    );
    assert_eq!(
        bad(StickSlipSettings {
            max_revolutions: 1,
            ..ok
        }),
        "max revolutions"
    );
    assert_eq!(
        bad(StickSlipSettings {
            abs_tol: -1.0,
            ..ok
        }),
        "absolute tolerance"
    );
    assert_eq!(
        bad(StickSlipSettings {
            abs_tol: 0.0,
            rel_tol: 0.0,
            ..ok
        }),
        "tolerance"
    );
    assert_eq!(
        bad(StickSlipSettings {
            step_tol: f64::NAN,
            ..ok
        }),
        "step-check tolerance"
    );
    let wall = WallParams {
        stiffness: -1.0,
        ..WallParams::PAPER
    };
    assert!(simulate_capsule(&law, &wall, &ok).is_err());
}

/// The paper cam at 10 rpm with the given friction limits, both models, step check on.
fn low_friction(mu_k: f64, mu_s: f64) -> [StickSlipSummary; 2] {
    let wall = WallParams {
        friction_limit: mu_k,
        static_limit: mu_s,
        ..WallParams::PAPER
    };
    WallModel::ALL.map(|m| run(&paper_cam(), m, &wall, 10.0, 3600, true).summary)
}

#[test]
fn frictionless_contact_transmits_nothing() {
    // mu_s N = mu_k N = 0: the paper contact never sticks, so it never moves the wall
    for (mu_k, mu_s) in [(0.0, 0.0), (1e-9, 0.0)] {
        for s in low_friction(mu_k, mu_s) {
            let what = format!("{} at mu_k N = {mu_k}", s.model);
            assert_eq!(s.status, SteadyState::Converged, "{what}");
            let all = [
                s.mean_thrust_n,
                s.mean_slider_force_n,
                s.mean_elastic_n,
                s.ripple_half_p2p_n,
                s.last_change_n,
            ];
            assert!(all.iter().all(|v| v.is_finite()), "{what}: {s:?}");
            // bounded by what friction can transmit: n mu_k N
            for v in &all[..3] {
                assert!(v.abs() <= 12.0 * mu_k, "{what}: {v}");
            }
            assert!(s.peak_force_n <= mu_k + 1e-18, "{what}: {}", s.peak_force_n);
            assert!(s.step_check_mean_n.unwrap().abs() <= 12.0 * mu_k);
            if mu_k == 0.0 {
                // exactly nothing; the cv of a zero mean is undefined (NaN, documented)
                assert_eq!(s.mean_thrust_n, 0.0, "{what}");
                assert_eq!(s.peak_force_n, 0.0, "{what}");
                assert!(s.ripple_cv.is_nan());
            } else {
                assert!(s.ripple_cv.is_finite(), "{what}");
            }
        }
    }
    let w = PaperWall::new(
        &WallParams {
            static_limit: 0.0,
            ..WallParams::PAPER
        },
        0.01,
        0.0,
        TargetSign::default(),
    )
    .unwrap();
    assert!(w.is_slipping());
}

#[test]
fn low_kinetic_limit_runs_algorithm_1_away_honestly() {
    // mu_k N = 0 or 1e-9 beside mu_s N = 0.08: not zero friction (static friction holds
    // the wall up to 0.08 N). Algorithm 1 re-sticks a step or two after every break-away
    // and its stick steps drag the wall with the slider: a runaway in the first
    // revolution, reported with finite figures (no 0/0: `last_change_n` is NaN because
    // there was no second revolution to compare). kv-coulomb settles, bounded by its
    // static limit. Found: kv-coulomb 0.026140 N at both.
    let mut kv_means = Vec::new();
    for mu_k in [0.0, 1e-9] {
        let [paper, kv] = low_friction(mu_k, 0.08);
        assert_eq!(paper.status, SteadyState::Runaway, "mu_k N = {mu_k}");
        assert_eq!(paper.revolutions, 1);
        assert!(paper.last_change_n.is_nan());
        assert_eq!(
            paper.step_check_mean_n, None,
            "not checked: did not converge"
        );
        for v in [
            paper.mean_thrust_n,
            paper.mean_elastic_n,
            paper.peak_force_n,
            paper.runaway_bound_n,
        ] {
            assert!(v.is_finite(), "{paper:?}");
        }
        // ten times the stick threshold: no friction can transmit that
        assert!(paper.peak_force_n > paper.runaway_bound_n);
        assert!(paper.peak_force_n > 10.0 * 0.08, "{}", paper.peak_force_n);
        assert_eq!(kv.status, SteadyState::Converged, "mu_k N = {mu_k}");
        assert!(kv.peak_force_n <= 0.08 + 1e-15);
        assert!(kv.mean_thrust_n > 0.0 && kv.mean_thrust_n < 12.0 * 0.08);
        kv_means.push(kv.mean_thrust_n);
    }
    assert!((kv_means[0] - 0.02614).abs() < 1e-5, "{kv_means:?}");
    assert!((kv_means[1] - kv_means[0]).abs() < 1e-7, "{kv_means:?}");
}

#[test]
fn replay_of_a_first_revolution_starts_from_the_initial_state() {
    let wall = WallParams {
        friction_limit: 0.0,
        ..WallParams::PAPER
    };
    let st = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
    let r = simulate_capsule(&paper_cam(), &wall, &st).unwrap();
    assert_eq!(
        (r.summary.status, r.summary.revolutions),
        (SteadyState::Runaway, 1)
    );
    let t = &r.trace;
    let mut peak = 0.0f64;
    r.for_each_sample(|row| {
        if row.index == 0 {
            assert!(row.sliders.iter().all(|s| *s == WallSample::default()));
            assert_eq!(row.time, 0.0);
        }
        let sum = row.sliders.iter().fold(0.0, |a, s| a + s.wall);
        assert_eq!(sum, t.wall_sum()[row.index]);
        for s in row.sliders {
            peak = peak.max(s.wall.abs()).max(s.elastic.abs());
        }
        Ok::<(), ()>(())
    })
    .unwrap();
    // the samples' peak; the summary's also counts the walls' final state
    assert!(peak <= r.summary.peak_force_n && peak > 0.9 * r.summary.peak_force_n);
}

#[test]
fn settings_bound_the_work_per_revolution() {
    let law = paper_cam();
    let mut s = StickSlipSettings::new(WallModel::KvCoulomb, 1000, rpm(10.0));
    s.steps_per_rev = MAX_SLIDER_STEPS / 1000;
    assert!(s.validate().is_ok());
    s.steps_per_rev += 1;
    match simulate_capsule(&law, &WallParams::PAPER, &s) {
        Err(CapsuleError::InvalidInput { name, value, rule }) => {
            assert_eq!(name, "sliders × steps per revolution");
            assert_eq!(value, 4_001_000.0);
            assert!(rule.contains("4000000"), "{rule}");
        }
        other => panic!("{other:?}"),
    }
    // no overflow
    s.sliders = usize::MAX;
    assert!(s.validate().is_err());
}

// -------------------------------------------------------------------------------------------
// refinement of step-sensitive runs
// -------------------------------------------------------------------------------------------

/// The straight-fall optimum of `examples/oscar-k1.toml`'s geometric limits (the k = 1 law:
/// fall 80°, fillets 0.15 mm), as `--emit-spec` wrote it before the example got the paper's
/// drive (whose torque limits make its optimum a fall chain).
fn k1_design() -> CamLaw {
    let deg = |d: f64| d.to_radians();
    polyline(
        0.010,
        &[
            (0.0, 0.0),
            (deg(347.9724761756057), 0.010021700132384609),
            (deg(359.2221595099324), 0.0),
        ],
        &[
            0.15001239024020094e-3,
            0.1500000000055914e-3,
            0.14999999999971558e-3,
        ],
    )
    .unwrap()
}

#[test]
fn k1_design_paper_run_converges_with_refinement() {
    let law = k1_design();
    let mut settings = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
    let allowed = settings.step_tol * CAPACITY;
    // without refinement the step check refuses it
    settings.refine = false;
    let plain = simulate_capsule(&law, &WallParams::PAPER, &settings)
        .unwrap()
        .summary;
    assert_eq!(plain.status, SteadyState::StepSensitive);
    assert_eq!(plain.steps_per_rev, 3600);
    assert!(plain.step_change_n.unwrap().abs() > allowed);
    // with it (the default) the steps double until two runs agree
    settings.refine = true;
    let refined = simulate_capsule(&law, &WallParams::PAPER, &settings)
        .unwrap()
        .summary;
    assert_eq!(refined.status, SteadyState::Converged, "{refined:?}");
    assert!(refined.converged);
    let steps = refined.steps_per_rev;
    assert!(
        steps >= 4 * 3600 && (steps / 3600).is_power_of_two(),
        "{steps}"
    );
    assert!(12 * steps <= MAX_SLIDER_STEPS);
    let change = refined.step_change_n.unwrap();
    assert!(change.abs() <= allowed, "{change}");
    // the figures are those of the finest run, compared with the run at half its steps
    let at = |steps: usize| {
        let mut s = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
        s.steps_per_rev = steps;
        s.step_check = false;
        simulate_capsule(&law, &WallParams::PAPER, &s)
            .unwrap()
            .summary
    };
    let finest = at(steps);
    let coarser = at(steps / 2);
    assert_eq!(refined.mean_thrust_n, finest.mean_thrust_n);
    assert_eq!(refined.ripple_cv, finest.ripple_cv);
    assert_eq!(refined.step_check_mean_n, Some(coarser.mean_thrust_n));
    assert_eq!(change, finest.mean_thrust_n - coarser.mean_thrust_n);
    // every coarser pair disagreed (else the refinement would have stopped there): at 14400
    // and 28800 steps Algorithm 1 does not even settle on this law
    let agree = |a: &StickSlipSummary, b: &StickSlipSummary| {
        a.converged && b.converged && (a.mean_thrust_n - b.mean_thrust_n).abs() <= allowed
    };
    let mut s = 3600;
    let mut unsettled = 0;
    while s < steps / 2 {
        let (a, b) = (at(s), at(2 * s));
        assert!(!agree(&a, &b), "{s}");
        unsettled += usize::from(!b.converged);
        s *= 2;
    }
    assert!(unsettled > 0);
    // below the ideal model, and positive
    assert!(refined.mean_thrust_n > 0.0 && refined.mean_thrust_n < 1.5620255567560968);
}

#[test]
fn refinement_says_when_the_cap_comes_first() {
    let law = k1_design();
    let mut settings = StickSlipSettings::new(WallModel::Paper, 12, rpm(10.0));
    // room for 7200 steps only: the check run at 7200 is the finest
    settings.max_slider_steps = 12 * 7200 + 11;
    let s = simulate_capsule(&law, &WallParams::PAPER, &settings)
        .unwrap()
        .summary;
    assert_eq!(s.status, SteadyState::StepCapReached);
    assert!(!s.converged);
    assert_eq!(s.steps_per_rev, 7200);
    assert!(s.step_change_n.unwrap().abs() > settings.step_tol * CAPACITY);
    assert_eq!(s.status.as_str(), "step-cap-reached");
    // a cap below the requested run is bad input
    settings.max_slider_steps = 12 * 3600 - 1;
    assert!(simulate_capsule(&law, &WallParams::PAPER, &settings).is_err());
}

#[test]
fn zero_stiffness_capsules_settle_without_elastic_force() {
    let wall = WallParams {
        stiffness: 0.0,
        ..WallParams::PAPER
    };
    for model in WallModel::ALL {
        let s = run(&paper_cam(), model, &wall, 10.0, 3600, true).summary;
        assert!(s.converged, "{model}: {:?}", s.status);
        assert_eq!(s.mean_elastic_n, 0.0, "{model}");
        // friction bounds what reaches the capsule
        assert!(
            s.mean_thrust_n.abs() <= CAPACITY,
            "{model}: {}",
            s.mean_thrust_n
        );
        assert!(s.ripple_cv >= 0.0);
    }
}

#[test]
fn ripple_cv_is_std_over_the_magnitude_of_the_mean() {
    // the lagged sign reading at 10 rpm and others: whatever the sign of the mean, cv ≥ 0
    // and equals std/|mean| of the trace
    for (model, wall) in [
        (WallModel::KvCoulomb, WallParams::PAPER),
        (WallModel::Paper, WallParams::PAPER),
    ] {
        let r = run(&paper_cam(), model, &wall, 10.0, 3600, false);
        let t = r.trace.wall_sum();
        let m = mean(t);
        let sd = (t.iter().map(|f| (f - m) * (f - m)).sum::<f64>() / t.len() as f64).sqrt();
        assert!((r.summary.ripple_cv - sd / m.abs()).abs() < 1e-12);
        assert!(r.summary.ripple_cv >= 0.0);
    }
    // a capsule pushed backwards: a negative mean, a positive cv
    let back = oscar(
        0.010,
        &OscarParams {
            jumps: 1,
            stroke: 0.010,
            advance_fraction: 1.0 - 0.085 - 0.005714,
            dwell_fraction: 0.005714,
            blend: 0.0,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap();
    let r = run(
        &back,
        WallModel::KvCoulomb,
        &WallParams::PAPER,
        10.0,
        3600,
        false,
    )
    .summary;
    assert!(r.mean_thrust_n < 0.0, "{}", r.mean_thrust_n);
    assert!(r.ripple_cv > 0.0);
}
