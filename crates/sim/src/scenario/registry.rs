//! Plants and laws by name: what a scenario file's `plant.model` and `controller.law` choose.
//!
//! A [`Registry`] maps names to builders. [`Registry::builtin`] holds `xcell50`, `chain` and
//! `quadrotor_altitude`, the paper's law `sync` (aliases `synchronised`, `synchronized`,
//! `paper`) with its baselines `no_nn` and `full_information`, and the published laws it is
//! compared with, `zhang_lewis` and `feedback_linearising`. A user crate adds its own
//! with [`Registry::plant`] and [`Registry::law`]; each parses its own section of the file
//! with its own serde type (so its errors carry the JSON path), and the registry's
//! [`Registry::json_schema`] documents every choice.
//!
//! ```
//! use synctrack_control::{ControlLaw, ControlOutput, Observation};
//! use synctrack_sim::scenario::{Registry, Scenario};
//!
//! /// A proportional law on the filtered error, with its gain from the scenario file.
//! #[derive(Clone, serde::Deserialize, schemars::JsonSchema)]
//! #[serde(deny_unknown_fields)]
//! struct Pd { lambda: Vec<f64>, k: f64 }
//! impl ControlLaw for Pd {
//!     fn relative_degree(&self) -> usize { self.lambda.len() + 1 }
//!     fn control(&mut self, o: &Observation<'_>) -> ControlOutput {
//!         let rho = self.relative_degree();
//!         let e = |m: usize| o.x[m] - o.reference[m];
//!         let s = (0..rho - 1).map(|m| self.lambda[m] * e(m)).sum::<f64>() + e(rho - 1);
//!         ControlOutput { u: -self.k * s, s, saturated: false }
//!     }
//!     fn adapt(&mut self, _dt: f64) {}
//! }
//!
//! let mut registry = Registry::builtin();
//! registry.law("pd", "u = −k s", |p: Pd, _ctx| Ok(p));
//! assert!(registry.law_names().contains(&"pd".to_string()));
//! let text = r#"{"name": "pd", "horizon": 1, "sample_period": 0.01,
//!   "graph": {"followers": 1, "edges": [{"from": 0, "to": 1}]},
//!   "plant": {"model": "chain", "params": {"order": 1, "g0": 1}, "initial_states": [[0]]},
//!   "reference": {"denominator": [1, 1], "gain": 1, "h_ref": {"offset": 1},
//!                 "initial_state": [1]},
//!   "controller": {"law": "pd", "lambda": [], "k": 5, "kp": 1}}"#;
//! let err = Scenario::from_str_with(text, "inline", &registry).unwrap_err();
//! assert!(err.to_string().contains("controller.kp"), "{err}");
//! let ok = text.replace(r#", "kp": 1"#, "");
//! let outcome = Scenario::from_str_with(&ok, "inline", &registry).unwrap().run(&mut []).unwrap();
//! assert!(outcome.error.is_none());
//! ```

use std::collections::BTreeMap;
use std::fmt;
use std::sync::{Arc, LazyLock};

use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};
use synctrack_control::{ControlLaw, ReferenceMode, SyncLaw};
use synctrack_nn::RbfNetwork;
use synctrack_plant::{Plant, UncertaintySpec};

use crate::error::{InvalidField, SimError};
use crate::observe::Observer;
use crate::pipeline::{RunOutcome, RunSetup, run};
use crate::runner::Team;

/// What a plant builder knows besides its own parameters.
#[derive(Debug, Clone, Copy)]
pub struct PlantContext<'a> {
    /// Number of followers N: return one plant per follower.
    pub followers: usize,
    /// The scenario seed.
    pub seed: u64,
    /// The scenario's `uncertainty` section, if any (a plant that cannot be perturbed
    /// should reject it). Its `seed` is already resolved: the section's own seed, else the
    /// scenario seed, so [`UncertaintySpec::factors`] draws the stream the file asks for.
    pub uncertainty: Option<&'a UncertaintySpec>,
}

