//! A run that leaves the model's envelope stops with exit 1, a message naming the time and
//! the agent, and keeps what it recorded: trace.csv holds exactly the rows of the same run
//! without the bound up to the last good sample, and summary.json says where it stopped.

mod run_common;

use run_common::*;
use serde_json::json;

const BOUND: f64 = 95.6;

#[test]
fn leaving_the_envelope_stops_at_the_first_crossing_and_keeps_the_rows() {
    // Reference run: the paper scenario, every sample recorded, default envelope.
    let mut v = scenario("paper.json");
    v["horizon"] = json!(0.5);
    v["record"]["every"] = json!(1);
    let free_file = write("free.json", &v);
    let free = fresh("free");
    assert_eq!(run(&free_file, &free, &[]).status.code(), Some(0));
    let (header, rows) = read_trace(&free);
    // The first sample at which some rotor speed exceeds BOUND (lowest agent on ties).
    let eta_cols: Vec<usize> = (1..=6)
        .map(|i| {
            header
                .iter()
                .position(|h| *h == format!("eta_{i}"))
                .unwrap()
        })
        .collect();
    let (k, agent) = rows
        .iter()
        .enumerate()
        .find_map(|(k, r)| {
            eta_cols
                .iter()
                .position(|&c| r[c] > BOUND)
                .map(|i| (k, i + 1))
        })
        .expect("the paper run crosses the bound");
    let t = rows[k][0];
    assert!(k > 10, "the crossing should come after a few samples ({k})");

    // The same run with the envelope tightened to BOUND.
    v["plant"]["params"]["envelope"] = json!({ "rotor_speed_max": BOUND });
    let file = write("bounded.json", &v);
    let out = fresh("bounded");
    let o = run(&file, &out, &[]);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(
        msg.contains(&format!("t = {t} s")) && msg.contains(&format!("agent {agent}")),
        "{msg}"
    );
    assert!(msg.contains("rotor"), "{msg}");
    let summary = read_summary(&out);
    assert_eq!(summary["status"], json!("diverged"));
    assert_eq!(summary["error"]["agent"], json!(agent));
    assert_eq!(summary["error"]["t"], json!(t));
    let (h2, kept) = read_trace(&out);
    assert_eq!(h2, header);
    assert_eq!(kept.len(), k, "rows 0..k−1 are kept");
    let free_text = std::fs::read_to_string(free.join("trace.csv")).unwrap();
    let kept_text = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    assert!(
        free_text.starts_with(&kept_text),
        "the kept rows are those of the unbounded run"
    );
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}
