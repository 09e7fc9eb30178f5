//! Spectral work, block by block where the structure allows it (the solvers: [`crate::dense`]).
//!
//! In dependency order of the strongly connected components A is block lower triangular.
//! So the eigenvalues of A are those of its diagonal blocks, a component of one node (no
//! self-loops) contributing an exact 0, and `L x = b` is solved block by block. This is both
//! faster and more accurate than a dense solve of the whole matrix: an acyclic graph gives
//! ρ(A) = 0 exactly, where a dense eigen-solver returns rounding noise of size ε^(1/k) for
//! a nilpotent block of index k (0.4 for a 40-node chain).
//!
//! The singular values of L and the eigenvalues of its symmetric part do not decompose this
//! way; they need the whole dense matrix and so are computed only up to the dense limit.

use nalgebra::DMatrix;

/// A complex number (`num_complex::Complex`, as nalgebra and faer both use it).
pub use nalgebra::Complex;

use crate::dense;
use crate::structure::Components;
use crate::{Graph, Neighbours};

/// Why a group of spectral fields is present or null.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Work {
    /// Computed.
    Computed,
    /// Skipped: the dense work would exceed the dense size limit.
    OverLimit,
    /// The dense solver did not converge (never observed; reported rather than hidden).
    NoConvergence,
}

/// Cost of the block work in units of the dense limit: Σ m³ over blocks of m ≥ 2 nodes.
pub(crate) fn block_cost(comps: &Components) -> f64 {
    comps
        .iter()
        .filter(|c| c.len() > 1)
        .map(|c| (c.len() as f64).powi(3))
        .sum()
}

/// Maps node ids to their component and their position inside it.
pub(crate) struct BlockIndex {
    comp_of: Vec<usize>,
    local: Vec<usize>,
}

impl BlockIndex {
    pub(crate) fn new(n: usize, comps: &Components) -> Self {
        let mut comp_of = vec![0; n];
        let mut local = vec![0; n];
        for (c, members) in comps.iter().enumerate() {
            for (r, &i) in members.iter().enumerate() {
                comp_of[i] = c;
                local[i] = r;
            }
        }
        BlockIndex { comp_of, local }
    }

    /// Dense diagonal block A_CC of component `c` with members `members`.
    fn block(&self, nb: &Neighbours, c: usize, members: &[usize]) -> DMatrix<f64> {
        let m = members.len();
        let mut a = DMatrix::<f64>::zeros(m, m);
        for (r, &i) in members.iter().enumerate() {
            for (j, w) in nb.iter(i) {
                if self.comp_of[j] == c {
                    a[(r, self.local[j])] = w;
                }
            }
        }
        a
    }
}

/// All N + 1 eigenvalues of A (one exact 0 per single-node component). `None` when a block
/// eigen-solve does not converge.
pub(crate) fn eigenvalues_a(
    nb: &Neighbours,
    comps: &Components,
    index: &BlockIndex,
) -> Option<Vec<Complex<f64>>> {
    let mut out = Vec::with_capacity(nb.nodes());
    for (c, members) in comps.iter().enumerate() {
        if members.len() == 1 {
            out.push(Complex::new(0.0, 0.0));
            continue;
        }
        out.extend(dense::eigenvalues(index.block(nb, c, members))?);
    }
    Some(out)
}

/// `x = L⁻¹ 1` by block forward substitution; only call it when L is nonsingular.
pub(crate) fn solve_ones(nb: &Neighbours, comps: &Components, index: &BlockIndex) -> Vec<f64> {
    let mut x = vec![0.0; nb.nodes()];
    for (c, members) in comps.iter().enumerate() {
        if let [i] = members {
            x[*i] = 1.0 + nb.iter(*i).map(|(j, a)| a * x[j]).sum::<f64>();
            continue;
        }
        let m = members.len();
        let a = index.block(nb, c, members);
        let l = DMatrix::from_fn(m, m, |r, s| if r == s { 1.0 } else { 0.0 } - a[(r, s)]);
        let mut rhs = DMatrix::from_fn(m, 1, |r, _| {
            let i = members[r];
            1.0 + nb
                .iter(i)
                .filter(|&(j, _)| index.comp_of[j] != c)
                .map(|(j, a)| a * x[j])
                .sum::<f64>()
        });
        dense::lu_solve_in_place(l, &mut rhs);
        for (r, &i) in members.iter().enumerate() {
            x[i] = rhs[(r, 0)];
        }
    }
    x
}

/// Smallest eigenvalue of `(L + Lᵀ)/2` and smallest singular value of L, from the dense
/// matrix. `None` when a dense solver does not converge.
pub(crate) fn dense_extremes(graph: &Graph) -> Option<(f64, f64)> {
    let l = graph.laplacian_dense();
    let n = l.nrows();
    let sym = DMatrix::from_fn(n, n, |i, j| 0.5 * (l[(i, j)] + l[(j, i)]));
    let eig = dense::symmetric_min_eigenvalue(sym)?;
    let sv = dense::min_singular_value(l)?;
    Some((eig, sv))
}

/// Every eigenvalue of the extended `L = I - A` (N + 1 values, unordered), computed block
/// by block over the strongly connected components. `None` when the block work exceeds
/// `dense_limit³` (Σ m³ over components of m ≥ 2 nodes) or an eigen-solve fails.
///
/// ```
/// // ring 0 -> 1 -> 2 -> 1: A's cycle block [[0, 1/2], [1, 0]] has eigenvalues ±1/√2
/// let g = synctrack_graph::generate::ring(2).unwrap();
/// let mut re: Vec<f64> = synctrack_graph::laplacian_eigenvalues(&g, 100)
///     .unwrap().iter().map(|z| z.re).collect();
/// re.sort_by(f64::total_cmp);
/// let s = 0.5f64.sqrt();
/// assert!((re[0] - (1.0 - s)).abs() < 1e-12 && (re[2] - (1.0 + s)).abs() < 1e-12);
/// ```
pub fn laplacian_eigenvalues(graph: &Graph, dense_limit: usize) -> Option<Vec<Complex<f64>>> {
    let nb = graph.neighbours();
    let comps = crate::structure::components(nb);
    if block_cost(&comps) > (dense_limit as f64).powi(3) {
        return None;
    }
    let index = BlockIndex::new(nb.nodes(), &comps);
    let eig = eigenvalues_a(nb, &comps, &index)?;
    Some(
        eig.into_iter()
            .map(|z| Complex::new(1.0 - z.re, -z.im))
            .collect(),
    )
}
