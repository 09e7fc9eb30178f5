//! Known answers: chain, star and ring against closed forms, the paper's graph against a
//! hand-computed L⁻¹, and graphs without a spanning tree.

mod common;

use std::f64::consts::PI;

use common::*;
use nalgebra::DMatrix;
use synctrack_graph::{Graph, Work, generate, laplacian_eigenvalues};

const PAPER: &str = r#"{"followers": 6, "edges": [
    {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 0, "to": 3}, {"from": 2, "to": 3},
    {"from": 3, "to": 4}, {"from": 4, "to": 5}, {"from": 5, "to": 6}, {"from": 1, "to": 6}]}"#;

fn assert_close(what: &str, got: Option<f64>, want: f64, tol: f64) {
    let got = got.unwrap_or_else(|| panic!("{what}: null"));
    assert!(close(got, want, tol), "{what}: got {got}, want {want}");
}

/// Chain 0 -> 1 -> ... -> N: L = I - S (S the down-shift) of size n = N + 1, so L⁻¹ is
/// lower triangular with every entry 1: ‖L⁻¹‖∞ = n. Its inverse I - S has singular values
/// 2 sin((2k-1)π / (2(2n+1))), so ‖L⁻¹‖₂ = 1 / (2 sin(π / (4n + 2))). The symmetric part
/// I - (S + Sᵀ)/2 is the path Laplacian with eigenvalues 1 - cos(kπ/(n+1)).
#[test]
fn chain_matches_closed_forms() {
    for followers in [1usize, 2, 5, 40, 300] {
        let n = (followers + 1) as f64;
        let c = generate::chain(followers).unwrap().certificate();
        assert!(
            c.spanning_tree && c.m_matrix && c.acyclic,
            "N = {followers}"
        );
        assert_eq!(c.spectral_radius_a, Some(0.0));
        assert_eq!(c.min_real_eig_l, Some(1.0));
        assert_eq!(c.inv_l_spectral_radius, Some(1.0));
        assert_eq!(c.inv_l_norm_inf, Some(n));
        assert_close(
            "norm2",
            c.inv_l_norm2,
            1.0 / (2.0 * (PI / (4.0 * n + 2.0)).sin()),
            1e-10,
        );
        assert_close(
            "sym",
            c.symmetric_part_min_eig,
            1.0 - (PI / (n + 1.0)).cos(),
            1e-9,
        );
        assert_eq!(c.symmetric_part_positive_definite, Some(true));
    }
}

/// Star 0 -> i: A = u e₀ᵀ, A² = 0, L⁻¹ = I + A, so ‖L⁻¹‖∞ = 2. (L⁻¹)ᵀL⁻¹ restricted to
/// span{e₀, u/√N} is [[1 + N, √N], [√N, 1]], so ‖L⁻¹‖₂ = (√N + √(N + 4))/2; the symmetric
/// part has eigenvalues 1 ± √N/2, positive definite exactly for N < 4.
#[test]
fn star_matches_closed_forms() {
    for followers in [1usize, 3, 4, 5, 16, 100] {
        let n = followers as f64;
        let c = generate::star(followers).unwrap().certificate();
        assert!(c.spanning_tree && c.m_matrix && c.acyclic);
        assert_eq!(c.spectral_radius_a, Some(0.0));
        assert_eq!(c.inv_l_norm_inf, Some(2.0));
        assert_close(
            "norm2",
            c.inv_l_norm2,
            (n.sqrt() + (n + 4.0).sqrt()) / 2.0,
            1e-10,
        );
        assert_close("sym", c.symmetric_part_min_eig, 1.0 - n.sqrt() / 2.0, 1e-10);
        assert_eq!(
            c.symmetric_part_positive_definite,
            Some(followers < 4),
            "N = {followers}"
        );
    }
}

