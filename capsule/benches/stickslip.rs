//! Benchmarks of the stick–slip wall models: one slider over a million steps, a capsule run,
//! and the capsule runner against a plain loop of Algorithm 1 (the baseline it must match).

use std::f64::consts::TAU;
use std::hint::black_box;

use camdesign::{CamLaw, OscarParams, oscar, polyline, slider_phase};
use capsule::{
    KvCoulombWall, PaperWall, StickSlipSettings, TargetSign, WallContact, WallModel, WallParams,
    simulate_capsule,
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

/// Algorithm 1 for `n` sliders as a plain loop, the baseline of the capsule runner: the law
/// evaluated per slider and step ([`CamLaw::h`]), the state in plain arrays, the capsule sum
/// per sample and its mean per revolution, `revs` revolutions (`F_target` by the slider
/// velocity). Returns the last revolution's mean thrust.
fn algorithm1_loop(
    law: &CamLaw,
    p: &WallParams,
    n: usize,
    steps: usize,
    omega: f64,
    revs: usize,
) -> f64 {
    let dt = TAU / (omega * steps as f64);
    let inv_dt = 1.0 / dt;
    let alpha_ret = -(-dt / p.tau_retract).exp_m1();
    let alpha_adv = -(-dt / p.tau_advance).exp_m1();
    let (k, c, mu_s, mu_k) = (p.stiffness, p.damping, p.static_limit, p.friction_limit);
    let phi: Vec<f64> = (0..n).map(|i| slider_phase(i, n)).collect();
    let mut x_s: Vec<f64> = phi.iter().map(|&f| law.h(-f)).collect();
    let mut x_w = vec![0.0; n];
    let mut v_w = vec![0.0; n];
    let mut f_w = vec![0.0; n];
    let mut slip = vec![mu_s == 0.0; n];
    let mut mean = 0.0;
    for r in 0..revs {
        let mut total = 0.0;
        for j in usize::from(r == 0)..steps {
            let theta = TAU * j as f64 / steps as f64;
            let mut sum = 0.0;
            for i in 0..n {
                let x = law.h(theta - phi[i]);
                let dx = x - x_s[i];
                x_s[i] = x;
                let v_s = dx * inv_dt;
                let alpha = if v_s >= 0.0 { alpha_ret } else { alpha_adv };
                let (x_prev, f_prev) = (x_w[i], f_w[i]);
                if !slip[i] {
                    x_w[i] = x_prev + dx;
                    v_w[i] = (x_w[i] - x_prev) * inv_dt;
                    f_w[i] = k * x_w[i] + c * v_w[i];
                    slip[i] = f_w[i].abs() >= mu_s;
                } else {
                    let f_target = if v_s > 0.0 {
                        mu_k
                    } else if v_s < 0.0 {
                        -mu_k
                    } else {
                        0.0
                    };
                    f_w[i] = f_prev + alpha * (f_target - f_prev);
                    x_w[i] = x_prev + alpha * (f_w[i] / k - x_prev);
                    v_w[i] = (x_w[i] - x_prev) * inv_dt;
                    slip[i] = !(f_w[i].abs() < (k * x_w[i]).abs());
                }
                sum += f_w[i];
            }
            total += sum;
        }
        mean = total / steps as f64;
    }
    mean
}

/// The straight-fall optimum of `examples/oscar-k1.toml`'s geometric limits (fall 80°, fillets
/// 0.15 mm), what `camforge design` made of it before the example got the paper's drive.
fn k1_design() -> CamLaw {
    let deg = |d: f64| d.to_radians();
    polyline(
        0.010,
        &[
            (0.0, 0.0),
            (deg(347.9724761756057), 0.010021700132384609),
            (deg(359.2221595099324), 0.0),
        ],
        &[0.15001239e-3, 0.15e-3, 0.15e-3],
    )
    .unwrap()
}

/// The capsule runner (`paper`, no step check) against [`algorithm1_loop`] over the same
/// slider-steps: the revolutions the runner takes to settle, all its bookkeeping included.
fn bench_against_algorithm1_loop(c: &mut Criterion) {
    let omega = 10.0 * TAU / 60.0;
    let cases = [
        ("paper-cam_12x3600", paper_cam(), 12, 3600),
        ("k1-design_12x7200", k1_design(), 12, 7200),
        ("paper-cam_1000x4000", paper_cam(), 1000, 4000),
    ];
    for (name, law, n, steps) in cases {
        let mut s = StickSlipSettings::new(WallModel::Paper, n, omega);
        s.steps_per_rev = steps;
        s.step_check = false;
        let run = simulate_capsule(&law, &WallParams::PAPER, &s)
            .unwrap()
            .summary;
        let revs = run.revolutions;
        let reference = algorithm1_loop(&law, &WallParams::PAPER, n, steps, omega, revs);
        // the same model, the same arithmetic: the same mean thrust
        assert!(
            (reference - run.mean_thrust_n).abs() <= 1e-12 * (1.0 + run.mean_thrust_n.abs()),
            "{name}: {reference} vs {}",
            run.mean_thrust_n
        );
        let mut g = c.benchmark_group(format!("capsule_vs_algorithm1_loop/{name}"));
        g.throughput(Throughput::Elements((n * steps * revs) as u64));
        g.sample_size(10);
        g.bench_function("algorithm1_loop", |b| {
            b.iter(|| algorithm1_loop(&law, &WallParams::PAPER, n, black_box(steps), omega, revs))
        });
        g.bench_function("simulate_capsule", |b| {
            b.iter(|| {
                simulate_capsule(&law, &WallParams::PAPER, black_box(&s))
                    .unwrap()
                    .summary
                    .mean_thrust_n
            })
        });
        g.finish();
    }
}

criterion_group!(
    benches,
    bench_single_slider,
    bench_capsule,
    bench_against_algorithm1_loop
);
criterion_main!(benches);
