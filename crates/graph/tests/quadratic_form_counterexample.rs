//! Theorem 1 says "L is positive definite". Read as "xᵀLx > 0 for all x ≠ 0" (the
//! symmetric part (L + Lᵀ)/2 positive definite) it is false: a spanning tree rooted at the
//! leader does not give it. This file runs that property through proptest, expects it to
//! fail, and keeps the shrunk counterexample as a plain regression test with a
//! closed-form eigenvalue (and, for the record, the leader's star of five, the smallest
//! unweighted tree that breaks it). `docs/theory.md` cites it.

mod common;

use common::*;
use proptest::test_runner::{
    Config, FileFailurePersistence, RngAlgorithm, TestError, TestRng, TestRunner,
};
use synctrack_graph::{Edge, Graph};

/// Where proptest keeps the seeds of failing cases (committed). On a rerun the persisted seed
/// is replayed first, so the counterexample is found again at once.
const REGRESSIONS: &str = "proptest-regressions/quadratic_form_counterexample.txt";

/// The quadratic-form reading, stated as a property over spanning-tree graphs. It must
/// fail. Whatever graph the shrinker ends on must satisfy Theorem 1's hypothesis and its
/// true conclusions, and have an indefinite symmetric part by nalgebra's independent
/// solver; the graph it ends on with this seed is kept below as
/// [`shrunk_counterexample`], a plain regression test with a closed form.
#[test]
fn quadratic_form_reading_of_theorem_1_fails() {
    let config = Config {
        cases: 256,
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(REGRESSIONS))),
        source_file: Some(file!()),
        max_shrink_iters: 1_000_000,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let result = runner.run(&tree_graph(40, false), |tg| {
        let c = tg.graph().certificate();
        proptest::prop_assert_eq!(c.symmetric_part_positive_definite, Some(true));
        Ok(())
    });
    let shrunk = match result {
        Err(TestError::Fail(_, shrunk)) => shrunk,
        other => panic!("the quadratic-form property should fail, got {other:?}"),
    };
    let g = shrunk.graph();
    let c = g.certificate();
    println!("shrunk counterexample: {:?}", g.to_spec());
    // Theorem 1's hypothesis and its true conclusions hold there ...
    assert!(c.spanning_tree && c.m_matrix && c.nonsingular);
    // ... but the quadratic form is indefinite (nalgebra, from the edge list)
    assert!(sym_min_eig(&laplacian(&g)) < 0.0);
    assert!(g.followers() <= 5, "shrinking should end on a small graph");
}

/// The counterexample proptest shrank to (seed above, proptest 1.x): 0 -> 1 weakly, a
/// two-cycle 1 <-> 2, and 3 listening to 1.
fn shrunk_graph() -> Graph {
    let e = |from, to, weight| Edge { from, to, weight };
    Graph::new(
        3,
        [
            e(0, 1, 0.1),
            e(1, 2, 6.698039945273815),
            e(1, 3, 0.1),
            e(2, 1, 7.85007555502495),
        ],
    )
    .unwrap()
}

/// Regression test for the shrunk counterexample, with a closed form. Row-normalised,
/// a₁₀ = a = 0.1/(0.1 + w), a₁₂ = b = w/(0.1 + w) with w = 7.85…, a₂₁ = a₃₁ = 1, so (A + Aᵀ)/2 is a weighted star
/// centred on node 1 with edge weights a/2, (1 + b)/2, 1/2. A star's adjacency has
/// eigenvalues ±√(Σ w²) and 0, so the smallest eigenvalue of (L + Lᵀ)/2 is
/// 1 − ½√(a² + (1 + b)² + 1) = −0.1124 < 0, with eigenvector x = (a/2, ρ, (1+b)/2, 1/2),
/// ρ = √(Σ w²). Yet L is a nonsingular M-matrix with ρ(A) < 1.
#[test]
fn shrunk_counterexample() {
    let g = shrunk_graph();
    let c = g.certificate();
    assert!(c.spanning_tree && c.sub_stochastic && c.m_matrix && c.nonsingular);
    assert!(c.spectral_radius_a.unwrap() < 1.0);
    let w21 = 7.85007555502495;
    let (a, b): (f64, f64) = (0.1 / (0.1 + w21), w21 / (0.1 + w21));
    let hand = 1.0 - 0.5 * (a * a + (1.0 + b) * (1.0 + b) + 1.0).sqrt();
    let min = c.symmetric_part_min_eig.unwrap();
    assert!((min - hand).abs() < 1e-12, "{min} vs {hand}");
    assert!((hand + 0.1124).abs() < 5e-5, "{hand}");
    assert_eq!(c.symmetric_part_positive_definite, Some(false));
    // xᵀLx < 0 at the hand eigenvector, evaluated with nalgebra from the edge list
    let w = [a / 2.0, (1.0 + b) / 2.0, 0.5];
    let rho = w.iter().map(|v| v * v).sum::<f64>().sqrt();
    let x = nalgebra::DVector::from_vec(vec![w[0], rho, w[1], w[2]]);
    let q = (x.transpose() * laplacian(&g) * &x)[(0, 0)];
    assert!(
        (q - hand * x.norm_squared()).abs() < 1e-12 && q < 0.0,
        "q = {q}"
    );
}

