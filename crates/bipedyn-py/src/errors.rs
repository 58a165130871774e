//! Rust errors and panics → the Python exception hierarchy of `bipedyn._errors`.
//!
//! The classes are defined in Python (`python/bipedyn/_errors.py`, with multiple inheritance such as
//! `class InvalidParameter(BipedynError, ValueError)`) and imported once per class ([`PyOnceLock`]). Every
//! variant of [`bipedyn_core::Error`] maps to a subclass and carries its fields as attributes; the enum is
//! `#[non_exhaustive]`, so a variant added later falls back to the base class with its message.
//!
//! [`guard`] wraps every binding: a Rust panic becomes `BipedynError("internal error: …")` instead of
//! pyo3's `PanicException` (a `BaseException` that `except Exception` would not catch).

use std::panic::{catch_unwind, AssertUnwindSafe};

use bipedyn_core::Error;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use pyo3::BoundObject;

/// The exception classes of `bipedyn._errors` that Rust raises.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// `BipedynError`, the base class.
    Base,
    /// `InvalidParameter(BipedynError, ValueError)`.
    InvalidParameter,
    /// `SizeMismatch(BipedynError, ValueError)`.
    SizeMismatch,
    /// `NonFinite(BipedynError, ValueError)`.
    NonFinite,
    /// `JointLimit(BipedynError, ValueError)`.
    JointLimit,
    /// `NotConverged(BipedynError, RuntimeError)`.
    NotConverged,
    /// `Unreachable(BipedynError, ValueError)`.
    Unreachable,
    /// `UnknownName(BipedynError, LookupError)`.
    UnknownName,
    /// `IndexOutOfRange(BipedynError, IndexError)`.
    IndexOutOfRange,
    /// `InvalidModel(BipedynError, ValueError)`.
    InvalidModel,
    /// `InvalidInertia(InvalidModel)`.
    InvalidInertia,
    /// `UrdfError(BipedynError, ValueError)`.
    Urdf,
    /// `Singular(BipedynError, ArithmeticError)`.
    Singular,
    /// `SerdeError(BipedynError, ValueError)`.
    Serde,
    /// `Unstable(BipedynError, RuntimeError)`.
    Unstable,
    /// `Fell(BipedynError)`: a walker fell where a gait was needed.
    Fell,
    /// `IntegrationError(BipedynError, RuntimeError)`: the integrator's step size underflowed or its step
    /// budget ran out.
    Integration,
    /// `TooLarge(BipedynError, MemoryError)`: a size asked for exceeds a stated bound or the memory.
    TooLarge,
    /// `ArgumentTypeError(BipedynError, TypeError)`: an argument of the wrong type.
    ArgumentType,
    /// `ArgumentValueError(BipedynError, ValueError)`: an argument that cannot be converted.
    ArgumentValue,
    /// `ArgumentOverflow(BipedynError, OverflowError)`: an integer argument out of its type's range.
    ArgumentOverflow,
    /// `MissingDependency(BipedynError, ImportError)`: an optional dependency (the `plot` extra) is not
    /// installed.
    MissingDependency,
}

impl Kind {
    const COUNT: usize = 22;

