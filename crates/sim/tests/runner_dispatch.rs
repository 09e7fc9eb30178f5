//! The runner's step is compiled twice, plain and for AVX2 + FMA, and chosen at run time; and
//! followers whose plants share lanes are integrated and measured four at a time
//! (`Plant::rhs_lanes`). Every path runs the same operations in the same order (Rust never
//! contracts `a * b + c`), so the paper scenario's trace must be bit-identical whichever ran:
//! its six followers make one lane group of four and one of two (two lanes unused).

use std::path::Path;

use synctrack_sim::scenario::{Scenario, parse_str};

fn paper_trace_bits(horizon: f64) -> Vec<u64> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut spec = parse_str(&text, "paper.json").unwrap();
    spec.horizon = horizon;
    let scenario = Scenario::from_spec(spec, "paper.json").unwrap();
    let out = scenario.run(&mut []).unwrap();
    assert!(out.error.is_none(), "{:?}", out.error);
    let mut bits = Vec::new();
    for a in &out.trace.agents {
        for series in [&a.y, &a.u, &a.s] {
            bits.extend(series.iter().map(|v| v.to_bits()));
        }
    }
    bits
}

#[test]
fn the_plain_step_and_the_avx2_step_in_lane_groups_give_the_same_bits() {
    let dispatched = paper_trace_bits(2.0);
    synctrack_sim::runner::force_portable_step(true);
    let portable = paper_trace_bits(2.0);
    synctrack_sim::runner::force_portable_step(false);
    // 6 agents × 3 series × 201 records (every 10th of 2,000 samples, both ends)
    assert_eq!(dispatched.len(), 6 * 3 * 201);
    // the run moves: a trace that stayed at its initial state would compare equal trivially
    assert_ne!(dispatched[0], dispatched[200]);
    assert!(dispatched == portable, "the two copies of the step differ");
}
