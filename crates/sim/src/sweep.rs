//! The sweep executor of `synctrack-sim`: what one run of a `synctrack-sweep` sweep is, for
//! the `synctrack sweep` command and the Python bindings alike.

use std::sync::atomic::{AtomicBool, Ordering};

use serde_json::Value;
use synctrack_sweep::{Executor, RunFailure};

use crate::SimError;
use crate::observe::StopFlag;
use crate::scenario::{Registry, Scenario};

/// Validate and run each scenario with `synctrack-sim`, exactly as `synctrack run` does.
/// `summary.performance` (wall-clock figures) goes into the record's `timing`; a diverged run
/// is a record with its error and the summary up to then.
///
/// With [`SimExecutor::with_stop`], setting the flag stops the runs in flight and the sweep:
/// an interrupted run is reported as [`RunFailure::Invalid`], which ends the sweep without
/// recording that run, so `resume` runs it again.
pub struct SimExecutor<'a> {
    origin: String,
    registry: Registry,
    stop: Option<&'a AtomicBool>,
}

impl<'a> SimExecutor<'a> {
    /// An executor for the scenarios of the sweep file `origin` (named in errors), with the
    /// plants and laws of `registry`.
    pub fn new(origin: impl Into<String>, registry: Registry) -> Self {
        SimExecutor {
            origin: origin.into(),
            registry,
            stop: None,
        }
    }

    /// Stop the sweep when `flag` is set.
    pub fn with_stop(mut self, flag: &'a AtomicBool) -> Self {
        self.stop = Some(flag);
        self
    }

    fn scenario(&self, value: &Value) -> Result<Scenario, String> {
        Scenario::from_value_with(value.clone(), &self.origin, &self.registry).map_err(
            |e| match e {
                SimError::Scenario { field, .. } => field.to_string(),
                other => other.to_string(),
            },
        )
    }
}

impl Executor for SimExecutor<'_> {
    fn check(&self, scenario: &Value) -> Result<(), String> {
        self.scenario(scenario).map(|_| ())
    }

    fn run(&self, scenario: &Value) -> Result<Value, RunFailure> {
        let scenario = self.scenario(scenario).map_err(RunFailure::Invalid)?;
        let result = match self.stop {
            Some(flag) if flag.load(Ordering::Relaxed) => {
                return Err(RunFailure::Invalid("interrupted".into()));
            }
            Some(flag) => scenario.run(&mut [&mut StopFlag(flag)]),
            None => scenario.run(&mut []),
        };
        let outcome = result.map_err(|e| {
            if e.is_bad_input() || matches!(e, SimError::Interrupted { .. }) {
                RunFailure::Invalid(e.to_string())
            } else {
                RunFailure::failed(e.to_string())
            }
        })?;
        let summary = serde_json::to_value(scenario.summary(&outcome))
            .map_err(|e| RunFailure::failed(format!("cannot encode the summary: {e}")))?;
        match &outcome.error {
            None => Ok(summary),
            Some(divergence) => Err(RunFailure::Failed {
                message: divergence.to_string(),
                summary: Some(summary),
            }),
        }
    }

    fn timing_keys(&self) -> &[&str] {
        &["performance"]
    }
}
