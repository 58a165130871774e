//! URDF import/export and JSON (de)serialisation of models.

use bipedyn_core::urdf::{FloatingBase, UrdfOptions};
use bipedyn_core::Model;
use pyo3::prelude::*;

use crate::errors::{guard, IntoPy};
use crate::model::PyModel;

fn options(floating_base: bool, root_link: Option<String>) -> UrdfOptions {
    UrdfOptions {
        floating_base: if floating_base {
            FloatingBase::FreeFlyer
        } else {
            FloatingBase::Fixed
        },
        root_link,
    }
}

#[pymethods]
impl PyModel {
    /// A model from URDF text. Fixed joints are merged (their links stay available as frames); with
    /// ``floating_base=True`` a free-flyer ``root_joint`` carries the root link; ``root_link`` imports only
    /// the subtree below that link. Raises `UrdfError` (naming the joint or link) for unreadable or
    /// unsupported documents, `InvalidInertia` for unphysical links.
    #[staticmethod]
    #[pyo3(signature = (text, *, floating_base=false, root_link=None))]
    fn from_urdf(
        #[pyo3(from_py_with = crate::errors::arg)] text: pyo3::pybacked::PyBackedStr,
        #[pyo3(from_py_with = crate::errors::arg)] floating_base: bool,
        root_link: Option<String>,
    ) -> PyResult<PyModel> {
        let text: &str = &text;
        guard(|| {
            let m = bipedyn_core::urdf::from_str(text, &options(floating_base, root_link)).py()?;
            PyModel::new(m, None)
        })
    }

    /// A model from a URDF file (see `from_urdf`).
    #[staticmethod]
    #[pyo3(signature = (path, *, floating_base=false, root_link=None))]
    fn from_urdf_file(
        path: std::path::PathBuf,
        #[pyo3(from_py_with = crate::errors::arg)] floating_base: bool,
        root_link: Option<String>,
    ) -> PyResult<PyModel> {
        guard(|| {
            let m =
                bipedyn_core::urdf::from_file(&path, &options(floating_base, root_link)).py()?;
            PyModel::new(m, None)
        })
    }

    /// The model as URDF text (joint offsets folded into the origins; extra frames as fixed joints), so that
    /// `from_urdf` gives back the same kinematics and inertias to rounding.
    fn to_urdf(&self) -> PyResult<String> {
        guard(|| bipedyn_core::urdf::to_string(&self.model).py())
    }

    /// The model as JSON (its builder: joints, inertias, limits, frames); exact round trip with `from_json`.
    fn to_json(&self) -> PyResult<String> {
        guard(|| serde_json::to_string_pretty(&*self.model).map_err(crate::errors::serde_error))
    }

    /// A model from JSON written by `to_json` (every model check runs again). Raises `SerdeError`.
    #[staticmethod]
    fn from_json(
        #[pyo3(from_py_with = crate::errors::arg)] text: pyo3::pybacked::PyBackedStr,
    ) -> PyResult<PyModel> {
        let text: &str = &text;
        guard(|| {
            let m: Model = serde_json::from_str(text).map_err(crate::errors::serde_error)?;
            PyModel::new(m, None)
        })
    }
}
