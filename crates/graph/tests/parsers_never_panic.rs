//! The graph parsers never panic on any JSON value (issue 11, item 5: the CI side of the
//! fuzzing in `fuzz/`, see docs/fuzzing.md). Arbitrary `serde_json::Value` trees are mixed
//! into the paper graph and the generator calls: `Graph::from_json_str`,
//! `GraphSource::from_json_str` + `build`, and the certificate of small graphs. Errors with a
//! field path name a non-empty one.

use proptest::prelude::*;
use serde_json::{Value, json};
use synctrack_graph::{Graph, GraphError, GraphSource};
use synctrack_testkit::json::{apply, arbitrary_value, mutation, too_big};

const PAPER: &str = include_str!("../../../scenarios/graphs/paper.json");

const KEYS: &[&str] = &[
    "followers",
    "edges",
    "from",
    "to",
    "weight",
    "generator",
    "kind",
    "chain",
    "star",
    "ring",
    "random-tree",
    "random-digraph",
    "extra_edges",
    "acyclic",
    "weights",
    "lo",
    "hi",
    "mean_in_degree",
    "seed",
    "x",
];

fn documents() -> Vec<Value> {
    vec![
        serde_json::from_str(PAPER).unwrap(),
        json!({"generator": {"kind": "chain", "followers": 3}}),
        json!({"generator": {"kind": "ring", "followers": 4}}),
        json!({"generator": {"kind": "random-tree", "followers": 12, "extra_edges": 4,
                             "acyclic": false, "weights": {"lo": 0.5, "hi": 2.0}, "seed": 1}}),
        json!({"generator": {"kind": "random-digraph", "followers": 9, "mean_in_degree": 2.0,
                             "seed": 2}}),
    ]
}

fn error_ok(e: &GraphError) {
    assert!(!e.to_string().is_empty());
    if let Some(path) = e.field_path() {
        assert!(!path.is_empty(), "an empty field path: {e}");
    }
}

fn use_graph(g: &Graph) {
    let _ = g.reachability();
    if g.followers() <= 64 {
        let _ = g.certificate().holds();
    }
}

fn check(doc: Value) {
    if too_big(&doc) {
        return;
    }
    let text = doc.to_string();
    match Graph::from_json_str(&text) {
        Ok(g) => use_graph(&g),
        Err(e) => error_ok(&e),
    }
    match GraphSource::from_json_str(&text).and_then(|s| s.build()) {
        Ok(g) => use_graph(&g),
        Err(e) => error_ok(&e),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn graphs_with_arbitrary_fields_never_panic(
        which in 0usize..5,
        mutations in prop::collection::vec(mutation(KEYS), 1..4)
    ) {
        let mut doc = documents().swap_remove(which);
        for m in &mutations {
            apply(&mut doc, m);
        }
        check(doc);
    }

    #[test]
    fn arbitrary_documents_never_panic(doc in arbitrary_value(KEYS)) {
        check(doc);
    }
}
