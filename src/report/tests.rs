//! Tests of the report: its sections, tables, verdicts and escaping.

use super::*;
use crate::json::analysis::{self as analyze, AnalysisReport, LawFamily};
use crate::json::optimize::BindingOut;
use crate::json::torque::{MotorReport, RockingReport, SeparationReport, TorqueSummary};

fn minimal() -> ReportData {
    let slope =
        |radius_mm: f64, max_rise_angle_deg: f64, max_fall_angle_deg: f64| analyze::SlopeAt {
            radius_mm,
            max_rise_angle_deg,
            max_fall_angle_deg,
        };
    ReportData {
        analysis: AnalysisReport {
            contact: None,
            contact_note: None,
            name: "OSCAR single-jump cam".into(),
            spec: "examples/oscar-k1.toml".into(),
            sliders: 12,
            law: analyze::LawReport {
                family: LawFamily::Oscar,
                jumps: Some(1),
                stroke_mm: 10.0,
                nominal_stroke_mm: Some(10.0),
                mean_lift_mm: 5.0,
                pitch_radius_mm: 10.0,
                segments: 3,
                sharp_corners: 3,
                sharp_crest_corners: 1,
            },
            wall: analyze::WallReport {
                friction_limit_n: 0.14,
                static_limit_n: 0.08,
                loss_n: 0.0,
            },
            duty: analyze::DutyReport {
                retract: 0.909286,
                advance: 0.085,
                dwell: 0.005714,
                asymmetry: 0.824286,
            },
            geometry: analyze::GeometryReport {
                max_rise_angle_deg: 11.07,
                max_fall_angle_deg: 64.3,
                min_concave_radius_mm: Some(0.0),
                min_convex_radius_mm: Some(0.0),
                slope_angles: [
                    slope(9.0, 11.07, 64.3),
                    slope(10.0, 9.98, 61.9),
                    slope(11.0, 9.08, 59.7),
                ],
            },
            surface: analyze::SurfaceReport {
                tip_radius_mm: 0.0,
                min_concave_radius_mm: Some(0.0),
                min_convex_radius_mm: Some(0.0),
            },
            ideal: analyze::IdealReport {
                mean_n: 1.3848,
                mean_normalized: Some(0.8243),
                std_n: 0.0518,
                ripple_cv: Some(0.0374),
                peak_to_peak_n: 0.28,
                min_n: 1.12,
                max_n: 1.4,
                peaks_per_rev: 12,
                retracting_min: 10,
                retracting_max: 11,
                advancing_min: 1,
                advancing_max: 2,
                smoothed: None,
            },
            kinematics: analyze::KinematicsReport::default(),
        },
        ..ReportData::default()
    }
}

