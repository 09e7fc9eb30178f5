//! run_sweep with a fake executor whose summary is a known function of the parameters:
//! parallel runs agree with serial ones, failures are results, a killed sweep resumes to the
//! same records, shards merge to the full sweep, and folders of other sweeps are refused.

use std::collections::BTreeMap;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use serde_json::{Value, json};
use synctrack_sweep::{
    Executor, Observer, Plan, RESULTS_FILE, RunFailure, RunOptions, RunRecord, Shard, Silent,
    Sweep, SweepError, SweepSpec, merge, read_results, run_sweep,
};

/// summary.cost = k^2 + seed / 1000, computed here independently of the sweep; k = 13
/// panics; k above `fail_above` fails with a partial summary; k <= 0 is an invalid scenario.
struct Fake {
    fail_above: f64,
    delay: Duration,
    calls: AtomicUsize,
}

fn fake() -> Fake {
    Fake {
        fail_above: 100.0,
        delay: Duration::ZERO,
        calls: AtomicUsize::new(0),
    }
}

impl Executor for Fake {
    fn check(&self, scenario: &Value) -> Result<(), String> {
        match scenario["controller"]["k"].as_f64() {
            Some(k) if k > 0.0 => Ok(()),
            _ => Err("controller.k must be > 0".into()),
        }
    }
    fn run(&self, scenario: &Value) -> Result<Value, RunFailure> {
        self.calls.fetch_add(1, Ordering::SeqCst);
        std::thread::sleep(self.delay);
        let k = scenario["controller"]["k"].as_f64().unwrap_or(f64::NAN);
        let seed = scenario["seed"].as_u64().unwrap_or(0) as f64;
        if k == 13.0 {
            panic!("unlucky k");
        }
        if k > self.fail_above {
            return Err(RunFailure::Failed {
                message: format!("diverged at k = {k}"),
                summary: Some(json!({"t": 1.0})),
            });
        }
        Ok(
            json!({"cost": k * k + seed / 1000.0, "performance": {"wall_s": self.calls.load(Ordering::SeqCst)}}),
        )
    }
    fn timing_keys(&self) -> &[&str] {
        &["performance"]
    }
}

