//! Shared test helpers: proptest strategies for leader-follower graphs, and the matrices of
//! a graph built independently of the crate (straight from the edge list, with nalgebra).
#![allow(dead_code)]

use std::collections::HashSet;

use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::sample::Index;
use synctrack_graph::{Edge, Graph};

/// A graph drawn by proptest. Follower i's tree parent is below i (so the tree is rooted at
/// the leader); extra edges go anywhere into a follower, or only upwards when `acyclic`.
#[derive(Debug, Clone)]
pub struct TreeGraph {
    pub followers: usize,
    pub parents: Vec<(Index, f64)>,
    pub extra: Vec<(Index, Index, f64)>,
    pub acyclic: bool,
}

impl TreeGraph {
    pub fn edges(&self) -> Vec<Edge> {
        let n = self.followers;
        let mut seen = HashSet::new();
        let mut edges = Vec::new();
        for (k, &(p, weight)) in self.parents.iter().enumerate() {
            let to = k + 1;
            let from = p.index(to);
            seen.insert((from, to));
            edges.push(Edge { from, to, weight });
        }
        for &(t, f, weight) in &self.extra {
            let to = 1 + t.index(n);
            let from = if self.acyclic {
                f.index(to)
            } else {
                f.index(n + 1)
            };
            if from != to && seen.insert((from, to)) {
                edges.push(Edge { from, to, weight });
            }
        }
        edges
    }

    pub fn graph(&self) -> Graph {
        Graph::new(self.followers, self.edges()).expect("strategy builds valid graphs")
    }
}

pub fn weight() -> impl Strategy<Value = f64> {
    0.1f64..10.0
}

/// Spanning-tree graphs with up to `max_n` followers and up to 2N extra edges.
pub fn tree_graph(max_n: usize, acyclic: bool) -> impl Strategy<Value = TreeGraph> {
    (1..=max_n)
        .prop_flat_map(|n| {
            (
                Just(n),
                proptest::collection::vec((any::<Index>(), weight()), n),
                proptest::collection::vec((any::<Index>(), any::<Index>(), weight()), 0..=2 * n),
            )
        })
        .prop_map(move |(followers, parents, extra)| TreeGraph {
            followers,
            parents,
            extra,
            acyclic,
        })
}

/// A graph whose last `closed` followers (at least 2) listen only to each other, each to at
/// least one: no spanning tree, and exactly those followers are unreachable. The others
/// form a spanning-tree graph and may also listen to the closed set.
#[derive(Debug, Clone)]
pub struct ClosedSetGraph {
    pub open: TreeGraph,
    pub closed: usize,
    pub closed_parents: Vec<(Index, f64)>,
    pub closed_extra: Vec<(Index, Index, f64)>,
    pub leaks: Vec<(Index, Index, f64)>,
}

impl ClosedSetGraph {
    pub fn closed_ids(&self) -> Vec<usize> {
        let m = self.open.followers;
        (m + 1..=m + self.closed).collect()
    }

    pub fn graph(&self) -> Graph {
        let m = self.open.followers;
        let k = self.closed;
        let base = m + 1;
        let mut edges = self.open.edges();
        let mut seen: HashSet<(usize, usize)> = edges.iter().map(|e| (e.from, e.to)).collect();
        let mut push = |from: usize, to: usize, weight: f64, edges: &mut Vec<Edge>| {
            if from != to && seen.insert((from, to)) {
                edges.push(Edge { from, to, weight });
            }
        };
        for (r, &(p, w)) in self.closed_parents.iter().enumerate() {
            // another member of the closed set: shift past r
            let s = p.index(k - 1);
            let from = base + if s >= r { s + 1 } else { s };
            push(from, base + r, w, &mut edges);
        }
        for &(t, f, w) in &self.closed_extra {
            push(base + f.index(k), base + t.index(k), w, &mut edges);
        }
        for &(t, f, w) in &self.leaks {
            // into the open part from anywhere
            if m > 0 {
                push(f.index(m + k + 1), 1 + t.index(m), w, &mut edges);
            }
        }
        Graph::new(m + k, edges).expect("strategy builds valid graphs")
    }
}

pub fn closed_set_graph(max_n: usize) -> impl Strategy<Value = ClosedSetGraph> {
    (tree_graph(max_n / 2, false), 2..=max_n / 2)
        .prop_flat_map(|(open, closed)| {
            (
                Just(open),
                Just(closed),
                proptest::collection::vec((any::<Index>(), weight()), closed),
                proptest::collection::vec((any::<Index>(), any::<Index>(), weight()), 0..=closed),
                proptest::collection::vec((any::<Index>(), any::<Index>(), weight()), 0..=4),
            )
        })
        .prop_map(
            |(open, closed, closed_parents, closed_extra, leaks)| ClosedSetGraph {
                open,
                closed,
                closed_parents,
                closed_extra,
                leaks,
            },
        )
}

/// Row-normalised A of the extended graph, built from the edge list alone.
pub fn adjacency(g: &Graph) -> DMatrix<f64> {
    let n = g.followers() + 1;
    let mut a = DMatrix::<f64>::zeros(n, n);
    for e in g.edges() {
        a[(e.to, e.from)] += e.weight;
    }
    for i in 0..n {
        let s: f64 = a.row(i).sum();
        if s > 0.0 {
            for j in 0..n {
                a[(i, j)] /= s;
            }
        }
    }
    a
}

/// L = I - A, built from the edge list alone.
pub fn laplacian(g: &Graph) -> DMatrix<f64> {
    let n = g.followers() + 1;
    DMatrix::<f64>::identity(n, n) - adjacency(g)
}

/// ρ(M) of a nonnegative matrix, without an eigen-solver. By Perron–Frobenius, for M >= 0
/// the matrix tI - M is a nonsingular M-matrix (its inverse exists and is >= 0 elementwise)
/// exactly when t > ρ(M); bisect on t with nalgebra's LU inverse. (nalgebra's
/// `complex_eigenvalues` iterates without a bound and does not return on some of these
/// row-normalised matrices, so it cannot be the independent solver here.)
pub fn perron_root(m: &DMatrix<f64>) -> f64 {
    assert!(
        m.iter().all(|&x| x >= 0.0),
        "perron_root needs a nonnegative matrix"
    );
    let n = m.nrows();
    let above = |t: f64| match (DMatrix::<f64>::identity(n, n) * t - m).try_inverse() {
        Some(inv) => {
            let scale = inv.amax();
            scale.is_finite() && inv.iter().all(|&x| x >= -1e-10 * scale)
        }
        None => false,
    };
    let (mut lo, mut hi) = (0.0, norm_inf(m) + 1.0);
    if above(0.0) && m.iter().all(|&x| x == 0.0) {
        return 0.0;
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if above(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

pub fn sym_min_eig(l: &DMatrix<f64>) -> f64 {
    let s = (l + l.transpose()) * 0.5;
    s.symmetric_eigenvalues().min()
}

pub fn sigma_min(l: &DMatrix<f64>) -> f64 {
    l.singular_values().min()
}

/// Max absolute row sum.
pub fn norm_inf(m: &DMatrix<f64>) -> f64 {
    m.row_iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// |a - b| <= tol * max(1, |b|).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}
