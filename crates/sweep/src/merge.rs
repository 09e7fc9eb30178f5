//! `synctrack sweep merge DIR... [--out DIR]`: combine shard folders, report missing and
//! duplicate runs.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use crate::SweepError;
use crate::manifest::{MANIFEST_FILE, Manifest, ManifestRun};
use crate::results::{RESULTS_FILE, RunRecord, read_results};

/// What [`merge`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeReport {
    /// Runs of the full sweep.
    pub total: usize,
    /// Distinct runs found (in the inputs, or kept from an earlier merge in `out`).
    pub found: usize,
    /// Of those, runs found only in the earlier merge in `out`.
    pub kept: usize,
    /// Runs found nowhere, in sweep order.
    pub missing: Vec<ManifestRun>,
    /// Ids recorded more than once in the inputs (in one folder or across folders), sorted.
    pub duplicates: Vec<String>,
    /// Of the duplicates, those whose records differ beyond timing (a determinism bug).
    pub conflicting: Vec<String>,
    /// Where the merged folder was written, if asked.
    pub written: Option<PathBuf>,
}

impl MergeReport {
    /// True when every run was found exactly once.
    pub fn is_complete(&self) -> bool {
        self.missing.is_empty() && self.duplicates.is_empty()
    }
}

/// Records by id, with the ids seen twice.
#[derive(Default)]
struct Collected {
    records: BTreeMap<String, RunRecord>,
    duplicates: HashSet<String>,
    conflicting: HashSet<String>,
}

/// Combine the results of `dirs` (folders of one sweep, typically its shards).
///
/// Every folder needs a `sweep.json` of the same sweep (same fingerprint); the inputs are
/// only read. With `out`, writes a folder for the whole sweep there: `sweep.json` (shard
/// `null`) and `results.jsonl` with each run once (the first record seen), in sweep order,
/// also when runs are missing (`synctrack sweep SWEEP --out OUT --resume` then runs just
/// those). If `out` already holds this sweep (an earlier merge, perhaps completed with
/// `--resume`), its records are kept for the runs the inputs lack, so merging again never
/// loses a run; a folder of another sweep, or results without a manifest, is refused.
pub fn merge(dirs: &[PathBuf], out: Option<&Path>) -> Result<MergeReport, SweepError> {
    let Some(first) = dirs.first() else {
        return Err(SweepError::folder(
            Path::new("."),
            "merge needs at least one folder",
        ));
    };
    let mut manifest = read_manifest(first)?;
    let known: HashSet<String> = manifest.runs.iter().map(|r| r.run.clone()).collect();
    let mut got = Collected::default();
    for dir in dirs {
        let m = read_manifest(dir)?;
        if m.fingerprint != manifest.fingerprint {
            return Err(SweepError::folder(
                dir,
                format!(
                    "holds a different sweep than {} (their {MANIFEST_FILE} fingerprints differ)",
                    first.display()
                ),
            ));
        }
        for record in read_known(dir, &known)? {
            got.add(record);
        }
    }
    let mut kept = 0;
    if let Some(out) = out.filter(|o| !dirs.iter().any(|d| same_folder(d, o))) {
        for record in earlier_merge(out, &manifest, &known)? {
            if !got.records.contains_key(&record.run) {
                got.records.insert(record.run.clone(), record);
                kept += 1;
            }
        }
    }
    let missing: Vec<ManifestRun> = manifest
        .runs
        .iter()
        .filter(|r| !got.records.contains_key(&r.run))
        .cloned()
        .collect();
    let mut report = MergeReport {
        total: manifest.runs.len(),
        found: got.records.len(),
        kept,
        missing,
        duplicates: sorted(got.duplicates),
        conflicting: sorted(got.conflicting),
        written: None,
    };
    if let Some(out) = out {
        manifest.shard = None;
        write_merged(&manifest, &got.records, out)?;
        report.written = Some(out.to_path_buf());
    }
    Ok(report)
}

impl Collected {
    fn add(&mut self, record: RunRecord) {
        match self.records.get(&record.run) {
            Some(seen) => {
                self.duplicates.insert(record.run.clone());
                if seen.without_timing() != record.without_timing() {
                    self.conflicting.insert(record.run.clone());
                }
            }
            None => {
                self.records.insert(record.run.clone(), record);
            }
        }
    }
}

fn read_manifest(dir: &Path) -> Result<Manifest, SweepError> {
    Manifest::read(dir)?.ok_or_else(|| {
        SweepError::folder(
            dir,
            format!("has no {MANIFEST_FILE}; not a `synctrack sweep` output folder"),
        )
    })
}

/// The records of `dir`, each checked to be a run of the sweep.
fn read_known(dir: &Path, known: &HashSet<String>) -> Result<Vec<RunRecord>, SweepError> {
    let path = dir.join(RESULTS_FILE);
    let records = read_results(&path)?;
    if let Some((i, r)) = records
        .iter()
        .enumerate()
        .find(|(_, r)| !known.contains(&r.run))
    {
        return Err(SweepError::Corrupt {
            file: path.display().to_string(),
            line: i + 1,
            reason: format!("run {} is not part of the sweep in {MANIFEST_FILE}", r.run),
        });
    }
    Ok(records)
}

/// The records already in `out`, when it holds this sweep; an error when it holds another.
fn earlier_merge(
    out: &Path,
    manifest: &Manifest,
    known: &HashSet<String>,
) -> Result<Vec<RunRecord>, SweepError> {
    match Manifest::read(out)? {
        Some(existing) if existing.fingerprint == manifest.fingerprint => read_known(out, known),
        Some(_) => Err(SweepError::folder(
            out,
            "holds a different sweep; choose another --out folder",
        )),
        None if out.join(RESULTS_FILE).exists() => Err(SweepError::folder(
            out,
            format!("holds {RESULTS_FILE} but no {MANIFEST_FILE}; choose another --out folder"),
        )),
        None => Ok(Vec::new()),
    }
}

fn same_folder(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

fn sorted(set: HashSet<String>) -> Vec<String> {
    let mut v: Vec<String> = set.into_iter().collect();
    v.sort_unstable();
    v
}

/// Write the merged folder: results to a temporary file, the manifest, then the rename.
fn write_merged(
    manifest: &Manifest,
    records: &BTreeMap<String, RunRecord>,
    out: &Path,
) -> Result<(), SweepError> {
    std::fs::create_dir_all(out).map_err(|e| SweepError::io(out, e))?;
    let mut text = String::new();
    for run in &manifest.runs {
        if let Some(record) = records.get(&run.run) {
            text.push_str(&record.to_line());
        }
    }
    let tmp = out.join(format!("{RESULTS_FILE}.tmp"));
    std::fs::write(&tmp, text).map_err(|e| SweepError::io(&tmp, e))?;
    manifest.write(out)?;
    let results = out.join(RESULTS_FILE);
    std::fs::rename(&tmp, &results).map_err(|e| SweepError::io(&results, e))
}
