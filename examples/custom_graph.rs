//! Build communication graphs, read their Theorem 1 certificates, and fly a team on one.
//!
//! 1. A ring of five followers with a leader link, from [`generate::ring`]: `0 → 1`,
//!    `5 → 1`, `1 → 2 → 3 → 4 → 5`. Its certificate holds, and two of its numbers have closed
//!    forms that the program checks: follower 1 averages the leader and follower 5, so
//!    `ρ(A) = 2^(−1/N)` and `‖L⁻¹‖∞ = 2N + 1` (the expected walk from follower N back to the
//!    leader has 2N steps).
//! 2. A graph in the file format (`Graph::from_json_str`) where followers 4 and 5 only hear
//!    each other: the certificate fails and lists them as unreachable; L is singular, so the
//!    inverse norms are absent. [`RunSetup::new`] refuses to run on it (Theorem 1's
//!    hypothesis), as a scenario file with that graph would be refused.
//! 3. Five X-Cell 50 helicopters with the paper's law on the ring, through a [`RunSetup`]
//!    and [`synctrack_sim::run`]: per-agent errors from the run's metrics (the numbers of
//!    `summary.json`), and at every recorded sample of its trace the check that ties the
//!    certificate to the run. With the local errors `z̄_i = y_i − Σ_j a_ij y_j`
//!    (y_0 = y_d) and the tracking errors `e_i = y_i − y_d`, `z̄ = L_f e` for the followers'
//!    block `L_f` of L, so `|e|∞ ≤ ‖L⁻¹‖∞ |z̄|∞` and `|e|₂ ≤ ‖L⁻¹‖₂ |z̄|₂`: a good local error
//!    is only as good as the graph's gain.
//!
//! A cycle also costs sampling margin. Near the trim, and leaving out the NN term, the law
//! acts on `s` like `s_{k+1} ≈ (I − c L_f) s_k` with the loop gain `c = |g| (k + φ̂/2) T`
//! (`|g|` at the trim), which is stable for
//! `c < c* = min_λ 2 Re λ / |λ|²` over the eigenvalues λ of L
//! ([`synctrack_graph::laplacian_eigenvalues`]). On an acyclic graph (the paper's) every λ is
//! 1 and `c* = 2`; on this ring `c* ≈ 1.08`. The bound estimate φ̂ grows during the transient,
//! and at the paper's `T = 1 ms` it pushes `c` past 1.08: the same team on this ring then
//! saturates and never settles (the program shows it, with the summary's saturation
//! warning, without checking it). At `T = 0.25 ms` the team tracks, and the program checks
//! that the peak loop gain stayed below `c*`.
//!
//! Exits with status 1 if a closed form, the failing certificate, the refusal, the bounds,
//! the margin or the tracking at `T = 0.25 ms` (a completed run, every helicopter within
//! 3 cm after 10 s) do not hold.
//!
//! Run with `cargo run -p synctrack-examples --example custom_graph`.

use std::error::Error;
use std::sync::Arc;

use synctrack_control::{Discretisation, LawVariant, SyncLaw, SyncLawParams};
use synctrack_graph::{Certificate, Graph, generate, laplacian_eigenvalues};
use synctrack_nn::{CentreLayout, RbfNetwork, RbfSpec};
use synctrack_plant::{Plant, XCell50, XCell50Params};
use synctrack_sim::reference::{FilterReference, Sinusoid};
use synctrack_sim::{RunOutcome, RunSetup, Team, Trace, run};

const FOLLOWERS: usize = 5;
/// Simulated time (s).
const HORIZON: f64 = 15.0;
/// Recording interval (s).
const RECORD: f64 = 0.01;
/// Errors count from this time on (s).
const AFTER: f64 = 10.0;

fn check(ok: bool, claim: &str) -> Result<(), Box<dyn Error>> {
    if ok {
        Ok(())
    } else {
        Err(format!("check failed: {claim}").into())
    }
}

fn show(name: &str, c: &Certificate) {
    let opt = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.6}"));
    println!("{name}: {} followers, {} edges", c.followers, c.edges);
    println!(
        "  spanning_tree {}  unreachable {:?}  m_matrix {}  nonsingular {}  acyclic {}",
        c.spanning_tree, c.unreachable, c.m_matrix, c.nonsingular, c.acyclic
    );
    println!(
        "  ρ(A) {}  min Re λ(L) {}  ‖L⁻¹‖₂ {}  ‖L⁻¹‖∞ {}  xᵀLx > 0: {:?}",
        opt(c.spectral_radius_a),
        opt(c.min_real_eig_l),
        opt(c.inv_l_norm2),
        opt(c.inv_l_norm_inf),
        c.symmetric_part_positive_definite
    );
}

