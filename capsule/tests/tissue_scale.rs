//! The tissue fit does not depend on the units of the recording (issue 10.7), and reads CSV
//! as spreadsheets write it (issue 10.8).

use capsule::tissue::{FitOptions, Recording, TissueError, TissueFit, fit, model_force};
use proptest::prelude::*;
use std::sync::OnceLock;

/// The shipped recording (see `tests/data/tissue-paper-10rpm.md`).
const SHIPPED: &str = include_str!("../../tests/data/tissue-paper-10rpm.csv");

fn shipped() -> Recording {
    Recording::from_csv(SHIPPED).unwrap()
}

/// How far rounding the scaled recording's values (not powers of two) may move a figure,
/// relative: the relaxation times stop at Nelder–Mead's termination, so a 1-ulp change of
/// the data moves `tau_adv` by up to 1.3e-5 and the figures that depend on it (`c`, `mu_s N`,
/// the RMSE) by up to 1e-6; `k` moves by 1e-9 (measured over this file's cases). Their
/// standard errors are about 1e-2.
const ROUNDING: f64 = 1e-4;

/// The fit of the shipped recording, computed once.
fn base_fit() -> &'static TissueFit {
    static BASE: OnceLock<TissueFit> = OnceLock::new();
    BASE.get_or_init(|| fit(&shipped(), &FitOptions::default()).unwrap())
}

/// `rec` with time multiplied by `s`, displacement by `b` and force by `a`.
fn scaled(rec: &Recording, s: f64, b: f64, a: f64) -> Recording {
    Recording::new(
        rec.time.iter().map(|t| t * s).collect(),
        rec.displacement.iter().map(|x| x * b).collect(),
        rec.force.iter().map(|f| f * a).collect(),
    )
    .unwrap()
}

