//! Inverse kinematics bindings: the numeric solver for any frame of any model (`Model.ik`, result `IkResult`)
//! and the closed-form biped11 leg solution (`LegIk`, results `LegSolution`).

use bipedyn_core::names::Named as _;
use std::sync::Arc;

use bipedyn_core::algorithm::ik::LegIkSolutions;
use bipedyn_core::math::Vector3;
use bipedyn_core::{IkOptions, IkTarget, IkWorkspace, LegIk, LegSide, LegSolution, Model};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, arr1, pose, vec_n};
use crate::errors::{guard, size_mismatch, IntoPy};
use crate::model::PyModel;

/// The outcome of `Model.ik`: ``q`` (nq,) — the solution if ``converged``, else the best iterate —,
/// ``status`` (``"converged"``, ``"stalled"``: the error stopped decreasing above the tolerance, target out
/// of reach or a local minimum; ``"max_iterations"``), ``residual`` (weighted), ``position_error`` (m),
/// ``orientation_error`` (rad), ``iterations`` and ``restarts``. Non-convergence is a result, not an error:
/// `require_converged()` raises `NotConverged`.
#[pyclass(frozen, get_all, name = "IkResult", module = "bipedyn._native")]
pub struct PyIkResult {
    /// The configuration found, shape (nq,).
    q: Py<PyArray1<f64>>,
    /// True when the residual is within the tolerance.
    converged: bool,
    /// Why the solver stopped.
    status: &'static str,
    /// What stopped the solver, in words (core's `IkStatus::stopped_by`).
    stopped_by: &'static str,
    /// Weighted residual √(eᵀ W e).
    residual: f64,
    /// Position error (m).
    position_error: f64,
    /// Orientation error (rad; 0 for a position target).
    orientation_error: f64,
    /// Iterations used, over all restarts.
    iterations: usize,
    /// Restarts used.
    restarts: usize,
}

#[pymethods]
impl PyIkResult {
    /// ``self`` if converged, else raises `NotConverged` (with ``iterations`` and ``residual``).
    fn require_converged(slf: Py<Self>, py: Python<'_>) -> PyResult<Py<Self>> {
        let r = slf.get();
        if r.converged {
            Ok(slf)
        } else {
            let _ = py;
            Err(crate::errors::core_error(
                &bipedyn_core::Error::NotConverged {
                    iterations: r.iterations,
                    residual: r.residual,
                    stopped_by: r.stopped_by,
                },
            ))
        }
    }
    fn __repr__(&self) -> String {
        format!(
            "IkResult(status='{}', residual={:.3e}, position_error={:.3e}, orientation_error={:.3e}, iterations={}, restarts={})",
            self.status, self.residual, self.position_error, self.orientation_error, self.iterations, self.restarts
        )
    }
}

fn target_from(ob: &Bound<'_, PyAny>) -> PyResult<IkTarget> {
    let a = convert::float_array(ob, "target")?;
    let shape = a.as_array().shape().to_vec();
    drop(a);
    match shape.as_slice() {
        [3] => Ok(IkTarget::Position(Vector3::from(convert::vec3(
            ob, "target",
        )?))),
        [4, 4] => Ok(IkTarget::Pose(convert::se3_from(ob, "target")?)),
        _ => Err(size_mismatch(
            "target",
            "a position of shape (3,) or a pose of shape (4, 4)",
            &format!("shape {}", convert::shape_str(&shape)),
        )),
    }
}

