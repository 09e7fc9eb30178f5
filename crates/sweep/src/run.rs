//! Running a sweep: [`Executor`] (what one run is), [`Observer`] (progress), [`run_sweep`].

use std::collections::HashSet;
use std::fs::File;
use std::io::Write;
use std::num::NonZeroUsize;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::sync_channel;
use std::time::Instant;

use rayon::prelude::*;
use serde_json::{Map, Value};

use crate::folder::prepare_folder;
use crate::results::{RunRecord, read_and_truncate};
use crate::{RunSpec, Shard, Sweep, SweepError};

/// What one run of a sweep is: check a scenario, run it, return its summary.
///
/// The sweep crate knows scenarios only as JSON; the executor gives them meaning. It is
/// shared by the worker threads, hence `Sync`.
///
/// ```
/// use serde_json::{json, Value};
/// use synctrack_sweep::{Executor, RunFailure};
///
/// /// "Runs" a scenario by squaring its gain.
/// struct Square;
///
/// impl Executor for Square {
///     fn check(&self, scenario: &Value) -> Result<(), String> {
///         match scenario["k"].as_f64() {
///             Some(k) if k > 0.0 => Ok(()),
///             _ => Err("k must be a positive number".into()),
///         }
///     }
///     fn run(&self, scenario: &Value) -> Result<Value, RunFailure> {
///         let k = scenario["k"].as_f64().unwrap_or(f64::NAN);
///         if k > 10.0 {
///             return Err(RunFailure::failed(format!("diverged for k = {k}")));
///         }
///         Ok(json!({ "k2": k * k }))
///     }
/// }
///
/// assert_eq!(Square.run(&json!({"k": 3.0})).unwrap(), json!({"k2": 9.0}));
/// assert!(Square.check(&json!({"k": -1.0})).is_err());
/// ```
pub trait Executor: Sync {
    /// Validate a scenario without running it. Every run is checked before the first one
    /// starts, so an invalid sweep stops before anything is written. Default: accept.
    fn check(&self, scenario: &Value) -> Result<(), String> {
        let _ = scenario;
        Ok(())
    }

    /// Run a scenario; `Ok` is its summary (a JSON object).
    fn run(&self, scenario: &Value) -> Result<Value, RunFailure>;

    /// Top-level summary fields that are wall-clock measurements (they differ between two
    /// runs of the same scenario). They are moved from `summary` into the record's `timing`.
    /// Default: none.
    fn timing_keys(&self) -> &[&str] {
        &[]
    }
}

/// Why a run did not give a summary.
#[derive(Debug, Clone, PartialEq)]
pub enum RunFailure {
    /// The scenario is invalid (bad input): the sweep stops with
    /// [`SweepError::InvalidScenario`].
    Invalid(String),
    /// The run started and failed (diverged, for example): recorded as a result with its
    /// error, and the sweep goes on.
    Failed {
        /// What happened (the time and agent of a divergence, say).
        message: String,
        /// What the run had measured before it failed, if anything.
        summary: Option<Value>,
    },
}

impl RunFailure {
    /// A failed run without a partial summary.
    pub fn failed(message: impl Into<String>) -> RunFailure {
        RunFailure::Failed {
            message: message.into(),
            summary: None,
        }
    }
}

/// Where and how to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder (`sweep.json`, `results.jsonl`).
    pub out: PathBuf,
    /// Worker threads (a pool of its own; the global rayon pool is not touched).
    pub jobs: NonZeroUsize,
    /// Which part of the runs to do.
    pub shard: Shard,
    /// Continue a sweep in `out`, skipping the runs already recorded.
    pub resume: bool,
}

/// The counts a sweep starts with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Plan {
    /// Runs of the full sweep.
    pub total: usize,
    /// Runs of this shard.
    pub in_shard: usize,
    /// Runs of this shard already in `results.jsonl`.
    pub already_done: usize,
}

/// What a finished [`run_sweep`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepOutcome {
    /// The counts it started with.
    pub plan: Plan,
    /// Runs carried out now.
    pub ran: usize,
    /// Of those, runs that failed (recorded with an error).
    pub failed: usize,
}

/// Progress reporting (a progress bar, a log). Called from the one writer thread, after the
/// record is written.
pub trait Observer {
    /// Before the first run.
    fn started(&mut self, plan: &Plan) {
        let _ = plan;
    }
    /// After each record is appended.
    fn finished(&mut self, record: &RunRecord) {
        let _ = record;
    }
}

/// An observer that reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}

