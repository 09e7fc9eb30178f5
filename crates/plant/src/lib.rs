//! # synctrack-plant
//!
//! SISO plants in the normal form (1) of Cui, Ge and Ren:
//! `x_j' = x_{j+1}`, `x_ρ' = b(x) + g(x)(u + d)`, `η' = q(x, η)`, `y = x_1`.
//!
//! ## Tour
//! - [`Plant`]: the contract the runner integrates and the control laws read (right-hand
//!   side, output derivatives, `(b, g)`, internal state, control direction, envelope).
//! - [`XCell50`]: the X-Cell 50 helicopter of the paper's simulation, eq. (27), with an
//!   analytic normal form. Built from the serde table [`XCell50Params`] by
//!   [`XCell50Params::validate`], which derives the throttle term and the hover [`Trim`].
//!   Sources and status of every constant: `docs/model.md`.
//! - [`NormalFormPlant`]: a plant given directly by closures b, g, q.
//! - [`ChainOfIntegrators`]: `y^(ρ) = b0 + Σ c_j x_j + g0 u` with a closed-form response
//!   (scenario plant `chain`, [`ChainParams`]; also the test fixture).
//! - [`QuadrotorAltitude`]: the altitude channel of a quadrotor, given only as f, g, h and put
//!   into normal form automatically (scenario plant `quadrotor_altitude`, [`QuadrotorParams`]).
//! - [`AutoNormalForm`]: give `ẋ = f(x) + g(x) u`, `y = h(x)` once, generic over num-dual
//!   numbers ([`ControlAffineSystem`]); the relative degree, `y … y^(ρ-1)`, b and g follow
//!   by exact automatic differentiation.
//! - [`rk4`]: the workspace's one classical RK4 (fixed substeps, allocation-free), which the
//!   runner integrates every plant with.
//! - [`UncertaintySpec`] (seeded per-agent parameter perturbation) and [`DisturbanceSpec`] →
//!   [`Disturbance`] (zero, constant, sinusoid, band-limited noise in the input channel).
//!
//! ```
//! use synctrack_plant::{Plant, XCell50};
//!
//! let heli = XCell50::nominal().unwrap();
//! let trim = heli.trim();
//! let (b, g) = heli.normal_form(&trim.state);
//! assert!(g < 0.0 && heli.control_direction() == -1.0);
//! assert!((b + g * trim.u).abs() < 1e-9 * b.abs()); // y'''' = 0 at the trim
//! ```
#![warn(missing_docs)]

mod auto;
mod chain;
mod disturbance;
mod error;
mod generic;
mod plant;
mod quadrotor;
pub mod rk4;
pub mod trig;
mod uncertainty;
mod xcell;

pub use auto::{
    AutoNormalForm, ControlAffineSystem, DEFAULT_ZERO_TOLERANCE, MAX_DEPTH, relative_degree_at,
};
pub use chain::{ChainOfIntegrators, ChainParams};
pub use disturbance::{Disturbance, DisturbanceSpec, MAX_NOISE_COMPONENTS};
pub use error::PlantError;
pub use generic::{NoInternal, NormalFormPlant};
pub use plant::{
    EnvelopeViolation, LANES, Lanes, Limit, Plant, V4, all_finite, all_finite_lanes,
    first_non_finite,
};
pub use quadrotor::{Quadrotor, QuadrotorAltitude, QuadrotorParams};
pub use uncertainty::UncertaintySpec;
pub use xcell::{Trim, XCell50, XCell50Envelope, XCell50Equations, XCell50Params};

/// Re-export of the dual-number crate the [`ControlAffineSystem`] methods are generic over.
pub use num_dual;
