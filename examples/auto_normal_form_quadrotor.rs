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
//! [`Quadrotor`] writes only `f(x)`, `g(x)` and `h(x)`, once, generic over the dual-number
//! type `D` ([`ControlAffineSystem`]); [`AutoNormalForm`] finds the relative degree and
//! computes `y, y', y''`, `b(x)` and `g(x)` of `y''' = b(x) + g(x) u` by nested dual numbers.
//! The program prints the relative degree and checks everything against the hand derivation
//!
//! ```text
//! y'' = c_T ω² / m − g₀ − (c_d / m) w
//! b   = 2 c_T ω (ω_h − ω) / (m τ) − (c_d / m) y''
//! g   = 2 c_T k_m ω / (m τ)
//! ```
//!
//! (the gain depends on the state, and vanishes at ω = 0, where the relative degree is not
//! defined: the program shows that error too). Then three quadrotors on the chain
//! `0 → 1 → 2 → 3`, each with [`SyncLaw`] and a 30-node RBF network, track a filtered sine
//! through the [`Runner`].
//!
//! Exits with status 1 if the relative degree is not 3, the automatic and hand values differ
//! by more than 1e-12 (relative), or some quadrotor is more than 5 mm off `y_d` after 10 s.
//!
//! Run with `cargo run -p synctrack-examples --example auto_normal_form_quadrotor`.

use std::borrow::Cow;
use std::error::Error;
use std::sync::Arc;

use synctrack_control::{Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_graph::generate;
use synctrack_nn::{CentreLayout, RbfNetwork, RbfSpec};
use synctrack_plant::num_dual::DualNum;
use synctrack_plant::{
    AutoNormalForm, ControlAffineSystem, EnvelopeViolation, Limit, Plant, first_non_finite,
    relative_degree_at,
};
use synctrack_sim::comm::{CommModel, Topology};
use synctrack_sim::metrics::MetricsAccumulator;
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{NoDisturbance, RunConfig, Runner, Team};

const FOLLOWERS: usize = 3;
const PERIOD: f64 = 1e-3;
const HORIZON: f64 = 20.0;
/// Errors count from this time on (s).
const AFTER: f64 = 10.0;

/// The altitude channel of a quadrotor (all four rotors lumped into one).
#[derive(Debug, Clone)]
struct Quadrotor {
    /// Mass m (kg).
    mass: f64,
    /// Gravity g₀ (m/s²).
    gravity: f64,
    /// Thrust coefficient c_T (N s²/rad²).
    thrust: f64,
    /// Linear drag c_d (N s/m).
    drag: f64,
    /// Motor time constant τ (s).
    tau: f64,
    /// Motor gain k_m (rad/s per % of throttle).
    motor_gain: f64,
    /// Rotor speed at hover throttle, ω_h (rad/s).
    hover_speed: f64,
}

impl Quadrotor {
    /// 1 kg, hovering at ω = 400 rad/s and 50 % throttle; ±50 % moves ω by ±400 rad/s.
    fn new() -> Self {
        let (mass, gravity, hover) = (1.0, 9.81, 400.0);
        Self {
            mass,
            gravity,
            thrust: mass * gravity / (hover * hover),
            drag: 0.3,
            tau: 0.05,
            motor_gain: hover / 50.0,
            hover_speed: hover,
        }
    }

    /// The hand derivation: `(y, y', y'')` and `(b, g)` at `x`.
    fn hand_normal_form(&self, x: &[f64]) -> ([f64; 3], (f64, f64)) {
        let (m, ct, cd, tau, km) = (self.mass, self.thrust, self.drag, self.tau, self.motor_gain);
        let (w, omega) = (x[1], x[2]);
        let y2 = ct * omega * omega / m - self.gravity - cd / m * w;
        let b = 2.0 * ct * omega * (self.hover_speed - omega) / (m * tau) - cd / m * y2;
        let g = 2.0 * ct * km * omega / (m * tau);
        ([x[0], w, y2], (b, g))
    }
}

impl ControlAffineSystem for Quadrotor {
    fn state_dim(&self) -> usize {
        3
    }
    fn drift<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], f: &mut [D]) {
        f[0] = x[1];
        f[1] =
            x[2] * x[2] * (self.thrust / self.mass) - self.gravity - x[1] * (self.drag / self.mass);
        f[2] = (-x[2] + self.hover_speed) * (1.0 / self.tau);
    }
    fn input_field<D: DualNum<Primitive = f64> + Copy>(&self, _x: &[D], g: &mut [D]) {
        g[0] = D::from(0.0);
        g[1] = D::from(0.0);
        g[2] = D::from(self.motor_gain / self.tau);
    }
    fn output<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D]) -> D {
        x[0]
    }
    /// The model holds while the rotors spin forwards (g > 0) and below their limit.
    fn envelope_violation(&self, x: &[f64]) -> Option<EnvelopeViolation> {
        let bound = |value: f64, limit: Limit| EnvelopeViolation {
            index: 2,
            quantity: self.state_label(2),
            value,
            limit,
        };
        first_non_finite(x)
            .or_else(|| (x[2] <= 20.0).then(|| bound(x[2], Limit::Min(20.0))))
            .or_else(|| (x[2] > 1500.0).then(|| bound(x[2], Limit::Max(1500.0))))
    }
    fn state_label(&self, index: usize) -> Cow<'static, str> {
        Cow::Borrowed(match index {
            0 => "altitude z (m)",
            1 => "vertical speed w (m/s)",
            2 => "rotor speed ω (rad/s)",
            _ => "x[?]",
        })
    }
}

