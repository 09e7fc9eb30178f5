//! A recorded run and the `trace.csv` contract: column names, writer and reader, in one place
//! for the runner (which fills and writes it) and `synctrack-report` (which reads and plots
//! it).
//!
//! Columns: `t`, `y_d`, then for each recorded follower i, in this order: `y_i`, `u_i`, `s_i`,
//! one column `NAME_i` per diagnostic of the control law (for the paper's law `theta_norm_i`,
//! `phi_hat_i`), and one per component of the internal state η: `eta_i`, `eta2_i`, `eta3_i`, …
//! (none for a plant without internal dynamics). The paper scenario's header is therefore
//! `t,y_d,y_1,u_1,s_1,theta_norm_1,phi_hat_1,eta_1,…`. Numbers are printed in the shortest
//! form that reads back to the same `f64` (zmij), so equal runs give byte-identical files.

use std::collections::HashMap;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The recorded time series of one follower (agent ids are 1-based in files).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AgentSeries {
    /// Output y_i (m for the helicopter).
    pub y: Vec<f64>,
    /// Applied input u_i (mrad for the helicopter).
    pub u: Vec<f64>,
    /// Filtered error s_i.
    pub s: Vec<f64>,
    /// The law's diagnostics, one series per name of [`Trace::diagnostic_names`].
    pub diagnostics: Vec<Vec<f64>>,
    /// The internal state η_i, one series per component (rotor speed, rad/s, for the
    /// helicopter).
    pub eta: Vec<Vec<f64>>,
}

impl AgentSeries {
    /// The first component of η, if the plant has one.
    pub fn eta1(&self) -> Option<&[f64]> {
        self.eta.first().map(Vec::as_slice)
    }
}

/// A recorded run. `t[k]` and `y_d[k]` go with `agents[i].*[k]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Desired trajectory y_d at those times.
    pub y_d: Vec<f64>,
    /// One series per recorded follower, in the order of `agent_ids`.
    pub agents: Vec<AgentSeries>,
    /// Input saturation limit, if the law has one (for plots), in the input's units.
    pub u_limit: Option<f64>,
    /// The 1-based follower id of each series in `agents`. [`Trace::new`] records every
    /// follower (`1..=N`, so `agents[i - 1]` is follower i); a scenario may record a subset.
    pub agent_ids: Vec<usize>,
    /// Names of the law's diagnostics, the order of [`AgentSeries::diagnostics`].
    pub diagnostic_names: Vec<String>,
}

/// The per-follower column stems that every trace has, before the diagnostics.
pub const CORE_COLUMNS: [&str; 3] = ["y", "u", "s"];

/// The column stem of η's component `m` (0-based): `eta`, `eta2`, `eta3`, …
pub fn eta_stem(m: usize) -> String {
    if m == 0 {
        "eta".into()
    } else {
        format!("eta{}", m + 1)
    }
}

/// The per-follower column stems for these diagnostics and `internal_dim` components of η.
fn column_stems(diagnostics: &[String], internal_dim: usize) -> Vec<String> {
    let mut stems: Vec<String> = CORE_COLUMNS.iter().map(|s| s.to_string()).collect();
    stems.extend(diagnostics.iter().cloned());
    stems.extend((0..internal_dim).map(eta_stem));
    stems
}

/// Whether `stem` is one of η's (`eta`, `eta2`, …).
fn is_eta_stem(stem: &str) -> bool {
    stem == "eta"
        || stem
            .strip_prefix("eta")
            .is_some_and(|d| d.parse::<usize>().is_ok_and(|m| m >= 2))
}

