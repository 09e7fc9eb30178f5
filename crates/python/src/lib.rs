//! # synctrack-python
//!
//! The native half of the Python package `synctrack` (`synctrack._native`). It wraps the
//! library crates directly: a scenario is validated and run by `synctrack-sim` exactly as
//! `synctrack run` does, a graph is certified by `synctrack-graph` as `synctrack graph check`
//! does, a sweep is run by `synctrack-sweep` with `synctrack_sim::sweep::SimExecutor`.
//!
//! The Python half (`python/synctrack/__init__.py`) turns what this module returns into the
//! public API: JSON text into dicts, column bytes into numpy arrays, the result object. See
//! `docs/python.md`.
//!
//! Every entry point:
//! - runs the work on a thread of its own while the calling thread waits with the GIL
//!   released, waking every 50 ms to call `PyErr_CheckSignals`; a Ctrl-C sets a stop flag
//!   that the runner polls after every sample ([`synctrack_sim::observe::StopFlag`]), and
//!   the call raises `KeyboardInterrupt` once the worker has stopped;
//! - catches panics, so no Rust panic reaches Python: it becomes a `RuntimeError`.

use std::num::NonZeroUsize;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use synctrack_graph::{CertifyOptions, DEFAULT_DENSE_LIMIT, GraphError, GraphSource};
use synctrack_sim::SimError;
use synctrack_sim::observe::StopFlag;
use synctrack_sim::scenario::{Registry, Scenario};
use synctrack_sim::sweep::SimExecutor;
use synctrack_sweep::{
    Observer, Plan, RESULTS_FILE, RunOptions, RunRecord, Shard, Sweep, SweepError, SweepSpec,
    panic_text, run_sweep,
};

/// How often the waiting thread looks for a Ctrl-C (and reports sweep progress).
const POLL: Duration = Duration::from_millis(50);

fn panic_error(panic: &(dyn std::any::Any + Send)) -> PyErr {
    PyRuntimeError::new_err(format!(
        "synctrack internal error (a Rust panic, please report it): {}",
        panic_text(panic)
    ))
}

/// Run `f` under `catch_unwind` with the GIL held (parsing, conversions).
fn guarded<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| Err(panic_error(p.as_ref())))
}

/// Run `work` on a thread of its own with the GIL released, polling for Ctrl-C: a pending
/// signal sets `stop` (which `work` must honour promptly), and its exception is raised once
/// `work` has returned. `tick` is called with the GIL held after every wake-up (progress);
/// an error from it also sets `stop` and is raised.
fn interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
    mut tick: impl FnMut(Python<'_>) -> PyResult<()>,
) -> PyResult<T> {
    let waiter = std::thread::current();
    std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let result = catch_unwind(AssertUnwindSafe(work));
            waiter.unpark();
            result
        });
        let mut raised: Option<PyErr> = None;
        loop {
            let finished = worker.is_finished();
            let signal = py.check_signals().and_then(|()| tick(py));
            if let Err(e) = signal {
                stop.store(true, Ordering::Relaxed);
                raised.get_or_insert(e);
            }
            if finished {
                break;
            }
            py.detach(|| std::thread::park_timeout(POLL));
        }
        let result = worker.join().unwrap_or_else(Err);
        match (raised, result) {
            (Some(e), _) => Err(e),
            (None, Ok(value)) => Ok(value),
            (None, Err(panic)) => Err(panic_error(panic.as_ref())),
        }
    })
}

/// `synctrack.<name>` (the exception classes live in the Python half of the package).
fn error_class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("synctrack._errors")?.getattr(name)
}

/// An instance of `synctrack.<class>(message, path, reason)` as a `PyErr`.
fn raise(
    py: Python<'_>,
    class: &str,
    message: String,
    path: Option<String>,
    reason: Option<String>,
) -> PyErr {
    match error_class(py, class).and_then(|c| c.call1((message, path, reason))) {
        Ok(instance) => PyErr::from_value(instance),
        Err(e) => e,
    }
}

