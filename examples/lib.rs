//! Runnable examples for synctrack: programs that use the library crates directly (not the
//! `synctrack` CLI or scenario files). Each is an `[[example]]` target of this package, prints
//! a few numbers, checks what it claims and exits with status 1 if a check fails.
//!
//! | example | what it shows |
//! |---|---|
//! | `one_agent` | one X-Cell 50 (`throttle_pitch = 0.22`) with the paper's law and RBF network following the leader's filter, assembled by hand: `XCell50`, `RbfSpec`, `SyncLaw`, `FilterReference`, `CommModel`, `Team`, `RunConfig`, `Runner`, `TraceRecorder` |
//! | `custom_graph` | graphs from a generator and from JSON, their Theorem 1 certificates (one failing, with its unreachable followers), five X-Cell 50s on a ring with per-agent errors, the bound `‖e‖ ≤ ‖L⁻¹‖ ‖z̄‖` checked sample by sample, and the sampling margin a cycle costs |
//! | `custom_approximator_team` | a user type implementing `Approximator` (an additive Fourier basis) inside `SyncLaw` on a team of nonlinear `NormalFormPlant`s, against the library's `RbfNetwork` and the law without NN |
//! | `auto_normal_form_quadrotor` | a quadrotor altitude channel given only as f, g, h over dual numbers; `AutoNormalForm` finds ρ = 3 and b, g (checked against the hand derivation), then three quadrotors fly the paper's law |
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
//! Each takes well under a second in the dev profile. The sources sit next to this file
//! (the package root is the `examples/` folder, so `Cargo.toml` lists every `[[example]]`
//! with its `path`; cargo's automatic discovery would look in `examples/examples/`). More
//! examples live in the library crates: `cargo run -p synctrack-plant --example
//! auto_normal_form` (a flexible-joint arm), `--example xcell_trim`, and
//! `cargo run -p synctrack-control --example custom_approximator` (a quadratic basis).