/// The leader talks to five followers, nobody else talks: 0 -> i, i = 1..5.
fn leader_star_of_five() -> Graph {
    Graph::new(
        5,
        (1..=5).map(|i| Edge {
            from: 0,
            to: i,
            weight: 1.0,
        }),
    )
    .unwrap()
}

/// Regression test for the shrunk counterexample. By hand: A = u e₀ᵀ with u = (0, 1, ..., 1),
/// so (L + Lᵀ)/2 = I - (u e₀ᵀ + e₀ uᵀ)/2, whose eigenvalues are 1 (multiplicity N - 1) and
/// 1 ± |u|/2 = 1 ± √N/2. For N = 5 the smallest is 1 - √5/2 = -0.1180, with eigenvector
/// x = (√5, 1, 1, 1, 1, 1): xᵀLx = |x|² - x₀ Σ_{i>0} x_i = 10 - 5√5 < 0, although L is a
/// nonsingular M-matrix.
#[test]
fn leader_star_of_five_has_indefinite_symmetric_part() {
    let g = leader_star_of_five();
    let c = g.certificate();
    assert!(c.spanning_tree && c.sub_stochastic && c.m_matrix && c.nonsingular);
    let hand = 1.0 - 5f64.sqrt() / 2.0;
    let min = c.symmetric_part_min_eig.unwrap();
    assert!((min - hand).abs() < 1e-12, "{min} vs {hand}");
    assert_eq!(c.symmetric_part_positive_definite, Some(false));
    let l = laplacian(&g);
    let mut x = nalgebra::DVector::from_element(6, 1.0);
    x[0] = 5f64.sqrt();
    let q = (x.transpose() * &l * &x)[(0, 0)];
    assert!(
        (q - (10.0 - 5.0 * 5f64.sqrt())).abs() < 1e-12 && q < 0.0,
        "q = {q}"
    );
}

/// theory.md's family: 0 -> 1 and 1 -> c for c = 2..k+1. (L + Lᵀ)/2 = I - S/2 with S the
/// adjacency of a star on node 1 with k + 1 leaves, eigenvalues ±√(k+1): the smallest
/// eigenvalue is 1 - √(k+1)/2 = 0.29, 0.13, 0.00, -0.12, -0.22 for k = 1..5.
#[test]
fn follower_star_family_crosses_zero_at_three_children() {
    let table = [0.29, 0.13, 0.00, -0.12, -0.22];
    for k in 1..=5usize {
        let edges = std::iter::once((0, 1))
            .chain((2..=k + 1).map(|c| (1, c)))
            .map(|(from, to)| Edge {
                from,
                to,
                weight: 1.0,
            });
        let c = Graph::new(k + 1, edges).unwrap().certificate();
        let min = c.symmetric_part_min_eig.unwrap();
        let hand = 1.0 - ((k + 1) as f64).sqrt() / 2.0;
        assert!((min - hand).abs() < 1e-12, "k = {k}: {min} vs {hand}");
        assert!(
            (min - table[k - 1]).abs() < 0.005,
            "k = {k}: theory.md says {}",
            table[k - 1]
        );
        assert_eq!(c.symmetric_part_positive_definite, Some(k < 3), "k = {k}");
        assert!(c.m_matrix, "Theorem 1's true reading holds for every k");
    }
}
