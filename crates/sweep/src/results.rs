//! `results.jsonl`: one [`RunRecord`] per line, written whole; reading ignores a torn last
//! line.

use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::SweepError;

/// File name of the results inside an output folder.
pub const RESULTS_FILE: &str = "results.jsonl";

/// One finished run, as one line of `results.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// The run id.
    pub run: String,
    /// The assignments (dotted path to value).
    pub params: BTreeMap<String, Value>,
    /// The run's summary (for a failed run, what it had when it failed, if anything).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub summary: Option<Value>,
    /// Why the run failed; absent when it succeeded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Wall-clock measurements: `wall_s` of the run, plus the summary fields the executor
    /// names as timing. Everything that differs between two identical runs lives here.
    #[serde(default)]
    pub timing: Map<String, Value>,
}

impl RunRecord {
    /// The record without its timing: what must agree between two runs of the same sweep.
    pub fn without_timing(&self) -> RunRecord {
        RunRecord {
            timing: Map::new(),
            ..self.clone()
        }
    }

    /// The JSON line, `\n` included.
    pub fn to_line(&self) -> String {
        let mut line = serde_json::to_string(self).unwrap_or_else(|e| {
            // Serialising a tree of JSON values cannot fail; keep the id if it ever does.
            format!(
                "{{\"run\":{:?},\"error\":\"cannot encode the record: {e}\"}}",
                self.run
            )
        });
        line.push('\n');
        line
    }
}

/// What was read from a results file.
#[derive(Debug, Clone, Default)]
pub(crate) struct ReadResults {
    /// The complete records, in file order.
    pub(crate) records: Vec<RunRecord>,
    /// Byte length of the complete lines (where a torn tail begins).
    pub(crate) good_len: u64,
    /// Whether a torn last line was found after `good_len`.
    pub(crate) torn: bool,
}

/// Parse results text. A last line without `\n`, or a last line that does not parse, is a
/// torn write and is left out; any other line that does not parse is an error.
pub(crate) fn parse_results(text: &[u8], file: &str) -> Result<ReadResults, SweepError> {
    let mut out = ReadResults::default();
    let mut start = 0usize;
    let mut line_no = 0usize;
    while start < text.len() {
        line_no += 1;
        let Some(nl) = text[start..].iter().position(|&b| b == b'\n') else {
            out.torn = true;
            break;
        };
        let end = start + nl;
        let is_last = end + 1 == text.len();
        let line = &text[start..end];
        if line.iter().all(u8::is_ascii_whitespace) {
            start = end + 1;
            out.good_len = start as u64;
            continue;
        }
        match serde_json::from_slice::<RunRecord>(line) {
            Ok(record) => out.records.push(record),
            Err(_) if is_last => {
                out.torn = true;
                break;
            }
            Err(e) => {
                return Err(SweepError::Corrupt {
                    file: file.to_owned(),
                    line: line_no,
                    reason: format!("not a result record ({e}); only the last line may be torn"),
                });
            }
        }
        start = end + 1;
        out.good_len = start as u64;
    }
    Ok(out)
}

/// Read the records of a results file, ignoring a torn last line. A missing file has none.
pub fn read_results(path: &Path) -> Result<Vec<RunRecord>, SweepError> {
    match std::fs::read(path) {
        Ok(bytes) => Ok(parse_results(&bytes, &path.display().to_string())?.records),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Vec::new()),
        Err(e) => Err(SweepError::io(path, e)),
    }
}

/// Read an open results file from the start and cut a torn tail away.
pub(crate) fn read_and_truncate(
    file: &mut std::fs::File,
    path: &Path,
) -> Result<ReadResults, SweepError> {
    let mut bytes = Vec::new();
    file.seek(SeekFrom::Start(0))
        .map_err(|e| SweepError::io(path, e))?;
    file.read_to_end(&mut bytes)
        .map_err(|e| SweepError::io(path, e))?;
    let read = parse_results(&bytes, &path.display().to_string())?;
    if read.good_len < bytes.len() as u64 {
        file.set_len(read.good_len)
            .map_err(|e| SweepError::io(path, e))?;
    }
    Ok(read)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn record(id: &str) -> RunRecord {
        RunRecord {
            run: id.into(),
            params: [("k".to_owned(), json!(1.5))].into_iter().collect(),
            summary: Some(json!({"e": 0.25})),
            error: None,
            timing: [("wall_s".to_owned(), json!(0.01))].into_iter().collect(),
        }
    }

    #[test]
    fn a_line_is_one_json_object_ending_in_newline() {
        let line = record("a").to_line();
        assert!(line.ends_with('\n'));
        assert_eq!(line.matches('\n').count(), 1);
        let back: RunRecord = serde_json::from_str(line.trim_end()).unwrap();
        assert_eq!(back, record("a"));
    }

    #[test]
    fn torn_last_line_without_newline_is_ignored() {
        let full = format!("{}{}", record("a").to_line(), record("b").to_line());
        let cut = full.len() - 7;
        let read = parse_results(&full.as_bytes()[..cut], "r").unwrap();
        assert_eq!(read.records, vec![record("a")]);
        assert!(read.torn);
        assert_eq!(read.good_len as usize, record("a").to_line().len());
    }

    #[test]
    fn unparsable_last_line_with_newline_is_ignored_but_not_a_middle_one() {
        let a = record("a").to_line();
        let text = format!("{a}{{\"run\":\"x\"\n");
        let read = parse_results(text.as_bytes(), "r").unwrap();
        assert_eq!(read.records.len(), 1);
        assert!(read.torn);
        let text = format!("{{\"run\":\"x\"\n{a}");
        match parse_results(text.as_bytes(), "r") {
            Err(SweepError::Corrupt { line, .. }) => assert_eq!(line, 1),
            other => panic!("expected a corrupt-file error, got {other:?}"),
        }
    }

    #[test]
    fn complete_file_is_read_whole() {
        let text = format!("{}{}", record("a").to_line(), record("b").to_line());
        let read = parse_results(text.as_bytes(), "r").unwrap();
        assert_eq!(read.records, vec![record("a"), record("b")]);
        assert!(!read.torn);
        assert_eq!(read.good_len as usize, text.len());
    }

    #[test]
    fn without_timing_drops_only_timing() {
        let r = record("a").without_timing();
        assert!(r.timing.is_empty());
        assert_eq!(r.summary, record("a").summary);
    }
}
