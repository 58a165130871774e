//! Whole-body centre of mass and its Jacobian.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{Matrix3xX, Real, Vector3};
use crate::model::Model;

use super::jacobian::dof_column;
use super::kinematics::joint_placements_unchecked;

/// Whole-body centre of mass in the root frame at `q` (root link included). Result in `data.com`.
/// Errors if the model has no mass.
pub fn center_of_mass(model: &Model, data: &mut Data, q: &[Real]) -> Result<Vector3> {
    data.check_model(model)?;
    model.check_q(q)?;
    joint_placements_unchecked(model, data, q);
    subtree_masses(model, data);
    let m = data.subtree_mass[0];
    if m <= 0.0 {
        return Err(Error::InvalidModel {
            reason: alloc::string::String::from(
                "the model has no mass, its centre of mass is undefined",
            ),
        });
    }
    data.com = data.subtree_mc[0] / m;
    crate::check::check_result("com", data.com.as_slice())?;
    Ok(data.com)
}

/// Mass and mass-weighted CoM (root frame) of every subtree, from `data.joint_placements`.
pub(crate) fn subtree_masses(model: &Model, data: &mut Data) {
    for i in 0..model.joints.len() {
        let inertia = &model.inertias[i];
        data.subtree_mass[i] = inertia.mass;
        data.subtree_mc[i] = data.joint_placements[i].act_point(&inertia.com) * inertia.mass;
    }
    for i in (1..model.joints.len()).rev() {
        let p = model.joints[i].parent;
        let (m, mc) = (data.subtree_mass[i], data.subtree_mc[i]);
        data.subtree_mass[p] += m;
        data.subtree_mc[p] += mc;
    }
}

/// Jacobian of the whole-body centre of mass (3 × nv, root frame) at `q`; also updates `data.com`.
/// Result in `data.com_jacobian`.
pub fn com_jacobian<'a>(model: &Model, data: &'a mut Data, q: &[Real]) -> Result<&'a Matrix3xX> {
    center_of_mass(model, data, q)?;
    let total = data.subtree_mass[0];
    for i in 1..model.joints.len() {
        let j = &model.joints[i];
        let ms = data.subtree_mass[i];
        let c = if ms > 0.0 {
            data.subtree_mc[i] / ms
        } else {
            data.joint_placements[i].translation
        };
        for k in 0..j.nv() {
            let col = dof_column(model, data, i, k, &c).linear * (ms / total);
            data.com_jacobian.set_column(j.idx_v + k, &col);
        }
    }
    crate::check::check_result("com_jacobian", data.com_jacobian.as_slice())?;
    Ok(&data.com_jacobian)
}
