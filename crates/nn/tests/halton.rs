//! The radical inverse and the Halton layout of the paper scenario, against hand values.

use proptest::prelude::*;
use synctrack_nn::{
    Approximator, CentreLayout, NnError, RbfSpec, first_primes, halton, radical_inverse,
};

fn h(k: u64, b: u64) -> f64 {
    radical_inverse(k, b).unwrap()
}

/// Digits mirrored about the radix point, worked by hand.
#[test]
fn radical_inverse_matches_hand_values() {
    // Base 2: 1 = 1₂ → 0.1₂, 2 = 10₂ → 0.01₂, 3 = 11₂ → 0.11₂, 4 → 0.001₂, 5 = 101₂ → 0.101₂,
    // 6 = 110₂ → 0.011₂. Dyadic, so exact.
    assert_eq!(h(0, 2), 0.0);
    assert_eq!(h(1, 2), 0.5);
    assert_eq!(h(2, 2), 0.25);
    assert_eq!(h(3, 2), 0.75);
    assert_eq!(h(4, 2), 0.125);
    assert_eq!(h(5, 2), 0.625);
    assert_eq!(h(6, 2), 0.375);
    // Base 3: 1 → 1/3, 2 → 2/3, 3 = 10₃ → 1/9, 4 = 11₃ → 4/9, 5 = 12₃ → 0.21₃ = 7/9.
    let close = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * b.abs();
    assert!(close(h(1, 3), 1.0 / 3.0));
    assert!(close(h(2, 3), 2.0 / 3.0));
    assert!(close(h(3, 3), 1.0 / 9.0));
    assert!(close(h(4, 3), 4.0 / 9.0));
    assert!(close(h(5, 3), 7.0 / 9.0));
    // Base 5: 7 = 12₅ → 0.21₅ = 2/5 + 1/25 = 11/25.
    assert!(close(h(7, 5), 11.0 / 25.0));
    // 2^63 in base 2 is a one followed by 63 zeros → 2^-64 exactly.
    assert_eq!(h(1 << 63, 2), 2f64.powi(-64));
}

#[test]
fn radical_inverse_rejects_radix_below_two() {
    for b in [0, 1] {
        assert!(matches!(
            radical_inverse(3, b),
            Err(NnError::InvalidParam { field: "base", .. })
        ));
    }
}

#[test]
fn first_ten_primes_are_the_paper_bases() {
    assert_eq!(first_primes(10), vec![2, 3, 5, 7, 11, 13, 17, 19, 23, 29]);
}

#[test]
fn halton_point_uses_one_prime_per_coordinate() {
    // 5 = 101₂ = 12₃ = 10₅ = 5₇.
    let p = halton(5, 4);
    assert_eq!(p[0], 0.625);
    assert!((p[1] - 7.0 / 9.0).abs() < 1e-16);
    assert!((p[2] - 1.0 / 25.0).abs() < 1e-17);
    assert!((p[3] - 5.0 / 7.0).abs() < 1e-16);
}

/// The paper scenario's centres: `c_kd = 2 H(k, p_d) − 1` for k = 1..40.
#[test]
fn paper_halton_centres_match_hand_values() {
    let nn = RbfSpec {
        inputs: 10,
        nodes: Some(40),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: None,
        scale: None,
    }
    .validate()
    .unwrap();
    assert_eq!(nn.num_basis(), 40);
    let tol = 4.0 * f64::EPSILON;
    // k = 1: 2/p − 1 for p = 2, 3, 5, …, 29.
    let c1 = nn.centre(0).unwrap();
    for (c, p) in c1.iter().zip(first_primes(10)) {
        assert!((c - (2.0 / p as f64 - 1.0)).abs() < tol, "{c} vs p = {p}");
    }
    // k = 2: H(2, 2) = 1/4 → −1/2; H(2, 3) = 2/3 → 1/3; H(2, 5) = 2/5 → −1/5.
    let c2 = nn.centre(1).unwrap();
    assert!(
        (c2[0] + 0.5).abs() < tol && (c2[1] - 1.0 / 3.0).abs() < tol && (c2[2] + 0.2).abs() < tol
    );
    // k = 40 = 101000₂ = 1111₃: H = 5/64 → −27/32; H = 40/81 → −1/81.
    let c40 = nn.centre(39).unwrap();
    assert!((c40[0] + 27.0 / 32.0).abs() < tol);
    assert!((c40[1] + 1.0 / 81.0).abs() < tol);
    assert!(nn.centre(40).is_none());
    // Every coordinate lies in [−1, 1).
    assert!(nn.centres().iter().all(|&c| (-1.0..1.0).contains(&c)));
}

#[test]
fn halton_start_shifts_the_index() {
    let spec = |start| RbfSpec {
        inputs: 2,
        nodes: Some(3),
        layout: CentreLayout::Halton { start },
        width: 1.0,
        offset: None,
        scale: None,
    };
    let from0 = spec(0).validate().unwrap();
    let from1 = spec(1).validate().unwrap();
    // Index 0 is the corner (−1, −1); start = 1 begins one point later.
    assert_eq!(from0.centre(0).unwrap(), &[-1.0, -1.0]);
    assert_eq!(from0.centre(1).unwrap(), from1.centre(0).unwrap());
}

proptest! {
    /// Appending digit d to k in base b shifts the mirror: H(k b + d, b) = (d + H(k, b)) / b.
    #[test]
    fn radical_inverse_obeys_the_digit_recurrence(k in 0u64..1 << 40, b in 2u64..40, d in 0u64..40) {
        let d = d % b;
        let lhs = h(k * b + d, b);
        let rhs = (d as f64 + h(k, b)) / b as f64;
        prop_assert!((lhs - rhs).abs() <= 4.0 * f64::EPSILON, "{lhs} vs {rhs}");
        prop_assert!((0.0..1.0).contains(&lhs));
    }
}
