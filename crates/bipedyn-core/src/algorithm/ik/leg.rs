//! Closed-form inverse kinematics of one 5-DOF leg of biped11 (hip roll, hip pitch, knee, ankle pitch, ankle
//! roll), given the waist angle θ1.
//!
//! The paper announces an inverse kinematics analysis (abstract) but prints no IK equations; the closed form
//! below is derived from the leg's structure (section II, Tables 1–2 as read by
//! [`biped11`]).
//!
//! # Geometry
//! The solver does not hard-code the D-H tables: [`LegIk::from_chain`] reads the leg from a [`Model`] at its
//! neutral configuration and checks that it has the structure the closed form needs (a
//! [`Error::InvalidModel`] names what is missing otherwise):
//!
//! * the waist is a revolute joint; the five leg joints are revolute and form a serial chain below it, and the
//!   sole frame hangs on the last one;
//! * the hip roll and hip pitch axes are perpendicular and intersect at the **hip centre** `H`;
//! * the knee and ankle pitch axes are parallel to the hip pitch axis, and at q = 0 the knee axis passes
//!   through `K = H − l4 b_z` and the ankle pitch axis through `A = K − l5 b_z` (straight leg, `b_z` the unit
//!   vector from the knee up to the hip);
//! * the ankle roll axis is parallel to the hip roll axis and passes through the **ankle centre** `A`;
//! * the sole frame's z axis is `b_z` at q = 0 and the ankle lies on it, `ankle_height` above the sole origin.
//!
//! With the leg frame `B = [b_x b_y b_z]` (`b_y` the hip pitch axis, `b_x = b_y × b_z`, in the torso frame at
//! θ1 = 0) and `gₖ = sₖ θₖ` (`sₖ = ±1` the direction of joint k's axis along `b_x` or `b_y`), the product of
//! exponentials at q = 0 gives, in leg-frame coordinates,
//!
//! ```text
//! A − H        = Rx(g2) Ry(g3) [ (0, 0, −l4) + Ry(g4) (0, 0, −l5) ]
//! R_sole R0ᵀ   = Rx(g2) Ry(g3 + g4 + g5) Rx(g6)          (R0: the sole's orientation at q = 0)
//! ```
//!
//! (indices as for the left leg, θ2…θ6). Any [`Biped11Params`] — l2 ≠ l7,
//! l4 ≠ l9, any ankle height — gives such a leg; [`LegIk::from_params`] builds the model and reads it.
//!
//! # Solution
//! 1. The ankle centre follows from the sole pose: `A = p + ankle_height · n` (`n` the sole normal, its z
//!    axis), brought into the pelvis frame by undoing the waist rotation θ1.
//! 2. **Hip roll**: `Rx(−g2)(A − H)` must lie in the leg's sagittal plane, so
//!    `g2 = atan2(d_y, −d_z)` (ankle below the hip along the leg) or `g2 + π` (ankle above it; beyond the hip
//!    roll range of biped11, but returned and flagged). This is ill-conditioned when the ankle comes near the
//!    hip roll axis (ρ = √(d_y² + d_z²) → 0); for a full pose the orientation also gives g2
//!    (`(M₁₀, −M₂₀) = sin σ (sin g2, cos g2)`), and [`LegIk::solve`] combines the two when they agree, so that
//!    the angle stays accurate to ~1e-15 rad there (and takes it from the orientation alone on the axis).
//! 3. **Knee**: the planar two-link problem, `cos g4 = (|d|² − l4² − l5²) / (2 l4 l5)`, `g4 = ±acos(…)`
//!    (computed as `atan2(√((1 − c)(1 + c)), c)`).
//!    The acos argument is clamped to `[−1, 1]` when it exceeds it by at most [`REACH_TOLERANCE`] (the straight
//!    and fully folded knee, where rounding pushes it just past ±1); beyond that the target is
//!    [`Error::Unreachable`]. Near the straight knee the knee angle is ill-conditioned (an error ε in the
//!    distance gives an error ~√ε in the angle) but the resulting sole pose is not.
//! 4. **Hip pitch**: `g3 = atan2(u_x, u_z) − atan2(l5 sin g4, l4 + l5 cos g4)`, `u` the hip-to-ankle vector
//!    reversed.
//! 5. **Ankle**: `Rx(−g2) R_sole R0ᵀ = Ry(σ) Rx(g6)` with `σ = g3 + g4 + g5` gives `g6` and `σ`, then
//!    `g5 = σ − g3 − g4`.
//!
//! Every branch (2 hip roll × 2 knee, and × 2 ankle for [`LegIk::solve_normal`]) is returned in a fixed-size
//! [`LegIkSolutions`] (no allocation), each with its own limit check and its own position and orientation
//! error recomputed by the closed-form forward kinematics, so that a solution is never silently wrong. The
//! angles carry their sines and cosines (from the vectors whose `atan2` gives them, and through the sum and
//! difference formulas), so a solve costs six `atan2`, a few square roots and one `sin_cos` (for θ1).
//!
//! # The two orientation components
//! Five joints can place the sole (3 coordinates) and orient its **normal** (2 angles), but not choose the
//! foot's yaw about the normal: biped11 has no hip yaw joint, so that yaw follows from the other five
//! constraints. Two entry points make this explicit:
//!
//! * [`LegIk::solve_normal`] takes the sole position and its unit normal (the sole frame's z axis, torso
//!   frame). The yaw is whatever the leg gives; each solution's `orientation_error` is the angle between the
//!   target and reached normals.
//! * [`LegIk::solve`] takes a full sole pose. It solves with the position and orientation, then compares the
//!   reached orientation with the target's: if they differ by more than [`LegIk::orientation_tolerance`]
//!   (default 1e-9 rad) — a target whose yaw about its normal the leg cannot produce — the result is
//!   [`Error::Unreachable`] with the angle. The same holds for the position and
//!   [`LegIk::position_tolerance`].
//!
//! # Limits
//! Angles are returned in `(−π, π]`, shifted by ±2π where that brings them inside a joint's range. A value
//! outside a limit by at most [`LIMIT_TOLERANCE`] is clamped onto it (and its pose error recomputed); beyond,
//! the joint is flagged in [`LegSolution::out_of_limits`].