fn scenario_error(py: Python<'_>, e: SimError) -> PyErr {
    match &e {
        SimError::Scenario { field, .. } => raise(
            py,
            "ScenarioError",
            e.to_string(),
            Some(field.path.clone()),
            Some(field.reason.clone()),
        ),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

fn graph_error(py: Python<'_>, message: String, e: Option<&GraphError>) -> PyErr {
    let path = e.and_then(GraphError::field_path);
    let reason = e.map(GraphError::to_string);
    raise(py, "GraphError", message, path, reason)
}

fn sweep_error(py: Python<'_>, e: SweepError) -> PyErr {
    if e.is_bad_input() {
        raise(py, "SweepError", e.to_string(), None, None)
    } else {
        PyRuntimeError::new_err(e.to_string())
    }
}

/// `f64`s as native-endian bytes, for `numpy.frombuffer(..., dtype=float64)`.
fn f64_bytes(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_ne_bytes()).collect()
}

/// Validate a scenario: `source` is a file path (`is_path`) or JSON text named `origin` in
/// messages.
fn load_scenario(source: &str, origin: &str, is_path: bool) -> Result<Scenario, SimError> {
    if is_path {
        Scenario::load(Path::new(source))
    } else {
        Scenario::from_str(source, origin)
    }
}

/// Validate and run a scenario. Returns `(summary_json, columns, warnings, error)`:
/// summary.json's text, the trace.csv columns in file order as `(name, bytearray of f64)`,
/// the warnings `synctrack run` prints, and the divergence message of a run that stopped
/// early (its trace and summary are still returned).
#[pyfunction]
#[pyo3(signature = (source, origin, is_path))]
#[allow(clippy::type_complexity)]
fn run<'py>(
    py: Python<'py>,
    source: &str,
    origin: &str,
    is_path: bool,
) -> PyResult<(
    String,
    Vec<(String, Bound<'py, PyByteArray>)>,
    Vec<String>,
    Option<String>,
)> {
    let scenario =
        guarded(|| load_scenario(source, origin, is_path).map_err(|e| scenario_error(py, e)))?;
    let stop = AtomicBool::new(false);
    let outcome = interruptible(
        py,
        &stop,
        || {
            let outcome = scenario.run(&mut [&mut StopFlag(&stop)])?;
            let summary = scenario.summary(&outcome).to_json()?;
            let columns: Vec<(String, Vec<u8>)> = outcome
                .trace
                .columns()
                .into_iter()
                .map(|(name, series)| (name, f64_bytes(series)))
                .collect();
            Ok::<_, SimError>((outcome, summary, columns))
        },
        |_| Ok(()),
    )?;
    let (outcome, summary, columns) = outcome.map_err(|e| scenario_error(py, e))?;
    let mut warnings = scenario.warnings().to_vec();
    warnings.extend(outcome.run_warnings());
    let columns = columns
        .into_iter()
        .map(|(name, bytes)| (name, PyByteArray::new(py, &bytes)))
        .collect();
    Ok((
        summary,
        columns,
        warnings,
        outcome.error.as_ref().map(ToString::to_string),
    ))
}

/// Check a graph against Theorem 1: the JSON text `synctrack graph check --json` prints.
#[pyfunction]
#[pyo3(signature = (source, origin, is_path, dense_limit = DEFAULT_DENSE_LIMIT))]
fn graph_check(
    py: Python<'_>,
    source: &str,
    origin: &str,
    is_path: bool,
    dense_limit: usize,
) -> PyResult<String> {
    let text = if is_path {
        std::fs::read_to_string(source)
            .map_err(|e| graph_error(py, format!("cannot read graph file `{source}`: {e}"), None))?
    } else {
        source.to_owned()
    };
    let graph = guarded(|| {
        GraphSource::from_json_str(&text)
            .and_then(|s| s.build())
            .map_err(|e| graph_error(py, format!("graph `{origin}`: {e}"), Some(&e)))
    })?;
    let stop = AtomicBool::new(false);
    let cert = interruptible(
        py,
        &stop,
        || synctrack_graph::certify(&graph, &CertifyOptions { dense_limit }),
        |_| Ok(()),
    )?;
    guarded(|| {
        serde_json::to_string_pretty(&cert)
            .map_err(|e| PyRuntimeError::new_err(format!("cannot serialise the certificate: {e}")))
    })
}

/// The scenario JSON Schema, as the text `synctrack schema` prints.
#[pyfunction]
fn schema() -> PyResult<String> {
    guarded(|| {
        serde_json::to_string_pretty(&Registry::builtin().json_schema())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    })
}

/// What the sweep's observer saw, for the waiting thread to report.
#[derive(Default)]
struct Counts {
    plan: Option<Plan>,
    done: usize,
    failed: usize,
    lost_tracking: usize,
}

struct Shared<'a>(&'a Mutex<Counts>);

