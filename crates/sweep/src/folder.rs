//! The output folder of a run: refuse what does not fit, create, lock, write the manifest.

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use crate::manifest::{MANIFEST_FILE, Manifest};
use crate::results::RESULTS_FILE;
use crate::{RunOptions, Sweep, SweepError};

/// Create or check the folder, open and lock the results file, write the manifest if new.
///
/// Every refusal happens before anything is written. The results file is created (empty)
/// before the manifest, so a kill in between leaves an empty `results.jsonl` and no
/// manifest, which counts as a fresh folder.
pub(crate) fn prepare_folder(
    sweep: &Sweep,
    options: &RunOptions,
) -> Result<(File, PathBuf), SweepError> {
    let dir = options.out.as_path();
    let results_path = dir.join(RESULTS_FILE);
    check_folder(sweep, options, Manifest::read(dir)?.as_ref(), &results_path)?;
    std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
    let file = OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .open(&results_path)
        .map_err(|e| SweepError::io(&results_path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            return Err(SweepError::folder(
                dir,
                "another sweep process is writing into this folder",
            ));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(SweepError::io(&results_path, e)),
    }
    // Under the lock, look again: another process may have started this folder meanwhile.
    match Manifest::read(dir)? {
        Some(m) => m.check_matches(sweep, Some(options.shard), dir)?,
        None => Manifest::new(sweep, Some(options.shard)).write(dir)?,
    }
    Ok((file, results_path))
}

fn check_folder(
    sweep: &Sweep,
    options: &RunOptions,
    manifest: Option<&Manifest>,
    results_path: &Path,
) -> Result<(), SweepError> {
    let dir = options.out.as_path();
    match manifest {
        Some(m) if options.resume => m.check_matches(sweep, Some(options.shard), dir),
        Some(_) => Err(SweepError::folder(
            dir,
            format!(
                "already holds a sweep ({MANIFEST_FILE}); pass --resume to continue it, or choose another --out folder"
            ),
        )),
        None if std::fs::metadata(results_path).is_ok_and(|m| m.len() > 0) => {
            Err(SweepError::folder(
                dir,
                format!(
                    "holds {RESULTS_FILE} but no {MANIFEST_FILE}; it was not made by `synctrack sweep`"
                ),
            ))
        }
        None => Ok(()),
    }
}
