//! The streaming gait planner's binding (`bipedyn.gait.StreamingPlanner`): the walk of biped11 one tick at a
//! time, steps queued while walking. Rust computes every number (`bipedyn_core::gait::stream`); this only
//! converts.

use bipedyn_core::gait::stream::{PlannerPhase, StreamError, StreamOptions, StreamingPlanner};
use bipedyn_core::gait::GaitSample;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::homogeneous;
use crate::errors::{guard, stream_error, IntoPy};
use crate::gait::PyWalkParams;

/// The streaming gait planner of biped11 (Kajita et al. 2003 preview control run online; see the Rust docs of
/// `bipedyn_core::gait::stream`). ``StreamingPlanner(params, *, queue_capacity=16, spline_window=12)``: the
/// biped and the walking parameters of a `WalkParams` (its ``steps`` and ``step_length`` are not used: the
/// footprints come from `push_step`). Standing at the batch planner's initial footprints; `take` returns
/// the next samples; the output runs ``lookahead`` seconds behind the planner's timeline, so a step must be
/// queued that long before its swing, or the walk closes (the feet side by side) instead.
#[pyclass(name = "StreamingPlanner", module = "bipedyn._native")]
pub struct PyStreamingPlanner {
    inner: StreamingPlanner,
}

fn run<T>(r: Result<T, StreamError>) -> PyResult<T> {
    r.map_err(|e| stream_error(&e))
}

/// The support phases in the order of their int8 codes (as ``WalkResult.support``).
fn support_code(s: bipedyn_core::gait::plan::Support) -> i8 {
    use bipedyn_core::gait::plan::Support;
    match s {
        Support::Double => 0,
        Support::Left => 1,
        Support::Right => 2,
    }
}

#[pymethods]
impl PyStreamingPlanner {
    #[new]
    #[pyo3(signature = (params, *, queue_capacity = 16, spline_window = 12))]
    fn py_new(
        #[pyo3(from_py_with = crate::errors::arg)] params: PyRef<'_, PyWalkParams>,
        #[pyo3(from_py_with = crate::errors::arg)] queue_capacity: usize,
        #[pyo3(from_py_with = crate::errors::arg)] spline_window: usize,
    ) -> PyResult<Self> {
        guard(|| {
            let options = StreamOptions {
                queue_capacity,
                spline_window,
            };
            let inner = StreamingPlanner::new(&params.biped, &params.params, &options).py()?;
            Ok(Self { inner })
        })
    }

    /// Queues the footprint of the next swing: the sole frame's position ``(x, y)`` on the floor (m, world);
    /// the feet alternate, the right one first after standing. Raises `NonFinite`, `TooLarge` (the queue is
    /// full), `BipedynError` (the walk is stopping), `InvalidParameter` (the feet would cross or overlap),
    /// `Unreachable` (too far for the legs).
    fn push_step(
        &mut self,
        #[pyo3(from_py_with = crate::errors::arg)] x: f64,
        #[pyo3(from_py_with = crate::errors::arg)] y: f64,
    ) -> PyResult<()> {
        guard(|| run(self.inner.push_step([x, y])))
    }

    /// Requests the end of the walk once the queued steps are walked (the feet brought side by side, the ZMP
    /// back between the ankles). Raises `BipedynError` when a stop was already requested, the walk is
    /// already closing, or there is nothing to stop.
    fn stop(&mut self) -> PyResult<()> {
        guard(|| run(self.inner.stop()))
    }

    /// Drops the queued steps whose swing has not begun; returns how many.
    fn clear_steps(&mut self) -> usize {
        self.inner.clear_steps()
    }

