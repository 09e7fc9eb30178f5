//! The Hurwitz check on Λ, by hand (Routh–Hurwitz) and against the companion matrix's
//! eigenvalues (nalgebra), which is an independent computation.

use nalgebra::DMatrix;
use proptest::prelude::*;
use synctrack_control::is_hurwitz;

/// Largest real part of the roots of p^m + λ_m p^(m−1) + … + λ_1 (companion eigenvalues).
fn max_real_root(lambda: &[f64]) -> f64 {
    let m = lambda.len();
    let mut c = DMatrix::<f64>::zeros(m, m);
    for i in 0..m - 1 {
        c[(i, i + 1)] = 1.0;
    }
    for j in 0..m {
        c[(m - 1, j)] = -lambda[j];
    }
    c.complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn paper_lambda_is_accepted() {
    // p³ + 12p² + 48p + 64 = (p + 4)³.
    assert!(is_hurwitz(&[64.0, 48.0, 12.0]));
}

/// Cubic p³ + a p² + b p + c is Hurwitz iff a, b, c > 0 and a b > c (Routh by hand).
#[test]
fn cubic_cases_follow_the_routh_condition() {
    // Λ = (λ1, λ2, λ3) = (c, b, a).
    // (1, 1, 10): p³ + 10p² + p + 1: a b = 10 > 1 → Hurwitz.
    assert!(is_hurwitz(&[1.0, 1.0, 10.0]));
    // (10, 1, 1): p³ + p² + p + 10: a b = 1 < 10 → not Hurwitz (a right-half-plane pair).
    assert!(!is_hurwitz(&[10.0, 1.0, 1.0]));
    assert!(max_real_root(&[10.0, 1.0, 1.0]) > 0.0);
    // (1, 1, 1): (p + 1)(p² + 1): a b = c → roots on the imaginary axis → not Hurwitz.
    assert!(!is_hurwitz(&[1.0, 1.0, 1.0]));
    // A zero or negative coefficient is never Hurwitz.
    assert!(!is_hurwitz(&[0.0, 48.0, 12.0]));
    assert!(!is_hurwitz(&[64.0, -48.0, 12.0]));
}

#[test]
fn low_and_higher_degrees() {
    // ρ = 1: no Λ, s = z̄_1.
    assert!(is_hurwitz(&[]));
    // ρ = 2: p + λ.
    assert!(is_hurwitz(&[2.0]));
    assert!(!is_hurwitz(&[0.0]));
    assert!(!is_hurwitz(&[-1.0]));
    // Quadratic p² + b p + c: Hurwitz iff b, c > 0.
    assert!(is_hurwitz(&[2.0, 3.0]));
    assert!(!is_hurwitz(&[2.0, -3.0]));
    // (p + 1)^4 = p⁴ + 4p³ + 6p² + 4p + 1.
    assert!(is_hurwitz(&[1.0, 4.0, 6.0, 4.0]));
    // p⁴ + p³ + p² + p + 1 = (p⁵ − 1)/(p − 1): roots e^{±2πi/5} have real part cos 72° > 0.
    assert!(!is_hurwitz(&[1.0, 1.0, 1.0, 1.0]));
    // Non-finite coefficients are rejected.
    assert!(!is_hurwitz(&[f64::NAN, 1.0]));
    assert!(!is_hurwitz(&[f64::INFINITY]));
}

proptest! {
    /// A polynomial built from roots in the open left half-plane is accepted.
    #[test]
    fn products_of_stable_factors_are_hurwitz(
        real in prop::collection::vec(0.1f64..5.0, 0..3),
        pairs in prop::collection::vec((0.1f64..3.0, 0.0f64..3.0), 0..3),
    ) {
        // Coefficients lowest power first, leading 1 kept at the end.
        let mut poly = vec![1.0];
        let mul = |poly: &Vec<f64>, factor: &[f64]| {
            let mut out = vec![0.0; poly.len() + factor.len() - 1];
            for (i, a) in poly.iter().enumerate() {
                for (j, b) in factor.iter().enumerate() {
                    out[i + j] += a * b;
                }
            }
            out
        };
        for r in &real {
            poly = mul(&poly, &[*r, 1.0]); // p + r
        }
        for (a, b) in &pairs {
            poly = mul(&poly, &[a * a + b * b, 2.0 * a, 1.0]); // (p + a)² + b²
        }
        let lambda = &poly[..poly.len() - 1];
        prop_assert!(is_hurwitz(lambda), "{lambda:?}");
    }

    /// On random coefficient vectors, Routh–Hurwitz agrees with the eigenvalues of the
    /// companion matrix wherever the roots are not within 1e-6 of the imaginary axis.
    #[test]
    fn routh_agrees_with_companion_eigenvalues(lambda in prop::collection::vec(-3.0f64..10.0, 1..7)) {
        let re = max_real_root(&lambda);
        prop_assume!(re.abs() > 1e-6);
        prop_assert_eq!(is_hurwitz(&lambda), re < 0.0, "λ = {:?}, max Re = {}", lambda, re);
    }
}
