//! A closed loop of three chain-of-integrators agents on the chain graph 0 → 1 → 2 → 3
//! (a_(i,i−1) = 1): the tracking errors enter the neighbourhood the paper's bound predicts.
//!
//! # Setting
//! Each agent: `y'' = −a1 y − a2 y' + g u` (ρ = 2, no internal state), a1 = 2, a2 = 0.5,
//! g = ±1.5 (both signs are run, with `control_direction = sign g`). Leader
//! `y_d = 1 + sin t`. Law: Λ = (λ) = (2), k = 5, γ1 = 1, σ1 = 0.05, γ2 = 10, σ2 = 0.01,
//! sampled at T = 1 ms, u held, RK4 between samples. Basis ψ(Z) = Z with
//! `Z = (x1, x2, z̄1, z̄2, y_r'')`.
//!
//! # The bound and how it is computed
//! The paper's NN approximates `f̄ = (f + [0 Λᵀ] z̄ − y_r^(ρ) + g g0 s)/|g|` (its (10), with the
//! sign of g moved into the law). Here g is constant, so ġ = 0 and g0 may be taken
//! arbitrarily small, and `f̄ = (−a1 x1 − a2 x2 + λ z̄2 − y_r'')/|g|` is linear in Z: the ideal
//! weights are exact, `θ* = (−a1, −a2, 0, λ, −1)/|g|`, with no approximation error (ε* = 0)
//! and no disturbance (ϱ = 0), so φ* = (ϱ + ε*)² = 0. Then (15) gives
//!
//! `c2 = σ2 ‖θ*‖²/2 + σ1 φ*²/2 + 1/2`, `‖θ*‖² = (a1² + a2² + λ² + 1)/g² = 9.25/2.25`,
//!
//! and Ω_s: `|s_i| ≤ β_s = sqrt(c2 / k)` (= 0.3227 here) after a finite time T1.
//!
//! From (19), ξ̃ = L⁻¹ s with ξ = λ y + y'. For the chain graph L (followers' block) is
//! lower bidiagonal with 1 on the diagonal and −1 below, so L⁻¹ is the lower-triangular
//! matrix of ones: `ξ̃_i = s_1 + … + s_i`, `|ξ̃_i| ≤ i β_s`. The stable filter from ξ̃ to the
//! tracking error ỹ = y − y_d is `ỹ' = −λ ỹ + ξ̃`, so after its transient (e^{−λt})
//! `|ỹ_i| ≤ i β_s / λ`. The test checks `|s_i| ≤ β_s` and `|y_i − y_d| ≤ i β_s/λ` on every
//! sample of t ∈ [20, 40] s (T1 plus ten filter time constants is well inside 20 s).
//!
//! The bound is for the unsaturated loop: the samples checked are unsaturated. (The first
//! ~0.15 s do saturate: agent i's reference top derivative is agent i − 1's held input, which
//! rings while θ̂ picks up the feed-forward weight on y_r''.)
//!
//! The same team without the NN term (`no_nn`) is also run: its own bound would need ε* =
//! sup|f̄| on the visited set (θ* = 0), so the test only checks that the NN law tracks more
//! tightly than the baseline. (Measured: the baseline's max |s_1| on [20, 40] s is about 0.36,
//! above the NN law's β_s, while the NN law's is about 0.035.)

mod common;

use std::sync::Arc;

use common::{Identity, Sinusoid, chain, params, run_chain};
use synctrack_control::{LawVariant, SyncLaw, SyncLawParams};
use synctrack_sim::observe::{Observer, Sample};

const A1: f64 = 2.0;
const A2: f64 = 0.5;
const LAMBDA: f64 = 2.0;
const K: f64 = 5.0;
const SIGMA1: f64 = 0.05;
const SIGMA2: f64 = 0.01;
const DT: f64 = 1e-3;
const HORIZON: f64 = 40.0;
const SETTLE: f64 = 20.0;

struct Outcome {
    max_s: [f64; 3],
    max_err: [f64; 3],
    saturated: bool,
}

impl Observer for Outcome {
    fn observe(&mut self, smp: &Sample<'_>) {
        if smp.t < SETTLE {
            return;
        }
        for (i, a) in smp.agents().enumerate() {
            self.saturated |= a.saturated;
            self.max_s[i] = self.max_s[i].max(a.s.abs());
            self.max_err[i] = self.max_err[i].max((a.y - smp.y_d()).abs());
        }
    }
}

fn run(g: f64, variant: LawVariant) -> Outcome {
    let p = SyncLawParams {
        variant,
        ..params(vec![LAMBDA], K, 1.0, SIGMA1, 10.0, SIGMA2, 1e3, g.signum())
    };
    let valid = p.validate().unwrap();
    let nn = Arc::new(Identity(5));
    let laws: Vec<_> = (0..3)
        .map(|_| SyncLaw::new(&valid, Arc::clone(&nn), 0).unwrap())
        .collect();
    let plants = vec![chain(&[A1, A2], g); 3];
    let leader = Sinusoid {
        c: 1.0,
        amp: 1.0,
        omega: 1.0,
    };
    let x0 = [vec![0.2, 0.0], vec![1.5, 0.3], vec![2.0, -0.5]];
    let mut o = Outcome {
        max_s: [0.0; 3],
        max_err: [0.0; 3],
        saturated: false,
    };
    run_chain(
        laws,
        plants,
        &leader,
        &x0,
        DT,
        (HORIZON / DT) as usize,
        &mut o,
    );
    o
}

#[test]
fn tracking_errors_enter_the_paper_neighbourhood() {
    for g in [1.5, -1.5] {
        let theta_star2 = (A1 * A1 + A2 * A2 + LAMBDA * LAMBDA + 1.0) / (g * g);
        let c2 = SIGMA2 * theta_star2 / 2.0 + 0.5;
        let beta_s = (c2 / K).sqrt();
        let nn = run(g, LawVariant::Synchronised);
        let plain = run(g, LawVariant::NoNn);
        println!(
            "g = {g}: β_s = {beta_s:.4}; NN max|s| {:?} max|ỹ| {:?}; no-NN max|s| {:?} max|ỹ| {:?}",
            nn.max_s, nn.max_err, plain.max_s, plain.max_err
        );
        assert!(!nn.saturated);
        for i in 0..3 {
            assert!(
                nn.max_s[i] <= beta_s,
                "g = {g}, agent {}: max |s| = {} > β_s = {beta_s}",
                i + 1,
                nn.max_s[i]
            );
            let bound = (i + 1) as f64 * beta_s / LAMBDA;
            assert!(
                nn.max_err[i] <= bound,
                "g = {g}, agent {}: max |ỹ| = {} > {bound}",
                i + 1,
                nn.max_err[i]
            );
            assert!(
                nn.max_err[i] < plain.max_err[i],
                "agent {}: NN {} vs no NN {}",
                i + 1,
                nn.max_err[i],
                plain.max_err[i]
            );
        }
    }
}
