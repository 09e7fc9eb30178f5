//! A new plant from f, g and h alone: the altitude channel of a quadrotor, put into normal
//! form by automatic differentiation and flown by the paper's law.
//!
//! State `x = (z, w, ω)`: altitude (m), vertical speed (m/s) and rotor speed (rad/s); input
//! `u`, the throttle command in % relative to the hover throttle (the speed controller adds
//! the nominal 50 %, so `u ∈ [−50, 50]` is the whole throttle range). Thrust `c_T ω²`, linear
//! drag `c_d w`, a first-order motor that settles at `ω_h + k_m u`:
//!
//! ```text
//! z' = w
//! w' = c_T ω² / m − g₀ − (c_d / m) w
//! ω' = (ω_h + k_m u − ω) / τ,          y = z
//! ```
//!
//! [`Quadrotor`] (synctrack-plant; the model behind the scenario plant `quadrotor_altitude`)
//! writes only `f(x)`, `g(x)` and `h(x)`, once, generic over the dual-number type `D`
//! ([`synctrack_plant::ControlAffineSystem`]); [`QuadrotorParams::validate`] wraps it in
//! [`synctrack_plant::AutoNormalForm`] (the plant [`QuadrotorAltitude`]), which finds the
//! relative degree and computes `y, y', y''`, `b(x)` and `g(x)` of `y''' = b(x) + g(x) u` by
//! nested dual numbers. The program confirms the relative degree over a spread of rotor
//! speeds, prints it and checks everything against the hand derivation, written here from
//! the model's parameters ([`Quadrotor::params`], [`Quadrotor::thrust`]):
//!
//! ```text
//! y'' = c_T ω² / m − g₀ − (c_d / m) w
//! b   = 2 c_T ω (ω_h − ω) / (m τ) − (c_d / m) y''
//! g   = 2 c_T k_m ω / (m τ)
//! ```
//!
//! (the gain depends on the state, and vanishes at ω = 0, where the relative degree is not
//! defined: the program shows that error too). Then three quadrotors on the chain
//! `0 → 1 → 2 → 3`, each with [`SyncLaw`] and a 30-node RBF network, track a filtered sine,
//! flown by [`synctrack_sim::run`] on a [`RunSetup`]; the errors are the run's metrics.
//!
//! Exits with status 1 if the relative degree is not 3, the automatic and hand values differ
//! by more than 1e-12 (relative), the run does not complete or some quadrotor is more than
//! 5 mm off `y_d` after 10 s.
//!
//! Run with `cargo run -p synctrack-examples --example auto_normal_form_quadrotor`.

use std::error::Error;
use std::sync::Arc;

