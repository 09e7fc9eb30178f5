//! `synctrack graph check FILE [--json]` (to be built by the graph issue).

use clap::Subcommand;

use crate::Failure;

/// Graph subcommands.
#[derive(Debug, Subcommand)]
pub enum GraphCommand {
    /// Check a graph file against Theorem 1.
    Check {
        /// Graph file (JSON).
        file: std::path::PathBuf,
        /// Print one JSON object instead of the readable report.
        #[arg(long)]
        json: bool,
    },
}

/// Dispatch a graph subcommand.
pub fn main(cmd: GraphCommand) -> Result<(), Failure> {
    match cmd {
        GraphCommand::Check { .. } => Err(Failure::Failed("graph check: not built yet".into())),
    }
}
