//! Joints: kinds, limits and the joint transform.

use alloc::format;
use alloc::string::String;

use crate::error::{Error, Result};
use crate::math::{skew, Matrix3, Real, Vector3};
use crate::spatial::{Motion, SE3};

/// What a joint lets its child body do relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum JointKind {
    /// The root of the tree (joint 0): the fixed base or, with a [`JointKind::FreeFlyer`] child, the world.
    /// No degrees of freedom.
    Root,
    /// Rotation about a unit `axis` of the joint frame (1 DOF, radians).
    Revolute {
        /// Unit axis in the joint frame (D-H joints use z).
        axis: Vector3,
    },
    /// Translation along a unit `axis` of the joint frame (1 DOF, metres).
    Prismatic {
        /// Unit axis in the joint frame.
        axis: Vector3,
    },
    /// A free 6-DOF joint (floating base), only allowed as a child of the root. Configuration
    /// `[x, y, z, qx, qy, qz, qw]` (translation, then a unit quaternion, scalar last; it is normalised when
    /// used), velocity `[v; ω]`, both expressed in the child (body) frame as in Pinocchio.
    FreeFlyer,
}

impl JointKind {
    /// Number of configuration coordinates.
    #[inline]
    pub fn nq(&self) -> usize {
        match self {
            JointKind::Root => 0,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::FreeFlyer => 7,
        }
    }
    /// Number of velocity coordinates.
    #[inline]
    pub fn nv(&self) -> usize {
        match self {
            JointKind::Root => 0,
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::FreeFlyer => 6,
        }
    }
    /// Short name used in messages and URDF (`revolute`, `prismatic`, `floating`, `root`).
    pub fn type_name(&self) -> &'static str {
        match self {
            JointKind::Root => "root",
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::FreeFlyer => "floating",
        }
    }
}

/// Position, velocity and torque (force) limits of a 1-DOF joint. Infinite values mean "no limit".
///
/// serde: infinite values are written as `"inf"` / `"-inf"` and missing fields read as "no limit" (see
/// the `serialization` module, feature `serde`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct JointLimits {
    /// Lowest position (rad or m).
    #[cfg_attr(feature = "serde", serde(with = "crate::serialization::extended_f64"))]
    pub lower: Real,
    /// Highest position (rad or m).
    #[cfg_attr(feature = "serde", serde(with = "crate::serialization::extended_f64"))]
    pub upper: Real,
    /// Largest speed magnitude (rad/s or m/s).
    #[cfg_attr(feature = "serde", serde(with = "crate::serialization::extended_f64"))]
    pub velocity: Real,
    /// Largest torque (N·m) or force (N) magnitude.
    #[cfg_attr(feature = "serde", serde(with = "crate::serialization::extended_f64"))]
    pub effort: Real,
}

impl Default for JointLimits {
    fn default() -> Self {
        Self::unlimited()
    }
}

impl JointLimits {
    /// No limits at all.
    pub fn unlimited() -> Self {
        Self {
            lower: Real::NEG_INFINITY,
            upper: Real::INFINITY,
            velocity: Real::INFINITY,
            effort: Real::INFINITY,
        }
    }
    /// A position range with unlimited speed and effort.
    pub fn range(lower: Real, upper: Real) -> Self {
        Self {
            lower,
            upper,
            ..Self::unlimited()
        }
    }

    /// Checks the limits: `lower ≤ upper`, neither NaN, `velocity` and `effort` ≥ 0 (infinite for none). The
    /// error names the field at fault as `{name}.lower` (`.upper`, `.velocity`, `.effort`), e.g.
    /// `JointLimits.lower` or `Biped11Params.limits.knee.effort`.
    pub fn validate(&self, name: &str) -> Result<()> {
        let bad = |field: &str, value: Real, reason: &'static str| Error::InvalidParameter {
            name: format!("{name}.{field}"),
            value,
            reason,
        };
        // Blame the value at fault: the NaN one, else the lower limit above the upper one.
        if self.upper.is_nan() && !self.lower.is_nan() {
            return Err(bad("upper", self.upper, "upper limit must not be NaN"));
        }
        if self.lower.is_nan() || self.lower > self.upper {
            return Err(bad(
                "lower",
                self.lower,
                "lower limit must be ≤ upper limit and not NaN",
            ));
        }
        for (field, x) in [("velocity", self.velocity), ("effort", self.effort)] {
            if x.is_nan() || x < 0.0 {
                return Err(bad(field, x, "must be ≥ 0 (infinity for none)"));
            }
        }
        Ok(())
    }
}

