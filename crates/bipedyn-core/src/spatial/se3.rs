use core::ops::Mul;

use crate::error::{Error, Result};
use crate::math::{axis_angle, by_precision, sin_cos, Matrix3, Matrix4, Real, Vector3};

/// How far from orthonormal (entries of `RᵀR − 1`, and `det R − 1`) a placement's rotation may be for the
/// model's checks: 1e-9; 1e-5 with the feature `f32` (a rotation built from angles in `f32` is orthonormal to a
/// few `f32::EPSILON` ≈ 1.2e-7).
pub const RIGID_TOLERANCE: Real = by_precision(1e-9, 1e-5);
use crate::spatial::{Force, Motion};

/// A rigid transform `aMb` (rotation matrix and translation): `p_a = rotation · p_b + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SE3 {
    /// Rotation matrix, columns are the axes of frame b expressed in frame a.
    pub rotation: Matrix3,
    /// Origin of frame b expressed in frame a.
    pub translation: Vector3,
}

impl Default for SE3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl SE3 {
    /// The identity transform.
    #[inline]
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }
    /// From a rotation matrix and a translation.
    #[inline]
    pub fn new(rotation: Matrix3, translation: Vector3) -> Self {
        Self {
            rotation,
            translation,
        }
    }
    /// A pure translation.
    #[inline]
    pub fn from_translation(translation: Vector3) -> Self {
        Self::new(Matrix3::identity(), translation)
    }
    /// A pure rotation.
    #[inline]
    pub fn from_rotation(rotation: Matrix3) -> Self {
        Self::new(rotation, Vector3::zeros())
    }
    /// Rotation about x by `a` radians.
    pub fn rot_x(a: Real) -> Self {
        let (s, c) = sin_cos(a);
        Self::from_rotation(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
    }
    /// Rotation about y by `a` radians.
    pub fn rot_y(a: Real) -> Self {
        let (s, c) = sin_cos(a);
        Self::from_rotation(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
    }
    /// Rotation about z by `a` radians.
    pub fn rot_z(a: Real) -> Self {
        let (s, c) = sin_cos(a);
        Self::from_rotation(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
    }
    /// Rotation about a unit `axis` by `a` radians.
    pub fn rot_axis(axis: &Vector3, a: Real) -> Self {
        Self::from_rotation(axis_angle(axis, a))
    }
    /// Translation along x.
    pub fn trans_x(a: Real) -> Self {
        Self::from_translation(Vector3::new(a, 0.0, 0.0))
    }
    /// Translation along z.
    pub fn trans_z(d: Real) -> Self {
        Self::from_translation(Vector3::new(0.0, 0.0, d))
    }
    /// Roll-pitch-yaw (URDF convention: `R = Rz(yaw) Ry(pitch) Rx(roll)`) and a translation.
    pub fn from_rpy_xyz(rpy: [Real; 3], xyz: [Real; 3]) -> Self {
        let r = Self::rot_z(rpy[2]).rotation
            * Self::rot_y(rpy[1]).rotation
            * Self::rot_x(rpy[0]).rotation;
        Self::new(r, Vector3::new(xyz[0], xyz[1], xyz[2]))
    }
    /// Roll-pitch-yaw angles of the rotation (URDF convention, inverse of [`SE3::from_rpy_xyz`]); pitch in
    /// [−π/2, π/2], roll and yaw in [−π, π].
    ///
    /// Yaw comes from the first column; roll is then read from `Rz(yaw)ᵀ R = Ry(pitch) Rx(roll)`, whose second
    /// row is `(0, cos roll, −sin roll)` whatever the pitch. The rotation rebuilt from the angles is therefore
    /// accurate to rounding even at and near gimbal lock (|pitch| → π/2), where roll and yaw individually are
    /// not determined (when cos(pitch) is below rounding, yaw is 0 and roll takes the whole rotation about the vertical).
    pub fn rpy(&self) -> [Real; 3] {
        let r = &self.rotation;
        // When cos(pitch) is rounding noise the yaw angle is noise too: take 0 (roll carries the rotation).
        let cp = crate::math::sqrt(r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]);
        let yaw = if cp <= 4.0 * Real::EPSILON {
            0.0
        } else {
            crate::math::atan2(r[(1, 0)], r[(0, 0)])
        };
        let (sy, cy) = sin_cos(yaw);
        // m = Rz(yaw)ᵀ R = Ry(pitch) Rx(roll).
        let m00 = cy * r[(0, 0)] + sy * r[(1, 0)];
        let m11 = -sy * r[(0, 1)] + cy * r[(1, 1)];
        let m12 = -sy * r[(0, 2)] + cy * r[(1, 2)];
        let pitch = crate::math::atan2(-r[(2, 0)], m00);
        let roll = crate::math::atan2(-m12, m11);
        [roll, pitch, yaw]
    }
    /// The inverse transform `bMa`.
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self::new(rt, -(rt * self.translation))
    }
    /// Maps a point of frame b to frame a.
    #[inline]
    pub fn act_point(&self, p: &Vector3) -> Vector3 {
        self.rotation * p + self.translation
    }
    /// Maps a point of frame a to frame b.
    #[inline]
    pub fn inv_act_point(&self, p: &Vector3) -> Vector3 {
        self.rotation.tr_mul(&(p - self.translation))
    }
    /// Transforms a spatial motion expressed in b (at b's origin) to a (at a's origin).
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        let v = self.rotation * m.linear + self.translation.cross(&w);
        Motion::new(v, w)
    }
    /// Inverse of [`SE3::act_motion`].
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let v = m.linear - self.translation.cross(&m.angular);
        Motion::new(self.rotation.tr_mul(&v), self.rotation.tr_mul(&m.angular))
    }
    /// Transforms a spatial force expressed in b (moment about b's origin) to a.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rotation * f.linear;
        let ang = self.rotation * f.angular + self.translation.cross(&lin);
        Force::new(lin, ang)
    }
    /// Inverse of [`SE3::act_force`].
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        let ang = f.angular - self.translation.cross(&f.linear);
        Force::new(self.rotation.tr_mul(&f.linear), self.rotation.tr_mul(&ang))
    }
    /// The 4×4 homogeneous matrix.
    pub fn to_homogeneous(&self) -> Matrix4 {
        let mut h = Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        h.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        h
    }
    /// From a 4×4 homogeneous matrix given by a user, checked: every entry finite (else `NonFinite` naming
    /// `what` and the row-major index of the first bad entry), the last row `[0 0 0 1]` and the rotation
    /// orthonormal with determinant +1 within `1e-9` (else `InvalidParameter` naming `what`, with the largest
    /// deviation as its value).
    pub fn try_from_homogeneous(what: &'static str, h: &Matrix4) -> Result<Self> {
        for i in 0..4 {
            for j in 0..4 {
                let x = h[(i, j)];
                if !x.is_finite() {
                    return Err(Error::NonFinite {
                        what,
                        index: 4 * i + j,
                        value: x,
                    });
                }
            }
        }
        let m = Self::from_homogeneous(h);
        let bottom = h[(3, 0)].abs() + h[(3, 1)].abs() + h[(3, 2)].abs() + (h[(3, 3)] - 1.0).abs();
        let e = m.rotation.tr_mul(&m.rotation) - Matrix3::identity();
        let deviation = bottom
            .max(e.abs().max())
            .max((m.rotation.determinant() - 1.0).abs());
        if bottom < RIGID_TOLERANCE && m.is_rigid(RIGID_TOLERANCE) {
            Ok(m)
        } else {
            Err(Error::InvalidParameter {
                name: what.into(),
                value: deviation,
                reason: "not a rigid transform (rotation must be orthonormal with det +1, last row [0 0 0 1])",
            })
        }
    }
    /// From a 4×4 homogeneous matrix (the last row is ignored).
    pub fn from_homogeneous(h: &Matrix4) -> Self {
        Self::new(
            h.fixed_view::<3, 3>(0, 0).into_owned(),
            h.fixed_view::<3, 1>(0, 3).into_owned(),
        )
    }
    /// Largest absolute difference of rotation and translation entries.
    pub fn max_abs_diff(&self, other: &Self) -> Real {
        let dr = (self.rotation - other.rotation).abs().max();
        let dt = (self.translation - other.translation).abs().max();
        if dr > dt {
            dr
        } else {
            dt
        }
    }
    /// True if the rotation is orthonormal with determinant +1 (to `tol`; the model's checks use
    /// [`RIGID_TOLERANCE`]).
    pub fn is_rigid(&self, tol: Real) -> bool {
        let e = self.rotation.tr_mul(&self.rotation) - Matrix3::identity();
        e.abs().max() <= tol && (self.rotation.determinant() - 1.0).abs() <= tol
    }
}

impl Mul for SE3 {
    type Output = SE3;
    #[inline]
    fn mul(self, rhs: SE3) -> SE3 {
        SE3::new(
            self.rotation * rhs.rotation,
            self.rotation * rhs.translation + self.translation,
        )
    }
}

impl Mul<&SE3> for &SE3 {
    type Output = SE3;
    #[inline]
    fn mul(self, rhs: &SE3) -> SE3 {
        SE3::new(
            self.rotation * rhs.rotation,
            self.rotation * rhs.translation + self.translation,
        )
    }
}
