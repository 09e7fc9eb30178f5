//! The order of operations within a sample (paper-scenario.md), checked on a two-agent
//! chain of double integrators computed by hand: follower 1 hears the leader, follower 2
//! hears follower 1. RK4 is exact here (the state is a polynomial of degree 2 in time).

mod common;

use common::*;
use synctrack_sim::RunConfig;
use synctrack_sim::comm::CommModel;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn first_samples_match_the_hand_computation() {
    let logs = [new_log(), new_log()];
    let team = double_integrator_team(2, Some(&logs));
    let (trace, res) = run_recorded(
        team,
        CommModel::ideal(chain_topology(2)),
        RunConfig::new(0.1, 3),
    );
    res.unwrap();
    let l1 = logs[0].lock().unwrap().clone();
    let l2 = logs[1].lock().unwrap().clone();
    // k = 0: follower 1 sees the leader (1.0, 0.5, 0.2) and x = (0, 0):
    // u1 = 0.2 + 4·1.0 + 4·0.5 = 6.2.
    assert_eq!(l1[0].reference, vec![1.0, 0.5, 0.2]);
    assert!(close(l1[0].u, 6.2));
    // Follower 2 sees follower 1's broadcast (0, 0, b + g·u(t_{−1}) = 0) and x = (0.1, −0.05):
    // u2 = 0 + 4·(−0.1) + 4·(0.05) = −0.2.
    assert_eq!(l2[0].reference, vec![0.0, 0.0, 0.0]);
    assert!(close(l2[0].u, -0.2));
    // k = 1 (t = 0.1): x1 = (6.2·0.01/2, 6.2·0.1) = (0.031, 0.62); its broadcast y'' is
    // b + g·u1(t_0) = 6.2.
    let r = &l2[1].reference;
    assert!(
        close(r[0], 0.031) && close(r[1], 0.62) && close(r[2], 6.2),
        "{r:?}"
    );
    // x2 = (0.1 − 0.005 − 0.001, −0.05 − 0.02) = (0.094, −0.07);
    // u2 = 6.2 + 4·(0.031 − 0.094) + 4·(0.62 + 0.07) = 8.708.
    assert!(close(l2[1].x[0], 0.094) && close(l2[1].x[1], -0.07));
    assert!(close(l2[1].u, 8.708));
    // Follower 1 sees the leader at t = 0.1: (1.051, 0.52, 0.2); u1 = 0.2 + 4.08 − 0.4 = 3.88.
    let r = &l1[1].reference;
    assert!(
        close(r[0], 1.051) && close(r[1], 0.52) && close(r[2], 0.2),
        "{r:?}"
    );
    assert!(close(l1[1].u, 3.88));
    // The trace records u after it is computed and before adaptation: the fixture reports
    // the number of adapt calls so far as its diagnostic `adapted`, which is k at sample k.
    assert_eq!(trace.diagnostic_names, ["adapted"]);
    assert_eq!(trace.agents[1].diagnostics[0], vec![0.0, 1.0, 2.0, 3.0]);
    assert!(close(trace.agents[1].u[1], 8.708));
    assert!(close(trace.y_d[1], 1.051) && close(trace.agents[0].y[1], 0.031));
}

#[test]
fn sample_times_are_k_times_t_not_accumulated() {
    let team = double_integrator_team(1, None);
    let (trace, res) = run_recorded(
        team,
        CommModel::ideal(chain_topology(1)),
        RunConfig::new(0.1, 1000),
    );
    assert_eq!(res.unwrap().t_final, 1000.0 * 0.1);
    assert_eq!(trace.len(), 1001, "samples k = 0..=K are recorded");
    for (k, &t) in trace.t.iter().enumerate() {
        assert_eq!(t, k as f64 * 0.1);
    }
    // Accumulating t += 0.1 drifts away from k·0.1 (so the test can tell the two apart).
    let mut acc = 0.0;
    (0..1000).for_each(|_| acc += 0.1);
    assert_ne!(acc, 1000.0 * 0.1);
}

#[test]
fn a_law_that_asks_for_the_leader_gets_the_leader() {
    let logs = [new_log(), new_log()];
    let mut team = double_integrator_team(2, Some(&logs));
    team.laws = team
        .laws
        .into_iter()
        .map(|l| l.with_mode(ReferenceMode::Leader))
        .collect();
    let cfg = RunConfig::new(0.1, 2);
    run_recorded(team, CommModel::ideal(chain_topology(2)), cfg)
        .1
        .unwrap();
    let l2 = logs[1].lock().unwrap();
    assert_eq!(l2[0].reference, vec![1.0, 0.5, 0.2]);
    assert!(close(l2[1].reference[0], 1.051));
}

fn setup_error(team: Team<ChainOfIntegrators, LinearLaw>) -> String {
    let err = Runner::new(
        team,
        Box::new(Parabola(0.0, 0.0, 0.0)),
        vec![],
        CommModel::ideal(chain_topology(2)),
        NoDisturbance,
        RunConfig::new(0.1, 2),
    )
    .err()
    .expect("the runner must refuse this team");
    err.to_string()
}

#[test]
fn laws_that_disagree_on_their_reference_are_refused() {
    let mut team = double_integrator_team(2, None);
    team.laws[1] = team.laws[1].clone().with_mode(ReferenceMode::Leader);
    let msg = setup_error(team);
    assert!(msg.contains("law 2") && msg.contains("Leader"), "{msg}");
}

#[test]
fn a_law_that_checks_another_internal_dimension_is_refused() {
    let mut team = double_integrator_team(2, None);
    team.laws[0].internal_dim = Some(1);
    let msg = setup_error(team);
    assert!(
        msg.contains("law 1") && msg.contains("dimension 1"),
        "{msg}"
    );
}

/// A law whose diagnostics are given by name.
#[derive(Clone)]
struct Named(Vec<String>);

impl synctrack_control::ControlLaw for Named {
    fn relative_degree(&self) -> usize {
        2
    }
    fn control(
        &mut self,
        _obs: &synctrack_control::Observation<'_>,
    ) -> synctrack_control::ControlOutput {
        synctrack_control::ControlOutput::default()
    }
    fn adapt(&mut self, _dt: f64) {}
    fn diagnostic_names(&self) -> Vec<String> {
        self.0.clone()
    }
}

#[test]
fn diagnostic_names_that_would_break_the_trace_columns_are_refused() {
    let run = |names: &[&str]| {
        let law = Named(names.iter().map(|n| n.to_string()).collect());
        Runner::new(
            Team {
                plants: vec![chain_plant(2, 1e6); 2],
                laws: vec![law; 2],
                initial_states: vec![vec![0.0, 0.0]; 2],
            },
            Box::new(Parabola(0.0, 0.0, 0.0)),
            vec![],
            CommModel::ideal(chain_topology(2)),
            NoDisturbance,
            RunConfig::new(0.1, 2),
        )
        .map(|_| ())
        .map_err(|e| e.to_string())
    };
    assert!(run(&["gain", "k_hat2"]).is_ok());
    for bad in [
        &["y"][..],
        &["eta"],
        &["eta3"],
        &["Gain"],
        &["2x"],
        &["a-b"],
        &[""],
        &["k", "k"],
    ] {
        let msg = run(bad).unwrap_err();
        assert!(msg.contains("diagnostic"), "{bad:?}: {msg}");
    }
}
