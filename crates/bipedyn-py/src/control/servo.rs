//! Servo bindings (issue 12 items 2, 3): `ServoCalibration`, `ServoBank` and `Clamp` (joint angle ⇄ pulse
//! width, every clamp reported), `ServoParams` and `HobbyServo` (the hobby-servo model), `fit_servo` →
//! `ServoFit` (identification from logged responses). Thin: every number is computed by bipedyn-control.

use std::f64::consts::FRAC_PI_2;

use bipedyn_control::servo::{
    calibration::TYPICAL_PULSE_PER_RAD, fit_servo as rust_fit, ClampLimit, Direction, FitOptions,
    HobbyServo, JointClamp, ServoBank, ServoCalibration, ServoFit, ServoLog, ServoParam,
    ServoParams,
};
use bipedyn_core::names::Named;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::pybacked::PyBackedStr;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::convert::{arr1, float_array, shape_str, vec1};
use crate::errors::{arg, guard, named, size_mismatch, IntoPy};
use crate::params::{PyBiped11Params, PyJointLimits};

/// `Ok` if `x` is finite (the core's check, as this crate's error).
fn finite(name: &str, x: f64) -> PyResult<()> {
    bipedyn_core::check::finite(name, x).py()
}

/// A direction name (`"normal"` or `"reversed"`), default normal.
fn direction_of(ob: Option<&Bound<'_, PyAny>>) -> PyResult<Direction> {
    match ob {
        None => Ok(Direction::Normal),
        Some(o) => {
            let s: PyBackedStr = arg(o)?;
            named::<Direction>("direction", &s)
        }
    }
}

// -------------------------------------------------------------------------------------------------------
// Calibration.

/// The calibration of one servo: servo angle ``φ = s·θ + zero_offset`` for joint angle θ (``s = +1`` for
/// direction ``"normal"``, −1 for ``"reversed"``), pulse width ``p = centre_pulse + pulse_per_rad·φ``.
///
/// Parameters (keyword-only)
/// -------------------------
/// zero_offset : float
///     Servo angle at joint angle 0 (rad).
/// direction : {"normal", "reversed"}
///     Mounting direction.
/// pulse_per_rad : float
///     Pulse width per radian (µs/rad), default 2000/π (500–2500 µs over 180°).
/// centre_pulse, pulse_min, pulse_max : float
///     Pulse at servo angle 0 and the servo's pulse limits (µs), default 1500, 500, 2500.
/// angle_min, angle_max : float
///     Joint range (rad), default ±π/2.
///
/// A bad value raises `InvalidParameter` naming the field (``ServoCalibration.pulse_max`` …).
#[pyclass(
    frozen,
    eq,
    from_py_object,
    name = "ServoCalibration",
    module = "bipedyn._native"
)]
#[derive(Clone, PartialEq)]
pub struct PyServoCalibration(pub ServoCalibration);

fn clamps_of(
    py: Python<'_>,
    index: usize,
    joint: &str,
    c: &JointClamp,
    out: &mut Vec<Py<PyClamp>>,
) -> PyResult<()> {
    for stage in [c.range, c.pulse].into_iter().flatten() {
        out.push(Py::new(
            py,
            PyClamp {
                index,
                joint: joint.to_string(),
                limit: stage.limit,
                requested: stage.requested,
                applied: stage.applied,
            },
        )?);
    }
    Ok(())
}

