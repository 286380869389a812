//! The `pacer` binary end to end: outputs on the shipped data, and bad input getting one line
//! on stderr, exit code 2 and no output file.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use pacer::solver::StrategyKind;
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn pacer(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pacer"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file written")).expect("JSON")
}

/// `pacer validate FILE --json` on a file that must pass: its report, whose samples must match
/// the path re-traced from the header.
fn validate_passing(file: &Path) -> Value {
    let o = pacer(&["validate", file.to_str().unwrap(), "--json"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}: {text}", file.display());
    let report: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(report["pose_mismatch"].as_f64().unwrap() < 1e-9, "{report}");
    report
}

mod bad_input;
mod studies;
mod trace;
mod validate;
