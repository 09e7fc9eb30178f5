//! The chain of integrators as a test plant, and the exact response of its sampled linear
//! closed loop.

use synctrack_plant::ChainOfIntegrators;

/// `y^(ρ) = u`, no drift, gain 1, envelope `|y| ≤ y_max`.
pub fn chain_plant(order: usize, y_max: f64) -> ChainOfIntegrators {
    ChainOfIntegrators::constant(order, 0.0, 1.0)
        .and_then(|c| c.with_output_bound(y_max))
        .expect("order >= 1 and y_max > 0")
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
