//! Root-frame ("world") quantities shared by the dynamics algorithms.
//!
//! [`crba`](super::crba), [`aba`](super::aba), [`coriolis`](super::coriolis),
//! [`christoffel`](super::christoffel), the gravity torques and the energies work with spatial vectors
//! expressed in the root frame at the root origin (Plücker coordinates, linear part first). In that form a
//! joint's motion subspace, a body's inertia and a subtree's composite or articulated inertia are just added
//! along the tree, with no frame change per joint; each body is moved into the root frame once per call. This
//! is the layout of Featherstone's "spatial vectors at a fixed point" and of Pinocchio's world-frame
//! algorithms. ([`rnea`](super::rnea) alone runs in joint frames, where it is cheaper.)

use crate::data::Data;
use crate::math::{skew, Matrix3, Matrix6, Real, Vector3};
use crate::model::{BodyShape, JointKind, Model};
use crate::spatial::{Force, Inertia, Motion, SE3};

/// A rigid body's spatial inertia about the root origin in root axes: mass `m`, first moment `h = m c`
/// (kg·m) and rotational inertia `i` about the origin (kg·m²). Sums of these are composite inertias.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldInertia {
    /// Mass (kg).
    pub m: Real,
    /// First mass moment `m c` (kg·m), root frame.
    pub h: Vector3,
    /// Rotational inertia about the root origin (kg·m²), root axes, symmetric.
    pub i: Matrix3,
}

impl Default for WorldInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl WorldInertia {
    /// A massless body.
    #[inline]
    pub fn zero() -> Self {
        Self {
            m: 0.0,
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }
    /// Body inertia `inertia` (in the body frame) seen from the root frame, the body sitting at `o_m_b`.
    #[inline(always)]
    pub fn from_body(inertia: &Inertia, o_m_b: &SE3) -> Self {
        let r = &o_m_b.rotation;
        let c = r * inertia.com + o_m_b.translation;
        Self::from_rotated(inertia.mass, &c, r, &(r * inertia.inertia))
    }

    /// [`WorldInertia::from_body`] using what is known of the body's shape: zero for a massless body, and
    /// for a body-frame-diagonal rotational inertia `R diag(d) Rᵀ` without the full `R I` product (the same
    /// result bit for bit: the skipped terms are exact zeros).
    #[inline(always)]
    pub(crate) fn from_body_shaped(inertia: &Inertia, shape: BodyShape, o_m_b: &SE3) -> Self {
        match shape {
            BodyShape::Massless => Self::zero(),
            BodyShape::Diagonal => {
                let r = &o_m_b.rotation;
                let d = inertia.inertia.diagonal();
                let ri = Matrix3::from_columns(&[
                    r.column(0) * d.x,
                    r.column(1) * d.y,
                    r.column(2) * d.z,
                ]);
                Self::from_rotated(inertia.mass, &(r * inertia.com + o_m_b.translation), r, &ri)
            }
            BodyShape::General => Self::from_body(inertia, o_m_b),
        }
    }

    /// The inertia of mass `m` with its centre of mass at `c` (root frame) and rotational inertia about it
    /// `ri · rᵀ` (`ri = R I_c`, `r = R`).
    #[inline(always)]
    fn from_rotated(m: Real, c: &Vector3, r: &Matrix3, ri: &Matrix3) -> Self {
        // R I_c Rᵀ is symmetric: the upper triangle of (R I_c) Rᵀ, with Rᵀ's columns the rows of R.
        let e = |a: usize, b: usize| {
            ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)]
        };
        let h = c * m;
        // Parallel axis: I_o = I_c + m (|c|² 1 − c cᵀ).
        let (xy, xz, yz) = (
            e(0, 1) - h.x * c.y,
            e(0, 2) - h.x * c.z,
            e(1, 2) - h.y * c.z,
        );
        let i = Matrix3::new(
            e(0, 0) + h.y * c.y + h.z * c.z,
            xy,
            xz,
            xy,
            e(1, 1) + h.x * c.x + h.z * c.z,
            yz,
            xz,
            yz,
            e(2, 2) + h.x * c.x + h.y * c.y,
        );
        Self { m, h, i }
    }

    /// Adds another inertia (rigid union, both about the root origin).
    #[inline]
    pub fn add(&mut self, o: &WorldInertia) {
        self.m += o.m;
        self.h += o.h;
        self.i += o.i;
    }
    /// Momentum `I v` of a body moving with spatial velocity `v` (root frame, at the root origin).
    #[inline(always)]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force::new(
            v.linear * self.m + v.angular.cross(&self.h),
            self.i * v.angular + self.h.cross(&v.linear),
        )
    }
    /// The 6×6 matrix `[[m 1, −[h]×], [[h]×, I_o]]` (linear part first).
    #[inline]
    pub fn to_matrix(&self) -> Matrix6 {
        let mut out = Matrix6::zeros();
        let hx = skew(&self.h);
        for r in 0..3 {
            out[(r, r)] = self.m;
            for c in 0..3 {
                out[(r, c + 3)] = -hx[(r, c)];
                out[(r + 3, c)] = hx[(r, c)];
                out[(r + 3, c + 3)] = self.i[(r, c)];
            }
        }
        out
    }
    /// The 6×6 matrix `(v ×*) I` (the body's share of `İ = v×* I − I v×`), root frame:
    /// `[[m [ω]×, −[ω]×[h]×], [m [v]× + [ω]×[h]×, [ω]× I_o − [v]×[h]×]]`, using `[a]×[b]× = b aᵀ − (a·b) 1`.
    #[inline]
    pub fn cross_times(&self, v: &Motion) -> Matrix6 {
        let (w, lv, h, m) = (&v.angular, &v.linear, &self.h, self.m);
        let wh = h * w.transpose() - Matrix3::identity() * w.dot(h);
        let vh = h * lv.transpose() - Matrix3::identity() * lv.dot(h);
        let mut out = Matrix6::zeros();
        let (mw, mv) = (w * m, lv * m);
        // Top left m [ω]×, bottom left m [v]× + [ω]×[h]×.
        let skew_into = |out: &mut Matrix6, r0: usize, a: &Vector3| {
            out[(r0, 1)] -= a.z;
            out[(r0, 2)] += a.y;
            out[(r0 + 1, 0)] += a.z;
            out[(r0 + 1, 2)] -= a.x;
            out[(r0 + 2, 0)] -= a.y;
            out[(r0 + 2, 1)] += a.x;
        };
        skew_into(&mut out, 0, &mw);
        skew_into(&mut out, 3, &mv);
        for c in 0..3 {
            let wi = w.cross(&self.i.column(c).into_owned());
            for r in 0..3 {
                out[(r, c + 3)] = -wh[(r, c)];
                out[(r + 3, c)] += wh[(r, c)];
                out[(r + 3, c + 3)] = wi[r] - vh[(r, c)];
            }
        }
        out
    }
}