/// Every reported figure of a fit.
fn figures(f: &TissueFit) -> [(&'static str, f64); 17] {
    let p = &f.params;
    [
        ("k", p.stiffness),
        ("c", p.damping),
        ("mu_s N", p.static_limit),
        ("mu_k N", p.friction_limit),
        ("tau_ret", p.tau_retract),
        ("tau_adv", p.tau_advance),
        ("k se", f.stiffness_se),
        ("c se", f.damping_se),
        ("mu_k N retract", f.friction_limit_retract_n),
        ("mu_k N advance", f.friction_limit_advance_n),
        ("stick rmse", f.stick_rmse_n),
        ("slip rmse", f.slip_rmse_n),
        ("rmse", f.rmse_n),
        ("nrmse", f.nrmse_percent),
        ("force range", f.force_range_n),
        ("noise", f.noise_n),
        ("dt", f.dt_s),
    ]
}

/// Powers of (time, displacement, force) in each figure's unit, in the order of [`figures`].
const DIMENSIONS: [(i32, i32, i32); 17] = [
    (0, -1, 1),
    (1, -1, 1),
    (0, 0, 1),
    (0, 0, 1),
    (1, 0, 0),
    (1, 0, 0),
    (0, -1, 1),
    (1, -1, 1),
    (0, 0, 1),
    (0, 0, 1),
    (0, 0, 1),
    (0, 0, 1),
    (0, 0, 1),
    (0, 0, 0),
    (0, 0, 1),
    (0, 0, 1),
    (1, 0, 0),
];

/// Checks that `got` (the fit of the recording scaled by time `s`, displacement `b`, force
/// `a`, given as base-10 logarithms) is `base` with each figure scaled by its unit, to
/// `tol` relative, and finite.
fn check_scaled(base: &TissueFit, got: &TissueFit, (ls, lb, la): (f64, f64, f64), tol: f64) {
    for ((name, want), ((_, have), (dt, dx, df))) in figures(base)
        .into_iter()
        .zip(figures(got).into_iter().zip(DIMENSIONS))
    {
        assert!(have.is_finite(), "{name} = {have}");
        // the factor as a logarithm: it may not be representable
        let lf = dt as f64 * ls + dx as f64 * lb + df as f64 * la;
        let ratio = (have.abs().log10() - want.abs().log10() - lf).abs();
        let rel = ratio * std::f64::consts::LN_10;
        assert!(
            have.signum() == want.signum() && rel <= tol,
            "{name}: {have:e}, expected {want:e} × 1e{lf}: off by {rel:e}"
        );
    }
    assert_eq!(got.phases, base.phases);
    assert_eq!(got.convention, base.convention);
}

#[test]
fn fit_of_the_shipped_recording_at_1e_minus_200_is_the_fit_in_si() {
    let rec = shipped();
    let base = fit(&rec, &FitOptions::default()).unwrap();
    let tiny = fit(&scaled(&rec, 1.0, 1e-200, 1e-200), &FitOptions::default()).unwrap();
    // k is force over displacement: unchanged
    check_scaled(&base, &tiny, (0.0, -200.0, -200.0), ROUNDING);
    assert!((base.params.stiffness - 128.85).abs() < 0.01, "{base:?}");
}

#[test]
fn fit_at_powers_of_two_is_exactly_scaled() {
    let rec = shipped();
    let base = fit(&rec, &FitOptions::default()).unwrap();
    let (s, b, a) = (2f64.powi(-40), 2f64.powi(300), 2f64.powi(-500));
    let got = fit(&scaled(&rec, s, b, a), &FitOptions::default()).unwrap();
    assert_eq!(got.params.stiffness, base.params.stiffness * a / b);
    assert_eq!(got.params.damping, base.params.damping * a * s / b);
    assert_eq!(got.params.static_limit, base.params.static_limit * a);
    assert_eq!(got.params.friction_limit, base.params.friction_limit * a);
    assert_eq!(got.params.tau_retract, base.params.tau_retract * s);
    assert_eq!(got.params.tau_advance, base.params.tau_advance * s);
    assert_eq!(got.stiffness_se, base.stiffness_se * a / b);
    assert_eq!(got.rmse_n, base.rmse_n * a);
    assert_eq!(got.nrmse_percent, base.nrmse_percent);
}

#[test]
fn model_force_is_scale_free() {
    let rec = shipped();
    let f = fit(&rec, &FitOptions::default()).unwrap();
    let m = model_force(&rec, &f.params, f.convention, Default::default()).unwrap();
    let (b, a) = (1e-250, 1e-100);
    let p = capsule::stickslip::WallParams {
        stiffness: f.params.stiffness * a / b,
        damping: f.params.damping * a / b,
        static_limit: f.params.static_limit * a,
        friction_limit: f.params.friction_limit * a,
        ..f.params
    };
    let big = scaled(&rec, 1.0, b, a);
    let got = model_force(&big, &p, f.convention, Default::default()).unwrap();
    for (j, (g, w)) in got.iter().zip(&m).enumerate() {
        assert!(
            (g / a - w).abs() <= 1e-9 * (w.abs() + 0.01),
            "sample {j}: {g:e} vs {w:e}"
        );
    }
}

#[test]
fn fit_whose_stiffness_is_beyond_f64_is_refused() {
    // k ≈ 129 N/m × 1e200 / 1e-200 = 1.3e402: not a double
    let rec = scaled(&shipped(), 1.0, 1e-200, 1e200);
    match fit(&rec, &FitOptions::default()) {
        Err(TissueError::OutOfRange { quantity, .. }) => assert_eq!(quantity, "k_tissue"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn recording_from_csv_accepts_a_byte_order_mark() {
    let with_bom = format!("\u{FEFF}{SHIPPED}");
    assert_eq!(Recording::from_csv(&with_bom).unwrap(), shipped());
    // only at the start: elsewhere it is still not a number
    let inner = SHIPPED.replacen("\n0.002,", "\n\u{FEFF}0.002,", 1);
    assert!(matches!(
        Recording::from_csv(&inner),
        Err(TissueError::NotANumber { line: 3, .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Scaling force by `a`, displacement by `b` and time by `s` scales every figure by its
    /// unit (`k` by a/b, `c` by a s/b, `tau` by s) and keeps it finite.
    #[test]
    fn fit_is_scale_invariant(
        la in -200.0f64..200.0,
        lb in -200.0f64..200.0,
        ls in -100.0f64..100.0,
    ) {
        // k ≈ 129 a/b and c ≈ 6 a s/b must be doubles
        prop_assume!((la - lb).abs() <= 300.0 && (la - lb + ls).abs() <= 300.0);
        let rec = shipped();
        let base = base_fit();
        let (s, b, a) = (10f64.powf(ls), 10f64.powf(lb), 10f64.powf(la));
        let got = fit(&scaled(&rec, s, b, a), &FitOptions::default()).unwrap();
        // 10^x is itself rounded: compare against the logarithms actually applied
        let logs = (s.log10(), b.log10(), a.log10());
        check_scaled(base, &got, logs, ROUNDING);
    }
}
