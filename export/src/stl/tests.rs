//! Tests of the tessellation.

use super::*;
use camdesign::{Line, OscarParams, oscar};
use std::io::Cursor;

const BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.004,
};

fn paper(blend: f64, jumps: u32) -> CamLaw {
    oscar(0.010, &OscarParams::paper(jumps, blend)).unwrap()
}

/// Largest gap between the mesh and the exact solid, sampled inside every face: axial on
/// the top face, radial on the walls (the bottom is exact).
fn max_deviation(mesh: &Mesh, surface: &CamLaw, body: &CamBody) -> f64 {
    let mut worst: f64 = 0.0;
    let on = |p: [f64; 3], r: f64| (p[0].hypot(p[1]) - r).abs() < 1e-12;
    for t in mesh.triangles() {
        let c = mesh.corners(t);
        if c.iter().all(|p| p[2] == 0.0) {
            continue;
        }
        let wall = [body.inner_radius, body.outer_radius]
            .into_iter()
            .find(|&r| c.iter().all(|&p| on(p, r)));
        const N: usize = 6;
        for i in 0..=N {
            for j in 0..=N - i {
                let (u, v) = (i as f64 / N as f64, j as f64 / N as f64);
                let w = 1.0 - u - v;
                let p: [f64; 3] = std::array::from_fn(|k| w * c[0][k] + u * c[1][k] + v * c[2][k]);
                let gap = match wall {
                    Some(r) => (p[0].hypot(p[1]) - r).abs(),
                    None => {
                        let th = p[1].atan2(p[0]);
                        (p[2] - body.base_height - surface.h(th)).abs()
                    }
                };
                worst = worst.max(gap);
            }
        }
    }
    worst
}

fn read_back(mesh: &Mesh) -> stl_io::IndexedMesh {
    let bytes = mesh.to_binary();
    assert_eq!(bytes.len(), 84 + 50 * mesh.triangles().len());
    stl_io::read_stl(&mut Cursor::new(bytes)).unwrap()
}

