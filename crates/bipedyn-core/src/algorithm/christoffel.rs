//! `∂D/∂q` computed analytically, the Christoffel symbols `C_ijk` of eq. 23, and the Coriolis matrix built
//! from them.
//!
//! The paper differentiates its Maple expressions of `d_ij(q)` symbolically. bipedyn differentiates the
//! spatial form `D_ij = S_iᵀ Ic_c S_j` (`c` the deeper of the two joints, `Ic` its composite inertia, all in
//! the root frame) using the derivatives of root-frame quantities fixed in a body moved by DOF k:
//! `∂S/∂q_k = S_k × S` and `∂I/∂q_k = S_k×* I − I S_k×`. With `a` the joint of DOF i (above or equal to c)
//! and `e` the joint of DOF k:
//!
//! * `e` supports `a` (or is `a`): the whole of `S_i, S_j, Ic_c` turns rigidly, `∂_k D_ij = 0`;
//! * `e` on the path strictly below `a` down to `c`: `∂_k D_ij = (S_i × S_k) · (Ic_c S_j)`;
//! * `e` strictly below `c`: `∂_k D_ij = (S_i × S_k) · (Ic_e S_j) − (Ic_e S_i) · (S_k × S_j)`;
//! * otherwise 0.
//!
//! The tests check every entry against central finite differences of [`crba`](super::crba::crba).
//!
//! Eq. 23: `C_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)`, and eq. 25 reads
//! `τ_k = Σⱼ d_kj q̈ⱼ + Σᵢⱼ C_ijk q̇ᵢ q̇ⱼ + g_k`. The paper's eq. 21 lost the minus sign in front of `∂P/∂q_k`
//! (a typesetting slip; eq. 22 has it right).
//!
//! Free-flyer models: their base velocity is a body-frame twist (a quasi-velocity), not the derivative of
//! coordinates, so the Lagrangian form of eq. 22–25 with Christoffel symbols does not hold for it (the
//! Boltzmann–Hamel terms are missing). [`mass_matrix_derivatives`] still returns the derivatives along the
//! DOF motions (zero for the base DOFs: `D` does not depend on the base pose), but
//! [`christoffel_symbols`] refuses such models; use [`coriolis_matrix`](super::coriolis::coriolis_matrix).

use crate::check::check_result;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{DMatrix, Real};
use crate::model::Model;

use super::crba::composite_inertias;
use super::world::{is_ancestor_or_self, world_pass};

/// `∂D/∂q` analytically: `data.dmass_dq[(k·nv + i)·nv + j] = ∂D_ij/∂q_k` (nv³ entries, allocated on the first
/// call: [`Error::Allocation`] if they cannot be had; see [`Data::reserve_christoffel`]).
/// `q`: length `nq`. For free-flyer DOFs the derivative is taken along the DOF's motion.
pub fn mass_matrix_derivatives<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
) -> Result<&'a [Real]> {
    data.check_model(model)?;
    model.check_q(q)?;
    data.reserve_christoffel()?;
    dmass_unchecked(model, data, q);
    check_result("dmass_dq", &data.dmass_dq)?;
    Ok(&data.dmass_dq)
}

