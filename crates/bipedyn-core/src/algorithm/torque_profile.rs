//! Joint torque profiles along a motion: the torque and power of every joint over time, their peaks, and a
//! check against the per-joint torque and speed limits of the [`Model`] (the servo limits).
//!
//! A motion is a [`JointTrajectory`]: samples of `(q, q̇, q̈)` at increasing times, either given, or built
//! from positions alone with [`JointTrajectory::from_positions`], which differentiates each coordinate with
//! a not-a-knot cubic spline (exact for cubic motions; second-order accurate accelerations otherwise).
//! The torques are the exact inverse dynamics (eq. 25, by [`rnea`](super::rnea::rnea)).
//!
//! These are analysis functions: they allocate their results (one row per sample), unlike the per-sample
//! algorithms.

use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::Real;
use crate::model::Model;

use super::rnea::rnea_unchecked;

/// Samples of a joint motion: times (s, strictly increasing) and, per sample, `q` (length nq), `q̇` and
/// `q̈` (length nv), stored row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct JointTrajectory {
    time: Vec<Real>,
    nq: usize,
    nv: usize,
    q: Vec<Real>,
    v: Vec<Real>,
    a: Vec<Real>,
}

fn check_times(time: &[Real]) -> Result<()> {
    crate::check::finite_slice("time", time)?; // finite, so `<=` below also catches equal times
    for k in 1..time.len() {
        if time[k] <= time[k - 1] {
            return Err(Error::InvalidParameter {
                name: format!("time[{k}]"),
                value: time[k],
                reason: "sample times must be strictly increasing",
            });
        }
    }
    Ok(())
}

impl JointTrajectory {
    /// From samples: `time` (length N), `q` (N·nq, row per sample), `v` and `a` (N·nv each). Errors on
    /// wrong lengths, non-finite values or times that do not increase.
    pub fn new(
        model: &Model,
        time: Vec<Real>,
        q: Vec<Real>,
        v: Vec<Real>,
        a: Vec<Real>,
    ) -> Result<Self> {
        let n = time.len();
        let (nq, nv) = (model.nq(), model.nv());
        crate::check::check_vector("q samples", &q, n * nq)?;
        crate::check::check_vector("v samples", &v, n * nv)?;
        crate::check::check_vector("a samples", &a, n * nv)?;
        check_times(&time)?;
        Ok(Self {
            time,
            nq,
            nv,
            q,
            v,
            a,
        })
    }