#[pymethods]
impl PyModel {
    /// Inverse kinematics of one frame by Levenberg–Marquardt (Sugihara 2011) with joint limits.
    ///
    /// Parameters
    /// ----------
    /// frame : str or int
    ///     The frame that must reach the target.
    /// target : array_like
    ///     A pose of shape (4, 4) (6 equations) or a position of shape (3,) (orientation free), root frame.
    /// q0 : array_like, shape (nq,), optional
    ///     Seed (default `neutral` moved inside the joint limits: a coordinate whose 0 is outside its range
    ///     starts at the middle of the range).
    /// tolerance, max_iterations, damping, position_weight, orientation_weight, max_step, respect_limits,
    /// max_restarts, restart_seed
    ///     Solver options (validated; see ``IkOptions`` in the Rust docs). Defaults: 1e-10, 200, 1e-6, 1, 1,
    ///     0.5, True, 10, 0. ``max_iterations`` is one budget shared by the first descent and all
    ///     ``max_restarts`` restarts: raising ``max_restarts`` alone gives the restarts nothing to spend, so
    ///     raise both (issue 20 reports Robotics Toolbox's UR5: 86 of 100 random poses converge whether
    ///     ``max_restarts`` is raised or not, 100 of 100 when both are).
    ///
    /// Returns an `IkResult` (non-convergence is not an error; call ``require_converged()``).
    #[pyo3(signature = (frame, target, q0=None, **options))]
    #[pyo3(
        text_signature = "($self, frame, target, q0=None, *, tolerance=1e-10, max_iterations=200, damping=1e-06, position_weight=1.0, orientation_weight=1.0, max_step=0.5, respect_limits=True, max_restarts=10, restart_seed=0)"
    )]
    fn ik(
        &self,
        py: Python<'_>,
        frame: &Bound<'_, PyAny>,
        target: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyAny>>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<PyIkResult> {
        guard(|| {
            let f = self.frame_index(frame)?;
            let t = target_from(target)?;
            let q0 = match q0 {
                Some(q) => self.q(q)?,
                None => self.model.neutral_within_limits(),
            };
            let opts = crate::fields::merge("ik", &IkOptions::default(), options)?;
            let mut ws = IkWorkspace::new(&self.model);
            let mut d = self.data();
            let r =
                bipedyn_core::inverse_kinematics(&self.model, &mut d, &mut ws, f, &t, &q0, &opts)
                    .py()?;
            Ok(PyIkResult {
                q: arr1(py, r.q).unbind(),
                converged: r.converged,
                status: r.status.as_str(),
                stopped_by: r.status.stopped_by(),
                residual: r.residual,
                position_error: r.position_error,
                orientation_error: r.orientation_error,
                iterations: r.iterations,
                restarts: r.restarts,
            })
        })
    }
}

/// One solution branch of the closed-form leg IK: ``q`` (5,) in chain order (hip roll, hip pitch, knee,
/// ankle pitch, ankle roll), ``within_limits``, ``out_of_limits`` (5 bools), ``position_error`` (m) and
/// ``orientation_error`` (rad) of the closed-form forward kinematics against the target.
#[pyclass(frozen, name = "LegSolution", module = "bipedyn._native")]
#[derive(Clone)]
pub struct PyLegSolution(pub LegSolution);

#[pymethods]
impl PyLegSolution {
    /// Joint angles (rad), shape (5,): hip roll, hip pitch, knee, ankle pitch, ankle roll.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.0.q)
    }
    /// True if every angle is inside its joint's range.
    #[getter]
    fn within_limits(&self) -> bool {
        self.0.within_limits
    }
    /// For each of the five joints, True if outside its range.
    #[getter]
    fn out_of_limits(&self) -> Vec<bool> {
        self.0.out_of_limits.to_vec()
    }
    /// Position error of the reached sole (m).
    #[getter]
    fn position_error(&self) -> f64 {
        self.0.position_error
    }
    /// Orientation (or normal) error of the reached sole (rad).
    #[getter]
    fn orientation_error(&self) -> f64 {
        self.0.orientation_error
    }
    fn __repr__(&self) -> String {
        let q = self.0.q;
        format!(
            "LegSolution(q=[{:.6}, {:.6}, {:.6}, {:.6}, {:.6}], within_limits={}, position_error={:.2e})",
            q[0],
            q[1],
            q[2],
            q[3],
            q[4],
            if self.0.within_limits { "True" } else { "False" },
            self.0.position_error
        )
    }
}

/// The closed-form inverse kinematics of one leg of a biped11 model (``side="left"`` or ``"right"``).
///
/// ``solve(waist, target)`` gives every branch (up to 4) reaching a sole pose (4, 4) in the torso frame at
/// waist angle ``waist``; ``solve_normal(waist, position, normal)`` leaves the foot yaw free (up to 8
/// branches). Raises `Unreachable` (naming why) for targets out of reach, `Singular` where branches are not
/// determined. ``write_q(q, waist, solution)`` puts a solution into a full configuration.
#[pyclass(frozen, name = "LegIk", module = "bipedyn._native")]
pub struct PyLegIk {
    ik: LegIk,
    model: Arc<Model>,
}

