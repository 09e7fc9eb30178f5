//! The small-angle `sin` and `cos` of the plant's hot path against the platform's libm: at
//! most 1 ulp apart on |x| ≤ π/4 (both are within 1 ulp of the exact value there), and equal
//! to libm outside, where they call it.

use synctrack_plant::trig;

/// Distance in units in the last place between two finite doubles of the same sign.
fn ulps(a: f64, b: f64) -> u64 {
    assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} {b}");
    a.to_bits().abs_diff(b.to_bits())
}

/// The next SplitMix64 draw from `state`, as a double uniform on [−1, 1).
fn splitmix_unit(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[test]
fn within_one_ulp_of_libm_on_the_kernel_range() {
    let lim = std::f64::consts::FRAC_PI_4;
    let (mut worst_sin, mut worst_cos, mut equal) = (0, 0, 0usize);
    let mut check = |x: f64| {
        let (s, c) = (trig::sin(x), trig::cos(x));
        let (ds, dc) = (ulps(s, x.sin()), ulps(c, x.cos()));
        worst_sin = worst_sin.max(ds);
        worst_cos = worst_cos.max(dc);
        equal += usize::from(ds == 0 && dc == 0);
    };
    let n = 400_000;
    for k in 0..=n {
        check(-lim + 2.0 * lim * k as f64 / n as f64);
    }
    // SplitMix64 draws, and the edges and tiny arguments
    let mut state = 7u64;
    for _ in 0..400_000 {
        check(lim * splitmix_unit(&mut state));
    }
    for x in [0.0, -0.0, 1e-300, 1e-8, -1e-8, lim, -lim, 0.02, 0.6] {
        check(x);
    }
    assert!(worst_sin <= 1, "sin: {worst_sin} ulp");
    assert!(worst_cos <= 1, "cos: {worst_cos} ulp");
    // and they are the same function, not merely close: most arguments agree exactly
    assert!(equal > 700_000, "{equal} of 800,009 agree exactly");
}

#[test]
fn libm_outside_the_kernel_range_and_for_special_values() {
    for x in [0.79, -0.79, 1.0, 3.0, -10.0, 1e6, f64::INFINITY, f64::NAN] {
        assert_eq!(trig::sin(x).to_bits(), x.sin().to_bits(), "sin {x}");
        assert_eq!(trig::cos(x).to_bits(), x.cos().to_bits(), "cos {x}");
    }
    assert_eq!(trig::sin(-0.0).to_bits(), (-0.0f64).to_bits());
}

/// `sin_reduced` against libm on |x| < 2¹⁷: within 2 ulp of libm's value and 2.3·10⁻¹⁶
/// absolutely (the bound its docs give: half an ulp of the reduced argument plus the
/// kernels' 1 ulp), on a dense grid over the leader's range, near multiples of π/2 (where
/// the reduction cancels most), and on random points; libm itself beyond 2¹⁷ and for special
/// values.
#[test]
fn sin_reduced_is_within_two_ulp_of_libm_below_2_17() {
    let mut worst_ulp = 0u64;
    let mut worst_abs = 0.0f64;
    let mut check = |x: f64| {
        let (s, l) = (trig::sin_reduced(x), x.sin());
        let d = (s - l).abs();
        worst_abs = worst_abs.max(d);
        // where the result is not tiny, count ulps (a tiny result near a multiple of π is
        // bounded absolutely only)
        if l.abs() > 1e-3 {
            worst_ulp = worst_ulp.max(ulps(s, l));
        }
    };
    // the leader's arguments: ω t + φ over a few hundred seconds, at 1 ms
    for k in 0..=400_000 {
        check(k as f64 * 1e-3);
        check(-(k as f64) * 1e-3 + 0.3);
    }
    // around multiples of π/2 up to 2¹⁷
    for m in (0..83_000i64).step_by(7) {
        let c = m as f64 * std::f64::consts::FRAC_PI_2;
        for dx in [
            -1e-9,
            -3e-16 * c.max(1.0),
            0.0,
            2e-16 * c.max(1.0),
            1e-9,
            0.785,
            -0.785,
        ] {
            check(c + dx);
            check(-(c + dx));
        }
    }
    // SplitMix64 draws over the whole range
    let mut state = 11u64;
    for _ in 0..400_000 {
        check(131_071.0 * splitmix_unit(&mut state));
    }
    assert!(worst_ulp <= 2, "{worst_ulp} ulp");
    assert!(worst_abs <= 2.3e-16, "{worst_abs:e} absolutely");
    for x in [131_072.0, -131_072.0, 1e6, 1e300, f64::INFINITY, f64::NAN] {
        assert_eq!(trig::sin_reduced(x).to_bits(), x.sin().to_bits(), "{x}");
    }
    assert_eq!(trig::sin_reduced(-0.0).to_bits(), (-0.0f64).to_bits());
    assert_eq!(trig::sin_reduced(0.0).to_bits(), 0.0f64.to_bits());
}