#[test]
fn tessellate_flat_ring_is_an_inscribed_prism() {
    let flat = CamLaw::new(
        0.01,
        vec![Segment::Line(Line::new(0.0, 0.001, TAU * 0.01, 0.001))],
    )
    .unwrap();
    let tol = 5e-6;
    let mesh = tessellate(&flat, &BODY, tol).unwrap();
    mesh.validate().unwrap();
    // the solid is the prism over the annulus between two inscribed polygons
    let mut angles: Vec<f64> = mesh
        .vertices()
        .iter()
        .filter(|p| p[2] == 0.0 && (p[0].hypot(p[1]) - 0.012).abs() < 1e-12)
        .map(|p| p[1].atan2(p[0]).rem_euclid(TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    angles.push(angles[0] + TAU);
    let ring = 0.012f64.powi(2) - 0.006f64.powi(2);
    let prism: f64 = angles
        .windows(2)
        .map(|w| 0.5 * ring * (w[1] - w[0]).sin() * 0.005)
        .sum();
    assert!(
        (mesh.volume() - prism).abs() < 1e-12 * prism,
        "{} vs {prism}",
        mesh.volume()
    );
    // the polygon's sagitta is within the tolerance, so is the volume
    let step = angles.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    assert!(0.012 * (1.0 - (0.5 * step).cos()) <= tol * (1.0 + 1e-9));
    let exact = BODY.exact_volume(&flat);
    assert!((exact - PI * ring * 0.005).abs() < 1e-18);
    assert!((mesh.volume() - exact).abs() <= volume_tolerance(&flat, &BODY, tol));
    assert!(max_deviation(&mesh, &flat, &BODY) <= tol);
    assert!(
        mesh.min_angle() > 20f64.to_radians(),
        "{}",
        mesh.min_angle().to_degrees()
    );
}

#[test]
fn tessellate_paper_cam_closed_outward_and_within_tolerance() {
    let surface = paper(0.00015, 1).surface(0.0001).unwrap();
    let tol = 10e-6;
    let mesh = tessellate(&surface, &BODY, tol).unwrap();
    mesh.validate().unwrap();
    let dev = max_deviation(&mesh, &surface, &BODY);
    assert!(dev <= tol, "deviation {dev}");
    let exact = BODY.exact_volume(&surface);
    let err = (mesh.volume() - exact).abs();
    assert!(
        err <= volume_tolerance(&surface, &BODY, tol),
        "volume error {err}"
    );
    let min = mesh.min_angle().to_degrees();
    assert!(min > 8.0, "smallest angle {min}°");
    // the f32 file welds back to exactly our vertices and passes stl_io's own check
    let back = read_back(&mesh);
    assert_eq!(back.vertices.len(), mesh.vertices().len());
    assert_eq!(back.faces.len(), mesh.triangles().len());
    back.validate().unwrap();
    // stl_io numbers vertices by first appearance: compare positions
    let mm = |p: [f64; 3]| p.map(|c| (c * 1e3) as f32);
    for (f, t) in back.faces.iter().zip(mesh.triangles()) {
        for (&i, &j) in f.vertices.iter().zip(t) {
            assert_eq!(back.vertices[i].0, mm(mesh.vertices()[j as usize]));
        }
    }
}

#[test]
fn tessellate_sharp_law_keeps_corners_exact() {
    // the ideal cam: sharp corners, no tip; every corner is a line of vertices
    let law = paper(0.0, 2);
    let mesh = tessellate(&law, &BODY, 20e-6).unwrap();
    mesh.validate().unwrap();
    for c in law.corners() {
        let th = law.theta_of(c.s);
        let (x, y) = (0.009 * th.cos(), 0.009 * th.sin());
        let z = BODY.base_height + law.h(th);
        let hit = mesh.triangles().iter().any(|t| {
            let [a, b, _] = mesh.corners(t);
            a[2] == z && b[2] == z && {
                let dir = |p: [f64; 3]| p[1].atan2(p[0]);
                (dir(a) - y.atan2(x)).abs() < 1e-12
            }
        });
        assert!(hit, "no mesh line at the corner θ = {th}");
    }
    assert!(max_deviation(&mesh, &law, &BODY) <= 20e-6);
}

#[test]
fn tessellate_rejects_bad_input() {
    let surface = paper(0.00015, 1).surface(0.0001).unwrap();
    let low = CamBody {
        base_height: 0.00005,
        ..BODY
    };
    assert!(matches!(
        tessellate(&surface, &low, 1e-5),
        Err(ExportError::BaseTooLow { .. })
    ));
    let e = tessellate(&surface, &BODY, 1e-9).unwrap_err();
    assert_eq!(
        e.to_string(),
        "tessellation tolerance = 0.000001 mm: must be a finite length of at least 0.0001 mm (STL stores f32 millimetres)"
    );
    assert!(tessellate(&surface, &BODY, f64::NAN).is_err());
    let thin = CamBody {
        inner_radius: 0.012,
        ..BODY
    };
    assert!(matches!(
        tessellate(&surface, &thin, 1e-5),
        Err(ExportError::InvalidInput { .. })
    ));
    // a near-vertical fall at a tenth of a micrometre needs too many triangles
    let steep = oscar(
        0.010,
        &OscarParams {
            jumps: 3,
            stroke: 0.010,
            advance_fraction: 0.001,
            dwell_fraction: 0.0,
            blend: 0.0,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap();
    assert!(matches!(
        tessellate(&steep, &BODY, MIN_TOLERANCE),
        Err(ExportError::MeshTooLarge { .. })
    ));
}

#[test]
fn mesh_validate_catches_open_and_flipped_meshes() {
    let surface = paper(0.00015, 1);
    let mesh = tessellate(&surface, &BODY, 50e-6).unwrap();
    let mut open = mesh.clone();
    open.triangles.pop();
    assert!(matches!(open.validate(), Err(ExportError::BadMesh { .. })));
    let mut flipped = mesh.clone();
    flipped.triangles[7].swap(0, 1);
    let e = flipped.validate().unwrap_err().to_string();
    assert!(e.contains("same direction"), "{e}");
    let mut inward = mesh;
    for t in &mut inward.triangles {
        t.swap(0, 1);
    }
    let e = inward.validate().unwrap_err().to_string();
    assert!(e.contains("inward"), "{e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    #[test]
    fn tessellate_random_oscar_is_watertight_with_volume_in_tolerance(
        jumps in 1u32..4,
        stroke in 0.002f64..0.012,
        adv in 0.05f64..0.6,
        dwell in 0.0f64..0.3,
        blend in 0.0f64..0.001,
        tip in 0.0f64..1.0,
        inner in 0.002f64..0.009,
        width in 0.001f64..0.008,
        base in 0.001f64..0.006,
        tol in 5e-6f64..5e-5,
    ) {
        let per = 1.0 / jumps as f64;
        let law = oscar(0.010, &OscarParams {
            jumps, stroke, advance_fraction: adv * per, dwell_fraction: dwell * per, blend,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        });
        proptest::prop_assume!(law.is_ok());
        // a blend below MIN_FILLET_RADIUS is a sharp corner, which no tip can follow
        let tip = if blend < camdesign::MIN_FILLET_RADIUS { 0.0 } else { tip * blend };
        let surface = law.unwrap().surface(tip).unwrap();
        let body = CamBody { inner_radius: inner, outer_radius: inner + width, base_height: base };
        let mesh = tessellate(&surface, &body, tol).unwrap();
        mesh.validate().unwrap();
        let err = (mesh.volume() - body.exact_volume(&surface)).abs();
        proptest::prop_assert!(err <= volume_tolerance(&surface, &body, tol));
        proptest::prop_assert!(max_deviation(&mesh, &surface, &body) <= tol);
        // a triangle that touches the top edge of the bore under a fall as steep as β
        // cannot have all its angles much above 90° − β (vertices lie on radial lines)
        let beta = surface.max_fall_angle(inner).max(surface.max_rise_angle(inner));
        let floor = (0.25 * (0.5 * PI - beta)).min(5f64.to_radians());
        proptest::prop_assert!(
            mesh.min_angle() > floor,
            "smallest angle {}° (β = {}°)",
            mesh.min_angle().to_degrees(),
            beta.to_degrees()
        );
        read_back(&mesh).validate().unwrap();
    }
}
