//! Issue 10 item 3: corners between lines of one slope are no corners; a polyline of 10 000 of
//! them (the spec's maximum) tessellates like the one line it is, in linear time.

use std::f64::consts::TAU;

use camdesign::{CamLaw, polyline};
use export::{CamBody, stl};

const BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.003,
};

/// `n` corners evenly spread at lift 0, sharp.
fn flat(n: usize) -> CamLaw {
    let corners: Vec<(f64, f64)> = (0..n).map(|i| (TAU * i as f64 / n as f64, 0.0)).collect();
    polyline(0.010, &corners, &vec![0.0; n]).unwrap()
}

#[test]
fn collinear_corners_cost_no_vertex_lines() {
    let few = stl::tessellate(&flat(3), &BODY, 5e-6).unwrap();
    let many = stl::tessellate(&flat(10_000), &BODY, 5e-6).unwrap();
    assert!(
        many.triangles().len() <= 2 * few.triangles().len(),
        "{} triangles for 10 000 collinear corners, {} for 3",
        many.triangles().len(),
        few.triangles().len()
    );
    // the same closed solid of the same volume
    let v = |m: &stl::Mesh| m.volume();
    assert!(
        (v(&many) - v(&few)).abs() <= 1e-9 * v(&few),
        "{} vs {}",
        v(&many),
        v(&few)
    );
}
