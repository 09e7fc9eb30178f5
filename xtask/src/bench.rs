//! `cargo xtask bench [--quick] [--no-criterion]`: the performance table of
//! `docs/performance.md`, measured in one go with the release `synctrack` binary.
//!
//! Rows:
//! - the paper scenario as a whole process (parse, simulate, write trace.csv and
//!   summary.json), median of several runs, and its real-time factor;
//! - the per-agent-step cost of the runner for N = 6, 100, 10⁴, 10⁵ followers on one thread
//!   (random sparse DAGs with mean in-degree 3, the swarm scenario's team and graph; the median
//!   and the fastest of five alternated rounds over the four sizes, one with `--quick`), the
//!   spread over N of both, and on two
//!   threads for the large teams, with the parallel efficiency and a check that one and two
//!   threads give byte-identical outputs;
//! - the bare cost of the basis evaluation plus the θ̂ update from the criterion bench
//!   `rbf_basis/n10_l40_basis_and_theta_update` (its `estimates.json`), and the ratio;
//! - the same paper algorithm in plain numpy (`xtask/peer/paper_numpy.py`) and in numba
//!   (`xtask/peer/paper_numba.py`, JIT excluded), each when installed, with the speed-ups of the
//!   whole synctrack process over them;
//! - the instructions per agent-step of the whole paper process, counted by
//!   `valgrind --tool=callgrind` (stable on a loaded machine), when valgrind is installed.
//! - the paper run from Python (`synctrack.run`, `xtask/peer/python_paper.py`) against the
//!   CLI process, when the Python package is installed (`pip install ./crates/python`).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::{Value, json};

use crate::util::{run_scenario, write_json};
use crate::{build_cli, workspace_root};

/// Options of the task.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output folder (scratch runs and `bench.md`).
    pub out: PathBuf,
    /// Fewer repetitions and shorter runs (a smoke check of the task itself).
    pub quick: bool,
    /// Skip the criterion bench of the basis (use an earlier `estimates.json` if present).
    pub no_criterion: bool,
    /// Cargo profile of the `synctrack` binary.
    pub cli_profile: String,
}

struct Run {
    wall_s: f64,
    summary: Value,
    dir: PathBuf,
}

