//! The adaptive state stays bounded over a long run, within the σ-modification bound.
//!
//! # The bound
//! Both discretisations of (14) are convex combinations of the old state and a target:
//! `θ̂_(k+1) = (1 − a) θ̂_k + a ψ_k s_k / σ2` with `a = T γ2 σ2` (Euler, `0 < a < 1` since
//! `T < 1/(γ2σ2)`) or `a = 1 − e^{−γ2σ2T}` (exponential). By the triangle inequality
//! `‖θ̂_k‖ ≤ b_k`, `b_(k+1) = (1 − a) b_k + a ‖ψ_k‖ |s_k| / σ2`, `b_0 = ‖θ̂_0‖`, hence
//! `‖θ̂_k‖ ≤ max(‖θ̂_0‖, max_(j<k) ‖ψ_j‖ |s_j| / σ2) ≤ max(‖θ̂_0‖, √l sup|s| / σ2)` because every
//! Gaussian basis value is at most 1. Likewise `0 ≤ φ̂_k ≤ max(φ̂_0, max_(j<k) s_j² / (2σ1))`.
//! The test checks the recursive bound b_k and the max bounds on every sample of a 200 s run
//! (twenty leakage time constants 1/(γ2σ2) = 10 s) of the three-agent chain team, with an
//! RBF basis, from a deliberately large initial θ̂ and φ̂, for both discretisations.
//!
//! The team runs in the workspace's runner, whose observers see each sample before its
//! adaptation: the law's diagnostic ‖θ̂‖ at sample k + 1 is θ̂_(k+1), the state after the
//! adaptation of sample k. A probe law around [`SyncLaw`] adds ‖ψ_k‖ to its diagnostics.

mod common;

use std::sync::Arc;

use common::{Sinusoid, chain, params, run_chain};
use synctrack_control::{
    ControlLaw, ControlOutput, Discretisation, Observation, SyncLaw, SyncLawParams,
};
use synctrack_nn::{Approximator, CentreLayout, RbfNetwork, RbfSpec};
use synctrack_sim::observe::{Observer, Sample};

const GAMMA2: f64 = 10.0;
const SIGMA2: f64 = 0.01;
const GAMMA1: f64 = 1.0;
const SIGMA1: f64 = 0.05;
const DT: f64 = 1e-3;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The paper's law, publishing ‖ψ‖ of the sample besides ‖θ̂‖ and φ̂.
#[derive(Clone)]
struct Probe(SyncLaw<RbfNetwork>);

impl ControlLaw for Probe {
    fn relative_degree(&self) -> usize {
        self.0.relative_degree()
    }
    fn control(&mut self, obs: &Observation<'_>) -> ControlOutput {
        self.0.control(obs)
    }
    fn adapt(&mut self, dt: f64) {
        self.0.adapt(dt);
    }
    fn diagnostic_names(&self) -> Vec<String> {
        vec!["theta_norm".into(), "phi_hat".into(), "psi_norm".into()]
    }
    fn diagnostics(&self, out: &mut [f64]) {
        self.0.diagnostics(&mut out[..2]);
        out[2] = norm(self.0.psi());
    }
}

/// The bounds of the module docs, per agent, checked at every sample.
struct Bounds {
    /// Euler or exponential leakage factor a.
    a2: f64,
    l: usize,
    theta0: f64,
    b: [f64; 3],
    max_target: [f64; 3],
    max_phi_target: [f64; 3],
    sup_s: [f64; 3],
    worst_ratio: f64,
    last_theta: [f64; 3],
}

impl Observer for Bounds {
    fn observe(&mut self, smp: &Sample<'_>) {
        for (i, a) in smp.agents().enumerate() {
            let (th, phi, psi, s) = (a.diagnostics[0], a.diagnostics[1], a.diagnostics[2], a.s);
            // θ̂ and φ̂ here are the states after the previous sample's adaptation: they obey
            // the bounds accumulated up to that sample.
            if smp.k > 0 {
                let tol = 1.0 + 1e-12;
                assert!(
                    th <= self.b[i] * tol + 1e-12,
                    "agent {} t {}: ‖θ̂‖ {th} > b {}",
                    i + 1,
                    smp.t,
                    self.b[i]
                );
                assert!(th <= self.max_target[i] * tol);
                let sup = (self.l as f64).sqrt() * self.sup_s[i] / SIGMA2;
                assert!(th <= self.theta0.max(sup) * tol);
                assert!(
                    (0.0..=self.max_phi_target[i] * tol).contains(&phi),
                    "φ̂ {phi}"
                );
                self.worst_ratio = self.worst_ratio.max(th / self.b[i]);
            }
            let target = psi * s.abs() / SIGMA2;
            self.b[i] = (1.0 - self.a2) * self.b[i] + self.a2 * target;
            self.max_target[i] = self.max_target[i].max(target);
            self.max_phi_target[i] = self.max_phi_target[i].max(s * s / (2.0 * SIGMA1));
            self.sup_s[i] = self.sup_s[i].max(s.abs());
            self.last_theta[i] = th;
        }
    }
}

#[test]
fn adaptive_state_obeys_the_sigma_modification_bound_over_a_long_run() {
    let nn = Arc::new(
        RbfSpec {
            inputs: 5,
            nodes: Some(30),
            layout: CentreLayout::halton(),
            width: 2.0,
            offset: Some(vec![1.0, 0.0, 0.0, 0.0, 0.0]),
            scale: Some(vec![1.0, 1.0, 0.5, 0.5, 1.0]),
        }
        .validate()
        .unwrap(),
    );
    let l = nn.num_basis();
    for disc in [Discretisation::Euler, Discretisation::Exponential] {
        let p = SyncLawParams {
            discretisation: disc,
            ..params(vec![2.0], 5.0, GAMMA1, SIGMA1, GAMMA2, SIGMA2, 1e3, 1.0)
        };
        let valid = p.validate().unwrap();
        assert!(DT < valid.euler_period_limit());
        let theta0 = vec![0.5; l];
        let phi0 = 3.0;
        let laws: Vec<_> = (0..3)
            .map(|_| {
                let mut law = SyncLaw::new(&valid, Arc::clone(&nn), 0).unwrap();
                law.set_weights(&theta0, phi0).unwrap();
                Probe(law)
            })
            .collect();
        let plants = vec![chain(&[2.0, 0.5], 1.5); 3];
        let leader = Sinusoid {
            c: 1.0,
            amp: 1.0,
            omega: 1.0,
        };
        let x0 = [vec![0.2, 0.0], vec![1.5, 0.3], vec![2.0, -0.5]];
        let a2 = match disc {
            Discretisation::Euler => DT * GAMMA2 * SIGMA2,
            Discretisation::Exponential => 1.0 - (-DT * GAMMA2 * SIGMA2).exp(),
        };
        let mut o = Bounds {
            a2,
            l,
            theta0: norm(&theta0),
            b: [norm(&theta0); 3],
            max_target: [norm(&theta0); 3],
            max_phi_target: [phi0; 3],
            sup_s: [0.0; 3],
            worst_ratio: 0.0,
            last_theta: [0.0; 3],
        };
        run_chain(laws, plants, &leader, &x0, DT, 200_000, &mut o);
        let (sup_s, finals, b, worst_ratio) = (o.sup_s, o.last_theta, o.b, o.worst_ratio);
        println!(
            "{disc:?}: sup|s| {sup_s:?}, final ‖θ̂‖ {finals:?}, final b {b:?}, max ‖θ̂‖/b {worst_ratio:.3}"
        );
    }
}