/// Ring 1 -> ... -> N -> 1 with 0 -> 1: the cycle block C satisfies C^N = I/2 (the product
/// of the weights round the cycle is 1/2), so its eigenvalues are 2^(-1/N) ω^k with ω the
/// N-th roots of unity: ρ(A) = 2^(-1/N), and λ(L) = {1} ∪ {1 - 2^(-1/N) ω^k}. L x = 1 gives
/// x_1 = 1 + (1 + x_N)/2, x_i = 1 + x_(i-1): x_N = 2N + 1 = ‖L⁻¹‖∞.
#[test]
fn ring_matches_closed_forms() {
    for followers in [2usize, 3, 7, 30] {
        let n = followers as f64;
        let g = generate::ring(followers).unwrap();
        let c = g.certificate();
        let r = 2f64.powf(-1.0 / n);
        assert!(c.spanning_tree && c.m_matrix && !c.acyclic);
        assert_eq!(c.largest_cycle_block, followers);
        assert_close("rho", c.spectral_radius_a, r, 1e-10);
        assert_close("min re", c.min_real_eig_l, 1.0 - r, 1e-10);
        assert_close("rho inv", c.inv_l_spectral_radius, 1.0 / (1.0 - r), 1e-9);
        assert_close("inf", c.inv_l_norm_inf, 2.0 * n + 1.0, 1e-10);

        let mut got: Vec<(f64, f64)> = laplacian_eigenvalues(&g, 1000)
            .unwrap()
            .iter()
            .map(|z| (z.re, z.im))
            .collect();
        let mut want: Vec<(f64, f64)> = std::iter::once((1.0, 0.0))
            .chain((0..followers).map(|k| {
                let t = 2.0 * PI * k as f64 / n;
                (1.0 - r * t.cos(), -r * t.sin())
            }))
            .collect();
        let key = |p: &(f64, f64)| ((p.0 * 1e6).round() as i64, (p.1 * 1e6).round() as i64);
        got.sort_by_key(key);
        want.sort_by_key(key);
        for (a, b) in got.iter().zip(&want) {
            assert!(
                (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
                "{a:?} vs {b:?}"
            );
        }
    }
}

/// The paper's graph (paper-scenario.md). A: a10 = a21 = a43 = a54 = 1, a30 = a32 = 1/2,
/// a61 = a65 = 1/2. Row by row, (L⁻¹)_i = e_i + Σ_j a_ij (L⁻¹)_j gives the matrix below. It is
/// acyclic, so every eigenvalue of L and of L⁻¹ is 1, yet ‖L⁻¹‖₂ = 3.83 and ‖L⁻¹‖∞ = 5.
#[test]
fn paper_graph_inverse_has_unit_eigenvalues_but_norm_3_83() {
    #[rustfmt::skip]
    let inv_hand = DMatrix::from_row_slice(7, 7, &[
        1.0, 0.0,  0.0,  0.0, 0.0, 0.0, 0.0,
        1.0, 1.0,  0.0,  0.0, 0.0, 0.0, 0.0,
        1.0, 1.0,  1.0,  0.0, 0.0, 0.0, 0.0,
        1.0, 0.5,  0.5,  1.0, 0.0, 0.0, 0.0,
        1.0, 0.5,  0.5,  1.0, 1.0, 0.0, 0.0,
        1.0, 0.5,  0.5,  1.0, 1.0, 1.0, 0.0,
        1.0, 0.75, 0.25, 0.5, 0.5, 0.5, 1.0,
    ]);
    let g = Graph::from_json_str(PAPER).unwrap();
    let l = laplacian(&g);
    assert!((&l * &inv_hand - DMatrix::<f64>::identity(7, 7)).amax() < 1e-15);
    let dense = g.laplacian_dense();
    assert!((0..7).all(|i| (0..7).all(|j| dense[(i, j)] == l[(i, j)])));

    let c = g.certificate();
    assert!(c.spanning_tree && c.sub_stochastic && c.m_matrix && c.nonsingular && c.acyclic);
    assert!(c.unreachable.is_empty());
    assert_eq!(c.spectral_radius_a, Some(0.0));
    assert_eq!(
        c.inv_l_spectral_radius,
        Some(1.0),
        "Lemma 2's lambda_max(L^-1)"
    );
    assert_eq!(c.inv_l_norm_inf, Some(5.0), "largest hand row sum (row 5)");
    let norm2 = inv_hand.singular_values().max();
    assert_close("norm2", c.inv_l_norm2, norm2, 1e-12);
    assert_eq!(format!("{norm2:.2}"), "3.83", "theory.md's value");
    assert_close("sym", c.symmetric_part_min_eig, sym_min_eig(&l), 1e-12);
    assert!(
        laplacian_eigenvalues(&g, 10)
            .unwrap()
            .iter()
            .all(|z| z.re == 1.0 && z.im == 0.0)
    );
}

/// A closed pair 2 <-> 3 that nobody else reaches: rows 2 and 3 of A are stochastic among
/// themselves, so (0, 0, 1, 1) is in the kernel of L.
#[test]
fn closed_pair_is_unreachable_and_makes_l_singular() {
    let g = Graph::from_json_str(
        r#"{"followers": 3, "edges": [{"from": 0, "to": 1}, {"from": 2, "to": 3},
            {"from": 3, "to": 2}, {"from": 3, "to": 1}]}"#,
    )
    .unwrap();
    let c = g.certificate();
    assert!(!c.spanning_tree && !c.m_matrix && !c.nonsingular);
    assert!(c.sub_stochastic, "every follower has a neighbour");
    assert_eq!(c.unreachable, vec![2, 3]);
    assert_close("rho", c.spectral_radius_a, 1.0, 1e-12);
    assert!(c.min_real_eig_l.unwrap().abs() < 1e-12);
    assert_eq!(
        (c.inv_l_norm2, c.inv_l_norm_inf, c.inv_l_spectral_radius),
        (None, None, None)
    );
    assert!(c.symmetric_part_min_eig.is_some());
}

