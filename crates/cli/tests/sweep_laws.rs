//! `controller.law` works as a sweep axis: `scenarios/sweeps/laws.json` runs the paper's law
//! and its two baselines on the same team, and the results rank as the paper's argument says
//! (Section IV): without the NN term the error is an order of magnitude larger; with every
//! follower hearing the leader it is smaller than with the neighbours' averages.

mod sweep_support;

use std::path::Path;

use sweep_support::{canonical, ok, sweep, tmp};

#[test]
fn the_three_laws_run_as_one_sweep_and_rank_as_expected() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps/laws.json");
    let out = tmp("laws");
    ok(&sweep(&file, &out, &["--jobs", "2", "--quiet"]));
    let records = canonical(&out);
    assert_eq!(records.len(), 3);
    let by_law = |law: &str| {
        records
            .iter()
            .find(|r| r["params"]["controller.law"] == law)
            .unwrap_or_else(|| panic!("no record for {law}"))["summary"]
            .clone()
    };
    let err = |s: &serde_json::Value| s["tracking"]["max_abs_error"].as_f64().unwrap();
    let (sync, no_nn, full) = (by_law("sync"), by_law("no_nn"), by_law("full_information"));
    for s in [&sync, &full] {
        assert_eq!(s["status"], "ok");
    }
    // Without the NN term the inputs sit on their limits after the transient: the run
    // completes inside the envelope but has lost tracking.
    assert_eq!(no_nn["status"], "lost_tracking");
    assert!(
        err(&no_nn) > 10.0 * err(&sync),
        "{} vs {}",
        err(&no_nn),
        err(&sync)
    );
    assert!(err(&full) < err(&sync), "{} vs {}", err(&full), err(&sync));
    // The baseline without the NN keeps no weights; the others learn some.
    assert_eq!(no_nn["adaptation"]["max_theta_norm"], 0.0);
    assert!(sync["adaptation"]["max_theta_norm"].as_f64().unwrap() > 1.0);
}