impl Trace {
    /// An empty trace for `followers` agents with one η component and no diagnostics.
    pub fn new(followers: usize) -> Self {
        Self::with_layout((1..=followers).collect(), 1, Vec::new())
    }
    /// An empty trace for the followers `ids` (1-based), one η component, no diagnostics.
    pub fn with_agent_ids(ids: Vec<usize>) -> Self {
        Self::with_layout(ids, 1, Vec::new())
    }
    /// An empty trace for followers `ids`, `internal_dim` components of η and the named
    /// diagnostics.
    pub fn with_layout(ids: Vec<usize>, internal_dim: usize, diagnostics: Vec<String>) -> Self {
        let series = AgentSeries {
            diagnostics: vec![Vec::new(); diagnostics.len()],
            eta: vec![Vec::new(); internal_dim],
            ..AgentSeries::default()
        };
        Self {
            agents: vec![series; ids.len()],
            agent_ids: ids,
            diagnostic_names: diagnostics,
            ..Self::default()
        }
    }
    /// Number of recorded rows.
    pub fn len(&self) -> usize {
        self.t.len()
    }
    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
    /// Number of recorded followers.
    pub fn followers(&self) -> usize {
        self.agents.len()
    }
    /// Index of the diagnostic `name` in [`AgentSeries::diagnostics`].
    pub fn diagnostic_index(&self, name: &str) -> Option<usize> {
        self.diagnostic_names.iter().position(|n| n == name)
    }
    /// Number of recorded components of η.
    pub fn internal_dim(&self) -> usize {
        self.agents.first().map_or(0, |a| a.eta.len())
    }
    /// The per-follower column stems, in file order: `y`, `u`, `s`, the diagnostics, `eta…`.
    pub fn agent_columns(&self) -> Vec<String> {
        column_stems(&self.diagnostic_names, self.internal_dim())
    }
    /// Every `trace.csv` column in file order, named as in the header (`t`, `y_d`, `y_1`,
    /// `u_1`, …), with its series. [`write_csv`] writes exactly these.
    ///
    /// ```
    /// use synctrack_sim::Trace;
    /// let trace = Trace::new(2);
    /// let names: Vec<String> = trace.columns().into_iter().map(|(n, _)| n).collect();
    /// assert_eq!(names, ["t", "y_d", "y_1", "u_1", "s_1", "eta_1", "y_2", "u_2", "s_2", "eta_2"]);
    /// ```
    pub fn columns(&self) -> Vec<(String, &[f64])> {
        let stems = self.agent_columns();
        let mut cols = Vec::with_capacity(2 + self.agents.len() * stems.len());
        cols.push(("t".to_string(), self.t.as_slice()));
        cols.push(("y_d".to_string(), self.y_d.as_slice()));
        for (a, id) in self.agents.iter().zip(&self.agent_ids) {
            for (c, stem) in stems.iter().enumerate() {
                cols.push((format!("{stem}_{id}"), self.column(a, c)));
            }
        }
        cols
    }
    /// The series of column `c` (an index into [`Trace::agent_columns`]) of one follower.
    fn column<'a>(&self, a: &'a AgentSeries, c: usize) -> &'a [f64] {
        let nd = self.diagnostic_names.len();
        match c {
            0 => &a.y,
            1 => &a.u,
            2 => &a.s,
            c if c < 3 + nd => &a.diagnostics[c - 3],
            c => &a.eta[c - 3 - nd],
        }
    }
}

/// [`Trace::column`], mutable, for a trace with `nd` diagnostics.
fn column_mut(nd: usize, a: &mut AgentSeries, c: usize) -> &mut Vec<f64> {
    match c {
        0 => &mut a.y,
        1 => &mut a.u,
        2 => &mut a.s,
        c if c < 3 + nd => &mut a.diagnostics[c - 3],
        c => &mut a.eta[c - 3 - nd],
    }
}

/// Write `trace` as CSV: the header (see the module docs), then one row per recorded sample.
pub fn write_csv<W: Write>(trace: &Trace, mut w: W) -> io::Result<()> {
    let columns = trace.columns();
    let mut line = String::with_capacity(64 + columns.len() * 20);
    for (i, (name, _)) in columns.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        line.push_str(name);
    }
    line.push('\n');
    w.write_all(line.as_bytes())?;
    let mut buf = zmij::Buffer::new();
    for k in 0..trace.len() {
        line.clear();
        for (i, (_, series)) in columns.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(buf.format(series[k]));
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.flush()
}

/// Why a `trace.csv` could not be read. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum TraceCsvError {
    /// The file cannot be opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: io::Error,
    },
    /// A needed column is absent.
    #[error("{}: no column `{column}`", path.display())]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The absent column, e.g. `u_3`.
        column: String,
    },
    /// A malformed header or row.
    #[error("{}{}: {reason}", path.display(), line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Format {
        /// The file.
        path: PathBuf,
        /// 1-based line, when known.
        line: Option<u64>,
        /// What is wrong.
        reason: String,
    },
    /// A cell that is not a number.
    #[error("{}, line {line}, column `{column}`: {reason}", path.display())]
    Value {
        /// The file.
        path: PathBuf,
        /// 1-based line (the header is line 1).
        line: u64,
        /// The column.
        column: String,
        /// What is wrong.
        reason: String,
    },
}

