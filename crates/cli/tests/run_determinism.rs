//! Same scenario and seed ⇒ byte-identical trace.csv whatever the thread count, and a
//! summary.json identical except its timing fields. The large case (1200 followers) runs
//! the parallel path, with measurement noise and packet loss on.

mod run_common;

use run_common::*;
use serde_json::{Value, json};

fn outputs(file: &std::path::Path, threads: &str) -> (Vec<u8>, Value) {
    let out = fresh("det");
    let o = run(file, &out, &[("RAYON_NUM_THREADS", threads)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let trace = std::fs::read(out.join("trace.csv")).unwrap();
    let mut summary = read_summary(&out);
    assert_eq!(
        summary["performance"]["threads"],
        json!(threads.parse::<u64>().unwrap())
    );
    summary.as_object_mut().unwrap().remove("performance");
    (trace, summary)
}

fn same_for_thread_counts(value: &Value) {
    let file = write("det.json", value);
    let (t1, s1) = outputs(&file, "1");
    for threads in ["2", "3"] {
        let (t, s) = outputs(&file, threads);
        assert!(t == t1, "trace.csv differs with {threads} threads");
        assert_eq!(s, s1, "summary.json differs with {threads} threads");
    }
}

#[test]
fn the_paper_scenario_is_byte_identical_across_thread_counts() {
    let mut v = scenario("paper.json");
    v["horizon"] = json!(0.5);
    same_for_thread_counts(&v);
}

#[test]
fn a_parallel_swarm_with_noise_and_loss_is_byte_identical_across_thread_counts() {
    let mut v = scenario("swarm-10k.json");
    v["graph"]["generator"]["followers"] = json!(1200);
    v["horizon"] = json!(0.03);
    v["record"] = json!({ "every": 1, "agents": [1, 600, 1200] });
    v["metrics"]["after"] = json!(0.0);
    v["measurement_noise"] = json!({ "std": [1e-3, 1e-3, 1e-2, 1e-1] });
    v["communication"]["packet_loss"] = json!({ "probability": 0.2 });
    v["communication"]["delay_samples"] = json!(1);
    same_for_thread_counts(&v);
}
