//! # synctrack-control
//!
//! Per-agent control laws for synchronized tracking.
//!
//! (Tour to be completed by the control issue.)
#![warn(missing_docs)]

/// What one agent sees at a sample instant. Slices are borrowed from the runner's buffers.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Sample time t_k (s).
    pub t: f64,
    /// Own output derivatives `x_i = (y, y', …, y^(ρ-1))`, length ρ.
    pub x: &'a [f64],
    /// Own internal state η_i.
    pub eta: &'a [f64],
    /// Neighbours' weighted averages `(y_ir, y_ir', …, y_ir^(ρ))`, length ρ + 1.
    /// For the full-information baseline the runner passes the leader's `(y_d, …, y_d^(ρ))`.
    pub reference: &'a [f64],
}

/// What the law reports about the sample it just computed (recorded before adaptation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Input to apply over the coming period (after saturation).
    pub u: f64,
    /// Filtered tracking error s_i.
    pub s: f64,
    /// Euclidean norm of the NN weights θ̂_i (before this sample's adaptation).
    pub theta_norm: f64,
    /// Bound estimate φ̂_i (before this sample's adaptation).
    pub phi_hat: f64,
    /// Whether `u` hit the saturation.
    pub saturated: bool,
}

/// A per-agent sampled-data control law with its own adaptive state.
///
/// Contract (the runner relies on it; add defaulted methods freely, do not change these
/// signatures). No I/O, no allocation in `control`/`adapt`.
pub trait ControlLaw: Send {
    /// Relative degree ρ the law is built for.
    fn relative_degree(&self) -> usize;
    /// Compute the input from the observation. Keeps what `adapt` needs (ψ, s).
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput;
    /// Perform the sampled adaptation step over period `dt`, using the quantities stored by
    /// the last [`ControlLaw::control`] call.
    fn adapt(&mut self, dt: f64);
}