/// Follower 2 has no neighbour: its row of A is zero (Δ⁻¹ undefined), L stays nonsingular
/// (L = I on that row) but the follower never hears the leader.
#[test]
fn follower_without_neighbours_is_unreachable_but_l_is_nonsingular() {
    let g = Graph::from_json_str(r#"{"followers": 2, "edges": [{"from": 0, "to": 1}]}"#).unwrap();
    let c = g.certificate();
    assert!(!c.spanning_tree && !c.sub_stochastic);
    assert_eq!(c.unreachable, vec![2]);
    assert!(c.m_matrix && c.nonsingular);
    // L⁻¹ = [[1,0,0],[1,1,0],[0,0,1]]
    assert_eq!(c.inv_l_norm_inf, Some(2.0));
}

/// Above the dense limit the dense fields are null; the block fields survive when the
/// cycle blocks are small (here none).
#[test]
fn dense_fields_are_null_above_the_limit() {
    let g = generate::chain(20).unwrap();
    let c = synctrack_graph::certify(&g, &synctrack_graph::CertifyOptions { dense_limit: 10 });
    assert_eq!(c.dense_spectra, Work::OverLimit);
    assert_eq!(c.block_spectra, Work::Computed);
    assert_eq!((c.symmetric_part_min_eig, c.inv_l_norm2), (None, None));
    assert_eq!(c.symmetric_part_positive_definite, None);
    assert_eq!(c.inv_l_norm_inf, Some(21.0));
    let ring = generate::ring(20).unwrap();
    let c = synctrack_graph::certify(&ring, &synctrack_graph::CertifyOptions { dense_limit: 10 });
    assert_eq!(c.block_spectra, Work::OverLimit);
    assert_eq!((c.spectral_radius_a, c.inv_l_norm_inf), (None, None));
    assert!(
        c.spanning_tree && c.m_matrix,
        "structure is exact at any size"
    );
}
