//! Exact torque figures against closed forms: the frictionless mean on a steep filleted law
//! (issue 9's failing example), the spring-energy balance and the friction work.

use std::f64::consts::TAU;

use camdesign::{CamLaw, DriveModel, OscarParams, SliderLoads, oscar};

/// The law of issue 9: 13 sliders, oscar k = 6 with falls of about 86° at the inner radius.
fn issue_law() -> CamLaw {
    oscar(
        6.913278e-3,
        &OscarParams {
            jumps: 6,
            stroke: 10.052689e-3,
            advance_fraction: 0.0110387,
            dwell_fraction: 0.00101339,
            blend: 0.0244053e-3,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap()
}

/// Frictionless tip, massless, no guide friction: only the wall traction does work.
fn wall_only(wall: f64) -> SliderLoads {
    SliderLoads {
        mass: 0.0,
        spring_rate: 5000.0,
        preload: 2.0,
        wall_friction: wall,
        guide_friction: 0.0,
        contact_friction: 0.0,
    }
}

/// Total variation of the lift over a revolution, from the segments' own ends and apexes
/// (each oscar jump rises and falls monotonically by the law's stroke).
fn total_variation(law: &CamLaw, jumps: u32) -> f64 {
    2.0 * jumps as f64 * law.stroke()
}

#[test]
fn issue_9_mean_is_the_wall_work_exactly() {
    let law = issue_law();
    let model = DriveModel::new(&law, 13, wall_only(0.14), 0.0, 4.542816e-3).unwrap();
    let t = model.torque_report(1.0, 3600);
    // mean = n μk N · TV(h) / 2π exactly: the spring returns what it takes
    let exact = 13.0 * 0.14 * total_variation(&law, 6) / TAU;
    let rel = (t.series.mean - exact).abs() / exact;
    assert!(rel < 1e-12, "mean {} vs {exact} ({rel:e})", t.series.mean);
    // the figure of the issue (the old 24-point quadrature gave 34.8037 mN·m)
    assert!(
        (t.series.mean * 1e3 - 34.7662).abs() < 5e-5,
        "{} mN·m",
        t.series.mean * 1e3
    );
    assert!((t.series.work_per_rev - exact * TAU).abs() < 1e-12 * exact * TAU);
    // the falls return the spring energy stored on the rises, less the wall traction there
    let assist = t.series.assist_energy;
    assert!(assist > 0.0);
}

#[test]
fn frictionless_assist_is_the_stored_spring_energy() {
    // no friction at all: each fall returns exactly ½k((x0 + H)² − x0²) per slider and jump
    let law = issue_law();
    let model = DriveModel::new(&law, 13, wall_only(0.0), 0.0, 4.542816e-3).unwrap();
    let t = model.torque_report(1.0, 360);
    let x0 = 2.0 / 5000.0;
    let h = law.stroke();
    let stored = 13.0 * 6.0 * 0.5 * 5000.0 * ((x0 + h).powi(2) - x0 * x0);
    let rel = (t.series.assist_energy - stored).abs() / stored;
    assert!(
        rel < 1e-12,
        "{} vs {stored} ({rel:e})",
        t.series.assist_energy
    );
    assert!(t.series.mean.abs() < 1e-12 * stored, "{}", t.series.mean);
}

#[test]
fn mean_with_mass_and_contact_is_the_friction_work() {
    // with mass the inertia term integrates to c Δ(h'²)/2 per piece, zero over a revolution of
    // a filleted law (h' continuous); contact holds everywhere at this speed
    let law = oscar(0.010, &OscarParams::paper(2, 0.0003)).unwrap();
    let loads = SliderLoads {
        mass: 0.0015,
        guide_friction: 0.02,
        ..wall_only(0.14)
    };
    let model = DriveModel::new(&law, 12, loads, 0.002, 0.009).unwrap();
    let omega = 1.5;
    assert!(model.separation(omega).min_margin > 0.0);
    let t = model.torque_report(omega, 360);
    let exact = 12.0 * 0.16 * total_variation(&law, 2) / TAU + 0.002;
    assert!(
        (t.series.mean - exact).abs() < 1e-12 * exact,
        "{}",
        t.series.mean
    );
}
