//! Moving on the configuration space: `integrate(q, v, dt)` and `difference(q0, q1)`.
//!
//! 1-DOF joints are vectors (`q + v dt`). A free-flyer's configuration `[x, y, z, qx, qy, qz, qw]` is a pose
//! `M` and its velocity a body-frame twist `ν = [v; ω]` (as in Pinocchio), so `integrate` applies the SE(3)
//! exponential on the right, `M' = M · exp(ν dt)`, and `difference` the logarithm, `ν = log(M₀⁻¹ M₁)`:
//! `integrate(q0, difference(q0, q1), 1) = q1`.

use crate::error::{Error, Result};
use crate::math::{atan2, sin_cos, skew, sqrt, Matrix3, Real, Vector3};
use crate::model::{JointKind, Model};

/// `out = q ⊕ v·dt`: `q` length `nq`, `v` length `nv`, `out` length `nq`. Free-flyer quaternions are
/// renormalised.
pub fn integrate(model: &Model, q: &[Real], v: &[Real], dt: Real, out: &mut [Real]) -> Result<()> {
    model.check_q(q)?;
    model.check_v("v", v)?;
    check_out(model, out)?;
    if !dt.is_finite() {
        return Err(Error::NonFinite {
            what: "dt",
            index: 0,
            value: dt,
        });
    }
    for j in model.joints().iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::FreeFlyer => {
                let quat = normalized(&q[iq + 3..iq + 7]);
                let rho = Vector3::new(v[iv], v[iv + 1], v[iv + 2]) * dt;
                let phi = Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * dt;
                let r0 = quat_to_matrix(&quat);
                let t = r0 * (left_jacobian(&phi) * rho);
                let dq = quat_exp(&phi);
                let qn = normalized(&quat_mul(&quat, &dq));
                for k in 0..3 {
                    out[iq + k] = q[iq + k] + t[k];
                }
                out[iq + 3..iq + 7].copy_from_slice(&qn);
            }
            JointKind::Root => {}
            _ => out[iq] = q[iq] + v[iv] * dt,
        }
    }
    // Finite inputs can still overflow (q = 1e308, v·dt = 1e308): a result that is not finite is an error.
    crate::check::finite_slice("integrate result (q + v·dt overflows)", out)
}

/// `out = q1 ⊖ q0`, the velocity (length `nv`) that [`integrate`] turns `q0` into `q1` in unit time.
pub fn difference(model: &Model, q0: &[Real], q1: &[Real], out: &mut [Real]) -> Result<()> {
    model.check_q(q0)?;
    model.check_q(q1)?;
    if out.len() != model.nv() {
        return Err(Error::SizeMismatch {
            what: "out",
            expected: model.nv(),
            got: out.len(),
        });
    }
    for j in model.joints().iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointKind::FreeFlyer => {
                let a = normalized(&q0[iq + 3..iq + 7]);
                let b = normalized(&q1[iq + 3..iq + 7]);
                let conj = [-a[0], -a[1], -a[2], a[3]];
                let mut d = quat_mul(&conj, &b);
                if d[3] < 0.0 {
                    d = [-d[0], -d[1], -d[2], -d[3]];
                }
                let phi = quat_log(&d);
                let r0 = quat_to_matrix(&a);
                let dt = Vector3::new(
                    q1[iq] - q0[iq],
                    q1[iq + 1] - q0[iq + 1],
                    q1[iq + 2] - q0[iq + 2],
                );
                let rho = left_jacobian_inverse(&phi) * r0.tr_mul(&dt);
                for k in 0..3 {
                    out[iv + k] = rho[k];
                    out[iv + 3 + k] = phi[k];
                }
            }
            JointKind::Root => {}
            _ => out[iv] = q1[iq] - q0[iq],
        }
    }
    Ok(())
}

fn check_out(model: &Model, out: &[Real]) -> Result<()> {
    if out.len() != model.nq() {
        return Err(Error::SizeMismatch {
            what: "out",
            expected: model.nq(),
            got: out.len(),
        });
    }
    Ok(())
}

fn normalized(x: &[Real]) -> [Real; 4] {
    let n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    if n > 0.0 {
        [x[0] / n, x[1] / n, x[2] / n, x[3] / n]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    }
}

