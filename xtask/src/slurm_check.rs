//! `cargo xtask slurm-check [--out DIR] [--shards N] [--wait-s S]`: run the Slurm scripts of
//! `deploy/slurm/` on a real one-node Slurm and check what they produce.
//!
//! Needs root. Where `slurmctld`, `slurmd`, `munged` or the Slurm clients are missing it
//! installs Debian's `slurm-wlm` and `munge` (`apt-get update`, then `apt-get install
//! --no-install-recommends`, with service starts denied so that nothing but this task starts a
//! daemon). It writes a one-node configuration under `OUT/etc` (`cluster`), starts `munged`
//! (unless one already answers), `slurmctld` and `slurmd` in the foreground as its own
//! children, runs `deploy/slurm/submit.sh scenarios/sweeps/smoke.json OUT/run N` and waits
//! for the array and the dependent merge. Then it runs the same sweep locally with
//! `synctrack sweep --jobs 1` and checks that the shards differ in size by at most one run and
//! that the merged `results.jsonl` equals the local one byte for byte once each line's
//! `timing` is cut away (the text is compared, not parsed numbers, so a lossy parser cannot
//! hide a lossy merge). Every wait is bounded by `--wait-s`; a daemon that does not come up
//! is named with the end of its log. The daemons are stopped at the end, also on failure. An
//! earlier run's `OUT` is cleared first; a folder holding anything else is refused.

mod cluster;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};

use crate::util::out_dir;
use crate::{build_cli, workspace_root};
use cluster::{Cluster, find_program, run_bounded, tail};

/// The sweep that is run on the cluster and locally.
const SWEEP: &str = "scenarios/sweeps/smoke.json";
/// What the check needs on the PATH (or in /usr/sbin); Debian's packages that give them.
const PROGRAMS: [&str; 8] = [
    "munged",
    "munge",
    "slurmctld",
    "slurmd",
    "sbatch",
    "scontrol",
    "sinfo",
    "scancel",
];
const PACKAGES: [&str; 2] = ["slurm-wlm", "munge"];
/// Limit of `apt-get update` and of `apt-get install` (s): downloads are slower than daemons.
const APT_LIMIT_S: u64 = 600;

/// Options of the task.
#[derive(Debug, Clone)]
pub struct Options {
    /// Work folder: configuration, daemon state and logs, the sweep folders.
    pub out: PathBuf,
    /// Number of shards (array tasks).
    pub shards: u32,
    /// Limit of each wait (s): a daemon coming up, the jobs finishing.
    pub wait_s: u64,
    /// Cargo profile of the `synctrack` binary.
    pub cli_profile: String,
}

