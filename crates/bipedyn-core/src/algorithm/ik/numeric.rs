//! Numerical inverse kinematics of any frame of any [`Model`]: Levenberg–Marquardt with Sugihara's damping.
//!
//! # Method
//! The error of frame `f` at configuration `q` is the 6-vector `e = [p* − p(q); log(R* R(q)ᵀ)]` (position
//! difference and rotation vector, both in root-frame axes), matched by the world-aligned frame Jacobian
//! `J` ([`ReferenceFrame::World`](crate::ReferenceFrame::World)). With the weights
//! `W = diag(w_p I₃, w_o I₃)` ([`IkOptions::position_weight`], [`IkOptions::orientation_weight`]) the solver
//! minimises `E = ½ eᵀ W e` by the Levenberg–Marquardt step
//!
//! ```text
//! Δq = (Jᵀ W J + λ I)⁻¹ Jᵀ W e = Aᵀ (A Aᵀ + λ I₆)⁻¹ W^½ e,     A = W^½ J,
//! ```
//!
//! solved in the 6×6 task space (a fixed-size Cholesky factorisation, whatever the number of joints), with
//! the damping of T. Sugihara, "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt
//! method", IEEE Trans. Robotics 27(5):984–991, 2011: `λ = E + w̄` (`w̄` = [`IkOptions::damping`]), which
//! vanishes at a solution (fast local convergence) and stays large far from one or when the target is
//! unreachable (bounded steps, no blow-up at singularities). As in Sugihara's paper the step is accepted
//! only if it lowers `E`; otherwise `λ` is multiplied by 10 and the step recomputed (the classical
//! Levenberg–Marquardt safeguard, Marquardt 1963), so `E` decreases monotonically. `λ` returns to Sugihara's
//! value after each accepted step.
//!
//! # Joint limits
//! With [`IkOptions::respect_limits`] the seed is clamped into the limits, every trial configuration is
//! clamped (projected) onto them, and a joint sitting on a limit whose step points outward is removed from
//! the step (its Jacobian column dropped, the step recomputed: an active-set projection, bounded by the
//! number of joints), so that the other joints keep reducing the error.
//!
//! # Stopping
//! * [`IkStatus::Converged`]: the weighted residual `√(eᵀ W e)` is at most [`IkOptions::tolerance`] — the only
//!   case where [`IkResult::converged`] is true; it is measured at the returned configuration.
//! * [`IkStatus::Stalled`]: the error stopped decreasing (three accepted steps in a row each lowering `E` by
//!   less than a relative 1e-3, or `λ` pushed beyond 1e12 times its nominal value without a decrease, or
//!   every joint blocked by a limit): a target out of reach (beyond the chain, or only outside the limits) or
//!   a local minimum. The descent then restarts from a pseudo-random configuration within the limits, up to
//!   [`IkOptions::max_restarts`] times; the result is the best configuration found, with its residual.
//!
//! Restarts matter for legs: at the straight-knee zero pose of biped11 the knee sits on its lower limit and
//! at a singularity, and about one target in eight (from random configurations within the limits) leads the
//! descent from q = 0 to a local minimum with the knee held straight; with restarts, 1,998 of the 2,000 such
//! targets of the test converge to 1e-10 (the test requires ≥ 99 %), with a median of 9 iterations.
//! * [`IkStatus::MaxIterations`]: [`IkOptions::max_iterations`] iterations (one Jacobian solve each) used.
//!
//! Non-convergence is a normal result value; [`IkResult::require_converged`] turns it into
//! [`Error::NotConverged`] for `?`.
//!
//! Free-flyer joints are integrated on their manifold (translation in the body frame, quaternion product with
//! the exponential of the body angular step, renormalised).

use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

use crate::check::finite_slice as check_finite;
use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{
    abs, sin_cos, sqrt, FrameIndex, JointIndex, Matrix3, Matrix6, Real, Vector3, Vector6,
};
use crate::model::{JointKind, Model};
use crate::spatial::SE3;

use super::super::jacobian::dof_column;
use super::super::kinematics::support_placements_unchecked;
use super::rotation_log;

/// What the frame must reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IkTarget {
    /// A full pose `oMf*` in the root frame (6 equations).
    Pose(SE3),
    /// A position of the frame origin in the root frame (3 equations; the orientation is free).
    Position(Vector3),
}

impl From<SE3> for IkTarget {
    fn from(m: SE3) -> Self {
        IkTarget::Pose(m)
    }
}

