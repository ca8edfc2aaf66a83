//! Issue 10 item 2: SIGTERM or SIGINT while camforge writes leaves nothing beside the target,
//! and a later run removes the temporaries of a process that no longer exists.

#![cfg(unix)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn camforge() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_camforge"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    c
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("camforge-signals-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// Waits until `path` exists or the child ends; true when the path was seen while it ran.
fn wait_for(child: &mut Child, path: &Path, limit: Duration) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if path.exists() {
            return true;
        }
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    false
}

fn kill(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn sigterm_and_sigint_during_a_streamed_sweep_leave_nothing() {
    for signal in ["-TERM", "-INT"] {
        let dir = scratch(&format!("sweep{signal}"));
        let out = dir.join("s.csv");
        // 9.4 million cells: minutes of work, streamed into the temporary from the start
        let mut child = camforge()
            .args(["sweep", "ripple", "--grid", "2001", "--jumps", "1..360"])
            .args(["--sliders", "1..13", "--out"])
            .arg(&out)
            .spawn()
            .unwrap();
        let tmp = dir.join(format!(".s.csv.sweep-{}", child.id()));
        assert!(
            wait_for(&mut child, &tmp, Duration::from_secs(60)),
            "the sweep's temporary never appeared"
        );
        std::thread::sleep(Duration::from_millis(100));
        kill(&child, signal);
        let status = child.wait().unwrap();
        assert!(!status.success(), "{signal}: {status:?}");
        assert_eq!(entries(&dir), Vec::<String>::new(), "{signal}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn sigterm_during_designs_write_phase_leaves_no_temporary() {
    let dir = scratch("design");
    let out = dir.join("k1");
    let mut caught = 0;
    for _ in 0..6 {
        let mut child = camforge()
            .args(["export", "examples/oscar-k1.toml", "--force", "--out"])
            .arg(&out)
            .spawn()
            .unwrap();
        let tmp = dir.join(format!(".k1.tmp-{}", child.id()));
        if wait_for(&mut child, &tmp, Duration::from_secs(300)) {
            kill(&child, "-TERM");
            caught += 1;
        }
        child.wait().unwrap();
        // nothing but the target itself, complete when it exists
        let left = entries(&dir);
        assert!(left.is_empty() || left == ["k1"], "{left:?}");
        if out.exists() {
            assert!(out.join(".camforge-output").is_file());
            assert!(out.join("report.md").is_file());
        }
    }
    assert!(caught > 0, "no run was caught in its write phase");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_later_run_removes_the_temporaries_of_a_dead_process() {
    let dir = scratch("stale");
    // a PID above the kernel's maximum (2^22) never names a process
    let dead = 4_194_304 + 99;
    let stale_file = dir.join(format!(".s.csv.sweep-{dead}"));
    std::fs::write(&stale_file, vec![b'x'; 1 << 20]).unwrap();
    let stale_dir = dir.join(format!(".k1.tmp-{dead}"));
    std::fs::create_dir(&stale_dir).unwrap();
    std::fs::write(stale_dir.join("cam.stl"), b"solid").unwrap();
    let out = dir.join("s.csv");
    let status = camforge()
        .args(["sweep", "ripple", "--grid", "11", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let status = camforge()
        .args(["analyze", "examples/oscar-k1.toml"])
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(
        entries(&dir),
        [format!(".k1.tmp-{dead}"), "s.csv".to_string()]
    );
    let status = camforge()
        .args(["export", "examples/oscar-k1.toml", "--out"])
        .arg(dir.join("k1"))
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(entries(&dir), ["k1", "s.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
