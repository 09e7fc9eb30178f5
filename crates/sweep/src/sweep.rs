//! Validation and expansion: [`SweepSpec::check`] gives a [`Sweep`], the list of its
//! [`RunSpec`]s with their stable ids.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde_json::{Map, Value};

use crate::draws::draw_values;
use crate::id::{canonical_json, run_id, sha256_hex};
use crate::path::JsonPath;
use crate::spec::{AxisSpec, Base, SweepSpec};
use crate::{Shard, SweepError};

/// The largest number of runs one sweep may expand to.
pub const MAX_RUNS: usize = 10_000_000;

/// A validated, expanded sweep: the base scenario (with `set` applied) and every run.
#[derive(Debug, Clone)]
pub struct Sweep {
    spec: SweepSpec,
    source: String,
    loaded: Value,
    base: Arc<Value>,
    runs: Vec<RunSpec>,
    fingerprint: String,
}

/// One run of a sweep: its id, its assignments and (on demand) its scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    id: String,
    params: BTreeMap<String, Value>,
    base: Arc<Value>,
}

impl RunSpec {
    /// The stable id: a hash of the assignments only (see [`crate::id::run_id`]).
    pub fn id(&self) -> &str {
        &self.id
    }

    /// The assignments, dotted path to value, sorted by path.
    pub fn params(&self) -> &BTreeMap<String, Value> {
        &self.params
    }

    /// The scenario of this run: the base with the assignments applied.
    pub fn scenario(&self) -> Value {
        let mut scenario = (*self.base).clone();
        for (path, value) in &self.params {
            // Every path was checked against the base when the sweep was validated, and no
            // path lies inside another, so replacing cannot fail here.
            let done = JsonPath::parse(path).and_then(|p| p.replace(&mut scenario, value.clone()));
            debug_assert!(done.is_ok(), "validated path {path} failed: {done:?}");
        }
        scenario
    }

    /// The assignments as compact canonical JSON (for messages).
    pub fn params_text(&self) -> String {
        let object: serde_json::Map<String, Value> = self.params.clone().into_iter().collect();
        canonical_json(&Value::Object(object))
    }
}

impl Sweep {
    /// Read, parse and validate a sweep file; the base path is taken relative to its folder.
    pub fn from_file(path: &Path) -> Result<Sweep, SweepError> {
        let spec = SweepSpec::from_file(path)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        spec.check(&dir, &path.display().to_string())
    }

    /// The spec as written.
    pub fn spec(&self) -> &SweepSpec {
        &self.spec
    }

    /// The spec with the base scenario written inline (a self-contained sweep file).
    pub fn spec_inline(&self) -> SweepSpec {
        let mut spec = self.spec.clone();
        if let Base::File(_) = spec.base {
            spec.base = Base::Inline(self.loaded.clone());
        }
        spec
    }

    /// Where the sweep came from (a file name, for messages).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The base scenario with `set` applied.
    pub fn base(&self) -> &Value {
        &self.base
    }

    /// Every run, in expansion order (first axis slowest, replicates fastest).
    pub fn runs(&self) -> &[RunSpec] {
        &self.runs
    }

    /// The runs that belong to `shard` (see [`Shard`]: round-robin over the sorted ids), in
    /// expansion order.
    pub fn shard_runs(&self, shard: Shard) -> impl Iterator<Item = &RunSpec> {
        let ids: Vec<&str> = self.runs.iter().map(RunSpec::id).collect();
        shard.members(&ids).into_iter().map(move |i| &self.runs[i])
    }

    /// SHA-256 of the base scenario and the set of run ids: two folders hold results of the
    /// same sweep exactly when their fingerprints agree.
    pub fn fingerprint(&self) -> &str {
        &self.fingerprint
    }
}

impl SweepSpec {
    /// Validate and expand. `base_dir` is where a base file path is resolved; `source` names
    /// the sweep in messages.
    pub fn check(self, base_dir: &Path, source: &str) -> Result<Sweep, SweepError> {
        let err = |path: &str, reason: String| SweepError::Spec {
            file: source.to_owned(),
            path: path.to_owned(),
            reason,
        };
        let loaded = load_base(&self.base, base_dir).map_err(|r| err("base", r))?;
        let mut base = loaded.clone();
        for (key, value) in &self.set {
            let at = format!("set.{key}");
            let path = JsonPath::parse(key).map_err(|r| err(&at, r))?;
            path.insert(&mut base, value.clone())
                .map_err(|r| err(&at, format!("cannot set `{key}` in the base scenario: {r}")))?;
        }
        let set_paths: Vec<JsonPath> = self
            .set
            .keys()
            .filter_map(|k| JsonPath::parse(k).ok())
            .collect();

        let mut axes: Vec<(JsonPath, Vec<Value>)> = Vec::with_capacity(self.axes.len() + 1);
        for (i, axis) in self.axes.iter().enumerate() {
            let at = format!("axes[{i}]");
            let path = JsonPath::parse(&axis.path).map_err(|r| err(&format!("{at}.path"), r))?;
            let values = axis_values(axis).map_err(|(field, r)| err(&format!("{at}{field}"), r))?;
            axes.push((path, values));
        }
        if let Some(rep) = &self.replicates {
            let path = JsonPath::parse(&rep.path).map_err(|r| err("replicates.path", r))?;
            if rep.count == 0 {
                return Err(err("replicates.count", "must be at least 1".into()));
            }
            let values = (0..rep.count as u64)
                .map(|i| rep.first.checked_add(i).map(Value::from))
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| err("replicates.first", "first + count overflows u64".into()))?;
            axes.push((path, values));
        }
        let names: Vec<String> = (0..axes.len())
            .map(|i| {
                if i < self.axes.len() {
                    format!("axes[{i}].path")
                } else {
                    "replicates.path".into()
                }
            })
            .collect();

