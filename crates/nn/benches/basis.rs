//! Basis evaluation of the Gaussian RBF network, the irreducible per-agent-step cost.
//!
//! Run: `cargo bench -p synctrack-nn --bench basis` (release profile, no target-cpu flags).
//! The paper size is n = 10 inputs, l = 40 Halton centres.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use synctrack_nn::{Approximator, CentreLayout, RbfSpec};

fn network(inputs: usize, nodes: usize) -> synctrack_nn::RbfNetwork {
    RbfSpec {
        inputs,
        nodes: Some(nodes),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: None,
        scale: None,
    }
    .validate()
    .expect("valid spec")
}

fn bench_basis(c: &mut Criterion) {
    let mut group = c.benchmark_group("rbf_basis");
    for (n, l) in [(10, 40), (4, 16), (10, 100), (20, 200)] {
        let nn = network(n, l);
        let z: Vec<f64> = (0..n).map(|d| 0.1 * d as f64 - 0.3).collect();
        let mut psi = vec![0.0; l];
        group.bench_function(format!("n{n}_l{l}"), |b| {
            b.iter(|| {
                nn.basis(black_box(&z), black_box(&mut psi));
            })
        });
    }
    let nn = network(10, 40);
    let z: Vec<f64> = (0..10).map(|d| 0.1 * d as f64 - 0.3).collect();
    // the same network without the run-time AVX2 dispatch (what a plain x86-64 build runs)
    let mut psi_p = vec![0.0; 40];
    group.bench_function("n10_l40_portable", |b| {
        b.iter(|| nn.basis_without_dispatch(black_box(&z), black_box(&mut psi_p)))
    });
    let theta: Vec<f64> = (0..40).map(|k| 0.01 * k as f64).collect();
    let mut psi = vec![0.0; 40];
    group.bench_function("n10_l40_evaluate_theta_dot_psi", |b| {
        b.iter(|| black_box(nn.evaluate(black_box(&theta), black_box(&z), &mut psi)))
    });
    // The irreducible work of one agent-step of the paper law: the basis at Z, then the
    // θ̂ update θ̂ ← θ̂ + T γ₂ (ψ s − σ₂ θ̂) (the control needs θ̂ᵀψ, which this update's pass
    // could fold in). `cargo xtask bench` divides the runner's per-agent-step cost by this.
    let mut theta_mut = theta.clone();
    let (t, gamma2, sigma2, s) = (1e-3, 100.0, 0.01, 0.05);
    let (a, b) = (1.0 - t * gamma2 * sigma2, t * gamma2 * s);
    group.bench_function("n10_l40_basis_and_theta_update", |bch| {
        bch.iter(|| {
            nn.basis(black_box(&z), &mut psi);
            for (th, p) in theta_mut.iter_mut().zip(&psi) {
                *th = a * *th + b * p;
            }
            black_box(&theta_mut);
        })
    });
    let mut grad = vec![0.0; 400];
    group.bench_function("n10_l40_with_gradient", |b| {
        b.iter(|| {
            nn.basis_with_gradient(black_box(&z), &mut psi, &mut grad)
                .expect("sizes match");
            black_box(&grad);
        })
    });
    group.finish();
}

criterion_group!(benches, bench_basis);
criterion_main!(benches);
