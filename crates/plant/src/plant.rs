//! The [`Plant`] contract and the [`EnvelopeViolation`] a plant reports when a state leaves
//! the region where its model is valid.

use std::borrow::Cow;
use std::fmt;

/// How many followers [`Plant::rhs_lanes`] evaluates at once: the four `f64` lanes of an
/// AVX2 register.
pub const LANES: usize = 4;

/// One state entry (or input) of [`LANES`] followers.
pub type Lanes = [f64; LANES];

/// [`Lanes`] with lane-wise arithmetic, for writing [`Plant::rhs_lanes`] as the scalar
/// formula: each operator is one IEEE operation per lane (no fused multiply-add), so a formula
/// written with `V4` gives in each lane the bits the same formula gives on `f64`. A plain
/// 32-byte-aligned `[f64; 4]` whose operators are written lane by lane: LLVM's SLP vectoriser
/// turns them into one 256-bit instruction each where the caller is compiled with AVX (the
/// runner's AVX2 step, into which a plant's lane methods are inlined), and into 128-bit or
/// scalar ones elsewhere, with the same bits. (`wide::f64x4`, used before, always split each
/// operator into two SSE2 instructions: 2,514 against 2,397 instructions per agent-step of the
/// paper scenario, docs/performance.md.)
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct V4([f64; 4]);

impl V4 {
    /// The lanes given.
    #[inline(always)]
    pub fn new(v: Lanes) -> Self {
        V4(v)
    }
    /// The same value in every lane.
    #[inline(always)]
    pub const fn splat(v: f64) -> Self {
        V4([v; 4])
    }
    /// The lanes.
    #[inline(always)]
    pub fn to_array(self) -> Lanes {
        self.0
    }
    /// Lane-wise square root (correctly rounded, as [`f64::sqrt`]).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let a = self.0;
        V4([a[0].sqrt(), a[1].sqrt(), a[2].sqrt(), a[3].sqrt()])
    }
}

