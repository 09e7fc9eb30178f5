//! Automatic normal form: from `ẋ = f(x) + g(x) u`, `y = h(x)` to ρ, `y … y^(ρ-1)`, b and g.
//!
//! The user writes f, g and h once, generic over a num-dual number type
//! ([`ControlAffineSystem`]); [`AutoNormalForm`] computes the Lie derivatives
//! `L_f^k h`, `L_g L_f^k h` exactly (to rounding) with nested dual numbers (see the
//! `nested` module) and implements [`Plant`], so a new plant can be simulated with no hand
//! derivation.

mod nested;

use std::borrow::Cow;

pub use nested::MAX_DEPTH;
use nested::{Field, descend, last_bits};
use num_dual::DualNum;

use crate::error::{PlantError, invalid};
use crate::plant::{EnvelopeViolation, Plant, first_non_finite};

/// A control-affine SISO system `ẋ = f(x) + g(x) u`, `y = h(x)`, written once for every
/// number type `D` (plain `f64` and the nested dual numbers of [`AutoNormalForm`]).
///
/// Use the operations of [`num_dual::DualNum`] (`sin`, `sqrt`, `powi`, `+ f64`, `* f64`,
/// `D::from(c)` for a constant) and nothing that drops the derivative parts (no `.re()`).
///
/// ```
/// use num_dual::DualNum;
/// use synctrack_plant::{AutoNormalForm, ControlAffineSystem, Plant};
///
/// /// A pendulum with torque input: q'' = -a sin q + k u, y = q.
/// struct Pendulum { a: f64, k: f64 }
///
/// impl ControlAffineSystem for Pendulum {
///     fn state_dim(&self) -> usize { 2 }
///     fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
///         f[0] = x[1];
///         f[1] = x[0].sin() * (-self.a);
///     }
///     fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D], g: &mut [D]) {
///         g[0] = D::from(0.0);
///         g[1] = D::from(self.k);
///     }
///     fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D { x[0] }
/// }
///
/// let plant: AutoNormalForm<Pendulum> =
///     AutoNormalForm::new(Pendulum { a: 9.81, k: 2.0 }, &[0.3, 0.1]).unwrap();
/// assert_eq!(plant.relative_degree(), 2);
/// let (b, g) = plant.normal_form(&[0.3, 0.1]);
/// assert!((b + 9.81 * 0.3f64.sin()).abs() < 1e-14);
/// assert_eq!(g, 2.0);
/// ```
pub trait ControlAffineSystem: Send + Sync {
    /// Dimension n of the state.
    fn state_dim(&self) -> usize;
    /// The drift `f(x)`; `x.len() == f.len() == state_dim()`.
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]);
    /// The input field `g(x)`; `x.len() == g.len() == state_dim()`.
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], g: &mut [D]);
    /// The output `h(x)`.
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D;
    /// Dimension of the internal state the system exposes (at most `n - ρ`). Default 0.
    fn internal_dim(&self) -> usize {
        0
    }
    /// The internal (zero-dynamics) coordinates η at `x`. Default: nothing.
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        let _ = (x, eta);
    }
    /// Where the model is valid; see [`Plant::envelope_violation`]. Default: finite entries.
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        first_non_finite(x)
    }
    /// Name of state entry `index` for messages. Default `x[index]`.
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        Cow::Owned(format!("x[{index}]"))
    }
}

/// Relative tolerance below which `L_g L_f^k h` counts as zero, relative to the largest
/// `|L_g L_f^j h|` at the same state.
pub const DEFAULT_ZERO_TOLERANCE: f64 = 1e-10;

/// A [`Plant`] whose normal form is computed from a [`ControlAffineSystem`] by automatic
/// differentiation. `CAP` is the largest state dimension the stack buffers hold.
#[derive(Debug, Clone)]
pub struct AutoNormalForm<S, const CAP: usize = 8> {
    sys: S,
    n: usize,
    rho: usize,
    direction: f64,
    zero_tol: f64,
}

/// `L_g L_f^k h (x)` for `k = 0 .. min(n, MAX_DEPTH) - 1` into `out` (which has that length).
fn input_gains<S: ControlAffineSystem + ?Sized, const CAP: usize>(
    sys: &S,
    n: usize,
    x: &[f64],
    out: &mut [f64],
) {
    let m = out.len();
    let mut dirs = [Field::Drift; MAX_DEPTH];
    dirs[0] = Field::Input;
    let mut masks = [0u32; MAX_DEPTH];
    for (j, mask) in masks.iter_mut().enumerate().take(m) {
        *mask = 1 | last_bits(j, m);
    }
    let mut x0 = [0.0; CAP];
    x0[..n].copy_from_slice(&x[..n]);
    descend::<S, f64, CAP>(sys, n, &x0, &dirs[..m], &masks[..m], out);
}

/// The relative degree of `sys` at `x`: the smallest ρ with `L_g L_f^(ρ-1) h (x) ≠ 0`
/// (relative to `zero_tol` times the largest such gain), together with that gain.
pub fn relative_degree_at<S: ControlAffineSystem + ?Sized, const CAP: usize>(
    sys: &S,
    x: &[f64],
    zero_tol: f64,
) -> Result<(usize, f64), PlantError> {
    let n = sys.state_dim();
    if n == 0 || n > CAP {
        return Err(invalid(
            "state_dim",
            format!("must be in 1..={CAP} (the buffer capacity), got {n}"),
        ));
    }
    if x.len() != n {
        return Err(PlantError::DimensionMismatch {
            what: "state",
            expected: n,
            found: x.len(),
        });
    }
    let m = n.min(MAX_DEPTH);
    let mut gains = [0.0; MAX_DEPTH];
    input_gains::<S, CAP>(sys, n, x, &mut gains[..m]);
    let scale = gains[..m].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let not_found = || PlantError::RelativeDegreeNotFound {
        max_checked: m,
        state: x.to_vec(),
    };
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(not_found());
    }
    gains[..m]
        .iter()
        .position(|v| v.abs() > zero_tol * scale)
        .map(|k| (k + 1, gains[k]))
        .ok_or_else(not_found)
}

