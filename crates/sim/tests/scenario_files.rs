//! Every scenario file in `scenarios/` parses and validates, with the numbers its
//! description promises (team size, graph properties, communication options).

use std::path::Path;

use synctrack_sim::scenario::{LawTeam, Scenario};

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    Scenario::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn the_paper_scenario_is_field_for_field_the_note() {
    let s = load("paper.json");
    let setup = s.setup();
    assert_eq!(
        (s.followers(), s.sample_period(), setup.last_sample()),
        (6, 1e-3, 40_000)
    );
    assert_eq!((setup.record_every(), setup.record_agents().len()), (10, 6));
    let edges: Vec<(usize, usize)> = s.graph().edges().iter().map(|e| (e.from, e.to)).collect();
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
    assert_eq!(s.initial_states()[5], vec![7.4, 0.0, 95.4, 0.21, 0.0]);
    assert_eq!(setup.reference_state(), &[5.5, 0.0, 0.0, 0.0]);
    assert_eq!(setup.reference().dc_gain(), 1.0);
    let c = &s.spec().controller;
    assert_eq!(c.law, "sync");
    let num = |k: &str| c.params[k].as_f64().unwrap();
    assert_eq!(
        (num("k"), num("gamma2"), num("sigma2"), num("u_max")),
        (3.0, 100.0, 0.01, 400.0)
    );
    let lambda: Vec<f64> = serde_json::from_value(c.params["lambda"].clone()).unwrap();
    assert_eq!(lambda, vec![64.0, 48.0, 12.0]);
    // The validated law: saturation, reference, diagnostics and network size.
    assert_eq!(s.law().input_limit(), Some(400.0));
    assert_eq!(s.law().diagnostic_names(), ["theta_norm", "phi_hat"]);
    assert_eq!(s.plants().control_direction(), -1.0);
    let LawTeam::Paper(laws) = s.law().team(1) else {
        panic!("the paper's law runs monomorphised")
    };
    use synctrack_control::{ControlLaw, ReferenceMode};
    use synctrack_nn::Approximator;
    let nn = laws[0].approximator();
    assert_eq!((nn.input_dim(), nn.num_basis()), (10, 40));
    assert_eq!(laws[0].reference_mode(), ReferenceMode::Neighbours);
    assert!(setup.noise().is_none() && setup.disturbances().is_none());
    assert!(s.warnings().is_empty());
    assert!(setup.topology()[0].spanning_tree);
}

#[test]
fn the_variants_load_with_their_options() {
    let d = load("disturbed.json");
    assert!(d.setup().disturbances().is_some());
    let x = &d.initial_states()[0];
    assert_ne!(
        d.plants().normal_form(0, x),
        d.plants().normal_form(1, x),
        "per-agent uncertainty gives different airframes"
    );
    let l = load("delay.json");
    let comm = l.setup().comm();
    assert!(comm.loss().is_some() && comm.max_delay() == 10);
    let w = load("switching.json");
    let phases = w.setup().comm().phases();
    assert_eq!(
        phases.iter().map(|p| p.start).collect::<Vec<_>>(),
        vec![0, 10_000, 20_000, 30_000]
    );
    assert!(w.setup().topology().iter().all(|t| t.spanning_tree));
}

#[test]
fn the_swarm_has_ten_thousand_followers_on_a_sparse_rooted_graph() {
    let s = load("swarm-10k.json");
    assert_eq!(s.followers(), 10_000);
    let mean_in_degree = s.graph().edges().len() as f64 / 10_000.0;
    assert!(mean_in_degree <= 3.0, "{mean_in_degree}");
    assert!(s.setup().topology()[0].spanning_tree);
    assert!(s.horizon() >= 10.0);
    assert!(s.setup().record_agents().len() < 10);
}
