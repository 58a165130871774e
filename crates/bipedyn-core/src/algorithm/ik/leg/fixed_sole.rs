//! Many sole positions under one sole orientation: [`LegIk::fix_sole_orientation`], [`LegIk::branch_at`],
//! [`LegIk::branch_solution`] (the gait planner's torso correction).

use super::*;

impl LegIk {
    /// Prepares [`LegIk::branch_at`] for sole poses that share the orientation `rotation` (torso frame) at
    /// waist angle `waist` — a walk on flat ground with a torso of constant orientation: the parts of the
    /// leg target that depend only on them are computed once. Errors as [`LegIk::solve`] for a bad waist
    /// angle or rotation.
    pub fn fix_sole_orientation(
        &self,
        waist: Real,
        rotation: &Matrix3,
    ) -> Result<FixedSoleOrientation> {
        Self::check_waist(waist)?;
        Self::check_target(&Vector3::zeros(), rotation)?;
        let rwt = self.waist_rotation(waist).transpose();
        let bt = self.basis.transpose();
        let normal: Vector3 = rotation.column(2).into_owned();
        let to_leg = bt * rwt;
        // As in `leg_target`: d = Bᵀ (R_wᵀ (p + h n − w) + w − H), sole = Bᵀ (R_wᵀ (p − w) + w − H).
        let back = self.waist_point - self.hip;
        Ok(FixedSoleOrientation {
            waist,
            rotation: *rotation,
            to_leg,
            ankle_offset: bt * (rwt * (normal * self.ankle_height - self.waist_point) + back),
            sole_offset: bt * (rwt * -self.waist_point + back),
            m: bt * rwt * rotation * self.r0t_basis,
            n: bt * (rwt * normal),
        })
    }

    /// Branch `branch` (0–3, as [`LegIk::solve_branch`]) for the sole at `position` (torso frame) with the
    /// orientation of `fixed`, up to the sines and cosines of the five joint angles, written into `out` (a
    /// workspace: see [`LegBranch::new`]): no arc tangent is evaluated, for callers that need only the leg's
    /// kinematics at intermediate iterations (the torso correction of a walk). [`LegIk::branch_solution`]
    /// finishes it into the [`LegSolution`]. On error `out` is left in an unspecified state.
    ///
    /// Errors: as [`LegIk::solve_branch`] for the reach, a non-finite position or a branch > 3; the pose
    /// errors are checked by [`LegIk::branch_solution`].
    pub fn branch_at(
        &self,
        fixed: &FixedSoleOrientation,
        position: &Vector3,
        branch: usize,
        out: &mut LegBranch,
    ) -> Result<()> {
        check_branch(branch)?;
        check_finite("position", position.as_slice())?;
        let p = fixed.to_leg * position;
        let d = p + fixed.ankle_offset;
        let bases = self.full_pose_bases(&d, &fixed.m)?;
        let g = self.branch_of(bases.0.map(|b| b.trig), branch);
        out.branch = branch;
        out.bases = bases;
        out.d = d;
        out.sole = p + fixed.sole_offset;
        for k in 0..5 {
            out.sin[k] = self.signs[k] * g[k].s;
            out.cos[k] = g[k].c;
        }
        Ok(())
    }

    /// The [`LegSolution`] of a [`LegIk::branch_at`] result: the angles (six arc tangents), the limit check and
    /// the pose errors, as [`LegIk::solve_branch`] for the same target (equal to rounding; the target is
    /// brought into the leg frame by the precomputed products of `fixed`). Errors as [`LegIk::solve_branch`].
    pub fn branch_solution(
        &self,
        fixed: &FixedSoleOrientation,
        branch: &LegBranch,
    ) -> Result<LegSolution> {
        let t = LegTarget {
            d: branch.d,
            m: fixed.m,
            n: fixed.n,
            sole: branch.sole,
        };
        let s = self.finish(
            self.branch_of(branch.bases.angles(), branch.branch),
            &t,
            true,
        );
        self.check_pose_errors(&s)?;
        Ok(s)
    }
}

pub(super) fn check_branch(branch: usize) -> Result<()> {
    if branch > 3 {
        return Err(Error::IndexOutOfRange {
            kind: "leg IK branch",
            index: branch,
            len: 4,
        });
    }
    Ok(())
}

/// A sole orientation and waist angle shared by many leg targets, prepared by
/// [`LegIk::fix_sole_orientation`] for [`LegIk::branch_at`].
#[derive(Clone, Debug, PartialEq)]
pub struct FixedSoleOrientation {
    waist: Real,
    rotation: Matrix3,
    /// `Bᵀ R_wᵀ`: torso-frame vectors into leg-frame coordinates.
    to_leg: Matrix3,
    /// Ankle centre and sole origin relative to the hip (leg frame) for the sole origin at the torso origin.
    ankle_offset: Vector3,
    sole_offset: Vector3,
    /// `Bᵀ R_wᵀ R R0ᵀ B` and the sole normal, leg frame.
    m: Matrix3,
    n: Vector3,
}

impl FixedSoleOrientation {
    /// The waist angle (rad).
    pub fn waist(&self) -> Real {
        self.waist
    }
    /// The sole orientation in the torso frame.
    pub fn rotation(&self) -> &Matrix3 {
        &self.rotation
    }
}

/// One branch of the leg IK up to the sines and cosines of its joint angles ([`LegIk::branch_at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegBranch {
    branch: usize,
    bases: Bases,
    d: Vector3,
    sole: Vector3,
    /// Sines of the five joint angles, chain order (hip roll … ankle roll), before any limit clamping.
    pub sin: [Real; 5],
    /// Their cosines.
    pub cos: [Real; 5],
}

impl Default for LegBranch {
    fn default() -> Self {
        Self::new()
    }
}

impl LegBranch {
    /// A workspace for [`LegIk::branch_at`] (the straight leg, branch 0).
    pub fn new() -> Self {
        let zero = Base::from_sc(0.0, 1.0);
        LegBranch {
            branch: 0,
            bases: Bases([zero; 6]),
            d: Vector3::zeros(),
            sole: Vector3::zeros(),
            sin: [0.0; 5],
            cos: [1.0; 5],
        }
    }
    /// The branch index (0–3).
    pub fn branch(&self) -> usize {
        self.branch
    }
}
