//! # synctrack-nn
//!
//! Linearly parameterised approximators `f(Z) ≈ θᵀ ψ(Z)`.
//!
//! (Tour to be completed by the NN issue.)
#![warn(missing_docs)]

/// A linearly parameterised approximator: a basis `ψ: R^n → R^l`.
///
/// Contract (the control laws rely on it; add defaulted methods freely, do not change these
/// signatures). The hot path [`Approximator::basis`] must not allocate.
pub trait Approximator: Send + Sync {
    /// Input dimension n.
    fn input_dim(&self) -> usize;
    /// Number of basis functions l.
    fn num_basis(&self) -> usize;
    /// Evaluate `psi[k] = ψ_k(z)`; `z.len() == input_dim()`, `psi.len() == num_basis()`.
    fn basis(&self, z: &[f64], psi: &mut [f64]);
}
