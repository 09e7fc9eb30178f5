//! `my-synctrack`: the `synctrack` command line with a user's own plant and law.

use synctrack_example_registry::{AdaptivePdParams, MassSpringParams};
use synctrack_sim::scenario::Registry;

fn main() -> std::process::ExitCode {
    let mut registry = Registry::builtin();
    registry.plant(
        "mass_spring_damper",
        "A mass on a spring with viscous damping, m y'' + c y' + k_s y = u (N); state (y, y'), relative degree 2, no internal dynamics; supports `uncertainty` (m, c, k_s scaled per follower).",
        |params: MassSpringParams, ctx| params.plants(ctx),
    );
    registry.law(
        "adaptive_pd",
        "u = −sign(g) (k + k̂) s on s = λ (y − y_r) + (y' − y_r'), with k̂' = γ s² − σ k̂; diagnostic `k_hat`. Relative degree 2.",
        |params: AdaptivePdParams, ctx| params.law(ctx),
    );
    synctrack_cli::main_with(registry)
}