fn filled() -> ReportData {
    let mut d = minimal();
    d.analysis.ideal.smoothed = Some(analyze::SmoothedReport {
        lambda: 0.2,
        mean_n: 1.3,
        std_n: 0.04,
        ripple_cv: Some(0.03),
        peak_to_peak_n: 0.2,
        samples: 36_000,
    });
    d.viscoelastic = vec![
        SimulateReport {
            model: capsule::stickslip::WallModel::KvCoulomb,
            rpm: 10.0,
            converged: true,
            status: capsule::stickslip::SteadyState::Converged,
            revolutions: 9,
            steps_per_rev: 3600,
            mean_thrust_n: Some(1.0819),
            mean_slider_force_n: Some(1.0819),
            mean_elastic_n: Some(1.0819),
            ripple_cv: Some(0.05),
            slip_fraction: Some(0.796),
            ..SimulateReport::default()
        },
        SimulateReport {
            model: capsule::stickslip::WallModel::Paper,
            rpm: 60.0,
            converged: false,
            status: capsule::stickslip::SteadyState::Runaway,
            revolutions: 4,
            steps_per_rev: 3600,
            mean_thrust_n: Some(987.654),
            ..SimulateReport::default()
        },
    ];
    d.torque = Some(TorqueReport {
        rpm: 10.0,
        samples: 3600,
        torque: TorqueSummary {
            mean_nm: 0.0061,
            min_nm: -0.529,
            min_at_deg: 330.0,
            max_nm: 0.489,
            max_at_deg: 320.0,
            rms_nm: 0.2,
            peak_without_assist_nm: 0.6,
            peak_without_assist_at_deg: 310.0,
            assist_energy_j: 3.2,
            work_per_rev_j: 0.038,
        },
        separation: SeparationReport {
            min_margin_n: 1.5,
            at_deg: 300.0,
            max_safe_rpm: Some(0.0),
            reason: "sharp crest corner at θ = 327.4°".into(),
        },
        motor: Some(MotorReport {
            operating_rpm: None,
            stalls: true,
            peak_demand_nm: 0.489,
            available_nm: 0.1,
            deficit_nm: 0.389,
            operating_rpm_mean: Some(50.0),
            stalls_mean: false,
            available_at_speed_nm: 0.1,
            gearhead_limit_nm: Some(0.1),
            brake_nm: 0.529,
        }),
        rocking: RockingReport {
            amplitude_nm: Some(0.001),
            at_deg: 12.5,
            gap_nm: 1e-13,
        },
        ..TorqueReport::default()
    });
    d.verification = Some(Verification {
        optimality: String::new(),
        source: "re-analysed from scratch after optimisation".into(),
        objective: "asymmetry".into(),
        binding: vec![
            BindingOut {
                limit: "max_fall_angle_deg".into(),
                gain_per_unit: Some(0.0021),
                source: "dual",
            },
            BindingOut {
                limit: "max_motor_torque_mnm".into(),
                gain_per_unit: None,
                source: "finite-difference",
            },
        ],
        checks: vec![
            Check {
                limit: "steepest fall angle at r_in".into(),
                value: 64.3,
                bound: 70.0,
                relation: Relation::AtMost,
                unit: "°".into(),
                ok: true,
            },
            Check {
                limit: "peak motor torque".into(),
                value: 489.0,
                bound: 100.0,
                relation: Relation::AtMost,
                unit: "mN·m".into(),
                ok: false,
            },
        ],
    });
    d.plots = PlotKind::ALL
        .iter()
        .map(|&kind| Plot {
            kind,
            path: kind.file_name().into(),
        })
        .collect();
    d.files = vec![
        FileLink {
            label: "DXF: developed surface and end view".into(),
            path: "cam.dxf".into(),
        },
        FileLink {
            label: "STL: the cam ring".into(),
            path: "cam.stl".into(),
        },
        FileLink {
            label: "machining table".into(),
            path: "machining table.csv".into(),
        },
    ];
    d.notes = vec!["The motor figures are assumed, not from a datasheet.".into()];
    d.frame = Some(export::frame::frame_text());
    d
}

fn clean(md: &str) {
    assert!(!md.contains("NaN") && !md.contains("inf"), "{md}");
    assert!(!md.contains("\n\n\n"), "triple newline");
    assert!(!md.ends_with("\n\n"), "trailing blank line");
}

