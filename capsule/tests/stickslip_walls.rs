//! Single-slider wall models: Algorithm 1 ([`PaperWall`]) and the Kelvin–Voigt–Coulomb wall
//! ([`KvCoulombWall`]), their parameters and their series runner.

use capsule::CapsuleError;
use capsule::stickslip::{
    KvCoulombWall, PaperWall, SteadyState, TargetSign, Wall, WallContact, WallModel, WallParameter,
    WallParams, WallSample, simulate_series,
};

// ---------------------------------------------------------------------------------------
// paper: Algorithm 1
// ---------------------------------------------------------------------------------------

#[test]
fn paper_wall_pure_stick_is_kelvin_voigt() {
    let p = WallParams::PAPER;
    let dt = 1e-3;
    // 0.1 mm amplitude: |k x| ≤ 0.013 N, |c v| ≤ 0.006 N, far below mu_s N = 0.08 N
    let x = |j: usize| 0.002 + 1e-4 * (j as f64 * 0.01).sin();
    let mut w = PaperWall::new(&p, dt, x(0), TargetSign::SliderVelocity).unwrap();
    for j in 1..2000 {
        let s = w.step(x(j));
        let xw = x(j) - x(0);
        let v = (x(j) - x(j - 1)) / dt;
        assert!((s.wall - (p.stiffness * xw + p.damping * v)).abs() < 1e-12);
        assert!((s.elastic - p.stiffness * xw).abs() < 1e-12);
        assert_eq!(s.slider, s.wall);
        assert_eq!(s.slip, 0.0);
        assert!(!w.is_slipping());
    }
}

#[test]
fn paper_wall_initial_state_and_switch_acts_next_step() {
    let p = WallParams::PAPER;
    let (dt, v0, x0) = (0.01, 0.002, 0.003);
    let mut w = PaperWall::new(&p, dt, x0, TargetSign::SliderVelocity).unwrap();
    assert!(!w.is_slipping());
    assert_eq!(
        (w.wall_displacement(), w.wall_velocity(), w.wall_force()),
        (0.0, 0.0, 0.0)
    );
    // stick: F(j) = k v0 j dt + c v0 = 0.0026 j + 0.012 reaches mu_s N = 0.08 at j = 27
    let m = ((p.static_limit - p.damping * v0) / (p.stiffness * v0 * dt)).ceil() as usize;
    assert_eq!(m, 27);
    let x = |j: usize| x0 + v0 * dt * j as f64;
    for j in 1..m {
        let s = w.step(x(j));
        assert_eq!(s.slip, 0.0);
        assert!(s.wall < p.static_limit);
        assert!(!w.is_slipping(), "step {j}");
    }
    // step m decides the switch but is still computed as stick ...
    let sm = w.step(x(m));
    assert_eq!(sm.slip, 0.0);
    assert!(sm.wall >= p.static_limit);
    assert_eq!(sm.slider, sm.wall);
    assert!(w.is_slipping());
    let xm = w.wall_displacement();
    assert!((xm - v0 * dt * m as f64).abs() < 1e-15);
    // ... and step m + 1 slips: F relaxes towards mu_k N sign(v_s) with α_ret
    let (alpha, _) = w.alphas();
    let s1 = w.step(x(m + 1));
    assert_eq!(s1.slip, 1.0);
    assert_eq!(s1.slider, p.friction_limit);
    let f1 = sm.wall + alpha * (p.friction_limit - sm.wall);
    assert!((s1.wall - f1).abs() < 1e-15);
    let x1 = xm + alpha * (f1 / p.stiffness - xm);
    assert!((w.wall_displacement() - x1).abs() < 1e-18);
    assert!((s1.elastic - p.stiffness * x1).abs() < 1e-15);
}

