//! Seeded generators: the same seed gives the same graph, every random graph has a
//! spanning tree rooted at the leader, and the requested sizes are met exactly.

use synctrack_graph::{GeneratorSpec, GraphError, GraphSource, WeightRange, generate};

#[test]
fn same_seed_same_graph_other_seed_other_graph() {
    let a = generate::random_tree(30, 20, false, None, 5).unwrap();
    let b = generate::random_tree(30, 20, false, None, 5).unwrap();
    let c = generate::random_tree(30, 20, false, None, 6).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn random_tree_has_a_spanning_tree_and_the_requested_edges() {
    for seed in 0..20 {
        let g = generate::random_tree(25, 15, false, None, seed).unwrap();
        assert_eq!(g.edges().len(), 25 + 15);
        assert!(g.reachability().spanning_tree());
    }
}

#[test]
fn acyclic_option_gives_acyclic_graphs_with_cycles_otherwise() {
    let mut saw_cycle = false;
    for seed in 0..20 {
        let dag = generate::random_tree(20, 40, true, None, seed)
            .unwrap()
            .certificate();
        assert!(dag.acyclic && dag.spanning_tree);
        assert_eq!(dag.spectral_radius_a, Some(0.0));
        saw_cycle |= !generate::random_tree(20, 40, false, None, seed)
            .unwrap()
            .certificate()
            .acyclic;
    }
    assert!(saw_cycle);
}

#[test]
fn dense_requests_fill_every_possible_edge() {
    // 4 followers: 16 possible edges into followers, 4 of them in the tree
    let g = generate::random_tree(4, 12, false, None, 1).unwrap();
    assert_eq!(g.edges().len(), 16);
    // acyclic: 4·5/2 = 10 forward pairs
    let g = generate::random_tree(4, 6, true, None, 1).unwrap();
    assert_eq!(g.edges().len(), 10);
    assert!(g.certificate().acyclic);
    let e = generate::random_tree(4, 7, true, None, 1).unwrap_err();
    assert!(
        matches!(
            e,
            GraphError::BadGenerator {
                field: "extra_edges",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn random_digraph_meets_mean_in_degree_for_a_large_swarm() {
    let n = 10_000;
    let g = generate::random_digraph(n, 3.0, None, 42).unwrap();
    assert_eq!(g.edges().len(), 3 * n);
    let c = g.certificate();
    assert!(c.spanning_tree && c.sub_stochastic && c.m_matrix);
    assert!((1..=n).all(|i| g.neighbours().in_degree(i) >= 1));
    let g = generate::random_digraph(7, 2.3, None, 1).unwrap();
    assert_eq!(g.edges().len(), 16, "round(1.3 * 7) = 9 extra edges");
}

#[test]
fn weights_stay_in_range() {
    let w = WeightRange { min: 0.5, max: 2.0 };
    let g = generate::random_digraph(50, 3.0, Some(w), 3).unwrap();
    assert!(g.edges().iter().all(|e| (0.5..=2.0).contains(&e.weight)));
    assert!(g.edges().iter().any(|e| e.weight != g.edges()[0].weight));
}

#[test]
fn bad_generator_parameters_are_errors() {
    assert!(matches!(
        generate::ring(1),
        Err(GraphError::BadGenerator {
            field: "followers",
            ..
        })
    ));
    assert_eq!(generate::chain(0), Err(GraphError::NoFollowers));
    for d in [0.5, 11.0, f64::NAN] {
        let e = generate::random_digraph(10, d, None, 0).unwrap_err();
        assert!(
            matches!(
                e,
                GraphError::BadGenerator {
                    field: "mean_in_degree",
                    ..
                }
            ),
            "{d}"
        );
    }
    let bad = WeightRange { min: 0.0, max: 1.0 };
    let e = generate::random_tree(3, 0, false, Some(bad), 0).unwrap_err();
    assert_eq!(e.field_path().as_deref(), Some("generator.weights"));
}

#[test]
fn generator_source_sets_seed_by_json_path_and_round_trips() {
    let mut v: serde_json::Value = serde_json::json!({
        "generator": {"kind": "random-tree", "followers": 12, "extra_edges": 5, "seed": 1}
    });
    let first = serde_json::from_value::<GraphSource>(v.clone())
        .unwrap()
        .build()
        .unwrap();
    v["generator"]["seed"] = 2.into();
    let src: GraphSource = serde_json::from_value(v).unwrap();
    let second = src.build().unwrap();
    assert_ne!(first, second);
    assert_eq!(
        second,
        generate::random_tree(12, 5, false, None, 2).unwrap()
    );
    let text = serde_json::to_string(&src).unwrap();
    assert_eq!(GraphSource::from_json_str(&text).unwrap(), src);
    assert!(matches!(
        src,
        GraphSource::Generator(GeneratorSpec::RandomTree { seed: 2, .. })
    ));
}

#[test]
fn schema_offers_both_graph_shapes() {
    let schema = serde_json::to_string(&schemars::schema_for!(GraphSource)).unwrap();
    for word in [
        "generator",
        "edges",
        "random-digraph",
        "mean_in_degree",
        "anyOf",
    ] {
        assert!(schema.contains(word), "{word} missing from {schema}");
    }
}
