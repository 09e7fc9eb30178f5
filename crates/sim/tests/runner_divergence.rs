//! Divergence detection: a state that leaves its envelope (or stops being finite) stops the
//! run with the time and agent of the first bad sample, and what was recorded is kept.

mod common;

use common::*;
use synctrack_sim::comm::CommModel;
use synctrack_sim::observe::TraceRecorder;
use synctrack_sim::{NoDisturbance, RunConfig, Runner, SimError, Team};

/// Three double integrators from rest with constant inputs 0.5, 1, −0.2 (gains 0, so
/// u = bias + y_r''; the reference has y_r'' = 0 for the parabola with c = 0).
fn team() -> Team<ChainOfIntegrators, LinearLaw> {
    let laws = [0.5, 1.0, -0.2]
        .map(|b| LinearLaw::new(vec![0.0, 0.0], b))
        .into();
    Team {
        plants: vec![chain_plant(2, 2.1); 3],
        laws,
        initial_states: vec![vec![0.0, 0.0]; 3],
    }
}

#[test]
fn leaving_the_envelope_names_the_first_time_and_agent_and_keeps_the_rows() {
    // With all followers hearing the leader (y_d'' = 0), y_i(t) = b_i t²/2 exactly under RK4.
    // Bound |y| ≤ 2.1: follower 2 (b = 1) crosses first, between t = 2.0 (y = 2.0) and
    // t = 2.1 (y = 2.205); follower 1 only at t ≈ 2.9.
    let topo =
        synctrack_sim::comm::Topology::from_edges(3, &[(0, 1, 1.0), (0, 2, 1.0), (0, 3, 1.0)])
            .unwrap();
    let cfg = RunConfig::new(0.1, 100);
    let mut rec = TraceRecorder::new(1, vec![1, 2, 3], 3, 0, vec![]).unwrap();
    let runner = Runner::new(
        team(),
        Box::new(Parabola(0.0, 0.0, 0.0)),
        vec![],
        CommModel::ideal(topo),
        NoDisturbance,
        cfg,
    )
    .unwrap();
    let stopped = runner.run(&mut [&mut rec]).unwrap_err();
    assert_eq!(
        stopped.stats.agent_steps,
        21 * 3,
        "the counts stop with the run"
    );
    let err = stopped.error;
    let SimError::Diverged(d) = err else {
        panic!("{err}")
    };
    assert_eq!((d.k, d.agent), (21, 2));
    assert!((d.t - 2.1).abs() < 1e-12);
    assert!(d.reason.contains("|y| = 2.2"), "{}", d.reason);
    let trace = rec.into_trace();
    assert_eq!(trace.len(), 21, "samples 0..=20 were recorded");
    assert!((trace.agents[1].y[20] - 2.0).abs() < 1e-12);
    let msg = SimError::Diverged(d).to_string();
    assert!(msg.contains("t = 2.1") && msg.contains("agent 2"), "{msg}");
}

#[test]
fn a_non_finite_state_is_divergence_even_without_bounds() {
    // u = NaN from the start (bias NaN) makes follower 3's state NaN after the first period.
    let mut t = team();
    t.laws[2].bias = f64::NAN;
    let topo =
        synctrack_sim::comm::Topology::from_edges(3, &[(0, 1, 1.0), (0, 2, 1.0), (0, 3, 1.0)])
            .unwrap();
    let runner = Runner::new(
        t,
        Box::new(Parabola(0.0, 0.0, 0.0)),
        vec![],
        CommModel::ideal(topo),
        NoDisturbance,
        RunConfig::new(0.1, 10),
    )
    .unwrap();
    let SimError::Diverged(d) = runner.run(&mut []).unwrap_err().error else {
        panic!()
    };
    assert_eq!((d.k, d.agent), (1, 3));
}

#[test]
fn an_initial_state_outside_the_envelope_fails_at_time_zero() {
    let mut t = team();
    t.initial_states[0] = vec![5.0, 0.0];
    let cfg = RunConfig::new(0.1, 10);
    let topo =
        synctrack_sim::comm::Topology::from_edges(3, &[(0, 1, 1.0), (0, 2, 1.0), (0, 3, 1.0)])
            .unwrap();
    let runner = Runner::new(
        t,
        Box::new(Parabola(0.0, 0.0, 0.0)),
        vec![],
        CommModel::ideal(topo),
        NoDisturbance,
        cfg,
    )
    .unwrap();
    let SimError::Diverged(d) = runner.run(&mut []).unwrap_err().error else {
        panic!()
    };
    assert_eq!((d.t, d.agent), (0.0, 1));
}
