//! Sweep files become the right runs: grid products, seeded draws, replicates, stable ids,
//! and errors that name the field.

use std::collections::{BTreeMap, HashSet};
use std::path::Path;

use proptest::prelude::*;
use serde_json::{Value, json};
use synctrack_sweep::{Shard, Sweep, SweepError, SweepSpec};

fn base() -> Value {
    json!({
        "seed": 0,
        "sample_period": 0.001,
        "controller": {"k": 3.0, "lambda": [64.0, 48.0, 12.0]},
        "graph": {"generator": {"kind": "chain", "seed": 1}}
    })
}

fn sweep(axes: Value, replicates: Option<Value>) -> Result<Sweep, SweepError> {
    let mut spec = json!({"base": base(), "axes": axes});
    if let Some(r) = replicates {
        spec["replicates"] = r;
    }
    SweepSpec::from_json_str(&spec.to_string(), "t.json")?.check(Path::new("."), "t.json")
}

fn spec_error(result: Result<Sweep, SweepError>) -> (String, String) {
    match result {
        Err(SweepError::Spec { path, reason, .. }) => (path, reason),
        other => panic!("expected a spec error, got {other:?}"),
    }
}

#[test]
fn grid_is_the_product_first_axis_slowest() {
    let s = sweep(
        json!([
            {"path": "controller.k", "values": [1.0, 2.0, 3.0]},
            {"path": "sample_period", "values": [0.001, 0.002, 0.005, 0.01]}
        ]),
        Some(json!({"count": 2, "first": 10})),
    )
    .unwrap();
    assert_eq!(s.runs().len(), 3 * 4 * 2);
    let triples: Vec<(f64, f64, u64)> = s
        .runs()
        .iter()
        .map(|r| {
            let p = r.params();
            (
                p["controller.k"].as_f64().unwrap(),
                p["sample_period"].as_f64().unwrap(),
                p["seed"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(triples[0], (1.0, 0.001, 10));
    assert_eq!(triples[1], (1.0, 0.001, 11));
    assert_eq!(triples[2], (1.0, 0.002, 10));
    assert_eq!(triples[23], (3.0, 0.01, 11));
    let distinct: HashSet<String> = triples.iter().map(|t| format!("{t:?}")).collect();
    assert_eq!(distinct.len(), 24);
}

#[test]
fn scenario_carries_the_assignments_and_nothing_else_changes() {
    let s = sweep(
        json!([{"path": "controller.lambda.1", "values": [40.0]}, {"path": "graph.generator.seed", "values": [7]}]),
        None,
    )
    .unwrap();
    let mut expected = base();
    expected["controller"]["lambda"][1] = json!(40.0);
    expected["graph"]["generator"]["seed"] = json!(7);
    assert_eq!(s.runs()[0].scenario(), expected);
}

#[test]
fn ids_do_not_depend_on_axis_order() {
    let a = sweep(
        json!([{"path": "controller.k", "values": [1.0, 2.0]}, {"path": "sample_period", "values": [0.001, 0.002]}]),
        None,
    )
    .unwrap();
    let b = sweep(
        json!([{"path": "sample_period", "values": [0.002, 0.001]}, {"path": "controller.k", "values": [2.0, 1.0]}]),
        None,
    )
    .unwrap();
    let by_params = |s: &Sweep| -> BTreeMap<String, String> {
        s.runs()
            .iter()
            .map(|r| (r.params_text(), r.id().to_owned()))
            .collect()
    };
    assert_eq!(by_params(&a), by_params(&b));
    assert_eq!(a.fingerprint(), b.fingerprint());
    // The ids of different parameters differ.
    let ids: HashSet<&str> = a.runs().iter().map(|r| r.id()).collect();
    assert_eq!(ids.len(), 4);
}

#[test]
fn fingerprint_changes_with_the_base() {
    let axes = json!([{"path": "controller.k", "values": [1.0, 2.0]}]);
    let a = sweep(axes.clone(), None).unwrap();
    let mut spec = json!({"base": base(), "axes": axes});
    spec["base"]["controller"]["lambda"][0] = json!(65.0);
    let b = SweepSpec::from_json_str(&spec.to_string(), "t")
        .unwrap()
        .check(Path::new("."), "t")
        .unwrap();
    assert_eq!(a.runs()[0].id(), b.runs()[0].id());
    assert_ne!(a.fingerprint(), b.fingerprint());
}

#[test]
fn draws_are_deterministic_and_in_bounds() {
    let axes = json!([{"path": "controller.k", "draws": {"count": 25, "lo": 0.5, "hi": 20.0, "scale": "log", "seed": 42}}]);
    let a = sweep(axes.clone(), None).unwrap();
    let b = sweep(axes, None).unwrap();
    let ks = |s: &Sweep| -> Vec<f64> {
        s.runs()
            .iter()
            .map(|r| r.params()["controller.k"].as_f64().unwrap())
            .collect()
    };
    assert_eq!(ks(&a), ks(&b));
    assert_eq!(ks(&a).len(), 25);
    assert!(ks(&a).iter().all(|k| (0.5..=20.0).contains(k)));
}

#[test]
fn a_path_missing_from_the_base_names_the_axis_and_is_not_created() {
    let (path, reason) = spec_error(sweep(
        json!([{"path": "controller.k", "values": [1.0]}, {"path": "disturbance.amplitude", "values": [0.1]}]),
        None,
    ));
    assert_eq!(path, "axes[1].path");
    assert!(
        reason.contains("`disturbance.amplitude` does not exist"),
        "{reason}"
    );
}

#[test]
fn set_may_add_a_field_that_an_axis_then_varies() {
    let spec = json!({
        "base": base(),
        "set": {"disturbance": {"amplitude": 0.0, "frequency": 1.0}},
        "axes": [{"path": "disturbance.amplitude", "values": [0.1, 0.2]}]
    });
    let s = SweepSpec::from_json_str(&spec.to_string(), "t")
        .unwrap()
        .check(Path::new("."), "t")
        .unwrap();
    assert_eq!(
        s.runs()[1].scenario()["disturbance"],
        json!({"amplitude": 0.2, "frequency": 1.0})
    );
    // `set` does not enter the id.
    let plain: std::collections::BTreeMap<String, Value> =
        [("disturbance.amplitude".to_owned(), json!(0.2))].into();
    assert_eq!(s.runs()[1].id(), synctrack_sweep::id::run_id(&plain));
}

#[test]
fn overlapping_and_duplicate_axes_are_errors() {
    let (path, reason) = spec_error(sweep(
        json!([{"path": "controller", "values": [{}]}, {"path": "controller.k", "values": [1.0]}]),
        None,
    ));
    assert_eq!(path, "axes[1].path");
    assert!(reason.contains("overlaps"), "{reason}");
    let (path, _) = spec_error(sweep(
        json!([{"path": "controller.k", "values": [1.0, 2.0, 1.0]}]),
        None,
    ));
    assert_eq!(path, "axes[0].values[2]");
    let (path, _) = spec_error(sweep(
        json!([{"path": "seed", "values": [1, 2]}]),
        Some(json!({"count": 2})),
    ));
    assert_eq!(path, "replicates.path");
}

#[test]
fn an_axis_needs_exactly_one_of_values_and_draws() {
    let (path, reason) = spec_error(sweep(json!([{"path": "controller.k"}]), None));
    assert_eq!(path, "axes[0]");
    assert!(reason.contains("values"), "{reason}");
    let (path, _) = spec_error(sweep(
        json!([{"path": "controller.k", "values": [1.0], "draws": {"count": 1, "lo": 0, "hi": 1, "seed": 0}}]),
        None,
    ));
    assert_eq!(path, "axes[0]");
    let (path, _) = spec_error(sweep(
        json!([{"path": "controller.k", "draws": {"count": 3, "lo": 2, "hi": 1, "seed": 0}}]),
        None,
    ));
    assert_eq!(path, "axes[0].draws.hi");
}

#[test]
fn base_file_is_found_next_to_the_sweep_file_and_a_missing_one_is_named() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("expand_base_file");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sweeps")).unwrap();
    std::fs::write(dir.join("scenario.json"), base().to_string()).unwrap();
    let file = dir.join("sweeps/s.json");
    std::fs::write(
        &file,
        r#"{"base": "../scenario.json", "axes": [{"path": "controller.k", "values": [5.0]}]}"#,
    )
    .unwrap();
    let s = Sweep::from_file(&file).unwrap();
    assert_eq!(s.runs()[0].scenario()["controller"]["k"], json!(5.0));
    std::fs::write(&file, r#"{"base": "../nope.json", "axes": []}"#).unwrap();
    match Sweep::from_file(&file) {
        Err(SweepError::Spec {
            file: f,
            path,
            reason,
        }) => {
            assert!(f.ends_with("s.json"), "{f}");
            assert_eq!(path, "base");
            assert!(reason.contains("nope.json"), "{reason}");
        }
        other => panic!("expected a spec error, got {other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]
    #[test]
    fn shards_of_a_sweep_partition_its_runs(na in 1usize..8, nb in 1usize..8, reps in 1usize..4, n in 1u32..9) {
        let s = sweep(
            json!([
                {"path": "controller.k", "values": (0..na).map(|i| i as f64 + 0.5).collect::<Vec<_>>()},
                {"path": "graph.generator.seed", "values": (0..nb).collect::<Vec<_>>()}
            ]),
            Some(json!({"count": reps})),
        ).unwrap();
        // The same runs with the axes in the other order: the same ids, so the same shards.
        let swapped = sweep(
            json!([
                {"path": "graph.generator.seed", "values": (0..nb).rev().collect::<Vec<_>>()},
                {"path": "controller.k", "values": (0..na).map(|i| i as f64 + 0.5).collect::<Vec<_>>()}
            ]),
            Some(json!({"count": reps})),
        ).unwrap();
        let mut seen: Vec<&str> = Vec::new();
        let mut sizes = Vec::new();
        for k in 1..=n {
            let shard = Shard::new(k, n).unwrap();
            let ids: Vec<&str> = s.shard_runs(shard).map(|r| r.id()).collect();
            let mut again: Vec<&str> = swapped.shard_runs(shard).map(|r| r.id()).collect();
            again.sort_unstable();
            let mut sorted = ids.clone();
            sorted.sort_unstable();
            prop_assert_eq!(sorted, again, "shard {} differs when the axes are swapped", shard);
            // In expansion order.
            let place: Vec<usize> = ids.iter().map(|id| s.runs().iter().position(|r| r.id() == *id).unwrap()).collect();
            prop_assert!(place.windows(2).all(|w| w[0] < w[1]));
            sizes.push(ids.len());
            seen.extend(ids);
        }
        let all: HashSet<&str> = s.runs().iter().map(|r| r.id()).collect();
        prop_assert_eq!(seen.len(), all.len());
        prop_assert_eq!(seen.into_iter().collect::<HashSet<_>>(), all);
        prop_assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "sizes {:?}", sizes);
    }
}
