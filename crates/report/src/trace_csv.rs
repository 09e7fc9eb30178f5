//! Reading a saved `trace.csv` back into a [`Trace`]: the reader of the trace contract in
//! [`synctrack_sim::trace`], with its errors as [`ReportError`]s.

use crate::error::{ReportError, Result};
use std::path::Path;
use synctrack_sim::Trace;
use synctrack_sim::trace::{TraceCsvError, read_csv};

/// Reads `path` into a [`Trace`] ([`synctrack_sim::trace::read_csv`]). The file has no
/// saturation limit, so `u_limit` is `None`; set it from the scenario before drawing Fig. 3
/// if wanted.
///
/// Errors name the file, and the line and column of a bad cell, or the missing column.
pub fn read_trace_csv(path: &Path) -> Result<Trace> {
    read_csv(path).map_err(|e| match e {
        TraceCsvError::Io { path, source } => ReportError::Io { path, source },
        TraceCsvError::MissingColumn { path, column } => {
            ReportError::MissingColumn { path, column }
        }
        TraceCsvError::Format { path, line, reason } => {
            ReportError::CsvFormat { path, line, reason }
        }
        TraceCsvError::Value {
            path,
            line,
            column,
            reason,
        } => ReportError::CsvValue {
            path,
            line,
            column,
            reason,
        },
    })
}
