//! Seeded random axis values: a ChaCha20 stream, uniform or log-uniform in `[lo, hi]`.
//!
//! The stream is ChaCha20 keyed by the seed (little-endian in the first 8 key bytes), which is
//! the same on every platform. A uniform `u` in `[0, 1)` takes the top 53 bits of each 64-bit
//! output. Values are rounded to [`SIGNIFICANT_DIGITS`] significant digits (so an ulp of
//! difference in a platform's `ln`/`exp` cannot change a run id) and clamped into `[lo, hi]`.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use serde_json::{Number, Value};

use crate::spec::{DrawSpec, Scale};

/// Significant decimal digits kept of every drawn value.
pub const SIGNIFICANT_DIGITS: usize = 12;

/// The values of a `draws` axis, or (field, reason) when the spec is invalid.
pub(crate) fn draw_values(spec: &DrawSpec) -> Result<Vec<Value>, (String, String)> {
    let bad = |field: &str, reason: &str| Err((field.to_owned(), reason.to_owned()));
    if spec.count == 0 {
        return bad("count", "must be at least 1");
    }
    if !spec.lo.is_finite() {
        return bad("lo", "must be finite");
    }
    if !spec.hi.is_finite() {
        return bad("hi", "must be finite");
    }
    if spec.hi <= spec.lo {
        return bad("hi", "must be greater than lo");
    }
    if spec.scale == Scale::Log && spec.lo <= 0.0 {
        return bad("lo", "must be > 0 for scale \"log\"");
    }
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&spec.seed.to_le_bytes());
    let mut rng = ChaCha20Rng::from_seed(key);
    let values = (0..spec.count)
        .map(|_| {
            let u = unit(rng.next_u64());
            let x = match spec.scale {
                Scale::Linear => spec.lo + (spec.hi - spec.lo) * u,
                Scale::Log => (spec.lo.ln() + (spec.hi.ln() - spec.lo.ln()) * u).exp(),
            };
            let x = round_significant(x).clamp(spec.lo, spec.hi);
            Number::from_f64(x).map(Value::Number)
        })
        .collect::<Option<Vec<Value>>>();
    values.ok_or_else(|| {
        (
            "hi".to_owned(),
            "the bounds give a non-finite value".to_owned(),
        )
    })
}

/// `[0, 1)` from the top 53 bits.
fn unit(bits: u64) -> f64 {
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    (bits >> 11) as f64 * SCALE
}

/// Round to [`SIGNIFICANT_DIGITS`] significant digits (exact decimal formatting, then parse).
fn round_significant(x: f64) -> f64 {
    let text = format!("{:.*e}", SIGNIFICANT_DIGITS - 1, x);
    text.parse().unwrap_or(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(count: usize, lo: f64, hi: f64, scale: Scale, seed: u64) -> DrawSpec {
        DrawSpec {
            count,
            lo,
            hi,
            scale,
            seed,
        }
    }

    fn floats(values: &[Value]) -> Vec<f64> {
        values.iter().map(|v| v.as_f64().unwrap()).collect()
    }

    #[test]
    fn same_seed_gives_same_values_and_another_seed_differs() {
        let a = draw_values(&spec(50, -2.0, 3.0, Scale::Linear, 7)).unwrap();
        let b = draw_values(&spec(50, -2.0, 3.0, Scale::Linear, 7)).unwrap();
        let c = draw_values(&spec(50, -2.0, 3.0, Scale::Linear, 8)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn linear_draws_lie_in_bounds_and_fill_them() {
        let x = floats(&draw_values(&spec(2000, -2.0, 3.0, Scale::Linear, 1)).unwrap());
        assert!(x.iter().all(|&v| (-2.0..=3.0).contains(&v)));
        // Uniform on [-2, 3]: mean 0.5, sd 5/sqrt(12) = 1.443; the sample mean of 2000 has
        // sd 0.032, so 0.15 is more than 4.5 sd.
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        assert!((mean - 0.5).abs() < 0.15, "mean {mean}");
        // Each fifth of the interval gets 400 +- 18 (binomial sd); allow 5 sd.
        for k in 0..5 {
            let lo = -2.0 + k as f64;
            let n = x.iter().filter(|&&v| v >= lo && v < lo + 1.0).count();
            assert!((310..=490).contains(&n), "bin {k}: {n}");
        }
    }

    #[test]
    fn log_draws_are_uniform_in_the_logarithm() {
        let x = floats(&draw_values(&spec(2000, 1e-4, 1e-1, Scale::Log, 3)).unwrap());
        assert!(x.iter().all(|&v| (1e-4..=1e-1).contains(&v)));
        // Three decades, each should get a third: 667 +- 21; allow 5 sd.
        for (lo, hi) in [(1e-4, 1e-3), (1e-3, 1e-2), (1e-2, 1e-1)] {
            let n = x.iter().filter(|&&v| v >= lo && v < hi).count();
            assert!((560..=775).contains(&n), "decade [{lo}, {hi}): {n}");
        }
    }

    #[test]
    fn values_keep_twelve_significant_digits() {
        let x = floats(&draw_values(&spec(20, 0.0, 1.0, Scale::Linear, 5)).unwrap());
        for v in x {
            // `{:e}` prints the shortest text that reads back as v: its mantissa digits.
            let text = format!("{v:e}");
            let mantissa = text.split('e').next().unwrap();
            let digits = mantissa.chars().filter(char::is_ascii_digit).count();
            assert!(digits <= SIGNIFICANT_DIGITS, "{text}");
        }
    }

    #[test]
    fn unit_maps_extremes_inside_the_half_open_interval() {
        assert_eq!(unit(0), 0.0);
        assert!(unit(u64::MAX) < 1.0);
        assert_eq!(unit(1 << 63), 0.5);
    }

    #[test]
    fn invalid_bounds_name_the_field() {
        let e = |s: DrawSpec| draw_values(&s).unwrap_err().0;
        assert_eq!(e(spec(0, 0.0, 1.0, Scale::Linear, 1)), "count");
        assert_eq!(e(spec(2, 1.0, 1.0, Scale::Linear, 1)), "hi");
        assert_eq!(e(spec(2, 0.0, 1.0, Scale::Log, 1)), "lo");
        assert_eq!(e(spec(2, f64::NAN, 1.0, Scale::Linear, 1)), "lo");
    }
}