impl From<Vector3> for IkTarget {
    fn from(p: Vector3) -> Self {
        IkTarget::Position(p)
    }
}

/// Options of [`inverse_kinematics`]. The seed (initial configuration) is an argument of the solver.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct IkOptions {
    /// Convergence threshold on the weighted residual `√(w_p |e_p|² + w_o |e_o|²)` (m, rad). Default 1e-10.
    pub tolerance: Real,
    /// Largest number of iterations (Jacobian evaluations and solves), over all restarts. Default 200.
    pub max_iterations: usize,
    /// Sugihara's bias `w̄` added to the damping `λ = E + w̄` (units of `E`, m² with unit weights); must be
    /// positive. Default 1e-6. Sugihara's choice is of the order of 0.01…1 squared link lengths (as the Robotics
    /// Toolbox for Python summarises it), but with the accept/reject safeguard a small bias converges in fewer
    /// iterations: on biped11 from q = 0, a bias of 1e-4 converged on 98.9 % of 2,000 random targets within
    /// 200 iterations, 1e-6 on 100 % with 11 iterations on average.
    pub damping: Real,
    /// Weight `w_p` of the position error (≥ 0). Default 1.
    pub position_weight: Real,
    /// Weight `w_o` of the orientation error (≥ 0; ignored for [`IkTarget::Position`]). Default 1 (a radian
    /// counts as a metre).
    pub orientation_weight: Real,
    /// Largest change of any joint coordinate in one step (rad or m, > 0); longer steps are scaled down.
    /// Default 0.5.
    pub max_step: Real,
    /// Keep every iterate inside the joint limits (see the module docs). Default true.
    pub respect_limits: bool,
    /// How many times to restart from a pseudo-random configuration when a descent stalls above the
    /// tolerance (a local minimum, typically a joint held on a limit). 0 disables restarts. Default 10.
    pub max_restarts: usize,
    /// Seed of the restart configurations (the solver is deterministic for a given seed). Default 0.
    pub restart_seed: u64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_iterations: 200,
            damping: 1e-6,
            position_weight: 1.0,
            orientation_weight: 1.0,
            max_step: 0.5,
            respect_limits: true,
            max_restarts: 10,
            restart_seed: 0,
        }
    }
}

impl IkOptions {
    /// Checks every option; the error names the one at fault.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, value: Real, reason: &'static str| {
            Err(Error::InvalidParameter {
                name: alloc::format!("IkOptions.{name}"),
                value,
                reason,
            })
        };
        if !self.tolerance.is_finite() || self.tolerance <= 0.0 {
            return bad("tolerance", self.tolerance, "must be finite and > 0");
        }
        if !self.damping.is_finite() || self.damping <= 0.0 {
            return bad("damping", self.damping, "must be finite and > 0");
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step", self.max_step, "must be > 0 (may be infinite)");
        }
        for (name, w) in [
            ("position_weight", self.position_weight),
            ("orientation_weight", self.orientation_weight),
        ] {
            if !w.is_finite() || w < 0.0 {
                return bad(name, w, "must be finite and ≥ 0");
            }
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be ≥ 1");
        }
        Ok(())
    }
}

/// Why [`inverse_kinematics`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum IkStatus {
    /// The residual is within the tolerance.
    Converged,
    /// The error stopped decreasing above the tolerance: the target is out of reach (or only reachable
    /// outside the limits), or the solver is in a local minimum.
    Stalled,
    /// The iteration budget ran out while the error was still decreasing.
    MaxIterations,
}

impl IkStatus {
    /// What stopped the solver, in words (the reason of [`Error::NotConverged`]).
    pub fn stopped_by(self) -> &'static str {
        match self {
            IkStatus::Converged => "converged",
            IkStatus::Stalled => {
                "stalled: the error stopped decreasing above the tolerance before max_iterations \
                 (target out of reach, only reachable outside the limits, or a local minimum; restarts \
                 included)"
            }
            IkStatus::MaxIterations => "stopped by max_iterations while the error was still decreasing",
        }
    }
}

/// The outcome of [`inverse_kinematics`]; `q` borrows the workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkResult<'a> {
    /// The configuration found (length `nq`): the solution if converged, else the best iterate.
    pub q: &'a [Real],
    /// True exactly when `status` is [`IkStatus::Converged`].
    pub converged: bool,
    /// Why the solver stopped.
    pub status: IkStatus,
    /// Weighted residual `√(eᵀ W e)` at `q`.
    pub residual: Real,
    /// Position error `|p* − p(q)|` at `q` (m).
    pub position_error: Real,
    /// Orientation error, the angle of `R* R(q)ᵀ` (rad; 0 for a position target).
    pub orientation_error: Real,
    /// Iterations used, over all restarts.
    pub iterations: usize,
    /// Restarts used (0 if the descent from the seed ended the search).
    pub restarts: usize,
}

