//! Scenario-file form of the network: every bad value is rejected with the field's name.

use synctrack_nn::{Approximator, CentreLayout, NnError, RbfSpec};

fn base() -> RbfSpec {
    RbfSpec {
        inputs: 2,
        nodes: Some(4),
        layout: CentreLayout::halton(),
        width: 1.0,
        offset: Some(vec![0.0, 0.0]),
        scale: Some(vec![1.0, 1.0]),
    }
}

fn field_of(spec: &RbfSpec) -> &'static str {
    match spec.validate() {
        Err(NnError::InvalidParam { field, .. }) => field,
        other => panic!("expected an invalid-parameter error, got {other:?}"),
    }
}

#[test]
fn each_bad_value_names_its_field() {
    let cases: Vec<(RbfSpec, &str)> = vec![
        (
            RbfSpec {
                inputs: 0,
                ..base()
            },
            "inputs",
        ),
        (
            RbfSpec {
                width: 0.0,
                ..base()
            },
            "width",
        ),
        (
            RbfSpec {
                width: f64::NAN,
                ..base()
            },
            "width",
        ),
        (
            RbfSpec {
                width: f64::INFINITY,
                ..base()
            },
            "width",
        ),
        (
            RbfSpec {
                nodes: None,
                ..base()
            },
            "nodes",
        ),
        (
            RbfSpec {
                nodes: Some(0),
                ..base()
            },
            "nodes",
        ),
        (
            RbfSpec {
                nodes: Some(usize::MAX),
                ..base()
            },
            "nodes",
        ),
        (
            RbfSpec {
                offset: Some(vec![0.0]),
                ..base()
            },
            "offset",
        ),
        (
            RbfSpec {
                offset: Some(vec![0.0, f64::NAN]),
                ..base()
            },
            "offset",
        ),
        (
            RbfSpec {
                scale: Some(vec![1.0, 0.0]),
                ..base()
            },
            "scale",
        ),
        (
            RbfSpec {
                scale: Some(vec![-1.0, 1.0]),
                ..base()
            },
            "scale",
        ),
        (
            RbfSpec {
                scale: Some(vec![1e-310, 1.0]),
                width: 1e-10,
                ..base()
            },
            "scale",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Halton { start: u64::MAX },
                ..base()
            },
            "layout.start",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Explicit {
                    centres: vec![vec![0.0, 0.0], vec![1.0]],
                },
                nodes: None,
                ..base()
            },
            "layout.centres",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Explicit {
                    centres: vec![vec![0.0, f64::INFINITY]],
                },
                nodes: None,
                ..base()
            },
            "layout.centres",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Explicit { centres: vec![] },
                nodes: None,
                ..base()
            },
            "layout.centres",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Explicit {
                    centres: vec![vec![0.0, 0.0]],
                },
                nodes: Some(2),
                ..base()
            },
            "nodes",
        ),
        (lattice(vec![0, 0], vec![2, 2]), "layout.dims"),
        (lattice(vec![0, 5], vec![2, 2]), "layout.dims"),
        (lattice(vec![], vec![]), "layout.dims"),
        (lattice(vec![0, 1], vec![2]), "layout.levels"),
        (lattice(vec![0, 1], vec![2, 0]), "layout.levels"),
        (lattice(vec![0, 1], vec![1 << 40, 1 << 40]), "layout.levels"),
        (
            RbfSpec {
                layout: CentreLayout::Lattice {
                    dims: vec![0],
                    levels: vec![4],
                    extent: -1.0,
                },
                ..base()
            },
            "layout.extent",
        ),
        (
            RbfSpec {
                layout: CentreLayout::Uniform {
                    seed: 1,
                    extent: 0.0,
                },
                ..base()
            },
            "layout.extent",
        ),
    ];
    for (spec, field) in cases {
        assert_eq!(field_of(&spec), field, "spec {spec:?}");
    }
}

fn lattice(dims: Vec<usize>, levels: Vec<usize>) -> RbfSpec {
    RbfSpec {
        nodes: None,
        layout: CentreLayout::Lattice {
            dims,
            levels,
            extent: 1.0,
        },
        ..base()
    }
}