#[pymethods]
impl PyServoCalibration {
    #[new]
    #[pyo3(signature = (*, zero_offset=0.0, direction=None, pulse_per_rad=TYPICAL_PULSE_PER_RAD,
        centre_pulse=1500.0, pulse_min=500.0, pulse_max=2500.0, angle_min=-FRAC_PI_2, angle_max=FRAC_PI_2))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = arg)] zero_offset: f64,
        direction: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = arg)] pulse_per_rad: f64,
        #[pyo3(from_py_with = arg)] centre_pulse: f64,
        #[pyo3(from_py_with = arg)] pulse_min: f64,
        #[pyo3(from_py_with = arg)] pulse_max: f64,
        #[pyo3(from_py_with = arg)] angle_min: f64,
        #[pyo3(from_py_with = arg)] angle_max: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let c = ServoCalibration {
                zero_offset,
                direction: direction_of(direction)?,
                pulse_per_rad,
                centre_pulse,
                pulse_min,
                pulse_max,
                angle_min,
                angle_max,
            };
            c.validate("ServoCalibration").py()?;
            Ok(Self(c))
        })
    }

    /// A typical hobby servo (500–2500 µs over 180°, centre 1500 µs) on a joint of range ``limits`` (a
    /// `JointLimits`), the middle of the range at the centre pulse.
    #[staticmethod]
    #[pyo3(signature = (limits, direction=None))]
    fn for_joint(
        #[pyo3(from_py_with = arg)] limits: PyRef<'_, PyJointLimits>,
        direction: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        guard(|| {
            Ok(Self(
                ServoCalibration::for_joint(&limits.0, direction_of(direction)?).py()?,
            ))
        })
    }

    /// Servo angle at joint angle 0 (rad).
    #[getter]
    fn zero_offset(&self) -> f64 {
        self.0.zero_offset
    }
    /// Mounting direction, ``"normal"`` or ``"reversed"``.
    #[getter]
    fn direction(&self) -> &'static str {
        self.0.direction.as_str()
    }
    /// Pulse width per radian (µs/rad).
    #[getter]
    fn pulse_per_rad(&self) -> f64 {
        self.0.pulse_per_rad
    }
    /// Pulse width at servo angle 0 (µs).
    #[getter]
    fn centre_pulse(&self) -> f64 {
        self.0.centre_pulse
    }
    /// Shortest pulse (µs).
    #[getter]
    fn pulse_min(&self) -> f64 {
        self.0.pulse_min
    }
    /// Longest pulse (µs).
    #[getter]
    fn pulse_max(&self) -> f64 {
        self.0.pulse_max
    }
    /// Lowest joint angle (rad).
    #[getter]
    fn angle_min(&self) -> f64 {
        self.0.angle_min
    }
    /// Highest joint angle (rad).
    #[getter]
    fn angle_max(&self) -> f64 {
        self.0.angle_max
    }

    /// The pulse width (µs) for joint angle ``angle`` (rad), without clamping.
    fn pulse_of(&self, #[pyo3(from_py_with = arg)] angle: f64) -> PyResult<f64> {
        guard(|| {
            finite("angle", angle)?;
            Ok(self.0.pulse_of(angle))
        })
    }

    /// The joint angle (rad) for pulse width ``pulse`` (µs): the exact inverse of `pulse_of`.
    fn angle_of(&self, #[pyo3(from_py_with = arg)] pulse: f64) -> PyResult<f64> {
        guard(|| {
            finite("pulse", pulse)?;
            Ok(self.0.angle_of(pulse))
        })
    }

    /// The pulse width (µs) for ``angle`` (rad) clamped to the joint range, then to the pulse limits, and the
    /// list of clamps applied (`Clamp`, index 0, joint ``""``; empty if none).
    fn to_pulse(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = arg)] angle: f64,
    ) -> PyResult<(f64, Vec<Py<PyClamp>>)> {
        guard(|| {
            finite("angle", angle)?;
            let (p, c) = self.0.to_pulse(angle);
            let mut out = Vec::new();
            clamps_of(py, 0, "", &c, &mut out)?;
            Ok((p, out))
        })
    }

    /// The fields as a dict (the constructor's keyword arguments).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let c = &self.0;
        d.set_item("zero_offset", c.zero_offset)?;
        d.set_item("direction", c.direction.as_str())?;
        d.set_item("pulse_per_rad", c.pulse_per_rad)?;
        d.set_item("centre_pulse", c.centre_pulse)?;
        d.set_item("pulse_min", c.pulse_min)?;
        d.set_item("pulse_max", c.pulse_max)?;
        d.set_item("angle_min", c.angle_min)?;
        d.set_item("angle_max", c.angle_max)?;
        Ok(d)
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let kw = slf.get().to_dict(slf.py())?;
        crate::fields::reduce(slf.as_any(), &kw)
    }

    fn __repr__(&self) -> String {
        let c = &self.0;
        format!(
            "ServoCalibration(zero_offset={:?}, direction='{}', pulse_per_rad={:?}, centre_pulse={:?}, \
             pulse_min={:?}, pulse_max={:?}, angle_min={:?}, angle_max={:?})",
            c.zero_offset,
            c.direction.as_str(),
            c.pulse_per_rad,
            c.centre_pulse,
            c.pulse_min,
            c.pulse_max,
            c.angle_min,
            c.angle_max
        )
    }
}

