//! Joint friction of the drives ([`JointDrive`](crate::model::JointDrive)): viscous `B q̇` and Coulomb
//! `T_c σ(q̇)`, and the dynamics with them.
//!
//! The friction torque of DOF k, the torque the actuator spends on friction, is
//!
//! ```text
//! τ_f,k = B_k q̇_k + T_c,k σ(q̇_k)            (τ_f · q̇ ≥ 0: friction only takes energy out)
//! ```
//!
//! with the **Coulomb model** `σ` chosen per algorithm ([`CoulombModel`]):
//!
//! * **Inverse dynamics** ([`rnea_with_friction`]) uses the *set-valued* Coulomb law `σ = sign`, with
//!   `sign(0) ∈ [−1, 1]`: given `q̇ ≠ 0` the friction is fully determined, so the torque is exact. At
//!   `q̇ = 0` (stiction) the friction can be anything in `[−T_c, T_c]`, depending on what the other torques
//!   demand; bipedyn reports the centre of that set, `σ(0) = 0`, as Robotics Toolbox's `rne` does, and
//!   [`friction_torques`] gives the half-width `T_c` for whoever needs the whole interval.
//! * **Forward dynamics** ([`aba_with_friction`]) uses the *smooth* law `σ = tanh(q̇/ε)`: with the
//!   set-valued law the equations of motion become a differential inclusion (stick–slip needs a
//!   complementarity or event-driven integrator), while `tanh` keeps them a Lipschitz ODE that the sim's
//!   integrators can step. The price: no true sticking (a joint loaded below `T_c` creeps at a speed of order
//!   `ε`), and a stiffness of about `T_c / (ε · Jₖ)` (`Jₖ` the joint's inertia) that bounds the explicit step.
//!   ε is the caller's (rad/s or m/s); 1e-3 to 1e-2 of the joint's working speed is usual.
//!
//! The plain algorithms ([`rnea`], [`aba`](crate::aba), [`nonlinear_effects`](crate::nonlinear_effects),
//! [`crba`](crate::crba)) carry the armature but no friction, as Pinocchio's do (checked against Pinocchio
//! 4.1: its `rnea`, `crba` and `aba` use `model.armature` and ignore `model.damping` and `model.friction`).

use crate::data::Data;
use crate::error::Result;
use crate::math::{DVector, Real};
use crate::model::Model;

use super::aba::aba_unchecked;
use super::rnea::rnea;

/// The Coulomb friction law `σ(q̇)` of [`friction_torques`]; see the module docs for which algorithm uses
/// which and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CoulombModel {
    /// Set-valued sign law: `σ(q̇) = sign q̇`, reported as `σ(0) = 0` (the centre of the set `[−1, 1]`).
    SetValued,
    /// Smooth law `σ(q̇) = tanh(q̇ / epsilon)`, `epsilon > 0` (rad/s or m/s).
    Smooth {
        /// Velocity scale ε of the smoothing (rad/s or m/s), finite and > 0.
        epsilon: Real,
    },
}

impl CoulombModel {
    /// `σ(x)`.
    #[inline]
    pub fn sigma(&self, x: Real) -> Real {
        match *self {
            CoulombModel::SetValued => {
                if x > 0.0 {
                    1.0
                } else if x < 0.0 {
                    -1.0
                } else {
                    0.0
                }
            }
            CoulombModel::Smooth { epsilon } => crate::math::tanh(x / epsilon),
        }
    }

    fn check(&self) -> Result<()> {
        match *self {
            CoulombModel::SetValued => Ok(()),
            CoulombModel::Smooth { epsilon } => crate::check::positive("epsilon", epsilon),
        }
    }
}

/// The drives' friction torques `τ_f = B q̇ + T_c σ(q̇)` (N·m or N) per DOF, the torque the actuators spend
/// on friction (`τ_f · q̇ ≥ 0`). `v`: length `nv`. Result in `data.friction_torque`; zero for joints without
/// a drive and for free-flyer DOFs. With [`CoulombModel::SetValued`] at `q̇ₖ = 0` the entry is the centre
/// `0` of the set `[−T_c, T_c]` ([`Model::friction`] gives `T_c`).
pub fn friction_torques<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[Real],
    coulomb: CoulombModel,
) -> Result<&'a DVector> {
    data.check_model(model)?;
    model.check_v("v", v)?;
    coulomb.check()?;
    friction_unchecked(model, &mut data.friction_torque, v, coulomb);
    crate::check::check_result("friction_torque", data.friction_torque.as_slice())?;
    Ok(&data.friction_torque)
}

fn friction_unchecked(model: &Model, out: &mut DVector, v: &[Real], coulomb: CoulombModel) {
    for (k, ((&b, &tc), &vk)) in model.damping.iter().zip(&model.friction).zip(v).enumerate() {
        out[k] = b * vk + tc * coulomb.sigma(vk);
    }
}

/// Inverse dynamics with friction: `τ = D(q) q̈ + C(q, q̇) q̇ + g(q) + B q̇ + T_c sign(q̇)` — [`rnea`]
/// (armature included) plus [`friction_torques`] with the set-valued Coulomb law ([`CoulombModel::SetValued`],
/// `sign(0) = 0`), what Robotics Toolbox's `rne` computes. Result in `data.tau` (the friction part alone in
/// `data.friction_torque`).
pub fn rnea_with_friction<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
    a: &[Real],
) -> Result<&'a DVector> {
    // The rigid-body + armature torques with rnea's own checks, then the friction on top.
    rnea(model, data, q, v, a)?;
    friction_unchecked(model, &mut data.friction_torque, v, CoulombModel::SetValued);
    data.tau += &data.friction_torque;
    crate::check::check_result("tau", data.tau.as_slice())?;
    Ok(&data.tau)
}

/// Forward dynamics with friction: `q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − g(q) − B q̇ − T_c tanh(q̇/ε))` — the
/// articulated-body algorithm ([`aba`](crate::aba), armature included) under the torques left after
/// [`friction_torques`] with the smooth Coulomb law ([`CoulombModel::Smooth`], `epsilon` > 0 in rad/s or
/// m/s; see the module docs for why not the set-valued one). Result in `data.ddq` (the friction torques in
/// `data.friction_torque`). Allocates nothing.
pub fn aba_with_friction<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
    tau: &[Real],
    epsilon: Real,
) -> Result<&'a DVector> {
    data.check_model(model)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    model.check_v("tau", tau)?;
    let coulomb = CoulombModel::Smooth { epsilon };
    coulomb.check()?;
    friction_unchecked(model, &mut data.friction_torque, v, coulomb);
    // The net torque lives in a Data buffer, taken out for the call (a zero-length DVector owns no memory).
    let mut net = core::mem::replace(&mut data.friction_net_torque, DVector::zeros(0));
    for (k, n) in net.iter_mut().enumerate() {
        *n = tau[k] - data.friction_torque[k];
    }
    let r = aba_unchecked(model, data, q, v, net.as_slice());
    data.friction_net_torque = net;
    r?;
    crate::check::check_result("ddq", data.ddq.as_slice())?;
    Ok(&data.ddq)
}
