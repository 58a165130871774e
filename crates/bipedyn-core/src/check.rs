//! The checks of input and results, written once and shared by every crate of the workspace (bipedyn-sim
//! converts their errors into its own; the Python bindings only convert).
//!
//! * Scalars: [`positive`], [`non_negative`], [`finite`] return [`Error::InvalidParameter`] naming the
//!   parameter.
//! * Vectors: [`finite_slice`] (and [`check_state`], the same for a state vector) and [`check_vector`] (size,
//!   then finiteness) return [`Error::SizeMismatch`] or [`Error::NonFinite`] with the **index** of the first
//!   offending entry.
//! * Results: [`check_result`] and [`check_placements`] return [`Error::NonFiniteResult`] with the index.
//!
//! **Naming style.** A parameter that is a field of a parameter struct is named `Type.field`
//! (`SimplestParams.gamma`, `WalkParams.step_length`, nested: `Biped11Params.thigh.mass`); a field of a named
//! model element is `element.field` (`left_knee.limits.lower`); an argument of a function is its plain name
//! (`q`, `v`, `tau`, `time`), with an entry of it as `name[index]` in the message.

use alloc::string::String;

use crate::error::{Error, Result};
use crate::math::Real;

fn invalid(name: &str, value: Real, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name: String::from(name),
        value,
        reason,
    }
}

/// `Ok` if `value` is finite and strictly positive, else [`Error::InvalidParameter`] naming `name`.
pub fn positive(name: &str, value: Real) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and > 0"))
    }
}

/// `Ok` if `value` is finite and ≥ 0, else [`Error::InvalidParameter`] naming `name`.
pub fn non_negative(name: &str, value: Real) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite and ≥ 0"))
    }
}

/// `Ok` if `value` is finite, else [`Error::InvalidParameter`] naming `name`.
pub fn finite(name: &str, value: Real) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, value, "must be finite"))
    }
}

/// `Ok` if every entry of `x` is finite, else [`Error::NonFinite`] with the index and value of the first
/// entry that is not.
pub fn finite_slice(what: &'static str, x: &[Real]) -> Result<()> {
    // One branch-free pass (vectorised); the position is looked up only on failure.
    if all_finite(x) {
        return Ok(());
    }
    match x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(Error::NonFinite { what, index, value }),
        None => Ok(()),
    }
}

/// True if every entry is finite: one pass without branches (`0 · x` is ±0 for a finite `x`, NaN otherwise,
/// summed in four lanes), which the compiler vectorises.
#[inline]
fn all_finite(x: &[Real]) -> bool {
    let mut acc = [0.0; 4];
    let mut chunks = x.chunks_exact(4);
    for c in &mut chunks {
        for k in 0..4 {
            acc[k] += c[k] * 0.0;
        }
    }
    for (k, v) in chunks.remainder().iter().enumerate() {
        acc[k] += v * 0.0;
    }
    acc == [0.0; 4]
}

/// [`finite_slice`] of a state vector (an integrator's or a walker's state).
pub fn check_state(what: &'static str, x: &[Real]) -> Result<()> {
    finite_slice(what, x)
}

/// `Ok` if `x` has length `expected` ([`Error::SizeMismatch`] otherwise) and only finite entries
/// ([`finite_slice`]).
pub fn check_vector(what: &'static str, x: &[Real], expected: usize) -> Result<()> {
    if x.len() != expected {
        return Err(Error::SizeMismatch {
            what,
            expected,
            got: x.len(),
        });
    }
    finite_slice(what, x)
}

/// `Ok` if every entry of a result is finite, else [`Error::NonFiniteResult`] with the index of the first
/// entry that is not.
pub fn check_result(what: &'static str, x: &[Real]) -> Result<()> {
    // One branch-free pass (the compiler vectorises it); the position is looked up only on failure.
    if all_finite(x) {
        return Ok(());
    }
    let (index, &value) = x
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .unwrap_or((0, &Real::NAN));
    Err(Error::NonFiniteResult { what, index, value })
}