/// One clamp of a conversion: the joint (its ``index`` in the bank and name ``joint``), the ``limit``
/// (``"angle_min"``, ``"angle_max"`` — rad — or ``"pulse_min"``, ``"pulse_max"`` — µs), the value
/// ``requested`` and the value ``applied``; ``excess`` = |requested − applied|.
#[pyclass(frozen, name = "Clamp", module = "bipedyn._native")]
pub struct PyClamp {
    index: usize,
    joint: String,
    limit: ClampLimit,
    requested: f64,
    applied: f64,
}

#[pymethods]
impl PyClamp {
    /// Index of the joint in the bank.
    #[getter]
    fn index(&self) -> usize {
        self.index
    }
    /// Name of the joint.
    #[getter]
    fn joint(&self) -> &str {
        &self.joint
    }
    /// The limit applied: ``"angle_min"``, ``"angle_max"``, ``"pulse_min"`` or ``"pulse_max"``.
    #[getter]
    fn limit(&self) -> &'static str {
        self.limit.as_str()
    }
    /// The value asked for (rad for an angle limit, µs for a pulse limit).
    #[getter]
    fn requested(&self) -> f64 {
        self.requested
    }
    /// The value used: the limit.
    #[getter]
    fn applied(&self) -> f64 {
        self.applied
    }
    /// By how much the request exceeded the limit, |requested − applied|.
    #[getter]
    fn excess(&self) -> f64 {
        (self.requested - self.applied).abs()
    }
    fn __repr__(&self) -> String {
        format!(
            "Clamp(index={}, joint='{}', limit='{}', requested={:?}, applied={:?})",
            self.index,
            self.joint,
            self.limit.as_str(),
            self.requested,
            self.applied
        )
    }
}

/// Pulse widths and the clamps applied.
type PulsesAndClamps<'py> = (Bound<'py, PyArray1<f64>>, Vec<Py<PyClamp>>);

/// The calibrations of every servo of a robot, by joint name. ``ServoBank(names, calibrations)`` or
/// `ServoBank.for_biped`. ``to_pulses(angles)`` returns the pulse widths and the list of clamps (never
/// silent); ``to_angles(pulses)`` is the exact inverse (no clamping).
#[pyclass(frozen, name = "ServoBank", module = "bipedyn._native")]
pub struct PyServoBank(pub ServoBank);

#[pymethods]
impl PyServoBank {
    #[new]
    fn new(
        #[pyo3(from_py_with = arg)] names: Vec<String>,
        #[pyo3(from_py_with = arg)] calibrations: Vec<PyServoCalibration>,
    ) -> PyResult<Self> {
        guard(|| {
            let cals = calibrations.into_iter().map(|c| c.0).collect();
            Ok(Self(ServoBank::new(names, cals).py()?))
        })
    }

    /// Typical hobby servos on every joint of biped11 (``JOINT_NAMES`` order) with the joint ranges of
    /// ``params`` (a `Biped11Params`; default the servo robot preset).
    #[staticmethod]
    #[pyo3(signature = (params=None))]
    fn for_biped(
        #[pyo3(from_py_with = arg)] params: Option<PyRef<'_, PyBiped11Params>>,
    ) -> PyResult<Self> {
        guard(|| {
            let p = params
                .map(|p| p.0.clone())
                .unwrap_or_else(bipedyn_core::model::biped11::Biped11Params::servo_robot);
            Ok(Self(ServoBank::for_biped(&p).py()?))
        })
    }

