//! Graph files and graph sources: `Graph::from_json_str`, `GraphSource::from_json_str` +
//! `build()`, and the Theorem 1 certificate on small graphs.
#![no_main]

use libfuzzer_sys::fuzz_target;
use synctrack_graph::{Graph, GraphSource};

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
    if let Ok(g) = Graph::from_json_str(text) {
        exercise(&g);
    }
    if let Ok(value) = serde_json::from_str::<serde_json::Value>(text) {
        if common::too_big(&value) {
            return;
        }
    }
    if let Ok(src) = GraphSource::from_json_str(text) {
        if let Ok(g) = src.build() {
            exercise(&g);
        }
    }
});
