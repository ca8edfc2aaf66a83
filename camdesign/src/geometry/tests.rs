use super::*;
use crate::{OscarParams, oscar, polyline};
use approx::assert_relative_eq;
use std::f64::consts::TAU;

const R: f64 = 0.01;

fn blended(blend: f64) -> CamLaw {
    oscar(
        R,
        &OscarParams {
            jumps: 1,
            stroke: 0.01,
            advance_fraction: 0.085,
            dwell_fraction: 0.03,
            blend,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        },
    )
    .unwrap()
}

#[test]
fn slope_angles_of_sharp_oscar_closed_form() {
    let law = blended(0.0);
    let rise = 0.01 / (TAU * (1.0 - 0.085 - 0.03));
    let fall = 0.01 / (TAU * 0.085);
    assert_relative_eq!(
        law.max_rise_angle(0.009),
        (rise / 0.009).atan(),
        epsilon = 1e-14
    );
    assert_relative_eq!(
        law.max_fall_angle(0.009),
        (fall / 0.009).atan(),
        epsilon = 1e-14
    );
    assert_relative_eq!(
        law.slope_angle(0.1, 0.011),
        (rise / 0.011).atan(),
        epsilon = 1e-14
    );
    assert!(law.max_fall_angle(0.009) > law.max_fall_angle(0.011));
    let r = law.radii();
    assert_eq!((r.min_convex, r.min_concave), (Some(0.0), Some(0.0)));
    assert_eq!(r.sharp_convex, 1);
    assert_eq!(r.sharp_concave, 2);
}

#[test]
fn radii_of_blended_law() {
    let law = blended(0.0004);
    let r = law.radii();
    assert_eq!(r.min_convex, Some(0.0004));
    assert_eq!(r.min_concave, Some(0.0004));
    assert_eq!(r.sharp_convex + r.sharp_concave, 0);
    // a crest arc reports its radius of curvature exactly
    let a = law
        .segments()
        .iter()
        .find_map(|g| {
            if let Segment::Arc(a) = g {
                Some(*a)
            } else {
                None
            }
        })
        .unwrap();
    let th = law.theta_of(0.5 * (a.s0 + a.s1));
    assert_relative_eq!(law.radius_of_curvature(th), 0.0004, epsilon = 1e-15);
    let lines = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.0, 0.0]).unwrap();
    assert!(lines.radius_of_curvature(1.0).is_infinite());
}

#[test]
fn surface_is_at_tip_distance_from_pitch_curve() {
    let law = blended(0.001);
    let rho = 0.0005;
    let surf = law.surface(rho).unwrap();
    // every sampled surface point is at distance ρ from the pitch curve (closest point)
    let pitch: Vec<(f64, f64)> = (0..40_000)
        .map(|i| i as f64 / 40_000.0 * law.period())
        .map(|s| (s, law.h(law.theta_of(s))))
        .collect();
    for k in 0..500 {
        let s = (k as f64 + 0.37) / 500.0 * surf.period();
        let h = surf.h(surf.theta_of(s));
        let d = pitch
            .iter()
            .map(|&(ps, ph)| {
                let ds = (ps - s).abs().min(law.period() - (ps - s).abs());
                ds.hypot(ph - h)
            })
            .fold(f64::INFINITY, f64::min);
        assert!((d - rho).abs() < 3e-6, "distance {d} at s = {s}");
        assert!(
            h <= law.h(surf.theta_of(s)) + 1e-12,
            "surface below the pitch curve"
        );
    }
    let r = surf.radii();
    assert_relative_eq!(r.min_convex.unwrap(), 0.0005, epsilon = 1e-15);
    assert_relative_eq!(r.min_concave.unwrap(), 0.0015, epsilon = 1e-15);
}

#[test]
fn surface_of_flat_dwell_is_shifted_down() {
    let law = blended(0.001);
    let surf = law.surface(0.0005).unwrap();
    // in the dwell just before θ = 2π the pitch is 0 and the surface is −ρ
    let th = TAU * (1.0 - 0.002);
    assert_relative_eq!(surf.h(th), -0.0005, epsilon = 1e-15);
    assert_eq!(law.surface(0.0).unwrap(), law);
}

#[test]
fn surface_undercut_detection() {
    assert!(matches!(
        blended(0.0).surface(0.0005),
        Err(LawError::Undercut { .. })
    ));
    let e = blended(0.0003).surface(0.0005).unwrap_err();
    assert!(e.to_string().contains("smaller than the tip radius"), "{e}");
    // crest radius equal to the tip: a sharp surface edge, still valid
    let s = blended(0.0005).surface(0.0005).unwrap();
    assert_eq!(s.radii().sharp_convex, 1);
    // sharp valleys with a tip are fine (offset lines are trimmed)
    let v = polyline(
        R,
        &[(0.0, 0.002), (1.0, 0.0), (3.0, 0.01)],
        &[0.0, 0.0, 0.003],
    )
    .unwrap();
    let sv = v.surface(0.0005).unwrap();
    assert_eq!(sv.corners().iter().filter(|c| !c.is_convex()).count(), 2);
}

