//! Walking-pattern planning for biped11: walking parameters → footsteps, ZMP reference, CoM by preview control,
//! swing-foot trajectories, joint trajectories, stability check (section VI.A of the paper).

pub mod com;
pub mod dynamics;
pub mod plan;
pub mod planner;
pub mod preview;
pub mod spline;
pub mod support;
pub mod supported;
pub mod walk;

pub use planner::GaitPlanner;

use crate::error::Result;
use crate::math::Real;

/// [`check_finite`](crate::error::check_finite) over long series: a branch-free first pass (`0 · x` is ±0 for
/// a finite `x`, NaN otherwise, summed in four lanes) and the element-wise check, for the error naming the
/// first bad index, only if it fails.
pub(crate) fn check_finite_series(what: &'static str, x: &[Real]) -> Result<()> {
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
    if acc == [0.0; 4] {
        Ok(())
    } else {
        crate::error::check_finite(what, x)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn series_check_finds_every_non_finite_value() {
        for n in [0, 1, 3, 4, 5, 17] {
            let x: alloc::vec::Vec<f64> = (0..n).map(|k| k as f64 * 0.5 - 3.0).collect();
            assert!(super::check_finite_series("x", &x).is_ok());
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for i in 0..n {
                    let mut y = x.clone();
                    y[i] = bad;
                    match super::check_finite_series("x", &y) {
                        Err(crate::Error::NonFinite { index, .. }) => assert_eq!(index, i),
                        other => panic!("{other:?}"),
                    }
                }
            }
        }
    }
}
