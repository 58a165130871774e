//! # bipedyn
//!
//! Kinematics, dynamics and simulation of walking robots. This facade re-exports
//! [`bipedyn_core`] (models, kinematics, dynamics) as [`core`] and at the top level, and [`bipedyn_sim`]
//! (integrators, hybrid systems, walking models) as [`sim`], and [`bipedyn_control`] (walking controller,
//! servos) as [`control`].
//!
//! # Features
//!
//! * `std` (default): the std-enabled core and simulator.
//! * `urdf` (default): URDF import and export.
//! * `serde` (default): serde support for models and parameter sets.
//! * `io` (default, through `cli`): the trajectory CSV reader and all-or-nothing output files (`io`).
//! * `cli` (default): the `bipedyn` program; the library alone builds without its dependencies
//!   (`--no-default-features --features std,urdf,serde`).
#![warn(missing_docs)]

pub use bipedyn_control as control;
pub use bipedyn_core as core;
pub use bipedyn_core::*;
pub use bipedyn_sim as sim;
#[cfg(feature = "io")]
pub mod io;