impl<'a> IkResult<'a> {
    /// `Ok(self)` if converged, else [`Error::NotConverged`] with the iterations and residual.
    pub fn require_converged(self) -> Result<IkResult<'a>> {
        if self.converged {
            Ok(self)
        } else {
            Err(Error::NotConverged {
                iterations: self.iterations,
                residual: self.residual,
                stopped_by: self.status.stopped_by(),
            })
        }
    }
}

/// Preallocated buffers of [`inverse_kinematics`] for one model: no allocation happens while solving.
#[derive(Clone, Debug)]
pub struct IkWorkspace {
    nq: usize,
    nv: usize,
    /// Current iterate, length nq.
    q: Vec<Real>,
    /// Trial configuration, length nq.
    q_trial: Vec<Real>,
    /// Best configuration over the restarts, length nq.
    q_best: Vec<Real>,
    /// Step, length nv (only the entries of the frame's support are used).
    dq: Vec<Real>,
    /// Velocity indices of the frame's support (capacity nv).
    dofs: Vec<usize>,
    /// Weighted Jacobian column `W^½ Jₖ` of each support DOF (capacity nv), root-frame axes.
    columns: Vec<Vector6>,
    /// Active-set flag of each support DOF: false when frozen on a limit for this step (capacity nv).
    free: Vec<bool>,
}

impl IkWorkspace {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let (nq, nv) = (model.nq(), model.nv());
        Self {
            nq,
            nv,
            q: model.neutral(),
            q_trial: model.neutral(),
            q_best: model.neutral(),
            dq: vec![0.0; nv],
            dofs: Vec::with_capacity(nv),
            columns: Vec::with_capacity(nv),
            free: Vec::with_capacity(nv),
        }
    }
    /// The last configuration returned by [`inverse_kinematics`] (length nq).
    pub fn q(&self) -> &[Real] {
        &self.q
    }
}

/// Error of the frame at the current support placements: weighted 6-vector, |e_p|, angle.
#[inline]
fn pose_error(
    data: &Data,
    joint: JointIndex,
    placement: &SE3,
    target: &IkTarget,
    sw: (Real, Real),
) -> (Vector6, Real, Real, Vector3) {
    let m = data.joint_placements[joint] * *placement;
    match target {
        IkTarget::Pose(t) => {
            let ep = t.translation - m.translation;
            let eo = rotation_log(&(t.rotation * m.rotation.transpose()));
            let b = Vector6::new(
                sw.0 * ep.x,
                sw.0 * ep.y,
                sw.0 * ep.z,
                sw.1 * eo.x,
                sw.1 * eo.y,
                sw.1 * eo.z,
            );
            (b, ep.norm(), eo.norm(), m.translation)
        }
        IkTarget::Position(p) => {
            let ep = p - m.translation;
            let b = Vector6::new(sw.0 * ep.x, sw.0 * ep.y, sw.0 * ep.z, 0.0, 0.0, 0.0);
            (b, ep.norm(), 0.0, m.translation)
        }
    }
}

fn check_target(target: &IkTarget) -> Result<()> {
    match target {
        IkTarget::Pose(t) => {
            check_finite("target.translation", t.translation.as_slice())?;
            check_finite("target.rotation", t.rotation.as_slice())?;
            let e = (t.rotation.transpose() * t.rotation - Matrix3::identity())
                .abs()
                .max();
            if e > 1e-6 || t.rotation.determinant() < 0.0 {
                return Err(Error::InvalidParameter {
                    name: String::from("target.rotation"),
                    value: e,
                    reason: "must be a rotation matrix (orthonormal to 1e-6, determinant +1)",
                });
            }
            Ok(())
        }
        IkTarget::Position(p) => check_finite("target", p.as_slice()),
    }
}

/// `q ← clamp(q)` for every 1-DOF joint.
fn clamp_to_limits(model: &Model, q: &mut [Real]) {
    for j in &model.joints()[1..] {
        if j.nq() == 1 {
            let i = j.idx_q;
            q[i] = q[i]
                .max(model.lower_limits()[i])
                .min(model.upper_limits()[i]);
        }
    }
}