/// What a law builder knows about the plants it will control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawContext {
    /// Number of followers N.
    pub followers: usize,
    /// The plants' relative degree ρ.
    pub relative_degree: usize,
    /// The plants' internal dimension dim η.
    pub internal_dim: usize,
    /// The plants' sign of g(x), ±1.
    pub control_direction: f64,
    /// The scenario seed.
    pub seed: u64,
}

/// The followers' plants, erased over the plant type so that a scenario can hold any.
pub trait PlantTeam: Send + Sync {
    /// Number of plants.
    fn followers(&self) -> usize;
    /// State dimension n.
    fn state_dim(&self) -> usize;
    /// Relative degree ρ.
    fn relative_degree(&self) -> usize;
    /// Internal dimension dim η.
    fn internal_dim(&self) -> usize;
    /// Sign of g(x).
    fn control_direction(&self) -> f64;
    /// Why state `x` is outside follower `agent`'s (0-based) envelope, if it is.
    fn envelope_violation(&self, agent: usize, x: &[f64]) -> Option<String>;
    /// `(b(x), g(x))` of follower `agent` (0-based): each follower may have its own
    /// parameters.
    fn normal_form(&self, agent: usize, x: &[f64]) -> (f64, f64);
    /// Run these plants with `laws` from `initial_states` on `setup`.
    fn run(
        &self,
        setup: &RunSetup,
        initial_states: &[Vec<f64>],
        laws: LawTeam,
        extra: &mut [&mut dyn Observer],
    ) -> Result<RunOutcome, SimError>;
}

/// A team's laws. The paper's law keeps its own variant so that it stays monomorphised (and
/// inlined) on every plant; any other law runs behind a `Box<dyn ControlLaw>`.
pub enum LawTeam {
    /// `sync`, `no_nn`, `full_information`.
    Paper(Vec<SyncLaw<RbfNetwork>>),
    /// Any other law.
    Custom(Vec<Box<dyn ControlLaw>>),
}

/// One validated law, cloned into a fresh team for every run.
pub trait LawPrototype: Send + Sync {
    /// N fresh laws (initial adaptive state).
    fn team(&self, followers: usize) -> LawTeam;
    /// Which reference the law asks for.
    fn reference_mode(&self) -> ReferenceMode;
    /// Its saturation, if any.
    fn input_limit(&self) -> Option<f64>;
    /// Its diagnostics.
    fn diagnostic_names(&self) -> Vec<String>;
}

/// [`PlantTeam`] for any concrete plant type: one plant per follower, each behind an `Arc`.
/// A team of identical plants ([`Plants::same`]) shares one, so the runner streams one
/// parameter set instead of one per follower (docs/performance.md, goal 3).
pub(crate) struct Plants<P>(Vec<Arc<P>>);

impl<P> Plants<P> {
    /// `followers` copies of one plant, sharing it.
    pub(crate) fn same(plant: P, followers: usize) -> Self {
        let shared = Arc::new(plant);
        Plants((0..followers).map(|_| Arc::clone(&shared)).collect())
    }
    /// One plant per follower, as given.
    pub(crate) fn each(plants: Vec<P>) -> Self {
        Plants(plants.into_iter().map(Arc::new).collect())
    }
}

