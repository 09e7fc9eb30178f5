//! Scenario parse + validate (never the simulation): `Scenario::from_str` must return
//! `Ok` or `Err` for any text, never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use synctrack_sim::scenario::Scenario;

#[path = "common.rs"]
mod common;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Skip (documented, legitimate) huge teams; invalid JSON still goes through the parser.
    if let Ok(value) = serde_json::from_str::<serde_json::Value>(text) {
        if common::too_big(&value) {
            return;
        }
    }
    if let Ok(scenario) = Scenario::from_str(text, "fuzz") {
        let _ = scenario.graph().certificate();
        let _ = scenario.initial_states().len();
    }
});