use alloc::format;
use alloc::string::String;

use crate::data::Data;
use crate::error::{check_finite, Error, Result};
use crate::math::{
    abs, asin, atan2, axis_angle, sin_cos, sqrt, FrameIndex, JointIndex, Matrix3, Real, Vector3,
};
use crate::model::biped11::{self, Biped11Params};
use crate::model::{JointKind, Model};
use crate::spatial::SE3;

/// How far past ±1 the knee's acos argument may be and still be clamped (a relative length mismatch of about
/// `REACH_TOLERANCE · l4 l5 / (l4 + l5)²`, 2.5e-11 for equal links).
pub const REACH_TOLERANCE: Real = 1e-10;
/// How far (rad) outside a joint limit an angle may be and still be clamped onto the limit.
pub const LIMIT_TOLERANCE: Real = 1e-10;
/// Capacity of [`LegIkSolutions`]: 2 hip roll × 2 knee × 2 ankle branches ([`LegIk::solve_normal`]).
pub const MAX_LEG_SOLUTIONS: usize = 8;

const PI: Real = core::f64::consts::PI;
const TWO_PI: Real = 2.0 * PI;
/// Tolerance of the structural checks of [`LegIk::from_chain`] (m for lengths, 1 for unit-vector components).
const STRUCTURE_TOLERANCE: Real = 1e-9;

/// Which leg of biped11.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LegSide {
    /// The left leg, θ2…θ6 (`q[1..6]`).
    Left,
    /// The right leg, θ7…θ11 (`q[6..11]`).
    Right,
}

impl LegSide {
    fn name(self) -> &'static str {
        match self {
            LegSide::Left => "left",
            LegSide::Right => "right",
        }
    }
}

/// One solution branch of the leg IK.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegSolution {
    /// Joint angles (rad) in chain order: hip roll, hip pitch, knee, ankle pitch, ankle roll.
    pub q: [Real; 5],
    /// True if every angle is inside its joint's range.
    pub within_limits: bool,
    /// For each of the five joints, true if its angle is outside the joint's range.
    pub out_of_limits: [bool; 5],
    /// Distance (m) between the target sole position and the one these angles reach (closed-form FK).
    pub position_error: Real,
    /// Angle (rad) between the target and the reached sole orientation ([`LegIk::solve`]) or sole normal
    /// ([`LegIk::solve_normal`]).
    pub orientation_error: Real,
}

impl LegSolution {
    const EMPTY: LegSolution = LegSolution {
        q: [0.0; 5],
        within_limits: false,
        out_of_limits: [false; 5],
        position_error: 0.0,
        orientation_error: 0.0,
    };
    /// The first joint (0 = hip roll … 4 = ankle roll) outside its range, if any.
    pub fn first_violation(&self) -> Option<usize> {
        self.out_of_limits.iter().position(|&v| v)
    }
}

/// Every solution branch of one leg IK query, in a fixed-size array (no allocation).
///
/// Order: hip roll branch (ankle below the hip along the leg first), then for [`LegIk::solve_normal`] the
/// ankle branch (|ankle roll| ≤ 90° first), then the knee branch (θ of the knee ≥ 0 first, i.e. flexion for
/// biped11). At a singular configuration (straight or folded knee) two branches coincide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegIkSolutions {
    solutions: [LegSolution; MAX_LEG_SOLUTIONS],
    count: usize,
}

impl LegIkSolutions {
    const EMPTY: LegIkSolutions = LegIkSolutions {
        solutions: [LegSolution::EMPTY; MAX_LEG_SOLUTIONS],
        count: 0,
    };
    fn push(&mut self, s: LegSolution) {
        if self.count < MAX_LEG_SOLUTIONS {
            self.solutions[self.count] = s;
            self.count += 1;
        }
    }
    /// The solutions found.
    pub fn as_slice(&self) -> &[LegSolution] {
        &self.solutions[..self.count]
    }
    /// Number of solutions.
    pub fn len(&self) -> usize {
        self.count
    }
    /// True if there is none.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }
    /// Iterates over the solutions.
    pub fn iter(&self) -> core::slice::Iter<'_, LegSolution> {
        self.as_slice().iter()
    }
    /// The first solution inside the joint limits, in the order of [`LegIkSolutions`].
    pub fn first_within_limits(&self) -> Option<&LegSolution> {
        self.iter().find(|s| s.within_limits)
    }
}

impl<'a> IntoIterator for &'a LegIkSolutions {
    type Item = &'a LegSolution;
    type IntoIter = core::slice::Iter<'a, LegSolution>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// The closed-form IK of one biped11-like leg: the geometry read once from a [`Model`] (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct LegIk {
    side: LegSide,
    /// Waist axis (unit) and a point on it, torso frame.
    waist_axis: Vector3,
    waist_point: Vector3,
    /// Hip centre, torso frame at θ1 = 0.
    hip: Vector3,
    /// Leg frame `B`, columns `b_x b_y b_z` in the torso frame at θ1 = 0.
    basis: Matrix3,
    /// `R0ᵀ B`, R0 the sole orientation at q = 0.
    r0t_basis: Matrix3,
    thigh: Real,
    shank: Real,
    /// `1 / (2 l4 l5)`.
    inv_2l4l5: Real,
    ankle_height: Real,
    /// `sₖ`: joint k turns about `sₖ b_x` (rolls) or `sₖ b_y` (pitches).
    signs: [Real; 5],
    lower: [Real; 5],
    upper: [Real; 5],
    waist_idx_q: usize,
    idx_q: [usize; 5],
    /// Largest position error (m) that [`LegIk::solve`] accepts; default 1e-9.
    pub position_tolerance: Real,
    /// Largest orientation error (rad) that [`LegIk::solve`] accepts (the yaw about the sole normal that the
    /// leg cannot choose); default 1e-9.
    pub orientation_tolerance: Real,
}

/// `a` wrapped into `(−π, π]`, for `|a| < 9π` (the unwrapped sums of [`Angle`] stay below 6π).
#[inline]
fn wrap(mut a: Real) -> Real {
    for _ in 0..4 {
        if a > PI {
            a -= TWO_PI;
        } else if a <= -PI {
            a += TWO_PI;
        } else {
            break;
        }
    }
    a
}

