//! A least-squares RBF fit of a smooth function improves as centres are added.
//!
//! Approximation theory (Gaussian RBF spaces on a quasi-uniform lattice whose width shrinks with
//! the spacing are dense in C([−1, 1]²)) says the best fit's error falls as the lattice is
//! refined. We fit `f(z) = sin(π z₁ / 2) cos(z₂) + z₁ z₂ / 2` on a fine sample grid by solving
//! the normal equations `ΨᵀΨ θ = Ψᵀ y` (nalgebra Cholesky, with a 1e-10 relative ridge against
//! round-off), and check the maximum error on a different, offset test grid. The lattice
//! extends 20 % past the data so the boundary is covered as well as the interior (with centres
//! only up to the edge the error stalls near the boundary); the width equals the spacing.

use nalgebra::{DMatrix, DVector};
use synctrack_nn::{Approximator, CentreLayout, RbfSpec};

fn target(z: &[f64]) -> f64 {
    (std::f64::consts::FRAC_PI_2 * z[0]).sin() * z[1].cos() + 0.5 * z[0] * z[1]
}

fn grid(m: usize, shift: f64) -> Vec<[f64; 2]> {
    let at = |i: usize| -1.0 + 2.0 * (i as f64 + shift) / m as f64;
    (0..m)
        .flat_map(|i| (0..m).map(move |j| [at(i), at(j)]))
        .collect()
}

/// Fit with an m×m lattice over [−1.2, 1.2]² and width = spacing; return the max test error.
fn fit_error(m: usize) -> f64 {
    let extent = 1.2;
    let spacing = 2.0 * extent / (m - 1) as f64;
    let nn = RbfSpec {
        inputs: 2,
        nodes: None,
        layout: CentreLayout::Lattice {
            dims: vec![0, 1],
            levels: vec![m, m],
            extent,
        },
        width: spacing,
        offset: None,
        scale: None,
    }
    .validate()
    .unwrap();
    let l = nn.num_basis();
    let train = grid(40, 0.5);
    let mut psi = vec![0.0; l];
    let mut a = DMatrix::zeros(train.len(), l);
    let mut y = DVector::zeros(train.len());
    for (r, z) in train.iter().enumerate() {
        nn.basis(z, &mut psi);
        for k in 0..l {
            a[(r, k)] = psi[k];
        }
        y[r] = target(z);
    }
    let mut normal = a.transpose() * &a;
    let ridge = 1e-10 * normal.diagonal().max();
    for k in 0..l {
        normal[(k, k)] += ridge;
    }
    let theta = normal
        .cholesky()
        .expect("normal matrix is positive definite")
        .solve(&(a.transpose() * y));
    grid(23, 0.3)
        .iter()
        .map(|z| (nn.evaluate(theta.as_slice(), z, &mut psi) - target(z)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn fit_error_falls_as_lattice_nodes_are_added() {
    // Halving the spacing each time: 9, 25, 81, 289 centres.
    let errors: Vec<f64> = [3, 5, 9, 17].iter().map(|&m| fit_error(m)).collect();
    for pair in errors.windows(2) {
        assert!(
            pair[1] < 0.25 * pair[0],
            "error did not fall fourfold: {errors:?}"
        );
    }
    // f spans about [−1.4, 1.4]; 289 centres should fit it to better than 0.1 % of that.
    assert!(errors[3] < 1e-3, "{errors:?}");
}
