//! `ScenarioSpec` → `Scenario`: one short check per section, each error with the JSON path of
//! its field. The plant and the law are checked by their own types through the [`Registry`].

use synctrack_graph::{Graph, GraphSource};
use synctrack_plant::{Disturbance, DisturbanceSpec};

use super::Scenario;
use super::builtin::plant_error;
use super::registry::{LawContext, PlantContext, PlantTeam, Registry};
use super::spec::{
    CommunicationSpec, IntegratorMethod, IntegratorSpec, OnViolation, RecordSpec, ReferenceSpec,
    ScenarioSpec,
};
use crate::comm::{CommModel, PacketLoss, Phase, Topology};
use crate::error::InvalidField;
use crate::integrate::Integrator;
use crate::noise::{MeasurementNoise, Stream, uniform};
use crate::output::TopologySummary;
use crate::pipeline::{RunSetup, SetupParts, sample_count};
use crate::reference::FilterReference;

pub(super) type Check<T> = Result<T, InvalidField>;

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

/// Largest delay of any link, in samples.
const MAX_DELAY: u32 = 100_000;

pub(super) fn validate(spec: ScenarioSpec, origin: &str, registry: &Registry) -> Check<Scenario> {
    let mut warnings = Vec::new();
    let (period, last_sample) = time_grid(&spec)?;
    let horizon = last_sample as f64 * period;
    let schedule = schedule(&spec, period, last_sample)?;
    let topology = theorem1(&schedule, horizon, spec.communication.on_theorem1_violation)?;
    warnings.extend(topology.1);
    let comm = communication(&spec.communication, &schedule, spec.seed, last_sample)?;
    let graph = schedule[0].3.clone();
    let followers = graph.followers();
    // Every seeded part without its own seed follows the scenario seed; the uncertainty and
    // the disturbance are resolved here, before any builder sees them.
    let uncertainty = spec
        .uncertainty
        .as_ref()
        .map(|u| u.with_default_seed(spec.seed));
    let ctx = PlantContext {
        followers,
        seed: spec.seed,
        uncertainty: uncertainty.as_ref(),
    };
    let plants = registry.build_plants(&spec.plant.model, &spec.plant.params, &ctx)?;
    let rho = plants.relative_degree();
    let initial_states = initial_states(&spec, plants.as_ref())?;
    let disturbances = disturbances(&spec.disturbance.with_default_seed(spec.seed), followers)?;
    let reference = reference(&spec.reference, rho)?;
    let law_ctx = LawContext {
        followers,
        relative_degree: rho,
        internal_dim: plants.internal_dim(),
        control_direction: plants.control_direction(),
        seed: spec.seed,
    };
    let c = &spec.controller;
    let law = registry.build_law(&c.law, &c.params, &law_ctx, &mut warnings)?;
    let noise = noise(&spec, rho)?;
    let integrator = integrator(&spec.integrator)?;
    let record_agents = record(&spec.record, followers)?;
    let metrics_after = finite("metrics.after", spec.metrics.after)?;
    if metrics_after > horizon {
        warnings.push(format!(
            "metrics.after = {metrics_after} s is beyond the horizon: no tracking error counts"
        ));
    }
    let setup = RunSetup::from_parts(SetupParts {
        name: spec.name.clone(),
        seed: spec.seed,
        sample_period: period,
        last_sample,
        comm,
        topology: topology.0,
        reference: reference.0,
        reference_state: reference.1,
        noise,
        integrator,
        highest_derivative: spec.communication.highest_derivative,
        disturbances,
        record_every: spec.record.every,
        record_agents,
        metrics_after,
        warnings,
    });
    Ok(Scenario::assemble(
        spec,
        origin,
        graph,
        setup,
        plants,
        law,
        initial_states,
    ))
}

