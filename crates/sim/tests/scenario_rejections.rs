//! Every rejection of scenario validation, one row each: start from `scenarios/paper.json`
//! (or `scenarios/chain.json` where the chain plant is the subject), apply one edit, validate
//! with `Scenario::from_value`, and expect exactly one `InvalidField` path and a reason that
//! contains a fragment. The last rows are the three kinds of warning.
//!
//! Validation only: nothing here runs a simulation.
//!
//! Non-finite numbers cannot be written in a scenario file (serde_json rejects `1e400` as
//! "number out of range" and a `serde_json::Value` cannot hold NaN or ±inf), so the
//! "must be finite" branches are reached from Rust instead: [`rejects_spec`] edits the parsed
//! `ScenarioSpec` and calls `Scenario::from_spec`. The plant and law sections are raw JSON
//! values inside the spec, so their finiteness checks cannot be reached at all.
//!
//! A row that pins what a user would need where validation does something else is marked
//! `#[ignore = "..."]`, the reason saying what happens instead (none is, at present).

use std::path::Path;

use serde_json::{Value, json};
use synctrack_plant::{DisturbanceSpec, UncertaintySpec};
use synctrack_sim::scenario::spec::{
    InitialSpread, IntegratorMethod, NoiseSpec, PacketLossSpec, SwitchSpec,
};
use synctrack_sim::scenario::{Scenario, ScenarioSpec, parse_value};
use synctrack_sim::{InvalidField, SimError};

const PAPER: &str = "paper.json";
const CHAIN: &str = "chain.json";

fn file(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The validation error of `result`, which must be a scenario error from `origin`.
fn invalid_field(result: Result<Scenario, SimError>, origin: &str) -> InvalidField {
    match result {
        Ok(_) => panic!("accepted, expected a rejection"),
        Err(SimError::Scenario { origin: o, field }) => {
            assert_eq!(o, origin, "origin");
            field
        }
        Err(other) => panic!("not a scenario error: {other:?}"),
    }
}

fn check(field: InvalidField, path: &str, fragment: &str) {
    assert_eq!(field.path, path, "path (reason: {})", field.reason);
    assert!(
        field.reason.contains(fragment),
        "reason of `{path}` lacks {fragment:?}: {}",
        field.reason
    );
}

/// `base` with `edit` applied is rejected at `path` with a reason containing `fragment`.
fn rejects_in(base: &str, edit: impl FnOnce(&mut Value), path: &str, fragment: &str) {
    let mut value = file(base);
    edit(&mut value);
    check(
        invalid_field(Scenario::from_value(value, base), base),
        path,
        fragment,
    );
}

/// `paper.json` with `edit` applied is rejected at `path` with a reason containing `fragment`.
fn rejects(edit: impl FnOnce(&mut Value), path: &str, fragment: &str) {
    rejects_in(PAPER, edit, path, fragment);
}

/// As [`rejects`] on `chain.json`.
fn chain_rejects(edit: impl FnOnce(&mut Value), path: &str, fragment: &str) {
    rejects_in(CHAIN, edit, path, fragment);
}

/// As [`rejects`], editing the parsed spec (for values JSON cannot carry: NaN, ±inf).
fn rejects_spec(edit: impl FnOnce(&mut ScenarioSpec), path: &str, fragment: &str) {
    let mut spec = parse_value(file(PAPER), PAPER).unwrap();
    edit(&mut spec);
    check(
        invalid_field(Scenario::from_spec(spec, PAPER), PAPER),
        path,
        fragment,
    );
}

/// `base` with `edit` applied validates.
fn accepts_in(base: &str, edit: impl FnOnce(&mut Value)) -> Scenario {
    let mut value = file(base);
    edit(&mut value);
    Scenario::from_value(value, base).unwrap_or_else(|e| panic!("rejected: {e}"))
}

/// `base` with `edit` applied validates with a warning containing `fragment`.
fn warns_in(base: &str, edit: impl FnOnce(&mut Value), fragment: &str) {
    let s = accepts_in(base, edit);
    assert!(
        s.warnings().iter().any(|w| w.contains(fragment)),
        "no warning contains {fragment:?}: {:?}",
        s.warnings()
    );
}

/// As [`warns_in`] on `paper.json`.
fn warns(edit: impl FnOnce(&mut Value), fragment: &str) {
    warns_in(PAPER, edit, fragment);
}

// --- edits -------------------------------------------------------------------------------

/// One step of a path: `a.b[2]` is `a`, `b`, `2`.
fn steps(path: &str) -> Vec<String> {
    path.split('.')
        .flat_map(|part| part.split('['))
        .map(|s| s.trim_end_matches(']').to_owned())
        .collect()
}

fn parent<'a>(v: &'a mut Value, path: &str) -> (&'a mut Value, String) {
    let mut steps = steps(path);
    let last = steps.pop().unwrap();
    let mut at = v;
    for s in &steps {
        at = match at {
            Value::Array(a) => &mut a[s.parse::<usize>().unwrap()],
            other => &mut other[s.as_str()],
        };
    }
    (at, last)
}

/// Set (or add) the value at a dotted path (`controller.nn.inputs`, `graph.edges[0].weight`).
fn put(v: &mut Value, path: &str, value: Value) {
    match parent(v, path) {
        (Value::Array(a), i) => a[i.parse::<usize>().unwrap()] = value,
        (Value::Object(m), key) => {
            m.insert(key, value);
        }
        (other, _) => panic!("{path}: parent is {other}"),
    }
}

/// Remove the value at a dotted path (it must exist).
fn cut(v: &mut Value, path: &str) {
    let removed = match parent(v, path) {
        (Value::Array(a), i) => Some(a.remove(i.parse::<usize>().unwrap())),
        (Value::Object(m), key) => m.remove(&key),
        (other, _) => panic!("{path}: parent is {other}"),
    };
    assert!(removed.is_some(), "{path} is not in the file");
}

