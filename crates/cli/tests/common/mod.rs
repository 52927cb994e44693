//! Helpers of the CLI's integration tests: run the binary, read its outputs.
#![allow(dead_code)] // each test binary uses a part

use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};

/// The binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_gangway");

/// Runs `gangway args`.
pub fn gangway(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("gangway runs")
}

/// Runs `gangway args` and asserts it succeeded.
#[track_caller]
pub fn ok(args: &[&str]) {
    let o = gangway(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// A path as `&str`.
pub fn p(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// A JSON file.
pub fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("file")).expect("JSON")
}

/// The columns of a CSV log by name (the `[unit]` of the header stripped).
pub fn columns(path: &Path) -> HashMap<String, Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("log");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(|h| h.split(" [").next().unwrap_or(h).to_string())
        .collect();
    let mut cols = vec![Vec::new(); header.len()];
    for l in lines {
        for (c, v) in cols.iter_mut().zip(l.split(',')) {
            c.push(v.parse().expect("number"));
        }
    }
    header.into_iter().zip(cols).collect()
}
