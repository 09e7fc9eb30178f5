//! `ScenarioSpec` → `Scenario`: every check, each error with the JSON path of its field.

use std::sync::Arc;

use synctrack_control::{ControlError, LawVariant, SyncLaw, SyncLawParams, is_hurwitz};
use synctrack_graph::{Graph, GraphSource};
use synctrack_nn::NnError;
use synctrack_plant::{Plant, PlantError, XCell50};

use super::Scenario;
use super::spec::{IntegratorMethod, LawKind, OnViolation, ScenarioSpec};
use crate::comm::{CommModel, PacketLoss, Phase, Topology};
use crate::error::InvalidField;
use crate::integrate::Integrator;
use crate::noise::{MeasurementNoise, Stream, uniform};
use crate::output::TopologySummary;
use crate::reference::{FilterReference, Sinusoid};

type Check<T> = Result<T, InvalidField>;

fn bad<T>(path: impl Into<String>, reason: impl Into<String>) -> Check<T> {
    Err(InvalidField::new(path, reason))
}

fn finite(path: &str, v: f64) -> Check<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        bad(path, format!("must be finite (got {v})"))
    }
}

fn plant_error(prefix: &str, e: PlantError) -> InvalidField {
    match e {
        PlantError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        other => InvalidField::new(prefix, other.to_string()),
    }
}

fn control_error(prefix: &str, e: ControlError) -> InvalidField {
    match e {
        ControlError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        ControlError::DimensionMismatch {
            what,
            expected,
            got,
        } => InvalidField::new(
            format!("{prefix}.nn.inputs"),
            format!("the law needs {expected} NN inputs ({what}), the network has {got}"),
        ),
        ControlError::Nn(e) => nn_error(&format!("{prefix}.nn"), e),
        other => InvalidField::new(prefix, other.to_string()),
    }
}

fn nn_error(prefix: &str, e: NnError) -> InvalidField {
    match e {
        NnError::InvalidParam { field, reason } => {
            InvalidField::new(format!("{prefix}.{field}"), reason)
        }
        other => InvalidField::new(prefix, other.to_string()),
    }
}

fn build_graph(path: &str, src: &GraphSource) -> Check<Graph> {
    src.build()
        .map_err(|e| InvalidField::new(path, e.to_string()))
}

/// Sample index at which time `t` is first reached (t rounded up to a sample).
fn sample_at(t: f64, period: f64) -> u64 {
    let x = t / period;
    let r = x.round();
    if (x - r).abs() <= 1e-9 * r.max(1.0) {
        r as u64
    } else {
        x.ceil() as u64
    }
}

