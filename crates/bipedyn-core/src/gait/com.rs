//! The centre of mass of a model with revolute joints only (biped11 with its torso as the root) from the
//! sines and cosines of its joint angles, for the torso correction of [`plan_walk`](super::walk::plan_walk):
//! the leg IK yields the sines and cosines of the joint angles without evaluating them, and this evaluator
//! needs no trigonometry and no frame placements.
//!
//! Leaves to root, each body's subtree is summarised by its mass `M_i` (a constant) and its mass moment
//! `h_i = Σ m_b p_b` about the joint origin in the joint frame; one joint carries it into its parent's
//! frame: `h_parent += A_i R(k_i, θ_i) h_i + M_i t_i`, with `A_i` the placement rotation times the rotation by
//! the joint offset, `t_i` the placement translation and `R(k, θ) h = h cos θ + (k × h) sin θ +
//! k (k·h)(1 − cos θ)` (Rodrigues). The CoM is `h_root / M`. Equal to [`center_of_mass`](crate::center_of_mass)
//! to rounding (a test checks 1e-12 on random configurations).

use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::math::{axis_angle, Real, Vector3};
use crate::model::{JointKind, Model};

/// One joint of a [`TrigCom`].
#[derive(Clone, Debug, PartialEq)]
struct TrigJoint {
    parent: usize,
    idx_q: usize,
    /// The joint axis (joint frame), `None` for the z axis (the D-H joints of biped11: `R h` is then four
    /// multiplications).
    axis: Option<Vector3>,
    /// Placement rotation times the rotation by the joint offset.
    rotation: Rotation,
    /// Placement translation times the subtree mass.
    moment_of_translation: [Real; 3],
    /// True if a child of this joint is not the next joint in index order (a branching: the moments of such
    /// children are accumulated in [`TrigCom::moment`]).
    receives: bool,
}

/// A constant rotation: a signed permutation (the D-H twists of ±90° of biped11: row `r` of `R x` is
/// `sign_r x[index_r]`) or a general matrix (row-major).
#[derive(Clone, Debug, PartialEq)]
enum Rotation {
    Permutation([(usize, Real); 3]),
    Dense([[Real; 3]; 3]),
}

impl Rotation {
    /// `r` as a signed permutation when it is one to 1e-15 (snapped), else as it is.
    fn new(r: &crate::math::Matrix3) -> Self {
        let mut perm = [(0, 0.0); 3];
        for (row, p) in perm.iter_mut().enumerate() {
            let mut found = None;
            for col in 0..3 {
                let x = r[(row, col)];
                if (x.abs() - 1.0).abs() <= 1e-15 && found.is_none() {
                    found = Some((col, x.signum()));
                } else if x.abs() > 1e-15 {
                    return Rotation::Dense(core::array::from_fn(|i| {
                        core::array::from_fn(|j| r[(i, j)])
                    }));
                }
            }
            match found {
                Some(f) => *p = f,
                None => {
                    return Rotation::Dense(core::array::from_fn(|i| {
                        core::array::from_fn(|j| r[(i, j)])
                    }))
                }
            }
        }
        Rotation::Permutation(perm)
    }
}

/// Centre of mass from the sines and cosines of the joint angles (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct TrigCom {
    /// Joints 1… of the model (index `i − 1` for joint `i`).
    joints: Vec<TrigJoint>,
    /// Each body's mass times its CoM (own frame), index = joint index (0 = root link).
    body_moment: Vec<[Real; 3]>,
    total_mass: Real,
    nq: usize,
    /// Moments handed to branching joints by their children (workspace), index = joint index.
    moment: Vec<[Real; 3]>,
    /// The branching joints (see [`TrigJoint::receives`]), and whether the root is one.
    receivers: Vec<usize>,
    root_receives: bool,
}

