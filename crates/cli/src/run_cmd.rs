//! `synctrack run SCENARIO --out DIR [--plots] [--quiet]` and `synctrack schema`.
//!
//! Validate, then run: the scenario is parsed and validated, and `--out` checked, before
//! anything is created, so bad input (exit 2) leaves the output folder untouched. Every file
//! is written to a temporary name inside DIR and renamed, so a file with a final name is
//! complete. A run that diverges still writes what it recorded, then exits 1.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::Args;
use synctrack_sim::observe::{Observer, Sample};
use synctrack_sim::output::write_trace_csv;
use synctrack_sim::scenario::{Registry, Scenario};

use crate::Failure;

/// Arguments of `synctrack run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (JSON).
    pub scenario: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the figures.
    #[arg(long)]
    pub plots: bool,
    /// No progress line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Arguments of `synctrack schema`.
#[derive(Debug, Args)]
pub struct SchemaArgs {}

/// Progress on stderr: nothing for the first two seconds, then one line refreshed twice a
/// second (checked every 1000 samples, so it costs nothing measurable).
struct ProgressLine {
    started: Instant,
    last: Option<Instant>,
    horizon: f64,
    shown: bool,
}

impl Observer for ProgressLine {
    fn observe(&mut self, s: &Sample<'_>) {
        if !s.k.is_multiple_of(1000) {
            return;
        }
        let now = Instant::now();
        if now.duration_since(self.started) < Duration::from_secs(2)
            || self
                .last
                .is_some_and(|l| now.duration_since(l) < Duration::from_millis(500))
        {
            return;
        }
        self.last = Some(now);
        self.shown = true;
        let pct = if self.horizon > 0.0 {
            100.0 * s.t / self.horizon
        } else {
            100.0
        };
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\rsynctrack: t = {:.2} / {} s ({pct:.0} %), {:.1} s elapsed   ",
            s.t,
            self.horizon,
            now.duration_since(self.started).as_secs_f64()
        );
        let _ = err.flush();
    }
}

fn bad_input(msg: impl std::fmt::Display) -> Failure {
    Failure::BadInput(msg.to_string())
}

/// Write `bytes` to `dir/name` through a temporary file in the same folder and a rename.
fn write_atomic(
    dir: &Path,
    name: &str,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), Failure> {
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let fail = |e: std::io::Error| {
        Failure::Failed(format!("cannot write {}: {e}", dir.join(name).display()))
    };
    let file = std::fs::File::create(&tmp).map_err(fail)?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    let result = write(&mut w).and_then(|()| w.flush());
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(e));
    }
    drop(w);
    std::fs::rename(&tmp, dir.join(name)).map_err(fail)
}

/// `synctrack run`.
pub fn run(args: RunArgs, registry: &Registry) -> Result<(), Failure> {
    let scenario = Scenario::load_with(&args.scenario, registry).map_err(bad_input)?;
    if args.out.exists() && !args.out.is_dir() {
        return Err(bad_input(format!(
            "--out {}: exists and is not a folder",
            args.out.display()
        )));
    }
    for w in scenario.warnings() {
        eprintln!("synctrack: warning: {}: {w}", args.scenario.display());
    }
    let mut progress = ProgressLine {
        started: Instant::now(),
        last: None,
        horizon: scenario.horizon(),
        shown: false,
    };
    let outcome = if args.quiet {
        scenario.run(&mut [])
    } else {
        scenario.run(&mut [&mut progress])
    }
    .map_err(|e| Failure::Failed(format!("{}: {e}", args.scenario.display())))?;
    if progress.shown {
        eprintln!();
    }
    let out = &args.out;
    std::fs::create_dir_all(out)
        .map_err(|e| Failure::Failed(format!("cannot create {}: {e}", out.display())))?;
    write_atomic(out, "trace.csv", |w| write_trace_csv(&outcome.trace, w))?;
    for w in outcome.run_warnings() {
        eprintln!("synctrack: warning: {}: {w}", args.scenario.display());
    }
    let summary = scenario.summary(&outcome);
    let json = summary
        .to_json()
        .map_err(|e| Failure::Failed(format!("summary.json: {e}")))?;
    write_atomic(out, "summary.json", |w| w.write_all(json.as_bytes()))?;
    if args.plots {
        write_figures(&outcome.trace, out)?;
    }
    match &outcome.error {
        None => Ok(()),
        Some(d) => Err(Failure::Failed(format!(
            "{}: {d}; what was recorded up to t = {} s is in {}",
            args.scenario.display(),
            outcome.stats.t_final,
            out.display()
        ))),
    }
}

/// Figures into a temporary sub-folder, then renamed into `out` one by one.
fn write_figures(trace: &synctrack_sim::Trace, out: &Path) -> Result<(), Failure> {
    if trace.is_empty() {
        return Err(Failure::Failed(
            "--plots: nothing was recorded, no figures drawn".into(),
        ));
    }
    let tmp = out.join(format!(".figures.tmp-{}", std::process::id()));
    let written = synctrack_report::write_paper_figures(trace, &tmp)
        .map_err(|e| Failure::Failed(format!("--plots: {e}")));
    let result = written.and_then(|paths| {
        for p in paths {
            let name = p.file_name().map(|n| n.to_owned()).unwrap_or_default();
            std::fs::rename(&p, out.join(&name))
                .map_err(|e| Failure::Failed(format!("--plots: {e}")))?;
        }
        Ok(())
    });
    let _ = std::fs::remove_dir_all(&tmp);
    result
}

/// `synctrack schema`.
pub fn schema(_args: SchemaArgs, registry: &Registry) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(&registry.json_schema())
        .map_err(|e| Failure::Failed(e.to_string()))?;
    println!("{text}");
    Ok(())
}
