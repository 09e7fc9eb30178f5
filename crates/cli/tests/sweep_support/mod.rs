//! Shared helpers of the `sweep_*` integration tests: run the binary on the smoke sweep and
//! read results in the form that must agree between runs (sorted by id, timing removed).

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// The binary under test.
pub fn synctrack() -> Command {
    Command::new(env!("CARGO_BIN_EXE_synctrack"))
}

/// `scenarios/sweeps/smoke.json`.
pub fn smoke() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps/smoke.json")
}

/// `scenarios/paper.json`.
pub fn paper() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.json")
}

/// The number of runs in the smoke sweep: 4 gains times 3 sample periods, as the file lists.
pub const SMOKE_RUNS: usize = 12;

/// A fresh folder for one test.
pub fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("cli_sweep")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.parent().unwrap()).unwrap();
    dir
}

/// `synctrack sweep SWEEP --out OUT ARGS...`, waited for.
pub fn sweep(file: &Path, out: &Path, args: &[&str]) -> Output {
    synctrack()
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .unwrap()
}

/// Assert success, showing stderr otherwise.
pub fn ok(output: &Output) {
    assert!(
        output.status.success(),
        "exit {:?}\nstdout:\n{}\nstderr:\n{}",
        output.status.code(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// Every complete line of DIR/results.jsonl, parsed.
pub fn lines(dir: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(dir.join("results.jsonl")).unwrap_or_default();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// The records sorted by run id with `timing` removed: what must agree between runs.
pub fn canonical(dir: &Path) -> Vec<Value> {
    let mut records: Vec<Value> = lines(dir)
        .into_iter()
        .map(|mut r| {
            r.as_object_mut().unwrap().remove("timing");
            r
        })
        .collect();
    records.sort_by(|a, b| a["run"].as_str().cmp(&b["run"].as_str()));
    records
}

/// The run ids of DIR/results.jsonl, in file order.
pub fn ids(dir: &Path) -> Vec<String> {
    lines(dir)
        .iter()
        .map(|r| r["run"].as_str().unwrap().to_owned())
        .collect()
}

/// Complete lines in DIR/results.jsonl now (a line being written is not counted).
pub fn complete_lines(dir: &Path) -> usize {
    std::fs::read(dir.join("results.jsonl"))
        .map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
}
