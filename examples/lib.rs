//! Runnable examples for synctrack: programs that use the library crates directly (not the
//! `synctrack` CLI or scenario files). Each is an `[[example]]` target of this package, prints
//! a few numbers, checks what it claims and exits with status 1 if a check fails.
//!
//! | example | what it shows |
//! |---|---|
//! | `one_agent` | one X-Cell 50 (`throttle_pitch = 0.22`) with the paper's law and RBF network following the leader's filter, assembled by hand (`XCell50`, `RbfSpec`, `SyncLaw`, `FilterReference`, `Team`) and flown by `RunSetup` + `synctrack_sim::run`, with an extra `MetricsAccumulator` observer for the last 5 s |
//! | `custom_graph` | graphs from a generator and from JSON, their Theorem 1 certificates (one failing, with its unreachable followers, and refused by `RunSetup::new`), five X-Cell 50s on a ring with per-agent errors from the run's metrics, the bound `‖e‖ ≤ ‖L⁻¹‖ ‖z̄‖` checked sample by sample on its trace, and the sampling margin a cycle costs (with the summary's saturation warning) |
//! | `custom_approximator_team` | a user type implementing `Approximator` (an additive Fourier basis) inside `SyncLaw` on a team of nonlinear `NormalFormPlant`s, against the library's `RbfNetwork` and the law without NN, compared on each run's `summary.json` numbers |
//! | `auto_normal_form_quadrotor` | the plant crate's quadrotor altitude channel (`QuadrotorParams`, `QuadrotorAltitude`), given only as f, g, h over dual numbers; `AutoNormalForm` finds ρ = 3 and b, g (checked against the hand derivation), then three quadrotors fly the paper's law |
//!
//! Every example that flies a team builds it by hand (`Team { plants, laws, initial_states }`)
//! and runs it with `synctrack_sim::run` on a `synctrack_sim::RunSetup` (time grid, graph,
//! leader, what to record, from when errors count): a hand-made team gets the same trace,
//! metrics, `summary.json` contents (`outcome.summary(&setup)`), Theorem 1 report and
//! divergence outcome as a scenario file.
//!
//! Run one with
//!
//! ```text
//! cargo run -p synctrack-examples --example one_agent
//! cargo run -p synctrack-examples --example custom_graph
//! cargo run -p synctrack-examples --example custom_approximator_team
//! cargo run -p synctrack-examples --example auto_normal_form_quadrotor
//! ```
//!
//! Each takes a few seconds or less (`--release` for the fastest). The sources sit next to this file
//! (the package root is the `examples/` folder, so `Cargo.toml` lists every `[[example]]`
//! with its `path`; cargo's automatic discovery would look in `examples/examples/`). More
//! examples live in the library crates: `cargo run -p synctrack-plant --example
//! auto_normal_form` (a flexible-joint arm), `--example xcell_trim`, and
//! `cargo run -p synctrack-control --example custom_approximator` (a quadratic basis).
