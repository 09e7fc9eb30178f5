//! Fixtures with known answers: a chain of integrators, recording laws, analytic references.
#![allow(dead_code)]

use std::sync::{Arc, Mutex};

use synctrack_control::{ControlLaw, ControlOutput, Observation};
use synctrack_plant::{EnvelopeViolation, Limit, Plant, first_non_finite};
use synctrack_sim::comm::{CommModel, Topology};
use synctrack_sim::observe::TraceRecorder;
use synctrack_sim::reference::Reference;
use synctrack_sim::{NoDisturbance, RunConfig, Runner, Team};

/// y^(ρ) = u: state (y, …, y^(ρ−1)), b = 0, g = 1, no internal dynamics; the envelope is
/// |y| ≤ `y_max` (the trait's default also reports non-finite entries).
#[derive(Debug, Clone, Copy)]
pub struct Chain {
    pub order: usize,
    pub y_max: f64,
}

impl Chain {
    pub fn new(order: usize) -> Self {
        Self { order, y_max: 1e6 }
    }
}

impl Plant for Chain {
    fn state_dim(&self) -> usize {
        self.order
    }
    fn relative_degree(&self) -> usize {
        self.order
    }
    fn internal_dim(&self) -> usize {
        0
    }
    fn rhs(&self, x: &[f64], v: f64, dx: &mut [f64]) {
        let r = self.order;
        dx[..r - 1].copy_from_slice(&x[1..]);
        dx[r - 1] = v;
    }
    fn output_derivatives(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
    fn normal_form(&self, _x: &[f64]) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn internal_state(&self, _x: &[f64], _eta: &mut [f64]) {}
    fn control_direction(&self) -> f64 {
        1.0
    }
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        first_non_finite(x).or_else(|| {
            (x[0].abs() > self.y_max).then(|| EnvelopeViolation {
                index: 0,
                quantity: "y".into(),
                value: x[0],
                limit: Limit::AbsMax(self.y_max),
            })
        })
    }
}

/// What a law saw at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Seen {
    pub t: f64,
    pub x: Vec<f64>,
    pub reference: Vec<f64>,
    pub u: f64,
}

pub type Log = Arc<Mutex<Vec<Seen>>>;

/// u = bias + Σ_m gains[m]·(y_r^(m) − x_m) + y_r^(ρ) (a linear tracking law), logging what it
/// saw. `s` is the first error component, `theta_norm` counts adapt calls.
pub struct LinearLaw {
    pub rho: usize,
    pub gains: Vec<f64>,
    pub bias: f64,
    pub limit: f64,
    pub adapted: f64,
    pub log: Option<Log>,
}

impl LinearLaw {
    pub fn new(gains: Vec<f64>, bias: f64) -> Self {
        Self {
            rho: gains.len(),
            gains,
            bias,
            limit: f64::INFINITY,
            adapted: 0.0,
            log: None,
        }
    }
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
            theta_norm: self.adapted,
            phi_hat: 0.0,
            saturated,
        }
    }
    fn adapt(&mut self, _dt: f64) {
        self.adapted += 1.0;
    }
}

/// y_d = a + b t + c t²/2 in closed form (order ρ = 2: out = (y, y', y'')).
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

/// A chain graph 0 → 1 → 2 → … → n.
pub fn chain_graph(n: usize) -> Topology {
    let edges: Vec<_> = (1..=n).map(|i| (i - 1, i, 1.0)).collect();
    Topology::from_edges(n, &edges)
}

/// A pseudo-random sparse graph with a spanning tree: follower i hears a random earlier node
/// (tree), plus one more random node with probability 1/2 (any node except itself).
pub fn random_graph(n: usize, seed: u64) -> Topology {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut edges = Vec::new();
    for i in 1..=n {
        let parent = (next() % i as u64) as usize;
        edges.push((parent, i, 1.0));
        if next() % 2 == 0 {
            let extra = (next() % (n as u64 + 1)) as usize;
            if extra != i && extra != parent {
                edges.push((extra, i, 1.0 + (next() % 3) as f64));
            }
        }
    }
    Topology::from_edges(n, &edges)
}

/// Double-integrator team with the stabilising law u = y_r'' + 4(y_r − y) + 4(y_r' − y').
pub fn double_integrator_team(n: usize, logs: Option<&[Log]>) -> Team<Chain, LinearLaw> {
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
        plants: vec![Chain::new(2); n],
        laws,
        initial_states,
    }
}

/// Run and return the recorded trace (every sample, all agents) and the result.
pub fn run_recorded(
    team: Team<Chain, LinearLaw>,
    comm: CommModel,
    cfg: RunConfig,
) -> (
    synctrack_sim::Trace,
    Result<synctrack_sim::RunStats, synctrack_sim::SimError>,
) {
    let n = team.plants.len();
    let mut rec = TraceRecorder::new(1, (1..=n).collect());
    let mut runner = Runner::new(
        team,
        Box::new(Parabola(1.0, 0.5, 0.2)),
        vec![],
        comm,
        NoDisturbance,
        cfg,
    )
    .unwrap();
    let res = runner.run(&mut [&mut rec]);
    (rec.into_trace(), res)
}

pub fn new_log() -> Log {
    Arc::new(Mutex::new(Vec::new()))
}

/// Every number of a trace as bits, in a fixed order (NaN == NaN here, unlike `==` on f64).
pub fn bits(tr: &synctrack_sim::Trace) -> Vec<u64> {
    let mut out: Vec<u64> = tr.t.iter().chain(&tr.y_d).map(|v| v.to_bits()).collect();
    for a in &tr.agents {
        for s in [&a.y, &a.u, &a.s, &a.theta_norm, &a.phi_hat, &a.eta] {
            out.extend(s.iter().map(|v| v.to_bits()));
        }
    }
    out
}