macro_rules! v4_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl std::ops::$tr for V4 {
            type Output = V4;
            #[inline(always)]
            fn $f(self, o: V4) -> V4 {
                let (a, b) = (self.0, o.0);
                V4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
v4_op!(Add, add, +);
v4_op!(Sub, sub, -);
v4_op!(Mul, mul, *);
v4_op!(Div, div, /);

/// A single-input single-output plant that the runner can integrate and that exposes the
/// quantities of the normal form (1) to a control law.
///
/// The physical state `x` has [`Plant::state_dim`] entries in the plant's own coordinates
/// (for the X-Cell 50: altitude, vertical speed, rotor speed, collective pitch, pitch rate).
/// Every required method is in place and allocation-free; the `*_vec` conveniences allocate
/// and are defaulted.
///
/// Contract (the runner and the control laws rely on it; add defaulted methods freely,
/// do not change these signatures):
///
/// ```
/// use synctrack_plant::{ChainOfIntegrators, Plant};
///
/// // y''' = 2 + 0.5 u: a triple integrator with drift 2 and gain 0.5.
/// let plant = ChainOfIntegrators::constant(3, 2.0, 0.5).unwrap();
/// let x = [1.0, -1.0, 4.0];
/// let mut dx = [0.0; 3];
/// plant.rhs(&x, 2.0, &mut dx);
/// assert_eq!(dx, [-1.0, 4.0, 2.0 + 0.5 * 2.0]);
/// assert_eq!(plant.normal_form(&x), (2.0, 0.5));
/// assert_eq!(plant.output_derivatives_vec(&x), vec![1.0, -1.0, 4.0]);
/// assert_eq!(plant.control_direction(), 1.0);
/// assert!(plant.envelope_violation(&[f64::NAN, 0.0, 0.0]).is_some());
/// ```
pub trait Plant: Send + Sync {
    /// Dimension of the physical state.
    fn state_dim(&self) -> usize;
    /// Relative degree ρ of the output y.
    fn relative_degree(&self) -> usize;
    /// Dimension of the internal (zero-dynamics) state η.
    fn internal_dim(&self) -> usize;
    /// Right-hand side `dx = F(x, v)` where `v = u + d` is the total input (control plus
    /// input-channel disturbance). `x.len() == dx.len() == state_dim()`.
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]);
    /// Output derivatives `y, y', …, y^(ρ-1)` at `x`; `out.len() == relative_degree()`.
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]);
    /// The pair `(b(x), g(x))` with `y^(ρ) = b(x) + g(x) u`.
    fn normal_form(&self, x: &[f64]) -> (f64, f64);
    /// Internal state η at `x`; `eta.len() == internal_dim()`.
    fn internal_state(&self, x: &[f64], eta: &mut [f64]);
    /// Sign of g(x) over the operating envelope: `+1.0` or `-1.0`.
    fn control_direction(&self) -> f64;

    /// The output derivatives into `out` (as [`Plant::output_derivatives`]) and `(b, g)` (as
    /// [`Plant::normal_form`]) at the same `x`, in one call: what the runner measures for
    /// every agent at every sample. The default makes the two calls; a plant whose two share
    /// work overrides it (the X-Cell 50 evaluates its square root and `sin` once). An
    /// override must give the same values as the two calls.
    #[inline]
    fn output_derivatives_and_normal_form(&self, x: &[f64], out: &mut [f64]) -> (f64, f64) {
        self.output_derivatives(x, out);
        self.normal_form(x)
    }

    /// Whether this plant implements [`Plant::rhs_lanes`] itself (vectorised across the
    /// lanes). The runner integrates [`LANES`] followers at once only for such plants; the
    /// default `false` keeps it integrating one at a time.
    fn has_lanes(&self) -> bool {
        false
    }

    /// Whether `other` may be integrated in the same lane evaluation as `self`: the lanes of
    /// [`Plant::rhs_lanes`] share one set of parameters. Only plants with
    /// [`Plant::has_lanes`] answer `true`, and only for equal parameters (the X-Cell 50
    /// compares them; an `Arc` compares the pointers).
    fn shares_lanes_with(&self, other: &Self) -> bool
    where
        Self: Sized,
    {
        let _ = other;
        false
    }

    /// [`Plant::rhs`] for [`LANES`] states at once, entry by entry: `x[i][lane]` is entry `i`
    /// of the state in `lane`, `v[lane]` its input, and `dx[i][lane]` receives entry `i` of
    /// its right-hand side; `x.len() == dx.len() == state_dim()`.
    ///
    /// Contract: each lane gets exactly the bits [`Plant::rhs`] gives for it (the runner's
    /// results do not depend on whether it integrated agents in lanes; tested for the
    /// X-Cell 50). The default evaluates [`Plant::rhs`] lane by lane.
    fn rhs_lanes(&self, x: &[Lanes], v: &Lanes, dx: &mut [Lanes]) {
        let n = x.len();
        let (mut xs, mut ds) = (vec![0.0; n], vec![0.0; n]);
        for lane in 0..LANES {
            for (xi, row) in xs.iter_mut().zip(x) {
                *xi = row[lane];
            }
            self.rhs(&xs, v[lane], &mut ds);
            for (row, &d) in dx.iter_mut().zip(&ds) {
                row[lane] = d;
            }
        }
    }

    /// [`Plant::output_derivatives_and_normal_form`] for [`LANES`] states at once, entry by
    /// entry as in [`Plant::rhs_lanes`]: `out[m][lane]` receives `y^(m)` of the state in
    /// `lane`, and the result is `(b, g)` per lane. Same contract: each lane gets exactly the
    /// bits of the one-state call. The default makes that call lane by lane.
    fn output_derivatives_and_normal_form_lanes(
        &self,
        x: &[Lanes],
        out: &mut [Lanes],
    ) -> (Lanes, Lanes) {
        let (mut xs, mut os) = (vec![0.0; x.len()], vec![0.0; out.len()]);
        let (mut b, mut g) = ([0.0; LANES], [0.0; LANES]);
        for lane in 0..LANES {
            for (xi, row) in xs.iter_mut().zip(x) {
                *xi = row[lane];
            }
            (b[lane], g[lane]) = self.output_derivatives_and_normal_form(&xs, &mut os);
            for (row, &o) in out.iter_mut().zip(&os) {
                row[lane] = o;
            }
        }
        (b, g)
    }

    /// Whether every lane of `x` (entry by entry, as in [`Plant::rhs_lanes`]) is inside the
    /// envelope. Contract: `true` only when [`Plant::envelope_violation`] is `None` for the
    /// state in each lane; `false` is always allowed (the runner then checks the agents one
    /// by one, which also names the violation). The runner asks this once per lane group
    /// and sample instead of once per agent. The default asks `envelope_violation` lane by
    /// lane (for states of up to 8 entries; `false` for larger ones).
    fn envelope_holds_lanes(&self, x: &[Lanes]) -> bool {
        let n = x.len();
        let mut xs = [0.0; 8];
        n <= xs.len()
            && (0..LANES).all(|lane| {
                for (xi, row) in xs.iter_mut().zip(x) {
                    *xi = row[lane];
                }
                self.envelope_violation(&xs[..n]).is_none()
            })
    }

    /// Allocating convenience for [`Plant::rhs`].
    fn rhs_vec(&self, x: &[f64], v: f64) -> Vec<f64> {
        let mut dx = vec![0.0; self.state_dim()];
        self.rhs(x, v, &mut dx);
        dx
    }
    /// Allocating convenience for [`Plant::output_derivatives`].
    fn output_derivatives_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.relative_degree()];
        self.output_derivatives(x, &mut out);
        out
    }

    /// Whether `x` has left the region where the model is valid; `None` while it is inside.
    ///
    /// The runner calls this after each integration period and stops the run on `Some`,
    /// naming the time, the agent and the violation. The default reports the first
    /// non-finite entry of `x`; plants with physical limits (the X-Cell 50's rotor speed,
    /// pitch and altitude bounds) override it. Allocation-free while nothing is violated.
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        first_non_finite(x)
    }

    /// Human-readable name of state entry `index`, used in messages. Default `x[index]`.
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        Cow::Owned(format!("x[{index}]"))
    }
}

