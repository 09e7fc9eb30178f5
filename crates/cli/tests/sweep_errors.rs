//! Bad input to `synctrack sweep` exits 2 with a message naming the file, the JSON path and
//! the reason, and writes nothing: a malformed sweep file, an axis path the base scenario
//! lacks, a scenario the runner rejects, and an output folder that belongs to another sweep.

mod sweep_support;

use std::path::{Path, PathBuf};

use sweep_support::*;

/// A sweep file over paper.json (absolute path) with the given axes.
fn sweep_file(dir: &Path, name: &str, axes: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let paper = paper().canonicalize().unwrap();
    let text = format!(
        r#"{{"base": {}, "set": {{"horizon": 0.05, "metrics.after": 0.0}}, "axes": {axes}}}"#,
        serde_json::to_string(&paper).unwrap()
    );
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    file
}

fn bad_input(output: &std::process::Output) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn a_malformed_sweep_file_names_file_path_and_reason() {
    let dir = tmp("err_malformed");
    let file = sweep_file(
        &dir,
        "typo.json",
        r#"[{"path": "controller.k", "valuez": [1.0]}]"#,
    );
    let out = dir.join("out");
    let stderr = bad_input(&sweep(&file, &out, &[]));
    assert!(stderr.contains("typo.json"), "{stderr}");
    assert!(stderr.contains("axes[0].valuez"), "{stderr}");
    assert!(stderr.contains("unknown field"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn an_axis_path_missing_from_the_base_is_named() {
    let dir = tmp("err_missing_path");
    let file = sweep_file(
        &dir,
        "s.json",
        r#"[{"path": "controller.kk", "values": [1.0]}]"#,
    );
    let out = dir.join("out");
    let stderr = bad_input(&sweep(&file, &out, &[]));
    assert!(stderr.contains("axes[0].path"), "{stderr}");
    assert!(
        stderr.contains("`controller` has no field `kk`"),
        "{stderr}"
    );
    assert!(!out.exists());
}

#[test]
fn a_scenario_the_runner_rejects_stops_the_sweep_before_any_run() {
    let dir = tmp("err_invalid_scenario");
    let file = sweep_file(
        &dir,
        "s.json",
        r#"[{"path": "controller.k", "values": [3.0, -1.0]}]"#,
    );
    let out = dir.join("out");
    let stderr = bad_input(&sweep(&file, &out, &[]));
    assert!(stderr.contains("the scenario is invalid"), "{stderr}");
    assert!(stderr.contains("controller.k"), "{stderr}");
    assert!(stderr.contains("-1.0"), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn a_folder_of_another_sweep_is_refused() {
    let dir = tmp("err_other_folder");
    let a = sweep_file(
        &dir,
        "a.json",
        r#"[{"path": "controller.k", "values": [3.0, 4.0]}]"#,
    );
    let b = sweep_file(
        &dir,
        "b.json",
        r#"[{"path": "controller.k", "values": [3.0, 5.0]}]"#,
    );
    let out = dir.join("out");
    ok(&sweep(&a, &out, &[]));
    let before = std::fs::read(out.join("results.jsonl")).unwrap();
    let stderr = bad_input(&sweep(&a, &out, &[]));
    assert!(stderr.contains("--resume"), "{stderr}");
    let stderr = bad_input(&sweep(&b, &out, &["--resume"]));
    assert!(stderr.contains("different sweep"), "{stderr}");
    let stderr = bad_input(&sweep(&a, &out, &["--resume", "--shard", "1/2"]));
    assert!(stderr.contains("--shard 1/2"), "{stderr}");
    assert_eq!(std::fs::read(out.join("results.jsonl")).unwrap(), before);
}

#[test]
fn bad_flags_exit_2() {
    let out = tmp("err_flags");
    bad_input(&sweep(&smoke(), &out, &["--shard", "4/3"]));
    bad_input(&sweep(&smoke(), &out, &["--jobs", "0"]));
    assert!(!out.exists());
}
