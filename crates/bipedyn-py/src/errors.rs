//! Rust errors and panics → the Python exception hierarchy of `bipedyn._errors`.
//!
//! The classes are defined in Python (`python/bipedyn/_errors.py`, with multiple inheritance such as
//! `class InvalidParameter(BipedynError, ValueError)`) and imported once per class ([`PyOnceLock`]). Every
//! variant of [`bipedyn_core::Error`] and [`bipedyn_sim::Error`] maps to a subclass and carries its fields as
//! attributes.
//!
//! The mapping is one table per Rust error enum (`error_table!`): each row names a variant, its exception
//! class, its attributes and an example; the `match` has no wildcard arm, so a variant added to
//! `bipedyn_core::Error` or `bipedyn_sim::Error` does not compile until it has a row (and the test
//! `python/tests/test_errors_table.py` raises every row's example through the binding).
//!
//! [`guard`] wraps every binding: a Rust panic becomes `BipedynError("internal error: …")` instead of
//! pyo3's `PanicException` (a `BaseException` that `except Exception` would not catch).

use std::panic::{catch_unwind, AssertUnwindSafe};

use bipedyn_control::Error as ControlError;
use bipedyn_core::Error;
use bipedyn_sim::Error as SimError;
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
    /// `InvalidLog(BipedynError, ValueError)`: a logged servo response that cannot be fitted.
    InvalidLog,
    /// `Unidentifiable(Singular)`: the logs do not determine the servo parameters asked for.
    Unidentifiable,
}

