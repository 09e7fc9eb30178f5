//! Exact structure in O(N + E): reachability from the leader and strongly connected
//! components (the block-triangular form of A).

use crate::{Graph, Neighbours};

/// Which followers receive the leader's trajectory, directly or through others.
///
/// Every follower is reachable from node 0 exactly when the graph contains a spanning tree
/// rooted at the leader, the hypothesis of Theorem 1.
///
/// ```
/// let g = synctrack_graph::Graph::from_json_str(
///     r#"{"followers": 3, "edges": [{"from": 0, "to": 1}, {"from": 3, "to": 2}]}"#).unwrap();
/// let r = g.reachability();
/// assert!(!r.spanning_tree());
/// assert_eq!(r.unreachable(), &[2, 3]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reachability {
    reached: Vec<bool>,
    unreachable: Vec<usize>,
}

impl Reachability {
    /// True when every follower is reachable from the leader.
    pub fn spanning_tree(&self) -> bool {
        self.unreachable.is_empty()
    }
    /// Followers not reachable from the leader, ascending.
    pub fn unreachable(&self) -> &[usize] {
        &self.unreachable
    }
    /// Whether node `i` is reachable from the leader (node 0 is). Panics if `i > N`.
    pub fn is_reachable(&self, i: usize) -> bool {
        self.reached[i]
    }
}

impl Graph {
    /// Breadth-first search from node 0 along the edges, O(N + E).
    pub fn reachability(&self) -> Reachability {
        let reached = reach_from(self.neighbours(), [0]);
        let unreachable = (1..reached.len()).filter(|&i| !reached[i]).collect();
        Reachability {
            reached,
            unreachable,
        }
    }
}

/// Out-lists (the transpose of the CSR rows): for each sender j, the receivers i with j ∈ N_i.
fn out_lists(nb: &Neighbours) -> (Vec<usize>, Vec<usize>) {
    let n = nb.nodes();
    let mut ptr = vec![0usize; n + 1];
    for &j in nb.cols() {
        ptr[j + 1] += 1;
    }
    for j in 0..n {
        ptr[j + 1] += ptr[j];
    }
    let mut next = ptr.clone();
    let mut targets = vec![0usize; nb.nnz()];
    for i in 0..n {
        for &j in nb.ids(i) {
            targets[next[j]] = i;
            next[j] += 1;
        }
    }
    (ptr, targets)
}

/// Nodes reachable from any of `sources` following information flow (sender to receiver).
pub(crate) fn reach_from(nb: &Neighbours, sources: impl IntoIterator<Item = usize>) -> Vec<bool> {
    let (ptr, targets) = out_lists(nb);
    let mut reached = vec![false; nb.nodes()];
    let mut queue: Vec<usize> = Vec::new();
    for s in sources {
        if !reached[s] {
            reached[s] = true;
            queue.push(s);
        }
    }
    let mut head = 0;
    while head < queue.len() {
        let j = queue[head];
        head += 1;
        for &i in &targets[ptr[j]..ptr[j + 1]] {
            if !reached[i] {
                reached[i] = true;
                queue.push(i);
            }
        }
    }
    reached
}

/// Strongly connected components of the extended graph, listed so that every component
/// comes after all the components its members listen to (dependency first). In that order
/// A is block lower triangular, so the spectrum of A is the union of the spectra of the
/// diagonal blocks and `L x = b` can be solved block by block.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Components {
    /// Node ids, component by component.
    pub nodes: Vec<usize>,
    /// Component `c` is `nodes[ptr[c]..ptr[c + 1]]`.
    pub ptr: Vec<usize>,
}

impl Components {
    /// Iterate over the components (slices of node ids), dependency first.
    pub fn iter(&self) -> impl Iterator<Item = &[usize]> + '_ {
        self.ptr.windows(2).map(|w| &self.nodes[w[0]..w[1]])
    }
    /// Size of the largest component.
    pub fn largest(&self) -> usize {
        self.iter().map(<[usize]>::len).max().unwrap_or(0)
    }
}

const UNVISITED: usize = usize::MAX;

/// Tarjan's algorithm without recursion (a 20,000-node chain would overflow the stack),
/// following the dependency edges i -> j for j in N_i. O(N + E).
pub(crate) fn components(nb: &Neighbours) -> Components {
    let n = nb.nodes();
    let row_ptr = nb.row_ptr();
    let cols = nb.cols();
    let mut index = vec![UNVISITED; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    let mut call: Vec<(usize, usize)> = Vec::new();
    let mut counter = 0usize;
    let mut out = Components {
        nodes: Vec::with_capacity(n),
        ptr: vec![0],
    };
    for root in 0..n {
        if index[root] != UNVISITED {
            continue;
        }
        index[root] = counter;
        low[root] = counter;
        counter += 1;
        stack.push(root);
        on_stack[root] = true;
        call.push((root, row_ptr[root]));
        while let Some(&mut (v, ref mut pos)) = call.last_mut() {
            if *pos < row_ptr[v + 1] {
                let w = cols[*pos];
                *pos += 1;
                if index[w] == UNVISITED {
                    index[w] = counter;
                    low[w] = counter;
                    counter += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    call.push((w, row_ptr[w]));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            call.pop();
            if let Some(&(u, _)) = call.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    out.nodes.push(w);
                    if w == v {
                        break;
                    }
                }
                out.ptr.push(out.nodes.len());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Edge;

    fn graph(followers: usize, edges: &[(usize, usize)]) -> Graph {
        Graph::new(
            followers,
            edges.iter().map(|&(from, to)| Edge {
                from,
                to,
                weight: 1.0,
            }),
        )
        .unwrap()
    }

    #[test]
    fn components_of_a_ring_with_a_tail_come_dependency_first() {
        // 0 -> 1 -> 2 -> 3 -> 1 (cycle {1,2,3}), 3 -> 4 (tail)
        let g = graph(4, &[(0, 1), (1, 2), (2, 3), (3, 1), (3, 4)]);
        let c = components(g.neighbours());
        let comps: Vec<Vec<usize>> = c
            .iter()
            .map(|s| {
                let mut v = s.to_vec();
                v.sort_unstable();
                v
            })
            .collect();
        assert_eq!(comps, vec![vec![0], vec![1, 2, 3], vec![4]]);
        assert_eq!(c.largest(), 3);
    }

    #[test]
    fn long_chain_needs_no_recursion() {
        let n = 200_000;
        let edges: Vec<(usize, usize)> = (1..=n).map(|i| (i - 1, i)).collect();
        let g = graph(n, &edges);
        let c = components(g.neighbours());
        assert_eq!(c.ptr.len(), n + 2);
        assert_eq!(c.nodes[..3], [0, 1, 2]);
        assert!(g.reachability().spanning_tree());
    }

    #[test]
    fn multi_source_search_reaches_through_a_follower_without_neighbours() {
        // follower 2 has no neighbours; 2 -> 3; 0 -> 1
        let g = graph(3, &[(0, 1), (2, 3)]);
        assert_eq!(
            reach_from(g.neighbours(), [0]),
            vec![true, true, false, false]
        );
        assert_eq!(reach_from(g.neighbours(), [0, 2]), vec![true; 4]);
    }
}