/// `out = q ⊕ dq` on the support of the frame (other coordinates copied).
fn integrate(model: &Model, ws: &mut IkWorkspace, respect_limits: bool) {
    ws.q_trial.copy_from_slice(&ws.q);
    for &k in &ws.dofs {
        let j = &model.joints()[model.joint_of_dof(k)];
        match j.kind {
            JointKind::Revolute { .. } | JointKind::Prismatic { .. } => {
                let i = j.idx_q;
                let mut x = ws.q[i] + ws.dq[k];
                if respect_limits {
                    x = x.max(model.lower_limits()[i]).min(model.upper_limits()[i]);
                }
                ws.q_trial[i] = x;
            }
            JointKind::FreeFlyer => {
                // Handled once, at the joint's first DOF.
                if k == j.idx_v {
                    integrate_free_flyer(
                        &ws.q[j.idx_q..j.idx_q + 7],
                        &ws.dq[k..k + 6],
                        &mut ws.q_trial[j.idx_q..j.idx_q + 7],
                    );
                }
            }
            JointKind::Root => {}
        }
    }
}

/// Free-flyer `[x, y, z, qx, qy, qz, qw] ⊕ [v; ω]` (body frame): `t += R v`, `quat ← quat ⊗ exp(ω/2)`.
fn integrate_free_flyer(q: &[Real], dq: &[Real], out: &mut [Real]) {
    let m = crate::model::free_flyer_transform(q);
    let v = Vector3::new(dq[0], dq[1], dq[2]);
    let t = m.translation + m.rotation * v;
    let w = Vector3::new(dq[3], dq[4], dq[5]);
    let angle = w.norm();
    let (s, c) = sin_cos(0.5 * angle);
    let axis_s = if angle > 1e-12 {
        w * (s / angle)
    } else {
        w * 0.5
    };
    let (x1, y1, z1, w1) = (q[3], q[4], q[5], q[6]);
    let (x2, y2, z2, w2) = (axis_s.x, axis_s.y, axis_s.z, c);
    let mut r = [
        w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
        w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
        w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
    ];
    let n = sqrt(r.iter().map(|a| a * a).sum::<Real>());
    if n > 0.0 {
        for a in &mut r {
            *a /= n;
        }
    }
    out[0] = t.x;
    out[1] = t.y;
    out[2] = t.z;
    out[3..7].copy_from_slice(&r);
}

/// The damped step `Δq = Aᵀ (A Aᵀ + λ I)⁻¹ b` on the free DOFs, into `ws.dq`; the largest |Δqₖ|.
fn damped_step(ws: &mut IkWorkspace, b: &Vector6, lambda: Real) -> Option<Real> {
    let mut m = Matrix6::identity() * lambda;
    for (c, &free) in ws.columns.iter().zip(ws.free.iter()) {
        if free {
            m.ger(1.0, c, c, 1.0);
        }
    }
    let y = m.cholesky()?.solve(b);
    let mut largest: Real = 0.0;
    for ((&k, c), &free) in ws.dofs.iter().zip(ws.columns.iter()).zip(ws.free.iter()) {
        let d = if free { c.dot(&y) } else { 0.0 };
        ws.dq[k] = d;
        largest = largest.max(abs(d));
    }
    Some(largest)
}

/// Drops from the step the DOFs on a limit whose step points outward; true if any was dropped.
fn freeze_blocked(model: &Model, ws: &mut IkWorkspace) -> bool {
    let mut changed = false;
    for (n, &k) in ws.dofs.iter().enumerate() {
        if !ws.free[n] {
            continue;
        }
        let j = &model.joints()[model.joint_of_dof(k)];
        if j.nq() != 1 {
            continue;
        }
        let i = j.idx_q;
        let (x, d) = (ws.q[i], ws.dq[k]);
        if (x <= model.lower_limits()[i] && d < 0.0) || (x >= model.upper_limits()[i] && d > 0.0) {
            ws.free[n] = false;
            changed = true;
        }
    }
    changed
}

/// A small deterministic generator (SplitMix64, Steele, Lea & Flood 2014) for the restart configurations.
#[derive(Clone, Copy, Debug)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> Real {
        (self.next_u64() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
    }
}

