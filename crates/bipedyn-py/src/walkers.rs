//! Walker bindings (issue 4, crate bipedyn-sim): every walking model with its parameters, stride maps,
//! stride Jacobians, fixed points, eigenvalues, continuation in the slope, bifurcation diagrams, recorded
//! simulations, controllers (the hip PD state machine and a Python callable), and batches run in parallel
//! with the GIL released.
//!
//! One Python base class `Walker` holds the model as [`AnyWalker`] and carries every method; the subclasses
//! (`SimplestWalker`, `CompassGait`, `Biped`, `RimlessWheel`) are its constructors with validated keyword
//! parameters. The models have states of different sizes (4, or 2 for the rimless wheel): [`with_walker!`]
//! dispatches to generic code over `Walker<N>`.

use std::sync::{Arc, Mutex};

use bipedyn_sim::continuation::{
    bifurcation_diagram, continue_in_slope, Attractor, BifurcationKind, ContinuationOptions,
    DiagramOptions,
};
use bipedyn_sim::control::{Controller, HipPd};
use bipedyn_sim::hybrid::{EventAction, Output, StopReason};
use bipedyn_sim::math::{SMat, SVec};
use bipedyn_sim::ode::Method;
use bipedyn_sim::stride::{
    self, FallKind, FixedPointOptions, JacobianMethod, Stability, StrideOptions, StrideOutcome,
};
use bipedyn_sim::walkers::{
    Biped, BipedParams, CompassGait, CompassParams, Contact, PassiveBiped, PoweredBiped,
    RimlessParams, RimlessWheel, SimplestParams, SimplestWalker, Walker,
};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, arr1, vec1};
use crate::errors::{guard, invalid_choice, invalid_parameter, sim_error, size_mismatch, SimPy};

/// The snake-case name of a fall.
pub fn fall_name(k: FallKind) -> &'static str {
    match k {
        FallKind::StanceLegHorizontal => "stance_leg_horizontal",
        FallKind::SwingFootBelowGround => "swing_foot_below_ground",
        FallKind::NoHeelStrike => "no_heel_strike",
        FallKind::DoubleStanceStall => "double_stance_stall",
        FallKind::RolledBack => "rolled_back",
        #[allow(unreachable_patterns)]
        _ => "fell",
    }
}

fn stability_name(s: Stability) -> &'static str {
    match s {
        Stability::Stable => "stable",
        Stability::Unstable => "unstable",
        Stability::Marginal => "marginal",
    }
}

// ---------------------------------------------------------------------------------------------------------
// Controllers.

/// The paper's hip state machine (section VI.D): in HipSwing (entered at every heel strike) the paper's hip
/// torque is ``T_h = −p (q3 − q3_ref) − d u1`` in the paper's sign convention (the Cornell walker equations:
/// ``T_h`` enters the swing-leg equation as ``−T_h``, so positive gains stabilise, e.g.
/// ``HipPD(p=0.1, d=0.5, q3_ref=0)``); once the swing angle falls through ``q3_ref`` the machine is HipFree
/// (no torque) until the next heel strike. ``torque`` returns the generalised force of q3, ``−T_h`` (the
/// convention of callable controllers). The paper gives no gains; the defaults ``p = −0.2``, ``d = −0.4``,
/// ``q3_ref = −0.4`` (from a gain scan in bipedyn-sim) give the most stable period-one gait found of the
/// flat-ground walker.
#[pyclass(frozen, eq, name = "HipPD", module = "bipedyn._native")]
#[derive(Clone, Copy, PartialEq)]
pub struct PyHipPd(pub HipPd);

#[pymethods]
impl PyHipPd {
    #[new]
    #[pyo3(signature = (*, p=None, d=None, q3_ref=None))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] p: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] d: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] q3_ref: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let dflt = HipPd::default();
            let c = HipPd {
                p: p.unwrap_or(dflt.p),
                d: d.unwrap_or(dflt.d),
                q3_ref: q3_ref.unwrap_or(dflt.q3_ref),
            };
            c.validate().py()?;
            Ok(Self(c))
        })
    }
    /// Proportional gain (torque per rad).
    #[getter]
    fn p(&self) -> f64 {
        self.0.p
    }
    /// Derivative gain on the stance-leg rate u1.
    #[getter]
    fn d(&self) -> f64 {
        self.0.d
    }
    /// Reference swing angle (rad).
    #[getter]
    fn q3_ref(&self) -> f64 {
        self.0.q3_ref
    }
    /// The generalised force of q3 (``−T_h``, the paper's torque with bipedyn's sign) in ``phase``
    /// (0 = HipSwing, 1 = HipFree) at state ``x`` = (q1, u1, q3, u3).
    fn torque(
        &self,
        #[pyo3(from_py_with = crate::errors::arg)] phase: u8,
        x: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        guard(|| {
            let x = convert::vec_n(x, "x", 4)?;
            self.0
                .torque_checked(phase, &SVec::<4>::from_column_slice(&x))
                .py()
        })
    }
    fn __repr__(&self) -> String {
        format!(
            "HipPD(p={:?}, d={:?}, q3_ref={:?})",
            self.0.p, self.0.d, self.0.q3_ref
        )
    }
}

/// A Python callable ``f(t, x) -> torque`` as the hip controller: ``t`` is the time since the last heel
/// strike within a stride (the hybrid time in `simulate`), ``x`` the state (q1, u1, q3, u3) as a float array.
/// Each call takes the GIL, so a walker with such a controller is much slower than with `HipPD` (and its
/// batches do not run in parallel). An exception raised by the callable stops the integration and is
/// re-raised.
#[derive(Clone)]
pub struct PyControl {
    f: Arc<Py<PyAny>>,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl std::fmt::Debug for PyControl {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("PyControl")
    }
}

impl PyControl {
    fn take_error(&self) -> Option<PyErr> {
        self.error.lock().unwrap_or_else(|e| e.into_inner()).take()
    }
}

impl Controller for PyControl {
    fn torque(&self, _phase: u8, x: &SVec<4>, t: f64, _params: &BipedParams) -> f64 {
        if self.error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return f64::NAN;
        }
        Python::attach(|py| {
            let xs = PyArray1::from_slice(py, x.as_slice());
            let r = self
                .f
                .bind(py)
                .call1((t, xs))
                .and_then(|v| v.extract::<f64>());
            match r {
                Ok(v) => v,
                Err(e) => {
                    if let Ok(mut slot) = self.error.lock() {
                        slot.get_or_insert(e);
                    }
                    f64::NAN
                }
            }
        })
    }
}

// ---------------------------------------------------------------------------------------------------------
// The models.

/// Every walker of the simulator.
#[derive(Clone)]
pub enum AnyWalker {
    /// Garcia et al.'s simplest walker.
    Simplest(SimplestWalker),
    /// Goswami et al.'s compass gait.
    Compass(CompassGait),
    /// The paper's general biped, passive.
    Passive(PassiveBiped),
    /// The general biped with the hip PD state machine.
    Powered(PoweredBiped),
    /// The general biped with a Python controller.
    Callable(Biped<PyControl>),
    /// The rimless wheel.
    Rimless(RimlessWheel),
}

/// Runs `$body` with `$w` bound to the concrete walker and the const `$n` to its state size.
macro_rules! with_walker {
    ($any:expr, $w:ident, $n:ident => $body:expr) => {
        match $any {
            AnyWalker::Simplest($w) => {
                const $n: usize = 4;
                $body
            }
            AnyWalker::Compass($w) => {
                const $n: usize = 4;
                $body
            }
            AnyWalker::Passive($w) => {
                const $n: usize = 4;
                $body
            }
            AnyWalker::Powered($w) => {
                const $n: usize = 4;
                $body
            }
            AnyWalker::Callable($w) => {
                const $n: usize = 4;
                $body
            }
            AnyWalker::Rimless($w) => {
                const $n: usize = 2;
                $body
            }
        }
    };
}

