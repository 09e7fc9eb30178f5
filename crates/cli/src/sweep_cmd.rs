//! `synctrack sweep SWEEP --out DIR [--jobs N] [--shard K/N] [--resume]` (also spelled
//! `synctrack sweep run ...`) and `synctrack sweep merge DIR... [--out DIR]`.

use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use synctrack_sim::scenario::Registry;
use synctrack_sim::sweep::SimExecutor;
use synctrack_sweep::{
    Observer, Plan, RESULTS_FILE, RunOptions, RunRecord, Shard, Sweep, SweepError, merge, run_sweep,
};

use crate::Failure;

/// Arguments of `synctrack sweep`: a sweep file with its flags, or a subcommand.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    #[command(flatten)]
    run: SweepRunArgs,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Run a sweep (the same as `synctrack sweep SWEEP ...`).
    Run(SweepRunArgs),
    /// Combine the output folders of shards; report missing and duplicate runs (exit 1).
    Merge(MergeArgs),
}

/// `synctrack sweep [run] SWEEP --out DIR [--jobs N] [--shard K/N] [--resume] [--quiet]`.
#[derive(Debug, Args)]
struct SweepRunArgs {
    /// Sweep file (JSON); see docs/sweeps.md.
    #[arg(required = true, value_name = "SWEEP")]
    sweep: Option<PathBuf>,
    /// Output folder: sweep.json (the manifest) and results.jsonl (one line per run).
    #[arg(long, required = true, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Worker threads (default: the number of CPUs).
    #[arg(long, value_name = "N")]
    jobs: Option<NonZeroUsize>,
    /// Run only shard K of N (1-based): every N-th run in sorted id order (sizes within one).
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Continue the sweep in --out, skipping the runs already recorded.
    #[arg(long)]
    resume: bool,
    /// No progress bar and no closing line.
    #[arg(long)]
    quiet: bool,
}