fn set(path: &'static str, value: Value) -> impl FnOnce(&mut Value) {
    move |v| put(v, path, value)
}

fn remove(path: &'static str) -> impl FnOnce(&mut Value) {
    move |v| cut(v, path)
}

/// The plant becomes `quadrotor_altitude` with `params` (its checks run before any use of
/// the paper's helicopter states).
fn quadrotor(params: Value) -> impl FnOnce(&mut Value) {
    move |v| {
        put(
            v,
            "plant",
            json!({ "model": "quadrotor_altitude", "params": params }),
        )
    }
}

/// The paper's graph as a switch from `t`.
fn switch_to_paper_graph(v: &mut Value, t: f64) -> Value {
    json!({ "from_t": t, "graph": v["graph"].clone() })
}

/// Followers 4 and 5 hear only each other (`scenarios/graphs/no-spanning-tree.json`).
fn no_spanning_tree() -> Value {
    file("graphs/no-spanning-tree.json")
}

// --- the table ---------------------------------------------------------------------------

/// One `#[test]` per row, named by the behaviour it pins.
macro_rules! rows {
    ($($(#[$attr:meta])* $name:ident => $body:expr;)*) => {
        $( $(#[$attr])* #[test] fn $name() { $body; } )*
    };
}

rows! {
    // Baselines: the files the rows start from are valid, and the paper warns about nothing.
    paper_json_validates_without_warnings =>
        assert!(accepts_in(PAPER, |_| {}).warnings().is_empty());
    chain_json_validates_without_warnings =>
        assert!(accepts_in(CHAIN, |_| {}).warnings().is_empty());

    // The broadcast of y^(ρ): `model` or `finite_difference`, nothing else.
    unknown_highest_derivative_source_is_named =>
        rejects(
            set("communication.highest_derivative", json!("guess")),
            "communication.highest_derivative",
            "unknown variant `guess`",
        );
    finite_difference_broadcast_is_accepted_without_warnings =>
        assert!(accepts_in(PAPER, set("communication.highest_derivative", json!("finite_difference")))
            .warnings()
            .is_empty());

    // Parse stage (before validate.rs): unknown fields carry their own path.
    unknown_top_level_field_is_named =>
        rejects(
            set("sampel_period", json!(0.001)),
            "sampel_period",
            "unknown field `sampel_period`",
        );

    // Time grid.
    sample_period_zero_is_not_positive =>
        rejects(set("sample_period", json!(0.0)), "sample_period", "must be positive (got 0)");
    sample_period_negative_is_not_positive =>
        rejects(
            set("sample_period", json!(-0.001)),
            "sample_period",
            "must be positive (got -0.001)",
        );
    sample_period_nan_is_not_finite =>
        rejects_spec(|s| s.sample_period = f64::NAN, "sample_period", "must be finite (got NaN)");
    sample_period_infinite_is_not_finite =>
        rejects_spec(
            |s| s.sample_period = f64::INFINITY,
            "sample_period",
            "must be finite (got inf)",
        );
    sample_period_is_checked_before_horizon =>
        rejects(
            |v| {
                put(v, "sample_period", json!(0.0));
                put(v, "horizon", json!(-1.0))
            },
            "sample_period",
            "must be positive",
        );
    horizon_negative_is_rejected =>
        rejects(set("horizon", json!(-1.0)), "horizon", "must be >= 0 (got -1)");
    horizon_infinite_is_not_finite =>
        rejects_spec(|s| s.horizon = f64::INFINITY, "horizon", "must be finite (got inf)");
    horizon_not_a_whole_number_of_periods =>
        rejects(
            set("horizon", json!(40.0005)),
            "horizon",
            "40.0005 s is not a whole number of sample periods 0.001 s",
        );
    horizon_of_more_than_1e11_samples_is_too_many =>
        rejects(set("horizon", json!(1e9)), "horizon", "1.000e12 samples is too many");

    // Graph: reported at `graph`, the path inside the graph starts the reason.
    graph_edge_weight_zero =>
        rejects(
            set("graph.edges[0].weight", json!(0.0)),
            "graph",
            "edges[0].weight: weight 0 of edge 0 -> 1 must be finite and > 0",
        );
    graph_edge_into_the_leader =>
        rejects(
            set("graph.edges[0]", json!({ "from": 1, "to": 0 })),
            "graph",
            "edges[0].to: edge 1 -> 0 points into the leader",
        );
    graph_self_loop =>
        rejects(
            set("graph.edges[1]", json!({ "from": 2, "to": 2 })),
            "graph",
            "edges[1]: self-loop 2 -> 2",
        );
    graph_duplicate_edge_at_its_second_occurrence =>
        rejects(
            |v| v["graph"]["edges"].as_array_mut().unwrap().push(json!({ "from": 0, "to": 1 })),
            "graph",
            "edges[8]: duplicate edge 0 -> 1 (already given as edges[0])",
        );
    graph_node_out_of_range =>
        rejects(set("graph.edges[0].to", json!(7)), "graph", "edges[0].to: node 7 is out of range");
    graph_without_followers =>
        rejects(
            set("graph.followers", json!(0)),
            "graph",
            "followers: a graph needs at least one follower",
        );
    graph_with_more_than_2_pow_24_followers =>
        rejects(
            set("graph.followers", json!(1u64 << 40)),
            "graph",
            "is more than the supported 16777216",
        );
    graph_with_both_shapes =>
        rejects(
            set("graph.generator", json!({ "kind": "chain", "followers": 6 })),
            "graph",
            "not both",
        );
    graph_without_edges =>
        rejects(remove("graph.edges"), "graph", "missing field `edges`");
    graph_generator_ring_of_one =>
        rejects(
            set("graph", json!({ "generator": { "kind": "ring", "followers": 1 } })),
            "graph",
            "generator.followers: a ring needs at least 2 followers",
        );
    graph_generator_mean_in_degree_below_one =>
        rejects(
            set(
                "graph",
                json!({ "generator": { "kind": "random-digraph", "followers": 6, "mean_in_degree": 0.5, "seed": 1 } }),
            ),
            "graph",
            "generator.mean_in_degree: mean in-degree must lie in [1, followers] = [1, 6] (got 0.5)",
        );

    // Switching schedule.
    switch_at_zero_is_not_after_graph =>
        rejects(
            |v| {
                let s = switch_to_paper_graph(v, 0.0);
                put(v, "communication.switching", json!([s]))
            },
            "communication.switching[0].from_t",
            "0 s must be after the previous switch at 0 s",
        );
    switch_times_must_increase =>
        rejects(
            |v| {
                let (a, b) = (switch_to_paper_graph(v, 2.0), switch_to_paper_graph(v, 1.0));
                put(v, "communication.switching", json!([a, b]))
            },
            "communication.switching[1].from_t",
            "1 s must be after the previous switch at 2 s",
        );
    switch_from_t_nan_is_not_finite =>
        rejects_spec(
            |s| {
                s.communication.switching =
                    vec![SwitchSpec { from_t: f64::NAN, graph: s.graph.clone() }]
            },
            "communication.switching[0].from_t",
            "must be finite (got NaN)",
        );
    switch_graph_with_another_follower_count =>
        rejects(
            set(
                "communication.switching",
                json!([{ "from_t": 1.0, "graph": { "generator": { "kind": "chain", "followers": 5 } } }]),
            ),
            "communication.switching[0].graph",
            "has 5 followers, `graph` has 6",
        );
    switch_graph_is_validated_like_graph =>
        rejects(
            |v| {
                let mut s = switch_to_paper_graph(v, 1.0);
                s["graph"]["edges"][0]["weight"] = json!(-1.0);
                put(v, "communication.switching", json!([s]))
            },
            "communication.switching[0].graph",
            "edges[0].weight: weight -1",
        );
    two_switches_on_one_sample =>
        rejects(
            |v| {
                let (a, b) = (switch_to_paper_graph(v, 1.0001), switch_to_paper_graph(v, 1.0002));
                put(v, "communication.switching", json!([a, b]))
            },
            "communication.switching[1].from_t",
            "two switches fall on the same sample",
        );
    // One switch at 1e-13 s rounds to sample 0, where `graph` starts: the reason names
    // `graph`, not a second switch.
    a_switch_rounding_to_sample_zero_names_graph =>
        rejects(
            |v| {
                let s = switch_to_paper_graph(v, 1e-13);
                put(v, "communication.switching", json!([s]))
            },
            "communication.switching[0].from_t",
            "`graph`",
        );
    // Switches after the horizon are documented as accepted (never active), even at 1e17 s
    // and 2e17 s, where both sample indices saturate at u64::MAX.
    // Both are in the topology report; the run has only `graph`.
    switches_far_after_the_horizon_are_accepted => {
        let s = accepts_in(PAPER, |v| {
            let (a, b) = (switch_to_paper_graph(v, 1e17), switch_to_paper_graph(v, 2e17));
            put(v, "communication.switching", json!([a, b]))
        });
        assert_eq!(s.setup().topology().len(), 3);
        let starts: Vec<u64> = s.setup().comm().phases().iter().map(|p| p.start).collect();
        assert_eq!(starts, [0]);
    };

    // Theorem 1.
    theorem1_violation_is_an_error =>
        rejects(
            set("graph", no_spanning_tree()),
            "graph",
            "Theorem 1's hypothesis fails on [0, 40) s: followers [4, 5] are not reachable from the leader",
        );
    theorem1_violation_of_a_switch_names_the_switch_and_its_span =>
        rejects(
            set(
                "communication.switching",
                json!([{ "from_t": 10.0, "graph": no_spanning_tree() }]),
            ),
            "communication.switching[0].graph",
            "fails on [10, 40) s: followers [4, 5]",
        );
    // A switch after the horizon never becomes active, yet it is checked (as documented),
    // and the reason says when it would start.
    theorem1_violation_of_a_switch_after_the_horizon_is_still_an_error =>
        rejects(
            set(
                "communication.switching",
                json!([{ "from_t": 100.0, "graph": no_spanning_tree() }]),
            ),
            "communication.switching[0].graph",
            "Theorem 1's hypothesis fails from 100 s (after the horizon 40 s)",
        );
    theorem1_warn_still_rejects_a_follower_without_neighbour =>
        rejects(
            |v| {
                put(v, "communication.on_theorem1_violation", json!("warn"));
                put(v, "graph.edges", json!([{ "from": 0, "to": 1 }]))
            },
            "graph",
            "follower 2 has no neighbour on [0, 40) s, so it has no reference",
        );
    on_theorem1_violation_unknown_value =>
        rejects(
            set("communication.on_theorem1_violation", json!("ignore")),
            "communication.on_theorem1_violation",
            "unknown variant `ignore`",
        );

    // Communication: link delays, the delay limit, packet loss.
    link_delay_on_a_link_absent_from_every_topology =>
        rejects(
            set(
                "communication.link_delays",
                json!([{ "from": 0, "to": 1, "samples": 3 }, { "from": 2, "to": 5, "samples": 3 }]),
            ),
            "communication.link_delays[1]",
            "no topology has the link 2 -> 5",
        );
    link_delay_into_the_leader =>
        rejects(
            set("communication.link_delays", json!([{ "from": 1, "to": 0, "samples": 3 }])),
            "communication.link_delays[0]",
            "no topology has the link 1 -> 0",
        );
    link_delay_to_a_node_beyond_the_followers =>
        rejects(
            set("communication.link_delays", json!([{ "from": 1, "to": 7, "samples": 3 }])),
            "communication.link_delays[0]",
            "no topology has the link 1 -> 7",
        );
    link_delay_given_twice_is_rejected =>
        rejects(
            set(
                "communication.link_delays",
                json!([{ "from": 0, "to": 1, "samples": 3 }, { "from": 0, "to": 1, "samples": 5 }]),
            ),
            "communication.link_delays[1]",
            "0 -> 1",
        );
    delay_samples_above_the_limit =>
        rejects(
            set("communication.delay_samples", json!(100_001)),
            "communication.delay_samples",
            "100001 samples is more than the limit 100000",
        );
    link_delay_above_the_limit_names_the_entry =>
        rejects(
            set(
                "communication.link_delays",
                json!([{ "from": 0, "to": 1, "samples": 3 }, { "from": 3, "to": 4, "samples": 100_001 }]),
            ),
            "communication.link_delays[1].samples",
            "more than the limit 100000",
        );
    packet_loss_probability_negative =>
        rejects(
            set("communication.packet_loss", json!({ "probability": -0.1 })),
            "communication.packet_loss.probability",
            "must be in [0, 1) (got -0.1)",
        );
    packet_loss_probability_one =>
        rejects(
            set("communication.packet_loss", json!({ "probability": 1.0 })),
            "communication.packet_loss.probability",
            "must be in [0, 1) (got 1)",
        );
    packet_loss_probability_nan =>
        rejects_spec(
            |s| {
                s.communication.packet_loss =
                    Some(PacketLossSpec { probability: f64::NAN, seed: None })
            },
            "communication.packet_loss.probability",
            "(got NaN)",
        );

    // Plant model (registry).
    plant_model_unknown =>
        rejects(
            set("plant.model", json!("xcell60")),
            "plant.model",
            "unknown plant `xcell60`; known: chain, quadrotor_altitude, xcell50",
        );

    // xcell50 parameters.
    xcell50_unknown_param =>
        rejects(set("plant.params.a15", json!(1.0)), "plant.params.a15", "unknown field `a15`");
    xcell50_unknown_envelope_field =>
        rejects(
            set("plant.params.envelope", json!({ "pitch_mix": 0.1 })),
            "plant.params.envelope.pitch_mix",
            "unknown field `pitch_mix`",
        );
    xcell50_param_of_the_wrong_type =>
        rejects(set("plant.params.k1", json!("0.8")), "plant.params.k1", "invalid type: string");
    xcell50_k1_not_positive =>
        rejects(set("plant.params.k1", json!(-0.8)), "plant.params.k1", "must be > 0 (got -0.8)");
    xcell50_a6_not_positive =>
        rejects(set("plant.params.a6", json!(0.0)), "plant.params.a6", "must be > 0 (got 0)");
    xcell50_rotor_speed_target_not_positive =>
        rejects(
            set("plant.params.rotor_speed_target", json!(0.0)),
            "plant.params.rotor_speed_target",
            "must be > 0 (got 0)",
        );
    xcell50_rotor_speed_target_outside_the_envelope =>
        rejects(
            set("plant.params.rotor_speed_target", json!(250.0)),
            "plant.params.rotor_speed_target",
            "250 is outside the envelope's rotor-speed range (0, 200]",
        );
    xcell50_envelope_bound_not_positive =>
        rejects(
            set("plant.params.envelope", json!({ "vertical_speed_max": 0.0 })),
            "plant.params.envelope.vertical_speed_max",
            "must be > 0 (got 0)",
        );
    xcell50_envelope_altitudes_out_of_order =>
        rejects(
            set("plant.params.envelope", json!({ "altitude_min": 10.0, "altitude_max": 10.0 })),
            "plant.params.envelope.altitude_max",
            "must exceed altitude_min = 10",
        );
    xcell50_envelope_negative_rotor_speed_min =>
        rejects(
            set("plant.params.envelope", json!({ "rotor_speed_min": -1.0 })),
            "plant.params.envelope.rotor_speed_min",
            "must be >= 0 (got -1)",
        );
    xcell50_envelope_rotor_speeds_out_of_order =>
        rejects(
            set("plant.params.envelope", json!({ "rotor_speed_min": 200.0 })),
            "plant.params.envelope.rotor_speed_max",
            "must exceed rotor_speed_min = 200",
        );
    xcell50_envelope_pitches_out_of_order =>
        rejects(
            set("plant.params.envelope", json!({ "pitch_min": 0.6 })),
            "plant.params.envelope.pitch_max",
            "must exceed pitch_min = 0.6",
        );
    xcell50_square_root_undefined_at_pitch_min =>
        rejects(
            set("plant.params.a5", json!(-1e-3)),
            "plant.params.envelope.pitch_min",
            "a5 + a6 * pitch_min",
        );
    xcell50_gain_changes_sign_in_the_pitch_range =>
        rejects(
            set("plant.params.envelope", json!({ "pitch_min": 0.0 })),
            "plant.params.envelope.pitch_min",
            "c'(pitch_min)",
        );
    xcell50_throttle_pitch_outside_the_pitch_range =>
        rejects(
            set("plant.params.throttle_pitch", json!(0.7)),
            "plant.params.throttle_pitch",
            "0.7 rad is outside the envelope's pitch range [0.02, 0.6]",
        );
    xcell50_no_hover_pitch_at_the_target_rotor_speed =>
        rejects(
            set("plant.params.rotor_speed_target", json!(10.0)),
            "plant.params.rotor_speed_target",
            "no hover pitch in [0.02, 0.6] rad at rotor speed 10 rad/s",
        );
    xcell50_no_equilibrium_with_the_throttle_pitch =>
        rejects(
            |v| {
                put(v, "plant.params.a9", json!(-1.0));
                put(v, "plant.params.throttle_pitch", json!(0.3))
            },
            "plant.params.throttle_pitch",
            "no hover equilibrium near rotor speed 95.3567 rad/s",
        );
    xcell50_params_as_an_array_is_rejected =>
        rejects(set("plant.params", json!([-17.0])), "plant.params", "invalid type");

    // Uncertainty (xcell50 only).
    uncertainty_bound_of_one =>
        rejects(
            set("uncertainty", json!({ "bound": 1.0 })),
            "uncertainty.bound",
            "must be in [0, 1) (got 1)",
        );
    uncertainty_bound_negative =>
        rejects(
            set("uncertainty", json!({ "bound": -0.1 })),
            "uncertainty.bound",
            "must be in [0, 1) (got -0.1)",
        );
    uncertainty_bound_nan =>
        rejects_spec(
            |s| s.uncertainty = Some(UncertaintySpec { bound: f64::NAN, seed: None }),
            "uncertainty.bound",
            "(got NaN)",
        );
    uncertainty_unknown_field =>
        rejects(
            set("uncertainty", json!({ "bound": 0.1, "sed": 1 })),
            "uncertainty.sed",
            "unknown field `sed`",
        );
    uncertainty_that_breaks_an_airframe_names_the_agent =>
        rejects(
            set("uncertainty", json!({ "bound": 0.9 })),
            "uncertainty",
            "agent 3 with perturbed parameters: invalid parameter `envelope.pitch_min`",
        );

    // chain parameters (from chain.json).
    chain_order_zero =>
        chain_rejects(
            set("plant.params.order", json!(0)),
            "plant.params.order",
            "must be in 1..=16 (got 0)",
        );
    chain_order_above_16 =>
        chain_rejects(
            set("plant.params.order", json!(17)),
            "plant.params.order",
            "must be in 1..=16 (got 17)",
        );
    chain_drift_of_the_wrong_length =>
        chain_rejects(
            set("plant.params.drift", json!([0.0, 0.0, 0.0])),
            "plant.params.drift",
            "needs 2 entries, one per state (got 3)",
        );
    chain_g0_zero =>
        chain_rejects(
            set("plant.params.g0", json!(0.0)),
            "plant.params.g0",
            "the input gain must be nonzero",
        );
    chain_g0_missing =>
        chain_rejects(remove("plant.params.g0"), "plant.params", "missing field `g0`");
    chain_y_max_zero =>
        chain_rejects(
            set("plant.params.y_max", json!(0.0)),
            "plant.params.y_max",
            "must be > 0 (got 0)",
        );
    chain_y_max_negative =>
        chain_rejects(
            set("plant.params.y_max", json!(-1.0)),
            "plant.params.y_max",
            "must be > 0 (got -1)",
        );
    chain_unknown_param =>
        chain_rejects(
            set("plant.params.throttle_pitch", json!(0.22)),
            "plant.params.throttle_pitch",
            "unknown field `throttle_pitch`, expected one of `order`, `b0`, `drift`, `g0`, `y_max`",
        );
    chain_rejects_uncertainty =>
        chain_rejects(
            set("uncertainty", json!({ "bound": 0.0 })),
            "uncertainty",
            "the `chain` plant has no parameter perturbation model (only `xcell50` has)",
        );
    chain_initial_state_beyond_y_max =>
        chain_rejects(
            set("plant.params.y_max", json!(0.1)),
            "plant.initial_states[0]",
            "follower 1 starts outside the model's envelope: |y| = 0.2 exceeds its bound 0.1",
        );

    // quadrotor_altitude parameters (paper.json with the plant swapped).
    quadrotor_rejects_the_xcell50_throttle_pitch =>
        rejects(
            set("plant.model", json!("quadrotor_altitude")),
            "plant.params.throttle_pitch",
            "unknown field `throttle_pitch`",
        );
    quadrotor_mass_zero =>
        rejects(quadrotor(json!({ "mass": 0.0 })), "plant.params.mass", "must be positive (got 0)");
    quadrotor_mass_negative =>
        rejects(
            quadrotor(json!({ "mass": -1.0 })),
            "plant.params.mass",
            "must be positive (got -1)",
        );
    quadrotor_drag_negative =>
        rejects(quadrotor(json!({ "drag": -0.1 })), "plant.params.drag", "must be >= 0 (got -0.1)");
    quadrotor_min_rotor_speed_above_hover =>
        rejects(
            quadrotor(json!({ "min_rotor_speed": 500.0 })),
            "plant.params.min_rotor_speed",
            "needs 0 < min_rotor_speed < hover_speed",
        );
    quadrotor_min_rotor_speed_zero =>
        rejects(
            quadrotor(json!({ "min_rotor_speed": 0.0 })),
            "plant.params.min_rotor_speed",
            "needs 0 < min_rotor_speed",
        );
    quadrotor_hover_speed_above_max_names_hover_speed =>
        rejects(
            quadrotor(json!({ "hover_speed": 2000.0 })),
            "plant.params.hover_speed",
            "max_rotor_speed",
        );
    // SURPRISE (path): an overflowing thrust coefficient (m·g₀ = 1e310) fails the automatic
    // normal form, reported at `plant.params` without naming a field.
    quadrotor_without_a_relative_degree =>
        rejects(
            quadrotor(json!({ "mass": 1e300, "gravity": 1e10 })),
            "plant.params",
            "no relative degree up to 3 at state [0.0, 0.0, 400.0]",
        );
    quadrotor_rejects_uncertainty =>
        rejects(
            |v| {
                quadrotor(json!({}))(v);
                put(v, "uncertainty", json!({ "bound": 0.1 }))
            },
            "uncertainty",
            "the `quadrotor_altitude` plant has no parameter perturbation model",
        );

    // Initial states.
    initial_states_one_too_few =>
        rejects(
            remove("plant.initial_states[5]"),
            "plant.initial_states",
            "has 5 states for 6 followers",
        );
    initial_state_of_the_wrong_length =>
        rejects(
            set("plant.initial_states[2]", json!([5.9, 0.0])),
            "plant.initial_states[2]",
            "needs 5 finite entries",
        );
    initial_state_not_finite =>
        rejects_spec(
            |s| s.plant.initial_states.as_mut().unwrap()[3][0] = f64::NAN,
            "plant.initial_states[3]",
            "needs 5 finite entries",
        );
    initial_state_outside_the_envelope =>
        rejects(
            set("plant.initial_states[1][2]", json!(0.0)),
            "plant.initial_states[1]",
            "follower 2 starts outside the model's envelope",
        );
    initial_spread_base_of_the_wrong_length =>
        rejects(
            |v| {
                put(v, "plant.initial_states", Value::Null);
                put(
                    v,
                    "plant.initial_spread",
                    json!({ "base": [5.0, 0.0], "half_width": [0.0, 0.0, 0.0, 0.0, 0.0] }),
                )
            },
            "plant.initial_spread.base",
            "needs 5 finite entries",
        );
    initial_spread_base_not_finite =>
        rejects_spec(
            |s| {
                s.plant.initial_states = None;
                s.plant.initial_spread = Some(InitialSpread {
                    base: vec![f64::NAN, 0.0, 95.3567, 0.22, 0.0],
                    half_width: vec![0.0; 5],
                    seed: None,
                })
            },
            "plant.initial_spread.base",
            "needs 5 finite entries",
        );
    initial_spread_negative_half_width =>
        rejects(
            |v| {
                put(v, "plant.initial_states", Value::Null);
                put(
                    v,
                    "plant.initial_spread",
                    json!({ "base": [5.0, 0.0, 95.3567, 0.22, 0.0], "half_width": [1.0, 0.0, -1.0, 0.0, 0.0] }),
                )
            },
            "plant.initial_spread.half_width",
            "needs 5 finite entries ≥ 0",
        );
    initial_spread_half_width_of_the_wrong_length =>
        rejects(
            |v| {
                put(v, "plant.initial_states", Value::Null);
                put(
                    v,
                    "plant.initial_spread",
                    json!({ "base": [5.0, 0.0, 95.3567, 0.22, 0.0], "half_width": [1.0] }),
                )
            },
            "plant.initial_spread.half_width",
            "needs 5 finite entries ≥ 0",
        );
    initial_states_and_initial_spread_both_given =>
        rejects(
            set(
                "plant.initial_spread",
                json!({ "base": [5.0, 0.0, 95.3567, 0.22, 0.0], "half_width": [0.0, 0.0, 0.0, 0.0, 0.0] }),
            ),
            "plant.initial_spread",
            "give `initial_states` or `initial_spread`, not both",
        );
    neither_initial_states_nor_initial_spread =>
        rejects(
            remove("plant.initial_states"),
            "plant.initial_states",
            "missing: give `initial_states` (one per follower) or `initial_spread`",
        );
    initial_spread_outside_the_envelope =>
        rejects(
            |v| {
                put(v, "plant.initial_states", Value::Null);
                put(
                    v,
                    "plant.initial_spread",
                    json!({ "base": [5.0, 0.0, 95.3567, 0.22, 0.0], "half_width": [0.0, 0.0, 0.0, 1.0, 0.0] }),
                )
            },
            "plant.initial_spread",
            "follower 1 starts outside the model's envelope",
        );

    // Disturbance.
    disturbance_unknown_kind =>
        rejects(
            set("disturbance", json!({ "kind": "square" })),
            "disturbance.kind",
            "unknown variant `square`",
        );
    disturbance_constant_not_finite =>
        rejects_spec(
            |s| s.disturbance = DisturbanceSpec::Constant { value: f64::INFINITY },
            "disturbance.value",
            "must be finite (got inf)",
        );
    disturbance_sinusoid_frequency_zero =>
        rejects(
            set(
                "disturbance",
                json!({ "kind": "sinusoid", "amplitude": 1.0, "frequency_hz": 0.0 }),
            ),
            "disturbance.frequency_hz",
            "must be > 0 (got 0)",
        );
    disturbance_sinusoid_negative_amplitude =>
        rejects(
            set(
                "disturbance",
                json!({ "kind": "sinusoid", "amplitude": -1.0, "frequency_hz": 1.0 }),
            ),
            "disturbance.amplitude",
            "must be >= 0 (got -1)",
        );
    disturbance_sinusoid_phase_not_finite =>
        rejects_spec(
            |s| {
                s.disturbance =
                    DisturbanceSpec::Sinusoid { amplitude: 1.0, frequency_hz: 1.0, phase: f64::NAN }
            },
            "disturbance.phase",
            "must be finite (got NaN)",
        );
    disturbance_noise_cutoff_zero =>
        rejects(
            set(
                "disturbance",
                json!({ "kind": "band_limited_noise", "amplitude": 1.0, "cutoff_hz": 0.0 }),
            ),
            "disturbance.cutoff_hz",
            "must be > 0 (got 0)",
        );
    disturbance_noise_without_components =>
        rejects(
            set(
                "disturbance",
                json!({ "kind": "band_limited_noise", "amplitude": 1.0, "cutoff_hz": 5.0, "components": 0 }),
            ),
            "disturbance.components",
            "must be in 1..=4096 (got 0)",
        );
    disturbance_noise_too_many_components =>
        rejects(
            set(
                "disturbance",
                json!({ "kind": "band_limited_noise", "amplitude": 1.0, "cutoff_hz": 5.0, "components": 4097 }),
            ),
            "disturbance.components",
            "must be in 1..=4096 (got 4097)",
        );
    // serde's `deny_unknown_fields` does not reach the fieldless `zero`, and its errors inside
    // the tagged section name only `disturbance`: scenario/tagged.rs names the field.
    disturbance_zero_with_fields_is_rejected =>
        rejects(
            set("disturbance", json!({ "kind": "zero", "amplitude": 5.0 })),
            "disturbance.amplitude",
            "unknown field `amplitude`",
        );
    disturbance_unknown_field_is_named =>
        rejects(
            set("disturbance", json!({ "kind": "sinusoid", "amplitude": 1.0, "frequency": 1.0 })),
            "disturbance.frequency",
            "unknown field `frequency`",
        );
    disturbance_field_of_the_wrong_type_is_named =>
        rejects(
            set("disturbance", json!({ "kind": "constant", "value": "1" })),
            "disturbance.value",
            "invalid type",
        );

    // Reference.
    reference_denominator_not_monic =>
        rejects(
            set("reference.denominator[0]", json!(2.0)),
            "reference.denominator",
            "must be monic, finite, highest power first, of length ρ + 1 ≥ 2",
        );
    reference_denominator_of_the_wrong_order =>
        rejects(
            set("reference.denominator", json!([1.0, 2.0, 1.0])),
            "reference.denominator",
            "is of order 2, the plant has relative degree 4",
        );
    reference_denominator_too_short =>
        rejects(
            set("reference.denominator", json!([1.0])),
            "reference.denominator",
            "of length ρ + 1 ≥ 2",
        );
    reference_denominator_not_hurwitz =>
        rejects(
            set("reference.denominator", json!([1.0, -12.6, 64.19, -154.35, 150.056])),
            "reference.denominator",
            "is not Hurwitz: the leader's filter is unstable",
        );
    reference_denominator_not_finite =>
        rejects_spec(
            |s| s.reference.denominator[2] = f64::NAN,
            "reference.denominator",
            "must be monic, finite",
        );
    // SURPRISE (path): a non-finite gain or h_ref is reported at `reference` as a whole.
    reference_gain_not_finite_names_the_gain =>
        rejects_spec(|s| s.reference.gain = f64::INFINITY, "reference.gain", "finite");
    reference_h_ref_not_finite_names_the_field =>
        rejects_spec(|s| s.reference.h_ref.offset = f64::NAN, "reference.h_ref.offset", "finite");
    reference_h_ref_unknown_field =>
        rejects(
            set("reference.h_ref.frequency_hz", json!(1.0)),
            "reference.h_ref.frequency_hz",
            "unknown field `frequency_hz`",
        );
    reference_initial_state_of_the_wrong_length =>
        rejects(
            set("reference.initial_state", json!([5.5, 0.0])),
            "reference.initial_state",
            "needs 4 finite entries (y_d, …, y_d^(ρ−1))",
        );
    reference_initial_state_not_finite =>
        rejects_spec(
            |s| s.reference.initial_state[1] = f64::INFINITY,
            "reference.initial_state",
            "needs 4 finite entries",
        );

    // Controller (registry and the paper's laws).
    controller_law_unknown =>
        rejects(
            set("controller.law", json!("pid")),
            "controller.law",
            "unknown law `pid`; known: feedback_linearising, full_information, no_nn, paper, sync, synchronised, synchronized, zhang_lewis",
        );
    controller_variant_is_chosen_by_law =>
        rejects(
            set("controller.variant", json!("no_nn")),
            "controller.variant",
            "choose the law with `controller.law`",
        );
    controller_nn_missing =>
        rejects(remove("controller.nn"), "controller.nn", "missing: the RBF network");
    controller_unknown_field =>
        rejects(set("controller.kp", json!(1.0)), "controller.kp", "unknown field `kp`");
    controller_missing_gain =>
        rejects(remove("controller.k"), "controller", "missing field `k`");
    controller_gain_of_the_wrong_type =>
        rejects(set("controller.k", json!("3")), "controller.k", "invalid type: string");
    controller_discretisation_unknown =>
        rejects(
            set("controller.discretisation", json!("tustin")),
            "controller.discretisation",
            "unknown variant `tustin`",
        );
    controller_lambda_not_hurwitz =>
        rejects(
            set("controller.lambda", json!([10.0, 1.0, 1.0])),
            "controller.lambda",
            "p^3 + 1 p^2 + 1 p + 10 is not Hurwitz",
        );
    controller_lambda_of_the_wrong_relative_degree =>
        rejects(
            set("controller.lambda", json!([2.0])),
            "controller.lambda",
            "gives relative degree 2, the plant has 4",
        );
    controller_k_zero =>
        rejects(
            set("controller.k", json!(0.0)),
            "controller.k",
            "must be positive and finite, got 0",
        );
    controller_gamma1_negative =>
        rejects(
            set("controller.gamma1", json!(-1.0)),
            "controller.gamma1",
            "must be positive and finite, got -1",
        );
    controller_sigma1_zero =>
        rejects(
            set("controller.sigma1", json!(0.0)),
            "controller.sigma1",
            "must be positive and finite, got 0",
        );
    controller_gamma2_zero =>
        rejects(
            set("controller.gamma2", json!(0.0)),
            "controller.gamma2",
            "must be positive and finite, got 0",
        );
    controller_sigma2_negative =>
        rejects(
            set("controller.sigma2", json!(-0.01)),
            "controller.sigma2",
            "must be positive and finite, got -0.01",
        );
    controller_u_max_zero =>
        rejects(set("controller.u_max", json!(0.0)), "controller.u_max", "must be positive, got 0");
    controller_control_direction_not_a_sign =>
        rejects(
            set("controller.control_direction", json!(0.5)),
            "controller.control_direction",
            "must be 1 or -1 (the sign of g), got 0.5",
        );
    controller_nn_inputs_differ_from_the_law =>
        rejects(
            |v| {
                put(v, "controller.nn.inputs", json!(9));
                cut(v, "controller.nn.offset");
                cut(v, "controller.nn.scale")
            },
            "controller.nn.inputs",
            "the law needs 10 NN inputs (approximator input_dim (2ρ + dim η + 1)), the network has 9",
        );
    full_information_nn_inputs_differ_from_the_law =>
        rejects(
            |v| {
                put(v, "controller.law", json!("full_information"));
                put(v, "controller.nn.inputs", json!(9));
                cut(v, "controller.nn.offset");
                cut(v, "controller.nn.scale")
            },
            "controller.nn.inputs",
            "the law needs 10 NN inputs",
        );
    controller_nn_inputs_zero =>
        rejects(
            set("controller.nn.inputs", json!(0)),
            "controller.nn.inputs",
            "must be at least 1",
        );
    controller_nn_width_zero =>
        rejects(
            set("controller.nn.width", json!(0.0)),
            "controller.nn.width",
            "must be positive and finite, got 0",
        );
    controller_nn_offset_of_the_wrong_length =>
        rejects(
            remove("controller.nn.offset[9]"),
            "controller.nn.offset",
            "has 9 entries, expected 10",
        );
    controller_nn_scale_entry_zero =>
        rejects(set("controller.nn.scale[2]", json!(0.0)), "controller.nn.scale", "entry 2 is 0");
    controller_nn_halton_needs_nodes =>
        rejects(
            remove("controller.nn.nodes"),
            "controller.nn.nodes",
            "is required by the `halton` layout",
        );
    controller_nn_unknown_field =>
        rejects(
            set("controller.nn.centers", json!(40)),
            "controller.nn.centers",
            "unknown field `centers`",
        );

    // Measurement noise.
    measurement_noise_std_of_the_wrong_length =>
        rejects(
            set("measurement_noise", json!({ "std": [0.01] })),
            "measurement_noise.std",
            "needs 4 finite values ≥ 0, one per derivative",
        );
    measurement_noise_std_negative =>
        rejects(
            set("measurement_noise", json!({ "std": [0.01, -0.01, 0.0, 0.0] })),
            "measurement_noise.std",
            "needs 4 finite values ≥ 0",
        );
    measurement_noise_std_not_finite =>
        rejects_spec(
            |s| {
                s.measurement_noise =
                    Some(NoiseSpec { std: vec![f64::NAN, 0.0, 0.0, 0.0], seed: None })
            },
            "measurement_noise.std",
            "needs 4 finite values ≥ 0",
        );

    // Integrator.
    integrator_substeps_zero =>
        rejects(
            set("integrator.substeps", json!(0)),
            "integrator.substeps",
            "substeps must be in 1..=100000 (got 0)",
        );
    integrator_substeps_above_100000 =>
        rejects(
            set("integrator.substeps", json!(100_001)),
            "integrator.substeps",
            "substeps must be in 1..=100000 (got 100001)",
        );
    integrator_rtol_zero =>
        rejects(
            set("integrator", json!({ "method": "dormand_prince", "rtol": 0.0 })),
            "integrator.rtol",
            "rtol must be positive and finite (got 0)",
        );
    integrator_rtol_negative =>
        rejects(
            set("integrator", json!({ "method": "dormand_prince", "rtol": -1e-9 })),
            "integrator.rtol",
            "rtol must be positive and finite (got -0.000000001)",
        );
    integrator_rtol_not_finite =>
        rejects_spec(
            |s| {
                s.integrator.method = IntegratorMethod::DormandPrince;
                s.integrator.rtol = f64::NAN
            },
            "integrator.rtol",
            "(got NaN)",
        );
    integrator_atol_zero =>
        rejects(
            set("integrator", json!({ "method": "dormand_prince", "atol": 0.0 })),
            "integrator.atol",
            "atol must be positive and finite (got 0)",
        );
    integrator_atol_negative =>
        rejects(
            set("integrator", json!({ "method": "dormand_prince", "atol": -1.0 })),
            "integrator.atol",
            "atol must be positive and finite (got -1)",
        );
    integrator_method_unknown =>
        rejects(
            set("integrator.method", json!("euler")),
            "integrator.method",
            "unknown variant `euler`",
        );

    // Record.
    record_every_zero =>
        rejects(set("record.every", json!(0)), "record.every", "must be at least 1");
    record_agents_zero =>
        rejects(
            set("record.agents", json!([0, 1])),
            "record.agents",
            "must be strictly increasing follower ids in 1..=6",
        );
    record_agents_out_of_range =>
        rejects(set("record.agents", json!([1, 7])), "record.agents", "in 1..=6");
    record_agents_not_increasing =>
        rejects(set("record.agents", json!([3, 2])), "record.agents", "strictly increasing");
    record_agents_repeated =>
        rejects(set("record.agents", json!([2, 2])), "record.agents", "strictly increasing");
    record_agents_empty =>
        rejects(
            set("record.agents", json!([])),
            "record.agents",
            "must be strictly increasing follower ids in 1..=6",
        );

    // Metrics.
    metrics_after_nan =>
        rejects_spec(|s| s.metrics.after = f64::NAN, "metrics.after", "must be finite (got NaN)");
    metrics_after_infinite =>
        rejects_spec(
            |s| s.metrics.after = f64::INFINITY,
            "metrics.after",
            "must be finite (got inf)",
        );

    // Warnings: the scenario validates and lists them.
    warns_when_control_direction_differs_from_the_plant =>
        warns(
            set("controller.control_direction", json!(1.0)),
            "controller.control_direction: 1.0 differs from the plant's sign of g (-1)",
        );
    warns_when_control_direction_differs_from_the_chain =>
        warns_in(
            CHAIN,
            set("controller.control_direction", json!(-1)),
            "controller.control_direction: -1 differs from the plant's sign of g (1)",
        );
    warns_when_metrics_after_is_beyond_the_horizon =>
        warns(
            set("metrics.after", json!(50.0)),
            "metrics.after = 50 s is beyond the horizon: no tracking error counts",
        );
    warns_on_a_theorem1_violation_under_warn =>
        warns(
            |v| {
                put(v, "graph", no_spanning_tree());
                put(v, "communication.on_theorem1_violation", json!("warn"))
            },
            "graph: Theorem 1's hypothesis fails on [0, 40) s: followers [4, 5] are not reachable from the leader",
        );
    warns_on_a_theorem1_violation_of_a_switch_under_warn =>
        warns(
            |v| {
                put(
                    v,
                    "communication.switching",
                    json!([{ "from_t": 10.0, "graph": no_spanning_tree() }]),
                );
                put(v, "communication.on_theorem1_violation", json!("warn"))
            },
            "communication.switching[0].graph: Theorem 1's hypothesis fails on [10, 40) s",
        );
}