    /// Every kind, in declaration order (the tests raise each one).
    pub const ALL: [Kind; Kind::COUNT] = [
        Kind::Base,
        Kind::InvalidParameter,
        Kind::SizeMismatch,
        Kind::NonFinite,
        Kind::JointLimit,
        Kind::NotConverged,
        Kind::Unreachable,
        Kind::UnknownName,
        Kind::IndexOutOfRange,
        Kind::InvalidModel,
        Kind::InvalidInertia,
        Kind::Urdf,
        Kind::Singular,
        Kind::Serde,
        Kind::Unstable,
        Kind::Fell,
        Kind::Integration,
        Kind::TooLarge,
        Kind::ArgumentType,
        Kind::ArgumentValue,
        Kind::ArgumentOverflow,
        Kind::MissingDependency,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// The class name in `bipedyn._errors`.
    pub fn class_name(self) -> &'static str {
        match self {
            Kind::Base => "BipedynError",
            Kind::InvalidParameter => "InvalidParameter",
            Kind::SizeMismatch => "SizeMismatch",
            Kind::NonFinite => "NonFinite",
            Kind::JointLimit => "JointLimit",
            Kind::NotConverged => "NotConverged",
            Kind::Unreachable => "Unreachable",
            Kind::UnknownName => "UnknownName",
            Kind::IndexOutOfRange => "IndexOutOfRange",
            Kind::InvalidModel => "InvalidModel",
            Kind::InvalidInertia => "InvalidInertia",
            Kind::Urdf => "UrdfError",
            Kind::Singular => "Singular",
            Kind::Serde => "SerdeError",
            Kind::Unstable => "Unstable",
            Kind::Fell => "Fell",
            Kind::Integration => "IntegrationError",
            Kind::TooLarge => "TooLarge",
            Kind::ArgumentType => "ArgumentTypeError",
            Kind::ArgumentValue => "ArgumentValueError",
            Kind::ArgumentOverflow => "ArgumentOverflow",
            Kind::MissingDependency => "MissingDependency",
        }
    }
}

#[allow(clippy::declare_interior_mutable_const)]
const EMPTY: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static CLASSES: [PyOnceLock<Py<PyType>>; Kind::COUNT] = [EMPTY; Kind::COUNT];

/// The Python class for `kind`, imported from `bipedyn._errors` on first use.
fn class(py: Python<'_>, kind: Kind) -> PyResult<&Bound<'_, PyType>> {
    CLASSES[kind.index()].import(py, "bipedyn._errors", kind.class_name())
}

/// A Python exception of class `kind` with message `msg` and the attributes `attrs`.
pub fn make(py: Python<'_>, kind: Kind, msg: &str, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let inst = class(py, kind)?.call1((msg,))?;
        for (k, v) in attrs {
            inst.setattr(*k, v.bind(py))?;
        }
        Ok(PyErr::from_value(inst))
    };
    // If the class itself cannot be imported (a broken install), that ImportError is the better report.
    build().unwrap_or_else(|e| e)
}

/// A Python exception of class `kind` with message `msg` and no attributes.
pub fn err(kind: Kind, msg: impl AsRef<str>) -> PyErr {
    Python::attach(|py| make(py, kind, msg.as_ref(), &[]))
}

/// `InvalidParameter` naming the parameter and its value.
pub fn invalid_parameter(name: &str, value: f64, reason: &str) -> PyErr {
    Python::attach(|py| {
        make(
            py,
            Kind::InvalidParameter,
            &format!("invalid parameter {name} = {value}: {reason}"),
            &[
                ("name", obj(py, name)),
                ("value", obj(py, value)),
                ("reason", obj(py, reason)),
            ],
        )
    })
}

/// `InvalidParameter` for a non-numeric parameter (a bad string choice and the like).
pub fn invalid_choice(name: &str, got: &str, allowed: &str) -> PyErr {
    Python::attach(|py| {
        make(
            py,
            Kind::InvalidParameter,
            &format!("invalid parameter {name} = {got:?}: must be one of {allowed}"),
            &[
                ("name", obj(py, name)),
                ("value", obj(py, got)),
                ("reason", obj(py, allowed)),
            ],
        )
    })
}

/// `SizeMismatch` for an argument of the wrong shape.
pub fn size_mismatch(what: &str, expected: &str, got: &str) -> PyErr {
    Python::attach(|py| {
        make(
            py,
            Kind::SizeMismatch,
            &format!("{what}: expected {expected}, got {got}"),
            &[
                ("what", obj(py, what)),
                ("expected", obj(py, expected)),
                ("got", obj(py, got)),
            ],
        )
    })
}

pub(crate) fn obj<'py>(py: Python<'py>, v: impl IntoPyObject<'py>) -> Py<PyAny> {
    match v.into_pyobject(py) {
        Ok(b) => b.into_any().unbind(),
        Err(_) => py.None(),
    }
}

