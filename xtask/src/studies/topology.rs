//! `topology`: the measured error of chains 0 → 1 → … → N, a star, a ring with its leader
//! link and the paper graph, against the Theorem 1 certificate's ‖L⁻¹‖₂ and ‖L⁻¹‖∞.
//!
//! Every graph has its own N, so the initial states come from `plant.initial_spread` (the
//! mechanism of `scenarios/swarm-10k.json`, whose spread is reused) instead of the paper's six
//! `initial_states`; the sweep's `set` replaces the whole `plant` object.

use std::fmt::Write as _;
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use synctrack_report::{LinePlot, PALETTE, Panel, Rgb, Series, SeriesStyle};

use super::{Ctx, Record, Section, TRACK_BAND, finite, fmt_e, yes};
use crate::util::write_json;

/// One graph of the study.
struct Graph {
    /// `chain`, `paper`, `star`, `ring`.
    kind: &'static str,
    /// Followers.
    n: usize,
    /// The `graph` value of the scenario.
    value: Value,
}

/// The certificate fields the study uses.
struct Cert {
    norm2: Option<f64>,
    norm_inf: Option<f64>,
    spectral_radius: Option<f64>,
}

impl Graph {
    /// "chain of 3", "paper graph", "ring of 6".
    fn name(&self) -> String {
        match self.kind {
            "paper" => "paper graph".into(),
            kind => format!("{kind} of {}", self.n),
        }
    }
}

fn graphs(ctx: &Ctx) -> Result<Vec<Graph>> {
    let (chains, others) = if ctx.quick { (3, 3) } else { (8, 6) };
    let generator = |kind: &'static str, n: usize| Graph {
        kind,
        n,
        value: json!({"generator": {"kind": kind, "followers": n}}),
    };
    let mut g: Vec<Graph> = (1..=chains).map(|n| generator("chain", n)).collect();
    let paper = ctx.paper["graph"].clone();
    let n = paper["followers"]
        .as_u64()
        .context("paper.json: graph.followers")? as usize;
    g.push(Graph {
        kind: "paper",
        n,
        value: paper,
    });
    g.push(generator("star", others));
    g.push(generator("ring", others));
    Ok(g)
}

