//! # synctrack-graph
//!
//! Communication graphs of a leader-follower team and what Theorem 1 of Cui, Ge and Ren
//! says about them.
//!
//! ## Tour
//! - **The file format** ([`GraphSpec`], [`EdgeSpec`]): `{"followers": N, "edges":
//!   [{"from": j, "to": i, "weight": w}]}`. Node 0 is the virtual leader, followers are
//!   `1..=N`, an edge `j -> i` means follower `i` receives `j`'s state. Parsing rejects
//!   unknown fields with their path, line and column.
//! - **Validate, then use** ([`Graph`]): [`Graph::from_json_str`] / [`Graph::from_spec`]
//!   reject self-loops, duplicates, edges into 0, out-of-range ids, bad weights and zero
//!   followers with a [`GraphError`] naming the edge. Everything else takes a `Graph`.
//! - **The matrices**: A is the row-normalised adjacency of the extended `(N+1) x (N+1)`
//!   graph (row 0 zero) and `L = I - A`. [`Graph::neighbours`] gives A in compressed sparse
//!   rows ([`Neighbours`]: per follower the neighbour ids `j`, 0 = leader, and the weights
//!   `a_ij`), which is what the simulator uses; [`Graph::adjacency_dense`] and
//!   [`Graph::laplacian_dense`] give nalgebra matrices for analysis.
//! - **Structure, exact, O(N + E)**: [`Graph::reachability`] (breadth-first search from the
//!   leader, listing unreachable followers) and, inside the certificate, weak chained
//!   diagonal dominance and the strongly connected components.
//! - **The certificate** ([`Certificate`], [`certify`], [`Graph::certificate`]): spanning
//!   tree, sub-stochastic A, nonsingular M-matrix L, ρ(A), min Re λ(L), the symmetric part's
//!   smallest eigenvalue, ‖L⁻¹‖₂ and ‖L⁻¹‖∞. Spectra are computed block by block over the
//!   strongly connected components where possible, with nalgebra's solvers (faer's with the
//!   `faer` feature, faster for dense work on hundreds to thousands of nodes); fields that
//!   need the whole dense matrix are `null` above [`DEFAULT_DENSE_LIMIT`] nodes. `docs/theory.md` says which reading of Theorem 1
//!   holds (nonsingular M-matrix: yes; `xᵀLx > 0`: no).
//! - **The error gain** ([`error_gain()`], [`ErrorGain`]): the follower block of L⁻¹, the
//!   exact worst-case gains from the filtered errors s to ξ̃ = L⁻¹s, and Lemma 2's bound
//!   N λ_max(L⁻¹) beside them (it fails on the paper's graph).
//! - **Generators** ([`generate`]): chain, star, ring with a leader link, random spanning
//!   tree plus extra edges, random digraph with a spanning tree and a target mean in-degree;
//!   seeded with ChaCha8. [`GraphSource`] is the scenario-file form: an explicit graph or
//!   `{"generator": {"kind": ..., "seed": ...}}`.
//!
//! ```
//! use synctrack_graph::Graph;
//! // the paper's graph (docs: paper-scenario.md)
//! let g = Graph::from_json_str(r#"{"followers": 6, "edges": [
//!     {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 0, "to": 3}, {"from": 2, "to": 3},
//!     {"from": 3, "to": 4}, {"from": 4, "to": 5}, {"from": 5, "to": 6}, {"from": 1, "to": 6}]}"#)?;
//! let c = g.certificate();
//! assert!(c.spanning_tree && c.sub_stochastic && c.m_matrix && c.nonsingular);
//! assert_eq!(c.spectral_radius_a, Some(0.0)); // acyclic: A is nilpotent
//! assert!(c.inv_l_norm2.unwrap() > 3.8); // although every eigenvalue of L⁻¹ is 1
//! // follower 6 averages followers 5 and 1
//! assert_eq!(g.neighbours().ids(6), &[1, 5]);
//! assert_eq!(g.neighbours().row_weights(6), &[0.5, 0.5]);
//! // Theorem 1 holds for the leader's star too, but there xᵀLx > 0 fails (N >= 4)
//! let star = synctrack_graph::generate::star(5)?.certificate();
//! assert!(star.m_matrix && star.symmetric_part_positive_definite == Some(false));
//! # Ok::<(), synctrack_graph::GraphError>(())
//! ```
#![warn(missing_docs)]

mod certificate;
mod dense;
mod error;
mod error_gain;
pub mod generate;
mod graph;
mod source;
mod spec;
mod spectral;
mod structure;

pub use certificate::{
    Certificate, CertifyOptions, DEFAULT_DENSE_LIMIT, POSITIVE_TOL, ROW_SUM_TOL, certify,
};
pub use error::{GraphError, MAX_FOLLOWERS, MAX_GENERATED_EDGES};
pub use error_gain::{ErrorGain, error_gain};
pub use generate::WeightRange;
pub use graph::{Edge, Graph, Neighbours};
pub use source::{GeneratorSpec, GraphSource};
pub use spec::{EdgeSpec, GraphSpec};
pub use spectral::{Complex, Work, laplacian_eigenvalues};
pub use structure::Reachability;
