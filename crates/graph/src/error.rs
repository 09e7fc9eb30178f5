//! The one error type of the crate.

/// Largest number of followers a graph may have. Far above any team the simulator can run,
/// it keeps a mistyped `followers` field from asking for terabytes of memory.
pub const MAX_FOLLOWERS: usize = 1 << 24;

/// Largest number of edges a generator may be asked for (explicit files are bounded by their
/// own size).
pub const MAX_GENERATED_EDGES: usize = 1 << 27;

/// Everything that can be wrong with a graph file, a graph source or a generator request.
///
/// Each message starts with the field path inside the graph object (`edges[3].weight`), so a
/// caller that embeds graphs (a scenario file) can prefix its own path; see
/// [`GraphError::field_path`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GraphError {
    /// The text is not valid JSON for the format, or has unknown or missing fields.
    #[error("{}{message} (line {line}, column {column})", path_prefix(.path))]
    Json {
        /// Field path of the offending value (`edges[2]`), empty at top level.
        path: String,
        /// Line of the error in the text, 1-based.
        line: usize,
        /// Column of the error in the text, 1-based.
        column: usize,
        /// What serde_json reported, without its position suffix.
        message: String,
    },
    /// `followers` is 0.
    #[error("followers: a graph needs at least one follower (got 0)")]
    NoFollowers,
    /// `followers` is above [`MAX_FOLLOWERS`].
    #[error("followers: {followers} followers is more than the supported {max}")]
    TooManyFollowers {
        /// The number asked for.
        followers: usize,
        /// [`MAX_FOLLOWERS`].
        max: usize,
    },
    /// An edge names a node outside `0..=followers`.
    #[error(
        "edges[{index}].{field}: node {node} is out of range; nodes are 0 (the leader) and followers 1..={followers}"
    )]
    NodeOutOfRange {
        /// Position of the edge in `edges`.
        index: usize,
        /// `from` or `to`.
        field: &'static str,
        /// The node id given.
        node: usize,
        /// Number of followers of the graph.
        followers: usize,
    },
    /// An edge points into node 0, the virtual leader, which listens to no one.
    #[error(
        "edges[{index}].to: edge {from} -> 0 points into the leader; node 0 is the virtual leader and receives no state"
    )]
    EdgeIntoLeader {
        /// Position of the edge in `edges`.
        index: usize,
        /// Its source node.
        from: usize,
    },
    /// An edge from a node to itself.
    #[error("edges[{index}]: self-loop {node} -> {node}; a node is not its own neighbour")]
    SelfLoop {
        /// Position of the edge in `edges`.
        index: usize,
        /// The node.
        node: usize,
    },
    /// The same ordered pair given twice.
    #[error("edges[{index}]: duplicate edge {from} -> {to} (already given as edges[{first}])")]
    DuplicateEdge {
        /// Position of the second occurrence.
        index: usize,
        /// Position of the first occurrence.
        first: usize,
        /// Source node.
        from: usize,
        /// Target node.
        to: usize,
    },
    /// A weight that is zero, negative, infinite or NaN.
    #[error("edges[{index}].weight: weight {weight} of edge {from} -> {to} must be finite and > 0")]
    BadWeight {
        /// Position of the edge in `edges`.
        index: usize,
        /// Source node.
        from: usize,
        /// Target node.
        to: usize,
        /// The weight given.
        weight: f64,
    },
    /// A generator parameter that cannot produce a graph.
    #[error("generator.{field}: {reason} (kind `{kind}`)")]
    BadGenerator {
        /// The generator kind (`ring`, `random-digraph`, ...).
        kind: &'static str,
        /// The parameter at fault.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

fn path_prefix(path: &str) -> String {
    if path.is_empty() {
        String::new()
    } else {
        format!("{path}: ")
    }
}

impl GraphError {
    /// Field path of the problem inside the graph object (`edges[3].weight`, `followers`,
    /// `generator.seed`), or `None` when the problem is the object as a whole.
    pub fn field_path(&self) -> Option<String> {
        match self {
            GraphError::Json { path, .. } => (!path.is_empty()).then(|| path.clone()),
            GraphError::NoFollowers | GraphError::TooManyFollowers { .. } => {
                Some("followers".into())
            }
            GraphError::NodeOutOfRange { index, field, .. } => {
                Some(format!("edges[{index}].{field}"))
            }
            GraphError::EdgeIntoLeader { index, .. } => Some(format!("edges[{index}].to")),
            GraphError::SelfLoop { index, .. } | GraphError::DuplicateEdge { index, .. } => {
                Some(format!("edges[{index}]"))
            }
            GraphError::BadWeight { index, .. } => Some(format!("edges[{index}].weight")),
            GraphError::BadGenerator { field, .. } => Some(format!("generator.{field}")),
        }
    }

    /// Turn a serde_json error and its field path into [`GraphError::Json`].
    pub(crate) fn from_json(path: String, inner: serde_json::Error) -> Self {
        let path = if path == "." { String::new() } else { path };
        let (line, column) = (inner.line(), inner.column());
        let full = inner.to_string();
        let suffix = format!(" at line {line} column {column}");
        let message = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
        GraphError::Json {
            path,
            line,
            column,
            message,
        }
    }
}