/// Hamilton product, `[x, y, z, w]` layout.
fn quat_mul(a: &[Real; 4], b: &[Real; 4]) -> [Real; 4] {
    let (ax, ay, az, aw) = (a[0], a[1], a[2], a[3]);
    let (bx, by, bz, bw) = (b[0], b[1], b[2], b[3]);
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

fn quat_exp(phi: &Vector3) -> [Real; 4] {
    let th = phi.norm();
    let (s, c) = sin_cos(0.5 * th);
    let k = if th > 1e-12 {
        s / th
    } else {
        0.5 - th * th / 48.0
    };
    [phi.x * k, phi.y * k, phi.z * k, c]
}

fn quat_log(q: &[Real; 4]) -> Vector3 {
    let v = Vector3::new(q[0], q[1], q[2]);
    let s = v.norm();
    let th = 2.0 * atan2(s, q[3]);
    if s > 1e-12 {
        v * (th / s)
    } else {
        v * 2.0
    }
}

fn quat_to_matrix(q: &[Real; 4]) -> Matrix3 {
    crate::model::free_flyer_transform(&[0.0, 0.0, 0.0, q[0], q[1], q[2], q[3]]).rotation
}

/// `V(φ) = 1 + (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²`, the translation part of the SE(3) exponential.
fn left_jacobian(phi: &Vector3) -> Matrix3 {
    let th = phi.norm();
    let k = skew(phi);
    let (a, b) = left_jacobian_coefficients(th);
    Matrix3::identity() + k * a + k * k * b
}

/// `(1 − cos θ)/θ²` and `(θ − sin θ)/θ³`, by their Taylor series below θ = 1e-6.
#[cfg(not(feature = "f32"))]
fn left_jacobian_coefficients(th: Real) -> (Real, Real) {
    if th > 1e-6 {
        let (s, c) = sin_cos(th);
        ((1.0 - c) / (th * th), (th - s) / (th * th * th))
    } else {
        (0.5 - th * th / 24.0, 1.0 / 6.0 - th * th / 120.0)
    }
}

/// `(1 − cos θ)/θ²` and `(θ − sin θ)/θ³` in single precision, where `1 − cos θ` and `θ − sin θ` cancel
/// badly (cos θ rounds to 1 below θ ≈ 3e-4): the first as `2 sin²(θ/2)/θ²` (no cancellation), the second by
/// its Taylor series to θ⁶ below θ = 1 (first omitted term θ⁸/11! < 3e-8 there).
#[cfg(feature = "f32")]
fn left_jacobian_coefficients(th: Real) -> (Real, Real) {
    let z = th * th;
    let a = if th > 1e-6 {
        let s = crate::math::sin(0.5 * th);
        2.0 * s * s / z
    } else {
        0.5 - z / 24.0
    };
    let b = if th > 1.0 {
        let s = crate::math::sin(th);
        (th - s) / (z * th)
    } else {
        1.0 / 6.0 - z * (1.0 / 120.0 - z * (1.0 / 5_040.0 - z / 362_880.0))
    };
    (a, b)
}

/// `V(φ)⁻¹ = 1 − ½ [φ]× + (1/θ²)(1 − θ sin θ / (2 (1 − cos θ))) [φ]×²`.
fn left_jacobian_inverse(phi: &Vector3) -> Matrix3 {
    let th = phi.norm();
    let k = skew(phi);
    let b = left_jacobian_inverse_coefficient(th);
    Matrix3::identity() - k * 0.5 + k * k * b
}

/// `(1/θ²)(1 − θ sin θ / (2 (1 − cos θ)))`, by its Taylor series below θ = 1e-6.
#[cfg(not(feature = "f32"))]
fn left_jacobian_inverse_coefficient(th: Real) -> Real {
    if th > 1e-6 {
        let (s, c) = sin_cos(th);
        (1.0 - th * s / (2.0 * (1.0 - c))) / (th * th)
    } else {
        1.0 / 12.0 + th * th / 720.0
    }
}

/// `(1/θ²)(1 − θ sin θ / (2 (1 − cos θ)))` in single precision: `1 − cos θ` is 0 in f32 below θ ≈ 3e-4 (the
/// `f64` formula would divide by zero there), so the Taylor series `1/12 + θ²/720 + θ⁴/30240 + θ⁶/1209600`
/// below θ = 1 (first omitted term < 3e-8 there), and above it the formula with `1 − cos θ = 2 sin²(θ/2)`.
#[cfg(feature = "f32")]
fn left_jacobian_inverse_coefficient(th: Real) -> Real {
    let z = th * th;
    if th > 1.0 {
        let s = crate::math::sin(th);
        let h = crate::math::sin(0.5 * th);
        (1.0 - th * s / (4.0 * h * h)) / z
    } else {
        1.0 / 12.0 + z * (1.0 / 720.0 + z * (1.0 / 30_240.0 + z / 1_209_600.0))
    }
}

/// The single-precision coefficients of the SE(3) left Jacobian against the `f64` formulas evaluated in `f64`.
#[cfg(all(test, feature = "f32"))]
mod tests_f32 {
    #[test]
    fn left_jacobian_coefficients_agree_with_double_precision() {
        let mut worst: f64 = 0.0;
        let mut th = 1e-7f32;
        while th < 3.1 {
            let t = f64::from(th);
            let (s, c) = (t.sin(), t.cos());
            let (a, b) = super::left_jacobian_coefficients(th);
            let bi = super::left_jacobian_inverse_coefficient(th);
            // The f64 formulas lose ~1e-16/θ² (the inverse's ~1e-16/θ⁴) to cancellation: use them above 0.1,
            // the Taylor series to θ⁶ below (truncation < 1e-10 relative there).
            let z = t * t;
            let (ea, eb, ebi) = if t > 0.1 {
                (
                    (1.0 - c) / (t * t),
                    (t - s) / (t * t * t),
                    (1.0 - t * s / (2.0 * (1.0 - c))) / (t * t),
                )
            } else {
                (
                    0.5 - z * (1.0 / 24.0 - z * (1.0 / 720.0 - z / 40_320.0)),
                    1.0 / 6.0 - z * (1.0 / 120.0 - z * (1.0 / 5_040.0 - z / 362_880.0)),
                    1.0 / 12.0 + z * (1.0 / 720.0 + z * (1.0 / 30_240.0 + z / 1_209_600.0)),
                )
            };
            for (x, e) in [(a, ea), (b, eb), (bi, ebi)] {
                worst = worst.max((f64::from(x) - e).abs() / e.abs());
            }
            th *= 1.01;
        }
        eprintln!("left Jacobian coefficients in f32: relative error {worst:e}");
        assert!(worst < 3e-6, "relative error {worst:e}");
    }
}
