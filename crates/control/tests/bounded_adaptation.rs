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

mod common;

use std::sync::Arc;

use common::{Chain, Sinusoid, params, run_chain};
use synctrack_control::{Discretisation, SyncLaw, SyncLawParams};
use synctrack_nn::{Approximator, CentreLayout, RbfSpec};

const GAMMA2: f64 = 10.0;
const SIGMA2: f64 = 0.01;
const GAMMA1: f64 = 1.0;
const SIGMA1: f64 = 0.05;
const DT: f64 = 1e-3;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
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
        let mut laws: Vec<_> = (0..3)
            .map(|_| {
                let mut law = SyncLaw::new(&valid, Arc::clone(&nn), 0).unwrap();
                law.set_weights(&theta0, phi0).unwrap();
                law
            })
            .collect();
        let plants = vec![
            Chain {
                a: vec![2.0, 0.5],
                g: 1.5
            };
            3
        ];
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
        let mut b = [norm(&theta0); 3];
        let mut max_target = [norm(&theta0); 3];
        let mut max_phi_target = [phi0; 3];
        let mut sup_s = [0.0f64; 3];
        let mut worst_ratio = 0.0f64;
        run_chain(&mut laws, &plants, &leader, &x0, DT, 200_000, |smp| {
            for i in 0..3 {
                let law = &smp.laws[i];
                let s = smp.outs[i].s;
                let target = norm(law.psi()) * s.abs() / SIGMA2;
                b[i] = (1.0 - a2) * b[i] + a2 * target;
                max_target[i] = max_target[i].max(target);
                max_phi_target[i] = max_phi_target[i].max(s * s / (2.0 * SIGMA1));
                sup_s[i] = sup_s[i].max(s.abs());
                let th = norm(law.theta());
                assert!(
                    th <= b[i] * (1.0 + 1e-12) + 1e-12,
                    "{disc:?} agent {} t {}: ‖θ̂‖ {th} > b {}",
                    i + 1,
                    smp.t,
                    b[i]
                );
                assert!(th <= max_target[i] * (1.0 + 1e-12));
                assert!(
                    th <= (norm(&theta0)).max((l as f64).sqrt() * sup_s[i] / SIGMA2)
                        * (1.0 + 1e-12)
                );
                let phi = law.phi_hat();
                assert!(
                    (0.0..=max_phi_target[i] * (1.0 + 1e-12)).contains(&phi),
                    "{disc:?} φ̂ {phi}"
                );
                worst_ratio = worst_ratio.max(th / b[i]);
            }
        });
        let finals: Vec<f64> = laws.iter().map(|l| norm(l.theta())).collect();
        println!(
            "{disc:?}: sup|s| {sup_s:?}, final ‖θ̂‖ {finals:?}, final b {b:?}, max ‖θ̂‖/b {worst_ratio:.3}"
        );
    }
}
