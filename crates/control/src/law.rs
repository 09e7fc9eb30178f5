//! The per-agent control-law contract: what an agent sees, what it returns.

use crate::ControlError;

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
///
/// A law's own quantities (for the paper's law ‖θ̂‖ and φ̂) are not here: they are its named
/// diagnostics ([`ControlLaw::diagnostic_names`], [`ControlLaw::diagnostics`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ControlOutput {
    /// Input to apply over the coming period (after saturation).
    pub u: f64,
    /// Filtered tracking error s_i (or the law's own scalar tracking error).
    pub s: f64,
    /// Whether `u` hit the saturation.
    pub saturated: bool,
}

/// The plant's normal form `y^(ρ) = b(x) + g(x)·u` evaluated at an agent's own state at the
/// sample instant: the model values the runner hands to a law that asks for them
/// ([`ControlLaw::uses_model`]) through [`ControlLaw::control_with_model`], and to no other.
///
/// These are oracle values (the true plant's, at the true state, before measurement noise):
/// a law that uses them knows the model exactly. The `feedback_linearising` law does, as the
/// bound on what any law can do with the neighbours' information.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelValues {
    /// `b(x)`: `y^(ρ)` with zero input.
    pub b: f64,
    /// `g(x)`: the input gain of `y^(ρ)`.
    pub g: f64,
}

/// Which signal the runner passes as [`Observation::reference`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReferenceMode {
    /// The weighted average of the neighbours' output derivatives, `y_ir^(m) = Σ_j a_ij y_j^(m)`
    /// (the paper's (5)); the leader counts as neighbour 0 for the agents that hear it.
    #[default]
    Neighbours,
    /// The leader's own `(y_d, …, y_d^(ρ))`, for every agent (full-information baseline).
    Leader,
}

/// A per-agent sampled-data control law with its own adaptive state.
///
/// Contract (the runner relies on it; add defaulted methods freely, do not change these
/// signatures). No I/O, no allocation in `control`/`adapt`/`diagnostics`.
///
/// Per sample the runner calls [`ControlLaw::control`], then [`ControlLaw::diagnostics`],
/// records both, applies `u` over the period, then calls [`ControlLaw::adapt`] with the
/// period. Everything else is defaulted: which reference the law wants, the internal
/// dimension it checks, its saturation, its named diagnostics, its adaptive state (for
/// checkpoints and tests; laws without one keep the defaults) and whether it is given the
/// plant's model ([`ControlLaw::uses_model`]: then the runner calls
/// [`ControlLaw::control_with_model`] instead of [`ControlLaw::control`]).
///
/// # Example: a fixed-gain law on the filtered error
///
/// ```
/// use synctrack_control::{ControlLaw, ControlOutput, Observation};
///
/// /// `u = −k (λ z̄_1 + z̄_2)` for relative degree 2; nothing to adapt.
/// struct Pd {
///     lambda: f64,
///     k: f64,
/// }
///
/// impl ControlLaw for Pd {
///     fn relative_degree(&self) -> usize {
///         2
///     }
///     fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
///         let s = self.lambda * (obs.x[0] - obs.reference[0]) + (obs.x[1] - obs.reference[1]);
///         ControlOutput { u: -self.k * s, s, ..ControlOutput::default() }
///     }
///     fn adapt(&mut self, _dt: f64) {}
/// }
///
/// let mut law = Pd { lambda: 2.0, k: 3.0 };
/// let obs = Observation { t: 0.0, x: &[1.0, 0.5], eta: &[], reference: &[0.0, 0.0, 0.0] };
/// let out = law.control(&obs);
/// assert_eq!((out.s, out.u), (2.5, -7.5));
/// law.adapt(1e-3);
/// // Defaults: neighbours' reference, no saturation, no diagnostics, no adaptive state.
/// assert_eq!(law.reference_mode(), synctrack_control::ReferenceMode::Neighbours);
/// assert_eq!(law.input_limit(), None);
/// assert!(law.diagnostic_names().is_empty());
/// assert!(law.adaptive_state().is_empty());
/// assert!(law.set_adaptive_state(&[]).is_err());
/// // No model: the runner calls `control`, and the model-taking variant ignores the model.
/// assert!(!law.uses_model());
/// let model = synctrack_control::ModelValues { b: 1.0, g: 2.0 };
/// assert_eq!(law.control_with_model(&obs, model), out);
/// ```
pub trait ControlLaw: Send {
    /// Relative degree ρ the law is built for.
    fn relative_degree(&self) -> usize;
    /// Compute the input from the observation. Keeps what `adapt` needs (ψ, s).
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput;
    /// Perform the sampled adaptation step over period `dt`, using the quantities stored by
    /// the last [`ControlLaw::control`] call.
    fn adapt(&mut self, dt: f64);