/// The sample period and the index of the last sample.
fn time_grid(spec: &ScenarioSpec) -> Check<(f64, u64)> {
    let period = finite("sample_period", spec.sample_period)?;
    if period <= 0.0 {
        return bad("sample_period", format!("must be positive (got {period})"));
    }
    let horizon = finite("horizon", spec.horizon)?;
    if horizon < 0.0 {
        return bad("horizon", format!("must be >= 0 (got {horizon})"));
    }
    let last = sample_count(horizon, period).map_err(|r| InvalidField::new("horizon", r))?;
    Ok((period, last))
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

/// One topology of the schedule: its JSON path, start sample, start time and graph.
type Scheduled = (String, u64, f64, Graph);

fn build_graph(path: &str, src: &GraphSource) -> Check<Graph> {
    src.build()
        .map_err(|e| InvalidField::new(path, e.to_string()))
}

/// `graph` from t = 0, then each switch, with increasing times, the same followers and
/// distinct start samples. A switch after the last sample never becomes active: it is
/// validated and reported like the others, but its start sample (which may saturate at
/// `u64::MAX` for a very late switch) need not differ from the previous one's
/// ([`communication`] leaves it out of the run).
fn schedule(spec: &ScenarioSpec, period: f64, last_sample: u64) -> Check<Vec<Scheduled>> {
    let graph = build_graph("graph", &spec.graph)?;
    let followers = graph.followers();
    let mut out: Vec<Scheduled> = vec![("graph".into(), 0, 0.0, graph)];
    for (i, sw) in spec.communication.switching.iter().enumerate() {
        let path = format!("communication.switching[{i}]");
        let t = finite(&format!("{path}.from_t"), sw.from_t)?;
        let last = out[out.len() - 1].clone();
        if t <= last.2 {
            return bad(
                format!("{path}.from_t"),
                format!("{t} s must be after the previous switch at {} s", last.2),
            );
        }
        let g = build_graph(&format!("{path}.graph"), &sw.graph)?;
        if g.followers() != followers {
            return bad(
                format!("{path}.graph"),
                format!("has {} followers, `graph` has {followers}", g.followers()),
            );
        }
        let start = sample_at(t, period);
        if start <= last.1 && start <= last_sample {
            let reason = if i == 0 {
                format!(
                    "{t} s falls on sample {start}, where `graph` starts (sample period \
                     {period} s): a switch must fall on a later sample"
                )
            } else {
                format!(
                    "two switches fall on the same sample: {t} s and \
                     communication.switching[{}].from_t = {} s both fall on sample {start} \
                     (sample period {period} s)",
                    i - 1,
                    last.2
                )
            };
            return bad(format!("{path}.from_t"), reason);
        }
        out.push((format!("{path}.graph"), start, t, g));
    }
    Ok(out)
}

/// Theorem 1 on each topology of the schedule: the per-phase report and the warnings. A
/// violation is an error unless `on_theorem1_violation` is `warn`; a follower with no
/// neighbour at all is an error either way (it would track an empty average).
fn theorem1(
    schedule: &[Scheduled],
    horizon: f64,
    on: OnViolation,
) -> Check<(Vec<TopologySummary>, Vec<String>)> {
    let (mut report, mut warnings) = (Vec::new(), Vec::new());
    for (p, (path, _, from_t, g)) in schedule.iter().enumerate() {
        let summary = TopologySummary::of(p, *from_t, g);
        if !summary.spanning_tree {
            let until = schedule.get(p + 1).map_or(horizon, |x| x.2);
            let span = if *from_t < until {
                format!("on [{from_t}, {until}) s")
            } else {
                format!("from {from_t} s (after the horizon {horizon} s)")
            };
            let msg = format!(
                "Theorem 1's hypothesis fails {span}: followers {:?} are not reachable from the leader",
                summary.unreachable
            );
            if on == OnViolation::Error {
                return bad(path.as_str(), msg);
            }
            let nb = g.neighbours();
            if let Some(i) = (1..=g.followers()).find(|&i| nb.in_degree(i) == 0) {
                return bad(
                    path.as_str(),
                    format!(
                        "follower {i} has no neighbour {span}, so it has no reference (not even \
                         with on_theorem1_violation = \"warn\")"
                    ),
                );
            }
            warnings.push(format!("{path}: {msg}"));
        }
        report.push(summary);
    }
    Ok((report, warnings))
}

/// The communication model of the run: the topologies of `schedule` that become active by
/// `last_sample` (a later switch is validated, link delays included, but never runs), with
/// the delays and the packet loss.
fn communication(
    c: &CommunicationSpec,
    schedule: &[Scheduled],
    seed: u64,
    last_sample: u64,
) -> Check<CommModel> {
    let followers = schedule[0].3.followers();
    let mut phases: Vec<Phase> = schedule
        .iter()
        .map(|(_, start, _, g)| Phase {
            start: *start,
            topology: Topology::from_graph(g).with_uniform_delay(c.delay_samples),
        })
        .collect();
    for (i, ld) in c.link_delays.iter().enumerate() {
        let path = format!("communication.link_delays[{i}]");
        if let Some(j) = c.link_delays[..i]
            .iter()
            .position(|e| (e.from, e.to) == (ld.from, ld.to))
        {
            return bad(
                path,
                format!(
                    "the link {} -> {} already has a delay (entry {j})",
                    ld.from, ld.to
                ),
            );
        }
        if ld.samples > MAX_DELAY {
            return bad(
                format!("{path}.samples"),
                format!("{} samples is more than the limit {MAX_DELAY}", ld.samples),
            );
        }
        // Set the delay in every phase that has the link (no short-circuit).
        let mut found = false;
        if (1..=followers).contains(&ld.to) {
            for p in &mut phases {
                found |= p.topology.set_link_delay(ld.from, ld.to, ld.samples);
            }
        }
        if !found {
            return bad(
                path,
                format!("no topology has the link {} -> {}", ld.from, ld.to),
            );
        }
    }
    let max_delay = phases.iter().map(|p| p.topology.max_delay()).max();
    if let Some(d) = max_delay.filter(|&d| d > MAX_DELAY) {
        let path = if d == c.delay_samples {
            "communication.delay_samples"
        } else {
            "communication.link_delays"
        };
        return bad(
            path,
            format!("{d} samples is more than the limit {MAX_DELAY}"),
        );
    }
    let loss = match &c.packet_loss {
        None => None,
        Some(l) if !(0.0..1.0).contains(&l.probability) => {
            return bad(
                "communication.packet_loss.probability",
                format!("must be in [0, 1) (got {})", l.probability),
            );
        }
        Some(l) => Some(PacketLoss {
            probability: l.probability,
            seed: l.seed.unwrap_or(seed),
        }),
    };
    // Phases that start after the last sample never run (their start samples may even be
    // equal, saturated); the first always starts at 0.
    phases.retain(|p| p.start <= last_sample);
    CommModel::switching(phases, loss).map_err(|r| InvalidField::new("communication", r))
}

/// Initial states, given or drawn, each inside its plant's envelope.
fn initial_states(spec: &ScenarioSpec, plants: &dyn PlantTeam) -> Check<Vec<Vec<f64>>> {
    let states = given_or_drawn(spec, plants.followers(), plants.state_dim())?;
    for (i, x) in states.iter().enumerate() {
        if let Some(v) = plants.envelope_violation(i, x) {
            let path = if spec.plant.initial_states.is_some() {
                format!("plant.initial_states[{i}]")
            } else {
                "plant.initial_spread".into()
            };
            let reason = format!(
                "follower {} starts outside the model's envelope: {v}",
                i + 1
            );
            return bad(path, reason);
        }
    }
    Ok(states)
}

fn given_or_drawn(spec: &ScenarioSpec, followers: usize, n: usize) -> Check<Vec<Vec<f64>>> {
    let p = &spec.plant;
    let ok = |v: &Vec<f64>| v.len() == n && v.iter().all(|x| x.is_finite());
    match (&p.initial_states, &p.initial_spread) {
        (Some(states), None) => {
            if states.len() != followers {
                return bad(
                    "plant.initial_states",
                    format!("has {} states for {followers} followers", states.len()),
                );
            }
            if let Some(i) = states.iter().position(|x| !ok(x)) {
                return bad(
                    format!("plant.initial_states[{i}]"),
                    format!("needs {n} finite entries"),
                );
            }
            Ok(states.clone())
        }
        (None, Some(sp)) => {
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
            let draw = |i: usize, m: usize| {
                let u = uniform(seed, Stream::InitialState, i as u64, m as u64, 0);
                sp.base[m] + sp.half_width[m] * (2.0 * u - 1.0)
            };
            Ok((0..followers)
                .map(|i| (0..n).map(|m| draw(i, m)).collect())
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

fn disturbances(d: &DisturbanceSpec, followers: usize) -> Check<Option<Vec<Disturbance>>> {
    d.validate().map_err(|e| plant_error("disturbance", e))?;
    if *d == DisturbanceSpec::Zero {
        return Ok(None);
    }
    let per_agent =
        (1..=followers).map(|id| d.for_agent(id).map_err(|e| plant_error("disturbance", e)));
    Ok(Some(per_agent.collect::<Check<_>>()?))
}

/// The leader's filter (its own checks) of order ρ, and x_d(0).
fn reference(r: &ReferenceSpec, rho: usize) -> Check<(FilterReference, Vec<f64>)> {
    if r.denominator.len() != rho + 1 && r.denominator.len() >= 2 {
        return bad(
            "reference.denominator",
            format!(
                "is of order {}, the plant has relative degree {rho}",
                r.denominator.len() - 1
            ),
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
    let filter = FilterReference::new(&r.denominator, r.gain, r.h_ref)
        .map_err(|reason| InvalidField::new("reference.denominator", reason))?;
    if r.initial_state.len() != rho || r.initial_state.iter().any(|v| !v.is_finite()) {
        return bad(
            "reference.initial_state",
            format!("needs {rho} finite entries (y_d, …, y_d^(ρ−1))"),
        );
    }
    Ok((filter, r.initial_state.clone()))
}

fn noise(spec: &ScenarioSpec, rho: usize) -> Check<Option<MeasurementNoise>> {
    let Some(ns) = &spec.measurement_noise else {
        return Ok(None);
    };
    if ns.std.len() != rho || ns.std.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
        return bad(
            "measurement_noise.std",
            format!("needs {rho} finite values ≥ 0, one per derivative"),
        );
    }
    Ok(Some(MeasurementNoise {
        seed: ns.seed.unwrap_or(spec.seed),
        std: ns.std.clone(),
    }))
}

fn integrator(is: &IntegratorSpec) -> Check<Integrator> {
    let (integrator, field) = match is.method {
        IntegratorMethod::Rk4 => (
            Integrator::Rk4 {
                substeps: is.substeps,
            },
            "substeps",
        ),
        IntegratorMethod::DormandPrince => (
            Integrator::DormandPrince {
                rtol: is.rtol,
                atol: is.atol,
            },
            if is.rtol.is_finite() && is.rtol > 0.0 {
                "atol"
            } else {
                "rtol"
            },
        ),
    };
    integrator
        .check()
        .map_err(|r| InvalidField::new(format!("integrator.{field}"), r))?;
    Ok(integrator)
}

fn record(r: &RecordSpec, followers: usize) -> Check<Vec<usize>> {
    if r.every == 0 {
        return bad("record.every", "must be at least 1");
    }
    let Some(ids) = &r.agents else {
        return Ok((1..=followers).collect());
    };
    if ids.is_empty()
        || ids.iter().any(|&i| i == 0 || i > followers)
        || ids.windows(2).any(|w| w[0] >= w[1])
    {
        return bad(
            "record.agents",
            format!("must be strictly increasing follower ids in 1..={followers}"),
        );
    }
    Ok(ids.clone())
}
