//! Scenario files: parse (serde, unknown fields rejected, errors with their JSON path), then
//! validate into a [`Scenario`] whose fields are all checked values; only then can it run.
//!
//! ```
//! use synctrack_sim::scenario::{Scenario, parse_str};
//! let err = parse_str(r#"{"name": "x", "horizon": 1, "sampel_period": 0.001}"#, "inline").unwrap_err();
//! assert!(err.to_string().contains("sampel_period"));
//! ```

mod builtin;
mod registry;
mod run;
pub mod spec;
mod tagged;
mod validate;

use std::path::Path;
use std::sync::Arc;

use synctrack_graph::Graph;

pub use registry::{LawContext, LawPrototype, LawTeam, PlantContext, PlantTeam, Registry};
pub use spec::ScenarioSpec;

use crate::error::{InvalidField, SimError};
pub use crate::pipeline::{RunOutcome, RunSetup, SATURATION_WARNING};

/// A validated scenario: the run setup, the team's plants and the law, all checked. Fields
/// are private, so a scenario that passed validation stays valid.
#[derive(Clone)]
pub struct Scenario {
    spec: ScenarioSpec,
    origin: String,
    graph: Graph,
    setup: RunSetup,
    plants: Arc<dyn PlantTeam>,
    law: Arc<dyn LawPrototype>,
    initial_states: Vec<Vec<f64>>,
}

impl std::fmt::Debug for Scenario {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scenario")
            .field("origin", &self.origin)
            .field("plant", &self.spec.plant.model)
            .field("law", &self.spec.controller.law)
            .field("setup", &self.setup)
            .finish_non_exhaustive()
    }
}

fn scenario_error(origin: &str, field: InvalidField) -> SimError {
    SimError::Scenario {
        origin: origin.to_owned(),
        field,
    }
}

fn path_error<E: std::fmt::Display>(origin: &str, e: serde_path_to_error::Error<E>) -> SimError {
    let mut path = e.path().to_string();
    if path.is_empty() {
        // an empty key at the top level (`{"": 1}`) prints as no path at all; name the root
        path = ".".into();
    }
    let reason = e.into_inner().to_string();
    scenario_error(origin, InvalidField::new(path, reason))
}

/// Parse scenario JSON text (no validation beyond the shape). `origin` names the source in
/// errors.
pub fn parse_str(text: &str, origin: &str) -> Result<ScenarioSpec, SimError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let typed = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| path_error(origin, e))
        .and_then(|spec: ScenarioSpec| {
            de.end()
                .map_err(|e| scenario_error(origin, InvalidField::new(".", e.to_string())))?;
            Ok(spec)
        });
    if needs_tagged_check(&typed) {
        // The text is valid JSON up to the disturbance at least (serde read that far).
        if let Ok(value) = serde_json::from_str::<serde_json::Value>(text) {
            tagged::check_disturbance(&value).map_err(|f| scenario_error(origin, f))?;
        }
    }
    typed
}

/// Parse a scenario from a JSON value (sweeps edit values by path, then call this).
pub fn parse_value(value: serde_json::Value, origin: &str) -> Result<ScenarioSpec, SimError> {
    let typed = serde_path_to_error::deserialize(&value).map_err(|e| path_error(origin, e));
    if needs_tagged_check(&typed) {
        tagged::check_disturbance(&value).map_err(|f| scenario_error(origin, f))?;
    }
    typed
}

/// Whether the field-level checks of the `disturbance` section ([`tagged`]) should run on a
/// typed parse's outcome: after an error inside the section (serde names the section, not
/// the field), and after a success that read the fieldless `zero` kind, the one kind where
/// serde accepts fields it does not know. Any other success needs no second look (and
/// `parse_str` no second parse of the text).
fn needs_tagged_check(typed: &Result<ScenarioSpec, SimError>) -> bool {
    match typed {
        Ok(spec) => spec.disturbance == synctrack_plant::DisturbanceSpec::Zero,
        Err(SimError::Scenario { field, .. }) => {
            field.path == "disturbance" || field.path.starts_with("disturbance.")
        }
        Err(_) => false,
    }
}

