//! The one-node cluster of `slurm-check`: its configuration, its daemons (children of this
//! process, stopped when the [`Cluster`] is dropped), and bounded waits that name what did
//! not come up.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};

use super::{Jobs, log_tail};

/// Ports of the private controller and node daemon (not Slurm's 6817/6818, so that a Slurm
/// already on the machine is left alone).
const CTLD_PORT: u16 = 16817;
const SLURMD_PORT: u16 = 16818;
/// How often a wait looks again.
const POLL: Duration = Duration::from_millis(250);
/// Where Debian's packages put daemons that may not be on a user's PATH.
const SBIN: [&str; 4] = ["/usr/sbin", "/usr/bin", "/usr/local/sbin", "/sbin"];

/// A program on the PATH or in the usual system folders.
pub fn find_program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(SBIN.iter().map(PathBuf::from))
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
}

fn program(name: &str) -> PathBuf {
    find_program(name).unwrap_or_else(|| PathBuf::from(name))
}

/// The last `n` lines of a file ("(empty)" or "(no such file)" otherwise).
pub fn tail(path: &Path, n: usize) -> String {
    match std::fs::read_to_string(path) {
        Ok(text) if text.trim().is_empty() => "  (empty)".into(),
        Ok(text) => {
            let lines: Vec<&str> = text.lines().collect();
            let from = lines.len().saturating_sub(n);
            lines[from..]
                .iter()
                .map(|l| format!("  {l}"))
                .collect::<Vec<_>>()
                .join("\n")
        }
        Err(e) => format!("  ({e})"),
    }
}

/// Run a command to its end, at most `limit`; its output goes to a log whose end is shown if
/// it fails or runs too long.
pub fn run_bounded(cmd: &mut Command, limit: Duration, what: &str) -> Result<()> {
    let slug: String = what
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    let log = std::env::temp_dir().join(format!("slurm-check-{}-{slug}.log", std::process::id()));
    let file = File::create(&log).with_context(|| format!("creating {}", log.display()))?;
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(file.try_clone()?)
        .stderr(file)
        .spawn()
        .with_context(|| format!("starting {what}"))?;
    let deadline = Instant::now() + limit;
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            bail!(
                "{what} did not finish within {} s; {}",
                limit.as_secs(),
                log_tail(&log)
            );
        }
        std::thread::sleep(POLL);
    };
    if !status.success() {
        bail!("{what} failed ({status}); {}", log_tail(&log));
    }
    let _ = std::fs::remove_file(&log);
    Ok(())
}

/// Denies service starts (Debian's `policy-rc.d`, exit 101) while packages are installed, when
/// no policy is in place, so that the packages' scripts start no daemon of their own.
pub struct DenyServiceStarts(Option<PathBuf>);

impl DenyServiceStarts {
    /// Put the policy in place (or leave an existing one alone).
    pub fn new() -> Result<DenyServiceStarts> {
        use std::os::unix::fs::PermissionsExt;
        let path = PathBuf::from("/usr/sbin/policy-rc.d");
        if path.exists() {
            return Ok(DenyServiceStarts(None));
        }
        let text = "#!/bin/sh\n# cargo xtask slurm-check: no service starts while it installs Slurm\nexit 101\n";
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
        Ok(DenyServiceStarts(Some(path)))
    }
}

impl Drop for DenyServiceStarts {
    fn drop(&mut self) {
        if let Some(path) = &self.0 {
            let _ = std::fs::remove_file(path);
        }
    }
}

/// A daemon started in the foreground, with the logs that tell why it failed.
struct Daemon {
    name: &'static str,
    child: Child,
    logs: Vec<PathBuf>,
}

impl Daemon {
    fn spawn(name: &'static str, cmd: &mut Command, logs: Vec<PathBuf>) -> Result<Daemon> {
        let out =
            File::create(&logs[0]).with_context(|| format!("creating {}", logs[0].display()))?;
        let child = cmd
            .stdin(Stdio::null())
            .stdout(out.try_clone()?)
            .stderr(out)
            .spawn()
            .with_context(|| format!("starting {name}"))?;
        Ok(Daemon { name, child, logs })
    }

