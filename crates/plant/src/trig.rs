//! `sin` and `cos` for the small angles of a plant's hot path, without a libm call.
//!
//! The X-Cell 50's dynamics evaluate `sin z4` (z4 the collective pitch, 0.02–0.6 rad inside
//! its envelope) in each of the four RK4 stages and in its normal form: five `sin` and one
//! `cos` per agent-step, about 500 instructions through libm (callgrind, docs/performance.md).
//! For |x| ≤ π/4 these are the fdlibm kernels `__kernel_sin` and `__kernel_cos` (musl's form,
//! the minimax polynomials of Sun's fdlibm, with no argument reduction: about 15 arithmetic
//! instructions each). Outside that range, and for NaN and infinities, they call
//! [`f64::sin`] and [`f64::cos`].
//!
//! Accuracy: within 1 ulp of the correctly rounded value on |x| ≤ π/4, as the fdlibm kernels
//! are; against the platform's libm (itself within 1 ulp), tested to differ by at most 1 ulp
//! on a dense grid and on random points (`tests/trig.rs`). The results do not depend on the
//! CPU: no fused multiply-add, the same operations in the same order everywhere.
//!
//! The coefficients and the evaluation order are fdlibm's `k_sin.c` and `k_cos.c`, which carry
//! this notice: "Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved. Developed at
//! SunSoft, a Sun Microsystems, Inc. business. Permission to use, copy, modify, and distribute
//! this software is freely granted, provided that this notice is preserved."

use std::f64::consts::FRAC_PI_4;

use crate::plant::V4;

/// 2⁻²⁶: below it sin x rounds to x and cos x to 1, as in fdlibm's `sin` and `cos`.
const TINY: f64 = 1.0 / (1u64 << 26) as f64;

// fdlibm's coefficients, as the bit patterns its source gives (the decimals beside them).
const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549); // -1.66666666666666324348e-1
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6); // 8.33333333332248946124e-3
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5); // -1.98412698298579493134e-4
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D); // 2.75573137070700676789e-6
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB); // -2.50507602534068634195e-8
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C); // 1.58969099521155010221e-10

const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C); // 4.16666666666666019037e-2
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177); // -1.38888888888741095749e-3
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590); // 2.48015872894767294178e-5
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD); // -2.75573143513906633035e-7
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4); // 2.08757232129817482790e-9
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4); // -1.13596475577881948265e-11

/// The polynomial's constants of [`sin_lanes`] (`S1 … S6`) and [`cos_lanes`] (`C1 … C6`, ½, 1)
/// in lanes. The lane functions read them through `std::hint::black_box`, so that LLVM, not
/// seeing their values, uses each as the memory operand of its instruction instead of
/// broadcasting it from its constant pool into a register at every use (one instruction
/// fewer per use; docs/performance.md).
static SIN_LANES: [V4; 6] = [
    V4::splat(S1),
    V4::splat(S2),
    V4::splat(S3),
    V4::splat(S4),
    V4::splat(S5),
    V4::splat(S6),
];

/// See [`SIN_LANES`].
static COS_LANES: [V4; 8] = [
    V4::splat(C1),
    V4::splat(C2),
    V4::splat(C3),
    V4::splat(C4),
    V4::splat(C5),
    V4::splat(C6),
    V4::splat(0.5),
    V4::splat(1.0),
];

/// `sin x`: the fdlibm kernel for |x| ≤ π/4, [`f64::sin`] otherwise.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    let a = x.abs();
    if a < TINY {
        // sin x rounds to x (and keeps the sign of a zero)
        x
    } else if a <= FRAC_PI_4 {
        sin_kernel(x)
    } else {
        x.sin()
    }
}

/// fdlibm's `__kernel_sin(x, 0, 0)`: sin x for |x| ≤ π/4 (a little beyond, as close).
#[inline(always)]
fn sin_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x + v * (S1 + z * r)
}

/// fdlibm's `__kernel_cos(x, 0)`: cos x for |x| ≤ π/4 (a little beyond, as close).
#[inline(always)]
fn cos_kernel(x: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    one_minus + (((1.0 - one_minus) - hz) + z * r)
}

/// `π/2` in two parts, fdlibm's `pio2_1` (its first 33 bits, so that `n·PIO2_HI` is exact
/// for |n| < 2²⁰) and `pio2_1t` (the next 53): their sum is π/2 to within 4·10⁻²⁷.
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5440_0000); // 1.57079632673412561417e+0
const PIO2_LO: f64 = f64::from_bits(0x3DD0_B461_1A62_6331); // 6.07710050650619224932e-11
/// 1.5·2⁵²: added to a value of magnitude below 2⁵¹, it rounds the value to the nearest
/// integer and leaves that integer in the low bits of the sum's mantissa.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// Where [`sin_reduced`] stops reducing and calls libm: |x| < 2¹⁷ (quadrant numbers below
/// 2¹⁷·2/π < 2²⁰, so that `n·PIO2_HI` is exact).
const REDUCE_MAX: f64 = 131_072.0;