/// The paper's 40-node Halton network on `Z = (x, η, z̄, y_r'''')`.
fn paper_network() -> Result<RbfNetwork, Box<dyn Error>> {
    Ok(RbfSpec {
        inputs: 10,
        nodes: Some(40),
        layout: CentreLayout::halton(),
        width: 2.0,
        offset: Some(vec![5.5, 0.0, 0.0, 0.0, 95.3567, 0.0, 0.0, 0.0, 0.0, 0.0]),
        scale: Some(vec![
            1.0, 1.0, 10.0, 100.0, 1.0, 0.2, 1.0, 10.0, 100.0, 1000.0,
        ]),
    }
    .validate()?)
}

/// The paper's gains.
fn paper_law_params() -> SyncLawParams {
    SyncLawParams {
        lambda: vec![64.0, 48.0, 12.0],
        k: 3.0,
        gamma1: 1.0,
        sigma1: 0.05,
        gamma2: 100.0,
        sigma2: 0.01,
        u_max: 400.0,
        control_direction: -1.0,
        discretisation: Discretisation::Euler,
        variant: LawVariant::Synchronised,
    }
}

/// The paper's leader: its fourth-order filter driven by `5.5 − 0.5 sin t`, at rest at 5.5 m.
fn paper_reference() -> Result<(FilterReference, Vec<f64>), Box<dyn Error>> {
    let h_ref = Sinusoid {
        offset: 5.5,
        amplitude: -0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let filter = FilterReference::new(&[1.0, 12.6, 64.19, 154.35, 150.056], 150.056, h_ref)?;
    Ok((filter, vec![5.5, 0.0, 0.0, 0.0]))
}

/// The setup of a run on `graph` sampled every `period` seconds: every follower recorded
/// every 10 ms, errors from `AFTER` on.
fn setup(graph: &Graph, period: f64) -> Result<RunSetup, Box<dyn Error>> {
    let (reference, state) = paper_reference()?;
    let every = (RECORD / period).round() as u64;
    let name = format!("ring T = {} ms", period * 1e3);
    Ok(
        RunSetup::new(&name, graph, period, HORIZON, reference, state)?
            .with_record(every, (1..=FOLLOWERS).collect())?
            .with_metrics_after(AFTER)?,
    )
}

/// Fly five X-Cell 50s with the paper's law on `setup`. Returns the outcome and `|g|` at
/// the trim.
fn fly(setup: &RunSetup) -> Result<(RunOutcome, f64), Box<dyn Error>> {
    let heli = XCell50Params {
        throttle_pitch: Some(0.22),
        ..XCell50Params::default()
    }
    .validate()?;
    let g_trim = heli.trim().g.abs();
    let law = SyncLaw::new(
        &paper_law_params().validate()?,
        Arc::new(paper_network()?),
        heli.internal_dim(),
    )?;
    let team: Team<XCell50, SyncLaw<RbfNetwork>> = Team {
        plants: vec![heli; FOLLOWERS],
        laws: vec![law; FOLLOWERS],
        // The paper's first five initial states (altitudes 4.3 … 6.8 m; the leader starts at 5.5).
        initial_states: vec![
            vec![4.3, 0.0, 95.3567, 0.222, 0.0],
            vec![4.8, 0.0, 95.3567, 0.3, 0.0],
            vec![5.9, 0.0, 95.4, 0.22, 0.0],
            vec![6.2, 0.0, 95.3567, 0.3, 0.0],
            vec![6.8, 0.0, 95.3567, 0.22, 0.0],
        ],
    };
    Ok((run(setup, team, &mut [])?, g_trim))
}

/// The loop gain `|g| (k + φ̂/2) T` of each recorded sample, largest over the agents
/// (k = 3, the paper's gain), with its time. φ̂ is the law's `phi_hat` diagnostic.
fn loop_gains(
    trace: &Trace,
    g_trim: f64,
    period: f64,
) -> Result<impl Iterator<Item = (f64, f64)> + '_, Box<dyn Error>> {
    let d = trace
        .diagnostic_index("phi_hat")
        .ok_or("the law publishes no phi_hat")?;
    Ok((0..trace.len()).map(move |k| {
        let phi = trace
            .agents
            .iter()
            .map(|a| a.diagnostics[d][k])
            .fold(0.0, f64::max);
        (trace.t[k], g_trim * (3.0 + 0.5 * phi) * period)
    }))
}