/// How an angle relates to its joint's range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Fit {
    /// Inside (possibly after a ±2π shift).
    Inside,
    /// Outside by at most [`LIMIT_TOLERANCE`], moved onto the limit.
    Clamped,
    /// Outside.
    Outside,
}

/// Fits a wrapped angle into `[lo, hi]` (±2π, then clamping within [`LIMIT_TOLERANCE`]).
#[inline]
fn fit_limits(a: Real, lo: Real, hi: Real) -> (Real, Fit) {
    if a >= lo && a <= hi {
        return (a, Fit::Inside);
    }
    let up = a + TWO_PI;
    if up >= lo && up <= hi {
        return (up, Fit::Inside);
    }
    let down = a - TWO_PI;
    if down >= lo && down <= hi {
        return (down, Fit::Inside);
    }
    if a < lo && a >= lo - LIMIT_TOLERANCE {
        return (lo, Fit::Clamped);
    }
    if a > hi && a <= hi + LIMIT_TOLERANCE {
        return (hi, Fit::Clamped);
    }
    (a, Fit::Outside)
}

/// Closest points of the lines `p1 + t u` and `p2 + s v` (unit directions, not parallel).
fn closest_points(p1: &Vector3, u: &Vector3, p2: &Vector3, v: &Vector3) -> (Vector3, Vector3) {
    let w0 = p1 - p2;
    let b = u.dot(v);
    let d = u.dot(&w0);
    let e = v.dot(&w0);
    let den = 1.0 - b * b;
    let t = (b * e - d) / den;
    let s = (e - b * d) / den;
    (p1 + u * t, p2 + v * s)
}

fn invalid(side: LegSide, what: &str) -> Error {
    Error::InvalidModel {
        reason: format!(
            "{} leg is not a biped11-like leg for closed-form IK: {what}",
            side.name()
        ),
    }
}

/// The leg target in leg-frame coordinates: ankle centre relative to the hip, and `R R0ᵀ` conjugated by B.
struct LegTarget {
    d: Vector3,
    m: Matrix3,
    /// Target sole normal (B coordinates), and sole origin relative to the hip.
    n: Vector3,
    sole: Vector3,
}

impl LegIk {
    /// The leg `side` of a biped11 model (joints and frames named as in [`biped11`]).
    pub fn new(model: &Model, side: LegSide) -> Result<Self> {
        let (first, sole) = match side {
            LegSide::Left => (biped11::LEFT_LEG, biped11::LEFT_SOLE),
            LegSide::Right => (biped11::RIGHT_LEG, biped11::RIGHT_SOLE),
        };
        let waist = model.joint_id(biped11::JOINT_NAMES[0])?;
        let mut leg = [0; 5];
        for (k, j) in leg.iter_mut().enumerate() {
            *j = model.joint_id(biped11::JOINT_NAMES[first + k])?;
        }
        Self::from_chain(model, side, waist, leg, model.frame_id(sole)?)
    }

    /// The leg `side` of the biped11 model built from `params`.
    pub fn from_params(params: &Biped11Params, side: LegSide) -> Result<Self> {
        Self::new(&params.build()?, side)
    }

    /// A leg given by its joints: the waist, the five leg joints in chain order (hip roll, hip pitch, knee,
    /// ankle pitch, ankle roll) and the sole frame. Targets are expressed in the frame of the waist's parent
    /// joint (the torso). Checks the structure of the module docs and names what is wrong.
    pub fn from_chain(
        model: &Model,
        side: LegSide,
        waist: JointIndex,
        leg: [JointIndex; 5],
        sole: FrameIndex,
    ) -> Result<Self> {
        let axis_of = |j: JointIndex| -> Result<Vector3> {
            match model.joint(j)?.kind {
                JointKind::Revolute { axis } => Ok(axis),
                _ => Err(invalid(
                    side,
                    &format!("joint '{}' is not revolute", model.joints()[j].name),
                )),
            }
        };
        let waist_local_axis = axis_of(waist)?;
        let mut parent = waist;
        for &j in &leg {
            axis_of(j)?;
            if model.joints()[j].parent != parent {
                return Err(invalid(
                    side,
                    &format!(
                        "joint '{}' is not the child of '{}'",
                        model.joints()[j].name,
                        model.joints()[parent].name
                    ),
                ));
            }
            parent = j;
        }
        let sole_frame = model.frame(sole)?;
        if sole_frame.parent != leg[4] {
            return Err(invalid(
                side,
                &format!(
                    "the sole frame '{}' is not on the ankle roll body",
                    sole_frame.name
                ),
            ));
        }
        let mut data = Data::new(model);
        crate::forward_kinematics(model, &mut data, &model.neutral())?;
        let torso = data.joint_placements[model.joints()[waist].parent].inverse();
        let placement = |j: JointIndex| torso * data.joint_placements[j];
        let w = placement(waist);
        let waist_axis = w.rotation * waist_local_axis;
        let waist_point = w.translation;
        let mut o = [Vector3::zeros(); 5];
        let mut a = [Vector3::zeros(); 5];
        for k in 0..5 {
            let m = placement(leg[k]);
            o[k] = m.translation;
            a[k] = m.rotation * axis_of(leg[k])?;
        }
        let s0 = torso * data.frame_placements[sole];
        let tol = STRUCTURE_TOLERANCE;
        if abs(a[0].dot(&a[1])) > tol {
            return Err(invalid(
                side,
                "hip roll and hip pitch axes are not perpendicular",
            ));
        }
        let (h_roll, h) = closest_points(&o[0], &a[0], &o[1], &a[1]);
        if (h - h_roll).norm() > tol {
            return Err(invalid(
                side,
                "hip roll and hip pitch axes do not intersect",
            ));
        }
        let b_y = a[1];
        let mut signs = [0.0; 5];
        signs[1] = 1.0;
        for k in [2, 3] {
            if a[k].cross(&b_y).norm() > tol {
                return Err(invalid(
                    side,
                    "knee or ankle pitch axis not parallel to the hip pitch axis",
                ));
            }
            signs[k] = if a[k].dot(&b_y) > 0.0 { 1.0 } else { -1.0 };
        }
        let foot = |p: &Vector3, o: &Vector3, a: &Vector3| o + a * a.dot(&(p - o));
        let knee = foot(&h, &o[2], &a[2]);
        let thigh = (h - knee).norm();
        if thigh <= tol {
            return Err(invalid(side, "zero thigh length"));
        }
        let b_z = (h - knee) / thigh;
        let b_x = b_y.cross(&b_z);
        if abs(abs(a[0].dot(&b_x)) - 1.0) > tol {
            return Err(invalid(
                side,
                "hip roll axis not perpendicular to the thigh at q = 0",
            ));
        }
        signs[0] = if a[0].dot(&b_x) > 0.0 { 1.0 } else { -1.0 };
        let ankle = foot(&knee, &o[3], &a[3]);
        let shank = (knee - ankle).norm();
        if shank <= tol || ((knee - ankle) / shank - b_z).norm() > tol {
            return Err(invalid(
                side,
                "the shank is not aligned with the thigh at q = 0",
            ));
        }
        if abs(abs(a[4].dot(&b_x)) - 1.0) > tol {
            return Err(invalid(
                side,
                "ankle roll axis not parallel to the hip roll axis",
            ));
        }
        signs[4] = if a[4].dot(&b_x) > 0.0 { 1.0 } else { -1.0 };
        if (foot(&ankle, &o[4], &a[4]) - ankle).norm() > tol {
            return Err(invalid(
                side,
                "ankle pitch and ankle roll axes do not intersect",
            ));
        }
        if (s0.rotation.column(2) - b_z).norm() > tol {
            return Err(invalid(
                side,
                "the sole normal is not along the leg at q = 0",
            ));
        }
        let ankle_in_sole = s0.inverse().act_point(&ankle);
        if abs(ankle_in_sole.x) > tol || abs(ankle_in_sole.y) > tol {
            return Err(invalid(side, "the ankle centre is not on the sole normal"));
        }
        let basis = Matrix3::from_columns(&[b_x, b_y, b_z]);
        let mut lower = [0.0; 5];
        let mut upper = [0.0; 5];
        let mut idx_q = [0; 5];
        for k in 0..5 {
            let i = model.joints()[leg[k]].idx_q;
            idx_q[k] = i;
            lower[k] = model.lower_limits()[i];
            upper[k] = model.upper_limits()[i];
        }
        Ok(Self {
            side,
            waist_axis,
            waist_point,
            hip: h,
            basis,
            r0t_basis: s0.rotation.transpose() * basis,
            thigh,
            shank,
            inv_2l4l5: 1.0 / (2.0 * thigh * shank),
            ankle_height: ankle_in_sole.z,
            signs,
            lower,
            upper,
            waist_idx_q: model.joints()[waist].idx_q,
            idx_q,
            position_tolerance: 1e-9,
            orientation_tolerance: 1e-9,
        })
    }

