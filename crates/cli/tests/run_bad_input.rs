//! Bad scenario files are rejected with exit 2, a message naming the file, the JSON path of
//! the field and the reason, and nothing written to the output folder.

mod run_common;

use run_common::*;
use serde_json::json;

/// Run a broken scenario; check exit 2, that stderr names the file and contains `needles`,
/// and that the output folder was not created.
fn rejected(value: &serde_json::Value, needles: &[&str]) -> String {
    let file = write("broken.json", value);
    let out = fresh("out");
    let o = run(&file, &out, &[]);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{msg}");
    assert!(
        msg.contains(file.to_str().unwrap()),
        "message does not name the file: {msg}"
    );
    for n in needles {
        assert!(msg.contains(n), "message lacks {n:?}: {msg}");
    }
    assert!(!msg.contains("panicked"), "{msg}");
    assert!(!out.exists(), "bad input created the output folder");
    msg
}

#[test]
fn an_unknown_nested_field_is_named_by_its_path() {
    let mut v = scenario("paper.json");
    v["controller"]["kk"] = json!(3.0);
    rejected(&v, &["controller", "unknown field `kk`"]);
}

#[test]
fn a_wrong_type_is_named_by_its_path() {
    let mut v = scenario("paper.json");
    v["controller"]["k"] = json!("three");
    rejected(&v, &["controller.k", "invalid type"]);
}

#[test]
fn an_out_of_range_value_is_named_by_its_path() {
    let mut v = scenario("paper.json");
    v["controller"]["k"] = json!(-1.0);
    rejected(&v, &["controller.k", "positive"]);
    let mut v = scenario("paper.json");
    v["controller"]["nn"]["width"] = json!(0.0);
    rejected(&v, &["controller.nn.width"]);
    let mut v = scenario("paper.json");
    v["plant"]["initial_states"][2] = json!([5.9, 0.0, 95.4]);
    rejected(&v, &["plant.initial_states[2]", "5 finite entries"]);
    let mut v = scenario("paper.json");
    v["plant"]["params"]["k1"] = json!(0.0);
    rejected(&v, &["plant.params.k1"]);
}

#[test]
fn a_horizon_that_is_not_whole_periods_is_rejected() {
    let mut v = scenario("paper.json");
    v["horizon"] = json!(1.0005);
    rejected(&v, &["horizon", "whole number of sample periods"]);
}

#[test]
fn a_graph_without_a_spanning_tree_names_the_interval_and_followers() {
    // Follower 6 loses both in-edges (5 -> 6 and 1 -> 6): unreachable from the leader.
    let mut v = scenario("paper.json");
    let edges: Vec<_> = v["graph"]["edges"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["to"] != json!(6))
        .cloned()
        .collect();
    v["graph"]["edges"] = json!(edges);
    rejected(&v, &["field `graph`", "Theorem 1", "[0, 40) s", "[6]"]);
}

#[test]
fn a_switching_topology_that_breaks_theorem_1_names_its_interval() {
    let mut v = scenario("switching.json");
    // The chain active on [20, 30) s loses the link 2 -> 3: followers 3..6 are cut off.
    let sw = &mut v["communication"]["switching"][1]["graph"]["edges"];
    let kept: Vec<_> = sw
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["to"] != json!(3))
        .cloned()
        .collect();
    *sw = json!(kept);
    rejected(
        &v,
        &[
            "communication.switching[1].graph",
            "[20, 30) s",
            "[3, 4, 5, 6]",
        ],
    );
}

#[test]
fn theorem_1_violations_can_be_downgraded_to_a_warning() {
    let mut v = scenario("switching.json");
    let sw = &mut v["communication"]["switching"][1]["graph"]["edges"];
    // the chain phase with 2 -> 3 replaced by 4 -> 3: followers 3..6 form a closed set
    let rewired: Vec<_> = sw
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            if e["to"] == json!(3) {
                json!({"from": 4, "to": 3})
            } else {
                e.clone()
            }
        })
        .collect();
    *sw = json!(rewired);
    v["communication"]["on_theorem1_violation"] = json!("warn");
    v["horizon"] = json!(0.05);
    v["metrics"]["after"] = json!(0.0);
    let file = write("warn.json", &v);
    let out = fresh("out");
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let msg = stderr(&o);
    assert!(
        msg.contains("warning")
            && msg.contains("communication.switching[1].graph")
            && msg.contains("[20, 30) s"),
        "{msg}"
    );
    let summary = read_summary(&out);
    assert_eq!(summary["topology"][2]["spanning_tree"], json!(false));
    assert_eq!(summary["warnings"].as_array().unwrap().len(), 1);
}

#[test]
fn a_follower_without_neighbours_is_an_error_even_with_warn() {
    let mut v = scenario("switching.json");
    let sw = &mut v["communication"]["switching"][1]["graph"]["edges"];
    let kept: Vec<_> = sw
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["to"] != json!(3))
        .cloned()
        .collect();
    *sw = json!(kept);
    v["communication"]["on_theorem1_violation"] = json!("warn");
    let file = write("isolated.json", &v);
    let out = fresh("out");
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let msg = stderr(&o);
    assert!(
        msg.contains("communication.switching[1].graph")
            && msg.contains("follower 3 has no neighbour"),
        "{msg}"
    );
    assert!(!out.join("summary.json").exists());
}

#[test]
fn malformed_json_names_the_line() {
    let file = write("cut.json", &json!({}));
    std::fs::write(&file, "{\n  \"name\": \"x\",\n  \"horizon\": 1.0,\n").unwrap();
    let out = fresh("out");
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("line 4"), "{}", stderr(&o));
    assert!(!out.exists());
}

#[test]
fn a_missing_file_is_bad_input() {
    let out = fresh("out");
    let o = run(
        std::path::Path::new("/nonexistent/scenario.json"),
        &out,
        &[],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/scenario.json"));
    assert!(!out.exists());
}

#[test]
fn an_existing_output_folder_stays_empty_on_bad_input() {
    let mut v = scenario("paper.json");
    v["record"]["every"] = json!(0);
    let file = write("every0.json", &v);
    let out = fresh("out");
    std::fs::create_dir_all(&out).unwrap();
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("record.every"), "{}", stderr(&o));
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
}

#[test]
fn an_output_path_that_is_a_file_is_bad_input() {
    let mut v = scenario("paper.json");
    v["horizon"] = json!(0.01);
    let file = write("ok.json", &v);
    let o = run(&file, &file, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a folder"), "{}", stderr(&o));
}
