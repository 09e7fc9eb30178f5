//! Merge is lossless: merging one complete folder of a real sweep (the smoke sweep, run by the
//! release binary with `--jobs 1` and kept in `tests/data/smoke`) writes its files back byte
//! for byte, and any finite float survives a record's write and read exactly. Its three
//! shards (`--shard K/3`, in `shard-K`) hold the runs the shard rule gives them, 4 each, and
//! merge into the whole sweep exactly, timing aside.
//!
//! The fixture was made with
//! `synctrack sweep scenarios/sweeps/smoke.json --out crates/sweep/tests/data/smoke/whole --jobs 1`,
//! and the shards likewise with `--shard K/3`. They need not follow later changes of the
//! simulator (merge runs nothing), only changes of the shard rule.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use serde_json::{Value, json};
use synctrack_sweep::{MANIFEST_FILE, RESULTS_FILE, RunRecord, merge, read_results};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/smoke")
        .join(name)
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("merge_exact")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn merging_a_whole_sweep_folder_gives_it_back_byte_for_byte() {
    let whole = data("whole");
    let out = tmp("whole");
    let report = merge(std::slice::from_ref(&whole), Some(&out)).unwrap();
    assert!(report.is_complete(), "{report:?}");
    assert_eq!(report.found, 12);
    // The fixture has the numbers that came back changed in their last digits before.
    let text = String::from_utf8(bytes(&whole.join(RESULTS_FILE))).unwrap();
    assert!(text.contains("109.19941448066673"), "fixture changed");
    assert!(text.contains("95.11472710492089"), "fixture changed");
    // Timing included: the fixture was written in sweep order, which is merge's order.
    let (a, m) = (
        bytes(&whole.join(RESULTS_FILE)),
        bytes(&out.join(RESULTS_FILE)),
    );
    if a != m {
        let (a, m) = (String::from_utf8_lossy(&a), String::from_utf8_lossy(&m));
        let (i, (x, y)) = a
            .lines()
            .zip(m.lines())
            .enumerate()
            .find(|(_, (x, y))| x != y)
            .expect("same lines, different length");
        let at = x.bytes().zip(y.bytes()).take_while(|(p, q)| p == q).count();
        let from = at.saturating_sub(40);
        panic!(
            "line {} differs at byte {at}:\n  input:  ...{}\n  merged: ...{}",
            i + 1,
            &x[from..(at + 20).min(x.len())],
            &y[from..(at + 20).min(y.len())],
        );
    }
    assert_eq!(
        bytes(&whole.join(MANIFEST_FILE)),
        bytes(&out.join(MANIFEST_FILE)),
        "the manifest changed"
    );
    // Merging the merge changes nothing either.
    let again = tmp("again");
    merge(std::slice::from_ref(&out), Some(&again)).unwrap();
    assert_eq!(bytes(&again.join(RESULTS_FILE)), m);
}

fn record_with(x: f64) -> RunRecord {
    RunRecord {
        run: "0123456789abcdef".into(),
        params: [("controller.k".to_owned(), json!(x))]
            .into_iter()
            .collect(),
        summary: Some(json!({"rms_error": x, "internal": {"min": -x, "list": [x, x / 3.0]}})),
        error: None,
        timing: [("wall_s".to_owned(), json!(x.abs()))]
            .into_iter()
            .collect(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn every_finite_float_survives_a_record_line(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        prop_assume!(x.is_finite());
        let line = record_with(x).to_line();
        let back: RunRecord = serde_json::from_str(line.trim_end()).unwrap();
        prop_assert_eq!(back.to_line(), line.clone());
        let Some(Value::Number(n)) = back.summary.as_ref().map(|s| s["rms_error"].clone()) else {
            panic!("no number in {line}");
        };
        prop_assert_eq!(n.as_f64().unwrap().to_bits(), x.to_bits(), "{}", line);
    }
}

#[test]
fn read_results_gives_the_exact_floats_of_the_file() {
    let records = read_results(&data("whole").join(RESULTS_FILE)).unwrap();
    let max: Vec<f64> = records
        .iter()
        .filter_map(|r| r.summary.as_ref()?["adaptation"]["max_theta_norm"].as_f64())
        .collect();
    assert!(
        max.contains(&109.19941448066673),
        "max_theta_norm values read back: {max:?}"
    );
}

/// The lines of a results file with `timing` dropped, as written.
fn lines_without_timing(dir: &Path) -> Vec<String> {
    read_results(&dir.join(RESULTS_FILE))
        .unwrap()
        .iter()
        .map(|r| r.without_timing().to_line())
        .collect()
}

#[test]
fn the_three_balanced_shards_merge_into_the_whole_sweep_exactly() {
    // The shards of the smoke sweep, run by the release binary with --shard K/3 --jobs 1.
    let shards: Vec<PathBuf> = (1..=3).map(|k| data(&format!("shard-{k}"))).collect();
    let manifest = synctrack_sweep::Manifest::read(&shards[0])
        .unwrap()
        .unwrap();
    let sweep = manifest.sweep.check(Path::new("."), "smoke").unwrap();
    for (k, dir) in (1..=3).zip(&shards) {
        let shard = synctrack_sweep::Shard::new(k, 3).unwrap();
        let expected: Vec<&str> = sweep.shard_runs(shard).map(|r| r.id()).collect();
        let found: Vec<String> = read_results(&dir.join(RESULTS_FILE))
            .unwrap()
            .into_iter()
            .map(|r| r.run)
            .collect();
        assert_eq!(found, expected, "shard {shard}");
        assert_eq!(found.len(), 4, "shard {shard}");
    }
    let out = tmp("shards");
    let report = merge(&shards, Some(&out)).unwrap();
    assert!(report.is_complete(), "{report:?}");
    assert_eq!(
        lines_without_timing(&out),
        lines_without_timing(&data("whole"))
    );
    assert_eq!(
        bytes(&out.join(MANIFEST_FILE)),
        bytes(&data("whole").join(MANIFEST_FILE))
    );
}
