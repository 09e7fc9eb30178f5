//! The graph file format (`interfaces.md`): what serde reads before validation.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::{Graph, GraphError};

/// A graph file as written: `{"followers": N, "edges": [{"from": j, "to": i, "weight": w}]}`.
///
/// Node 0 is the virtual leader, followers are `1..=followers`. An edge from `j` to `i` means
/// follower `i` receives `j`'s state (`j` is in `N_i`). Nothing here is checked yet: turn it
/// into a [`Graph`] with [`GraphSpec::validate`] (or [`Graph::from_spec`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GraphSpec {
    /// Number of followers N (nodes 1..=N); node 0 is the leader.
    pub followers: usize,
    /// Directed edges `from -> to`: `to` listens to `from`.
    pub edges: Vec<EdgeSpec>,
}

/// One edge of a graph file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct EdgeSpec {
    /// The node whose state is sent (0 = the leader).
    pub from: usize,
    /// The follower that receives it (1..=followers).
    pub to: usize,
    /// Positive, finite weight; 1 when omitted.
    #[serde(default = "unit_weight")]
    pub weight: f64,
}

fn unit_weight() -> f64 {
    1.0
}

impl EdgeSpec {
    /// An edge of weight 1.
    pub fn new(from: usize, to: usize) -> Self {
        EdgeSpec {
            from,
            to,
            weight: 1.0,
        }
    }

    /// An edge with a weight.
    pub fn weighted(from: usize, to: usize, weight: f64) -> Self {
        EdgeSpec { from, to, weight }
    }
}

impl GraphSpec {
    /// Parse the text of a graph file (no validation beyond the JSON shape: unknown fields
    /// and missing fields are errors that carry the field path, line and column).
    pub fn from_json_str(text: &str) -> Result<Self, GraphError> {
        parse_json(text)
    }

    /// Check every rule of the format and build the validated [`Graph`].
    pub fn validate(&self) -> Result<Graph, GraphError> {
        Graph::from_spec(self)
    }
}

/// Deserialize `T` from JSON text, with the field path of any error and no trailing data.
pub(crate) fn parse_json<T: for<'de> Deserialize<'de>>(text: &str) -> Result<T, GraphError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| GraphError::from_json(e.path().to_string(), e.into_inner()))?;
    de.end()
        .map_err(|e| GraphError::from_json(String::new(), e))?;
    Ok(value)
}
