//! Counter-based randomness: every random number is a pure function of
//! `(seed, stream, index, component)`, so a run gives the same numbers whatever the thread
//! count or the order in which agents are visited.
//!
//! The mixer is SplitMix64's finaliser (Steele, Lea and Flood 2014), applied to the key words
//! in turn. Uniforms take the top 53 bits; normals use Box–Muller on two uniforms.

/// Stream tags keep different uses of one seed apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// Measurement noise on the sampled output derivatives.
    Measurement = 0x6d65_6173,
    /// Packet-loss draws per link.
    PacketLoss = 0x6c6f_7373,
    /// Seeded initial states (`plant.initial_spread`).
    InitialState = 0x696e_6974,
}

#[inline]
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit hash of the key.
#[inline]
pub fn hash(seed: u64, stream: Stream, a: u64, b: u64, c: u64) -> u64 {
    let mut h = mix(seed ^ stream as u64);
    h = mix(h ^ a);
    h = mix(h ^ b);
    mix(h ^ c)
}

/// A uniform number in `[0, 1)` from the key.
#[inline]
pub fn uniform(seed: u64, stream: Stream, a: u64, b: u64, c: u64) -> f64 {
    (hash(seed, stream, a, b, c) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number from the key (Box–Muller on two derived uniforms).
#[inline]
pub fn normal(seed: u64, stream: Stream, a: u64, b: u64, c: u64) -> f64 {
    let u1 = uniform(seed, stream, a, b, c.wrapping_mul(2));
    let u2 = uniform(seed, stream, a, b, c.wrapping_mul(2).wrapping_add(1));
    // 1 − u1 lies in (0, 1], so the logarithm is finite.
    (-2.0 * (1.0 - u1).ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Seeded Gaussian measurement noise on the sampled output derivatives `x_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementNoise {
    /// Seed of the noise stream.
    pub seed: u64,
    /// Standard deviation per derivative order (length ρ).
    pub std: Vec<f64>,
}

impl MeasurementNoise {
    /// Add noise to agent `agent`'s (0-based) measurement `x` at sample `k`.
    #[inline]
    pub fn apply(&self, agent: usize, k: u64, x: &mut [f64]) {
        for (m, (xm, sd)) in x.iter_mut().zip(&self.std).enumerate() {
            if *sd != 0.0 {
                *xm += sd * normal(self.seed, Stream::Measurement, agent as u64, k, m as u64);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniforms_have_the_moments_of_u01() {
        // Mean 1/2 and variance 1/12; with n = 200 000 the standard errors are 6.5e-4 and 1.9e-4.
        let n = 200_000u64;
        let (mut s, mut s2) = (0.0, 0.0);
        for i in 0..n {
            let u = uniform(7, Stream::PacketLoss, i, 3, 0);
            assert!((0.0..1.0).contains(&u));
            s += u;
            s2 += u * u;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!((mean - 0.5).abs() < 4e-3, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 1.5e-3, "{var}");
    }

    #[test]
    fn normals_have_unit_variance_and_no_lag_one_correlation() {
        let n = 100_000u64;
        let xs: Vec<f64> = (0..n)
            .map(|k| normal(11, Stream::Measurement, 2, k, 0))
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let lag1 = xs.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / n as f64;
        // Standard errors: mean 3.2e-3, variance 4.5e-3, lag-1 product 3.2e-3.
        assert!(
            mean.abs() < 0.02 && (var - 1.0).abs() < 0.03 && lag1.abs() < 0.02,
            "{mean} {var} {lag1}"
        );
    }

    #[test]
    fn the_draw_depends_on_every_key_word() {
        let base = hash(1, Stream::Measurement, 2, 3, 4);
        assert_ne!(base, hash(0, Stream::Measurement, 2, 3, 4));
        assert_ne!(base, hash(1, Stream::PacketLoss, 2, 3, 4));
        assert_ne!(base, hash(1, Stream::Measurement, 3, 2, 4));
        assert_ne!(base, hash(1, Stream::Measurement, 2, 3, 5));
        assert_eq!(base, hash(1, Stream::Measurement, 2, 3, 4));
    }
}
