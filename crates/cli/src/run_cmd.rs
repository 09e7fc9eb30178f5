//! `synctrack run` and `synctrack schema` (to be built by the runner issue).

use std::path::PathBuf;

use clap::Args;

use crate::Failure;

/// Arguments of `synctrack run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (JSON).
    pub scenario: PathBuf,
    /// Output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the figures.
    #[arg(long)]
    pub plots: bool,
    /// No progress line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// Arguments of `synctrack schema`.
#[derive(Debug, Args)]
pub struct SchemaArgs {}

/// `synctrack run`.
pub fn run(_args: RunArgs) -> Result<(), Failure> {
    Err(Failure::Failed("run: not built yet".into()))
}

/// `synctrack schema`.
pub fn schema(_args: SchemaArgs) -> Result<(), Failure> {
    Err(Failure::Failed("schema: not built yet".into()))
}
