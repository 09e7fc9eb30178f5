//! One X-Cell 50 helicopter tracking the leader's filter with the paper's adaptive NN law.
//!
//! Everything `scenarios/paper.json` wires for six helicopters, built by hand for one: the
//! plant ([`XCell50`] with `throttle_pitch = 0.22` rad, as the paper scenario sets it), the
//! 40-node Halton [`RbfNetwork`] on the ten inputs `Z = (x, η, z̄, y_r'''')`, the law
//! [`SyncLaw`] with the paper's gains, the leader's fourth-order [`FilterReference`] driven by
//! `h_ref = 5.5 − 0.5 sin t`, and the graph `0 → 1` (the only follower hears the leader, so
//! its reference is `y_d` itself). The [`Runner`] samples at 1 ms and integrates with RK4; a
//! [`TraceRecorder`] keeps every 10th sample.
//!
//! The helicopter starts 1.2 m below the leader (follower 1 of the paper). The program prints
//! the largest tracking error `|y − y_d|` over `t ≥ 5 s` and over the last 5 s, the input and
//! adaptation ranges, and exits with status 1 unless the error after 5 s is below 1 cm, over
//! the last 5 s below 5 mm, the input never saturated after 5 s and the rotor speed stayed
//! within 5 rad/s of its trim (a run gives about 1.8 mm, 85 mrad and ±0.3 rad/s).
//!
//! Run with `cargo run -p synctrack-examples --example one_agent`.

use std::error::Error;
use std::sync::Arc;