    /// One sample of a law that does not use the model, but the last: [`ControlLaw::control`],
    /// then [`ControlLaw::diagnostics`] into `diagnostics`, then [`ControlLaw::adapt`] over
    /// `dt`. The runner calls this instead of the three. The default makes the three calls;
    /// a law may override it to do them in fewer passes over its state ([`crate::SyncLaw`]
    /// updates θ̂ in the pass that forms θ̂ᵀψ), provided the output, the diagnostics and the
    /// state after it are exactly those of the three calls.
    #[inline]
    fn control_and_adapt(
        &mut self,
        obs: &Observation<'_>,
        dt: f64,
        diagnostics: &mut [f64],
    ) -> ControlOutput {
        let out = self.control(obs);
        self.diagnostics(diagnostics);
        self.adapt(dt);
        out
    }

    /// Which signal the runner must pass as [`Observation::reference`] (default: neighbours).
    /// Every agent of a team must ask for the same one.
    fn reference_mode(&self) -> ReferenceMode {
        ReferenceMode::Neighbours
    }
    /// Dimension of the internal state η the law expects, if it checks one (the runner
    /// refuses a plant with another).
    fn internal_dim(&self) -> Option<usize> {
        None
    }
    /// The saturation limit of `u`, if any (for plots and saturation statistics).
    fn input_limit(&self) -> Option<f64> {
        None
    }
    /// Names of the per-agent quantities the law publishes at each sample (default none).
    /// They become trace.csv columns `NAME_i`, `summary.adaptation.max_NAME` and figure
    /// panels. Names are lower-case identifiers (`[a-z][a-z0-9_]*`) other than the
    /// runner's own columns (`t`, `y_d`, `y`, `u`, `s`, `eta…`). Called once, before the run.
    fn diagnostic_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// The diagnostics of the last [`ControlLaw::control`] call (before adaptation), one
    /// value per name into `out` (`out.len() == diagnostic_names().len()`). Called once per
    /// agent and sample: allocate nothing.
    fn diagnostics(&self, out: &mut [f64]) {
        let _ = out;
    }
    /// The current adaptive state, flattened (empty for laws without one). For the paper's
    /// law: θ̂ followed by φ̂.
    fn adaptive_state(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Overwrite the adaptive state (initial conditions, checkpoints, tests) with a vector of
    /// the layout of [`ControlLaw::adaptive_state`]. Default: unsupported.
    fn set_adaptive_state(&mut self, state: &[f64]) -> Result<(), ControlError> {
        let _ = state;
        Err(ControlError::Unsupported("set_adaptive_state"))
    }
    /// Whether the law needs the plant's model values at each sample (default `false`). When
    /// it does, the runner evaluates the agent's normal form at its state and calls
    /// [`ControlLaw::control_with_model`] instead of [`ControlLaw::control`]; for every
    /// other law it evaluates nothing extra and never passes them. Every agent of a team must
    /// answer alike. Called once, before the run.
    fn uses_model(&self) -> bool {
        false
    }
    /// [`ControlLaw::control`] with the plant's model values at the agent's state, called by
    /// the runner instead of `control` for a law whose [`ControlLaw::uses_model`] is `true`.
    /// The default ignores the model and calls `control`.
    fn control_with_model(&mut self, obs: &Observation<'_>, model: ModelValues) -> ControlOutput {
        let _ = model;
        self.control(obs)
    }
    /// A cache hint, with no effect on any value: the runner calls it for the next agent of
    /// a block while the current one computes, so that the memory this law's next sample
    /// reads is on its way. Worth overriding (with [`synctrack_nn::prefetch`]) for a law
    /// whose per-agent state is more than a few cache lines, such as the paper's θ̂; large
    /// teams then pay less for state that no longer fits in cache (docs/performance.md).
    /// The default does nothing.
    #[inline]
    fn prefetch(&self) {}
}

impl<L: ControlLaw + ?Sized> ControlLaw for Box<L> {
    fn relative_degree(&self) -> usize {
        (**self).relative_degree()
    }
    #[inline]
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
        (**self).control(obs)
    }
    #[inline]
    fn adapt(&mut self, dt: f64) {
        (**self).adapt(dt);
    }
    #[inline]
    fn control_and_adapt(
        &mut self,
        obs: &Observation<'_>,
        dt: f64,
        diagnostics: &mut [f64],
    ) -> ControlOutput {
        (**self).control_and_adapt(obs, dt, diagnostics)
    }
    fn reference_mode(&self) -> ReferenceMode {
        (**self).reference_mode()
    }
    fn internal_dim(&self) -> Option<usize> {
        (**self).internal_dim()
    }
    fn input_limit(&self) -> Option<f64> {
        (**self).input_limit()
    }
    fn diagnostic_names(&self) -> Vec<String> {
        (**self).diagnostic_names()
    }
    #[inline]
    fn diagnostics(&self, out: &mut [f64]) {
        (**self).diagnostics(out);
    }
    fn adaptive_state(&self) -> Vec<f64> {
        (**self).adaptive_state()
    }
    fn set_adaptive_state(&mut self, state: &[f64]) -> Result<(), ControlError> {
        (**self).set_adaptive_state(state)
    }
    fn uses_model(&self) -> bool {
        (**self).uses_model()
    }
    #[inline]
    fn control_with_model(&mut self, obs: &Observation<'_>, model: ModelValues) -> ControlOutput {
        (**self).control_with_model(obs, model)
    }
    #[inline]
    fn prefetch(&self) {
        (**self).prefetch();
    }
}
