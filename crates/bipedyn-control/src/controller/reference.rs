//! Where the controller's reference comes from: the [`ReferenceSource`] trait and its implementation for a
//! planned walk ([`PlannedWalk`]).

use alloc::format;
use alloc::vec::Vec;

use bipedyn_core::gait::dynamics::Walk;
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::gait::GaitSample;
use bipedyn_core::math::{Real, Vector3};
use bipedyn_core::spatial::SE3;

use super::Fault;
use crate::error::{Error, Result};

/// A source of the walk the controller tracks, in the walk's own time `s` (s, from 0 at the start of the
/// walk). Every method must do bounded work and allocate nothing: the controller calls them every tick.
pub trait ReferenceSource {
    /// The reference at walk time `s` (`0 ≤ s ≤` [`duration`](ReferenceSource::duration); the controller
    /// never asks outside), with `time = s`. A source that cannot answer (a streaming planner whose next step
    /// failed) returns a [`Fault`]; the controller then holds.
    fn reference(&mut self, s: Real) -> core::result::Result<GaitSample, Fault>;

    /// When the support phase in force at walk time `s` ends (s): the next change of
    /// [`GaitSample::support`], or the end of the walk. The controller's stop uses it to slow down inside a
    /// double-support phase.
    fn phase_end(&self, s: Real) -> Real;

    /// The walk's duration (s); `Real::INFINITY` for an endless source.
    fn duration(&self) -> Real;

    /// Makes the source start again from `s = 0` after it has reached its end; `false` if it cannot (the
    /// controller then refuses to start again).
    fn rewind(&mut self) -> bool;
}

/// A walk planned by [`gait::plan`](bipedyn_core::gait::dynamics::plan), as a reference source.
///
/// **Interpolation.** Between samples `i` and `i + 1` (times `tᵢ`, `tᵢ + h`), with `u = (s − tᵢ) / h`: joint
/// angles and the torso's position by the cubic Hermite interpolant of the values and their planned
/// derivatives (`q`, `q̇`; torso position and velocity), joint velocities and the torso's velocity by that
/// interpolant's derivative, joint and torso accelerations, sole positions and the ZMP reference linearly;
/// the torso's and soles' orientations and the support are those of sample `i`. At a sample time
/// (`u = 0`) the reference **is** that sample, bit for bit (so are the feedforward torques: the planner's
/// `WalkDynamics.torque`). The Hermite interpolant is C¹ and exact for cubics; between samples 5 ms apart
/// its error is of order `h⁴ q⁗ / 384`.
#[derive(Clone, Debug)]
pub struct PlannedWalk {
    walk: Walk,
    /// First sample's time (s) and the sample interval (s).
    t0: Real,
    dt: Real,
    /// For each sample, when its support phase ends (s).
    phase_ends: Vec<Real>,
    /// Whether the last sample's joint posture equals the first one's (to 1e-6 rad), so that the walk can
    /// be walked again from its start.
    loops: bool,
}