impl TrigCom {
    /// The evaluator for `model`. Errors with [`Error::InvalidModel`] if a joint is not revolute or the model
    /// has no mass.
    pub fn new(model: &Model) -> Result<Self> {
        let n = model.joints().len();
        let mut subtree = alloc::vec![0.0; n];
        for (i, b) in model.inertias().iter().enumerate() {
            subtree[i] = b.mass;
        }
        for i in (1..n).rev() {
            let p = model.joints()[i].parent;
            subtree[p] += subtree[i];
        }
        let mut joints = Vec::with_capacity(n.saturating_sub(1));
        for (i, j) in model.joints().iter().enumerate().skip(1) {
            let JointKind::Revolute { axis } = j.kind else {
                return Err(Error::InvalidModel {
                    reason: alloc::format!(
                        "TrigCom: joint '{}' is not revolute (only revolute joints are supported)",
                        j.name
                    ),
                });
            };
            if j.parent >= i {
                return Err(Error::InvalidModel {
                    reason: alloc::format!("TrigCom: joint '{}' comes before its parent", j.name),
                });
            }
            let r = j.placement.rotation * axis_angle(&axis, j.offset);
            let t = j.placement.translation * subtree[i];
            joints.push(TrigJoint {
                parent: j.parent,
                idx_q: j.idx_q,
                axis: (axis != Vector3::z()).then_some(axis),
                rotation: Rotation::new(&r),
                moment_of_translation: [t.x, t.y, t.z],
                receives: false,
            });
        }
        let mut receivers = Vec::new();
        for i in 1..n {
            let p = model.joints()[i].parent;
            if p + 1 != i && !receivers.contains(&p) {
                receivers.push(p);
            }
        }
        for &r in &receivers {
            if r > 0 {
                joints[r - 1].receives = true;
            }
        }
        let total_mass = subtree[0];
        if total_mass.is_nan() || total_mass <= 0.0 {
            return Err(Error::InvalidModel {
                reason: alloc::string::String::from(
                    "the model has no mass, its centre of mass is undefined",
                ),
            });
        }
        Ok(Self {
            joints,
            body_moment: model
                .inertias()
                .iter()
                .map(|b| (b.com * b.mass).into())
                .collect(),
            total_mass,
            nq: model.nq(),
            moment: alloc::vec![[0.0; 3]; n],
            root_receives: receivers.contains(&0),
            receivers,
        })
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> Real {
        self.total_mass
    }

    /// The centre of mass in the root frame for joint angles with sines `sin` and cosines `cos` (both of
    /// length `nq`, `q` order; `sin² + cos² = 1` is assumed, not checked). Errors on wrong lengths.
    pub fn com(&mut self, sin: &[Real], cos: &[Real]) -> Result<Vector3> {
        for (what, x) in [("sin", sin), ("cos", cos)] {
            if x.len() != self.nq {
                return Err(Error::SizeMismatch {
                    what,
                    expected: self.nq,
                    got: x.len(),
                });
            }
        }
        // Joints in reverse order; the moment a joint hands to its parent stays in `carry` when the parent is the
        // next joint processed (serial chains), and goes through `self.moment` at branchings.
        for &r in &self.receivers {
            self.moment[r] = [0.0; 3];
        }
        let mut carry = [0.0; 3];
        for (k, j) in self.joints.iter().enumerate().rev() {
            let i = k + 1;
            let b = &self.body_moment[i];
            let mut h = [carry[0] + b[0], carry[1] + b[1], carry[2] + b[2]];
            if j.receives {
                let m = &self.moment[i];
                h = [h[0] + m[0], h[1] + m[1], h[2] + m[2]];
            }
            let (s, c) = (sin[j.idx_q], cos[j.idx_q]);
            let turned = match &j.axis {
                None => [c * h[0] - s * h[1], s * h[0] + c * h[1], h[2]],
                Some(a) => {
                    let h = Vector3::from(h);
                    (h * c + a.cross(&h) * s + a * (a.dot(&h) * (1.0 - c))).into()
                }
            };
            let t = &j.moment_of_translation;
            let up: [Real; 3] = match &j.rotation {
                Rotation::Permutation(p) => {
                    core::array::from_fn(|row| p[row].1 * turned[p[row].0] + t[row])
                }
                Rotation::Dense(r) => core::array::from_fn(|row| {
                    r[row][0] * turned[0] + r[row][1] * turned[1] + r[row][2] * turned[2] + t[row]
                }),
            };
            if j.parent + 1 == i {
                carry = up;
            } else {
                let m = &mut self.moment[j.parent];
                *m = [m[0] + up[0], m[1] + up[1], m[2] + up[2]];
                carry = [0.0; 3];
            }
        }
        let (b, m) = (&self.body_moment[0], &self.moment[0]);
        let m = if self.root_receives { *m } else { [0.0; 3] };
        let total = [
            carry[0] + b[0] + m[0],
            carry[1] + b[1] + m[1],
            carry[2] + b[2] + m[2],
        ];
        Ok(Vector3::new(total[0], total[1], total[2]) / self.total_mass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Data;
    use crate::math::sin_cos;
    use crate::model::biped11::Biped11Params;
    use crate::testing::SplitMix64;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn com_from_sines_and_cosines_equals_center_of_mass() {
        let mut rng = SplitMix64::new(6);
        for params in [Biped11Params::default(), Biped11Params::human(1.5, 50.0)] {
            let model = params.build().unwrap();
            let mut data = Data::new(&model);
            let mut fast = TrigCom::new(&model).unwrap();
            for _ in 0..200 {
                let q: Vec<Real> = (0..model.nq()).map(|_| rng.uniform(-3.0, 3.0)).collect();
                let (sin, cos): (Vec<Real>, Vec<Real>) = q.iter().map(|&x| sin_cos(x)).unzip();
                let c = fast.com(&sin, &cos).unwrap();
                let r = crate::center_of_mass(&model, &mut data, &q).unwrap();
                assert!((c - r).norm() < 1e-12, "{c} vs {r}");
            }
            assert!(fast.com(&[0.0; 3], &[1.0; 3]).is_err());
        }
        let ff = crate::add_free_flyer(&Biped11Params::default().build().unwrap(), "ff").unwrap();
        assert!(TrigCom::new(&ff).is_err());
    }
}
