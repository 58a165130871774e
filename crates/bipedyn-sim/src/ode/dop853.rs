//! DOP853: the explicit Runge–Kutta method of order 8 with embedded 5th- and 3rd-order error estimators and a
//! 7th-order continuous extension (3 extra stages), of Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed.,
//! Sec. II.10. Twelve stages plus the FSAL evaluation; the tableau is in [`super::dop853_tableau`].

use super::dop853_tableau::{A, B, C, D, E3, E5};
use super::{OdeState, OdeSystem, Tol};

#[inline(always)]
fn combo<Y: OdeState>(y: &Y, h: f64, row: &[f64; 16], k: &[Y; 16], n: usize) -> Y {
    let mut out = *y;
    for j in 0..n {
        let a = row[j];
        if a != 0.0 {
            out.axpy(h * a, &k[j]);
        }
    }
    out
}

/// One attempted step: fills `k[0..13]` (k[0] = f given, k[12] = f at the new point) and returns
/// `(y_new, err)`, `err` being the DOP853 combination of the 5th- and 3rd-order estimates.
#[inline]
pub(crate) fn attempt<Y: OdeState, S: OdeSystem<Y> + ?Sized>(
    sys: &S,
    t: f64,
    y: &Y,
    f: &Y,
    h: f64,
    k: &mut [Y; 16],
    tol: Tol,
) -> (Y, f64) {
    let Tol { rtol, atol } = tol;
    k[0] = *f;
    for s in 1..12 {
        let ys = combo(y, h, &A[s], k, s);
        k[s] = sys.rhs(t + C[s] * h, &ys);
    }
    let mut yn = *y;
    for j in 0..12 {
        let b = B[j];
        if b != 0.0 {
            yn.axpy(h * b, &k[j]);
        }
    }
    k[12] = sys.rhs(t + h, &yn);
    let mut e5 = Y::zero();
    let mut e3 = Y::zero();
    for j in 0..13 {
        if E5[j] != 0.0 {
            e5.axpy(E5[j], &k[j]);
        }
        if E3[j] != 0.0 {
            e3.axpy(E3[j], &k[j]);
        }
    }
    let n5 = Y::scaled_sq_sum(&e5, y, &yn, rtol, atol);
    let n3 = Y::scaled_sq_sum(&e3, y, &yn, rtol, atol);
    let err = if n5 == 0.0 && n3 == 0.0 {
        0.0
    } else {
        let denom = (n5 + 0.01 * n3) * (Y::DIM as f64);
        h.abs() * n5 / crate::math::sqrt(denom)
    };
    (yn, err)
}

/// Computes the three extra stages `k[13..16]` and the seven coefficients of the continuous extension.
#[inline]
pub(crate) fn dense_coeffs<Y: OdeState, S: OdeSystem<Y> + ?Sized>(
    sys: &S,
    t_old: f64,
    y_old: &Y,
    y_new: &Y,
    h: f64,
    k: &mut [Y; 16],
    r: &mut [Y; 7],
) {
    for s in 13..16 {
        let ys = combo(y_old, h, &A[s], k, s);
        k[s] = sys.rhs(t_old + C[s] * h, &ys);
    }
    let mut dy = *y_new;
    dy.axpy(-1.0, y_old);
    let mut r1 = k[0];
    r1.scale_by(h);
    r1.axpy(-1.0, &dy);
    let mut r2 = dy;
    r2.scale_by(2.0);
    r2.axpy(-h, &k[12]);
    r2.axpy(-h, &k[0]);
    r[0] = dy;
    r[1] = r1;
    r[2] = r2;
    for (i, row) in D.iter().enumerate() {
        let mut acc = Y::zero();
        for j in 0..16 {
            if row[j] != 0.0 {
                acc.axpy(h * row[j], &k[j]);
            }
        }
        r[3 + i] = acc;
    }
}

/// Evaluates the continuous extension at `s = (t - t_old)/h`:
/// `y_old + s(r0 + (1-s)(r1 + s(r2 + (1-s)(r3 + s(r4 + (1-s)(r5 + s r6))))))`.
#[inline]
pub(crate) fn dense_eval<Y: OdeState>(y_old: &Y, r: &[Y; 7], s: f64) -> Y {
    let s1 = 1.0 - s;
    let mut acc = r[6];
    for (i, ri) in r[..6].iter().enumerate().rev() {
        // after r6: multiply by s, add r5, multiply by s1, add r4, ...
        acc.scale_by(if i % 2 == 1 { s } else { s1 });
        acc.axpy(1.0, ri);
    }
    acc.scale_by(s);
    acc.axpy(1.0, y_old);
    acc
}