/// One joint of a [`Model`](crate::Model) and the body (link) it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique joint name.
    pub name: String,
    /// Joint kind and axis.
    pub kind: JointKind,
    /// Parent joint (0 = the root). Always smaller than this joint's index.
    pub parent: usize,
    /// Placement of this joint's frame in its parent joint's frame at zero motion (`parentMjoint`); the offset
    /// is not included.
    pub placement: SE3,
    /// Constant added to the joint variable before it moves the joint (the D-H tables' "θ2 + 90°"); 0 for
    /// free-flyers.
    pub offset: Real,
    /// First index of this joint in `q`.
    pub idx_q: usize,
    /// First index of this joint in `v`.
    pub idx_v: usize,
    // Precomputed constants of the joint transform (see `local_transform`).
    pub(crate) rot_a: Matrix3,
    pub(crate) rot_b: Matrix3,
    pub(crate) rot_c: Matrix3,
    /// Revolute about +z (every D-H joint): the transform is `A · Rz(q)`, 12 multiplications.
    pub(crate) about_z: bool,
    /// When `A` is a signed permutation (D-H twists and offsets that are multiples of 90°): column k of `A` is
    /// `sign[k] · e[index[k]]`, so `R_parent · A` costs no multiplication.
    pub(crate) perm: Option<([usize; 3], [Real; 3])>,
}

impl Joint {
    pub(crate) fn new(
        name: String,
        kind: JointKind,
        parent: usize,
        placement: SE3,
        offset: Real,
        idx_q: usize,
        idx_v: usize,
    ) -> Self {
        let mut j = Joint {
            name,
            kind,
            parent,
            placement,
            offset,
            idx_q,
            idx_v,
            rot_a: placement.rotation,
            rot_b: Matrix3::zeros(),
            rot_c: Matrix3::zeros(),
            about_z: false,
            perm: None,
        };
        j.precompute();
        j
    }

    /// Revolute joints: `placement.R · R(axis, offset + q) = A + sin q · A[k]× + (1 − cos q) · A[k]×²` with
    /// `A = placement.R · R(axis, offset)`, so the joint transform costs one sin/cos and 18 multiplications.
    fn precompute(&mut self) {
        match self.kind {
            JointKind::Revolute { axis } => {
                let k = skew(&axis);
                let a = self.placement.rotation * crate::math::axis_angle(&axis, self.offset);
                self.rot_a = a;
                self.rot_b = a * k;
                self.rot_c = a * k * k;
                self.about_z = axis == Vector3::z();
                self.perm = signed_permutation(&a);
            }
            _ => {
                self.rot_a = self.placement.rotation;
            }
        }
    }

    /// Number of configuration coordinates.
    #[inline]
    pub fn nq(&self) -> usize {
        self.kind.nq()
    }
    /// Number of velocity coordinates.
    #[inline]
    pub fn nv(&self) -> usize {
        self.kind.nv()
    }

    /// Placement of this joint's frame in its parent's frame for joint coordinates `qj` (length `nq()`):
    /// `parentMjoint(q) = placement · motion(offset + q)`.
    #[inline]
    pub fn local_transform(&self, qj: &[Real]) -> SE3 {
        let (s, c) = match self.kind {
            JointKind::Revolute { .. } => crate::math::sin_cos(qj[0]),
            _ => (0.0, 1.0),
        };
        self.local_transform_sc(qj, s, c)
    }

