//! Forward dynamics by the direct route `q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − g(q))`: [`crba`](super::crba::crba)
//! for `D`, RNEA for `C q̇ + g`, and a dense Cholesky factorisation `D = L Lᵀ` computed in place in `Data`
//! (no allocation). O(n³), but independent of [`aba`](super::aba::aba), which the tests compare it with.

use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{DMatrix, DVector, Real};
use crate::model::Model;

use super::crba::crba_unchecked;
use super::rnea::rnea_unchecked;

/// Joint accelerations `q̈ = D⁻¹ (τ − C q̇ − g)` through the Cholesky factor of `D(q)`.
///
/// * `q`: length `nq`; `v`: length `nv`; `tau`: length `nv`.
///
/// Writes `data.mass_matrix`, `data.nle`, `data.mass_matrix_cholesky` and the result `data.ddq`.
/// Errors on bad input or [`Error::Singular`] when `D(q)` is not positive definite.
pub fn forward_dynamics_cholesky<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[Real],
    v: &[Real],
    tau: &[Real],
) -> Result<&'a DVector> {
    data.check_model(model)?;
    model.check_q(q)?;
    model.check_v("v", v)?;
    model.check_v("tau", tau)?;
    rnea_unchecked(model, data, q, v, None);
    data.nle.copy_from(&data.tau);
    crba_unchecked(model, data, q);
    cholesky_in_place(&data.mass_matrix, &mut data.mass_matrix_cholesky)?;
    for k in 0..model.nv() {
        data.ddq[k] = tau[k] - data.nle[k];
    }
    cholesky_solve_in_place(&data.mass_matrix_cholesky, &mut data.ddq)?;
    crate::check::check_result("ddq", data.ddq.as_slice())?;
    Ok(&data.ddq)
}

/// Lower Cholesky factor `L` of the symmetric positive-definite `a` (`a = L Lᵀ`) into `l` (same size,
/// upper triangle set to zero). Errors with [`Error::Singular`] if a pivot is not positive.
pub fn cholesky_in_place(a: &DMatrix, l: &mut DMatrix) -> Result<()> {
    let n = a.nrows();
    if a.ncols() != n || l.nrows() != n || l.ncols() != n {
        return Err(Error::SizeMismatch {
            what: "cholesky matrix",
            expected: n,
            got: a.ncols().max(l.ncols()),
        });
    }
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        if !(d.is_finite() && d > 0.0) {
            return Err(Error::Singular {
                what: alloc::format!("Cholesky factorisation of D(q): pivot {j} = {d:e}"),
            });
        }
        let djj = crate::math::sqrt(d);
        l[(j, j)] = djj;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / djj;
        }
        for i in 0..j {
            l[(i, j)] = 0.0;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place (`b` becomes `x`), `l` the factor from [`cholesky_in_place`].
/// Errors if `b` does not have `l.nrows()` entries.
pub fn cholesky_solve_in_place(l: &DMatrix, b: &mut DVector) -> Result<()> {
    let n = l.nrows();
    if b.len() != n {
        return Err(Error::SizeMismatch {
            what: "b",
            expected: n,
            got: b.len(),
        });
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    Ok(())
}
