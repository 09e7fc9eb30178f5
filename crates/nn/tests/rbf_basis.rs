//! Gaussian RBF basis values and gradients against the closed form and finite differences.

use std::sync::Arc;

use proptest::prelude::*;
use synctrack_nn::{Approximator, CentreLayout, NnError, RbfNetwork, RbfSpec};

/// `(exp(−E), E)` with `E = |(z − o)/s − c|² / w²`, written out directly with libm's `exp`.
fn closed_form(z: &[f64], c: &[f64], w: f64, o: &[f64], s: &[f64]) -> (f64, f64) {
    let d2: f64 = (0..z.len())
        .map(|d| ((z[d] - o[d]) / s[d] - c[d]).powi(2))
        .sum();
    let e = d2 / (w * w);
    ((-e).exp(), e)
}

/// The mean of the centres divided by the width, per input: the shift the network works in.
fn mean_centre(centres: &[Vec<f64>], w: f64) -> Vec<f64> {
    let n = centres[0].len();
    (0..n)
        .map(|d| centres.iter().map(|c| c[d] / w).sum::<f64>() / centres.len() as f64)
        .collect()
}

fn explicit(centres: Vec<Vec<f64>>, width: f64, offset: Vec<f64>, scale: Vec<f64>) -> RbfNetwork {
    RbfSpec {
        inputs: offset.len(),
        nodes: None,
        layout: CentreLayout::Explicit { centres },
        width,
        offset: Some(offset),
        scale: Some(scale),
    }
    .validate()
    .unwrap()
}

#[test]
fn basis_is_one_at_a_centre_and_matches_hand_values() {
    // One input, centres 0 and 1, w = 2, offset 1, scale 2: Ẑ = (z − 1)/2.
    let nn = explicit(vec![vec![0.0], vec![1.0]], 2.0, vec![1.0], vec![2.0]);
    let mut psi = [0.0; 2];
    nn.basis(&[1.0], &mut psi); // Ẑ = 0: on centre 0, distance 1 to centre 1.
    assert_eq!(psi[0], 1.0);
    assert!((psi[1] - (-0.25f64).exp()).abs() < 1e-16);
    nn.basis(&[5.0], &mut psi); // Ẑ = 2: distances 2 and 1 → exp(−4/4), exp(−1/4).
    assert!((psi[0] - (-1.0f64).exp()).abs() < 1e-16);
    assert!((psi[1] - (-0.25f64).exp()).abs() < 1e-16);
}

/// Centres far from the origin (|c/w|² ≈ 3e6): the expanded exponent would lose a few
/// |c/w|² ε ≈ 1e-9 (relative, in ψ) to cancellation in unshifted coordinates. Shifted by the
/// centres' mean, what is left is the rounding of ẑ itself, about ε |ẑ| |ẑ − c| ≈ 1e-13,
/// which the subtraction form |ẑ − c|² has too.
#[test]
fn centres_far_from_the_origin_keep_full_accuracy() {
    let centres: Vec<Vec<f64>> = (0..11)
        .map(|k| {
            let k = f64::from(k);
            vec![1000.0 + 0.3 * k, -2000.0 + 0.1 * k * k, 1500.0 - 0.2 * k]
        })
        .collect();
    let (o, s) = (vec![0.0; 3], vec![1.0; 3]);
    let nn = explicit(centres.clone(), 1.5, o.clone(), s.clone());
    let mut psi = [0.0; 11];
    for z in [[1000.5, -1995.0, 1499.0], [1002.0, -1990.0, 1498.2]] {
        nn.basis(&z, &mut psi);
        for (k, c) in centres.iter().enumerate() {
            let (want, e) = closed_form(&z, c, 1.5, &o, &s);
            assert!(e < 80.0, "the test wants inputs near the centres (E = {e})");
            assert!(
                (psi[k] - want).abs() <= want * 1e-11,
                "k = {k}: {} vs {want} (E = {e})",
                psi[k]
            );
        }
    }
}