#[test]
fn report_filled_has_every_section_and_link() {
    let d = filled();
    let md = render(&d);
    clean(&md);
    for h in [
        "# OSCAR single-jump cam — camforge design report",
        "## Design",
        "## Duty fractions (exact)",
        "## Geometry (exact)",
        "## Thrust",
        "### Ideal, friction-limited (exact)",
        "### Smoothed force reversal f(λ)",
        "### Viscoelastic wall (simulated)",
        "## Torque and motor",
        "### Follower separation (exact)",
        "### Motor",
        "## Design space",
        "## Verification",
        "## Files",
        "## Caveats",
    ] {
        assert!(md.contains(h), "missing {h:?}\n{md}");
    }
    for kind in PlotKind::ALL {
        let img = format!("![{}]({})", kind.alt(), kind.file_name());
        assert!(md.contains(&img), "missing {img}");
    }
    assert!(md.contains("[cam.dxf](cam.dxf)") && md.contains("[cam.stl](cam.stl)"));
    assert!(md.contains("[machining table.csv](<machining table.csv>)"));
    assert!(md.contains("Frame of the DXF, STL, STEP and G-code: frame: origin on the cam axis"));
    assert!(md.contains("in use the cam turns clockwise seen from +z"));
    // verification: one pass, one fail, the verdict names the failure
    assert!(md.contains("| ✓ |") && md.contains("| ✗ |"));
    assert!(md.contains("≤ 70.00 °"));
    // the verdict names the failed limit and every failure of the drive
    assert!(
        md.contains("**Verdict: ✗ 1 of 2 limits fail: peak motor torque; the follower leaves the cam above 0 rpm, below the 10.00 rpm it runs at; the motor cannot turn the cam at 10.00 rpm (peak demand 489.00 mN·m, 100.00 mN·m available); the motor cannot start the cam"),
        "{md}"
    );
    assert!(md.contains(
        "the springs drive the cam back through the gearhead with 529.00 mN·m, above its 100.00 mN·m.**"
    ));
    // the failed run is marked and shows no number
    assert!(md.contains("did not converge (runaway)"));
    assert!(md.contains("**The `paper` run did not converge**"));
    assert!(!md.contains("987"), "a non-converged figure leaked");
    assert!(md.contains("1.0819"));
    // every torque figure is exact now, the rocking moment too
    assert!(md.contains("exact (work per revolution / 2π)") && !md.contains("| sampled |"));
    assert!(
        md.contains("| rocking moment amplitude | 1.000 | mN·m | exact |"),
        "{md}"
    );
    assert!(md.contains("6.10") && md.contains("| -529.00 at θ = 330.00° |"));
    assert!(md.contains("| 489.00 at θ = 320.00° |"));
    assert!(md.contains("| 529.00 mN·m against the gearhead's 100.00 mN·m |"));
    // caveats
    assert!(md.contains("3 sharp corners (radius 0)"));
    assert!(md.contains("One is a crest"));
    assert!(md.contains("it stalls, short by 389.00 mN·m"));
    assert!(md.contains("Limit not met: peak motor torque is 489.0 mN·m"));
    assert!(md.contains("assumed, not from a datasheet"));
    // binding limits with their gains
    assert!(md.contains("| max_fall_angle_deg | 0.002100 per ° | dual |"));
    assert!(md.contains("| max_motor_torque_mnm | not measured | finite-difference |"));
    assert!(md.contains("the objective `asymmetry`"));
}

#[test]
fn check_relation_and_unit_from_the_limit_key() {
    let c = |k: &str| Check::from_limit_key(k, 1.0, 2.0, true);
    assert_eq!(c("max_fall_angle_deg").relation, Relation::AtMost);
    assert_eq!(c("max_fall_angle_deg").unit, "°");
    assert_eq!(c("min_blend_mm").relation, Relation::AtLeast);
    assert_eq!(c("min_blend_mm").unit, "mm");
    assert_eq!(c("preload_min_n").relation, Relation::AtLeast);
    assert_eq!(c("preload_max_n").relation, Relation::AtMost);
    assert_eq!(c("preload_max_n").unit, "N");
    assert_eq!(c("stroke_mm").relation, Relation::Equal);
    assert_eq!(c("max_motor_torque_mnm").unit, "mN·m");
    assert_eq!(c("max_ripple_cv").unit, "");
    assert_eq!(c("min_dwell_fraction").unit, "");
    let bad = Check::from_limit_key("law builds (fillet too large)", 0.0, 0.0, false);
    assert_eq!(bad.relation, Relation::Condition);
    let mut d = minimal();
    d.verification = Some(Verification {
        optimality: String::new(),
        checks: vec![bad],
        ..Verification::default()
    });
    let md = render(&d);
    assert!(
        md.contains("| law builds (fillet too large) | — | — | ✗ |"),
        "{md}"
    );
    assert!(md.contains("Limit not met: law builds (fillet too large)."));
}

#[test]
fn report_without_optional_parts_omits_them() {
    let mut d = minimal();
    d.analysis.law.sharp_corners = 0;
    d.analysis.law.sharp_crest_corners = 0;
    let md = render(&d);
    clean(&md);
    for h in [
        "## Design",
        "## Duty fractions (exact)",
        "## Geometry (exact)",
        "### Ideal, friction-limited (exact)",
    ] {
        assert!(md.contains(h), "missing {h:?}");
    }
    for absent in [
        "Smoothed",
        "Viscoelastic",
        "## Torque",
        "Separation",
        "### Motor",
        "## Design space",
        "## Verification",
        "## Files",
        "## Caveats",
        "![",
        "✓",
        "✗",
    ] {
        assert!(!md.contains(absent), "unexpected {absent:?}\n{md}");
    }
    assert!(md.contains("**Verification: not verified: no limits were checked"));
}