    /// The joints' names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.0.names().to_vec()
    }

    /// The calibrations, in the order of `names`.
    #[getter]
    fn calibrations(&self) -> Vec<PyServoCalibration> {
        self.0
            .calibrations()
            .iter()
            .map(|c| PyServoCalibration(*c))
            .collect()
    }

    fn __len__(&self) -> usize {
        self.0.len()
    }

    /// Pulse widths (µs), shape (n,), for the joint angles ``angles`` (rad), shape (n,), each clamped to its
    /// joint range and pulse limits; with the list of clamps applied (`Clamp`, empty if none).
    fn to_pulses<'py>(
        &self,
        py: Python<'py>,
        angles: &Bound<'py, PyAny>,
    ) -> PyResult<PulsesAndClamps<'py>> {
        guard(|| {
            let a = vec1(angles, "angles")?;
            let mut pulses = vec![0.0; self.0.len()];
            let mut report = self.0.new_report();
            self.0.to_pulses(&a, &mut pulses, &mut report).py()?;
            let mut out = Vec::new();
            for (k, c) in report.clamped() {
                clamps_of(py, k, &self.0.names()[k], c, &mut out)?;
            }
            Ok((arr1(py, &pulses), out))
        })
    }

    /// Joint angles (rad), shape (n,), for the pulse widths ``pulses`` (µs), shape (n,): the exact inverse.
    fn to_angles<'py>(
        &self,
        py: Python<'py>,
        pulses: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let p = vec1(pulses, "pulses")?;
            let mut angles = vec![0.0; self.0.len()];
            self.0.to_angles(&p, &mut angles).py()?;
            Ok(arr1(py, &angles))
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "ServoBank({} servos: {})",
            self.0.len(),
            self.0.names().join(", ")
        )
    }
}

// -------------------------------------------------------------------------------------------------------
// The servo model.

/// Parameters of the hobby-servo model (SI units, output shaft). Keyword arguments: the fields, every one
/// left out keeps the value of `ServoParams.servo_robot` — ``kp`` (N·m/rad), ``stall_torque`` (N·m),
/// ``no_load_speed`` (rad/s), ``deadband`` (half-width, rad), ``inertia`` (kg·m²), ``viscous``
/// (N·m·s/rad), ``coulomb`` (N·m), ``command_rate`` (Hz; 0: sampled at every step), ``command_quantum`` and
/// ``sensor_quantum`` (rad; 0: none), ``max_substep`` (s). A bad value raises `InvalidParameter` naming it
/// (``ServoParams.kp`` …).
#[pyclass(
    frozen,
    eq,
    from_py_object,
    name = "ServoParams",
    module = "bipedyn._native"
)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyServoParams(pub ServoParams);

