//! # bipedyn-control
//!
//! Walking control for servo-driven bipeds such as the paper's acrylic robot (Thavai & Kadam, *Kinematic,
//! Dynamic Modeling and Simulation of Biped Robot*; its conclusion names servo modelling as the next step):
//!
//! * [`servo`]: per-servo calibration (angle ⇄ pulse width, clamping reported per joint), the hobby-servo
//!   model (internal proportional loop, torque–speed line, deadband, command rate, quantisation) and its
//!   identification from logged step responses.
//! * [`controller`]: the walking controller — built once from a model and a planned walk (or a streaming
//!   planner), then `tick` at the servo rate with no allocation, no panic and bounded work.
//!
//! `#![no_std]` with `alloc` (turn off `std`, turn on `libm`): everything is allocated at construction.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "bipedyn-control needs either the `std` or the `libm` feature for its math functions"
);

pub mod controller;
pub mod error;
pub mod servo;

pub use error::{Error, Result};
