//! Tissue identification (`capsule::tissue`): recordings, their CSV form and the fit of
//! Algorithm 1's wall parameters, against traces simulated with known parameters and the
//! shipped recording.

use camdesign::{CamLaw, OscarParams, oscar};
use capsule::stickslip::{TargetSign, WallModel, WallParams, WallSample, simulate_series};
use capsule::tissue::*;
use std::f64::consts::TAU;

/// The shipped recording (see `tests/data/tissue-paper-10rpm.md`).
const SHIPPED: &str = include_str!("../../tests/data/tissue-paper-10rpm.csv");
/// Its generation: rate, revolutions, noise, seed.
const SHIPPED_RATE_HZ: f64 = 500.0;
const SHIPPED_REVS: f64 = 2.0;
const SHIPPED_NOISE_N: f64 = 0.005;
const SHIPPED_SEED: u64 = 2026;

/// A second wall, unlike the paper's in every parameter.
const OTHER: WallParams = WallParams {
    stiffness: 180.0,
    damping: 4.5,
    static_limit: 0.07,
    friction_limit: 0.12,
    tau_retract: 0.30,
    tau_advance: 0.035,
};

/// splitmix64: a tiny deterministic generator for test noise.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal: Box–Muller, the cosine branch of each pair of uniforms.
    fn gauss(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
    }
}

