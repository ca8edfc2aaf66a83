//! Issue 10 item 1: a tool exactly as large as the follower tip cuts the pitch curve itself.

use camdesign::{CamLaw, OscarParams, oscar, polyline};
use export::{CamBody, dxf, toolpath};

/// `tests/specs/filleted-polyline.toml`: a rise, a two-line fall, a dwell, tip 0.3 mm.
fn filleted_polyline() -> CamLaw {
    let pts = [(0.0, 0.0), (290.0, 8.0), (315.0, 4.0), (330.0, 0.0)];
    let corners: Vec<(f64, f64)> = pts
        .iter()
        .map(|&(t, h)| (f64::to_radians(t), h * 1e-3))
        .collect();
    polyline(0.010, &corners, &[0.002, 0.0008, 0.0015, 0.0010]).unwrap()
}

/// The path of a tool as large as the tip is the pitch curve: same lift everywhere.
fn assert_path_is_pitch(law: &CamLaw, tip: f64) {
    let surface = law.surface(tip).unwrap();
    let table = toolpath::machining_table(&surface, tip, 1e-6, 10f64.to_radians())
        .unwrap_or_else(|e| panic!("tool = tip = {tip}: {e}"));
    for k in 0..=7200 {
        let th = std::f64::consts::TAU * k as f64 / 7200.0;
        let th = th.min(std::f64::consts::TAU - 1e-15);
        let (got, want) = (table.path().h(th), law.h(th));
        assert!((got - want).abs() < 1e-9, "θ = {th}: {got} vs {want}");
    }
    for r in table.rows() {
        assert!((r.axial - law.h(r.theta.min(std::f64::consts::TAU - 1e-15))).abs() < 1e-9);
    }
    toolpath::contact_deviation(&surface, tip, 0.009, 0.011).unwrap();
    let body = CamBody {
        inner_radius: 0.006,
        outer_radius: 0.012,
        base_height: 0.004,
    };
    let params = dxf::DxfParams::new(0.009, 0.011, body, tip);
    dxf::dxf_bytes(law, &surface, &params).unwrap();
}

#[test]
fn filleted_polyline_with_a_tool_as_large_as_the_tip() {
    let law = filleted_polyline();
    // 0.28 mm wire + 0.02 mm spark gap = the 0.3 mm tip
    assert_path_is_pitch(&law, 0.00028 + 0.00002);
    assert_path_is_pitch(&law, 0.0003);
}

#[test]
fn oscar_k1_with_a_tool_as_large_as_the_tip() {
    let law = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
    assert_path_is_pitch(&law, 0.00015);
}