    /// From positions alone: `time` (length N ≥ 4) and `q` (N·nq), velocities and accelerations from a
    /// not-a-knot cubic spline through each coordinate. Only for models whose coordinates are all 1-DOF
    /// joints (no free-flyer). Errors on bad sizes, non-finite values, non-increasing times or N < 4.
    pub fn from_positions(model: &Model, time: Vec<Real>, q: Vec<Real>) -> Result<Self> {
        if model.nq() != model.nv() {
            return Err(Error::InvalidModel {
                reason: String::from(
                    "spline differentiation needs nq = nv (no free-flyer); give velocities and \
                     accelerations instead",
                ),
            });
        }
        let n = time.len();
        let nq = model.nq();
        if n < 4 {
            return Err(Error::InvalidParameter {
                name: String::from("time.len()"),
                value: n as Real,
                reason: "a not-a-knot spline needs at least 4 samples",
            });
        }
        crate::check::check_vector("q samples", &q, n * nq)?;
        check_times(&time)?;
        let mut v = vec![0.0; n * nq];
        let mut a = vec![0.0; n * nq];
        let mut y = vec![0.0; n];
        let mut dy = vec![0.0; n];
        let mut ddy = vec![0.0; n];
        let mut work = vec![0.0; 3 * n];
        for c in 0..nq {
            for s in 0..n {
                y[s] = q[s * nq + c];
            }
            spline_derivatives(&time, &y, &mut dy, &mut ddy, &mut work);
            for s in 0..n {
                v[s * nq + c] = dy[s];
                a[s * nq + c] = ddy[s];
            }
        }
        Ok(Self {
            time,
            nq,
            nv: nq,
            q,
            v,
            a,
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// True if there are no samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// Sample times (s).
    pub fn time(&self) -> &[Real] {
        &self.time
    }
    /// `q` of sample `k` (length nq). Panics if `k ≥ len()`.
    pub fn q(&self, k: usize) -> &[Real] {
        &self.q[k * self.nq..(k + 1) * self.nq]
    }
    /// `q̇` of sample `k` (length nv). Panics if `k ≥ len()`.
    pub fn v(&self, k: usize) -> &[Real] {
        &self.v[k * self.nv..(k + 1) * self.nv]
    }
    /// `q̈` of sample `k` (length nv). Panics if `k ≥ len()`.
    pub fn a(&self, k: usize) -> &[Real] {
        &self.a[k * self.nv..(k + 1) * self.nv]
    }
    /// Errors unless the trajectory's sizes are `model`'s.
    pub fn check_model(&self, model: &Model) -> Result<()> {
        if self.nq != model.nq() {
            return Err(Error::SizeMismatch {
                what: "trajectory nq",
                expected: model.nq(),
                got: self.nq,
            });
        }
        if self.nv != model.nv() {
            return Err(Error::SizeMismatch {
                what: "trajectory nv",
                expected: model.nv(),
                got: self.nv,
            });
        }
        Ok(())
    }
}

/// First and second derivatives at the knots of the not-a-knot cubic spline through `(t, y)` (n ≥ 4).
/// `work` has length ≥ 3n.
fn spline_derivatives(
    t: &[Real],
    y: &[Real],
    dy: &mut [Real],
    ddy: &mut [Real],
    work: &mut [Real],
) {
    let n = t.len();
    let h = |i: usize| t[i + 1] - t[i];
    let slope = |i: usize| (y[i + 1] - y[i]) / h(i);
    // Unknowns M_1 … M_{n−2} (second derivatives at interior knots): tridiagonal system
    // sub[i]·M_{i−1} + diag[i]·M_i + sup[i]·M_{i+1} = rhs[i], with M_0 and M_{n−1} eliminated by the
    // not-a-knot conditions (third derivative continuous at t_1 and t_{n−2}).
    let m = n - 2;
    let (sub, rest) = work.split_at_mut(n);
    let (diag, sup) = rest.split_at_mut(n);
    let rhs = &mut ddy[..];
    for r in 0..m {
        let i = r + 1;
        let (h0, h1) = (h(i - 1), h(i));
        sub[r] = h0;
        diag[r] = 2.0 * (h0 + h1);
        sup[r] = h1;
        rhs[r] = 6.0 * (slope(i) - slope(i - 1));
    }
    {
        let (h0, h1) = (h(0), h(1));
        diag[0] += h0 + h0 * h0 / h1;
        sup[0] -= h0 * h0 / h1;
        sub[0] = 0.0;
        let (ha, hb) = (h(n - 3), h(n - 2));
        diag[m - 1] += hb + hb * hb / ha;
        sub[m - 1] -= hb * hb / ha;
        sup[m - 1] = 0.0;
    }
    // Thomas algorithm (the system is diagonally dominant for reasonable spacing; n = 4 is a 2×2 solve).
    for r in 1..m {
        let w = sub[r] / diag[r - 1];
        diag[r] -= w * sup[r - 1];
        rhs[r] -= w * rhs[r - 1];
    }
    rhs[m - 1] /= diag[m - 1];
    for r in (0..m - 1).rev() {
        rhs[r] = (rhs[r] - sup[r] * rhs[r + 1]) / diag[r];
    }
    // rhs[0..m] now holds M_1..M_{n−2}; shift into place and recover the ends.
    for r in (0..m).rev() {
        ddy[r + 1] = ddy[r];
    }
    let (h0, h1) = (h(0), h(1));
    ddy[0] = ddy[1] * (1.0 + h0 / h1) - ddy[2] * (h0 / h1);
    let (ha, hb) = (h(n - 3), h(n - 2));
    ddy[n - 1] = ddy[n - 2] * (1.0 + hb / ha) - ddy[n - 3] * (hb / ha);
    for i in 0..n - 1 {
        dy[i] = slope(i) - h(i) * (2.0 * ddy[i] + ddy[i + 1]) / 6.0;
    }
    dy[n - 1] = slope(n - 2) + h(n - 2) * (ddy[n - 2] + 2.0 * ddy[n - 1]) / 6.0;
}

/// Which limit a joint exceeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// `|τ|` above the joint's effort limit.
    Torque,
    /// `|q̇|` above the joint's velocity limit.
    Speed,
}

impl LimitKind {
    /// The name used in output (CLI tables, JSON, Python): lower case, words joined by `_`.
    pub const fn as_str(self) -> &'static str {
        match self {
            LimitKind::Torque => "torque",
            LimitKind::Speed => "speed",
        }
    }
}

impl core::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One joint exceeding one limit during the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitViolation {
    /// Name of the joint (with `[k]` for the k-th DOF of a multi-DOF joint).
    pub joint: String,
    /// Velocity index of the DOF.
    pub dof: usize,
    /// Torque or speed.
    pub kind: LimitKind,
    /// The limit (N·m, N, rad/s or m/s).
    pub limit: Real,
    /// The largest magnitude reached.
    pub peak: Real,
    /// When the peak happens (s).
    pub peak_time: Real,
    /// First sample time above the limit (s).
    pub first_time: Real,
    /// Last sample time above the limit (s).
    pub last_time: Real,
    /// Number of samples above the limit.
    pub samples: usize,
}

/// Peak values of one DOF over the motion.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPeaks {
    /// Name of the joint (with `[k]` for the k-th DOF of a multi-DOF joint).
    pub joint: String,
    /// Velocity index of the DOF.
    pub dof: usize,
    /// Largest `|τ|` and when.
    pub max_abs_torque: Real,
    /// Time of `max_abs_torque` (s).
    pub torque_time: Real,
    /// Root-mean-square torque over the samples.
    pub rms_torque: Real,
    /// Largest `|q̇|`.
    pub max_abs_speed: Real,
    /// Time of `max_abs_speed` (s).
    pub speed_time: Real,
    /// Largest positive power `τ q̇` delivered by the actuator (W).
    pub max_power: Real,
    /// Most negative power (absorbed, W; ≤ 0).
    pub min_power: Real,
    /// Time of the largest `|τ q̇|` (s).
    pub power_time: Real,
    /// Positive work done by the actuator over the motion (J, trapezoidal rule on the positive part).
    pub positive_work: Real,
    /// The model's effort limit of the DOF.
    pub torque_limit: Real,
    /// The model's velocity limit of the DOF.
    pub speed_limit: Real,
}