impl<P: Plant + 'static> PlantTeam for Plants<P> {
    fn followers(&self) -> usize {
        self.0.len()
    }
    fn state_dim(&self) -> usize {
        self.0[0].state_dim()
    }
    fn relative_degree(&self) -> usize {
        self.0[0].relative_degree()
    }
    fn internal_dim(&self) -> usize {
        self.0[0].internal_dim()
    }
    fn control_direction(&self) -> f64 {
        self.0[0].control_direction()
    }
    fn envelope_violation(&self, agent: usize, x: &[f64]) -> Option<String> {
        self.0[agent].envelope_violation(x).map(|v| v.to_string())
    }
    fn normal_form(&self, agent: usize, x: &[f64]) -> (f64, f64) {
        self.0[agent].normal_form(x)
    }
    fn run(
        &self,
        setup: &RunSetup,
        initial_states: &[Vec<f64>],
        laws: LawTeam,
        extra: &mut [&mut dyn Observer],
    ) -> Result<RunOutcome, SimError> {
        let (plants, initial_states) = (self.0.clone(), initial_states.to_vec());
        match laws {
            LawTeam::Paper(laws) => run(
                setup,
                Team {
                    plants,
                    laws,
                    initial_states,
                },
                extra,
            ),
            LawTeam::Custom(laws) => run(
                setup,
                Team {
                    plants,
                    laws,
                    initial_states,
                },
                extra,
            ),
        }
    }
}

/// The paper's law as a prototype.
pub(crate) struct PaperLaw(pub SyncLaw<RbfNetwork>);

impl LawPrototype for PaperLaw {
    fn team(&self, followers: usize) -> LawTeam {
        LawTeam::Paper(vec![self.0.clone(); followers])
    }
    fn reference_mode(&self) -> ReferenceMode {
        self.0.reference_mode()
    }
    fn input_limit(&self) -> Option<f64> {
        self.0.input_limit()
    }
    fn diagnostic_names(&self) -> Vec<String> {
        self.0.diagnostic_names()
    }
}

/// Any other law as a prototype.
pub(crate) struct CustomLaw<L>(pub L);

impl<L: ControlLaw + Clone + Sync + 'static> LawPrototype for CustomLaw<L> {
    fn team(&self, followers: usize) -> LawTeam {
        LawTeam::Custom(
            (0..followers)
                .map(|_| Box::new(self.0.clone()) as Box<dyn ControlLaw>)
                .collect(),
        )
    }
    fn reference_mode(&self) -> ReferenceMode {
        self.0.reference_mode()
    }
    fn input_limit(&self) -> Option<f64> {
        self.0.input_limit()
    }
    fn diagnostic_names(&self) -> Vec<String> {
        self.0.diagnostic_names()
    }
}

/// A user's law must fit the plants it will control.
fn fits<L: ControlLaw>(law: &L, ctx: &LawContext) -> Result<(), InvalidField> {
    let rho = law.relative_degree();
    let dim = law.internal_dim();
    if rho != ctx.relative_degree || dim.is_some_and(|d| d != ctx.internal_dim) {
        return Err(InvalidField::new(
            "controller.law",
            format!(
                "the law is built for relative degree {rho}{}, the plants have {} (internal \
                 dimension {})",
                dim.map(|d| format!(" and internal dimension {d}"))
                    .unwrap_or_default(),
                ctx.relative_degree,
                ctx.internal_dim
            ),
        ));
    }
    Ok(())
}

/// Builds the plants from `plant.params` (absolute JSON paths in errors).
pub(crate) type PlantBuild =
    dyn Fn(&Value, &PlantContext<'_>) -> Result<Arc<dyn PlantTeam>, InvalidField> + Send + Sync;
/// Builds a law from the `controller` object less `law` (absolute paths in errors), pushing
/// warnings.
pub(crate) type LawBuild = dyn Fn(
        &Map<String, Value>,
        &LawContext,
        &mut Vec<String>,
    ) -> Result<Arc<dyn LawPrototype>, InvalidField>
    + Send
    + Sync;

struct Entry<B: ?Sized> {
    description: String,
    schema: Schema,
    build: Arc<B>,
    /// The canonical name, for an alias.
    alias_of: Option<String>,
}

/// A plant's or law's JSON Schema, made the first time [`Registry::json_schema`] asks for it
/// instead of when a built-in entry is registered: every `synctrack` command builds the
/// built-in registry, and its schemas took 2.5·10⁶ instructions (about 1 % of the paper run,
/// docs/performance.md), which only the commands that print the schema need. (The entries
/// of [`Registry::plant`] and [`Registry::law`] make theirs when registered.) Shared by an
/// alias and its law.
type Schema = Arc<LazyLock<Value, Box<dyn FnOnce() -> Value + Send>>>;

fn entry<B: ?Sized>(
    description: &str,
    schema: impl FnOnce() -> Value + Send + 'static,
    build: Arc<B>,
) -> Arc<Entry<B>> {
    Arc::new(Entry {
        description: description.to_owned(),
        schema: Arc::new(LazyLock::new(Box::new(schema))),
        build,
        alias_of: None,
    })
}

/// Named plants and laws. Cheap to clone (builders are shared).
#[derive(Clone, Default)]
pub struct Registry {
    plants: BTreeMap<String, Arc<Entry<PlantBuild>>>,
    laws: BTreeMap<String, Arc<Entry<LawBuild>>>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Registry")
            .field("plants", &self.plants.keys().collect::<Vec<_>>())
            .field("laws", &self.laws.keys().collect::<Vec<_>>())
            .finish()
    }
}

