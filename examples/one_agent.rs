//! One X-Cell 50 helicopter tracking the leader's filter with the paper's adaptive NN law.
//!
//! Everything `scenarios/paper.json` wires for six helicopters, built by hand for one: the
//! plant ([`XCell50`] with `throttle_pitch = 0.22` rad, as the paper scenario sets it), the
//! 40-node Halton [`RbfNetwork`] on the ten inputs `Z = (x, η, z̄, y_r'''')`, the law
//! [`SyncLaw`] with the paper's gains, the leader's fourth-order [`FilterReference`] driven by
//! `h_ref = 5.5 − 0.5 sin t`, and the graph `0 → 1` (the only follower hears the leader, so
//! its reference is `y_d` itself). A [`RunSetup`] holds the rest of the run (1 ms samples,
//! RK4, every 10th sample recorded, errors from 5 s on) and [`synctrack_sim::run`] flies the
//! hand-made [`Team`] with the same trace, metrics and `summary.json` a scenario file gets.
//! A second [`MetricsAccumulator`], passed as an extra observer, measures the last 5 s.
//!
//! The helicopter starts 1.2 m below the leader (follower 1 of the paper). The program prints
//! the largest tracking error `|y − y_d|` over `t ≥ 5 s` and over the last 5 s, the input and
//! adaptation ranges, and exits with status 1 unless the run completes without warnings, the
//! error after 5 s is below 1 cm, over the last 5 s below 5 mm, the input never saturated
//! after 5 s and the rotor speed stayed within 5 rad/s of its trim (a run gives about
//! 1.8 mm and ±0.3 rad/s).
//!
//! Run with `cargo run -p synctrack-examples --example one_agent`.

use std::error::Error;
use std::sync::Arc;

