//! The validated graph and its row-normalised adjacency in compressed sparse rows.

use nalgebra::DMatrix;

use crate::GraphError;
use crate::error::MAX_FOLLOWERS;
use crate::spec::{EdgeSpec, GraphSpec, parse_json};

/// A validated edge: `to` receives the state of `from` with a positive, finite `weight`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Edge {
    /// Sender (0 = the leader).
    pub from: usize,
    /// Receiver, a follower in `1..=followers`.
    pub to: usize,
    /// Raw weight `A*_{to,from} > 0` before row normalisation.
    pub weight: f64,
}

/// A validated leader-follower graph: followers `1..=N` and the virtual leader 0, with
/// positive weighted directed edges, no self-loops, no duplicates and nothing into node 0.
///
/// Build it from a file ([`Graph::from_json_str`]), a [`GraphSpec`], a
/// [`GraphSource`](crate::GraphSource) or a generator in [`crate::generate`]. Everything
/// downstream (certificate, simulator) takes a `Graph`, so nothing re-checks the rules.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    followers: usize,
    edges: Vec<Edge>,
    neighbours: Neighbours,
}

/// Row-normalised adjacency `A = Δ⁻¹ A*` of the extended graph in compressed sparse rows.
///
/// Rows are indexed by node id `0..=N`; row 0 (the leader) is empty, and so is the row of a
/// follower with no neighbours (the paper's `Δ⁻¹` is undefined there; the row is taken as
/// zero and the certificate reports the follower as unreachable). Row `i` lists `(j, a_ij)`
/// for `j ∈ N_i`, `j` ascending, `a_ij = w_ij / Σ_k w_ik`. Memory is O(N + E).
///
/// ```
/// let g = synctrack_graph::Graph::from_json_str(
///     r#"{"followers": 2, "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 2},
///                                   {"from": 0, "to": 2, "weight": 3.0}]}"#).unwrap();
/// let nb = g.neighbours();
/// // follower 2 hears the leader (weight 3) and follower 1 (weight 1): a_20 = 3/4, a_21 = 1/4
/// assert_eq!(nb.ids(2), &[0, 1]);
/// assert_eq!(nb.row_weights(2), &[0.75, 0.25]);
/// let sum: f64 = nb.iter(2).map(|(_j, a)| a).sum();
/// assert_eq!(sum, 1.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Neighbours {
    row_ptr: Vec<usize>,
    cols: Vec<usize>,
    weights: Vec<f64>,
    raw: Vec<f64>,
}

impl Neighbours {
    /// Number of rows, `N + 1` (node ids `0..=N`).
    pub fn nodes(&self) -> usize {
        self.row_ptr.len() - 1
    }
    /// Row pointers, length `N + 2`: row `i` is `row_ptr[i]..row_ptr[i + 1]` of
    /// [`cols`](Self::cols) and [`weights`](Self::weights).
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }
    /// Neighbour ids of all rows, concatenated (0 = the leader).
    pub fn cols(&self) -> &[usize] {
        &self.cols
    }
    /// Normalised weights `a_ij` of all rows, aligned with [`cols`](Self::cols).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Raw weights `w_ij` (as in the file), aligned with [`cols`](Self::cols).
    pub fn raw_weights(&self) -> &[f64] {
        &self.raw
    }
    fn range(&self, i: usize) -> std::ops::Range<usize> {
        self.row_ptr[i]..self.row_ptr[i + 1]
    }
    /// Neighbour ids `j ∈ N_i` of node `i`, ascending. Panics if `i > N`.
    pub fn ids(&self, i: usize) -> &[usize] {
        &self.cols[self.range(i)]
    }
    /// Normalised weights `a_ij` of node `i`, aligned with [`ids`](Self::ids).
    pub fn row_weights(&self, i: usize) -> &[f64] {
        &self.weights[self.range(i)]
    }
    /// Raw weights `w_ij` of node `i`, aligned with [`ids`](Self::ids).
    pub fn row_raw_weights(&self, i: usize) -> &[f64] {
        &self.raw[self.range(i)]
    }
    /// `(j, a_ij)` for every neighbour `j` of node `i`. Allocates nothing.
    pub fn iter(&self, i: usize) -> impl ExactSizeIterator<Item = (usize, f64)> + '_ {
        let r = self.range(i);
        self.cols[r.clone()]
            .iter()
            .copied()
            .zip(self.weights[r].iter().copied())
    }
    /// In-degree `|N_i|` of node `i`.
    pub fn in_degree(&self, i: usize) -> usize {
        self.row_ptr[i + 1] - self.row_ptr[i]
    }
    /// Number of stored entries (edges).
    pub fn nnz(&self) -> usize {
        self.cols.len()
    }
}