impl Kind {
    const COUNT: usize = 24;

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
        Kind::InvalidLog,
        Kind::Unidentifiable,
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
            Kind::InvalidLog => "InvalidLog",
            Kind::Unidentifiable => "Unidentifiable",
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

/// A name that is none of the choices of a Rust enum ([`bipedyn_core::names::UnknownChoice`]), as
/// `InvalidParameter` naming the argument `arg`.
pub fn choice_error(arg: &str, e: &bipedyn_core::names::UnknownChoice) -> PyErr {
    invalid_choice(arg, &e.got, &e.choices_text())
}

/// The variant of a [`Named`](bipedyn_core::names::Named) enum called `name`, for the argument `arg`.
pub fn named<T: bipedyn_core::names::Named>(arg: &str, name: &str) -> PyResult<T> {
    T::from_name(name).map_err(|e| choice_error(arg, &e))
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

/// A value that becomes an attribute of a Python exception (the fields of the Rust error variants).
trait Attr {
    /// The Python object.
    fn attr(&self, py: Python<'_>) -> Py<PyAny>;
}

macro_rules! attr_via_obj {
    ($($t:ty),*) => {$(
        impl Attr for $t {
            fn attr(&self, py: Python<'_>) -> Py<PyAny> {
                obj(py, *self)
            }
        }
    )*};
}
attr_via_obj!(&'static str, f64, usize, u64, Option<usize>);

impl Attr for String {
    fn attr(&self, py: Python<'_>) -> Py<PyAny> {
        obj(py, self.as_str())
    }
}

impl Attr for bipedyn_sim::stride::FallKind {
    fn attr(&self, py: Python<'_>) -> Py<PyAny> {
        obj(py, self.as_str())
    }
}

/// The attributes of an exception: each named field of the variant under its own name.
type Attrs = Vec<(&'static str, Py<PyAny>)>;

/// `attrs![py; a, b]`: the attributes `a` and `b`, from the fields bound under those names.
macro_rules! attrs {
    ($py:ident; $($field:ident),* $(,)?) => {
        vec![$((stringify!($field), Attr::attr($field, $py))),*]
    };
}

/// The error table of one Rust error enum, written once: one row per variant with its name, its pattern, the
/// exception class and attributes it maps to, and an example value of the variant. It defines
/// - `$map(py, &e) -> (row, (Kind, Attrs))`, an exhaustive `match` without a wildcard arm (a variant added to
///   the enum does not compile until it has its row);
/// - `$rows: [&str; N]`, the row names, and `$examples() -> [E; N]`, one example per row (the test hook
///   `raise_example` raises each and checks that it lands in its own row, so every variant is tested).
macro_rules! error_table {
    (
        $(#[$meta:meta])*
        fn $map:ident, const $rows:ident, fn $examples:ident ($py:ident, $e:ident: &$ty:ty) {
            $( $row:literal: $pat:pat => $val:expr, example $ex:expr; )+
        }
    ) => {
        $(#[$meta])*
        fn $map($py: Python<'_>, $e: &$ty) -> (&'static str, (Kind, Attrs)) {
            match $e {
                $( $pat => ($row, $val), )+
            }
        }

        /// The names of the table's rows, in order.
        const $rows: &[&str] = &[$($row),+];

        /// One example of each row's variant, in the rows' order.
        fn $examples() -> Vec<$ty> {
            vec![$($ex),+]
        }
    };
}

error_table! {
    /// The row of a core error: its exception class and attributes.
    fn core_row, const CORE_ROWS, fn core_examples(py, e: &Error) {
        "core.SizeMismatch": Error::SizeMismatch { what, expected, got } =>
            (Kind::SizeMismatch, attrs![py; what, expected, got]),
            example Error::SizeMismatch { what: "q", expected: 11, got: 3 };
        "core.NonFinite": Error::NonFinite { what, index, value } =>
            (Kind::NonFinite, attrs![py; what, index, value]),
            example Error::NonFinite { what: "v", index: 4, value: f64::NAN };
        "core.InvalidParameter": Error::InvalidParameter { name, value, reason } =>
            (Kind::InvalidParameter, attrs![py; name, value, reason]),
            example Error::InvalidParameter {
                name: "Segment.mass".into(),
                value: -2.0,
                reason: "must be finite and > 0",
            };
        "core.JointLimit": Error::JointLimit { joint, value, min, max } =>
            (Kind::JointLimit, attrs![py; joint, value, min, max]),
            example Error::JointLimit { joint: "left_knee".into(), value: 2.5, min: 0.0, max: 2.0 };
        "core.NotConverged": Error::NotConverged { iterations, residual, stopped_by } =>
            (Kind::NotConverged, attrs![py; iterations, residual, stopped_by]),
            example Error::NotConverged { iterations: 50, residual: 0.125, stopped_by: "max_iter" };
        "core.Unreachable": Error::Unreachable { reason } =>
            (Kind::Unreachable, attrs![py; reason]),
            example Error::Unreachable { reason: "beyond the leg length".into() };
        "core.UnknownName": Error::UnknownName { kind, name } =>
            (Kind::UnknownName, attrs![py; kind, name]),
            example Error::UnknownName { kind: "frame", name: "nose".into() };
        "core.IndexOutOfRange": Error::IndexOutOfRange { kind, index, len } =>
            (Kind::IndexOutOfRange, attrs![py; kind, index, len]),
            example Error::IndexOutOfRange { kind: "joint", index: 12, len: 11 };
        "core.InvalidInertia": Error::InvalidInertia { body, reason } =>
            (Kind::InvalidInertia, attrs![py; body, reason]),
            example Error::InvalidInertia { body: "torso".into(), reason: "negative mass".into() };
        "core.InvalidModel": Error::InvalidModel { reason } =>
            (Kind::InvalidModel, attrs![py; reason]),
            example Error::InvalidModel { reason: "duplicate joint 'hip'".into() };
        "core.Urdf": Error::Urdf { reason } => (Kind::Urdf, attrs![py; reason]),
            example Error::Urdf { reason: "no <robot> element".into() };
        "core.Singular": Error::Singular { what } => (Kind::Singular, attrs![py; what]),
            example Error::Singular { what: "aba".into() };
        "core.Unstable": Error::Unstable { time, reason } =>
            (Kind::Unstable, attrs![py; time, reason]),
            example Error::Unstable { time: 1.5, reason: "ZMP outside the support polygon".into() };
        "core.Allocation": Error::Allocation { what, bytes } =>
            (Kind::TooLarge, attrs![py; what, bytes]),
            example Error::Allocation { what: "Christoffel workspace (nv³)", bytes: usize::MAX };
        "core.TooLarge": Error::TooLarge { what, requested, limit, hint: _ } =>
            (Kind::TooLarge, attrs![py; what, requested, limit]),
            example Error::TooLarge {
                what: "WalkParams.sample_rate: gait samples",
                requested: 1_000_000_000,
                limit: 100_000_000,
                hint: "lower the sample rate",
            };
        "core.ModelDataMismatch": Error::ModelDataMismatch { what, model, data } =>
            (Kind::SizeMismatch, attrs![py; what, model, data]),
            example Error::ModelDataMismatch { what: "nq", model: 6, data: 12 };
        "core.NonFiniteResult": Error::NonFiniteResult { what, index, value } =>
            (Kind::NonFinite, attrs![py; what, index, value]),
            example Error::NonFiniteResult { what: "tau", index: 2, value: f64::INFINITY };
        "core.Interrupted": Error::Interrupted { during } => (Kind::Base, attrs![py; during]),
            example Error::Interrupted { during: "gait planning" };
        "core.Serde": Error::Serde { reason } => (Kind::Serde, attrs![py; reason]),
            example Error::Serde { reason: "expected a number at line 1".into() };
    }
}

error_table! {
    /// The row of a simulator error: its exception class and attributes (a core error inside: the core's).
    fn sim_row, const SIM_ROWS, fn sim_examples(py, e: &SimError) {
        "sim.InvalidParameter": SimError::InvalidParameter { name, value, reason } =>
            (Kind::InvalidParameter, attrs![py; name, value, reason]),
            example SimError::InvalidParameter {
                name: "SimplestParams.gamma".into(),
                value: 0.5,
                reason: "must be in (-0.2, 0.2)",
            };
        "sim.NonFinite": SimError::NonFinite { what, index, value } =>
            (Kind::NonFinite, attrs![py; what, index, value]),
            example SimError::NonFinite { what: "x0", index: 1, value: f64::NAN };
        "sim.StepSizeTooSmall": SimError::StepSizeTooSmall { t, h: _ } =>
            (Kind::Integration, attrs![py; t]),
            example SimError::StepSizeTooSmall { t: 0.25, h: 1e-14 };
        "sim.MaxSteps": SimError::MaxSteps { t, max_steps: _ } => (Kind::Integration, attrs![py; t]),
            example SimError::MaxSteps { max_steps: 1000, t: 0.5 };
        "sim.TooManyEvents": SimError::TooManyEvents { t, max_events: _ } =>
            (Kind::Integration, attrs![py; t]),
            example SimError::TooManyEvents { max_events: 8, t: 0.75 };
        "sim.NotConverged": SimError::NotConverged { iterations, residual, what: _ } =>
            (Kind::NotConverged, attrs![py; iterations, residual]),
            example SimError::NotConverged { what: "fixed point", iterations: 20, residual: 0.01 };
        "sim.Singular": SimError::Singular { what } => (Kind::Singular, attrs![py; what]),
            example SimError::Singular { what: "Newton step" };
        "sim.Fell": SimError::Fell { during, kind } => (Kind::Fell, attrs![py; during, kind]),
            example SimError::Fell {
                during: "stride",
                kind: bipedyn_sim::stride::FallKind::NoHeelStrike,
            };
        "sim.Interrupted": SimError::Interrupted { t } => (Kind::Base, attrs![py; t]),
            example SimError::Interrupted { t: 2.0 };
        "sim.TooLarge": SimError::TooLarge { what, requested, limit } =>
            (Kind::TooLarge, attrs![py; what, requested, limit]),
            example SimError::TooLarge { what: "recorded samples", requested: 1 << 40, limit: None };
        "sim.Core": SimError::Core(c) => core_row(py, c).1,
            example SimError::Core(Error::UnknownName { kind: "joint", name: "tail".into() });
    }
}

error_table! {
    /// The row of a bipedyn-control error: its exception class and attributes (a core error inside: the
    /// core's). One row per variant, alphabetical.
    fn control_row, const CONTROL_ROWS, fn control_examples(py, e: &ControlError) {
        "control.Core": ControlError::Core(c) => core_row(py, c).1,
            example ControlError::Core(Error::SizeMismatch { what: "angles", expected: 11, got: 10 });
        "control.InvalidLog": ControlError::InvalidLog { log, field, index, reason } =>
            (Kind::InvalidLog, attrs![py; log, field, index, reason]),
            example ControlError::InvalidLog {
                log: 1,
                field: "time",
                index: 40,
                reason: "not after the previous time (times must increase)",
            };
        "control.InvalidParameter": ControlError::InvalidParameter { name, value, reason } =>
            (Kind::InvalidParameter, attrs![py; name, value, reason]),
            example ControlError::InvalidParameter {
                name: "ServoParams.kp".into(),
                value: -1.0,
                reason: "must be finite and > 0",
            };
        "control.Unidentifiable": ControlError::Unidentifiable { parameters, reason } =>
            (Kind::Unidentifiable, attrs![py; parameters, reason]),
            example ControlError::Unidentifiable {
                parameters: "no_load_speed, viscous".into(),
                reason: "a combination of them leaves the response unchanged",
            };
    }
}

/// Converts a bipedyn-control error into its Python exception (class per variant, fields as attributes).
pub fn control_error(e: &ControlError) -> PyErr {
    Python::attach(|py| {
        let (_, (kind, attrs)) = control_row(py, e);
        make(py, kind, &e.to_string(), &attrs)
    })
}

/// Converts a core error into its Python exception (class per variant, fields as attributes).
pub fn core_error(e: &Error) -> PyErr {
    Python::attach(|py| {
        let (_, (kind, attrs)) = core_row(py, e);
        make(py, kind, &e.to_string(), &attrs)
    })
}

/// Converts a simulator error into its Python exception (class per variant, fields as attributes).
pub fn sim_error(e: &SimError) -> PyErr {
    Python::attach(|py| {
        let (_, (kind, attrs)) = sim_row(py, e);
        make(py, kind, &e.to_string(), &attrs)
    })
}

/// `SerdeError` (the core's `Error::Serde`: message `serialisation: {e}`, attribute `reason`) for a parser's
/// error.
pub fn serde_error(e: impl std::fmt::Display) -> PyErr {
    core_error(&Error::Serde {
        reason: e.to_string(),
    })
}

/// `?`-friendly conversion of core and simulator results.
pub trait IntoPy<T> {
    /// Maps the error to its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for bipedyn_core::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| core_error(&e))
    }
}

impl<T> IntoPy<T> for bipedyn_sim::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| sim_error(&e))
    }
}

impl<T> IntoPy<T> for bipedyn_control::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(|e| control_error(&e))
    }
}

/// The walker bindings' name of [`IntoPy`] (one trait for both crates' results).
pub use self::IntoPy as SimPy;

/// The rows of the error tables (core, simulator, control), in order: a hidden test hook.
pub fn example_rows() -> Vec<&'static str> {
    CORE_ROWS
        .iter()
        .chain(SIM_ROWS)
        .chain(CONTROL_ROWS)
        .copied()
        .collect()
}

/// Raises the example of the table row `row` through the same mapping as every binding (a hidden test hook);
/// an example that lands in another row than its own is reported as such.
pub fn raise_example(row: &str) -> PyResult<()> {
    Python::attach(|py| {
        let core = CORE_ROWS.iter().position(|r| *r == row);
        let sim = SIM_ROWS.iter().position(|r| *r == row);
        let control = CONTROL_ROWS.iter().position(|r| *r == row);
        let (hit, e) = match (core, sim, control) {
            (Some(i), _, _) => {
                let e = core_examples().swap_remove(i);
                (core_row(py, &e).0, core_error(&e))
            }
            (None, Some(i), _) => {
                let e = sim_examples().swap_remove(i);
                (sim_row(py, &e).0, sim_error(&e))
            }
            (None, None, Some(i)) => {
                let e = control_examples().swap_remove(i);
                (control_row(py, &e).0, control_error(&e))
            }
            (None, None, None) => {
                return Err(err(Kind::ArgumentValue, format!("no error row {row:?}")))
            }
        };
        if hit == row {
            Err(e)
        } else {
            Err(err(
                Kind::Base,
                format!("the example of row {row} lands in row {hit}"),
            ))
        }
    })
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
