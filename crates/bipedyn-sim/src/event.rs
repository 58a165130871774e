//! Event location: guard functions with a direction, armed after a reset, located on the dense output.
//!
//! A guard `g(t, x)` of a mode fires when it crosses zero in its [`Direction`]. Detection per accepted step
//! `[ta, tb]` uses the exact end values `g(ta)`, `g(tb)` **and** the cubic Hermite interpolant of `g` built
//! from those values and the time derivatives `ġ = ∇g·f` at both ends: at every interior extremum of that
//! cubic that predicts a sign change, or an approach to zero closer than both ends, the true guard is
//! evaluated on the dense output, so a guard that dips below zero and comes back inside one step (two
//! crossings) is found.
//! Suspected brackets are then confirmed on the integrator's dense output and the crossing is located by
//! Brent's method to `time_tol` (default 1e-12) on that dense output.
//!
//! Arming: a guard whose value is within `arm_threshold` of zero at the start of a mode (typically just after
//! a reset that put the state on its surface) is *disarmed*; it arms once `|g|` exceeds `arm_threshold`, and
//! only armed guards fire. This is what keeps the heel-strike guard from firing again at t = 0⁺ of every step.
//!
//! Limitation: a double crossing is found when the guard is negative at the cubic's interior extremum; a very
//! shallow dip (shallower than the cubic's error over the step, or away from its extremum) and more than two
//! crossings in one step can be missed. Limit `h_max` if a guard can oscillate faster than the solution.

use crate::error::{Error, Result};

/// The sign change that makes a guard fire.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// Whether going from `a` to `b` is a crossing in this direction.
    #[inline(always)]
    pub fn crosses(self, a: f64, b: f64) -> bool {
        match self {
            Direction::Rising => a < 0.0 && b >= 0.0,
            Direction::Falling => a > 0.0 && b <= 0.0,
            Direction::Either => (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0),
        }
    }
}

/// Static description of a guard.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GuardSpec {
    /// Short name, for event records (`"heel strike"`).
    pub name: &'static str,
    /// Which crossing fires.
    pub direction: Direction,
    /// Whether an active crossing stops the phase and applies the system's reset map. A non-terminal
    /// crossing is only recorded.
    pub terminal: bool,
}

/// Options of event location.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EventOptions {
    /// Width of the final bracket of an event time (> 0). Default 1e-12; times are additionally limited by
    /// floating-point resolution, `4·ε·|t|`.
    pub time_tol: f64,
    /// A guard within this distance of zero at the start of a mode is disarmed until it leaves the band.
    pub arm_threshold: f64,
    /// Largest number of events (fired or passed) recorded in one phase before the loop stops with an error
    /// (protects against chattering).
    pub max_events_per_phase: usize,
}

impl Default for EventOptions {
    fn default() -> Self {
        Self {
            time_tol: 1e-12,
            arm_threshold: 1e-9,
            max_events_per_phase: 64,
        }
    }
}

impl EventOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("EventOptions.time_tol", self.time_tol)?;
        crate::error::non_negative("EventOptions.arm_threshold", self.arm_threshold)?;
        if self.max_events_per_phase == 0 {
            return Err(Error::InvalidParameter {
                name: "EventOptions.max_events_per_phase".into(),
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        Ok(())
    }
}

/// Brent's root finder on `[a, b]` with `fa·fb ≤ 0`. Returns the end of the final bracket (of width ≤ `tol`)
/// on which `f` has the sign of `f(b)`, i.e. the first point known to be past the crossing.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    mut a: f64,
    mut fa: f64,
    mut b: f64,
    mut fb: f64,
    tol: f64,
) -> f64 {
    if fb == 0.0 {
        // Walk back until the sign of the far side is recovered; b itself is a root.
        return b;
    }
    if fa == 0.0 {
        return a;
    }
    let sign_b = fb > 0.0;
    // Keep (lo, hi) with sign(f(hi)) == sign_b for the returned answer.
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 0.5 * tol.max(4.0 * f64::EPSILON * b.abs());
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
    }
    // b and c bracket the root; return the one with the sign of the original far end.
    if fb == 0.0 || (fb > 0.0) == sign_b {
        b
    } else {
        c
    }
}

/// Roots in (0, 1) of the derivative of the cubic Hermite `p` with `p(0)=g0, p'(0)=d0, p(1)=g1, p'(1)=d1`
/// (derivatives with respect to the normalised time), returned as `(count, [s1, s2])` sorted.
#[inline]
pub(crate) fn hermite_extrema(g0: f64, d0: f64, g1: f64, d1: f64) -> (usize, [f64; 2]) {
    // p(s) = g0 + d0 s + (3Δ - 2d0 - d1) s² + (d0 + d1 - 2Δ) s³, Δ = g1 - g0
    let dg = g1 - g0;
    let c2 = 3.0 * dg - 2.0 * d0 - d1;
    let c3 = d0 + d1 - 2.0 * dg;
    // p'(s) = d0 + 2 c2 s + 3 c3 s²
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, d0);
    let mut out = [0.0; 2];
    let mut n = 0;
    let scale = qa.abs().max(qb.abs()).max(qc.abs());
    if scale == 0.0 {
        return (0, out);
    }
    if qa.abs() <= 1e-12 * scale {
        if qb != 0.0 {
            let s = -qc / qb;
            if s > 0.0 && s < 1.0 {
                out[0] = s;
                n = 1;
            }
        }
        return (n, out);
    }
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 {
        return (0, out);
    }
    let sq = crate::math::sqrt(disc);
    // numerically stable roots
    let qq = -0.5 * (qb + sq.copysign(qb));
    let mut r = [qq / qa, if qq != 0.0 { qc / qq } else { qq / qa }];
    if r[0] > r[1] {
        r.swap(0, 1);
    }
    for s in r {
        if s > 0.0 && s < 1.0 && (n == 0 || s != out[0]) {
            out[n] = s;
            n += 1;
        }
    }
    (n, out)
}

/// Value of that cubic at `s`.
#[inline]
pub(crate) fn hermite_value(g0: f64, d0: f64, g1: f64, d1: f64, s: f64) -> f64 {
    let dg = g1 - g0;
    let c2 = 3.0 * dg - 2.0 * d0 - d1;
    let c3 = d0 + d1 - 2.0 * dg;
    g0 + s * (d0 + s * (c2 + s * c3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_cos_root_to_tolerance() {
        let t = brent(|t: f64| t.cos(), 1.0, 1f64.cos(), 2.0, 2f64.cos(), 1e-13);
        assert!((t - core::f64::consts::FRAC_PI_2).abs() < 1e-13, "{t}");
        // the answer is on the far (negative) side
        assert!(t.cos() <= 0.0);
    }

    #[test]
    fn hermite_extremum_of_a_dip_is_found() {
        // p(s) = 0.1 - s(1-s): dips below zero between two roots, p'(0) = -1, p'(1) = 1.
        let (n, s) = hermite_extrema(0.1, -1.0, 0.1, 1.0);
        assert_eq!(n, 1);
        assert!((s[0] - 0.5).abs() < 1e-14);
        assert!(hermite_value(0.1, -1.0, 0.1, 1.0, 0.5) < 0.0);
    }

    #[test]
    fn direction_semantics() {
        assert!(Direction::Falling.crosses(1.0, 0.0));
        assert!(!Direction::Falling.crosses(-1.0, 1.0));
        assert!(Direction::Rising.crosses(-1.0, 0.0));
        assert!(Direction::Either.crosses(-1.0, 2.0));
        assert!(!Direction::Either.crosses(0.0, 0.0));
    }
}