    /// [`Joint::local_transform`] with `s, c = sin qj[0], cos qj[0]` given (revolute joints; ignored by the
    /// others).
    #[inline(always)]
    pub(crate) fn local_transform_sc(&self, qj: &[Real], s: Real, c: Real) -> SE3 {
        match self.kind {
            JointKind::Root => SE3::identity(),
            JointKind::Revolute { .. } if self.about_z => {
                let a = &self.rot_a;
                let (a0, a1) = (a.column(0), a.column(1));
                let mut r = *a;
                r.set_column(0, &(a0 * c + a1 * s));
                r.set_column(1, &(a1 * c - a0 * s));
                SE3::new(r, self.placement.translation)
            }
            JointKind::Revolute { .. } => SE3::new(
                self.rot_a + self.rot_b * s + self.rot_c * (1.0 - c),
                self.placement.translation,
            ),
            JointKind::Prismatic { axis } => SE3::new(
                self.rot_a,
                self.placement.translation + self.rot_a * axis * (qj[0] + self.offset),
            ),
            JointKind::FreeFlyer => {
                let m = free_flyer_transform(qj);
                self.placement * m
            }
        }
    }

    /// Column `k` (`k < nv()`) of the joint's motion subspace, expressed in the joint frame.
    #[inline]
    pub fn motion_subspace(&self, k: usize) -> Motion {
        match self.kind {
            JointKind::Root => Motion::zero(),
            JointKind::Revolute { axis } => Motion::new(Vector3::zeros(), axis),
            JointKind::Prismatic { axis } => Motion::new(axis, Vector3::zeros()),
            JointKind::FreeFlyer => {
                let mut m = Motion::zero();
                if k < 3 {
                    m.linear[k] = 1.0;
                } else {
                    m.angular[k - 3] = 1.0;
                }
                m
            }
        }
    }
}

/// If `a` is a signed permutation matrix (to 1e-15, then snapped), its column → (row index, sign) map.
pub(crate) fn signed_permutation(a: &Matrix3) -> Option<([usize; 3], [Real; 3])> {
    let mut index = [0usize; 3];
    let mut sign = [0.0; 3];
    for k in 0..3 {
        let col = a.column(k);
        let mut found = false;
        for r in 0..3 {
            let x = col[r];
            if (x.abs() - 1.0).abs() <= 1e-15 {
                if found {
                    return None;
                }
                found = true;
                index[k] = r;
                sign[k] = if x > 0.0 { 1.0 } else { -1.0 };
            } else if x.abs() > 1e-15 {
                return None;
            }
        }
        if !found {
            return None;
        }
    }
    Some((index, sign))
}

impl Joint {
    /// Root-frame placement of this joint given its parent's, `⁰Hᵢ = ⁰H_parent · parentHᵢ(q)` (eq. 2), for the
    /// whole configuration `q` (this joint's coordinates are read at `idx_q` only off the D-H fast path) and
    /// `s, c = sin q[idx_q], cos q[idx_q]` (used by revolute joints only).
    #[inline(always)]
    pub(crate) fn world_placement(&self, parent: &SE3, q: &[Real], s: Real, c: Real) -> SE3 {
        if self.about_z {
            self.world_placement_about_z(parent, s, c)
        } else {
            parent * &self.local_transform_sc(&q[self.idx_q..self.idx_q + self.nq()], s, c)
        }
    }

    /// [`Joint::world_placement`] of a revolute joint about its z axis (`self.about_z`: every D-H joint):
    /// `R = R_parent · A · Rz(q)`, the first two columns of `R_parent · A` turned by q.
    #[inline(always)]
    pub(crate) fn world_placement_about_z(&self, parent: &SE3, s: Real, c: Real) -> SE3 {
        let r = match &self.perm {
            Some((index, sign)) => {
                // Column k of R_parent · A is sign[k] · (column index[k] of R_parent): fold the signs into
                // the sine and cosine (exact: the signs are ±1).
                let cols = &parent.rotation.data.0;
                let col = |k: usize| Vector3::from(cols[index[k]]);
                let (u, v, w) = (col(0), col(1), col(2));
                let (c0, s0, c1, s1) = (c * sign[0], s * sign[0], c * sign[1], s * sign[1]);
                Matrix3::from_columns(&[u * c0 + v * s1, v * c1 - u * s0, w * sign[2]])
            }
            None => {
                let b = parent.rotation * self.rot_a;
                let (b0, b1) = (b.column(0), b.column(1));
                Matrix3::from_columns(&[b0 * c + b1 * s, b1 * c - b0 * s, b.column(2).into_owned()])
            }
        };
        SE3::new(
            r,
            parent.rotation * self.placement.translation + parent.translation,
        )
    }
}