impl AnyWalker {
    fn dim(&self) -> usize {
        with_walker!(self, _w, N => N)
    }
    fn python_error(&self) -> Option<PyErr> {
        match self {
            AnyWalker::Callable(b) => b.controller().take_error(),
            _ => None,
        }
    }
    fn parallel(&self) -> bool {
        !matches!(self, AnyWalker::Callable(_))
    }
    fn with_slope(&self, gamma: f64) -> PyResult<AnyWalker> {
        Ok(match self {
            AnyWalker::Simplest(w) => AnyWalker::Simplest(w.with_slope(gamma).py()?),
            AnyWalker::Compass(w) => AnyWalker::Compass(w.with_slope(gamma).py()?),
            AnyWalker::Passive(w) => AnyWalker::Passive(w.with_slope(gamma).py()?),
            AnyWalker::Powered(w) => AnyWalker::Powered(w.with_slope(gamma).py()?),
            AnyWalker::Callable(w) => AnyWalker::Callable(w.with_slope(gamma).py()?),
            AnyWalker::Rimless(w) => AnyWalker::Rimless(w.with_slope(gamma).py()?),
        })
    }
}

/// Planar drawing geometry of a walker: points in the world frame (x forward and horizontal, y up), with
/// the stance contact at `contact` along the slope. Bound here (not in bipedyn-sim) so that Python plots
/// only place what Rust computed.
pub trait Geometry<const N: usize> {
    /// Rolling radius of the feet (the stance contact moves by `r (q1_start − q1)` along the ground).
    fn foot_radius(&self) -> f64 {
        0.0
    }
    /// The drawing points at state `x` with the stance contact at arc position `contact` (slope frame).
    fn points(&self, x: &SVec<N>, contact: f64) -> Vec<[f64; 2]>;
    /// The ground slope.
    fn gamma(&self) -> f64;
}

/// Slope frame (x down the slope, y normal) → world (x horizontal forward, y up): rotation by −γ.
fn to_world(gamma: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = gamma.sin_cos();
    [c * p[0] + s * p[1], -s * p[0] + c * p[1]]
}

/// Legged walkers (state q1, u1, q3, u3): points 0 stance contact, 1 stance foot-circle centre, 2 stance
/// ankle, 3 hip, 4 swing ankle, 5 swing foot-circle centre, 6 swing foot's lowest point, 7 stance leg
/// centre of mass, 8 swing leg centre of mass.
fn legged_points(
    gamma: f64,
    l: f64,
    d: f64,
    r: f64,
    c: f64,
    w: f64,
    x: &SVec<4>,
    contact: f64,
) -> Vec<[f64; 2]> {
    let ld = l + d;
    let (q1, q3) = (x[0], x[2]);
    // Unit vector from the hip down the stance leg, and its forward normal (slope frame).
    let (s1, c1) = q1.sin_cos();
    let (sp, cp) = (q1 - q3).sin_cos();
    let down_st = [s1, -c1];
    let down_sw = [sp, -cp];
    let fwd = |dv: [f64; 2]| [-dv[1], dv[0]]; // rotate +90°: forward of the leg direction
    let contact_pt = [contact, 0.0];
    let centre = [contact, r];
    let hip = [centre[0] - ld * down_st[0], centre[1] - ld * down_st[1]];
    let along = |dv: [f64; 2], k: f64| [hip[0] + k * dv[0], hip[1] + k * dv[1]];
    let ankle_st = along(down_st, l);
    let ankle_sw = along(down_sw, l);
    let centre_sw = along(down_sw, ld);
    let low_sw = [centre_sw[0], centre_sw[1] - r];
    let com = |dv: [f64; 2]| {
        let f = fwd(dv);
        [hip[0] + c * dv[0] + w * f[0], hip[1] + c * dv[1] + w * f[1]]
    };
    [
        contact_pt,
        centre,
        ankle_st,
        hip,
        ankle_sw,
        centre_sw,
        low_sw,
        com(down_st),
        com(down_sw),
    ]
    .iter()
    .map(|p| to_world(gamma, *p))
    .collect()
}

impl Geometry<4> for SimplestWalker {
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        // Unit legs, the foot masses at the leg ends.
        legged_points(self.params().gamma, 1.0, 0.0, 0.0, 1.0, 0.0, x, contact)
    }
    fn gamma(&self) -> f64 {
        self.params().gamma
    }
}

impl Geometry<4> for CompassGait {
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        legged_points(p.gamma, p.a + p.b, 0.0, 0.0, p.b, 0.0, x, contact)
    }
    fn gamma(&self) -> f64 {
        self.params().gamma
    }
}

impl<C: Controller> Geometry<4> for Biped<C> {
    fn foot_radius(&self) -> f64 {
        self.params().r
    }
    fn points(&self, x: &SVec<4>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        legged_points(p.gamma, p.l, p.d, p.r, p.c, p.w, x, contact)
    }
    fn gamma(&self) -> f64 {
        self.params().gamma
    }
}

impl Geometry<2> for RimlessWheel {
    /// Point 0 the contact, 1 the hub, then the end of every spoke (the stance spoke first).
    fn points(&self, x: &SVec<2>, contact: f64) -> Vec<[f64; 2]> {
        let p = self.params();
        let hub = [contact - p.l * x[0].sin(), p.l * x[0].cos()];
        let mut out = vec![[contact, 0.0], hub];
        for k in 0..p.spokes {
            let a = x[0] + 2.0 * p.alpha() * k as f64;
            out.push([hub[0] + p.l * a.sin(), hub[1] - p.l * a.cos()]);
        }
        out.iter().map(|q| to_world(p.gamma, *q)).collect()
    }
    fn gamma(&self) -> f64 {
        self.params().gamma
    }
}

/// The names of the drawing points of each walker.
fn point_names(w: &AnyWalker) -> Vec<String> {
    match w {
        AnyWalker::Rimless(r) => {
            let mut v = vec![String::from("contact"), String::from("hub")];
            for k in 0..r.params().spokes {
                v.push(format!("spoke{k}"));
            }
            v
        }
        _ => [
            "stance_contact",
            "stance_foot_centre",
            "stance_ankle",
            "hip",
            "swing_ankle",
            "swing_foot_centre",
            "swing_foot_bottom",
            "stance_leg_com",
            "swing_leg_com",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    }
}

// ---------------------------------------------------------------------------------------------------------
// Options.

fn method_from(name: &str, h: Option<f64>) -> PyResult<Method> {
    match name {
        "dop853" => Ok(Method::Dop853),
        "dopri5" => Ok(Method::Dopri5),
        "rk4" => match h {
            Some(h) if h.is_finite() && h > 0.0 => Ok(Method::Rk4 { h }),
            Some(h) => Err(invalid_parameter(
                "h",
                h,
                "the RK4 step must be finite and > 0",
            )),
            None => Err(invalid_parameter(
                "h",
                f64::NAN,
                "method 'rk4' needs its fixed step h",
            )),
        },
        other => Err(invalid_choice("method", other, "'dop853', 'dopri5', 'rk4'")),
    }
}

/// Integration options of every stride and simulation of a walker: ``method`` (``"dop853"`` default,
/// ``"dopri5"``, or ``"rk4"`` with its fixed step ``h``), tolerances ``rtol``, ``atol``, the event-time
/// tolerance ``event_tol`` and ``t_max``, the longest step (no heel strike by then is a fall).
#[pyclass(frozen, name = "StrideOptions", module = "bipedyn._native")]
#[derive(Clone, Copy)]
pub struct PyStrideOptions(pub StrideOptions);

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
            o.ode.method = method_from(&method, h)?;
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
        match self.0.ode.method {
            Method::Dop853 => "dop853",
            Method::Dopri5 => "dopri5",
            Method::Rk4 { .. } => "rk4",
        }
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

fn jacobian_method(name: &str, h: f64) -> PyResult<JacobianMethod> {
    match name {
        "central" => {
            if !(h.is_finite() && h > 0.0) {
                return Err(invalid_parameter("h", h, "must be finite and > 0"));
            }
            Ok(JacobianMethod::CentralDifference { h })
        }
        "variational" => Ok(JacobianMethod::Variational),
        "auto" => Ok(JacobianMethod::Auto),
        other => Err(invalid_choice(
            "method",
            other,
            "'central', 'variational', 'auto'",
        )),
    }
}

// ---------------------------------------------------------------------------------------------------------
// Result objects.

fn complex_array<'py>(
    py: Python<'py>,
    z: &[nalgebra::Complex<f64>],
) -> Bound<'py, PyArray1<numpy::Complex64>> {
    Array1::from_iter(z.iter().map(|c| numpy::Complex64::new(c.re, c.im))).into_pyarray(py)
}