impl Observer for Shared<'_> {
    fn started(&mut self, plan: &Plan) {
        self.0.lock().unwrap_or_else(|p| p.into_inner()).plan = Some(*plan);
    }
    fn finished(&mut self, record: &RunRecord) {
        let mut c = self.0.lock().unwrap_or_else(|p| p.into_inner());
        c.done += 1;
        c.failed += usize::from(record.error.is_some());
        let status = record.summary.as_ref().map(|s| &s["status"]);
        c.lost_tracking += usize::from(status.is_some_and(|s| s == "lost_tracking"));
    }
}

/// Run (or resume) a sweep into `out`, as `synctrack sweep` does. `progress(done, todo,
/// failed)` is called from the calling thread whenever runs have finished. Returns a dict of
/// counts and the results path.
#[pyfunction]
#[pyo3(signature = (source, origin, is_path, out, jobs = None, shard = None, resume = false, progress = None))]
fn sweep<'py>(
    py: Python<'py>,
    source: &str,
    origin: &str,
    is_path: bool,
    out: PathBuf,
    jobs: Option<usize>,
    shard: Option<(u32, u32)>,
    resume: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let bad = |m: String| raise(py, "SweepError", m, None, None);
    let sweep = guarded(|| {
        let parsed = if is_path {
            Sweep::from_file(Path::new(source))
        } else {
            SweepSpec::from_json_str(source, origin).and_then(|s| s.check(Path::new("."), origin))
        };
        parsed.map_err(|e| sweep_error(py, e))
    })?;
    let jobs = match jobs {
        Some(0) => return Err(bad("jobs: must be at least 1".into())),
        Some(n) => NonZeroUsize::new(n).unwrap_or(NonZeroUsize::MIN),
        None => std::thread::available_parallelism().unwrap_or(NonZeroUsize::MIN),
    };
    let shard = match shard {
        None => Shard::ALL,
        Some((k, n)) => Shard::new(k, n).map_err(|e| bad(format!("shard: {e}")))?,
    };
    let options = RunOptions {
        out: out.clone(),
        jobs,
        shard,
        resume,
    };
    let stop = AtomicBool::new(false);
    let counts = Mutex::new(Counts::default());
    let mut reported = usize::MAX;
    let outcome = interruptible(
        py,
        &stop,
        || {
            let executor = SimExecutor::new(origin, Registry::builtin()).with_stop(&stop);
            run_sweep(&sweep, &executor, &options, &mut Shared(&counts))
        },
        |_| {
            let Some(cb) = &progress else { return Ok(()) };
            let (plan, done, failed) = {
                let c = counts.lock().unwrap_or_else(|p| p.into_inner());
                (c.plan, c.done, c.failed)
            };
            let Some(plan) = plan else { return Ok(()) };
            if done != reported {
                reported = done;
                cb.call1((done, plan.in_shard - plan.already_done, failed))?;
            }
            Ok(())
        },
    )?;
    let outcome = outcome.map_err(|e| sweep_error(py, e))?;
    let lost = counts
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .lost_tracking;
    let d = PyDict::new(py);
    d.set_item("total", outcome.plan.total)?;
    d.set_item("in_shard", outcome.plan.in_shard)?;
    d.set_item("already_done", outcome.plan.already_done)?;
    d.set_item("ran", outcome.ran)?;
    d.set_item("failed", outcome.failed)?;
    d.set_item("lost_tracking", lost)?;
    d.set_item("results", out.join(RESULTS_FILE))?;
    Ok(d)
}

/// Panics on purpose: the tests check that it arrives as a `RuntimeError`, not a panic.
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    let stop = AtomicBool::new(false);
    interruptible(py, &stop, || panic!("deliberate test panic"), |_| Ok(()))
}

/// The native module `synctrack._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(graph_check, m)?)?;
    m.add_function(wrap_pyfunction!(schema, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("DEFAULT_DENSE_LIMIT", DEFAULT_DENSE_LIMIT)?;
    Ok(())
}