    /// Which leg.
    pub fn side(&self) -> LegSide {
        self.side
    }
    /// Thigh length l4 (hip centre to knee axis), m.
    pub fn thigh(&self) -> Real {
        self.thigh
    }
    /// Shank length l5 (knee axis to ankle centre), m.
    pub fn shank(&self) -> Real {
        self.shank
    }
    /// Height of the ankle centre above the sole origin, m.
    pub fn ankle_height(&self) -> Real {
        self.ankle_height
    }
    /// Hip centre in the torso frame at θ1 = 0, m.
    pub fn hip_centre(&self) -> Vector3 {
        self.hip
    }
    /// Indices in `q` of the five leg joints.
    pub fn q_indices(&self) -> [usize; 5] {
        self.idx_q
    }

    /// Writes the waist angle and a solution's five angles into a full configuration `q` (length `nq` of the
    /// model the leg was read from). A non-finite waist angle or solution is [`Error::NonFinite`].
    pub fn write_q(&self, waist: Real, solution: &LegSolution, q: &mut [Real]) -> Result<()> {
        let needed = self
            .idx_q
            .iter()
            .copied()
            .max()
            .unwrap_or(0)
            .max(self.waist_idx_q)
            + 1;
        if q.len() < needed {
            return Err(Error::SizeMismatch {
                what: "q",
                expected: needed,
                got: q.len(),
            });
        }
        if !waist.is_finite() {
            return Err(Error::NonFinite {
                what: "waist",
                index: 0,
                value: waist,
            });
        }
        crate::error::check_finite("solution.q", &solution.q)?;
        q[self.waist_idx_q] = waist;
        for k in 0..5 {
            q[self.idx_q[k]] = solution.q[k];
        }
        Ok(())
    }

    /// Rotation of the pelvis (the waist's body) by θ1, torso frame.
    #[inline]
    fn waist_rotation(&self, waist: Real) -> Matrix3 {
        axis_angle(&self.waist_axis, waist)
    }

    /// Closed-form forward kinematics of the leg: the sole pose in the torso frame for waist angle `waist`
    /// and leg angles `q` (chain order). Equal to the model's forward kinematics (a test checks this).
    pub fn forward(&self, waist: Real, q: &[Real; 5]) -> SE3 {
        let mut g = [Angle::ZERO; 5];
        for k in 0..5 {
            g[k] = Angle::of(self.signs[k] * q[k]);
        }
        let (d, m) = self.leg_forward(&g);
        let rw = self.waist_rotation(waist);
        let ankle = rw * (self.hip + self.basis * d - self.waist_point) + self.waist_point;
        // R_sole = Rw B M Bᵀ R0 = Rw B M (R0ᵀ B)ᵀ.
        let r = rw * self.basis * m * self.r0t_basis.transpose();
        SE3::new(r, ankle - r.column(2) * self.ankle_height)
    }

