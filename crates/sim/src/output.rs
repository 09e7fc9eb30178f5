//! What a run writes: `trace.csv` and `summary.json` (names fixed by
//! `shared/notes/interfaces.md`).
//!
//! Numbers in the CSV are printed in the shortest form that reads back to the same `f64`
//! (zmij), so equal runs give byte-identical files.

use std::io::{self, Write};

use serde::Serialize;

use crate::error::Divergence;
use crate::metrics::{AdaptationStats, ControlStats, InternalStats, Metrics, Tracking};
use crate::trace::Trace;

/// Write `trace` as CSV: header `t,y_d,y_1,u_1,s_1,theta_norm_1,phi_hat_1,eta_1,…` (one group
/// per recorded follower, by its id), then one row per recorded sample.
pub fn write_trace_csv<W: Write>(trace: &Trace, mut w: W) -> io::Result<()> {
    let mut line = String::with_capacity(64 + trace.agents.len() * 128);
    line.push_str("t,y_d");
    for id in &trace.agent_ids {
        for name in ["y", "u", "s", "theta_norm", "phi_hat", "eta"] {
            line.push(',');
            line.push_str(name);
            line.push('_');
            line.push_str(&id.to_string());
        }
    }
    line.push('\n');
    w.write_all(line.as_bytes())?;
    let mut buf = zmij::Buffer::new();
    for k in 0..trace.len() {
        line.clear();
        line.push_str(buf.format(trace.t[k]));
        line.push(',');
        line.push_str(buf.format(trace.y_d[k]));
        for a in &trace.agents {
            for v in [
                a.y[k],
                a.u[k],
                a.s[k],
                a.theta_norm[k],
                a.phi_hat[k],
                a.eta[k],
            ] {
                line.push(',');
                line.push_str(buf.format(v));
            }
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.flush()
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

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario seed.
    pub seed: u64,
    /// `"ok"` or `"diverged"`.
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
            status: if error.is_some() { "diverged" } else { "ok" }.to_owned(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_header_and_rows_follow_the_interface() {
        let mut tr = Trace::with_agent_ids(vec![2, 7]);
        tr.t = vec![0.0, 0.01];
        tr.y_d = vec![5.5, 5.25];
        for (i, a) in tr.agents.iter_mut().enumerate() {
            let v = i as f64;
            a.y = vec![v, v + 0.5];
            a.u = vec![-1.0, 1e-7];
            a.s = vec![0.0, 0.0];
            a.theta_norm = vec![0.0, 2.0];
            a.phi_hat = vec![0.0, 3.0];
            a.eta = vec![95.3567, 95.0];
        }
        let mut out = Vec::new();
        write_trace_csv(&tr, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "t,y_d,y_2,u_2,s_2,theta_norm_2,phi_hat_2,eta_2,y_7,u_7,s_7,theta_norm_7,phi_hat_7,eta_7"
        );
        assert_eq!(lines.len(), 3);
        // Every field reads back to the same number (shortest round-trip printing).
        let row: Vec<f64> = lines[2].split(',').map(|f| f.parse().unwrap()).collect();
        assert_eq!(
            row,
            vec![
                0.01, 5.25, 0.5, 1e-7, 0.0, 2.0, 3.0, 95.0, 1.5, 1e-7, 0.0, 2.0, 3.0, 95.0
            ]
        );
    }
}