/// The transform of a free-flyer configuration `[x, y, z, qx, qy, qz, qw]` (the quaternion is normalised).
pub fn free_flyer_transform(qj: &[Real]) -> SE3 {
    let (x, y, z, w) = (qj[3], qj[4], qj[5], qj[6]);
    let n2 = x * x + y * y + z * z + w * w;
    let s = if n2 > 0.0 { 2.0 / n2 } else { 0.0 };
    let r = Matrix3::new(
        1.0 - s * (y * y + z * z),
        s * (x * y - z * w),
        s * (x * z + y * w),
        s * (x * y + z * w),
        1.0 - s * (x * x + z * z),
        s * (y * z - x * w),
        s * (x * z - y * w),
        s * (y * z + x * w),
        1.0 - s * (x * x + y * y),
    );
    SE3::new(r, Vector3::new(qj[0], qj[1], qj[2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::axis_angle;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn joint_transforms_equal_placement_times_motion() {
        let placement = SE3::from_rpy_xyz([0.3, -0.2, 1.1], [0.1, 0.2, -0.3]);
        let axes = [
            Vector3::z(),
            Vector3::x(),
            Vector3::new(0.3, -0.5, 0.8).normalize(),
        ];
        for axis in axes {
            for offset in [0.0, 0.7] {
                let j = Joint::new(
                    "j".into(),
                    JointKind::Revolute { axis },
                    0,
                    placement,
                    offset,
                    0,
                    0,
                );
                let p = Joint::new(
                    "p".into(),
                    JointKind::Prismatic { axis },
                    0,
                    placement,
                    offset,
                    0,
                    0,
                );
                for q in [-2.0, 0.0, 0.4, 3.0] {
                    let expect = placement * SE3::from_rotation(axis_angle(&axis, q + offset));
                    assert!(j.local_transform(&[q]).max_abs_diff(&expect) < 1e-14);
                    let expect = placement * SE3::from_translation(axis * (q + offset));
                    assert!(p.local_transform(&[q]).max_abs_diff(&expect) < 1e-14);
                }
            }
        }
        // The fused root-frame step equals parent · local for every kind of placement (signed permutation or not).
        let parent = SE3::from_rpy_xyz([0.5, 0.1, -0.3], [1.0, 0.0, 2.0]);
        for placement in [
            placement,
            SE3::rot_x(crate::math::consts::FRAC_PI_2) * SE3::trans_x(0.3),
        ] {
            for offset in [0.0, crate::math::consts::FRAC_PI_2, 0.3] {
                let j = Joint::new(
                    "j".into(),
                    JointKind::Revolute { axis: Vector3::z() },
                    0,
                    placement,
                    offset,
                    0,
                    0,
                );
                for q in [-1.0, 0.2] {
                    let (s, c) = crate::math::sin_cos(q);
                    let (local, world) = (
                        j.local_transform_sc(&[q], s, c),
                        j.world_placement(&parent, &[q], s, c),
                    );
                    assert!(local.max_abs_diff(&j.local_transform(&[q])) < 1e-15);
                    assert!(world.max_abs_diff(&(parent * local)) < 1e-15);
                }
            }
        }
        let f = Joint::new(
            "f".into(),
            JointKind::FreeFlyer,
            0,
            SE3::identity(),
            0.0,
            0,
            0,
        );
        // Quaternion of a rotation by 0.5 rad about z, scaled by 2 (normalised internally).
        let (s, c) = crate::math::sin_cos(0.25);
        let m = f.local_transform(&[1.0, 2.0, 3.0, 0.0, 0.0, 2.0 * s, 2.0 * c]);
        let expect = SE3::new(axis_angle(&Vector3::z(), 0.5), Vector3::new(1.0, 2.0, 3.0));
        assert!(m.max_abs_diff(&expect) < 1e-14);
    }
}
