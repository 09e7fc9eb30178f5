//! Shared by the targets: caps on what a small input may legitimately ask to allocate.

use serde_json::Value;

/// The largest team a fuzz input may ask for. Validation legitimately allocates per
/// follower (plants, initial states, the graph's rows), and `graph.followers` /
/// `generator.followers` accept up to `MAX_FOLLOWERS` = 2^24, which costs gigabytes: that is
/// documented, not a bug, so inputs above this cap are skipped. 10 000 is the largest shipped
/// scenario (scenarios/swarm-10k.json).
pub const MAX_FUZZ_FOLLOWERS: u64 = 10_000;

/// The largest number of generated edges (`extra_edges`, `followers * mean_in_degree`).
pub const MAX_FUZZ_EDGES: f64 = 100_000.0;

/// True when some `followers`, `extra_edges` or `mean_in_degree` anywhere in the value asks
/// for more than the caps above.
pub fn too_big(v: &Value) -> bool {
    match v {
        Value::Object(map) => {
            let followers = map.get("followers").and_then(Value::as_f64).unwrap_or(0.0);
            if followers > MAX_FUZZ_FOLLOWERS as f64 {
                return true;
            }
            if let Some(e) = map.get("extra_edges").and_then(Value::as_f64) {
                if e > MAX_FUZZ_EDGES {
                    return true;
                }
            }
            if let Some(d) = map.get("mean_in_degree").and_then(Value::as_f64) {
                if d * followers.max(1.0) > MAX_FUZZ_EDGES {
                    return true;
                }
            }
            map.values().any(too_big)
        }
        Value::Array(items) => items.iter().any(too_big),
        _ => false,
    }
}
