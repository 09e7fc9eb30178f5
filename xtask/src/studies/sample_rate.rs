//! `sample-rate`: the paper's gains at sample periods from 0.5 ms to 50 ms, denser between
//! 1 and 1.25 ms where the team stops tracking. Periods are 1/f for whole rates f in Hz, so
//! every one divides the 40 s horizon.

use std::fmt::Write as _;

use anyhow::Result;
use serde_json::{Value, json};
use synctrack_report::{LinePlot, PALETTE, Panel, Rgb, Series};

use super::{Ctx, Record, Section, TRACK_BAND, finite, fmt_e, yes};

/// Sample rates (Hz), fastest first.
const RATES_HZ: [f64; 14] = [
    2000.0, 1250.0, 1000.0, 950.0, 900.0, 875.0, 850.0, 800.0, 625.0, 500.0, 200.0, 100.0, 50.0,
    20.0,
];
/// The quick variant: the paper's rate, 500 Hz, and 20 Hz (which diverges at once,
/// docs/scenarios.md).
const QUICK_RATES_HZ: [f64; 3] = [1000.0, 500.0, 20.0];

fn ms(t: f64) -> String {
    format!("{:.4}", 1e3 * t)
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

/// Run the study.
pub fn run(ctx: &Ctx) -> Result<Section> {
    let rates: &[f64] = if ctx.quick {
        &QUICK_RATES_HZ
    } else {
        &RATES_HZ
    };
    let periods: Vec<f64> = rates.iter().map(|f| 1.0 / f).collect();
    let sweep = ctx.sweep_file(
        "sample-rate study: the paper scenario at sample periods T = 1/f (docs/studies.md)",
        &[],
        &[("sample_period", periods.iter().map(|&t| json!(t)).collect())],
    );
    let sw = ctx.run_sweep("sample-rate", &sweep)?;
    let recs = &sw.records;
    let after = ctx.after;

    let mut table = String::new();
    let _ = writeln!(
        table,
        "| rate (Hz) | T (ms) | outcome | max error after {after} s (m) | worst follower | saturated after {after} s | max φ̂ | tracks |"
    );
    let _ = writeln!(table, "|---|---|---|---|---|---|---|---|");
    let mut rows = Vec::new();
    for ((f, t), r) in rates.iter().zip(&periods).zip(recs) {
        let worst = r.worst_agent();
        let _ = writeln!(
            table,
            "| {f:.0} | {} | {} | {} | {} | {} | {:.1} | {} |",
            ms(*t),
            r.outcome(),
            r.error_cell(),
            worst.map_or("—".into(), |(i, _)| i.to_string()),
            r.saturated_cell(),
            r.num("/adaptation/max_phi_hat"),
            yes(r.tracks()),
        );
        rows.push(json!({
            "run": r.run,
            "rate_hz": f,
            "sample_period": t,
            "diverged_at": r.diverged_at(),
            "max_abs_error": finite(r.max_error()),
            "worst_agent": worst.map(|w| w.0),
            "saturated_fraction": finite(r.num("/control/saturated_fraction")),
            "saturated_fraction_after": finite(r.saturated_after()),
            "max_phi_hat": finite(r.num("/adaptation/max_phi_hat")),
            "tracks": r.tracks(),
        }));
    }

    let findings = findings(ctx, &periods, recs);
    let boundary_note = match recs.iter().position(|r| !r.tracks()) {
        Some(k) if k > 0 => format!("tracks up to T = {} ms", ms(periods[k - 1])),
        Some(_) => "no period tracks".into(),
        None => "every period tracks".into(),
    };
    let mut plot = LinePlot {
        title: Some("The paper's gains against the sample period".into()),
        panels: vec![
            error_panel(after, &periods, recs),
            saturation_panel(after, &periods, recs),
        ],
        notes: vec![boundary_note],
    };
    let diverged: Vec<String> = periods
        .iter()
        .zip(recs)
        .filter(|(_, r)| r.diverged_at().is_some())
        .map(|(t, _)| format!("{} ms", ms(*t)))
        .collect();
    if !diverged.is_empty() {
        plot.notes
            .push(format!("diverged: T = {}", diverged.join(", ")));
    }
    ctx.figure("study_sample_rate", &plot)?;

    Ok(Section {
        name: "sample-rate",
        title: "Sample rate",
        question: format!(
            "With the paper's gains (k = 3, γ2 = 100, everything else as in \
             `scenarios/paper.json`), up to which sample period T does the team still track, and \
             does the 500 Hz controller diverge? The sweep varies `sample_period` over {} values \
             T = 1/f for whole rates f in Hz (so that T divides the horizon), from {} ms to {} \
             ms{}; each run keeps the {} s horizon.",
            periods.len(),
            ms(periods[0]),
            ms(periods[periods.len() - 1]),
            if ctx.quick {
                ""
            } else {
                ", denser between 1 and 1.25 ms where the team stops tracking"
            },
            ctx.horizon
        ),
        table,
        figure: "study_sample_rate",
        caption: format!(
            "Largest tracking error after {after} s (top, log scale; the dashed line is the \
             {} cm band) and the fraction of saturated inputs after {after} s (bottom) against \
             the sample period.",
            TRACK_BAND * 100.0
        ),
        findings,
        runs: recs.len(),
        sweep_s: sw.wall_s,
        sweep_file: sw.file,
        rows: Value::Array(rows),
    })
}

fn error_panel(after: f64, periods: &[f64], recs: &[Record]) -> Panel {
    let x: Vec<f64> = periods.iter().map(|t| 1e3 * t).collect();
    let y: Vec<f64> = recs.iter().map(Record::max_error).collect();
    let (lo, hi) = (x[0].min(x[x.len() - 1]), x[0].max(x[x.len() - 1]));
    Panel::new(
        "sample period T (ms)",
        format!("max |y_i − y_d|, t ≥ {after} s (m)"),
    )
    .log_x()
    .log_y()
    .with(Series::markers("max error", x, y, PALETTE[0]))
    .with(Series::hline(
        Some(format!("{} cm band", TRACK_BAND * 100.0)),
        TRACK_BAND,
        lo,
        hi,
        Rgb::BLACK,
    ))
}

fn saturation_panel(after: f64, periods: &[f64], recs: &[Record]) -> Panel {
    let x: Vec<f64> = periods.iter().map(|t| 1e3 * t).collect();
    let y: Vec<f64> = recs.iter().map(Record::saturated_after).collect();
    let mut p = Panel::new("sample period T (ms)", format!("saturated after {after} s"))
        .log_x()
        .with(Series::markers("saturated fraction", x, y, PALETTE[3]));
    p.y_range = Some((-0.05, 1.05));
    p
}

fn findings(ctx: &Ctx, periods: &[f64], recs: &[Record]) -> Vec<String> {
    let after = ctx.after;
    let mut out = Vec::new();
    match recs.iter().position(|r| !r.tracks()) {
        None => out.push(format!(
            "The team tracks at every period of the sweep, up to T = {} ms.",
            ms(periods[periods.len() - 1])
        )),
        Some(0) => out.push(format!(
            "The team does not track even at the shortest period, T = {} ms.",
            ms(periods[0])
        )),
        Some(k) => {
            let again: Vec<String> = periods[k..]
                .iter()
                .zip(&recs[k..])
                .filter(|(_, r)| r.tracks())
                .map(|(t, _)| format!("{} ms", ms(*t)))
                .collect();
            let tail = if again.is_empty() {
                "nor at any longer period of the sweep".to_string()
            } else {
                format!("but again at T = {}", again.join(", "))
            };
            out.push(format!(
                "With the paper's gains the team tracks at every period up to T = {} ms ({:.0} \
                 Hz, error {} m); it does not at T = {} ms ({:.0} Hz), {tail}, so the boundary \
                 lies between these two periods.",
                ms(periods[k - 1]),
                1.0 / periods[k - 1],
                fmt_e(recs[k - 1].max_error()),
                ms(periods[k]),
                1.0 / periods[k],
            ));
            let r = &recs[k];
            if let Some((agent, err)) = r.worst_agent() {
                let others = r.summary["tracking"]["per_agent"]
                    .as_array()
                    .map(|a| {
                        a.iter()
                            .filter(|x| x["agent"].as_u64() != Some(agent))
                            .filter_map(|x| x["max_abs_error"].as_f64())
                            .fold(0.0, f64::max)
                    })
                    .unwrap_or(f64::NAN);
                out.push(format!(
                    "At T = {} ms the largest error, {} m, is follower {agent}'s (the other \
                     followers stay below {} m), and {:.1} % of the inputs after {after} s are \
                     saturated.",
                    ms(periods[k]),
                    fmt_e(err),
                    fmt_e(others),
                    100.0 * r.saturated_after()
                ));
            }
        }
    }
    if let Some((_, r)) = periods
        .iter()
        .zip(recs)
        .find(|(t, _)| (**t - 0.002).abs() < 1e-12)
    {
        let how = match r.diverged_at() {
            Some(t) => format!("diverges at t = {t:.3} s"),
            None => format!(
                "does not diverge (it runs the whole {} s inside the flight envelope)",
                ctx.horizon
            ),
        };
        out.push(format!(
            "The 500 Hz controller (T = 2 ms) {how}; its error after {after} s is {} m with {:.1} \
             % of the inputs saturated, so it {} track.",
            fmt_e(r.max_error()),
            100.0 * r.saturated_after(),
            if r.tracks() { "does" } else { "does not" }
        ));
    }
    let diverged: Vec<String> = periods
        .iter()
        .zip(recs)
        .filter_map(|(t, r)| {
            r.diverged_at()
                .map(|at| format!("T = {} ms (at t = {at:.3} s)", ms(*t)))
        })
        .collect();
    if diverged.is_empty() {
        out.push(format!(
            "No run diverged within the {} s horizon.",
            ctx.horizon
        ));
    } else {
        out.push(format!(
            "The runs that diverged within the {} s horizon: {}.",
            ctx.horizon,
            diverged.join(", ")
        ));
    }
    out
}