/// `m` as a 6-vector, linear part first.
#[inline]
pub(crate) fn mv(m: &Motion) -> crate::math::Vector6 {
    m.to_vector()
}

/// A 6×6 matrix times a motion, as a force.
#[inline]
pub(crate) fn mat_mul_motion(a: &Matrix6, m: &Motion) -> Force {
    Force::from_vector(&(a * mv(m)))
}

/// Spatial gravity acceleration of the root, `a₀ = (−g, 0)`: the usual trick that makes every body feel
/// gravity as if the base accelerated upwards.
#[inline]
pub(crate) fn root_acceleration(model: &Model) -> Motion {
    Motion::new(-model.gravity(), Vector3::zeros())
}

/// Root-frame motion-subspace columns of every degree of freedom, from `data.joint_placements`:
/// `data.dof_subspace[k]`, `k < nv`.
#[inline]
pub(crate) fn fill_subspace(model: &Model, data: &mut Data) {
    for i in 1..model.joints.len() {
        let m = data.joint_placements[i];
        subspace_of(&model.joints[i], &m, &mut data.dof_subspace);
    }
}

/// Body inertias in the root frame: `data.body_inertia[i]`, from `data.joint_placements`.
#[inline]
pub(crate) fn fill_inertias(model: &Model, data: &mut Data) {
    for i in 1..model.joints.len() {
        data.body_inertia[i] = WorldInertia::from_body_shaped(
            &model.inertias[i],
            model.body_shape[i],
            &data.joint_placements[i],
        );
    }
}