/// Parse `value` as `T`, errors with their JSON path under `prefix`.
pub(crate) fn parse_section<T: DeserializeOwned>(
    value: &Value,
    prefix: &str,
) -> Result<T, InvalidField> {
    let value = match value {
        Value::Null => Value::Object(Map::new()),
        Value::Object(_) => value.clone(),
        other => {
            // serde would fill a struct from an array by position; a section is an object.
            let kind = match other {
                Value::Array(_) => "an array",
                Value::String(_) => "a string",
                Value::Number(_) => "a number",
                _ => "a boolean",
            };
            return Err(InvalidField::new(
                prefix,
                format!("invalid type: {kind}, expected an object"),
            ));
        }
    };
    serde_path_to_error::deserialize(value).map_err(|e| {
        let inner = e.path().to_string();
        let path = if inner == "." {
            prefix.to_owned()
        } else {
            format!("{prefix}.{inner}")
        };
        InvalidField::new(path, e.into_inner().to_string())
    })
}

/// `section.field` for a relative path (`""` or `"."` is the section itself).
fn under(section: &str, e: InvalidField) -> InvalidField {
    let path = match e.path.as_str() {
        "" | "." => section.to_owned(),
        p => format!("{section}.{p}"),
    };
    InvalidField::new(path, e.reason)
}

fn schema_of<T: JsonSchema>() -> Value {
    serde_json::to_value(schemars::schema_for!(T)).unwrap_or(Value::Null)
}

impl Registry {
    /// No plants and no laws.
    pub fn empty() -> Self {
        Self::default()
    }

    /// The built-in plants (`xcell50`, `chain`, `quadrotor_altitude`) and laws (`sync` and
    /// its aliases, `no_nn`, `full_information`, `zhang_lewis`, `feedback_linearising`).
    pub fn builtin() -> Self {
        let mut r = Self::empty();
        super::builtin::register(&mut r);
        r
    }

    /// Register plant `name`: `build` gets `plant.params` parsed as `T` (`{}` when absent)
    /// and returns one plant per follower. Its errors' paths are relative to `plant.params`
    /// (`mass`, or `""` for the section). Replaces an earlier entry of that name.
    pub fn plant<T, P, F>(&mut self, name: &str, description: &str, build: F) -> &mut Self
    where
        T: DeserializeOwned + JsonSchema,
        P: Plant + Clone + 'static,
        F: Fn(T, &PlantContext<'_>) -> Result<Vec<P>, InvalidField> + Send + Sync + 'static,
    {
        let model = name.to_owned();
        let b = move |v: &Value, ctx: &PlantContext<'_>| {
            let params: T = parse_section(v, "plant.params")?;
            let plants = build(params, ctx).map_err(|e| under("plant.params", e))?;
            if plants.len() != ctx.followers || plants.is_empty() {
                return Err(InvalidField::new(
                    "plant",
                    format!(
                        "the `{model}` builder made {} plants for {} followers",
                        plants.len(),
                        ctx.followers
                    ),
                ));
            }
            Ok(Arc::new(Plants::each(plants)) as Arc<dyn PlantTeam>)
        };
        // made now: `T` need not be `'static`, which a lazy schema of it would ask
        let schema = schema_of::<T>();
        self.plant_raw(name, description, move || schema, Arc::new(b))
    }