fn smat<'py, const N: usize>(py: Python<'py>, m: &SMat<N>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((N, N), |(i, j)| m[(i, j)]).into_pyarray(py)
}

fn rows<'py, const N: usize>(py: Python<'py>, xs: &[SVec<N>]) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((xs.len(), N), |(i, j)| xs[i][j]).into_pyarray(py)
}

fn svec<const N: usize>(x: &[f64], what: &str) -> PyResult<SVec<N>> {
    if x.len() != N {
        return Err(size_mismatch(
            what,
            &format!("length {N} (the walker's state)"),
            &format!("length {}", x.len()),
        ));
    }
    Ok(SVec::<N>::from_column_slice(x))
}

/// One stride taken by `Walker.step`: ``fell`` (bool); if it stepped, ``x`` (the state just after the next
/// heel strike), ``x_strike`` (just before it), ``step_time``, ``step_length``; if it fell, ``fall_kind``
/// (``"stance_leg_horizontal"``, ``"swing_foot_below_ground"``, ``"no_heel_strike"``,
/// ``"double_stance_stall"``, ``"rolled_back"``), ``t`` (time of the fall) and ``x`` (the state then).
#[pyclass(frozen, get_all, name = "Step", module = "bipedyn._native")]
pub struct PyStep {
    /// True if the walker fell during the stride.
    fell: bool,
    /// Fall kind (None if it stepped).
    fall_kind: Option<&'static str>,
    /// State after the heel strike (or at the fall), shape (dim,).
    x: Py<PyArray1<f64>>,
    /// State just before the heel strike (None if it fell), shape (dim,).
    x_strike: Option<Py<PyArray1<f64>>>,
    /// Step duration, or time of the fall.
    t: f64,
    /// Step length (NaN if it fell).
    step_length: f64,
    /// Right-hand-side evaluations of the integrator (0 if it fell).
    rhs_evals: usize,
}

#[pymethods]
impl PyStep {
    /// Duration of the step (the same as ``t``).
    #[getter]
    fn step_time(&self) -> f64 {
        self.t
    }
    fn __repr__(&self) -> String {
        match self.fall_kind {
            Some(k) => format!("Step(fell=True, fall_kind='{k}', t={:.6})", self.t),
            None => format!(
                "Step(fell=False, step_time={:.6}, step_length={:.6})",
                self.t, self.step_length
            ),
        }
    }
}

/// A gait: a fixed point of the n-step stride map with its stability. ``x`` (dim,), ``period``,
/// ``residual`` (|f(x) − x|∞), ``iterations`` (Newton), ``jacobian`` (dim, dim), ``eigenvalues`` (complex,
/// by decreasing modulus), ``spectral_radius``, ``stability`` (``"stable"``, ``"unstable"``,
/// ``"marginal"``), ``stable`` (bool), ``period_time``, ``period_length``.
#[pyclass(frozen, get_all, name = "Gait", module = "bipedyn._native")]
pub struct PyGait {
    /// The state just after heel strike, shape (dim,).
    x: Py<PyArray1<f64>>,
    /// Period n.
    period: usize,
    /// |f(x) − x|∞ at the end.
    residual: f64,
    /// Newton iterations used.
    iterations: usize,
    /// Stride Jacobian, shape (dim, dim).
    jacobian: Py<PyArray2<f64>>,
    /// Eigenvalues by decreasing modulus, complex, shape (dim,).
    eigenvalues: Py<PyArray1<numpy::Complex64>>,
    /// Largest |λ|.
    spectral_radius: f64,
    /// "stable", "unstable" or "marginal".
    stability: &'static str,
    /// Total time of the n steps.
    period_time: f64,
    /// Total length of the n steps.
    period_length: f64,
}

#[pymethods]
impl PyGait {
    /// True if every eigenvalue is inside the unit circle (by the margin).
    #[getter]
    fn stable(&self) -> bool {
        self.stability == "stable"
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        let x: Vec<String> = self
            .x
            .bind(py)
            .to_vec()
            .unwrap_or_default()
            .iter()
            .map(|v| format!("{v:.10}"))
            .collect();
        format!(
            "Gait(x=[{}], period={}, spectral_radius={:.6}, stability='{}', period_time={:.6}, period_length={:.6})",
            x.join(", "),
            self.period,
            self.spectral_radius,
            self.stability,
            self.period_time,
            self.period_length
        )
    }
}

fn gait_obj<const N: usize>(py: Python<'_>, g: &stride::Gait<N>) -> PyGait {
    PyGait {
        x: arr1(py, g.x.as_slice()).unbind(),
        period: g.period,
        residual: g.residual,
        iterations: g.iterations,
        jacobian: smat(py, &g.jacobian).unbind(),
        eigenvalues: complex_array(py, &g.eigenvalues).unbind(),
        spectral_radius: g.spectral_radius,
        stability: stability_name(g.stability),
        period_time: g.period_time,
        period_length: g.period_length,
    }
}

/// A recorded simulation (`Walker.simulate`). Samples: ``t`` (n,), ``x`` (n, dim), ``q`` (n, dim/2)
/// positions and ``u`` (n, dim/2) rates (columns ``state_names[0::2]`` and ``[1::2]``), ``contact`` (n,)
/// int (0 single stance, 1 double stance), ``phase`` (n,) int (controller phase), ``step_index`` (n,) int
/// (which step each sample belongs to), ``points`` (n, k, 2) drawing coordinates (world frame: x forward, y
/// up; names in ``point_names``). A jump appears twice (before and after). Events: ``event_t`` (E,),
/// ``event_x`` (E, dim), ``event_name``, ``event_action`` (``"jumped"``, ``"stopped"``, ``"passed"``,
/// ``"recorded"``). Steps: ``step_t`` (S,) heel-strike times, ``step_time``, ``step_length``, ``step_x``
/// (S, dim). ``fall`` is None or ``{"kind", "t", "x"}``; ``stop`` the reason the run ended.
#[pyclass(frozen, get_all, name = "Simulation", module = "bipedyn._native")]
pub struct PySimulation {
    /// Sample times, shape (n,).
    t: Py<PyArray1<f64>>,
    /// States, shape (n, dim).
    x: Py<PyArray2<f64>>,
    /// Positions (even state columns), shape (n, dim/2).
    q: Py<PyArray2<f64>>,
    /// Rates (odd state columns), shape (n, dim/2).
    u: Py<PyArray2<f64>>,
    /// Contact state per sample (0 single, 1 double stance), shape (n,).
    contact: Py<PyArray1<i64>>,
    /// Controller phase per sample, shape (n,).
    phase: Py<PyArray1<i64>>,
    /// Step index per sample, shape (n,).
    step_index: Py<PyArray1<i64>>,
    /// Drawing points, shape (n, k, 2).
    points: Py<PyArray3<f64>>,
    /// Names of the k drawing points.
    point_names: Vec<String>,
    /// Names of the state components.
    state_names: Vec<String>,
    /// Event times, shape (E,).
    event_t: Py<PyArray1<f64>>,
    /// States at the events (before any reset), shape (E, dim).
    event_x: Py<PyArray2<f64>>,
    /// Guard names of the events.
    event_name: Vec<&'static str>,
    /// What each event did.
    event_action: Vec<&'static str>,
    /// Heel-strike times, shape (S,).
    step_t: Py<PyArray1<f64>>,
    /// Step durations, shape (S,).
    step_time: Py<PyArray1<f64>>,
    /// Step lengths, shape (S,).
    step_length: Py<PyArray1<f64>>,
    /// States just after each heel strike, shape (S, dim).
    step_x: Py<PyArray2<f64>>,
    /// The fall that ended the run early (None, or a dict with kind, t, x).
    fall: Py<PyAny>,
    /// Why the run ended: "steps_done", "fell" or "time_reached".
    stop: &'static str,
    /// Radius of the feet (for drawing).
    foot_radius: f64,
    /// Ground slope (rad).
    gamma: f64,
}

