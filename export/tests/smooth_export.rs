//! Laws with smooth motion-law pieces (cycloidal, modified sine) through the exports, each
//! file re-read and measured against the EXACT law by `common::distance_to_exact`, which
//! samples the pieces' closed forms and knows nothing of the arc-spline fitter: the DXF's
//! LINEs and ARCs (read back with the `dxf` crate) and the machining table's chords within
//! their tolerances of the exact curves, both ways; the STL's volume against an independent
//! quadrature of the exact surface; laws without smooth pieces untouched.

mod common;

use std::f64::consts::TAU;
use std::io::Cursor;

use ::dxf::Drawing;
use ::dxf::entities::EntityType;
use camdesign::smooth::{MotionLaw, fit_law};
use camdesign::{CamLaw, LiftCurve, OscarParams, Segment, oscar};
use common::{RP, distance_to_exact, dwell_rise_dwell_fall, exact_points, fall_across_the_seam};
use export::dxf::{self, ARC_FIT_TOLERANCE, DxfParams};
use export::smooth::DEFAULT_FIT_TOLERANCE;
use export::{CamBody, stl, toolpath};

const BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.003,
};

/// The fixtures: cycloidal and modified-sine pieces, one law with a piece across θ = 0.
fn laws() -> Vec<(&'static str, CamLaw)> {
    vec![
        (
            "cycloidal",
            dwell_rise_dwell_fall(MotionLaw::Cycloidal, MotionLaw::Cycloidal),
        ),
        (
            "modified sine",
            dwell_rise_dwell_fall(MotionLaw::ModifiedSine, MotionLaw::ModifiedSine),
        ),
        (
            "across the seam",
            fall_across_the_seam(MotionLaw::Cycloidal, MotionLaw::ModifiedSine),
        ),
    ]
}

