//! Where a scenario's graph comes from: an explicit edge list or a seeded generator.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::generate::{self, WeightRange};
use crate::spec::{EdgeSpec, GraphSpec, parse_json};
use crate::{Graph, GraphError};

/// A graph as a scenario file gives it: either the graph file format
/// `{"followers": N, "edges": [...]}` or `{"generator": {"kind": ..., ...}}`.
///
/// Sweeps vary a random graph by setting the JSON path `graph.generator.seed`.
///
/// ```
/// use synctrack_graph::GraphSource;
/// let src = GraphSource::from_json_str(
///     r#"{"generator": {"kind": "random-digraph", "followers": 50,
///                       "mean_in_degree": 3, "seed": 1}}"#).unwrap();
/// let g = src.build().unwrap();
/// assert_eq!((g.followers(), g.edges().len()), (50, 150));
/// let explicit = GraphSource::from_json_str(
///     r#"{"followers": 1, "edges": [{"from": 0, "to": 1}]}"#).unwrap();
/// assert!(explicit.build().unwrap().certificate().spanning_tree);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(try_from = "SourceRepr", into = "SourceRepr")]
#[schemars(with = "SourceSchema")]
pub enum GraphSource {
    /// An explicit graph in the graph file format.
    Explicit(GraphSpec),
    /// A generator call.
    Generator(GeneratorSpec),
}

/// A generator call; `kind` picks the generator (see [`crate::generate`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum GeneratorSpec {
    /// [`generate::chain`].
    Chain {
        /// N.
        followers: usize,
    },
    /// [`generate::star`].
    Star {
        /// N.
        followers: usize,
    },
    /// [`generate::ring`].
    Ring {
        /// N >= 2.
        followers: usize,
    },
    /// [`generate::random_tree`].
    RandomTree {
        /// N.
        followers: usize,
        /// Random edges beyond the spanning tree (default 0).
        #[serde(default)]
        extra_edges: usize,
        /// Keep the graph acyclic (default false).
        #[serde(default)]
        acyclic: bool,
        /// Random weights; unit weights when absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        weights: Option<WeightRange>,
        /// ChaCha8 seed.
        seed: u64,
    },
    /// [`generate::random_digraph`].
    RandomDigraph {
        /// N.
        followers: usize,
        /// Mean in-degree in [1, N].
        mean_in_degree: f64,
        /// Random weights; unit weights when absent.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        weights: Option<WeightRange>,
        /// ChaCha8 seed.
        seed: u64,
    },
}

impl GeneratorSpec {
    /// Run the generator.
    pub fn build(&self) -> Result<Graph, GraphError> {
        match *self {
            GeneratorSpec::Chain { followers } => generate::chain(followers),
            GeneratorSpec::Star { followers } => generate::star(followers),
            GeneratorSpec::Ring { followers } => generate::ring(followers),
            GeneratorSpec::RandomTree {
                followers,
                extra_edges,
                acyclic,
                weights,
                seed,
            } => generate::random_tree(followers, extra_edges, acyclic, weights, seed),
            GeneratorSpec::RandomDigraph {
                followers,
                mean_in_degree,
                weights,
                seed,
            } => generate::random_digraph(followers, mean_in_degree, weights, seed),
        }
    }
}

impl GraphSource {
    /// Parse a graph source from JSON text (either shape).
    pub fn from_json_str(text: &str) -> Result<Self, GraphError> {
        parse_json(text)
    }

    /// Validate (explicit) or generate (generator) the graph.
    pub fn build(&self) -> Result<Graph, GraphError> {
        match self {
            GraphSource::Explicit(spec) => Graph::from_spec(spec),
            GraphSource::Generator(g) => g.build(),
        }
    }
}

impl From<GraphSpec> for GraphSource {
    fn from(spec: GraphSpec) -> Self {
        GraphSource::Explicit(spec)
    }
}

impl From<GeneratorSpec> for GraphSource {
    fn from(g: GeneratorSpec) -> Self {
        GraphSource::Generator(g)
    }
}

/// The serde shape: one object with the fields of both forms, so unknown fields are caught
/// with their path (an untagged enum would only say "no variant matched").
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SourceRepr {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    followers: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    edges: Option<Vec<EdgeSpec>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    generator: Option<GeneratorSpec>,
}

impl TryFrom<SourceRepr> for GraphSource {
    type Error = String;
    fn try_from(r: SourceRepr) -> Result<Self, String> {
        match (r.followers, r.edges, r.generator) {
            (Some(followers), Some(edges), None) => {
                Ok(GraphSource::Explicit(GraphSpec { followers, edges }))
            }
            (None, None, Some(g)) => Ok(GraphSource::Generator(g)),
            (_, _, Some(_)) => {
                Err("a graph has either `followers` and `edges`, or `generator`, not both".into())
            }
            (None, _, None) => Err("missing field `followers` (or give a `generator`)".into()),
            (Some(_), None, None) => Err("missing field `edges` (or give a `generator`)".into()),
        }
    }
}

impl From<GraphSource> for SourceRepr {
    fn from(s: GraphSource) -> Self {
        match s {
            GraphSource::Explicit(spec) => SourceRepr {
                followers: Some(spec.followers),
                edges: Some(spec.edges),
                generator: None,
            },
            GraphSource::Generator(g) => SourceRepr {
                followers: None,
                edges: None,
                generator: Some(g),
            },
        }
    }
}

/// Schema only: the two accepted shapes.
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)]
enum SourceSchema {
    Explicit(GraphSpec),
    Generator {
        /// A generator call.
        generator: GeneratorSpec,
    },
}
