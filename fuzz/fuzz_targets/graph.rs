//! Graph files and graph sources: `Graph::from_json_str`, `GraphSource::from_json_str` +
//! `build()`, and the Theorem 1 certificate on small graphs.
#![no_main]

use libfuzzer_sys::fuzz_target;
use synctrack_graph::{Graph, GraphSource, GraphSpec};

#[path = "common.rs"]
mod common;

/// The certificate is dense O(N^3) work; keep it cheap.
const CERTIFY_MAX_FOLLOWERS: usize = 64;

fn exercise(g: &Graph) {
    let _ = g.reachability();
    let _ = g.to_spec();
    if g.followers() <= CERTIFY_MAX_FOLLOWERS {
        let c = g.certificate();
        let _ = c.holds();
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Up to `MAX_FOLLOWERS` (2^24) followers are legitimate and cost O(N) time and memory
    // (the 36-byte `{"followers": 16777216, "edges": []}` asks for 16.7M rows; validating and
    // analysing it took over 10 s here under ASan on a loaded 2-core machine, a libFuzzer
    // timeout): only parse those, and validate, analyse and generate teams within the caps.
    if serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| common::too_big(&v)) {
        let _ = GraphSpec::from_json_str(text);
        return;
    }
    if let Ok(g) = Graph::from_json_str(text) {
        exercise(&g);
    }
    if let Ok(src) = GraphSource::from_json_str(text) {
        if let Ok(g) = src.build() {
            exercise(&g);
        }
    }
});
