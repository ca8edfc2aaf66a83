//! Benchmarks of the torque analysis (n = 12, paper cam): the sampled series with every exact
//! figure, the exact extremes alone (what a torque limit needs), the separation, the exact
//! figures of issue 9's steep law (13 sliders, falls of about 86°, 24 µm fillets), and the
//! exact rocking-moment amplitude (0.15 mm fillets; cycloidal rise and fall) against the
//! 7200-sample figure it replaced.

use std::hint::black_box;

use std::f64::consts::TAU;

use camdesign::{
    CamLaw, DriveModel, MotionLaw, OscarParams, SliderLoads, oscar, rocking_moment_amplitude,
    slider_phase,
};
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

/// The former figure: the largest `|M|` over 7200 angles, reduced to one slider period.
fn sampled_rocking(law: &CamLaw, n: usize, mass: f64, omega: f64) -> f64 {
    let total = 7200usize.div_ceil(n) * n;
    let r = law.pitch_radius();
    let mut amp: f64 = 0.0;
    for j in 0..total / n {
        let th = TAU * j as f64 / total as f64;
        let (mut mx, mut my) = (0.0, 0.0);
        for i in 0..n {
            let phi = slider_phase(i, n);
            let f = mass * omega * omega * law.eval(th - phi).d2h * r;
            mx += f * phi.sin();
            my -= f * phi.cos();
        }
        amp = amp.max(mx.hypot(my));
    }
    amp
}

fn bench_rocking(c: &mut Criterion) {
    let fillets = oscar(0.010, &OscarParams::paper(1, 0.00015)).unwrap();
    let cycloidal = oscar(
        0.010,
        &OscarParams {
            rise_law: MotionLaw::Cycloidal,
            fall_law: MotionLaw::Cycloidal,
            ..OscarParams::paper(1, 0.0)
        },
    )
    .unwrap();
    let omega = TAU * 10.0 / 60.0;
    for (name, law) in [("fillets_0.15mm", &fillets), ("cycloidal", &cycloidal)] {
        c.bench_function(&format!("rocking_exact_n12_{name}"), |b| {
            b.iter(|| {
                rocking_moment_amplitude(law, 12, 0.0015, black_box(omega))
                    .unwrap()
                    .value
            })
        });
        c.bench_function(&format!("rocking_sampled_7200_n12_{name}"), |b| {
            b.iter(|| sampled_rocking(law, 12, 0.0015, black_box(omega)))
        });
    }
}

criterion_group!(benches, bench_torque, bench_rocking);
criterion_main!(benches);
