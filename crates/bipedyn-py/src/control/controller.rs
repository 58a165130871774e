//! The walking controller (`bipedyn_control::controller`) for Python: thin — arguments converted, the
//! controller's own `tick`, the output copied into numpy arrays.

use bipedyn_control::controller::{
    ControllerOptions, LimitPolicy, Quantity, State, TickInput, TickOutput, WalkingController,
};
use bipedyn_core::gait::dynamics::plan;
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::model::biped11::JOINT_NAMES;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::vec_n;
use crate::errors::{guard, IntoPy};
use crate::fields::Kwargs;
use crate::gait::PyWalkParams;
use crate::params::PyBiped11Params;

/// The commands of one tick (`WalkingController.tick`): arrays of the 11 joints in biped11 `q` order.
#[pyclass(frozen, get_all, name = "ControllerOutput", module = "bipedyn._native")]
pub struct PyControllerOutput {
    /// The tick's time (s).
    time: f64,
    /// ``"standing"``, ``"walking"``, ``"stopping"``, ``"hold"`` or ``"fault"``.
    state: &'static str,
    /// The fault's kind when ``state == "fault"`` (``"tracking_error"``, ``"non_finite"`` …), else None.
    fault: Option<&'static str>,
    /// The fault with its fields (its Rust form), else None.
    fault_detail: Option<String>,
    /// The walk time of the reference (s).
    walk_time: f64,
    /// The support of the reference: ``"double"``, ``"left"`` or ``"right"``.
    support: &'static str,
    /// Position targets (rad).
    position: Py<PyArray1<f64>>,
    /// Velocity targets (rad/s).
    velocity: Py<PyArray1<f64>>,
    /// Feedforward torques (N·m).
    torque: Py<PyArray1<f64>>,
    /// Measured minus reference position (rad).
    tracking_error: Py<PyArray1<f64>>,
    /// Joints whose position target was clamped into its range (bit k for joint k).
    clamped_position: u16,
    /// Joints whose velocity target was clamped to its limit.
    clamped_velocity: u16,
    /// Joints whose torque was clamped to its limit.
    clamped_torque: u16,
    /// Consecutive ticks without positions so far.
    missing_ticks: u32,
}

#[pymethods]
impl PyControllerOutput {
    fn __repr__(&self) -> String {
        format!(
            "ControllerOutput(time={}, state={:?}, walk_time={}, support={:?})",
            self.time, self.state, self.walk_time, self.support
        )
    }
}

fn output(py: Python<'_>, o: &TickOutput) -> PyControllerOutput {
    let (fault, fault_detail) = match o.state {
        State::Fault(f) => (Some(f.name()), Some(format!("{f:?}"))),
        _ => (None, None),
    };
    let arr = |x: &[f64; NQ]| PyArray1::from_slice(py, x).unbind();
    PyControllerOutput {
        time: o.time,
        state: o.state.name(),
        fault,
        fault_detail,
        walk_time: o.walk_time,
        support: bipedyn_core::names::Named::as_str(o.support),
        position: arr(&o.position),
        velocity: arr(&o.velocity),
        torque: arr(&o.torque),
        tracking_error: arr(&o.tracking_error),
        clamped_position: o.clamped_position,
        clamped_velocity: o.clamped_velocity,
        clamped_torque: o.clamped_torque,
        missing_ticks: o.missing_ticks,
    }
}

/// The walking controller of bipedyn-control: built once from a biped and walking parameters (it plans the
/// walk), then `tick` at the servo rate. See the Rust docs of `bipedyn_control::controller` for the states,
/// the faults and the options.
#[pyclass(name = "WalkingController", module = "bipedyn._native")]
pub struct PyWalkingController(WalkingController);

