//! A branch-free `exp` for non-positive arguments that the compiler can vectorise.
//!
//! `f64::exp` is a call into libm, which stops the basis loop from vectorising. Here
//! `exp(x) = 2^n · exp(r)` with `n = round(x / ln 2)` (the "shifter" trick: adding `1.5·2^52`
//! rounds to an integer without a `round` call), `r = x − n ln 2` computed in two parts
//! (Cody–Waite, `|r| ≤ ln 2 / 2`), `exp(r) ≈ 1 + r + r² q(r)` with `q` of degree 9 (the
//! Chebyshev approximation of `(eʳ − 1 − r)/r²` on `[−ln 2/2, ln 2/2]`, computed with mpmath at
//! 50 digits; its own relative error is `1.6e-17`, far below half an ulp), and `2^n` assembled
//! from its bit pattern. Every step is straight-line arithmetic, bit casts and one select.
//! The reduction and the polynomial use fused multiply-adds (`f64::mul_add`, one rounding
//! each): the AVX2 + FMA kernel ([`crate::RbfNetwork`]'s dispatched path) forms them with the
//! FMA instruction, bit for bit the same. Without FMA hardware `mul_add` is a libm call, so
//! the portable path is slower there; it gives the same bits.
//!
//! Accuracy (tested in this module against `f64::exp` over `[-708, 0]`): relative error below
//! `4e-16` (two ulps). Below `-708` the result is flushed to `0` (true value `< 3.3e-308`);
//! a NaN argument gives NaN.

/// Arguments below this give exactly 0.
pub(crate) const X_MIN: f64 = -708.0;
/// `1.5 · 2^52`: adding it to `|y| < 2^51` rounds `y` to the nearest integer.
pub(crate) const SHIFT: f64 = 6_755_399_441_055_744.0;
/// `ln 2` split so that `n · LN2_HI` is exact for `|n| < 2^20` (fdlibm's constants).
pub(crate) const LN2_HI: f64 = 6.931_471_803_691_238e-1;
pub(crate) const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// Coefficients `q_0..q_9` of `q(r) ≈ (eʳ − 1 − r)/r²` (near-minimax, see the module docs).
pub(crate) const Q: [f64; 10] = [
    0.500_000_000_000_000_1,
    0.166_666_666_666_666_69,
    0.041_666_666_666_624_164,
    0.008_333_333_333_330_065,
    0.001_388_888_891_719_671_9,
    0.000_198_412_698_630_405_45,
    2.480_152_132_236_869_2e-5,
    2.755_726_848_031_002_4e-6,
    2.762_007_587_998_336_7e-7,
    2.510_037_583_256_123_4e-8,
];

/// `exp(x)` for `x ≤ 0` (positive `x` up to 709 also works, at the same accuracy).
#[inline(always)]
pub(crate) fn exp_nonpos(x: f64) -> f64 {
    // No clamp is needed: for x < X_MIN the final select discards whatever the reduction
    // produced (even NaN from x = −∞), and a NaN x fails the comparison and stays NaN.
    let t = x.mul_add(std::f64::consts::LOG2_E, SHIFT);
    let n = t - SHIFT;
    let r = (-n).mul_add(LN2_LO, (-n).mul_add(LN2_HI, x));
    // Horner evaluation of q: one fused multiply-add per coefficient, each with a single
    // constant operand (Estrin's pairs needed two, and register copies in the AVX2 kernel).
    let mut q = Q[9];
    for &qk in Q[..9].iter().rev() {
        q = q.mul_add(r, qk);
    }
    let r2 = r * r;
    let p = r2.mul_add(q, 1.0 + r);
    // Low bits of t hold n + 2^51; shifting by 52 keeps the low 12 bits of n + 1023, the
    // biased exponent of 2^n (n ∈ [-1021, 1023] whenever the result is kept).
    let scale = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    let y = p * scale;
    if x < X_MIN { 0.0 } else { y }
}

#[cfg(test)]
mod tests {
    use super::exp_nonpos;

    /// Relative error against libm's correctly-rounded-in-practice `exp` over the whole
    /// non-positive range it claims, on a dense grid plus the reduction boundaries.
    #[test]
    fn matches_std_exp_to_two_ulps_on_the_nonpositive_range() {
        let mut worst = 0.0f64;
        let steps = 200_000;
        for i in 0..=steps {
            let x = -708.0 * f64::from(i) / f64::from(steps);
            let want = x.exp();
            let got = exp_nonpos(x);
            worst = worst.max(((got - want) / want).abs());
        }
        // Reduction boundaries x = (k + 1/2) ln 2, where |r| is largest.
        for k in 0..1000 {
            let x = -(f64::from(k) + 0.5) * std::f64::consts::LN_2;
            let want = x.exp();
            worst = worst.max(((exp_nonpos(x) - want) / want).abs());
        }
        assert!(worst < 4e-16, "worst relative error {worst:e}");
    }

    #[test]
    fn exact_at_zero_flushes_below_range_and_propagates_nan() {
        assert_eq!(exp_nonpos(0.0), 1.0);
        assert_eq!(exp_nonpos(-0.0), 1.0);
        assert_eq!(exp_nonpos(-708.5), 0.0);
        assert_eq!(exp_nonpos(f64::NEG_INFINITY), 0.0);
        assert!(exp_nonpos(f64::NAN).is_nan());
    }

    #[test]
    fn positive_arguments_within_range_are_accurate() {
        for x in [0.1, 1.0, 10.0, 100.0, 700.0] {
            let want = f64::exp(x);
            assert!(((exp_nonpos(x) - want) / want).abs() < 4e-16, "x = {x}");
        }
    }
}