use synctrack_control::{ControlLaw, Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_nn::{CentreLayout, RbfNetwork, RbfSpec};
use synctrack_plant::{Plant, XCell50, XCell50Params};
use synctrack_sim::comm::{CommModel, Topology};
use synctrack_sim::observe::TraceRecorder;
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{NoDisturbance, RunConfig, Runner, Team};

/// Sample period T (s), as in the paper.
const PERIOD: f64 = 1e-3;
/// Simulated time (s).
const HORIZON: f64 = 20.0;
/// Errors count from this time on (s), as `metrics.after` in the paper scenario.
const AFTER: f64 = 5.0;

/// The paper's RBF network (`controller.nn` of `scenarios/paper.json`).
fn paper_network() -> Result<RbfNetwork, Box<dyn Error>> {
    let spec = RbfSpec {
        inputs: 10,
        nodes: Some(40),
        layout: CentreLayout::Halton { start: 1 },
        width: 2.0,
        // Z = (y, y', y'', y''', z3, z̄1, z̄2, z̄3, z̄4, y_r''''), normalised as (Z − offset) / scale.
        offset: Some(vec![5.5, 0.0, 0.0, 0.0, 95.3567, 0.0, 0.0, 0.0, 0.0, 0.0]),
        scale: Some(vec![
            1.0, 1.0, 10.0, 100.0, 1.0, 0.2, 1.0, 10.0, 100.0, 1000.0,
        ]),
    };
    Ok(spec.validate()?)
}

/// The paper's gains (`controller` of `scenarios/paper.json`).
fn paper_law_params() -> SyncLawParams {
    SyncLawParams {
        lambda: vec![64.0, 48.0, 12.0], // (p + 4)^3
        k: 3.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 100.0,
        sigma2: 0.01,
        u_max: 400.0, // mrad
        control_direction: -1.0,
        discretisation: Discretisation::Euler,
        variant: LawVariant::Synchronised,
    }
}

/// The leader: `150.056 / (s⁴ + 12.6 s³ + 64.19 s² + 154.35 s + 150.056)` driven by
/// `h_ref(t) = 5.5 − 0.5 sin t`, starting at rest at 5.5 m.
fn paper_reference() -> (FilterReference, Vec<f64>) {
    let h_ref = Sinusoid {
        offset: 5.5,
        amplitude: -0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let filter = FilterReference::new(&[1.0, 12.6, 64.19, 154.35, 150.056], 150.056, h_ref);
    (filter, vec![5.5, 0.0, 0.0, 0.0])
}

fn main() -> Result<(), Box<dyn Error>> {
    let heli = XCell50Params {
        throttle_pitch: Some(0.22),
        ..XCell50Params::default()
    }
    .validate()?;
    let trim = heli.trim();
    let params = paper_law_params().validate()?;
    let law = SyncLaw::new(&params, Arc::new(paper_network()?), heli.internal_dim())?;
    let u_max = law.input_limit();

    // Follower 1 hears node 0 (the leader) with weight 1.
    let comm = CommModel::ideal(Topology::from_edges(1, &[(0, 1, 1.0)]));
    let team: Team<XCell50, SyncLaw<RbfNetwork>> = Team {
        plants: vec![heli],
        laws: vec![law],
        // (altitude, vertical speed, rotor speed, collective pitch, pitch rate)
        initial_states: vec![vec![4.3, 0.0, 95.3567, 0.222, 0.0]],
    };
    let (reference, reference_state) = paper_reference();
    let last_sample = (HORIZON / PERIOD).round() as u64;
    let mut runner = Runner::new(
        team,
        Box::new(reference),
        reference_state,
        comm,
        NoDisturbance,
        RunConfig::new(PERIOD, last_sample),
    )?;
    let mut recorder = TraceRecorder::new(10, vec![1]);
    recorder.set_u_limit(u_max);
    let stats = runner.run(&mut [&mut recorder])?;
    let trace = recorder.into_trace();
    let agent = &trace.agents[0];

    let max_error = |from: f64| {
        trace
            .t
            .iter()
            .zip(agent.y.iter().zip(&trace.y_d))
            .filter(|(t, _)| **t >= from)
            .map(|(_, (y, y_d))| (y - y_d).abs())
            .fold(0.0f64, f64::max)
    };
    let after = |series: &[f64]| -> Vec<f64> {
        trace
            .t
            .iter()
            .zip(series)
            .filter(|(t, _)| **t >= AFTER)
            .map(|(_, v)| *v)
            .collect()
    };
    let abs_max = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (e_after, e_late) = (max_error(AFTER), max_error(HORIZON - 5.0));
    let u_all = abs_max(&agent.u);
    let u_after = abs_max(&after(&agent.u));
    let theta_max = agent.theta_norm.iter().copied().fold(0.0, f64::max);
    let (eta_min, eta_max) = agent
        .eta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let last = trace.len() - 1;

    println!(
        "one X-Cell 50, paper law, {} samples of {} ms ({} recorded)",
        stats.control_steps,
        PERIOD * 1e3,
        trace.len()
    );
    println!(
        "trim: rotor speed {:.4} rad/s, pitch {:.4} rad, u {:.3} mrad",
        trim.rotor_speed, trim.pitch, trim.u
    );
    println!("initial error |y − y_d|         = {:.3} m", max_error(0.0));
    println!("max |y − y_d| over t ≥ {AFTER} s     = {e_after:.3e} m");
    println!(
        "max |y − y_d| over t ≥ {} s    = {e_late:.3e} m",
        HORIZON - 5.0
    );
    println!(
        "|y − y_d| at t = {} s          = {:.3e} m",
        trace.t[last],
        (agent.y[last] - trace.y_d[last]).abs()
    );
    println!(
        "max |u| = {u_all:.1} mrad overall, {u_after:.1} mrad after {AFTER} s (limit {})",
        u_max.unwrap_or(f64::INFINITY)
    );
    println!(
        "max ‖θ̂‖ = {theta_max:.4}, final φ̂ = {:.4}",
        agent.phi_hat[last]
    );
    println!("rotor speed η = z3 in [{eta_min:.4}, {eta_max:.4}] rad/s");

    let checks = [
        (e_after < 0.01, "max |y − y_d| after 5 s is below 1 cm"),
        (
            e_late < 0.005,
            "max |y − y_d| over the last 5 s is below 5 mm",
        ),
        (u_after < 400.0, "the input is not saturated after 5 s"),
        (
            eta_min > trim.rotor_speed - 5.0 && eta_max < trim.rotor_speed + 5.0,
            "the rotor speed stays within 5 rad/s of its trim",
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
