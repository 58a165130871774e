//! Cubic splines through uniformly sampled data: C² interpolation used to differentiate sampled joint angles.

use alloc::vec::Vec;

use crate::error::{Error, Result};
use crate::math::Real;

/// First and second derivatives at the samples of the natural cubic spline through `y` (spacing `h`): the
/// spline is C² everywhere, its second derivative is zero at both ends — the right end condition for a walk,
/// which starts and ends standing still (the torque profiles of arbitrary trajectories use a not-a-knot spline
/// instead, in [`torque_profile`](crate::algorithm::torque_profile)). Returns `(y', y'')`. Needs at least three
/// samples; errors on a non-positive spacing or non-finite data.
pub fn cubic_spline_derivatives(y: &[Real], h: Real) -> Result<(Vec<Real>, Vec<Real>)> {
    let rows: Vec<[Real; 1]> = y.iter().map(|&v| [v]).collect();
    let (d, m) = cubic_spline_derivatives_columns(&rows, h)?;
    Ok((
        d.iter().map(|r| r[0]).collect(),
        m.iter().map(|r| r[0]).collect(),
    ))
}

/// First and second derivatives of `K` signals, sample by sample: `(y', y'')`.
pub type SplineDerivatives<const K: usize> = (Vec<[Real; K]>, Vec<[Real; K]>);

/// [`cubic_spline_derivatives`] of `K` signals sampled together (`y[i][k]`: sample i of signal k), in one
/// pass: the tridiagonal system is the same for every signal, so its elimination factors are formed once,
/// and the `K` independent recurrences interleave. Each signal's result is that of
/// [`cubic_spline_derivatives`] bit for bit (the same operations in the same order).
pub fn cubic_spline_derivatives_columns<const K: usize>(
    y: &[[Real; K]],
    h: Real,
) -> Result<SplineDerivatives<K>> {
    let (mut dy, mut m) = (Vec::new(), Vec::new());
    cubic_spline_derivatives_columns_into(y, h, &mut dy, &mut m)?;
    Ok((dy, m))
}

/// [`cubic_spline_derivatives_columns`] into `dy` (y') and `m` (y''), reusing their storage (resized to
/// `y.len()`).
pub fn cubic_spline_derivatives_columns_into<const K: usize>(
    y: &[[Real; K]],
    h: Real,
    dy: &mut Vec<[Real; K]>,
    m: &mut Vec<[Real; K]>,
) -> Result<()> {
    if !h.is_finite() || h <= 0.0 {
        return Err(Error::InvalidParameter {
            name: alloc::string::String::from("spline spacing h"),
            value: h,
            reason: "must be finite and > 0",
        });
    }
    crate::check::finite_slice("y", y.as_flattened())?;
    let n = y.len();
    if n < 3 {
        return Err(Error::SizeMismatch {
            what: "y (at least 3 samples)",
            expected: 3,
            got: n,
        });
    }
    // Second derivatives M: M_0 = M_{n-1} = 0 and M_{i-1} + 4 M_i + M_{i+1} = 6 (y_{i+1} − 2 y_i + y_{i-1}) / h².
    // Thomas algorithm on the tridiagonal system (diagonal 4, off-diagonals 1).
    // The forward sweep's right-hand sides are kept in `m` (`m[i + 1]` for unknown i), which the back
    // substitution then overwrites in place.
    // The elimination factors `c[i]` live in `dy[i][0]` (when K ≥ 1; `dy` is written only after the back
    // substitution), so that nothing is allocated when `dy` and `m` have the capacity.
    let m_inner = n - 2;
    if K == 0 {
        dy.clear();
        dy.resize(n, [0.0; K]);
        m.clear();
        m.resize(n, [0.0; K]);
        return Ok(());
    }
    dy.clear();
    dy.resize(n, [0.0; K]);
    m.clear();
    m.resize(n, [0.0; K]);
    for i in 0..m_inner {
        let denom = if i == 0 { 4.0 } else { 4.0 - dy[i - 1][0] };
        dy[i][0] = 1.0 / denom;
        for k in 0..K {
            let rhs = 6.0 * (y[i + 2][k] - 2.0 * y[i + 1][k] + y[i][k]) / (h * h);
            m[i + 1][k] = if i == 0 {
                rhs / 4.0
            } else {
                (rhs - m[i][k]) / denom
            };
        }
    }
    for i in (0..m_inner).rev() {
        for k in 0..K {
            m[i + 1][k] -= if i + 1 < m_inner {
                dy[i][0] * m[i + 2][k]
            } else {
                0.0
            };
        }
    }
    for i in 0..n - 1 {
        for k in 0..K {
            dy[i][k] = (y[i + 1][k] - y[i][k]) / h - h * (2.0 * m[i][k] + m[i + 1][k]) / 6.0;
        }
    }
    for k in 0..K {
        dy[n - 1][k] =
            (y[n - 1][k] - y[n - 2][k]) / h + h * (m[n - 2][k] + 2.0 * m[n - 1][k]) / 6.0;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn derivatives_of_a_smooth_signal() {
        let h = 0.005;
        let y: Vec<Real> = (0..400)
            .map(|k| crate::math::sin(k as Real * h * 3.0))
            .collect();
        let (dy, ddy) = cubic_spline_derivatives(&y, h).unwrap();
        // Away from the ends (where the natural end condition is wrong for a sine) the spline is O(h²) exact.
        for k in 40..360 {
            let t = k as Real * h;
            assert!(
                (dy[k] - 3.0 * crate::math::cos(3.0 * t)).abs() < 1e-5,
                "{k}"
            );
            assert!(
                (ddy[k] + 9.0 * crate::math::sin(3.0 * t)).abs() < 1e-3,
                "{k}"
            );
        }
        // A cubic polynomial with zero end curvature is reproduced exactly only in its interior; a line exactly.
        let line: Vec<Real> = (0..10).map(|k| 2.0 + 0.5 * k as Real).collect();
        let (d, m) = cubic_spline_derivatives(&line, 0.1).unwrap();
        assert!(d.iter().all(|x| (x - 5.0).abs() < 1e-12) && m.iter().all(|x| x.abs() < 1e-9));
        assert!(cubic_spline_derivatives(&[1.0, 2.0], 0.1).is_err());
        // Several signals at once: each exactly as alone.
        let rows: Vec<[Real; 3]> = y.iter().zip(&line).map(|(a, b)| [*a, *b, a * b]).collect();
        let (dd3, mm3) = cubic_spline_derivatives_columns(&rows, h).unwrap();
        for k in 0..3 {
            let col: Vec<Real> = rows.iter().map(|r| r[k]).collect();
            let (d1, m1) = cubic_spline_derivatives(&col, h).unwrap();
            assert!(dd3
                .iter()
                .zip(&d1)
                .all(|(a, b)| a[k].to_bits() == b.to_bits()));
            assert!(mm3
                .iter()
                .zip(&m1)
                .all(|(a, b)| a[k].to_bits() == b.to_bits()));
        }
        assert!(cubic_spline_derivatives_columns(&[[0.0, Real::NAN]; 4], h).is_err());
        assert!(cubic_spline_derivatives(&[1.0, 2.0, 3.0], 0.0).is_err());
    }
}
