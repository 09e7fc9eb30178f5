//! The Theorem 1 certificate: exact structure at any size, spectra up to a dense limit.

use serde::{Deserialize, Serialize};

use crate::Graph;
use crate::spectral::{self, BlockIndex, Work};
use crate::structure::{components, reach_from};

/// Default dense size limit: matrices of up to this many rows (N + 1) get the dense spectral
/// fields. Chosen from measurements (`docs/performance.md`, release build, 2-core machine):
/// the full certificate of a random digraph costs 73 ms at 250 nodes, 0.30 s at 500 and 1.8 s
/// at 1000, so 500 keeps `graph check` well under a second; `--dense-limit` raises it.
pub const DEFAULT_DENSE_LIMIT: usize = 500;

/// Tolerance on a normalised row sum being 1 (the rows are exact up to rounding).
pub const ROW_SUM_TOL: f64 = 1e-12;

/// An eigenvalue above this counts as positive (the matrices have unit diagonal, so this is
/// also a relative tolerance). The star of three children has its smallest symmetric-part
/// eigenvalue exactly 0, which must not read as positive definite.
pub const POSITIVE_TOL: f64 = 1e-12;

/// Options of [`certify`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CertifyOptions {
    /// Dense size limit. The dense fields (symmetric part, ‖L⁻¹‖₂) are computed when
    /// `N + 1 <= dense_limit`; the block fields (ρ(A), min Re λ(L), ρ(L⁻¹), ‖L⁻¹‖∞) when
    /// the strongly connected components of two or more nodes have Σ m³ <= dense_limit³.
    pub dense_limit: usize,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            dense_limit: DEFAULT_DENSE_LIMIT,
        }
    }
}

/// What Theorem 1 needs and gives, for the extended `(N+1) x (N+1)` matrices `A` (row
/// normalised, row 0 zero) and `L = I - A`. Serialised as the object `graph check --json`
/// prints; `null` marks a spectral field that was not computed (see [`Work`]) or that does
/// not exist (the inverse norms of a singular L).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// N.
    pub followers: usize,
    /// Number of edges.
    pub edges: usize,
    /// Every follower is reachable from the leader (Theorem 1's hypothesis). Exact.
    pub spanning_tree: bool,
    /// Followers not reachable from the leader, ascending. Exact.
    pub unreachable: Vec<usize>,
    /// `A >= 0`, row 0 sums to 0 and every follower row to 1 (within [`ROW_SUM_TOL`]): false
    /// exactly when some follower has no neighbour.
    pub sub_stochastic: bool,
    /// L is a nonsingular M-matrix: off-diagonal entries <= 0, unit diagonal, weakly
    /// diagonally dominant and weakly chained diagonally dominant (every row reaches a
    /// strictly dominant row, the leader's or a follower's without neighbours, through
    /// nonzero entries). Exact, O(N + E).
    pub m_matrix: bool,
    /// L is nonsingular. For `L = I - A` with `A >= 0` and row sums <= 1 this is equivalent
    /// to `m_matrix` (a weakly diagonally dominant Z-matrix is nonsingular exactly when it is
    /// weakly chained); it is decided structurally and agrees with the spectra in the tests.
    pub nonsingular: bool,
    /// No directed cycle: A is nilpotent, ρ(A) = 0 and every eigenvalue of L is 1.
    pub acyclic: bool,
    /// Size of the largest strongly connected component (1 when acyclic).
    pub largest_cycle_block: usize,
    /// The dense limit the certificate was computed with.
    pub dense_limit: usize,
    /// Status of the block fields.
    pub block_spectra: Work,
    /// Status of the dense fields.
    pub dense_spectra: Work,
    /// Spectral radius ρ(A). Block field.
    pub spectral_radius_a: Option<f64>,
    /// Smallest real part of an eigenvalue of L. Block field.
    pub min_real_eig_l: Option<f64>,
    /// ρ(L⁻¹) = 1 / min |λ(L)|: the "λ_max(L⁻¹)" of Lemma 2, which is not a norm bound for
    /// non-symmetric L. Block field, null when L is singular.
    pub inv_l_spectral_radius: Option<f64>,
    /// Smallest eigenvalue of the symmetric part `(L + Lᵀ)/2`. Dense field.
    pub symmetric_part_min_eig: Option<f64>,
    /// `xᵀ L x > 0` for all x ≠ 0, i.e. the smallest eigenvalue of the symmetric part is
    /// above [`POSITIVE_TOL`]. This is the reading of "L is positive definite" that does
    /// NOT follow from Theorem 1. Dense field.
    pub symmetric_part_positive_definite: Option<bool>,
    /// ‖L⁻¹‖₂ = 1 / σ_min(L), the gain from s to the synchronisation error in the 2-norm.
    /// Dense field, null when L is singular.
    pub inv_l_norm2: Option<f64>,
    /// ‖L⁻¹‖∞ = max_i (L⁻¹ 1)_i (L⁻¹ >= 0), which is 1 + the longest expected walk from a
    /// follower back to the leader along A. Block field, null when L is singular.
    pub inv_l_norm_inf: Option<f64>,
}