/// A restart configuration: the support's 1-DOF joints drawn uniformly within their limits (seed ± π for a
/// revolute joint without limits, the seed for an unlimited prismatic joint); free-flyers keep the seed.
fn restart_configuration(
    model: &Model,
    ws: &mut IkWorkspace,
    q0: &[Real],
    rng: &mut SplitMix64,
    respect_limits: bool,
) {
    ws.q.copy_from_slice(q0);
    if respect_limits {
        clamp_to_limits(model, &mut ws.q);
    }
    for &k in &ws.dofs {
        let j = &model.joints()[model.joint_of_dof(k)];
        if j.nq() != 1 {
            continue;
        }
        let i = j.idx_q;
        let (lo, hi) = (model.lower_limits()[i], model.upper_limits()[i]);
        let u = rng.unit();
        ws.q[i] = if lo.is_finite() && hi.is_finite() {
            lo + (hi - lo) * u
        } else if matches!(j.kind, JointKind::Revolute { .. }) {
            let x = q0[i] + crate::math::consts::PI * (2.0 * u - 1.0);
            x.max(lo).min(hi)
        } else {
            q0[i]
        };
    }
}

/// One Levenberg–Marquardt descent from `ws.q`, within `budget` iterations.
struct Attempt {
    status: IkStatus,
    iterations: usize,
    energy: Real,
    position_error: Real,
    orientation_error: Real,
}

/// What every descent of one [`inverse_kinematics`] call shares: the frame (its parent joint and its placement
/// in it), the target, the square roots of the position and orientation weights, the options.
#[derive(Clone, Copy)]
struct Problem<'a> {
    joint: JointIndex,
    placement: &'a SE3,
    target: &'a IkTarget,
    sw: (Real, Real),
    options: &'a IkOptions,
}

fn descend(
    model: &Model,
    data: &mut Data,
    ws: &mut IkWorkspace,
    problem: &Problem<'_>,
    budget: usize,
) -> Attempt {
    let Problem {
        joint,
        placement,
        target,
        sw,
        options,
    } = *problem;
    support_placements_unchecked(model, data, &ws.q, joint);
    let (mut b, mut ep, mut eo, mut origin) = pose_error(data, joint, placement, target, sw);
    let mut energy = 0.5 * b.norm_squared();
    let mut mu: Real = 1.0;
    let mut need_jacobian = true;
    let mut slow_steps = 0usize;
    let mut iterations = 0usize;
    let status = loop {
        if sqrt(2.0 * energy) <= options.tolerance {
            break IkStatus::Converged;
        }
        if iterations >= budget {
            break IkStatus::MaxIterations;
        }
        if ws.dofs.is_empty() {
            break IkStatus::Stalled;
        }
        if need_jacobian {
            // The placements of the support are those of ws.q here (set by the last accepted evaluation):
            // the world-aligned Jacobian columns (eq. 4) of the support DOFs at the frame origin, weighted.
            for (n, &k) in ws.dofs.iter().enumerate() {
                let i = model.joint_of_dof(k);
                let c = dof_column(model, data, i, k - model.joints()[i].idx_v, &origin);
                ws.columns[n] = Vector6::new(
                    sw.0 * c.linear.x,
                    sw.0 * c.linear.y,
                    sw.0 * c.linear.z,
                    sw.1 * c.angular.x,
                    sw.1 * c.angular.y,
                    sw.1 * c.angular.z,
                );
            }
            need_jacobian = false;
        }
        iterations += 1;
        let lambda = mu * (energy + options.damping);
        for x in ws.free.iter_mut() {
            *x = true;
        }
        let mut largest = 0.0;
        // Active set: at most one pass per DOF (each pass freezes at least one more).
        for _ in 0..=ws.dofs.len() {
            largest = damped_step(ws, &b, lambda).unwrap_or(0.0);
            if !options.respect_limits || !freeze_blocked(model, ws) {
                break;
            }
        }
        if largest.is_nan() || largest <= 0.0 {
            // Every DOF is blocked by a limit (or the step vanished): nothing can lower the error.
            break IkStatus::Stalled;
        }
        if largest > options.max_step {
            let s = options.max_step / largest;
            for &k in &ws.dofs {
                ws.dq[k] *= s;
            }
        }
        integrate(model, ws, options.respect_limits);
        support_placements_unchecked(model, data, &ws.q_trial, joint);
        let (b_t, ep_t, eo_t, origin_t) = pose_error(data, joint, placement, target, sw);
        let energy_t = 0.5 * b_t.norm_squared();
        if energy_t < energy {
            if energy - energy_t <= 1e-3 * energy {
                slow_steps += 1;
            } else {
                slow_steps = 0;
            }
            core::mem::swap(&mut ws.q, &mut ws.q_trial);
            (b, ep, eo, origin, energy) = (b_t, ep_t, eo_t, origin_t, energy_t);
            need_jacobian = true;
            mu = 1.0;
            if slow_steps >= 3 {
                break IkStatus::Stalled;
            }
        } else {
            // Rejected: more damping, same Jacobian (its columns belong to ws.q).
            mu *= 10.0;
            if mu > 1e12 {
                break IkStatus::Stalled;
            }
        }
    };
    Attempt {
        status,
        iterations,
        energy,
        position_error: ep,
        orientation_error: eo,
    }
}

