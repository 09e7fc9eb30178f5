//! The scenario parser never panics on any JSON value (issue 11, item 5: the CI side of the
//! fuzzing in `fuzz/`, see docs/fuzzing.md). Arbitrary `serde_json::Value` trees are mixed
//! into the paper scenario: a random field anywhere in it is replaced, a key is added, or the
//! whole document is arbitrary. Every rejection must be a `SimError::Scenario` naming a path.

use proptest::prelude::*;
use serde_json::Value;
use synctrack_sim::SimError;
use synctrack_sim::scenario::Scenario;
use synctrack_testkit::json::{apply, arbitrary_value, mutation, too_big};

const PAPER: &str = include_str!("../../../scenarios/paper.json");

/// Keys a scenario file uses, so arbitrary objects often hit real fields.
const KEYS: &[&str] = &[
    "name",
    "horizon",
    "sample_period",
    "seed",
    "graph",
    "followers",
    "edges",
    "from",
    "to",
    "weight",
    "generator",
    "kind",
    "plant",
    "model",
    "params",
    "initial_states",
    "initial_spread",
    "base",
    "half_width",
    "controller",
    "k",
    "law",
    "communication",
    "delay_samples",
    "link_delays",
    "switching",
    "packet_loss",
    "probability",
    "reference",
    "record",
    "metrics",
    "after",
    "uncertainty",
    "disturbance",
    "x",
];

fn check(doc: Value) {
    if too_big(&doc) {
        return;
    }
    let text = doc.to_string();
    for result in [
        Scenario::from_value(doc, "proptest"),
        Scenario::from_str(&text, "proptest"),
    ] {
        match result {
            Ok(_) => {}
            Err(SimError::Scenario { origin, field }) => {
                assert_eq!(origin, "proptest");
                assert!(!field.path.is_empty(), "an error without a path: {field}");
                assert!(!field.reason.is_empty(), "an error without a reason");
            }
            Err(other) => panic!("not a scenario error: {other}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn paper_scenario_with_arbitrary_fields_never_panics(
        mutations in prop::collection::vec(mutation(KEYS), 1..4)
    ) {
        let mut doc: Value = serde_json::from_str(PAPER).unwrap();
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
