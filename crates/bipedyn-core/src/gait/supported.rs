//! Joint torques of biped11 along a joint trajectory **standing on the ground**: one sole, or both, flat on
//! level ground at every sample, instead of the torso held in space ([`torque_profile`](crate::torque_profile) on the fixed-base
//! model, the paper's eq. 25 with the legs in the air).
//!
//! * **Single support** (`Support::Left` / `Support::Right`): the model re-rooted at the stance sole
//!   ([`reroot`], gravity `model.gravity()` in the sole frame: the sole is flat, so its axes are the world's
//!   when the torso's axes are at `q = 0`), the exact inverse dynamics of that model for `(q, q̇, q̈)` mapped to
//!   its coordinates, and the torques mapped back to the paper's joint order and sign. The torso moves as the
//!   legs' kinematics dictate; the stance sole does not.
//! * **Double support** (`Support::Double`): the left-rooted model's inverse dynamics give the total wrench
//!   the ground must supply; it is split between the feet with the gait planner's distribution
//!   (`distribute_load` — the ZMP's projection on the segment between the sole centres,
//!   the same centre-of-pressure offset for both feet; see [`crate::gait::dynamics`]), and the right foot's
//!   share enters as an external wrench: `τ = RNEA − J_rightᵀ w_right` (the left foot, the root, carries the
//!   rest). Both soles must lie flat on the left sole's ground plane (within [`GROUND_TOLERANCE`]).
//!
//! The torques are those of the joints' actuators, in the paper's joint order and sign whatever the support.

use alloc::format;
use alloc::vec;
use alloc::vec::Vec;

use super::dynamics::{add_contact_torques, distribute_load, root_wrench};
use super::plan::Support;
use crate::algorithm::kinematics::frame_placement;
use crate::algorithm::reroot::{reroot, RerootMap};
use crate::algorithm::rnea::rnea_unchecked;
use crate::algorithm::torque_profile::{summarize_profile, JointTrajectory, TorqueProfile};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::Real;
use crate::model::biped11::{Biped11Params, LEFT_SOLE, RIGHT_SOLE};
use crate::model::Model;

/// How far (m, and rad of tilt) the right sole may be from the left sole's ground plane in double support.
pub const GROUND_TOLERANCE: Real = 1e-6;

/// A torque profile with the support it was computed with.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SupportedTorqueProfile {
    /// Torques, powers, peaks and servo-limit violations (paper's joint order and sign).
    pub profile: TorqueProfile,
    /// The support of each sample.
    pub support: Vec<Support>,
    /// Fraction of the ground force carried by the left foot (1 in left support, 0 in right support).
    pub left_load: Vec<Real>,
    /// Total vertical ground force (N).
    pub vertical_force: Vec<Real>,
}

struct Stance {
    model: Model,
    map: RerootMap,
    data: Data,
    root_children: Vec<usize>,
}

impl Stance {
    fn new(fixed: &Model, sole: &str) -> Result<Self> {
        let (model, map) = reroot(fixed, fixed.frame_id(sole)?, fixed.gravity())?;
        let data = Data::new(&model);
        let root_children = model.children(0).to_vec();
        Ok(Self {
            model,
            map,
            data,
            root_children,
        })
    }
}