/// A shared plant is a plant: a team of identical airframes can hold one copy behind an `Arc`
/// per follower, so that the runner reads one set of parameters for all of them instead of
/// one copy per follower (at N = 10⁵ that copy was about 4.5 cache misses per agent-step,
/// docs/performance.md). Every method forwards.
impl<P: Plant + ?Sized> Plant for std::sync::Arc<P> {
    #[inline]
    fn state_dim(&self) -> usize {
        (**self).state_dim()
    }
    #[inline]
    fn relative_degree(&self) -> usize {
        (**self).relative_degree()
    }
    #[inline]
    fn internal_dim(&self) -> usize {
        (**self).internal_dim()
    }
    #[inline]
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        (**self).rhs(x, v, dx);
    }
    #[inline]
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        (**self).output_derivatives(x, out);
    }
    #[inline]
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        (**self).normal_form(x)
    }
    #[inline]
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        (**self).internal_state(x, eta);
    }
    #[inline]
    fn control_direction(&self) -> f64 {
        (**self).control_direction()
    }
    #[inline(always)]
    fn output_derivatives_and_normal_form(&self, x: &[f64], out: &mut [f64]) -> (f64, f64) {
        (**self).output_derivatives_and_normal_form(x, out)
    }
    #[inline]
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        (**self).envelope_violation(x)
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        (**self).state_label(index)
    }
    #[inline]
    fn has_lanes(&self) -> bool {
        (**self).has_lanes()
    }
    /// The same allocation (one airframe shared by the team) with lanes of its own.
    #[inline]
    fn shares_lanes_with(&self, other: &Self) -> bool {
        std::sync::Arc::ptr_eq(self, other) && (**self).has_lanes()
    }
    #[inline(always)]
    fn rhs_lanes(&self, x: &[Lanes], v: &Lanes, dx: &mut [Lanes]) {
        (**self).rhs_lanes(x, v, dx);
    }
    #[inline(always)]
    fn envelope_holds_lanes(&self, x: &[Lanes]) -> bool {
        (**self).envelope_holds_lanes(x)
    }
    #[inline(always)]
    fn output_derivatives_and_normal_form_lanes(
        &self,
        x: &[Lanes],
        out: &mut [Lanes],
    ) -> (Lanes, Lanes) {
        (**self).output_derivatives_and_normal_form_lanes(x, out)
    }
}

