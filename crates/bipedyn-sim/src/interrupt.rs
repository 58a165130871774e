//! Cancellation of long computations: the [`Interrupt`] handle of bipedyn-core, carried by
//! [`crate::ode::OdeOptions::interrupt`] and checked before every integrator step attempt (a few nanoseconds
//! against the ~1 µs of a DOP853 step), so every stride, fixed-point iteration, Jacobian column,
//! continuation, bifurcation diagram and recorded walk stops with [`crate::Error::Interrupted`] once it is
//! raised.

pub use bipedyn_core::interrupt::Interrupt;