impl Graph {
    /// Parse and validate the text of a graph file.
    pub fn from_json_str(text: &str) -> Result<Self, GraphError> {
        Graph::from_spec(&parse_json::<GraphSpec>(text)?)
    }

    /// Validate a parsed file.
    pub fn from_spec(spec: &GraphSpec) -> Result<Self, GraphError> {
        Graph::new(
            spec.followers,
            spec.edges.iter().map(|e| Edge {
                from: e.from,
                to: e.to,
                weight: e.weight,
            }),
        )
    }

    /// Validate `followers` and an edge list. Errors name the first offending edge by its
    /// position; duplicates are reported at their second occurrence.
    pub fn new(
        followers: usize,
        edges: impl IntoIterator<Item = Edge>,
    ) -> Result<Self, GraphError> {
        if followers == 0 {
            return Err(GraphError::NoFollowers);
        }
        if followers > MAX_FOLLOWERS {
            return Err(GraphError::TooManyFollowers {
                followers,
                max: MAX_FOLLOWERS,
            });
        }
        let edges: Vec<Edge> = edges.into_iter().collect();
        for (index, e) in edges.iter().enumerate() {
            check_edge(followers, index, e)?;
        }
        let neighbours = build_csr(followers, &edges)?;
        Ok(Graph {
            followers,
            edges,
            neighbours,
        })
    }

    /// Number of followers N.
    pub fn followers(&self) -> usize {
        self.followers
    }
    /// Number of nodes of the extended graph, `N + 1`.
    pub fn nodes(&self) -> usize {
        self.followers + 1
    }
    /// The edges in the order given.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }
    /// The row-normalised adjacency A in compressed sparse rows.
    pub fn neighbours(&self) -> &Neighbours {
        &self.neighbours
    }

    /// Back to the file format (edges in the order given).
    pub fn to_spec(&self) -> GraphSpec {
        GraphSpec {
            followers: self.followers,
            edges: self
                .edges
                .iter()
                .map(|e| EdgeSpec::weighted(e.from, e.to, e.weight))
                .collect(),
        }
    }

    /// Dense row-normalised adjacency A of the extended graph, `(N+1) x (N+1)`, row 0 zero.
    /// O(N²) memory: for analysis of small graphs.
    pub fn adjacency_dense(&self) -> DMatrix<f64> {
        let n = self.nodes();
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for (j, w) in self.neighbours.iter(i) {
                a[(i, j)] = w;
            }
        }
        a
    }

    /// Dense `L = I - A` of the extended graph, `(N+1) x (N+1)`. O(N²) memory.
    pub fn laplacian_dense(&self) -> DMatrix<f64> {
        let n = self.nodes();
        DMatrix::<f64>::identity(n, n) - self.adjacency_dense()
    }
}

fn check_edge(followers: usize, index: usize, e: &Edge) -> Result<(), GraphError> {
    for (field, node) in [("from", e.from), ("to", e.to)] {
        if node > followers {
            return Err(GraphError::NodeOutOfRange {
                index,
                field,
                node,
                followers,
            });
        }
    }
    if e.to == 0 {
        return Err(GraphError::EdgeIntoLeader {
            index,
            from: e.from,
        });
    }
    if e.from == e.to {
        return Err(GraphError::SelfLoop { index, node: e.to });
    }
    if !(e.weight.is_finite() && e.weight > 0.0) {
        return Err(GraphError::BadWeight {
            index,
            from: e.from,
            to: e.to,
            weight: e.weight,
        });
    }
    Ok(())
}

