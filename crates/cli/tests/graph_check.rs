//! `synctrack graph check FILE [--json]` as interfaces.md specifies it: exit 0 when every
//! follower is reachable from the leader, 1 when not, 2 for bad files with a message naming
//! the file and the reason, and the JSON fields scripts rely on.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A uniquely named temporary file, removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new(contents: &[u8]) -> Self {
        let k = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!(
            "synctrack-graph-check-{}-{k}.json",
            std::process::id()
        ));
        std::fs::write(&path, contents).unwrap();
        TempFile(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn check(contents: &str, json: bool) -> (Output, TempFile) {
    let file = TempFile::new(contents.as_bytes());
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_synctrack"));
    cmd.args(["graph", "check"]).arg(&file.0);
    if json {
        cmd.arg("--json");
    }
    (cmd.output().unwrap(), file)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const PAPER: &str = r#"{"followers": 6, "edges": [
    {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 0, "to": 3}, {"from": 2, "to": 3},
    {"from": 3, "to": 4}, {"from": 4, "to": 5}, {"from": 5, "to": 6}, {"from": 1, "to": 6}]}"#;

#[test]
fn paper_graph_passes_with_the_interface_fields() {
    let (o, _f) = check(PAPER, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for field in [
        "followers",
        "spanning_tree",
        "unreachable",
        "sub_stochastic",
        "m_matrix",
        "nonsingular",
        "spectral_radius_a",
        "min_real_eig_l",
        "symmetric_part_min_eig",
        "symmetric_part_positive_definite",
        "inv_l_norm2",
        "inv_l_norm_inf",
    ] {
        assert!(v.get(field).is_some(), "missing {field}");
    }
    assert_eq!(v["followers"], 6);
    assert_eq!(v["spanning_tree"], true);
    assert_eq!(v["unreachable"], serde_json::json!([]));
    assert_eq!(v["m_matrix"], true);
    // acyclic: rho(A) = 0; hand-computed L^-1 has largest row sum 5 (see the graph crate's
    // known-answer test) and 2-norm 3.83 (theory.md)
    assert_eq!(v["spectral_radius_a"], 0.0);
    assert_eq!(v["inv_l_norm_inf"], 5.0);
    let norm2 = v["inv_l_norm2"].as_f64().unwrap();
    assert!((norm2 - 3.83).abs() < 0.005, "{norm2}");
}

#[test]
fn readable_report_gives_verdict_first_then_certificate_then_unreachable() {
    let (o, _f) = check(PAPER, false);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].contains("Theorem 1 holds"), "{out}");
    assert!(lines[1].starts_with("Certificate"), "{out}");
    assert!(out.contains("||L^-1||_2") && out.contains("3.834"), "{out}");
    assert_eq!(*lines.last().unwrap(), "Unreachable followers: none");
}

#[test]
fn unreachable_followers_give_exit_1_and_are_listed() {
    // 2 <-> 3 listen only to each other; 4 has no neighbour
    let text = r#"{"followers": 4, "edges": [{"from": 0, "to": 1}, {"from": 2, "to": 3},
        {"from": 3, "to": 2}]}"#;
    let (o, _f) = check(text, true);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["spanning_tree"], false);
    assert_eq!(v["unreachable"], serde_json::json!([2, 3, 4]));
    assert_eq!(v["nonsingular"], false);
    assert_eq!(v["inv_l_norm2"], serde_json::Value::Null);
    assert!(stderr(&o).contains("not reachable"), "{}", stderr(&o));

    let (o, _f) = check(text, false);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(
        out.lines().next().unwrap().contains("does NOT hold"),
        "{out}"
    );
    assert_eq!(
        out.lines().last().unwrap(),
        "Unreachable followers (3): 2, 3, 4"
    );
}

fn assert_bad(contents: &str, reason: &str) {
    let (o, f) = check(contents, true);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{contents}: {err}");
    assert!(
        err.contains(&f.0.display().to_string()),
        "file not named: {err}"
    );
    assert!(err.contains(reason), "expected `{reason}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.stdout.is_empty(), "nothing on stdout for bad input");
}

#[test]
fn bad_files_give_exit_2_naming_file_and_reason() {
    assert_bad("{\"followers\": 2,\n  \"edges\": [}", "line 2, column");
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "wieght": 1}]}"#,
        "edges[0].wieght: unknown field `wieght`",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 1, "to": 1}]}"#,
        "self-loop",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 1}, {"from": 0, "to": 1}]}"#,
        "duplicate edge",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 1, "to": 0}]}"#,
        "into the leader",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 2}]}"#,
        "out of range",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "weight": -2}]}"#,
        "must be finite and > 0",
    );
    assert_bad(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "weight": 1e400}]}"#,
        "edges[0].weight",
    );
    assert_bad(r#"{"followers": 0, "edges": []}"#, "at least one follower");
    assert_bad("", "EOF");
    assert_bad("[1, 2]", "invalid type");
}

#[test]
fn unreadable_files_give_exit_2() {
    let missing = std::env::temp_dir().join("synctrack-graph-check-does-not-exist.json");
    let o = Command::new(env!("CARGO_BIN_EXE_synctrack"))
        .args(["graph", "check"])
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot read graph file"),
        "{}",
        stderr(&o)
    );
    let f = TempFile::new(&[0xff, 0xfe, 0x00]);
    let o = Command::new(env!("CARGO_BIN_EXE_synctrack"))
        .args(["graph", "check"])
        .arg(&f.0)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn generator_files_are_checked_too() {
    let (o, _f) = check(r#"{"generator": {"kind": "ring", "followers": 4}}"#, true);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    // ring with leader link: rho(A) = 2^(-1/N)
    let rho = v["spectral_radius_a"].as_f64().unwrap();
    assert!((rho - 2f64.powf(-0.25)).abs() < 1e-12, "{rho}");
    assert_eq!(v["inv_l_norm_inf"], 9.0, "2N + 1");
}

#[test]
fn large_swarm_is_checked_quickly_with_null_dense_fields() {
    let (o, _f) = check(
        r#"{"generator": {"kind": "random-digraph", "followers": 20000, "mean_in_degree": 3, "seed": 1}}"#,
        true,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["followers"], 20000);
    assert_eq!(v["m_matrix"], true);
    assert_eq!(v["symmetric_part_min_eig"], serde_json::Value::Null);
    assert_eq!(v["inv_l_norm2"], serde_json::Value::Null);
    assert_eq!(v["dense_spectra"], "over-limit");
}
