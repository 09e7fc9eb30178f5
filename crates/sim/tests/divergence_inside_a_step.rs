//! Honest outcomes. A blow-up inside an RK4 step is reported as the envelope exit that caused
//! it: at T = 50 ms the paper's law drives helicopter 2's collective pitch below its bound
//! within the step from t = 0.05 s, and the integration then overflows to NaN. The report
//! names the pitch, the stage and the time, not the NaN it ended in, and the samples before it
//! are kept. A run that completes inside the envelope with its inputs on their limits (500 Hz)
//! has the status `lost_tracking`, not `ok`.

use std::path::Path;

use synctrack_sim::scenario::Scenario;

fn paper() -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_completed_run_with_its_inputs_on_their_limits_has_lost_tracking() {
    let status = |period: f64| {
        let mut v = paper();
        v["sample_period"] = serde_json::json!(period);
        v["horizon"] = serde_json::json!(10.0);
        let s = Scenario::from_value(v, "paper.json").unwrap();
        let out = s.run(&mut []).unwrap();
        assert!(out.error.is_none(), "{period}: the run completes");
        let summary = s.summary(&out);
        (summary.status, summary.control.saturated_fraction_after)
    };
    let (slow, frac) = status(2e-3);
    assert_eq!(slow, "lost_tracking");
    assert!(
        frac > synctrack_sim::output::LOST_TRACKING_SATURATION,
        "{frac}"
    );
    assert_eq!(status(1e-3), ("ok".to_string(), 0.0));
}

#[test]
fn the_state_that_left_the_envelope_inside_the_step_is_named() {
    let mut v = paper();
    v["sample_period"] = serde_json::json!(0.05);
    v["horizon"] = serde_json::json!(2.0);
    v["record"] = serde_json::json!({ "every": 1 });
    let s = Scenario::from_value(v, "paper.json").unwrap();
    let out = s.run(&mut []).unwrap();
    let d = out.error.expect("the 50 ms loop diverges");
    assert_eq!((d.k, d.agent), (2, 2));
    assert!(
        d.reason.contains("collective pitch") && d.reason.contains("below its minimum"),
        "{}",
        d.reason
    );
    assert!(
        d.reason
            .contains("inside the integration step from t = 0.05 s")
            && d.reason.contains("RK4 stage"),
        "{}",
        d.reason
    );
    assert!(!d.reason.contains("NaN"), "{}", d.reason);
    // Samples 0 and 1 were recorded, and they are finite.
    assert_eq!(out.trace.len(), 2);
    assert!(out.trace.agents[1].y.iter().all(|y| y.is_finite()));
}
