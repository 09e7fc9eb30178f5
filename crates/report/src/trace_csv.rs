//! Reading a saved `trace.csv` (format in `interfaces.md`) back into a [`Trace`].
//!
//! Columns: `t`, `y_d`, and for each recorded follower i `y_i`, `u_i`, `s_i`, `theta_norm_i`,
//! `phi_hat_i`, `eta_i`, in any order. Other columns are ignored, so files with added fields
//! still load. The followers are the ids that appear in any per-agent column (a run may record
//! a subset, e.g. 1, 50, 100); each of them must have all six columns.

use crate::error::{ReportError, Result};
use std::collections::HashMap;
use std::path::Path;
use synctrack_sim::Trace;

/// The per-follower column stems, in the order of [`synctrack_sim::AgentSeries`]'s fields.
pub const AGENT_COLUMNS: [&str; 6] = ["y", "u", "s", "theta_norm", "phi_hat", "eta"];

/// Reads `path` into a [`Trace`]. The file has no saturation limit, so `u_limit` is `None`;
/// set it from the scenario before drawing Fig. 3 if wanted.
///
/// Cells are parsed as `f64` (`NaN` and `inf` are accepted: a run that diverged records them).
/// Errors name the file, and the line and column of a bad cell, or the missing column.
pub fn read_trace_csv(path: &Path) -> Result<Trace> {
    let file = std::fs::File::open(path).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(file));
    let format = |line: Option<u64>, reason: String| ReportError::CsvFormat {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    let layout = Layout::from_header(&header).map_err(|e| match e {
        HeaderError::Missing(column) => ReportError::MissingColumn {
            path: path.to_path_buf(),
            column,
        },
        HeaderError::Other(reason) => format(Some(1), reason),
    })?;
    let mut trace = Trace::with_agent_ids(layout.ids.clone());
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(path, e)),
        }
        let line = record.position().map_or(0, |p| p.line());
        let cell = |col: usize| -> Result<f64> {
            let text = record.get(col).unwrap_or("");
            text.parse::<f64>().map_err(|_| ReportError::CsvValue {
                path: path.to_path_buf(),
                line,
                column: header.get(col).unwrap_or("?").to_string(),
                reason: if text.is_empty() {
                    "empty cell".into()
                } else {
                    format!("`{text}` is not a number")
                },
            })
        };
        trace.t.push(cell(layout.t)?);
        trace.y_d.push(cell(layout.y_d)?);
        for (agent, cols) in trace.agents.iter_mut().zip(&layout.agents) {
            let [y, u, s, th, ph, eta] = *cols;
            agent.y.push(cell(y)?);
            agent.u.push(cell(u)?);
            agent.s.push(cell(s)?);
            agent.theta_norm.push(cell(th)?);
            agent.phi_hat.push(cell(ph)?);
            agent.eta.push(cell(eta)?);
        }
    }
    if trace.is_empty() {
        return Err(format(
            None,
            "the file has a header but no data rows".into(),
        ));
    }
    Ok(trace)
}

fn csv_error(path: &Path, e: csv::Error) -> ReportError {
    let line = e.position().map(|p| p.line());
    let reason = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => {
            format!("row has {len} fields but the header has {expected_len}")
        }
        _ => e.to_string(),
    };
    ReportError::CsvFormat {
        path: path.to_path_buf(),
        line,
        reason,
    }
}

enum HeaderError {
    Missing(String),
    Other(String),
}

/// Where each needed column sits in a row.
struct Layout {
    t: usize,
    y_d: usize,
    /// Follower ids, ascending.
    ids: Vec<usize>,
    /// `agents[k][c]` is the index of column `AGENT_COLUMNS[c]_{ids[k]}`.
    agents: Vec<[usize; 6]>,
}

impl Layout {
    fn from_header(header: &csv::StringRecord) -> std::result::Result<Self, HeaderError> {
        let mut index: HashMap<&str, usize> = HashMap::new();
        for (k, name) in header.iter().enumerate() {
            if index.insert(name, k).is_some() {
                return Err(HeaderError::Other(format!("column `{name}` appears twice")));
            }
        }
        let find = |name: &str| {
            index
                .get(name)
                .copied()
                .ok_or_else(|| HeaderError::Missing(name.to_string()))
        };
        let t = find("t")?;
        let y_d = find("y_d")?;
        let mut ids: Vec<usize> = header.iter().filter_map(agent_of).collect();
        ids.sort_unstable();
        ids.dedup();
        if ids.is_empty() {
            return Err(HeaderError::Missing("y_1".into()));
        }
        let mut agents = Vec::with_capacity(ids.len());
        for &i in &ids {
            let mut cols = [0; 6];
            for (c, stem) in AGENT_COLUMNS.iter().enumerate() {
                cols[c] = find(&format!("{stem}_{i}"))?;
            }
            agents.push(cols);
        }
        Ok(Self {
            t,
            y_d,
            ids,
            agents,
        })
    }
}

/// The follower id of a per-agent column name (`theta_norm_12` gives 12), if it is one.
fn agent_of(name: &str) -> Option<usize> {
    let (stem, id) = name.rsplit_once('_')?;
    let id: usize = id.parse().ok()?;
    (AGENT_COLUMNS.contains(&stem) && id >= 1).then_some(id)
}

#[cfg(test)]
mod tests {
    use super::agent_of;

    #[test]
    fn agent_ids_come_only_from_known_stems() {
        assert_eq!(agent_of("theta_norm_12"), Some(12));
        assert_eq!(agent_of("y_3"), Some(3));
        assert_eq!(agent_of("y_d"), None);
        assert_eq!(agent_of("y_0"), None);
        assert_eq!(agent_of("speed_2"), None);
    }
}
