//! Benchmarks of the exact ideal thrust and of the design-space sweeps.

use std::hint::black_box;

use camdesign::{OscarParams, oscar};
use capsule::IdealThrust;
use capsule::sweep::{duty_map, ripple_map};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_ideal(c: &mut Criterion) {
    let law = oscar(0.010, &OscarParams::paper(3, 0.0)).unwrap();
    c.bench_function("ideal_thrust_exact_n12_k3", |b| {
        b.iter(|| IdealThrust::new(black_box(&law), 12, 0.14, 0.0).std)
    });
}

fn bench_sweeps(c: &mut Criterion) {
    let sliders: Vec<usize> = (3..=24).collect();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.bench_function("ripple_full_grid_201x201_k1-3_n3-24", |b| {
        b.iter(|| duty_map(201, &[1, 2, 3], &sliders, &|_| {}).len())
    });
    g.bench_function("ripple_map_201_k1-3_n3-24", |b| {
        b.iter(|| ripple_map(201, &[1, 2, 3], &sliders, &|_| {}).len())
    });
    g.finish();
}

criterion_group!(benches, bench_ideal, bench_sweeps);
criterion_main!(benches);
