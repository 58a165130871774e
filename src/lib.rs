//! # bipedyn
//!
//! Kinematics, dynamics and simulation of walking robots. This facade re-exports
//! [`bipedyn_core`] (models, kinematics, dynamics) as [`core`] and at the top level, and [`bipedyn_sim`]
//! (integrators, hybrid systems, walking models) as [`sim`].
#![warn(missing_docs)]

pub use bipedyn_core as core;
pub use bipedyn_core::*;
pub use bipedyn_sim as sim;
pub mod io;
