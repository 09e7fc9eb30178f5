//! # synctrack-plant
//!
//! SISO plants in the normal form (1) of Cui, Ge and Ren:
//! `x_j' = x_{j+1}`, `x_ρ' = b(x) + g(x)(u + d)`, `η' = q(x, η)`, `y = x_1`.
//!
//! (Tour to be completed by the plant issue.)
#![warn(missing_docs)]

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
}