fn solutions(s: &LegIkSolutions) -> Vec<PyLegSolution> {
    s.iter().map(|x| PyLegSolution(*x)).collect()
}

fn leg_q(ob: &Bound<'_, PyAny>) -> PyResult<[f64; 5]> {
    let v = vec_n(ob, "leg q", 5)?;
    Ok([v[0], v[1], v[2], v[3], v[4]])
}

#[pymethods]
impl PyLegIk {
    #[new]
    #[pyo3(signature = (model, side))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] model: PyRef<'_, PyModel>,
        #[pyo3(from_py_with = crate::errors::arg)] side: pyo3::pybacked::PyBackedStr,
    ) -> PyResult<Self> {
        let side: &str = &side;
        guard(|| {
            let side: LegSide = crate::errors::named("side", side)?;
            Ok(Self {
                ik: LegIk::new(&model.model, side).py()?,
                model: Arc::clone(&model.model),
            })
        })
    }

    /// ``"left"`` or ``"right"``.
    #[getter]
    fn side(&self) -> &'static str {
        self.ik.side().as_str()
    }
    /// Thigh length (m).
    #[getter]
    fn thigh(&self) -> f64 {
        self.ik.thigh()
    }
    /// Shank length (m).
    #[getter]
    fn shank(&self) -> f64 {
        self.ik.shank()
    }
    /// Ankle height above the sole (m).
    #[getter]
    fn ankle_height(&self) -> f64 {
        self.ik.ankle_height()
    }
    /// Hip centre in the torso frame at waist angle 0, shape (3,).
    #[getter]
    fn hip_centre<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.ik.hip_centre().as_slice())
    }
    /// Indices in q of the five leg joints.
    #[getter]
    fn q_indices(&self) -> Vec<usize> {
        self.ik.q_indices().to_vec()
    }

    /// Every solution branch for the sole pose ``target`` (4, 4) at waist angle ``waist`` (rad).
    fn solve(
        &self,
        #[pyo3(from_py_with = crate::errors::arg)] waist: f64,
        target: &Bound<'_, PyAny>,
    ) -> PyResult<Vec<PyLegSolution>> {
        guard(|| {
            let t = convert::se3_from(target, "target")?;
            Ok(solutions(&self.ik.solve(waist, &t).py()?))
        })
    }

    /// Every solution branch for the sole ``position`` (3,) and unit sole ``normal`` (3,), torso frame.
    fn solve_normal(
        &self,
        #[pyo3(from_py_with = crate::errors::arg)] waist: f64,
        position: &Bound<'_, PyAny>,
        normal: &Bound<'_, PyAny>,
    ) -> PyResult<Vec<PyLegSolution>> {
        guard(|| {
            let p = Vector3::from(convert::vec3(position, "position")?);
            let n = Vector3::from(convert::vec3(normal, "normal")?);
            Ok(solutions(&self.ik.solve_normal(waist, &p, &n).py()?))
        })
    }

    /// Closed-form forward kinematics: the sole pose (4, 4) for waist angle ``waist`` and leg angles ``q``
    /// (5,) in chain order.
    fn forward<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = crate::errors::arg)] waist: f64,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let q = leg_q(q)?;
            Ok(pose(py, &self.ik.forward_checked(waist, &q).py()?))
        })
    }

    /// A copy of the full configuration ``q`` (nq,) with the waist set to ``waist`` and this leg's joints
    /// set to ``solution``.
    fn write_q<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] waist: f64,
        #[pyo3(from_py_with = crate::errors::arg)] solution: PyRef<'py, PyLegSolution>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let mut q = convert::vec1(q, "q")?;
            self.model.check_q(&q).py()?;
            self.ik.write_q(waist, &solution.0, &mut q).py()?;
            Ok(arr1(py, &q))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "LegIk(side='{}', thigh={}, shank={}, ankle_height={})",
            self.side(),
            self.ik.thigh(),
            self.ik.shank(),
            self.ik.ankle_height()
        )
    }
}
