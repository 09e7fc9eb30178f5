//! Low-discrepancy sequences: the radical inverse and the Halton sequence.
//!
//! The radical inverse of `k = Σ_j d_j b^j` (digits `d_j` in base `b`) mirrors the digits
//! about the radix point: `H(k, b) = Σ_j d_j b^(−j−1)`, so `H(1, 2) = 0.5`, `H(2, 2) = 0.25`,
//! `H(3, 2) = 0.75`, `H(5, 3) = 0.21₃ = 7/9`. The `d`-th coordinate (0-based) of the `k`-th
//! Halton point is `H(k, p_d)` with `p_d` the `(d+1)`-th prime (2, 3, 5, 7, …).
//!
//! The paper scenario places RBF centre `k = 1..=l` at coordinate `2 H(k, p_d) − 1` (see
//! [`crate::CentreLayout::Halton`]).

use crate::NnError;

/// Radical inverse of `index` in `base` (`base ≥ 2`), in `[0, 1)`.
///
/// The digits are accumulated exactly in integers (`u128`) and divided once, so the result is
/// the correctly rounded value of the exact fraction up to two roundings (≤ 1.5 ulp): dyadic
/// values such as `H(3, 2) = 0.75` are exact.
///
/// ```
/// use synctrack_nn::radical_inverse;
/// assert_eq!(radical_inverse(3, 2).unwrap(), 0.75);
/// assert!((radical_inverse(5, 3).unwrap() - 7.0 / 9.0).abs() < 1e-16);
/// assert!(radical_inverse(1, 1).is_err());
/// ```
pub fn radical_inverse(index: u64, base: u64) -> Result<f64, NnError> {
    if base < 2 {
        return Err(NnError::invalid(
            "base",
            format!("radix must be at least 2, got {base}"),
        ));
    }
    let b = u128::from(base);
    let mut k = u128::from(index);
    // numerator / denominator with denominator = base^(number of digits).
    let mut numerator: u128 = 0;
    let mut denominator: u128 = 1;
    while k > 0 {
        numerator = numerator * b + k % b;
        denominator *= b;
        k /= b;
    }
    // index < 2^64 and base < 2^64 give denominator ≤ index·base < 2^128: no overflow.
    Ok(numerator as f64 / denominator as f64)
}

/// The first `count` primes, `2, 3, 5, …` (trial division; construction-time only).
pub fn first_primes(count: usize) -> Vec<u64> {
    let mut primes: Vec<u64> = Vec::with_capacity(count);
    let mut candidate = 2u64;
    while primes.len() < count {
        if primes
            .iter()
            .take_while(|&&p| p * p <= candidate)
            .all(|&p| !candidate.is_multiple_of(p))
        {
            primes.push(candidate);
        }
        candidate += 1;
    }
    primes
}

/// Fill `out[d] = H(index, p_d)` for `d = 0..out.len()`, `p_d` the `(d+1)`-th prime.
pub fn halton_into(index: u64, out: &mut [f64]) {
    let primes = first_primes(out.len());
    for (coord, p) in out.iter_mut().zip(primes) {
        // Primes are ≥ 2, so the radical inverse cannot fail.
        *coord = radical_inverse(index, p).unwrap_or(f64::NAN);
    }
}

/// The `index`-th point of the `dims`-dimensional Halton sequence, in `[0, 1)^dims`.
///
/// ```
/// use synctrack_nn::halton;
/// let p = halton(5, 3);
/// // 5 = 101₂ = 12₃ = 10₅  →  (0.101₂, 0.21₃, 0.01₅) = (5/8, 7/9, 1/25)
/// assert_eq!(p[0], 0.625);
/// assert!((p[1] - 7.0 / 9.0).abs() < 1e-16);
/// assert!((p[2] - 0.04).abs() < 1e-17);
/// ```
pub fn halton(index: u64, dims: usize) -> Vec<f64> {
    let mut out = vec![0.0; dims];
    halton_into(index, &mut out);
    out
}