use synctrack_control::{Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_graph::generate;
use synctrack_nn::{CentreLayout, RbfSpec};
use synctrack_plant::{Plant, Quadrotor, QuadrotorAltitude, QuadrotorParams, relative_degree_at};
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{RunOutcome, RunSetup, Team, run};

const FOLLOWERS: usize = 3;
const PERIOD: f64 = 1e-3;
const HORIZON: f64 = 20.0;
/// Errors count from this time on (s).
const AFTER: f64 = 10.0;

fn check(ok: bool, claim: &str) -> Result<(), Box<dyn Error>> {
    if ok {
        Ok(())
    } else {
        Err(format!("check failed: {claim}").into())
    }
}

/// The hand derivation for `q`: `(y, y', y'')` and `(b, g)` at `x`.
fn hand_normal_form(q: &Quadrotor, x: &[f64]) -> ([f64; 3], (f64, f64)) {
    let p = q.params();
    let (m, ct, cd, tau, km) = (p.mass, q.thrust(), p.drag, p.tau, p.motor_gain);
    let (w, omega) = (x[1], x[2]);
    let y2 = ct * omega * omega / m - p.gravity - cd / m * w;
    let b = 2.0 * ct * omega * (p.hover_speed - omega) / (m * tau) - cd / m * y2;
    let g = 2.0 * ct * km * omega / (m * tau);
    ([x[0], w, y2], (b, g))
}

/// The plant crate's quadrotor (default parameters: 1 kg, hovering at 400 rad/s), its normal
/// form confirmed over a spread of rotor speeds, checked against the hand derivation.
fn normal_form() -> Result<QuadrotorAltitude, Box<dyn Error>> {
    let samples = [[0.0, -3.0, 100.0], [5.0, 2.0, 700.0], [-1.0, 0.5, 1400.0]];
    let plant = QuadrotorParams::default()
        .validate()?
        .verified_over(samples)?;
    println!(
        "quadrotor altitude: relative degree {}, control direction {:+}, internal dim {}",
        plant.relative_degree(),
        plant.control_direction(),
        plant.internal_dim()
    );
    check(
        plant.relative_degree() == 3 && plant.control_direction() == 1.0,
        "relative degree 3 and a positive control direction",
    )?;

    let rel = |a: f64, e: f64| (a - e).abs() / e.abs().max(1.0);
    let mut worst = 0.0f64;
    for x in [[1.3, -0.4, 450.0], [0.7, 1.2, 250.0]] {
        let mut derivs = [0.0; 3];
        plant.output_derivatives(&x, &mut derivs);
        let (b, g) = plant.normal_form(&x);
        let (hand, (hb, hg)) = hand_normal_form(plant.system(), &x);
        println!("at x = {x:?}:");
        for (k, (a, e)) in derivs.iter().zip(hand).enumerate() {
            println!("  y^({k}) = {a:+.15e}   hand {e:+.15e}");
            worst = worst.max(rel(*a, e));
        }
        println!("  b     = {b:+.15e}   hand {hb:+.15e}");
        println!("  g     = {g:+.15e}   hand {hg:+.15e}");
        worst = worst.max(rel(b, hb)).max(rel(g, hg));
    }
    println!("largest relative difference {worst:.1e}");
    check(
        worst <= 1e-12,
        "automatic and hand normal forms agree to 1e-12",
    )?;

    // With the rotors stopped, g(x) and every L_g L_f^k h vanish: no relative degree.
    match relative_degree_at::<Quadrotor, 8>(plant.system(), &[1.0, 0.0, 0.0], 1e-10) {
        Ok((rho, _)) => Err(format!("expected no relative degree at ω = 0, got {rho}").into()),
        Err(e) => {
            println!("at ω = 0: {e}");
            Ok(plant)
        }
    }
}

/// Three quadrotors on a chain, hovering at 1.2, 1.6 and 1.8 m, with the paper's law and an
/// RBF network on `Z = (y, y', y'', z̄1, z̄2, z̄3, y_r''')`, tracking `8 / (s + 2)³` driven by
/// `1.5 + 0.5 sin(0.8 t)` from rest at 1.5 m.
fn fly(plant: QuadrotorAltitude) -> Result<(RunSetup, RunOutcome), Box<dyn Error>> {
    let nn = RbfSpec {
        inputs: 7,
        nodes: Some(30),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: Some(vec![1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        scale: Some(vec![1.0, 1.0, 5.0, 0.2, 0.5, 2.0, 10.0]),
    }
    .validate()?;
    let params = SyncLawParams {
        lambda: vec![4.0, 4.0], // (p + 2)²
        k: 10.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 50.0,
        sigma2: 0.01,
        u_max: 50.0, // % throttle around hover
        control_direction: plant.control_direction(),
        discretisation: Discretisation::Euler,
        variant: LawVariant::Synchronised,
    }
    .validate()?;
    let law = SyncLaw::new(&params, Arc::new(nn), plant.internal_dim())?;
    let initial_states = [1.2, 1.6, 1.8].map(|z| plant.system().hover(z).to_vec());
    let team = Team {
        plants: vec![plant; FOLLOWERS],
        laws: vec![law; FOLLOWERS],
        initial_states: initial_states.to_vec(),
    };
    let h_ref = Sinusoid {
        offset: 1.5,
        amplitude: 0.5,
        frequency: 0.8,
        phase: 0.0,
    };
    let reference = FilterReference::new(&[1.0, 6.0, 12.0, 8.0], 8.0, h_ref)?;
    let graph = generate::chain(FOLLOWERS)?;
    let setup = RunSetup::new(
        "quadrotors",
        &graph,
        PERIOD,
        HORIZON,
        reference,
        vec![1.5, 0.0, 0.0],
    )?
    .with_record(10, (1..=FOLLOWERS).collect())?
    .with_metrics_after(AFTER)?;
    let outcome = run(&setup, team, &mut [])?;
    Ok((setup, outcome))
}

fn main() -> Result<(), Box<dyn Error>> {
    let plant = normal_form()?;
    let (setup, outcome) = fly(plant)?;
    let summary = outcome.summary(&setup);
    println!(
        "three quadrotors on 0 → 1 → 2 → 3, paper law, {HORIZON} s: status {}, t_final {} s",
        summary.status, summary.t_final
    );
    for a in &summary.tracking.per_agent {
        println!(
            "  quadrotor {}: max |y − y_d| = {:.3e} m, rms {:.3e} m over t ≥ {AFTER} s",
            a.agent, a.max_abs_error, a.rms_error
        );
    }
    println!(
        "  max |u| = {:.1} %, saturated fraction {:.4}, max ‖θ̂‖ = {:.2}, max φ̂ = {:.2}",
        summary.control.max_abs_u,
        summary.control.saturated_fraction,
        summary.adaptation.max("theta_norm").unwrap_or(f64::NAN),
        summary.adaptation.max("phi_hat").unwrap_or(f64::NAN)
    );
    check(outcome.error.is_none(), "the run completes")?;
    check(
        summary.tracking.max_abs_error < 0.005,
        "every quadrotor within 5 mm of y_d after 10 s",
    )?;
    println!("ok: all checks passed");
    Ok(())
}
