//! Theorem 1, the readings that hold: on random graphs with a spanning tree rooted at the
//! leader (N up to 40, extra edges with cycles, random weights in [0.1, 10]) A is
//! sub-stochastic and L is a nonsingular M-matrix, so ρ(A) < 1, Re λ(L) > 0 and L⁻¹ >= 0.
//! Without a spanning tree L is singular, and the O(N + E) certificate agrees with the
//! spectra computed independently by nalgebra from the edge list.

mod common;

use common::*;
use nalgebra::DMatrix;
use proptest::prelude::*;
use synctrack_graph::{Edge, Graph, laplacian_eigenvalues};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn spanning_tree_gives_nonsingular_m_matrix(tg in tree_graph(40, false)) {
        let g = tg.graph();
        let c = g.certificate();
        prop_assert!(c.spanning_tree && c.unreachable.is_empty());
        prop_assert!(c.sub_stochastic && c.m_matrix && c.nonsingular);

        // sub-stochastic and Z-matrix, from the independently built matrix
        let a = adjacency(&g);
        prop_assert!(a.iter().all(|&x| x >= 0.0));
        prop_assert_eq!(a.row(0).sum(), 0.0);
        for i in 1..a.nrows() {
            prop_assert!((a.row(i).sum() - 1.0).abs() < 1e-12);
        }

        // ρ(A) < 1 and every eigenvalue of L in the open right half-plane
        let rho = c.spectral_radius_a.unwrap();
        prop_assert!(rho < 1.0, "rho(A) = {}", rho);
        prop_assert!(c.min_real_eig_l.unwrap() > 0.0);
        let eig = laplacian_eigenvalues(&g, 1000).unwrap();
        prop_assert_eq!(eig.len(), g.followers() + 1);
        prop_assert!(eig.iter().all(|z| z.re > 0.0));

        // L⁻¹ >= 0 elementwise (nalgebra inverse), and the certificate's ‖L⁻¹‖∞ is its
        // largest row sum
        let l = laplacian(&g);
        let inv = l.clone().try_inverse().unwrap();
        let scale = norm_inf(&inv);
        prop_assert!(inv.iter().all(|&x| x >= -1e-12 * scale), "negative entry in L^-1");
        prop_assert!(close(c.inv_l_norm_inf.unwrap(), scale, 1e-9));
        prop_assert!(close(c.inv_l_norm2.unwrap(), 1.0 / sigma_min(&l), 1e-9));
    }

    #[test]
    fn acyclic_graph_has_nilpotent_adjacency(tg in tree_graph(40, true)) {
        let g = tg.graph();
        let c = g.certificate();
        prop_assert!(c.acyclic && c.spanning_tree && c.nonsingular);
        prop_assert!(c.spectral_radius_a.unwrap() <= 1e-12);
        prop_assert!(laplacian_eigenvalues(&g, 1000).unwrap().iter()
            .all(|z| (z.re - 1.0).abs() <= 1e-12 && z.im.abs() <= 1e-12));
        // independent reason: A^(N+1) = 0 for a nilpotent (N+1) x (N+1) matrix
        let a = adjacency(&g);
        let mut p = DMatrix::<f64>::identity(a.nrows(), a.nrows());
        for _ in 0..a.nrows() {
            p = &p * &a;
        }
        prop_assert!(p.amax() <= 1e-12, "A^n has entry {}", p.amax());
    }

    #[test]
    fn no_spanning_tree_gives_singular_laplacian(cg in closed_set_graph(40)) {
        let g = cg.graph();
        let c = g.certificate();
        prop_assert!(!c.spanning_tree);
        prop_assert_eq!(&c.unreachable, &cg.closed_ids());
        prop_assert!(!c.m_matrix && !c.nonsingular);
        prop_assert!(c.inv_l_norm2.is_none() && c.inv_l_norm_inf.is_none());
        // the spectra agree: σ_min(L) = 0 (nalgebra), ρ(A) = 1 and min Re λ(L) = 0 (the certificate)
        let l = laplacian(&g);
        prop_assert!(sigma_min(&l) <= 1e-9, "sigma_min = {}", sigma_min(&l));
        prop_assert!((c.spectral_radius_a.unwrap() - 1.0).abs() <= 1e-9);
        prop_assert!(c.min_real_eig_l.unwrap().abs() <= 1e-9);
    }
}

/// Any digraph: N <= 10, weights in [0.5, 2] (so a nonsingular L has σ_min well above the
/// threshold), followers may have no neighbour at all.
fn any_digraph() -> impl Strategy<Value = (usize, Vec<Edge>)> {
    (1usize..=10).prop_flat_map(|n| {
        let edge =
            (0..=n, 1..=n, 0.5f64..2.0).prop_map(|(from, to, weight)| Edge { from, to, weight });
        (Just(n), proptest::collection::vec(edge, 0..=3 * n))
    })
}

/// Reachability by fixed-point iteration over the edge list: independent of the BFS.
fn reachable_naive(n: usize, edges: &[Edge]) -> Vec<bool> {
    let mut r = vec![false; n + 1];
    r[0] = true;
    loop {
        let mut changed = false;
        for e in edges {
            if r[e.from] && !r[e.to] {
                r[e.to] = true;
                changed = true;
            }
        }
        if !changed {
            return r;
        }
    }
}

proptest! {
    #![proptest_config(config(160))]

    #[test]
    fn structural_certificate_agrees_with_spectra((n, raw) in any_digraph()) {
        let mut seen = std::collections::HashSet::new();
        let edges: Vec<Edge> = raw.into_iter()
            .filter(|e| e.from != e.to && seen.insert((e.from, e.to)))
            .collect();
        let g = Graph::new(n, edges.clone()).unwrap();
        let c = g.certificate();
        let reach = reachable_naive(n, &edges);
        let unreachable: Vec<usize> = (1..=n).filter(|&i| !reach[i]).collect();
        prop_assert_eq!(&c.unreachable, &unreachable);
        prop_assert_eq!(c.spanning_tree, unreachable.is_empty());
        let l = laplacian(&g);
        let spectral_nonsingular = sigma_min(&l) > 1e-9;
        prop_assert_eq!(c.nonsingular, spectral_nonsingular, "sigma_min = {}", sigma_min(&l));
        prop_assert_eq!(c.m_matrix, spectral_nonsingular);
        prop_assert_eq!(c.spectral_radius_a.unwrap() < 1.0 - 1e-9, spectral_nonsingular);
        // Theorem 1: a spanning tree implies all of it
        if c.spanning_tree {
            prop_assert!(c.sub_stochastic && c.nonsingular);
        }
        // sub-stochastic exactly when every follower has a neighbour
        prop_assert_eq!(c.sub_stochastic, (1..=n).all(|i| edges.iter().any(|e| e.to == i)));
    }
}
