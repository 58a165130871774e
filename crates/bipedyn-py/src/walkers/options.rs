//! `StrideOptions`: the integration options of a walker, and the names of the methods (bipedyn-sim's).

use bipedyn_sim::ode::Method;
use bipedyn_sim::stride::StrideOptions;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use super::SimPy;
use crate::errors::{choice_error, guard};

/// Integration options of every stride and simulation of a walker: ``method`` (``"dop853"`` default,
/// ``"dopri5"``, or ``"rk4"`` with its fixed step ``h``), tolerances ``rtol``, ``atol``, the event-time
/// tolerance ``event_tol`` and ``t_max``, the longest step (no heel strike by then is a fall).
#[pyclass(frozen, name = "StrideOptions", module = "bipedyn._native")]
#[derive(Clone, Copy)]
pub struct PyStrideOptions(pub StrideOptions);

impl PyStrideOptions {
    /// The constructor's keyword arguments that rebuild these options.
    fn kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let o = &self.0;
        let d = PyDict::new(py);
        d.set_item("method", o.ode.method.as_str())?;
        d.set_item("rtol", o.ode.rtol)?;
        d.set_item("atol", o.ode.atol)?;
        if let Method::Rk4 { h } = o.ode.method {
            d.set_item("h", h)?;
        }
        d.set_item("t_max", o.t_max)?;
        d.set_item("event_tol", o.events.time_tol)?;
        d.set_item("max_steps", o.ode.max_steps)?;
        Ok(d)
    }
}

#[pymethods]
impl PyStrideOptions {
    #[new]
    #[pyo3(signature = (*, method=String::from("dop853"), rtol=1e-10, atol=1e-10, h=None, t_max=20.0, event_tol=1e-12, max_steps=100000))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] method: String,
        #[pyo3(from_py_with = crate::errors::arg)] rtol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] atol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] h: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] t_max: f64,
        #[pyo3(from_py_with = crate::errors::arg)] event_tol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] max_steps: usize,
    ) -> PyResult<Self> {
        guard(|| {
            let mut o = StrideOptions::default();
            o.ode.method = Method::from_name(&method, h).map_err(|e| choice_error("method", &e))?;
            o.ode.rtol = rtol;
            o.ode.atol = atol;
            o.ode.max_steps = max_steps;
            o.events.time_tol = event_tol;
            o.t_max = t_max;
            o.validate().py()?;
            Ok(Self(o))
        })
    }
    /// ``"dop853"``, ``"dopri5"`` or ``"rk4"``.
    #[getter]
    fn method(&self) -> &'static str {
        self.0.ode.method.as_str()
    }
    /// Relative tolerance.
    #[getter]
    fn rtol(&self) -> f64 {
        self.0.ode.rtol
    }
    /// Absolute tolerance.
    #[getter]
    fn atol(&self) -> f64 {
        self.0.ode.atol
    }
    /// Longest step (time units of the model).
    #[getter]
    fn t_max(&self) -> f64 {
        self.0.t_max
    }
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let kw = slf.get().kwargs(slf.py())?;
        crate::fields::reduce(slf.as_any(), &kw)
    }
    fn __repr__(&self) -> String {
        let h = match self.0.ode.method {
            Method::Rk4 { h } => format!(", h={h:?}"),
            _ => String::new(),
        };
        format!(
            "StrideOptions(method='{}', rtol={:?}, atol={:?}{h}, t_max={:?}, event_tol={:?}, max_steps={})",
            self.method(),
            self.0.ode.rtol,
            self.0.ode.atol,
            self.0.t_max,
            self.0.events.time_tol,
            self.0.ode.max_steps
        )
    }
}