impl PlannedWalk {
    /// Checks `walk` (≥ 2 samples, every series of the same length and finite, sample times increasing at a
    /// uniform rate within a quarter of a sample interval) and prepares its phase table. Errors:
    /// [`Error::InvalidWalk`], or the core's [`SizeMismatch`](bipedyn_core::Error::SizeMismatch) /
    /// [`NonFinite`](bipedyn_core::Error::NonFinite) naming the series.
    pub fn new(walk: &Walk) -> Result<Self> {
        let plan = &walk.plan;
        let n = plan.len();
        if n < 2 {
            return Err(Error::InvalidWalk {
                reason: format!("a walk needs at least 2 samples, this one has {n}"),
            });
        }
        for (what, len) in [
            ("walk.plan.qd", plan.qd.len()),
            ("walk.plan.qdd", plan.qdd.len()),
            ("walk.plan.torso", plan.torso.len()),
            ("walk.plan.torso_velocity", plan.torso_velocity.len()),
            (
                "walk.plan.torso_acceleration",
                plan.torso_acceleration.len(),
            ),
            ("walk.plan.task.time", plan.task.time.len()),
            ("walk.plan.task.support", plan.task.support.len()),
            ("walk.plan.task.left_sole", plan.task.left_sole.len()),
            ("walk.plan.task.right_sole", plan.task.right_sole.len()),
            (
                "walk.plan.task.zmp_reference",
                plan.task.zmp_reference.len(),
            ),
            ("walk.dynamics.torque", walk.dynamics.torque.len()),
        ] {
            if len != n {
                return Err(bipedyn_core::Error::SizeMismatch {
                    what,
                    expected: n,
                    got: len,
                }
                .into());
            }
        }
        use bipedyn_core::check::finite_slice;
        finite_slice("walk.plan.q", plan.q.as_flattened())?;
        finite_slice("walk.plan.qd", plan.qd.as_flattened())?;
        finite_slice("walk.plan.qdd", plan.qdd.as_flattened())?;
        finite_slice(
            "walk.plan.torso_velocity",
            plan.torso_velocity.as_flattened(),
        )?;
        finite_slice(
            "walk.plan.torso_acceleration",
            plan.torso_acceleration.as_flattened(),
        )?;
        finite_slice("walk.plan.task.time", &plan.task.time)?;
        finite_slice(
            "walk.plan.task.zmp_reference",
            plan.task.zmp_reference.as_flattened(),
        )?;
        finite_slice("walk.dynamics.torque", walk.dynamics.torque.as_flattened())?;
        for (what, poses) in [
            ("walk.plan.torso", &plan.torso),
            ("walk.plan.task.left_sole", &plan.task.left_sole),
            ("walk.plan.task.right_sole", &plan.task.right_sole),
        ] {
            for p in poses.iter() {
                finite_slice(what, p.translation.as_slice())?;
                finite_slice(what, p.rotation.as_slice())?;
            }
        }
        let time = &plan.task.time;
        let t0 = time[0];
        let dt = (time[n - 1] - t0) / (n - 1) as Real;
        if !(dt > 0.0) {
            return Err(Error::InvalidWalk {
                reason: format!(
                    "the sample times must increase (first {t0} s, last {} s)",
                    time[n - 1]
                ),
            });
        }
        for (i, &t) in time.iter().enumerate() {
            let expected = t0 + i as Real * dt;
            if (t - expected).abs() > 0.25 * dt {
                return Err(Error::InvalidWalk {
                    reason: format!(
                        "the samples must be uniform in time: sample {i} is at {t} s, expected {expected} s"
                    ),
                });
            }
        }
        let mut phase_ends = alloc::vec![0.0; n];
        phase_ends[n - 1] = time[n - 1];
        for i in (0..n - 1).rev() {
            phase_ends[i] = if plan.task.support[i] == plan.task.support[i + 1] {
                phase_ends[i + 1]
            } else {
                time[i + 1]
            };
        }
        let loops = plan.q[0]
            .iter()
            .zip(&plan.q[n - 1])
            .all(|(a, b)| (a - b).abs() <= 1e-6)
            && plan.qd[n - 1].iter().all(|x| x.abs() <= 1e-6);
        Ok(Self {
            walk: walk.clone(),
            t0,
            dt,
            phase_ends,
            loops,
        })
    }

    /// The walk.
    pub fn walk(&self) -> &Walk {
        &self.walk
    }

    /// Whether the walk ends in the joint posture it starts from (to 1e-6 rad, at rest), so that it can be
    /// walked again ([`ReferenceSource::rewind`]).
    pub fn loops(&self) -> bool {
        self.loops
    }

    /// The index `i` of the sample interval `[tᵢ, tᵢ₊₁)` holding walk time `s` (clamped to the walk; the
    /// last sample for `s ≥` its time). Bounded: a guess from the uniform rate, corrected by at most two
    /// steps each way (the sample times are within a quarter interval of uniform).
    fn interval(&self, s: Real) -> usize {
        let time = &self.walk.plan.task.time;
        let n = time.len();
        let x = (s - self.t0) / self.dt;
        let mut i = if x > 0.0 {
            // `as` saturates (and maps NaN to 0): no panic for any s.
            (x as usize).min(n - 1)
        } else {
            0
        };
        for _ in 0..2 {
            if i + 1 < n && time[i + 1] <= s {
                i += 1;
            }
            if i > 0 && time[i] > s {
                i -= 1;
            }
        }
        i
    }
}

