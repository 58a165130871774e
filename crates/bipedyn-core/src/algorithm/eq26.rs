//! The paper's simplified equations of motion (eq. 26) as an explicitly named approximation, and a
//! measure of how far its torques are from the exact ones along a motion.
//!
//! Eq. 26 keeps, of the velocity terms `Σᵢⱼ C_ijk q̇ᵢ q̇ⱼ` of eq. 25, only the "centrifugal" ones `i = j`:
//!
//! `τ_k ≈ Σⱼ d_kj q̈ⱼ + Σᵢ C_iik q̇ᵢ² + g_k`,
//!
//! arguing that "the product of inertia is much smaller than moment of inertia" so the Coriolis terms
//! (`i ≠ j`) can be disregarded. That argument does not hold in general: the Coriolis terms of a chain in
//! relative joint angles come mostly from the masses of distal links moving on lever arms, not from products
//! of inertia — a planar two-link chain of point masses, with no rotational inertia at all, has the Coriolis
//! torque `−2 m₂ l₁ l_c2 sin q₂ q̇₁ q̇₂` at its first joint (the test `compass_gait_dh_chain_reproduces_goswami_m_n_g`
//! checks that it is dropped by eq. 26). [`eq26_deviation`] reports what the approximation costs for a given
//! motion. (The paper also prints `d_kj θⱼ` for `d_kj θ̈ⱼ` in eq. 26; the accelerations are meant.)

use alloc::vec;
use alloc::vec::Vec;

use crate::data::Data;
use crate::error::Result;
use crate::math::{DVector, Real};
use crate::model::Model;

use super::christoffel::christoffel_symbols;
use super::crba::crba_unchecked;
use super::rnea::{gravity_unchecked, rnea_unchecked};
use super::torque_profile::JointTrajectory;

/// Torques of the paper's simplified model, eq. 26: `τ_k = Σⱼ d_kj q̈ⱼ + Σᵢ C_iik q̇ᵢ² + g_k` (Coriolis
/// terms `i ≠ j` dropped). An approximation, not the dynamics: see the module docs.
///
/// * `q`: length `nq`; `v`, `a`: length `nv`.
///
/// Result in `data.tau_eq26`; also writes `data.mass_matrix`, `data.gravity_torque`, `data.christoffel`.
/// Errors for free-flyer models (no Christoffel symbols, see [`christoffel_symbols`]).
pub fn simplified_torques_eq26<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
    a: &[Real],
) -> Result<&'a DVector> {
    data.check_model(model)?;
    model.check_v("v", v)?;
    model.check_v("a", a)?;
    christoffel_symbols(model, data, q)?;
    crba_unchecked(model, data, q);
    gravity_unchecked(model, data, q);
    let nv = model.nv();
    for k in 0..nv {
        let mut t = data.gravity_torque[k];
        for j in 0..nv {
            t += data.mass_matrix[(k, j)] * a[j];
        }
        for i in 0..nv {
            t += data.christoffel[(i * nv + i) * nv + k] * v[i] * v[i];
        }
        data.tau_eq26[k] = t;
    }
    Ok(&data.tau_eq26)
}

/// How far the eq. 26 torques are from the exact ones (eq. 25, by RNEA) along a motion, per DOF.
#[derive(Clone, Debug, PartialEq)]
pub struct Eq26Report {
    /// Number of samples compared.
    pub samples: usize,
    /// Per DOF: largest `|τ_eq26 − τ_exact|` (N·m or N), length nv.
    pub max_abs_error: Vec<Real>,
    /// Per DOF: time of that largest error (s), length nv.
    pub max_error_time: Vec<Real>,
    /// Per DOF: root-mean-square error over the samples, length nv.
    pub rms_error: Vec<Real>,
    /// Per DOF: largest exact `|τ|`, length nv (to judge the errors against).
    pub max_abs_torque: Vec<Real>,
    /// Largest error over all DOFs and samples.
    pub overall_max_abs_error: Real,
    /// `overall_max_abs_error` divided by the largest exact `|τ|` over all DOFs and samples (0 if all
    /// torques are 0).
    pub overall_relative_error: Real,
}

/// Compares [`simplified_torques_eq26`] with the exact inverse dynamics ([`rnea`](super::rnea::rnea)) at
/// every sample of `trajectory`. Allocates the report (length-nv vectors); errors if the trajectory was
/// made for another model or the model has a free-flyer.
pub fn eq26_deviation(
    model: &Model,
    data: &mut Data,
    trajectory: &JointTrajectory,
) -> Result<Eq26Report> {
    data.check_model(model)?;
    trajectory.check_model(model)?;
    let nv = model.nv();
    let mut rep = Eq26Report {
        samples: trajectory.len(),
        max_abs_error: vec![0.0; nv],
        max_error_time: vec![0.0; nv],
        rms_error: vec![0.0; nv],
        max_abs_torque: vec![0.0; nv],
        overall_max_abs_error: 0.0,
        overall_relative_error: 0.0,
    };
    for s in 0..trajectory.len() {
        let (q, v, a) = (trajectory.q(s), trajectory.v(s), trajectory.a(s));
        simplified_torques_eq26(model, data, q, v, a)?;
        rnea_unchecked(model, data, q, v, Some(a));
        for k in 0..nv {
            let e = (data.tau_eq26[k] - data.tau[k]).abs();
            if e > rep.max_abs_error[k] {
                rep.max_abs_error[k] = e;
                rep.max_error_time[k] = trajectory.time()[s];
            }
            rep.rms_error[k] += e * e;
            rep.max_abs_torque[k] = rep.max_abs_torque[k].max(data.tau[k].abs());
        }
    }
    let n = trajectory.len().max(1) as Real;
    for r in rep.rms_error.iter_mut() {
        *r = crate::math::sqrt(*r / n);
    }
    rep.overall_max_abs_error = rep.max_abs_error.iter().fold(0.0, |a: Real, &b| a.max(b));
    let tmax = rep.max_abs_torque.iter().fold(0.0, |a: Real, &b| a.max(b));
    rep.overall_relative_error = if tmax > 0.0 {
        rep.overall_max_abs_error / tmax
    } else {
        0.0
    };
    Ok(rep)
}
