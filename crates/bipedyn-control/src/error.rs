//! The error type of the controller crate. A fault detected while walking is not an `Error` but a state of the
//! controller ([`crate::controller`]); errors are for bad input at construction and for bad logs.

use alloc::string::String;
use bipedyn_core::math::Real;

/// Everything that can go wrong in bipedyn-control. Each variant names what is at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An error of the core (model building, planning, dynamics).
    #[error(transparent)]
    Core(#[from] bipedyn_core::Error),
    /// A parameter is out of its domain (the checks of [`bipedyn_core::check`] report here).
    #[error("invalid parameter {name} = {}: {reason}", bipedyn_core::error::Shown(*.value))]
    InvalidParameter {
        /// Parameter name, `Type.field`.
        name: String,
        /// The value given.
        value: Real,
        /// What is required of it.
        reason: &'static str,
    },
}

/// `Result` with [`Error`].
pub type Result<T> = core::result::Result<T, Error>;