/// Perpendicular distance from a point to the infinite line through a segment.
fn line_distance(l: &Line, p: (f64, f64)) -> f64 {
    let (ns, nh) = l.down_normal();
    ((p.0 - l.s0) * ns + (p.1 - l.h0) * nh).abs()
}

#[test]
fn surface_trims_nearly_collinear_valley_at_tip_distance() {
    // valleys down to a kink of 1e-7 rad (the law counts a corner above 1e-9): the trimmed
    // joint stays ρ from both flanks and on the bisector to 1e-15 m
    let rho = 0.0005;
    for kink in [1e-3, 1e-5, 1e-7] {
        let v = polyline(
            R,
            &[
                (0.0, 0.0),
                (2.0, 0.001),
                (4.0, 0.002 + kink * 0.02),
                (5.0, 0.0),
            ],
            &[0.0, 0.0, 0.002, 0.0],
        )
        .unwrap();
        let Segment::Line(a) = v.segments()[0] else {
            panic!("line expected")
        };
        let Segment::Line(b) = v.segments()[1] else {
            panic!("line expected")
        };
        let surf = v.surface(rho).unwrap();
        let j = surf
            .segments()
            .iter()
            .position(|g| (g.start() - a.s1).abs() < 1e-4)
            .expect("the trimmed joint near the valley");
        let p = (surf.segments()[j].start(), surf.segments()[j].h_start());
        for l in [&a, &b] {
            let e = line_distance(l, p) - rho;
            assert!(e.abs() < 1e-15, "kink {kink}: distance off by {e:e} m");
        }
        // and it lies on the bisector at ρ / cos(δ/2) from the corner, δ the kink: along
        // the flanks is where intersecting nearly parallel lines goes wrong
        let (na, nb) = (a.down_normal(), b.down_normal());
        let delta = (na.0 * nb.1 - na.1 * nb.0).atan2(na.0 * nb.0 + na.1 * nb.1);
        let e = (p.0 - a.s1).hypot(p.1 - a.h1) - rho / (0.5 * delta).cos();
        assert!(e.abs() < 1e-15, "kink {kink}: off the bisector by {e:e} m");
    }
}

#[test]
fn tool_check_flags_small_valleys() {
    let law = blended(0.0002);
    assert!(law.check_tool(0.0001).is_ok());
    assert!(law.check_tool(0.0003).is_err());
    assert!(blended(0.0).check_tool(0.0001).is_err());
}

/// Exact distance from `(s, h)` to the law's curve, over its periodic copies.
fn distance_to(law: &CamLaw, s: f64, h: f64) -> f64 {
    let mut best = f64::INFINITY;
    for wrap in [-law.period(), 0.0, law.period()] {
        for g in law.segments() {
            let d = match g.shifted(wrap) {
                Segment::Smooth(_) => panic!("the fixtures have lines and arcs only"),
                Segment::Line(l) => {
                    let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
                    let t =
                        (((s - l.s0) * ds + (h - l.h0) * dh) / (ds * ds + dh * dh)).clamp(0.0, 1.0);
                    (s - l.s0 - t * ds).hypot(h - l.h0 - t * dh)
                }
                Segment::Arc(a) => {
                    let ang = |s: f64, h: f64| (h - a.ch).atan2(s - a.cs);
                    let (p0, p1) = ((a.s0, a.h(a.s0)), (a.s1, a.h(a.s1)));
                    let (lo, hi) = match a.bend {
                        Bend::Convex => (ang(p1.0, p1.1), ang(p0.0, p0.1)),
                        Bend::Concave => (ang(p0.0, p0.1), ang(p1.0, p1.1)),
                    };
                    let psi = ang(s, h);
                    if psi >= lo && psi <= hi {
                        ((s - a.cs).hypot(h - a.ch) - a.radius).abs()
                    } else {
                        (s - p0.0).hypot(h - p0.1).min((s - p1.0).hypot(h - p1.1))
                    }
                }
            };
            best = best.min(d);
        }
    }
    best
}

/// Samples every segment of `path` and checks it is at distance `d` from `surf` and the
/// surface below each path point lies at least `d` lower.
fn assert_tool_path(surf: &CamLaw, path: &CamLaw, d: f64) {
    for g in path.segments() {
        for k in 0..=16 {
            let s = g.start() + g.length() * k as f64 / 16.0;
            let h = g.h(s);
            let dist = distance_to(surf, s, h);
            assert!(
                (dist - d).abs() < 1e-9,
                "distance {dist} ≠ {d} at s = {s}, h = {h}"
            );
            let below = surf.h(surf.theta_of(s));
            assert!(
                below <= h - d + 1e-12,
                "surface {below} not below {h} − {d}"
            );
        }
    }
}

