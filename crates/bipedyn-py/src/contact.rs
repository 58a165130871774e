//! Constrained and impulse dynamics (issue 13, item 1): `Model.constrained_dynamics` and
//! `Model.impulse_dynamics`, thin wrappers of `bipedyn_core::algorithm::contact` (conversions only).

use bipedyn_core::algorithm::contact::{
    constrained_dynamics, impulse_dynamics, Baumgarte, Contact, ContactData, ContactKind,
    ProximalSettings,
};
use bipedyn_core::ReferenceFrame;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::convert::{arr1, vec1};
use crate::errors::{guard, named, type_error, IntoPy};
use crate::model::PyModel;

/// Two float arrays: `(ddq, forces)` or `(v_after, impulses)`.
type Pair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

const CONTACT_SHAPE: &str =
    "each contact must be a tuple (frame, kind) or (frame, kind, reference) of strings, e.g. (\"left_sole\", \"6d\")";

/// `str` of one tuple entry, else an `ArgumentTypeError`.
fn entry(ob: &Bound<'_, PyAny>) -> PyResult<String> {
    match ob.cast::<PyString>() {
        Ok(s) => Ok(s.to_cow()?.into_owned()),
        Err(_) => Err(type_error(CONTACT_SHAPE)),
    }
}

impl PyModel {
    /// The core's contacts from `[(frame, kind[, reference]), …]`, anchored at `anchor_q`'s placements if given.
    fn contacts(
        &self,
        contacts: &Bound<'_, PyAny>,
        anchor_q: Option<&[f64]>,
    ) -> PyResult<Vec<Contact>> {
        if contacts.is_instance_of::<PyString>() {
            return Err(type_error(
                "contacts must be a sequence of tuples (frame, kind[, reference]), not a string",
            ));
        }
        let mut out = Vec::new();
        for item in contacts.try_iter().map_err(|_| type_error(CONTACT_SHAPE))? {
            let item = item?;
            if item.is_instance_of::<PyString>() {
                return Err(type_error(CONTACT_SHAPE));
            }
            let parts: Vec<Bound<'_, PyAny>> = match item.try_iter() {
                Ok(it) => it.collect::<PyResult<_>>()?,
                Err(_) => return Err(type_error(CONTACT_SHAPE)),
            };
            if !(2..=3).contains(&parts.len()) {
                return Err(type_error(CONTACT_SHAPE));
            }
            let frame = entry(&parts[0])?;
            let kind: ContactKind = named("contact kind", &entry(&parts[1])?)?;
            let reference: ReferenceFrame = match parts.get(2) {
                Some(r) => named("reference", &entry(r)?)?,
                None => ReferenceFrame::Local,
            };
            let mut c = Contact::new(&self.model, &frame, kind, reference).py()?;
            if let Some(q0) = anchor_q {
                let m = bipedyn_core::frame_placement(&self.model, &mut self.data(), q0, c.frame())
                    .py()?;
                c = c.with_anchor(m).py()?;
            }
            out.push(c);
        }
        Ok(out)
    }
}