fn params_from(base: &ServoParams, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<ServoParams> {
    let p: ServoParams = crate::fields::merge("ServoParams", base, kwargs)?;
    p.validate().py()?;
    Ok(p)
}

#[pymethods]
impl PyServoParams {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn new(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| Ok(Self(params_from(&ServoParams::servo_robot(), kwargs)?)))
    }

    /// The servos of ``Biped11Params.servo_robot()``: 1.5 N·m stall torque, 5.2 rad/s no-load speed (the
    /// preset's limits), the rest estimates for a "15 kg·cm" analog servo on 50 Hz PWM (see the Rust docs of
    /// ``ServoParams::servo_robot``).
    #[staticmethod]
    fn servo_robot() -> Self {
        Self(ServoParams::servo_robot())
    }

    /// The same motor as a smart servo on a bus sampled at ``rate`` Hz (e.g. 333, 1000), 12-bit encoder.
    #[staticmethod]
    fn smart_bus(#[pyo3(from_py_with = arg)] rate: f64) -> PyResult<Self> {
        guard(|| {
            let p = ServoParams::smart_bus(rate);
            p.validate().py()?;
            Ok(Self(p))
        })
    }

    /// Proportional gain (N·m/rad).
    #[getter]
    fn kp(&self) -> f64 {
        self.0.kp
    }
    /// Stall torque (N·m).
    #[getter]
    fn stall_torque(&self) -> f64 {
        self.0.stall_torque
    }
    /// No-load speed (rad/s).
    #[getter]
    fn no_load_speed(&self) -> f64 {
        self.0.no_load_speed
    }
    /// Deadband half-width (rad).
    #[getter]
    fn deadband(&self) -> f64 {
        self.0.deadband
    }
    /// Output-referred inertia (kg·m²).
    #[getter]
    fn inertia(&self) -> f64 {
        self.0.inertia
    }
    /// Viscous friction (N·m·s/rad).
    #[getter]
    fn viscous(&self) -> f64 {
        self.0.viscous
    }
    /// Coulomb friction (N·m).
    #[getter]
    fn coulomb(&self) -> f64 {
        self.0.coulomb
    }
    /// Command sampling rate (Hz; 0: every step).
    #[getter]
    fn command_rate(&self) -> f64 {
        self.0.command_rate
    }
    /// Command resolution (rad; 0: none).
    #[getter]
    fn command_quantum(&self) -> f64 {
        self.0.command_quantum
    }
    /// Sensor resolution (rad; 0: none).
    #[getter]
    fn sensor_quantum(&self) -> f64 {
        self.0.sensor_quantum
    }
    /// Longest integration substep (s).
    #[getter]
    fn max_substep(&self) -> f64 {
        self.0.max_substep
    }
    /// Back-EMF constant ``stall_torque / no_load_speed`` (N·m·s/rad).
    #[getter]
    fn back_emf(&self) -> f64 {
        self.0.back_emf()
    }
    /// Damping ratio of the unsaturated loop.
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.0.damping_ratio()
    }
    /// Natural frequency of the unsaturated loop (rad/s).
    #[getter]
    fn natural_frequency(&self) -> f64 {
        self.0.natural_frequency()
    }
    /// Motor torque at full duty and speed ``speed`` (rad/s): ``stall_torque·(1 − speed/no_load_speed)``.
    fn torque_speed_line(&self, #[pyo3(from_py_with = arg)] speed: f64) -> PyResult<f64> {
        guard(|| {
            finite("speed", speed)?;
            Ok(self.0.torque_speed_line(speed))
        })
    }
    /// The drive torque (N·m) for a position error ``error`` (rad), after the deadband, saturated at the
    /// stall torque.
    fn drive(&self, #[pyo3(from_py_with = arg)] error: f64) -> PyResult<f64> {
        guard(|| {
            finite("error", error)?;
            Ok(self.0.drive(error))
        })
    }

    /// The fields as a dict (the constructor's keyword arguments).
    #[pyo3(name = "to_dict")]
    fn as_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::fields::to_dict(py, &self.0)
    }
    /// The same parameters with some fields changed (validated).
    #[pyo3(signature = (**kwargs))]
    fn replace(&self, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        guard(|| Ok(Self(params_from(&self.0, kwargs)?)))
    }
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let kw = crate::fields::to_dict(slf.py(), &slf.get().0)?;
        crate::fields::reduce(slf.as_any(), &kw)
    }
    fn __repr__(&self) -> PyResult<String> {
        Ok(format!(
            "ServoParams({})",
            crate::fields::repr_args(&self.0)?.join(", ")
        ))
    }
}

/// A hobby position servo (see `ServoParams`), at rest at angle 0. ``set_command(angle)`` puts a command on
/// the line, ``step(dt, load_torque=0)`` advances the model (the servo samples the command at its rate);
/// ``simulate(time, command, load=None)`` runs a whole command log from the current state.
#[pyclass(name = "HobbyServo", module = "bipedyn._native")]
pub struct PyHobbyServo(HobbyServo);

