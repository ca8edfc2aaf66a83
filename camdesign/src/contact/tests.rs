use std::f64::consts::TAU;

use approx::assert_relative_eq;
use proptest::prelude::*;

use super::*;
use crate::law::CamLaw;
use crate::{MotionLaw, OscarParams, SliderLoads, oscar};

fn law(blend: f64, fall: MotionLaw) -> CamLaw {
    oscar(
        0.010,
        &OscarParams {
            jumps: 1,
            stroke: 0.010,
            advance_fraction: 0.085,
            dwell_fraction: 0.02,
            blend,
            rise_law: MotionLaw::Line,
            fall_law: fall,
        },
    )
    .unwrap()
}

fn loads(preload: f64, rate: f64, mass: f64, mu: f64) -> SliderLoads {
    SliderLoads {
        mass,
        spring_rate: rate,
        preload,
        wall_friction: 0.14,
        guide_friction: 0.02,
        contact_friction: mu,
    }
}

fn materials() -> ContactMaterials {
    ContactMaterials {
        cam: Material::named("7075-T6").unwrap().material,
        tip: Material::named("steel").unwrap().material,
    }
}

fn cylinder(rho: f64) -> TipGeometry {
    TipGeometry {
        radius: rho,
        shape: TipShape::Cylinder { length: 0.002 },
    }
}

#[test]
fn contact_flank_equals_the_tip_alone() {
    let lw = law(0.0015, MotionLaw::Line);
    let drive = DriveModel::new(&lw, 12, loads(2.0, 5000.0, 0.0, 0.0), 0.0, 0.009).unwrap();
    let m = ContactModel::new(&drive, cylinder(0.001), materials()).unwrap();
    // the middle of the rise line: straight, R* = ρ, N = F_c / cos β
    let theta = 0.4 * TAU;
    let c = m.contact_at(theta, 1.0);
    assert_eq!(c.cam_radius, None);
    assert_relative_eq!(c.effective_radius, 0.001, max_relative = 1e-12);
    let beta = (lw.dh_dtheta(theta) / 0.010).atan();
    let fc = drive.slider_state(theta, 1.0).contact;
    assert_relative_eq!(c.normal_force, fc / beta.cos(), max_relative = 1e-12);
    let direct = hertz::line_contact(c.normal_force, 0.001, 0.002, m.contact_modulus(), 0.0);
    assert_relative_eq!(c.stress.pressure, direct.pressure, max_relative = 1e-12);
}

#[test]
fn contact_crest_fillet_narrows_the_effective_radius() {
    let lw = law(0.0015, MotionLaw::Line);
    let drive = DriveModel::new(&lw, 12, loads(2.0, 5000.0, 0.0, 0.0), 0.0, 0.009).unwrap();
    let m = ContactModel::new(&drive, cylinder(0.001), materials()).unwrap();
    // on the crest arc (radius 1.5 mm): the surface is 0.5 mm round, R* = 1·0.5/1.5 mm
    let crest = lw
        .segments()
        .iter()
        .find_map(|g| match g {
            crate::Segment::Arc(a) if a.bend == crate::Bend::Convex => Some(a.cs),
            _ => None,
        })
        .unwrap();
    let c = m.contact_at(crest / 0.010, 1.0);
    assert_relative_eq!(c.effective_radius, 0.001 / 3.0, max_relative = 1e-9);
    assert_relative_eq!(c.cam_radius.unwrap(), 0.0005, max_relative = 1e-9);
    // a valley fillet widens it: R* = ρ (1 + ρ/R)
    let valley = lw
        .segments()
        .iter()
        .find_map(|g| match g {
            crate::Segment::Arc(a) if a.bend == crate::Bend::Concave => Some(a.cs),
            _ => None,
        })
        .unwrap();
    let c = m.contact_at(valley / 0.010, 1.0);
    assert_relative_eq!(
        c.effective_radius,
        0.001 * (1.0 + 1.0 / 1.5),
        max_relative = 1e-9
    );
    assert_relative_eq!(c.cam_radius.unwrap(), -0.0025, max_relative = 1e-9);
}

#[test]
fn contact_refuses_knife_edge_sharp_crest_and_tight_fillet() {
    let lw = law(0.0015, MotionLaw::Line);
    let drive = DriveModel::new(&lw, 12, loads(2.0, 5000.0, 0.0, 0.0), 0.0, 0.009).unwrap();
    let e = ContactModel::new(&drive, cylinder(0.0), materials()).unwrap_err();
    assert!(e.to_string().contains("knife edge"), "{e}");
    let e = ContactModel::new(&drive, cylinder(0.0015), materials()).unwrap_err();
    assert!(e.to_string().contains("sharpest crest"), "{e}");
    let sharp = law(0.0, MotionLaw::Line);
    let d2 = DriveModel::new(&sharp, 12, loads(2.0, 5000.0, 0.0, 0.0), 0.0, 0.009).unwrap();
    let e = ContactModel::new(&d2, cylinder(0.001), materials()).unwrap_err();
    assert!(e.to_string().contains("sharp crest corner"), "{e}");
    let flat = TipGeometry {
        radius: 0.001,
        shape: TipShape::Cylinder { length: 0.0 },
    };
    assert!(ContactModel::new(&drive, flat, materials()).is_err());
}

