//! Equations (27), the analytic normal form of model.md, and the envelope check.

use std::borrow::Cow;

use num_dual::DualNum;

use super::XCell50;
use crate::auto::ControlAffineSystem;
use crate::plant::{
    EnvelopeViolation, LANES, Lanes, Limit, Plant, V4, all_finite, all_finite_lanes,
    first_non_finite,
};
use crate::trig;

/// Quantities shared by the output derivatives and the normal form.
struct Terms {
    /// c(z4).
    c: f64,
    /// c'(z4).
    cp: f64,
    /// sqrt(a5 + a6 z4).
    s: f64,
    /// z3^2.
    z3sq: f64,
    /// sin z4.
    sin4: f64,
    /// Right-hand sides of z2', z3', z5' without the input.
    f2: f64,
    f3: f64,
    f5: f64,
    /// y''' = (a1 + 2 a2 z2) f2 + 2 c z3 f3 + c' z3^2 z5.
    y3: f64,
}

impl XCell50 {
    #[inline(always)]
    fn terms(&self, x: &[f64]) -> Terms {
        let a = &self.a;
        let (z2, z3, z4, z5) = (x[1], x[2], x[3], x[4]);
        let s = (a[5] + a[6] * z4).sqrt();
        let c = a[3] + a[4] * z4 - s;
        let cp = a[4] - self.half_a6 / s;
        let z3sq = z3 * z3;
        let sin4 = trig::sin(z4);
        let f2 = a[0] + a[1] * z2 + a[2] * z2 * z2 + c * z3sq;
        let f3 = a[7] + a[8] * z3 + (a[9] * sin4 + a[10]) * z3sq + self.a_th;
        let f5 = a[11] + a[12] * z4 + a[13] * z3sq * sin4 + a[14] * z5;
        let y3 = (a[1] + self.two_a2 * z2) * f2 + 2.0 * c * z3 * f3 + cp * z3sq * z5;
        Terms {
            c,
            cp,
            s,
            z3sq,
            sin4,
            f2,
            f3,
            f5,
            y3,
        }
    }

    /// `(b(x), g(x))` from the closed-form derivative of y''' (model.md).
    #[inline]
    pub(crate) fn normal_form_at(&self, x: &[f64]) -> (f64, f64) {
        self.normal_form_with(x, &self.terms(x))
    }

    /// `(b, g)` from the terms at `x` (shared with the output derivatives).
    #[inline(always)]
    fn normal_form_with(&self, x: &[f64], t: &Terms) -> (f64, f64) {
        let a = &self.a;
        let (z2, z3, z4, z5) = (x[1], x[2], x[3], x[4]);
        let cpp = self.quarter_a6_sq / (t.s * t.s * t.s);
        let f3_dot =
            (a[8] + 2.0 * (a[9] * t.sin4 + a[10]) * z3) * t.f3 + a[9] * trig::cos(z4) * t.z3sq * z5;
        let b = self.two_a2 * t.f2 * t.f2
            + (a[1] + self.two_a2 * z2) * t.y3
            + 4.0 * t.cp * z3 * t.f3 * z5
            + 2.0 * t.c * t.f3 * t.f3
            + 2.0 * t.c * z3 * f3_dot
            + cpp * t.z3sq * z5 * z5
            + t.cp * t.z3sq * t.f5;
        let g = -self.k1 * t.cp * t.z3sq;
        (b, g)
    }

    /// The envelope check shared by the [`Plant`] and [`ControlAffineSystem`] impls: a
    /// branch-light test that a state is inside, inlined into the runner's per-sample check,
    /// and the report of what is outside only when it is not (about 55 instructions per
    /// agent-step less, docs/performance.md). `None` from the test implies `None` from the
    /// report: each comparison is the report's, negated, on finite values.
    #[inline]
    fn check_envelope(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        let inside = match <&[f64; 5]>::try_from(x) {
            Ok(z) => all_finite(x) && self.bounds_hold(z),
            Err(_) => false,
        };
        if inside {
            None
        } else {
            self.envelope_report(x)
        }
    }