#[pymethods]
impl PyHobbyServo {
    #[new]
    #[pyo3(signature = (params=None))]
    fn new(#[pyo3(from_py_with = arg)] params: Option<PyServoParams>) -> PyResult<Self> {
        guard(|| {
            let p = params.map_or_else(ServoParams::servo_robot, |p| p.0);
            Ok(Self(HobbyServo::new(p).py()?))
        })
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> PyServoParams {
        PyServoParams(*self.0.params())
    }
    /// Output angle (rad).
    #[getter]
    fn angle(&self) -> f64 {
        self.0.angle()
    }
    /// Output speed (rad/s).
    #[getter]
    fn velocity(&self) -> f64 {
        self.0.velocity()
    }
    /// The angle as the servo's sensor reads it (rad).
    #[getter]
    fn measured(&self) -> f64 {
        self.0.measured()
    }
    /// The command the servo holds (rad).
    #[getter]
    fn held_command(&self) -> f64 {
        self.0.held_command()
    }
    /// Motor torque at the end of the last step (N·m, friction not included).
    #[getter]
    fn motor_torque(&self) -> f64 {
        self.0.motor_torque()
    }
    /// The state as a dict: ``angle``, ``velocity``, ``command``, ``held``, ``until_sample``.
    #[getter]
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.0.state();
        let d = PyDict::new(py);
        d.set_item("angle", s.angle)?;
        d.set_item("velocity", s.velocity)?;
        d.set_item("command", s.command)?;
        d.set_item("held", s.held)?;
        d.set_item("until_sample", s.until_sample)?;
        Ok(d)
    }

    /// Puts ``angle`` (rad) on the command line.
    fn set_command(&mut self, #[pyo3(from_py_with = arg)] angle: f64) -> PyResult<()> {
        guard(|| self.0.set_command(angle).py())
    }

    /// Advances by ``dt`` seconds (0 < dt ≤ 10) under the external torque ``load_torque`` (N·m).
    #[pyo3(signature = (dt, load_torque=0.0))]
    fn step(
        &mut self,
        #[pyo3(from_py_with = arg)] dt: f64,
        #[pyo3(from_py_with = arg)] load_torque: f64,
    ) -> PyResult<()> {
        guard(|| self.0.step(dt, load_torque).py())
    }

    /// At rest at ``angle`` (rad), holding it.
    #[pyo3(signature = (angle=0.0))]
    fn reset(&mut self, #[pyo3(from_py_with = arg)] angle: f64) -> PyResult<()> {
        guard(|| self.0.reset(angle).py())
    }

    /// Runs a command log from the current state: over ``[time[i], time[i+1]]`` the command ``command[i]``
    /// (rad) is on the line and the load ``load[i]`` (N·m; default 0) acts. Returns the angle at every time
    /// (rad), shape (n,), the first being the current one.
    #[pyo3(signature = (time, command, load=None))]
    fn simulate<'py>(
        &mut self,
        py: Python<'py>,
        time: &Bound<'py, PyAny>,
        command: &Bound<'py, PyAny>,
        load: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let t = vec1(time, "time")?;
            let c = vec1(command, "command")?;
            let l = load.map(|l| vec1(l, "load")).transpose()?;
            let mut out = vec![0.0; t.len()];
            self.0.simulate(&t, &c, l.as_deref(), &mut out).py()?;
            Ok(arr1(py, &out))
        })
    }

    fn __repr__(&self) -> String {
        let s = self.0.state();
        format!(
            "HobbyServo(angle={:?}, velocity={:?}, held_command={:?})",
            s.angle, s.velocity, s.held
        )
    }
}

// -------------------------------------------------------------------------------------------------------
// Identification.

