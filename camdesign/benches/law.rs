//! Benchmarks of law evaluation (binary search over segments) and exact duty fractions.

use std::f64::consts::TAU;
use std::hint::black_box;

use camdesign::{OscarParams, oscar, polyline};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bench_eval(c: &mut Criterion) {
    let mut g = c.benchmark_group("eval_1024_angles");
    let thetas: Vec<f64> = (0..1024).map(|i| (i as f64 + 0.5) / 1024.0 * TAU).collect();
    for k in [1u32, 3, 30] {
        let law = oscar(
            0.010,
            &OscarParams {
                jumps: k,
                stroke: 0.010,
                advance_fraction: 0.085 / k as f64,
                dwell_fraction: 0.02 / k as f64,
                blend: 0.00001,
                rise_law: camdesign::MotionLaw::Line,
                fall_law: camdesign::MotionLaw::Line,
            },
        )
        .unwrap();
        let segs = law.segments().len();
        g.bench_with_input(BenchmarkId::new("oscar_segments", segs), &law, |b, law| {
            b.iter(|| {
                thetas
                    .iter()
                    .map(|&t| law.eval(black_box(t)).h)
                    .sum::<f64>()
            })
        });
    }
    for m in [10usize, 1000] {
        let corners: Vec<(f64, f64)> = (0..m)
            .map(|i| {
                (
                    TAU * i as f64 / m as f64,
                    if i % 2 == 0 { 0.0 } else { 0.001 },
                )
            })
            .collect();
        let law = polyline(0.010, &corners, &vec![0.0; m]).unwrap();
        g.bench_with_input(
            BenchmarkId::new("polyline_segments", law.segments().len()),
            &law,
            |b, law| {
                b.iter(|| {
                    thetas
                        .iter()
                        .map(|&t| law.eval(black_box(t)).h)
                        .sum::<f64>()
                })
            },
        );
    }
    g.finish();
}

fn bench_build(c: &mut Criterion) {
    c.bench_function("oscar_k3_blended_build_and_duty", |b| {
        b.iter(|| {
            let law = oscar(0.010, &OscarParams::paper(3, black_box(0.0001))).unwrap();
            law.duty().asymmetry()
        })
    });
}

criterion_group!(benches, bench_eval, bench_build);
criterion_main!(benches);
