//! Benchmarks of the convex core (one LP by the simplex method and by Clarabel, the sequential
//! LP) and of a whole optimisation (`fall_chain_k1-3_torque_limited` is
//! `examples/oscar-torque-limited.toml`'s problem), and of the proven bound on `Δd`
//! (`asymmetry_bound/<family>/<k>`). With the `camforge` binary's allocator (mimalloc), so
//! the times are the command's.

use std::f64::consts::TAU;
use std::hint::black_box;

use camdesign::SliderLoads;
use capsule::stickslip::WallParams;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use optimizer::lp::{Angles, JumpLp, solve_sequential};
use optimizer::{Capsule, Family, JumpLaws, Limits, Objective, Problem, asymmetry_bound, optimize};

/// The allocator of the `camforge` binary.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn jump_lp() -> JumpLp {
    JumpLp {
        period: TAU * 10.0,
        stroke: (10.0, 10.0),
        fall_slope_max: 0.9 * 80f64.to_radians().tan(),
        rise_slope_max: 0.9 * 45f64.to_radians().tan(),
        fall_ratio: vec![1.0],
        fall_share: vec![1.0],
        min_blend: 0.3,
        min_crest: 0.0,
        min_dwell: 0.0,
        separation_bounds: vec![None],
    }
}

fn problem(family: Family, torque: Option<f64>) -> Problem {
    Problem {
        capsule: Capsule {
            sliders: 12,
            pitch_radius: 0.010,
            inner_radius: 0.009,
            tip_radius: 0.0,
            loads: SliderLoads {
                mass: 0.0015,
                spring_rate: 5000.0,
                preload: 2.0,
                wall_friction: 0.14,
                guide_friction: 0.02,
                contact_friction: 0.0,
            },
            bearing_loss: 0.0,
            wall_loss: 0.0,
            omega: 10.0 * TAU / 60.0,
            wall: WallParams::PAPER,
            contact: None,
        },
        limits: Limits {
            stroke_min: 0.010,
            stroke_max: 0.010,
            max_fall_angle: 80f64.to_radians(),
            max_rise_angle: 45f64.to_radians(),
            min_blend: 0.0003,
            min_radius_margin: optimizer::DEFAULT_RADIUS_MARGIN,
            min_dwell_fraction: 0.0,
            preload_min: 0.5,
            preload_max: 10.0,
            max_motor_torque: torque,
            max_brake_torque: None,
            max_ripple_cv: None,
            min_separation_margin: Some(0.1),
            max_rocking_moment: None,
            max_contact_stress: None,
            min_yield_margin: None,
        },
        objective: Objective::Asymmetry,
        family,
        laws: JumpLaws::default(),
        jumps: vec![1, 2, 3],
    }
}

fn bench(c: &mut Criterion) {
    let lp = jump_lp();
    let angles = Angles {
        rise: 0.16,
        falls: vec![1.38],
    };
    c.bench_function("jump_lp_single_solve_simplex", |b| {
        b.iter(|| black_box(&lp).solve(&angles))
    });
    c.bench_function("jump_lp_single_solve_clarabel", |b| {
        b.iter(|| black_box(&lp).solve_clarabel(&angles))
    });
    c.bench_function("sequential_lp_to_convergence", |b| {
        b.iter(|| {
            let mut lp = jump_lp();
            solve_sequential(
                &mut lp,
                Angles {
                    rise: 0.2,
                    falls: vec![1.2],
                },
                |_, _| vec![None],
            )
            .1
        })
    });
    let mut g = c.benchmark_group("optimize");
    g.sample_size(10);
    let straight = problem(Family::Oscar, None);
    g.bench_function("oscar_k1-3_asymmetry", |b| {
        b.iter(|| optimize(black_box(&straight)).unwrap().best)
    });
    let chain = problem(Family::FallChain { segments: 3 }, Some(0.3));
    g.bench_function("fall_chain_k1-3_torque_limited", |b| {
        b.iter(|| optimize(black_box(&chain)).unwrap().best)
    });
    // tests/cases/optimiser/brake-slack-with.toml: a drive limit that binds and a brake limit
    // that is slack at the optimum, massless frictionless sliders, one preload, k = 1
    let mut brake = problem(Family::FallChain { segments: 3 }, Some(0.3));
    brake.jumps = vec![1];
    brake.capsule.loads.mass = 0.0;
    brake.capsule.loads.guide_friction = 0.0;
    brake.limits.max_fall_angle = 75f64.to_radians();
    brake.limits.preload_min = 2.0;
    brake.limits.preload_max = 2.0;
    brake.limits.min_separation_margin = None;
    brake.limits.max_brake_torque = Some(0.4);
    g.bench_function("brake_slack_k1", |b| {
        b.iter(|| optimize(black_box(&brake)).unwrap().best)
    });
    g.finish();
    // the proven bound on Δd for one jump count (`examples/oscar-optimize.toml` and
    // `examples/oscar-torque-limited.toml`'s geometric limits)
    let mut g = c.benchmark_group("asymmetry_bound");
    for (name, p) in [("oscar", &straight), ("fall_chain_3", &chain)] {
        for k in 1..=3u32 {
            g.bench_with_input(BenchmarkId::new(name, k), &k, |b, &k| {
                b.iter(|| asymmetry_bound(black_box(p), k).value)
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