/// Torques and powers of every DOF over a motion, with peaks and limit violations.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TorqueProfile {
    /// Sample times (s).
    pub time: Vec<Real>,
    /// Number of DOFs (row length).
    pub nv: usize,
    /// Torques, one row of nv per sample (N·m or N).
    pub torque: Vec<Real>,
    /// Powers `τ_k q̇_k`, one row of nv per sample (W).
    pub power: Vec<Real>,
    /// Peaks per DOF, length nv.
    pub peaks: Vec<JointPeaks>,
    /// Every (DOF, limit) pair exceeded, in DOF order, torque before speed.
    pub violations: Vec<LimitViolation>,
}

impl TorqueProfile {
    /// Torques of sample `k` (length nv). Panics if `k` is out of range.
    pub fn torque_at(&self, k: usize) -> &[Real] {
        &self.torque[k * self.nv..(k + 1) * self.nv]
    }
    /// Powers of sample `k` (length nv). Panics if `k` is out of range.
    pub fn power_at(&self, k: usize) -> &[Real] {
        &self.power[k * self.nv..(k + 1) * self.nv]
    }
    /// True if no joint exceeds a torque or speed limit.
    pub fn within_limits(&self) -> bool {
        self.violations.is_empty()
    }
    /// A plain-text table of the peaks against the limits, then one line per violation.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!(
            "{:<20} {:>11} {:>9} {:>9} {:>10} {:>9} {:>9} {:>10}\n",
            "joint", "|tau| max", "at (s)", "limit", "|qd| max", "at (s)", "limit", "power max"
        ));
        for p in &self.peaks {
            s.push_str(&format!(
                "{:<20} {:>11.4} {:>9.3} {:>9} {:>10.4} {:>9.3} {:>9} {:>10.4}\n",
                p.joint,
                p.max_abs_torque,
                p.torque_time,
                fmt_limit(p.torque_limit),
                p.max_abs_speed,
                p.speed_time,
                fmt_limit(p.speed_limit),
                p.max_power.max(-p.min_power),
            ));
        }
        if self.violations.is_empty() {
            s.push_str("all joints within their torque and speed limits\n");
        }
        for v in &self.violations {
            let what = match v.kind {
                LimitKind::Torque => "torque",
                LimitKind::Speed => "speed",
            };
            s.push_str(&format!(
                "EXCEEDED: {} {what} {:.4} > limit {:.4} (peak at t = {:.3} s; above the limit from {:.3} s \
                 to {:.3} s, {} samples)\n",
                v.joint, v.peak, v.limit, v.peak_time, v.first_time, v.last_time, v.samples
            ));
        }
        s
    }
}