/// Run (or resume) the runs of `options.shard` in parallel, appending one line per finished
/// run to `out/results.jsonl`.
///
/// Before anything is written, every run of the shard is checked by
/// [`Executor::check`] and the folder is checked: a folder holding another sweep (or another
/// shard) is refused, and so is an existing sweep without `resume`. Lines are written by one
/// thread, each with a single `write_all` to a file opened for appending; a torn last line
/// left by a kill is cut away when resuming. The results file is locked while the sweep
/// runs, so two processes cannot write into one folder.
pub fn run_sweep(
    sweep: &Sweep,
    executor: &dyn Executor,
    options: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<SweepOutcome, SweepError> {
    let jobs = options.jobs.get();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("sweep-worker-{i}"))
        .build()
        .map_err(|e| SweepError::Pool {
            jobs,
            reason: e.to_string(),
        })?;
    let shard_runs: Vec<&RunSpec> = sweep.shard_runs(options.shard).collect();
    check_all(sweep, executor, &pool, &shard_runs)?;

    let (mut file, results_path) = prepare_folder(sweep, options)?;
    let read = read_and_truncate(&mut file, &results_path)?;
    let done = recorded_ids(sweep, &shard_runs, &read.records, &results_path)?;
    let pending: Vec<&RunSpec> = shard_runs
        .iter()
        .copied()
        .filter(|r| !done.contains(r.id()))
        .collect();
    let plan = Plan {
        total: sweep.runs().len(),
        in_shard: shard_runs.len(),
        already_done: shard_runs.len() - pending.len(),
    };
    observer.started(&plan);

    let abort = AtomicBool::new(false);
    let invalid: Mutex<Option<SweepError>> = Mutex::new(None);
    let (tx, rx) = sync_channel::<RunRecord>(2 * jobs);
    let mut outcome = SweepOutcome {
        plan,
        ran: 0,
        failed: 0,
    };
    let mut write_error = None;
    std::thread::scope(|scope| {
        let workers = scope.spawn(|| {
            let tx = tx;
            pool.install(|| {
                pending.par_iter().for_each_with(tx, |tx, run| {
                    if abort.load(Ordering::Relaxed) {
                        return;
                    }
                    match execute(sweep, executor, run) {
                        Ok(record) => {
                            if tx.send(record).is_err() {
                                abort.store(true, Ordering::Relaxed);
                            }
                        }
                        Err(e) => {
                            abort.store(true, Ordering::Relaxed);
                            let mut slot = invalid.lock().unwrap_or_else(|p| p.into_inner());
                            slot.get_or_insert(e);
                        }
                    }
                });
            });
        });
        for record in rx.iter() {
            if let Err(e) = append(&mut file, &record) {
                write_error = Some(SweepError::io(&results_path, e));
                break;
            }
            outcome.ran += 1;
            outcome.failed += usize::from(record.error.is_some());
            observer.finished(&record);
        }
        drop(rx);
        // A worker panic is caught per run in `execute`; a panic here would be a bug.
        let _ = workers.join();
    });
    if let Some(e) = write_error {
        return Err(e);
    }
    if let Some(e) = invalid.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(outcome)
}

/// The ids recorded in the folder, each checked to be a run of this shard.
fn recorded_ids(
    sweep: &Sweep,
    shard_runs: &[&RunSpec],
    records: &[RunRecord],
    results_path: &Path,
) -> Result<HashSet<String>, SweepError> {
    let known: HashSet<&str> = sweep.runs().iter().map(|r| r.id()).collect();
    let mine: HashSet<&str> = shard_runs.iter().map(|r| r.id()).collect();
    let mut done = HashSet::with_capacity(records.len());
    for (i, record) in records.iter().enumerate() {
        let reason = if !known.contains(record.run.as_str()) {
            format!("run {} is not part of this sweep", record.run)
        } else if !mine.contains(record.run.as_str()) {
            format!(
                "run {} belongs to another shard (a folder made by a version that dealt shards \
                 by id modulo N?); use another --out folder",
                record.run
            )
        } else {
            done.insert(record.run.clone());
            continue;
        };
        return Err(SweepError::Corrupt {
            file: results_path.display().to_string(),
            line: i + 1,
            reason,
        });
    }
    Ok(done)
}

/// Check every scenario of the shard, in parallel; the first invalid run in sweep order wins.
fn check_all(
    sweep: &Sweep,
    executor: &dyn Executor,
    pool: &rayon::ThreadPool,
    runs: &[&RunSpec],
) -> Result<(), SweepError> {
    let first_bad = pool.install(|| {
        runs.par_iter().find_map_first(|run| {
            executor
                .check(&run.scenario())
                .err()
                .map(|reason| (run, reason))
        })
    });
    match first_bad {
        None => Ok(()),
        Some((run, reason)) => Err(invalid_scenario(sweep, run, reason)),
    }
}

fn invalid_scenario(sweep: &Sweep, run: &RunSpec, reason: String) -> SweepError {
    SweepError::InvalidScenario {
        file: sweep.source().to_owned(),
        run: run.id().to_owned(),
        params: run.params_text(),
        reason,
    }
}

/// One run, as a record; `Err` only for an invalid scenario.
fn execute(sweep: &Sweep, executor: &dyn Executor, run: &RunSpec) -> Result<RunRecord, SweepError> {
    let scenario = run.scenario();
    let start = Instant::now();
    let outcome =
        catch_unwind(AssertUnwindSafe(|| executor.run(&scenario))).unwrap_or_else(|panic| {
            Err(RunFailure::failed(format!(
                "the run panicked: {}",
                panic_text(&*panic)
            )))
        });
    let wall_s = start.elapsed().as_secs_f64();
    let mut timing = Map::new();
    timing.insert("wall_s".into(), Value::from(wall_s));
    let (summary, error) = match outcome {
        Ok(summary) => (Some(summary), None),
        Err(RunFailure::Failed { message, summary }) => (summary, Some(message)),
        Err(RunFailure::Invalid(reason)) => return Err(invalid_scenario(sweep, run, reason)),
    };
    let summary = summary.map(|mut s| {
        if let Value::Object(map) = &mut s {
            for key in executor.timing_keys() {
                if let Some(v) = map.remove(*key) {
                    timing.insert((*key).to_owned(), v);
                }
            }
        }
        s
    });
    Ok(RunRecord {
        run: run.id().to_owned(),
        params: run.params().clone(),
        summary,
        error,
        timing,
    })
}

/// The message of a caught panic (`&str` or `String` payloads; anything else is
/// "(no message)"). Shared with the Python bindings, which also catch panics.
pub fn panic_text(panic: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = panic.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = panic.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".into()
    }
}

/// Append one whole line and flush it.
fn append(file: &mut File, record: &RunRecord) -> std::io::Result<()> {
    file.write_all(record.to_line().as_bytes())?;
    file.flush()
}