#[test]
fn offset_up_of_sharp_triangle_rolls_crest_and_trims_valley() {
    let law = polyline(R, &[(0.0, 0.0), (4.0, 0.01)], &[0.0, 0.0]).unwrap();
    let d = 0.0003;
    let path = law.offset_up(d).unwrap();
    // rise line, roll arc of radius d at the crest, fall line (the valley at θ = 0 is trimmed)
    let arcs: Vec<_> = path
        .segments()
        .iter()
        .filter_map(|g| match g {
            Segment::Arc(a) => Some(*a),
            _ => None,
        })
        .collect();
    assert_eq!(arcs.len(), 1);
    let a = arcs[0];
    assert_eq!(a.bend, Bend::Convex);
    assert_eq!(a.radius, d);
    assert_relative_eq!(a.cs, 4.0 * R, epsilon = 1e-15);
    assert_relative_eq!(a.ch, 0.01, epsilon = 1e-15);
    // the trimmed valley sits where both offset lines meet, d from both flanks
    let v = path.corners();
    assert_eq!(v.len(), 1);
    assert!(!v[0].is_convex());
    let (vs, vh) = (v[0].s, path.segments()[v[0].joint].h_start());
    let rise = Line::new(0.0, 0.0, 4.0 * R, 0.01);
    let fall = Line::new(4.0 * R - law.period(), 0.01, 0.0, 0.0);
    let dist = |l: &Line| {
        let (ds, dh) = (l.s1 - l.s0, l.h1 - l.h0);
        ((vs - l.s0) * dh - (vh - l.h0) * ds).abs() / ds.hypot(dh)
    };
    assert_relative_eq!(dist(&rise), d, epsilon = 1e-15);
    assert_relative_eq!(dist(&fall), d, epsilon = 1e-15);
    assert_tool_path(&law, &path, d);
    // a dwell moves straight up by d
    let flat = blended(0.0).offset_up(d).unwrap();
    assert_relative_eq!(flat.h(TAU * (1.0 - 0.01)), d, epsilon = 1e-15);
    assert_eq!(law.offset_up(0.0).unwrap(), law);
}

#[test]
fn offset_up_of_blends_changes_radii_by_tool() {
    let law = blended(0.0005);
    let d = 0.0002;
    let path = law.offset_up(d).unwrap();
    let r = path.radii();
    assert_relative_eq!(r.min_convex.unwrap(), 0.0007, epsilon = 1e-15);
    assert_relative_eq!(r.min_concave.unwrap(), 0.0003, epsilon = 1e-15);
    assert_eq!(r.sharp_convex + r.sharp_concave, 0);
    assert_tool_path(&law, &path, d);
    // offsetting back down by the same radius returns the law
    let back = path.surface(d).unwrap();
    for k in 0..997 {
        let th = TAU * k as f64 / 997.0;
        assert!((back.h(th) - law.h(th)).abs() < 1e-12, "θ = {th}");
    }
}

#[test]
fn offset_up_valley_smaller_than_tool_is_an_error() {
    let e = blended(0.0002).offset_up(0.0003).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("the tool of radius 0.3 mm does not fit the valley of radius 0.2 mm"),
        "{msg}"
    );
    assert!(matches!(e, LawError::Undercut { theta_deg, .. } if theta_deg > 0.0));
    // a valley exactly the tool's radius gives a sharp valley of the path
    let path = blended(0.0003).offset_up(0.0003).unwrap();
    assert_eq!(path.radii().sharp_concave, 2);
    assert_tool_path(&blended(0.0003), &path, 0.0003);
    assert!(blended(0.0003).offset_up(f64::NAN).is_err());
    assert!(blended(0.0003).offset_up(-1e-3).is_err());
}

#[test]
fn offset_up_wraps_across_theta_zero() {
    // a crest at θ = 0 and the fillet of corner 0 split across the seam
    let crest = polyline(R, &[(0.0, 0.01), (3.0, 0.0)], &[0.0, 0.0]).unwrap();
    let path = crest.offset_up(0.0004).unwrap();
    assert_eq!(path.segments()[0].start(), 0.0);
    assert_eq!(path.segments().last().unwrap().end(), path.period());
    assert_relative_eq!(path.h(0.0), 0.0104, epsilon = 1e-15);
    assert_tool_path(&crest, &path, 0.0004);
    let split = polyline(R, &[(0.0, 0.0), (3.0, 0.01)], &[0.002, 0.001]).unwrap();
    let path = split.offset_up(0.0005).unwrap();
    assert_tool_path(&split, &path, 0.0005);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    #[test]
    fn offset_up_path_is_at_tool_distance_above_surface(
        jumps in 1u32..4,
        stroke in 0.002f64..0.012,
        adv in 0.05f64..0.6,
        dwell in 0.02f64..0.2,
        blend_choice in 0usize..3,
        blend_scale in 1.0f64..4.0,
        d in 0.00002f64..0.0003,
    ) {
        let per = 1.0 / jumps as f64;
        let (adv, dwell) = (adv * per, dwell * per);
        let blend = [0.0, d, d * blend_scale][blend_choice];
        let law = oscar(R, &OscarParams {
            jumps, stroke, advance_fraction: adv, dwell_fraction: dwell, blend,
            rise_law: crate::MotionLaw::Line,
            fall_law: crate::MotionLaw::Line,
        });
        proptest::prop_assume!(law.is_ok());
        let law = law.unwrap();
        let path = law.offset_up(d).unwrap();
        assert_tool_path(&law, &path, d);
    }
}