fn check(ok: bool, claim: &str) -> Result<(), Box<dyn Error>> {
    if ok {
        Ok(())
    } else {
        Err(format!("check failed: {claim}").into())
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    // The normal form, found at the hover and confirmed over a spread of rotor speeds.
    let hover = [1.5, 0.0, 400.0];
    let samples = [[0.0, -3.0, 100.0], [5.0, 2.0, 700.0], [-1.0, 0.5, 1400.0]];
    let plant: AutoNormalForm<Quadrotor> =
        AutoNormalForm::new(Quadrotor::new(), &hover)?.verified_over(samples)?;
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
        let (hand, (hb, hg)) = plant.system().hand_normal_form(&x);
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
        Ok((rho, _)) => {
            return Err(format!("expected no relative degree at ω = 0, got {rho}").into());
        }
        Err(e) => println!("at ω = 0: {e}"),
    }

    // Closed loop: three quadrotors on a chain, the paper's law with an RBF network on
    // Z = (y, y', y'', z̄1, z̄2, z̄3, y_r''').
    let nn: RbfNetwork = RbfSpec {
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
    let team = Team {
        plants: vec![plant; FOLLOWERS],
        laws: vec![law; FOLLOWERS],
        initial_states: vec![
            vec![1.2, 0.0, 400.0],
            vec![1.6, 0.0, 400.0],
            vec![1.8, 0.0, 400.0],
        ],
    };
    // y_d: 8 / (s + 2)³ driven by 1.5 + 0.5 sin(0.8 t), starting at rest at 1.5 m.
    let h_ref = Sinusoid {
        offset: 1.5,
        amplitude: 0.5,
        frequency: 0.8,
        phase: 0.0,
    };
    let reference = FilterReference::new(&[1.0, 6.0, 12.0, 8.0], 8.0, h_ref);
    let mut runner = Runner::new(
        team,
        Box::new(reference),
        vec![1.5, 0.0, 0.0],
        CommModel::ideal(Topology::from_graph(&generate::chain(FOLLOWERS)?)),
        NoDisturbance,
        RunConfig::new(PERIOD, (HORIZON / PERIOD).round() as u64),
    )?;
    let mut metrics = MetricsAccumulator::new(FOLLOWERS, 10, AFTER);
    runner.run(&mut [&mut metrics])?;
    let m = metrics.metrics();
    println!("three quadrotors on 0 → 1 → 2 → 3, paper law, {HORIZON} s:");
    for a in &m.tracking.per_agent {
        println!(
            "  quadrotor {}: max |y − y_d| = {:.3e} m, rms {:.3e} m over t ≥ {AFTER} s",
            a.agent, a.max_abs_error, a.rms_error
        );
    }
    println!(
        "  max |u| = {:.1} %, saturated fraction {:.4}, max ‖θ̂‖ = {:.2}, max φ̂ = {:.2}",
        m.control.max_abs_u,
        m.control.saturated_fraction,
        m.adaptation.max_theta_norm,
        m.adaptation.max_phi_hat
    );
    check(
        m.tracking.max_abs_error < 0.005,
        "every quadrotor within 5 mm of y_d after 10 s",
    )?;
    println!("ok: all checks passed");
    Ok(())
}