#[pymethods]
impl PySimulation {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Simulation(samples={}, steps={}, stop='{}')",
            self.t.bind(py).len()?,
            self.step_t.bind(py).len()?,
            self.stop
        ))
    }
}

fn action_name(a: EventAction) -> &'static str {
    match a {
        EventAction::Jumped => "jumped",
        EventAction::Stopped => "stopped",
        EventAction::Passed => "passed",
        EventAction::Recorded => "recorded",
    }
}

/// Data of one simulation computed without the GIL, turned into Python objects afterwards.
struct SimData<const N: usize> {
    walk: stride::Walk<N>,
    points: Vec<Vec<[f64; 2]>>,
    step_index: Vec<i64>,
    names: [&'static str; N],
    radius: f64,
    gamma: f64,
}

fn simulate_impl<W: Walker<N> + Geometry<N>, const N: usize>(
    w: &W,
    x0: &SVec<N>,
    steps: usize,
    dt: Option<f64>,
    opts: &StrideOptions,
) -> bipedyn_sim::Result<SimData<N>> {
    let output = match dt {
        None => Output::Steps,
        Some(dt) => Output::Every(dt),
    };
    let walk = stride::walk(w, x0, steps, output, opts)?;
    // Contact position of each step: the sum of the previous step lengths; within a step the contact rolls
    // by r (q1_start − q1).
    let r = w.foot_radius();
    let tr = &walk.trajectory;
    let mut points = Vec::new();
    bipedyn_sim::error::try_reserve(&mut points, tr.t.len(), "drawing points")?;
    let mut step_index = Vec::new();
    bipedyn_sim::error::try_reserve(&mut step_index, tr.t.len(), "step indices")?;
    let mut k = 0usize;
    let mut base = 0.0;
    let mut q1_start = x0[0];
    for (i, (&t, x)) in tr.t.iter().zip(&tr.x).enumerate() {
        // A sample at (or after) the k-th heel strike, post-jump side, belongs to step k + 1. The pre-jump
        // side is the sample just before its post-jump twin at the same time.
        while k < walk.steps.len() && t >= walk.steps[k].t_strike {
            let post_jump = t > walk.steps[k].t_strike || (i + 1 >= tr.t.len() || tr.t[i + 1] != t);
            if !post_jump {
                break;
            }
            base += walk.steps[k].step_length;
            q1_start = walk.steps[k].x[0];
            k += 1;
        }
        step_index.push(k as i64);
        points.push(w.points(x, base + r * (q1_start - x[0])));
    }
    Ok(SimData {
        walk,
        points,
        step_index,
        names: w.state_names(),
        radius: r,
        gamma: w.gamma(),
    })
}

fn sim_obj<const N: usize>(
    py: Python<'_>,
    d: SimData<N>,
    names: Vec<String>,
) -> PyResult<PySimulation> {
    let tr = &d.walk.trajectory;
    let n = tr.t.len();
    let half = N.div_ceil(2);
    let q = Array2::from_shape_fn((n, half), |(i, j)| tr.x[i][2 * j]).into_pyarray(py);
    let u = Array2::from_shape_fn((n, N / 2), |(i, j)| tr.x[i][2 * j + 1]).into_pyarray(py);
    let k = d.points.first().map(|p| p.len()).unwrap_or(names.len());
    let pts = Array3::from_shape_fn((n, k, 2), |(i, j, c)| d.points[i][j][c]).into_pyarray(py);
    let contact: Vec<i64> = tr
        .mode
        .iter()
        .map(|m| i64::from(m.contact == Contact::DoubleStance))
        .collect();
    let phase: Vec<i64> = tr.mode.iter().map(|m| i64::from(m.phase)).collect();
    let ex: Vec<SVec<N>> = tr.events.iter().map(|e| e.x).collect();
    let sx: Vec<SVec<N>> = d.walk.steps.iter().map(|s| s.x).collect();
    let fall = match &d.walk.fall {
        None => py.None(),
        Some(f) => {
            let dict = PyDict::new(py);
            dict.set_item("kind", fall_name(f.kind))?;
            dict.set_item("t", f.t)?;
            dict.set_item("x", arr1(py, f.x.as_slice()))?;
            dict.into_any().unbind()
        }
    };
    let stop = match (&d.walk.fall, tr.stop) {
        (Some(_), _) => "fell",
        (None, StopReason::TimeReached) => "time_reached",
        (None, _) => "steps_done",
    };
    Ok(PySimulation {
        t: arr1(py, &tr.t).unbind(),
        x: rows(py, &tr.x).unbind(),
        q: q.unbind(),
        u: u.unbind(),
        contact: Array1::from(contact).into_pyarray(py).unbind(),
        phase: Array1::from(phase).into_pyarray(py).unbind(),
        step_index: Array1::from(d.step_index).into_pyarray(py).unbind(),
        points: pts.unbind(),
        point_names: names,
        state_names: d.names.iter().map(|s| s.to_string()).collect(),
        event_t: Array1::from_iter(tr.events.iter().map(|e| e.t))
            .into_pyarray(py)
            .unbind(),
        event_x: rows(py, &ex).unbind(),
        event_name: tr.events.iter().map(|e| e.name).collect(),
        event_action: tr.events.iter().map(|e| action_name(e.action)).collect(),
        step_t: Array1::from_iter(d.walk.steps.iter().map(|s| s.t_strike))
            .into_pyarray(py)
            .unbind(),
        step_time: Array1::from_iter(d.walk.steps.iter().map(|s| s.step_time))
            .into_pyarray(py)
            .unbind(),
        step_length: Array1::from_iter(d.walk.steps.iter().map(|s| s.step_length))
            .into_pyarray(py)
            .unbind(),
        step_x: rows(py, &sx).unbind(),
        fall,
        stop,
        foot_radius: d.radius,
        gamma: d.gamma,
    })
}

/// A slope continuation (`Walker.continuation`): per point ``gamma`` (P,), ``x`` (P, dim), ``eigenvalues``
/// (P, dim) complex, ``spectral_radius`` (P,), ``stability`` (list of str), ``period_time``,
/// ``period_length`` (P,); ``bifurcations`` (list of ``(gamma, kind)`` with kind ``"period_doubling"``,
/// ``"fold"`` or ``"neimark_sacker"``); ``lost`` None, or ``(gamma, reason)`` where the branch was lost.
#[pyclass(frozen, get_all, name = "Branch", module = "bipedyn._native")]
pub struct PyBranch {
    /// Slopes, shape (P,).
    gamma: Py<PyArray1<f64>>,
    /// Fixed points, shape (P, dim).
    x: Py<PyArray2<f64>>,
    /// Eigenvalues, shape (P, dim), complex.
    eigenvalues: Py<PyArray2<numpy::Complex64>>,
    /// Largest |λ|, shape (P,).
    spectral_radius: Py<PyArray1<f64>>,
    /// Verdicts.
    stability: Vec<&'static str>,
    /// Step times, shape (P,).
    period_time: Py<PyArray1<f64>>,
    /// Step lengths, shape (P,).
    period_length: Py<PyArray1<f64>>,
    /// Bifurcations found: (gamma, kind).
    bifurcations: Vec<(f64, &'static str)>,
    /// Where and why the branch was lost, if it was.
    lost: Option<(f64, String)>,
}

#[pymethods]
impl PyBranch {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Branch(points={}, bifurcations={:?}, lost={:?})",
            self.gamma.bind(py).len()?,
            self.bifurcations,
            self.lost
        ))
    }
}

