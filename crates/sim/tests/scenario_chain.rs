//! The `chain` plant through a scenario file: with the paper's law reduced to its linear part
//! (`no_nn`, γ1 → 0 so φ̂ ≈ 0) and the leader at rest, the sampled closed loop of six double
//! integrators with drift and gain on the paper's graph has a closed form
//! (`synctrack_testkit::sampled_consensus_loop`), which the run must match to rounding. The
//! shipped `scenarios/chain.json` (the full NN law, a moving leader) tracks.

use std::path::Path;

use serde_json::{Value, json};
use synctrack_sim::comm::Topology;
use synctrack_sim::scenario::Scenario;
use synctrack_testkit::sampled_consensus_loop;

fn chain_file() -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/chain.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_linear_chain_loop_matches_its_closed_form() {
    let mut v = chain_file();
    let c = 1.25;
    v["horizon"] = json!(3.0);
    v["record"] = json!({ "every": 1 });
    v["reference"]["h_ref"] = json!({ "offset": c });
    v["reference"]["initial_state"] = json!([c, 0.0]);
    v["controller"]["law"] = json!("no_nn");
    v["controller"]["gamma1"] = json!(1e-300);
    let s = Scenario::from_value(v.clone(), "chain.json").unwrap();
    let out = s.run(&mut []).unwrap();
    assert!(out.error.is_none());
    // The shipped drift and gain, and the law's λ and k.
    let p = &v["plant"]["params"];
    let (b0, g0) = (p["b0"].as_f64().unwrap(), p["g0"].as_f64().unwrap());
    let (lambda, k) = (
        v["controller"]["lambda"][0].as_f64().unwrap(),
        v["controller"]["k"].as_f64().unwrap(),
    );
    let x0: Vec<[f64; 2]> = s.initial_states().iter().map(|x| [x[0], x[1]]).collect();
    let topo = Topology::from_graph(s.graph());
    let steps = s.setup().last_sample() as usize;
    let exact = sampled_consensus_loop(&topo, &x0, (b0, g0), (lambda, k), c, 1e-3, steps);
    let mut worst = 0.0f64;
    for (kk, row) in exact.iter().enumerate() {
        assert_eq!(out.trace.y_d[kk], c, "the leader rests");
        for (i, y) in row.iter().enumerate() {
            worst = worst.max((out.trace.agents[i].y[kk] - y).abs());
        }
    }
    assert!(worst < 1e-11, "largest difference {worst:e}");
    // And the steady state: follower 1 hears only the leader, so it settles where the input
    // cancels the drift, k λ (y − c) = b0 / g0 (the poles of p² + g0 k p + g0 k λ are
    // −2.8 and −7.2, so 3 s is nine time constants).
    let settled = out.trace.agents[0].y[steps] - c;
    let expected = b0 / (g0 * k * lambda);
    assert!((settled - expected).abs() < 1e-3, "{settled} vs {expected}");
}

#[test]
fn the_shipped_chain_scenario_tracks_a_moving_leader() {
    let s = Scenario::from_value(chain_file(), "chain.json").unwrap();
    let out = s.run(&mut []).unwrap();
    assert!(out.error.is_none());
    let summary = s.summary(&out);
    assert_eq!(summary.status, "ok");
    // The NN law on the chain: every follower within 5 mm of y_d after 5 s, no saturation.
    assert!(
        summary.tracking.max_abs_error < 5e-3,
        "{}",
        summary.tracking.max_abs_error
    );
    assert_eq!(summary.control.saturated_fraction, 0.0);
    // No internal state: no eta columns, and the internal range is empty (null).
    assert_eq!(out.trace.internal_dim(), 0);
    assert!(summary.internal.min.is_infinite());
}

#[test]
fn the_quadrotor_scenario_tracks_with_the_automatic_normal_form() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/quadrotor.json");
    let s = Scenario::load(&path).unwrap();
    assert_eq!(
        (s.plants().relative_degree(), s.plants().control_direction()),
        (3, 1.0)
    );
    let out = s.run(&mut []).unwrap();
    let summary = s.summary(&out);
    assert_eq!(summary.status, "ok");
    assert!(
        summary.tracking.max_abs_error < 5e-3,
        "{}",
        summary.tracking.max_abs_error
    );
    assert!(summary.control.max_abs_u < 50.0, "never saturated");
}
