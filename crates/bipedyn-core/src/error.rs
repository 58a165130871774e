//! The error type of the crate.

use alloc::string::String;

use crate::math::Real;

/// A number as error messages show it: plainly in the everyday range, in exponent form beyond it (`1e300`
/// rather than three hundred digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shown(pub Real);

impl core::fmt::Display for Shown {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let a = self.0.abs();
        if self.0 == 0.0 || !self.0.is_finite() || (1e-4..1e9).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// Everything that can go wrong in bipedyn-core. Each variant names the parameter, joint, link or frame at
/// fault so that the message alone tells the user what to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// An input slice or matrix has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    SizeMismatch {
        /// Which argument (e.g. `"q"`, `"v"`).
        what: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what}[{index}] = {value} is not finite")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Position of the offending entry.
        index: usize,
        /// The value found.
        value: Real,
    },
    /// A model or algorithm parameter is out of its domain.
    #[error("invalid parameter {name} = {}: {reason}", Shown(*.value))]
    InvalidParameter {
        /// Parameter name (e.g. `"left_knee.mass"`, `"IkOptions.damping"`).
        name: String,
        /// The value given.
        value: Real,
        /// What is required of it.
        reason: &'static str,
    },
    /// A joint position is outside its limits (only reported where limits are enforced).
    #[error("joint '{joint}': {value} outside its range [{min}, {max}]")]
    JointLimit {
        /// Joint name.
        joint: String,
        /// The value.
        value: Real,
        /// Lower limit.
        min: Real,
        /// Upper limit.
        max: Real,
    },
    /// An iterative solver stopped before reaching its tolerance.
    #[error("not converged after {iterations} iterations (residual {residual:e}): {stopped_by}")]
    NotConverged {
        /// Iterations used.
        iterations: usize,
        /// Residual norm at the end.
        residual: Real,
        /// Which limit stopped the solver (e.g. the iteration budget, or the error no longer decreasing).
        stopped_by: &'static str,
    },
    /// An IK target cannot be reached by the chain.
    #[error("target unreachable: {reason}")]
    Unreachable {
        /// Why (e.g. distance beyond the leg length).
        reason: String,
    },
    /// A name does not exist in the model.
    #[error("unknown {kind} '{name}'")]
    UnknownName {
        /// `"joint"`, `"frame"`, `"link"`.
        kind: &'static str,
        /// The name asked for.
        name: String,
    },
    /// An index does not exist in the model.
    #[error("{kind} index {index} out of range (model has {len})")]
    IndexOutOfRange {
        /// `"joint"` or `"frame"`.
        kind: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// A body's inertial parameters are not physical.
    #[error("invalid inertia of body '{body}': {reason}")]
    InvalidInertia {
        /// The body (link) name.
        body: String,
        /// What is wrong (negative mass, negative principal moment, triangle inequality…).
        reason: String,
    },
    /// The model structure is inconsistent (duplicate names, bad parent, zero axis…).
    #[error("invalid model: {reason}")]
    InvalidModel {
        /// What is wrong, naming the joint or link.
        reason: String,
    },
    /// A URDF document could not be read or uses something bipedyn does not support.
    #[error("URDF: {reason}")]
    Urdf {
        /// What is wrong, naming the joint or link.
        reason: String,
    },
    /// A matrix that must be invertible is not (e.g. a massless subtree in forward dynamics).
    #[error("singular matrix in {what}")]
    Singular {
        /// Where.
        what: String,
    },
    /// A planned motion is not dynamically stable (e.g. the ZMP leaves the support polygon).
    #[error("unstable at t = {time} s: {reason}")]
    Unstable {
        /// When it happens first (s).
        time: Real,
        /// What is violated, with the numbers.
        reason: String,
    },
    /// Memory for a buffer could not be had (the size overflows, or the allocator refused it).
    #[error("cannot allocate {bytes} bytes for {what}")]
    Allocation {
        /// What the memory was for (e.g. `"Christoffel workspace (nv³)"`).
        what: &'static str,
        /// Bytes asked for (`usize::MAX` when the size itself overflows).
        bytes: usize,
    },
    /// A size the user asked for exceeds a stated bound (a `MemoryError` in Python, like [`Error::Allocation`]).
    #[error("{what}: {requested} elements requested, more than the bound {limit}: {hint}")]
    TooLarge {
        /// What was to be stored and which parameter asks for it (`"WalkParams.sample_rate: gait samples"`).
        what: &'static str,
        /// The number of elements asked for.
        requested: usize,
        /// The stated bound.
        limit: usize,
        /// What to change.
        hint: &'static str,
    },
    /// A [`Data`](crate::Data) was made for another model than the one it is used with.
    #[error(
        "Data does not belong to this model: {what} is {data} in the Data, {model} in the model"
    )]
    ModelDataMismatch {
        /// Which size or identity differs (`"nq"`, `"nv"`, `"njoints"`, `"nframes"`, `"structure"`).
        what: &'static str,
        /// The model's value.
        model: u64,
        /// The Data's value.
        data: u64,
    },
    /// A result came out NaN or infinite from finite inputs (numbers too large for `f64`).
    #[error("{what}[{index}] = {value}: the result is not finite (inputs or model parameters too large)")]
    NonFiniteResult {
        /// Which result.
        what: &'static str,
        /// Position of the first offending entry.
        index: usize,
        /// The value found.
        value: Real,
    },
    /// A long computation was cancelled through its [`Interrupt`](crate::interrupt::Interrupt).
    #[error("{during}: interrupted")]
    Interrupted {
        /// What was running (`"gait planning"`, `"torque profile"`).
        during: &'static str,
    },
    /// (De)serialisation failed.
    #[error("serialisation: {reason}")]
    Serde {
        /// The message of the underlying parser.
        reason: String,
    },
}

/// Result alias of the crate.
pub type Result<T> = core::result::Result<T, Error>;

/// A vector of `len` copies of `value`, or [`Error::Allocation`] if the memory cannot be had.
pub fn try_vec<T: Clone>(what: &'static str, len: usize, value: T) -> Result<alloc::vec::Vec<T>> {
    let bytes = len.saturating_mul(core::mem::size_of::<T>().max(1));
    let mut v = alloc::vec::Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| Error::Allocation { what, bytes })?;
    v.resize(len, value);
    Ok(v)
}