impl Scenario {
    pub(crate) fn assemble(
        spec: ScenarioSpec,
        origin: &str,
        graph: Graph,
        setup: RunSetup,
        plants: Arc<dyn PlantTeam>,
        law: Arc<dyn LawPrototype>,
        initial_states: Vec<Vec<f64>>,
    ) -> Self {
        Self {
            spec,
            origin: origin.to_owned(),
            graph,
            setup,
            plants,
            law,
            initial_states,
        }
    }

    /// Read, parse and validate a scenario file with the built-in plants and laws. Errors
    /// name the file, the JSON path and the reason.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        Self::load_with(path, &Registry::builtin())
    }

    /// [`Scenario::load`] with the plants and laws of `registry`.
    pub fn load_with(path: &Path, registry: &Registry) -> Result<Self, SimError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            scenario_error(
                &origin,
                InvalidField::new(".", format!("cannot read the file: {e}")),
            )
        })?;
        Self::from_str_with(&text, &origin, registry)
    }

    /// Parse and validate JSON text.
    #[allow(clippy::should_implement_trait)]
    pub fn from_str(text: &str, origin: &str) -> Result<Self, SimError> {
        Self::from_str_with(text, origin, &Registry::builtin())
    }

    /// [`Scenario::from_str`] with the plants and laws of `registry`.
    pub fn from_str_with(text: &str, origin: &str, registry: &Registry) -> Result<Self, SimError> {
        Self::from_spec_with(parse_str(text, origin)?, origin, registry)
    }

    /// Parse and validate a JSON value.
    pub fn from_value(value: serde_json::Value, origin: &str) -> Result<Self, SimError> {
        Self::from_value_with(value, origin, &Registry::builtin())
    }

    /// [`Scenario::from_value`] with the plants and laws of `registry`.
    pub fn from_value_with(
        value: serde_json::Value,
        origin: &str,
        registry: &Registry,
    ) -> Result<Self, SimError> {
        Self::from_spec_with(parse_value(value, origin)?, origin, registry)
    }

    /// Validate a parsed scenario.
    pub fn from_spec(spec: ScenarioSpec, origin: &str) -> Result<Self, SimError> {
        Self::from_spec_with(spec, origin, &Registry::builtin())
    }

    /// [`Scenario::from_spec`] with the plants and laws of `registry`.
    pub fn from_spec_with(
        spec: ScenarioSpec,
        origin: &str,
        registry: &Registry,
    ) -> Result<Self, SimError> {
        validate::validate(spec, origin, registry).map_err(|f| scenario_error(origin, f))
    }

    /// The file as parsed (kept for provenance and for sweeps).
    pub fn spec(&self) -> &ScenarioSpec {
        &self.spec
    }
    /// Where it came from (file name or `<string>`).
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The run setup: time grid, communication, reference, record, metrics.
    pub fn setup(&self) -> &RunSetup {
        &self.setup
    }
    /// The graph active from t = 0.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }
    /// The followers' plants.
    pub fn plants(&self) -> &dyn PlantTeam {
        self.plants.as_ref()
    }
    /// The law every follower runs (a fresh copy per run).
    pub fn law(&self) -> &dyn LawPrototype {
        self.law.as_ref()
    }
    /// Initial physical states.
    pub fn initial_states(&self) -> &[Vec<f64>] {
        &self.initial_states
    }
    /// Number of followers N.
    pub fn followers(&self) -> usize {
        self.setup.followers()
    }
    /// Sample period T (s).
    pub fn sample_period(&self) -> f64 {
        self.setup.sample_period()
    }
    /// Simulated horizon (s).
    pub fn horizon(&self) -> f64 {
        self.setup.horizon()
    }
    /// Warnings raised by validation.
    pub fn warnings(&self) -> &[String] {
        self.setup.warnings()
    }

    /// The scenario's JSON Schema with the built-in plants and laws (what `synctrack
    /// schema` prints); [`Registry::json_schema`] for another registry.
    pub fn json_schema() -> serde_json::Value {
        Registry::builtin().json_schema()
    }
}