fn fmt_limit(x: Real) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        String::from("none")
    }
}

/// [`dof_name`] into `out` (cleared first), reusing its storage.
fn write_dof_name(model: &Model, k: usize, out: &mut String) {
    use core::fmt::Write;
    out.clear();
    let j = &model.joints()[model.joint_of_dof(k)];
    out.push_str(&j.name);
    if j.nv() != 1 {
        // Writing into a String cannot fail.
        let _ = write!(out, "[{}]", k - j.idx_v);
    }
}

fn dof_name(model: &Model, k: usize) -> String {
    let j = &model.joints()[model.joint_of_dof(k)];
    if j.nv() == 1 {
        j.name.clone()
    } else {
        format!("{}[{}]", j.name, k - j.idx_v)
    }
}

/// Torque and power of every DOF along `trajectory` (exact inverse dynamics, eq. 25), their peaks, and the
/// torque and speed limits of `model` that are exceeded, with when. Errors if the trajectory does not fit the
/// model.
pub fn torque_profile(
    model: &Model,
    data: &mut Data,
    trajectory: &JointTrajectory,
) -> Result<TorqueProfile> {
    torque_profile_interruptible(
        model,
        data,
        trajectory,
        crate::interrupt::Interrupt::never(),
    )
}

/// [`torque_profile`] that checks `interrupt` every 256 samples and stops with [`Error::Interrupted`] once
/// it is raised (a long trajectory under Ctrl-C).
pub fn torque_profile_interruptible(
    model: &Model,
    data: &mut Data,
    trajectory: &JointTrajectory,
    interrupt: crate::interrupt::Interrupt,
) -> Result<TorqueProfile> {
    data.check_model(model)?;
    trajectory.check_model(model)?;
    let nv = model.nv();
    let n = trajectory.len();
    let mut torque = vec![0.0; n * nv];
    for s in 0..n {
        if s % 256 == 0 && interrupt.is_raised() {
            return Err(crate::error::Error::Interrupted {
                during: "torque profile",
            });
        }
        rnea_unchecked(
            model,
            data,
            trajectory.q(s),
            trajectory.v(s),
            Some(trajectory.a(s)),
        );
        torque[s * nv..(s + 1) * nv].copy_from_slice(data.tau.as_slice());
    }
    let mut speed = vec![0.0; n * nv];
    for s in 0..n {
        speed[s * nv..(s + 1) * nv].copy_from_slice(trajectory.v(s));
    }
    summarize_profile(model, trajectory.time().to_vec(), torque, &speed)
}

