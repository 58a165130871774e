//! The model classes: constructors of `Walker` whose keyword arguments are the fields of the bipedyn-sim
//! parameter structs, merged through serde ([`crate::fields::merge`]) and validated by bipedyn-sim.

use std::sync::{Arc, Mutex};

use bipedyn_sim::control::HipPd;
use bipedyn_sim::walkers::{
    Biped, BipedParams, CompassGait, CompassParams, RimlessParams, RimlessWheel, SimplestParams,
    SimplestWalker,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::options::PyStrideOptions;
use super::walker::PyWalker;
use super::{AnyWalker, PyControl, PyHipPd, SimPy};
use crate::convert::arr1;
use crate::errors::guard;
use crate::fields::merge;

/// An instance of the Python subclass that `base.class` names, wrapping `base`.
pub(crate) fn subclass_instance(py: Python<'_>, base: PyWalker) -> PyResult<Py<PyAny>> {
    let class = base.class;
    let init = PyClassInitializer::from(base);
    Ok(match class {
        "SimplestWalker" => Py::new(py, init.add_subclass(PySimplestWalker))?.into_any(),
        "CompassGait" => Py::new(py, init.add_subclass(PyCompassGait))?.into_any(),
        "Biped" => Py::new(py, init.add_subclass(PyBiped))?.into_any(),
        _ => Py::new(py, init.add_subclass(PyRimlessWheel))?.into_any(),
    })
}

/// The base of a model class `class` built by `make` from its parameters `P` (defaults `P::default()`, the
/// keyword arguments merged in).
fn base<P: serde::Serialize + serde::de::DeserializeOwned + Default>(
    class: &'static str,
    kwargs: Option<&Bound<'_, PyDict>>,
    options: Option<PyRef<'_, PyStrideOptions>>,
    make: impl FnOnce(P) -> PyResult<AnyWalker>,
) -> PyResult<PyWalker> {
    let w = make(merge(class, &P::default(), kwargs)?)?;
    Ok(PyWalker::new(w, options, class))
}

/// Garcia, Chatterjee, Ruina & Coleman's simplest walker (1998): a point mass at the hip, infinitesimal feet,
/// unit legs, time in units of √(l/g); state ``[theta, theta_dot, phi, phi_dot]``. Keyword arguments: the
/// fields of bipedyn-sim's `SimplestParams` (``gamma``, the slope in rad, default 0.009, the paper's);
/// ``options``: a `StrideOptions`.
#[pyclass(extends = PyWalker, frozen, name = "SimplestWalker", module = "bipedyn._native")]
pub struct PySimplestWalker;

#[pymethods]
impl PySimplestWalker {
    #[new]
    #[pyo3(signature = (*, options=None, **kwargs))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let b = base("SimplestWalker", kwargs, options, |p: SimplestParams| {
                Ok(AnyWalker::Simplest(SimplestWalker::new(p).py()?))
            })?;
            Ok(PyClassInitializer::from(b).add_subclass(Self))
        })
    }
}

/// Goswami, Thuilot & Espiau's compass gait (1998): hip mass ``m_h``, leg masses ``m`` at ``a`` from the foot
/// and ``b`` from the hip, gravity ``g``, slope ``gamma``, scuffing allowance ``scuff_angle`` (the fields of
/// bipedyn-sim's `CompassParams`); state ``[q1, u1, q3, u3]``. Defaults: their nominal walker (10, 5, 0.5,
/// 0.5, 9.81, 3°).
#[pyclass(extends = PyWalker, frozen, name = "CompassGait", module = "bipedyn._native")]
pub struct PyCompassGait;

#[pymethods]
impl PyCompassGait {
    #[new]
    #[pyo3(signature = (*, options=None, **kwargs))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let b = base("CompassGait", kwargs, options, |p: CompassParams| {
                Ok(AnyWalker::Compass(CompassGait::new(p).py()?))
            })?;
            Ok(PyClassInitializer::from(b).add_subclass(Self))
        })
    }
}

/// The paper's general planar biped (section VI, after the Cornell "simpler walking model" program): hip mass
/// ``M``; legs of mass ``m``, inertia ``I`` about their centre of mass, length ``l``, centre of mass ``c`` from
/// the hip along the leg and ``w`` forward of it; round feet of radius ``r`` whose centre is ``d`` beyond the
/// ankle; gravity ``g``; slope ``gamma``; scuffing allowance ``scuff_angle`` (the fields of bipedyn-sim's
/// `BipedParams`); knees locked. State ``[q1, u1, q3, u3]``. Defaults: the paper's slope case (M = 1000,
/// m = 1, I = 0, l = 1, w = 0, c = 1, r = 0, d = 0, g = 1, γ = 0.009).
///
/// ``controller``: None (passive), a `HipPD`, or a Python callable ``f(t, x) -> hip torque`` (slower: the
/// GIL is taken at every evaluation). `Biped.paper_flat_ground()` is the paper's powered flat-ground walker.
#[pyclass(extends = PyWalker, frozen, name = "Biped", module = "bipedyn._native")]
pub struct PyBiped;