/// A bifurcation diagram (`Walker.bifurcation_diagram`): ``gamma`` (G,), ``stance_angles`` (G, record)
/// with NaN where the walker fell, ``period`` (G,) int (−1: no period found up to ``max_period``, or fell),
/// ``fell`` (list of None or fall kind), ``attractor`` (list: "periodic", "chaotic", "not converged" or
/// "fell": a slope without a period is chaotic when the largest Lyapunov exponent of the stride map along
/// its orbit exceeds 0.05 per stride, otherwise it has not converged yet) and ``lyapunov`` (G,) that exponent
/// (NaN for periodic slopes and falls).
#[pyclass(frozen, get_all, name = "Diagram", module = "bipedyn._native")]
pub struct PyDiagram {
    /// Slopes, shape (G,).
    gamma: Py<PyArray1<f64>>,
    /// Stance angle just after each recorded heel strike, shape (G, record).
    stance_angles: Py<PyArray2<f64>>,
    /// Detected period per slope (−1 for none), shape (G,).
    period: Py<PyArray1<i64>>,
    /// Fall kind per slope (None if it walked).
    fell: Vec<Option<&'static str>>,
    /// What each slope's strides are: "periodic", "chaotic", "not converged" or "fell".
    attractor: Vec<&'static str>,
    /// Largest Lyapunov exponent per stride of the slopes without a period (NaN otherwise), shape (G,).
    lyapunov: Py<PyArray1<f64>>,
}

#[pymethods]
impl PyDiagram {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("Diagram(slopes={})", self.gamma.bind(py).len()?))
    }
}

/// Strides of a batch (`Walker.stride_batch`): ``x`` (N, dim) the states after ``n`` strides (NaN rows where
/// the walker fell), ``fell`` (N,) bool, ``fall_kind`` (list of None or str), ``time`` and ``length`` (N,)
/// the total time and length of the strides taken.
#[pyclass(frozen, get_all, name = "StrideBatch", module = "bipedyn._native")]
pub struct PyStrideBatch {
    /// States after the strides, shape (N, dim); NaN where the walker fell.
    x: Py<PyArray2<f64>>,
    /// Whether each walker fell, shape (N,).
    fell: Py<PyArray1<bool>>,
    /// Fall kinds.
    fall_kind: Vec<Option<&'static str>>,
    /// Total time of the strides taken, shape (N,).
    time: Py<PyArray1<f64>>,
    /// Total length of the strides taken, shape (N,).
    length: Py<PyArray1<f64>>,
}

#[pymethods]
impl PyStrideBatch {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("StrideBatch(n={})", self.time.bind(py).len()?))
    }
}

// ---------------------------------------------------------------------------------------------------------
// Batches: work shared by an atomic counter among scoped threads; the calling thread keeps the GIL only to
// update the progress bar and to check for KeyboardInterrupt.

use std::sync::atomic::{AtomicUsize, Ordering};

use bipedyn_sim::interrupt::Interrupt;

use crate::watch::watched;

fn n_threads(requested: Option<usize>, n: usize, parallel: bool) -> PyResult<usize> {
    let avail = std::thread::available_parallelism()
        .map(|x| x.get())
        .unwrap_or(1);
    let t = match requested {
        Some(0) => {
            return Err(invalid_parameter(
                "threads",
                0.0,
                "must be ≥ 1 (None: all cores)",
            ));
        }
        Some(t) => t,
        None => avail,
    };
    Ok(if parallel { t.min(n).max(1) } else { 1 })
}

/// Runs `job(i, interrupt)` for i in 0..n on `threads` threads, the GIL released ([`watched`]); returns the
/// results in order. With `progress`, a tqdm bar counts the jobs done. On Ctrl-C the jobs stop within one
/// integrator step and the `KeyboardInterrupt` is raised. A panic in a worker becomes a `BipedynError`.
fn run_batch<T: Send>(
    py: Python<'_>,
    n: usize,
    threads: usize,
    progress: bool,
    desc: &str,
    job: &(dyn Fn(usize, Interrupt) -> T + Sync),
) -> PyResult<Vec<T>> {
    let next = AtomicUsize::new(0);
    let mut results = watched(py, progress.then_some((n, desc)), |watch| {
        let worker = || {
            let mut out = Vec::new();
            while !watch.interrupt.is_raised() {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                out.push((i, job(i, watch.interrupt)));
                if !watch.interrupt.is_raised() {
                    watch.done.fetch_add(1, Ordering::Relaxed);
                }
            }
            out
        };
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads).map(|_| s.spawn(worker)).collect();
            let mut all: Vec<(usize, T)> = Vec::with_capacity(n);
            for h in handles {
                match h.join() {
                    Ok(mut v) => all.append(&mut v),
                    Err(payload) => std::panic::resume_unwind(payload),
                }
            }
            all
        })
    })?;
    results.sort_by_key(|(i, _)| *i);
    Ok(results.into_iter().map(|(_, r)| r).collect())
}

/// `opts` with the interrupt of a watched call.
fn with_interrupt(opts: &StrideOptions, interrupt: Interrupt) -> StrideOptions {
    let mut o = *opts;
    o.ode.interrupt = interrupt;
    o
}

// ---------------------------------------------------------------------------------------------------------
// The Python classes.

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
    /// Keyword arguments that rebuild the walker (for repr and with_slope).
    kwargs: Vec<(String, String)>,
    class: &'static str,
}

impl PyWalker {
    fn x<const N: usize>(&self, x: &Bound<'_, PyAny>, what: &str) -> PyResult<SVec<N>> {
        let v = vec1(x, what)?;
        let s = svec::<N>(&v, what)?;
        if let Some((i, v)) = s.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(crate::errors::err(
                crate::errors::Kind::NonFinite,
                format!("{what}[{i}] = {v} is not finite"),
            ));
        }
        Ok(s)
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

    fn new(
        w: AnyWalker,
        opts: Option<PyRef<'_, PyStrideOptions>>,
        kwargs: Vec<(String, String)>,
        class: &'static str,
    ) -> Self {
        Self {
            w,
            opts: opts.map(|o| o.0).unwrap_or_default(),
            kwargs,
            class,
        }
    }
}