/// Peaks, powers and limit violations of given torque samples: `torque` and `speed` hold one row of nv per
/// sample time (row-major). Used by [`torque_profile`] and by planners whose torques come from other inverse
/// dynamics (e.g. with contact forces, [`crate::gait`]). Errors if the lengths do not match or a value is
/// not finite.
pub fn summarize_profile(
    model: &Model,
    time: Vec<Real>,
    torque: Vec<Real>,
    speed: &[Real],
) -> Result<TorqueProfile> {
    let mut out = TorqueProfile {
        time,
        nv: model.nv(),
        torque,
        ..TorqueProfile::default()
    };
    summarize_profile_into(model, &mut out, speed)?;
    Ok(out)
}

/// [`summarize_profile`] of the samples already in `profile.time` and `profile.torque`: fills `nv`, `power`,
/// `peaks` and `violations`, reusing their storage.
pub fn summarize_profile_into(
    model: &Model,
    profile: &mut TorqueProfile,
    speed: &[Real],
) -> Result<()> {
    summarize_profile_with(model, profile, speed, crate::interrupt::Interrupt::never())
}

/// [`summarize_profile_into`] checking `interrupt` before each joint ([`Error::Interrupted`]).
pub(crate) fn summarize_profile_with(
    model: &Model,
    profile: &mut TorqueProfile,
    speed: &[Real],
    interrupt: crate::interrupt::Interrupt,
) -> Result<()> {
    let nv = model.nv();
    profile.nv = nv;
    let TorqueProfile {
        time,
        torque,
        power,
        peaks,
        violations,
        ..
    } = profile;
    let (time, torque) = (&time[..], &torque[..]);
    let n = time.len();
    for (what, len) in [("torque", torque.len()), ("speed", speed.len())] {
        if len != n * nv {
            return Err(Error::SizeMismatch {
                what,
                expected: n * nv,
                got: len,
            });
        }
    }
    crate::check::finite_slice("time", time)?;
    crate::check::finite_slice("torque", torque)?;
    crate::check::finite_slice("speed", speed)?;
    power.clear();
    power.extend(torque.iter().zip(speed).map(|(t, v)| t * v));
    let power = &power[..];
    // The joint names of an earlier summary are reused (no allocation when the model is the same).
    peaks.truncate(nv);
    violations.clear();
    for k in 0..nv {
        if interrupt.is_raised() {
            return Err(Error::Interrupted {
                during: "torque profile summary",
            });
        }
        let joint = match peaks.get_mut(k) {
            Some(old) => {
                let mut name = core::mem::take(&mut old.joint);
                write_dof_name(model, k, &mut name);
                name
            }
            None => dof_name(model, k),
        };
        let mut p = JointPeaks {
            joint,
            dof: k,
            max_abs_torque: 0.0,
            torque_time: time.first().copied().unwrap_or(0.0),
            rms_torque: 0.0,
            max_abs_speed: 0.0,
            speed_time: time.first().copied().unwrap_or(0.0),
            max_power: 0.0,
            min_power: 0.0,
            power_time: time.first().copied().unwrap_or(0.0),
            positive_work: 0.0,
            torque_limit: model.effort_limits()[k],
            speed_limit: model.velocity_limits()[k],
        };
        // One simple pass per quantity over the joint's column (each keeps few values live, unlike one pass
        // doing all of them); the limit scans run only when the peak exceeds the limit.
        let col = |v| column(v, k, nv);
        (p.max_abs_torque, p.torque_time) = peak_abs(col(torque), time);
        (p.max_abs_speed, p.speed_time) = peak_abs(col(speed), time);
        (_, p.power_time) = peak_abs(col(power), time);
        p.rms_torque = col(torque).map(|x| x * x).sum::<Real>();
        for pw in col(power) {
            if pw > p.max_power {
                p.max_power = pw;
            }
            if pw < p.min_power {
                p.min_power = pw;
            }
        }
        for ((before, pw), t) in col(power).zip(col(power).skip(1)).zip(time.windows(2)) {
            p.positive_work += 0.5 * (before.max(0.0) + pw.max(0.0)) * (t[1] - t[0]);
        }
        for (values, limit, peak, kind) in [
            (torque, p.torque_limit, p.max_abs_torque, LimitKind::Torque),
            (speed, p.speed_limit, p.max_abs_speed, LimitKind::Speed),
        ] {
            if peak > limit {
                let mut slot = None;
                for (value, &t) in col(values).zip(time) {
                    if value.abs() > limit {
                        record_violation(&mut slot, &p.joint, k, kind, limit, value.abs(), t);
                    }
                }
                violations.extend(slot);
            }
        }
        p.rms_torque = crate::math::sqrt(p.rms_torque / (n.max(1) as Real));
        match peaks.get_mut(k) {
            Some(slot) => *slot = p,
            None => peaks.push(p),
        }
    }
    Ok(())
}

