//! `deploy/slurm/submit.sh` refuses bad arguments before it submits anything (exit 2, saying
//! what is wrong) and says so when there is no Slurm (exit 1). Needs no Slurm;
//! `cargo xtask slurm-check` runs the scripts on a real one.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn submit(args: &[&str], path: Option<&Path>) -> Output {
    // With PATH replaced, bash itself is found by its path.
    let mut cmd = Command::new(if path.is_some() { "/bin/bash" } else { "bash" });
    cmd.arg(root().join("deploy/slurm/submit.sh"))
        .args(args)
        .current_dir(root());
    if let Some(path) = path {
        cmd.env("PATH", path);
    }
    cmd.output().unwrap()
}

#[test]
fn bad_arguments_exit_2_with_the_reason() {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("slurm_submit_out");
    let out = out.to_str().unwrap();
    let smoke = "scenarios/sweeps/smoke.json";
    for (args, reason) in [
        (vec![], "expected 3 arguments, got 0"),
        (vec![smoke, out], "expected 3 arguments, got 2"),
        (
            vec![smoke, out, "0"],
            "N must be a whole number >= 1, got `0`",
        ),
        (vec![smoke, out, "3x"], "got `3x`"),
        (vec![smoke, out, "-1"], "got `-1`"),
        (
            vec!["no-such.json", out, "3"],
            "`no-such.json` does not exist",
        ),
    ] {
        let o = submit(&args, None);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(reason), "{args:?}: {stderr}");
        assert!(stderr.contains("usage:"), "{args:?}: {stderr}");
        assert!(o.stdout.is_empty(), "{args:?} printed job ids");
    }
}

#[test]
fn without_sbatch_it_exits_1_and_says_so() {
    let empty = Path::new(env!("CARGO_TARGET_TMPDIR")).join("slurm_submit_no_path");
    std::fs::create_dir_all(&empty).unwrap();
    let o = submit(
        &["scenarios/sweeps/smoke.json", "unused", "3"],
        Some(&empty),
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("sbatch not found"), "{stderr}");
}
