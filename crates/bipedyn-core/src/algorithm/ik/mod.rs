//! Inverse kinematics: the closed-form leg solution of biped11 and a damped-least-squares solver for any
//! frame of any model.
//!
//! * [`leg`]: [`LegIk`] solves the five joints of one biped11 leg in closed form for a sole pose (or a sole
//!   position and normal) given the waist angle θ1, returning every solution branch with its limit check.
//! * [`numeric`]: [`inverse_kinematics`] is a Levenberg–Marquardt solver (Sugihara 2011) for the pose or the
//!   position of any frame of any [`Model`](crate::Model), with joint limits, allocation-free after
//!   [`IkWorkspace::new`].

pub mod leg;
pub mod numeric;

pub use leg::{LegIk, LegIkSolutions, LegSide, LegSolution, MAX_LEG_SOLUTIONS};
pub use numeric::{inverse_kinematics, IkOptions, IkResult, IkStatus, IkTarget, IkWorkspace};

use crate::math::{atan2, sqrt, Matrix3, Real, Vector3};

/// Angle (rad, in `[0, π]`) of the rotation `r`, accurate near 0 and near π: `atan2(|vee(r − rᵀ)| / 2,
/// (tr r − 1) / 2)`.
#[inline]
pub fn rotation_angle(r: &Matrix3) -> Real {
    let w = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    atan2(0.5 * w.norm(), 0.5 * (r.trace() - 1.0))
}

/// The logarithm of a rotation matrix: the rotation vector `θ a` (unit axis `a`, angle `θ ∈ [0, π]`) with
/// `r = exp([θ a]×)`. Accurate over the whole range: near θ = 0 it uses `vee(r − rᵀ)/2 · θ / sin θ`, and for
/// θ > π/2 it takes the axis from the symmetric part `(r + rᵀ)/2 = cos θ I + (1 − cos θ) a aᵀ` (largest
/// diagonal entry), with the sign of `vee(r − rᵀ)`. At exactly θ = π either sign is a valid logarithm.
pub fn rotation_log(r: &Matrix3) -> Vector3 {
    let w = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let s = w.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = atan2(s, c);
    if c > 0.0 {
        // θ < π/2: θ / sin θ is well conditioned; its series avoids 0/0 at θ = 0.
        let k = if theta < 1e-4 {
            1.0 + theta * theta / 6.0
        } else {
            theta / s
        };
        return w * k;
    }
    // θ ≥ π/2: a aᵀ = (S − c I) / (1 − c), S the symmetric part; take the best-conditioned column.
    let one_c = 1.0 - c;
    let d = [
        (r[(0, 0)] - c) / one_c,
        (r[(1, 1)] - c) / one_c,
        (r[(2, 2)] - c) / one_c,
    ];
    let k = if d[0] >= d[1] && d[0] >= d[2] {
        0
    } else if d[1] >= d[2] {
        1
    } else {
        2
    };
    let mut a = Vector3::zeros();
    for i in 0..3 {
        let diag = if i == k { c } else { 0.0 };
        a[i] = (0.5 * (r[(i, k)] + r[(k, i)]) - diag) / one_c;
    }
    // a now holds a_k · a; normalise (a_k² = d[k] > 1/3 for a unit axis).
    let n = sqrt(a.dot(&a));
    if n > 0.0 {
        a /= n;
    }
    if a.dot(&w) < 0.0 {
        a = -a;
    }
    a * theta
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
    fn log_inverts_exp_over_the_whole_range() {
        let axes = [
            Vector3::new(1.0, 2.0, 3.0).normalize(),
            Vector3::new(-0.3, 0.1, 0.9).normalize(),
            Vector3::x(),
            Vector3::new(0.0, -1.0, 0.0),
        ];
        for axis in axes {
            for &theta in &[
                0.0,
                1e-12,
                1e-6,
                1e-3,
                0.5,
                1.5,
                crate::math::consts::FRAC_PI_2 - 1e-7,
                2.0,
                3.0,
                3.1,
                crate::math::consts::PI - 1e-9,
            ] {
                let r = axis_angle(&axis, theta);
                let w = rotation_log(&r);
                assert!(
                    (w - axis * theta).norm() < 1e-9 * (1.0 + theta),
                    "axis {axis} θ {theta}: {w}"
                );
                assert!((rotation_angle(&r) - theta).abs() < 1e-12, "θ {theta}");
                // exp(log r) = r.
                let n = w.norm();
                let back = if n > 0.0 {
                    axis_angle(&(w / n), n)
                } else {
                    Matrix3::identity()
                };
                assert!((back - r).abs().max() < 1e-12);
            }
        }
        // θ = π exactly: either sign, but the angle and the axis line are right.
        let r = axis_angle(&axes[0], crate::math::consts::PI);
        let w = rotation_log(&r);
        assert!((w.norm() - crate::math::consts::PI).abs() < 1e-12);
        assert!(w.normalize().cross(&axes[0]).norm() < 1e-8);
    }
}