#[test]
fn far_inputs_give_zero_and_nan_propagates() {
    let nn = explicit(vec![vec![0.0, 0.0]], 1.0, vec![0.0, 0.0], vec![1.0, 1.0]);
    let mut psi = [1.0];
    nn.basis(&[30.0, 0.0], &mut psi); // exp(−900) underflows
    assert_eq!(psi[0], 0.0);
    nn.basis(&[f64::NAN, 0.0], &mut psi);
    assert!(psi[0].is_nan());
}

proptest! {
    #[test]
    fn basis_matches_closed_form(
        centres in prop::collection::vec(prop::collection::vec(-1.0f64..1.0, 3), 1..20),
        z in prop::collection::vec(-5.0f64..5.0, 3),
        w in 0.3f64..3.0,
        offset in prop::collection::vec(-2.0f64..2.0, 3),
        scale in prop::collection::vec(0.1f64..10.0, 3),
    ) {
        let nn = explicit(centres.clone(), w, offset.clone(), scale.clone());
        let mut psi = vec![0.0; centres.len()];
        nn.basis(&z, &mut psi);
        let m = mean_centre(&centres, w);
        for (k, c) in centres.iter().enumerate() {
            // The network forms the exponent −E in the expanded form
            // (−|ẑ'|² − |c'_k|²) + Σ 2ẑ'_d c'_kd, in coordinates shifted by the centres' mean
            // m (c' = c/w − m). Each of its ≈ 2n + 3 roundings is at most ε times a term no
            // larger than |ẑ'|² + |c'_k|² ≤ 2E + 3|c'_k|², so the exponent is off by at most
            // ≈ 4(n + 2) ε (E + |c'_k|²) and exp(−E) by that relative amount; the exp itself
            // adds ≤ 2 ulps. So: relative error ≤ 1e-15 + 32 ε (E + |c'_k|²) (n = 3), and
            // absolute error ≤ 2e-15 + 32 ε |c'_k|² (E e^−E ≤ 1/e).
            let (want, e) = closed_form(&z, c, w, &offset, &scale);
            let cn: f64 = c.iter().zip(&m).map(|(c, m)| (c / w - m).powi(2)).sum();
            let err = (psi[k] - want).abs();
            // Beyond E = 708 the network flushes to 0 (documented; the true value < 3.3e-308).
            let flushed = e > 708.0 && psi[k] == 0.0;
            prop_assert!(flushed || (err <= want * (1e-15 + 32.0 * f64::EPSILON * (e + cn))
                    && err <= 2e-15 + 32.0 * f64::EPSILON * cn),
                "k = {}: {} vs {} (E = {})", k, psi[k], want, e);
        }
    }

    /// Analytic gradient against central differences of the basis itself.
    #[test]
    fn gradient_matches_central_differences(
        centres in prop::collection::vec(prop::collection::vec(-1.0f64..1.0, 4), 1..8),
        z in prop::collection::vec(-2.0f64..2.0, 4),
        w in 0.5f64..3.0,
        scale in prop::collection::vec(0.5f64..4.0, 4),
    ) {
        let l = centres.len();
        let nn = explicit(centres, w, vec![0.1, -0.2, 0.3, 0.0], scale);
        let mut psi = vec![0.0; l];
        let mut grad = vec![0.0; l * 4];
        nn.basis_with_gradient(&z, &mut psi, &mut grad).unwrap();
        let h = 1e-6;
        for d in 0..4 {
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[d] += h;
            zm[d] -= h;
            let (pp, pm) = (nn.basis_vec(&zp), nn.basis_vec(&zm));
            for k in 0..l {
                let fd = (pp[k] - pm[k]) / (2.0 * h);
                prop_assert!((grad[k * 4 + d] - fd).abs() < 1e-8, "k {} d {}: {} vs {}", k, d, grad[k * 4 + d], fd);
            }
        }
        prop_assert_eq!(psi, nn.basis_vec(&z));
    }
}

#[test]
fn gradient_rejects_wrong_buffer_sizes() {
    let nn = explicit(vec![vec![0.0]], 1.0, vec![0.0], vec![1.0]);
    let err = nn
        .basis_with_gradient(&[0.0], &mut [0.0], &mut [0.0; 2])
        .unwrap_err();
    assert!(matches!(err, NnError::InvalidParam { field: "grad", .. }));
    assert!(nn.has_gradient());
}