    /// Every bound of the envelope held by the five entries `z` (finiteness aside), without a
    /// branch per bound: the test of [`XCell50::check_envelope`] (`envelope_holds_lanes` makes
    /// the same comparisons as signs of differences, in lanes).
    #[inline(always)]
    #[allow(clippy::manual_range_contains)] // `contains` short-circuits: a branch per bound
    fn bounds_hold(&self, z: &[f64; 5]) -> bool {
        let e = &self.params.envelope;
        (z[2] > e.rotor_speed_min)
            & (z[2] <= e.rotor_speed_max)
            & (z[3] >= e.pitch_min)
            & (z[3] <= e.pitch_max)
            & (z[0] >= e.altitude_min)
            & (z[0] <= e.altitude_max)
            & (z[1].abs() <= e.vertical_speed_max)
            & (z[4].abs() <= e.pitch_rate_max)
    }

    /// What of `x` is outside the envelope, in the order the checks are documented.
    #[cold]
    #[inline(never)]
    fn envelope_report(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        if let Some(mut v) = first_non_finite(x) {
            v.quantity = Self::label_cow(v.index);
            return Some(v);
        }
        let e = &self.params.envelope;
        let out = |index: usize, limit: Limit| {
            Some(EnvelopeViolation {
                index,
                quantity: Self::label_cow(index),
                value: x[index],
                limit,
            })
        };
        if x[2] <= e.rotor_speed_min {
            return out(2, Limit::Min(e.rotor_speed_min));
        }
        if x[2] > e.rotor_speed_max {
            return out(2, Limit::Max(e.rotor_speed_max));
        }
        if x[3] < e.pitch_min {
            return out(3, Limit::Min(e.pitch_min));
        }
        if x[3] > e.pitch_max {
            return out(3, Limit::Max(e.pitch_max));
        }
        if x[0] < e.altitude_min {
            return out(0, Limit::Min(e.altitude_min));
        }
        if x[0] > e.altitude_max {
            return out(0, Limit::Max(e.altitude_max));
        }
        if x[1].abs() > e.vertical_speed_max {
            return out(1, Limit::AbsMax(e.vertical_speed_max));
        }
        if x[4].abs() > e.pitch_rate_max {
            return out(4, Limit::AbsMax(e.pitch_rate_max));
        }
        None
    }
}