    /// Register law `name`: `build` gets the `controller` object less `law` parsed as `T`,
    /// and returns one law, cloned for every follower. Its errors' paths are relative to
    /// `controller`. A law built for another relative degree or internal dimension than the
    /// plants' ([`LawContext`]) is refused at `controller.law`. Replaces an earlier entry of
    /// that name.
    pub fn law<T, L, F>(&mut self, name: &str, description: &str, build: F) -> &mut Self
    where
        T: DeserializeOwned + JsonSchema,
        L: ControlLaw + Clone + Sync + 'static,
        F: Fn(T, &LawContext) -> Result<L, InvalidField> + Send + Sync + 'static,
    {
        let b = move |m: &Map<String, Value>, ctx: &LawContext, _w: &mut Vec<String>| {
            let params: T = parse_section(&Value::Object(m.clone()), "controller")?;
            let law = build(params, ctx).map_err(|e| under("controller", e))?;
            fits(&law, ctx)?;
            Ok(Arc::new(CustomLaw(law)) as Arc<dyn LawPrototype>)
        };
        // made now: `T` need not be `'static`, which a lazy schema of it would ask
        let schema = schema_of::<T>();
        self.law_raw(name, description, move || schema, Arc::new(b))
    }

    pub(crate) fn plant_raw(
        &mut self,
        name: &str,
        description: &str,
        schema: impl FnOnce() -> Value + Send + 'static,
        build: Arc<PlantBuild>,
    ) -> &mut Self {
        self.plants
            .insert(name.to_owned(), entry(description, schema, build));
        self
    }

    pub(crate) fn law_raw(
        &mut self,
        name: &str,
        description: &str,
        schema: impl FnOnce() -> Value + Send + 'static,
        build: Arc<LawBuild>,
    ) -> &mut Self {
        self.laws
            .insert(name.to_owned(), entry(description, schema, build));
        self
    }

    /// Let `alias` name the law `name` (an error if `name` is not registered).
    pub fn law_alias(&mut self, alias: &str, name: &str) -> Result<&mut Self, SimError> {
        let e = self
            .laws
            .get(name)
            .ok_or_else(|| SimError::Setup(format!("no law `{name}` to alias")))?;
        let a = Entry {
            description: format!("alias of `{name}`"),
            schema: Arc::clone(&e.schema),
            build: Arc::clone(&e.build),
            alias_of: Some(name.to_owned()),
        };
        self.laws.insert(alias.to_owned(), Arc::new(a));
        Ok(self)
    }

    /// Registered plant names, sorted.
    pub fn plant_names(&self) -> Vec<String> {
        self.plants.keys().cloned().collect()
    }

    /// Registered law names (aliases included), sorted.
    pub fn law_names(&self) -> Vec<String> {
        self.laws.keys().cloned().collect()
    }

    /// The canonical name of law `name` (itself unless it is an alias).
    pub fn canonical_law<'a>(&'a self, name: &'a str) -> Option<&'a str> {
        let e = self.laws.get(name)?;
        Some(e.alias_of.as_deref().unwrap_or(name))
    }

    pub(crate) fn build_plants(
        &self,
        model: &str,
        params: &Value,
        ctx: &PlantContext<'_>,
    ) -> Result<Arc<dyn PlantTeam>, InvalidField> {
        let e = self.plants.get(model).ok_or_else(|| {
            InvalidField::new(
                "plant.model",
                format!(
                    "unknown plant `{model}`; known: {}",
                    self.plant_names().join(", ")
                ),
            )
        })?;
        (e.build)(params, ctx)
    }

