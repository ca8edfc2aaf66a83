//! Benchmarks of the torque analysis (n = 12, paper cam): the sampled series with every exact
//! figure, the exact extremes alone (what a torque limit needs), the separation, and the exact
//! figures of issue 9's steep law (13 sliders, falls of about 86°, 24 µm fillets).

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
    c.bench_function("torque_exact_drive_and_brake_n12", |b| {
        b.iter(|| model.peak_drive_and_brake(black_box(1.047)).0.value)
    });
    c.bench_function("torque_exact_peak_drive_n12", |b| {
        b.iter(|| model.peak_drive(black_box(1.047)).value)
    });
    c.bench_function("separation_exact_n12", |b| {
        b.iter(|| model.separation(black_box(1.047)).min_margin)
    });
    let steep = oscar(
        6.913278e-3,
        &OscarParams {
            jumps: 6,
            stroke: 10.052689e-3,
            advance_fraction: 0.0110387,
            dwell_fraction: 0.00101339,
            blend: 0.0244053e-3,
            rise_law: camdesign::MotionLaw::Line,
            fall_law: camdesign::MotionLaw::Line,
        },
    )
    .unwrap();
    let steep_model = DriveModel::new(&steep, 13, loads, 0.0, 4.542816e-3).unwrap();
    c.bench_function("torque_exact_report_issue9_n13_k6", |b| {
        b.iter(|| steep_model.torque_report(black_box(1.047), 360).series.rms)
    });
}

criterion_group!(benches, bench_torque);
criterion_main!(benches);