impl Plant for XCell50 {
    fn state_dim(&self) -> usize {
        5
    }
    fn relative_degree(&self) -> usize {
        4
    }
    fn internal_dim(&self) -> usize {
        1
    }
    #[inline]
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        self.drift_f64(x, dx);
        dx[4] -= self.k1 * v;
    }
    #[inline]
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        let t = self.terms(x);
        out[0] = x[0];
        out[1] = x[1];
        out[2] = t.f2;
        out[3] = t.y3;
    }
    #[inline]
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        self.normal_form_at(x)
    }
    /// The terms (one square root, one `sin`) evaluated once for both.
    #[inline(always)]
    fn output_derivatives_and_normal_form(&self, x: &[f64], out: &mut [f64]) -> (f64, f64) {
        let t = self.terms(x);
        out[0] = x[0];
        out[1] = x[1];
        out[2] = t.f2;
        out[3] = t.y3;
        self.normal_form_with(x, &t)
    }
    #[inline]
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        eta[0] = x[2];
    }
    fn control_direction(&self) -> f64 {
        -1.0
    }
    #[inline]
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        self.check_envelope(x)
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        Self::label_cow(index)
    }
    fn has_lanes(&self) -> bool {
        true
    }
    /// The output derivatives and normal form (`terms` and `normal_form_with`) in four lanes: the same expressions in
    /// the same order on [`V4`], with [`trig::sin_lanes`] and [`trig::cos_lanes`].
    #[inline(always)]
    fn output_derivatives_and_normal_form_lanes(
        &self,
        x: &[Lanes],
        out: &mut [Lanes],
    ) -> (Lanes, Lanes) {
        let lc = &self.lanes;
        let a = &lc.a;
        let k = V4::splat;
        let x: &[Lanes; 5] = x.try_into().unwrap();
        let [z1, z2, z3, z4, z5] = x.map(V4::new);
        // terms
        let s = (a[5] + a[6] * z4).sqrt();
        let c = a[3] + a[4] * z4 - s;
        let cp = a[4] - lc.half_a6 / s;
        let z3sq = z3 * z3;
        let sin4 = trig::sin_lanes(z4);
        let f2 = a[0] + a[1] * z2 + a[2] * z2 * z2 + c * z3sq;
        let f3 = a[7] + a[8] * z3 + (a[9] * sin4 + a[10]) * z3sq + lc.a_th;
        let f5 = a[11] + a[12] * z4 + a[13] * z3sq * sin4 + a[14] * z5;
        let two_a2 = lc.two_a2;
        let y3 = (a[1] + two_a2 * z2) * f2 + k(2.0) * c * z3 * f3 + cp * z3sq * z5;
        out[0] = z1.to_array();
        out[1] = z2.to_array();
        out[2] = f2.to_array();
        out[3] = y3.to_array();
        // normal form
        let cpp = lc.quarter_a6_sq / (s * s * s);
        let f3_dot = (a[8] + k(2.0) * (a[9] * sin4 + a[10]) * z3) * f3
            + a[9] * trig::cos_lanes(z4) * z3sq * z5;
        let b = two_a2 * f2 * f2
            + (a[1] + two_a2 * z2) * y3
            + k(4.0) * cp * z3 * f3 * z5
            + k(2.0) * c * f3 * f3
            + k(2.0) * c * z3 * f3_dot
            + cpp * z3sq * z5 * z5
            + cp * z3sq * f5;
        let g = lc.neg_k1 * cp * z3sq;
        (b.to_array(), g.to_array())
    }
    fn shares_lanes_with(&self, other: &Self) -> bool {
        self == other
    }
    /// The test of [`Plant::envelope_violation`] in four lanes, without a branch per lane or bound:
    /// every entry finite and every bound held, in every lane.
    #[inline(always)]
    fn envelope_holds_lanes(&self, x: &[Lanes]) -> bool {
        let Ok(x) = <&[Lanes; 5]>::try_from(x) else {
            return false;
        };
        // [`XCell50::bounds_hold`] in lanes: with every entry finite, `v > lo` is `v − lo > 0`
        // and `v ≤ hi` is `hi − v ≥ 0` exactly (a difference of two distinct doubles is never
        // 0), so each bound is the sign of one vector subtraction, and the signs of all of
        // them are tested at once on their bits as integers, which LLVM keeps in vector
        // registers (lane by lane, as `bool`s, it did not: docs/performance.md). A bound of
        // −0 can only make this say "outside" where the scalar test says inside, which
        // costs the runner the scalar check, never a missed violation.
        let e = &self.params.envelope;
        let [z1, z2, z3, z4, z5] = x.map(V4::new);
        let k = V4::splat;
        let abs = |v: V4| V4::new(v.to_array().map(f64::abs));
        // ≥ 0 needed: the sign bit clear
        let nonneg = [
            k(e.rotor_speed_max) - z3,
            z4 - k(e.pitch_min),
            k(e.pitch_max) - z4,
            z1 - k(e.altitude_min),
            k(e.altitude_max) - z1,
            k(e.vertical_speed_max) - abs(z2),
            k(e.pitch_rate_max) - abs(z5),
        ];
        let bits = |v: V4| v.to_array().map(f64::to_bits);
        let mut signs = [0u64; LANES];
        for d in nonneg {
            let b = bits(d);
            for l in 0..LANES {
                signs[l] |= b[l];
            }
        }
        // > 0 needed for the rotor speed: as an integer, the difference's bits above 0
        let above = bits(z3 - k(e.rotor_speed_min));
        let ok: [u64; LANES] = std::array::from_fn(|l| {
            u64::from(signs[l] >> 63 == 0) & u64::from((above[l] as i64) > 0)
        });
        all_finite_lanes(x) & ((ok[0] & ok[1] & ok[2] & ok[3]) != 0)
    }
    /// [`Plant::rhs`] in four lanes: `drift_f64`'s operations in the same order, on
    /// whole lanes at a time ([`V4`], one vector instruction each), with
    /// [`trig::sin_lanes`].
    #[inline(always)]
    fn rhs_lanes(&self, x: &[Lanes], v: &Lanes, dx: &mut [Lanes]) {
        let (a, lanes) = (&self.lanes.a, &self.lanes);
        let (x, dx): (&[Lanes; 5], &mut [Lanes; 5]) =
            (x.try_into().unwrap(), dx.try_into().unwrap());
        let [_, z2, z3, z4, z5] = x.map(V4::new);
        let sin4 = trig::sin_lanes(z4);
        let z3sq = z3 * z3;
        let c = z4 * a[4] + a[3] - (z4 * a[6] + a[5]).sqrt();
        dx[0] = z2.to_array();
        dx[1] = (z2 * a[1] + z2 * z2 * a[2] + c * z3sq + a[0]).to_array();
        let f3 = z3 * a[8] + (sin4 * a[9] + a[10]) * z3sq + a[7] + lanes.a_th;
        dx[2] = f3.to_array();
        dx[3] = z5.to_array();
        let f5 = z4 * a[12] + z3sq * sin4 * a[13] + z5 * a[14] + a[11];
        dx[4] = (f5 - lanes.k1 * V4::new(*v)).to_array();
    }
}