fn dmass_unchecked(model: &Model, data: &mut Data, q: &[Real]) {
    world_pass(model, data, q);
    composite_inertias(model, data);
    let n = model.joints.len();
    let nv = model.nv();
    // Ic_e S_i for every joint e and every DOF i of the joints supporting e.
    for e in 1..n {
        let ic = data.composite_inertia[e];
        for &a in model.supports[e].iter() {
            let ja = &model.joints[a];
            for i in ja.idx_v..ja.idx_v + ja.nv() {
                data.christoffel_ics[e * nv + i] = ic.mul_motion(&data.dof_subspace[i]);
            }
        }
    }
    data.dmass_dq.fill(0.0);
    let idx = |k: usize, i: usize, j: usize| (k * nv + i) * nv + j;
    for c in 1..n {
        let jc = &model.joints[c];
        let sup = &model.supports[c];
        for j in jc.idx_v..jc.idx_v + jc.nv() {
            let sj = data.dof_subspace[j];
            let f_cj = data.christoffel_ics[c * nv + j];
            for (pos, &a) in sup.iter().enumerate() {
                let ja = &model.joints[a];
                for i in ja.idx_v..ja.idx_v + ja.nv() {
                    if a == c && i > j {
                        continue;
                    }
                    let si = data.dof_subspace[i];
                    // e on the path strictly below a, down to c.
                    for &e in sup[pos + 1..].iter() {
                        let je = &model.joints[e];
                        for k in je.idx_v..je.idx_v + je.nv() {
                            let val = si.cross_motion(&data.dof_subspace[k]).dot(&f_cj);
                            data.dmass_dq[idx(k, i, j)] = val;
                            data.dmass_dq[idx(k, j, i)] = val;
                        }
                    }
                    // e strictly below c.
                    for e in c + 1..n {
                        if !is_ancestor_or_self(model, c, e) {
                            continue;
                        }
                        let je = &model.joints[e];
                        let f_ej = data.christoffel_ics[e * nv + j];
                        let f_ei = data.christoffel_ics[e * nv + i];
                        for k in je.idx_v..je.idx_v + je.nv() {
                            let sk = data.dof_subspace[k];
                            let val =
                                si.cross_motion(&sk).dot(&f_ej) - sk.cross_motion(&sj).dot(&f_ei);
                            data.dmass_dq[idx(k, i, j)] = val;
                            data.dmass_dq[idx(k, j, i)] = val;
                        }
                    }
                }
            }
        }
    }
}

/// The Christoffel symbols of the first kind (eq. 23),
/// `C_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)`, as an nv × nv × nv tensor:
/// `data.christoffel[(i·nv + j)·nv + k] = C_ijk`, symmetric in `i, j`. Also fills `data.dmass_dq`.
///
/// `q`: length `nq`. Errors with [`Error::InvalidModel`] for free-flyer models (see the module docs).
pub fn christoffel_symbols<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
) -> Result<&'a [Real]> {
    data.check_model(model)?;
    model.check_q(q)?;
    if model.has_free_flyer() {
        return Err(Error::InvalidModel {
            reason: alloc::string::String::from(
                "Christoffel symbols need true generalised coordinates; a free-flyer's body-frame \
                 velocity is a quasi-velocity (use coriolis_matrix instead)",
            ),
        });
    }
    data.reserve_christoffel()?;
    dmass_unchecked(model, data, q);
    let nv = model.nv();
    let d = &data.dmass_dq;
    let idx = |k: usize, i: usize, j: usize| (k * nv + i) * nv + j;
    for i in 0..nv {
        for j in i..nv {
            for k in 0..nv {
                let c = 0.5 * (d[idx(i, k, j)] + d[idx(j, k, i)] - d[idx(k, i, j)]);
                data.christoffel[idx(i, j, k)] = c;
                data.christoffel[idx(j, i, k)] = c;
            }
        }
    }
    check_result("christoffel", &data.christoffel)?;
    Ok(&data.christoffel)
}

/// The Coriolis matrix of eq. 25 built from the Christoffel symbols: `C_kj = Σᵢ C_ijk q̇ᵢ`, so that
/// `(C q̇)_k = Σᵢⱼ C_ijk q̇ᵢ q̇ⱼ`. `Ḋ − 2C` is skew-symmetric. Fills `data.christoffel`, `data.dmass_dq` and
/// the result `data.coriolis_matrix`. Same restrictions as [`christoffel_symbols`].
pub fn coriolis_matrix_from_christoffel<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
) -> Result<&'a DMatrix> {
    model.check_v("v", v)?;
    christoffel_symbols(model, data, q)?;
    let nv = model.nv();
    for k in 0..nv {
        for j in 0..nv {
            let mut s = 0.0;
            for (i, vi) in v.iter().enumerate() {
                s += data.christoffel[(i * nv + j) * nv + k] * vi;
            }
            data.coriolis_matrix[(k, j)] = s;
        }
    }
    Ok(&data.coriolis_matrix)
}