/// Points along one DXF LINE or ARC of a layer (m), 24 per entity and its ends.
fn entity_points(e: &EntityType) -> Vec<(f64, f64)> {
    let n = 24;
    match e {
        EntityType::Line(l) => (0..=n)
            .map(|j| {
                let u = j as f64 / n as f64;
                (
                    (l.p1.x + u * (l.p2.x - l.p1.x)) * 1e-3,
                    (l.p1.y + u * (l.p2.y - l.p1.y)) * 1e-3,
                )
            })
            .collect(),
        EntityType::Arc(a) => {
            let (t0, mut t1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
            while t1 <= t0 {
                t1 += TAU;
            }
            (0..=n)
                .map(|j| {
                    let t = t0 + (t1 - t0) * j as f64 / n as f64;
                    (
                        (a.center.x + a.radius * t.cos()) * 1e-3,
                        (a.center.y + a.radius * t.sin()) * 1e-3,
                    )
                })
                .collect()
        }
        other => panic!("a developed layer holds LINEs and ARCs only: {other:?}"),
    }
}

/// Distance from a point (m) to the read entities (their own geometry, m).
fn distance_to_entities(ents: &[EntityType], x: f64, y: f64) -> f64 {
    ents.iter()
        .map(|e| match e {
            EntityType::Line(l) => {
                let (x0, y0, x1, y1) = (l.p1.x * 1e-3, l.p1.y * 1e-3, l.p2.x * 1e-3, l.p2.y * 1e-3);
                let (dx, dy) = (x1 - x0, y1 - y0);
                let t = (((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                (x - x0 - t * dx).hypot(y - y0 - t * dy)
            }
            EntityType::Arc(a) => {
                let (cx, cy, r) = (a.center.x * 1e-3, a.center.y * 1e-3, a.radius * 1e-3);
                let (t0, mut t1) = (a.start_angle.to_radians(), a.end_angle.to_radians());
                while t1 <= t0 {
                    t1 += TAU;
                }
                let mut t = (y - cy).atan2(x - cx);
                while t < t0 {
                    t += TAU;
                }
                if t <= t1 {
                    ((x - cx).hypot(y - cy) - r).abs()
                } else {
                    let end = |t: f64| (x - cx - r * t.cos()).hypot(y - cy - r * t.sin());
                    end(t0).min(end(t1))
                }
            }
            _ => f64::INFINITY,
        })
        .fold(f64::INFINITY, f64::min)
}

/// The largest distance from the read entities of `layer` to the exact law scaled by `k`, and
/// from the exact law to them (both sampled densely).
fn layer_deviation(d: &Drawing, layer: &str, exact: &CamLaw, k: f64) -> (f64, f64) {
    let ents: Vec<EntityType> = d
        .entities()
        .filter(|e| e.common.layer == layer)
        .map(|e| e.specific.clone())
        .collect();
    assert!(!ents.is_empty(), "{layer}");
    let mut out: f64 = 0.0;
    for e in &ents {
        for (x, y) in entity_points(e) {
            out = out.max(distance_to_exact(exact, k, x, y));
        }
    }
    let period = k * exact.period();
    let mut back: f64 = 0.0;
    for (x, y) in exact_points(exact, k) {
        // an entity across θ = 0 runs past x = 2π r: measure the copy too
        let d0 = distance_to_entities(&ents, x, y).min(distance_to_entities(&ents, x + period, y));
        back = back.max(d0);
    }
    (out, back)
}

#[test]
fn dxf_of_smooth_laws_is_within_the_fit_tolerance_of_the_exact_curves() {
    for (name, law) in laws() {
        for tip in [0.0, 0.0005] {
            let surface = law.surface(tip).unwrap();
            let mut p = DxfParams::new(0.009, 0.011, BODY, tip);
            p.fit_tolerance = DEFAULT_FIT_TOLERANCE;
            let bytes = dxf::dxf_bytes(&law, &surface, &p).unwrap();
            assert_eq!(bytes, dxf::dxf_bytes(&law, &surface, &p).unwrap(), "{name}");
            let (_, _, fit) = dxf::drawn_laws(&law, &surface, &p).unwrap();
            let fit = fit.unwrap();
            assert!(fit > 0.0 && fit <= DEFAULT_FIT_TOLERANCE, "{name}: {fit:e}");
            let d = Drawing::load(&mut Cursor::new(&bytes)).unwrap();
            // the file's 12 decimals of a mm round by 5e-16 m
            let slack = 1e-12;
            for (layer, exact, k, tol) in [
                (dxf::LAYER_PITCH, &law, 1.0, DEFAULT_FIT_TOLERANCE),
                (dxf::LAYER_SURFACE, &surface, 1.0, DEFAULT_FIT_TOLERANCE),
                (
                    dxf::LAYER_SURFACE_RIN,
                    &surface,
                    0.009 / RP,
                    DEFAULT_FIT_TOLERANCE + ARC_FIT_TOLERANCE,
                ),
                (
                    dxf::LAYER_SURFACE_ROUT,
                    &surface,
                    0.011 / RP,
                    DEFAULT_FIT_TOLERANCE + ARC_FIT_TOLERANCE,
                ),
            ] {
                let (out, back) = layer_deviation(&d, layer, exact, k);
                assert!(
                    out <= tol + slack && back <= tol + slack,
                    "{name}, tip {tip}, {layer}: {out:e} / {back:e} m against {tol:e}"
                );
                // not trivially: the fit does use its tolerance
                if k == 1.0 {
                    assert!(
                        out > 0.05 * DEFAULT_FIT_TOLERANCE,
                        "{name} {layer}: {out:e}"
                    );
                }
            }
            // the text states the fit
            let text: Vec<String> = d
                .entities()
                .filter_map(|e| match &e.specific {
                    EntityType::Text(t) => Some(t.value.clone()),
                    _ => None,
                })
                .collect();
            assert!(
                text.iter().any(|t| t.contains("arc splines within")),
                "{text:?}"
            );
        }
    }
}

#[test]
fn dxf_fit_tolerance_is_followed_and_checked() {
    let law = dwell_rise_dwell_fall(MotionLaw::Cycloidal, MotionLaw::ModifiedSine);
    let surface = law.surface(0.0005).unwrap();
    let mut p = DxfParams::new(0.009, 0.011, BODY, 0.0005);
    let mut counts = Vec::new();
    for tol in [2e-6, 2e-7] {
        p.fit_tolerance = tol;
        let d = dxf::drawing(&law, &surface, &p).unwrap();
        let (out, back) = layer_deviation(&d, dxf::LAYER_SURFACE, &surface, 1.0);
        assert!(
            out <= tol + 1e-12 && back <= tol + 1e-12,
            "{tol:e}: {out:e} {back:e}"
        );
        counts.push(
            d.entities()
                .filter(|e| e.common.layer == dxf::LAYER_SURFACE)
                .count(),
        );
    }
    // the arc count of a biarc fit grows like tol^(−1/3): 10× finer, about 2.15× as many
    assert!(
        counts[1] > 2 * counts[0] - 10 && counts[1] < 3 * counts[0],
        "{counts:?}"
    );
    for bad in [0.0, -1e-6, f64::NAN, 1e-12, 1.0] {
        p.fit_tolerance = bad;
        let e = dxf::dxf_bytes(&law, &surface, &p).unwrap_err();
        assert!(
            matches!(
                e,
                export::ExportError::InvalidInput {
                    name: "fit tolerance",
                    ..
                }
            ),
            "{e}"
        );
    }
}

#[test]
fn machining_table_of_smooth_laws_is_within_the_path_tolerance_of_the_exact_path() {
    let tool = 0.000145;
    for (name, law) in laws() {
        let surface = law.surface(0.0005).unwrap();
        // the exact tool path: camdesign's exact offset of the exact surface
        let exact_path = surface.offset_up(tool).unwrap();
        for (tol, fit) in [(1e-6, DEFAULT_FIT_TOLERANCE), (1e-5, 5e-6)] {
            let table =
                toolpath::machining_table_fitted(&surface, tool, tol, fit, 10f64.to_radians())
                    .unwrap();
            let dev = table.fit_deviation().unwrap();
            assert!(dev > 0.0 && dev <= fit, "{name}: {dev:e}");
            assert!(
                table.deviation() <= 0.75 * tol,
                "{name}: {:e}",
                table.deviation()
            );
            // re-read the CSV: θ (deg), axial (mm)
            let csv = table.to_csv();
            let rows: Vec<(f64, f64)> = csv
                .lines()
                .skip(1)
                .map(|l| {
                    let (a, z) = l.split_once(',').unwrap();
                    (
                        a.parse::<f64>().unwrap().to_radians() * RP,
                        z.parse::<f64>().unwrap() * 1e-3,
                    )
                })
                .collect();
            assert_eq!(rows[0].0, 0.0);
            assert!((rows.last().unwrap().0 - TAU * RP).abs() < 1e-12);
            let rounding = toolpath::rounding_error(RP, 6, 6);
            let mut worst: f64 = 0.0;
            for w in rows.windows(2) {
                let (p, q) = (w[0], w[1]);
                for j in 0..=16 {
                    let u = j as f64 / 16.0;
                    let (x, y) = (p.0 + u * (q.0 - p.0), p.1 + u * (q.1 - p.1));
                    worst = worst.max(distance_to_exact(&exact_path, 1.0, x, y));
                }
            }
            assert!(
                worst <= tol + rounding,
                "{name}, tol {tol:e}: chords {worst:e} m from the exact path"
            );
            // and the exact path within the tolerance of the chords
            let chords: Vec<camdesign::Segment> = rows
                .windows(2)
                .filter(|w| w[1].0 > w[0].0)
                .map(|w| Segment::Line(camdesign::Line::new(w[0].0, w[0].1, w[1].0, w[1].1)))
                .collect();
            let polyline = CamLaw::new(RP, chords).unwrap();
            let mut back: f64 = 0.0;
            for (x, y) in exact_points(&exact_path, 1.0).into_iter().step_by(7) {
                back = back.max(distance_to_exact(&polyline, 1.0, x, y));
            }
            assert!(
                back <= tol + rounding,
                "{name}: path {back:e} m from the chords"
            );
        }
    }
}

#[test]
fn machining_table_refuses_a_fit_tolerance_that_leaves_no_budget() {
    let law = dwell_rise_dwell_fall(MotionLaw::Cycloidal, MotionLaw::Cycloidal);
    let surface = law.surface(0.0005).unwrap();
    let e = toolpath::machining_table_fitted(&surface, 0.0001, 1e-6, 8e-7, 0.1).unwrap_err();
    assert!(
        e.to_string()
            .contains("three quarters of the path tolerance"),
        "{e}"
    );
    // a law of lines and arcs does not use it
    let plain = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
    let s = plain.surface(0.0001).unwrap();
    let t = toolpath::machining_table_fitted(&s, 0.0001, 1e-6, 8e-7, 0.1).unwrap();
    assert_eq!(t.fit_deviation(), None);
    assert_eq!(
        t,
        toolpath::machining_table(&s, 0.0001, 1e-6, 0.1).unwrap(),
        "the fit tolerance changes nothing without smooth pieces"
    );
}

/// `∫ S dθ` of the exact surface by composite Simpson over each segment's pitch parameter
/// (`x(σ)` and `Y(σ)` from the closed-form offset point), independent of the library's
/// quadrature.
fn mean_lift_by_simpson(surface: &CamLaw) -> f64 {
    let mut area = 0.0;
    for g in surface.segments() {
        match g {
            Segment::Smooth(p) => {
                let (lo, hi) = (p.sigma(p.s0), p.sigma(p.s1));
                let n = 20_000;
                let h = (hi - lo) / n as f64;
                // ∫ Y dx = ∫ Y(σ) x'(σ) dσ, x' = 1 + δκ(σ) (the parallel curve's stretch)
                let f = |s: f64| {
                    let stretch = 1.0 + p.offset * p.piece.curvature(s);
                    p.piece.offset_point(s, p.offset).1 * stretch
                };
                let mut sum = f(lo) + f(hi);
                for i in 1..n {
                    sum += f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
                }
                area += sum * h / 3.0;
            }
            g => area += g.area(),
        }
    }
    area / surface.period()
}

#[test]
fn stl_of_smooth_laws_keeps_the_exact_volume_and_the_chordal_tolerance() {
    for (name, law) in laws() {
        let surface = law.surface(0.0005).unwrap();
        let tol = 2e-6;
        let mesh = stl::tessellate(&surface, &BODY, tol).unwrap();
        mesh.validate().unwrap();
        let exact = BODY.exact_volume(&surface);
        let (ri, ro) = (BODY.inner_radius, BODY.outer_radius);
        let independent = std::f64::consts::PI
            * (ro * ro - ri * ri)
            * (BODY.base_height + mean_lift_by_simpson(&surface));
        assert!(
            (exact - independent).abs() <= 1e-9 * exact,
            "{name}: exact {exact:e} vs Simpson {independent:e}"
        );
        let allowed = stl::volume_tolerance(&surface, &BODY, tol);
        assert!(
            (mesh.volume() - exact).abs() <= allowed,
            "{name}: {:e} vs {exact:e} (allowed {allowed:e})",
            mesh.volume()
        );
        // the top edge at R_out: vertices on the exact surface, chords within the tolerance
        let mut edge: Vec<(f64, f64)> = mesh
            .vertices()
            .iter()
            .filter(|v| (v[0].hypot(v[1]) - ro).abs() < 1e-12 && v[2] > 0.0)
            .map(|v| (v[1].atan2(v[0]).rem_euclid(TAU), v[2]))
            .collect();
        edge.sort_by(|a, b| a.0.total_cmp(&b.0));
        edge.dedup_by(|b, a| (b.0 - a.0).abs() < 1e-15);
        // the highest vertex of each radial line is on the top edge
        let mut tops: Vec<(f64, f64)> = Vec::new();
        for &(t, z) in &edge {
            match tops.last_mut() {
                Some(last) if (last.0 - t).abs() < 1e-12 => last.1 = last.1.max(z),
                _ => tops.push((t, z)),
            }
        }
        tops.push((TAU, tops[0].1));
        let mut worst: f64 = 0.0;
        for w in tops.windows(2) {
            let ((a, za), (b, zb)) = (w[0], w[1]);
            let exact_z = |t: f64| BODY.base_height + surface.h(t);
            assert!(
                (za - exact_z(a)).abs() < 1e-12,
                "{name}: vertex off the surface"
            );
            for j in 1..8 {
                let u = j as f64 / 8.0;
                let t = a + u * (b - a);
                worst = worst.max((za + u * (zb - za) - exact_z(t)).abs());
            }
        }
        assert!(worst <= 0.5 * tol * (1.0 + 1e-9), "{name}: chord {worst:e}");
    }
}

#[test]
fn laws_without_smooth_pieces_are_exported_as_before() {
    let law = oscar(0.010, &OscarParams::paper(2, 0.0002)).unwrap();
    let surface = law.surface(0.0001).unwrap();
    let fit = fit_law(&surface, DEFAULT_FIT_TOLERANCE).unwrap();
    assert_eq!(fit.law, surface);
    assert_eq!(fit.deviation, None);
    let p = DxfParams::new(0.009, 0.011, BODY, 0.0001);
    let mut q = p.clone();
    q.fit_tolerance = 3e-6;
    // the fit tolerance is not even hashed into the GUIDs
    assert_eq!(
        dxf::dxf_bytes(&law, &surface, &p).unwrap(),
        dxf::dxf_bytes(&law, &surface, &q).unwrap()
    );
    assert_eq!(export::smooth::fit_deviation(&law, 1e-6).unwrap(), None);
}