#[pymethods]
impl PyBiped {
    #[new]
    #[pyo3(signature = (*, controller=None, options=None, **kwargs))]
    fn new(
        controller: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let b = base("Biped", kwargs, options, |p: BipedParams| {
                Ok(match controller {
                    None => AnyWalker::Passive(Biped::passive(p).py()?),
                    Some(c) if c.is_none() => AnyWalker::Passive(Biped::passive(p).py()?),
                    Some(c) => {
                        if let Ok(pd) = c.cast::<PyHipPd>() {
                            AnyWalker::Powered(Biped::new(p, pd.get().0).py()?)
                        } else if c.is_callable() {
                            let ctl = PyControl {
                                f: Arc::new(c.clone().unbind()),
                                error: Arc::new(Mutex::new(None)),
                            };
                            AnyWalker::Callable(Biped::new(p, ctl).py()?)
                        } else {
                            return Err(crate::errors::type_error(
                                "controller must be None, a HipPD or a callable f(t, x) -> torque",
                            ));
                        }
                    }
                })
            })?;
            Ok(PyClassInitializer::from(b).add_subclass(Self))
        })
    }

    /// The paper's slope walker (section VI.C): M = 1000, m = 1, I = 0, l = 1, w = 0, c = 1, r = 0, d = 0,
    /// g = 1, γ = 0.009, passive.
    #[staticmethod]
    #[pyo3(signature = (*, options=None))]
    fn paper_slope(
        py: Python<'_>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<Py<PyAny>> {
        let kw = PyDict::new(py);
        if let Some(o) = options {
            kw.set_item("options", Py::new(py, PyStrideOptions(o.0))?)?;
        }
        Ok(py.get_type::<PyBiped>().call((), Some(&kw))?.unbind())
    }

    /// The paper's flat-ground powered walker (section VI.D): M = 1, m = 0.5, I = 0.02, l = 1, w = 0,
    /// c = 0.5, r = 0.2, d = 0, g = 1, γ = 0, with the hip PD state machine ``controller`` (default
    /// ``HipPD()``).
    #[staticmethod]
    #[pyo3(signature = (*, controller=None, options=None))]
    fn paper_flat_ground(
        py: Python<'_>,
        controller: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<Py<PyAny>> {
        let kw = crate::fields::to_dict(py, &BipedParams::flat_ground())?;
        match controller {
            Some(c) => kw.set_item("controller", c)?,
            None => kw.set_item("controller", Py::new(py, PyHipPd(HipPd::default()))?)?,
        }
        if let Some(o) = options {
            kw.set_item("options", Py::new(py, PyStrideOptions(o.0))?)?;
        }
        Ok(py.get_type::<PyBiped>().call((), Some(&kw))?.unbind())
    }

    /// Height of the swing foot's lowest point above the ground at state ``x``.
    fn foot_height(slf: PyRef<'_, Self>, x: &Bound<'_, PyAny>) -> PyResult<f64> {
        let base = slf.as_super();
        guard(|| {
            let xs = base.x::<4>(x, "x")?;
            Ok(match &base.w {
                AnyWalker::Passive(b) => b.foot_height(&xs),
                AnyWalker::Powered(b) => b.foot_height(&xs),
                AnyWalker::Callable(b) => b.foot_height(&xs),
                _ => f64::NAN,
            })
        })
    }
}

/// The rimless wheel (McGeer 1990; Coleman, Chatterjee & Ruina 1997): ``spokes`` massless spokes of length
/// ``l`` around a point mass, gravity ``g``, slope ``gamma`` (the fields of bipedyn-sim's `RimlessParams`);
/// state ``[theta, theta_dot]``. Defaults (those of the Rust `RimlessParams::default()`, as for every walker
/// here): 10 spokes, l = g = 1, γ = 0.08. `fixed_point_closed_form()` gives the exact gait for checking.
#[pyclass(extends = PyWalker, frozen, name = "RimlessWheel", module = "bipedyn._native")]
pub struct PyRimlessWheel;

#[pymethods]
impl PyRimlessWheel {
    #[new]
    #[pyo3(signature = (*, options=None, **kwargs))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let b = base("RimlessWheel", kwargs, options, |p: RimlessParams| {
                Ok(AnyWalker::Rimless(RimlessWheel::new(p).py()?))
            })?;
            Ok(PyClassInitializer::from(b).add_subclass(Self))
        })
    }

    /// The closed-form gait: ``(x*, eigenvalue)`` with x* of shape (2,) and the nonzero stride-map
    /// eigenvalue cos²(2α).
    fn fixed_point_closed_form<'py>(
        slf: PyRef<'py, Self>,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
        let base = slf.as_super();
        match &base.w {
            AnyWalker::Rimless(r) => {
                let (x, e) = r.fixed_point_closed_form().py()?;
                Ok((arr1(py, x.as_slice()), e))
            }
            _ => Err(crate::errors::err(
                crate::errors::Kind::Base,
                "not a rimless wheel",
            )),
        }
    }
}