#[test]
fn contact_normal_force_on_the_80_degree_flank() {
    // issue 20: at the top of a 10 mm stroke the spring pushes 2 + 5·10 = 52 N; on an 80°
    // flank N = 52 / cos 80° ≈ 299 N without friction, 52 / (cos 80° + 0.1 sin 80°) ≈ 191 N
    // on the fall with μ = 0.1
    let beta = 80f64.to_radians();
    let (rp, stroke) = (0.010, 0.010);
    let fall = stroke / beta.tan(); // length of the fall at r_p
    let pts = [
        (0.0, 0.0),
        (0.9 * TAU, stroke),
        (0.9 * TAU + fall / rp, 0.0),
    ];
    let lw = crate::polyline(rp, &pts, &[0.0, 0.0, 0.0]).unwrap();
    for (mu, expect) in [(0.0, 299.4), (0.1, 191.0)] {
        let l = SliderLoads {
            wall_friction: 0.0,
            guide_friction: 0.0,
            ..loads(2.0, 5000.0, 0.0, mu)
        };
        let drive = DriveModel::new(&lw, 12, l, 0.0, rp).unwrap();
        let m = ContactModel {
            drive: &drive,
            tip: cylinder(0.001),
            materials: materials(),
            e_star: hertz::contact_modulus(&materials().cam, &materials().tip),
        };
        let c = m.contact_at(0.9 * TAU + 1e-9, 1.0);
        assert_relative_eq!(c.normal_force, expect, max_relative = 0.005);
    }
}

/// A dense sampling of one slider's pressure with a golden-section polish at the best sample.
fn sampled_max(m: &ContactModel, omega: f64) -> (f64, f64) {
    let steps = 20_000;
    let p = |t: f64| m.contact_at(t, omega).stress.pressure;
    let mut best = (0.0, 0.0);
    for j in 0..steps {
        let t = TAU * (j as f64 + 0.5) / steps as f64;
        let v = p(t);
        if v > best.0 {
            best = (v, t);
        }
    }
    best
}

#[test]
fn contact_life_follows_the_s_n_line() {
    let lw = law(0.0015, MotionLaw::Line);
    let drive = DriveModel::new(&lw, 12, loads(2.0, 5000.0, 0.0, 0.0), 0.0, 0.009).unwrap();
    let m = ContactModel::new(&drive, cylinder(0.001), materials()).unwrap();
    let at_allow = m.life(306e6, TAU / 6.0, 1);
    assert_eq!(at_allow.part, "cam");
    assert_relative_eq!(at_allow.cycles, 5e7, max_relative = 1e-12);
    // 10 rpm, 12 passes per revolution
    assert_relative_eq!(
        at_allow.hours.unwrap(),
        5e7 / (12.0 * 600.0),
        max_relative = 1e-12
    );
    let double = m.life(612e6, TAU / 6.0, 1);
    assert_relative_eq!(double.cycles, 5e7 / 2f64.powf(13.22), max_relative = 1e-12);
    assert!(m.life(1e6, 1.0, 1).capped);
    // at the yield onset no fatigue line holds: it yields on the first pass
    assert_eq!(m.life(m.yield_onset(), 1.0, 1).cycles, 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn contact_exact_max_bounds_dense_samples(
        preload in 0.5f64..8.0,
        rate in 500.0f64..8000.0,
        mass in 0.0f64..0.004,
        mu in 0.0f64..0.15,
        blend in 0.0012f64..0.0022,
        smooth in any::<bool>(),
        point in any::<bool>(),
    ) {
        // a cycloidal fall over a quarter turn (its crests rounder than the tip), or lines
        let built = oscar(0.010, &OscarParams {
            jumps: 1,
            stroke: 0.010,
            advance_fraction: if smooth { 0.25 } else { 0.085 },
            dwell_fraction: 0.02,
            blend,
            rise_law: MotionLaw::Line,
            fall_law: if smooth { MotionLaw::Cycloidal } else { MotionLaw::Line },
        });
        let Ok(lw) = built else { return Ok(()) };
        let drive = DriveModel::new(&lw, 12, loads(preload, rate, mass, mu), 0.0, 0.009).unwrap();
        let shape = if point {
            TipShape::Point { transverse_radius: 0.002 }
        } else {
            TipShape::Cylinder { length: 0.002 }
        };
        let tip = TipGeometry { radius: 0.001, shape };
        let m = match ContactModel::new(&drive, tip, materials()) {
            Ok(m) => m,
            Err(_) => return Ok(()), // a smooth fall sharper than the tip
        };
        let omega = 3.0;
        let ex = m.max_pressure(omega);
        let (sampled, _) = sampled_max(&m, omega);
        prop_assert!(ex.pressure >= sampled * (1.0 - 1e-12), "{} < {sampled}", ex.pressure);
        prop_assert!(ex.gap <= 1e-8 * ex.pressure, "gap {}", ex.gap);
        // attained at its angle (one side of it)
        let at = |t: f64| m.contact_at(t, omega).stress.pressure;
        let near = at(ex.at_theta).max(at(ex.at_theta - 1e-12)).max(at(ex.at_theta + 1e-12));
        prop_assert!((near - ex.pressure).abs() <= 1e-6 * ex.pressure, "{near} vs {}", ex.pressure);
        // monotone in the preload and the spring rate
        for l in [loads(preload * 1.2, rate, mass, mu), loads(preload, rate * 1.2, mass, mu)] {
            let d2 = DriveModel::new(&lw, 12, l, 0.0, 0.009).unwrap();
            let m2 = ContactModel::new(&d2, tip, materials()).unwrap();
            prop_assert!(m2.max_pressure(omega).pressure >= ex.pressure);
        }
    }
}