/// Column `k` of a row-major array with rows of `nv`.
#[inline]
fn column(v: &[Real], k: usize, nv: usize) -> impl Iterator<Item = Real> + '_ {
    v.chunks_exact(nv.max(1)).map(move |row| row[k])
}

/// The largest magnitude in `values` and the time of its first occurrence (`time[0]`, 0 when all are zero).
#[inline]
fn peak_abs(values: impl Iterator<Item = Real>, time: &[Real]) -> (Real, Real) {
    let mut peak: Real = 0.0;
    let mut when = time.first().copied().unwrap_or(0.0);
    for (v, &t) in values.zip(time) {
        if v.abs() > peak {
            peak = v.abs();
            when = t;
        }
    }
    (peak, when)
}

/// Adds one sample beyond the limit to the violation record `slot` (created at the first one).
#[cold]
#[inline(never)]
fn record_violation(
    slot: &mut Option<LimitViolation>,
    joint: &str,
    dof: usize,
    kind: LimitKind,
    limit: Real,
    value: Real,
    t: Real,
) {
    let e = slot.get_or_insert_with(|| LimitViolation {
        joint: String::from(joint),
        dof,
        kind,
        limit,
        peak: 0.0,
        peak_time: t,
        first_time: t,
        last_time: t,
        samples: 0,
    });
    e.samples += 1;
    e.last_time = t;
    if value > e.peak {
        e.peak = value;
        e.peak_time = t;
    }
}

#[cfg(test)]
mod tests {
    use super::spline_derivatives;
    use crate::math::Real;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn not_a_knot_spline_is_exact_for_cubics() {
        let t: alloc::vec::Vec<Real> = [0.0, 0.1, 0.25, 0.3, 0.5, 0.55, 0.8, 1.0].to_vec();
        let f = |x: Real| 1.0 - 2.0 * x + 3.0 * x * x - 4.0 * x * x * x;
        let df = |x: Real| -2.0 + 6.0 * x - 12.0 * x * x;
        let ddf = |x: Real| 6.0 - 24.0 * x;
        let y: alloc::vec::Vec<Real> = t.iter().map(|&x| f(x)).collect();
        let n = t.len();
        let (mut dy, mut ddy, mut w) = (
            alloc::vec![0.0; n],
            alloc::vec![0.0; n],
            alloc::vec![0.0; 3 * n],
        );
        spline_derivatives(&t, &y, &mut dy, &mut ddy, &mut w);
        for i in 0..n {
            assert!((dy[i] - df(t[i])).abs() < 1e-10, "dy[{i}]");
            assert!((ddy[i] - ddf(t[i])).abs() < 1e-9, "ddy[{i}]");
        }
        // Four points: the single cubic through them.
        let t4 = [0.0, 0.3, 0.7, 1.0];
        let y4: alloc::vec::Vec<Real> = t4.iter().map(|&x| f(x)).collect();
        let (mut dy, mut ddy, mut w) = (
            alloc::vec![0.0; 4],
            alloc::vec![0.0; 4],
            alloc::vec![0.0; 12],
        );
        spline_derivatives(&t4, &y4, &mut dy, &mut ddy, &mut w);
        for i in 0..4 {
            assert!((dy[i] - df(t4[i])).abs() < 1e-10);
            assert!((ddy[i] - ddf(t4[i])).abs() < 1e-9);
        }
    }
}
