//! Dormand–Prince 5(4) (Dormand & Prince 1980, "A family of embedded Runge–Kutta formulae", J. Comp. Appl.
//! Math. 6:19–26), with the 4th-order continuous extension of Shampine (1986) in the form of Hairer, Nørsett &
//! Wanner, *Solving ODEs I*, Sec. II.6 (code DOPRI5, subroutine CONTD5). Seven stages, FSAL.

use super::{OdeState, OdeSystem, Tol};

pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;
pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
pub(crate) const A71: f64 = 35.0 / 384.0;
pub(crate) const A73: f64 = 500.0 / 1113.0;
pub(crate) const A74: f64 = 125.0 / 192.0;
pub(crate) const A75: f64 = -2187.0 / 6784.0;
pub(crate) const A76: f64 = 11.0 / 84.0;
// Error weights b - b̂.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
// Dense output (Shampine), as in CONTD5.
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// One attempted step: fills `k[0..7]` (k[0] = f given, k[6] = f at the new point) and returns
/// `(y_new, err)` with `err` the RMS of the scaled error estimate.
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
    let mut ys = *y;
    ys.axpy(h * A21, &k[0]);
    k[1] = sys.rhs(t + C2 * h, &ys);
    let mut ys = *y;
    ys.axpy(h * A31, &k[0]);
    ys.axpy(h * A32, &k[1]);
    k[2] = sys.rhs(t + C3 * h, &ys);
    let mut ys = *y;
    ys.axpy(h * A41, &k[0]);
    ys.axpy(h * A42, &k[1]);
    ys.axpy(h * A43, &k[2]);
    k[3] = sys.rhs(t + C4 * h, &ys);
    let mut ys = *y;
    ys.axpy(h * A51, &k[0]);
    ys.axpy(h * A52, &k[1]);
    ys.axpy(h * A53, &k[2]);
    ys.axpy(h * A54, &k[3]);
    k[4] = sys.rhs(t + C5 * h, &ys);
    let mut ys = *y;
    ys.axpy(h * A61, &k[0]);
    ys.axpy(h * A62, &k[1]);
    ys.axpy(h * A63, &k[2]);
    ys.axpy(h * A64, &k[3]);
    ys.axpy(h * A65, &k[4]);
    k[5] = sys.rhs(t + h, &ys);
    let mut yn = *y;
    yn.axpy(h * A71, &k[0]);
    yn.axpy(h * A73, &k[2]);
    yn.axpy(h * A74, &k[3]);
    yn.axpy(h * A75, &k[4]);
    yn.axpy(h * A76, &k[5]);
    k[6] = sys.rhs(t + h, &yn);
    let mut e = Y::zero();
    e.axpy(h * E1, &k[0]);
    e.axpy(h * E3, &k[2]);
    e.axpy(h * E4, &k[3]);
    e.axpy(h * E5, &k[4]);
    e.axpy(h * E6, &k[5]);
    e.axpy(h * E7, &k[6]);
    let err = super::rms_of::<Y>(Y::scaled_sq_sum(&e, y, &yn, rtol, atol));
    (yn, err)
}

/// Dense-output coefficients `r[0..5]` of the last step (Hairer's `rcont1..5`, without `y_old`).
#[inline]
pub(crate) fn dense_coeffs<Y: OdeState>(y_old: &Y, y_new: &Y, h: f64, k: &[Y; 16], r: &mut [Y; 7]) {
    let mut dy = *y_new;
    dy.axpy(-1.0, y_old);
    let mut r3 = k[0];
    r3.scale_by(h);
    r3.axpy(-1.0, &dy);
    let mut r4 = dy;
    r4.axpy(-h, &k[6]);
    r4.axpy(-1.0, &r3);
    let mut r5 = Y::zero();
    r5.axpy(h * D1, &k[0]);
    r5.axpy(h * D3, &k[2]);
    r5.axpy(h * D4, &k[3]);
    r5.axpy(h * D5, &k[4]);
    r5.axpy(h * D6, &k[5]);
    r5.axpy(h * D7, &k[6]);
    r[0] = dy;
    r[1] = r3;
    r[2] = r4;
    r[3] = r5;
}

/// Evaluates the continuous extension at `s = (t - t_old)/h`.
#[inline]
pub(crate) fn dense_eval<Y: OdeState>(y_old: &Y, r: &[Y; 7], s: f64) -> Y {
    let s1 = 1.0 - s;
    // y_old + s (r0 + s1 (r1 + s (r2 + s1 r3)))
    let mut acc = r[3];
    acc.scale_by(s1);
    acc.axpy(1.0, &r[2]);
    acc.scale_by(s);
    acc.axpy(1.0, &r[1]);
    acc.scale_by(s1);
    acc.axpy(1.0, &r[0]);
    acc.scale_by(s);
    acc.axpy(1.0, y_old);
    acc
}
