//! The sweep-file and results parsers never panic on any JSON value (issue 11, item 5: the
//! CI side of the fuzzing in `fuzz/`, see docs/fuzzing.md). Arbitrary `serde_json::Value`
//! trees are mixed into the smoke sweep (base inline) for `SweepSpec::from_json_str` +
//! `check`, and into result records for `read_results` + `merge`. Sweep-file errors name a
//! path.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::prelude::*;
use serde_json::{Map, Value, json};
use synctrack_sweep::{
    Base, MANIFEST_FILE, RESULTS_FILE, SweepError, SweepSpec, merge, read_results,
};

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

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        (-3i64..20).prop_map(Value::from),
        prop_oneof![
            Just(0u64),
            Just(u64::MAX),
            Just(1 << 30),
            Just((1 << 24) + 1),
            Just(100_001)
        ]
        .prop_map(Value::from),
        Just(json!(i64::MIN)),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1e-300),
            Just(1e300),
            Just(-1.0),
            Just(0.5),
            Just(f64::MAX),
            -1e3f64..1e3,
        ]
        .prop_map(Value::from),
        prop::sample::select(KEYS).prop_map(Value::from),
        ".{0,8}".prop_map(Value::from),
    ]
}

fn arbitrary_value() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop_oneof![prop::sample::select(KEYS).prop_map(String::from), ".{0,6}"],
                    inner
                ),
                0..6
            )
            .prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Every path (as a list of steps) of a value, the root included.
fn paths(v: &Value, here: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, child) in m {
                here.push(Step::Key(k.clone()));
                paths(child, here, out);
                here.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                here.push(Step::Index(i));
                paths(child, here, out);
                here.pop();
            }
        }
        _ => {}
    }
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn at<'a>(v: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(v, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the field at path number `n` (mod the number of paths).
    Replace(usize, Value),
    /// Add `key: value` to the object at path number `n`, if it is an object.
    Insert(usize, String, Value),
    /// Remove the field at path number `n`.
    Remove(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), arbitrary_value()).prop_map(|(n, v)| Mutation::Replace(n, v)),
        2 => (any::<usize>(), prop::sample::select(KEYS), arbitrary_value())
            .prop_map(|(n, k, v)| Mutation::Insert(n, k.to_owned(), v)),
        1 => any::<usize>().prop_map(Mutation::Remove),
    ]
}

fn apply(doc: &mut Value, m: &Mutation) {
    let mut all = Vec::new();
    paths(doc, &mut Vec::new(), &mut all);
    match m {
        Mutation::Replace(n, v) => *at(doc, &all[n % all.len()]) = v.clone(),
        Mutation::Insert(n, k, v) => {
            if let Value::Object(map) = at(doc, &all[n % all.len()]) {
                map.insert(k.clone(), v.clone());
            }
        }
        Mutation::Remove(n) => {
            let path = &all[n % all.len()];
            if let Some((last, parent)) = path.split_last() {
                match (at(doc, parent), last) {
                    (Value::Object(map), Step::Key(k)) => {
                        map.remove(k);
                    }
                    (Value::Array(a), Step::Index(i)) => {
                        a.remove(*i);
                    }
                    _ => {}
                }
            }
        }
    }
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
        mutations in prop::collection::vec(mutation(), 1..4)
    ) {
        let mut doc = smoke_sweep();
        for m in &mutations {
            apply(&mut doc, m);
        }
        check_sweep(&doc);
    }

    #[test]
    fn arbitrary_sweep_documents_never_panic(doc in arbitrary_value()) {
        check_sweep(&doc);
    }

    #[test]
    fn results_with_arbitrary_records_never_panic(
        picks in prop::collection::vec((0usize..12, prop::option::weighted(0.3, mutation())), 0..6),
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
