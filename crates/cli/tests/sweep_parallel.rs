//! `synctrack sweep` on the smoke sweep: `--jobs 1` and `--jobs 2` record the same runs, the
//! runs are the grid the file lists, a diverged run is a result with its error, and each
//! summary is what `synctrack run` gives for the same scenario written by hand.

mod sweep_support;

use std::collections::BTreeSet;

use serde_json::{Value, json};
use sweep_support::*;

#[test]
fn one_and_two_jobs_give_identical_results() {
    let (one, two) = (tmp("jobs1"), tmp("jobs2"));
    ok(&sweep(&smoke(), &one, &["--jobs", "1"]));
    ok(&sweep(&smoke(), &two, &["--jobs", "2"]));
    let (a, b) = (canonical(&one), canonical(&two));
    assert_eq!(a.len(), SMOKE_RUNS);
    assert_eq!(a, b);
    // Timing is recorded, outside the compared part.
    assert!(
        lines(&one)
            .iter()
            .all(|r| r["timing"]["wall_s"].is_number())
    );
}

#[test]
fn runs_are_the_listed_grid_and_diverged_runs_are_results() {
    let out = tmp("grid");
    let output = sweep(&smoke(), &out, &["--jobs", "2"]);
    ok(&output);
    let records = canonical(&out);
    let params: BTreeSet<String> = records.iter().map(|r| r["params"].to_string()).collect();
    let mut expected = BTreeSet::new();
    for k in [1.5, 3.0, 6.0, 12.0] {
        for t in [0.001, 0.005, 0.05] {
            expected.insert(json!({"controller.k": k, "sample_period": t}).to_string());
        }
    }
    assert_eq!(params, expected);
    for r in &records {
        let period = r["params"]["sample_period"].as_f64().unwrap();
        if period == 0.05 {
            // A 50 ms hold with the paper's gains blows up within the first samples.
            let error = r["error"].as_str().unwrap();
            assert!(error.contains("diverged"), "{error}");
            assert_eq!(r["summary"]["status"], "diverged");
        } else {
            assert!(r.get("error").is_none(), "{r}");
            // Completed: `ok`, or `lost_tracking` exactly when more than 10 % of the inputs
            // after metrics.after sat on their limits (the 5 ms hold).
            let sat = r["summary"]["control"]["saturated_fraction_after"]
                .as_f64()
                .unwrap();
            let expected = if sat > 0.1 { "lost_tracking" } else { "ok" };
            assert_eq!(r["summary"]["status"], expected, "{}", r["params"]);
            if period == 0.001 {
                assert_eq!(
                    r["summary"]["status"], "ok",
                    "1 kHz tracks: {}",
                    r["params"]
                );
            }
            assert_eq!(r["summary"]["t_final"], json!(2.0));
        }
        assert!(r["summary"].get("performance").is_none());
    }
}

#[test]
fn a_run_summary_equals_synctrack_run_of_the_same_scenario() {
    let dir = tmp("versus_run");
    std::fs::create_dir_all(&dir).unwrap();
    let mut scenario: Value =
        serde_json::from_str(&std::fs::read_to_string(paper()).unwrap()).unwrap();
    scenario["horizon"] = json!(2.0);
    scenario["metrics"]["after"] = json!(1.0);
    scenario["controller"]["k"] = json!(6.0);
    scenario["sample_period"] = json!(0.005);
    let file = dir.join("by_hand.json");
    std::fs::write(&file, scenario.to_string()).unwrap();
    let run_out = dir.join("run");
    let output = synctrack()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&run_out)
        .arg("--quiet")
        .output()
        .unwrap();
    ok(&output);
    let mut by_hand: Value =
        serde_json::from_str(&std::fs::read_to_string(run_out.join("summary.json")).unwrap())
            .unwrap();
    by_hand.as_object_mut().unwrap().remove("performance");

    let out = dir.join("sweep");
    ok(&sweep(&smoke(), &out, &["--jobs", "2"]));
    let record = canonical(&out)
        .into_iter()
        .find(|r| r["params"] == json!({"controller.k": 6.0, "sample_period": 0.005}))
        .unwrap();
    assert_eq!(record["summary"], by_hand);
}
