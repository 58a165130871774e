//! One instant of a planned walk: what a controller needs to track it (the reference of one tick).
//!
//! The batch planner's [`WalkPlan`] gives one per sample ([`WalkPlan::sample`]); a streaming planner produces
//! them one tick at a time. Both feed the walking controller of `bipedyn-control`.

use super::plan::Support;
use super::support::Point2;
use super::walk::{WalkPlan, NQ};
use crate::math::Real;
use crate::spatial::SE3;

/// The reference state of biped11 at one instant of a walk (world frame: x forward, z up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitSample {
    /// Time since the start of the walk (s).
    pub time: Real,
    /// Which soles are on the ground.
    pub support: Support,
    /// Joint angles (rad), biped11 `q` order (the paper's joint order and sign).
    pub q: [Real; NQ],
    /// Joint velocities (rad/s).
    pub qd: [Real; NQ],
    /// Joint accelerations (rad/s²).
    pub qdd: [Real; NQ],
    /// Torso (root) pose in the world.
    pub torso: SE3,
    /// Torso origin velocity (world, m/s).
    pub torso_velocity: [Real; 3],
    /// Torso origin acceleration (world, m/s²).
    pub torso_acceleration: [Real; 3],
    /// Left sole pose in the world.
    pub left_sole: SE3,
    /// Right sole pose in the world.
    pub right_sole: SE3,
    /// ZMP reference on the floor (m).
    pub zmp_reference: Point2,
}

impl WalkPlan {
    /// The reference at sample `i`, or `None` past the end.
    pub fn sample(&self, i: usize) -> Option<GaitSample> {
        let task = &self.task;
        Some(GaitSample {
            time: *task.time.get(i)?,
            support: *task.support.get(i)?,
            q: *self.q.get(i)?,
            qd: *self.qd.get(i)?,
            qdd: *self.qdd.get(i)?,
            torso: *self.torso.get(i)?,
            torso_velocity: *self.torso_velocity.get(i)?,
            torso_acceleration: *self.torso_acceleration.get(i)?,
            left_sole: *task.left_sole.get(i)?,
            right_sole: *task.right_sole.get(i)?,
            zmp_reference: *task.zmp_reference.get(i)?,
        })
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// Whether the plan has no samples.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }
}
