//! The shared fixtures of `synctrack-testkit`, for the runner's tests.
#![allow(dead_code, unused_imports)]

pub use synctrack_control::ReferenceMode;
pub use synctrack_plant::ChainOfIntegrators;
pub use synctrack_sim::{NoDisturbance, Runner, Team};
pub use synctrack_testkit::*;
