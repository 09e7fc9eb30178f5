//! `synctrack sweep SWEEP --out DIR [--jobs N] [--shard K/N] [--resume]` and
//! `synctrack sweep merge DIR...` (to be built by the sweeps issue).

use clap::Args;

use crate::Failure;

/// Arguments of `synctrack sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Sweep file (JSON), or `merge` followed by shard folders.
    #[arg(required = true, num_args = 1..)]
    pub args: Vec<std::path::PathBuf>,
}

/// `synctrack sweep`.
pub fn main(_args: SweepArgs) -> Result<(), Failure> {
    Err(Failure::Failed("sweep: not built yet".into()))
}