/// The result of `fit_servo`: the fitted ``params`` (a `ServoParams`), the fitted ``parameters`` (names) with
/// their ``values`` and ``standard_errors`` (dicts by name, the parameters' units), ``correlation`` (n × n),
/// the fitted ``initial_angles`` of the logs (rad), ``residual_sum_of_squares`` (rad²), ``residual_rms``
/// (rad), ``residual_count``, ``iterations`` and ``converged``.
#[pyclass(frozen, name = "ServoFit", module = "bipedyn._native")]
pub struct PyServoFit(ServoFit);

#[pymethods]
impl PyServoFit {
    /// The fitted parameters (the initial ones with the fitted fields replaced).
    #[getter]
    fn params(&self) -> PyServoParams {
        PyServoParams(self.0.params)
    }
    /// Names of the fitted parameters, in the order of the fit.
    #[getter]
    fn parameters(&self) -> Vec<&'static str> {
        self.0.parameters.iter().map(|p| p.as_str()).collect()
    }
    /// Fitted values by name.
    #[getter]
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (p, v) in self.0.parameters.iter().zip(&self.0.values) {
            d.set_item(p.as_str(), *v)?;
        }
        Ok(d)
    }
    /// Standard errors by name (from ``s²·(JᵀJ)⁻¹``).
    #[getter]
    fn standard_errors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (p, v) in self.0.parameters.iter().zip(&self.0.standard_errors) {
            d.set_item(p.as_str(), *v)?;
        }
        Ok(d)
    }
    /// Correlation matrix of the fitted parameters, shape (n, n).
    #[getter]
    fn correlation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.0.parameters.len();
        let a = Array2::from_shape_vec((n, n), self.0.correlation.clone())
            .map_err(|e| crate::errors::err(crate::errors::Kind::Base, e.to_string()))?;
        Ok(a.into_pyarray(py))
    }
    /// The fitted initial angle of each log (rad), shape (logs,).
    #[getter]
    fn initial_angles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.0.initial_angles)
    }
    /// Sum of squared residuals (rad²).
    #[getter]
    fn residual_sum_of_squares(&self) -> f64 {
        self.0.residual_sum_of_squares
    }
    /// Root-mean-square residual (rad).
    #[getter]
    fn residual_rms(&self) -> f64 {
        self.0.residual_rms
    }
    /// Number of residuals (every sample of every log).
    #[getter]
    fn residual_count(&self) -> usize {
        self.0.residual_count
    }
    /// Levenberg–Marquardt iterations done.
    #[getter]
    fn iterations(&self) -> usize {
        self.0.iterations
    }
    /// Whether a convergence test was met.
    #[getter]
    fn converged(&self) -> bool {
        self.0.converged
    }
    fn __repr__(&self) -> String {
        let vals: Vec<String> = self
            .0
            .parameters
            .iter()
            .zip(self.0.values.iter().zip(&self.0.standard_errors))
            .map(|(p, (v, s))| format!("{}={v:.6e}±{s:.2e}", p.as_str()))
            .collect();
        format!(
            "ServoFit({}, residual_rms={:.3e}, iterations={}, converged={})",
            vals.join(", "),
            self.0.residual_rms,
            self.0.iterations,
            if self.0.converged { "True" } else { "False" }
        )
    }
}

/// The logs of one field: a 1-D array (one log), a 2-D array (one log per row) or a list/tuple of 1-D
/// arrays (one per log; for ``load`` an entry may be None).
fn logs_of(ob: &Bound<'_, PyAny>, what: &str, allow_none: bool) -> PyResult<Vec<Option<Vec<f64>>>> {
    let seq: Option<Vec<Bound<'_, PyAny>>> = if let Ok(l) = ob.cast::<PyList>() {
        Some(l.iter().collect())
    } else if let Ok(t) = ob.cast::<PyTuple>() {
        Some(t.iter().collect())
    } else {
        None
    };
    if let Some(items) = seq {
        let nested = items
            .first()
            .is_some_and(|f| f.is_none() || f.extract::<f64>().is_err());
        if nested {
            return items
                .iter()
                .enumerate()
                .map(|(k, item)| {
                    if allow_none && item.is_none() {
                        Ok(None)
                    } else {
                        vec1(item, &format!("{what}[{k}]")).map(Some)
                    }
                })
                .collect();
        }
    }
    let a = float_array(ob, what)?;
    let view = a.as_array();
    match view.ndim() {
        1 => Ok(vec![Some(view.iter().copied().collect())]),
        2 => Ok(view
            .outer_iter()
            .map(|row| Some(row.iter().copied().collect()))
            .collect()),
        _ => Err(size_mismatch(
            what,
            "a 1-D array (one log), a 2-D array or a list of 1-D arrays (one per log)",
            &format!("shape {}", shape_str(view.shape())),
        )),
    }
}