impl<S: ControlAffineSystem, const CAP: usize> AutoNormalForm<S, CAP> {
    /// Build the plant, computing the relative degree and the control direction at the
    /// reference state `x0` with [`DEFAULT_ZERO_TOLERANCE`].
    pub fn new(sys: S, x0: &[f64]) -> Result<Self, PlantError> {
        Self::with_tolerance(sys, x0, DEFAULT_ZERO_TOLERANCE)
    }

    /// As [`AutoNormalForm::new`] with an explicit zero tolerance (relative, see
    /// [`relative_degree_at`]).
    pub fn with_tolerance(sys: S, x0: &[f64], zero_tol: f64) -> Result<Self, PlantError> {
        if !(zero_tol.is_finite() && (0.0..1.0).contains(&zero_tol)) {
            return Err(invalid(
                "zero_tol",
                format!("must be in [0, 1), got {zero_tol}"),
            ));
        }
        let (rho, gain) = relative_degree_at::<S, CAP>(&sys, x0, zero_tol)?;
        let n = sys.state_dim();
        if sys.internal_dim() > n - rho {
            return Err(invalid(
                "internal_dim",
                format!(
                    "must be at most n - ρ = {} (got {})",
                    n - rho,
                    sys.internal_dim()
                ),
            ));
        }
        Ok(Self {
            sys,
            n,
            rho,
            direction: gain.signum(),
            zero_tol,
        })
    }

    /// Check that every sample state has the same relative degree and the same sign of g as
    /// the reference state; errors name the first sample that disagrees.
    pub fn verified_over<I, X>(self, samples: I) -> Result<Self, PlantError>
    where
        I: IntoIterator<Item = X>,
        X: AsRef<[f64]>,
    {
        for (sample, x) in samples.into_iter().enumerate() {
            let x = x.as_ref();
            let (found, gain) = relative_degree_at::<S, CAP>(&self.sys, x, self.zero_tol)?;
            if found != self.rho {
                return Err(PlantError::RelativeDegreeMismatch {
                    expected: self.rho,
                    found,
                    sample,
                    state: x.to_vec(),
                });
            }
            if gain.signum() != self.direction {
                return Err(PlantError::ControlDirectionChanges {
                    reference_sign: self.direction,
                    sample,
                    state: x.to_vec(),
                });
            }
        }
        Ok(self)
    }

    /// The underlying system.
    pub fn system(&self) -> &S {
        &self.sys
    }

    /// `y, y', …, y^(ρ)` along the drift (`y^(ρ)` is b) into `out` (length ρ + 1).
    #[inline]
    pub fn lie_derivatives(&self, x: &[f64], out: &mut [f64]) {
        let mut masks = [0u32; MAX_DEPTH + 1];
        for (j, m) in masks.iter_mut().enumerate().take(self.rho + 1) {
            *m = last_bits(j, self.rho);
        }
        self.chain(x, Field::Drift, self.rho, &masks[..=self.rho], out);
    }

    /// Run a chain of `len` steps whose first step follows `first` and the rest the drift.
    #[inline]
    fn chain(&self, x: &[f64], first: Field, len: usize, masks: &[u32], out: &mut [f64]) {
        let mut dirs = [Field::Drift; MAX_DEPTH];
        if len > 0 {
            dirs[0] = first;
        }
        let mut x0 = [0.0; CAP];
        x0[..self.n].copy_from_slice(&x[..self.n]);
        descend::<S, f64, CAP>(&self.sys, self.n, &x0, &dirs[..len], masks, out);
    }
}

impl<S: ControlAffineSystem, const CAP: usize> Plant for AutoNormalForm<S, CAP> {
    fn state_dim(&self) -> usize {
        self.n
    }
    fn relative_degree(&self) -> usize {
        self.rho
    }
    fn internal_dim(&self) -> usize {
        self.sys.internal_dim()
    }
    #[inline]
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        let n = self.n;
        let mut g = [0.0; CAP];
        self.sys.drift(&x[..n], &mut dx[..n]);
        self.sys.input_field(&x[..n], &mut g[..n]);
        for (d, gi) in dx[..n].iter_mut().zip(&g[..n]) {
            *d += gi * v;
        }
    }
    #[inline]
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        let len = self.rho - 1;
        let mut masks = [0u32; MAX_DEPTH];
        for (j, m) in masks.iter_mut().enumerate().take(self.rho) {
            *m = last_bits(j, len);
        }
        self.chain(
            x,
            Field::Drift,
            len,
            &masks[..self.rho],
            &mut out[..self.rho],
        );
    }
    #[inline]
    fn normal_form(&self, x: &[f64]) -> (f64, f64) {
        let all = last_bits(self.rho, self.rho);
        let (mut b, mut g) = ([0.0], [0.0]);
        self.chain(x, Field::Drift, self.rho, &[all], &mut b);
        self.chain(x, Field::Input, self.rho, &[all], &mut g);
        (b[0], g[0])
    }
    fn internal_state(&self, x: &[f64], eta: &mut [f64]) {
        self.sys.internal_state(x, eta);
    }
    fn control_direction(&self) -> f64 {
        self.direction
    }
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        self.sys.envelope_violation(x)
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        self.sys.state_label(index)
    }
}
