//! Issue 13, item 1: the metrics of `summary.json` count every control sample, not only the
//! ones `record.every` keeps for trace.csv. The paper scenario records every 10th sample; its
//! metrics must not depend on that choice, and `tracking.samples` must be the number of control
//! samples with t ≥ `metrics.after` (a count, known in closed form).

use std::path::Path;

use serde_json::{Value, json};
use synctrack_sim::scenario::Scenario;

fn paper(horizon: f64, every: u64) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper.json");
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["horizon"] = json!(horizon);
    v["metrics"] = json!({ "after": 0.5 });
    v["record"]["every"] = json!(every);
    v
}

fn metrics(v: Value) -> Value {
    let s = Scenario::from_value(v, "paper.json").unwrap();
    let out = s.run(&mut []).unwrap();
    assert!(out.error.is_none());
    serde_json::to_value(&out.metrics).unwrap()
}

fn check(period: f64, samples_after: u64) -> Value {
    let with = |every: u64| {
        let mut v = paper(1.0, every);
        v["sample_period"] = json!(period);
        metrics(v)
    };
    let every_sample = with(1);
    // every = 7 keeps k = 0, 7, 14, …: most samples, and most saturated ones, are not recorded
    assert_eq!(every_sample, with(7), "T = {period}");
    assert_eq!(every_sample["tracking"]["samples"], json!(samples_after));
    let c = every_sample["control"].clone();
    let (u, u_after) = (
        c["max_abs_u"].as_f64().unwrap(),
        c["max_abs_u_after"].as_f64().unwrap(),
    );
    assert!(
        u_after <= u && u_after > 0.0,
        "max |u| {u}, after 0.5 s {u_after}"
    );
    c
}

#[test]
fn metrics_do_not_depend_on_the_record_decimation() {
    // 1 kHz: k = 500..=1000 have t ≥ 0.5 s
    check(1e-3, 501);
    // 500 Hz loses tracking with its inputs on their limits most of the time
    // (docs/studies.md): the saturation statistics must count every sample too.
    let c = check(2e-3, 251);
    let frac = c["saturated_fraction"].as_f64().unwrap();
    assert!(frac > 0.1, "500 Hz saturates ({frac})");
    let (first, last) = (
        c["first_saturated_t"].as_f64().unwrap(),
        c["last_saturated_t"].as_f64().unwrap(),
    );
    assert!(first <= last);
    for t in [first, last] {
        // a saturated sample is a control sample: t = k·T
        let k = (t / 2e-3).round();
        assert!((t - k * 2e-3).abs() < 1e-12, "saturated at t = {t}");
    }
}