/// Wall time of each phase, for the closing line.
#[derive(Default)]
struct Phases(Vec<(&'static str, f64)>);

impl Phases {
    fn time<T>(&mut self, name: &'static str, f: impl FnOnce() -> Result<T>) -> Result<T> {
        let start = Instant::now();
        eprintln!("slurm-check: {name}...");
        let out = f().with_context(|| format!("slurm-check: {name}"))?;
        self.0.push((name, start.elapsed().as_secs_f64()));
        Ok(out)
    }

    fn line(&self) -> String {
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|(name, s)| format!("{name} {s:.1} s"))
            .collect();
        parts.join(", ")
    }
}

/// The task.
pub fn slurm_check(opts: &Options) -> Result<()> {
    let started = Instant::now();
    let root = workspace_root();
    let work = out_dir(&root, &opts.out);
    let limit = Duration::from_secs(opts.wait_s);
    require_root()?;
    clear_work(&work)?;
    let mut phases = Phases::default();
    let installed = phases.time("install", ensure_installed)?;
    let bin = phases.time("build", || build_cli(&opts.cli_profile))?;
    let run = work.join("run");
    let local = work.join("local");
    let merged = {
        let cluster = phases.time("daemons", || Cluster::start(&work, limit))?;
        phases.time("slurm sweep", || {
            let jobs = submit(&cluster, &root, &bin, &run, opts.shards)?;
            cluster.wait_for(&jobs, &run.join("logs"), limit)
        })?
        // the cluster is stopped here, before the local run
    };
    phases.time("local sweep", || local_sweep(&root, &bin, &local, limit))?;
    let sizes = phases.time("compare", || compare(&run, &local, opts.shards))?;
    println!("{merged}");
    println!(
        "slurm-check: OK: {} shards of {} runs hold {sizes:?}; the merged results equal the local --jobs 1 run, timing aside",
        opts.shards,
        sizes.iter().sum::<usize>()
    );
    println!(
        "slurm-check: {:.1} s in all{} ({})",
        started.elapsed().as_secs_f64(),
        if installed { ", Slurm installed" } else { "" },
        phases.line()
    );
    Ok(())
}

/// What the task writes into its folder; a folder holding anything else is not cleared.
const OURS: [&str; 6] = ["etc", "log", "state", "spool", "run", "local"];

/// Remove an earlier run's folder, refusing one that holds anything this task does not write.
fn clear_work(work: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(work) else {
        return Ok(());
    };
    for entry in entries {
        let name = entry?.file_name();
        if !OURS.iter().any(|o| name == *o) {
            bail!(
                "refusing to clear {}: it holds {name:?}, which slurm-check does not write; choose another --out",
                work.display()
            );
        }
    }
    std::fs::remove_dir_all(work).with_context(|| format!("clearing {}", work.display()))
}

fn require_root() -> Result<()> {
    let out = Command::new("id")
        .arg("-u")
        .output()
        .context("running id -u")?;
    if String::from_utf8_lossy(&out.stdout).trim() != "0" {
        bail!(
            "slurm-check must run as root: it installs slurm-wlm and munge when they are missing and starts munged, slurmctld and slurmd"
        );
    }
    Ok(())
}

/// Install the packages when a program is missing; true when it installed them.
fn ensure_installed() -> Result<bool> {
    let missing = || -> Vec<&str> {
        PROGRAMS
            .into_iter()
            .filter(|p| find_program(p).is_none())
            .collect()
    };
    let before = missing();
    if before.is_empty() {
        return Ok(false);
    }
    if find_program("apt-get").is_none() {
        bail!(
            "{} not found, and there is no apt-get to install {}; install Slurm and MUNGE",
            before.join(", "),
            PACKAGES.join(" and ")
        );
    }
    eprintln!(
        "slurm-check: {} missing; installing {}",
        before.join(", "),
        PACKAGES.join(" ")
    );
    let _deny = cluster::DenyServiceStarts::new()?;
    let limit = Duration::from_secs(APT_LIMIT_S);
    let mut update = Command::new("apt-get");
    update.args(["update", "-q"]);
    run_bounded(&mut update, limit, "apt-get update")?;
    let mut install = Command::new("apt-get");
    install
        .args(["install", "-y", "-q", "--no-install-recommends"])
        .args(PACKAGES)
        .env("DEBIAN_FRONTEND", "noninteractive");
    run_bounded(&mut install, limit, "apt-get install")?;
    let after = missing();
    if !after.is_empty() {
        bail!(
            "{} still missing after installing {}",
            after.join(", "),
            PACKAGES.join(" ")
        );
    }
    Ok(true)
}

/// The job ids printed by `submit.sh`.
pub struct Jobs {
    /// The job array (one task per shard).
    pub array: String,
    /// The merge, which depends on the array.
    pub merge: String,
}

/// `deploy/slurm/submit.sh SWEEP RUN N`, as a user would run it, with our binary and one
/// CPU per task.
fn submit(cluster: &Cluster, root: &Path, bin: &Path, run: &Path, n: u32) -> Result<Jobs> {
    let script = root.join("deploy/slurm/submit.sh");
    let output = cluster
        .client("bash")
        .arg(&script)
        .arg(SWEEP)
        .arg(run)
        .arg(n.to_string())
        .env("SYNCTRACK", bin)
        .env("CPUS_PER_TASK", "1")
        .env("TIME", "00:10:00")
        .current_dir(root)
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("running {}", script.display()))?;
    let stdout = String::from_utf8_lossy(&output.stdout);
    if !output.status.success() {
        bail!(
            "{} failed ({}): {}{}",
            script.display(),
            output.status,
            stdout.trim(),
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let id = |what: &str| {
        stdout
            .lines()
            .find_map(|l| l.strip_prefix(what)?.strip_prefix(' '))
            .map(|s| s.trim().to_owned())
            .with_context(|| format!("submit.sh printed no `{what} JOBID` line: {stdout}"))
    };
    Ok(Jobs {
        array: id("array")?,
        merge: id("merge")?,
    })
}

fn local_sweep(root: &Path, bin: &Path, local: &Path, limit: Duration) -> Result<()> {
    let mut cmd = Command::new(bin);
    cmd.arg("sweep")
        .arg(SWEEP)
        .arg("--out")
        .arg(local)
        .args(["--jobs", "1", "--quiet"])
        .current_dir(root);
    run_bounded(&mut cmd, limit, "synctrack sweep --jobs 1")
}

/// The lines of `dir/results.jsonl`, each without its `timing` (the last field of a record),
/// as text.
pub fn lines_without_timing(dir: &Path) -> Result<Vec<String>> {
    let path = dir.join(synctrack_sweep::RESULTS_FILE);
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    text.lines()
        .enumerate()
        .map(|(i, line)| match line.rfind(",\"timing\":{") {
            Some(at) if line.ends_with('}') => Ok(line[..at].to_owned()),
            _ => bail!("{}:{}: no trailing timing field", path.display(), i + 1),
        })
        .collect()
}

/// Check the shard sizes and that `run/merged` equals `local`, timing aside; the sizes.
pub fn compare(run: &Path, local: &Path, n: u32) -> Result<Vec<usize>> {
    let sizes: Vec<usize> = (1..=n)
        .map(|k| Ok(lines_without_timing(&run.join(format!("shard-{k}")))?.len()))
        .collect::<Result<_>>()?;
    let (lo, hi) = (sizes.iter().min(), sizes.iter().max());
    if let (Some(lo), Some(hi)) = (lo, hi)
        && hi - lo > 1
    {
        bail!("the shards are unbalanced: they hold {sizes:?} runs");
    }
    let merged = lines_without_timing(&run.join("merged"))?;
    let expected = lines_without_timing(local)?;
    if sizes.iter().sum::<usize>() != expected.len() {
        bail!(
            "the shards hold {sizes:?} runs, the local sweep {}",
            expected.len()
        );
    }
    if merged.len() != expected.len() {
        bail!(
            "the merged folder holds {} runs, the local sweep {}",
            merged.len(),
            expected.len()
        );
    }
    if let Some((i, (m, e))) = merged
        .iter()
        .zip(&expected)
        .enumerate()
        .find(|(_, (m, e))| m != e)
    {
        let at = m.bytes().zip(e.bytes()).take_while(|(a, b)| a == b).count();
        let show = |s: &str| {
            s.get(at.saturating_sub(60)..(at + 30).min(s.len()))
                .unwrap_or(s)
                .to_owned()
        };
        bail!(
            "line {} of the merged results differs from the local run at byte {at}:\n  merged: ...{}\n  local:  ...{}",
            i + 1,
            show(m),
            show(e)
        );
    }
    Ok(sizes)
}

/// The last lines of a log, for an error message.
pub fn log_tail(path: &Path) -> String {
    format!("{}:\n{}", path.display(), tail(path, 20))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(root: &Path, name: &str, lines: &[&str]) -> PathBuf {
        let dir = root.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
        std::fs::write(dir.join(synctrack_sweep::RESULTS_FILE), text).unwrap();
        dir
    }

    fn rec(id: &str, x: &str, wall: &str) -> String {
        format!(
            r#"{{"run":"{id}","params":{{"k":1.0}},"summary":{{"e":{x}}},"timing":{{"wall_s":{wall}}}}}"#
        )
    }

    #[test]
    fn compare_ignores_timing_and_catches_a_last_digit() {
        let root = std::env::temp_dir().join(format!("slurm-check-compare-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let (a, b, c) = (
            rec("a", "109.19941448066673", "0.1"),
            rec("b", "0.5", "0.2"),
            rec("c", "2.0", "0.3"),
        );
        let run = root.join("run");
        folder(&run, "shard-1", &[&a, &c]);
        folder(&run, "shard-2", &[&b]);
        folder(&run, "merged", &[&a, &b, &c]);
        let local = folder(
            &root,
            "local",
            &[
                &rec("a", "109.19941448066673", "9"),
                &rec("b", "0.5", "8"),
                &rec("c", "2.0", "7"),
            ],
        );
        assert_eq!(compare(&run, &local, 2).unwrap(), vec![2, 1]);
        let lossy = rec("a", "109.19941448066672", "0.1");
        folder(&run, "merged", &[&lossy, &b, &c]);
        let err = compare(&run, &local, 2).unwrap_err().to_string();
        assert!(err.contains("line 1") && err.contains("066672}"), "{err}");
        folder(&run, "merged", &[&a, &b, &c]);
        folder(&run, "shard-1", &[&a, &b, &c]);
        folder(&run, "shard-2", &[]);
        let err = compare(&run, &local, 2).unwrap_err().to_string();
        assert!(err.contains("unbalanced"), "{err}");
        let _ = std::fs::remove_dir_all(&root);
    }
}
