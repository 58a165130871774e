//! Result objects of the walker methods, converted from bipedyn-sim's results (names of enums by their
//! `as_str`).

use bipedyn_sim::continuation::{Attractor, Branch, DiagramColumn};
use bipedyn_sim::drawing::DrawnWalk;
use bipedyn_sim::math::{SMat, SVec};
use bipedyn_sim::stride::{self, MultiStride, StrideOutcome};
use bipedyn_sim::walkers::Contact;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::arr1;
use crate::errors::size_mismatch;

pub(crate) fn complex_array<'py>(
    py: Python<'py>,
    z: &[nalgebra::Complex<f64>],
) -> Bound<'py, PyArray1<numpy::Complex64>> {
    Array1::from_iter(z.iter().map(|c| numpy::Complex64::new(c.re, c.im))).into_pyarray(py)
}

pub(crate) fn smat<'py, const N: usize>(py: Python<'py>, m: &SMat<N>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((N, N), |(i, j)| m[(i, j)]).into_pyarray(py)
}

pub(crate) fn rows<'py, const N: usize>(
    py: Python<'py>,
    xs: &[SVec<N>],
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((xs.len(), N), |(i, j)| xs[i][j]).into_pyarray(py)
}

pub(crate) fn svec<const N: usize>(x: &[f64], what: &str) -> PyResult<SVec<N>> {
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

pub(crate) fn gait_obj<const N: usize>(py: Python<'_>, g: &stride::Gait<N>) -> PyGait {
    PyGait {
        x: arr1(py, g.x.as_slice()).unbind(),
        period: g.period,
        residual: g.residual,
        iterations: g.iterations,
        jacobian: smat(py, &g.jacobian).unbind(),
        eigenvalues: complex_array(py, &g.eigenvalues).unbind(),
        spectral_radius: g.spectral_radius,
        stability: g.stability.as_str(),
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

/// A `Simulation` from a drawn walk of a walker with state names `state_names`, drawing points `names`,
/// feet of radius `radius` on slope `gamma`.
pub(crate) struct SimMeta {
    pub(crate) state_names: Vec<String>,
    pub(crate) point_names: Vec<String>,
    pub(crate) radius: f64,
    pub(crate) gamma: f64,
}

pub(crate) fn sim_obj<const N: usize>(
    py: Python<'_>,
    d: DrawnWalk<N>,
    meta: &SimMeta,
) -> PyResult<PySimulation> {
    let names = meta.point_names.clone();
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
            dict.set_item("kind", f.kind.as_str())?;
            dict.set_item("t", f.t)?;
            dict.set_item("x", arr1(py, f.x.as_slice()))?;
            dict.into_any().unbind()
        }
    };
    let stop = d.walk.end().as_str();
    let step_index: Vec<i64> = d.step_index.iter().map(|&k| k as i64).collect();
    Ok(PySimulation {
        t: arr1(py, &tr.t).unbind(),
        x: rows(py, &tr.x).unbind(),
        q: q.unbind(),
        u: u.unbind(),
        contact: Array1::from(contact).into_pyarray(py).unbind(),
        phase: Array1::from(phase).into_pyarray(py).unbind(),
        step_index: Array1::from(step_index).into_pyarray(py).unbind(),
        points: pts.unbind(),
        point_names: names,
        state_names: meta.state_names.clone(),
        event_t: Array1::from_iter(tr.events.iter().map(|e| e.t))
            .into_pyarray(py)
            .unbind(),
        event_x: rows(py, &ex).unbind(),
        event_name: tr.events.iter().map(|e| e.name).collect(),
        event_action: tr.events.iter().map(|e| e.action.as_str()).collect(),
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
        foot_radius: meta.radius,
        gamma: meta.gamma,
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

/// A `Branch` from a slope continuation.
pub(crate) fn branch_obj<const N: usize>(py: Python<'_>, branch: &Branch<N>) -> PyBranch {
    let p = &branch.points;
    let np_ = p.len();
    let eig = Array2::from_shape_fn((np_, N), |(i, j)| {
        let z = p[i]
            .gait
            .eigenvalues
            .get(j)
            .copied()
            .unwrap_or(nalgebra::Complex::new(f64::NAN, f64::NAN));
        numpy::Complex64::new(z.re, z.im)
    });
    let xs: Vec<SVec<N>> = p.iter().map(|b| b.gait.x).collect();
    let col = |f: &dyn Fn(&bipedyn_sim::continuation::BranchPoint<N>) -> f64| {
        Array1::from_iter(p.iter().map(f)).into_pyarray(py).unbind()
    };
    PyBranch {
        gamma: col(&|b| b.gamma),
        x: rows(py, &xs).unbind(),
        eigenvalues: eig.into_pyarray(py).unbind(),
        spectral_radius: col(&|b| b.gait.spectral_radius),
        stability: p.iter().map(|b| b.gait.stability.as_str()).collect(),
        period_time: col(&|b| b.gait.period_time),
        period_length: col(&|b| b.gait.period_length),
        bifurcations: branch
            .bifurcations
            .iter()
            .map(|b| (b.gamma, b.kind.as_str()))
            .collect(),
        lost: branch.lost.clone(),
    }
}

/// A `Diagram` from the columns of a bifurcation diagram with `record` recorded strides.
pub(crate) fn diagram_obj(py: Python<'_>, cols: &[DiagramColumn], record: usize) -> PyDiagram {
    let sa = Array2::from_shape_fn((cols.len(), record), |(i, j)| {
        cols[i].stance_angles.get(j).copied().unwrap_or(f64::NAN)
    });
    PyDiagram {
        gamma: Array1::from_iter(cols.iter().map(|c| c.gamma))
            .into_pyarray(py)
            .unbind(),
        stance_angles: sa.into_pyarray(py).unbind(),
        period: Array1::from_iter(
            cols.iter()
                .map(|c| c.period.map(|p| p as i64).unwrap_or(-1)),
        )
        .into_pyarray(py)
        .unbind(),
        fell: cols.iter().map(|c| c.fell.map(|k| k.as_str())).collect(),
        attractor: cols.iter().map(|c| c.attractor.as_str()).collect(),
        lyapunov: Array1::from_iter(cols.iter().map(|c| match c.attractor {
            Attractor::Chaotic { lyapunov } | Attractor::NotConverged { lyapunov } => lyapunov,
            _ => f64::NAN,
        }))
        .into_pyarray(py)
        .unbind(),
    }
}

/// A `StrideBatch` from the per-row results of a stride batch (the first error is raised).
pub(crate) fn batch_obj<const N: usize>(
    py: Python<'_>,
    res: Vec<bipedyn_sim::Result<MultiStride<N>>>,
) -> PyResult<PyStrideBatch> {
    use super::SimPy;
    let rows_n = res.len();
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
                kinds[i] = Some(f.kind.as_str());
            }
        }
    }
    Ok(PyStrideBatch {
        x: Array2::from_shape_fn((rows_n, N), |(i, j)| out[i * N + j])
            .into_pyarray(py)
            .unbind(),
        fell: Array1::from(fell).into_pyarray(py).unbind(),
        fall_kind: kinds,
        time: Array1::from(time).into_pyarray(py).unbind(),
        length: Array1::from(length).into_pyarray(py).unbind(),
    })
}

/// A `Step` from one stride's outcome.
pub(crate) fn step_obj<const N: usize>(py: Python<'_>, out: &StrideOutcome<N>) -> PyStep {
    match out {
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
            fall_kind: Some(f.kind.as_str()),
            x: arr1(py, f.x.as_slice()).unbind(),
            x_strike: None,
            t: f.t,
            step_length: f64::NAN,
            rhs_evals: 0,
        },
    }
}