#[pymethods]
impl PyModel {
    /// Forward dynamics under rigid contact constraints: ``(ddq, forces)`` with ``M ddq + h = tau + Jᵀ forces``
    /// and ``J ddq + J̇ v = −kd J v − kp e`` (Pinocchio's ``constraintDynamics``; see the Rust docs of
    /// ``bipedyn_core::algorithm::contact`` for the equations and the method).
    ///
    /// ``contacts``: a sequence of ``(frame, kind)`` or ``(frame, kind, reference)``: ``kind`` ``"3d"`` (the
    /// frame origin's linear velocity; force in N) or ``"6d"`` (the frame's whole twist, a flat sole; force N
    /// then moment about the origin N·m); ``reference`` ``"local"`` (default: rows and forces in the frame's
    /// axes, Pinocchio's LOCAL) or ``"world"`` (root axes, LOCAL_WORLD_ALIGNED). ``baumgarte = (kp, kd)``
    /// (1/s², 1/s, ≥ 0); ``anchor_q``: the configuration whose frame placements the ``kp`` term holds the
    /// contacts at (default: none, no position term). ``mu > 0`` resolves redundant contacts by the proximal
    /// iteration (least-norm forces; ``tolerance`` on ``‖J ddq + γ‖∞``, ``max_iterations``); with ``mu = 0``
    /// they raise ``Singular``. Returns ``ddq`` (nv,) and ``forces`` (3 or 6 per contact, in order).
    #[pyo3(signature = (q, v, tau, contacts, *, baumgarte=(0.0, 0.0), anchor_q=None, mu=0.0, tolerance=1e-12, max_iterations=100))]
    #[allow(clippy::too_many_arguments)]
    fn constrained_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        contacts: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] baumgarte: (f64, f64),
        anchor_q: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = crate::errors::arg)] mu: f64,
        #[pyo3(from_py_with = crate::errors::arg)] tolerance: f64,
        #[pyo3(from_py_with = crate::errors::arg)] max_iterations: usize,
    ) -> PyResult<Pair<'py>> {
        guard(|| {
            let (q, v, tau) = (self.q(q)?, self.v(v, "v")?, self.v(tau, "tau")?);
            let anchor = anchor_q.map(|a| vec1(a, "anchor_q")).transpose()?;
            let contacts = self.contacts(contacts, anchor.as_deref())?;
            let mut cd = ContactData::new(&self.model, contacts).py()?;
            let gains = Baumgarte {
                kp: baumgarte.0,
                kd: baumgarte.1,
            };
            let prox = ProximalSettings {
                mu,
                tolerance,
                max_iterations,
            };
            constrained_dynamics(
                &self.model,
                &mut self.data(),
                &mut cd,
                &q,
                &v,
                &tau,
                &gains,
                &prox,
            )
            .py()?;
            Ok((
                arr1(py, cd.ddq().as_slice()),
                arr1(py, cd.forces().as_slice()),
            ))
        })
    }

    /// Impulse dynamics of a rigid impact (touch-down): ``(v_after, impulses)`` with
    /// ``M (v_after − v) = Jᵀ impulses`` and ``J v_after = −restitution · J v`` (Pinocchio's
    /// ``impulseDynamics``). ``contacts``, ``mu``, ``tolerance``, ``max_iterations`` as in
    /// `constrained_dynamics`; ``restitution`` in [0, 1] (0: the contacts stick). Impulses in N·s (N·m·s for
    /// moments), 3 or 6 per contact.
    #[pyo3(signature = (q, v, contacts, *, restitution=0.0, mu=0.0, tolerance=1e-12, max_iterations=100))]
    #[allow(clippy::too_many_arguments)]
    fn impulse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        contacts: &Bound<'py, PyAny>,
        #[pyo3(from_py_with = crate::errors::arg)] restitution: f64,
        #[pyo3(from_py_with = crate::errors::arg)] mu: f64,
        #[pyo3(from_py_with = crate::errors::arg)] tolerance: f64,
        #[pyo3(from_py_with = crate::errors::arg)] max_iterations: usize,
    ) -> PyResult<Pair<'py>> {
        guard(|| {
            let (q, v) = (self.q(q)?, self.v(v, "v_before")?);
            let contacts = self.contacts(contacts, None)?;
            let mut cd = ContactData::new(&self.model, contacts).py()?;
            let prox = ProximalSettings {
                mu,
                tolerance,
                max_iterations,
            };
            impulse_dynamics(
                &self.model,
                &mut self.data(),
                &mut cd,
                &q,
                &v,
                restitution,
                &prox,
            )
            .py()?;
            Ok((
                arr1(py, cd.v_after().as_slice()),
                arr1(py, cd.impulses().as_slice()),
            ))
        })
    }
}