fn stride_outcome<W: Walker<N>, const N: usize>(
    w: &W,
    x: &SVec<N>,
    opts: &StrideOptions,
) -> bipedyn_sim::Result<StrideOutcome<N>> {
    stride::stride(w, x, opts)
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
        point_names(&self.w)
    }
    /// Radius of the feet (0 for point feet).
    #[getter]
    fn foot_radius(&self) -> f64 {
        with_walker!(&self.w, w, _N => Geometry::foot_radius(w))
    }
    /// The parameters as a dict (keyword arguments of the constructor).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        match &self.w {
            AnyWalker::Simplest(w) => d.set_item("gamma", w.params().gamma)?,
            AnyWalker::Compass(w) => {
                let p = w.params();
                for (k, v) in [
                    ("m_h", p.m_h),
                    ("m", p.m),
                    ("a", p.a),
                    ("b", p.b),
                    ("g", p.g),
                    ("gamma", p.gamma),
                    ("scuff_angle", p.scuff_angle),
                ] {
                    d.set_item(k, v)?;
                }
            }
            AnyWalker::Passive(w) => biped_params_dict(&d, w.params())?,
            AnyWalker::Powered(w) => biped_params_dict(&d, w.params())?,
            AnyWalker::Callable(w) => biped_params_dict(&d, w.params())?,
            AnyWalker::Rimless(w) => {
                let p = w.params();
                d.set_item("spokes", p.spokes)?;
                for (k, v) in [("l", p.l), ("g", p.g), ("gamma", p.gamma)] {
                    d.set_item(k, v)?;
                }
            }
        }
        Ok(d)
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
                let out = self.check(stride_outcome(w, &x, &self.opts))?;
                match out {
                    StrideOutcome::Step(s) => Ok(arr1(py, s.x.as_slice())),
                    StrideOutcome::Fall(f) => Err(sim_error(&bipedyn_sim::Error::Fell { during: "stride", kind: f.kind })),
                }
            })
        })
    }

    /// One stride with its details (a `Step`); a fall is a result here, not an exception.
    fn step(&self, py: Python<'_>, x: &Bound<'_, PyAny>) -> PyResult<PyStep> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x, "x")?;
                Ok(match self.check(stride_outcome(w, &x, &self.opts))? {
                    StrideOutcome::Step(s) => PyStep {
                        fell: false,
                        fall_kind: None,
                        x: arr1(py, s.x.as_slice()).unbind(),
                        x_strike: Some(arr1(py, s.x_strike.as_slice()).unbind()),
                        t: s.step_time,
                        step_length: s.step_length,
                        rhs_evals: s.stats.rhs_evals,
                    },
                    StrideOutcome::Fall(f) => PyStep {
                        fell: true,
                        fall_kind: Some(fall_name(f.kind)),
                        x: arr1(py, f.x.as_slice()).unbind(),
                        x_strike: None,
                        t: f.t,
                        step_length: f64::NAN,
                        rhs_evals: 0,
                    },
                })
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
                if n == 0 {
                    return Err(invalid_parameter("n", 0.0, "must be ≥ 1"));
                }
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
                let m = jacobian_method(&method, h)?;
                if n == 0 {
                    return Err(invalid_parameter("n", 0.0, "must be ≥ 1"));
                }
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
                let m = jacobian_method(&method, h)?;
                if n == 0 {
                    return Err(invalid_parameter("n", 0.0, "must be ≥ 1"));
                }
                let j = self.check(watched(py, None, |wt| stride::stride_jacobian(w, &x, n, m, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                let ev = stride::eigenvalues(&j).py()?;
                Ok(complex_array(py, &ev))
            })
        })
    }

    /// A fixed point of the n-step stride map (a gait) by Newton's method with a line search, from
    /// ``guess`` (default `guess()`), then its stride Jacobian (``jacobian``: "auto", "central" (with
    /// ``h``) or "variational") and eigenvalues. Raises `NotConverged`, or `Fell` if the guess falls.
    #[pyo3(signature = (guess=None, *, period=1, tol=1e-11, max_iter=40, jacobian=String::from("auto"), h=1e-5, margin=1e-6))]
    fn fixed_point(
        &self,
        py: Python<'_>,
        guess: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] period: usize,
        #[pyo3(from_py_with = crate::errors::arg)] tol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] max_iter: usize,
        #[pyo3(from_py_with = crate::errors::arg)] jacobian: String,
        #[pyo3(from_py_with = crate::errors::arg)] h: f64,
        #[pyo3(from_py_with = crate::errors::arg)] margin: f64,
    ) -> PyResult<PyGait> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = match guess {
                    Some(g) => self.x::<N>(g, "guess")?,
                    None => w.guess(),
                };
                if !(margin.is_finite() && margin >= 0.0) {
                    return Err(invalid_parameter("margin", margin, "must be finite and ≥ 0"));
                }
                let fp = FixedPointOptions {
                    period,
                    tol,
                    max_iter,
                    jacobian: jacobian_method(&jacobian, h)?,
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
    #[pyo3(signature = (x0, gamma_end, points=51, *, period=1, tol=1e-11, jacobian=String::from("auto"), bisections=30, progress=false))]
    fn continuation(
        &self,
        py: Python<'_>,
        x0: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma_end: f64,
        #[pyo3(from_py_with = crate::errors::arg)] points: usize,
        #[pyo3(from_py_with = crate::errors::arg)] period: usize,
        #[pyo3(from_py_with = crate::errors::arg)] tol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] jacobian: String,
        #[pyo3(from_py_with = crate::errors::arg)] bisections: usize,
        #[pyo3(from_py_with = crate::errors::arg)] progress: bool,
    ) -> PyResult<PyBranch> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x0, "x0")?;
                let o = ContinuationOptions {
                    gamma_start: w.slope(),
                    gamma_end,
                    points,
                    fixed: FixedPointOptions { period, tol, jacobian: jacobian_method(&jacobian, 1e-5)?, ..FixedPointOptions::default() },
                    stride: self.opts,
                    bisections,
                };
                let branch = self.check(watched(py, progress.then_some((points, "continuation")), |wt| {
                    let o = ContinuationOptions { stride: with_interrupt(&o.stride, wt.interrupt), ..o };
                    continue_in_slope(w, &x, &o, &mut |i, _| wt.done.store(i, Ordering::Relaxed))
                })?)?;
                let p = &branch.points;
                let np_ = p.len();
                let eig = Array2::from_shape_fn((np_, N), |(i, j)| {
                    let z = p[i].gait.eigenvalues.get(j).copied().unwrap_or(nalgebra::Complex::new(f64::NAN, f64::NAN));
                    numpy::Complex64::new(z.re, z.im)
                });
                let xs: Vec<SVec<N>> = p.iter().map(|b| b.gait.x).collect();
                Ok(PyBranch {
                    gamma: Array1::from_iter(p.iter().map(|b| b.gamma)).into_pyarray(py).unbind(),
                    x: rows(py, &xs).unbind(),
                    eigenvalues: eig.into_pyarray(py).unbind(),
                    spectral_radius: Array1::from_iter(p.iter().map(|b| b.gait.spectral_radius)).into_pyarray(py).unbind(),
                    stability: p.iter().map(|b| stability_name(b.gait.stability)).collect(),
                    period_time: Array1::from_iter(p.iter().map(|b| b.gait.period_time)).into_pyarray(py).unbind(),
                    period_length: Array1::from_iter(p.iter().map(|b| b.gait.period_length)).into_pyarray(py).unbind(),
                    bifurcations: branch.bifurcations.iter().map(|b| (b.gamma, match b.kind {
                        BifurcationKind::PeriodDoubling => "period_doubling",
                        BifurcationKind::Fold => "fold",
                        BifurcationKind::NeimarkSacker => "neimark_sacker",
                    })).collect(),
                    lost: branch.lost.clone(),
                })
            })
        })
    }

    /// A bifurcation diagram by long forward simulation: at each slope of ``gammas`` (visited in order, each
    /// from the previous attractor; the first from ``x0``, default `guess()`), ``transient`` strides are
    /// discarded and ``record`` recorded; the period is detected to ``period_tol``. ``progress=True`` shows a
    /// tqdm bar. Returns a `Diagram`.
    #[pyo3(signature = (gammas, x0=None, *, transient=300, record=64, period_tol=1e-6, max_period=32, progress=false))]
    fn bifurcation_diagram(
        &self,
        py: Python<'_>,
        gammas: &Bound<'_, PyAny>,
        x0: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] transient: usize,
        #[pyo3(from_py_with = crate::errors::arg)] record: usize,
        #[pyo3(from_py_with = crate::errors::arg)] period_tol: f64,
        #[pyo3(from_py_with = crate::errors::arg)] max_period: usize,
        #[pyo3(from_py_with = crate::errors::arg)] progress: bool,
    ) -> PyResult<PyDiagram> {
        guard(|| {
            with_walker!(&self.w, w, N => {
                let gs = vec1(gammas, "gammas")?;
                bipedyn_core::error::check_finite("gammas", &gs).map_err(|e| crate::errors::core_error(&e))?;
                let first = match gs.first() {
                    Some(g) => w.with_slope(*g).py()?,
                    None => return Err(size_mismatch("gammas", "at least one slope", "none")),
                };
                let x = match x0 {
                    Some(g) => self.x::<N>(g, "x0")?,
                    None => first.guess(),
                };
                let o = DiagramOptions { gammas: gs.clone(), transient, record, period_tol, max_period, stride: self.opts };
                let cols = self.check(watched(py, progress.then_some((gs.len(), "bifurcation diagram")), |wt| {
                    let o = DiagramOptions { stride: with_interrupt(&o.stride, wt.interrupt), ..o };
                    bifurcation_diagram(w, &x, &o, &mut |i, _| wt.done.store(i, Ordering::Relaxed))
                })?)?;
                let sa = Array2::from_shape_fn((cols.len(), record), |(i, j)| cols[i].stance_angles.get(j).copied().unwrap_or(f64::NAN));
                Ok(PyDiagram {
                    gamma: Array1::from_iter(cols.iter().map(|c| c.gamma)).into_pyarray(py).unbind(),
                    stance_angles: sa.into_pyarray(py).unbind(),
                    period: Array1::from_iter(cols.iter().map(|c| c.period.map(|p| p as i64).unwrap_or(-1))).into_pyarray(py).unbind(),
                    fell: cols.iter().map(|c| c.fell.map(fall_name)).collect(),
                    attractor: cols.iter().map(|c| match c.attractor {
                        Attractor::Periodic(_) => "periodic",
                        Attractor::Chaotic { .. } => "chaotic",
                        Attractor::NotConverged { .. } => "not converged",
                        Attractor::Fell => "fell",
                    }).collect(),
                    lyapunov: Array1::from_iter(cols.iter().map(|c| match c.attractor {
                        Attractor::Chaotic { lyapunov } | Attractor::NotConverged { lyapunov } => lyapunov,
                        _ => f64::NAN,
                    })).into_pyarray(py).unbind(),
                })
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
            if let Some(dt) = dt {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(invalid_parameter("dt", dt, "must be finite and > 0"));
                }
            }
            with_walker!(&self.w, w, N => {
                let x = self.x::<N>(x0, "x0")?;
                let d = self.check(watched(py, None, |wt| simulate_impl(w, &x, steps, dt, &with_interrupt(&self.opts, wt.interrupt)))?)?;
                sim_obj(py, d, point_names(&self.w))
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
                bipedyn_sim::error::finite("contact", contact).py()?;
                let p = w.points(&x, contact);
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
                if n == 0 {
                    return Err(invalid_parameter("n", 0.0, "must be ≥ 1"));
                }
                if let Some((i, v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(crate::errors::err(crate::errors::Kind::NonFinite, format!("X[{}, {}] = {v} is not finite", i / N, i % N)));
                }
                let th = n_threads(threads, rows_n, self.w.parallel())?;
                let opts = self.opts;
                let job = |i: usize, interrupt: Interrupt| {
                    let x = SVec::<N>::from_column_slice(&data[i * N..(i + 1) * N]);
                    stride::stride_n(w, &x, n, &with_interrupt(&opts, interrupt))
                };
                let res = run_batch(py, rows_n, th, progress, "strides", &job)?;
                if let Some(e) = self.w.python_error() {
                    return Err(e);
                }
                let mut out = vec![f64::NAN; rows_n * N];
                let mut fell = vec![false; rows_n];
                let mut kinds = vec![None; rows_n];
                let mut time = vec![f64::NAN; rows_n];
                let mut length = vec![f64::NAN; rows_n];
                for (i, r) in res.into_iter().enumerate() {
                    let m = r.py()?;
                    time[i] = m.time;
                    length[i] = m.length;
                    match m.last {
                        StrideOutcome::Step(s) => out[i * N..(i + 1) * N].copy_from_slice(s.x.as_slice()),
                        StrideOutcome::Fall(f) => {
                            fell[i] = true;
                            kinds[i] = Some(fall_name(f.kind));
                        }
                    }
                }
                Ok(PyStrideBatch {
                    x: Array2::from_shape_fn((rows_n, N), |(i, j)| out[i * N + j]).into_pyarray(py).unbind(),
                    fell: Array1::from(fell).into_pyarray(py).unbind(),
                    fall_kind: kinds,
                    time: Array1::from(time).into_pyarray(py).unbind(),
                    length: Array1::from(length).into_pyarray(py).unbind(),
                })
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
            if let Some(dt) = dt {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(invalid_parameter("dt", dt, "must be finite and > 0"));
                }
            }
            with_walker!(&self.w, w, N => {
                let (rows_n, _, data) = convert::mat2(X, "X", Some(N))?;
                if let Some((i, v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                    return Err(crate::errors::err(crate::errors::Kind::NonFinite, format!("X[{}, {}] = {v} is not finite", i / N, i % N)));
                }
                let th = n_threads(threads, rows_n, self.w.parallel())?;
                let opts = self.opts;
                let job = |i: usize, interrupt: Interrupt| {
                    let x = SVec::<N>::from_column_slice(&data[i * N..(i + 1) * N]);
                    simulate_impl(w, &x, steps, dt, &with_interrupt(&opts, interrupt))
                };
                let res = run_batch(py, rows_n, th, progress, "simulations", &job)?;
                if let Some(e) = self.w.python_error() {
                    return Err(e);
                }
                res.into_iter().map(|r| sim_obj(py, r.py()?, point_names(&self.w))).collect()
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
            let w = me.w.with_slope(gamma)?;
            let mut kwargs = me.kwargs.clone();
            for kv in kwargs.iter_mut() {
                if kv.0 == "gamma" {
                    kv.1 = format!("{gamma:?}");
                }
            }
            let base = PyWalker {
                w,
                opts: me.opts,
                kwargs,
                class: me.class,
            };
            subclass_instance(slf.py(), base)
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
            kwargs: me.kwargs.clone(),
            class: me.class,
        };
        subclass_instance(slf.py(), base)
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

    fn __repr__(&self) -> String {
        let args: Vec<String> = self
            .kwargs
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("{}({})", self.class, args.join(", "))
    }
}

fn biped_params_dict(d: &Bound<'_, PyDict>, p: &BipedParams) -> PyResult<()> {
    for (k, v) in [
        ("M", p.M),
        ("m", p.m),
        ("I", p.I),
        ("l", p.l),
        ("c", p.c),
        ("w", p.w),
        ("r", p.r),
        ("d", p.d),
        ("g", p.g),
        ("gamma", p.gamma),
        ("scuff_angle", p.scuff_angle),
    ] {
        d.set_item(k, v)?;
    }
    Ok(())
}

fn fmt_kwargs(pairs: &[(&str, f64)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), format!("{v:?}")))
        .collect()
}

/// An instance of the Python subclass that `base.class` names, wrapping `base`.
fn subclass_instance(py: Python<'_>, base: PyWalker) -> PyResult<Py<PyAny>> {
    let class = base.class;
    let init = PyClassInitializer::from(base);
    Ok(match class {
        "SimplestWalker" => Py::new(py, init.add_subclass(PySimplestWalker))?.into_any(),
        "CompassGait" => Py::new(py, init.add_subclass(PyCompassGait))?.into_any(),
        "Biped" => Py::new(py, init.add_subclass(PyBiped))?.into_any(),
        _ => Py::new(py, init.add_subclass(PyRimlessWheel))?.into_any(),
    })
}

/// Garcia, Chatterjee, Ruina & Coleman's simplest walker (1998): a point mass at the hip, infinitesimal feet,
/// unit legs, time in units of √(l/g); state ``[theta, theta_dot, phi, phi_dot]``. ``gamma`` is the slope
/// (rad), default 0.009 (the paper's). ``options``: a `StrideOptions`.
#[pyclass(extends = PyWalker, frozen, name = "SimplestWalker", module = "bipedyn._native")]
pub struct PySimplestWalker;

#[pymethods]
impl PySimplestWalker {
    #[new]
    #[pyo3(signature = (*, gamma=None, options=None))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] gamma: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let defaults = SimplestParams::default();
            let gamma = gamma.unwrap_or(defaults.gamma);
            let w = SimplestWalker::new(SimplestParams { gamma }).py()?;
            Ok(PyClassInitializer::from(PyWalker::new(
                AnyWalker::Simplest(w),
                options,
                fmt_kwargs(&[("gamma", gamma)]),
                "SimplestWalker",
            ))
            .add_subclass(Self))
        })
    }
}

/// Goswami, Thuilot & Espiau's compass gait (1998): hip mass ``m_h``, leg masses ``m`` at ``a`` from the foot
/// and ``b`` from the hip, gravity ``g``, slope ``gamma``; state ``[q1, u1, q3, u3]``. Defaults: their
/// nominal walker (10, 5, 0.5, 0.5, 9.81, 3°).
#[pyclass(extends = PyWalker, frozen, name = "CompassGait", module = "bipedyn._native")]
pub struct PyCompassGait;

#[pymethods]
impl PyCompassGait {
    #[new]
    #[pyo3(signature = (*, m_h=None, m=None, a=None, b=None, g=None, gamma=None, scuff_angle=None, options=None))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] m_h: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] m: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] a: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] b: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] g: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] scuff_angle: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let defaults = CompassParams::default();
            let m_h = m_h.unwrap_or(defaults.m_h);
            let m = m.unwrap_or(defaults.m);
            let a = a.unwrap_or(defaults.a);
            let b = b.unwrap_or(defaults.b);
            let g = g.unwrap_or(defaults.g);
            let gamma = gamma.unwrap_or(defaults.gamma);
            let scuff_angle = scuff_angle.unwrap_or(defaults.scuff_angle);
            let w = CompassGait::new(CompassParams {
                m_h,
                m,
                a,
                b,
                g,
                gamma,
                scuff_angle,
            })
            .py()?;
            let kw = fmt_kwargs(&[
                ("m_h", m_h),
                ("m", m),
                ("a", a),
                ("b", b),
                ("g", g),
                ("gamma", gamma),
                ("scuff_angle", scuff_angle),
            ]);
            Ok(PyClassInitializer::from(PyWalker::new(
                AnyWalker::Compass(w),
                options,
                kw,
                "CompassGait",
            ))
            .add_subclass(Self))
        })
    }
}

