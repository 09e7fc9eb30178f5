//! Inputs found by fuzzing the parsers (docs/fuzzing.md), each kept as a test named after
//! what it found.

use synctrack_sim::SimError;
use synctrack_sim::scenario::Scenario;

/// Found by `parsers_never_panic.rs` (proptest over JSON values): an unknown empty key at the
/// top level was reported with an empty path instead of the root's `.`.
#[test]
fn empty_top_level_key_is_reported_at_the_root() {
    for text in [r#"{"": 1}"#, r#"{"": null, "seed": 0}"#] {
        match Scenario::from_str(text, "f.json") {
            Err(SimError::Scenario { field, .. }) => {
                assert_eq!(field.path, ".", "{field}");
                assert!(field.reason.contains("unknown field ``"), "{field}");
            }
            other => panic!("expected a scenario error, got {other:?}"),
        }
    }
    let value = serde_json::json!({"": [1, 2]});
    match Scenario::from_value(value, "v") {
        Err(SimError::Scenario { field, .. }) => assert_eq!(field.path, "."),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}
