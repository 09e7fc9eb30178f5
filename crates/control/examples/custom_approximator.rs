//! A user-defined approximator driving the paper's law, outside both crates.
//!
//! The basis is a quadratic polynomial in the NN input: `ψ(Z) = (1, Ẑ_d, Ẑ_d Ẑ_e (d ≤ e))`
//! with `Ẑ = Z / scale`. The plant is one chain of integrators of relative degree 2 with a
//! nonlinearity the law does not know, `y'' = −2 sin(y) − 0.5 y' + g u`, `g = 1.5`; it tracks
//! `y_d = sin t` (the leader is its only neighbour, weight 1). Sampled at 1 kHz, held input,
//! RK4 between samples.
//!
//! Run: `cargo run -p synctrack-control --example custom_approximator`.

use std::sync::Arc;

use synctrack_plant::rk4::{Rhs, Scratch, rk4_advance};

use synctrack_control::{ControlLaw, Observation, SyncLaw, SyncLawParams};
use synctrack_nn::Approximator;

/// Quadratic polynomial basis in `n` scaled inputs: `1 + n + n(n+1)/2` functions.
struct Quadratic {
    scale: Vec<f64>,
}

impl Approximator for Quadratic {
    fn input_dim(&self) -> usize {
        self.scale.len()
    }
    fn num_basis(&self) -> usize {
        let n = self.scale.len();
        1 + n + n * (n + 1) / 2
    }
    fn basis(&self, z: &[f64], psi: &mut [f64]) {
        let n = self.scale.len();
        psi[0] = 1.0;
        let mut k = 1;
        for d in 0..n {
            psi[k] = z[d] / self.scale[d];
            k += 1;
        }
        for d in 0..n {
            for e in d..n {
                psi[k] = psi[1 + d] * psi[1 + e];
                k += 1;
            }
        }
    }
}

/// The plant: x = (y, y'), y'' = −2 sin y − 0.5 y' + g u.
fn rhs(x: [f64; 2], u: f64, g: f64) -> [f64; 2] {
    [x[1], -2.0 * x[0].sin() - 0.5 * x[1] + g * u]
}

/// The plant with its input held, for the workspace's one RK4.
struct Held {
    u: f64,
    g: f64,
}

impl Rhs for Held {
    fn eval(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let d = rhs([x[0], x[1]], self.u, self.g);
        dx.copy_from_slice(&d);
    }
}

fn rk4(x: [f64; 2], u: f64, g: f64, h: f64) -> [f64; 2] {
    let mut y = x;
    rk4_advance(&Held { u, g }, 0.0, h, 1, &mut y, &mut Scratch::new(2));
    y
}

fn run(
    params: &SyncLawParams,
    nn: &Arc<Quadratic>,
) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let valid = params.validate()?;
    let mut law = SyncLaw::new(&valid, Arc::clone(nn), 0)?;
    let (g, dt, horizon) = (1.5, 1e-3, 30.0);
    let mut x = [0.5, 0.0];
    let (mut worst_late, mut theta_max) = (0.0f64, 0.0f64);
    let steps = (horizon / dt) as usize;
    for step in 0..steps {
        let t = step as f64 * dt;
        let reference = [t.sin(), t.cos(), -t.sin()];
        let out = law.control(&Observation {
            t,
            x: &x,
            eta: &[],
            reference: &reference,
        });
        if t >= 20.0 {
            worst_late = worst_late.max((x[0] - reference[0]).abs());
        }
        theta_max = theta_max.max(law.theta().iter().map(|v| v * v).sum::<f64>().sqrt());
        law.adapt(dt);
        x = rk4(x, out.u, g, dt);
    }
    Ok((worst_late, theta_max))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Z = (y, y', z̄1, z̄2, y_r''): 5 inputs, 21 basis functions.
    let nn = Arc::new(Quadratic {
        scale: vec![1.0; 5],
    });
    let params = SyncLawParams {
        lambda: vec![2.0],
        k: 2.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 20.0,
        sigma2: 0.01,
        u_max: 100.0,
        control_direction: 1.0,
        discretisation: Default::default(),
        variant: Default::default(),
    };
    let (err_nn, theta_max) = run(&params, &nn)?;
    let no_nn = SyncLawParams {
        variant: synctrack_control::LawVariant::NoNn,
        ..params
    };
    let (err_plain, _) = run(&no_nn, &nn)?;
    println!("quadratic basis with {} functions", nn.num_basis());
    println!("max |y − y_d| over t ∈ [20, 30] s: with NN {err_nn:.4e}, without NN {err_plain:.4e}");
    println!("max ‖θ̂‖ = {theta_max:.3}");
    Ok(())
}
