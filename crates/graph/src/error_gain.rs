//! The gain from the filtered errors to the synchronisation errors, and Lemma 2's claim about
//! it.
//!
//! The paper's (19) is ξ̃ = L⁻¹ s: the followers' filtered errors s_i (the leader's entry is
//! 0) give the synchronisation errors ξ̃_i = ξ_i − ξ_0 through the inverse Laplacian. Only
//! the follower block L_ff (rows and columns 1..N) acts, because s_0 = 0. Lemma 2 bounds
//! ‖L⁻¹ s‖ by N λ_max(L⁻¹) max_i |s_i|. For an M-matrix L⁻¹ ≥ 0 elementwise, so over the box
//! max_i |s_i| ≤ 1 every |ξ̃_i| is largest at s = 1: (L_ff⁻¹ 1)_i is the exact worst-case gain
//! of follower i, and ‖L_ff⁻¹ 1‖₂ the exact worst case of ‖ξ̃‖₂, which can exceed N λ_max.

use nalgebra::DMatrix;

use crate::Graph;

/// The follower block of L⁻¹ and the worst-case gains it gives (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorGain {
    /// N.
    pub followers: usize,
    /// L_ff⁻¹, row-major N × N: entry `(i − 1) N + (j − 1)` is the gain from s_j to ξ̃_i.
    pub inverse: Vec<f64>,
    /// L_ff⁻¹ 1: the largest |ξ̃_i| over max_j |s_j| ≤ 1, follower by follower.
    pub row_sums: Vec<f64>,
    /// ‖L_ff⁻¹‖∞ = max_i (L_ff⁻¹ 1)_i. Never above the extended ‖L⁻¹‖∞, whose extra column
    /// is the leader's, which multiplies s_0 = 0.
    pub norm_inf: f64,
    /// ‖L_ff⁻¹ 1‖₂: the largest ‖ξ̃‖₂ over max_j |s_j| ≤ 1.
    pub worst_norm2: f64,
    /// Lemma 2's λ_max(L⁻¹) of the extended L, read as ρ(L⁻¹) (the certificate's
    /// `inv_l_spectral_radius`).
    pub lambda_max: f64,
    /// Lemma 2's bound on that worst case, N λ_max(L⁻¹).
    pub lemma2_bound: f64,
}

impl ErrorGain {
    /// Entry `(i, j)` of L_ff⁻¹ for followers `i, j` in `1..=N`.
    pub fn entry(&self, i: usize, j: usize) -> f64 {
        self.inverse[(i - 1) * self.followers + (j - 1)]
    }

    /// `L_ff⁻¹ v` for a vector of the followers' values (`v[0]` is follower 1).
    pub fn apply(&self, v: &[f64]) -> Vec<f64> {
        let n = self.followers;
        (0..n)
            .map(|r| (0..n).map(|c| self.inverse[r * n + c] * v[c]).sum())
            .collect()
    }

    /// Whether Lemma 2's inequality fails on this graph: ‖L⁻¹ s‖₂ > N λ_max max|s_i| at s = 1.
    pub fn lemma2_fails(&self) -> bool {
        self.worst_norm2 > self.lemma2_bound
    }
}

/// [`ErrorGain`] of `graph`. `None` when a follower is not reachable from the leader (then
/// L is singular, or L⁻¹ ≥ 0 fails to give the worst case), when N + 1 exceeds
/// `dense_limit` (the inverse is dense, O(N²) memory and O(N³) work), or when ρ(L⁻¹) is not
/// available.
///
/// ```
/// use synctrack_graph::{Graph, error_gain};
/// // a chain 0 -> 1 -> 2: ξ̃ = (s1, s1 + s2), so the worst case is (1, 2)
/// let g = Graph::from_json_str(r#"{"followers": 2, "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 2}]}"#)?;
/// let gain = error_gain(&g, 100).unwrap();
/// assert_eq!(gain.row_sums, vec![1.0, 2.0]);
/// assert_eq!(gain.worst_norm2, 5f64.sqrt());
/// assert!(gain.lemma2_fails()); // √5 > 2 = N λ_max
/// # Ok::<(), synctrack_graph::GraphError>(())
/// ```
pub fn error_gain(graph: &Graph, dense_limit: usize) -> Option<ErrorGain> {
    let n = graph.followers();
    if n + 1 > dense_limit || !graph.reachability().spanning_tree() {
        return None;
    }
    let lambda_max = graph.certificate().inv_l_spectral_radius?;
    let l = graph.laplacian_dense();
    let lff = DMatrix::from_fn(n, n, |r, c| l[(r + 1, c + 1)]);
    let mut inv = DMatrix::<f64>::identity(n, n);
    crate::dense::lu_solve_in_place(lff, &mut inv);
    let inverse: Vec<f64> = (0..n)
        .flat_map(|r| (0..n).map(move |c| (r, c)))
        .map(|(r, c)| inv[(r, c)])
        .collect();
    if inverse.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let row_sums: Vec<f64> = (0..n)
        .map(|r| inverse[r * n..(r + 1) * n].iter().sum())
        .collect();
    let norm_inf = row_sums.iter().copied().fold(0.0, f64::max);
    let worst_norm2 = row_sums.iter().map(|v| v * v).sum::<f64>().sqrt();
    Some(ErrorGain {
        followers: n,
        inverse,
        row_sums,
        norm_inf,
        worst_norm2,
        lambda_max,
        lemma2_bound: n as f64 * lambda_max,
    })
}