/// Read a `trace.csv` back into a [`Trace`], columns in any order.
///
/// The followers are the ids of the `y_i` columns. Every other column named `STEM_i` with such
/// an id is a per-follower column; `u`, `s` and every stem present must exist for every
/// follower. Stems other than `y`, `u`, `s` and `eta…` are the law's diagnostics, in the order
/// they first appear in the header. Other columns are ignored. Cells are `f64` (`NaN` and
/// `inf` are accepted: a run that diverged records them). The file has no saturation limit,
/// so `u_limit` is `None`.
pub fn read_csv(path: &Path) -> Result<Trace, TraceCsvError> {
    let io_err = |source| TraceCsvError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io_err)?;
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(io::BufReader::new(file));
    let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    let layout = Layout::from_header(&header).map_err(|e| match e {
        HeaderError::Missing(column) => TraceCsvError::MissingColumn {
            path: path.to_path_buf(),
            column,
        },
        HeaderError::Other(reason) => TraceCsvError::Format {
            path: path.to_path_buf(),
            line: Some(1),
            reason,
        },
    })?;
    let mut trace = Trace::with_layout(layout.ids.clone(), layout.eta_dim, layout.diagnostics);
    let nd = trace.diagnostic_names.len();
    let mut record = csv::StringRecord::new();
    while reader
        .read_record(&mut record)
        .map_err(|e| csv_error(path, e))?
    {
        let line = record.position().map_or(0, |p| p.line());
        let cell = |col: usize| parse_cell(path, &header, &record, line, col);
        trace.t.push(cell(layout.t)?);
        trace.y_d.push(cell(layout.y_d)?);
        for (k, cols) in layout.agents.iter().enumerate() {
            for (c, &col) in cols.iter().enumerate() {
                let v = cell(col)?;
                column_mut(nd, &mut trace.agents[k], c).push(v);
            }
        }
    }
    if trace.is_empty() {
        return Err(TraceCsvError::Format {
            path: path.to_path_buf(),
            line: None,
            reason: "the file has a header but no data rows".into(),
        });
    }
    Ok(trace)
}

fn parse_cell(
    path: &Path,
    header: &csv::StringRecord,
    record: &csv::StringRecord,
    line: u64,
    col: usize,
) -> Result<f64, TraceCsvError> {
    let text = record.get(col).unwrap_or("");
    text.parse::<f64>().map_err(|_| TraceCsvError::Value {
        path: path.to_path_buf(),
        line,
        column: header.get(col).unwrap_or("?").to_string(),
        reason: if text.is_empty() {
            "empty cell".into()
        } else {
            format!("`{text}` is not a number")
        },
    })
}

fn csv_error(path: &Path, e: csv::Error) -> TraceCsvError {
    let line = e.position().map(|p| p.line());
    let reason = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("row has {len} fields but the header has {expected_len}"),
        _ => e.to_string(),
    };
    TraceCsvError::Format {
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
    diagnostics: Vec<String>,
    eta_dim: usize,
    /// `agents[k][c]`: the column of stem `c` (file order of [`Trace::agent_columns`]) of
    /// follower `ids[k]`.
    agents: Vec<Vec<usize>>,
}

/// `(stem, id)` of a per-agent column name (`theta_norm_12` gives `("theta_norm", 12)`).
fn split_agent_column(name: &str) -> Option<(&str, usize)> {
    let (stem, id) = name.rsplit_once('_')?;
    let id: usize = id.parse().ok()?;
    (id >= 1 && !stem.is_empty()).then_some((stem, id))
}