/// Counting sort by receiver, then by sender within each row; rejects duplicates and
/// normalises each row. O(N + E log d_max).
fn build_csr(followers: usize, edges: &[Edge]) -> Result<Neighbours, GraphError> {
    let n = followers + 1;
    let mut row_ptr = vec![0usize; n + 1];
    for e in edges {
        row_ptr[e.to + 1] += 1;
    }
    for i in 0..n {
        row_ptr[i + 1] += row_ptr[i];
    }
    let mut next = row_ptr.clone();
    let mut order = vec![0usize; edges.len()];
    for (index, e) in edges.iter().enumerate() {
        order[next[e.to]] = index;
        next[e.to] += 1;
    }
    let mut duplicate: Option<(usize, usize)> = None;
    for i in 0..n {
        let row = &mut order[row_ptr[i]..row_ptr[i + 1]];
        row.sort_unstable_by_key(|&k| (edges[k].from, k));
        for w in row.windows(2) {
            if edges[w[0]].from == edges[w[1]].from && duplicate.is_none_or(|(_, s)| w[1] < s) {
                duplicate = Some((w[0], w[1]));
            }
        }
    }
    if let Some((first, index)) = duplicate {
        let e = edges[index];
        return Err(GraphError::DuplicateEdge {
            index,
            first,
            from: e.from,
            to: e.to,
        });
    }
    let cols: Vec<usize> = order.iter().map(|&k| edges[k].from).collect();
    let raw: Vec<f64> = order.iter().map(|&k| edges[k].weight).collect();
    let mut weights = raw.clone();
    for i in 0..n {
        let row = &mut weights[row_ptr[i]..row_ptr[i + 1]];
        let total: f64 = row.iter().sum();
        for w in row.iter_mut() {
            *w /= total;
        }
    }
    Ok(Neighbours {
        row_ptr,
        cols,
        weights,
        raw,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge(from: usize, to: usize, weight: f64) -> Edge {
        Edge { from, to, weight }
    }

    #[test]
    fn csr_rows_are_sorted_by_sender_and_normalised() {
        let g = Graph::new(
            3,
            [
                edge(2, 3, 1.0),
                edge(0, 3, 3.0),
                edge(0, 1, 2.0),
                edge(1, 2, 5.0),
            ],
        )
        .unwrap();
        let nb = g.neighbours();
        assert_eq!(nb.row_ptr(), &[0, 0, 1, 2, 4]);
        assert_eq!(nb.ids(3), &[0, 2]);
        assert_eq!(nb.row_raw_weights(3), &[3.0, 1.0]);
        assert_eq!(nb.row_weights(3), &[0.75, 0.25]);
        assert_eq!(nb.row_weights(1), &[1.0]);
        assert_eq!(nb.in_degree(0), 0);
    }

    #[test]
    fn duplicate_reported_at_earliest_second_occurrence() {
        let err = Graph::new(
            3,
            [
                edge(0, 3, 1.0),
                edge(0, 1, 1.0),
                edge(0, 1, 2.0),
                edge(0, 3, 1.0),
            ],
        )
        .unwrap_err();
        assert_eq!(
            err,
            GraphError::DuplicateEdge {
                index: 2,
                first: 1,
                from: 0,
                to: 1
            }
        );
    }

    #[test]
    fn dense_laplacian_has_unit_diagonal_and_zero_leader_row() {
        let g = Graph::new(2, [edge(0, 1, 1.0), edge(1, 2, 1.0), edge(0, 2, 1.0)]).unwrap();
        let l = g.laplacian_dense();
        assert_eq!([l[(0, 0)], l[(0, 1)], l[(0, 2)]], [1.0, 0.0, 0.0]);
        assert_eq!([l[(2, 0)], l[(2, 1)], l[(2, 2)]], [-0.5, -0.5, 1.0]);
    }
}
