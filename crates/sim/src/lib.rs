//! # synctrack-sim
//!
//! The multi-agent runner. (Tour to be completed by the runner issue.)
#![warn(missing_docs)]

pub mod trace;
pub use trace::{AgentSeries, Trace};
