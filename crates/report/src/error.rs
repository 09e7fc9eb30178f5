//! The crate's one error type. Every variant that concerns a file names it.

use std::path::PathBuf;

/// Everything that can go wrong while drawing a figure or reading a trace.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file or folder could not be created, opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The plotting backend failed while drawing or writing a figure.
    #[error("cannot draw {}: {reason}", path.display())]
    Draw {
        /// The figure file being written.
        path: PathBuf,
        /// The backend's message.
        reason: String,
    },
    /// The data handed to a figure cannot be plotted (empty trace, ragged columns, ...).
    #[error("cannot draw {}: {reason}", path.display())]
    InvalidData {
        /// The figure file that was to be written.
        path: PathBuf,
        /// What is wrong with the data.
        reason: String,
    },
    /// A [`crate::FigureOptions`] field is out of range.
    #[error("invalid figure options: `{field}` {reason}")]
    InvalidOptions {
        /// The offending field.
        field: &'static str,
        /// Why it is rejected.
        reason: String,
    },
    /// The embedded font could not be registered with plotters (a corrupt build).
    #[error("the embedded font assets/DejaVuSans-subset.ttf could not be parsed")]
    Font,
    /// A trace file lacks a column the format requires.
    #[error("{}: missing column `{column}`", path.display())]
    MissingColumn {
        /// The CSV file.
        path: PathBuf,
        /// The name of the absent column, e.g. `u_3`.
        column: String,
    },
    /// A trace file has a malformed header or row.
    #[error("{}: {}{reason}", path.display(), line.map(|l| format!("line {l}: ")).unwrap_or_default())]
    CsvFormat {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line in the file, when known.
        line: Option<u64>,
        /// What is wrong.
        reason: String,
    },
    /// A trace file has a cell that is not a number.
    #[error("{}: line {line}, column `{column}`: {reason}", path.display())]
    CsvValue {
        /// The CSV file.
        path: PathBuf,
        /// 1-based line in the file (the header is line 1).
        line: u64,
        /// The column name.
        column: String,
        /// What is wrong with the cell.
        reason: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T, E = ReportError> = std::result::Result<T, E>;
