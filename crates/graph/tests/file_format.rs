//! The graph file format of interfaces.md: every rule is enforced with an error that names
//! the field path and the reason, and good files round-trip.

use synctrack_graph::{Graph, GraphError, GraphSource, GraphSpec};

fn err(text: &str) -> GraphError {
    Graph::from_json_str(text).expect_err("should be rejected")
}

#[test]
fn weight_defaults_to_one_and_spec_round_trips() {
    let text =
        r#"{"followers": 2, "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 2, "weight": 2.5}]}"#;
    let g = Graph::from_json_str(text).unwrap();
    assert_eq!(g.edges()[0].weight, 1.0);
    assert_eq!(g.edges()[1].weight, 2.5);
    let again = serde_json::to_string(&g.to_spec()).unwrap();
    assert_eq!(Graph::from_json_str(&again).unwrap(), g);
}

#[test]
fn malformed_json_reports_line_and_column() {
    let e = err("{\"followers\": 2,\n \"edges\": [ {\"from\": 0, \"to\": 1,, } ]}");
    match &e {
        GraphError::Json { line, column, .. } => assert_eq!((*line, *column), (2, 33)),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("line 2, column 33"), "{e}");
}

#[test]
fn unknown_field_is_named_with_its_path() {
    let e = err(r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "wieght": 2}]}"#);
    let msg = e.to_string();
    assert!(
        msg.starts_with("edges[0].wieght: unknown field `wieght`"),
        "{msg}"
    );
    assert_eq!(e.field_path().as_deref(), Some("edges[0].wieght"));
    let top = err(r#"{"followers": 1, "edges": [], "leader": 0}"#);
    assert!(top.to_string().contains("unknown field `leader`"), "{top}");
}

#[test]
fn missing_field_and_wrong_type_are_rejected() {
    assert!(
        err(r#"{"edges": []}"#)
            .to_string()
            .contains("missing field `followers`")
    );
    let e = err(r#"{"followers": -1, "edges": []}"#);
    assert_eq!(e.field_path().as_deref(), Some("followers"), "{e}");
    assert!(
        err(r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "weight": "1"}]}"#)
            .to_string()
            .starts_with("edges[0].weight: invalid type")
    );
}

#[test]
fn trailing_data_is_rejected() {
    assert!(matches!(
        err(r#"{"followers": 1, "edges": [{"from": 0, "to": 1}]} x"#),
        GraphError::Json { .. }
    ));
}

#[test]
fn zero_followers_is_rejected() {
    assert_eq!(
        err(r#"{"followers": 0, "edges": []}"#),
        GraphError::NoFollowers
    );
}

#[test]
fn self_loop_is_rejected() {
    let e = err(r#"{"followers": 2, "edges": [{"from": 0, "to": 1}, {"from": 2, "to": 2}]}"#);
    assert_eq!(e, GraphError::SelfLoop { index: 1, node: 2 });
    assert!(
        e.to_string().starts_with("edges[1]: self-loop 2 -> 2"),
        "{e}"
    );
}

#[test]
fn duplicate_edge_is_rejected_even_with_another_weight() {
    let e = err(
        r#"{"followers": 1, "edges": [{"from": 0, "to": 1}, {"from": 0, "to": 1, "weight": 3}]}"#,
    );
    assert_eq!(
        e,
        GraphError::DuplicateEdge {
            index: 1,
            first: 0,
            from: 0,
            to: 1
        }
    );
}

#[test]
fn edge_into_leader_is_rejected() {
    let e = err(r#"{"followers": 1, "edges": [{"from": 1, "to": 0}]}"#);
    assert_eq!(e, GraphError::EdgeIntoLeader { index: 0, from: 1 });
    assert_eq!(e.field_path().as_deref(), Some("edges[0].to"));
}

#[test]
fn out_of_range_ids_are_rejected() {
    let e = err(r#"{"followers": 2, "edges": [{"from": 3, "to": 1}]}"#);
    assert_eq!(
        e,
        GraphError::NodeOutOfRange {
            index: 0,
            field: "from",
            node: 3,
            followers: 2
        }
    );
    let e = err(r#"{"followers": 2, "edges": [{"from": 0, "to": 7}]}"#);
    assert_eq!(e.field_path().as_deref(), Some("edges[0].to"));
}

#[test]
fn non_positive_and_non_finite_weights_are_rejected() {
    for w in ["0", "-1", "0.0"] {
        let e = err(&format!(
            r#"{{"followers": 1, "edges": [{{"from": 0, "to": 1, "weight": {w}}}]}}"#
        ));
        assert!(
            matches!(e, GraphError::BadWeight { index: 0, .. }),
            "{w}: {e:?}"
        );
    }
    // JSON has no infinity: an overflowing literal is a parse error, not a panic
    assert!(matches!(
        err(r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "weight": 1e999}]}"#),
        GraphError::Json { .. }
    ));
    // programmatic NaN and infinity
    for w in [f64::NAN, f64::INFINITY] {
        let spec = GraphSpec {
            followers: 1,
            edges: vec![synctrack_graph::EdgeSpec::weighted(0, 1, w)],
        };
        assert!(matches!(spec.validate(), Err(GraphError::BadWeight { .. })));
    }
}

#[test]
fn huge_follower_count_is_an_error_not_an_allocation() {
    let e = err(r#"{"followers": 1000000000000, "edges": []}"#);
    assert!(matches!(e, GraphError::TooManyFollowers { .. }), "{e:?}");
}

#[test]
fn graph_source_accepts_both_shapes_and_rejects_mixtures() {
    let explicit =
        GraphSource::from_json_str(r#"{"followers": 1, "edges": [{"from": 0, "to": 1}]}"#).unwrap();
    assert!(matches!(explicit, GraphSource::Explicit(_)));
    let e = GraphSource::from_json_str(
        r#"{"followers": 3, "generator": {"kind": "chain", "followers": 3}}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("not both"), "{e}");
    let e = GraphSource::from_json_str(
        r#"{"generator": {"kind": "chain", "followers": 3, "seed": 1}}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown field `seed`"), "{e}");
    let e = GraphSource::from_json_str(r#"{"generator": {"kind": "torus", "followers": 3}}"#)
        .unwrap_err();
    assert!(e.to_string().contains("unknown variant `torus`"), "{e}");
    let e =
        GraphSource::from_json_str(r#"{"followers": 1, "edges": [{"from": 0, "to": 1, "w": 1}]}"#)
            .unwrap_err();
    assert_eq!(e.field_path().as_deref(), Some("edges[0].w"), "{e}");
}
