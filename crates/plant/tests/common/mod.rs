//! Helpers shared by the integration tests: seeded states in the flight envelope and a
//! five-point central difference along the flow.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `count` seeded states `(z1..z5)` and inputs u in the flight envelope:
/// z1 ∈ [0, 20] m, z2 ∈ [-3, 3] m/s, z3 ∈ [80, 110] rad/s, z4 ∈ [0.02, 0.44] rad,
/// z5 ∈ [-1, 1] rad/s, u ∈ [-400, 400] mrad.
pub fn envelope_samples(count: usize, seed: u64) -> Vec<([f64; 5], f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let x = [
                rng.random_range(0.0..20.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(80.0..110.0),
                rng.random_range(0.02..0.44),
                rng.random_range(-1.0..1.0),
            ];
            (x, rng.random_range(-400.0..400.0))
        })
        .collect()
}

/// d/ds φ(x + s v) at s = 0 by the fourth-order central stencil
/// `(8 (φ(h) - φ(-h)) - (φ(2h) - φ(-2h))) / (12 h)`.
pub fn directional_derivative(phi: impl Fn(&[f64]) -> f64, x: &[f64], v: &[f64], h: f64) -> f64 {
    let at = |s: f64| {
        let p: Vec<f64> = x.iter().zip(v).map(|(xi, vi)| xi + s * vi).collect();
        phi(&p)
    };
    (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h)
}

/// Step along `v` such that no coordinate moves more than `1e-2` of its scale
/// (1 m, 1 m/s, 10 rad/s, 0.01 rad, 0.1 rad/s).
pub fn flow_step(v: &[f64]) -> f64 {
    let scale = [1.0, 1.0, 10.0, 0.01, 0.1];
    let worst = v
        .iter()
        .zip(scale)
        .fold(0.0f64, |m, (vi, s)| m.max(vi.abs() / s));
    1e-2 / worst.max(1e-12)
}

/// `|a - b| / max(|b|, 1)`: relative error with a floor of one unit for values near zero.
pub fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}
