//! The error type of the simulator.
//!
//! A walker that falls is **not** an error: it is a typed outcome ([`crate::stride::StrideOutcome::Fall`]).
//! Errors are for bad input (a negative mass, a NaN state, a zero tolerance) and for numerical breakdown (the
//! step size underflows, the step budget is exhausted, Newton does not converge).

use alloc::string::String;

/// Everything that can go wrong in bipedyn-sim. Each variant names what is at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A model, controller or solver parameter is out of its domain (the checks of
    /// [`bipedyn_core::check`] report here).
    #[error("invalid parameter {name} = {}: {reason}", bipedyn_core::error::Shown(*.value))]
    InvalidParameter {
        /// Parameter name, `Type.field` (e.g. `"BipedParams.m"`, `"OdeOptions.rtol"`; see
        /// [`bipedyn_core::check`]).
        name: String,
        /// The value given.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// An input or an intermediate state is NaN or infinite ([`check_state`]).
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite {
        /// Which quantity (`"x0"`, `"state"`).
        what: &'static str,
        /// Position of the offending entry.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// The adaptive step size fell below its floor: the problem is stiff or singular there.
    #[error("step size {h:e} too small at t = {t}")]
    StepSizeTooSmall {
        /// Time of the failure.
        t: f64,
        /// The step size at failure.
        h: f64,
    },
    /// The step budget of one integration (`max_steps`) was used up.
    #[error("maximum number of steps ({max_steps}) reached at t = {t}")]
    MaxSteps {
        /// The budget.
        max_steps: usize,
        /// Time reached.
        t: f64,
    },
    /// More events than `EventOptions::max_events_per_phase` in one phase (a chattering guard).
    #[error("more than {max_events} events in one phase (at t = {t}): chattering guard?")]
    TooManyEvents {
        /// The limit.
        max_events: usize,
        /// Time reached.
        t: f64,
    },
    /// An iterative solver stopped before reaching its tolerance.
    #[error("{what}: not converged after {iterations} iterations (residual {residual:e})")]
    NotConverged {
        /// Which solver (`"fixed point"`, `"continuation"`).
        what: &'static str,
        /// Iterations used.
        iterations: usize,
        /// Residual norm at the end.
        residual: f64,
    },
    /// A matrix that must be invertible is not.
    #[error("singular matrix in {what}")]
    Singular {
        /// Where.
        what: &'static str,
    },
    /// The walker fell where a gait was needed (e.g. while computing a fixed point or a Jacobian).
    #[error("the walker fell during {during}: {kind}")]
    Fell {
        /// What was being computed.
        during: &'static str,
        /// How it fell.
        kind: crate::stride::FallKind,
    },
    /// The computation was cancelled through its [`crate::interrupt::Interrupt`] (Ctrl-C in Python).
    #[error("interrupted at t = {t}")]
    Interrupted {
        /// Integration time reached.
        t: f64,
    },
    /// A size the caller asked for cannot be had: the allocation failed, or it exceeds the stated bound
    /// `limit` (then `limit` is `Some`).
    #[error("{what}: {requested} elements requested, more than {}", limit_text(.limit))]
    TooLarge {
        /// What was to be stored (`"DiagramOptions.record"`, `"recorded samples"`).
        what: &'static str,
        /// The number of elements asked for.
        requested: usize,
        /// The stated bound, if it is one (`None`: the allocator refused).
        limit: Option<usize>,
    },
    /// An error of the core crate.
    #[error(transparent)]
    Core(#[from] bipedyn_core::Error),
}

/// Result alias of the crate.
pub type Result<T> = core::result::Result<T, Error>;

/// A failed check of [`bipedyn_core::check`] as the simulator's error: a bad parameter stays
/// [`Error::InvalidParameter`] and a non-finite entry [`Error::NonFinite`] (with its index), anything else
/// is [`Error::Core`].
fn from_check(e: bipedyn_core::Error) -> Error {
    match e {
        bipedyn_core::Error::InvalidParameter {
            name,
            value,
            reason,
        } => Error::InvalidParameter {
            name,
            value,
            reason,
        },
        bipedyn_core::Error::NonFinite { what, index, value } => {
            Error::NonFinite { what, index, value }
        }
        other => Error::Core(other),
    }
}

/// [`bipedyn_core::check::positive`]: `value` finite and strictly positive.
pub fn positive(name: &str, value: f64) -> Result<()> {
    bipedyn_core::check::positive(name, value).map_err(from_check)
}

/// [`bipedyn_core::check::non_negative`]: `value` finite and ≥ 0.
pub fn non_negative(name: &str, value: f64) -> Result<()> {
    bipedyn_core::check::non_negative(name, value).map_err(from_check)
}

/// [`bipedyn_core::check::finite`]: `value` finite.
pub fn finite(name: &str, value: f64) -> Result<()> {
    bipedyn_core::check::finite(name, value).map_err(from_check)
}

/// [`bipedyn_core::check::check_state`]: every entry of a state finite ([`Error::NonFinite`] with the index
/// of the first that is not).
pub fn check_state(what: &'static str, x: &[f64]) -> Result<()> {
    bipedyn_core::check::check_state(what, x).map_err(from_check)
}

/// Reserves room for `additional` more elements in `v`, or [`Error::TooLarge`] naming `what`.
pub fn try_reserve<T>(
    v: &mut alloc::vec::Vec<T>,
    additional: usize,
    what: &'static str,
) -> Result<()> {
    v.try_reserve(additional).map_err(|_| Error::TooLarge {
        what,
        requested: v.len().saturating_add(additional),
        limit: None,
    })
}

fn limit_text(limit: &Option<usize>) -> String {
    match limit {
        Some(l) => alloc::format!("the limit of {l}"),
        None => String::from("the memory available"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_keep_the_simulator_variants() {
        positive("SimplestParams.gamma", 0.01).unwrap();
        assert_eq!(
            positive("SimplestParams.gamma", -1.0).unwrap_err(),
            Error::InvalidParameter {
                name: "SimplestParams.gamma".into(),
                value: -1.0,
                reason: "must be finite and > 0",
            }
        );
        non_negative("P.x", 0.0).unwrap();
        assert!(matches!(
            non_negative("P.x", -1.0),
            Err(Error::InvalidParameter { .. })
        ));
        assert!(matches!(
            finite("P.x", f64::INFINITY),
            Err(Error::InvalidParameter { .. })
        ));
        assert_eq!(
            check_state("x0", &[0.1, f64::NAN, 0.2, 0.0])
                .unwrap_err()
                .to_string(),
            "x0[1] = NaN is not finite"
        );
        assert!(matches!(
            check_state("x0", &[0.1, f64::NAN]),
            Err(Error::NonFinite {
                what: "x0",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            from_check(bipedyn_core::Error::Singular { what: "x".into() }),
            Error::Core(_)
        ));
    }
}
