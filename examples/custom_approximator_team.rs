//! A user-defined approximator in the paper's law, flying a team, against the RBF network.
//!
//! [`AdditiveFourier`] implements [`Approximator`] outside synctrack-nn: a constant and two
//! harmonics `cos(m π Ẑ_d / 2)`, `sin(m π Ẑ_d / 2)` of each normalised input
//! `Ẑ_d = (Z_d − offset_d) / scale_d`, 21 functions for five inputs. It fits functions that
//! are sums of one-input terms, and `|ψ|² = 1 + 2·5 = 11` at every Z (`cos² + sin² = 1`),
//! which the program checks; its evaluation allocates nothing.
//!
//! It and the library's 30-node Halton [`synctrack_nn::RbfNetwork`] (built from an
//! [`RbfSpec`] with the same input scaling) drive [`SyncLaw`] (generic over any
//! `Approximator` in an `Arc`) on a team of four pendulum-like plants with a drift and gain
//! the law does not know,
//! `y'' = −9.81 sin y − 0.8 y' + 3 + (2 + cos y) u` ([`NormalFormPlant`]), on the acyclic
//! graph `0 → 1 → 2 → 3 → 4`, `1 → 3`, tracking a filtered sine. A third run drops the NN
//! term ([`LawVariant::NoNn`]) to show what the approximators buy. Each team is flown by
//! [`synctrack_sim::run`] on a [`RunSetup`], so the user's approximator gets the same
//! `summary.json` as a scenario file's run.
//!
//! Prints, from each run's summary, the largest and RMS tracking errors over `t ≥ 10 s` and
//! the law's adaptation maxima; exits with status 1 unless `|ψ|² = 11`, every run completes,
//! both NN runs keep every error below 1 cm and both beat the run without NN.
//!
//! Run with `cargo run -p synctrack-examples --example custom_approximator_team`.

use std::error::Error;
use std::sync::Arc;

use synctrack_control::{Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_graph::{Edge, Graph};
use synctrack_nn::{Approximator, CentreLayout, RbfNetwork, RbfSpec};
use synctrack_plant::NormalFormPlant;
use synctrack_sim::output::Summary;
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{RunSetup, Team, run};

const FOLLOWERS: usize = 4;
const PERIOD: f64 = 1e-3;
const HORIZON: f64 = 20.0;
/// Errors count from this time on (s).
const AFTER: f64 = 10.0;

/// An additive Fourier basis: `1` and `cos(m π Ẑ_d / 2)`, `sin(m π Ẑ_d / 2)` for every
/// normalised input `Ẑ_d = (Z_d − offset_d) / scale_d` and harmonic `m = 1..=order`.
struct AdditiveFourier {
    offset: Vec<f64>,
    scale: Vec<f64>,
    order: usize,
}

impl Approximator for AdditiveFourier {
    fn input_dim(&self) -> usize {
        self.scale.len()
    }
    fn num_basis(&self) -> usize {
        1 + 2 * self.order * self.scale.len()
    }
    fn basis(&self, z: &[f64], psi: &mut [f64]) {
        psi[0] = 1.0;
        let pairs = psi[1..].chunks_exact_mut(2);
        let harmonics = (0..self.scale.len()).flat_map(|d| (1..=self.order).map(move |m| (d, m)));
        for (pair, (d, m)) in pairs.zip(harmonics) {
            let angle =
                std::f64::consts::FRAC_PI_2 * m as f64 * (z[d] - self.offset[d]) / self.scale[d];
            let (sin, cos) = angle.sin_cos();
            pair[0] = cos;
            pair[1] = sin;
        }
    }
}

/// The plant the law does not know: `y'' = −9.81 sin y − 0.8 y' + 3 + (2 + cos y) u`.
type Pendulum = NormalFormPlant<fn(&[f64]) -> f64, fn(&[f64]) -> f64>;

fn pendulum() -> Result<Pendulum, Box<dyn Error>> {
    let b: fn(&[f64]) -> f64 = |x| -9.81 * x[0].sin() - 0.8 * x[1] + 3.0;
    let g: fn(&[f64]) -> f64 = |x| 2.0 + x[0].cos();
    Ok(NormalFormPlant::new(2, b, g, 1.0)?)
}

/// Run the team with the law's NN term given by `nn` (unused for `LawVariant::NoNn`), and
/// return its `summary.json` contents.
fn fly<A: Approximator + 'static>(
    graph: &Graph,
    nn: Arc<A>,
    variant: LawVariant,
) -> Result<Summary, Box<dyn Error>> {
    let params = SyncLawParams {
        lambda: vec![3.0],
        k: 2.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 20.0,
        sigma2: 0.01,
        u_max: 50.0,
        control_direction: 1.0,
        discretisation: Discretisation::Euler,
        variant,
    }
    .validate()?;
    let law = SyncLaw::new(&params, nn, 0)?;
    let team: Team<Pendulum, SyncLaw<A>> = Team {
        plants: vec![pendulum()?; FOLLOWERS],
        laws: vec![law; FOLLOWERS],
        initial_states: vec![
            vec![0.8, 0.0],
            vec![0.2, 0.5],
            vec![-0.3, 0.0],
            vec![1.2, -0.5],
        ],
    };
    // y_d: 4 / (s + 2)² driven by 0.5 + 0.6 sin(1.5 t), starting at rest at 0.5.
    let h_ref = Sinusoid {
        offset: 0.5,
        amplitude: 0.6,
        frequency: 1.5,
        phase: 0.0,
    };
    let reference = FilterReference::new(&[1.0, 4.0, 4.0], 4.0, h_ref)?;
    let setup = RunSetup::new(
        "pendulums",
        graph,
        PERIOD,
        HORIZON,
        reference,
        vec![0.5, 0.0],
    )?
    .with_record(10, (1..=FOLLOWERS).collect())?
    .with_metrics_after(AFTER)?;
    Ok(run(&setup, team, &mut [])?.summary(&setup))
}