        for (i, (path, _)) in axes.iter().enumerate() {
            let mut probe = base.clone();
            path.get_mut(&mut probe).map_err(|r| {
                err(
                    &names[i],
                    format!(
                        "`{}` does not exist in the base scenario: {r}",
                        path.as_str()
                    ),
                )
            })?;
            for (j, (other, _)) in axes.iter().enumerate().take(i) {
                if path.starts_with(other) || other.starts_with(path) {
                    return Err(err(
                        &names[i],
                        format!(
                            "`{}` overlaps `{}` of {}",
                            path.as_str(),
                            other.as_str(),
                            names[j]
                        ),
                    ));
                }
            }
            if let Some(s) = set_paths.iter().find(|s| s.starts_with(path)) {
                return Err(err(
                    &names[i],
                    format!(
                        "`{}` is also changed by set.{}; vary it or set it, not both",
                        path.as_str(),
                        s.as_str()
                    ),
                ));
            }
        }

        let mut count: usize = 1;
        for (_, values) in &axes {
            count = count
                .checked_mul(values.len())
                .filter(|&c| c <= MAX_RUNS)
                .ok_or_else(|| err("axes", format!("the sweep has more than {MAX_RUNS} runs")))?;
        }

        let base = Arc::new(base);
        let runs = expand(&axes, count, &base);
        let mut seen = HashSet::with_capacity(runs.len());
        for run in &runs {
            if !seen.insert(run.id.as_str()) {
                return Err(err(
                    "axes",
                    format!(
                        "two runs have the same id {} (assignments {})",
                        run.id,
                        run.params_text()
                    ),
                ));
            }
        }
        let mut ids: Vec<Value> = runs.iter().map(|r| Value::String(r.id.clone())).collect();
        ids.sort_unstable_by(|a, b| a.as_str().cmp(&b.as_str()));
        let mut print = Map::new();
        print.insert("base".into(), (*base).clone());
        print.insert("runs".into(), Value::Array(ids));
        let fingerprint = sha256_hex(&canonical_json(&Value::Object(print)));
        Ok(Sweep {
            spec: self,
            source: source.to_owned(),
            loaded,
            base,
            runs,
            fingerprint,
        })
    }
}

/// Odometer over the axes, the first slowest.
fn expand(axes: &[(JsonPath, Vec<Value>)], count: usize, base: &Arc<Value>) -> Vec<RunSpec> {
    let mut runs = Vec::with_capacity(count);
    let mut digits = vec![0usize; axes.len()];
    for _ in 0..count {
        let params: BTreeMap<String, Value> = axes
            .iter()
            .zip(&digits)
            .map(|((path, values), &d)| (path.as_str().to_owned(), values[d].clone()))
            .collect();
        runs.push(RunSpec {
            id: run_id(&params),
            params,
            base: Arc::clone(base),
        });
        for (digit, (_, values)) in digits.iter_mut().zip(axes).rev() {
            *digit += 1;
            if *digit < values.len() {
                break;
            }
            *digit = 0;
        }
    }
    runs
}

/// The values of one axis, or (suffix of the field path, reason).
fn axis_values(axis: &AxisSpec) -> Result<Vec<Value>, (String, String)> {
    match (&axis.values, &axis.draws) {
        (Some(values), None) => {
            if values.is_empty() {
                return Err((".values".into(), "must list at least one value".into()));
            }
            let mut seen = HashSet::new();
            for (k, v) in values.iter().enumerate() {
                if !seen.insert(canonical_json(v)) {
                    return Err((format!(".values[{k}]"), format!("{v} appears twice")));
                }
            }
            Ok(values.clone())
        }
        (None, Some(draws)) => draw_values(draws).map_err(|(f, r)| (format!(".draws.{f}"), r)),
        (Some(_), Some(_)) => Err((
            "".into(),
            "give either `values` or `draws`, not both".into(),
        )),
        (None, None) => Err((
            "".into(),
            "give `values` (a grid) or `draws` (random values)".into(),
        )),
    }
}

fn load_base(base: &Base, dir: &Path) -> Result<Value, String> {
    let value = match base {
        Base::Inline(v) => v.clone(),
        Base::File(rel) => {
            let path: PathBuf = dir.join(rel);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read the base scenario {}: {e}", path.display()))?;
            serde_json::from_str(&text).map_err(|e| {
                format!(
                    "the base scenario {} is not valid JSON: {e}",
                    path.display()
                )
            })?
        }
    };
    if value.is_object() {
        Ok(value)
    } else {
        Err("the base scenario must be a JSON object".into())
    }
}