fn cam(dwell: f64) -> CamLaw {
    oscar(
        0.010,
        &OscarParams {
            jumps: 1,
            stroke: 0.010,
            advance_fraction: 0.085,
            dwell_fraction: dwell,
            blend: 0.0,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap()
}

/// The paper's single-jump cam.
fn paper_cam() -> CamLaw {
    cam(0.005714)
}

/// Algorithm 1 (`TargetSign::SliderVelocity`) on `law` at 10 rpm from θ = 0, sampled at
/// `rate_hz` for `revs` revolutions, `F_wall` plus Gaussian noise of `noise_n` N.
fn synth(
    law: &CamLaw,
    wall: &WallParams,
    revs: f64,
    rate_hz: f64,
    noise_n: f64,
    seed: u64,
) -> (Recording, Vec<WallSample>) {
    let omega = 10.0 * TAU / 60.0;
    let n = (revs * 6.0 * rate_hz).round() as usize + 1;
    let time: Vec<f64> = (0..n).map(|j| j as f64 / rate_hz).collect();
    let x: Vec<f64> = time
        .iter()
        .map(|t| law.h((omega * t).rem_euclid(TAU)))
        .collect();
    let out = simulate_series(
        WallModel::Paper,
        wall,
        1.0 / rate_hz,
        TargetSign::SliderVelocity,
        &x,
    )
    .unwrap();
    let mut rng = SplitMix(seed);
    let force = out.iter().map(|s| s.wall + noise_n * rng.gauss()).collect();
    (Recording::new(time, x, force).unwrap(), out)
}

/// The shipped recording's text, as its generator writes it.
fn shipped_text() -> String {
    let (rec, _) = synth(
        &paper_cam(),
        &WallParams::PAPER,
        SHIPPED_REVS,
        SHIPPED_RATE_HZ,
        SHIPPED_NOISE_N,
        SHIPPED_SEED,
    );
    let mut out = format!("{CSV_HEADER}\n");
    for j in 0..rec.len() {
        out.push_str(&format!(
            "{:.3},{:.9},{:.6}\n",
            rec.time[j], rec.displacement[j], rec.force[j]
        ));
    }
    out
}

/// Relative errors `[k, c, mu_s, mu_k, tau_ret, tau_adv]` of `p` against `w`.
fn errors(p: &WallParams, w: &WallParams) -> [f64; 6] {
    [
        p.stiffness / w.stiffness - 1.0,
        p.damping / w.damping - 1.0,
        p.static_limit / w.static_limit - 1.0,
        p.friction_limit / w.friction_limit - 1.0,
        p.tau_retract / w.tau_retract - 1.0,
        p.tau_advance / w.tau_advance - 1.0,
    ]
}

const NAMES: [&str; 6] = ["k", "c", "mu_s N", "mu_k N", "tau_ret", "tau_adv"];

/// Prints a fit's errors (seen with `--nocapture`).
fn report(what: &str, f: &TissueFit, w: &WallParams) {
    eprintln!(
        "{what}: {:?}\n  errors {:?}\n  rmse {:.3e} N, nrmse {:.3} %, passes {}, iterations {}",
        f.params,
        errors(&f.params, w).map(|e| format!("{e:+.2e}")),
        f.rmse_n,
        f.nrmse_percent,
        f.passes,
        f.iterations
    );
}

fn assert_within(p: &WallParams, w: &WallParams, tol: [f64; 6], what: &str) {
    let e = errors(p, w);
    for i in 0..6 {
        assert!(
            e[i].abs() <= tol[i],
            "{what}: {} off by {:.3e} (tolerance {:.1e}): {p:?}",
            NAMES[i],
            e[i],
            tol[i]
        );
    }
}

/// Tolerances on noise-free traces: `mu_s N` is known to within one stick step.
const EXACT: [f64; 6] = [1e-12, 1e-8, 1e-3, 1e-7, 1e-5, 1e-5];
/// Tolerances at 1 kHz, 3 revolutions, 5 mN noise: about 1.5 × the worst error over 20
/// seeds (`fit_accuracy_survey_over_seeds`), rounded up.
const NOISY_1KHZ: [f64; 6] = [0.02, 0.025, 0.05, 0.002, 0.045, 0.18];
/// Tolerances at 500 Hz, 2 revolutions, 5 mN noise (the shipped recording's setting).
const NOISY_500HZ: [f64; 6] = [0.025, 0.045, 0.06, 0.002, 0.05, 0.45];

// ---------------------------------------------------------------------------------------
// recordings
// ---------------------------------------------------------------------------------------

fn rows(n: usize) -> String {
    let mut s = format!("{CSV_HEADER}\n");
    for j in 0..n {
        s.push_str(&format!(
            "{},{},{}\n",
            j as f64 * 0.01,
            1e-4 * j as f64,
            0.1
        ));
    }
    s
}

#[test]
fn recording_csv_round_trips_exactly() {
    let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 0.1, 200.0, 0.005, 1);
    let back = Recording::from_csv(&rec.to_csv()).unwrap();
    assert_eq!(back, rec);
    assert_eq!(rec.len(), 121);
    assert!(!rec.is_empty());
    assert!((rec.dt() - 0.005).abs() < 1e-15);
}

#[test]
fn recording_from_csv_accepts_padding_blank_lines_and_crlf() {
    let text = rows(20)
        .replace(',', " , ")
        .replace('\n', "\r\n")
        .replacen("\r\n", "\r\n\r\n", 3);
    let rec = Recording::from_csv(&format!("\n{text}\n\n")).unwrap();
    assert_eq!(rec.len(), 20);
    assert_eq!(rec.time[19], 19.0 * 0.01);
    assert_eq!(rec.force[7], 0.1);
}

#[test]
fn recording_from_csv_rejects_bad_input_with_line_numbers() {
    let err = |text: &str| Recording::from_csv(text).unwrap_err();
    assert_eq!(
        err("time,x,f\n0,0,0\n"),
        TissueError::BadHeader {
            line: 1,
            found: "time,x,f".into()
        }
    );
    assert_eq!(
        err(""),
        TissueError::TooFewRows {
            found: 0,
            min: MIN_ROWS
        }
    );
    let good = rows(20);
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    let with = |lines: &[String], i: usize, row: &str| {
        let mut l = lines.to_vec();
        l[i] = row.into();
        l.join("\n")
    };
    assert_eq!(
        err(&with(&lines, 4, "0.03,0.0003")),
        TissueError::FieldCount { line: 5, found: 2 }
    );
    assert_eq!(
        err(&with(&lines, 6, "0.05,abc,0.1")),
        TissueError::NotANumber {
            line: 7,
            column: "slider_displacement_m",
            text: "abc".into()
        }
    );
    assert!(matches!(
        err(&with(&lines, 6, "0.05,0.0005,NaN")),
        TissueError::NotANumber {
            line: 7,
            column: "force_n",
            ..
        }
    ));
    assert!(matches!(
        err(&with(&lines, 9, "0.07,0.0008,0.1")),
        TissueError::TimeNotIncreasing { line: 10, .. }
    ));
    // 0.0805 instead of 0.08: a step 5 % long, then one 5 % short
    let e = err(&with(&lines, 9, "0.0805,0.0008,0.1"));
    assert!(
        matches!(e, TissueError::NonUniformStep { line: 10, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("line 10"), "{e}");
    lines.truncate(MIN_ROWS);
    assert_eq!(
        err(&lines.join("\n")),
        TissueError::TooFewRows {
            found: MIN_ROWS - 1,
            min: MIN_ROWS
        }
    );
    // a blank line keeps the numbering of the lines after it
    let blank = good.replacen("\n", "\n\n", 1).replace("0.05,", "0.05x,");
    assert!(matches!(
        err(&blank),
        TissueError::NotANumber {
            line: 8,
            column: "time_s",
            ..
        }
    ));
}

#[test]
fn recording_new_rejects_bad_columns() {
    let t: Vec<f64> = (0..20).map(|j| j as f64).collect();
    let ok = || (t.clone(), vec![0.0; 20], vec![0.0; 20]);
    let (a, b, _) = ok();
    assert_eq!(
        Recording::new(a, b, vec![0.0; 19]).unwrap_err(),
        TissueError::LengthMismatch {
            time: 20,
            displacement: 20,
            force: 19
        }
    );
    let (a, mut b, c) = ok();
    b[3] = f64::INFINITY;
    assert!(matches!(
        Recording::new(a, b, c).unwrap_err(),
        TissueError::NotANumber {
            line: 5,
            column: "slider_displacement_m",
            ..
        }
    ));
    let (mut a, b, c) = ok();
    a[10] = 9.0;
    assert!(matches!(
        Recording::new(a, b, c).unwrap_err(),
        TissueError::TimeNotIncreasing { line: 12, .. }
    ));
    let (a, b, c) = ok();
    let mut rec = Recording::new(a, b, c).unwrap();
    rec.force.pop();
    assert!(matches!(
        fit(&rec, &FitOptions::default()),
        Err(TissueError::LengthMismatch { .. })
    ));
}

// ---------------------------------------------------------------------------------------
// fits
// ---------------------------------------------------------------------------------------

#[test]
fn fit_recovers_paper_wall_from_noise_free_trace() {
    let (rec, out) = synth(&paper_cam(), &WallParams::PAPER, 3.0, 1000.0, 0.0, 0);
    let f = fit(&rec, &FitOptions::default()).unwrap();
    report("paper, noise-free", &f, &WallParams::PAPER);
    assert_within(&f.params, &WallParams::PAPER, EXACT, "paper, noise-free");
    // mu_s N within one retraction stick step k v Δt = 0.24 mN
    assert!((f.params.static_limit - 0.08).abs() < 2.4e-4);
    assert!(f.rmse_n < 1e-7, "{}", f.rmse_n);
    assert_eq!(f.convention, ForceConvention::WallForce);
    // 3 revolutions: 3 retractions and 3 advances (the trailing dwell is dropped); every
    // advance starts from a relaxed retraction slip
    assert_eq!(f.phases.len(), 6);
    assert_eq!(f.handover_phases, 3);
    // the switches are Algorithm 1's: stick from the onset to the switch, then slip
    for p in &f.phases {
        let run = &out[p.stick_start..p.end];
        let first_slip = run.iter().position(|s| s.slip == 1.0).unwrap() + p.stick_start;
        assert_eq!(p.slip_start, first_slip, "{p:?}");
        assert!(out[p.slip_start..p.end].iter().all(|s| s.slip == 1.0));
        // the onset: no chatter step left in the stick part
        assert!(p.stick_start < p.slip_start);
        if p.retracting && p.start > 0 {
            // chatter through the dwell and into the retraction; found to the sample
            let onset = (p.start..p.slip_start)
                .rev()
                .find(|&j| out[j].slip == 1.0)
                .unwrap()
                + 1;
            assert_eq!(p.stick_start, onset, "{p:?}");
            assert!(p.stick_start > p.motion_start + 300);
        } else {
            assert_eq!(p.stick_start, p.start + FitOptions::DEFAULT_GUARD_SAMPLES);
        }
    }
}

#[test]
fn fit_recovers_other_wall_from_noise_free_trace() {
    let (rec, _) = synth(&paper_cam(), &OTHER, 3.0, 1000.0, 0.0, 0);
    let f = fit(&rec, &FitOptions::default()).unwrap();
    report("other, noise-free", &f, &OTHER);
    assert_within(&f.params, &OTHER, EXACT, "other, noise-free");
    assert!(f.rmse_n < 1e-7, "{}", f.rmse_n);
}

#[test]
fn fit_recovers_paper_wall_from_noisy_trace() {
    for seed in [11, 12] {
        let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 3.0, 1000.0, 0.005, seed);
        let f = fit(&rec, &FitOptions::default()).unwrap();
        report("paper, 5 mN", &f, &WallParams::PAPER);
        assert_within(&f.params, &WallParams::PAPER, NOISY_1KHZ, "paper, 5 mN");
        // the re-simulation is as good as the noise
        assert!((f.rmse_n / 0.005 - 1.0).abs() < 0.05, "{}", f.rmse_n);
        assert!((f.noise_n / 0.005 - 1.0).abs() < 0.1, "{}", f.noise_n);
        let range = rec.force.iter().cloned().fold(f64::MIN, f64::max)
            - rec.force.iter().cloned().fold(f64::MAX, f64::min);
        assert!((f.force_range_n - range).abs() < 1e-15);
        assert!((f.nrmse_percent - 100.0 * f.rmse_n / range).abs() < 1e-12);
        // the standard errors are of the size of the errors
        let (ek, ec) = (f.params.stiffness - 130.0, f.params.damping - 6.0);
        assert!(
            ek.abs() < 4.0 * f.stiffness_se,
            "{ek} vs {}",
            f.stiffness_se
        );
        assert!(ec.abs() < 4.0 * f.damping_se, "{ec} vs {}", f.damping_se);
        assert!(f.stiffness_se < 0.01 * 130.0 && f.damping_se < 0.01 * 6.0);
        // both plateaus agree with the shared mu_k N
        for mu in [f.friction_limit_retract_n, f.friction_limit_advance_n] {
            assert!((mu / 0.14 - 1.0).abs() < 0.005, "{mu}");
        }
    }
}

#[test]
fn fit_recovers_other_wall_from_noisy_trace() {
    let (rec, _) = synth(&paper_cam(), &OTHER, 3.0, 1000.0, 0.005, 21);
    let f = fit(&rec, &FitOptions::default()).unwrap();
    report("other, 5 mN", &f, &OTHER);
    assert_within(&f.params, &OTHER, NOISY_1KHZ, "other, 5 mN");
    assert!((f.rmse_n / 0.005 - 1.0).abs() < 0.05, "{}", f.rmse_n);
}

#[test]
fn fit_reads_the_traction_convention() {
    let (rec, _) = synth(&paper_cam(), &WallParams::PAPER, 1.0, 500.0, 0.005, 3);
    let wall = fit(&rec, &FitOptions::default()).unwrap();
    let traction = Recording {
        force: rec.force.iter().map(|f| -f).collect(),
        ..rec.clone()
    };
    let auto = fit(&traction, &FitOptions::default()).unwrap();
    assert_eq!(auto.convention, ForceConvention::Traction);
    assert_eq!(auto.params, wall.params);
    assert_eq!(auto.rmse_n, wall.rmse_n);
    let told = FitOptions {
        convention: ForceConvention::Traction,
        ..FitOptions::default()
    };
    assert_eq!(fit(&traction, &told).unwrap().params, wall.params);
    // the model trace is in the recording's convention
    let m = model_force(
        &traction,
        &auto.params,
        ForceConvention::Auto,
        TargetSign::default(),
    )
    .unwrap();
    let w = model_force(
        &rec,
        &auto.params,
        ForceConvention::WallForce,
        TargetSign::default(),
    )
    .unwrap();
    assert!(m.iter().zip(&w).all(|(a, b)| *a == -*b));
    assert!(
        m.iter()
            .zip(&traction.force)
            .all(|(a, b)| (a - b).abs() < 0.03)
    );
}

#[test]
fn fit_refuses_damping_without_a_handover() {
    // tau_ret = 5 s: the retraction slip (4.5 s) does not relax before the advance, so
    // no stick part starts from a known elastic force, and every stick part moves at one
    // velocity
    let slow = WallParams {
        tau_retract: 5.0,
        ..WallParams::PAPER
    };
    let (rec, _) = synth(&paper_cam(), &slow, 2.0, 500.0, 0.0, 0);
    match fit(&rec, &FitOptions::default()) {
        Err(TissueError::Unidentifiable { parameter, reason }) => {
            assert_eq!(parameter, "c_tissue");
            assert!(reason.contains("relaxed slip"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn fit_refuses_a_recording_without_strokes() {
    let t: Vec<f64> = (0..100).map(|j| j as f64 * 0.01).collect();
    let still = Recording::new(t, vec![0.001; 100], vec![0.05; 100]).unwrap();
    assert!(matches!(
        fit(&still, &FitOptions::default()),
        Err(TissueError::Unidentifiable {
            parameter: "the stick-slip switches",
            ..
        })
    ));
}

#[test]
fn fit_options_reject_bad_input() {
    let ok = FitOptions::default();
    assert!(ok.validate().is_ok());
    let name = |o: FitOptions| match o.validate() {
        Err(TissueError::InvalidOption { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        name(FitOptions {
            guard_samples: 0,
            ..ok
        }),
        "guard_samples"
    );
    assert_eq!(
        name(FitOptions {
            min_part_samples: 2,
            ..ok
        }),
        "min_part_samples"
    );
    assert_eq!(name(FitOptions { max_iters: 0, ..ok }), "max_iters");
}

// ---------------------------------------------------------------------------------------
// the shipped recording
// ---------------------------------------------------------------------------------------

#[test]
fn shipped_recording_recovers_paper_wall() {
    let rec = Recording::from_csv(SHIPPED).unwrap();
    assert_eq!(rec.len(), 6001);
    let f = fit(&rec, &FitOptions::default()).unwrap();
    report("shipped", &f, &WallParams::PAPER);
    assert_within(&f.params, &WallParams::PAPER, NOISY_500HZ, "shipped");
    assert!(
        (f.rmse_n / SHIPPED_NOISE_N - 1.0).abs() < 0.05,
        "{}",
        f.rmse_n
    );
    assert!(f.nrmse_percent < 2.0, "{}", f.nrmse_percent);
}

#[test]
fn shipped_recording_matches_its_generator() {
    let file = Recording::from_csv(SHIPPED).unwrap();
    let made = Recording::from_csv(&shipped_text()).unwrap();
    assert_eq!(file.len(), made.len());
    for j in 0..file.len() {
        assert!((file.time[j] - made.time[j]).abs() < 1e-12, "row {j}");
        let dx = (file.displacement[j] - made.displacement[j]).abs();
        assert!(dx <= 1.01e-9, "row {j}: {dx}");
        let df = (file.force[j] - made.force[j]).abs();
        assert!(df <= 1.01e-6, "row {j}: {df}");
    }
    assert!(SHIPPED.len() < 200_000);
}

/// Writes `tests/data/tissue-paper-10rpm.csv`: `cargo test -p capsule --test
/// tissue write_shipped_recording -- --ignored`.
#[test]
#[ignore]
fn write_shipped_recording() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/tissue-paper-10rpm.csv"
    );
    std::fs::write(path, shipped_text()).unwrap();
}

/// The survey behind the noisy tolerances: 20 seeds per setting (slow in debug:
/// `cargo test --release -p capsule --test tissue fit_accuracy -- --ignored
/// --nocapture`).
#[test]
#[ignore]
fn fit_accuracy_survey_over_seeds() {
    let law = paper_cam();
    let settings = [
        (
            "paper, 1 kHz, 3 rev",
            WallParams::PAPER,
            1000.0,
            3.0,
            NOISY_1KHZ,
        ),
        ("other, 1 kHz, 3 rev", OTHER, 1000.0, 3.0, NOISY_1KHZ),
        (
            "paper, 500 Hz, 2 rev",
            WallParams::PAPER,
            500.0,
            2.0,
            NOISY_500HZ,
        ),
    ];
    for (name, wall, rate, revs, tol) in settings {
        let mut worst = [0.0_f64; 6];
        let mut rms = [0.0_f64; 6];
        let mut rmse = (f64::INFINITY, 0.0_f64);
        for seed in 1..=20 {
            let (rec, _) = synth(&law, &wall, revs, rate, 0.005, seed);
            let f = fit(&rec, &FitOptions::default()).unwrap();
            let e = errors(&f.params, &wall);
            for i in 0..6 {
                worst[i] = worst[i].max(e[i].abs());
                rms[i] += e[i] * e[i] / 20.0;
            }
            rmse = (rmse.0.min(f.rmse_n), rmse.1.max(f.rmse_n));
        }
        let rms = rms.map(f64::sqrt);
        eprintln!(
            "{name}: rms {rms:.4?}\n    worst {worst:.4?}\n    rmse {:.5}..{:.5} N",
            rmse.0, rmse.1
        );
        for i in 0..6 {
            assert!(worst[i] <= tol[i], "{name}: {} {}", NAMES[i], worst[i]);
        }
    }
}
