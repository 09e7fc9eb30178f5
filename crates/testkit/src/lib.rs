//! # synctrack-testkit
//!
//! Fixtures with known answers, shared by the test suites of the workspace (a dev-dependency
//! only; never a dependency of a library). Diffsol's `test_models` are the model: each
//! fixture comes with what the answer must be.
//!
//! - [`chain`]: the chain of integrators of `synctrack-plant` as a test plant
//!   ([`chain_plant`]); [`sampled_linear_loop`], the exact sampled closed loop of a pure
//!   chain under a linear state feedback held over each period; and
//!   [`sampled_consensus_loop`], the same for a team of double integrators on a graph under
//!   the paper's no-NN law (the closed form that runs of `scenarios/chain.json` are checked
//!   against).
//! - [`LinearLaw`]: `u = bias + Σ_m gains[m] (y_r^(m) − x_m) + y_r^(ρ)`, which can log what it
//!   saw and publishes the number of `adapt` calls as its diagnostic `adapted`.
//! - [`Parabola`]: the reference `y_d = a + b t + c t²/2` in closed form.
//! - [`json`]: arbitrary JSON documents and field edits for the parsers' proptests.
//! - Teams, graphs and runs: [`double_integrator_team`], [`chain_topology`],
//!   [`random_topology`] (the graph crate's generators), [`run_recorded`], [`bits`].

pub mod chain;
pub mod json;

use std::sync::{Arc, Mutex};

use synctrack_control::{ControlLaw, ControlOutput, Observation, ReferenceMode};
use synctrack_graph::{WeightRange, generate};
use synctrack_plant::ChainOfIntegrators;
use synctrack_sim::comm::{CommModel, Topology};
use synctrack_sim::observe::TraceRecorder;
use synctrack_sim::reference::Reference;
use synctrack_sim::{NoDisturbance, RunConfig, RunStats, Runner, Stopped, Team, Trace};

pub use chain::{chain_plant, sampled_consensus_loop, sampled_linear_loop};

/// What a law saw at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Seen {
    /// Sample time.
    pub t: f64,
    /// Own output derivatives.
    pub x: Vec<f64>,
    /// The reference it was given.
    pub reference: Vec<f64>,
    /// The input it returned.
    pub u: f64,
}

/// A shared log of what a law saw.
pub type Log = Arc<Mutex<Vec<Seen>>>;

/// An empty log.
pub fn new_log() -> Log {
    Arc::new(Mutex::new(Vec::new()))
}

/// `u = bias + Σ_m gains[m]·(y_r^(m) − x_m) + y_r^(ρ)` (a linear tracking law), clipped to
/// `±limit`, logging what it saw. `s` is the first error component; its one diagnostic,
/// `adapted`, counts the `adapt` calls so far (k at sample k).
#[derive(Debug, Clone)]
pub struct LinearLaw {
    /// Relative degree.
    pub rho: usize,
    /// Gains on the errors of y, …, y^(ρ−1).
    pub gains: Vec<f64>,
    /// Constant input added.
    pub bias: f64,
    /// Saturation.
    pub limit: f64,
    /// `adapt` calls so far.
    pub adapted: f64,
    /// Where to log, if anywhere.
    pub log: Option<Log>,
    /// Which reference it asks for (default: the neighbours').
    pub mode: ReferenceMode,
    /// The internal dimension it checks, if any.
    pub internal_dim: Option<usize>,
}

impl LinearLaw {
    /// The law with these gains (ρ = `gains.len()`) and bias, no saturation, no log.
    pub fn new(gains: Vec<f64>, bias: f64) -> Self {
        Self {
            rho: gains.len(),
            gains,
            bias,
            limit: f64::INFINITY,
            adapted: 0.0,
            log: None,
            mode: ReferenceMode::Neighbours,
            internal_dim: None,
        }
    }
    /// The same law, asking for `mode`.
    pub fn with_mode(mut self, mode: ReferenceMode) -> Self {
        self.mode = mode;
        self
    }
    /// The same law, logging into `log`.
    pub fn logged(mut self, log: Log) -> Self {
        self.log = Some(log);
        self
    }
}

