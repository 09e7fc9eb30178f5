//! # synctrack-sweep
//!
//! Parameter sweeps over scenarios: parallel, resumable after a kill, shardable across a
//! cluster's job array. The crate knows scenarios only as JSON values; what a run *is* comes
//! from an [`Executor`] (`synctrack_sim::sweep::SimExecutor` wires the runner), so this crate does not
//! depend on the runner.
//!
//! A tour:
//! - [`SweepSpec`] is a sweep file as written: a `base` scenario (a file or inline), `set`
//!   (fixed changes), `axes` (each a dotted JSON path with a grid of `values` or seeded random
//!   `draws`) and `replicates` by seed. [`SweepSpec::check`] (or [`Sweep::from_file`])
//!   validates it and expands it into a [`Sweep`]: the Cartesian product of the axes, as
//!   [`RunSpec`]s. A path missing from the base scenario is an error, never created.
//! - Every run has a stable id ([`id::run_id`]): SHA-256 of the canonical JSON of its sorted
//!   `(path, value)` assignments, so it depends on the parameters only, not on the order of
//!   the axes or of the runs.
//! - [`run_sweep`] runs a [`Shard`] of the sweep on a thread pool of its own, appending one
//!   [`RunRecord`] line per finished run to `results.jsonl` (one writer, one `write_all` per
//!   line) next to a `sweep.json` [`Manifest`]. With `resume` it skips the recorded ids and
//!   cuts away a torn last line, so a sweep killed at any moment completes with no run lost
//!   or duplicated. A failed (diverged) run is a record with an `error`, not a sweep failure.
//! - [`merge()`] combines shard folders and reports missing and duplicate runs.
//!
//! ```
//! use serde_json::{json, Value};
//! use synctrack_sweep::{SweepSpec, Shard};
//!
//! let spec = SweepSpec::from_json_str(r#"{
//!     "base": {"controller": {"k": 3.0}, "seed": 0},
//!     "axes": [{"path": "controller.k", "values": [1.0, 3.0, 10.0]}],
//!     "replicates": {"count": 2}
//! }"#, "inline.json")?;
//! let sweep = spec.check(std::path::Path::new("."), "inline.json")?;
//! assert_eq!(sweep.runs().len(), 6);
//! let last = &sweep.runs()[5];
//! assert_eq!(last.scenario(), json!({"controller": {"k": 10.0}, "seed": 1}));
//! // Two shards split the runs between them, evenly.
//! let halves: Vec<usize> = (1..=2)
//!     .map(|k| sweep.shard_runs(Shard::new(k, 2).unwrap()).count())
//!     .collect();
//! assert_eq!(halves, [3, 3]);
//! # Ok::<(), synctrack_sweep::SweepError>(())
//! ```
#![warn(missing_docs)]

mod draws;
mod error;
mod folder;
pub mod id;
mod manifest;
mod merge;
mod path;
mod results;
mod run;
mod shard;
mod spec;
mod sweep;

pub use draws::SIGNIFICANT_DIGITS;
pub use error::SweepError;
pub use manifest::{MANIFEST_FILE, MANIFEST_FORMAT, Manifest, ManifestRun};
pub use merge::{MergeReport, merge};
pub use results::{RESULTS_FILE, RunRecord, read_results};
pub use run::{
    Executor, Observer, Plan, RunFailure, RunOptions, Silent, SweepOutcome, panic_text, run_sweep,
};
pub use shard::Shard;
pub use spec::{AxisSpec, Base, DrawSpec, ReplicatesSpec, Scale, SweepSpec};
pub use sweep::{MAX_RUNS, RunSpec, Sweep};
