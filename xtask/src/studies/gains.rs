//! `gains`: the tracking error on the grid k × γ2 (the paper has k = 3, γ2 = 100).

use std::fmt::Write as _;

use anyhow::Result;
use serde_json::{Value, json};
use synctrack_report::{LinePlot, PALETTE, Panel, Rgb, Series};

use super::{Ctx, Record, Section, TRACK_BAND, finite, fmt_e, yes};

const K: [f64; 4] = [1.5, 3.0, 6.0, 12.0];
const GAMMA2: [f64; 3] = [10.0, 100.0, 1000.0];
const QUICK_K: [f64; 2] = [1.5, 12.0];
const QUICK_GAMMA2: [f64; 2] = [10.0, 1000.0];

/// `3`, `1.5`, `1000`.
fn num(v: f64) -> String {
    format!("{v}")
}

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Section> {
    let (ks, gs): (&[f64], &[f64]) = if ctx.quick {
        (&QUICK_K, &QUICK_GAMMA2)
    } else {
        (&K, &GAMMA2)
    };
    let sweep = ctx.sweep_file(
        "gains study: the paper scenario on the grid controller.k x controller.gamma2 (docs/studies.md)",
        &[],
        &[
            ("controller.k", ks.iter().map(|&k| json!(k)).collect()),
            ("controller.gamma2", gs.iter().map(|&g| json!(g)).collect()),
        ],
    );
    let sw = ctx.run_sweep("gains", &sweep)?;
    let recs = &sw.records;
    let at = |i: usize, j: usize| &recs[i * gs.len() + j];
    let after = ctx.after;

    let mut table = String::new();
    let _ = writeln!(
        table,
        "| k | γ2 | outcome | max error after {after} s (m) | rms error (m) | saturated after {after} s | max ‖θ̂‖ | max φ̂ | tracks |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for (i, k) in ks.iter().enumerate() {
        for (j, g) in gs.iter().enumerate() {
            let r = at(i, j);
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {} | {} | {:.1} | {:.1} | {} |",
                num(*k),
                num(*g),
                r.outcome(),
                r.error_cell(),
                fmt_e(r.num("/tracking/rms_error")),
                r.saturated_cell(),
                r.num("/adaptation/max_theta_norm"),
                r.num("/adaptation/max_phi_hat"),
                yes(r.tracks())
            );
            rows.push(json!({
                "run": r.run,
                "k": k,
                "gamma2": g,
                "diverged_at": r.diverged_at(),
                "max_abs_error": finite(r.max_error()),
                "saturated_fraction_after": finite(r.saturated_after()),
                "tracks": r.tracks(),
            }));
        }
    }

    let mut panel = Panel::new("gain k", format!("max |y_i − y_d|, t ≥ {after} s (m)"))
        .log_x()
        .log_y();
    panel.x_range = Some((1.0, 20.0));
    for (j, g) in gs.iter().enumerate() {
        let y = (0..ks.len()).map(|i| at(i, j).max_error()).collect();
        panel.push(Series::markers(
            format!("γ2 = {}", num(*g)),
            ks.to_vec(),
            y,
            PALETTE[j % PALETTE.len()],
        ));
    }
    panel.push(Series::hline(
        Some(format!("{} cm band", TRACK_BAND * 100.0)),
        TRACK_BAND,
        ks[0],
        ks[ks.len() - 1],
        Rgb::BLACK,
    ));
    let plot = LinePlot::single(panel).titled("Tracking error against the gains k and γ2");
    ctx.figure("study_gains", &plot)?;

    Ok(Section {
        name: "gains",
        title: "Gains k and γ2",
        question: format!(
            "How does the tracking error depend on the gain k on s and on the adaptation gain γ2 \
             of θ̂? The sweep is the grid k ∈ {{{}}} × γ2 ∈ {{{}}} on `scenarios/paper.json` \
             (which has k = 3, γ2 = 100).",
            ks.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", "),
            gs.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", "),
        ),
        table,
        figure: "study_gains",
        caption: format!(
            "Largest tracking error after {after} s against k (log scales), one line per γ2; the \
             dashed line is the {} cm band.",
            TRACK_BAND * 100.0
        ),
        findings: findings(ctx, ks, gs, recs),
        runs: recs.len(),
        sweep_s: sw.wall_s,
        sweep_file: sw.file,
        rows: Value::Array(rows),
    })
}

fn findings(ctx: &Ctx, ks: &[f64], gs: &[f64], recs: &[Record]) -> Vec<String> {
    let after = ctx.after;
    let at = |i: usize, j: usize| &recs[i * gs.len() + j];
    let points: Vec<(f64, f64, &Record)> = ks
        .iter()
        .enumerate()
        .flat_map(|(i, &k)| gs.iter().enumerate().map(move |(j, &g)| (i, j, k, g)))
        .map(|(i, j, k, g)| (k, g, at(i, j)))
        .collect();
    let mut out = Vec::new();
    if let Some((_, _, r)) = points.iter().find(|(k, g, _)| *k == 3.0 && *g == 100.0) {
        out.push(format!(
            "The paper's gains (k = 3, γ2 = 100) give {} m.",
            fmt_e(r.max_error())
        ));
    }
    let tracking: Vec<&(f64, f64, &Record)> = points.iter().filter(|p| p.2.tracks()).collect();
    if let (Some(best), Some(worst)) = (
        tracking
            .iter()
            .min_by(|a, b| a.2.max_error().total_cmp(&b.2.max_error())),
        tracking
            .iter()
            .max_by(|a, b| a.2.max_error().total_cmp(&b.2.max_error())),
    ) {
        out.push(format!(
            "Among the runs that track, the error ranges from {} m (k = {}, γ2 = {}) to {} m \
             (k = {}, γ2 = {}).",
            fmt_e(best.2.max_error()),
            num(best.0),
            num(best.1),
            fmt_e(worst.2.max_error()),
            num(worst.0),
            num(worst.1),
        ));
    }
    let per_gamma: Vec<String> = gs
        .iter()
        .enumerate()
        .map(|(j, g)| {
            let e: Vec<f64> = (0..ks.len()).map(|i| at(i, j).max_error()).collect();
            let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            format!("[{}, {}] m at γ2 = {}", fmt_e(lo), fmt_e(hi), num(*g))
        })
        .collect();
    out.push(format!(
        "Over k from {} to {} the error spans {}.",
        num(ks[0]),
        num(ks[ks.len() - 1]),
        per_gamma.join(", ")
    ));
    let failing: Vec<String> = points
        .iter()
        .filter(|p| !p.2.tracks())
        .map(|(k, g, r)| match r.diverged_at() {
            Some(t) => format!(
                "(k = {}, γ2 = {}: diverged at t = {t:.3} s)",
                num(*k),
                num(*g)
            ),
            None => format!(
                "(k = {}, γ2 = {}: {} m, {:.1} % saturated)",
                num(*k),
                num(*g),
                fmt_e(r.max_error()),
                100.0 * r.saturated_after()
            ),
        })
        .collect();
    if failing.is_empty() {
        out.push("Every run of the grid tracks.".to_string());
    } else {
        out.push(format!(
            "{} of the {} runs do not track (saturated: share of the inputs after {after} s): {}.",
            failing.len(),
            points.len(),
            failing.join(", ")
        ));
    }
    out
}