/// `synctrack sweep merge DIR... [--out DIR]`.
#[derive(Debug, Args)]
struct MergeArgs {
    /// Output folders of the shards (each holds sweep.json and results.jsonl).
    #[arg(required = true, num_args = 1.., value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Write the merged folder here (it may then be completed with --resume).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// `synctrack sweep`.
pub fn main(args: SweepArgs, registry: &Registry) -> Result<(), Failure> {
    match args.command {
        Some(SweepCommand::Run(run)) => run_cmd(run, registry),
        Some(SweepCommand::Merge(m)) => merge_cmd(m),
        None => run_cmd(args.run, registry),
    }
}

fn sweep_failure(e: SweepError) -> Failure {
    if e.is_bad_input() {
        Failure::BadInput(e.to_string())
    } else {
        Failure::Failed(e.to_string())
    }
}

fn run_cmd(args: SweepRunArgs, registry: &Registry) -> Result<(), Failure> {
    let (Some(file), Some(out)) = (args.sweep, args.out) else {
        return Err(Failure::BadInput(
            "sweep: SWEEP and --out DIR are required".into(),
        ));
    };
    let sweep = Sweep::from_file(&file).map_err(sweep_failure)?;
    let jobs = args
        .jobs
        .or_else(|| std::thread::available_parallelism().ok())
        .unwrap_or(NonZeroUsize::MIN);
    let shard = args.shard.unwrap_or(Shard::ALL);
    let options = RunOptions {
        out: out.clone(),
        jobs,
        shard,
        resume: args.resume,
    };
    let executor = SimExecutor::new(file.display().to_string(), registry.clone());
    let mut progress = Progress::new(args.quiet);
    let outcome = run_sweep(&sweep, &executor, &options, &mut progress);
    progress.bar.finish_and_clear();
    let outcome = outcome.map_err(sweep_failure)?;
    if !args.quiet {
        let plan = outcome.plan;
        let part = if shard.is_all() {
            String::new()
        } else {
            format!(" in shard {shard}")
        };
        let failed = match outcome.failed {
            0 => String::new(),
            n => format!(" ({n} failed; their errors are recorded)"),
        };
        let failed = match progress.lost_tracking {
            0 => failed,
            n => format!("{failed} ({n} completed but lost tracking: summary.status)"),
        };
        eprintln!(
            "sweep: {} runs{part} of {}: {} done now{failed}, {} done before; results in {}",
            plan.in_shard,
            plan.total,
            outcome.ran,
            plan.already_done,
            out.join(RESULTS_FILE).display()
        );
    }
    Ok(())
}

fn merge_cmd(args: MergeArgs) -> Result<(), Failure> {
    let report = merge(&args.dirs, args.out.as_deref()).map_err(sweep_failure)?;
    let kept = match report.kept {
        0 => String::new(),
        n => format!(" ({n} kept from the earlier merge there)"),
    };
    println!(
        "merge: {} folders, {} runs in the sweep, {} found, {} missing, {} duplicated{}",
        args.dirs.len(),
        report.total,
        report.found,
        report.missing.len(),
        report.duplicates.len(),
        report
            .written
            .as_ref()
            .map(|d| format!("; merged into {}{kept}", d.display()))
            .unwrap_or_default()
    );
    for run in &report.missing {
        let params = serde_json::to_string(&run.params).unwrap_or_default();
        println!("missing {} {params}", run.run);
    }
    for id in &report.duplicates {
        let how = if report.conflicting.contains(id) {
            " (records differ)"
        } else {
            ""
        };
        println!("duplicate {id}{how}");
    }
    if report.is_complete() {
        return Ok(());
    }
    let list = |ids: Vec<&str>| {
        let shown: Vec<&str> = ids.iter().copied().take(10).collect();
        let more = if ids.len() > 10 {
            format!(" and {} more", ids.len() - 10)
        } else {
            String::new()
        };
        format!("{}{more}", shown.join(", "))
    };
    let mut parts = Vec::new();
    if !report.missing.is_empty() {
        let ids = report.missing.iter().map(|r| r.run.as_str()).collect();
        parts.push(format!(
            "{} of {} runs are missing: {}",
            report.missing.len(),
            report.total,
            list(ids)
        ));
    }
    if !report.duplicates.is_empty() {
        let ids = report.duplicates.iter().map(String::as_str).collect();
        parts.push(format!(
            "{} runs are recorded more than once: {}",
            report.duplicates.len(),
            list(ids)
        ));
    }
    Err(Failure::Failed(format!(
        "sweep merge: {} (all listed on stdout)",
        parts.join("; ")
    )))
}

/// The progress bar: runs done, rate, ETA; hidden when stderr is not a terminal.
struct Progress {
    bar: ProgressBar,
    /// Completed runs whose summary says `lost_tracking`.
    lost_tracking: usize,
}

impl Progress {
    fn new(quiet: bool) -> Self {
        let bar = ProgressBar::with_draw_target(
            Some(0),
            if quiet {
                ProgressDrawTarget::hidden()
            } else {
                ProgressDrawTarget::stderr()
            },
        );
        let style = ProgressStyle::with_template(
            "sweep {bar:30} {pos}/{len} runs  {per_sec}  ETA {eta}  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        Progress {
            bar,
            lost_tracking: 0,
        }
    }
}

impl Observer for Progress {
    fn started(&mut self, plan: &Plan) {
        self.bar
            .set_length((plan.in_shard - plan.already_done) as u64);
        self.bar.enable_steady_tick(Duration::from_millis(250));
    }
    fn finished(&mut self, record: &RunRecord) {
        self.bar.inc(1);
        if record.error.is_some() {
            self.bar.set_message("(some runs failed)");
        }
        let status = record.summary.as_ref().map(|s| &s["status"]);
        if status.is_some_and(|s| s == "lost_tracking") {
            self.lost_tracking += 1;
        }
    }
}