/// Converts a core error into its Python exception (class per variant, fields as attributes).
pub fn core_error(e: &Error) -> PyErr {
    Python::attach(|py| {
        let msg = e.to_string();
        let (kind, attrs): (Kind, Vec<(&str, Py<PyAny>)>) = match e {
            Error::SizeMismatch {
                what,
                expected,
                got,
            } => (
                Kind::SizeMismatch,
                vec![
                    ("what", obj(py, *what)),
                    ("expected", obj(py, *expected)),
                    ("got", obj(py, *got)),
                ],
            ),
            Error::NonFinite { what, index, value } => (
                Kind::NonFinite,
                vec![
                    ("what", obj(py, *what)),
                    ("index", obj(py, *index)),
                    ("value", obj(py, *value)),
                ],
            ),
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => (
                Kind::InvalidParameter,
                vec![
                    ("name", obj(py, name.as_str())),
                    ("value", obj(py, *value)),
                    ("reason", obj(py, *reason)),
                ],
            ),
            Error::JointLimit {
                joint,
                value,
                min,
                max,
            } => (
                Kind::JointLimit,
                vec![
                    ("joint", obj(py, joint.as_str())),
                    ("value", obj(py, *value)),
                    ("min", obj(py, *min)),
                    ("max", obj(py, *max)),
                ],
            ),
            Error::NotConverged {
                iterations,
                residual,
                stopped_by,
            } => (
                Kind::NotConverged,
                vec![
                    ("iterations", obj(py, *iterations)),
                    ("residual", obj(py, *residual)),
                    ("stopped_by", obj(py, *stopped_by)),
                ],
            ),
            Error::Unreachable { reason } => (
                Kind::Unreachable,
                vec![("reason", obj(py, reason.as_str()))],
            ),
            Error::UnknownName { kind, name } => (
                Kind::UnknownName,
                vec![("kind", obj(py, *kind)), ("name", obj(py, name.as_str()))],
            ),
            Error::IndexOutOfRange { kind, index, len } => (
                Kind::IndexOutOfRange,
                vec![
                    ("kind", obj(py, *kind)),
                    ("index", obj(py, *index)),
                    ("len", obj(py, *len)),
                ],
            ),
            Error::InvalidInertia { body, reason } => (
                Kind::InvalidInertia,
                vec![
                    ("body", obj(py, body.as_str())),
                    ("reason", obj(py, reason.as_str())),
                ],
            ),
            Error::InvalidModel { reason } => (
                Kind::InvalidModel,
                vec![("reason", obj(py, reason.as_str()))],
            ),
            Error::Urdf { reason } => (Kind::Urdf, vec![("reason", obj(py, reason.as_str()))]),
            Error::Singular { what } => (Kind::Singular, vec![("what", obj(py, what.as_str()))]),
            Error::Serde { reason } => (Kind::Serde, vec![("reason", obj(py, reason.as_str()))]),
            Error::Interrupted { during } => (Kind::Base, vec![("during", obj(py, *during))]),
            Error::TooLarge {
                what,
                requested,
                limit,
                hint: _,
            } => (
                Kind::TooLarge,
                vec![
                    ("what", obj(py, *what)),
                    ("requested", obj(py, *requested)),
                    ("limit", obj(py, *limit)),
                ],
            ),
            Error::Allocation { what, bytes } => (
                Kind::TooLarge,
                vec![("what", obj(py, *what)), ("bytes", obj(py, *bytes))],
            ),
            Error::ModelDataMismatch { what, model, data } => (
                Kind::SizeMismatch,
                vec![
                    ("what", obj(py, *what)),
                    ("model", obj(py, *model)),
                    ("data", obj(py, *data)),
                ],
            ),
            Error::NonFiniteResult { what, index, value } => (
                Kind::NonFinite,
                vec![
                    ("what", obj(py, *what)),
                    ("index", obj(py, *index)),
                    ("value", obj(py, *value)),
                ],
            ),
            Error::Unstable { time, reason } => (
                Kind::Unstable,
                vec![
                    ("time", obj(py, *time)),
                    ("reason", obj(py, reason.as_str())),
                ],
            ),
            // A variant added to the core after these bindings: the base class with the core's message.
            #[allow(unreachable_patterns)]
            _ => (Kind::Base, Vec::new()),
        };
        make(py, kind, &msg, &attrs)
    })
}

