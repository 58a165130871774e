//! The Coriolis matrix `C(q, q̇)` and the time derivative `Ḋ(q, q̇)` of the inertia matrix.
//!
//! Eq. 25 writes the velocity terms as `Σᵢⱼ C_ijk q̇ᵢ q̇ⱼ` with the Christoffel symbols of eq. 23, i.e. a matrix
//! `C_kj = Σᵢ C_ijk q̇ᵢ` ([`coriolis_matrix_from_christoffel`](super::christoffel::coriolis_matrix_from_christoffel)).
//! Any matrix with the same product `C q̇` and with `Ḋ − 2C` skew-symmetric serves the passivity-based
//! controllers and energy arguments just as well; [`coriolis_matrix`] computes one in O(n·depth) from
//! the spatial form of the equations of motion instead of O(n³) symbols:
//!
//! `C = Σ_b J_bᵀ (I_b J̇_b + (v_b ×*) I_b J_b)`
//!
//! over the moving bodies b, with `J_b` the body's spatial Jacobian and `v_b = J_b q̇` its spatial velocity
//! (root frame at the root origin). Then `C q̇ = Σ J_bᵀ(I_b a_b|_{q̈=0} + v_b ×* I_b v_b)` is the Newton–Euler
//! velocity term, and since `İ_b = v_b×* I_b − I_b v_b×`, `Ḋ − 2C = J̇ᵀIJ − JᵀIJ̇ − Jᵀ(v×*I + I v×)J` is
//! skew-symmetric. It differs from the Christoffel matrix by a matrix `E(q̇)` with `E(q̇) q̇ = 0`.
//!
//! In the tree the sums become subtree (composite) sums: with `Ic_i = Σ_{b ⊂ i} I_b`,
//! `B_i = Σ_{b ⊂ i} v_b×* I_b` and `Ṡ_k = v_i × S_k` for a DOF k of joint i,
//! `C_lk = S_lᵀ (Ic_i Ṡ_k + B_i S_k)` if l's joint supports i, and `C_lk = (Ic_j S_l)ᵀ Ṡ_k + (B_jᵀ S_l)ᵀ S_k`
//! if l belongs to a joint j below i.

use crate::data::Data;
use crate::error::Result;
use crate::math::{DMatrix, Real};
use crate::model::Model;
use crate::spatial::Force;

use super::crba::composite_inertias;
use super::world::{fill_velocities, mv, world_pass};

/// The Coriolis matrix `C(q, q̇)` (nv × nv) with `C q̇` equal to the velocity terms of eq. 25 and
/// `Ḋ − 2C` skew-symmetric. `q`: length `nq`; `v`: length `nv`. Result in `data.coriolis_matrix`.
pub fn coriolis_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
) -> Result<&'a DMatrix> {
    data.check_model(model)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    velocity_pass(model, data, q, v);
    let nv = model.nv();
    let cm = data.coriolis_matrix.as_mut_slice(); // column-major: (l, k) at k·nv + l
    cm.fill(0.0);
    for i in 1..model.joints.len() {
        let j = &model.joints[i];
        let ic = &data.composite_inertia[i];
        let b = &data.coriolis_cross[i];
        for k in j.idx_v..j.idx_v + j.nv() {
            // Column k, rows of joint i and of every DOF above it.
            let f1 = ic.mul_motion(&data.dof_subspace_dot[k])
                + Force::from_vector(&(b * mv(&data.dof_subspace[k])));
            for l in j.idx_v..j.idx_v + j.nv() {
                cm[k * nv + l] = data.dof_subspace[l].dot(&f1);
            }
            let mut l = model.dof_parent[j.idx_v];
            while l < nv {
                cm[k * nv + l] = data.dof_subspace[l].dot(&f1);
                l = model.dof_parent[l];
            }
        }
        // Rows of joint i, columns of the DOFs strictly above the joint.
        for l in j.idx_v..j.idx_v + j.nv() {
            let p_l = ic.mul_motion(&data.dof_subspace[l]);
            let q_l = Force::from_vector(&b.tr_mul(&mv(&data.dof_subspace[l])));
            let mut k = model.dof_parent[j.idx_v];
            while k < nv {
                cm[k * nv + l] =
                    data.dof_subspace_dot[k].dot(&p_l) + data.dof_subspace[k].dot(&q_l);
                k = model.dof_parent[k];
            }
        }
    }
    crate::check::check_result("coriolis_matrix", data.coriolis_matrix.as_slice())?;
    Ok(&data.coriolis_matrix)
}

/// `Ḋ(q, q̇) = Σ_k ∂D/∂q_k q̇_k`, nv × nv, computed directly from the spatial quantities:
/// `Ḋ_lk = Ṡ_lᵀ Ic_i S_k + S_lᵀ (B_i + B_iᵀ) S_k + S_lᵀ Ic_i Ṡ_k` (`İc = B + Bᵀ`). Result in
/// `data.mass_matrix_dot`.
pub fn mass_matrix_time_derivative<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
) -> Result<&'a DMatrix> {
    data.check_model(model)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    velocity_pass(model, data, q, v);
    let nv = model.nv();
    let dm = data.mass_matrix_dot.as_mut_slice();
    dm.fill(0.0);
    for i in 1..model.joints.len() {
        let j = &model.joints[i];
        let ic = &data.composite_inertia[i];
        let b = &data.coriolis_cross[i];
        for k in j.idx_v..j.idx_v + j.nv() {
            let s6 = mv(&data.dof_subspace[k]);
            let f = ic.mul_motion(&data.dof_subspace[k]);
            let g = ic.mul_motion(&data.dof_subspace_dot[k])
                + Force::from_vector(&(b * s6 + b.tr_mul(&s6)));
            let mut l = k;
            while l < nv {
                let d = data.dof_subspace_dot[l].dot(&f) + data.dof_subspace[l].dot(&g);
                dm[k * nv + l] = d;
                dm[l * nv + k] = d;
                l = model.dof_parent[l];
            }
        }
    }
    crate::check::check_result("mass_matrix_dot", data.mass_matrix_dot.as_slice())?;
    Ok(&data.mass_matrix_dot)
}

/// Placements, subspaces, inertias, velocities, `Ṡ`, composite inertias and composite `B = Σ v×* I`
/// (in `data.coriolis_cross`).
fn velocity_pass(model: &Model, data: &mut Data, q: &[Real], v: &[Real]) {
    world_pass(model, data, q);
    fill_velocities(model, data, v);
    let n = model.joints.len();
    for i in 1..n {
        let j = &model.joints[i];
        let vi = data.body_velocity[i];
        for k in j.idx_v..j.idx_v + j.nv() {
            data.dof_subspace_dot[k] = vi.cross_motion(&data.dof_subspace[k]);
        }
        data.coriolis_cross[i] = data.body_inertia[i].cross_times(&vi);
    }
    composite_inertias(model, data);
    for i in (1..n).rev() {
        let p = model.joints[i].parent;
        if p > 0 {
            let b = data.coriolis_cross[i];
            data.coriolis_cross[p] += b;
        }
    }
}
