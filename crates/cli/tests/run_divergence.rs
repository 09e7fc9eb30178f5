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

/// A run that stays inside the envelope but sits on its input limits is not stopped (exit 0),
/// but says it has lost tracking: `status: "lost_tracking"` in summary.json, and a warning in
/// its `warnings` and on stderr. The warning's percentage is the summary's own
/// `saturated_fraction_after`, and the 1 kHz paper run (no saturation after its transient)
/// is `ok` with no such warning.
#[test]
fn heavy_saturation_after_the_transient_is_a_warning_not_a_divergence() {
    let mut v = scenario("paper.json");
    v["horizon"] = json!(3.0);
    v["metrics"]["after"] = json!(1.0);
    v["sample_period"] = json!(0.002); // 500 Hz: see docs/studies.md, sample-rate
    let file = write("slow.json", &v);
    let out = fresh("slow");
    let o = run(&file, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = read_summary(&out);
    assert_eq!(summary["status"], json!("lost_tracking"));
    let frac = summary["control"]["saturated_fraction_after"]
        .as_f64()
        .unwrap();
    assert!(frac > 0.1, "the 500 Hz loop saturates: {frac}");
    let warnings = summary["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = warnings[0].as_str().unwrap();
    assert!(
        w.contains(&format!("{:.1} %", 100.0 * frac)) && w.contains("lost tracking"),
        "{w}"
    );
    assert!(stderr(&o).contains("lost tracking"));

    v["sample_period"] = json!(0.001);
    let file = write("paper-3s.json", &v);
    let out = fresh("paper-3s");
    assert_eq!(run(&file, &out, &[]).status.code(), Some(0));
    assert_eq!(read_summary(&out)["warnings"], json!([]));
    assert_eq!(read_summary(&out)["status"], json!("ok"));
}
