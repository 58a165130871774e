//! The base class `Walker`: every method of every walking model, generic over the state size through
//! [`with_walker!`]. Inputs are converted here and checked by bipedyn-sim (finiteness with the index at
//! fault, `n ≥ 1`, step sizes, option ranges); long calls run with the GIL released ([`watched`]).

use std::sync::atomic::Ordering;

use bipedyn_sim::batch;
use bipedyn_sim::continuation::{
    bifurcation_diagram, continue_in_slope, ContinuationOptions, DiagramOptions,
};
use bipedyn_sim::drawing::{self, Geometry};
use bipedyn_sim::hybrid::Output;
use bipedyn_sim::interrupt::Interrupt;
use bipedyn_sim::math::SVec;
use bipedyn_sim::stride::{self, FixedPointOptions, JacobianMethod, StrideOptions, StrideOutcome};
use bipedyn_sim::walkers::Walker;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use super::options::PyStrideOptions;
use super::results::{
    batch_obj, branch_obj, complex_array, diagram_obj, gait_obj, sim_obj, smat, step_obj, svec,
    PyBranch, PyDiagram, PyGait, PySimulation, PyStep, PyStrideBatch, SimMeta,
};
use super::{sim_error, AnyWalker, PyHipPd, SimPy};
use crate::convert::{self, arr1, vec1};
use crate::errors::choice_error;
use crate::errors::{guard, size_mismatch};
use crate::fields::Kwargs;
use crate::watch::watched;

/// A walking model: a hybrid system whose section jumps are heel strikes (base class of `SimplestWalker`,
/// `CompassGait`, `Biped`, `RimlessWheel`; not constructed directly).
///
/// States are numpy arrays of shape (dim,) just after a heel strike (the Poincaré section), named by
/// ``state_names``. Conventions (bipedyn-sim): planar, in the slope frame; the stance angle (θ or q1) is the
/// angle of the stance leg from the slope normal, positive when the hip is behind the foot; the swing angle
/// (φ or q3) is the stance angle minus the swing-leg angle.
#[pyclass(subclass, frozen, name = "Walker", module = "bipedyn._native")]
pub struct PyWalker {
    pub(crate) w: AnyWalker,
    pub(crate) opts: StrideOptions,
    /// The Python class (for repr and the copies of `with_slope`, `with_options`).
    pub(crate) class: &'static str,
}

/// `opts` with the interrupt of a watched call.
fn with_interrupt(opts: &StrideOptions, interrupt: Interrupt) -> StrideOptions {
    let mut o = *opts;
    o.ode.interrupt = interrupt;
    o
}

/// What `simulate` records: every integrator step, or every `dt`.
fn output(dt: Option<f64>) -> Output {
    match dt {
        None => Output::Steps,
        Some(dt) => Output::Every(dt),
    }
}

fn jacobian(name: &str, h: f64) -> PyResult<JacobianMethod> {
    JacobianMethod::from_name(name, h).map_err(|e| choice_error("method", &e))
}

impl PyWalker {
    /// A state of the walker's size (its values are checked by bipedyn-sim).
    pub(crate) fn x<const N: usize>(&self, x: &Bound<'_, PyAny>, what: &str) -> PyResult<SVec<N>> {
        svec::<N>(&vec1(x, what)?, what)
    }

    /// Re-raises a Python exception from a callable controller in preference to the numerical failure it
    /// caused.
    fn check<T>(&self, r: bipedyn_sim::Result<T>) -> PyResult<T> {
        match r {
            Ok(v) => match self.w.python_error() {
                Some(e) => Err(e),
                None => Ok(v),
            },
            Err(e) => Err(self.w.python_error().unwrap_or_else(|| sim_error(&e))),
        }
    }

    /// [`PyWalker::check`] of a batch: `None` (interrupted) leaves the pending Python exception to `watched`.
    fn check_batch<T>(&self, r: PyResult<bipedyn_sim::Result<Option<T>>>) -> PyResult<T> {
        match self.check(r?)? {
            Some(v) => Ok(v),
            None => Err(sim_error(&bipedyn_sim::Error::Interrupted { t: f64::NAN })),
        }
    }

    pub(crate) fn new(
        w: AnyWalker,
        opts: Option<PyRef<'_, PyStrideOptions>>,
        class: &'static str,
    ) -> Self {
        Self {
            w,
            opts: opts.map(|o| o.0).unwrap_or_default(),
            class,
        }
    }