/// The ring's certificate and its closed forms; returns `(‖L⁻¹‖∞, ‖L⁻¹‖₂, c*)`.
fn ring_certificate(ring: &Graph) -> Result<(f64, f64, f64), Box<dyn Error>> {
    let good = ring.certificate();
    show("ring with leader link", &good);
    let n = FOLLOWERS as f64;
    let rho_a = good.spectral_radius_a.ok_or("ρ(A) was not computed")?;
    let inf = good.inv_l_norm_inf.ok_or("‖L⁻¹‖∞ was not computed")?;
    let two = good.inv_l_norm2.ok_or("‖L⁻¹‖₂ was not computed")?;
    check(
        good.holds() && good.m_matrix,
        "the ring satisfies Theorem 1",
    )?;
    check(
        (rho_a - 2f64.powf(-1.0 / n)).abs() < 1e-9,
        "ρ(A) = 2^(−1/N) on the ring",
    )?;
    check((inf - (2.0 * n + 1.0)).abs() < 1e-9, "‖L⁻¹‖∞ = 2N + 1")?;
    println!(
        "  closed forms: 2^(-1/N) = {:.6}, 2N + 1 = {}",
        2f64.powf(-1.0 / n),
        2 * FOLLOWERS + 1
    );
    // The sampled-data margin of the ring: c* = min 2 Re λ / |λ|² over λ(L).
    let eig = laplacian_eigenvalues(ring, 1000).ok_or("eigenvalues of L not computed")?;
    let c_star = eig
        .iter()
        .map(|z| 2.0 * z.re / (z.re * z.re + z.im * z.im))
        .fold(f64::INFINITY, f64::min);
    println!("  sampled-data margin c* = min 2 Re λ / |λ|² = {c_star:.4} (acyclic graphs: 2)");
    Ok((inf, two, c_star))
}

/// A graph that fails: followers 4 and 5 form a group the leader never reaches. Its
/// certificate says so, and the pipeline will not run on it.
fn split_graph() -> Result<(), Box<dyn Error>> {
    let split = Graph::from_json_str(
        r#"{"followers": 5, "edges": [
            {"from": 0, "to": 1}, {"from": 1, "to": 2}, {"from": 2, "to": 3},
            {"from": 4, "to": 5}, {"from": 5, "to": 4, "weight": 2.0}]}"#,
    )?;
    let bad = split.certificate();
    show("split graph", &bad);
    check(
        !bad.holds() && bad.unreachable == [4, 5] && !bad.m_matrix,
        "the split graph fails with followers 4 and 5 unreachable",
    )?;
    check(
        bad.inv_l_norm2.is_none() && bad.inv_l_norm_inf.is_none(),
        "a singular L has no inverse norms",
    )?;
    match setup(&split, 1e-3) {
        Ok(_) => check(false, "RunSetup::new refuses the split graph"),
        Err(e) => {
            println!("  RunSetup::new: {e}");
            Ok(())
        }
    }
}

/// The largest `|e|∞ / |z̄|∞` and `|e|₂ / |z̄|₂` over the recorded samples of `trace`.
fn graph_gains(ring: &Graph, trace: &Trace) -> (f64, f64) {
    let nb = ring.neighbours();
    let norm_inf = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let norm_two = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (mut worst_inf, mut worst_two) = (0.0f64, 0.0f64);
    for k in 0..trace.len() {
        // Every follower is recorded, in order: agents[i - 1] is follower i.
        let y = |j: usize| {
            if j == 0 {
                trace.y_d[k]
            } else {
                trace.agents[j - 1].y[k]
            }
        };
        let e: Vec<f64> = (1..=FOLLOWERS).map(|i| y(i) - y(0)).collect();
        let zbar: Vec<f64> = (1..=FOLLOWERS)
            .map(|i| y(i) - nb.iter(i).map(|(j, a)| a * y(j)).sum::<f64>())
            .collect();
        let (zi, z2) = (norm_inf(&zbar), norm_two(&zbar));
        if zi > 0.0 {
            worst_inf = worst_inf.max(norm_inf(&e) / zi);
            worst_two = worst_two.max(norm_two(&e) / z2);
        }
    }
    (worst_inf, worst_two)
}