pub(super) fn validate(spec: ScenarioSpec, origin: &str) -> Check<Scenario> {
    let mut warnings = Vec::new();
    let period = finite("sample_period", spec.sample_period)?;
    if period <= 0.0 {
        return bad("sample_period", format!("must be positive (got {period})"));
    }
    let horizon = finite("horizon", spec.horizon)?;
    if horizon < 0.0 {
        return bad("horizon", format!("must be >= 0 (got {horizon})"));
    }
    let ratio = horizon / period;
    if ratio > 1e11 {
        return bad("horizon", format!("{ratio:.3e} samples is too many"));
    }
    let last_sample = ratio.round();
    if (ratio - last_sample).abs() > 1e-9 * last_sample.max(1.0) {
        return bad(
            "horizon",
            format!("{horizon} s is not a whole number of sample periods {period} s"),
        );
    }
    let last_sample = last_sample as u64;

    // Graph and the switching schedule, each topology checked against Theorem 1.
    let graph = build_graph("graph", &spec.graph)?;
    let followers = graph.followers();
    let c = &spec.communication;
    let mut graphs = vec![("graph".to_string(), 0u64, 0.0, graph.clone())];
    let mut last_t = 0.0;
    for (i, sw) in c.switching.iter().enumerate() {
        let path = format!("communication.switching[{i}]");
        let t = finite(&format!("{path}.from_t"), sw.from_t)?;
        if t <= last_t {
            return bad(
                format!("{path}.from_t"),
                format!("{t} s must be after the previous switch at {last_t} s"),
            );
        }
        last_t = t;
        let g = build_graph(&format!("{path}.graph"), &sw.graph)?;
        if g.followers() != followers {
            return bad(
                format!("{path}.graph"),
                format!("has {} followers, `graph` has {followers}", g.followers()),
            );
        }
        graphs.push((format!("{path}.graph"), sample_at(t, period), t, g));
    }
    let mut topology = Vec::new();
    for (p, (path, _, from_t, g)) in graphs.iter().enumerate() {
        let reach = g.reachability();
        let until = graphs.get(p + 1).map_or(horizon, |x| x.2);
        if !reach.spanning_tree() {
            let msg = format!(
                "Theorem 1's hypothesis fails on [{from_t}, {until}) s: followers {:?} are not reachable from the leader",
                reach.unreachable()
            );
            match c.on_theorem1_violation {
                OnViolation::Error => return bad(path.as_str(), msg),
                OnViolation::Warn => {
                    // A follower without any neighbour (unreachable, so only here) has no
                    // reference at all, an empty average: even `"warn"` cannot run it.
                    let nb = g.neighbours();
                    if let Some(i) = (1..=followers).find(|&i| nb.in_degree(i) == 0) {
                        return bad(
                            path.as_str(),
                            format!(
                                "follower {i} has no neighbour on [{from_t}, {until}) s, so it has \
                                 no reference (not even with on_theorem1_violation = \"warn\")"
                            ),
                        );
                    }
                    warnings.push(format!("{path}: {msg}"))
                }
            }
        }
        topology.push(TopologySummary {
            phase: p,
            from_t: *from_t,
            spanning_tree: reach.spanning_tree(),
            unreachable: reach.unreachable().to_vec(),
            links: g.edges().len(),
        });
    }
    let mut phases: Vec<Phase> = graphs
        .iter()
        .map(|(_, start, _, g)| Phase {
            start: *start,
            topology: Topology::from_graph(g).with_uniform_delay(c.delay_samples),
        })
        .collect();
    for (i, ld) in c.link_delays.iter().enumerate() {
        // set the delay in every phase that has the link (no short-circuit)
        let mut found = false;
        if (1..=followers).contains(&ld.to) {
            for p in &mut phases {
                found |= p.topology.set_link_delay(ld.from, ld.to, ld.samples);
            }
        }
        if !found {
            return bad(
                format!("communication.link_delays[{i}]"),
                format!("no topology has the link {} -> {}", ld.from, ld.to),
            );
        }
    }
    let max_delay = phases
        .iter()
        .map(|p| p.topology.max_delay())
        .max()
        .unwrap_or(0);
    if max_delay > 100_000 {
        return bad(
            "communication.delay_samples",
            format!("{max_delay} samples is more than the limit 100000"),
        );
    }
    let loss = match &c.packet_loss {
        None => None,
        Some(l) => {
            if !(0.0..1.0).contains(&l.probability) {
                return bad(
                    "communication.packet_loss.probability",
                    format!("must be in [0, 1) (got {})", l.probability),
                );
            }
            Some(PacketLoss {
                probability: l.probability,
                seed: l.seed.unwrap_or(spec.seed),
            })
        }
    };
    for w in phases.windows(2) {
        if w[1].start <= w[0].start {
            return bad(
                "communication.switching",
                "two switches fall on the same sample",
            );
        }
    }
    let comm =
        CommModel::switching(phases, loss).map_err(|r| InvalidField::new("communication", r))?;

    // Plants.
    let nominal = spec
        .plant
        .params
        .validate()
        .map_err(|e| plant_error("plant.params", e))?;
    let plants: Vec<XCell50> = match &spec.uncertainty {
        None => vec![nominal.clone(); followers],
        Some(u) => {
            u.validate().map_err(|e| plant_error("uncertainty", e))?;
            (1..=followers)
                .map(|id| {
                    nominal
                        .perturbed(u, id)
                        .map_err(|e| plant_error("uncertainty", e))
                })
                .collect::<Check<_>>()?
        }
    };
    let n = nominal.state_dim();
    let rho = nominal.relative_degree();
    let initial_states = initial_states(&spec, followers, n)?;
    for (i, (x, p)) in initial_states.iter().zip(&plants).enumerate() {
        if let Some(v) = p.envelope_violation(x) {
            let path = if spec.plant.initial_states.is_some() {
                format!("plant.initial_states[{i}]")
            } else {
                "plant.initial_spread".into()
            };
            return bad(
                path,
                format!(
                    "follower {} starts outside the model's envelope: {v}",
                    i + 1
                ),
            );
        }
    }
    spec.disturbance
        .validate()
        .map_err(|e| plant_error("disturbance", e))?;
    let disturbances = if spec.disturbance == synctrack_plant::DisturbanceSpec::Zero {
        None
    } else {
        Some(
            (1..=followers)
                .map(|id| {
                    spec.disturbance
                        .for_agent(id)
                        .map_err(|e| plant_error("disturbance", e))
                })
                .collect::<Check<_>>()?,
        )
    };

    // Reference.
    let r = &spec.reference;
    let den = &r.denominator;
    if den.len() < 2 || den[0] != 1.0 || den.iter().any(|v| !v.is_finite()) {
        return bad(
            "reference.denominator",
            "must be monic, finite, highest power first, of length ρ + 1 ≥ 2",
        );
    }
    if den.len() - 1 != rho {
        return bad(
            "reference.denominator",
            format!(
                "is of order {}, the plant has relative degree {rho}",
                den.len() - 1
            ),
        );
    }
    let lows: Vec<f64> = den[1..].iter().rev().copied().collect();
    if !is_hurwitz(&lows) {
        return bad(
            "reference.denominator",
            "is not Hurwitz: the leader's filter is unstable",
        );
    }
    finite("reference.gain", r.gain)?;
    let h = &r.h_ref;
    for (name, v) in [
        ("offset", h.offset),
        ("amplitude", h.amplitude),
        ("frequency", h.frequency),
        ("phase", h.phase),
    ] {
        finite(&format!("reference.h_ref.{name}"), v)?;
    }
    if r.initial_state.len() != rho || r.initial_state.iter().any(|v| !v.is_finite()) {
        return bad(
            "reference.initial_state",
            format!("needs {rho} finite entries (y_d, …, y_d^(ρ−1))"),
        );
    }
    let input = Sinusoid {
        offset: h.offset,
        amplitude: h.amplitude,
        frequency: h.frequency,
        phase: h.phase,
    };
    let reference = FilterReference::new(den, r.gain, input);

    // Controller.
    let cs = &spec.controller;
    let variant = match cs.law {
        LawKind::Sync => LawVariant::Synchronised,
        LawKind::NoNn => LawVariant::NoNn,
        LawKind::FullInformation => LawVariant::FullInformation,
    };
    let direction = cs
        .control_direction
        .unwrap_or_else(|| nominal.control_direction());
    if direction != nominal.control_direction() {
        warnings.push(format!(
            "controller.control_direction: {direction} differs from the plant's sign of g ({})",
            nominal.control_direction()
        ));
    }
    let params = SyncLawParams {
        lambda: cs.lambda.clone(),
        k: cs.k,
        gamma1: cs.gamma1,
        sigma1: cs.sigma1,
        gamma2: cs.gamma2,
        sigma2: cs.sigma2,
        u_max: cs.u_max,
        control_direction: direction,
        discretisation: cs.discretisation,
        variant,
    };
    let law = params
        .validate()
        .map_err(|e| control_error("controller", e))?;
    if law.relative_degree() != rho {
        return bad(
            "controller.lambda",
            format!(
                "gives relative degree {}, the plant has {rho}",
                law.relative_degree()
            ),
        );
    }
    let nn = Arc::new(cs.nn.validate().map_err(|e| nn_error("controller.nn", e))?);
    SyncLaw::new(&law, nn.clone(), nominal.internal_dim())
        .map_err(|e| control_error("controller", e))?;

    // Noise, integrator, record, metrics.
    let noise = match &spec.measurement_noise {
        None => None,
        Some(ns) => {
            if ns.std.len() != rho || ns.std.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
                return bad(
                    "measurement_noise.std",
                    format!("needs {rho} finite values ≥ 0, one per derivative"),
                );
            }
            Some(MeasurementNoise {
                seed: ns.seed.unwrap_or(spec.seed),
                std: ns.std.clone(),
            })
        }
    };
    let is = &spec.integrator;
    let integrator = match is.method {
        IntegratorMethod::Rk4 => {
            if is.substeps == 0 || is.substeps > 100_000 {
                return bad(
                    "integrator.substeps",
                    format!("must be in 1..=100000 (got {})", is.substeps),
                );
            }
            Integrator::Rk4 {
                substeps: is.substeps,
            }
        }
        IntegratorMethod::DormandPrince => {
            for (name, v) in [("rtol", is.rtol), ("atol", is.atol)] {
                if !(v.is_finite() && v > 0.0) {
                    return bad(
                        format!("integrator.{name}"),
                        format!("must be positive and finite (got {v})"),
                    );
                }
            }
            Integrator::DormandPrince {
                rtol: is.rtol,
                atol: is.atol,
            }
        }
    };
    if spec.record.every == 0 {
        return bad("record.every", "must be at least 1");
    }
    let record_agents = match &spec.record.agents {
        None => (1..=followers).collect(),
        Some(ids) => {
            if ids.is_empty()
                || ids.iter().any(|&i| i == 0 || i > followers)
                || ids.windows(2).any(|w| w[0] >= w[1])
            {
                return bad(
                    "record.agents",
                    format!("must be strictly increasing follower ids in 1..={followers}"),
                );
            }
            ids.clone()
        }
    };
    let metrics_after = finite("metrics.after", spec.metrics.after)?;
    if metrics_after > horizon {
        warnings.push(format!(
            "metrics.after = {metrics_after} s is beyond the horizon: no tracking error counts"
        ));
    }
    Ok(Scenario {
        origin: origin.to_owned(),
        followers,
        sample_period: period,
        last_sample,
        graph,
        comm,
        plants,
        initial_states,
        disturbances,
        reference,
        reference_state: r.initial_state.clone(),
        law,
        nn,
        noise,
        integrator,
        record_every: spec.record.every,
        record_agents,
        metrics_after,
        topology,
        warnings,
        spec,
    })
}

