//! The status codes of the C ABI: every entry point returns one (`int32_t`), `BIPEDYN_OK` (0) on success.

use bipedyn_core::Error;

/// What an entry point of the C ABI reports. `BIPEDYN_STATUS_OK` is 0; every other value is an error, and the
/// out-parameters are then left unwritten (or, for handles, set to NULL). `bipedyn_status_message` gives a
/// sentence for each.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Success.
    Ok = 0,
    /// A pointer argument is NULL.
    NullPointer = 1,
    /// An array's length is not the one required (e.g. 11 joint angles).
    WrongLength = 2,
    /// An input value is NaN or infinite.
    NotFinite = 3,
    /// A parameter is out of its domain (e.g. a negative mass, a step period ≤ 0).
    InvalidParameter = 4,
    /// The static heap cannot hold what was asked for.
    OutOfMemory = 5,
    /// A handle is not of the expected kind (or was freed).
    InvalidHandle = 6,
    /// A joint angle is outside its range.
    JointLimit = 7,
    /// An iterative solver (inverse kinematics, the planner's centre-of-mass iteration) did not converge.
    NotConverged = 8,
    /// A target is out of reach (e.g. a step longer than the leg).
    Unreachable = 9,
    /// A planned walk is not dynamically stable (the ZMP leaves the support polygon).
    Unstable = 10,
    /// A result came out NaN or infinite from finite inputs.
    NonFiniteResult = 11,
    /// The model is inconsistent (a bad inertia, a singular mass matrix, an unknown name).
    InvalidModel = 12,
    /// An index (e.g. a sample of a walk) is out of range.
    IndexOutOfRange = 13,
    /// Any other error of the library.
    Other = 14,
    /// A pointer argument is not aligned for its type.
    Misaligned = 15,
    /// The controller is in a fault state (bad measurements, tracking lost, …): the tick's output holds the
    /// hold commands, to be applied; `reset` leaves the state.
    ControllerFault = 16,
    /// Request refused: the controller holds (Hold or Fault); reset it first.
    RefusedHolding = 17,
    /// Request refused: the walk has ended and does not end in the posture it starts from.
    RefusedCannotRestart = 18,
    /// Request refused: not walking, nothing to stop.
    RefusedNotWalking = 19,
    /// The planned walk needs more joint speed or torque than the model's limits (with the reject policy).
    PlanExceedsServos = 20,
}

impl Status {
    /// Every status, in code order (the header test and the C program check each message).
    pub const ALL: [Status; 21] = [
        Status::Ok,
        Status::NullPointer,
        Status::WrongLength,
        Status::NotFinite,
        Status::InvalidParameter,
        Status::OutOfMemory,
        Status::InvalidHandle,
        Status::JointLimit,
        Status::NotConverged,
        Status::Unreachable,
        Status::Unstable,
        Status::NonFiniteResult,
        Status::InvalidModel,
        Status::IndexOutOfRange,
        Status::Other,
        Status::Misaligned,
        Status::ControllerFault,
        Status::RefusedHolding,
        Status::RefusedCannotRestart,
        Status::RefusedNotWalking,
        Status::PlanExceedsServos,
    ];

    /// The status of a code, or `None` for a code that is none of them.
    pub fn from_code(code: i32) -> Option<Status> {
        Self::ALL.iter().copied().find(|s| *s as i32 == code)
    }

    /// A sentence for the status, NUL-terminated (for C).
    pub fn message(self) -> &'static core::ffi::CStr {
        match self {
            Status::Ok => c"success",
            Status::NullPointer => c"a pointer argument is NULL",
            Status::WrongLength => c"an array's length is not the one required",
            Status::NotFinite => c"an input value is NaN or infinite",
            Status::InvalidParameter => c"a parameter is out of its domain",
            Status::OutOfMemory => c"the static heap cannot hold what was asked for",
            Status::InvalidHandle => c"a handle is not of the expected kind, or was freed",
            Status::JointLimit => c"a joint angle is outside its range",
            Status::NotConverged => c"an iterative solver did not converge",
            Status::Unreachable => c"a target is out of reach",
            Status::Unstable => c"the planned walk is not dynamically stable",
            Status::NonFiniteResult => c"a result came out NaN or infinite",
            Status::InvalidModel => c"the model is inconsistent",
            Status::IndexOutOfRange => c"an index is out of range",
            Status::Other => c"an error of the library",
            Status::Misaligned => c"a pointer argument is not aligned for its type",
            Status::ControllerFault => {
                c"the controller is in a fault state: apply the hold commands, then reset"
            }
            Status::RefusedHolding => c"request refused: the controller holds; reset it first",
            Status::RefusedCannotRestart => {
                c"request refused: the walk has ended and cannot be walked again"
            }
            Status::RefusedNotWalking => c"request refused: not walking, nothing to stop",
            Status::PlanExceedsServos => {
                c"the planned walk needs more joint speed or torque than the servos have"
            }
        }
    }
}

impl From<bipedyn_control::Error> for Status {
    fn from(e: bipedyn_control::Error) -> Self {
        use bipedyn_control::Error as E;
        match &e {
            E::Core(c) => c.into(),
            E::InvalidParameter { .. } | E::InvalidWalk { .. } => Status::InvalidParameter,
            E::PlanExceedsServos { .. } => Status::PlanExceedsServos,
            // Servo identification runs offline, never through this library.
            E::InvalidLog { .. } | E::Unidentifiable { .. } => Status::Other,
        }
    }
}

impl From<Error> for Status {
    fn from(e: Error) -> Self {
        (&e).into()
    }
}

impl From<&Error> for Status {
    fn from(e: &Error) -> Self {
        match e {
            Error::SizeMismatch { .. } => Status::WrongLength,
            Error::NonFinite { .. } => Status::NotFinite,
            Error::InvalidParameter { .. } => Status::InvalidParameter,
            Error::JointLimit { .. } => Status::JointLimit,
            Error::NotConverged { .. } => Status::NotConverged,
            Error::Unreachable { .. } => Status::Unreachable,
            Error::Unstable { .. } => Status::Unstable,
            Error::NonFiniteResult { .. } => Status::NonFiniteResult,
            Error::Allocation { .. } | Error::TooLarge { .. } => Status::OutOfMemory,
            Error::InvalidInertia { .. }
            | Error::InvalidModel { .. }
            | Error::UnknownName { .. }
            | Error::Singular { .. }
            | Error::ModelDataMismatch { .. } => Status::InvalidModel,
            Error::IndexOutOfRange { .. } => Status::IndexOutOfRange,
            Error::Urdf { .. } | Error::Interrupted { .. } | Error::Serde { .. } => Status::Other,
        }
    }
}
