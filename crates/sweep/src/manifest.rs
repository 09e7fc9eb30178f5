//! `sweep.json`: what makes an output folder self-describing (the sweep with its base inline,
//! the fingerprint, the shard and every run of the full sweep).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::{Shard, Sweep, SweepError, SweepSpec};

/// File name of the manifest inside an output folder.
pub const MANIFEST_FILE: &str = "sweep.json";

/// The value of [`Manifest::format`] written by this version.
pub const MANIFEST_FORMAT: &str = "synctrack-sweep/1";

/// The manifest of an output folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always [`MANIFEST_FORMAT`].
    pub format: String,
    /// The sweep file the folder was made from (for people; not compared).
    pub source: String,
    /// [`Sweep::fingerprint`]: the base scenario and the set of run ids.
    pub fingerprint: String,
    /// The shard this folder holds; `null` for the whole sweep (also after a merge).
    pub shard: Option<Shard>,
    /// The sweep with its base scenario inline: `jq .sweep sweep.json` is a sweep file.
    pub sweep: SweepSpec,
    /// Every run of the full sweep (all shards), in expansion order.
    pub runs: Vec<ManifestRun>,
}

/// One run in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestRun {
    /// The run id.
    pub run: String,
    /// Its assignments.
    pub params: BTreeMap<String, Value>,
}

impl Manifest {
    /// The manifest of `sweep` run as `shard` (`None` for the whole sweep).
    pub fn new(sweep: &Sweep, shard: Option<Shard>) -> Manifest {
        Manifest {
            format: MANIFEST_FORMAT.into(),
            source: sweep.source().to_owned(),
            fingerprint: sweep.fingerprint().to_owned(),
            shard: shard.filter(|s| !s.is_all()),
            sweep: sweep.spec_inline(),
            runs: sweep
                .runs()
                .iter()
                .map(|r| ManifestRun {
                    run: r.id().to_owned(),
                    params: r.params().clone(),
                })
                .collect(),
        }
    }

    /// Read `dir/sweep.json`; `None` when there is none.
    pub fn read(dir: &Path) -> Result<Option<Manifest>, SweepError> {
        let path = dir.join(MANIFEST_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(SweepError::io(&path, e)),
        };
        let mut de = serde_json::Deserializer::from_str(&text);
        let manifest: Manifest =
            serde_path_to_error::deserialize(&mut de).map_err(|e| SweepError::Corrupt {
                file: path.display().to_string(),
                line: 0,
                reason: format!("not a sweep manifest: {}: {}", e.path(), e.inner()),
            })?;
        if manifest.format != MANIFEST_FORMAT {
            return Err(SweepError::Corrupt {
                file: path.display().to_string(),
                line: 0,
                reason: format!("format `{}` is not `{MANIFEST_FORMAT}`", manifest.format),
            });
        }
        Ok(Some(manifest))
    }

    /// Write `dir/sweep.json` whole (a temporary file renamed into place).
    pub fn write(&self, dir: &Path) -> Result<(), SweepError> {
        let path = dir.join(MANIFEST_FILE);
        let tmp = dir.join(format!("{MANIFEST_FILE}.tmp"));
        let mut text = serde_json::to_string_pretty(self).map_err(|e| SweepError::Corrupt {
            file: path.display().to_string(),
            line: 0,
            reason: format!("cannot encode the manifest: {e}"),
        })?;
        text.push('\n');
        std::fs::write(&tmp, text).map_err(|e| SweepError::io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| SweepError::io(&path, e))
    }

    /// Refuse a folder made by another sweep, or by another shard of this one.
    pub fn check_matches(
        &self,
        sweep: &Sweep,
        shard: Option<Shard>,
        dir: &Path,
    ) -> Result<(), SweepError> {
        if self.fingerprint != sweep.fingerprint() {
            let ours: std::collections::HashSet<&str> =
                sweep.runs().iter().map(|r| r.id()).collect();
            let common = self
                .runs
                .iter()
                .filter(|r| ours.contains(r.run.as_str()))
                .count();
            let why = if common == ours.len() && common == self.runs.len() {
                "the runs are the same but the base scenario differs".to_owned()
            } else {
                format!(
                    "the runs differ ({} in this sweep, {} in the folder, {common} in common)",
                    ours.len(),
                    self.runs.len()
                )
            };
            return Err(SweepError::folder(
                dir,
                format!(
                    "made by a different sweep (its {MANIFEST_FILE} comes from {}): {why}; use another --out folder",
                    self.source
                ),
            ));
        }
        let shard = shard.filter(|s| !s.is_all());
        if self.shard != shard {
            let name = |s: Option<Shard>| {
                s.map_or("the whole sweep".to_owned(), |s| format!("--shard {s}"))
            };
            return Err(SweepError::folder(
                dir,
                format!(
                    "holds {} of this sweep, not {}",
                    name(self.shard),
                    name(shard)
                ),
            ));
        }
        Ok(())
    }
}
