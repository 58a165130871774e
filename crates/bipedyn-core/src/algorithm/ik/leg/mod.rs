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

use crate::names::Named as _;
use alloc::format;
use alloc::string::String;

use crate::check::finite_slice as check_finite;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{
    abs, asin, atan2, axis_angle, by_precision, sin_cos, sqrt, FrameIndex, JointIndex, Matrix3,
    Real, Vector3,
};
use crate::model::biped11::{self, Biped11Params};
use crate::model::{JointKind, Model};
use crate::spatial::SE3;

mod angle;
mod build;
mod fixed_sole;
mod forward;
mod normal;
mod solve;

use angle::{angle_from_chord, rotation_with_z, Angle, AngleOps, Base, Bases, Trig};
use fixed_sole::check_branch;
pub use fixed_sole::{FixedSoleOrientation, LegBranch};

/// How far past ±1 the knee's acos argument may be and still be clamped (a relative length mismatch of about
/// `REACH_TOLERANCE · l4 l5 / (l4 + l5)²`, 2.5e-11 for equal links). 1e-10; 1e-5 (≈ 84 `f32::EPSILON`) with
/// the feature `f32`.
pub const REACH_TOLERANCE: Real = by_precision(1e-10, 1e-5);
/// How far (rad) outside a joint limit an angle may be and still be clamped onto the limit: 1e-10; 1e-5 with
/// the feature `f32`.
pub const LIMIT_TOLERANCE: Real = by_precision(1e-10, 1e-5);
/// Capacity of [`LegIkSolutions`]: 2 hip roll × 2 knee × 2 ankle branches ([`LegIk::solve_normal`]).
pub const MAX_LEG_SOLUTIONS: usize = 8;

const PI: Real = crate::math::consts::PI;
const TWO_PI: Real = 2.0 * PI;
/// Tolerance of the structural checks of [`LegIk::from_chain`] (m for lengths, 1 for unit-vector components):
/// 1e-9; 1e-5 with the feature `f32` (the zero-pose axes and points carry a few `f32::EPSILON` of round-off).
const STRUCTURE_TOLERANCE: Real = by_precision(1e-9, 1e-5);
/// Default of [`LegIk::position_tolerance`] and [`LegIk::orientation_tolerance`].
pub(crate) const SOLVE_TOLERANCE: Real = by_precision(1e-9, 1e-5);

/// Which leg of biped11.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LegSide {
    /// The left leg, θ2…θ6 (`q[1..6]`).
    Left,
    /// The right leg, θ7…θ11 (`q[6..11]`).
    Right,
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
    /// Largest position error (m) that [`LegIk::solve`] accepts; default 1e-9 (1e-5 with the feature `f32`).
    pub position_tolerance: Real,
    /// Largest orientation error (rad) that [`LegIk::solve`] accepts (the yaw about the sole normal that the
    /// leg cannot choose); default 1e-9 (1e-5 with the feature `f32`).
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

fn invalid(side: LegSide, what: &str) -> Error {
    Error::InvalidModel {
        reason: format!(
            "{} leg is not a biped11-like leg for closed-form IK: {what}",
            side.as_str()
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