fn initial_states(spec: &ScenarioSpec, followers: usize, n: usize) -> Check<Vec<Vec<f64>>> {
    let p = &spec.plant;
    match (&p.initial_states, &p.initial_spread) {
        (Some(states), None) => {
            if states.len() != followers {
                return bad(
                    "plant.initial_states",
                    format!("has {} states for {followers} followers", states.len()),
                );
            }
            for (i, x) in states.iter().enumerate() {
                if x.len() != n || x.iter().any(|v| !v.is_finite()) {
                    return bad(
                        format!("plant.initial_states[{i}]"),
                        format!("needs {n} finite entries"),
                    );
                }
            }
            Ok(states.clone())
        }
        (None, Some(sp)) => {
            let ok = |v: &Vec<f64>| v.len() == n && v.iter().all(|x| x.is_finite());
            if !ok(&sp.base) {
                return bad(
                    "plant.initial_spread.base",
                    format!("needs {n} finite entries"),
                );
            }
            if !ok(&sp.half_width) || sp.half_width.iter().any(|&w| w < 0.0) {
                return bad(
                    "plant.initial_spread.half_width",
                    format!("needs {n} finite entries ≥ 0"),
                );
            }
            let seed = sp.seed.unwrap_or(spec.seed);
            Ok((0..followers)
                .map(|i| {
                    (0..n)
                        .map(|m| {
                            let u = uniform(seed, Stream::InitialState, i as u64, m as u64, 0);
                            sp.base[m] + sp.half_width[m] * (2.0 * u - 1.0)
                        })
                        .collect()
                })
                .collect())
        }
        (Some(_), Some(_)) => bad(
            "plant.initial_spread",
            "give `initial_states` or `initial_spread`, not both",
        ),
        (None, None) => bad(
            "plant.initial_states",
            "missing: give `initial_states` (one per follower) or `initial_spread`",
        ),
    }
}
