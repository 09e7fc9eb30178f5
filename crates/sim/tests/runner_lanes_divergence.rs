//! A lane group is checked in lanes (`Plant::envelope_holds_lanes`): one test per group and
//! sample, the agents one by one only when it fails. Leaving the envelope inside a lane group
//! must stop the run exactly where the agent-by-agent path stops it: the same sample, agent
//! and reason. (A test binary of its own: `force_portable_step` is process-wide.)

use std::path::Path;

use synctrack_sim::Divergence;
use synctrack_sim::scenario::{Scenario, parse_str};

/// The paper scenario over 1 s with the X-Cell 50's climb-rate bound at `bound` m/s.
fn divergence(bound: f64) -> Divergence {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.json");
    let mut spec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    spec["plant"]["params"]["envelope"] = serde_json::json!({ "vertical_speed_max": bound });
    spec["horizon"] = serde_json::json!(1.0);
    let spec = parse_str(&spec.to_string(), "paper.json").unwrap();
    let scenario = Scenario::from_spec(spec, "paper.json").unwrap();
    scenario
        .run(&mut [])
        .unwrap()
        .error
        .expect("the run leaves the envelope")
}

#[test]
fn leaving_the_envelope_in_a_lane_group_stops_where_the_agent_by_agent_check_stops() {
    // The paper's six followers are one lane group of four (agents 1–4) and one of two
    // (5–6, two lanes unused). At 0.3 m/s agent 2 is the first over the bound, at 1 m/s
    // agent 6: one case in each group.
    for (bound, agent) in [(0.3, 2), (1.0, 6)] {
        let lanes = divergence(bound);
        synctrack_sim::runner::force_portable_step(true);
        let alone = divergence(bound);
        synctrack_sim::runner::force_portable_step(false);
        assert_eq!(lanes.agent, agent, "{lanes:?}");
        assert_eq!((lanes.k, lanes.agent), (alone.k, alone.agent));
        assert_eq!(lanes.reason, alone.reason);
        assert_eq!(lanes.t.to_bits(), alone.t.to_bits());
        // The reason quotes a climb rate past the bound.
        assert!(lanes.reason.contains("vertical speed"), "{}", lanes.reason);
        let quoted: f64 = lanes
            .reason
            .split(" = ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(quoted > bound && quoted < bound * 1.05, "{}", lanes.reason);
    }
}