#[test]
fn error_message_names_the_field_and_value() {
    let msg = RbfSpec {
        scale: Some(vec![1.0, -3.0]),
        ..base()
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(msg.contains("`scale`") && msg.contains("-3"), "{msg}");
}

#[test]
fn lattice_places_centres_on_the_grid_last_input_fastest() {
    // Inputs 0 and 2 of three; 3 levels in [−1, 1] along input 0, 2 along input 2.
    let spec = RbfSpec {
        inputs: 3,
        nodes: Some(6),
        layout: CentreLayout::Lattice {
            dims: vec![0, 2],
            levels: vec![3, 2],
            extent: 1.0,
        },
        width: 1.0,
        offset: None,
        scale: None,
    };
    let nn = spec.validate().unwrap();
    let want = [
        [-1.0, 0.0, -1.0],
        [-1.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, -1.0],
        [1.0, 0.0, 1.0],
    ];
    for (k, w) in want.iter().enumerate() {
        assert_eq!(nn.centre(k).unwrap(), w, "centre {k}");
    }
    // A single level sits at 0; the extent scales the grid.
    let one = RbfSpec {
        inputs: 1,
        nodes: None,
        layout: CentreLayout::Lattice {
            dims: vec![0],
            levels: vec![1],
            extent: 3.0,
        },
        ..spec.clone()
    };
    assert_eq!(one.validate().unwrap().centres(), &[0.0]);
    let wide = RbfSpec {
        inputs: 1,
        nodes: None,
        layout: CentreLayout::Lattice {
            dims: vec![0],
            levels: vec![3],
            extent: 3.0,
        },
        ..spec
    };
    assert_eq!(wide.validate().unwrap().centres(), &[-3.0, 0.0, 3.0]);
}

#[test]
fn uniform_layout_is_seeded_and_inside_the_box() {
    let spec = |seed| RbfSpec {
        inputs: 3,
        nodes: Some(2000),
        layout: CentreLayout::Uniform { seed, extent: 2.0 },
        width: 1.0,
        offset: None,
        scale: None,
    };
    let a = spec(7).validate().unwrap();
    let b = spec(7).validate().unwrap();
    let c = spec(8).validate().unwrap();
    assert_eq!(a.centres(), b.centres());
    assert_ne!(a.centres(), c.centres());
    assert!(a.centres().iter().all(|&x| (-2.0..2.0).contains(&x)));
    // Mean of 6000 draws from U(−2, 2): standard deviation 2/√3/√6000 ≈ 0.015; 5σ = 0.075.
    let mean = a.centres().iter().sum::<f64>() / 6000.0;
    assert!(mean.abs() < 0.075, "mean {mean}");
}

#[test]
fn json_with_unknown_or_missing_fields_is_rejected() {
    let good = r#"{"inputs": 1, "nodes": 2, "layout": {"kind": "halton"}, "width": 1.0}"#;
    let spec: RbfSpec = serde_json::from_str(good).unwrap();
    let nn = spec.validate().unwrap();
    assert_eq!((nn.input_dim(), nn.num_basis()), (1, 2));
    assert_eq!(nn.offset(), &[0.0]);
    assert_eq!(nn.scale(), &[1.0]);
    for bad in [
        r#"{"inputs": 1, "nodes": 2, "layout": {"kind": "halton"}, "width": 1.0, "widht": 2}"#,
        r#"{"inputs": 1, "nodes": 2, "layout": {"kind": "halton", "seed": 3}, "width": 1.0}"#,
        r#"{"inputs": 1, "nodes": 2, "layout": {"kind": "sobol"}, "width": 1.0}"#,
        r#"{"inputs": 1, "nodes": 2, "layout": {"kind": "halton"}}"#,
    ] {
        assert!(serde_json::from_str::<RbfSpec>(bad).is_err(), "{bad}");
    }
}

#[test]
fn json_schema_lists_the_fields() {
    let schema = serde_json::to_string(&schemars::schema_for!(RbfSpec)).unwrap();
    for field in [
        "inputs", "nodes", "layout", "width", "offset", "scale", "halton", "lattice",
    ] {
        assert!(schema.contains(field), "schema lacks {field}");
    }
}