/// `sin x` for |x| < 2¹⁷ without a libm call: `x = n·π/2 + r` with |r| ≲ π/4 (a Cody–Waite
/// reduction with π/2 in two parts, as fdlibm's `__ieee754_rem_pio2` does for such
/// arguments), then [`sin`] or [`cos`] of `r` by the quadrant `n mod 4`. Beyond 2¹⁷, and for
/// NaN and infinities, [`f64::sin`].
///
/// Accuracy: the reduced argument is off by at most half an ulp of `r` plus 10⁻²⁰, and the
/// kernels are within 1 ulp; so the result is within about 2 ulp of libm's, and within
/// 2.3·10⁻¹⁶ absolutely (tested on a grid and on random points of |x| < 2¹⁷, `tests/trig.rs`,
/// where the worst seen is 1 ulp and 1.1·10⁻¹⁶).
/// No fused multiply-add: the same bits on every CPU. About 50 instructions inlined, against
/// about 108 for libm's `sin` (the leader's input `h_ref` in synctrack-sim; docs/performance.md).
#[inline(always)]
pub fn sin_reduced(x: f64) -> f64 {
    let a = x.abs();
    // negated, so that NaN (which fails every comparison) takes libm too, in one test
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    if !(a < REDUCE_MAX) {
        return x.sin();
    }
    if a < TINY {
        // sin x rounds to x (and keeps the sign of a zero, which the kernel would not)
        return x;
    }
    let t = x * std::f64::consts::FRAC_2_PI + ROUND;
    let n = t - ROUND;
    // x − n·PIO2_HI is exact (n·PIO2_HI is, and it is within a factor 2 of x or small)
    let r = (x - n * PIO2_HI) - n * PIO2_LO;
    // |r| ≤ π/4 but for the rounding of x·2/π at a quadrant's edge, where the kernels are
    // as accurate; below 2⁻²⁶ they give r and 1, as `sin` and `cos` do.
    let q = t.to_bits();
    let v = if q & 1 == 0 {
        sin_kernel(r)
    } else {
        cos_kernel(r)
    };
    // quadrants 2 and 3 negate: the sign bit flipped by bit 1 of n
    f64::from_bits(v.to_bits() ^ ((q & 2) << 62))
}

/// Whether every lane is where [`sin`] and [`cos`] take the kernel (`2⁻²⁶ ≤ |x| ≤ π/4`; NaN
/// is not), tested without a branch per lane.
#[inline(always)]
fn in_kernel(xs: &[f64; 4]) -> bool {
    // |x| as its bits, which order as the values do for non-negative doubles (NaN above
    // everything): the two bounds as two integer comparisons per lane, which LLVM can do
    // in vector registers
    const LO: i64 = TINY.to_bits() as i64;
    const HI: i64 = FRAC_PI_4.to_bits() as i64;
    let b = xs.map(|x| (x.to_bits() & !(1u64 << 63)) as i64);
    let ok = b.map(|v| i64::from(v >= LO) & i64::from(v <= HI));
    (ok[0] & ok[1] & ok[2] & ok[3]) != 0
}

/// [`sin`] of four values at once, bit for bit: when every lane is inside the kernel's range
/// (`2⁻²⁶ ≤ |x| ≤ π/4`, as the X-Cell 50's pitch is) the kernel runs on all four lanes in
/// vector instructions ([`V4`]); otherwise each lane takes [`sin`].
#[inline(always)]
pub fn sin_lanes(x: V4) -> V4 {
    let xs = x.to_array();
    if !in_kernel(&xs) {
        return V4::new(xs.map(sin));
    }
    let k = std::hint::black_box(&SIN_LANES);
    let z = x * x;
    let w = z * z;
    let r = k[1] + z * (k[2] + z * k[3]) + z * w * (k[4] + z * k[5]);
    let v = z * x;
    x + v * (k[0] + z * r)
}

/// [`cos`] of four values at once, bit for bit, as [`sin_lanes`] does it for `sin`.
#[inline(always)]
pub fn cos_lanes(x: V4) -> V4 {
    let xs = x.to_array();
    if !in_kernel(&xs) {
        return V4::new(xs.map(cos));
    }
    let k = std::hint::black_box(&COS_LANES);
    let z = x * x;
    let w = z * z;
    let r = z * (k[0] + z * (k[1] + z * k[2])) + w * w * (k[3] + z * (k[4] + z * k[5]));
    let hz = k[6] * z;
    let one_minus = k[7] - hz;
    one_minus + (((k[7] - one_minus) - hz) + z * r)
}

/// `cos x`: the fdlibm kernel for |x| ≤ π/4, [`f64::cos`] otherwise.
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    let a = x.abs();
    if a < TINY {
        1.0
    } else if a <= FRAC_PI_4 {
        cos_kernel(x)
    } else {
        x.cos()
    }
}
