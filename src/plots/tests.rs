//! Tests of the plots: well-formed SVG, the series drawn, the density limits.

use super::*;
use camdesign::{DriveModel, MotorTorque, OscarParams, SliderLoads, oscar, polyline};
use capsule::IdealThrust;

fn paper_k1(blend: f64) -> CamLaw {
    oscar(0.010, &OscarParams::paper(1, blend)).unwrap()
}

/// Well-formed, finite SVG holding `title`; returns the number of `<polyline` elements
/// that are not axes or ticks (plotters draws those black, 1 px wide): data series and
/// legend samples.
fn check(svg: &str, title: &str) -> usize {
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..80]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains(title), "title {title:?} missing");
    assert!(!svg.contains("NaN"), "NaN in the SVG");
    assert!(!svg.contains("inf"), "inf in the SVG");
    svg.lines()
        .filter(|l| l.starts_with("<polyline"))
        .filter(|l| !l.contains(r##"stroke="#000000" stroke-width="1""##))
        .count()
}

#[test]
fn compact_polylines_drops_repeats_and_straight_runs_only() {
    let svg = r#"<polyline fill="none" points="0,0 1,1 1,1 2,2 3,2 3,9 3,1 4,1 "/>"#;
    assert_eq!(
        compact_polylines(svg),
        r#"<polyline fill="none" points="0,0 2,2 3,2 3,9 3,1 4,1 "/>"#
    );
    assert_eq!(compact_polylines("<svg>x</svg>"), "<svg>x</svg>");
}

#[test]
fn kinematics_svg_four_panels_with_sharp_corner_jumps() {
    let law = paper_k1(0.0);
    let svg = kinematics_svg(&law, TAU * 10.0 / 60.0).unwrap();
    assert_eq!(check(&svg, "Slider kinematics at 10.00 rpm"), 4);
    assert!(svg.contains("lift h (mm)") && svg.contains("jerk (m/s³)"));
    assert!(svg.contains("sharp corner"));
    assert!(svg.len() < 200_000, "{} bytes", svg.len());
}

#[test]
fn kinematics_svg_of_blended_law_and_zero_speed() {
    let law = paper_k1(0.0005);
    let svg = kinematics_svg(&law, 3.0).unwrap();
    assert_eq!(check(&svg, "Slider kinematics"), 4);
    assert!(!svg.contains("sharp corner"));
    let svg = kinematics_svg(&law, 0.0).unwrap();
    assert_eq!(check(&svg, "Slider kinematics at 0 rpm"), 4);
}

#[test]
fn law_angles_straddle_every_joint() {
    let law = paper_k1(0.0005);
    let t = law_angles(&law);
    let r = law.pitch_radius();
    for g in law.segments() {
        let a = g.start() / r;
        assert!(t.iter().any(|&v| v > a && v - a <= 2e-9), "after {a}");
        let b = g.end() / r;
        assert!(t.iter().any(|&v| v < b && b - v <= 2e-9), "before {b}");
    }
    assert!(t.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn decimate_keeps_extremes_and_bounds_size() {
    let pts: Vec<(f64, f64)> = (0..100_000)
        .map(|i| {
            let x = i as f64 / 100_000.0;
            (x, if i == 54_321 { 10.0 } else { x.sin() })
        })
        .collect();
    let d = decimate(pts.clone(), MAX_POINTS_PER_SERIES);
    assert!(d.len() <= MAX_POINTS_PER_SERIES);
    assert!(d.contains(&pts[54_321]));
    assert_eq!(d[0], pts[0]);
    assert_eq!(*d.last().unwrap(), *pts.last().unwrap());
    assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
}

#[test]
fn span_of_constant_and_empty_is_finite_and_open() {
    let (lo, hi) = span([1.12, 1.12], 0.0);
    assert!(lo < 1.12 && hi > 1.12);
    let (lo, hi) = span([0.0; 3], 0.0);
    assert_eq!((lo, hi), (-1.0, 1.0));
    let (lo, hi) = span([f64::NAN], 0.5);
    assert!(lo.is_finite() && hi.is_finite() && lo < hi);
}

#[test]
fn slope_svg_series_and_limits() {
    let law = paper_k1(0.0);
    let svg = slope_svg(&law, [0.009, 0.010, 0.011], Some((45.0, 70.0))).unwrap();
    // 3 radii + 2 limits, each a line and a legend sample
    assert_eq!(check(&svg, "Slope angle"), 10);
    assert!(svg.contains("rise limit +45.00°") && svg.contains("fall limit −70.00°"));
    assert!(svg.contains("inner r = 9.000 mm"));
    let svg = slope_svg(&law, [0.01; 3], None).unwrap();
    assert_eq!(check(&svg, "Slope angle"), 2);
    assert!(svg.contains("inner = pitch = outer r = 10.00 mm"));
    assert!(slope_svg(&law, [0.0, 0.01, 0.01], None).is_err());
}

#[test]
fn thrust_svg_exact_steps_and_traces() {
    let law = paper_k1(0.0);
    let ideal = IdealThrust::new(&law, 12, 0.14, 0.0);
    let svg = thrust_svg(&ideal, &[]).unwrap();
    assert_eq!(check(&svg, "Capsule thrust, n = 12 sliders"), 2 * (2 + 2));
    assert!(svg.contains("ideal mean 1.385 N (exact)"));
    let theta: Vec<f64> = (0..3600).map(|j| TAU * j as f64 / 3600.0).collect();
    let vals: Vec<f64> = theta.iter().map(|t| 1.0 + 0.1 * t.sin()).collect();
    let mut with_nan = vals.clone();
    with_nan[7] = f64::NAN;
    with_nan[8] = f64::INFINITY;
    let traces = [
        Trace {
            theta: &theta,
            values: &vals,
            label: "kv-coulomb Σ F_wall",
        },
        Trace {
            theta: &theta,
            values: &with_nan,
            label: "paper Σ F_wall",
        },
    ];
    let svg = thrust_svg(&ideal, &traces).unwrap();
    assert_eq!(check(&svg, "Capsule thrust"), 2 * (4 + 2));
    assert!(svg.contains("kv-coulomb Σ F_wall"));
}

#[test]
fn thrust_svg_of_constant_and_zero_thrust() {
    // one slider always advancing of ten: constant thrust
    let law = polyline(0.01, &[(0.0, 0.0), (TAU * 0.9, 0.01)], &[0.0, 0.0]).unwrap();
    let ideal = IdealThrust::new(&law, 10, 0.14, 0.0);
    assert!(ideal.std < 1e-12);
    assert_eq!(
        check(&thrust_svg(&ideal, &[]).unwrap(), "Capsule thrust"),
        8
    );
    let ideal = IdealThrust::new(&law, 10, 0.0, 0.0);
    assert_eq!(
        check(&thrust_svg(&ideal, &[]).unwrap(), "μk N = 0 N per slider"),
        8
    );
}

fn torque_model(law: &CamLaw) -> (MotorTorque, Vec<f64>) {
    let loads = SliderLoads {
        mass: 0.0015,
        spring_rate: 5000.0,
        preload: 2.0,
        wall_friction: 0.14,
        guide_friction: 0.02,
        contact_friction: 0.0,
    };
    let model = DriveModel::new(law, 12, loads, 0.0, 0.009).unwrap();
    let omega = TAU * 10.0 / 60.0;
    let t = model.motor_torque(omega, 3600);
    let without = torque_without_assist(&model, omega, &t.theta, 0.0);
    (t, without)
}

#[test]
fn torque_svg_with_and_without_assist() {
    let law = paper_k1(0.0005);
    let (t, without) = torque_model(&law);
    let peak = without.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // the exact peak bounds the sampled one from above, and 3600 samples come close to it
    assert!(peak <= t.peak_without_assist * (1.0 + 1e-12));
    assert!(t.peak_without_assist - peak <= 1e-2 * peak.abs());
    let svg = torque_svg(&t, Some(&without)).unwrap();
    assert_eq!(check(&svg, "Motor torque over one revolution"), 6);
    assert!(svg.contains("mN·m (exact)"));
    let svg = torque_svg(&t, None).unwrap();
    assert_eq!(check(&svg, "Motor torque"), 4);
}

#[test]
fn torque_svg_of_empty_trace() {
    let t = MotorTorque {
        theta: vec![],
        torque: vec![],
        mean: 0.0,
        min: 0.0,
        max: 0.0,
        rms: 0.0,
        peak_without_assist: 0.0,
        assist_energy: 0.0,
        work_per_rev: 0.0,
    };
    // the empty torque series draws nothing; its legend sample, the mean and its sample do
    assert_eq!(check(&torque_svg(&t, None).unwrap(), "Motor torque"), 3);
}

#[test]
fn duty_map_svg_cells_bar_and_marker() {
    let pts = capsule::sweep::duty_map(11, &[1, 2], &[12], &|_| {});
    let svg = duty_map_svg(&pts, Some((0.91, 0.085))).unwrap();
    check(&svg, "Duty map");
    assert!(svg.contains("k = 1, n = 12"));
    // 66 cells of the k = 1 slice, 64 colour-bar bands, the background and frame rects
    let rects = svg.matches("<rect").count();
    assert!((66 + 64..66 + 64 + 6).contains(&rects), "{rects} rects");
    assert!(svg.contains("<circle") && svg.contains(">\ndesign\n"));
    assert!(duty_map_svg(&[], None).is_err());
    // a single point and a constant map still draw
    let one = [capsule::sweep::evaluate(1, 12, 0.5, 0.5)];
    check(&duty_map_svg(&one, None).unwrap(), "Duty map");
}

#[test]
fn ripple_map_svg_rows_by_n_or_k() {
    let pts = capsule::sweep::ripple_map(41, &[1, 2], &[3, 12, 24], &|_| {});
    let svg = ripple_map_svg(&pts, Some(0.824)).unwrap();
    check(&svg, "Ripple map: ideal thrust cv over Δd and n, k = 1");
    assert!(svg.contains("sliders n"));
    let rects = svg.matches("<rect").count();
    assert!((3 * 41 + 64..3 * 41 + 64 + 6).contains(&rects), "{rects}");
    // Δd = 0 has mean 0: a grey cell and the caption says why
    assert!(svg.contains("cv undefined"));
    let single_n = capsule::sweep::ripple_map(21, &[1, 2, 3], &[12], &|_| {});
    let svg = ripple_map_svg(&single_n, None).unwrap();
    check(&svg, "cv over Δd and k, n = 12");
    assert!(ripple_map_svg(&[], None).is_err());
    let with_dwell = [capsule::sweep::evaluate(1, 12, 0.5, 0.2)];
    assert!(ripple_map_svg(&with_dwell, None).is_err());
}

#[test]
fn kinematics_svg_of_smooth_laws_draws_the_continuous_acceleration() {
    let law = oscar(
        0.01,
        &OscarParams {
            rise_law: camdesign::MotionLaw::Cycloidal,
            fall_law: camdesign::MotionLaw::ModifiedSine,
            ..OscarParams::paper(1, 0.0)
        },
    )
    .unwrap();
    let omega = TAU * 10.0 / 60.0;
    let svg = kinematics_svg(&law, omega).unwrap();
    assert_eq!(check(&svg, "Slider kinematics"), 4);
    assert!(svg.contains("continuous, peak"), "no peak note");
    assert!(!svg.contains("not drawn"));
    // the smooth pieces are sampled densely: every one has its interior samples
    let angles = law_angles(&law);
    for g in law.segments() {
        if !matches!(g, camdesign::Segment::Smooth(_)) {
            continue;
        }
        let (a, b) = (g.start() / 0.01, g.end() / 0.01);
        let inside = angles.iter().filter(|&&t| t > a && t < b).count();
        assert!(
            inside >= SMOOTH_SAMPLES - 1,
            "{inside} samples in [{a}, {b}]"
        );
    }
    // a harmonic piece meets the dwell with an acceleration step: the jerk's impulses noted
    let harmonic = oscar(
        0.01,
        &OscarParams {
            rise_law: camdesign::MotionLaw::Harmonic,
            fall_law: camdesign::MotionLaw::Harmonic,
            ..OscarParams::paper(1, 0.0)
        },
    )
    .unwrap();
    let svg = kinematics_svg(&harmonic, omega).unwrap();
    assert!(svg.contains("impulses where the acceleration jumps not drawn"));
    assert!(!svg.contains("continuous, peak"));
}
