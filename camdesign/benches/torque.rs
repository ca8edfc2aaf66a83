//! Benchmark of the torque analysis: 3600 samples, n = 12, with exact mean and assist energy.

use std::hint::black_box;

use camdesign::{DriveModel, OscarParams, SliderLoads, oscar};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench_torque(c: &mut Criterion) {
    let law = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
    let loads = SliderLoads {
        mass: 0.0015,
        spring_rate: 5000.0,
        preload: 2.0,
        wall_friction: 0.14,
        guide_friction: 0.02,
        contact_friction: 0.1,
    };
    let model = DriveModel::new(&law, 12, loads, 0.0, 0.009).unwrap();
    c.bench_function("torque_3600_samples_n12", |b| {
        b.iter(|| model.motor_torque(black_box(1.047), 3600).mean)
    });
    c.bench_function("separation_exact_n12", |b| {
        b.iter(|| model.separation(black_box(1.047)).min_margin)
    });
}

criterion_group!(benches, bench_torque);
criterion_main!(benches);