/// `synctrack graph check FILE --json` (exit 1, "Theorem 1 fails", is still a certificate).
fn certificate(ctx: &Ctx, slug: &str, graph: &Value) -> Result<Cert> {
    let dir = ctx.dir.join("graphs");
    std::fs::create_dir_all(&dir)?;
    let file = dir.join(format!("{slug}.json"));
    write_json(&file, graph)?;
    let out = Command::new(&ctx.bin)
        .arg("graph")
        .arg("check")
        .arg(&file)
        .arg("--json")
        .output()
        .with_context(|| format!("running {} graph check", ctx.bin.display()))?;
    if !matches!(out.status.code(), Some(0 | 1)) {
        bail!(
            "graph check {} failed: {}",
            file.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    let v: Value = serde_json::from_slice(&out.stdout)
        .with_context(|| format!("parsing graph check --json of {}", file.display()))?;
    Ok(Cert {
        norm2: v["inv_l_norm2"].as_f64(),
        norm_inf: v["inv_l_norm_inf"].as_f64(),
        spectral_radius: v["inv_l_spectral_radius"].as_f64(),
    })
}

fn opt(v: Option<f64>) -> String {
    v.map_or("—".into(), |x| format!("{x:.3}"))
}

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Section> {
    let gs = graphs(ctx)?;
    let mut plant = ctx.paper["plant"].clone();
    let spread = ctx
        .swarm
        .pointer("/plant/initial_spread")
        .cloned()
        .context("swarm-10k.json has no plant.initial_spread")?;
    let obj = plant
        .as_object_mut()
        .context("paper.json: plant is not an object")?;
    obj.remove("initial_states");
    obj.insert("initial_spread".into(), spread.clone());
    let sweep = ctx.sweep_file(
        "topology study: the paper scenario on chains, a star, a ring and the paper graph, initial states from plant.initial_spread (docs/studies.md)",
        &[("plant", plant)],
        &[("graph", gs.iter().map(|g| g.value.clone()).collect())],
    );
    let sw = ctx.run_sweep("topology", &sweep)?;
    let recs = &sw.records;
    let certs: Vec<Cert> = gs
        .iter()
        .map(|g| certificate(ctx, &format!("{}-{}", g.kind, g.n), &g.value))
        .collect::<Result<_>>()?;
    let after = ctx.after;

    let mut table = String::new();
    let _ = writeln!(
        table,
        "| graph | N | ‖L⁻¹‖₂ | ‖L⁻¹‖∞ | ρ(L⁻¹) | outcome | max error after {after} s (m) | saturated after {after} s | tracks |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for ((g, c), r) in gs.iter().zip(&certs).zip(recs) {
        let _ = writeln!(
            table,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            g.kind,
            g.n,
            opt(c.norm2),
            opt(c.norm_inf),
            opt(c.spectral_radius),
            r.outcome(),
            r.error_cell(),
            r.saturated_cell(),
            yes(r.tracks())
        );
        rows.push(json!({
            "run": r.run,
            "graph": g.kind,
            "followers": g.n,
            "inv_l_norm2": c.norm2,
            "inv_l_norm_inf": c.norm_inf,
            "inv_l_spectral_radius": c.spectral_radius,
            "diverged_at": r.diverged_at(),
            "max_abs_error": finite(r.max_error()),
            "saturated_fraction_after": finite(r.saturated_after()),
            "tracks": r.tracks(),
        }));
    }

    let plot = LinePlot {
        title: Some("Tracking error against the topology's ‖L⁻¹‖₂ and ‖L⁻¹‖∞".into()),
        panels: vec![
            norm_panel(&gs, &certs, recs, after, "‖L⁻¹‖₂", |c| c.norm2),
            norm_panel(&gs, &certs, recs, after, "‖L⁻¹‖∞", |c| c.norm_inf),
        ],
        notes: vec![],
    };
    ctx.figure("study_topology", &plot)?;

    let base = spread["base"].to_string();
    let half = spread["half_width"].to_string();
    Ok(Section {
        name: "topology",
        title: "Topology",
        question: format!(
            "Does the Theorem 1 certificate's error amplification, ‖L⁻¹‖₂ or ‖L⁻¹‖∞ (`synctrack \
             graph check --json`, docs/theory.md), predict the measured error? The sweep varies \
             `graph` over the chains 0 → 1 → … → N for N = 1…{}, the paper graph, a star and a \
             ring 1 → 2 → … → N → 1 with the leader link 0 → 1 (the `chain`, `star` and `ring` \
             generators). So that any N works, every run draws its initial states from \
             `plant.initial_spread` (base {base}, half-width {half}, the spread of \
             `scenarios/swarm-10k.json`, seed 0) instead of the paper's six `initial_states`, \
             so the paper-graph row is not the paper run.",
            gs.iter().filter(|g| g.kind == "chain").count()
        ),
        table,
        figure: "study_topology",
        caption: format!(
            "Largest tracking error after {after} s (log scale) against ‖L⁻¹‖₂ (top) and \
             ‖L⁻¹‖∞ (bottom) of each graph; the dashed line is the {} cm band.",
            TRACK_BAND * 100.0
        ),
        findings: findings(&gs, &certs, recs),
        runs: recs.len(),
        sweep_s: sw.wall_s,
        sweep_file: sw.file,
        rows: Value::Array(rows),
    })
}

/// The measured error against one norm of the certificate, one series per kind of graph.
fn norm_panel(
    gs: &[Graph],
    certs: &[Cert],
    recs: &[Record],
    after: f64,
    norm: &str,
    pick: impl Fn(&Cert) -> Option<f64>,
) -> Panel {
    let series = |kind: &str| -> (Vec<f64>, Vec<f64>) {
        gs.iter()
            .zip(certs)
            .zip(recs)
            .filter(|((g, _), _)| g.kind == kind)
            .map(|((_, c), r)| (pick(c).unwrap_or(f64::NAN), r.max_error()))
            .unzip()
    };
    let mut panel = Panel::new(
        format!("{norm} (certificate)"),
        format!("max |y_i − y_d|, t ≥ {after} s (m)"),
    )
    .log_y();
    let (x, y) = series("chain");
    panel.push(Series::markers("chains N = 1, 2, …", x, y, PALETTE[0]));
    for (k, kind) in ["paper", "star", "ring"].into_iter().enumerate() {
        let (x, y) = series(kind);
        let label = gs
            .iter()
            .find(|g| g.kind == kind)
            .map_or_else(|| kind.to_string(), Graph::name);
        panel.push(
            Series::markers(label, x, y, PALETTE[k + 1])
                .styled(SeriesStyle::Markers)
                .width(8),
        );
    }
    let x_max = certs.iter().filter_map(&pick).fold(1.0, f64::max);
    panel.push(Series::hline(
        Some(format!("{} cm band", TRACK_BAND * 100.0)),
        TRACK_BAND,
        1.0,
        x_max,
        Rgb::BLACK,
    ));
    panel
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    })
}

