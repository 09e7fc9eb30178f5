//! Seeded graph generators for tests, sweeps and large scenarios.
//!
//! Random generators use [`ChaCha8Rng`] seeded with `seed_from_u64(seed)`: the same
//! parameters and seed give the same graph on every platform (for a given version of this
//! crate). Every generator returns a validated [`Graph`]; every random one contains a
//! spanning tree rooted at the leader by construction.

use std::collections::HashSet;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{MAX_FOLLOWERS, MAX_GENERATED_EDGES};
use crate::{Edge, Graph, GraphError};

/// Range of random edge weights, drawn uniformly from `[min, max]`; `0 < min <= max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WeightRange {
    /// Smallest weight, > 0.
    pub min: f64,
    /// Largest weight, >= min and finite.
    pub max: f64,
}

fn unit(from: usize, to: usize) -> Edge {
    Edge {
        from,
        to,
        weight: 1.0,
    }
}

/// `0 -> 1 -> 2 -> ... -> N`, unit weights. Acyclic; L⁻¹ is lower triangular with every
/// entry 1.
pub fn chain(followers: usize) -> Result<Graph, GraphError> {
    Graph::new(followers, (1..=followers).map(|i| unit(i - 1, i)))
}

/// `0 -> i` for every follower, unit weights: everyone hears the leader.
pub fn star(followers: usize) -> Result<Graph, GraphError> {
    Graph::new(followers, (1..=followers).map(|i| unit(0, i)))
}

/// The ring `1 -> 2 -> ... -> N -> 1` with the leader link `0 -> 1`, unit weights; needs
/// N >= 2. Follower 1 averages the leader and follower N, so ρ(A) = 2^(-1/N).
pub fn ring(followers: usize) -> Result<Graph, GraphError> {
    if followers < 2 {
        return Err(GraphError::BadGenerator {
            kind: "ring",
            field: "followers",
            reason: format!("a ring needs at least 2 followers (got {followers})"),
        });
    }
    let ring = (2..=followers).map(|i| unit(i - 1, i));
    Graph::new(
        followers,
        [unit(0, 1), unit(followers, 1)].into_iter().chain(ring),
    )
}

fn check_followers(followers: usize) -> Result<(), GraphError> {
    if followers == 0 {
        return Err(GraphError::NoFollowers);
    }
    if followers > MAX_FOLLOWERS {
        return Err(GraphError::TooManyFollowers {
            followers,
            max: MAX_FOLLOWERS,
        });
    }
    Ok(())
}

fn check_weights(kind: &'static str, weights: Option<WeightRange>) -> Result<(), GraphError> {
    if let Some(w) = weights
        && !(w.min > 0.0 && w.min <= w.max && w.max.is_finite())
    {
        return Err(GraphError::BadGenerator {
            kind,
            field: "weights",
            reason: format!(
                "weights need 0 < min <= max < infinity (got min {}, max {})",
                w.min, w.max
            ),
        });
    }
    Ok(())
}

fn draw_weight(rng: &mut ChaCha8Rng, weights: Option<WeightRange>) -> f64 {
    match weights {
        None => 1.0,
        Some(w) if w.min == w.max => w.min,
        Some(w) => rng.random_range(w.min..=w.max),
    }
}