    /// Ankle centre relative to the hip and `Bᵀ R R0ᵀ B`, both in leg-frame coordinates, from the geometric
    /// angles' sines and cosines (the first equations of the module docs).
    #[inline]
    fn leg_forward(&self, g: &[Angle; 5]) -> (Vector3, Matrix3) {
        let (s2, c2) = (g[0].s, g[0].c);
        let (s3, c3) = (g[1].s, g[1].c);
        // (vx, 0, vz) = (0, 0, −l4) + Ry(g4) (0, 0, −l5); (a, 0, b) = Ry(g3) (vx, 0, vz); d = Rx(g2) (a, 0, b).
        let vx = -self.shank * g[2].s;
        let vz = -self.thigh - self.shank * g[2].c;
        let a = c3 * vx + s3 * vz;
        let b = -s3 * vx + c3 * vz;
        let d = Vector3::new(a, -s2 * b, c2 * b);
        // Rx(g2) Ry(σ) Rx(g6), written out.
        let sigma = g[1].add(g[2]).add(g[3]);
        let (ss, cs) = (sigma.s, sigma.c);
        let (s6, c6) = (g[4].s, g[4].c);
        let m = Matrix3::new(
            cs,
            ss * s6,
            ss * c6,
            s2 * ss,
            c2 * c6 - s2 * cs * s6,
            -c2 * s6 - s2 * cs * c6,
            -c2 * ss,
            s2 * c6 + c2 * cs * s6,
            -s2 * s6 + c2 * cs * c6,
        );
        (d, m)
    }

    fn check_waist(waist: Real) -> Result<()> {
        check_finite("waist", &[waist])
    }

    /// The target in leg-frame coordinates (pelvis aligned, relative to the hip).
    fn leg_target(&self, waist: Real, p: &Vector3, r: &Matrix3) -> LegTarget {
        let rwt = self.waist_rotation(waist).transpose();
        let bt = self.basis.transpose();
        let normal = r.column(2).into_owned();
        let ankle = p + normal * self.ankle_height;
        let aligned = |x: &Vector3| rwt * (x - self.waist_point) + self.waist_point;
        let d = bt * (aligned(&ankle) - self.hip);
        let sole = bt * (aligned(p) - self.hip);
        let m = bt * rwt * r * self.r0t_basis;
        let n = bt * (rwt * normal);
        LegTarget { d, m, n, sole }
    }

    /// The two hip roll angles (geometric) for the ankle vector `d`, or `None` if the ankle is on the hip
    /// roll axis.
    fn hip_roll(&self, d: &Vector3) -> Option<[Angle; 2]> {
        let rho = sqrt(d.y * d.y + d.z * d.z);
        if rho <= 1e-6 * (self.thigh + self.shank) {
            return None;
        }
        let g2 = Angle::from_sc(d.y, -d.z);
        Some([g2, g2.plus_pi()])
    }

    /// The hip roll angle (geometric) for a full pose. The position gives `(d_y, −d_z) ∝ (sin g2, cos g2)`
    /// with an error ~ε|d|/ρ (ρ the ankle's distance from the hip roll axis), the orientation
    /// `M = Rx(g2) Ry(σ) Rx(g6)` gives `(M₁₀, −M₂₀) = sin σ (sin g2, cos g2)` with an error ~ε/|sin σ|. When the
    /// two agree (a consistent target) their sum is used, accurate to ~ε/(ρ/|d| + |sin σ|) everywhere; when they
    /// disagree the position alone is used, so that the position is met exactly and the orientation error
    /// reports the inconsistency. Returns the first branch `g2` (the second is `g2 + π`).
    fn hip_roll_full(&self, d: &Vector3, m: &Matrix3) -> Result<Base> {
        // The position's direction unnormalised, `p = (d_y, −d_z)` (length ρ); only its comparisons with the
        // orientation's `o` need scale, so they are made on squares, and the one square root (|d|) is taken in
        // the usual case, where `|d| (p/|d| ± o)` is the direction: two long-latency operations fewer on the way
        // to the hip roll.
        let d2 = d.norm_squared();
        let (py, pz) = (d.y, -d.z);
        let (oy, oz) = (m[(1, 0)], -m[(2, 0)]);
        let np2 = py * py + pz * pz;
        let no2 = oy * oy + oz * oz;
        let cross = py * oz - pz * oy;
        let (vy, vz) = if d2 <= 0.0 || d2.is_nan() || np2 < 1e-12 * d2 {
            // Ankle (nearly) on the hip roll axis (ρ < 1e-6 |d|): the orientation decides.
            if no2 < 1e-18 {
                return Err(Error::Singular {
                    what: format!(
                        "{} leg IK: ankle centre on the hip roll axis with the hip and ankle roll axes \
                         aligned; only the sum of the two roll angles is determined",
                        self.side.name()
                    ),
                });
            }
            (oy, oz)
        } else if no2 < 1e-18 || cross * cross > 1e-14 * np2 * no2 {
            // The two disagree by more than 1e-7 rad: the position alone.
            (py, pz)
        } else {
            let dn = sqrt(d2);
            let sign = if py * oy + pz * oz >= 0.0 { 1.0 } else { -1.0 };
            (py + sign * oy * dn, pz + sign * oz * dn)
        };
        Ok(Base::from_sc(vy, vz))
    }

    /// The planar two-link problem for the ankle vector in the sagittal plane (`w = Rx(−g2) d`): the direction
    /// β of `u = −w`, the angle γ between `u` and the thigh, and the knee angle `g4 ≥ 0`, so that the knee
    /// branches are `(g3, g4) = (β − γ, g4)` and `(β + γ, −g4)`.
    fn pitch_geometry(&self, w: &Vector3) -> Result<[Base; 3]> {
        let (l4, l5) = (self.thigh, self.shank);
        let (ux, uz) = (-w.x, -w.z);
        let r2 = ux * ux + uz * uz;
        let mut c4 = (r2 - l4 * l4 - l5 * l5) * self.inv_2l4l5;
        let mut clamped = false;
        if !c4.is_finite() {
            return Err(Error::Unreachable {
                reason: format!("{} leg: non-finite ankle position", self.side.name()),
            });
        }
        if c4 > 1.0 {
            if c4 > 1.0 + REACH_TOLERANCE {
                return Err(Error::Unreachable {
                    reason: format!(
                        "{} leg: ankle centre {:.6} m from the hip, beyond the leg's reach l4 + l5 = {:.6} m",
                        self.side.name(),
                        sqrt(r2),
                        l4 + l5
                    ),
                });
            }
            c4 = 1.0;
            clamped = true;
        } else if c4 < -1.0 {
            if c4 < -1.0 - REACH_TOLERANCE {
                return Err(Error::Unreachable {
                    reason: format!(
                        "{} leg: ankle centre {:.6} m from the hip, closer than |l4 − l5| = {:.6} m",
                        self.side.name(),
                        sqrt(r2),
                        abs(l4 - l5)
                    ),
                });
            }
            c4 = -1.0;
            clamped = true;
        }
        let s4 = sqrt((1.0 - c4) * (1.0 + c4));
        let g4 = Base {
            raw: [s4, c4],
            trig: Trig { s: s4, c: c4 },
        };
        // u = (l4 + l5 cos g4) e(g3) + l5 sin g4 e(g3 + π/2) with e(a) = (sin a, cos a) in (x, z).
        let (gs, gc) = (l5 * s4, l4 + l5 * c4);
        if clamped || r2 <= 0.0 || r2.is_nan() {
            return Ok([Base::from_sc(ux, uz), Base::from_sc(gs, gc), g4]);
        }
        // |(l5 sin g4, l4 + l5 cos g4)|² = l4² + l5² + 2 l4 l5 cos g4 = |u|² by the definition of cos g4 (to
        // rounding, unless clamped): one norm for β and γ.
        let inv = 1.0 / sqrt(r2);
        let beta = Base {
            raw: [ux, uz],
            trig: Trig {
                s: ux * inv,
                c: uz * inv,
            },
        };
        let gamma = Base {
            raw: [gs, gc],
            trig: Trig {
                s: gs * inv,
                c: gc * inv,
            },
        };
        Ok([beta, gamma, g4])
    }

