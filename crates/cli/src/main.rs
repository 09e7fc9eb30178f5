//! `synctrack`: the command line on the built-in plants and laws ([`synctrack_cli::main_with`]).

fn main() -> std::process::ExitCode {
    synctrack_cli::main_with(synctrack_sim::scenario::Registry::builtin())
}
