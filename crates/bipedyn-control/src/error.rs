//! The error type of the controller crate. A fault detected while walking is not an `Error` but a state of the
//! controller ([`crate::controller`]); errors are for bad input at construction and for bad logs.

use alloc::string::String;
use alloc::vec::Vec;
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
    // --- servo: calibration, model and identification (src/servo/) ---
    /// A logged servo response cannot be used for identification: the log (its position in the list given),
    /// the field (`time`, `command`, `measured`, `load`), the first offending index and why.
    #[error("servo log {log}: {field}[{index}]: {reason}")]
    InvalidLog {
        /// Position of the log in the list given to the fit.
        log: usize,
        /// The field at fault: `time`, `command`, `measured` or `load`.
        field: &'static str,
        /// The first offending index (for a wrong length: the length found).
        index: usize,
        /// What is wrong.
        reason: &'static str,
    },
    /// The logs do not determine the parameters asked for: the Jacobian of the fit is rank-deficient (a
    /// combination of these parameters leaves the simulated response unchanged).
    #[error("servo fit: {parameters} cannot be identified from these logs: {reason}")]
    Unidentifiable {
        /// The parameters involved (comma-separated names, as in `ServoParam::as_str`).
        parameters: String,
        /// Why (and what would help).
        reason: &'static str,
    },
    // --- end servo ---
    // --- The walking controller (crate::controller). ---
    /// The planned walk needs more speed or torque than the model's limits allow (the controller built with
    /// [`LimitPolicy::Reject`](crate::controller::LimitPolicy::Reject)): every joint and quantity at fault.
    #[error("the planned walk exceeds the servos' limits ({} excess(es)): {}", .excesses.len(), Excesses(.excesses))]
    PlanExceedsServos {
        /// The joints and quantities beyond their limits, with their peaks.
        excesses: Vec<crate::controller::LimitExcess>,
    },
    /// The walk (or reference source) cannot be tracked: too few samples, non-uniform sample times, …
    #[error("invalid walk: {reason}")]
    InvalidWalk {
        /// What is wrong.
        reason: String,
    },
    // --- end controller ---
}

/// Shows a list of limit excesses separated by `; `.
struct Excesses<'a>(&'a [crate::controller::LimitExcess]);

impl core::fmt::Display for Excesses<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for (k, e) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

/// `Result` with [`Error`].
pub type Result<T> = core::result::Result<T, Error>;
