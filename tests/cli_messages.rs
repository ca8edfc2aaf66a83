//! End-to-end tests of the bad-input messages that only the commands past spec loading give
//! (`export`, `design`, `torque`, `optimize`): exit code 2 and one exact line naming the file,
//! the line and column, the key, the value in the spec's units and the rule broken. The
//! mistakes `analyze` already refuses live in the corpus `tests/bad/` (see `tests/cli.rs`).
//!
//! Each test writes its spec into a scratch directory of its own, so the messages name that
//! file.

use std::path::{Path, PathBuf};

mod common;
use common::*;

/// A scratch directory, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("camforge-messages-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// Writes `text` as the spec `name` and returns its path.
    fn spec(&self, name: &str, text: &str) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// An output directory that does not exist yet.
    fn out(&self) -> PathBuf {
        self.0.join("out")
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs camforge, requires exit code 2 without a panic, and returns standard error.
fn bad_input(args: &[&str]) -> String {
    let out = camforge(args);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// `camforge export SPEC --out DIR`: bad input, and nothing written.
fn export_fails(s: &Scratch, spec: &Path) -> String {
    let out = s.out();
    let err = bad_input(&[
        "export",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!out.exists(), "a failed export left {}", out.display());
    err
}

const CAPSULE: &str = "[capsule]
sliders = 12
pitch_radius_mm = 10.0
contact_inner_radius_mm = 9.0
contact_outer_radius_mm = 11.0
";

/// The law of `examples/oscar-k1.toml`, sharp.
const K1_LAW: &str = "[law]
family = \"oscar\"
jumps = 1
stroke_mm = 10.0
advance_fraction = 0.085
dwell_fraction = 0.005714
";

const BODY: &str = "[cam_body]
inner_radius_mm = 6.0
outer_radius_mm = 12.0
base_height_mm = 4.0
";

/// Exports a spec with `law` (the lines after `[law]`) and an EDM wire of `wire_mm` mm, which
/// must fail; returns the spec's path and the message.
fn export_with_wire(s: &Scratch, law: &str, wire_mm: &str) -> (PathBuf, String) {
    let spec = s.spec(
        "s.toml",
        &format!(
            "{CAPSULE}\n[law]\n{law}\n{BODY}\n[export]\nwire_radius_mm = {wire_mm}\nspark_gap_mm = 0.02\n"
        ),
    );
    let err = export_fails(s, &spec);
    (spec, err)
}

#[test]
fn undercut_angle_is_reduced_to_one_revolution() {
    let s = Scratch::new("theta-363");
    // the last corner 1e-8° before the closure: the tool's flanks cross past θ = 360°
    let law = "family = \"polyline\"\npoints = [[0.0, 0.0], [300.0, 5.0], [359.99999999, 0.0]]\n";
    let (spec, err) = export_with_wire(&s, law, "0.1");
    assert_eq!(
        err,
        format!(
            "error: {}:17:1: key `export.wire_radius_mm`: 0.1 mm (with the spark gap of 0.02 mm, a tool of radius 0.12 mm): cam geometry: undercut at θ = 3.0357°: the tool of radius 0.12 mm does not fit in the valley here: the offsets of its flanks cross beyond their ends\n",
            spec.display()
        )
    );
}

#[test]
fn undercut_of_a_huge_tool_has_a_positive_angle_and_rounded_radius() {
    let s = Scratch::new("theta-negative");
    let law = "family = \"oscar\"\njumps = 3\nstroke_mm = 10.0\nadvance_fraction = 0.085\ndwell_fraction = 0.005714\n";
    let (spec, err) = export_with_wire(&s, law, "100");
    assert_eq!(
        err,
        format!(
            "error: {}:20:1: key `export.wire_radius_mm`: 100 mm (with the spark gap of 0.02 mm, a tool of radius 100.02 mm): cam geometry: undercut at θ = 188.8094°: the tool of radius 100.02 mm does not fit in the valley here: the offsets of its flanks cross beyond their ends\n",
            spec.display()
        )
    );
}

#[test]
fn self_locking_contact_friction_names_its_line() {
    let s = Scratch::new("selflock");
    let spec = s.spec(
        "s.toml",
        &format!(
            "{CAPSULE}
{K1_LAW}blend_mm = 0.15

[follower]
mass_g = 1.5
contact_friction = 359

[spring]
rate_n_per_mm = 5.0

{BODY}"
        ),
    );
    let err = export_fails(&s, &spec);
    let head = format!(
        "error: {}:17:1: key `follower.contact_friction`: contact friction = 359: the cam self-locks: ",
        spec.display()
    );
    assert!(err.starts_with(&head), "{err}");
    assert!(err.ends_with("together ≥ 90°\n"), "{err}");
    // `torque` says the same
    let err = bad_input(&["torque", spec.to_str().unwrap()]);
    assert!(err.starts_with(&head), "{err}");
}

#[test]
fn tessellation_limit_names_the_tolerance_and_the_steep_flank() {
    let s = Scratch::new("tessellation");
    // a fall of 12 mm over 1e-6 of a turn: nearly vertical
    let spec = s.spec(
        "s.toml",
        &format!(
            "{CAPSULE}
[law]
family = \"oscar\"
jumps = 3
stroke_mm = 12
advance_fraction = 1e-6
dwell_fraction = 0.005714

{BODY}
[export]
chordal_tolerance_mm = 0.002
"
        ),
    );
    let err = export_fails(&s, &spec);
    let head = format!(
        "error: {}:20:1: key `export.chordal_tolerance_mm`: tessellating to a tolerance of 0.002 mm needs about ",
        spec.display()
    );
    assert!(err.starts_with(&head), "{err}");
    assert!(
        err.ends_with(
            "triangles, more than the limit of 20000000; use a coarser tolerance, or a law with less steep flanks (the steepest is 89.9998° at the bore radius 6 mm)\n"
        ),
        "{err}"
    );
}

#[test]
fn design_wire_undercut_of_the_optimum_names_the_wire() {
    let s = Scratch::new("design-wire");
    let spec = s.spec(
        "s.toml",
        &format!(
            "{CAPSULE}
{K1_LAW}
{BODY}
[export]
wire_radius_mm = 0.5
spark_gap_mm = 0.02

[spring]
rate_n_per_mm = 5.0
preload_n = 2.0

[optimize]
jumps = 1

[limits]
stroke_mm = 10.0
max_fall_angle_deg = 80.0
min_blend_mm = 0.15
"
        ),
    );
    let out = s.out();
    let err = bad_input(&[
        "design",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!out.exists());
    let head = format!(
        "error: {}:20:1: key `export.wire_radius_mm`: 0.5 mm (with the spark gap of 0.02 mm, a tool of radius 0.52 mm): cam geometry: undercut at θ = ",
        spec.display()
    );
    assert!(err.starts_with(&head), "{err}");
    assert!(
        err.contains("the tool of radius 0.52 mm does not fit the valley of radius "),
        "{err}"
    );
}

#[test]
fn missing_sections_point_at_the_end_of_the_file() {
    let s = Scratch::new("missing-section");
    let spec = s.spec(
        "s.toml",
        &format!(
            "{CAPSULE}
[law]
family = \"oscar\"
jumps = 1
stroke_mm = 10.0
advance_fraction = 0.085
"
        ),
    );
    let p = spec.display();
    assert_eq!(
        bad_input(&["torque", spec.to_str().unwrap()]),
        format!(
            "error: {p}:12:1: key `spring`: the torque analysis needs a [spring] section (rate_n_per_mm, preload_n): add one, e.g. at the end of the file\n"
        )
    );
    assert_eq!(
        bad_input(&["optimize", spec.to_str().unwrap()]),
        format!(
            "error: {p}:12:1: key `optimize`: the optimisation needs an [optimize] section and its [limits]: add them, e.g. at the end of the file\n"
        )
    );
}

/// Issue 10.4: a wall stiffness of 0 is valid as documented (≥ 0): both models run it and
/// `design` reports both, with finite figures.
#[test]
fn zero_wall_stiffness_runs_in_both_models() {
    let s = Scratch::new("zero-stiffness");
    let text = std::fs::read_to_string("examples/oscar-k1.toml")
        .unwrap()
        .replace("loss_n = 0.0", "loss_n = 0.0\nstiffness_n_per_m = 0.0");
    let spec = s.spec("k0.toml", &text);
    for model in ["paper", "kv-coulomb"] {
        let v = json(&[
            "simulate",
            spec.to_str().unwrap(),
            "--model",
            model,
            "--json",
        ]);
        assert_eq!(v["model"], model);
        assert!(v["ideal_mean_n"].as_f64().unwrap().is_finite());
        if v["converged"].as_bool().unwrap() {
            assert!(v["mean_thrust_n"].as_f64().unwrap().is_finite(), "{v}");
        }
    }
}

/// Issue 10.5: a no-load speed of 5e-324 rpm is no motor: refused with its key, never a
/// null or NaN figure.
#[test]
fn a_subnormal_motor_is_refused_by_its_key() {
    let s = Scratch::new("subnormal-motor");
    let text = std::fs::read_to_string("examples/oscar-torque.toml")
        .unwrap()
        .replace("no_load_rpm = 14700", "no_load_rpm = 5e-324");
    let spec = s.spec("m.toml", &text);
    let err = bad_input(&["torque", spec.to_str().unwrap()]);
    assert!(err.contains("motor.no_load_rpm"), "{err}");
    assert!(!err.contains("NaN"), "{err}");
}