/// Placements, motion subspaces and body inertias at `q` (unchecked: `q` has length `nq`), in one pass
/// over the joints. Writes `data.joint_placements`, `data.dof_subspace`, `data.body_inertia` (not
/// `data.local_placements`, which forward kinematics and RNEA write).
#[inline]
pub(crate) fn world_pass(model: &Model, data: &mut Data, q: &[Real]) {
    crate::math::sin_cos_slice(q, &mut data.q_sin, &mut data.q_cos);
    for &i in &model.level_order {
        let j = &model.joints[i];
        let m = super::kinematics::placed_joint(j, data, q);
        data.joint_placements[i] = m;
        if j.about_z {
            // D-H joints: the axis is the third column of the placement.
            let w: Vector3 = m.rotation.column(2).into_owned();
            data.dof_subspace[j.idx_v] = Motion::new(m.translation.cross(&w), w);
        } else {
            subspace_of(j, &m, &mut data.dof_subspace);
        }
        data.body_inertia[i] =
            WorldInertia::from_body_shaped(&model.inertias[i], model.body_shape[i], &m);
    }
}

#[inline(always)]
pub(crate) fn subspace_of(j: &crate::model::Joint, m: &SE3, s: &mut [Motion]) {
    match j.kind {
        JointKind::Revolute { axis } => {
            let w = m.rotation * axis;
            s[j.idx_v] = Motion::new(m.translation.cross(&w), w);
        }
        JointKind::Prismatic { axis } => {
            s[j.idx_v] = Motion::new(m.rotation * axis, Vector3::zeros());
        }
        JointKind::FreeFlyer => {
            for k in 0..3 {
                let col = m.rotation.column(k).into_owned();
                s[j.idx_v + k] = Motion::new(col, Vector3::zeros());
                s[j.idx_v + 3 + k] = Motion::new(m.translation.cross(&col), col);
            }
        }
        JointKind::Root => {}
    }
}

/// The joint velocity `S q̇ⱼ` of joint `i` in the root frame.
#[inline]
pub(crate) fn joint_motion(model: &Model, data: &Data, i: usize, v: &[Real]) -> Motion {
    let j = &model.joints[i];
    let mut out = Motion::zero();
    for k in 0..j.nv() {
        out += data.dof_subspace[j.idx_v + k] * v[j.idx_v + k];
    }
    out
}

/// Body velocities `data.body_velocity[i]` (root frame, at the root origin) from the subspaces and `v`.
#[inline]
pub(crate) fn fill_velocities(model: &Model, data: &mut Data, v: &[Real]) {
    data.body_velocity[0] = Motion::zero();
    for i in 1..model.joints.len() {
        let p = model.joints[i].parent;
        let vj = joint_motion(model, data, i, v);
        data.body_velocity[i] = data.body_velocity[p] + vj;
    }
}

/// True if joint `a` is `b` or one of its ancestors (from the model's topology table).
#[inline]
pub(crate) fn is_ancestor_or_self(model: &Model, a: usize, b: usize) -> bool {
    model.ancestor[a * model.joints.len() + b]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaped_inertias_equal_the_general_formula() {
        let placement = SE3::from_rpy_xyz([0.4, -1.1, 2.3], [0.3, -0.2, 0.9]);
        let diagonal = Inertia {
            mass: 2.5,
            com: Vector3::new(0.01, -0.2, 0.05),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.03, 0.02, 0.011)),
        };
        assert_eq!(BodyShape::of(&diagonal), BodyShape::Diagonal);
        let fast = WorldInertia::from_body_shaped(&diagonal, BodyShape::Diagonal, &placement);
        let slow = WorldInertia::from_body(&diagonal, &placement);
        assert_eq!(fast, slow);
        let mut general = diagonal;
        general.inertia[(0, 1)] = 0.004;
        general.inertia[(1, 0)] = 0.004;
        assert_eq!(BodyShape::of(&general), BodyShape::General);
        let massless = Inertia::zero();
        assert_eq!(BodyShape::of(&massless), BodyShape::Massless);
        let zero = WorldInertia::from_body_shaped(&massless, BodyShape::Massless, &placement);
        assert_eq!(zero, WorldInertia::from_body(&massless, &placement));
        // A point mass is not massless.
        let point = Inertia {
            mass: 1.0,
            com: Vector3::x(),
            inertia: Matrix3::zeros(),
        };
        assert_eq!(BodyShape::of(&point), BodyShape::Diagonal);
    }
}
