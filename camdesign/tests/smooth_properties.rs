//! Property tests of every motion law through the `CamLaw` (issue 13): random closed polylines
//! whose pieces follow random laws, against the laws' closed forms — duty, steepest slopes,
//! mean lift, curvature, certified radii, peak acceleration and jerk — and the rocking moment
//! of a smooth fall against a filleted line fall of the same timing.

use std::f64::consts::TAU;

use camdesign::{
    CamLaw, LawError, MotionLaw, OscarParams, oscar, polyline_with_laws, rocking_moment_amplitude,
};
use proptest::prelude::*;

/// One piece of a random law: span (θ, rad), heights, law.
#[derive(Debug, Clone, Copy)]
struct Piece {
    t0: f64,
    t1: f64,
    h0: f64,
    h1: f64,
    law: MotionLaw,
}

prop_compose! {
    fn polyline_strategy()(
        r_p in 0.005f64..0.02,
        n in 2usize..7,
        gaps in proptest::collection::vec(0.2f64..1.0, 7),
        heights in proptest::collection::vec(0.0f64..0.012, 7),
        picks in proptest::collection::vec(0usize..7, 7),
    ) -> (f64, Vec<(f64, f64)>, Vec<MotionLaw>) {
        let total: f64 = gaps[..n].iter().sum();
        let mut t = 0.0;
        let mut corners = Vec::with_capacity(n);
        for i in 0..n {
            corners.push((t, heights[i]));
            t += TAU * gaps[i] / total;
        }
        let laws = picks[..n].iter().map(|&k| MotionLaw::ALL[k]).collect();
        (r_p, corners, laws)
    }
}

fn pieces(corners: &[(f64, f64)], laws: &[MotionLaw]) -> Vec<Piece> {
    let n = corners.len();
    (0..n)
        .map(|i| {
            let (t0, h0) = corners[i];
            let (t1, h1) = if i + 1 < n {
                corners[i + 1]
            } else {
                (TAU, corners[0].1)
            };
            Piece {
                t0,
                t1,
                h0,
                h1,
                law: laws[i],
            }
        })
        .collect()
}

/// Curvature of a piece at θ from the law's own `f′`, `f″` in the developed plane.
fn piece_curvature(p: &Piece, r: f64, theta: f64) -> f64 {
    let l = r * (p.t1 - p.t0);
    let u = (theta - p.t0) / (p.t1 - p.t0);
    let v = p.law.eval(u);
    let (dh, d2) = ((p.h1 - p.h0) / l * v.f1, (p.h1 - p.h0) / (l * l) * v.f2);
    d2 / (1.0 + dh * dh).powf(1.5)
}