/// Cubic Hermite basis at `u` (values `h00, h10, h01, h11`) and its derivative with respect to `u`.
fn hermite(u: Real) -> ([Real; 4], [Real; 4]) {
    let (u2, u3) = (u * u, u * u * u);
    (
        [
            2.0 * u3 - 3.0 * u2 + 1.0,
            u3 - 2.0 * u2 + u,
            -2.0 * u3 + 3.0 * u2,
            u3 - u2,
        ],
        [
            6.0 * u2 - 6.0 * u,
            3.0 * u2 - 4.0 * u + 1.0,
            -6.0 * u2 + 6.0 * u,
            3.0 * u2 - 2.0 * u,
        ],
    )
}

impl ReferenceSource for PlannedWalk {
    fn reference(&mut self, s: Real) -> core::result::Result<GaitSample, Fault> {
        let plan = &self.walk.plan;
        let i = self.interval(s);
        let n = plan.len();
        let t_i = plan.task.time[i];
        let sample = |k: usize| plan.sample(k).ok_or(Fault::Reference);
        if i + 1 >= n || s <= t_i {
            // At (or before) a sample time: that sample exactly.
            return sample(i);
        }
        let a = sample(i)?;
        let b = sample(i + 1)?;
        let h = plan.task.time[i + 1] - t_i;
        let u = (s - t_i) / h;
        let (w, dw) = hermite(u);
        let mut r = a;
        r.time = s;
        for k in 0..NQ {
            r.q[k] = w[0] * a.q[k] + w[1] * h * a.qd[k] + w[2] * b.q[k] + w[3] * h * b.qd[k];
            r.qd[k] = (dw[0] * a.q[k] + dw[2] * b.q[k]) / h + dw[1] * a.qd[k] + dw[3] * b.qd[k];
            r.qdd[k] = a.qdd[k] + u * (b.qdd[k] - a.qdd[k]);
        }
        let mut p = Vector3::zeros();
        for k in 0..3 {
            let (pa, pb) = (a.torso.translation[k], b.torso.translation[k]);
            let (va, vb) = (a.torso_velocity[k], b.torso_velocity[k]);
            p[k] = w[0] * pa + w[1] * h * va + w[2] * pb + w[3] * h * vb;
            r.torso_velocity[k] = (dw[0] * pa + dw[2] * pb) / h + dw[1] * va + dw[3] * vb;
            let (aa, ab) = (a.torso_acceleration[k], b.torso_acceleration[k]);
            r.torso_acceleration[k] = aa + u * (ab - aa);
        }
        r.torso = SE3::new(a.torso.rotation, p);
        let lerp = |x: &SE3, y: &SE3| {
            SE3::new(
                x.rotation,
                x.translation + (y.translation - x.translation) * u,
            )
        };
        r.left_sole = lerp(&a.left_sole, &b.left_sole);
        r.right_sole = lerp(&a.right_sole, &b.right_sole);
        for k in 0..2 {
            r.zmp_reference[k] = a.zmp_reference[k] + u * (b.zmp_reference[k] - a.zmp_reference[k]);
        }
        Ok(r)
    }

    fn phase_end(&self, s: Real) -> Real {
        self.phase_ends[self.interval(s)]
    }

    fn duration(&self) -> Real {
        let time = &self.walk.plan.task.time;
        time[time.len() - 1] - self.t0
    }

    fn rewind(&mut self) -> bool {
        self.loops
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_basis_reproduces_a_cubic_and_its_derivative() {
        // p(t) = 1 − 2t + 0.5t² + 3t³ on [0.2, 0.7].
        let p = |t: Real| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t * t * t;
        let dp = |t: Real| -2.0 + t + 9.0 * t * t;
        let (t0, h) = (0.2, 0.5);
        for k in 0..=10 {
            let u = k as Real / 10.0;
            let (w, dw) = hermite(u);
            let t = t0 + u * h;
            let v = w[0] * p(t0) + w[1] * h * dp(t0) + w[2] * p(t0 + h) + w[3] * h * dp(t0 + h);
            let d = (dw[0] * p(t0) + dw[2] * p(t0 + h)) / h + dw[1] * dp(t0) + dw[3] * dp(t0 + h);
            assert!((v - p(t)).abs() < 100.0 * Real::EPSILON, "u = {u}");
            assert!((d - dp(t)).abs() < 100.0 * Real::EPSILON, "u = {u}");
        }
    }
}