/// The paper's general planar biped (section VI, after the Cornell "simpler walking model" program): hip mass
/// ``M``; legs of mass ``m``, inertia ``I`` about their centre of mass, length ``l``, centre of mass ``c`` from
/// the hip along the leg and ``w`` forward of it; round feet of radius ``r`` whose centre is ``d`` beyond the
/// ankle; gravity ``g``; slope ``gamma``; knees locked. State ``[q1, u1, q3, u3]``. Defaults: the paper's
/// slope case (M = 1000, m = 1, I = 0, l = 1, w = 0, c = 1, r = 0, d = 0, g = 1, γ = 0.009).
///
/// ``controller``: None (passive), a `HipPD`, or a Python callable ``f(t, x) -> hip torque`` (slower: the
/// GIL is taken at every evaluation). `Biped.paper_flat_ground()` is the paper's powered flat-ground walker.
#[pyclass(extends = PyWalker, frozen, name = "Biped", module = "bipedyn._native")]
pub struct PyBiped;

#[pymethods]
impl PyBiped {
    #[new]
    #[pyo3(signature = (*, M=None, m=None, I=None, l=None, c=None, w=None, r=None, d=None, g=None, gamma=None, scuff_angle=None, controller=None, options=None))]
    #[allow(non_snake_case)]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] M: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] m: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] I: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] l: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] c: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] w: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] r: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] d: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] g: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] scuff_angle: Option<f64>,
        controller: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let defaults = BipedParams::default();
            let M = M.unwrap_or(defaults.M);
            let m = m.unwrap_or(defaults.m);
            let I = I.unwrap_or(defaults.I);
            let l = l.unwrap_or(defaults.l);
            let c = c.unwrap_or(defaults.c);
            let w = w.unwrap_or(defaults.w);
            let r = r.unwrap_or(defaults.r);
            let d = d.unwrap_or(defaults.d);
            let g = g.unwrap_or(defaults.g);
            let gamma = gamma.unwrap_or(defaults.gamma);
            let scuff_angle = scuff_angle.unwrap_or(defaults.scuff_angle);
            let p = BipedParams {
                M,
                m,
                I,
                l,
                c,
                w,
                r,
                d,
                g,
                gamma,
                scuff_angle,
            };
            let mut kw = fmt_kwargs(&[
                ("M", M),
                ("m", m),
                ("I", I),
                ("l", l),
                ("c", c),
                ("w", w),
                ("r", r),
                ("d", d),
                ("g", g),
                ("gamma", gamma),
                ("scuff_angle", scuff_angle),
            ]);
            let walker = match controller {
                None => {
                    kw.push(("controller".into(), "None".into()));
                    AnyWalker::Passive(Biped::passive(p).py()?)
                }
                Some(c) => {
                    if let Ok(pd) = c.cast::<PyHipPd>() {
                        let pd = pd.get();
                        kw.push(("controller".into(), pd.__repr__()));
                        AnyWalker::Powered(Biped::new(p, pd.0).py()?)
                    } else if c.is_callable() {
                        kw.push((
                            "controller".into(),
                            c.repr()
                                .map(|r| r.to_string())
                                .unwrap_or_else(|_| "<callable>".into()),
                        ));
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
            };
            Ok(
                PyClassInitializer::from(PyWalker::new(walker, options, kw, "Biped"))
                    .add_subclass(Self),
            )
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
        let p = BipedParams::flat_ground();
        let kw = PyDict::new(py);
        for (k, v) in [
            ("M", p.M),
            ("m", p.m),
            ("I", p.I),
            ("l", p.l),
            ("c", p.c),
            ("w", p.w),
            ("r", p.r),
            ("d", p.d),
            ("g", p.g),
            ("gamma", p.gamma),
            ("scuff_angle", p.scuff_angle),
        ] {
            kw.set_item(k, v)?;
        }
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
/// ``l`` around a point mass, gravity ``g``, slope ``gamma``; state ``[theta, theta_dot]``. Defaults (those of
/// the Rust `RimlessParams::default()`, as for every walker here): 10 spokes, l = g = 1, γ = 0.08.
/// `fixed_point_closed_form()` gives the exact gait for checking.
#[pyclass(extends = PyWalker, frozen, name = "RimlessWheel", module = "bipedyn._native")]
pub struct PyRimlessWheel;

#[pymethods]
impl PyRimlessWheel {
    #[new]
    #[pyo3(signature = (*, spokes=None, l=None, g=None, gamma=None, options=None))]
    fn new(
        #[pyo3(from_py_with = crate::errors::arg)] spokes: Option<u32>,
        #[pyo3(from_py_with = crate::errors::arg)] l: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] g: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] gamma: Option<f64>,
        #[pyo3(from_py_with = crate::errors::arg)] options: Option<PyRef<'_, PyStrideOptions>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        guard(|| {
            let defaults = RimlessParams::default();
            let spokes = spokes.unwrap_or(defaults.spokes);
            let l = l.unwrap_or(defaults.l);
            let g = g.unwrap_or(defaults.g);
            let gamma = gamma.unwrap_or(defaults.gamma);
            let w = RimlessWheel::new(RimlessParams {
                spokes,
                l,
                g,
                gamma,
            })
            .py()?;
            let mut kw = vec![("spokes".to_string(), spokes.to_string())];
            kw.extend(fmt_kwargs(&[("l", l), ("g", g), ("gamma", gamma)]));
            Ok(PyClassInitializer::from(PyWalker::new(
                AnyWalker::Rimless(w),
                options,
                kw,
                "RimlessWheel",
            ))
            .add_subclass(Self))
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
