//! Every scenario file in `scenarios/` parses and validates, with the numbers its
//! description promises (team size, graph properties, communication options).

use std::path::Path;

use synctrack_sim::scenario::Scenario;

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_paper_scenario_is_field_for_field_the_note() {
    let s = load("paper.json");
    assert_eq!(
        (s.followers, s.sample_period, s.last_sample),
        (6, 1e-3, 40_000)
    );
    assert_eq!((s.record_every, s.record_agents.len()), (10, 6));
    let edges: Vec<(usize, usize)> = s.graph.edges().iter().map(|e| (e.from, e.to)).collect();
    for e in [
        (0, 1),
        (1, 2),
        (0, 3),
        (2, 3),
        (3, 4),
        (4, 5),
        (5, 6),
        (1, 6),
    ] {
        assert!(edges.contains(&e), "{e:?}");
    }
    assert_eq!(edges.len(), 8);
    assert_eq!(s.initial_states[5], vec![7.4, 0.0, 95.4, 0.21, 0.0]);
    assert_eq!(s.reference_state, vec![5.5, 0.0, 0.0, 0.0]);
    assert_eq!(s.reference.dc_gain(), 1.0);
    let law = s.law.get();
    assert_eq!(
        (
            law.k,
            law.gamma2,
            law.sigma2,
            law.u_max,
            law.control_direction
        ),
        (3.0, 100.0, 0.01, 400.0, -1.0)
    );
    assert_eq!(law.lambda, vec![64.0, 48.0, 12.0]);
    use synctrack_nn::Approximator;
    assert_eq!((s.nn.input_dim(), s.nn.num_basis()), (10, 40));
    assert!(s.noise.is_none() && s.disturbances.is_none() && s.warnings.is_empty());
    assert!(s.topology[0].spanning_tree);
}

#[test]
fn the_variants_load_with_their_options() {
    let d = load("disturbed.json");
    assert!(d.disturbances.is_some());
    assert_ne!(
        d.plants[0], d.plants[1],
        "per-agent uncertainty gives different airframes"
    );
    let l = load("delay.json");
    assert!(l.comm.loss().is_some() && l.comm.max_delay() == 10);
    let w = load("switching.json");
    assert_eq!(
        w.comm.phases().iter().map(|p| p.start).collect::<Vec<_>>(),
        vec![0, 10_000, 20_000, 30_000]
    );
    assert!(w.topology.iter().all(|t| t.spanning_tree));
}

#[test]
fn the_swarm_has_ten_thousand_followers_on_a_sparse_rooted_graph() {
    let s = load("swarm-10k.json");
    assert_eq!(s.followers, 10_000);
    let mean_in_degree = s.graph.edges().len() as f64 / 10_000.0;
    assert!(mean_in_degree <= 3.0, "{mean_in_degree}");
    assert!(s.topology[0].spanning_tree);
    assert!(s.horizon() >= 10.0);
    assert!(s.record_agents.len() < 10);
}
