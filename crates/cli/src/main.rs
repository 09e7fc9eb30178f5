//! `synctrack`: check topologies against Theorem 1, run scenarios, run sweeps.
//!
//! Exit codes everywhere: 0 success; 1 the run failed or a checked condition does not hold;
//! 2 bad input (unreadable, malformed or invalid file or flag), with a one-paragraph message
//! on stderr naming the file, the field path and the reason.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Graph(cmd) => graph_cmd::main(cmd),
        Command::Run(args) => run_cmd::run(args),
        Command::Schema(args) => run_cmd::schema(args),
        Command::Sweep(args) => sweep_cmd::main(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            eprintln!("synctrack: {failure}");
            ExitCode::from(failure.exit_code())
        }
    }
}
