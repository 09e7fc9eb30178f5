//! Scenario files: parse (serde, unknown fields rejected, errors with their JSON path), then
//! validate into a [`Scenario`] whose fields are all checked values; only then can it run.
//!
//! ```
//! use synctrack_sim::scenario::{Scenario, parse_str};
//! let err = parse_str(r#"{"name": "x", "horizon": 1, "sampel_period": 0.001}"#, "inline").unwrap_err();
//! assert!(err.to_string().contains("sampel_period"));
//! ```

mod run;
pub mod spec;
mod validate;

use std::path::Path;
use std::sync::Arc;

use synctrack_control::ValidSyncLawParams;
use synctrack_graph::Graph;
use synctrack_nn::RbfNetwork;
use synctrack_plant::{Disturbance, XCell50};

pub use run::RunOutcome;
pub use spec::ScenarioSpec;

use crate::comm::CommModel;
use crate::error::{InvalidField, SimError};
use crate::integrate::Integrator;
use crate::noise::MeasurementNoise;
use crate::output::TopologySummary;
use crate::reference::FilterReference;

/// A validated scenario: everything the runner needs, already checked.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file as parsed (kept for provenance and for sweeps).
    pub spec: ScenarioSpec,
    /// Where it came from (file name or `<string>`).
    pub origin: String,
    /// Number of followers N.
    pub followers: usize,
    /// Sample period T (s).
    pub sample_period: f64,
    /// Index of the last sample, `K = horizon / T`.
    pub last_sample: u64,
    /// The graph active from t = 0.
    pub graph: Graph,
    /// The communication model (topologies with delays, loss).
    pub comm: CommModel,
    /// One plant per follower (perturbed when the scenario has uncertainty).
    pub plants: Vec<XCell50>,
    /// Initial physical states.
    pub initial_states: Vec<Vec<f64>>,
    /// Per-follower input disturbance; `None` when it is zero for everyone.
    pub disturbances: Option<Vec<Disturbance>>,
    /// The leader's filter and its initial state.
    pub reference: FilterReference,
    /// `x_d(0)`.
    pub reference_state: Vec<f64>,
    /// The law's parameters.
    pub law: ValidSyncLawParams,
    /// The shared RBF network.
    pub nn: Arc<RbfNetwork>,
    /// Measurement noise, if any.
    pub noise: Option<MeasurementNoise>,
    /// Integration method.
    pub integrator: Integrator,
    /// Record every this many samples.
    pub record_every: u64,
    /// Recorded followers (1-based).
    pub record_agents: Vec<usize>,
    /// Errors count from this time on.
    pub metrics_after: f64,
    /// Theorem 1 per topology.
    pub topology: Vec<TopologySummary>,
    /// Warnings raised by validation.
    pub warnings: Vec<String>,
}

fn scenario_error(origin: &str, field: InvalidField) -> SimError {
    SimError::Scenario {
        origin: origin.to_owned(),
        field,
    }
}

fn path_error<E: std::fmt::Display>(origin: &str, e: serde_path_to_error::Error<E>) -> SimError {
    let path = e.path().to_string();
    let reason = e.into_inner().to_string();
    scenario_error(origin, InvalidField::new(path, reason))
}

/// Parse scenario JSON text (no validation beyond the shape). `origin` names the source in
/// errors.
pub fn parse_str(text: &str, origin: &str) -> Result<ScenarioSpec, SimError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let spec: ScenarioSpec =
        serde_path_to_error::deserialize(&mut de).map_err(|e| path_error(origin, e))?;
    de.end()
        .map_err(|e| scenario_error(origin, InvalidField::new(".", e.to_string())))?;
    Ok(spec)
}

/// Parse a scenario from a JSON value (sweeps edit values by path, then call this).
pub fn parse_value(value: serde_json::Value, origin: &str) -> Result<ScenarioSpec, SimError> {
    serde_path_to_error::deserialize(value).map_err(|e| path_error(origin, e))
}

impl Scenario {
    /// Read, parse and validate a scenario file. Errors name the file, the JSON path and the
    /// reason.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            scenario_error(
                &origin,
                InvalidField::new(".", format!("cannot read the file: {e}")),
            )
        })?;
        Self::from_str(&text, &origin)
    }

    /// Parse and validate JSON text.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str, origin: &str) -> Result<Self, SimError> {
        Self::from_spec(parse_str(text, origin)?, origin)
    }

    /// Parse and validate a JSON value.
    pub fn from_value(value: serde_json::Value, origin: &str) -> Result<Self, SimError> {
        Self::from_spec(parse_value(value, origin)?, origin)
    }

    /// Validate a parsed scenario.
    pub fn from_spec(spec: ScenarioSpec, origin: &str) -> Result<Self, SimError> {
        validate::validate(spec, origin).map_err(|f| scenario_error(origin, f))
    }

    /// Simulated horizon (s).
    pub fn horizon(&self) -> f64 {
        self.last_sample as f64 * self.sample_period
    }

    /// The scenario's JSON Schema (what `synctrack schema` prints).
    pub fn json_schema() -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(ScenarioSpec)).unwrap_or(serde_json::Value::Null)
    }
}
