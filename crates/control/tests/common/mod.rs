//! Test fixtures with known answers: chain-of-integrators plants, a sinusoidal leader, a
//! linear basis that represents the paper's f̄ exactly, and a chain-graph team run through the
//! workspace's runner (`synctrack-sim`).
#![allow(dead_code)]

use synctrack_control::{ControlLaw, SyncLawParams};
use synctrack_nn::Approximator;
use synctrack_plant::ChainOfIntegrators;
use synctrack_sim::comm::CommModel;
use synctrack_sim::integrate::Integrator;
use synctrack_sim::observe::Observer;
use synctrack_sim::reference::Reference;
use synctrack_sim::{NoDisturbance, RunConfig, Runner, Team};
use synctrack_testkit::chain_topology;

/// `y^(ρ) = −Σ_j a_j y^(j) + g u` (x = (y, …, y^(ρ−1))): the plant crate's chain of
/// integrators with linear drift, ρ = `a.len()`, no internal dynamics.
pub fn chain(a: &[f64], g: f64) -> ChainOfIntegrators {
    ChainOfIntegrators::affine(0.0, a.iter().map(|v| -v).collect(), g).unwrap()
}

/// y_d = c + amp sin(ω t), with all derivatives in closed form.
#[derive(Debug, Clone, Copy)]
pub struct Sinusoid {
    pub c: f64,
    pub amp: f64,
    pub omega: f64,
}

/// The sinusoid as the runner's leader, with its derivatives in closed form (no state).
impl Reference for Sinusoid {
    fn order(&self) -> usize {
        2
    }
    fn state_dim(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, _z: &[f64], _dz: &mut [f64]) {}
    fn output(&self, t: f64, _z: &[f64], out: &mut [f64]) {
        self.derivatives(t, out);
    }
}

impl Sinusoid {
    /// `out[m] = y_d^(m)(t)`, m = 0..out.len().
    pub fn derivatives(&self, t: f64, out: &mut [f64]) {
        let phase = self.omega * t;
        let mut scale = self.amp;
        for (m, o) in out.iter_mut().enumerate() {
            // d^m/dt^m sin(ωt) = ω^m sin(ωt + m π/2)
            *o = scale * (phase + m as f64 * std::f64::consts::FRAC_PI_2).sin();
            scale *= self.omega;
        }
        out[0] += self.c;
    }
}

/// ψ(Z) = Z: with it, θ*ᵀψ represents any f̄ that is linear in Z exactly.
#[derive(Debug, Clone, Copy)]
pub struct Identity(pub usize);

impl Approximator for Identity {
    fn input_dim(&self) -> usize {
        self.0
    }
    fn num_basis(&self) -> usize {
        self.0
    }
    fn basis(&self, z: &[f64], psi: &mut [f64]) {
        psi.copy_from_slice(z);
    }
}

/// Parameters with the defaults for discretisation and variant.
pub fn params(
    lambda: Vec<f64>,
    k: f64,
    g1: f64,
    s1: f64,
    g2: f64,
    s2: f64,
    u_max: f64,
    dir: f64,
) -> SyncLawParams {
    SyncLawParams {
        lambda,
        k,
        gamma1: g1,
        sigma1: s1,
        gamma2: g2,
        sigma2: s2,
        u_max,
        control_direction: dir,
        discretisation: Default::default(),
        variant: Default::default(),
    }
}

/// Run `laws` on `plants` from `x0` on the chain graph 0 → 1 → … → N (a_(i,i−1) = 1), led by
/// `leader`, for `steps` samples of `dt` (RK4, two substeps): the workspace's runner, so agent
/// i's reference is agent i − 1's broadcast, the top derivative from the input it held over
/// the last period, as in the paper scenario. `observer` sees every sample.
pub fn run_chain<L: ControlLaw>(
    laws: Vec<L>,
    plants: Vec<ChainOfIntegrators>,
    leader: &Sinusoid,
    x0: &[Vec<f64>],
    dt: f64,
    steps: usize,
    observer: &mut dyn Observer,
) {
    let n = laws.len();
    let team = Team {
        plants,
        laws,
        initial_states: x0.to_vec(),
    };
    let mut cfg = RunConfig::new(dt, steps as u64 - 1);
    cfg.integrator = Integrator::Rk4 { substeps: 2 };
    let runner = Runner::new(
        team,
        Box::new(*leader),
        vec![],
        CommModel::ideal(chain_topology(n)),
        NoDisturbance,
        cfg,
    )
    .unwrap();
    runner.run(&mut [observer]).unwrap();
}
