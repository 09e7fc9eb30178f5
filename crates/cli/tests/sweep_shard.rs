//! `--shard K/N` and `sweep merge`: the three shards of the smoke sweep are disjoint, follow
//! the documented rule (round-robin over the sorted ids), hold 4 runs each, and merge into
//! exactly the full sweep; merge reports a missing shard (exit 1, listing its runs) and a shard given
//! twice (duplicates, exit 1); a partial merge is completed with `--resume` and survives
//! being merged again.

mod sweep_support;

use std::collections::BTreeSet;
use std::path::PathBuf;

use sweep_support::*;

const N: u64 = 3;

fn merge(dirs: &[PathBuf], out: Option<&std::path::Path>) -> std::process::Output {
    let mut cmd = synctrack();
    cmd.args(["sweep", "merge"]).args(dirs);
    if let Some(out) = out {
        cmd.arg("--out").arg(out);
    }
    cmd.output().unwrap()
}

#[test]
fn shards_partition_the_sweep_and_merge_reports_what_is_missing() {
    let full = tmp("shard_full");
    ok(&sweep(&smoke(), &full, &["--jobs", "2"]));
    let all: BTreeSet<String> = ids(&full).into_iter().collect();
    let sorted: Vec<&String> = all.iter().collect();

    let dirs: Vec<PathBuf> = (1..=N).map(|k| tmp(&format!("shard_{k}_of_{N}"))).collect();
    let mut seen = Vec::new();
    for (k, dir) in (1..=N).zip(&dirs) {
        ok(&sweep(
            &smoke(),
            dir,
            &["--jobs", "2", "--shard", &format!("{k}/{N}")],
        ));
        let mine = ids(dir);
        assert_eq!(
            mine.len(),
            SMOKE_RUNS / N as usize,
            "shard {k}/{N}: {mine:?}"
        );
        for id in mine {
            let rank = sorted.iter().position(|s| **s == id).unwrap() as u64;
            assert_eq!(rank % N, k - 1, "{id} in shard {k}/{N}");
            seen.push(id);
        }
    }
    assert_eq!(seen.len(), SMOKE_RUNS, "no run twice: {seen:?}");
    assert_eq!(seen.iter().cloned().collect::<BTreeSet<_>>(), all);

    // Every shard's manifest lists the full sweep, so merge knows what is missing.
    let merged = tmp("shard_merged");
    let output = merge(&dirs, Some(&merged));
    ok(&output);
    assert!(String::from_utf8_lossy(&output.stdout).contains("12 found, 0 missing, 0 duplicated"));
    assert_eq!(canonical(&merged), canonical(&full));

    let output = merge(&dirs[..2], None);
    assert_eq!(output.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let missing: BTreeSet<String> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("missing "))
        .map(|l| l.split(' ').next().unwrap().to_owned())
        .collect();
    assert_eq!(missing, ids(&dirs[2]).into_iter().collect());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(&format!("{} of 12 runs are missing", missing.len())),
        "{stderr}"
    );

    let twice = [
        dirs[0].clone(),
        dirs[0].clone(),
        dirs[1].clone(),
        dirs[2].clone(),
    ];
    let output = merge(&twice, None);
    assert_eq!(output.status.code(), Some(1));
    let duplicates = String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter(|l| l.starts_with("duplicate "))
        .count();
    assert_eq!(duplicates, ids(&dirs[0]).len());
}

#[test]
fn a_partial_merge_is_completed_by_resume() {
    let first = tmp("partial_shard_1");
    ok(&sweep(&smoke(), &first, &["--shard", "1/2"]));
    let merged = tmp("partial_merged");
    assert_eq!(
        merge(std::slice::from_ref(&first), Some(&merged))
            .status
            .code(),
        Some(1)
    );
    ok(&sweep(&smoke(), &merged, &["--resume"]));
    ok(&merge(std::slice::from_ref(&merged), None));
    assert_eq!(ids(&merged).len(), SMOKE_RUNS);
    // Merging the shard into the completed folder again (a rerun of the merge job) keeps
    // the runs that only the merged folder holds.
    let again = merge(std::slice::from_ref(&first), Some(&merged));
    ok(&again);
    assert_eq!(ids(&merged).len(), SMOKE_RUNS);
    assert!(String::from_utf8_lossy(&again.stdout).contains("kept from the earlier merge"));
}
