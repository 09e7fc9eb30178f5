//! The one error type of the crate.

use thiserror::Error;

/// Everything that can stop a sweep or a merge.
///
/// A run that fails (diverges, hits a limit) is *not* an error of the sweep: it is a
/// [`RunRecord`](crate::RunRecord) with its `error` field set. [`SweepError::is_bad_input`]
/// tells the caller whether the user gave something invalid (the CLI's exit 2) or the
/// sweep could not be carried out (exit 1).
#[derive(Debug, Error)]
pub enum SweepError {
    /// The sweep file is unreadable, malformed or invalid.
    #[error("{file}: {path}: {reason}")]
    Spec {
        /// The sweep file (or `<inline sweep>`).
        file: String,
        /// JSON path of the offending field, for example `axes[1].draws.lo`.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A scenario produced by the sweep is rejected by the executor's check.
    #[error("{file}: run {run} with {params}: the scenario is invalid: {reason}")]
    InvalidScenario {
        /// The sweep file.
        file: String,
        /// The run id.
        run: String,
        /// The run's assignments, as compact JSON.
        params: String,
        /// The executor's reason.
        reason: String,
    },
    /// The output folder (or a folder given to merge) holds something that does not fit:
    /// another sweep, results without a manifest, or a sweep in progress elsewhere.
    #[error("{dir}: {reason}")]
    Folder {
        /// The folder.
        dir: String,
        /// What does not fit.
        reason: String,
    },
    /// A results or manifest file is damaged in a way a torn last line does not explain.
    #[error("{file}: line {line}: {reason}")]
    Corrupt {
        /// The file.
        file: String,
        /// 1-based line number (0 for the whole file).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Writing the output (or reading it back) failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The thread pool could not be built.
    #[error("cannot start {jobs} worker threads: {reason}")]
    Pool {
        /// Requested number of threads.
        jobs: usize,
        /// rayon's reason.
        reason: String,
    },
}

impl SweepError {
    /// True when the user's input is at fault (CLI exit code 2): an invalid sweep file, an
    /// invalid scenario produced by it, an output folder that belongs to another sweep, or a
    /// damaged results file. False for failures to carry out the sweep (exit code 1).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            SweepError::Spec { .. }
                | SweepError::InvalidScenario { .. }
                | SweepError::Folder { .. }
                | SweepError::Corrupt { .. }
        )
    }

    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        SweepError::Io {
            path: path.display().to_string(),
            source,
        }
    }

    pub(crate) fn folder(dir: &std::path::Path, reason: impl Into<String>) -> Self {
        SweepError::Folder {
            dir: dir.display().to_string(),
            reason: reason.into(),
        }
    }
}