fn run(bin: &Path, scenario: &Value, dir: &Path, threads: Option<usize>) -> Result<Run> {
    if dir.exists() {
        std::fs::remove_dir_all(dir)?;
    }
    let file = dir.with_extension("json");
    write_json(&file, scenario)?;
    let env: Vec<(&str, String)> = threads
        .map(|n| ("RAYON_NUM_THREADS", n.to_string()))
        .into_iter()
        .collect();
    let r = run_scenario(bin, &file, dir, &[], &env)?;
    if r.exit_code != 0 {
        bail!("`synctrack run {}` failed: {}", file.display(), r.stderr);
    }
    let (wall_s, summary) = (r.wall_s, r.summary);
    Ok(Run {
        wall_s,
        summary,
        dir: dir.to_path_buf(),
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn steps_per_s(r: &Run) -> f64 {
    r.summary["performance"]["agent_steps_per_s"]
        .as_f64()
        .unwrap_or(f64::NAN)
}

/// The summary without its `performance` block and the trace, for the determinism check.
fn outputs_equal(a: &Run, b: &Run) -> Result<bool> {
    let strip = |v: &Value| {
        let mut v = v.clone();
        if let Value::Object(m) = &mut v {
            m.remove("performance");
        }
        v
    };
    let ta = std::fs::read(a.dir.join("trace.csv"))?;
    let tb = std::fs::read(b.dir.join("trace.csv"))?;
    Ok(strip(&a.summary) == strip(&b.summary) && ta == tb)
}

/// A team of `n` followers: the swarm scenario with its graph size, horizon and recorded
/// agents changed.
fn team_scenario(swarm: &Value, n: usize, samples: usize) -> Value {
    let mut s = swarm.clone();
    let period = s["sample_period"].as_f64().unwrap_or(1e-3);
    s["name"] = json!(format!("bench-n{n}"));
    s["graph"]["generator"]["followers"] = json!(n);
    if s["graph"]["generator"].get("extra_edges").is_some() {
        // mean in-degree 3 as in the swarm, within what a DAG on n followers can hold
        s["graph"]["generator"]["extra_edges"] = json!((2 * n).min(n * (n + 1) / 2 - n));
    }
    s["horizon"] = json!(samples as f64 * period);
    s["metrics"]["after"] = json!(0.0);
    let agents: Vec<usize> = [1, 2, 10, 100, 1000, 10_000]
        .into_iter()
        .filter(|&i| i <= n)
        .collect();
    s["record"]["agents"] = json!(agents);
    s
}

/// Median time (ns) of a criterion bench, from `target/criterion/<id>/new/estimates.json`.
fn criterion_median_ns(root: &Path, id: &str) -> Option<f64> {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let path = target.join("criterion").join(id).join("new/estimates.json");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    v["median"]["point_estimate"].as_f64()
}

/// Run a python peer (`xtask/peer/NAME`) and read its `wall_s=` line; `None` when python3 or
/// the peer's module (numpy, numba) is missing or the peer fails.
fn python_peer(root: &Path, name: &str, horizon: f64) -> Option<f64> {
    let out = Command::new("python3")
        .arg(root.join("xtask/peer").join(name))
        .arg("--horizon")
        .arg(horizon.to_string())
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    // the peer prints its timing line on stderr
    let text = format!(
        "{} {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    text.split_whitespace()
        .find_map(|w| w.strip_prefix("wall_s="))
        .and_then(|w| w.parse().ok())
}

/// Time `synctrack.run` on the paper scenario from Python: `(median, min, max)` seconds,
/// or why it was skipped.
fn python_bindings_run(root: &Path, reps: usize) -> Result<(f64, f64, f64), String> {
    let out = Command::new("python3")
        .arg(root.join("xtask/peer/python_paper.py"))
        .arg(root.join("scenarios/paper.json"))
        .arg("--reps")
        .arg(reps.to_string())
        .output()
        .map_err(|e| format!("python3 not available ({e})"))?;
    if out.status.code() == Some(3) {
        return Err("the Python package is not installed (pip install ./crates/python)".into());
    }
    if !out.status.success() {
        return Err(format!(
            "python_paper.py failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let field = |key: &str| {
        text.split_whitespace()
            .find_map(|w| w.strip_prefix(key))
            .and_then(|w| w.parse::<f64>().ok())
    };
    match (field("wall_s="), field("min_s="), field("max_s=")) {
        (Some(w), Some(lo), Some(hi)) => Ok((w, lo, hi)),
        _ => Err(format!("python_paper.py printed no timing: {text}")),
    }
}

/// Instructions of the whole `synctrack run` of `scenario` under
/// `valgrind --tool=callgrind`; `None` when valgrind is missing or fails.
fn callgrind_instructions(bin: &Path, scenario: &Value, dir: &Path) -> Result<Option<u64>> {
    if dir.exists() {
        std::fs::remove_dir_all(dir)?;
    }
    let file = dir.with_extension("json");
    write_json(&file, scenario)?;
    let cg_out = dir.with_extension("callgrind");
    let out = match Command::new("valgrind")
        .arg("--tool=callgrind")
        .arg(format!("--callgrind-out-file={}", cg_out.display()))
        .arg(bin)
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(dir)
        .arg("--quiet")
        .output()
    {
        Ok(o) if o.status.success() => o,
        _ => return Ok(None),
    };
    // "==PID== Collected : N" is callgrind's total of the event it counts (Ir)
    let text = String::from_utf8_lossy(&out.stderr);
    Ok(text.lines().find_map(|l| {
        l.split_once("Collected :")
            .and_then(|(_, n)| n.trim().replace(',', "").parse().ok())
    }))
}

/// Run the task.
pub fn bench(opts: &Options) -> Result<()> {
    let root = workspace_root();
    let bin = build_cli(&opts.cli_profile)?;
    let out = crate::util::out_dir(&root, &opts.out);
    std::fs::create_dir_all(&out)?;
    let read = |name: &str| -> Result<Value> {
        let p = root.join("scenarios").join(name);
        Ok(serde_json::from_str(
            &std::fs::read_to_string(&p).with_context(|| p.display().to_string())?,
        )?)
    };
    let paper = read("paper.json")?;
    let swarm = read("swarm-10k.json")?;
    let mut table = String::new();
    let mut notes = String::new();
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let _ = writeln!(table, "| quantity | value |\n|---|---|");

    // 1. The paper scenario, whole process.
    let reps = if opts.quick { 1 } else { 7 };
    let horizon = paper["horizon"].as_f64().unwrap_or(f64::NAN);
    let mut walls = Vec::new();
    let mut inproc = Vec::new();
    for k in 0..reps {
        let r = run(&bin, &paper, &out.join(format!("paper-{k}")), None)?;
        walls.push(r.wall_s);
        inproc.push(
            r.summary["performance"]["wall_s"]
                .as_f64()
                .unwrap_or(f64::NAN),
        );
    }
    let paper_wall = median(walls.clone());
    let paper_steps = 6.0 * horizon / paper["sample_period"].as_f64().unwrap_or(1e-3);
    let _ = writeln!(
        table,
        "| paper scenario, whole process (6 agents, {horizon} s, 1 kHz, l = 40; median of {reps}) | {:.1} ms (min {:.1}, max {:.1}) |",
        1e3 * paper_wall,
        1e3 * walls.iter().copied().fold(f64::INFINITY, f64::min),
        1e3 * walls.iter().copied().fold(0.0, f64::max)
    );
    let paper_loop = median(inproc);
    let _ = writeln!(
        table,
        "| paper scenario, simulation loop only (median) | {:.1} ms |",
        1e3 * paper_loop
    );
    let _ = writeln!(
        table,
        "| paper real-time factor (whole process) | {:.0}× |",
        horizon / paper_wall
    );

    // 2. Per-agent-step cost against N, one thread; two threads for the large teams. The
    // one-thread runs go in alternated rounds (N = 6, 100, 10⁴, 10⁵, then again), and the
    // medians are compared: one run per N is one sample of a shared machine, whose speed
    // drifts by ±20 % over minutes (docs/performance.md). The fastest rounds are compared
    // too: a shared machine's noise only ever adds time, so the fastest of five rounds is the
    // nearest to what the work itself costs.
    let budget = if opts.quick { 2e6 } else { 2e7 };
    let rounds = if opts.quick { 1 } else { 5 };
    let sizes = [6usize, 100, 10_000, 100_000];
    let teams: Vec<(usize, usize, Value)> = sizes
        .iter()
        .map(|&n| {
            let samples = ((budget / n as f64) as usize).clamp(50, 40_000);
            (n, samples, team_scenario(&swarm, n, samples))
        })
        .collect();
    let mut rates: Vec<Vec<f64>> = vec![Vec::new(); sizes.len()];
    let mut last_run = Vec::new();
    for round in 0..rounds {
        last_run.clear();
        for (i, (n, _, s)) in teams.iter().enumerate() {
            let r = run(&bin, s, &out.join(format!("n{n}-t1")), Some(1))?;
            rates[i].push(steps_per_s(&r));
            if round + 1 == rounds {
                last_run.push(r);
            }
        }
    }
    let mut one_thread = Vec::new();
    let mut fastest = Vec::new();
    for (i, (n, samples, s)) in teams.iter().enumerate() {
        let ns: Vec<f64> = rates[i].iter().map(|r| 1e9 / r).collect();
        let med = median(ns.clone());
        one_thread.push((*n, med));
        fastest.push(ns.iter().copied().fold(f64::INFINITY, f64::min));
        let spread = if ns.len() > 1 {
            let (lo, hi) = ns.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
            format!(
                ", median of {} alternated rounds, {lo:.1}–{hi:.1}",
                ns.len()
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            table,
            "| runner, N = {n}, 1 thread ({samples} samples) | {med:.1} ns per agent-step ({:.2e} agent-steps/s{spread}) |",
            1e9 / med
        );
        if *n >= 10_000 && cpus >= 2 {
            // The efficiency is against the median of the 1-thread rounds: against one of
            // them, a round that ran slow could make it read over 100 %.
            let r = &last_run[i];
            let r2 = run(&bin, s, &out.join(format!("n{n}-t2")), Some(2))?;
            let rate2 = steps_per_s(&r2);
            let same = outputs_equal(r, &r2)?;
            let _ = writeln!(
                table,
                "| runner, N = {n}, 2 threads | {:.1} ns per agent-step; parallel efficiency {:.0} % (against the 1-thread median); outputs identical to 1 thread: {} |",
                1e9 / rate2,
                100.0 * rate2 * med / 1e9 / 2.0,
                if same { "yes" } else { "**no**" }
            );
            if !same {
                let _ = writeln!(
                    notes,
                    "- N = {n}: one and two threads gave different outputs"
                );
            }
        }
    }
    let costs: Vec<f64> = one_thread.iter().map(|(_, c)| *c).collect();
    let spread = |v: &[f64]| {
        v.iter().copied().fold(0.0, f64::max) / v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let _ = writeln!(
        table,
        "| per-agent-step cost, max/min over N = 6 … 10⁵ (1 thread, medians) | {:.2}× |",
        spread(&costs)
    );
    if rounds > 1 {
        let list: Vec<String> = fastest.iter().map(|c| format!("{c:.1}")).collect();
        let _ = writeln!(
            table,
            "| per-agent-step cost, max/min over N = 6 … 10⁵ (1 thread, fastest of {rounds} rounds: {} ns) | {:.2}× |",
            list.join(" / "),
            spread(&fastest)
        );
    }

    // 3. The bare cost: basis + θ̂ update (criterion).
    let id = "rbf_basis/n10_l40_basis_and_theta_update";
    if !opts.no_criterion {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args([
                "bench",
                "-q",
                "-p",
                "synctrack-nn",
                "--bench",
                "basis",
                "--",
                "--noplot",
                id,
            ])
            .current_dir(&root)
            .status()?;
        if !status.success() {
            bail!("cargo bench -p synctrack-nn failed");
        }
    }
    match criterion_median_ns(&root, id) {
        Some(bare) => {
            let _ = writeln!(
                table,
                "| bare basis + θ̂ update, n = 10, l = 40 (criterion median) | {bare:.1} ns |"
            );
            let paper_ns = 1e9 * paper_loop / paper_steps;
            let _ = writeln!(
                table,
                "| paper loop per agent-step / bare cost | {paper_ns:.1} ns / {bare:.1} ns = {:.2}× |",
                paper_ns / bare
            );
            for (n, c) in &one_thread {
                let _ = writeln!(
                    table,
                    "| runner N = {n} per agent-step / bare cost | {:.2}× |",
                    c / bare
                );
            }
        }
        None => {
            let _ = writeln!(
                notes,
                "- no criterion estimate for `{id}` (run without --no-criterion)"
            );
        }
    }

    // 4. The peers: the same algorithm in plain numpy and in numba (JIT excluded).
    let peer_h = if opts.quick { 2.0 } else { horizon };
    let ours = paper_wall * peer_h / horizon;
    // The peers time their simulation loop only (no interpreter start, no output); the
    // second ratio compares that with synctrack's own loop.
    let ours_loop = paper_loop * peer_h / horizon;
    let scaled = if opts.quick { ", scaled" } else { "" };
    for (label, file, module) in [
        ("plain numpy", "paper_numpy.py", "numpy"),
        ("numba (JIT excluded)", "paper_numba.py", "numba"),
    ] {
        match python_peer(&root, file, peer_h) {
            Some(w) => {
                let _ = writeln!(
                    table,
                    "| {label} peer, same algorithm, {peer_h} s | {w:.3} s ({:.1}× real time) |",
                    peer_h / w
                );
                let _ = writeln!(
                    table,
                    "| synctrack / {module} speed-up (whole process{scaled}) | {:.1}× |",
                    w / ours
                );
                let _ = writeln!(
                    table,
                    "| synctrack / {module} speed-up (simulation loops only{scaled}) | {:.1}× |",
                    w / ours_loop
                );
            }
            None => {
                let _ = writeln!(
                    notes,
                    "- {module} peer skipped: python3 with {module} not available (or `xtask/peer/{file}` failed)"
                );
            }
        }
    }

    // 5. Instructions per agent-step of the whole paper process (callgrind).
    match callgrind_instructions(&bin, &paper, &out.join("paper-callgrind"))? {
        Some(ir) => {
            let _ = writeln!(
                table,
                "| paper scenario, whole process, instructions (callgrind) | {ir} ({:.0} per agent-step, {paper_steps} agent-steps) |",
                ir as f64 / paper_steps
            );
        }
        None => {
            let _ = writeln!(
                notes,
                "- callgrind row skipped: valgrind not available (or it failed)"
            );
        }
    }

    // 5. The paper run from Python against the CLI process.
    match python_bindings_run(&root, reps) {
        Ok((w, lo, hi)) => {
            let _ = writeln!(
                table,
                "| paper run from Python, `synctrack.run` in one interpreter (median of {reps}) | {:.1} ms (min {:.1}, max {:.1}) |",
                1e3 * w,
                1e3 * lo,
                1e3 * hi
            );
            let _ = writeln!(
                table,
                "| paper run from Python / CLI process (target ≤ 1.3) | {:.2} |",
                w / paper_wall
            );
        }
        Err(why) => {
            let _ = writeln!(notes, "- Python row skipped: {why}");
        }
    }

    let mut md = String::new();
    let _ = writeln!(
        md,
        "`cargo xtask bench{}` on {cpus} CPUs (release binary, profile `{}`):\n",
        if opts.quick { " --quick" } else { "" },
        opts.cli_profile
    );
    md.push_str(&table);
    if !notes.is_empty() {
        let _ = writeln!(md, "\n{notes}");
    }
    std::fs::write(out.join("bench.md"), &md)?;
    print!("{md}");
    println!("\n(written to {})", out.join("bench.md").display());
    Ok(())
}
