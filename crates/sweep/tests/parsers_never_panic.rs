//! The sweep-file and results parsers never panic on any JSON value (issue 11, item 5: the
//! CI side of the fuzzing in `fuzz/`, see docs/fuzzing.md). Arbitrary `serde_json::Value`
//! trees are mixed into the smoke sweep (base inline) for `SweepSpec::from_json_str` +
//! `check`, and into result records for `read_results` + `merge`. Sweep-file errors name a
//! path.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use serde_json::Value;
use synctrack_sweep::{
    Base, MANIFEST_FILE, RESULTS_FILE, SweepError, SweepSpec, merge, read_results,
};
use synctrack_testkit::json::{apply, arbitrary_value, mutation};

const MANIFEST: &str = include_str!("data/smoke/whole/sweep.json");
const RESULTS: &str = include_str!("data/smoke/whole/results.jsonl");

const KEYS: &[&str] = &[
    "description",
    "base",
    "set",
    "axes",
    "path",
    "values",
    "draws",
    "count",
    "lo",
    "hi",
    "scale",
    "log",
    "linear",
    "seed",
    "replicates",
    "first",
    "controller",
    "controller.k",
    "sample_period",
    "horizon",
    "run",
    "params",
    "summary",
    "error",
    "timing",
    "wall_s",
    "x",
];

fn smoke_sweep() -> Value {
    let manifest: Value = serde_json::from_str(MANIFEST).unwrap();
    manifest["sweep"].clone()
}

/// At most 10 000 runs: `MAX_RUNS` (10^7) legitimately costs gigabytes (docs/fuzzing.md).
fn planned_runs(spec: &SweepSpec) -> f64 {
    let mut n = 1.0f64;
    for axis in &spec.axes {
        let values = axis.values.as_ref().map_or(0, Vec::len);
        let draws = axis.draws.as_ref().map_or(0, |d| d.count);
        n *= values.max(draws).max(1) as f64;
    }
    if let Some(r) = &spec.replicates {
        n *= r.count.max(1) as f64;
    }
    n
}

fn spec_error_ok(e: &SweepError) {
    match e {
        SweepError::Spec { path, reason, .. } => {
            assert!(!path.is_empty(), "an error without a path: {e}");
            assert!(!reason.is_empty());
        }
        other => panic!("not a sweep-file error: {other}"),
    }
}

fn check_sweep(doc: &Value) {
    let text = doc.to_string();
    match SweepSpec::from_json_str(&text, "proptest.json") {
        Err(e) => spec_error_ok(&e),
        Ok(spec) => {
            if matches!(spec.base, Base::File(_)) || planned_runs(&spec) > 10_000.0 {
                return;
            }
            match spec.check(Path::new("/nonexistent-proptest-dir"), "proptest.json") {
                Err(e) => spec_error_ok(&e),
                Ok(sweep) => {
                    for run in sweep.runs().iter().take(3) {
                        let _ = run.scenario();
                    }
                }
            }
        }
    }
}

fn scratch() -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "synctrack-parsers-never-panic-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(dir.join("in")).unwrap();
    dir
}

/// Results text from records: the smoke records, some replaced by arbitrary values, some
/// cut short, written next to the smoke manifest; then read and merged.
fn check_results(lines: &[Value], cut: Option<usize>) {
    let mut text: String = lines.iter().map(|v| format!("{v}\n")).collect();
    if let Some(c) = cut {
        let mut c = c % (text.len() + 1);
        while !text.is_char_boundary(c) {
            c -= 1;
        }
        text.truncate(c);
    }
    let dir = scratch();
    let input = dir.join("in");
    std::fs::write(input.join(MANIFEST_FILE), MANIFEST).unwrap();
    std::fs::write(input.join(RESULTS_FILE), &text).unwrap();
    match read_results(&input.join(RESULTS_FILE)) {
        Ok(_) => {}
        Err(SweepError::Corrupt { line, .. }) => assert!(line >= 1),
        Err(other) => panic!("not a corrupt-file error: {other}"),
    }
    let _ = merge(std::slice::from_ref(&input), Some(&dir.join("out")));
    std::fs::remove_dir_all(&dir).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn sweeps_with_arbitrary_fields_never_panic(
        mutations in prop::collection::vec(mutation(KEYS), 1..4)
    ) {
        let mut doc = smoke_sweep();
        for m in &mutations {
            apply(&mut doc, m);
        }
        check_sweep(&doc);
    }

    #[test]
    fn arbitrary_sweep_documents_never_panic(doc in arbitrary_value(KEYS)) {
        check_sweep(&doc);
    }

    #[test]
    fn results_with_arbitrary_records_never_panic(
        picks in prop::collection::vec((0usize..12, prop::option::weighted(0.3, mutation(KEYS))), 0..6),
        cut in prop::option::of(any::<usize>()),
    ) {
        let records: Vec<Value> =
            RESULTS.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        let lines: Vec<Value> = picks
            .iter()
            .map(|(i, m)| {
                let mut r = records[i % records.len()].clone();
                if let Some(m) = m {
                    apply(&mut r, m);
                }
                r
            })
            .collect();
        check_results(&lines, cut);
    }
}