    /// Both knee branches `[g3, g4]` from [`LegIk::pitch_geometry`], the one with θ_knee = s4 g4 ≥ 0 first.
    #[inline]
    fn knee_branches<A: AngleOps>(&self, beta: A, gamma: A, g4: A) -> [[A; 2]; 2] {
        let plus = [beta.sub(gamma), g4];
        let minus = [beta.add(gamma), g4.neg()];
        if self.signs[2] > 0.0 {
            [plus, minus]
        } else {
            [minus, plus]
        }
    }

    /// Builds a solution from geometric angles: joint angles, limits, pose errors.
    fn finish(&self, mut g: [Angle; 5], target: &LegTarget, full_pose: bool) -> LegSolution {
        let mut s = LegSolution::EMPTY;
        let mut within = true;
        for k in 0..5 {
            let wrapped = wrap(self.signs[k] * g[k].a);
            let (a, fit) = fit_limits(wrapped, self.lower[k], self.upper[k]);
            if fit == Fit::Clamped {
                g[k] = Angle::of(self.signs[k] * a);
            }
            s.q[k] = a;
            s.out_of_limits[k] = fit == Fit::Outside;
            within &= fit != Fit::Outside;
        }
        s.within_limits = within;
        let (d, m) = self.leg_forward(&g);
        let n = m.column(2).into_owned();
        let sole = d - n * self.ankle_height;
        s.position_error = (sole - target.sole).norm();
        // Angles from chords: ‖A − B‖_F = 2√2 sin(θ/2) for rotations, |n − n*| = 2 sin(θ/2) for unit vectors.
        s.orientation_error = if full_pose {
            angle_from_chord((m - target.m).norm() * core::f64::consts::FRAC_1_SQRT_2)
        } else {
            angle_from_chord((n - target.n).norm())
        };
        s
    }

    fn check_target(p: &Vector3, r: &Matrix3) -> Result<()> {
        check_finite("target.translation", p.as_slice())?;
        check_finite("target.rotation", r.as_slice())?;
        let e = (r.transpose() * r - Matrix3::identity()).abs().max();
        if e > 1e-6 || r.determinant() < 0.0 {
            return Err(Error::InvalidParameter {
                name: String::from("target.rotation"),
                value: e,
                reason: "must be a rotation matrix (orthonormal to 1e-6, determinant +1)",
            });
        }
        Ok(())
    }

    /// All solutions for the sole pose `target` (torso frame) at waist angle `waist` (rad, used as given, not
    /// checked against its limits), up to four (2 hip roll × 2 knee branches; see [`LegIkSolutions`] for the
    /// order).
    ///
    /// Errors: [`Error::NonFinite`] / [`Error::InvalidParameter`] for a bad waist or target (rotation not
    /// orthonormal to 1e-6); [`Error::Unreachable`] when the ankle centre is beyond the leg's reach or closer
    /// to the hip than `|l4 − l5|`, or when the target orientation is not one the leg can produce at that
    /// position (the foot yaw about the sole normal, see the module docs) — the reason gives the angle;
    /// [`Error::Singular`] when the ankle centre lies on the hip roll axis and the sole is parallel to the
    /// hip roll axis too (hip and ankle roll then share one axis and only their sum is determined).
    pub fn solve(&self, waist: Real, target: &SE3) -> Result<LegIkSolutions> {
        Self::check_waist(waist)?;
        Self::check_target(&target.translation, &target.rotation)?;
        let t = self.leg_target(waist, &target.translation, &target.rotation);
        let angles = self.full_pose_bases(&t.d, &t.m)?.angles();
        let mut out = LegIkSolutions::EMPTY;
        for branch in 0..4 {
            out.push(self.finish(self.branch_of(angles, branch), &t, true));
        }
        self.check_pose_errors(&out.solutions[0])?;
        Ok(out)
    }

    /// Only the solution of [`LegIk::solve`] with index `branch` in the order of [`LegIkSolutions`] (0–3:
    /// hip roll branch `branch / 2`, knee branch `branch % 2`), bit for bit the same, for callers that
    /// follow one branch along a trajectory (a quarter of the work). Errors as [`LegIk::solve`], judged on
    /// this solution's pose errors, and [`Error::IndexOutOfRange`] for `branch > 3`.
    pub fn solve_branch(&self, waist: Real, target: &SE3, branch: usize) -> Result<LegSolution> {
        check_branch(branch)?;
        Self::check_waist(waist)?;
        Self::check_target(&target.translation, &target.rotation)?;
        let t = self.leg_target(waist, &target.translation, &target.rotation);
        let angles = self.full_pose_bases(&t.d, &t.m)?.angles();
        let s = self.finish(self.branch_of(angles, branch), &t, true);
        self.check_pose_errors(&s)?;
        Ok(s)
    }

