//! Test fixtures with known answers: chain-of-integrators plants, a sinusoidal leader, a
//! linear basis that represents the paper's f̄ exactly, and a chain-graph team runner.
#![allow(dead_code)]

use synctrack_control::{
    ControlLaw, ControlOutput, Observation, ReferenceMode, SyncLaw, SyncLawParams,
};
use synctrack_nn::Approximator;
use synctrack_plant::rk4::{Rhs, Scratch, rk4_advance};

/// `y^(ρ) = −Σ_j a_j y^(j) + g u` (x = (y, …, y^(ρ−1))): a chain of integrators with linear
/// drift, ρ = `a.len()`, no internal dynamics.
#[derive(Debug, Clone)]
pub struct Chain {
    pub a: Vec<f64>,
    pub g: f64,
}

impl Chain {
    pub fn rho(&self) -> usize {
        self.a.len()
    }
    /// f(x) = −Σ a_j x_j.
    pub fn drift(&self, x: &[f64]) -> f64 {
        -self.a.iter().zip(x).map(|(a, x)| a * x).sum::<f64>()
    }
    /// y^(ρ) with input u.
    pub fn top(&self, x: &[f64], u: f64) -> f64 {
        self.drift(x) + self.g * u
    }
    /// Classical RK4 over `dt` with `sub` substeps, u held (the workspace's one RK4).
    pub fn step(&self, x: &mut [f64], u: f64, dt: f64, sub: u32) {
        let held = HeldChain { chain: self, u };
        rk4_advance(&held, 0.0, dt, sub, x, &mut Scratch::new(x.len()));
    }
}

/// The chain with its input held, as the RK4's right-hand side.
struct HeldChain<'a> {
    chain: &'a Chain,
    u: f64,
}

impl Rhs for HeldChain<'_> {
    fn eval(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let r = self.chain.rho();
        dx[..r - 1].copy_from_slice(&x[1..]);
        dx[r - 1] = self.chain.top(x, self.u);
    }
}

/// y_d = c + amp sin(ω t), with all derivatives in closed form.
#[derive(Debug, Clone, Copy)]
pub struct Sinusoid {
    pub c: f64,
    pub amp: f64,
    pub omega: f64,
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

/// What the team runner reports after each sample (after adaptation).
pub struct Sample<'a, A: Approximator + ?Sized> {
    pub step: usize,
    pub t: f64,
    /// Outputs of the sample (before adaptation).
    pub outs: &'a [ControlOutput],
    /// |y_i − y_d| at the sample.
    pub errors: &'a [f64],
    /// The laws after adaptation (ψ of the sample still available).
    pub laws: &'a [SyncLaw<A>],
}

/// Run agents 1..=N on the chain graph 0 → 1 → … → N (a_(i,i−1) = 1): agent i's reference is
/// agent i − 1's output derivatives, the top one from the input it applied over the last
/// period (u(t_−1) = 0), as in the paper scenario; agent 1 hears the leader.
pub fn run_chain<A: Approximator + ?Sized>(
    laws: &mut [SyncLaw<A>],
    plants: &[Chain],
    leader: &Sinusoid,
    x0: &[Vec<f64>],
    dt: f64,
    steps: usize,
    mut visit: impl FnMut(Sample<'_, A>),
) {
    let n = laws.len();
    let rho = plants[0].rho();
    let mut x: Vec<Vec<f64>> = x0.to_vec();
    let mut u_prev = vec![0.0; n];
    let mut outs = vec![ControlOutput::default(); n];
    let mut errors = vec![0.0; n];
    let mut leader_r = vec![0.0; rho + 1];
    let mut reference = vec![0.0; rho + 1];
    for step in 0..steps {
        let t = step as f64 * dt;
        leader.derivatives(t, &mut leader_r);
        for i in 0..n {
            if i == 0 || laws[i].reference_mode() == ReferenceMode::Leader {
                reference.copy_from_slice(&leader_r);
            } else {
                reference[..rho].copy_from_slice(&x[i - 1]);
                reference[rho] = plants[i - 1].top(&x[i - 1], u_prev[i - 1]);
            }
            outs[i] = laws[i].control(&Observation {
                t,
                x: &x[i],
                eta: &[],
                reference: &reference,
            });
            errors[i] = (x[i][0] - leader_r[0]).abs();
        }
        for law in laws.iter_mut() {
            law.adapt(dt);
        }
        visit(Sample {
            step,
            t,
            outs: &outs,
            errors: &errors,
            laws,
        });
        for i in 0..n {
            plants[i].step(&mut x[i], outs[i].u, dt, 2);
            u_prev[i] = outs[i].u;
        }
    }
}