#[pymethods]
impl PyWalkingController {
    /// ``WalkingController(biped, walk_params, **options)``: plans the walk of ``walk_params`` for ``biped``
    /// and builds the controller. Options (keyword): ``range_tolerance``, ``tracking_bound``,
    /// ``max_tick_interval``, ``tilt_bound``, ``stop_ramp`` (float), ``max_missing_ticks`` (int),
    /// ``limit_policy`` (``"reject"``, the default, or ``"clamp"``).
    #[new]
    #[pyo3(signature = (biped, walk_params, **options))]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = crate::errors::arg)] biped: PyRef<'_, PyBiped11Params>,
        #[pyo3(from_py_with = crate::errors::arg)] walk_params: PyRef<'_, PyWalkParams>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        guard(|| {
            let d = ControllerOptions::default();
            let mut kw = Kwargs::new("WalkingController", options);
            let policy: String = kw.get("limit_policy", String::from("reject"))?;
            let o = ControllerOptions {
                range_tolerance: kw.get("range_tolerance", d.range_tolerance)?,
                tracking_bound: kw.get("tracking_bound", d.tracking_bound)?,
                max_tick_interval: kw.get("max_tick_interval", d.max_tick_interval)?,
                max_missing_ticks: kw.get("max_missing_ticks", d.max_missing_ticks)?,
                tilt_bound: kw.get("tilt_bound", d.tilt_bound)?,
                stop_ramp: kw.get("stop_ramp", d.stop_ramp)?,
                limit_policy: match policy.as_str() {
                    "reject" => LimitPolicy::Reject,
                    "clamp" => LimitPolicy::Clamp,
                    other => {
                        return Err(crate::errors::invalid_choice(
                            "limit_policy",
                            other,
                            "'reject', 'clamp'",
                        ))
                    }
                },
            };
            kw.finish()?;
            let biped = biped.0.clone();
            let params = walk_params.params.clone();
            let walk = py.detach(|| plan(&biped, &params)).py()?;
            Ok(Self(WalkingController::new(&biped, &walk, &o).py()?))
        })
    }

    /// One tick at time ``t`` (s) with the measured positions ``q`` (11, rad; None if missing), velocities
    /// ``qd`` (11, rad/s; None if not measured) and the torso orientation ``imu`` (a unit quaternion
    /// ``[x, y, z, w]``, or None). Returns a `ControllerOutput`. Bad input never raises: it is a fault
    /// (``state == "fault"``), as in Rust.
    #[pyo3(signature = (t, q, qd=None, imu=None))]
    fn tick(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = crate::errors::arg)] t: f64,
        q: Option<&Bound<'_, PyAny>>,
        qd: Option<&Bound<'_, PyAny>>,
        imu: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyControllerOutput> {
        guard(|| {
            let joints =
                |x: Option<&Bound<'_, PyAny>>, what: &str| -> PyResult<Option<[f64; NQ]>> {
                    match x {
                        None => Ok(None),
                        Some(x) if x.is_none() => Ok(None),
                        Some(x) => {
                            let v = vec_n(x, what, NQ)?;
                            let mut a = [0.0; NQ];
                            a.copy_from_slice(&v);
                            Ok(Some(a))
                        }
                    }
                };
            let imu = match imu {
                Some(x) if !x.is_none() => {
                    let v = vec_n(x, "imu", 4)?;
                    Some([v[0], v[1], v[2], v[3]])
                }
                _ => None,
            };
            let input = TickInput {
                time: t,
                q: joints(q, "q")?,
                qd: joints(qd, "qd")?,
                imu,
            };
            let out = *self.0.tick(&input);
            Ok(output(py, &out))
        })
    }

    /// Starts (or resumes) walking at the next tick; False if refused (holding, or a walk that ended and
    /// cannot start again).
    fn request_start(&mut self) -> bool {
        self.0.request_start().is_ok()
    }

    /// Stops at the next tick (finishes the step, then stands on both feet); False if not walking.
    fn request_stop(&mut self) -> bool {
        self.0.request_stop().is_ok()
    }

    /// Emergency hold at the next tick (frozen at the measured pose, gravity-holding torques).
    fn request_hold(&mut self) {
        self.0.request_hold()
    }

    /// Leaves hold or fault for standing at the walk's first posture.
    fn reset(&mut self) {
        self.0.reset()
    }

    /// ``"standing"``, ``"walking"``, ``"stopping"``, ``"hold"`` or ``"fault"``.
    #[getter]
    fn state(&self) -> &'static str {
        self.0.state().name()
    }

    /// The walk's duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        use bipedyn_control::controller::ReferenceSource;
        self.0.source().duration()
    }

    /// The planned walk's joint speeds and torques beyond the model's limits (kept with
    /// ``limit_policy="clamp"``): a list of dicts with ``joint`` (name), ``quantity`` (``"speed"`` or
    /// ``"torque"``), ``peak``, ``time``, ``limit``.
    #[getter]
    fn plan_excesses<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.0
            .plan_excesses()
            .iter()
            .map(|e| {
                let d = PyDict::new(py);
                d.set_item("joint", JOINT_NAMES.get(e.joint).copied().unwrap_or("?"))?;
                d.set_item(
                    "quantity",
                    match e.quantity {
                        Quantity::Speed => "speed",
                        Quantity::Torque => "torque",
                    },
                )?;
                d.set_item("peak", e.peak)?;
                d.set_item("time", e.time)?;
                d.set_item("limit", e.limit)?;
                Ok(d)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!("WalkingController(state={:?})", self.0.state().name())
    }
}