use synctrack_control::{ControlLaw, Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_graph::generate;
use synctrack_nn::{CentreLayout, RbfNetwork, RbfSpec};
use synctrack_plant::{Plant, Trim, XCell50, XCell50Params};
use synctrack_sim::metrics::{Metrics, MetricsAccumulator};
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{RunOutcome, RunSetup, Team, run};

/// Sample period T (s), as in the paper.
const PERIOD: f64 = 1e-3;
/// Simulated time (s).
const HORIZON: f64 = 20.0;
/// Errors count from this time on (s), as `metrics.after` in the paper scenario.
const AFTER: f64 = 5.0;
/// The last this many seconds are measured separately.
const LATE: f64 = 5.0;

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

/// The run: 1 ms samples for 20 s on the graph `0 → 1`, led by
/// `150.056 / (s⁴ + 12.6 s³ + 64.19 s² + 154.35 s + 150.056)` driven by
/// `h_ref(t) = 5.5 − 0.5 sin t` from rest at 5.5 m; every 10th sample recorded, errors from
/// 5 s on.
fn paper_setup() -> Result<RunSetup, Box<dyn Error>> {
    let h_ref = Sinusoid {
        offset: 5.5,
        amplitude: -0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let filter = FilterReference::new(&[1.0, 12.6, 64.19, 154.35, 150.056], 150.056, h_ref)?;
    // Follower 1 hears node 0 (the leader) with weight 1.
    let graph = generate::chain(1)?;
    let setup = RunSetup::new(
        "one_agent",
        &graph,
        PERIOD,
        HORIZON,
        filter,
        vec![5.5, 0.0, 0.0, 0.0],
    )?
    .with_record(10, vec![1])?
    .with_metrics_after(AFTER)?;
    Ok(setup)
}

/// The hand-made team: X-Cell 50s with the paper's law.
type PaperTeam = Team<XCell50, SyncLaw<RbfNetwork>>;

/// One X-Cell 50 with the paper's law, 1.2 m below the leader, and its trim.
fn paper_team() -> Result<(PaperTeam, Trim), Box<dyn Error>> {
    let heli = XCell50Params {
        throttle_pitch: Some(0.22),
        ..XCell50Params::default()
    }
    .validate()?;
    let trim = heli.trim();
    let params = paper_law_params().validate()?;
    let law = SyncLaw::new(&params, Arc::new(paper_network()?), heli.internal_dim())?;
    let team = Team {
        plants: vec![heli],
        laws: vec![law],
        // (altitude, vertical speed, rotor speed, collective pitch, pitch rate)
        initial_states: vec![vec![4.3, 0.0, 95.3567, 0.222, 0.0]],
    };
    Ok((team, trim))
}

/// Print what the run gave: the summary's tracking, control, adaptation and internal
/// numbers, the last-5-s metrics, and a few points of the trace.
fn report(setup: &RunSetup, outcome: &RunOutcome, late: &Metrics, trim: &Trim) {
    let summary = outcome.summary(setup);
    let (m, trace) = (&outcome.metrics, &outcome.trace);
    let agent = &trace.agents[0];
    let last = trace.len() - 1;
    let phi = trace
        .diagnostic_index("phi_hat")
        .map(|d| agent.diagnostics[d][last]);
    let opt = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.4}"));
    println!(
        "one X-Cell 50, paper law: status {}, {} samples of {} ms ({} recorded), \
         spanning tree {}, {:.2e} agent-steps/s",
        summary.status,
        outcome.stats.control_steps,
        PERIOD * 1e3,
        trace.len(),
        summary.topology[0].spanning_tree,
        summary.performance.agent_steps_per_s
    );
    println!(
        "trim: rotor speed {:.4} rad/s, pitch {:.4} rad, u {:.3} mrad",
        trim.rotor_speed, trim.pitch, trim.u
    );
    println!(
        "initial error |y − y_d|         = {:.3} m",
        (agent.y[0] - trace.y_d[0]).abs()
    );
    println!(
        "max |y − y_d| over t ≥ {AFTER} s     = {:.3e} m (rms {:.3e} m, {} samples)",
        m.tracking.max_abs_error, m.tracking.rms_error, m.tracking.samples
    );
    println!(
        "max |y − y_d| over t ≥ {} s    = {:.3e} m",
        late.tracking.after, late.tracking.max_abs_error
    );
    println!(
        "max |u| = {:.1} mrad (limit {}), saturated in {:.3} of the samples, {:.3} after {AFTER} s",
        m.control.max_abs_u,
        trace.u_limit.unwrap_or(f64::INFINITY),
        m.control.saturated_fraction,
        m.control.saturated_fraction_after
    );
    println!(
        "max ‖θ̂‖ = {}, max φ̂ = {}, final φ̂ = {}",
        opt(m.adaptation.max("theta_norm")),
        opt(m.adaptation.max("phi_hat")),
        opt(phi)
    );
    println!(
        "rotor speed η = z3 in [{:.4}, {:.4}] rad/s",
        m.internal.min, m.internal.max
    );
    for w in &summary.warnings {
        println!("warning: {w}");
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let setup = paper_setup()?;
    let (team, trim) = paper_team()?;
    // The last 5 s, over every sample like the setup's own metrics.
    let mut late = MetricsAccumulator::new(
        setup.followers(),
        1,
        HORIZON - LATE,
        team.laws[0].diagnostic_names(),
    );
    let outcome = run(&setup, team, &mut [&mut late])?;
    let late = late.metrics();
    report(&setup, &outcome, &late, &trim);

    let m = &outcome.metrics;
    let checks = [
        (
            outcome.error.is_none() && outcome.summary(&setup).warnings.is_empty(),
            "the run completes without warnings",
        ),
        (
            m.tracking.max_abs_error < 0.01,
            "max |y − y_d| after 5 s is below 1 cm",
        ),
        (
            late.tracking.max_abs_error < 0.005,
            "max |y − y_d| over the last 5 s is below 5 mm",
        ),
        (
            m.control.saturated_fraction_after == 0.0,
            "the input is not saturated after 5 s",
        ),
        (
            m.internal.min > trim.rotor_speed - 5.0 && m.internal.max < trim.rotor_speed + 5.0,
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
