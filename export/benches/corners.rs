//! The whole export of a flat polyline law of 1000, 4000 and 10 000 corners (the spec's
//! maximum), r_p 10 mm, a 0.12 mm tool, ring 6–12 mm, base 3 mm: machining table, the
//! deviation at the contact radii 9 and 11 mm, the G-code, the DXF, the STL at 5 µm, the STEP.
//!
//! Speed goal (issue 10 item 3): 10 000 corners under 2 s in release.

use std::f64::consts::TAU;
use std::hint::black_box;

use camdesign::{CamLaw, polyline};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use export::{CamBody, dxf, gcode, step, stl, toolpath};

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

fn export_all(law: &CamLaw) -> usize {
    let tool = 0.00012;
    let table = toolpath::machining_table(law, tool, 1e-6, 10f64.to_radians()).unwrap();
    let dev = toolpath::contact_deviation(law, tool, 0.009, 0.011).unwrap();
    let params = dxf::DxfParams::new(0.009, 0.011, BODY, 0.0);
    let bytes = dxf::dxf_bytes(law, law, &params).unwrap();
    let mesh = stl::tessellate(law, &BODY, 5e-6).unwrap();
    let nc = gcode::program(&table, &gcode::GcodeParams::new("flat", 0.003, tool, 0.0)).unwrap();
    let solid = step::step_string(law, &BODY, "flat").unwrap();
    table.rows().len()
        + bytes.len()
        + mesh.triangles().len()
        + nc.len()
        + solid.len()
        + (dev[0].gouge > 1.0) as usize
}

fn bench_corners(c: &mut Criterion) {
    let mut g = c.benchmark_group("export_flat_polyline");
    g.sample_size(10);
    for n in [1000, 4000, 10_000] {
        let law = flat(n);
        g.bench_with_input(BenchmarkId::from_parameter(n), &law, |b, law| {
            b.iter(|| export_all(black_box(law)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_corners);
criterion_main!(benches);
