//! Benchmarks of the stick–slip wall models: one slider over a million steps, and a capsule run.

use std::f64::consts::TAU;
use std::hint::black_box;

use camdesign::{
    KvCoulombWall, OscarParams, PaperWall, StickSlipSettings, TargetSign, WallContact, WallModel,
    WallParams, oscar, simulate_capsule, slider_phase,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// Steps of the single-slider runs.
const STEPS: usize = 1_000_000;

fn paper_cam() -> camdesign::CamLaw {
    oscar(0.010, &OscarParams::paper(1, 0.0)).unwrap()
}

/// A million samples of the paper cam at 10 rpm, 3600 steps per revolution (~278
/// revolutions), precomputed from the law.
fn displacement_series() -> (Vec<f64>, f64) {
    let law = paper_cam();
    let per_rev = 3600;
    let dt = TAU / (10.0 * TAU / 60.0 * per_rev as f64);
    let xs = (0..=STEPS)
        .map(|j| law.h(TAU * (j % per_rev) as f64 / per_rev as f64 - slider_phase(0, 12)))
        .collect();
    (xs, dt)
}

fn run<W: WallContact>(mut wall: W, xs: &[f64]) -> f64 {
    let mut sum = 0.0;
    for &x in &xs[1..] {
        sum += wall.step(black_box(x)).wall;
    }
    sum
}

fn bench_single_slider(c: &mut Criterion) {
    let (xs, dt) = displacement_series();
    let p = WallParams::PAPER;
    let mut g = c.benchmark_group("single_slider_1M_steps");
    g.throughput(Throughput::Elements(STEPS as u64));
    g.sample_size(20);
    g.bench_function("paper", |b| {
        b.iter(|| {
            let w = PaperWall::new(&p, dt, xs[0], TargetSign::SliderVelocity).unwrap();
            run(w, &xs)
        })
    });
    g.bench_function("kv-coulomb", |b| {
        b.iter(|| {
            let w = KvCoulombWall::new(&p, dt, xs[0]).unwrap();
            run(w, &xs)
        })
    });
    g.finish();
}

fn bench_capsule(c: &mut Criterion) {
    let law = paper_cam();
    let mut g = c.benchmark_group("capsule_12_sliders_10rpm_3600_steps");
    g.sample_size(20);
    for model in WallModel::ALL {
        let mut s = StickSlipSettings::new(model, 12, 10.0 * TAU / 60.0);
        s.step_check = false;
        g.bench_with_input(BenchmarkId::new("model", model), &s, |b, s| {
            b.iter(|| {
                simulate_capsule(&law, &WallParams::PAPER, black_box(s))
                    .unwrap()
                    .summary
                    .mean_thrust_n
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_single_slider, bench_capsule);
criterion_main!(benches);