    /// The angles of [`LegIk::solve`] before any arc tangent: the hip roll `g2` from the target, then
    /// `Rx(−g2) R_sole R0ᵀ = Ry(σ) Rx(g6)` gives `g6` and `σ` (row 1 of `Ry(σ) Rx(g6)` is `(0, cos g6,
    /// −sin g6)`, column 0 is `(cos σ, 0, −sin σ)`), and the planar problem in `w = Rx(−g2) d` gives β, γ
    /// and the knee.
    fn full_pose_bases(&self, d: &Vector3, m: &Matrix3) -> Result<Bases> {
        let g2 = self.hip_roll_full(d, m)?;
        let (s2, c2) = (g2.trig.s, g2.trig.c);
        // Rx(−g2) = [[1, 0, 0], [0, c, s], [0, −s, c]] applied to d and to the needed entries of m.
        let w = Vector3::new(d.x, c2 * d.y + s2 * d.z, -s2 * d.y + c2 * d.z);
        let (rp11, rp12) = (
            c2 * m[(1, 1)] + s2 * m[(2, 1)],
            c2 * m[(1, 2)] + s2 * m[(2, 2)],
        );
        let (rp00, rp20) = (m[(0, 0)], -s2 * m[(1, 0)] + c2 * m[(2, 0)]);
        let g6 = Base::from_sc(-rp12, rp11);
        let sigma = Base::from_sc(-rp20, rp00);
        let [beta, gamma, g4] = self.pitch_geometry(&w)?;
        Ok(Bases([g2, g6, sigma, beta, gamma, g4]))
    }

    /// The five geometric angles of branch `branch` (0–3) from the base angles `[g2, g6, σ, β, γ, g4]`. The
    /// second hip roll branch g2 + π: Rx(−π) negates rows 1 and 2 of w and of the rotation, so β → π − β,
    /// g6 → g6 + π and σ → −σ (Rx(π) Ry(σ) Rx(g6) = Ry(−σ) Rx(g6 + π)). Generic so that the sines and
    /// cosines ([`Trig`]) and the angles ([`Angle`]) go through the same operations, bit for bit.
    #[inline]
    fn branch_of<A: AngleOps>(&self, base: [A; 6], branch: usize) -> [A; 5] {
        let [g2, g6, sigma, beta, gamma, g4] = base;
        let (g2, beta, g6, sigma) = if branch < 2 {
            (g2, beta, g6, sigma)
        } else {
            (g2.plus_pi(), beta.pi_minus(), g6.plus_pi(), sigma.neg())
        };
        let [g3, g4] = self.knee_branches(beta, gamma, g4)[branch % 2];
        let g5 = sigma.sub(g3).sub(g4);
        [g2, g3, g4, g5, g6]
    }

    /// The pose-error checks of [`LegIk::solve`] on one solution.
    fn check_pose_errors(&self, s: &LegSolution) -> Result<()> {
        if s.orientation_error.is_nan() || s.orientation_error > self.orientation_tolerance {
            return Err(Error::Unreachable {
                reason: format!(
                    "{} leg: the target sole orientation is {:.3e} rad from the nearest the leg reaches at \
                     that position (the foot yaw about the sole normal is fixed by the other five \
                     constraints; use solve_normal to leave it free)",
                    self.side.name(),
                    s.orientation_error
                ),
            });
        }
        if s.position_error.is_nan() || s.position_error > self.position_tolerance {
            return Err(Error::Unreachable {
                reason: format!(
                    "{} leg: the sole position is reached only to {:.3e} m",
                    self.side.name(),
                    s.position_error
                ),
            });
        }
        Ok(())
    }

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

    /// All solutions for the sole position `position` and unit sole normal `normal` (the sole frame's z axis),
    /// both in the torso frame, at waist angle `waist`: up to eight (2 hip roll × 2 ankle × 2 knee branches).
    /// The foot yaw about the normal is whatever the leg gives (read it from [`LegIk::forward`]).
    ///
    /// Errors: as [`LegIk::solve`] for the reach; [`Error::InvalidParameter`] if `normal` is not a unit
    /// vector (to 1e-6); [`Error::Singular`] if the ankle centre lies on the hip roll axis (the hip roll is then
    /// free) or the normal is along the ankle pitch axis (ankle roll ±90°, the ankle pitch is then free).
    pub fn solve_normal(
        &self,
        waist: Real,
        position: &Vector3,
        normal: &Vector3,
    ) -> Result<LegIkSolutions> {
        Self::check_waist(waist)?;
        check_finite("position", position.as_slice())?;
        check_finite("normal", normal.as_slice())?;
        let len = normal.norm();
        if abs(len - 1.0) > 1e-6 {
            return Err(Error::InvalidParameter {
                name: String::from("normal"),
                value: len,
                reason: "the sole normal must be a unit vector (to 1e-6)",
            });
        }
        // Any rotation with this normal as its z axis gives the same ankle and normal.
        let r = rotation_with_z(&(normal / len));
        let t = self.leg_target(waist, position, &r);
        let [g2, g2b] = self.hip_roll(&t.d).ok_or_else(|| Error::Singular {
            what: format!(
                "{} leg IK: the ankle centre is on the hip roll axis, the hip roll is undetermined",
                self.side.name()
            ),
        })?;
        let r2t = g2.rx().transpose();
        let w = r2t * t.d;
        // Rx(−g2) n = Ry(σ) Rx(g6) e_z = (sin σ cos g6, −sin g6, cos σ cos g6).
        let n = r2t * t.n;
        let c6 = sqrt(n.x * n.x + n.z * n.z);
        if c6 < 1e-9 {
            return Err(Error::Singular {
                what: format!(
                    "{} leg IK: the sole normal is along the ankle pitch axis (ankle roll ±90°), the ankle \
                     pitch is undetermined",
                    self.side.name()
                ),
            });
        }
        let [beta, gamma, g4] = self.pitch_geometry(&w)?.map(|b| b.angle());
        // |g6| ≤ 90° (cos g6 ≥ 0) first, then the foot turned over (π − g6, σ + π). The second hip roll
        // branch negates n_y and n_z: g6 → −g6, σ → π − σ, β → π − β.
        let g6 = Angle::from_sc(-n.y, c6);
        let sigma = Angle::from_sc(n.x, n.z);
        let mut out = LegIkSolutions::EMPTY;
        for (g2, beta, g6, sigma) in [
            (g2, beta, g6, sigma),
            (g2b, beta.pi_minus(), g6.neg(), sigma.pi_minus()),
        ] {
            for (g6, sigma) in [(g6, sigma), (g6.pi_minus(), sigma.plus_pi())] {
                for [g3, g4] in self.knee_branches(beta, gamma, g4) {
                    let g5 = sigma.sub(g3).sub(g4);
                    out.push(self.finish([g2, g3, g4, g5, g6], &t, false));
                }
            }
        }
        Ok(out)
    }
}

