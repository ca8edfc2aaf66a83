//! End-to-end tests of the limits of `simulate` and `sweep`: work refused up front with exit
//! code 2, output streamed (so memory does not grow with it), bad list items, failing
//! standard output, and the low-friction cases of the wall models.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

mod common;
use common::*;

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("camforge-limits-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `examples/oscar-k1.toml` with `replace` applied (each pair must match once).
fn k1_with(dir: &Path, name: &str, replace: &[(&str, &str)]) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut text = std::fs::read_to_string(root.join("examples/oscar-k1.toml")).unwrap();
    for (from, to) in replace {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        text = text.replace(from, to);
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn simulate_refuses_too_much_work_up_front() {
    let dir = scratch("work");
    let spec = k1_with(&dir, "n1000.toml", &[("sliders = 12", "sliders = 1000")]);
    for steps in ["4001", "100000", "1000000"] {
        let out = camforge(&["simulate", &spec, "--steps-per-rev", steps, "--json"]);
        assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
        let e = stderr(&out);
        assert!(e.starts_with(&format!("error: --steps-per-rev {steps}: 1000 sliders × ")));
        assert!(e.contains("more than the limit of 4000000"), "{e}");
        assert!(e.contains("at most 4000 steps per revolution"), "{e}");
        assert!(out.stdout.is_empty());
    }
    // the plain example at the largest --steps-per-rev clap allows
    let out = camforge(&[
        "simulate",
        "examples/oscar-k1.toml",
        "--steps-per-rev",
        "1000000",
        "--rpm",
        "100000",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("with 12 sliders use at most 333333 steps"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_frictionless_wall_gives_zero_thrust() {
    let dir = scratch("frictionless");
    for (name, mu_k) in [("zero.toml", "0.0"), ("tiny.toml", "1e-9")] {
        let spec = k1_with(
            &dir,
            name,
            &[
                (
                    "friction_limit_n = 0.14",
                    &format!("friction_limit_n = {mu_k}"),
                ),
                ("static_limit_n = 0.08", "static_limit_n = 0.0"),
            ],
        );
        let bound = 12.0 * mu_k.parse::<f64>().unwrap();
        for model in ["paper", "kv-coulomb"] {
            let v = json(&["simulate", &spec, "--model", model, "--json"]);
            assert_eq!(
                v["status"].as_str(),
                Some("converged"),
                "{model} {mu_k}: {v}"
            );
            for key in [
                "mean_thrust_n",
                "mean_slider_force_n",
                "mean_elastic_n",
                "last_change_n",
            ] {
                let x = v[key]
                    .as_f64()
                    .unwrap_or_else(|| panic!("{model} {key}: {v}"));
                assert!(x.abs() <= bound, "{model} {key} = {x}");
            }
            if bound == 0.0 {
                assert_eq!(v["mean_thrust_n"].as_f64(), Some(0.0));
                // a zero traction, not −0; the cv of a zero mean is undefined
                assert_eq!(v["mean_wall_traction_n"].to_string(), "0.0");
                assert!(v["ripple_cv"].is_null());
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_low_kinetic_limit_is_an_honest_runaway() {
    let dir = scratch("runaway");
    let spec = k1_with(
        &dir,
        "mu-k-0.toml",
        &[("friction_limit_n = 0.14", "friction_limit_n = 0")],
    );
    let v = json(&["simulate", &spec, "--json"]);
    assert_eq!(v["status"].as_str(), Some("runaway"));
    assert_eq!(v["converged"].as_bool(), Some(false));
    assert_eq!(v["revolutions"].as_u64(), Some(1));
    assert!(v["mean_thrust_n"].is_null() && v["last_change_n"].is_null());
    let peak = v["peak_force_n"].as_f64().unwrap();
    let bound = v["runaway_bound_n"].as_f64().unwrap();
    assert!(peak > bound && peak > 10.0 * 0.08, "{peak} {bound}");
    let text = String::from_utf8(camforge_ok(&["simulate", &spec]).stdout).unwrap();
    assert!(
        text.contains("NOT CONVERGED (runaway) after 1 revolution: no mean is reported."),
        "{text}"
    );
    assert!(text.contains("A slider's wall force reached"), "{text}");
    // not zero friction: static friction holds the wall up to 0.08 N per slider
    let v = json(&["simulate", &spec, "--model", "kv-coulomb", "--json"]);
    assert_eq!(v["status"].as_str(), Some("converged"));
    let t = v["mean_thrust_n"].as_f64().unwrap();
    assert!((t - 0.02614).abs() < 1e-5, "{t}");
    assert!(
        !String::from_utf8_lossy(&camforge_ok(&["simulate", &spec, "--json"]).stdout)
            .contains("NaN")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_trace_is_streamed_with_every_slider() {
    let dir = scratch("trace");
    let trace = dir.join("trace.csv");
    let v = json(&[
        "simulate",
        "examples/oscar-k1.toml",
        "--model",
        "kv-coulomb",
        "--steps-per-rev",
        "360",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(v["converged"].as_bool(), Some(true));
    let text = std::fs::read_to_string(&trace).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 361);
    let head: Vec<&str> = rows[0].split(',').collect();
    assert_eq!(head.len(), 2 + 3 * 12 + 3);
    assert_eq!(head[2], "wall_force_0_n");
    assert_eq!(head[head.len() - 3], "wall_sum_n");
    let mut mean = 0.0;
    for row in &rows[1..] {
        let f: Vec<f64> = row.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(f.len(), head.len());
        let sum: f64 = (0..12).map(|i| f[2 + 3 * i]).sum();
        let wall_sum = f[f.len() - 3];
        assert!((sum - wall_sum).abs() < 1e-7, "{row}");
        mean += wall_sum / 360.0;
    }
    let reported = v["mean_thrust_n"].as_f64().unwrap();
    assert!((mean - reported).abs() < 1e-7, "{mean} vs {reported}");
    let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(names.len(), 1, "no temporary file is left");
    // an unwritable trace is a bad argument
    let out = camforge(&[
        "simulate",
        "examples/oscar-k1.toml",
        "--trace",
        dir.join("missing/trace.csv").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot write"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_refuses_too_many_cells_up_front() {
    let out = camforge(&[
        "sweep",
        "ripple",
        "--full-grid",
        "--sliders",
        "1..1000",
        "--jumps",
        "1..360",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert_eq!(
        stderr(&out),
        "error: the sweep would evaluate 1854360000 grid cells (360 --jumps × 1000 --sliders × \
         5151 points of the --grid 101 triangle), more than the limit of 10000000; give fewer \
         --jumps or --sliders values or a smaller --grid\n"
    );
    // the duty map at the largest grid: three jump counts pass (6 009 003 cells), five do not
    let out = camforge(&["sweep", "duty-map", "--grid", "2001", "--jumps", "1..5"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("10015005 grid cells"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn sweep_refuses_empty_list_items() {
    for (flag, text, item) in [
        ("--jumps", "1,,2", 2),
        ("--jumps", "1,2,", 3),
        ("--sliders", "12,", 2),
        ("--sliders", ",5", 1),
    ] {
        let out = camforge(&["sweep", "ripple", "--grid", "5", flag, text]);
        assert_eq!(out.status.code(), Some(2), "{flag} {text}");
        assert_eq!(
            stderr(&out),
            format!("error: {flag} {text:?}: item {item} is empty\n")
        );
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn sweep_streams_to_out_atomically() {
    let dir = scratch("sweep");
    let args = [
        "sweep",
        "ripple",
        "--full-grid",
        "--grid",
        "41",
        "--jumps",
        "1..3",
        "--sliders",
        "3,12",
    ];
    let stdout = camforge_ok(&args).stdout;
    let rows = String::from_utf8(stdout.clone()).unwrap().lines().count();
    assert_eq!(rows, 1 + 3 * 2 * 41 * 42 / 2);
    let path = dir.join("map.csv");
    let svg = dir.join("map.svg");
    let mut with_out = args.to_vec();
    with_out.extend([
        "--out",
        path.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let out = camforge_ok(&with_out);
    assert!(out.stdout.is_empty());
    assert_eq!(std::fs::read(&path).unwrap(), stdout);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["map.csv", "map.svg"], "no temporary file is left");
    // a bad --out fails before any work, a bad --svg leaves no CSV behind
    let out = camforge(&[
        "sweep",
        "ripple",
        "--out",
        dir.join("no/x.csv").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot write"), "{}", stderr(&out));
    let csv = dir.join("second.csv");
    let out = camforge(&[
        "sweep",
        "ripple",
        "--grid",
        "5",
        "--out",
        csv.to_str().unwrap(),
        "--svg",
        dir.join("no/x.svg").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!csv.exists());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_to_a_full_stdout_exits_2() {
    let Ok(full) = std::fs::File::create("/dev/full") else {
        return; // not Linux
    };
    let out = camforge_to(&["sweep", "ripple", "--grid", "5"], full.into());
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("error: cannot write to standard output:"));
}

#[test]
fn sweep_stops_quietly_when_the_reader_goes() {
    // 2 million rows: far more than a pipe holds; the sweep must stop, not run to the end
    let mut child = Command::new(env!("CARGO_BIN_EXE_camforge"))
        .args([
            "sweep",
            "ripple",
            "--grid",
            "2001",
            "--jumps",
            "1..100",
            "--sliders",
            "3..12",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(line.starts_with("jumps,sliders,"));
    drop(reader);
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
}

#[test]
fn sweep_svg_is_written_although_the_reader_goes() {
    // the map needs every point: a closed standard output drops the CSV rows, not the SVG
    let dir = scratch("svg-reader-gone");
    let svg = dir.join("map.svg");
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let args = [
        "sweep",
        "ripple",
        "--grid",
        "201",
        "--jumps",
        "1..3",
        "--svg",
        svg.to_str().unwrap(),
    ];
    let out = camforge_to(&args, writer.into());
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_refuses_one_file_for_csv_and_svg() {
    let dir = scratch("same-file");
    let csv = dir.join("same.csv");
    let csv = csv.to_str().unwrap();
    let out = camforge(&["sweep", "ripple", "--grid", "5", "--out", csv, "--svg", csv]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--out and --svg are the same file"));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