#[test]
fn shared_and_boxed_networks_are_approximators() {
    let nn = explicit(vec![vec![0.5]], 1.0, vec![0.0], vec![1.0]);
    let direct = nn.basis_vec(&[0.0]);
    let shared: Arc<dyn Approximator> = Arc::new(nn.clone());
    assert_eq!(shared.basis_vec(&[0.0]), direct);
    let boxed: Box<dyn Approximator> = Box::new(nn);
    assert_eq!(boxed.basis_vec(&[0.0]), direct);
    assert_eq!(boxed.evaluate(&[2.0], &[0.0], &mut [0.0]), 2.0 * direct[0]);
}

/// The run-time dispatched basis (AVX2 where the CPU has it) is bit-identical to the
/// portable one: Rust does not contract into FMA, so only the lane width differs. Checked on
/// the paper's network at many random inputs, including far ones (ψ underflows to 0).
#[test]
fn dispatched_basis_is_bit_identical_to_the_portable_one() {
    use rand::{Rng, SeedableRng};
    let nn = synctrack_nn::RbfSpec {
        inputs: 10,
        nodes: Some(40),
        layout: synctrack_nn::CentreLayout::halton(),
        width: 2.0,
        offset: None,
        scale: None,
    }
    .validate()
    .unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let (mut a, mut b) = (vec![0.0; 40], vec![0.0; 40]);
    for _ in 0..2000 {
        let spread = [0.5, 2.0, 30.0][rng.random_range(0..3)];
        let z: Vec<f64> = (0..10)
            .map(|_| spread * rng.random_range(-1.0..1.0))
            .collect();
        nn.basis(&z, &mut a);
        nn.basis_without_dispatch(&z, &mut b);
        for k in 0..40 {
            assert_eq!(a[k].to_bits(), b[k].to_bits(), "z = {z:?}, k = {k}");
        }
    }
}

/// A network of `n` inputs and `l` Halton centres of width 1.5, the sizes the kernel tests run.
fn halton_network(n: usize, l: usize) -> RbfNetwork {
    RbfSpec {
        inputs: n,
        nodes: Some(l),
        layout: CentreLayout::halton(),
        width: 1.5,
        offset: None,
        scale: None,
    }
    .validate()
    .unwrap()
}

/// The blocked kernel (blocks of 8 centres, accumulators in registers) forms every sum in the
/// order of the row-by-row loop it replaced, and `basis_dot` forms θᵀψ and ‖θ‖² in the order
/// of `dot_and_norm2`: both bit-identical, dispatched and portable, for sizes that fill the
/// blocks and sizes that leave a partial last block and a tail of the four partial sums.
#[test]
fn blocked_kernel_and_fused_dot_are_bit_identical_to_the_row_by_row_loop() {
    use rand::{Rng, SeedableRng};
    use synctrack_nn::dot_and_norm2;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    for (n, l) in [
        (10, 40),
        (1, 1),
        (3, 5),
        (4, 16),
        (10, 43),
        (7, 13),
        (2, 9),
        (20, 200),
    ] {
        let nn = halton_network(n, l);
        let (mut want, mut got, mut fused, mut portable) =
            (vec![0.0; l], vec![0.0; l], vec![0.0; l], vec![0.0; l]);
        for _ in 0..300 {
            let spread = [0.3, 1.0, 20.0][rng.random_range(0..3)];
            let z: Vec<f64> = (0..n)
                .map(|_| spread * rng.random_range(-1.0..1.0))
                .collect();
            let theta: Vec<f64> = (0..l).map(|_| rng.random_range(-3.0..3.0)).collect();
            nn.basis_row_by_row(&z, &mut want);
            nn.basis(&z, &mut got);
            let (d, m) = nn.basis_dot(&theta, &z, &mut fused);
            let (dp, mp) = nn.basis_dot_without_dispatch(&theta, &z, &mut portable);
            let (dw, mw) = dot_and_norm2(&theta, &want);
            for k in 0..l {
                let w = want[k].to_bits();
                assert_eq!(got[k].to_bits(), w, "basis n = {n}, l = {l}, k = {k}");
                assert_eq!(fused[k].to_bits(), w, "basis_dot n = {n}, l = {l}, k = {k}");
                assert_eq!(
                    portable[k].to_bits(),
                    w,
                    "portable n = {n}, l = {l}, k = {k}"
                );
            }
            assert_eq!(
                (d.to_bits(), m.to_bits()),
                (dw.to_bits(), mw.to_bits()),
                "n = {n}, l = {l}"
            );
            assert_eq!(
                (dp.to_bits(), mp.to_bits()),
                (dw.to_bits(), mw.to_bits()),
                "n = {n}, l = {l}"
            );
            // and through a shared trait object (the forwarding impl of Arc)
            let shared: Arc<dyn Approximator> = Arc::new(nn.clone());
            assert_eq!(
                shared.basis_dot(&theta, &z, &mut got).0.to_bits(),
                dw.to_bits()
            );
        }
    }
}

