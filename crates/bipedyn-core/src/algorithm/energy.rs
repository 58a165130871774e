//! Kinetic and potential energy (eq. 9–11, 15 and 17 of the paper).
//!
//! * Kinetic energy, eq. 11: `K = Σᵢ ½ mᵢ vᵢᵀ vᵢ + ½ ωᵢᵀ Rᵢ Iᵢ Rᵢᵀ ωᵢ` over the moving bodies, `vᵢ` the velocity
//!   of body i's centre of mass. bipedyn evaluates it with spatial vectors, `K = Σᵢ ½ 𝐯ᵢ · (𝐈ᵢ 𝐯ᵢ)`, which is
//!   the same sum, and equals `½ q̇ᵀ D(q) q̇` (eq. 15; checked in the tests).
//! * Potential energy, eq. 17: `P = Σᵢ mᵢ g h_cᵢ`. The paper measures heights along the vertical; bipedyn
//!   uses the model's gravity vector `g` (root frame, configurable with
//!   [`Model::with_gravity`](crate::Model::with_gravity)): `P = −Σᵢ mᵢ gᵀ cᵢ`, zero at the root origin.
//!   All bodies count, the root link too (a constant for a fixed base).

use crate::data::Data;
use crate::error::Result;
use crate::math::Real;
use crate::model::Model;

use super::kinematics::joint_placements_unchecked;
use super::world::{fill_inertias, fill_subspace, fill_velocities};

/// Kinetic energy `K(q, q̇)` (eq. 11) in joules, with the drives' rotors `½ Jₐ q̇²` ([`Model::armature`]),
/// so that `K = ½ q̇ᵀ D q̇` with `D` of [`crba`](crate::crba). Result in `data.kinetic_energy`.
///
/// `q`: length `nq`; `v`: length `nv`.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[Real], v: &[Real]) -> Result<Real> {
    data.check_model(model)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    joint_placements_unchecked(model, data, q);
    fill_subspace(model, data);
    fill_inertias(model, data);
    fill_velocities(model, data, v);
    let mut k = 0.0;
    for i in 1..model.joints.len() {
        let vi = &data.body_velocity[i];
        k += 0.5 * vi.dot(&data.body_inertia[i].mul_motion(vi));
    }
    if model.has_armature {
        for (&ja, &vk) in model.armature.iter().zip(v) {
            k += 0.5 * ja * vk * vk;
        }
    }
    data.kinetic_energy = k;
    crate::check::check_result("kinetic_energy", &[k])?;
    Ok(k)
}

/// Potential energy `P(q) = −Σ mᵢ gᵀ cᵢ` (eq. 17) in joules, all bodies including the root link.
/// Result in `data.potential_energy`.
pub fn potential_energy(model: &Model, data: &mut Data, q: &[Real]) -> Result<Real> {
    data.check_model(model)?;
    model.check_q(q)?;
    joint_placements_unchecked(model, data, q);
    let g = model.gravity();
    let mut p = 0.0;
    for i in 0..model.joints.len() {
        let b = &model.inertias[i];
        let c = data.joint_placements[i].act_point(&b.com);
        p -= b.mass * g.dot(&c);
    }
    data.potential_energy = p;
    crate::check::check_result("potential_energy", &[p])?;
    Ok(p)
}

/// Total mechanical energy `K + P` (J).
pub fn mechanical_energy(model: &Model, data: &mut Data, q: &[Real], v: &[Real]) -> Result<Real> {
    let k = kinetic_energy(model, data, q, v)?;
    let p = potential_energy(model, data, q)?;
    crate::check::check_result("mechanical_energy", &[k + p])?;
    Ok(k + p)
}