/// Whether every entry of every lane of `x` is finite: [`all_finite`] in lanes, one vector
/// multiply and add per entry.
#[inline(always)]
pub fn all_finite_lanes(x: &[Lanes]) -> bool {
    let zero = V4::splat(0.0);
    // A plain loop: as `Iterator::fold` it stayed an out-of-line call (about 50 instructions
    // per call, twice per sample for the paper's two lane groups).
    let mut acc = zero;
    for &v in x {
        acc = acc + V4::new(v) * zero;
    }
    let s = acc.to_array();
    (s[0] == 0.0) & (s[1] == 0.0) & (s[2] == 0.0) & (s[3] == 0.0)
}

/// Whether every entry of `x` is finite, without a branch per entry: `v · 0` is `±0` for a
/// finite `v` and NaN for an infinite or NaN one, and a sum with a NaN in it is NaN. (The
/// runner checks every state and output row at every sample; this is about a third of the
/// instructions of a scan that stops at the first non-finite entry.)
#[inline]
pub fn all_finite(x: &[f64]) -> bool {
    x.iter().fold(0.0, |acc, &v| acc + v * 0.0) == 0.0
}

/// Report the first non-finite entry of `x`, if any (the default envelope).
#[inline]
pub fn first_non_finite(x: &[f64]) -> Option<EnvelopeViolation> {
    if all_finite(x) {
        return None;
    }
    x.iter()
        .position(|v| !v.is_finite())
        .map(|index| EnvelopeViolation {
            index,
            quantity: Cow::Owned(format!("x[{index}]")),
            value: x[index],
            limit: Limit::Finite,
        })
}

/// Which bound a state entry crossed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    /// The value is NaN or infinite.
    Finite,
    /// The value is below (or, for an open bound, at) this minimum.
    Min(f64),
    /// The value is above this maximum.
    Max(f64),
    /// The absolute value is above this bound.
    AbsMax(f64),
}

/// A state entry outside the plant's valid region, as reported by
/// [`Plant::envelope_violation`].
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeViolation {
    /// Index of the state entry.
    pub index: usize,
    /// What the entry is, for messages (`"rotor speed z3 (rad/s)"`).
    pub quantity: Cow<'static, str>,
    /// The offending value.
    pub value: f64,
    /// The bound it crossed.
    pub limit: Limit,
}

impl fmt::Display for EnvelopeViolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (q, v) = (&self.quantity, self.value);
        match self.limit {
            Limit::Finite => write!(f, "{q} is not finite ({v})"),
            Limit::Min(m) => write!(f, "{q} = {v} is below its minimum {m}"),
            Limit::Max(m) => write!(f, "{q} = {v} is above its maximum {m}"),
            Limit::AbsMax(m) => write!(f, "|{q}| = {} exceeds its bound {m}", v.abs()),
        }
    }
}

impl std::error::Error for EnvelopeViolation {}

#[cfg(test)]
mod tests {
    use super::{all_finite, first_non_finite};

    /// The branch-free test agrees with `f64::is_finite` entry by entry, at the extremes of
    /// the finite range and with a non-finite value in every position.
    #[test]
    fn all_finite_agrees_with_is_finite() {
        let finite = [
            0.0,
            -0.0,
            1.5,
            -f64::MAX,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
        ];
        assert!(all_finite(&finite) && all_finite(&[]));
        assert!(first_non_finite(&finite).is_none());
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for at in 0..finite.len() {
                let mut x = finite;
                x[at] = bad;
                assert!(!all_finite(&x), "{bad} at {at}");
                assert_eq!(first_non_finite(&x).map(|v| v.index), Some(at));
            }
        }
        // Infinities of both signs do not cancel.
        assert!(!all_finite(&[f64::INFINITY, f64::NEG_INFINITY]));
    }
}
