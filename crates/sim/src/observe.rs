//! Observers of a run (argmin's executor/observer pattern): the runner calls each observer
//! once per sample with a read-only [`Sample`]; recording, metrics and progress reporting
//! are observers, so the hot loop does no I/O and knows nothing about files.
//!
//! Observers are `dyn` (one call per sample, not per agent); the values they see are those of
//! the sample after the inputs are computed and before adaptation.

use crate::trace::Trace;

/// One follower's values at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSample {
    /// Output y_i (the true plant output, not the noisy measurement).
    pub y: f64,
    /// Applied input u_i.
    pub u: f64,
    /// Filtered error s_i.
    pub s: f64,
    /// ‖θ̂_i‖ before this sample's adaptation.
    pub theta_norm: f64,
    /// φ̂_i before this sample's adaptation.
    pub phi_hat: f64,
    /// First component of the internal state η_i.
    pub eta: f64,
    /// Whether u_i hit the saturation.
    pub saturated: bool,
}

/// Per-block output buffers (structure of arrays). `y` and `eta` are double-buffered by
/// sample parity: the pass of sample k reads index `k % 2` and writes `(k + 1) % 2`.
#[derive(Debug, Clone)]
pub(crate) struct BlockOutputs {
    pub start: usize,
    pub len: usize,
    pub eta_dim: usize,
    pub y: [Vec<f64>; 2],
    pub eta: [Vec<f64>; 2],
    pub u: Vec<f64>,
    pub s: Vec<f64>,
    pub theta_norm: Vec<f64>,
    pub phi_hat: Vec<f64>,
    pub saturated: Vec<bool>,
}

impl BlockOutputs {
    pub fn new(start: usize, len: usize, eta_dim: usize) -> Self {
        let z = || vec![0.0; len];
        let ze = || vec![0.0; len * eta_dim];
        Self {
            start,
            len,
            eta_dim,
            y: [z(), z()],
            eta: [ze(), ze()],
            u: z(),
            s: z(),
            theta_norm: z(),
            phi_hat: z(),
            saturated: vec![false; len],
        }
    }

    #[inline]
    fn sample(&self, parity: usize, j: usize) -> AgentSample {
        AgentSample {
            y: self.y[parity][j],
            u: self.u[j],
            s: self.s[j],
            theta_norm: self.theta_norm[j],
            phi_hat: self.phi_hat[j],
            eta: if self.eta_dim > 0 {
                self.eta[parity][j * self.eta_dim]
            } else {
                f64::NAN
            },
            saturated: self.saturated[j],
        }
    }
}

/// What observers see at sample `k`.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Sample index.
    pub k: u64,
    /// Sample time `k·T` (s).
    pub t: f64,
    /// The leader's broadcast row `(y_d, …, y_d^(ρ))`.
    pub leader: &'a [f64],
    /// Index of the active topology in the switching schedule.
    pub phase: usize,
    pub(crate) blocks: &'a [BlockOutputs],
    pub(crate) chunk: usize,
    pub(crate) followers: usize,
}

impl<'a> Sample<'a> {
    /// y_d at this sample.
    pub fn y_d(&self) -> f64 {
        self.leader[0]
    }
    /// Number of followers.
    pub fn followers(&self) -> usize {
        self.followers
    }
    /// Follower `i` (0-based).
    #[inline]
    pub fn agent(&self, i: usize) -> AgentSample {
        let b = &self.blocks[i / self.chunk];
        b.sample((self.k % 2) as usize, i - b.start)
    }
    /// All followers in order 1..=N.
    pub fn agents(&self) -> impl Iterator<Item = AgentSample> + 'a {
        let parity = (self.k % 2) as usize;
        self.blocks
            .iter()
            .flat_map(move |b| (0..b.len).map(move |j| b.sample(parity, j)))
    }
}

/// An observer of a run.
///
/// ```
/// use synctrack_sim::observe::{Observer, Sample};
/// /// Counts the samples at which some input is saturated.
/// #[derive(Default)]
/// struct SaturationCounter(u64);
/// impl Observer for SaturationCounter {
///     fn observe(&mut self, sample: &Sample<'_>) {
///         if sample.agents().any(|a| a.saturated) {
///             self.0 += 1;
///         }
///     }
/// }
/// ```
pub trait Observer {
    /// Called once per sample, in order of `k`.
    fn observe(&mut self, sample: &Sample<'_>);
}

/// Records every `every`-th sample (k = 0, every, 2·every, …) of the chosen followers.
#[derive(Debug, Clone)]
pub struct TraceRecorder {
    every: u64,
    agents: Vec<usize>,
    trace: Trace,
}

impl TraceRecorder {
    /// Record followers `agents` (1-based ids, strictly increasing) every `every ≥ 1` samples.
    pub fn new(every: u64, agents: Vec<usize>) -> Self {
        let trace = Trace::with_agent_ids(agents.clone());
        Self {
            every,
            agents,
            trace,
        }
    }
    /// Set the saturation limit carried by the trace (for plots).
    pub fn set_u_limit(&mut self, limit: Option<f64>) {
        self.trace.u_limit = limit;
    }
    /// The trace so far.
    pub fn trace(&self) -> &Trace {
        &self.trace
    }
    /// Take the trace.
    pub fn into_trace(self) -> Trace {
        self.trace
    }
}

impl Observer for TraceRecorder {
    fn observe(&mut self, s: &Sample<'_>) {
        if !s.k.is_multiple_of(self.every) {
            return;
        }
        self.trace.t.push(s.t);
        self.trace.y_d.push(s.y_d());
        for (series, &id) in self.trace.agents.iter_mut().zip(&self.agents) {
            let a = s.agent(id - 1);
            series.y.push(a.y);
            series.u.push(a.u);
            series.s.push(a.s);
            series.theta_norm.push(a.theta_norm);
            series.phi_hat.push(a.phi_hat);
            series.eta.push(a.eta);
        }
    }
}

/// Calls `report(t, k)` every `every` samples (for a progress line; the callback decides
/// whether and how to print).
pub struct Progress<F: FnMut(f64, u64)> {
    every: u64,
    report: F,
}

impl<F: FnMut(f64, u64)> Progress<F> {
    /// A progress observer.
    pub fn new(every: u64, report: F) -> Self {
        Self {
            every: every.max(1),
            report,
        }
    }
}

impl<F: FnMut(f64, u64)> Observer for Progress<F> {
    fn observe(&mut self, s: &Sample<'_>) {
        if s.k.is_multiple_of(self.every) {
            (self.report)(s.t, s.k);
        }
    }
}
