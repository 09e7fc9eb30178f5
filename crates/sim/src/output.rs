//! What a run writes: `trace.csv` and `summary.json` (names fixed by
//! `docs/interfaces.md`). The trace's columns, writer and reader live in [`crate::trace`].

use std::io::{self, Write};

use serde::Serialize;

use crate::error::Divergence;
use crate::metrics::{AdaptationStats, ControlStats, InternalStats, Metrics, Tracking};
use crate::trace::Trace;

/// Write `trace` as CSV (the contract lives in [`crate::trace`]).
pub fn write_trace_csv<W: Write>(trace: &Trace, w: W) -> io::Result<()> {
    crate::trace::write_csv(trace, w)
}

/// `summary.performance`: the only fields that differ between equal runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Performance {
    /// Wall-clock time of the simulation loop (s).
    pub wall_s: f64,
    /// Samples at which inputs were computed.
    pub control_steps: u64,
    /// Agent-periods integrated.
    pub agent_steps: u64,
    /// `agent_steps / wall_s`.
    pub agent_steps_per_s: f64,
    /// Rayon threads available to the run.
    pub threads: usize,
}

/// Theorem 1 at a glance, for each topology of the run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TopologySummary {
    /// Index in the switching schedule (0 for a fixed graph).
    pub phase: usize,
    /// First time at which it is active (s).
    pub from_t: f64,
    /// Whether every follower is reachable from the leader (Theorem 1's hypothesis).
    pub spanning_tree: bool,
    /// Followers not reachable from the leader.
    pub unreachable: Vec<usize>,
    /// Number of links.
    pub links: usize,
}

impl TopologySummary {
    /// Theorem 1 at a glance for `graph`, active from sample time `from_t` as phase `phase`.
    pub fn of(phase: usize, from_t: f64, graph: &synctrack_graph::Graph) -> Self {
        let reach = graph.reachability();
        Self {
            phase,
            from_t,
            spanning_tree: reach.spanning_tree(),
            unreachable: reach.unreachable().to_vec(),
            links: graph.edges().len(),
        }
    }
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunError {
    /// Time of the bad sample (s).
    pub t: f64,
    /// Follower (1-based).
    pub agent: usize,
    /// What went wrong.
    pub reason: String,
}

impl From<&Divergence> for RunError {
    fn from(d: &Divergence) -> Self {
        Self {
            t: d.t,
            agent: d.agent,
            reason: d.reason.clone(),
        }
    }
}

/// A completed run whose inputs sat on their limits in more than this fraction of the
/// (sample, follower) pairs after `metrics.after` has lost tracking: the loop is no longer the
/// one the law was designed for (a sample rate too slow for the gains, see `docs/studies.md`).
/// The paper scenario has 0; its 850 Hz and 500 Hz variants, which no longer track, have 0.16
/// and 0.83.
pub const LOST_TRACKING_SATURATION: f64 = 0.1;

/// `summary.status`: see [`Summary::status`].
fn status(error: Option<&Divergence>, metrics: &Metrics) -> &'static str {
    if error.is_some() {
        "diverged"
    } else if metrics.control.saturated_fraction_after > LOST_TRACKING_SATURATION {
        "lost_tracking"
    } else {
        "ok"
    }
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario seed.
    pub seed: u64,
    /// How the run ended: `"diverged"` (it stopped early, see `error`), `"lost_tracking"` (it
    /// ran to the end inside the envelope, but more than [`LOST_TRACKING_SATURATION`] of the
    /// input samples after `metrics.after` sat on their limits), or `"ok"`.
    pub status: String,
    /// Set when the run diverged.
    pub error: Option<RunError>,
    /// Number of followers.
    pub followers: usize,
    /// Time of the last computed sample (s).
    pub t_final: f64,
    /// Sample period (s).
    pub sample_period: f64,
    /// Tracking errors.
    pub tracking: Tracking,
    /// Inputs.
    pub control: ControlStats,
    /// Adaptive parameters.
    pub adaptation: AdaptationStats,
    /// Internal dynamics.
    pub internal: InternalStats,
    /// Theorem 1 per topology.
    pub topology: Vec<TopologySummary>,
    /// Warnings raised while loading the scenario, then warnings about the run (heavy input
    /// saturation after `metrics.after`, see `RunOutcome::run_warnings`).
    pub warnings: Vec<String>,
    /// Timing (varies between equal runs).
    pub performance: Performance,
}

impl Summary {
    /// Assemble from the metrics and the run's bookkeeping.
    pub fn new(
        scenario: &str,
        seed: u64,
        followers: usize,
        sample_period: f64,
        t_final: f64,
        metrics: Metrics,
        error: Option<&Divergence>,
        topology: Vec<TopologySummary>,
        warnings: Vec<String>,
        performance: Performance,
    ) -> Self {
        Self {
            scenario: scenario.to_owned(),
            seed,
            status: status(error, &metrics).to_owned(),
            error: error.map(RunError::from),
            followers,
            t_final,
            sample_period,
            tracking: metrics.tracking,
            control: metrics.control,
            adaptation: metrics.adaptation,
            internal: metrics.internal,
            topology,
            warnings,
            performance,
        }
    }

    /// Pretty JSON with a trailing newline.
    pub fn to_json(&self) -> serde_json::Result<String> {
        let mut s = serde_json::to_string_pretty(self)?;
        s.push('\n');
        Ok(s)
    }
}