/// The X-Cell 50 as a [`ControlAffineSystem`], for [`crate::AutoNormalForm`]: equations
/// (27) for any number type, the same code [`Plant::rhs`] runs at `f64`. A separate type so
/// that the method names shared by the two traits never clash on [`XCell50`].
#[derive(Debug, Clone, PartialEq)]
pub struct XCell50Equations(pub XCell50);

impl XCell50 {
    /// Equations (27) without the input, for any number type.
    #[inline]
    pub(crate) fn drift_generic<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        let a = &self.a;
        let (z2, z3, z4, z5) = (x[1], x[2], x[3], x[4]);
        let z3sq = z3 * z3;
        let sin4 = z4.sin();
        let c = z4 * a[4] + a[3] - (z4 * a[6] + a[5]).sqrt();
        f[0] = z2;
        f[1] = z2 * a[1] + z2 * z2 * a[2] + c * z3sq + a[0];
        f[2] = z3 * a[8] + (sin4 * a[9] + a[10]) * z3sq + a[7] + self.a_th;
        f[3] = z5;
        f[4] = z4 * a[12] + z3sq * sin4 * a[13] + z5 * a[14] + a[11];
    }
}

impl XCell50 {
    /// [`Self::drift_generic`] at `f64`, with the small-angle [`trig::sin`] for the libm one
    /// (within 1 ulp of it): the same operations in the same order otherwise.
    #[inline]
    fn drift_f64(&self, x: &[f64], f: &mut [f64]) {
        let a = &self.a;
        let (z2, z3, z4, z5) = (x[1], x[2], x[3], x[4]);
        let z3sq = z3 * z3;
        let sin4 = trig::sin(z4);
        let c = z4 * a[4] + a[3] - (z4 * a[6] + a[5]).sqrt();
        f[0] = z2;
        f[1] = z2 * a[1] + z2 * z2 * a[2] + c * z3sq + a[0];
        f[2] = z3 * a[8] + (sin4 * a[9] + a[10]) * z3sq + a[7] + self.a_th;
        f[3] = z5;
        f[4] = z4 * a[12] + z3sq * sin4 * a[13] + z5 * a[14] + a[11];
    }
}

impl ControlAffineSystem for XCell50Equations {
    fn state_dim(&self) -> usize {
        5
    }
    #[inline]
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        self.0.drift_generic(x, f);
    }
    #[inline]
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D], g: &mut [D]) {
        g[..4].fill(D::from(0.0));
        g[4] = D::from(-self.0.k1);
    }
    #[inline]
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
        x[0]
    }
    fn internal_dim(&self) -> usize {
        1
    }
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        eta[0] = x[2];
    }
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        self.0.check_envelope(x)
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        XCell50::label_cow(index)
    }
}
