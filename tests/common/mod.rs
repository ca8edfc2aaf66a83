//! Helpers shared by the end-to-end test files (`mod common;` in each): run the built
//! `camforge` binary from the workspace root.
//!
//! Each test file is its own crate and uses only some of these, hence `dead_code` allowed.
#![allow(dead_code)]

use std::process::{Command, Output, Stdio};

/// Runs camforge with `args` from the workspace root, capturing both streams.
pub fn camforge(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_camforge"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run camforge")
}

/// Runs camforge with its standard output on `stdout` (standard error captured).
pub fn camforge_to(args: &[&str], stdout: Stdio) -> Output {
    Command::new(env!("CARGO_BIN_EXE_camforge"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .expect("run camforge")
}

/// Standard error as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs camforge and requires success (printing its stderr otherwise).
pub fn camforge_ok(args: &[&str]) -> Output {
    let out = camforge(args);
    assert!(out.status.success(), "{}", stderr(&out));
    out
}

/// Runs camforge, requires success and parses standard output as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&camforge_ok(args).stdout).expect("valid JSON")
}