    /// The walker's parameters (fields of its bipedyn-sim parameter struct) as a dict.
    fn params_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        use crate::fields::to_dict;
        match &self.w {
            AnyWalker::Simplest(w) => to_dict(py, w.params()),
            AnyWalker::Compass(w) => to_dict(py, w.params()),
            AnyWalker::Passive(w) => to_dict(py, w.params()),
            AnyWalker::Powered(w) => to_dict(py, w.params()),
            AnyWalker::Callable(w) => to_dict(py, w.params()),
            AnyWalker::Rimless(w) => to_dict(py, w.params()),
        }
    }

    /// The `controller` keyword argument of a `Biped` (None for the other classes).
    fn controller<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        Ok(match &self.w {
            AnyWalker::Passive(_) => Some(py.None().into_bound(py)),
            AnyWalker::Powered(b) => Some(Bound::new(py, PyHipPd(*b.controller()))?.into_any()),
            AnyWalker::Callable(b) => Some(b.controller().f.bind(py).clone()),
            _ => None,
        })
    }

    /// The keyword arguments that rebuild the walker: the parameters, the controller of a `Biped`, the
    /// options.
    fn init_kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.params_dict(py)?;
        if let Some(c) = self.controller(py)? {
            d.set_item("controller", c)?;
        }
        d.set_item("options", Py::new(py, PyStrideOptions(self.opts))?)?;
        Ok(d)
    }

    fn meta(&self) -> SimMeta {
        with_walker!(&self.w, w, _N => SimMeta {
            state_names: w.state_names().iter().map(|s| s.to_string()).collect(),
            point_names: w.point_names(),
            radius: w.foot_radius(),
            gamma: w.slope(),
        })
    }
}

