//! Benchmarks of the ideal-model sweep at its caps (issue 10.10): cells of
//! `sweep ripple --jumps 1..360 --sliders 1..13`, and single designs of many jumps or sliders.

use std::hint::black_box;

use camdesign::{DriveModel, OscarParams, SliderLoads, oscar};
use capsule::IdealThrust;
use capsule::sweep::{CHUNK, Lattice, cells, evaluate, for_each_chunk};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// The cap sweep's `(k, n)` pairs on a coarser lattice: 360 × 13 × 21 = 98 280 cells (the
/// CLI's `--grid 2001` has 9 367 560, 95.3 × as many, each as costly on average).
fn bench_cap_sweep(c: &mut Criterion) {
    let jumps: Vec<u32> = (1..=360).collect();
    let sliders: Vec<usize> = (1..=13).collect();
    let grid = 21;
    let n = cells(Lattice::DwellFree, grid, &jumps, &sliders).count();
    let mut g = c.benchmark_group("sweep_cap");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("ripple_grid21_k1-360_n1-13", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for_each_chunk(
                cells(Lattice::DwellFree, grid, &jumps, &sliders),
                CHUNK,
                &|_| {},
                |p| {
                    sum += p.iter().map(|q| q.mean_normalized).sum::<f64>();
                    Ok::<(), ()>(())
                },
            )
            .unwrap();
            sum
        })
    });
    g.finish();
}

/// One grid point at growing `k` (the cost of a design should not grow with `k`).
fn bench_cell(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep_cell");
    for k in [1u32, 36, 360] {
        g.bench_with_input(BenchmarkId::new("k_n13", k), &k, |b, &k| {
            b.iter(|| evaluate(black_box(k), 13, 0.6123, 0.3877).ripple_cv)
        });
    }
    g.finish();
}

/// The ideal thrust of a built law with many sliders (`design` / `optimize` at 1000).
fn bench_many_sliders(c: &mut Criterion) {
    let law = oscar(0.010, &OscarParams::paper(3, 0.0)).unwrap();
    let mut g = c.benchmark_group("ideal_sliders");
    for n in [12usize, 1000] {
        g.bench_with_input(BenchmarkId::new("k3", n), &n, |b, &n| {
            b.iter(|| IdealThrust::new(black_box(&law), n, 0.14, 0.0).std)
        });
    }
    g.finish();
}

/// For comparison, what `optimize` and `design` also evaluate per candidate: the motor torque
/// at 3600 samples (the optimiser's `SEARCH_SAMPLES`), `O(n · max(3600, n))`.
fn bench_torque_many_sliders(c: &mut Criterion) {
    let law = oscar(0.010, &OscarParams::paper(3, 0.0)).unwrap();
    let loads = SliderLoads {
        mass: 0.0015,
        spring_rate: 5000.0,
        preload: 2.0,
        wall_friction: 0.14,
        guide_friction: 0.02,
        contact_friction: 0.1,
    };
    let mut g = c.benchmark_group("torque_sliders");
    for n in [12usize, 1000] {
        let model = DriveModel::new(&law, n, loads, 0.0, 0.009).unwrap();
        g.bench_with_input(BenchmarkId::new("k3_3600_samples", n), &n, |b, _| {
            b.iter(|| model.motor_torque(black_box(1.047), 3600).max)
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_cap_sweep,
    bench_cell,
    bench_many_sliders,
    bench_torque_many_sliders
);
criterion_main!(benches);