/// An angle with its sine and cosine, so that sums and the forward check need no trigonometry. The angle is
/// not wrapped by the operations (|a| stays below 6π here); [`LegIk::finish`] wraps it.
#[derive(Clone, Copy, Debug)]
struct Angle {
    a: Real,
    s: Real,
    c: Real,
}

impl Angle {
    const ZERO: Angle = Angle {
        a: 0.0,
        s: 0.0,
        c: 1.0,
    };
    /// The angle of the vector `(c, s)` (any length; the zero vector gives 0).
    #[inline]
    fn from_sc(s: Real, c: Real) -> Angle {
        Base::from_sc(s, c).angle()
    }
    #[inline]
    fn of(a: Real) -> Angle {
        let (s, c) = sin_cos(a);
        Angle { a, s, c }
    }
    #[inline]
    fn add(self, o: Angle) -> Angle {
        Angle {
            a: self.a + o.a,
            s: self.s * o.c + self.c * o.s,
            c: self.c * o.c - self.s * o.s,
        }
    }
    #[inline]
    fn sub(self, o: Angle) -> Angle {
        Angle {
            a: self.a - o.a,
            s: self.s * o.c - self.c * o.s,
            c: self.c * o.c + self.s * o.s,
        }
    }
    #[inline]
    fn neg(self) -> Angle {
        Angle {
            a: -self.a,
            s: -self.s,
            c: self.c,
        }
    }
    #[inline]
    fn pi_minus(self) -> Angle {
        Angle {
            a: PI - self.a,
            s: self.s,
            c: -self.c,
        }
    }
    #[inline]
    fn plus_pi(self) -> Angle {
        Angle {
            a: self.a + PI,
            s: -self.s,
            c: -self.c,
        }
    }
    #[inline]
    fn rx(&self) -> Matrix3 {
        Matrix3::new(1.0, 0.0, 0.0, 0.0, self.c, -self.s, 0.0, self.s, self.c)
    }
}

/// The operations on angles that build the branches of a solution from the base angles (see
/// [`LegIk::branch_of`]).
trait AngleOps: Copy {
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn neg(self) -> Self;
    fn pi_minus(self) -> Self;
    fn plus_pi(self) -> Self;
}

impl AngleOps for Angle {
    #[inline]
    fn add(self, o: Self) -> Self {
        Angle::add(self, o)
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Angle::sub(self, o)
    }
    #[inline]
    fn neg(self) -> Self {
        Angle::neg(self)
    }
    #[inline]
    fn pi_minus(self) -> Self {
        Angle::pi_minus(self)
    }
    #[inline]
    fn plus_pi(self) -> Self {
        Angle::plus_pi(self)
    }
}

/// An angle known only by its sine and cosine: [`Angle`] without the arc tangent, through the same
/// formulas (so the sines and cosines of the two agree bit for bit).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Trig {
    s: Real,
    c: Real,
}

impl AngleOps for Trig {
    #[inline]
    fn add(self, o: Self) -> Self {
        Trig {
            s: self.s * o.c + self.c * o.s,
            c: self.c * o.c - self.s * o.s,
        }
    }
    #[inline]
    fn sub(self, o: Self) -> Self {
        Trig {
            s: self.s * o.c - self.c * o.s,
            c: self.c * o.c + self.s * o.s,
        }
    }
    #[inline]
    fn neg(self) -> Self {
        Trig {
            s: -self.s,
            c: self.c,
        }
    }
    #[inline]
    fn pi_minus(self) -> Self {
        Trig {
            s: self.s,
            c: -self.c,
        }
    }
    #[inline]
    fn plus_pi(self) -> Self {
        Trig {
            s: -self.s,
            c: -self.c,
        }
    }
}

/// A base angle of a solution as the direction it was read from: `raw = (y, x)` (any length; the arc tangent
/// `atan2(y, x)` is deferred) and its normalised sine and cosine.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Base {
    raw: [Real; 2],
    trig: Trig,
}

impl Base {
    /// The direction `(c, s)`; the zero vector gives the angle 0.
    #[inline]
    fn from_sc(s: Real, c: Real) -> Base {
        let n = sqrt(s * s + c * c);
        if n > 0.0 {
            let inv = 1.0 / n;
            Base {
                raw: [s, c],
                trig: Trig {
                    s: s * inv,
                    c: c * inv,
                },
            }
        } else {
            Base {
                raw: [0.0, 1.0],
                trig: Trig { s: 0.0, c: 1.0 },
            }
        }
    }
    /// The [`Angle`]: `Angle::from_sc(raw)`.
    #[inline]
    fn angle(self) -> Angle {
        Angle {
            a: atan2(self.raw[0], self.raw[1]),
            s: self.trig.s,
            c: self.trig.c,
        }
    }
}

/// The six base angles `[g2, g6, σ, β, γ, g4]` of a full-pose solve (see [`LegIk::full_pose_bases`]).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bases([Base; 6]);

impl Bases {
    #[inline]
    fn angles(&self) -> [Angle; 6] {
        self.0.map(Base::angle)
    }
}

fn check_branch(branch: usize) -> Result<()> {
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

/// The angle θ with chord `2 sin(θ/2) = chord`; the series below 1e-4 (relative error < 1e-9).
#[inline]
fn angle_from_chord(chord: Real) -> Real {
    if chord < 1e-4 {
        chord
    } else {
        2.0 * asin((0.5 * chord).min(1.0))
    }
}

/// A rotation whose third column is the unit vector `z`.
fn rotation_with_z(z: &Vector3) -> Matrix3 {
    let helper = if abs(z.x) < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let y = z.cross(&helper).normalize();
    let x = y.cross(z);
    Matrix3::from_columns(&[x, y, *z])
}
