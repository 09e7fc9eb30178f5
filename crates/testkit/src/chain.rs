//! The chain of integrators as a test plant, and the exact response of its sampled linear
//! closed loop.

use synctrack_plant::ChainOfIntegrators;
use synctrack_sim::comm::Topology;

/// `y^(ρ) = u`, no drift, gain 1, envelope `|y| ≤ y_max`.
pub fn chain_plant(order: usize, y_max: f64) -> ChainOfIntegrators {
    ChainOfIntegrators::constant(order, 0.0, 1.0)
        .and_then(|c| c.with_output_bound(y_max))
        .expect("order >= 1 and y_max > 0")
}

/// The outputs `y_i(t_k)`, k = 0..=steps, of a team of pure double integrators
/// `y_i'' = b0 + g0 u_i` on `topology`, each under the linear consensus law
/// `u_i = −sign(g0) k (λ (y_i − ȳ_i) + (y_i' − ȳ_i'))` held over each period `dt`, where
/// `(ȳ_i, ȳ_i')` is the weighted average of the neighbours' `(y, y')` at the sample and the
/// leader (node 0) rests at `(c, 0)`. `x0[i] = (y_i(0), y_i'(0))`.
///
/// This is the no-NN law of the paper with φ̂ ≡ 0 (γ1 → 0) on the `chain` plant. Over one
/// period the input is constant, so the exact flow is `y += y' T + w T²/2`, `y' += w T` with
/// `w = b0 + g0 u`: iterated here, independently of any integrator. RK4 integrates it
/// exactly (the flow is a polynomial of degree 2 in time), so a run must match to rounding.
pub fn sampled_consensus_loop(
    topology: &Topology,
    x0: &[[f64; 2]],
    (b0, g0): (f64, f64),
    (lambda, k): (f64, f64),
    c: f64,
    dt: f64,
    steps: usize,
) -> Vec<Vec<f64>> {
    let mut x = x0.to_vec();
    let mut out = vec![x.iter().map(|s| s[0]).collect::<Vec<_>>()];
    for _ in 0..steps {
        let node = |j: usize, x: &[[f64; 2]]| if j == 0 { [c, 0.0] } else { x[j - 1] };
        let u: Vec<f64> = (0..x.len())
            .map(|i| {
                let (mut y, mut yd) = (0.0, 0.0);
                for (j, a, _) in topology.in_links(i) {
                    y += a * node(j, &x)[0];
                    yd += a * node(j, &x)[1];
                }
                -g0.signum() * k * (lambda * (x[i][0] - y) + (x[i][1] - yd))
            })
            .collect();
        for (s, u) in x.iter_mut().zip(u) {
            let w = b0 + g0 * u;
            *s = [s[0] + s[1] * dt + 0.5 * w * dt * dt, s[1] + w * dt];
        }
        out.push(x.iter().map(|s| s[0]).collect());
    }
    out
}

/// The states `x_k`, k = 0..=steps, of the pure chain `y^(ρ) = b0 + g0 u` (ρ = `x0.len()`)
/// under `u_k = −Σ_m gains[m] (x_k[m] − r[m])` held over each period `dt`, with a constant
/// reference `r = (r_0, 0, …)` (the leader holds still).
///
/// Over one period the input is constant, so the exact flow is a polynomial in time
/// (`ChainOfIntegrators::constant_input_response`, a Taylor polynomial of degree ρ); this
/// iterates it in exact arithmetic order, independently of any integrator. RK4 integrates
/// polynomials of degree ≤ 4 in time exactly, so for ρ ≤ 4 a run must match to rounding.
pub fn sampled_linear_loop(
    x0: &[f64],
    gains: &[f64],
    r: &[f64],
    b0: f64,
    g0: f64,
    dt: f64,
    steps: usize,
) -> Vec<Vec<f64>> {
    let rho = x0.len();
    let mut out = vec![x0.to_vec()];
    let mut x = x0.to_vec();
    for _ in 0..steps {
        let u: f64 = -(0..rho).map(|m| gains[m] * (x[m] - r[m])).sum::<f64>();
        let w = b0 + g0 * u;
        let mut next = vec![0.0; rho];
        for i in 0..rho {
            // x_i(dt) = Σ_{k<ρ−i} x_{i+k} dt^k/k! + w dt^(ρ−i)/(ρ−i)!
            let (mut acc, mut term) = (0.0, 1.0);
            for k in 0..rho - i {
                acc += x[i + k] * term;
                term *= dt / (k + 1) as f64;
            }
            next[i] = acc + w * term;
        }
        x = next;
        out.push(x.clone());
    }
    out
}