fn sweep_of(ks: &[f64], reps: usize) -> Sweep {
    let spec = json!({
        "base": {"seed": 0, "controller": {"k": 1.0}},
        "axes": [{"path": "controller.k", "values": ks}],
        "replicates": {"count": reps}
    });
    SweepSpec::from_json_str(&spec.to_string(), "fake.json")
        .unwrap()
        .check(Path::new("."), "fake.json")
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("sweep_run")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(out: &Path, jobs: usize, shard: Shard, resume: bool) -> RunOptions {
    RunOptions {
        out: out.to_path_buf(),
        jobs: NonZeroUsize::new(jobs).unwrap(),
        shard,
        resume,
    }
}

/// The records sorted by id, without timing.
fn canonical(dir: &Path) -> Vec<RunRecord> {
    let mut r: Vec<RunRecord> = read_results(&dir.join(RESULTS_FILE))
        .unwrap()
        .iter()
        .map(RunRecord::without_timing)
        .collect();
    r.sort_by(|a, b| a.run.cmp(&b.run));
    r
}

const KS: [f64; 5] = [0.5, 1.0, 2.0, 4.0, 8.0];

#[test]
fn two_jobs_give_the_records_of_one_and_the_known_costs() {
    let sweep = sweep_of(&KS, 3);
    let (a, b) = (tmp("jobs1"), tmp("jobs2"));
    let o1 = run_sweep(
        &sweep,
        &fake(),
        &options(&a, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let o2 = run_sweep(
        &sweep,
        &fake(),
        &options(&b, 2, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    assert_eq!((o1.ran, o2.ran, o1.failed), (15, 15, 0));
    assert_eq!(canonical(&a), canonical(&b));
    for record in canonical(&a) {
        let k = record.params["controller.k"].as_f64().unwrap();
        let seed = record.params["seed"].as_u64().unwrap() as f64;
        assert_eq!(
            record.summary.unwrap()["cost"].as_f64().unwrap(),
            k * k + seed / 1000.0
        );
    }
}

#[test]
fn timing_keys_move_from_the_summary_into_timing() {
    let out = tmp("timing");
    run_sweep(
        &sweep_of(&[1.0], 1),
        &fake(),
        &options(&out, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let r = &read_results(&out.join(RESULTS_FILE)).unwrap()[0];
    assert!(r.summary.as_ref().unwrap().get("performance").is_none());
    assert!(r.timing["performance"]["wall_s"].is_number());
    assert!(r.timing["wall_s"].as_f64().unwrap() >= 0.0);
}

#[test]
fn failed_and_panicking_runs_are_results_with_their_error() {
    let out = tmp("failures");
    let exec = Fake {
        fail_above: 5.0,
        ..fake()
    };
    let outcome = run_sweep(
        &sweep_of(&[1.0, 8.0, 13.0], 1),
        &exec,
        &options(&out, 2, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    assert_eq!((outcome.ran, outcome.failed), (3, 2));
    let by_k: BTreeMap<String, RunRecord> = canonical(&out)
        .into_iter()
        .map(|r| (r.params["controller.k"].to_string(), r))
        .collect();
    assert_eq!(by_k["8.0"].error.as_deref(), Some("diverged at k = 8"));
    assert_eq!(by_k["8.0"].summary, Some(json!({"t": 1.0})));
    assert!(by_k["13.0"].error.as_deref().unwrap().contains("unlucky k"));
    assert!(by_k["1.0"].error.is_none());
}

#[test]
fn an_invalid_scenario_stops_the_sweep_before_anything_is_written() {
    let out = tmp("invalid");
    let err = run_sweep(
        &sweep_of(&[1.0, -1.0], 1),
        &fake(),
        &options(&out, 2, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap_err();
    assert!(err.is_bad_input());
    match err {
        SweepError::InvalidScenario { params, reason, .. } => {
            assert!(params.contains("-1.0"), "{params}");
            assert!(reason.contains("must be > 0"), "{reason}");
        }
        other => panic!("expected an invalid scenario, got {other:?}"),
    }
    assert!(!out.exists());
}

#[test]
fn resume_after_a_kill_completes_with_no_run_lost_or_repeated() {
    let sweep = sweep_of(&KS, 2);
    let full = tmp("resume_full");
    run_sweep(
        &sweep,
        &fake(),
        &options(&full, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    // What a kill leaves: the manifest, three whole lines and a torn fourth.
    let killed = tmp("resume_killed");
    std::fs::create_dir_all(&killed).unwrap();
    std::fs::copy(full.join("sweep.json"), killed.join("sweep.json")).unwrap();
    let text = std::fs::read_to_string(full.join(RESULTS_FILE)).unwrap();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let partial = format!(
        "{}{}{}{}",
        lines[0],
        lines[1],
        lines[2],
        &lines[3][..lines[3].len() / 2]
    );
    std::fs::write(killed.join(RESULTS_FILE), partial).unwrap();

    let exec = fake();
    let outcome = run_sweep(
        &sweep,
        &exec,
        &options(&killed, 2, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap();
    assert_eq!(outcome.plan.already_done, 3);
    assert_eq!((outcome.ran, exec.calls.load(Ordering::SeqCst)), (7, 7));
    assert_eq!(canonical(&killed), canonical(&full));
    // The torn half line is gone: every line parses.
    let text = std::fs::read_to_string(killed.join(RESULTS_FILE)).unwrap();
    assert_eq!(text.lines().count(), 10);
    assert!(
        text.lines()
            .all(|l| serde_json::from_str::<RunRecord>(l).is_ok())
    );
    // Resuming a finished sweep runs nothing.
    let again = run_sweep(
        &sweep,
        &fake(),
        &options(&killed, 2, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap();
    assert_eq!((again.plan.already_done, again.ran), (10, 0));
}

#[test]
fn a_folder_of_another_sweep_or_shard_is_refused() {
    let out = tmp("refuse");
    run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&out, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let again = run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&out, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap_err();
    assert!(again.to_string().contains("pass --resume"), "{again}");
    let other = run_sweep(
        &sweep_of(&KS[..3], 1),
        &fake(),
        &options(&out, 1, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap_err();
    assert!(other.is_bad_input());
    assert!(other.to_string().contains("different sweep"), "{other}");
    let shard = run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&out, 1, Shard::new(1, 2).unwrap(), true),
        &mut Silent,
    )
    .unwrap_err();
    assert!(shard.to_string().contains("not --shard 1/2"), "{shard}");
}

#[test]
fn a_folder_in_use_by_another_process_is_refused() {
    let out = tmp("locked");
    run_sweep(
        &sweep_of(&[1.0], 1),
        &fake(),
        &options(&out, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let holder = std::fs::OpenOptions::new()
        .append(true)
        .open(out.join(RESULTS_FILE))
        .unwrap();
    holder.lock().unwrap();
    let err = run_sweep(
        &sweep_of(&[1.0], 1),
        &fake(),
        &options(&out, 1, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap_err();
    assert!(err.to_string().contains("another sweep process"), "{err}");
}

#[test]
fn shards_merge_into_the_full_sweep_and_a_missing_shard_is_reported() {
    let sweep = sweep_of(&KS, 4);
    let full = tmp("merge_full");
    run_sweep(
        &sweep,
        &fake(),
        &options(&full, 2, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let dirs: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("merge_shard{k}"))).collect();
    let mut sizes = Vec::new();
    for (k, dir) in (1..=3).zip(&dirs) {
        let o = run_sweep(
            &sweep,
            &fake(),
            &options(dir, 1, Shard::new(k, 3).unwrap(), false),
            &mut Silent,
        )
        .unwrap();
        sizes.push(o.ran);
    }
    // 20 runs dealt round-robin over 3 shards.
    assert_eq!(sizes, [7, 7, 6]);

    let merged = tmp("merge_out");
    let report = merge(&dirs, Some(&merged)).unwrap();
    assert!(report.is_complete(), "{report:?}");
    assert_eq!((report.total, report.found), (20, 20));
    assert_eq!(canonical(&merged), canonical(&full));

    let report = merge(&dirs[..2], None).unwrap();
    let mut missing: Vec<String> = report.missing.iter().map(|r| r.run.clone()).collect();
    missing.sort();
    let third: Vec<String> = canonical(&dirs[2]).into_iter().map(|r| r.run).collect();
    assert_eq!(missing, third);

    let report = merge(
        &[
            dirs[0].clone(),
            dirs[0].clone(),
            dirs[1].clone(),
            dirs[2].clone(),
        ],
        None,
    )
    .unwrap();
    assert_eq!(report.duplicates.len(), sizes[0]);
    assert!(report.conflicting.is_empty());
}

#[test]
fn resuming_a_shard_folder_that_holds_a_run_of_another_shard_is_refused() {
    // What a shard folder of a version with another shard rule would look like.
    let sweep = sweep_of(&KS, 2);
    let (full, dir) = (tmp("foreign_full"), tmp("foreign_shard1"));
    let all = options(&full, 1, Shard::ALL, false);
    run_sweep(&sweep, &fake(), &all, &mut Silent).unwrap();
    let first = options(&dir, 1, Shard::new(1, 2).unwrap(), false);
    run_sweep(&sweep, &fake(), &first, &mut Silent).unwrap();
    let second: Vec<&str> = sweep
        .shard_runs(Shard::new(2, 2).unwrap())
        .map(|r| r.id())
        .collect();
    let foreign = read_results(&full.join(RESULTS_FILE))
        .unwrap()
        .into_iter()
        .find(|r| r.run == second[0])
        .unwrap();
    let mut text = std::fs::read_to_string(dir.join(RESULTS_FILE)).unwrap();
    text.push_str(&foreign.to_line());
    std::fs::write(dir.join(RESULTS_FILE), text).unwrap();
    let resume = options(&dir, 1, Shard::new(1, 2).unwrap(), true);
    match run_sweep(&sweep, &fake(), &resume, &mut Silent) {
        Err(SweepError::Corrupt { line, reason, .. }) => {
            assert_eq!(line, 6, "{reason}");
            assert!(reason.contains("belongs to another shard"), "{reason}");
        }
        other => panic!("expected a corrupt-folder error, got {other:?}"),
    }
}

#[test]
fn a_partial_merge_completes_with_resume() {
    let sweep = sweep_of(&KS, 2);
    let shard1 = tmp("partial_shard1");
    run_sweep(
        &sweep,
        &fake(),
        &options(&shard1, 1, Shard::new(1, 2).unwrap(), false),
        &mut Silent,
    )
    .unwrap();
    let merged = tmp("partial_merged");
    let report = merge(std::slice::from_ref(&shard1), Some(&merged)).unwrap();
    assert!(!report.missing.is_empty());
    let exec = fake();
    run_sweep(
        &sweep,
        &exec,
        &options(&merged, 2, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap();
    assert_eq!(exec.calls.load(Ordering::SeqCst), report.missing.len());
    assert!(
        merge(std::slice::from_ref(&merged), None)
            .unwrap()
            .is_complete()
    );
    // Merging the shard again into the completed folder keeps the runs only it holds.
    let again = merge(std::slice::from_ref(&shard1), Some(&merged)).unwrap();
    assert!(again.is_complete(), "{again:?}");
    assert_eq!(again.kept, report.missing.len());
    assert_eq!(read_results(&merged.join(RESULTS_FILE)).unwrap().len(), 10);
}

#[test]
fn merge_refuses_an_out_folder_of_another_sweep() {
    let a = tmp("merge_refuse_a");
    let b = tmp("merge_refuse_b");
    run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&a, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    run_sweep(
        &sweep_of(&KS[..2], 1),
        &fake(),
        &options(&b, 1, Shard::ALL, false),
        &mut Silent,
    )
    .unwrap();
    let before = std::fs::read(b.join(RESULTS_FILE)).unwrap();
    let err = merge(std::slice::from_ref(&a), Some(&b)).unwrap_err();
    assert!(err.to_string().contains("different sweep"), "{err}");
    assert_eq!(std::fs::read(b.join(RESULTS_FILE)).unwrap(), before);
    let err = merge(&[a, b], None).unwrap_err();
    assert!(err.is_bad_input(), "{err}");
}

#[test]
fn observer_sees_the_plan_and_every_record() {
    struct Count(Option<Plan>, usize);
    impl Observer for Count {
        fn started(&mut self, plan: &Plan) {
            self.0 = Some(*plan);
        }
        fn finished(&mut self, _: &RunRecord) {
            self.1 += 1;
        }
    }
    let mut count = Count(None, 0);
    let exec = Fake {
        delay: Duration::from_millis(1),
        ..fake()
    };
    run_sweep(
        &sweep_of(&KS, 1),
        &exec,
        &options(&tmp("observer"), 2, Shard::ALL, false),
        &mut count,
    )
    .unwrap();
    assert_eq!(
        count.0.map(|p| (p.total, p.in_shard, p.already_done)),
        Some((5, 5, 0))
    );
    assert_eq!(count.1, 5);
}

#[test]
fn an_empty_results_file_without_manifest_is_a_fresh_folder_but_other_results_are_refused() {
    // A kill between creating results.jsonl and writing sweep.json leaves exactly this.
    let out = tmp("empty_results");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join(RESULTS_FILE), "").unwrap();
    let o = run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&out, 1, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap();
    assert_eq!(o.ran, 5);
    let foreign = tmp("foreign_results");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(
        foreign.join(RESULTS_FILE),
        "{\"run\":\"x\",\"params\":{}}\n",
    )
    .unwrap();
    let err = run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&foreign, 1, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap_err();
    assert!(err.to_string().contains("no sweep.json"), "{err}");
}

#[test]
fn resume_on_a_missing_folder_starts_the_sweep() {
    let out = tmp("resume_fresh");
    let o = run_sweep(
        &sweep_of(&KS, 1),
        &fake(),
        &options(&out, 2, Shard::ALL, true),
        &mut Silent,
    )
    .unwrap();
    assert_eq!((o.plan.already_done, o.ran), (0, 5));
}
