//! The optimiser's regression cases (`tests/cases/optimiser/`, copied from the shared cases;
//! each file's first line says what camforge once returned and what it should return): pairs
//! of specs that differ in one limit, checked for the monotonicity they must have.
//!
//! - `relax` pairs (`-b` loosens one limit of `-a`): `-b`'s optimum is at least as good;
//! - `add` pairs (`-b` adds or tightens a limit): `-b`'s optimum is no better, and where
//!   `-a`'s optimum meets `-b`'s limits (verified from scratch) the two are equal;
//! - the brake pair: a brake limit that the optimum without it meets changes nothing, and the
//!   value is the global optimum's, ≥ 0.8165, with its proven bound and gap.
//!
//! Values compare within 1e-6 (in the objective's unit).

use std::path::Path;

use camforge::pipeline::optimize::{problem, solve};
use camforge::spec::Spec;
use optimizer::{JumpResult, OptimizeResult, Problem, verify};

const TOL: f64 = 1e-6;

fn run(name: &str) -> (Problem, OptimizeResult) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/cases/optimiser")
        .join(name);
    let spec = Spec::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let p = problem(&spec).unwrap();
    let r = solve(&spec, &p).unwrap();
    (p, r)
}

fn best(name: &str, r: &OptimizeResult) -> JumpResult {
    let i = r
        .best
        .unwrap_or_else(|| panic!("{name}: no verified optimum: {:?}", messages(r)));
    r.per_jumps[i].clone()
}

fn messages(r: &OptimizeResult) -> Vec<(u32, Option<String>)> {
    r.per_jumps
        .iter()
        .map(|j| (j.jumps, j.message.clone()))
        .collect()
}

/// `a` at least as good as `b` (within [`TOL`]).
fn no_worse(minimises: bool, a: f64, b: f64) -> bool {
    if minimises {
        a <= b + TOL
    } else {
        a >= b - TOL
    }
}

/// Whether the best design of `r` meets every limit of `p` (verified from scratch).
fn meets(p: &Problem, j: &JumpResult) -> bool {
    let mut p = p.clone();
    p.jumps = vec![j.jumps];
    let (law, checks) = verify(&p, &j.corners, &j.fillets, j.preload);
    law.is_some() && checks.iter().all(|c| c.ok)
}

/// Checks one pair; `first_line_a` is the figure the files' first line gives for `-a`'s
/// optimum as camforge once returned it (rounded to 6 decimals), whose design the first line
/// says meets `-b`'s limits too (or, for a relaxation, `-b`'s looser ones): `-b` must be at
/// least as good.
fn check_pair(file_a: &str, file_b: &str, first_line_a: f64) {
    let stem = file_a.trim_end_matches("-a.toml");
    let (pa, ra) = run(file_a);
    let (pb, rb) = run(file_b);
    let (ja, jb) = (best(stem, &ra), best(stem, &rb));
    let (va, vb) = (ja.value.unwrap(), jb.value.unwrap());
    let min = pa.objective.minimises();
    assert!(
        no_worse(min, vb, first_line_a),
        "{stem}: -b {vb} is worse than the figure {first_line_a} its first line gives"
    );
    if stem.starts_with("opt-relax") {
        assert!(
            no_worse(min, vb, va),
            "{stem}: relaxing a limit made the optimum worse: -a {va}, -b {vb}"
        );
    } else {
        assert!(
            no_worse(min, va, vb),
            "{stem}: adding a limit made the optimum better: -a {va}, -b {vb} (so -a is not the optimum)"
        );
        if meets(&pb, &ja) {
            assert!(
                (va - vb).abs() <= TOL,
                "{stem}: -a's optimum meets -b's limits, yet -a {va} and -b {vb} differ"
            );
        }
    }
    // every optimum carries its bound where the objective has one, and the value is within it
    for (r, name) in [(&ra, "a"), (&rb, "b")] {
        let v = best(stem, r).value.unwrap();
        if let Some(g) = r.bound.gap(v, min) {
            assert!(
                g >= -1e-9,
                "{stem}-{name}: value {v} beyond its proven bound (gap {g})"
            );
        }
    }
}

#[test]
fn brake_limit_that_the_optimum_meets_changes_nothing() {
    let (_, without) = run("brake-slack-without.toml");
    let (_, with) = run("brake-slack-with.toml");
    let (a, b) = (
        best("without", &without).value.unwrap(),
        best("with", &with).value.unwrap(),
    );
    assert!(b >= 0.8165, "with the slack brake limit: {b}");
    assert!((a - b).abs() <= TOL, "without {a}, with {b}");
    let bound = with.bound.value.expect("a proven upper bound");
    assert!(bound >= b - 1e-9, "bound {bound} < value {b}");
    assert!(with.bound.gap(b, false).is_some());
}

macro_rules! pairs {
    ($($name:ident => ($a:literal, $b:literal, $first:expr)),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                check_pair($a, $b, $first);
            }
        )*
    };
}

pairs! {
    add_rise_limit_ripple => (
        "opt-add-rise-limit-worse-ripple-a.toml",
        "opt-add-rise-limit-worse-ripple-b.toml",
        0.025407
    ),
    add_rocking_limit => (
        "opt-add-rocking-limit-improves-a.toml",
        "opt-add-rocking-limit-improves-b.toml",
        0.504973
    ),
    add_satisfied_ripple_limit => (
        "opt-add-satisfied-ripple-limit-infeasible-a.toml",
        "opt-add-satisfied-ripple-limit-infeasible-b.toml",
        0.025407
    ),
    add_satisfied_rise_limit => (
        "opt-add-satisfied-rise-limit-infeasible-a.toml",
        "opt-add-satisfied-rise-limit-infeasible-b.toml",
        0.673780
    ),
    add_separation_zero => (
        "opt-add-separation-zero-infeasible-a.toml",
        "opt-add-separation-zero-infeasible-b.toml",
        0.862651
    ),
    relax_blend_asymmetry => (
        "opt-relax-blend-worse-asymmetry-a.toml",
        "opt-relax-blend-worse-asymmetry-b.toml",
        0.673780
    ),
    relax_blend_zero => (
        "opt-relax-blend-zero-infeasible-a.toml",
        "opt-relax-blend-zero-infeasible-b.toml",
        0.887479
    ),
    relax_fall_angle_ripple => (
        "opt-relax-fall-angle-worse-ripple-a.toml",
        "opt-relax-fall-angle-worse-ripple-b.toml",
        0.0
    ),
    relax_fall_angle_torque => (
        "opt-relax-fall-angle-worse-torque-a.toml",
        "opt-relax-fall-angle-worse-torque-b.toml",
        0.243997
    ),
    relax_preload => (
        "opt-relax-preload-worse-a.toml",
        "opt-relax-preload-worse-b.toml",
        0.327510
    ),
}