/// Solves the inverse kinematics of frame `frame` for `target` (a pose or a position, root frame) from the
/// seed `q0` (length nq), with the method of the module docs. If the descent from the seed stalls above the
/// tolerance, it restarts from up to [`IkOptions::max_restarts`] pseudo-random configurations within the
/// limits, sharing the [`IkOptions::max_iterations`] budget, and returns the best configuration found. The
/// configuration is in the result (and in `ws.q()`); on return `data` holds the placements of the frame's
/// support at that configuration and `data.frame_placements[frame]`.
///
/// Non-convergence is not an error (see [`IkResult::require_converged`]). Errors: a seed of the wrong size
/// or not finite, an unknown frame, a workspace built for another model ([`Error::SizeMismatch`]), a
/// non-finite target or a target rotation that is not orthonormal, an invalid option
/// ([`IkOptions::validate`]).
pub fn inverse_kinematics<'w>(
    model: &Model,
    data: &mut Data,
    ws: &'w mut IkWorkspace,
    frame: FrameIndex,
    target: &IkTarget,
    q0: &[Real],
    options: &IkOptions,
) -> Result<IkResult<'w>> {
    options.validate()?;
    data.check_model(model)?;
    model.check_q(q0)?;
    let f = model.frame(frame)?;
    check_target(target)?;
    if ws.nq != model.nq() || ws.nv != model.nv() {
        return Err(Error::SizeMismatch {
            what: "IkWorkspace (built for another model): nq",
            expected: model.nq(),
            got: ws.nq,
        });
    }
    let joint = f.parent;
    let placement = f.placement;
    let sw = (
        sqrt(options.position_weight),
        match target {
            IkTarget::Pose(_) => sqrt(options.orientation_weight),
            IkTarget::Position(_) => 0.0,
        },
    );
    ws.dofs.clear();
    for &i in model.support(joint) {
        let j = &model.joints()[i];
        for k in 0..j.nv() {
            ws.dofs.push(j.idx_v + k);
        }
    }
    ws.columns.clear();
    ws.columns.resize(ws.dofs.len(), Vector6::zeros());
    ws.free.clear();
    ws.free.resize(ws.dofs.len(), true);

    ws.q.copy_from_slice(q0);
    if options.respect_limits {
        clamp_to_limits(model, &mut ws.q);
    }
    let mut rng = SplitMix64(options.restart_seed);
    let mut iterations = 0usize;
    let mut restarts = 0usize;
    let mut best: Option<Attempt> = None;
    let problem = Problem {
        joint,
        placement: &placement,
        target,
        sw,
        options,
    };
    loop {
        let a = descend(
            model,
            data,
            ws,
            &problem,
            options.max_iterations - iterations,
        );
        iterations += a.iterations;
        let better = best.as_ref().is_none_or(|b| a.energy < b.energy);
        if better {
            ws.q_best.copy_from_slice(&ws.q);
        }
        let status = a.status;
        if better {
            best = Some(a);
        }
        if status != IkStatus::Stalled
            || restarts >= options.max_restarts
            || iterations >= options.max_iterations
        {
            break;
        }
        restarts += 1;
        restart_configuration(model, ws, q0, &mut rng, options.respect_limits);
    }
    // `best` is set by the first attempt.
    let best = best.unwrap_or(Attempt {
        status: IkStatus::Stalled,
        iterations: 0,
        energy: Real::INFINITY,
        position_error: Real::INFINITY,
        orientation_error: Real::INFINITY,
    });
    core::mem::swap(&mut ws.q, &mut ws.q_best);
    support_placements_unchecked(model, data, &ws.q, joint);
    data.frame_placements[frame] = data.joint_placements[joint] * placement;
    // A stalled best attempt whose budget ran out in a later attempt is still "stalled".
    let status = best.status;
    Ok(IkResult {
        q: &ws.q,
        converged: status == IkStatus::Converged,
        status,
        residual: sqrt(2.0 * best.energy),
        position_error: best.position_error,
        orientation_error: best.orientation_error,
        iterations,
        restarts,
    })
}