#[pymethods]
impl PyWalker {
    /// Short model name (``"simplest"``, ``"compass"``, ``"biped"``, ``"rimless"``).
    #[getter]
    fn name(&self) -> &'static str {
        with_walker!(&self.w, w, _N => w.name())
    }
    /// Names of the state components.
    #[getter]
    fn state_names(&self) -> Vec<&'static str> {
        with_walker!(&self.w, w, _N => w.state_names().to_vec())
    }
    /// Length of the state.
    #[getter]
    fn dim(&self) -> usize {
        self.w.dim()
    }
    /// Ground slope γ (rad).
    #[getter]
    fn gamma(&self) -> f64 {
        with_walker!(&self.w, w, _N => w.slope())
    }
    /// The integration options.
    #[getter]
    fn options(&self) -> PyStrideOptions {
        PyStrideOptions(self.opts)
    }
    /// Names of the drawing points of `Simulation.points` and `points`.
    #[getter]
    fn point_names(&self) -> Vec<String> {
        with_walker!(&self.w, w, _N => w.point_names())
    }
    /// Radius of the feet (0 for point feet).
    #[getter]
    fn foot_radius(&self) -> f64 {
        with_walker!(&self.w, w, _N => Geometry::foot_radius(w))
    }
    /// The parameters as a dict (keyword arguments of the constructor).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.params_dict(py)
    }

    /// A rough guess of the state just after heel strike on a period-one gait (a starting point for
    /// `fixed_point` and for ``scipy.optimize.fsolve``), shape (dim,).
    fn guess<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        with_walker!(&self.w, w, _N => arr1(py, w.guess().as_slice()))
    }

    /// Total mechanical energy in single stance at state ``x`` (None where the model does not define it).
    fn energy(&self, x: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                stride::energy_checked(w, &x).py()
            })
        })
    }

    /// The stride map: the state just after the next heel strike from the state ``x`` just after one, shape
    /// (dim,). Raises `Fell` if the walker falls. Usable as it is by scipy:
    /// ``scipy.optimize.fsolve(lambda x: w.stride(x) - x, x0)``.
    fn stride<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let s = self.check(stride::stride(w, &x, &self.opts))?.into_step("stride").py()?;
                Ok(arr1(py, s.x.as_slice()))
            })
        })
    }

    /// One stride with its details (a `Step`); a fall is a result here, not an exception.
    fn step(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<PyStep> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                Ok(step_obj(py, &self.check(stride::stride(w, &x, &self.opts))?))
            })
        })
    }

    /// ``n`` strides composed (the n-step map), shape (dim,). Raises `Fell` if the walker falls.
    fn stride_n<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let m = self.check(watched(py, None, |wt| stride::stride_n(w, &x, n, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                let s = m.last.into_step("stride_n").py()?;
                Ok(arr1(py, s.x.as_slice()))
            })
        })
    }

    /// Jacobian of the n-step stride map at ``x``, shape (dim, dim): central differences with perturbation
    /// ``h`` (the paper's method, default 1e-5), or ``method="variational"`` (variational equations with
    /// saltation matrices at the impacts; exact to the integration tolerance) or ``"auto"``.
    #[pyo3(signature = (x, h=1e-5, *, method=String::from("central"), n=1))]
    fn stride_jacobian<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] h: f64,
        #[pyo3(from_py_with = crate::errors::arg)] method: String,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let m = jacobian(&method, h)?;
                let j = self.check(watched(py, None, |wt| stride::stride_jacobian(w, &x, n, m, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                Ok(smat(py, &j))
            })
        })
    }

    /// Eigenvalues of the stride Jacobian at ``x`` (complex, by decreasing modulus), shape (dim,); ``h`` and
    /// ``method`` as in `stride_jacobian`. At a fixed point they decide stability (all |λ| < 1: stable).
    #[pyo3(signature = (x, h=1e-5, *, method=String::from("central"), n=1))]
    fn eigenvalues<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] h: f64,
        #[pyo3(from_py_with = crate::errors::arg)] method: String,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
    ) -> PyResult<Bound<'py, PyArray1<numpy::Complex64>>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let m = jacobian(&method, h)?;
                let j = self.check(watched(py, None, |wt| stride::stride_jacobian(w, &x, n, m, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                let ev = stride::eigenvalues(&j).py()?;
                Ok(complex_array(py, &ev))
            })
        })
    }

    /// A fixed point of the n-step stride map (a gait) by Newton's method with a line search, from
    /// ``guess`` (default `guess()`), then its stride Jacobian (``jacobian``: "auto", "central" (with
    /// ``h``) or "variational") and eigenvalues. Raises `NotConverged`, or `Fell` if the guess falls.
    #[pyo3(signature = (guess=None, **kwargs))]
    #[pyo3(
        text_signature = "($self, guess=None, *, period=1, tol=1e-11, max_iter=40, jacobian='auto', h=1e-05, margin=1e-06)"
    )]
    fn fixed_point(
        &self,
        py: Python<'_>,
        guess: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyGait> {
        guard(|| {
            let mut kw = Kwargs::new("fixed_point", kwargs);
            let period = kw.get("period", 1usize)?;
            let tol = kw.get("tol", 1e-11)?;
            let max_iter = kw.get("max_iter", 40usize)?;
            let jacobian = kw.get("jacobian", String::from("auto"))?;
            let h = kw.get("h", 1e-5)?;
            let margin = kw.get("margin", 1e-6)?;
            kw.finish()?;
            with_walker!(&self.w, w, N => {
                let x = match guess {
                    Some(g) => self.x::<N>(g, "guess")?,
                    None => w.guess(),
                };
                let fp = FixedPointOptions {
                    period,
                    tol,
                    max_iter,
                    jacobian: self::jacobian(&jacobian, h)?,
                    margin,
                    ..FixedPointOptions::default()
                };
                let g = self.check(watched(py, None, |wt| stride::fixed_point(w, &x, &fp, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                Ok(gait_obj(py, &g))
            })
        })
    }

    /// Follows the gait through ``x0`` (near a fixed point at the walker's slope) to slope ``gamma_end`` in
    /// ``points`` equal steps (secant predictor, Newton corrector), watching for period doubling, folds and
    /// Neimark–Sacker bifurcations (located by ``bisections`` bisection steps). ``progress=True`` shows a
    /// tqdm bar. Returns a `Branch`.
    #[pyo3(signature = (x0, gamma_end, points=51, **kwargs))]
    #[pyo3(
        text_signature = "($self, x0, gamma_end, points=51, *, period=1, tol=1e-11, jacobian='auto', bisections=30, progress=False)"
    )]
    fn continuation(
        &self,
        py: Python<'_>,
        x0: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma_end: f64,
        #[pyo3(from_py_with = crate::errors::arg)] points: usize,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyBranch> {
        guard(|| {
            let mut kw = Kwargs::new("continuation", kwargs);
            let period = kw.get("period", 1usize)?;
            let tol = kw.get("tol", 1e-11)?;
            let jacobian = kw.get("jacobian", String::from("auto"))?;
            let bisections = kw.get("bisections", 30usize)?;
            let progress = kw.get("progress", false)?;
            kw.finish()?;
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x0, "x0")?;
                let o = ContinuationOptions {
                    gamma_start: w.slope(),
                    gamma_end,
                    points,
                    fixed: FixedPointOptions { period, tol, jacobian: self::jacobian(&jacobian, 1e-5)?, ..FixedPointOptions::default() },
                    stride: self.opts,
                    bisections,
                };
                let branch = self.check(watched(py, progress.then_some((points, "continuation")), |wt| {
                    let o = ContinuationOptions { stride: with_interrupt(&o.stride, wt.interrupt), ..o };
                    continue_in_slope(w, &x, &o, &mut |i, _| wt.done.store(i, Ordering::Relaxed))
                })?)?;
                Ok(branch_obj(py, &branch))
            })
        })
    }

    /// A bifurcation diagram by long forward simulation: at each slope of ``gammas`` (visited in order, each
    /// from the previous attractor; the first from ``x0``, default `guess()`), ``transient`` strides are
    /// discarded and ``record`` recorded; the period is detected to ``period_tol``. ``progress=True`` shows a
    /// tqdm bar. Returns a `Diagram`.
    #[pyo3(signature = (gammas, x0=None, **kwargs))]
    #[pyo3(
        text_signature = "($self, gammas, x0=None, *, transient=300, record=64, period_tol=1e-06, max_period=32, progress=False)"
    )]
    fn bifurcation_diagram(
        &self,
        py: Python<'_>,
        gammas: &Bound<'_, PyAny>,
        x0: Option<&Bound<'_, PyAny>>,
        kwargs: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyDiagram> {
        guard(|| {
            let mut kw = Kwargs::new("bifurcation_diagram", kwargs);
            let transient = kw.get("transient", 300usize)?;
            let record = kw.get("record", 64usize)?;
            let period_tol = kw.get("period_tol", 1e-6)?;
            let max_period = kw.get("max_period", 32usize)?;
            let progress = kw.get("progress", false)?;
            kw.finish()?;
            with_walker!(&self.w, w, N => {
                let gs = vec1(gammas, "gammas")?;
                let o = DiagramOptions { gammas: gs, transient, record, period_tol, max_period, stride: self.opts };
                // The options first (the slopes' finiteness among them), then the default start.
                o.validate().py()?;
                let x = match x0 {
                    Some(g) => self.x::<N>(g, "x0")?,
                    None => match o.gammas.first() {
                        Some(g) => w.with_slope(*g).py()?.guess(),
                        None => return Err(size_mismatch("gammas", "at least one slope", "none")),
                    },
                };
                let n = o.gammas.len();
                let cols = self.check(watched(py, progress.then_some((n, "bifurcation diagram")), |wt| {
                    let o = DiagramOptions { stride: with_interrupt(&o.stride, wt.interrupt), ..o };
                    bifurcation_diagram(w, &x, &o, &mut |i, _| wt.done.store(i, Ordering::Relaxed))
                })?)?;
                Ok(diagram_obj(py, &cols, record))
            })
        })
    }

    /// Simulates ``steps`` strides from ``x0`` (just after a heel strike; default the fixed point from
    /// `guess()` is *not* computed: give one) and records the motion: with ``dt`` the state every ``dt``
    /// (plus both sides of every impact), otherwise at every integrator step. Returns a `Simulation`; a fall
    /// ends it early (``fall``, ``stop == "fell"``), it is not an exception.
    #[pyo3(signature = (x0, steps=10, *, dt=None))]
    fn simulate(
        &self,
        py: Python<'_>,
        x0: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] steps: usize,
        #[pyo3(from_py_with = crate::errors::arg)] dt: Option<f64>,
    ) -> PyResult<PySimulation> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x0, "x0")?;
                let d = self.check(watched(py, None, |wt| drawing::walk_drawn(w, &x, steps, output(dt), &with_interrupt(&self.opts, wt.interrupt)))?)?;
                sim_obj(py, d, &self.meta())
            })
        })
    }

    /// The drawing points (k, 2) of state ``x`` with the stance contact at arc position ``contact`` along the
    /// slope (world frame: x forward, y up; names in ``point_names``).
    #[pyo3(signature = (x, contact=0.0))]
    fn points<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] contact: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let p = drawing::points_checked(w, &x, contact).py()?;
                Ok(Array2::from_shape_fn((p.len(), 2), |(i, j)| p[i][j]).into_pyarray(py))
            })
        })
    }

    /// ``n`` strides from each row of ``X`` (N, dim), run in parallel on ``threads`` threads (default all
    /// cores) with the GIL released; ``progress=True`` shows a tqdm bar. Falls are per-row results (NaN rows,
    /// ``fell``). Returns a `StrideBatch`. Walkers with a Python controller run on one thread.
    #[pyo3(signature = (X, n=1, *, threads=None, progress=false))]
    #[allow(non_snake_case)]
    fn stride_batch(
        &self,
        py: Python<'_>,
        X: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
        #[pyo3(from_py_with = crate::errors::arg)] threads: Option<usize>,
        #[pyo3(from_py_with = crate::errors::arg)] progress: bool,
    ) -> PyResult<PyStrideBatch> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let (rows_n, _, data) = convert::mat2(X, "X", Some(N))?;
                let th = batch::threads_for(threads, rows_n, self.w.parallel()).py()?;
                let res = self.check_batch(watched(py, progress.then_some((rows_n, "strides")), |wt| {
                    let opts = with_interrupt(&self.opts, wt.interrupt);
                    batch::stride_batch::<_, N>(w, &data, n, th, &opts, wt.done)
                }))?;
                batch_obj(py, res)
            })
        })
    }

    /// `simulate` for each row of ``X`` (N, dim), in parallel with the GIL released (as `stride_batch`);
    /// returns a list of `Simulation`.
    #[pyo3(signature = (X, steps=10, *, dt=None, threads=None, progress=false))]
    #[allow(non_snake_case)]
    fn simulate_batch(
        &self,
        py: Python<'_>,
        X: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] steps: usize,
        #[pyo3(from_py_with = crate::errors::arg)] dt: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] threads: Option<usize>,
        #[pyo3(from_py_with = crate::errors::arg)] progress: bool,
    ) -> PyResult<Vec<PySimulation>> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let (rows_n, _, data) = convert::mat2(X, "X", Some(N))?;
                let th = batch::threads_for(threads, rows_n, self.w.parallel()).py()?;
                let res = self.check_batch(watched(py, progress.then_some((rows_n, "simulations")), |wt| {
                    let opts = with_interrupt(&self.opts, wt.interrupt);
                    batch::walk_batch::<_, N>(w, &data, steps, output(dt), th, &opts, wt.done)
                }))?;
                let meta = self.meta();
                res.into_iter().map(|r| sim_obj(py, r.py()?, &meta)).collect()
            })
        })
    }

    /// The same walker on slope ``gamma`` (validated).
    fn with_slope(
        slf: &Bound<'_, Self>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma: f64,
    ) -> PyResult<Py<PyAny>> {
        guard(|| {
            let me = slf.get();
            let base = PyWalker {
                w: me.w.with_slope(gamma)?,
                opts: me.opts,
                class: me.class,
            };
            super::classes::subclass_instance(slf.py(), base)
        })
    }

    /// A copy with other integration options (a `StrideOptions`).
    fn with_options(
        slf: &Bound<'_, Self>,
        #[pyo3(from_py_with = crate::errors::arg)] options: PyRef<'_, PyStrideOptions>,
    ) -> PyResult<Py<PyAny>> {
        let me = slf.get();
        let base = PyWalker {
            w: me.w.clone(),
            opts: options.0,
            class: me.class,
        };
        super::classes::subclass_instance(slf.py(), base)
    }

    /// A copy with some constructor keyword arguments changed (parameters, ``options``, and a `Biped`'s
    /// ``controller``), validated as by the constructor.
    #[pyo3(signature = (**kwargs))]
    fn replace(slf: &Bound<'_, Self>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyAny>> {
        guard(|| {
            let d = slf.get().init_kwargs(slf.py())?;
            if let Some(kw) = kwargs {
                d.update(kw.as_mapping())?;
            }
            Ok(slf.get_type().call((), Some(&d))?.unbind())
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let kw = slf.get().init_kwargs(slf.py())?;
        crate::fields::reduce(slf.as_any(), &kw)
    }

    /// Native timing hook for the benchmarks: runs the stride map ``n`` times from ``x`` in Rust and returns
    /// the mean seconds per stride (no Python in the loop).
    fn _native_stride_seconds(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
    ) -> PyResult<f64> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                let n = n.max(1);
                let opts = self.opts;
                // The inputs checked once, by the stride itself (the loop ignores its results).
                self.check(stride::stride(w, &x, &opts))?;
                let secs = py.detach(|| {
                    let start = std::time::Instant::now();
                    let mut acc = 0.0;
                    for _ in 0..n {
                        if let Ok(StrideOutcome::Step(s)) = stride::stride(w, &x, &opts) {
                            acc += s.x[0];
                        }
                    }
                    std::hint::black_box(acc);
                    start.elapsed().as_secs_f64() / n as f64
                });
                Ok(secs)
            })
        })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut args = with_walker!(&self.w, w, _N => crate::fields::repr_args(w.params()))?;
        if let Some(c) = self.controller(py)? {
            args.push(format!("controller={}", c.repr()?));
        }
        Ok(format!("{}({})", self.class, args.join(", ")))
    }
}