#[test]
fn report_verdicts_and_escaping() {
    let mut d = minimal();
    d.analysis.name = "cam | test".into();
    d.verification = Some(Verification::default());
    assert_eq!(d.verdict(), "no limits were set: nothing to verify");
    d.verification = Some(Verification {
        optimality: String::new(),
        checks: vec![Check {
            limit: "stroke".into(),
            value: 10.0,
            bound: 10.0,
            relation: Relation::Equal,
            unit: "mm".into(),
            ok: true,
        }],
        ..Verification::default()
    });
    assert_eq!(d.verdict(), "✓ the one limit holds");
    d.analysis.law.nominal_stroke_mm = Some(10.2);
    d.analysis.geometry.min_convex_radius_mm = None;
    let md = render(&d);
    clean(&md);
    assert!(md.starts_with("# cam | test — camforge design report\n"));
    assert!(md.contains("| stroke (exact) | 10.0000 (nominal 10.2000) | mm |"));
    assert!(md.contains("not the nominal 10.2000 mm"));
    assert!(md.contains("| crest (convex) | none | 0 (sharp corner) |"));
    assert!(md.contains("| stroke | 10.00 mm | = 10.00 mm | ✓ |"));
    // a table cell with a pipe is escaped
    d.files = vec![FileLink {
        label: "a | b".into(),
        path: "x.csv".into(),
    }];
    assert!(render(&d).contains("| a \\| b | [x.csv](x.csv) |"));
    // non-finite numbers render as a dash
    d.analysis.ideal.std_n = f64::NAN;
    d.analysis.ideal.mean_n = f64::INFINITY;
    clean(&render(&d));
}

#[test]
fn report_from_the_commands_reports() {
    let path = std::path::Path::new("examples/oscar-torque.toml");
    let spec = crate::Spec::load(path).unwrap();
    let design = &spec.design;
    let a = crate::pipeline::analyze::report(design, path);
    // the facts the report needs beyond the figures: the filleted law's nominal stroke
    // and its sharp crests (none: every corner is filleted)
    assert_eq!(a.sliders, 12);
    assert_eq!(a.law.nominal_stroke_mm, Some(10.0));
    assert!(a.law.stroke_mm < 10.0);
    assert_eq!(a.law.sharp_crest_corners, design.law.radii().sharp_convex);
    assert_eq!(a.law.sharp_crest_corners, 0);
    let mut d = ReportData {
        analysis: a,
        ..ReportData::default()
    };
    let md = render(&d);
    clean(&md);
    assert!(md.contains("| inner 9.000 mm | 11.006 | 64.328 |"), "{md}");
    assert!(md.contains("| outer 11.000 mm |"));
    assert!(md.contains("(nominal 10.0000)") && md.contains("not the nominal 10.0000 mm"));
    assert!(!md.contains("## Torque"));
    let (t, _) = crate::pipeline::torque::analyse(
        &spec,
        design,
        &crate::pipeline::TorqueOptions {
            rpm: None,
            samples: 720,
        },
        false,
    )
    .unwrap();
    d.torque = Some(t);
    let md = render(&d);
    clean(&md);
    assert!(md.contains("## Torque and motor") && md.contains("### Motor"));
    assert!(md.contains("### Follower separation (exact)"));
    assert!(md.contains("the plotted series has 720 samples per revolution."));
    assert!(md.contains("| rocking moment amplitude |"));
    // a sharp law: its crest corner is counted for the caveats
    let path = std::path::Path::new("examples/oscar-k1.toml");
    let spec = crate::Spec::load(path).unwrap();
    let design = &spec.design;
    let a = crate::pipeline::analyze::report(design, path);
    assert_eq!((a.law.sharp_corners, a.law.sharp_crest_corners), (3, 1));
    assert_eq!(a.law.nominal_stroke_mm, Some(a.law.stroke_mm));
}

#[test]
fn report_verification_from_the_optimiser() {
    let path = std::path::Path::new("examples/oscar-optimize.toml");
    let spec = crate::Spec::load(path).unwrap();
    let problem = crate::pipeline::optimize::problem(&spec).unwrap();
    let result = crate::pipeline::optimize::solve(&spec, &problem).unwrap();
    let r = crate::pipeline::optimize::report(&problem, &result);
    let v = Verification::from_optimize(&r);
    assert_eq!(v.checks.len(), r.checks.len());
    assert_eq!(v.passed(), r.verified);
    let mut d = minimal();
    d.verification = Some(v);
    let md = render(&d);
    clean(&md);
    assert!(
        md.contains("| max_fall_angle_deg | 80.00 ° | ≤ 80.00 ° | ✓ |"),
        "{md}"
    );
    assert!(md.contains("| stroke_mm | 10.00 mm | = 10.00 mm | ✓ |"));
    assert!(md.contains("binding limit"));
}