fn check_law(r: f64, corners: &[(f64, f64)], laws: &[MotionLaw]) -> Result<(), TestCaseError> {
    let law = polyline_with_laws(r, corners, &vec![0.0; corners.len()], laws);
    let law = match law {
        Ok(l) => l,
        // a slope steeper than the law allows (vertical tangent) is refused: skip
        Err(LawError::VerticalTangent { .. }) => return Ok(()),
        Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
    };
    let ps = pieces(corners, laws);
    // duty: a piece rises or falls over its whole span
    let (mut up, mut down) = (0.0, 0.0);
    let (mut rise_slope, mut fall_slope) = (0.0f64, 0.0f64);
    let mut area = 0.0;
    for p in &ps {
        let len = r * (p.t1 - p.t0);
        let steep = p.law.peak_velocity() * (p.h1 - p.h0).abs() / len;
        if p.h1 > p.h0 {
            up += p.t1 - p.t0;
            rise_slope = rise_slope.max(steep);
        } else if p.h1 < p.h0 {
            down += p.t1 - p.t0;
            fall_slope = fall_slope.max(steep);
        }
        area += 0.5 * (p.h0 + p.h1) * len;
    }
    let d = law.duty();
    prop_assert!(
        (d.retract - up / TAU).abs() < 1e-12,
        "{} vs {}",
        d.retract,
        up / TAU
    );
    prop_assert!((d.advance - down / TAU).abs() < 1e-12);
    prop_assert!((d.dwell - (1.0 - (up + down) / TAU)).abs() < 1e-12);
    let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    prop_assert!(rel(law.max_rise_angle(r).tan(), rise_slope));
    prop_assert!(rel(law.max_fall_angle(r).tan(), fall_slope));
    prop_assert!((law.mean_lift() - area / law.period()).abs() < 1e-15);
    // curvature at random angles: the closed form, and a finite-difference check of it
    let mut sampled_min = (f64::INFINITY, f64::INFINITY); // crest, valley
    for k in 0..4000 {
        let theta = TAU * (k as f64 + 0.5) / 4000.0;
        let p = ps
            .iter()
            .find(|p| theta >= p.t0 && theta < p.t1)
            .expect("pieces cover the revolution");
        let kappa = law.curvature(theta);
        let own = piece_curvature(p, r, theta);
        prop_assert!(
            (kappa - own).abs() <= 1e-9 * own.abs() + 1e-9,
            "κ {kappa} vs {own} at θ = {theta}"
        );
        if k % 97 == 0 && theta - p.t0 > 1e-3 && p.t1 - theta > 1e-3 {
            let e = 1e-6;
            let dh = |t: f64| law.dh_dtheta(t) / r;
            let fd = (dh(theta + e) - dh(theta - e)) / (2.0 * e * r);
            let s = dh(theta);
            let fd_kappa = fd / (1.0 + s * s).powf(1.5);
            prop_assert!(
                (fd_kappa - kappa).abs() <= 1e-4 * kappa.abs() + 1e-3,
                "finite differences {fd_kappa} vs {kappa}"
            );
        }
        if kappa < 0.0 {
            sampled_min.0 = sampled_min.0.min(-1.0 / kappa);
        } else if kappa > 0.0 {
            sampled_min.1 = sampled_min.1.min(1.0 / kappa);
        }
    }
    // the certified radii bound every sample from below, and tightly
    let radii = law.radii();
    for (bound, sampled, sharp) in [
        (radii.min_convex, sampled_min.0, radii.sharp_convex),
        (radii.min_concave, sampled_min.1, radii.sharp_concave),
    ] {
        if sharp > 0 {
            prop_assert_eq!(bound, Some(0.0));
        } else if let Some(b) = bound {
            prop_assert!(
                b <= sampled * (1.0 + 1e-12),
                "bound {b} above sample {sampled}"
            );
            prop_assert!(
                b >= sampled * (1.0 - 2e-3),
                "bound {b} loose against {sampled}"
            );
        }
    }
    // kinematics: the acceleration is continuous iff there is no corner and no harmonic
    // piece against a neighbour (its f'' is ±π²/2 at the ends)
    let omega = 3.0;
    let harmonic = ps
        .iter()
        .any(|p| p.law == MotionLaw::Harmonic && p.h0 != p.h1);
    let continuous = law.corners().is_empty() && !harmonic;
    prop_assert_eq!(law.acceleration_is_continuous(), continuous);
    match (law.peak_acceleration(omega), law.peak_jerk(omega)) {
        (Some(a), Some(j)) => {
            prop_assert!(continuous);
            let (mut pa, mut pj) = (0.0f64, 0.0f64);
            for p in &ps {
                if p.law == MotionLaw::Line || p.h0 == p.h1 {
                    continue;
                }
                let l = r * (p.t1 - p.t0);
                let dh = (p.h1 - p.h0).abs();
                pa = pa.max(p.law.peak_acceleration() * dh / (l * l));
                pj = pj.max(p.law.peak_jerk() * dh / (l * l * l));
            }
            let (fa, fj) = ((omega * r).powi(2), (omega * r).powi(3));
            prop_assert!(rel(a.value, fa * pa), "{} vs {}", a.value, fa * pa);
            prop_assert!(rel(j.value, fj * pj), "{} vs {}", j.value, fj * pj);
            // and it is reached where it says
            let at = law.kinematics(a.theta, omega).acceleration.abs();
            prop_assert!(rel(at, a.value) || pa == 0.0, "{at} at θ vs {}", a.value);
        }
        (None, None) => prop_assert!(!continuous),
        other => prop_assert!(false, "acceleration and jerk disagree: {:?}", other),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_law_through_the_camlaw((r, corners, laws) in polyline_strategy()) {
        check_law(r, &corners, &laws)?;
    }
}

#[test]
fn each_law_alone_through_the_camlaw() {
    // every law as a rise and a fall between two dwells, and as the whole law
    for law in MotionLaw::ALL {
        let corners = [
            (0.0, 0.0),
            (1.0, 0.0),
            (3.0, 0.008),
            (4.0, 0.008),
            (5.5, 0.0),
        ];
        let laws = [MotionLaw::Line, law, MotionLaw::Line, law, MotionLaw::Line];
        check_law(0.01, &corners, &laws).unwrap();
        check_law(0.01, &[(0.0, 0.0), (4.0, 0.006)], &[law, law]).unwrap();
    }
}

fn law_of(fall: MotionLaw, rise: MotionLaw, blend: f64) -> Result<CamLaw, LawError> {
    oscar(
        0.010,
        &OscarParams {
            rise_law: rise,
            fall_law: fall,
            dwell_fraction: 0.02,
            ..OscarParams::paper(1, blend)
        },
    )
}

/// Issue 13: a smooth fall rocks the capsule less than a line fall with fillets of the same
/// timing (the paper's cam: n = 12, 2 g sliders, 10 rpm).
#[test]
fn smooth_fall_rocks_less_than_a_filleted_line_fall() {
    let omega = 10.0 * TAU / 60.0;
    let (n, mass) = (12, 0.002);
    let amplitude = |law: &CamLaw| {
        let a = rocking_moment_amplitude(law, n, mass, omega).unwrap();
        assert!(a.gap <= 1e-9 * a.value, "{a:?}");
        a.value
    };
    for smooth in [
        MotionLaw::Cycloidal,
        MotionLaw::Poly345,
        MotionLaw::Poly4567,
        MotionLaw::ModifiedSine,
        MotionLaw::ModifiedTrapezoid,
    ] {
        let cam = law_of(smooth, smooth, 0.0).unwrap();
        let m_smooth = amplitude(&cam);
        let mut compared = 0;
        for blend in [0.0002, 0.0005, 0.001, 0.002] {
            let Ok(lines) = law_of(MotionLaw::Line, MotionLaw::Line, blend) else {
                continue;
            };
            compared += 1;
            let m_lines = amplitude(&lines);
            assert!(
                m_smooth < m_lines,
                "{smooth}: {m_smooth} N·m, lines with {blend} m fillets: {m_lines} N·m"
            );
            if smooth == MotionLaw::Cycloidal {
                println!(
                    "rocking amplitude: cycloidal {m_smooth:.3e} N·m, line fall with {} mm fillets {m_lines:.3e} N·m",
                    blend * 1e3
                );
            }
        }
        assert!(compared >= 2);
        // the smooth law's peak acceleration is exact and continuous
        let peak = cam.peak_acceleration(omega).unwrap();
        let fall = TAU * 0.010 * 0.085;
        assert!(
            (peak.value
                - omega * omega * 1e-4 * smooth.peak_acceleration() * 0.010 / (fall * fall))
                .abs()
                < 1e-12 * peak.value
        );
        assert!(
            law_of(MotionLaw::Line, MotionLaw::Line, 0.0005)
                .unwrap()
                .peak_acceleration(omega)
                .is_none()
        );
    }
    let sharp = law_of(MotionLaw::Line, MotionLaw::Line, 0.0).unwrap();
    assert!(sharp.peak_jerk(omega).is_none());
    // a smooth rise against a line fall: sharp slope corners, no continuous acceleration
    let mixed = law_of(MotionLaw::Line, MotionLaw::Cycloidal, 0.0).unwrap();
    assert_eq!(mixed.corners().len(), 2);
    assert!(mixed.peak_acceleration(omega).is_none());
}