    /// The next ``n`` samples (``n`` ≥ 0) as a dict of arrays: ``t`` (n,), ``support`` (n,) int8 (0 double,
    /// 1 left, 2 right), ``q``, ``qd``, ``qdd`` (n, 11), ``torso``, ``left_sole``, ``right_sole`` (n, 4, 4),
    /// ``torso_velocity``, ``torso_acceleration`` (n, 3), ``zmp_ref`` (n, 2). A failure raises its error
    /// (`Unreachable`, `JointLimit`, …) and the planner stays faulted: every later call raises it again.
    fn take<'py>(
        &mut self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::errors::arg)] n: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let mut samples: Vec<GaitSample> = Vec::new();
            samples.try_reserve_exact(n).map_err(|_| {
                crate::errors::err(
                    crate::errors::Kind::TooLarge,
                    format!("cannot allocate {n} samples"),
                )
            })?;
            for i in 0..n {
                if i % 4096 == 4095 {
                    py.check_signals()?;
                }
                samples.push(run(self.inner.next())?);
            }
            let d = PyDict::new(py);
            let col = |f: fn(&GaitSample) -> f64| Array1::from_iter(samples.iter().map(f));
            d.set_item("t", col(|s| s.time).into_pyarray(py))?;
            d.set_item(
                "support",
                Array1::from_iter(samples.iter().map(|s| support_code(s.support))).into_pyarray(py),
            )?;
            let table = |k: usize, f: &dyn Fn(&GaitSample, usize) -> f64| {
                Array2::from_shape_fn((samples.len(), k), |(i, j)| f(&samples[i], j))
            };
            d.set_item("q", table(11, &|s, j| s.q[j]).into_pyarray(py))?;
            d.set_item("qd", table(11, &|s, j| s.qd[j]).into_pyarray(py))?;
            d.set_item("qdd", table(11, &|s, j| s.qdd[j]).into_pyarray(py))?;
            d.set_item(
                "torso_velocity",
                table(3, &|s, j| s.torso_velocity[j]).into_pyarray(py),
            )?;
            d.set_item(
                "torso_acceleration",
                table(3, &|s, j| s.torso_acceleration[j]).into_pyarray(py),
            )?;
            d.set_item(
                "zmp_ref",
                table(2, &|s, j| s.zmp_reference[j]).into_pyarray(py),
            )?;
            let poses = |f: fn(&GaitSample) -> &bipedyn_core::SE3| {
                Array3::from_shape_fn((samples.len(), 4, 4), |(i, r, c)| {
                    homogeneous(f(&samples[i]), r, c)
                })
            };
            d.set_item("torso", poses(|s| &s.torso).into_pyarray(py))?;
            d.set_item("left_sole", poses(|s| &s.left_sole).into_pyarray(py))?;
            d.set_item("right_sole", poses(|s| &s.right_sole).into_pyarray(py))?;
            Ok(d)
        })
    }

    /// The timeline's phase: ``"standing"``, ``"walking"`` or ``"closing"`` (it runs ``lookahead`` ahead of
    /// the samples).
    #[getter]
    fn phase(&self) -> &'static str {
        match self.inner.phase() {
            PlannerPhase::Standing => "standing",
            PlannerPhase::Walking => "walking",
            PlannerPhase::Closing => "closing",
        }
    }

    /// Steps queued and not begun.
    #[getter]
    fn queued_steps(&self) -> usize {
        self.inner.queued_steps()
    }

    /// The queue's capacity.
    #[getter]
    fn queue_capacity(&self) -> usize {
        self.inner.queue_capacity()
    }

    /// Whether a stop is pending.
    #[getter]
    fn stop_requested(&self) -> bool {
        self.inner.stop_requested()
    }

    /// Whether the last walk closed because the queue ran dry.
    #[getter]
    fn starved(&self) -> bool {
        self.inner.starved()
    }

    /// How far the timeline runs ahead of the samples (s).
    #[getter]
    fn lookahead(&self) -> f64 {
        self.inner.lookahead()
    }

    /// The sample period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// The counts of the work done so far: ``samples``, ``corrected``, ``fast_evaluations``,
    /// ``reference_evaluations``, ``fallbacks``, ``max_evaluations`` (CoM evaluations of one sample at most)
    /// and ``worst_com_error`` (m).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.stats();
        let d = PyDict::new(py);
        d.set_item("samples", s.samples)?;
        d.set_item("corrected", s.corrected)?;
        d.set_item("fast_evaluations", s.fast_evaluations)?;
        d.set_item("reference_evaluations", s.reference_evaluations)?;
        d.set_item("fallbacks", s.fallbacks)?;
        d.set_item("max_evaluations", s.max_evaluations)?;
        d.set_item("worst_com_error", s.worst_com_error)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "StreamingPlanner(phase={:?}, queued_steps={}, samples={})",
            self.phase(),
            self.inner.queued_steps(),
            self.inner.stats().samples
        )
    }
}