    fn tails(&self) -> String {
        self.logs
            .iter()
            .map(|l| log_tail(l))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// An error if the daemon has exited.
    fn check_running(&mut self) -> Result<()> {
        match self.child.try_wait()? {
            Some(status) => bail!(
                "{} did not come up: it exited ({status}); {}",
                self.name,
                self.tails()
            ),
            None => Ok(()),
        }
    }

    fn stop(&mut self) {
        if self.child.try_wait().ok().flatten().is_some() {
            return;
        }
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if self.child.try_wait().ok().flatten().is_some() {
                return;
            }
            std::thread::sleep(POLL);
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Wait until `ready` gives `Some`, at most `limit`, failing early if the daemon exits.
fn wait_up<T>(
    daemon: &mut Daemon,
    limit: Duration,
    mut ready: impl FnMut() -> Result<Option<T>>,
    state: impl Fn() -> String,
) -> Result<T> {
    let deadline = Instant::now() + limit;
    loop {
        if let Some(v) = ready()? {
            return Ok(v);
        }
        daemon.check_running()?;
        if Instant::now() > deadline {
            bail!(
                "{} did not come up within {} s ({}); {}",
                daemon.name,
                limit.as_secs(),
                state(),
                daemon.tails()
            );
        }
        std::thread::sleep(POLL);
    }
}

/// The one-node Slurm: munged (unless one already answers), slurmctld and slurmd.
pub struct Cluster {
    conf: PathBuf,
    node: String,
    log: PathBuf,
    daemons: Vec<Daemon>,
}

impl Cluster {
    /// Write the configuration under `work` and start the daemons, each wait at most `limit`.
    pub fn start(work: &Path, limit: Duration) -> Result<Cluster> {
        for dir in ["etc", "log", "state", "spool"] {
            let dir = work.join(dir);
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let (node, node_line) = node_line()?;
        let conf = work.join("etc/slurm.conf");
        std::fs::write(&conf, slurm_conf(work, &node, &node_line))?;
        // Found next to slurm.conf.
        std::fs::write(
            work.join("etc/cgroup.conf"),
            "CgroupPlugin=cgroup/v1\nCgroupAutomount=no\n",
        )?;
        let mut cluster = Cluster {
            conf,
            node,
            log: work.join("log"),
            daemons: Vec::new(),
        };
        cluster.start_munged(limit)?;
        cluster.start_slurmctld(limit)?;
        cluster.start_slurmd(limit)?;
        Ok(cluster)
    }

    /// A Slurm client command (`sbatch`, `scontrol`, or a script that calls them) that talks
    /// to this cluster.
    pub fn client(&self, name: &str) -> Command {
        let mut cmd = Command::new(program(name));
        let mut path = std::env::var_os("PATH").unwrap_or_default();
        path.push(":/usr/sbin:/usr/bin:/bin");
        cmd.env("SLURM_CONF", &self.conf).env("PATH", path);
        cmd
    }

    fn start_munged(&mut self, limit: Duration) -> Result<()> {
        if munge_answers() {
            eprintln!("slurm-check: a munged already answers; using it");
            return Ok(());
        }
        let key = Path::new("/etc/munge/munge.key");
        if !key.exists() {
            let mut create = Command::new(program("mungekey"));
            create.args(["--create", "--keyfile"]).arg(key);
            run_bounded(&mut create, limit, "mungekey --create")?;
            chown_munge(key)?;
        }
        std::fs::create_dir_all("/run/munge").context("creating /run/munge")?;
        chown_munge(Path::new("/run/munge"))?;
        let mut cmd = Command::new(program("setpriv"));
        cmd.args(["--reuid=munge", "--regid=munge", "--init-groups"])
            .arg(program("munged"))
            .arg("--foreground");
        let logs = vec![
            self.log.join("munged.log"),
            PathBuf::from("/var/log/munge/munged.log"),
        ];
        let mut munged = Daemon::spawn("munged", &mut cmd, logs)?;
        let up = wait_up(
            &mut munged,
            limit,
            || Ok(munge_answers().then_some(())),
            || "`munge -n` fails".into(),
        );
        self.daemons.push(munged);
        up
    }

    fn start_slurmctld(&mut self, limit: Duration) -> Result<()> {
        let mut cmd = Command::new(program("slurmctld"));
        cmd.arg("-D").arg("-f").arg(&self.conf);
        let logs = vec![
            self.log.join("slurmctld.out"),
            self.log.join("slurmctld.log"),
        ];
        let mut ctld = Daemon::spawn("slurmctld", &mut cmd, logs)?;
        let ping = || -> Result<Option<()>> {
            let out = self.client("scontrol").arg("ping").output()?;
            Ok(String::from_utf8_lossy(&out.stdout)
                .contains("is UP")
                .then_some(()))
        };
        let up = wait_up(&mut ctld, limit, ping, || {
            "`scontrol ping` does not say UP".into()
        });
        self.daemons.push(ctld);
        up
    }

    fn start_slurmd(&mut self, limit: Duration) -> Result<()> {
        let mut cmd = Command::new(program("slurmd"));
        cmd.arg("-D")
            .arg("-f")
            .arg(&self.conf)
            .arg("-N")
            .arg(&self.node);
        let logs = vec![
            self.log.join("slurmd.out"),
            self.log.join("slurmd.log"),
            self.log.join("slurmctld.log"),
        ];
        let mut slurmd = Daemon::spawn("slurmd", &mut cmd, logs)?;
        let state = || {
            self.node_state()
                .unwrap_or_else(|e| format!("sinfo failed: {e}"))
        };
        let ready = || -> Result<Option<()>> {
            let s = self.node_state()?;
            Ok(["idle", "mixed", "allocated"]
                .contains(&s.as_str())
                .then_some(()))
        };
        let up = wait_up(&mut slurmd, limit, ready, || {
            format!("node {} is `{}`", self.node, state())
        });
        self.daemons.push(slurmd);
        up
    }

    fn node_state(&self) -> Result<String> {
        let out = self
            .client("sinfo")
            .args(["-h", "-N", "-o", "%T", "-n"])
            .arg(&self.node)
            .output()?;
        Ok(String::from_utf8_lossy(&out.stdout).trim().to_owned())
    }

    /// Wait for the merge job to end, at most `limit`; every job must have COMPLETED. The
    /// merge's log (its report line) on success. Cancels the jobs on failure.
    pub fn wait_for(&self, jobs: &Jobs, logs: &Path, limit: Duration) -> Result<String> {
        let deadline = Instant::now() + limit;
        let done = loop {
            let states = self.job_states(jobs)?;
            let merge = states.iter().find(|j| j.id == jobs.merge);
            if merge.is_some_and(|m| m.is_final()) {
                break states;
            }
            if Instant::now() > deadline {
                self.cancel(jobs);
                bail!(
                    "the jobs did not finish within {} s: {}\n{}\n{}",
                    limit.as_secs(),
                    describe(&states),
                    self.logs_of(logs),
                    log_tail(&self.log.join("slurmctld.log"))
                );
            }
            std::thread::sleep(POLL);
        };
        if done.iter().any(|j| j.state != "COMPLETED") || done.len() < 2 {
            self.cancel(jobs);
            bail!(
                "not every job completed: {}\n{}\n{}",
                describe(&done),
                self.logs_of(logs),
                log_tail(&self.log.join("slurmd.log"))
            );
        }
        let merge_log = logs.join(format!("synctrack-merge-{}.out", jobs.merge));
        Ok(std::fs::read_to_string(&merge_log)
            .with_context(|| format!("reading {}", merge_log.display()))?
            .trim()
            .to_owned())
    }

    fn job_states(&self, jobs: &Jobs) -> Result<Vec<JobState>> {
        let mut states = Vec::new();
        for id in [&jobs.array, &jobs.merge] {
            let out = self
                .client("scontrol")
                .args(["show", "job", "-o", id])
                .output()?;
            if !out.status.success() {
                return Err(anyhow!(
                    "scontrol show job {id} failed: {}",
                    String::from_utf8_lossy(&out.stderr).trim()
                ));
            }
            states.extend(
                String::from_utf8_lossy(&out.stdout)
                    .lines()
                    .filter_map(JobState::parse),
            );
        }
        Ok(states)
    }

    fn cancel(&self, jobs: &Jobs) {
        let _ = self
            .client("scancel")
            .args([&jobs.array, &jobs.merge])
            .status();
    }

    fn logs_of(&self, logs: &Path) -> String {
        let mut files: Vec<PathBuf> = std::fs::read_dir(logs)
            .map(|d| d.filter_map(|e| Some(e.ok()?.path())).collect())
            .unwrap_or_default();
        files.sort();
        if files.is_empty() {
            return format!("no job logs in {}", logs.display());
        }
        files
            .iter()
            .map(|f| log_tail(f))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // slurmd first, munged last.
        while let Some(mut daemon) = self.daemons.pop() {
            daemon.stop();
        }
    }
}

/// One line of `scontrol show job -o`.
#[derive(Debug, Clone, PartialEq)]
pub struct JobState {
    /// `JobId`, or `ArrayJobId_ArrayTaskId` for a task of an array.
    pub id: String,
    /// `JobState`: PENDING, RUNNING, COMPLETED, FAILED, ...
    pub state: String,
    /// `Reason` (why it waits or failed).
    pub reason: String,
    /// `ExitCode`.
    pub exit: String,
}

impl JobState {
    /// Parse a line; `None` when it has no `JobId` or `JobState`.
    pub fn parse(line: &str) -> Option<JobState> {
        let field = |key: &str| {
            line.split_whitespace()
                .find_map(|w| w.strip_prefix(key)?.strip_prefix('='))
                .map(str::to_owned)
        };
        let id = match (field("ArrayJobId"), field("ArrayTaskId")) {
            (Some(a), Some(t)) => format!("{a}_{t}"),
            _ => field("JobId")?,
        };
        Some(JobState {
            id,
            state: field("JobState")?,
            reason: field("Reason").unwrap_or_default(),
            exit: field("ExitCode").unwrap_or_default(),
        })
    }

    /// Whether the job will not change any more.
    pub fn is_final(&self) -> bool {
        !matches!(
            self.state.as_str(),
            "PENDING"
                | "RUNNING"
                | "CONFIGURING"
                | "COMPLETING"
                | "REQUEUED"
                | "RESIZING"
                | "SUSPENDED"
        )
    }
}

fn describe(states: &[JobState]) -> String {
    states
        .iter()
        .map(|j| {
            format!(
                "{} {} (reason {}, exit {})",
                j.id, j.state, j.reason, j.exit
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn munge_answers() -> bool {
    Command::new(program("munge"))
        .arg("-n")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn chown_munge(path: &Path) -> Result<()> {
    let status = Command::new("chown")
        .arg("munge:munge")
        .arg(path)
        .status()?;
    if !status.success() {
        bail!("chown munge:munge {} failed", path.display());
    }
    Ok(())
}

/// The node's name and its `NodeName=` line, from `slurmd -C` (what slurmd will detect, so the
/// node is not drained for a mismatch), without its memory size (not scheduled here).
fn node_line() -> Result<(String, String)> {
    let out = Command::new(program("slurmd"))
        .arg("-C")
        .output()
        .context("running slurmd -C")?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text
        .lines()
        .find(|l| l.starts_with("NodeName="))
        .with_context(|| format!("`slurmd -C` printed no NodeName= line: {text}"))?;
    let words: Vec<&str> = line
        .split_whitespace()
        .filter(|w| !w.starts_with("RealMemory="))
        .collect();
    let node = words[0].trim_start_matches("NodeName=").to_owned();
    Ok((node, words.join(" ")))
}

/// slurm.conf of the one-node cluster: every path under `work`, root as the Slurm user, the
/// process tracking and task plugins that work without cgroups (also in a container).
pub fn slurm_conf(work: &Path, node: &str, node_line: &str) -> String {
    let w = work.display();
    format!(
        "# Written by cargo xtask slurm-check: a one-node cluster for testing deploy/slurm.
ClusterName=synctrack-check
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={CTLD_PORT}
SlurmdPort={SLURMD_PORT}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation={w}/state
SlurmdSpoolDir={w}/spool
SlurmctldPidFile={w}/state/slurmctld.pid
SlurmdPidFile={w}/spool/slurmd.pid
SlurmctldLogFile={w}/log/slurmctld.log
SlurmdLogFile={w}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
{node_line} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=check Nodes={node} Default=YES MaxTime=INFINITE State=UP
"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn job_lines_of_scontrol_parse() {
        let task = "JobId=4 ArrayJobId=2 ArrayTaskId=1 JobName=synctrack-sweep UserId=root(0) JobState=COMPLETED Reason=None Dependency=(null) ExitCode=0:0";
        let j = JobState::parse(task).unwrap();
        assert_eq!((j.id.as_str(), j.state.as_str()), ("2_1", "COMPLETED"));
        assert!(j.is_final());
        let merge =
            "JobId=5 JobName=synctrack-merge JobState=PENDING Reason=Dependency ExitCode=0:0";
        let j = JobState::parse(merge).unwrap();
        assert_eq!((j.id.as_str(), j.reason.as_str()), ("5", "Dependency"));
        assert!(!j.is_final());
        assert!(JobState::parse("slurm_load_jobs error: Invalid job id specified").is_none());
    }

    #[test]
    fn the_configuration_has_what_worked_in_a_container() {
        let conf = slurm_conf(Path::new("/w"), "vm", "NodeName=vm CPUs=2");
        for line in [
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "SlurmctldHost=vm(127.0.0.1)",
            "StateSaveLocation=/w/state",
            "NodeName=vm CPUs=2 NodeAddr=127.0.0.1 State=UNKNOWN",
            "PartitionName=check Nodes=vm Default=YES",
        ] {
            assert!(
                conf.lines().any(|l| l.starts_with(line)),
                "no `{line}` in\n{conf}"
            );
        }
    }
}