impl Layout {
    fn from_header(header: &csv::StringRecord) -> Result<Self, HeaderError> {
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
        let (t, y_d) = (find("t")?, find("y_d")?);
        let columns: Vec<(&str, usize)> = header.iter().filter_map(split_agent_column).collect();
        let mut ids: Vec<usize> = columns
            .iter()
            .filter(|(s, _)| *s == "y")
            .map(|&(_, i)| i)
            .collect();
        ids.sort_unstable();
        if ids.is_empty() {
            return Err(HeaderError::Missing("y_1".into()));
        }
        let mut diagnostics: Vec<String> = Vec::new();
        let mut eta_dim = 0;
        for &(stem, id) in &columns {
            if ids.binary_search(&id).is_err() || CORE_COLUMNS.contains(&stem) {
                continue;
            }
            if is_eta_stem(stem) {
                let m = stem[3..].parse::<usize>().unwrap_or(1);
                eta_dim = eta_dim.max(m);
            } else if !diagnostics.iter().any(|d| d == stem) {
                diagnostics.push(stem.to_string());
            }
        }
        let stems = column_stems(&diagnostics, eta_dim);
        let mut agents = Vec::with_capacity(ids.len());
        for &i in &ids {
            let cols = stems
                .iter()
                .map(|stem| find(&format!("{stem}_{i}")))
                .collect::<Result<Vec<_>, _>>()?;
            agents.push(cols);
        }
        Ok(Self {
            t,
            y_d,
            ids,
            diagnostics,
            eta_dim,
            agents,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agent_columns_split_into_stem_and_id() {
        assert_eq!(
            split_agent_column("theta_norm_12"),
            Some(("theta_norm", 12))
        );
        assert_eq!(split_agent_column("y_3"), Some(("y", 3)));
        assert_eq!(split_agent_column("y_d"), None);
        assert_eq!(split_agent_column("y_0"), None);
        assert!(is_eta_stem("eta") && is_eta_stem("eta2") && !is_eta_stem("eta1"));
        assert!(!is_eta_stem("etaX") && !is_eta_stem("beta"));
    }

    #[test]
    fn csv_header_and_rows_follow_the_contract() {
        let mut tr = Trace::with_layout(vec![2, 7], 1, vec!["theta_norm".into(), "phi_hat".into()]);
        tr.t = vec![0.0, 0.01];
        tr.y_d = vec![5.5, 5.25];
        for (i, a) in tr.agents.iter_mut().enumerate() {
            let v = i as f64;
            a.y = vec![v, v + 0.5];
            a.u = vec![-1.0, 1e-7];
            a.s = vec![0.0, 0.0];
            a.diagnostics = vec![vec![0.0, 2.0], vec![0.0, 3.0]];
            a.eta = vec![vec![95.3567, 95.0]];
        }
        let mut out = Vec::new();
        write_csv(&tr, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "t,y_d,y_2,u_2,s_2,theta_norm_2,phi_hat_2,eta_2,y_7,u_7,s_7,theta_norm_7,phi_hat_7,eta_7"
        );
        assert_eq!(lines.len(), 3);
        // Every field reads back to the same number (shortest round-trip printing).
        let row: Vec<f64> = lines[2].split(',').map(|f| f.parse().unwrap()).collect();
        assert_eq!(
            row,
            vec![
                0.01, 5.25, 0.5, 1e-7, 0.0, 2.0, 3.0, 95.0, 1.5, 1e-7, 0.0, 2.0, 3.0, 95.0
            ]
        );
        // And the reader gives the same trace back (u_limit is not in the file).
        let dir = std::env::temp_dir().join(format!("synctrack-trace-rt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        std::fs::write(&path, &text).unwrap();
        assert_eq!(read_csv(&path).unwrap(), tr);
    }

    #[test]
    fn a_plant_without_internal_state_and_a_law_with_other_diagnostics_round_trip() {
        let mut tr = Trace::with_layout(vec![1], 0, vec!["gain".into()]);
        tr.t = vec![0.0];
        tr.y_d = vec![1.0];
        tr.agents[0] = AgentSeries {
            y: vec![0.5],
            u: vec![2.0],
            s: vec![-0.5],
            diagnostics: vec![vec![7.0]],
            eta: vec![],
        };
        let mut out = Vec::new();
        write_csv(&tr, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().next(), Some("t,y_d,y_1,u_1,s_1,gain_1"));
        let dir = std::env::temp_dir().join(format!("synctrack-trace-rt2-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trace.csv");
        std::fs::write(&path, &text).unwrap();
        assert_eq!(read_csv(&path).unwrap(), tr);
    }
}
