//! # synctrack-nn
//!
//! Linearly parameterised approximators `f(Z) ≈ θᵀ ψ(Z)`: the function approximators of the
//! adaptive laws in `synctrack-control` (the paper's (10)).
//!
//! ## Tour
//! - [`Approximator`]: the trait a control law calls, one in-place [`Approximator::basis`]
//!   evaluation per sample, plus defaulted extras (an optional gradient, `θᵀψ`). Implement it
//!   for your own basis; wrap it in an `Arc` so all agents share it.
//! - [`RbfNetwork`]: Gaussian RBFs `ψ_k(Z) = exp(−|Ẑ − c_k|²/w²)` with per-input
//!   normalisation `Ẑ_d = (Z_d − offset_d)/scale_d`. Its basis evaluation is the irreducible
//!   cost of a simulation, so it is allocation-free and vectorised (see its docs).
//! - [`CentreLayout`]: Halton (the paper scenario, `c_kd = 2 H(k, p_d) − 1`), tensor lattice,
//!   explicit list, seeded uniform.
//! - [`RbfSpec`]: the serde form found in scenario files; [`RbfSpec::validate`] turns it into
//!   an [`RbfNetwork`] or an [`NnError`] naming the bad field.
//! - [`radical_inverse`], [`halton()`]: the low-discrepancy sequence behind the Halton layout.
//!
//! ```
//! use std::sync::Arc;
//! use synctrack_nn::{Approximator, CentreLayout, RbfSpec};
//!
//! let nn = RbfSpec {
//!     inputs: 2,
//!     nodes: None,
//!     layout: CentreLayout::Lattice { dims: vec![0, 1], levels: vec![3, 3], extent: 1.0 },
//!     width: 1.0,
//!     offset: None,
//!     scale: Some(vec![2.0, 2.0]),
//! }
//! .validate()
//! .unwrap();
//! let nn = Arc::new(nn); // shared by every agent
//! let mut psi = vec![0.0; nn.num_basis()];
//! nn.basis(&[2.0, -2.0], &mut psi); // Ẑ = (1, −1): exactly on the lattice corner (1, −1)
//! assert_eq!(psi[6], 1.0); // corners are centres 0, 2, 6, 8 (last input fastest)
//! assert!((psi[4] - (-2.0f64).exp()).abs() < 1e-15); // centre (0, 0): |Ẑ|² = 2
//! ```
#![warn(missing_docs)]

mod approximator;
#[cfg(target_arch = "x86_64")]
mod avx2;
mod error;
mod fastexp;
mod halton;
mod layout;
mod prefetch;
mod rbf;
mod spec;

pub use approximator::{Approximator, dot_and_norm2, update_weights};
pub use error::NnError;
pub use halton::{first_primes, halton, halton_into, radical_inverse};
pub use layout::{CentreLayout, MAX_CENTRE_ENTRIES, MAX_NODES};
pub use prefetch::{prefetch, prefetch_addr};
pub use rbf::RbfNetwork;
pub use spec::RbfSpec;