impl ControlLaw for LinearLaw {
    fn relative_degree(&self) -> usize {
        self.rho
    }
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
        let mut u = self.bias + obs.reference[self.rho];
        for m in 0..self.rho {
            u += self.gains[m] * (obs.reference[m] - obs.x[m]);
        }
        let saturated = u.abs() > self.limit;
        let u = u.clamp(-self.limit, self.limit);
        if let Some(log) = &self.log {
            log.lock().unwrap().push(Seen {
                t: obs.t,
                x: obs.x.to_vec(),
                reference: obs.reference.to_vec(),
                u,
            });
        }
        ControlOutput {
            u,
            s: obs.x[0] - obs.reference[0],
            saturated,
        }
    }
    fn adapt(&mut self, _dt: f64) {
        self.adapted += 1.0;
    }
    fn reference_mode(&self) -> ReferenceMode {
        self.mode
    }
    fn internal_dim(&self) -> Option<usize> {
        self.internal_dim
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["adapted".into()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        out[0] = self.adapted;
    }
}

/// y_d = a + b t + c t²/2 in closed form (order ρ = 2: out = (y, y', y'')).
#[derive(Debug, Clone, Copy)]
pub struct Parabola(pub f64, pub f64, pub f64);

impl Reference for Parabola {
    fn order(&self) -> usize {
        2
    }
    fn state_dim(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, _z: &[f64], _dz: &mut [f64]) {}
    fn output(&self, t: f64, _z: &[f64], out: &mut [f64]) {
        out[0] = self.0 + self.1 * t + 0.5 * self.2 * t * t;
        out[1] = self.1 + self.2 * t;
        out[2] = self.2;
    }
}

/// The chain graph 0 → 1 → 2 → … → n as a topology.
pub fn chain_topology(n: usize) -> Topology {
    Topology::from_graph(&generate::chain(n).expect("n >= 1"))
}

/// A seeded random sparse graph with a spanning tree (the graph crate's [`generate::random_tree`]
/// with n/2 extra edges, cycles allowed, weights in [1, 3]) as a topology.
pub fn random_topology(n: usize, seed: u64) -> Topology {
    let w = WeightRange { min: 1.0, max: 3.0 };
    let g = generate::random_tree(n, n / 2, false, Some(w), seed).expect("valid generator");
    Topology::from_graph(&g)
}

/// Double-integrator team with the stabilising law u = y_r'' + 4(y_r − y) + 4(y_r' − y').
pub fn double_integrator_team(
    n: usize,
    logs: Option<&[Log]>,
) -> Team<ChainOfIntegrators, LinearLaw> {
    let laws = (0..n)
        .map(|i| {
            let law = LinearLaw::new(vec![4.0, 4.0], 0.0);
            match logs {
                Some(l) => law.logged(l[i].clone()),
                None => law,
            }
        })
        .collect();
    let initial_states = (0..n)
        .map(|i| vec![0.1 * i as f64, -0.05 * i as f64])
        .collect();
    Team {
        plants: vec![chain_plant(2, 1e6); n],
        laws,
        initial_states,
    }
}

/// Run `team` led by the [`Parabola`] `(1, 0.5, 0.2)` and return the recorded trace (every
/// sample, all agents) and the result.
pub fn run_recorded<L: ControlLaw>(
    team: Team<ChainOfIntegrators, L>,
    comm: CommModel,
    cfg: RunConfig,
) -> (Trace, Result<RunStats, Stopped>) {
    let n = team.plants.len();
    let names = team.laws[0].diagnostic_names();
    let mut rec = TraceRecorder::new(1, (1..=n).collect(), n, 0, names).expect("valid ids");
    let runner = Runner::new(
        team,
        Box::new(Parabola(1.0, 0.5, 0.2)),
        vec![],
        comm,
        NoDisturbance,
        cfg,
    )
    .expect("a consistent team");
    let res = runner.run(&mut [&mut rec]);
    (rec.into_trace(), res)
}

/// Every number of a trace as bits, in a fixed order (NaN == NaN here, unlike `==` on f64).
pub fn bits(tr: &Trace) -> Vec<u64> {
    let mut out: Vec<u64> = tr.t.iter().chain(&tr.y_d).map(|v| v.to_bits()).collect();
    for a in &tr.agents {
        let series = [&a.y, &a.u, &a.s]
            .into_iter()
            .chain(&a.diagnostics)
            .chain(&a.eta);
        for s in series {
            out.extend(s.iter().map(|v| v.to_bits()));
        }
    }
    out
}