    pub(crate) fn build_law(
        &self,
        law: &str,
        params: &Map<String, Value>,
        ctx: &LawContext,
        warnings: &mut Vec<String>,
    ) -> Result<Arc<dyn LawPrototype>, InvalidField> {
        let e = self.laws.get(law).ok_or_else(|| {
            InvalidField::new(
                "controller.law",
                format!(
                    "unknown law `{law}`; known: {}",
                    self.law_names().join(", ")
                ),
            )
        })?;
        (e.build)(params, ctx, warnings)
    }

    /// The scenario JSON Schema with every registered choice: `plant` is one of the plants
    /// (`model` and its `params`), `controller` one of the laws (`law` and its fields).
    pub fn json_schema(&self) -> Value {
        let mut root = schema_of::<super::ScenarioSpec>();
        let mut defs = root
            .get_mut("$defs")
            .and_then(Value::as_object_mut)
            .map(std::mem::take)
            .unwrap_or_default();
        let plants = self.plants.iter().map(|(name, e)| {
            let params = absorb_defs(Value::clone(&e.schema), &mut defs);
            serde_json::json!({
                "description": e.description,
                "properties": { "model": { "const": name }, "params": params },
                "required": ["model"],
            })
        });
        let plants: Vec<Value> = plants.collect();
        let laws = self.laws.iter().map(|(name, e)| {
            let mut schema = absorb_defs(Value::clone(&e.schema), &mut defs);
            if let Some(props) = schema.get_mut("properties").and_then(Value::as_object_mut) {
                props.insert("law".into(), serde_json::json!({ "const": name }));
            }
            if let Some(d) = schema.as_object_mut() {
                d.insert("description".into(), Value::String(e.description.clone()));
            }
            schema
        });
        let laws: Vec<Value> = laws.collect();
        // `model` is required, so exactly one plant matches; `law` defaults to `sync`, whose
        // aliases and baselines share its fields, so a controller may match several laws.
        for (def, key, choices) in [
            ("PlantSpec", "oneOf", plants),
            ("ControllerSpec", "anyOf", laws),
        ] {
            if let Some(d) = defs.get_mut(def).and_then(Value::as_object_mut) {
                d.insert(key.into(), Value::Array(choices));
            }
        }
        if let Some(r) = root.as_object_mut() {
            r.insert("$defs".into(), Value::Object(defs));
        }
        root
    }
}

/// Move a sub-schema's `$defs` into the root's and drop its `$schema`.
fn absorb_defs(mut schema: Value, defs: &mut Map<String, Value>) -> Value {
    if let Some(obj) = schema.as_object_mut() {
        obj.remove("$schema");
        obj.remove("title");
        if let Some(Value::Object(sub)) = obj.remove("$defs") {
            for (k, v) in sub {
                defs.entry(k).or_insert(v);
            }
        }
    }
    schema
}

#[cfg(test)]
mod tests {
    use super::*;
    use synctrack_plant::ChainOfIntegrators;

    #[test]
    fn a_team_of_copies_shares_one_plant_and_each_keeps_its_own() {
        let same = Plants::same(ChainOfIntegrators::constant(2, 0.5, 2.0).unwrap(), 4);
        assert_eq!(same.followers(), 4);
        assert!(same.0.iter().all(|p| Arc::ptr_eq(p, &same.0[0])));
        assert_eq!(Arc::strong_count(&same.0[0]), 4);

        let each = Plants::each(vec![
            ChainOfIntegrators::constant(2, 0.5, 2.0).unwrap(),
            ChainOfIntegrators::constant(2, -1.0, 3.0).unwrap(),
        ]);
        assert!(!Arc::ptr_eq(&each.0[0], &each.0[1]));
        // y'' = b + g u with constant b and g: agent 1 reports its own pair, not agent 0's
        assert_eq!(each.normal_form(0, &[0.0, 0.0]), (0.5, 2.0));
        assert_eq!(each.normal_form(1, &[0.0, 0.0]), (-1.0, 3.0));
    }
}