/// `?`-friendly conversion of core results.
pub trait IntoPy<T> {
    /// Maps the error to its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for bipedyn_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| core_error(&e))
    }
}

/// The message of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        String::from("(no message)")
    }
}

/// `BipedynError("internal error: …")` from a caught panic.
pub fn internal_error(payload: &(dyn std::any::Any + Send)) -> PyErr {
    err(
        Kind::Base,
        format!(
            "internal error: {} (this is a bug in bipedyn; please report it)",
            panic_message(payload)
        ),
    )
}

/// Runs a binding body, turning a Rust panic into `BipedynError("internal error: …")`.
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(internal_error(payload.as_ref())),
    }
}

/// An argument-conversion error of pyo3 or numpy (a bare `TypeError`, `ValueError`, `OverflowError` or
/// `MemoryError`) as the matching `BipedynError` subclass, which is also that built-in exception; the original
/// is kept as `__cause__`. Anything else (a `BipedynError`, `KeyboardInterrupt`) passes through unchanged.
pub fn conversion_error(py: Python<'_>, e: PyErr) -> PyErr {
    use pyo3::exceptions::{PyMemoryError, PyOverflowError, PyTypeError, PyValueError};
    let base = match class(py, Kind::Base) {
        Ok(b) => b,
        Err(_) => return e,
    };
    if e.is_instance(py, base) {
        return e;
    }
    // OverflowError is an ArithmeticError, MemoryError neither: test the specific classes first.
    let kind = if e.is_instance_of::<PyOverflowError>(py) {
        Kind::ArgumentOverflow
    } else if e.is_instance_of::<PyMemoryError>(py) {
        Kind::TooLarge
    } else if e.is_instance_of::<PyTypeError>(py) {
        Kind::ArgumentType
    } else if e.is_instance_of::<PyValueError>(py) {
        Kind::ArgumentValue
    } else {
        return e;
    };
    let msg = e.value(py).str().map(|s| s.to_string()).unwrap_or_default();
    let new = make(py, kind, &msg, &[]);
    new.set_cause(py, Some(e));
    new
}

/// Raises the exception of `kind` (a hidden test hook: `_raise_for_tests(name)` raises the class `name`
/// with its default attributes, so a test can check every entry of the table).
pub fn raise_kind(name: &str) -> PyResult<()> {
    match Kind::ALL.iter().find(|k| k.class_name() == name) {
        Some(k) => Err(err(*k, format!("test of {name}"))),
        None => Err(err(Kind::ArgumentValue, format!("no error class {name:?}"))),
    }
}

/// The class names of every kind, in the table's order.
pub fn kind_names() -> Vec<&'static str> {
    Kind::ALL.iter().map(|k| k.class_name()).collect()
}

/// Extracts an argument of a binding (used as `#[pyo3(from_py_with = crate::errors::arg)]` on every scalar
/// parameter): pyo3's own conversion, with its errors mapped by [`conversion_error`] — the one place where
/// `m.fk(q, frame=2**63)` or `max_iter=-1` become `BipedynError` subclasses.
pub fn arg<'py, T: pyo3::conversion::FromPyObjectOwned<'py>>(
    ob: &Bound<'py, PyAny>,
) -> PyResult<T> {
    ob.extract::<T>()
        .map_err(|e| conversion_error(ob.py(), e.into()))
}

/// `ArgumentTypeError` (a `BipedynError` and a `TypeError`) with message `msg`.
pub fn type_error(msg: impl AsRef<str>) -> PyErr {
    err(Kind::ArgumentType, msg)
}