fn findings(gs: &[Graph], certs: &[Cert], recs: &[Record]) -> Vec<String> {
    let mut out = Vec::new();
    let chains: Vec<(usize, &Cert, &Record)> = gs
        .iter()
        .zip(certs)
        .zip(recs)
        .filter(|((g, _), _)| g.kind == "chain")
        .map(|((g, c), r)| (g.n, c, r))
        .collect();
    if let (Some(first), Some(last)) = (chains.first(), chains.last()) {
        let off: Vec<String> = chains
            .iter()
            .filter(|(n, c, _)| {
                c.norm_inf
                    .is_none_or(|x| (x - (*n as f64 + 1.0)).abs() > 1e-9)
            })
            .map(|(n, c, _)| format!("N = {n}: {}", opt(c.norm_inf)))
            .collect();
        let closed = if off.is_empty() {
            "‖L⁻¹‖∞ = N + 1, the closed form (L⁻¹ of a chain is lower-triangular ones)".to_string()
        } else {
            format!(
                "‖L⁻¹‖∞ differs from the closed form N + 1 at {}",
                off.join(", ")
            )
        };
        let (lo, hi) = range(
            chains
                .iter()
                .filter(|(_, _, r)| r.tracks())
                .map(|(n, _, r)| r.max_error() / *n as f64),
        );
        let per_hop = if lo.is_finite() {
            format!(
                ", and among those that track the error per follower in the chain, error / N, lies in [{}, {}] m",
                fmt_e(lo),
                fmt_e(hi)
            )
        } else {
            String::new()
        };
        out.push(format!(
            "For the chains N = {}…{}, {closed}; the error goes from {} m (N = {}) to {} m \
             (N = {}){per_hop}.",
            first.0,
            last.0,
            fmt_e(first.2.max_error()),
            first.0,
            fmt_e(last.2.max_error()),
            last.0,
        ));
    }
    let tracking: Vec<(&Cert, &Record)> = certs
        .iter()
        .zip(recs)
        .filter(|(c, r)| r.tracks() && c.norm_inf.is_some_and(|x| x > 1.0) && c.norm2.is_some())
        .collect();
    if tracking.len() >= 2 {
        let (a, b) = range(
            tracking
                .iter()
                .map(|(c, r)| r.max_error() / (c.norm_inf.unwrap_or(f64::NAN) - 1.0)),
        );
        let (c2, d2) = range(
            tracking
                .iter()
                .map(|(c, r)| r.max_error() / c.norm2.unwrap_or(f64::NAN)),
        );
        out.push(format!(
            "Over all {} graphs that track, error / (‖L⁻¹‖∞ − 1) lies in [{}, {}] m (max/min \
             {:.2}) and error / ‖L⁻¹‖₂ in [{}, {}] m (max/min {:.2}).",
            tracking.len(),
            fmt_e(a),
            fmt_e(b),
            b / a,
            fmt_e(c2),
            fmt_e(d2),
            d2 / c2
        ));
    }
    let failing: Vec<String> = gs
        .iter()
        .zip(certs)
        .zip(recs)
        .filter(|(_, r)| !r.tracks())
        .map(|((g, c), r)| {
            let what = match r.diverged_at() {
                Some(t) => format!("diverged at t = {t:.3} s"),
                None => format!(
                    "error {} m, {:.1} % of the inputs saturated",
                    fmt_e(r.max_error()),
                    100.0 * r.saturated_after()
                ),
            };
            format!(
                "the {} (‖L⁻¹‖₂ = {}, ‖L⁻¹‖∞ = {}): {what}",
                g.name(),
                opt(c.norm2),
                opt(c.norm_inf)
            )
        })
        .collect();
    if failing.is_empty() {
        out.push("Every graph of the study tracks.".into());
    } else {
        out.push(format!("Not tracking: {}.", failing.join("; ")));
    }
    out
}