/// `basis_dot_update` folds the θ update into the basis pass of the AVX2 kernel (and does not
/// keep ψ). It must give what `basis_dot` followed by `update_weights` gives, bit for bit: the
/// two reductions of the weights before the update and the updated weights, for full blocks,
/// partial last blocks (l mod 8 ≥ 4 and < 4) and the tail of the four partial sums; and the
/// same through a shared trait object and through the trait's default.
#[test]
fn fused_weight_update_is_bit_identical_to_the_two_passes() {
    use rand::{Rng, SeedableRng};
    use synctrack_nn::update_weights;
    /// An approximator that only implements `basis`, so it runs the trait's defaults.
    struct Plain(RbfNetwork);
    impl Approximator for Plain {
        fn input_dim(&self) -> usize {
            self.0.input_dim()
        }
        fn num_basis(&self) -> usize {
            self.0.num_basis()
        }
        fn basis(&self, z: &[f64], psi: &mut [f64]) {
            self.0.basis_row_by_row(z, psi);
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    for (n, l) in [
        (10, 40),
        (1, 1),
        (3, 5),
        (4, 16),
        (10, 43),
        (7, 13),
        (2, 9),
        (20, 200),
    ] {
        let nn = halton_network(n, l);
        let shared: Arc<dyn Approximator> = Arc::new(nn.clone());
        let plain = Plain(nn.clone());
        let (mut want_psi, mut got_psi) = (vec![0.0; l], vec![0.0; l]);
        for _ in 0..200 {
            let spread = [0.3, 1.0, 20.0][rng.random_range(0..3)];
            let z: Vec<f64> = (0..n)
                .map(|_| spread * rng.random_range(-1.0..1.0))
                .collect();
            let theta: Vec<f64> = (0..l).map(|_| rng.random_range(-3.0..3.0)).collect();
            let (a, c) = (
                1.0 - rng.random_range(0.0..1e-3),
                rng.random_range(-5.0..5.0),
            );
            let mut want = theta.clone();
            let sums = nn.basis_dot(&want, &z, &mut want_psi);
            update_weights(&mut want, &want_psi, a, c);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            let sum_bits = |(d, m): (f64, f64)| (d.to_bits(), m.to_bits());
            for (name, approx) in [
                ("RbfNetwork", &nn as &dyn Approximator),
                ("Arc<dyn Approximator>", &shared),
                ("the trait's default", &plain),
            ] {
                let mut got = theta.clone();
                let got_sums = approx.basis_dot_update(&mut got, &z, &mut got_psi, a, c);
                assert_eq!(
                    sum_bits(got_sums),
                    sum_bits(sums),
                    "{name} n = {n}, l = {l}"
                );
                assert_eq!(bits(&got), bits(&want), "{name} θ, n = {n}, l = {l}");
            }
            // and the update is the closed form a·θ + c·ψ, not something else bit-stable
            for k in 0..l {
                assert_eq!(want[k], a * theta[k] + c * want_psi[k]);
            }
        }
    }
}