/// The team on the ring at the paper's 1 ms: shown, not checked.
fn fly_slow(ring: &Graph, c_star: f64) -> Result<(), Box<dyn Error>> {
    let setup = setup(ring, 1e-3)?;
    let (slow, g_trim) = fly(&setup)?;
    let crossing = loop_gains(&slow.trace, g_trim, 1e-3)?.find(|&(_, c)| c > c_star);
    let summary = slow.summary(&setup);
    println!(
        "five X-Cell 50s on the ring at T = 1 ms (status {}): the loop gain passes c* at \
         t = {} s, the last input saturates at t = {} s;",
        summary.status,
        crossing.map_or("never".into(), |(t, _)| format!("{t:.2}")),
        summary
            .control
            .last_saturated_t
            .map_or("never".into(), |t| format!("{t:.2}"))
    );
    println!(
        "  max |y − y_d| after {AFTER} s = {:.3} m, saturated fraction {:.3} ({:.3} after \
         {AFTER} s), max φ̂ = {:.0}",
        summary.tracking.max_abs_error,
        summary.control.saturated_fraction,
        summary.control.saturated_fraction_after,
        summary.adaptation.max("phi_hat").unwrap_or(f64::NAN)
    );
    for w in &summary.warnings {
        println!("  summary warning: {w}");
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    // 1. The ring from the generator.
    let ring = generate::ring(FOLLOWERS)?;
    let (inf, two, c_star) = ring_certificate(&ring)?;
    // 2. A graph that fails.
    split_graph()?;
    // 3. Five helicopters with the paper's law on the ring: first at the paper's 1 ms.
    fly_slow(&ring, c_star)?;
    let period = 2.5e-4;
    let setup = setup(&ring, period)?;
    let (fast, g_trim) = fly(&setup)?;
    let c_peak = loop_gains(&fast.trace, g_trim, period)?
        .map(|(_, c)| c)
        .fold(0.0, f64::max);
    let m = &fast.metrics;
    println!("the same team at T = 0.25 ms, {HORIZON} s (|g| at trim {g_trim:.2}):");
    for a in &m.tracking.per_agent {
        println!(
            "  follower {}: max |y − y_d| = {:.3e} m, rms {:.3e} m over t ≥ {AFTER} s",
            a.agent, a.max_abs_error, a.rms_error
        );
    }
    println!(
        "  max |u| = {:.1} mrad, saturated fraction {:.4}, max ‖θ̂‖ = {:.3}, max φ̂ = {:.3}",
        m.control.max_abs_u,
        m.control.saturated_fraction,
        m.adaptation.max("theta_norm").unwrap_or(f64::NAN),
        m.adaptation.max("phi_hat").unwrap_or(f64::NAN)
    );
    println!("  peak loop gain |g| (k + φ̂/2) T = {c_peak:.3} < c* = {c_star:.3}");

    // The graph's gain from local to tracking errors, at every recorded sample.
    let (worst_inf, worst_two) = graph_gains(&ring, &fast.trace);
    println!(
        "  largest |e|∞ / |z̄|∞ = {worst_inf:.4} (bound ‖L⁻¹‖∞ = {inf}), \
         largest |e|₂ / |z̄|₂ = {worst_two:.4} (bound ‖L⁻¹‖₂ = {two:.4})"
    );
    check(fast.error.is_none(), "the run at T = 0.25 ms completes")?;
    check(
        worst_inf <= inf * (1.0 + 1e-9),
        "|e|∞ ≤ ‖L⁻¹‖∞ |z̄|∞ at every sample",
    )?;
    check(
        worst_two <= two * (1.0 + 1e-9),
        "|e|₂ ≤ ‖L⁻¹‖₂ |z̄|₂ at every sample",
    )?;
    check(
        c_peak < c_star,
        "the peak loop gain stays below the ring's margin",
    )?;
    check(
        m.tracking.max_abs_error < 0.03,
        "every helicopter tracks y_d within 3 cm after 10 s at T = 0.25 ms",
    )?;
    println!("ok: all checks passed");
    Ok(())
}
