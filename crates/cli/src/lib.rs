//! # synctrack-cli
//!
//! The `synctrack` command line as a library: check topologies against Theorem 1, run
//! scenarios, run sweeps. The binary is [`main_with`] on the built-in plants and laws; a user
//! crate that registers its own plant or law builds the same tool around its
//! `synctrack_sim::scenario::Registry`:
//!
//! ```no_run
//! use synctrack_sim::scenario::Registry;
//!
//! fn main() -> std::process::ExitCode {
//!     let mut registry = Registry::builtin();
//!     // registry.plant("my_plant", "…", |params: MyParams, ctx| …);
//!     synctrack_cli::main_with(registry)
//! }
//! ```
//!
//! Its scenario files may then name the new plant or law, and `run`, `sweep`, `schema` and
//! the figures work with it as with the built-in ones.
//!
//! Exit codes everywhere: 0 success; 1 the run failed or a checked condition does not hold;
//! 2 bad input (unreadable, malformed or invalid file or flag), with a one-paragraph message
//! on stderr naming the file, the field path and the reason.
#![warn(missing_docs)]

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use synctrack_sim::scenario::Registry;

mod failure;
mod graph_cmd;
mod run_cmd;
mod sweep_cmd;

pub use failure::Failure;

/// Synchronized tracking control of multi-agent systems.
#[derive(Debug, Parser)]
#[command(name = "synctrack", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Communication graphs: check a topology against Theorem 1.
    #[command(subcommand)]
    Graph(graph_cmd::GraphCommand),
    /// Run a scenario file and write trace.csv and summary.json into --out.
    Run(run_cmd::RunArgs),
    /// Print the JSON Schema of scenario files.
    Schema(run_cmd::SchemaArgs),
    /// Parameter sweeps: run (parallel, resumable, shardable) or merge shard outputs.
    Sweep(sweep_cmd::SweepArgs),
}

/// Parse the process's arguments and run the command with the plants and laws of
/// `registry`; returns the exit code (0, 1 or 2).
pub fn main_with(registry: Registry) -> ExitCode {
    let cli = Cli::parse_from(std::env::args_os());
    let result = match cli.command {
        Command::Graph(cmd) => graph_cmd::main(cmd),
        Command::Run(args) => run_cmd::run(args, &registry),
        Command::Schema(args) => run_cmd::schema(args, &registry),
        Command::Sweep(args) => sweep_cmd::main(args, &registry),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("synctrack: {failure}");
            ExitCode::from(failure.exit_code())
        }
    }
}