#[test]
fn paper_wall_alphas_are_the_exact_exponential_factors() {
    let p = WallParams::PAPER;
    let dt = 1.0 / 600.0;
    let w = PaperWall::new(&p, dt, 0.0, TargetSign::default()).unwrap();
    let (ar, aa) = w.alphas();
    assert!((ar - (1.0 - (-dt / 0.45).exp())).abs() < 1e-15);
    assert!((aa - (1.0 - (-dt / 0.02).exp())).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------
// kv-coulomb
// ---------------------------------------------------------------------------------------

#[test]
fn kv_wall_pure_stick_is_kelvin_voigt() {
    let p = WallParams::PAPER;
    let dt = 1e-3;
    let x = |j: usize| 0.002 + 1e-4 * (j as f64 * 0.01).sin();
    let mut w = KvCoulombWall::new(&p, dt, x(0)).unwrap();
    for j in 1..2000 {
        let s = w.step(x(j));
        // the step mean of k x_w + c v with x_w moving linearly with the slider
        let mid = 0.5 * ((x(j - 1) - x(0)) + (x(j) - x(0)));
        let v = (x(j) - x(j - 1)) / dt;
        assert!((s.wall - (p.stiffness * mid + p.damping * v)).abs() < 1e-12);
        assert!((s.elastic - p.stiffness * mid).abs() < 1e-12);
        assert_eq!(s.slider, s.wall);
        assert_eq!(s.slip, 0.0);
    }
    assert!((w.wall_displacement() - (x(1999) - x(0))).abs() < 1e-15);
}

#[test]
fn kv_wall_slip_relaxes_exactly() {
    let p = WallParams::PAPER;
    let (k, c, fk) = (p.stiffness, p.damping, p.friction_limit);
    let (dt, v0) = (0.01, 0.002);
    let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
    // stick until k v0 t + c v0 = L_s = mu_k N (mu_s < mu_k), then relax towards mu_k N / k
    let tb = (fk - c * v0) / (k * v0);
    let (xb, xeq, t_relax) = (v0 * tb, fk / k, c / k);
    for j in 1..=300 {
        let (t0, t1) = ((j - 1) as f64 * dt, j as f64 * dt);
        let s = w.step(v0 * t1);
        if t1 <= tb {
            assert_eq!(s.slip, 0.0);
            assert!((w.wall_displacement() - v0 * t1).abs() < 1e-15);
        } else if t0 >= tb {
            assert_eq!(s.slip, 1.0);
            assert!((s.wall - fk).abs() < 1e-15);
            let exact = xeq + (xb - xeq) * (-(t1 - tb) / t_relax).exp();
            assert!((w.wall_displacement() - exact).abs() < 1e-15, "step {j}");
        } else {
            // the break happens inside this step
            assert!((s.slip - (t1 - tb) / dt).abs() < 1e-9);
            let stick = (k * v0 * 0.5 * (t0 + tb) + c * v0) * (tb - t0);
            assert!((s.wall - (stick + fk * (t1 - tb)) / dt).abs() < 1e-12);
        }
        assert!(w.is_slipping() == (t1 > tb));
    }
    assert_eq!(w.slip_direction(), 1.0);
}

/// A piecewise-linear slider motion (rise, hold, fast fall, hold) with breakpoints on a
/// 2.5 ms grid, m.
fn ramp_motion(t: f64) -> f64 {
    let knots = [
        (0.0, 0.0),
        (0.4, 0.004),
        (0.5, 0.004),
        (0.8, 0.0),
        (1.5, 0.0),
    ];
    for w in knots.windows(2) {
        let ((t0, x0), (t1, x1)) = (w[0], w[1]);
        if t <= t1 {
            return x0 + (x1 - x0) * (t - t0) / (t1 - t0);
        }
    }
    0.0
}

#[test]
fn kv_wall_is_exact_for_piecewise_linear_motion() {
    let stiction = WallParams {
        static_limit: 0.2,
        ..WallParams::PAPER
    };
    let spring = WallParams {
        damping: 0.0,
        ..WallParams::PAPER
    };
    for p in [WallParams::PAPER, stiction, spring] {
        let (coarse, fine) = (0.01, 0.0025);
        let mut wc = KvCoulombWall::new(&p, coarse, 0.0).unwrap();
        let mut wf = KvCoulombWall::new(&p, fine, 0.0).unwrap();
        let mut slipped = 0.0;
        for j in 1..=150 {
            let sc = wc.step(ramp_motion(j as f64 * coarse));
            let mut mean_fine = 0.0;
            for q in 1..=4 {
                let t = ((j - 1) * 4 + q) as f64 * fine;
                mean_fine += 0.25 * wf.step(ramp_motion(t)).wall;
            }
            assert!(
                (sc.wall - mean_fine).abs() < 1e-12,
                "step {j}: {} vs {mean_fine}",
                sc.wall
            );
            assert!((wc.wall_displacement() - wf.wall_displacement()).abs() < 1e-15);
            assert!(sc.wall.abs() <= p.kv_static_limit() + 1e-15);
            slipped += sc.slip;
        }
        // both directions of slip occurred
        assert!(slipped > 10.0, "{slipped}");
        assert_eq!(wc.slip_direction(), -1.0);
    }
}

#[test]
fn kv_wall_stiction_drops_to_kinetic() {
    let p = WallParams {
        static_limit: 0.2,
        ..WallParams::PAPER
    };
    let (dt, v0) = (0.01, 0.002);
    let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
    let samples: Vec<WallSample> = (1..=400).map(|j| w.step(v0 * dt * j as f64)).collect();
    let first = samples.iter().position(|s| s.slip > 0.0).unwrap();
    // the stick force climbs to mu_s N = 0.2 N (the step before the break ends within a
    // step's rise k v0 dt of it), then the slider force is mu_k N
    let peak = samples.iter().map(|s| s.wall).fold(0.0, f64::max);
    assert!(peak <= 0.2 + 1e-15 && peak > 0.2 - p.stiffness * v0 * dt);
    for s in &samples[first + 1..] {
        assert!((s.wall - 0.14).abs() < 1e-15);
    }
    // the wall springs back from k x_w = 0.2 − c v0 = 0.188 N to mu_k N
    let el: Vec<f64> = samples[first + 1..].iter().map(|s| s.elastic).collect();
    assert!(el[0] > 0.14 && el.windows(2).all(|w| w[1] <= w[0]));
    assert!((p.stiffness * w.wall_displacement() - 0.14).abs() < 1e-12);
}

#[test]
fn kv_wall_mu_s_below_mu_k_breaks_at_kinetic_limit() {
    let p = WallParams::PAPER; // mu_s N = 0.08 N < mu_k N = 0.14 N
    let (dt, v0) = (0.01, 0.002);
    let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
    let samples: Vec<WallSample> = (1..=200).map(|j| w.step(v0 * dt * j as f64)).collect();
    let first = samples.iter().position(|s| s.slip > 0.0).unwrap();
    // stick carries the force well past mu_s N up to mu_k N, without a jump
    assert!(samples[first - 1].wall > 0.14 - p.stiffness * v0 * dt);
    assert!(samples[..first].iter().all(|s| s.slip == 0.0));
    let jump = samples
        .windows(2)
        .map(|w| (w[1].wall - w[0].wall).abs())
        .fold(0.0, f64::max);
    assert!(jump <= p.stiffness * v0 * dt + 1e-15, "{jump}");
}

#[test]
fn kv_wall_re_sticks_on_reversal() {
    let p = WallParams::PAPER;
    let (k, c) = (p.stiffness, p.damping);
    let (dt, v0) = (0.01, 0.002);
    let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
    let mut x = 0.0;
    for _ in 0..200 {
        x += v0 * dt;
        w.step(x);
    }
    assert!(w.is_slipping());
    let xw = w.wall_displacement();
    // reverse: s v_rel < 0 at once, the wall sticks and the force falls at k v0
    x -= v0 * dt;
    let s = w.step(x);
    assert_eq!(s.slip, 0.0);
    assert!((s.wall - (k * (xw - 0.5 * v0 * dt) - c * v0)).abs() < 1e-12);
    let mut last = s;
    for _ in 0..300 {
        x -= v0 * dt;
        last = w.step(x);
    }
    assert_eq!(w.slip_direction(), -1.0);
    assert!((last.wall + 0.14).abs() < 1e-15);
}

#[test]
fn kv_wall_massless_spring_is_the_limit_of_small_damping() {
    let spring = WallParams {
        damping: 0.0,
        ..WallParams::PAPER
    };
    let tiny = WallParams {
        damping: 1e-9,
        ..WallParams::PAPER
    };
    let dt = 0.01;
    let mut a = KvCoulombWall::new(&spring, dt, 0.0).unwrap();
    let mut b = KvCoulombWall::new(&tiny, dt, 0.0).unwrap();
    for j in 1..=150 {
        let x = ramp_motion(j as f64 * dt);
        let (sa, sb) = (a.step(x), b.step(x));
        assert!((sa.wall - sb.wall).abs() < 1e-8, "step {j}");
        assert!((sa.elastic - sb.elastic).abs() < 1e-8, "step {j}");
        if a.is_slipping() && sa.slip == 1.0 {
            // relaxed at once: x_w = ±mu_k N / k
            assert_eq!(a.wall_displacement().abs(), 0.14 / 130.0);
        }
    }
}

#[test]
fn wall_params_reject_bad_input() {
    let bad = |p: WallParams| match p.validate() {
        Err(CapsuleError::InvalidWallParameter { parameter, .. }) => parameter.as_str(),
        other => panic!("{other:?}"),
    };
    let p = WallParams::PAPER;
    assert!(p.validate().is_ok());
    // 0 N/m is valid (≥ 0): a wall without a spring
    assert!(
        WallParams {
            stiffness: 0.0,
            ..p
        }
        .validate()
        .is_ok()
    );
    assert_eq!(
        bad(WallParams {
            stiffness: -1.0,
            ..p
        }),
        "wall stiffness"
    );
    assert_eq!(bad(WallParams { damping: -1.0, ..p }), "wall damping");
    assert_eq!(
        bad(WallParams {
            static_limit: f64::NAN,
            ..p
        }),
        "static friction limit"
    );
    assert_eq!(
        bad(WallParams {
            friction_limit: f64::INFINITY,
            ..p
        }),
        "kinetic friction limit"
    );
    assert_eq!(
        bad(WallParams {
            tau_retract: 0.0,
            ..p
        }),
        "retraction relaxation time"
    );
    assert_eq!(
        bad(WallParams {
            tau_advance: -0.1,
            ..p
        }),
        "advance relaxation time"
    );
    assert!(PaperWall::new(&p, 0.0, 0.0, TargetSign::default()).is_err());
    assert!(KvCoulombWall::new(&p, f64::NAN, 0.0).is_err());
    assert!(KvCoulombWall::new(&p, 0.01, f64::INFINITY).is_err());
    assert_eq!(p.kv_static_limit(), 0.14);
}

#[test]
fn simulate_series_matches_stepping() {
    let xs: Vec<f64> = (0..500).map(|j| ramp_motion(j as f64 * 0.003)).collect();
    for model in WallModel::ALL {
        let out =
            simulate_series(model, &WallParams::PAPER, 0.003, TargetSign::default(), &xs).unwrap();
        assert_eq!(out.len(), xs.len());
        assert_eq!(out[0], WallSample::default());
        let mut w = Wall::new(
            model,
            &WallParams::PAPER,
            0.003,
            xs[0],
            TargetSign::default(),
        )
        .unwrap();
        for (j, &x) in xs.iter().enumerate().skip(1) {
            assert_eq!(out[j], w.step(x));
        }
    }
    assert!(
        simulate_series(
            WallModel::Paper,
            &WallParams::PAPER,
            0.01,
            TargetSign::default(),
            &[]
        )
        .unwrap()
        .is_empty()
    );
}

#[test]
fn wall_model_names_round_trip() {
    for m in WallModel::ALL {
        assert_eq!(m.as_str().parse::<WallModel>().unwrap(), m);
        assert_eq!(m.to_string(), m.as_str());
    }
    assert_eq!(WallModel::KvCoulomb.as_str(), "kv-coulomb");
    assert_eq!(WallModel::Paper.as_str(), "paper");
    assert!(
        "kv".parse::<WallModel>()
            .unwrap_err()
            .contains("kv-coulomb")
    );
    assert_eq!(SteadyState::StepSensitive.to_string(), "step-sensitive");
    assert_eq!(SteadyState::MaxRevolutions.as_str(), "max-revolutions");
}

// -------------------------------------------------------------------------------------------
// a wall without a spring, k = 0
// -------------------------------------------------------------------------------------------

/// The paper's wall without its spring and with a damping that the ramp's speeds break away
/// from (c v = 0.2 N on the rise, −0.27 N on the fall, beyond the static limits).
const DASHPOT: WallParams = WallParams {
    stiffness: 0.0,
    damping: 20.0,
    ..WallParams::PAPER
};

#[test]
fn zero_stiffness_kv_wall_is_a_dashpot_held_by_friction() {
    let p = DASHPOT;
    let dt = 0.01;
    let mut w = KvCoulombWall::new(&p, dt, 0.0).unwrap();
    let (mut x_prev, mut slipped, mut held) = (0.0, 0, 0);
    for j in 1..=150 {
        let x = ramp_motion(j as f64 * dt);
        let v = (x - x_prev) / dt;
        x_prev = x;
        let s = w.step(x);
        // no spring: no elastic force, and nothing is held once the slider stops
        assert_eq!(s.elastic, 0.0, "step {j}");
        // the force the dashpot needs, c v, until it exceeds the static limit; then kinetic
        // friction (no hysteresis band here: L_s = mu_k N)
        let need = p.damping * v;
        let expected = if need.abs() > p.kv_static_limit() {
            slipped += 1;
            p.friction_limit * need.signum()
        } else {
            held += 1;
            need
        };
        assert!(
            (s.wall - expected).abs() < 1e-12,
            "step {j}: {} vs {expected}",
            s.wall
        );
        assert_eq!(s.slider, s.wall);
        assert_eq!(
            s.slip,
            if need.abs() > p.kv_static_limit() {
                1.0
            } else {
                0.0
            }
        );
    }
    assert!(slipped > 50 && held > 50, "{slipped} {held}");
    // a soft spring is nearly the same wall
    let soft = WallParams {
        stiffness: 1e-9,
        ..p
    };
    let (mut a, mut b) = (
        KvCoulombWall::new(&p, dt, 0.0).unwrap(),
        KvCoulombWall::new(&soft, dt, 0.0).unwrap(),
    );
    for j in 1..=150 {
        let x = ramp_motion(j as f64 * dt);
        let (sa, sb) = (a.step(x), b.step(x));
        assert!((sa.wall - sb.wall).abs() < 1e-9, "step {j}");
    }
}

#[test]
fn zero_stiffness_paper_wall_slips_on_and_creeps_as_a_dashpot() {
    let p = DASHPOT;
    let dt = 0.01;
    let mut w = PaperWall::new(&p, dt, 0.0, TargetSign::SliderVelocity).unwrap();
    let (alpha_ret, alpha_adv) = w.alphas();
    // step 1 sticks: the wall force is the dashpot's alone, c v_w
    let x1 = ramp_motion(dt);
    let s = w.step(x1);
    assert_eq!(s.slip, 0.0);
    assert_eq!(s.elastic, 0.0);
    assert_eq!(s.wall, p.damping * (x1 * (1.0 / dt)));
    assert!(w.is_slipping(), "c v = 0.2 N ≥ mu_s N");
    // then it slips for good: the exit test |F_w| < |k x_w| = 0 never passes
    let (mut f, mut x_w, mut x_prev) = (s.wall, w.wall_displacement(), x1);
    for j in 2..=150 {
        let x = ramp_motion(j as f64 * dt);
        let v = (x - x_prev) / dt;
        x_prev = x;
        let s = w.step(x);
        let target = if v > 0.0 {
            p.friction_limit
        } else if v < 0.0 {
            -p.friction_limit
        } else {
            0.0
        };
        let alpha = if v >= 0.0 { alpha_ret } else { alpha_adv };
        f += alpha * (target - f);
        x_w += dt / p.damping * f;
        assert_eq!(s.slip, 1.0, "step {j}");
        assert_eq!(s.elastic, 0.0);
        assert_eq!(s.slider, target);
        assert!((s.wall - f).abs() < 1e-15, "step {j}");
        assert!((w.wall_displacement() - x_w).abs() < 1e-15, "step {j}");
        assert!((w.wall_velocity() - f / p.damping).abs() < 1e-9, "step {j}");
    }
    // with c = 0 as well the wall offers nothing to stick with: a contact with static
    // friction never breaks away, and transmits nothing
    let nothing = WallParams {
        damping: 0.0,
        ..DASHPOT
    };
    for model in WallModel::ALL {
        let xs: Vec<f64> = (0..150).map(|j| ramp_motion(j as f64 * dt)).collect();
        let out = simulate_series(model, &nothing, dt, TargetSign::default(), &xs).unwrap();
        assert!(
            out.iter().all(|s| s.wall == 0.0 && s.slip == 0.0),
            "{model}"
        );
    }
}

#[test]
fn wall_errors_name_the_parameter() {
    let e = WallParams {
        stiffness: -1.0,
        ..WallParams::PAPER
    }
    .validate()
    .unwrap_err();
    assert!(
        matches!(
            e,
            CapsuleError::InvalidWallParameter {
                parameter: WallParameter::Stiffness,
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "wall stiffness = -1: must be a finite stiffness ≥ 0 N/m"
    );
    let e = WallParams {
        damping: f64::NAN,
        ..WallParams::PAPER
    }
    .validate()
    .unwrap_err();
    assert!(e.to_string().starts_with("wall damping = "), "{e}");
    // both models take k = 0
    for model in WallModel::ALL {
        assert!(Wall::new(model, &DASHPOT, 0.01, 0.0, TargetSign::default()).is_ok());
    }
}