#[test]
fn report_verdict_is_true_of_the_drive() {
    // every limit holds, but the drive does not: ✗ naming it
    let mut d = filled();
    if let Some(v) = d.verification.as_mut() {
        v.checks.retain(|c| c.ok);
    }
    let failing = d.verdict();
    assert!(
        failing.starts_with("✗ the follower leaves the cam above 0 rpm"),
        "{failing}"
    );
    assert!(!failing.contains("limits fail"), "{failing}");
    // a drive that works: ✓ with its figures
    let t = d.torque.as_mut().unwrap();
    t.separation.max_safe_rpm = Some(120.0);
    t.torque.max_nm = 0.0998;
    t.torque.min_nm = -0.08;
    let m = t.motor.as_mut().unwrap();
    m.stalls = false;
    m.peak_demand_nm = 0.0999;
    m.brake_nm = 0.08;
    let ok = d.verdict();
    assert_eq!(
        ok,
        "✓ the one limit holds, and the drive works at 10.00 rpm (peak 99.80 of 100.00 mN·m \
         available, the springs' 80.00 of the gearhead's 100.00 mN·m, contact everywhere)"
    );
    // a brake above the gearhead's limit alone makes it ✗
    d.torque.as_mut().unwrap().motor.as_mut().unwrap().brake_nm = 0.2;
    assert_eq!(
        d.verdict(),
        "✗ the springs drive the cam back through the gearhead with 200.00 mN·m, above its 100.00 mN·m"
    );
    // no [motor]: contact is checked, the drive torque is said not to be
    d.torque.as_mut().unwrap().motor = None;
    assert!(
        d.verdict()
            .ends_with("(no [motor]: the drive torque is not checked against a motor)")
    );
}

#[test]
fn law_table_of_the_papers_cam() {
    // the paper's single-jump cam: rise, fall a = 0.085, dwell w = 0.005714, sharp
    let p = camdesign::OscarParams {
        jumps: 1,
        stroke: 0.010,
        advance_fraction: 0.085,
        dwell_fraction: 0.005714,
        blend: 0.0,
        rise_law: camdesign::MotionLaw::Line,
        fall_law: camdesign::MotionLaw::Line,
    };
    let law = camdesign::oscar(0.010, &p).unwrap();
    let tau = std::f64::consts::TAU;
    let rise = 1.0 - 0.085 - 0.005714;
    let corners = [(0.0, 0.0), (rise * tau, 0.010), ((rise + 0.085) * tau, 0.0)];
    let t = LawTable::new(&corners, &[0.0; 3], &[], &law, 0.009);
    assert_eq!(t.corners.len(), 3);
    assert_eq!(
        [
            t.corners[0].motion,
            t.corners[1].motion,
            t.corners[2].motion
        ],
        ["rise", "fall", "dwell"]
    );
    assert!(
        (t.fall_span_deg - 0.085 * 360.0).abs() < 1e-9,
        "{}",
        t.fall_span_deg
    );
    assert!((t.dwell_span_deg - 0.005714 * 360.0).abs() < 1e-9);
    assert!((t.rise_span_deg + t.fall_span_deg + t.dwell_span_deg - 360.0).abs() < 1e-9);
    // the fall line's slope at r_in is the law's steepest fall
    assert!((t.corners[1].steepest_deg - t.steepest_fall_deg).abs() < 1e-9);
    assert!(
        (t.steepest_fall_deg - 64.328).abs() < 1e-3,
        "{}",
        t.steepest_fall_deg
    );
    let mut d = minimal();
    d.law_table = Some(t);
    let md = render(&d);
    clean(&md);
    assert!(md.contains("## Law"), "{md}");
    assert!(
        md.contains("| 1 | 327.3430 | 10.0000 | 0 (sharp) | fall line | 30.600 | 64.328 |"),
        "{md}"
    );
    assert!(md.contains("| fall span per revolution (exact) | 30.600 | ° |"));
}