/// Joint torques of the biped `biped` along `trajectory` (biped11 coordinates, the paper's order) with the
/// given support at each sample (`support.len()` = number of samples); see the module docs. Errors if the
/// sizes do not match, if a double-support sample does not have both soles flat on one level floor, or if
/// the ground would have to pull the robot down in double support ([`Error::Unstable`]: the load cannot be
/// shared). In single support the stance sole is held fixed whatever the force: a negative
/// [`SupportedTorqueProfile::vertical_force`] says the foot would lift off.
pub fn supported_torque_profile(
    biped: &Biped11Params,
    trajectory: &JointTrajectory,
    support: &[Support],
) -> Result<SupportedTorqueProfile> {
    let fixed = biped.build()?;
    trajectory.check_model(&fixed)?;
    let n = trajectory.len();
    if support.len() != n {
        return Err(Error::SizeMismatch {
            what: "support",
            expected: n,
            got: support.len(),
        });
    }
    let nv = fixed.nv();
    let mut left = Stance::new(&fixed, LEFT_SOLE)?;
    let mut right = if support.contains(&Support::Right) {
        Some(Stance::new(&fixed, RIGHT_SOLE)?)
    } else {
        None
    };
    let right_sole = left.model.frame_id(RIGHT_SOLE)?;
    let right_joint = left.model.frame(right_sole)?.parent;
    let mut kin = Data::new(&left.model);
    let foot_centre = 0.5 * biped.foot_length - biped.heel_to_ankle;
    let gravity = fixed.gravity();
    let (mut q, mut v, mut a, mut tau, mut gen) = (
        vec![0.0; nv],
        vec![0.0; nv],
        vec![0.0; nv],
        vec![0.0; nv],
        vec![0.0; nv],
    );
    let mut torque = vec![0.0; n * nv];
    let mut left_load = Vec::with_capacity(n);
    let mut vertical_force = Vec::with_capacity(n);
    for s in 0..n {
        let st = match (support[s], right.as_mut()) {
            (Support::Right, Some(r)) => r,
            _ => &mut left,
        };
        st.map.map_q(trajectory.q(s), &mut q)?;
        st.map.map_q(trajectory.v(s), &mut v)?;
        st.map.map_q(trajectory.a(s), &mut a)?;
        rnea_unchecked(&st.model, &mut st.data, &q, &v, Some(&a));
        tau.copy_from_slice(st.data.tau.as_slice());
        let ground = root_wrench(&st.model, &st.data, &st.root_children, &gravity);
        let (f, m) = (ground.linear, ground.angular);
        let alpha = match support[s] {
            Support::Left => 1.0,
            Support::Right => 0.0,
            Support::Double => {
                if f.z.is_nan() || f.z <= 0.0 {
                    return Err(Error::Unstable {
                        time: trajectory.time()[s],
                        reason: format!(
                            "the ground would have to pull the robot down (vertical force {:.3} N)",
                            f.z
                        ),
                    });
                }
                let sole = frame_placement(&st.model, &mut kin, &q, right_sole)?;
                let (p, r) = (sole.translation, sole.rotation);
                let tilt = crate::math::sqrt(r[(0, 2)] * r[(0, 2)] + r[(1, 2)] * r[(1, 2)]);
                for (what, value) in [("height", p.z), ("tilt", tilt)] {
                    if value.is_nan() || value.abs() > GROUND_TOLERANCE {
                        return Err(Error::InvalidParameter {
                            name: format!(
                                "support[{s}] (right sole {what} over the left sole's floor)"
                            ),
                            value,
                            reason: "double support needs both soles flat on one level floor",
                        });
                    }
                }
                let zmp = [-m.y / f.z, m.x / f.z];
                let m_z = m.z - (zmp[0] * f.y - zmp[1] * f.x);
                let cl = [foot_centre, 0.0];
                let cr = [p.x + foot_centre * r[(0, 0)], p.y + foot_centre * r[(1, 0)]];
                let (alpha, _, wr) = distribute_load(Support::Double, &f, &zmp, m_z, &cl, &cr);
                gen.fill(0.0);
                add_contact_torques(&st.model, &st.data, right_joint, &wr, &mut gen);
                for (t, g) in tau.iter_mut().zip(&gen) {
                    *t -= g;
                }
                alpha
            }
        };
        st.map.unmap_q(&tau, &mut torque[s * nv..(s + 1) * nv])?;
        left_load.push(alpha);
        vertical_force.push(f.z);
    }
    let mut speed = Vec::with_capacity(n * nv);
    for s in 0..n {
        speed.extend_from_slice(trajectory.v(s));
    }
    let profile = summarize_profile(&fixed, trajectory.time().to_vec(), torque, &speed)?;
    Ok(SupportedTorqueProfile {
        profile,
        support: support.to_vec(),
        left_load,
        vertical_force,
    })
}