/// A random recursive spanning tree rooted at the leader plus `extra_edges` distinct random
/// edges.
///
/// The followers are shuffled; each one, in that order, gets a parent drawn uniformly from
/// the leader and the followers before it (expected depth O(log N)). Extra edges go into a
/// uniformly drawn follower from a uniformly drawn other node, without duplicates; with
/// `acyclic` they only go from earlier to later nodes of the order, so the graph stays a DAG;
/// without it they close cycles. `weights: None` gives unit weights.
pub fn random_tree(
    followers: usize,
    extra_edges: usize,
    acyclic: bool,
    weights: Option<WeightRange>,
    seed: u64,
) -> Result<Graph, GraphError> {
    const KIND: &str = "random-tree";
    check_followers(followers)?;
    check_weights(KIND, weights)?;
    let n = followers;
    // pairs (from, to) possible beyond the tree: all N² into followers, or N(N+1)/2 forward
    let possible = if acyclic { n * (n + 1) / 2 } else { n * n } - n;
    if extra_edges > possible || n + extra_edges > MAX_GENERATED_EDGES {
        return Err(GraphError::BadGenerator {
            kind: KIND,
            field: "extra_edges",
            reason: format!(
                "{extra_edges} extra edges asked for, but only {} are possible here (limit {MAX_GENERATED_EDGES} edges in all)",
                possible.min(MAX_GENERATED_EDGES.saturating_sub(n))
            ),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut order: Vec<usize> = (1..=n).collect();
    order.shuffle(&mut rng);
    order.insert(0, 0);
    let mut position = vec![0usize; n + 1];
    for (p, &v) in order.iter().enumerate() {
        position[v] = p;
    }
    let mut edges = Vec::with_capacity(n + extra_edges);
    let mut present: HashSet<(usize, usize)> = HashSet::with_capacity(n + extra_edges);
    for p in 1..=n {
        let parent = order[rng.random_range(0..p)];
        let child = order[p];
        present.insert((parent, child));
        edges.push(Edge {
            from: parent,
            to: child,
            weight: draw_weight(&mut rng, weights),
        });
    }
    let allowed =
        |from: usize, to: usize| from != to && (!acyclic || position[from] < position[to]);
    if 2 * extra_edges > possible {
        // dense request: enumerate the candidates and take a random subset
        let mut candidates: Vec<(usize, usize)> = (1..=n)
            .flat_map(|to| (0..=n).map(move |from| (from, to)))
            .filter(|&(from, to)| allowed(from, to) && !present.contains(&(from, to)))
            .collect();
        let (chosen, _) = candidates.partial_shuffle(&mut rng, extra_edges);
        for &(from, to) in chosen.iter() {
            let weight = draw_weight(&mut rng, weights);
            edges.push(Edge { from, to, weight });
        }
    } else {
        // sparse request: rejection sampling, expected fewer than two draws per edge
        while edges.len() < n + extra_edges {
            let to = rng.random_range(1..=n);
            let from = rng.random_range(0..=n);
            if allowed(from, to) && present.insert((from, to)) {
                let weight = draw_weight(&mut rng, weights);
                edges.push(Edge { from, to, weight });
            }
        }
    }
    Graph::new(n, edges)
}

/// A random digraph with a spanning tree rooted at the leader and mean in-degree
/// `mean_in_degree` (every follower has at least one neighbour): [`random_tree`] with
/// `round((mean_in_degree - 1) N)` extra edges, cycles allowed. The realised mean in-degree
/// is within `1 / (2N)` of the target. Needs `1 <= mean_in_degree <= N`.
///
/// ```
/// let g = synctrack_graph::generate::random_digraph(10_000, 3.0, None, 7).unwrap();
/// assert_eq!(g.edges().len(), 30_000);
/// assert!(g.reachability().spanning_tree());
/// ```
pub fn random_digraph(
    followers: usize,
    mean_in_degree: f64,
    weights: Option<WeightRange>,
    seed: u64,
) -> Result<Graph, GraphError> {
    const KIND: &str = "random-digraph";
    check_followers(followers)?;
    let n = followers as f64;
    if !(mean_in_degree.is_finite() && (1.0..=n).contains(&mean_in_degree)) {
        return Err(GraphError::BadGenerator {
            kind: KIND,
            field: "mean_in_degree",
            reason: format!(
                "mean in-degree must lie in [1, followers] = [1, {followers}] (got {mean_in_degree})"
            ),
        });
    }
    let extra = ((mean_in_degree - 1.0) * n).round() as usize;
    random_tree(followers, extra, false, weights, seed).map_err(|e| match e {
        GraphError::BadGenerator { field, reason, .. } => GraphError::BadGenerator {
            kind: KIND,
            field: if field == "extra_edges" {
                "mean_in_degree"
            } else {
                field
            },
            reason,
        },
        other => other,
    })
}
