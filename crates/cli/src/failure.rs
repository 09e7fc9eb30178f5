//! How a command fails, and which exit code that gives.

use std::fmt;

/// A failed command. The variant decides the exit code.
#[derive(Debug)]
pub enum Failure {
    /// Exit 1: the run failed, or a checked condition does not hold (message says which).
    Failed(String),
    /// Exit 2: bad input (unreadable, malformed or invalid file or flag). The message names
    /// the file, the field path and the reason.
    BadInput(String),
}

impl Failure {
    /// The process exit code for this failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::Failed(_) => 1,
            Failure::BadInput(_) => 2,
        }
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Failed(m) | Failure::BadInput(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Failure {}
