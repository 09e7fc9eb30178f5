//! Observers of a run (argmin's executor/observer pattern): the runner calls each observer
//! once per sample with a read-only [`Sample`]; recording, metrics and progress reporting
//! are observers, so the hot loop does no I/O and knows nothing about files.
//!
//! Observers are `dyn` (one call per sample, not per agent); the values they see are those of
//! the sample after the inputs are computed and before adaptation.

use crate::trace::Trace;

/// One follower's values at a sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSample<'a> {
    /// Output y_i (the true plant output, not the noisy measurement).
    pub y: f64,
    /// Applied input u_i.
    pub u: f64,
    /// Filtered error s_i.
    pub s: f64,
    /// Whether u_i hit the saturation.
    pub saturated: bool,
    /// The internal state η_i (noise-free; empty for a plant without one).
    pub eta: &'a [f64],
    /// The law's diagnostics before this sample's adaptation, in the order of
    /// [`Sample::diagnostic_names`] (for the paper's law ‖θ̂_i‖ and φ̂_i).
    pub diagnostics: &'a [f64],
}

impl AgentSample<'_> {
    /// The first component of η, NaN when the plant has none.
    pub fn eta1(&self) -> f64 {
        self.eta.first().copied().unwrap_or(f64::NAN)
    }
}

/// Per-block output buffers (structure of arrays). `y` and `eta` are double-buffered by
/// sample parity: the pass of sample k reads index `k % 2` and writes `(k + 1) % 2`.
#[derive(Debug, Clone)]
pub(crate) struct BlockOutputs {
    pub start: usize,
    pub len: usize,
    pub eta_dim: usize,
    pub diag_dim: usize,
    pub y: [Vec<f64>; 2],
    pub eta: [Vec<f64>; 2],
    pub u: Vec<f64>,
    pub s: Vec<f64>,
    /// `len × diag_dim`, agent j at `diag[j·diag_dim..]`.
    pub diag: Vec<f64>,
    pub saturated: Vec<bool>,
}

impl BlockOutputs {
    pub fn new(start: usize, len: usize, eta_dim: usize, diag_dim: usize) -> Self {
        let z = || vec![0.0; len];
        let ze = || vec![0.0; len * eta_dim];
        Self {
            start,
            len,
            eta_dim,
            diag_dim,
            y: [z(), z()],
            eta: [ze(), ze()],
            u: z(),
            s: z(),
            diag: vec![0.0; len * diag_dim],
            saturated: vec![false; len],
        }
    }

    #[inline]
    fn sample(&self, parity: usize, j: usize) -> AgentSample<'_> {
        let (ne, nd) = (self.eta_dim, self.diag_dim);
        AgentSample {
            y: self.y[parity][j],
            u: self.u[j],
            s: self.s[j],
            saturated: self.saturated[j],
            eta: &self.eta[parity][j * ne..(j + 1) * ne],
            diagnostics: &self.diag[j * nd..(j + 1) * nd],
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
    /// Names of the law's diagnostics ([`AgentSample::diagnostics`]).
    pub diagnostic_names: &'a [String],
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
    pub fn agent(&self, i: usize) -> AgentSample<'a> {
        let b = &self.blocks[i / self.chunk];
        b.sample((self.k % 2) as usize, i - b.start)
    }
    /// All followers in order 1..=N.
    pub fn agents(&self) -> impl Iterator<Item = AgentSample<'a>> + 'a {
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

    /// Asked after every sample, once all observers have seen it: `true` stops the run
    /// there with [`SimError::Interrupted`](crate::SimError::Interrupted) (a Ctrl-C from
    /// the Python bindings, say). Default: never.
    fn stop_requested(&self) -> bool {
        false
    }
}

/// Stops a run as soon as `flag` is set (from another thread, or a signal handler's flag).
///
/// ```
/// use std::sync::atomic::{AtomicBool, Ordering};
/// use synctrack_sim::observe::StopFlag;
/// use synctrack_sim::SimError;
/// use synctrack_sim::scenario::Scenario;
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.json");
/// let scenario = Scenario::load(std::path::Path::new(path)).unwrap();
/// let flag = AtomicBool::new(true); // already set: stops after the first sample
/// let err = scenario.run(&mut [&mut StopFlag(&flag)]).unwrap_err();
/// assert!(matches!(err, SimError::Interrupted { k: 0, .. }));
/// # let _ = Ordering::Relaxed;
/// ```
#[derive(Debug, Clone, Copy)]
pub struct StopFlag<'a>(pub &'a std::sync::atomic::AtomicBool);

impl Observer for StopFlag<'_> {
    fn observe(&mut self, _: &Sample<'_>) {}
    fn stop_requested(&self) -> bool {
        self.0.load(std::sync::atomic::Ordering::Relaxed)
    }
}

/// Records every `every`-th sample (k = 0, every, 2·every, …) of the chosen followers.
#[derive(Debug, Clone)]
pub struct TraceRecorder {
    every: Decimation,
    agents: Vec<usize>,
    trace: Trace,
}

/// "Every `every`-th sample, from k = 0": the one decimation rule of the trace and the
/// metrics, so both see the same instants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decimation(u64);

impl Decimation {
    /// Every `every`-th sample; `every` = 0 is read as 1.
    pub fn new(every: u64) -> Self {
        Self(every.max(1))
    }
    /// The stride.
    pub fn every(self) -> u64 {
        self.0
    }
    /// Whether sample `k` is kept.
    #[inline]
    pub fn keeps(self, k: u64) -> bool {
        k.is_multiple_of(self.0)
    }
}

impl TraceRecorder {
    /// Record followers `agents` (1-based ids) every `every` samples (0 is read as 1), with
    /// `internal_dim` components of η and the law's `diagnostic_names`. Errors when an id is
    /// 0 or above `followers`, or the ids are not strictly increasing.
    pub fn new(
        every: u64,
        agents: Vec<usize>,
        followers: usize,
        internal_dim: usize,
        diagnostic_names: Vec<String>,
    ) -> Result<Self, String> {
        if agents.is_empty()
            || agents.iter().any(|&i| i == 0 || i > followers)
            || agents.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(format!(
                "recorded followers must be strictly increasing ids in 1..={followers}, got {agents:?}"
            ));
        }
        let trace = Trace::with_layout(agents.clone(), internal_dim, diagnostic_names);
        Ok(Self {
            every: Decimation::new(every),
            agents,
            trace,
        })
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
        if !self.every.keeps(s.k) {
            return;
        }
        self.trace.t.push(s.t);
        self.trace.y_d.push(s.y_d());
        for (series, &id) in self.trace.agents.iter_mut().zip(&self.agents) {
            let a = s.agent(id - 1);
            series.y.push(a.y);
            series.u.push(a.u);
            series.s.push(a.s);
            for (col, &v) in series.diagnostics.iter_mut().zip(a.diagnostics) {
                col.push(v);
            }
            for (col, &v) in series.eta.iter_mut().zip(a.eta) {
                col.push(v);
            }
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
