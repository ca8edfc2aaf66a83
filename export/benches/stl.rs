//! Benchmarks of the exports on the paper's single-jump cam (r_p 10 mm, stroke 10 mm,
//! 0.15 mm blends, ring 6–12 mm, base 4 mm): STL tessellation by tolerance and follower tip,
//! the DXF drawing, and the machining table.
//!
//! Speed goal: tessellation at 2 µm well under 100 ms (release).

use std::hint::black_box;

use camdesign::{CamLaw, OscarParams, oscar};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use export::{CamBody, dxf, stl, toolpath};

const BODY: CamBody = CamBody {
    inner_radius: 0.006,
    outer_radius: 0.012,
    base_height: 0.004,
};

fn paper() -> CamLaw {
    oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap()
}

fn bench_tessellate(c: &mut Criterion) {
    let law = paper();
    let mut g = c.benchmark_group("tessellate_paper_cam");
    for tip in [0.0, 0.0001] {
        let surface = law.surface(tip).unwrap();
        for tol_um in [20.0, 5.0, 2.0] {
            let tol = tol_um * 1e-6;
            let n = stl::tessellate(&surface, &BODY, tol)
                .unwrap()
                .triangles()
                .len();
            let id = format!("tip_{}mm_tol_{tol_um}um_{n}_triangles", tip * 1e3);
            g.bench_with_input(BenchmarkId::from_parameter(id), &tol, |b, &tol| {
                b.iter(|| stl::tessellate(black_box(&surface), &BODY, tol).unwrap())
            });
        }
    }
    g.finish();
}

fn bench_files(c: &mut Criterion) {
    let law = paper();
    let surface = law.surface(0.0001).unwrap();
    let mesh = stl::tessellate(&surface, &BODY, 2e-6).unwrap();
    c.bench_function("stl_write_binary_2um", |b| {
        b.iter(|| black_box(&mesh).to_binary())
    });
    let params = dxf::DxfParams::new(0.009, 0.011, BODY, 0.0001);
    c.bench_function("dxf_bytes", |b| {
        b.iter(|| dxf::dxf_bytes(black_box(&law), &surface, &params).unwrap())
    });
    c.bench_function("machining_table_1um", |b| {
        b.iter(|| {
            toolpath::machining_table(black_box(&surface), 0.00012, 1e-6, 10f64.to_radians())
                .unwrap()
        })
    });
}

criterion_group!(benches, bench_tessellate, bench_files);
criterion_main!(benches);