/// The library's 30-node Halton RBF network on `Z = (y, y', z̄1, z̄2, y_r'')`, five inputs
/// in normalised units.
fn rbf_network() -> Result<RbfNetwork, Box<dyn Error>> {
    let spec = RbfSpec {
        inputs: 5,
        nodes: Some(30),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: Some(vec![0.5, 0.0, 0.0, 0.0, 0.0]),
        scale: Some(vec![1.0, 1.0, 0.2, 0.5, 2.0]),
    };
    Ok(spec.validate()?)
}

/// The largest `||ψ|² − 11|` of the Fourier basis over a few inputs.
fn psi_square_error(fourier: &AdditiveFourier) -> f64 {
    let mut psi = vec![0.0; fourier.num_basis()];
    let mut worst = 0.0f64;
    for z in [
        [0.5, 0.0, 0.0, 0.0, 0.0],
        [3.0, -2.0, 0.1, 0.4, 1.0],
        [-7.0, 5.0, 2.0, -1.0, 9.0],
    ] {
        fourier.basis(&z, &mut psi);
        worst = worst.max((psi.iter().map(|p| p * p).sum::<f64>() - 11.0).abs());
    }
    worst
}

/// One line of a run's summary: status, errors, per-agent maxima, adaptation maxima.
fn print_run(name: &str, s: &Summary) {
    let per_agent: Vec<String> = s
        .tracking
        .per_agent
        .iter()
        .map(|a| format!("{:.2e}", a.max_abs_error))
        .collect();
    println!(
        "  {name:<29} {}: max |y − y_d| = {:.3e}, rms {:.3e}, per agent [{}], \
         max ‖θ̂‖ = {:.2}, max φ̂ = {:.2}",
        s.status,
        s.tracking.max_abs_error,
        s.tracking.rms_error,
        per_agent.join(", "),
        s.adaptation.max("theta_norm").unwrap_or(f64::NAN),
        s.adaptation.max("phi_hat").unwrap_or(f64::NAN)
    );
}

fn main() -> Result<(), Box<dyn Error>> {
    let rbf = Arc::new(rbf_network()?);
    // Two harmonics per input: 1 + 2·2·5 = 21 functions, |ψ|² = 1 + 2·5 = 11 everywhere.
    let fourier = Arc::new(AdditiveFourier {
        offset: vec![0.5, 0.0, 0.0, 0.0, 0.0],
        scale: vec![1.0, 1.0, 0.2, 0.5, 2.0],
        order: 2,
    });
    let worst = psi_square_error(&fourier);
    println!(
        "additive Fourier basis: {} inputs, {} functions, ||ψ|² − 11| ≤ {worst:.1e}; \
         RBF network: {} functions",
        fourier.input_dim(),
        fourier.num_basis(),
        rbf.num_basis()
    );
    let edges = [(0, 1), (1, 2), (2, 3), (1, 3), (3, 4)];
    let graph = Graph::new(
        FOLLOWERS,
        edges.map(|(from, to)| Edge {
            from,
            to,
            weight: 1.0,
        }),
    )?;
    let runs = [
        (
            "additive Fourier (user type)",
            fly(&graph, fourier, LawVariant::Synchronised)?,
        ),
        (
            "RbfNetwork (synctrack-nn)",
            fly(&graph, Arc::clone(&rbf), LawVariant::Synchronised)?,
        ),
        ("no NN term", fly(&graph, rbf, LawVariant::NoNn)?),
    ];
    println!("four pendulums, paper law, {HORIZON} s, errors over t ≥ {AFTER} s:");
    for (name, s) in &runs {
        print_run(name, s);
    }

    let error = |k: usize| runs[k].1.tracking.max_abs_error;
    let (custom, library, plain) = (error(0), error(1), error(2));
    let checks = [
        (worst < 1e-12, "|ψ|² of the Fourier basis is 11 everywhere"),
        (
            runs.iter().all(|(_, s)| s.status == "ok"),
            "every run completes",
        ),
        (
            custom < 0.01,
            "the user approximator keeps every error below 1 cm",
        ),
        (
            library < 0.01,
            "the RBF network keeps every error below 1 cm",
        ),
        (
            custom < plain && library < plain,
            "both approximators beat the law without NN",
        ),
    ];
    for (ok, claim) in checks {
        if !ok {
            return Err(format!("check failed: {claim}").into());
        }
    }
    println!("ok: {} checks passed", checks.len());
    Ok(())
}