/// `Ok` if every placement's translation is finite (rotations of rigid transforms are bounded), else
/// [`Error::NonFiniteResult`] with index `3·k + c` (placement `k`, coordinate `c`).
pub fn check_placements(what: &'static str, x: &[crate::spatial::SE3]) -> Result<()> {
    if placements_finite(x) {
        return Ok(());
    }
    for (k, m) in x.iter().enumerate() {
        for (c, &value) in m.translation.iter().enumerate() {
            if !value.is_finite() {
                return Err(Error::NonFiniteResult {
                    what,
                    index: 3 * k + c,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// True if every placement's translation is finite: one pass without branches.
#[inline]
pub(crate) fn placements_finite(x: &[crate::spatial::SE3]) -> bool {
    !x.iter().fold(false, |bad, m| {
        let t = &m.translation;
        bad | !t.x.is_finite() | !t.y.is_finite() | !t.z.is_finite()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spatial::SE3;

    fn param(e: Error) -> (String, Real, &'static str) {
        match e {
            Error::InvalidParameter {
                name,
                value,
                reason,
            } => (name, value, reason),
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }

    #[test]
    fn positive_refuses_zero_negative_and_non_finite() {
        positive("P.x", Real::MIN_POSITIVE).unwrap();
        for bad in [0.0, -1.0, Real::NAN, Real::INFINITY] {
            let (name, value, reason) = param(positive("P.x", bad).unwrap_err());
            assert_eq!(name, "P.x");
            assert!(value.to_bits() == bad.to_bits());
            assert_eq!(reason, "must be finite and > 0");
        }
    }

    #[test]
    fn non_negative_accepts_zero() {
        non_negative("P.x", 0.0).unwrap();
        for bad in [-Real::MIN_POSITIVE, Real::NAN, Real::NEG_INFINITY] {
            let (name, _, reason) = param(non_negative("P.x", bad).unwrap_err());
            assert_eq!((name.as_str(), reason), ("P.x", "must be finite and ≥ 0"));
        }
    }

    #[test]
    fn finite_accepts_any_finite_value() {
        finite("P.x", -Real::MAX).unwrap();
        let (name, _, reason) = param(finite("P.x", Real::NAN).unwrap_err());
        assert_eq!((name.as_str(), reason), ("P.x", "must be finite"));
    }

    #[test]
    fn finite_slice_and_check_state_name_the_first_bad_index() {
        finite_slice("x", &[0.0, 1.0]).unwrap();
        finite_slice("x", &[]).unwrap();
        let e = finite_slice("x", &[0.1, Real::NAN, 0.2, Real::INFINITY]).unwrap_err();
        assert!(
            matches!(e, Error::NonFinite { what: "x", index: 1, value } if value.is_nan()),
            "{e}"
        );
        assert_eq!(e.to_string(), "x[1] = NaN is not finite");
        let e = check_state("state", &[0.0, 0.0, Real::NEG_INFINITY]).unwrap_err();
        assert_eq!(
            e,
            Error::NonFinite {
                what: "state",
                index: 2,
                value: Real::NEG_INFINITY
            }
        );
    }

    #[test]
    fn check_vector_checks_the_size_first() {
        check_vector("q", &[0.0; 3], 3).unwrap();
        assert_eq!(
            check_vector("q", &[Real::NAN; 2], 3).unwrap_err(),
            Error::SizeMismatch {
                what: "q",
                expected: 3,
                got: 2
            }
        );
        let e = check_vector("q", &[0.0, 0.0, Real::INFINITY], 3).unwrap_err();
        assert!(
            matches!(
                e,
                Error::NonFinite {
                    what: "q",
                    index: 2,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn check_result_names_the_first_bad_index() {
        check_result("tau", &[Real::MAX, -Real::MAX]).unwrap();
        let e = check_result("tau", &[1.0, 2.0, Real::INFINITY, Real::NAN]).unwrap_err();
        assert_eq!(
            e,
            Error::NonFiniteResult {
                what: "tau",
                index: 2,
                value: Real::INFINITY
            }
        );
    }

    #[test]
    fn check_placements_names_placement_and_coordinate() {
        let mut m = [SE3::identity(); 3];
        check_placements("oMf", &m).unwrap();
        m[2].translation.y = Real::NAN;
        let e = check_placements("oMf", &m).unwrap_err();
        assert!(
            matches!(
                e,
                Error::NonFiniteResult {
                    what: "oMf",
                    index: 7,
                    ..
                }
            ),
            "{e}"
        );
    }

    #[test]
    fn finite_slice_finds_every_non_finite_value_in_every_lane() {
        for n in [0, 1, 3, 4, 5, 17] {
            let x: alloc::vec::Vec<Real> = (0..n).map(|k| k as Real * 0.5 - 3.0).collect();
            assert!(super::finite_slice("x", &x).is_ok());
            for bad in [Real::NAN, Real::INFINITY, Real::NEG_INFINITY] {
                for i in 0..n {
                    let mut y = x.clone();
                    y[i] = bad;
                    match super::finite_slice("x", &y) {
                        Err(crate::Error::NonFinite { index, .. }) => assert_eq!(index, i),
                        other => panic!("{other:?}"),
                    }
                }
            }
        }
    }
}
