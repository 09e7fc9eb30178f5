//! The sweep file as written: [`SweepSpec`] and its parts, read with the JSON path of any
//! bad field. [`SweepSpec::check`](crate::SweepSpec::check) turns it into a [`Sweep`](crate::Sweep).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Deserializer, Serialize, de::Error as _};
use serde_json::Value;

use crate::SweepError;
use crate::path::kind;

/// A sweep file (JSON). Every field is documented in `docs/sweeps.md`.
///
/// The runs are the Cartesian product of the axes (the first axis varies slowest), times the
/// replicates. Each run is the base scenario with `set` applied, then its own assignments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Free text; not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The scenario every run starts from.
    pub base: Base,
    /// Assignments applied to every run (not part of run ids), by dotted path. Unlike axes,
    /// `set` may add a field that the base lacks, provided its parent object exists.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub set: BTreeMap<String, Value>,
    /// The varied fields.
    #[serde(default)]
    pub axes: Vec<AxisSpec>,
    /// Repeat every point with different seeds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replicates: Option<ReplicatesSpec>,
}

/// Where the base scenario comes from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Base {
    /// A scenario file, relative to the folder of the sweep file.
    File(PathBuf),
    /// A scenario written inline (a JSON object).
    Inline(Value),
}

impl<'de> Deserialize<'de> for Base {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        match Value::deserialize(deserializer)? {
            Value::String(path) => Ok(Base::File(PathBuf::from(path))),
            object @ Value::Object(_) => Ok(Base::Inline(object)),
            other => Err(D::Error::custom(format!(
                "expected a scenario file path (a string) or an inline scenario (an object), found {}",
                kind(&other)
            ))),
        }
    }
}

/// One varied field: exactly one of `values` (a grid) or `draws` (seeded random values).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// Dotted path of the field, for example `controller.k` or `controller.lambda.0`. The
    /// field must exist in the base scenario (after `set`).
    pub path: String,
    /// Grid: the listed values, in order (any JSON values, no duplicates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Value>>,
    /// Random: `count` values drawn from `[lo, hi]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draws: Option<DrawSpec>,
}

/// Seeded random draws for one axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrawSpec {
    /// How many values (at least 1).
    pub count: usize,
    /// Lower bound (finite; > 0 for `log`).
    pub lo: f64,
    /// Upper bound (finite, > `lo`).
    pub hi: f64,
    /// `linear` (uniform in `[lo, hi]`, the default) or `log` (uniform in `ln`).
    #[serde(default)]
    pub scale: Scale,
    /// Seed of the ChaCha20 stream the values are drawn from.
    pub seed: u64,
}

/// The distribution of [`DrawSpec`] values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Uniform in `[lo, hi]`.
    #[default]
    Linear,
    /// Log-uniform: uniform in `[ln lo, ln hi]`.
    Log,
}

/// Replicates by seed: every point of the axes runs once per seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplicatesSpec {
    /// Number of replicates (at least 1).
    pub count: usize,
    /// The scenario field that takes the seed (default `seed`); it must exist in the base.
    #[serde(default = "default_seed_path")]
    pub path: String,
    /// The first seed; replicates use `first, first + 1, ...` (default 0).
    #[serde(default)]
    pub first: u64,
}

fn default_seed_path() -> String {
    "seed".into()
}

impl SweepSpec {
    /// Parse sweep JSON text. `file` names the source in messages.
    pub fn from_json_str(text: &str, file: &str) -> Result<Self, SweepError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let spec: SweepSpec =
            serde_path_to_error::deserialize(&mut de).map_err(|e| SweepError::Spec {
                file: file.to_owned(),
                path: path_text(e.path()),
                reason: e.inner().to_string(),
            })?;
        de.end().map_err(|e| SweepError::Spec {
            file: file.to_owned(),
            path: "(root)".into(),
            reason: e.to_string(),
        })?;
        Ok(spec)
    }

    /// Read and parse a sweep file.
    pub fn from_file(path: &Path) -> Result<Self, SweepError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::Spec {
            file: file.clone(),
            path: "(file)".into(),
            reason: format!("cannot read the sweep file: {e}"),
        })?;
        Self::from_json_str(&text, &file)
    }
}

fn path_text(path: &serde_path_to_error::Path) -> String {
    let text = path.to_string();
    if text.is_empty() || text == "." {
        "(root)".into()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_err(text: &str) -> (String, String) {
        match SweepSpec::from_json_str(text, "s.json") {
            Err(SweepError::Spec { path, reason, .. }) => (path, reason),
            other => panic!("expected a spec error, got {other:?}"),
        }
    }

    #[test]
    fn unknown_field_is_reported_with_its_json_path() {
        let (path, reason) = parse_err(
            r#"{"base": {}, "axes": [{"path": "k", "draws": {"count": 2, "lo": 0, "hi": 1, "seed": 1, "sede": 2}}]}"#,
        );
        assert_eq!(path, "axes[0].draws.sede");
        assert!(reason.contains("unknown field `sede`"), "{reason}");
    }

    #[test]
    fn base_must_be_a_path_or_an_object() {
        let (path, reason) = parse_err(r#"{"base": 3, "axes": []}"#);
        assert_eq!(path, "base");
        assert!(reason.contains("found a number"), "{reason}");
    }

    #[test]
    fn scale_and_replicate_defaults_apply() {
        let spec = SweepSpec::from_json_str(
            r#"{"base": "p.json", "axes": [{"path": "k", "draws": {"count": 2, "lo": 0, "hi": 1, "seed": 1}}],
                "replicates": {"count": 3}}"#,
            "s.json",
        )
        .unwrap();
        assert_eq!(spec.base, Base::File("p.json".into()));
        assert_eq!(spec.axes[0].draws.as_ref().unwrap().scale, Scale::Linear);
        let rep = spec.replicates.unwrap();
        assert_eq!((rep.path.as_str(), rep.first), ("seed", 0));
    }

    #[test]
    fn trailing_garbage_is_an_error() {
        let (_, reason) = parse_err(r#"{"base": {}, "axes": []} x"#);
        assert!(reason.contains("trailing"), "{reason}");
    }
}