impl Certificate {
    /// Theorem 1's hypothesis holds: every follower is reachable from the leader.
    pub fn holds(&self) -> bool {
        self.spanning_tree
    }
}

impl Graph {
    /// The certificate with [`CertifyOptions::default`].
    ///
    /// ```
    /// let g = synctrack_graph::generate::chain(3).unwrap();
    /// let c = g.certificate();
    /// assert!(c.spanning_tree && c.m_matrix && c.acyclic);
    /// assert_eq!(c.spectral_radius_a, Some(0.0));
    /// // L⁻¹ of the chain is lower triangular with every entry 1: the last row sums to N + 1
    /// assert_eq!(c.inv_l_norm_inf, Some(4.0));
    /// ```
    pub fn certificate(&self) -> Certificate {
        certify(self, &CertifyOptions::default())
    }
}

/// Compute the Theorem 1 certificate of `graph`.
pub fn certify(graph: &Graph, options: &CertifyOptions) -> Certificate {
    let nb = graph.neighbours();
    let n = nb.nodes();
    let reach = graph.reachability();

    let z_matrix = nb.weights().iter().all(|&a| a >= 0.0);
    let row_sum = |i: usize| nb.row_weights(i).iter().sum::<f64>();
    let sub_stochastic = z_matrix
        && nb.in_degree(0) == 0
        && (1..n).all(|i| nb.in_degree(i) > 0 && (row_sum(i) - 1.0).abs() <= ROW_SUM_TOL);
    let weakly_dominant = (0..n).all(|i| row_sum(i) <= 1.0 + ROW_SUM_TOL);
    let strictly_dominant_rows = (0..n).filter(|&i| nb.in_degree(i) == 0);
    let chained = reach_from(nb, strictly_dominant_rows).iter().all(|&r| r);
    let m_matrix = z_matrix && weakly_dominant && chained;
    let nonsingular = m_matrix;

    let comps = components(nb);
    let largest = comps.largest();
    let mut cert = Certificate {
        followers: graph.followers(),
        edges: nb.nnz(),
        spanning_tree: reach.spanning_tree(),
        unreachable: reach.unreachable().to_vec(),
        sub_stochastic,
        m_matrix,
        nonsingular,
        acyclic: largest == 1,
        largest_cycle_block: largest,
        dense_limit: options.dense_limit,
        block_spectra: Work::OverLimit,
        dense_spectra: Work::OverLimit,
        spectral_radius_a: None,
        min_real_eig_l: None,
        inv_l_spectral_radius: None,
        symmetric_part_min_eig: None,
        symmetric_part_positive_definite: None,
        inv_l_norm2: None,
        inv_l_norm_inf: None,
    };

    if spectral::block_cost(&comps) <= (options.dense_limit as f64).powi(3) {
        let index = BlockIndex::new(n, &comps);
        match spectral::eigenvalues_a(nb, &comps, &index) {
            Some(eig) => {
                cert.block_spectra = Work::Computed;
                cert.spectral_radius_a = Some(eig.iter().map(|z| z.norm()).fold(0.0, f64::max));
                cert.min_real_eig_l =
                    Some(eig.iter().map(|z| 1.0 - z.re).fold(f64::INFINITY, f64::min));
                if nonsingular {
                    let min_abs = eig
                        .iter()
                        .map(|z| (1.0 - z.re).hypot(z.im))
                        .fold(f64::INFINITY, f64::min);
                    cert.inv_l_spectral_radius = Some(1.0 / min_abs);
                }
            }
            None => cert.block_spectra = Work::NoConvergence,
        }
        if nonsingular {
            let x = spectral::solve_ones(nb, &comps, &index);
            cert.inv_l_norm_inf = Some(x.iter().copied().fold(0.0, f64::max));
        }
    }

    if n <= options.dense_limit {
        match spectral::dense_extremes(graph) {
            Some((sym_min, sigma_min)) => {
                cert.dense_spectra = Work::Computed;
                cert.symmetric_part_min_eig = Some(sym_min);
                cert.symmetric_part_positive_definite = Some(sym_min > POSITIVE_TOL);
                if nonsingular {
                    cert.inv_l_norm2 = Some(1.0 / sigma_min);
                }
            }
            None => cert.dense_spectra = Work::NoConvergence,
        }
    }
    cert
}