/// Fits the servo model to logged responses by Levenberg–Marquardt over the simulated response (Marquardt
/// 1963, Moré 1978). ``time`` (s), ``command`` (rad) and ``measured`` (rad) are each a 1-D array (one log),
/// a 2-D array or a list of 1-D arrays (one per log); ``load`` (N·m, optional) a known external torque per
/// sample, in the same form (a list may hold None for an unloaded log). Times must increase (non-uniform
/// sampling is fine). ``initial`` (a `ServoParams`, default the servo robot's) is the starting point and
/// holds the fixed parameters; ``parameters`` the names to fit (default ``kp``, ``stall_torque``,
/// ``no_load_speed``, ``deadband``, ``inertia``, ``coulomb``). A bad log raises `InvalidLog` naming the
/// log, field and index; parameters the logs cannot determine raise `Unidentifiable`.
#[pyfunction]
#[pyo3(signature = (time, command, measured, load=None, *, initial=None, parameters=None,
    max_iterations=100, tolerance=1e-10))]
#[allow(clippy::too_many_arguments)]
pub fn fit_servo(
    py: Python<'_>,
    time: &Bound<'_, PyAny>,
    command: &Bound<'_, PyAny>,
    measured: &Bound<'_, PyAny>,
    load: Option<&Bound<'_, PyAny>>,
    #[pyo3(from_py_with = arg)] initial: Option<PyServoParams>,
    #[pyo3(from_py_with = arg)] parameters: Option<Vec<PyBackedStr>>,
    #[pyo3(from_py_with = arg)] max_iterations: usize,
    #[pyo3(from_py_with = arg)] tolerance: f64,
) -> PyResult<PyServoFit> {
    guard(|| {
        let t = logs_of(time, "time", false)?;
        let c = logs_of(command, "command", false)?;
        let m = logs_of(measured, "measured", false)?;
        let l = match load {
            Some(l) if !l.is_none() => logs_of(l, "load", true)?,
            _ => vec![None; t.len()],
        };
        for (what, got) in [
            ("command", c.len()),
            ("measured", m.len()),
            ("load", l.len()),
        ] {
            if got != t.len() {
                return Err(size_mismatch(
                    what,
                    &format!("{} logs (as many as time)", t.len()),
                    &format!("{got} logs"),
                ));
            }
        }
        let mut options = FitOptions {
            max_iterations,
            tolerance,
            ..FitOptions::default()
        };
        if let Some(names) = parameters {
            options.parameters = names
                .iter()
                .map(|n| named::<ServoParam>("parameters", n))
                .collect::<PyResult<_>>()?;
        }
        let initial = initial.map_or_else(ServoParams::servo_robot, |p| p.0);
        let empty: Vec<f64> = Vec::new();
        let r = py.detach(|| {
            let logs: Vec<ServoLog<'_>> = (0..t.len())
                .map(|k| ServoLog {
                    time: t[k].as_deref().unwrap_or(&empty),
                    command: c[k].as_deref().unwrap_or(&empty),
                    measured: m[k].as_deref().unwrap_or(&empty),
                    load: l[k].as_deref(),
                })
                .collect();
            rust_fit(&logs, &initial, &options)
        });
        Ok(PyServoFit(r.py()?))
    })
}
