//! The certificate's spectral fields (block by block, with either backend of `src/dense.rs`)
//! agree with nalgebra's dense solvers (LU, symmetric eigen, SVD, and a Perron–Frobenius
//! bisection for the spectral radii) applied to L built straight from the edge list, to 1e-6, on random graphs the
//! code has not seen (random digraphs with cycles and random weights).

mod common;

use common::*;
use synctrack_graph::{WeightRange, generate};

#[test]
fn certificate_agrees_with_nalgebra_on_random_digraphs() {
    let weights = Some(WeightRange { min: 0.2, max: 5.0 });
    let mut checked = 0;
    for seed in 0..24u64 {
        let followers = 5 + 3 * seed as usize;
        let mean = [2.5, 3.0, 4.0][seed as usize % 3];
        let g = generate::random_digraph(followers, mean, weights, 1000 + seed).unwrap();
        let c = g.certificate();
        let l = laplacian(&g);
        let a = adjacency(&g);
        let inv = l
            .clone()
            .try_inverse()
            .expect("spanning tree: L invertible");

        let tol = 1e-6;
        // A >= 0: its Perron root ρ(A) is an eigenvalue of largest modulus and so also of
        // largest real part, hence min Re λ(L) = 1 - ρ(A); likewise L⁻¹ >= 0 has ρ(L⁻¹) =
        // its Perron root, computed separately from the inverse.
        let rho = perron_root(&a);
        let min_re = 1.0 - rho;
        let rho_inv = perron_root(&inv.map(|x| x.max(0.0)));
        let pairs = [
            ("spectral_radius_a", c.spectral_radius_a, rho),
            ("min_real_eig_l", c.min_real_eig_l, min_re),
            ("inv_l_spectral_radius", c.inv_l_spectral_radius, rho_inv),
            (
                "symmetric_part_min_eig",
                c.symmetric_part_min_eig,
                sym_min_eig(&l),
            ),
            ("inv_l_norm2", c.inv_l_norm2, inv.singular_values().max()),
            ("inv_l_norm_inf", c.inv_l_norm_inf, norm_inf(&inv)),
        ];
        for (name, got, want) in pairs {
            let got = got.unwrap_or_else(|| panic!("seed {seed}: {name} is null"));
            assert!(
                close(got, want, tol),
                "seed {seed}, N = {followers}: {name} = {got}, nalgebra {want}"
            );
        }
        assert_eq!(
            c.symmetric_part_positive_definite,
            Some(sym_min_eig(&l) > 0.0),
            "seed {seed}"
        );
        assert!(c.nonsingular && c.spanning_tree);
        assert!(
            !c.acyclic,
            "seed {seed}: expected cycles so the comparison is not trivial"
        );
        checked += 1;
    }
    assert_eq!(checked, 24);
}
