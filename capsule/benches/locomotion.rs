//! Benchmarks of the free capsule: one gait, and a speed–load curve of 10 points of the
//! paper's k = 1 cam on the `kv-coulomb` wall, parallel over the points (issue 21's goal:
//! ≤ 1 s on 2 cores).

use std::hint::black_box;

use camdesign::{OscarParams, oscar};
use capsule::locomotion::{Load, LocomotionSettings, locomote};
use capsule::{WallModel, WallParams};
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn bench(c: &mut Criterion) {
    let law = oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap();
    let settings = LocomotionSettings::new(
        WallModel::KvCoulomb,
        12,
        10.0 * std::f64::consts::TAU / 60.0,
    );
    let mut g = c.benchmark_group("locomotion");
    g.sample_size(10);
    g.bench_function("gait kv-coulomb oscar-k1 3600 steps", |b| {
        b.iter(|| locomote(&law, &WallParams::PAPER, &Load::NONE, black_box(&settings)).unwrap())
    });
    g.bench_function("curve 10 points kv-coulomb oscar-k1", |b| {
        b.iter(|| {
            (0..10)
                .into_par_iter()
                .map(|j| {
                    let load = Load::constant_n(0.115 * j as f64);
                    locomote(&law, &WallParams::PAPER, &load, &settings)
                        .unwrap()
                        .mean_speed_m_s
                })
                .collect::<Vec<_>>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
