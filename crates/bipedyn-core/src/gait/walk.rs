//! The walking plan in joint space: torso trajectory shaped so that the full model's CoM follows the preview
//! control CoM, joint angles of all 11 joints by the closed-form leg IK, velocities and accelerations by C²
//! cubic splines, and joint-limit violations reported (never clipped).

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use super::com::TrigCom;
use super::plan::{fill_task_plan, TaskPlan, TaskWorkspace, WalkParams};
use super::spline::cubic_spline_derivatives_columns_into;
use crate::algorithm::ik::leg::{FixedSoleOrientation, LegBranch};
use crate::algorithm::ik::{LegIk, LegIkSolutions, LegSide, LegSolution};
use crate::data::Data;
use crate::error::{Error, Result};
use crate::math::{Matrix3, Real, Vector3};
use crate::model::biped11::{Biped11Params, JOINT_NAMES};
use crate::model::Model;
use crate::spatial::SE3;

/// Number of joints of biped11.
pub const NQ: usize = 11;
/// Bound on the torso-correction iterations per sample.
const MAX_COM_ITERATIONS: usize = 20;
/// Weights of the polynomial extrapolation `x(k) ≈ Σ_j w_j x(k − 1 − j)` through the last `d + 1` samples,
/// degree `d` = 0…7 (row d: binomial coefficients C(d + 1, j + 1) with alternating signs). The planner uses
/// degree 7 once eight samples of the walk exist and lower degrees before: the history starts as copies of the
/// nominal posture's offset, which differs from the first planned ones by up to a millimetre, and degree 7
/// amplifies such a step 255-fold (enough to send a small robot's torso out of its legs' reach).
const EXTRAPOLATE: [[Real; 8]; 8] = [
    [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0, -3.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.0, -6.0, 4.0, -1.0, 0.0, 0.0, 0.0, 0.0],
    [5.0, -10.0, 10.0, -5.0, 1.0, 0.0, 0.0, 0.0],
    [6.0, -15.0, 20.0, -15.0, 6.0, -1.0, 0.0, 0.0],
    [7.0, -21.0, 35.0, -35.0, 21.0, -7.0, 1.0, 0.0],
    [8.0, -28.0, 56.0, -70.0, 56.0, -28.0, 8.0, -1.0],
];
/// How closely the full model's CoM follows the preview-control CoM in the floor plane (m).
///
/// The torso positions (hence the joint angles) are determined only to this tolerance, and the spline's second
/// derivative amplifies it by about `4 / Δt²`: at 200 Hz the accelerations carry up to ≈ 6e-3 (rad or m)/s² of
/// it at 1e-8 m (the ZMP ≈ 0.3 mm, the joint torques ≈ 0.2 N·m, measured on the default 10-step walk against
/// the plan converged to 1e-13). At the 1e-10 m used here the band is a hundred times smaller (ZMP ≈ 2e-6 m,
/// torques ≈ 1e-3 N·m) for about 13 % more planning time. With the feature `f32`: 5e-8 m, about the `f32`
/// round-off of coordinates below half a metre (farther along a walk the loop may end on its iteration
/// budget at the round-off instead): looser values let the torque jitter grow (2e-6 m: 4 % of the peak
/// torque of the default human walk against the `f64` plan; 5e-8 m: 1.7 %).
pub const COM_TOLERANCE: Real = crate::math::by_precision(1e-10, 5e-8);

/// A joint outside its range somewhere along the plan.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LimitViolation {
    /// Joint name.
    pub joint: String,
    /// First sample time of the violation (s).
    pub start: Real,
    /// Last sample time of the violation (s).
    pub end: Real,
    /// The value furthest outside the range (rad).
    pub worst_value: Real,
    /// By how much it exceeds the range at worst (rad, > 0).
    pub by: Real,
    /// Lower limit (rad).
    pub min: Real,
    /// Upper limit (rad).
    pub max: Real,
}

/// The planned walk.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct WalkPlan {
    /// The task-space plan (footsteps, soles, ZMP reference, cart-table CoM, support polygons).
    pub task: TaskPlan,
    /// Torso (root) pose in the world for each sample.
    pub torso: Vec<SE3>,
    /// Torso origin velocity (world, m/s).
    pub torso_velocity: Vec<[Real; 3]>,
    /// Torso origin acceleration (world, m/s²).
    pub torso_acceleration: Vec<[Real; 3]>,
    /// Joint angles (rad), `q` order of biped11.
    pub q: Vec<[Real; NQ]>,
    /// Joint velocities (rad/s), from the C² spline through `q`.
    pub qd: Vec<[Real; NQ]>,
    /// Joint accelerations (rad/s²), from the same spline.
    pub qdd: Vec<[Real; NQ]>,
    /// CoM of the full model in the world.
    pub com: Vec<[Real; 3]>,
    /// Joint-limit violations, one entry per joint and contiguous interval.
    pub limit_violations: Vec<LimitViolation>,
    /// Largest distance between the full model's CoM and the cart-table CoM in the floor plane (m).
    pub com_tracking_error: Real,
}

fn pick(solutions: &LegIkSolutions, previous: &[Real; 5]) -> Option<LegSolution> {
    let dist = |s: &LegSolution| {
        s.q.iter()
            .zip(previous)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<Real>()
    };
    let best_in = solutions
        .iter()
        .filter(|s| s.within_limits)
        .min_by(|a, b| dist(a).total_cmp(&dist(b)));
    best_in
        .or_else(|| solutions.iter().min_by(|a, b| dist(a).total_cmp(&dist(b))))
        .copied()
}

/// A lower bound on the squared distance from `prev` of the three other solutions of [`LegIk::solve`]
/// when `s` is one of them: the other knee branch has the knee angle negated, the other hip roll branch the
/// hip roll turned by π (up to clamping at the limits by rounding-size amounts).
fn other_branches_bound(s: &LegSolution, prev: &[Real; 5]) -> Real {
    use crate::math::consts::PI;
    let knee = (s.q[2] + prev[2]) * (s.q[2] + prev[2]);
    let d0 = s.q[0] - prev[0];
    let roll = ((d0 + PI) * (d0 + PI)).min((d0 - PI) * (d0 - PI));
    knee.min(roll)
}

/// Where both legs must reach at one sample: the torso pose and the sole poses (world), the joint angles of
/// the sample before and the time (for error messages).
struct LegTargets<'a> {
    torso: &'a SE3,
    soles: [&'a SE3; 2],
    q_prev: &'a [Real; NQ],
    time: Real,
}

/// Solves both legs for the sole poses of `at`, continuing from `at.q_prev`. `branches` holds the
/// [`LegIk::solve`] branch each leg followed last (`usize::MAX` if unknown): with a sole orientation that
/// fixes the foot (`!pitched`) only that branch is computed when it is provably the one [`pick`] would choose
/// (within limits and nearer `q_prev` than half the bound on the others), else all.
fn solve_legs(
    legs: &[LegIk; 2],
    at: &LegTargets<'_>,
    pitched: bool,
    branches: &mut [usize; 2],
) -> Result<[Real; NQ]> {
    let mut q = [0.0; NQ];
    let inv = at.torso.inverse();
    let time = at.time;
    let unreachable = |e: Error| Error::Unreachable {
        reason: format!("at t = {time:.3} s: {e}"),
    };
    for (k, (leg, sole)) in legs.iter().zip(at.soles).enumerate() {
        let target = inv * *sole;
        let first = 1 + 5 * k;
        let prev: [Real; 5] = core::array::from_fn(|i| at.q_prev[first + i]);
        if !pitched && branches[k] < 4 {
            let s = leg
                .solve_branch(0.0, &target, branches[k])
                .map_err(unreachable)?;
            let d: Real = s.q.iter().zip(&prev).map(|(a, b)| (a - b) * (a - b)).sum();
            if s.within_limits && d < 0.5 * other_branches_bound(&s, &prev) {
                q[first..first + 5].copy_from_slice(&s.q);
                continue;
            }
        }
        let solutions = if pitched {
            leg.solve_normal(
                0.0,
                &target.translation,
                &target.rotation.column(2).into_owned(),
            )
        } else {
            leg.solve(0.0, &target)
        }
        .map_err(unreachable)?;
        let s = pick(&solutions, &prev).ok_or_else(|| Error::Unreachable {
            reason: format!(
                "at t = {time:.3} s: no IK solution for the {} leg",
                ["left", "right"][k]
            ),
        })?;
        branches[k] = solutions
            .iter()
            .position(|x| *x == s)
            .filter(|_| !pitched)
            .unwrap_or(usize::MAX);
        q[first..first + 5].copy_from_slice(&s.q);
    }
    Ok(q)
}

/// The torso correction's quasi-Newton loop: from the torso position `p`, steps `p += jac⁻¹ e` on the
/// floor-plane CoM error `e = target − com(p)` until `|e| <` [`COM_TOLERANCE`] (at most
/// [`MAX_COM_ITERATIONS`] evaluations), keeping `jac` current by Broyden's update. `com_at(p)` gives the full
/// model's CoM (world) with the torso at `p`, or `None` to abandon (then so does this). Returns the final
/// torso position and CoM.
fn broyden(
    jac: &mut [[Real; 2]; 2],
    target: [Real; 2],
    mut p: Vector3,
    mut com_at: impl FnMut(&Vector3) -> Result<Option<Vector3>>,
) -> Result<Option<(Vector3, Vector3)>> {
    let mut iterations = 0;
    let mut last: Option<([Real; 2], [Real; 2])> = None;
    loop {
        let Some(com) = com_at(&p)? else {
            return Ok(None);
        };
        let e = [target[0] - com.x, target[1] - com.y];
        iterations += 1;
        // Broyden's rank-one update from the last step: jac += (Δc − jac Δp) Δpᵀ / |Δp|², skipped for
        // steps so small that Δc is mostly rounding (|Δp| ≤ 1e-9 m; 1e-6 m in f32).
        if let Some((dp, e_before)) = last {
            let dc = [e_before[0] - e[0], e_before[1] - e[1]];
            let n2 = dp[0] * dp[0] + dp[1] * dp[1];
            if n2 > crate::math::by_precision(1e-18, 1e-12) {
                for r in 0..2 {
                    let res = dc[r] - (jac[r][0] * dp[0] + jac[r][1] * dp[1]);
                    jac[r][0] += res * dp[0] / n2;
                    jac[r][1] += res * dp[1] / n2;
                }
            }
        }
        if crate::math::sqrt(e[0] * e[0] + e[1] * e[1]) < COM_TOLERANCE
            || iterations == MAX_COM_ITERATIONS
        {
            return Ok(Some((p, com)));
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        let dp = [
            (jac[1][1] * e[0] - jac[0][1] * e[1]) / det,
            (jac[0][0] * e[1] - jac[1][0] * e[0]) / det,
        ];
        p.x += dp[0];
        p.y += dp[1];
        last = Some((dp, e));
    }
}

/// One sample of the torso correction: the torso orientation, the sole poses (world), the joint angles of
/// the sample before, the CoM target in the floor plane and the first guess of the torso position.
struct CorrectionSample<'a> {
    rot: &'a Matrix3,
    soles: [&'a SE3; 2],
    q_prev: &'a [Real; NQ],
    target: [Real; 2],
    p0: Vector3,
}

/// The fast route of the torso correction, for flat soles and a torso of constant orientation: each
/// iteration solves the two legs only up to the sines and cosines of their joint angles on the branches
/// they followed at the last sample ([`LegIk::branch_at`]: no arc tangent) and takes the CoM from those
/// ([`TrigCom`]: no trigonometry, no frame placements); the angles themselves are computed once, at the
/// converged torso position ([`LegIk::branch_solution`]). The result is that of the reference route
/// ([`solve_legs`] and [`center_of_mass`](crate::center_of_mass) at every iteration) to rounding, provided
/// the reference would keep the same branches: the final solutions are checked exactly as [`solve_legs`]
/// checks a followed branch (within limits, provably the nearest to the last sample), and an angle clamped
/// onto a limit (whose sine and cosine then differ from those the CoM used) is refused too; on any refusal
/// or error the caller redoes the sample by the reference route.
struct FastRoute<'m> {
    fixed: [FixedSoleOrientation; 2],
    com: &'m mut TrigCom,
    lower: [Real; NQ],
    upper: [Real; NQ],
    /// The two legs at the last evaluation (workspace).
    solved: [LegBranch; 2],
}

impl<'m> FastRoute<'m> {
    /// The fast route for the soles of `task` under a torso of orientation `rot`, if it applies: flat soles
    /// (the task plan's) and a torso of constant orientation give every leg target the same orientation;
    /// only the positions change. `limits` are the joint limits (none: the route does not apply).
    fn prepare(
        legs: &[LegIk; 2],
        com: &'m mut TrigCom,
        limits: Option<([Real; NQ], [Real; NQ])>,
        task: &TaskPlan,
        rot: &Matrix3,
    ) -> Result<Option<Self>> {
        let flat_soles = task
            .left_sole
            .iter()
            .chain(&task.right_sole)
            .all(|s| s.rotation == Matrix3::identity());
        let Some((lower, upper)) = limits.filter(|_| flat_soles) else {
            return Ok(None);
        };
        let tr = rot.transpose();
        let fixed = [
            legs[0].fix_sole_orientation(0.0, &tr)?,
            legs[1].fix_sole_orientation(0.0, &tr)?,
        ];
        Ok(Some(FastRoute {
            fixed,
            solved: [LegBranch::new(); 2],
            com,
            lower,
            upper,
        }))
    }

    /// One sample's correction from `at.p0` on the followed `branches`, or `None` (see the type docs).
    fn correct(
        &mut self,
        legs: &[LegIk; 2],
        at: &CorrectionSample<'_>,
        branches: [usize; 2],
        jac: &mut [[Real; 2]; 2],
    ) -> Option<(Vector3, [Real; NQ], Vector3)> {
        let (lower, upper) = (&self.lower, &self.upper);
        let (rot, soles, q_prev) = (at.rot, &at.soles, at.q_prev);
        let rot_t = rot.transpose();
        let mut sin = [0.0; NQ];
        let mut cos = [1.0; NQ];
        let (fixed, trig_com, solved) = (&self.fixed, &mut *self.com, &mut self.solved);
        let mut complete = false;
        let (p, com) = broyden(jac, at.target, at.p0, |p| {
            complete = false;
            for k in 0..2 {
                // The sole position in the torso frame: Rᵀ (s − p).
                let pos = rot_t * (soles[k].translation - p);
                let b = &mut solved[k];
                if legs[k].branch_at(&fixed[k], &pos, branches[k], b).is_err() {
                    return Ok(None);
                }
                sin[1 + 5 * k..6 + 5 * k].copy_from_slice(&b.sin);
                cos[1 + 5 * k..6 + 5 * k].copy_from_slice(&b.cos);
            }
            complete = true;
            let c = trig_com.com(&sin, &cos)?;
            Ok(Some(SE3::new(*rot, *p).act_point(&c)))
        })
        .ok()??;
        if !complete {
            return None;
        }
        let solved = &self.solved;
        let mut q = [0.0; NQ];
        for k in 0..2 {
            let s = legs[k].branch_solution(&fixed[k], &solved[k]).ok()?;
            let first = 1 + 5 * k;
            let prev: [Real; 5] = core::array::from_fn(|i| q_prev[first + i]);
            let d: Real = s.q.iter().zip(&prev).map(|(a, b)| (a - b) * (a - b)).sum();
            let on_limit = (0..5).any(|i| s.q[i] == lower[first + i] || s.q[i] == upper[first + i]);
            if !s.within_limits || on_limit || d >= 0.5 * other_branches_bound(&s, &prev) {
                return None;
            }
            q[first..first + 5].copy_from_slice(&s.q);
        }
        Some((p, q, com))
    }
}

/// The warm start of sample `i`'s torso correction: the CoM-to-torso offset extrapolated through the last
/// eight samples' (`offsets`, newest first; degree 7). At 200 Hz this lands within COM_TOLERANCE at 63 % of
/// the samples of the default 10-step walk, and one Newton step from there at nearly all the others: 1.42 CoM
/// evaluations per sample on average, against 1.50 for degree 5, 1.46 for degree 6, 1.55 for degree 8 (more
/// amplified noise) and 1.83 for the quartic (the offsets of the swing's sextic lift are not smooth enough for
/// it). Degree min(i, 8) − 1 through the samples planned so far (sample 0: the nominal offset).
fn warm_start(offsets: &[[Real; 2]; 8], i: usize) -> [Real; 2] {
    let weights = &EXTRAPOLATE[i.clamp(1, 8) - 1];
    core::array::from_fn(|k| {
        weights
            .iter()
            .zip(offsets)
            .map(|(c, o)| c * o[k])
            .sum::<Real>()
    })
}

/// Plans a walk of biped11 with parameters `biped` (see [`plan_task_space`](super::plan::plan_task_space) for
/// the task-space part and the module docs for the rest). The torso keeps the pelvis height and the torso
/// pitch of `params`; its horizontal position is corrected at each sample (quasi-Newton iterations with a
/// Broyden-updated 2×2 Jacobian, at most 20, to [`COM_TOLERANCE`]) so that the full model's CoM lies on the
/// preview-control CoM. A one-shot convenience: [`GaitPlanner::plan_walk`](super::GaitPlanner::plan_walk)
/// plans into reused storage.
pub fn plan_walk(biped: &Biped11Params, params: &WalkParams) -> Result<WalkPlan> {
    let mut out = WalkPlan::default();
    WalkModel::new(biped)?.plan(biped, params, true, &mut out)?;
    Ok(out)
}

/// The most samples a planned walk may have (`WalkParams::duration() × sample_rate`): a plan keeps about
/// 1.2 kB per sample (kinematics and dynamics), so this bounds one plan to about 1.2 GB; more is
/// [`Error::InvalidParameter`] before anything is allocated.
pub const MAX_WALK_SAMPLES: usize = 1_000_000;

/// The built biped11 and what the joint-space planner derives from it once (the leg IK, the CoM by sines
/// and cosines, the joint limits), with the reusable memory of the planner besides its result.
pub(crate) struct WalkModel {
    /// The fixed-base biped11.
    pub(crate) model: Model,
    /// Its data (shared with the dynamics replay).
    pub(crate) data: Data,
    legs: [LegIk; 2],
    trig_com: TrigCom,
    /// Joint limits as arrays, if the model has the `NQ` joints of biped11.
    limits: Option<([Real; NQ], [Real; NQ])>,
    /// Torso positions, for their spline (workspace).
    position: Vec<[Real; 3]>,
    task: TaskWorkspace,
}

/// The nominal posture of a walk: standing upright with the feet at their initial places.
struct Nominal {
    /// Torso orientation (pitched by `WalkParams::torso_pitch`).
    rot: Matrix3,
    pitched: bool,
    torso: SE3,
    feet: [SE3; 2],
    q: [Real; NQ],
    /// The full model's CoM (world).
    com: Vector3,
}

impl WalkModel {
    /// Builds biped11 from `biped` and prepares its leg IK and CoM.
    pub(crate) fn new(biped: &Biped11Params) -> Result<Self> {
        let model = biped.build()?;
        let data = Data::new(&model);
        let legs = [
            LegIk::new(&model, LegSide::Left)?,
            LegIk::new(&model, LegSide::Right)?,
        ];
        let trig_com = TrigCom::new(&model)?;
        let limits = match (
            model.lower_limits().try_into(),
            model.upper_limits().try_into(),
        ) {
            (Ok(lo), Ok(hi)) => Some((lo, hi)),
            _ => None,
        };
        Ok(Self {
            model,
            data,
            legs,
            trig_com,
            limits,
            position: Vec::new(),
            task: TaskWorkspace::default(),
        })
    }

    /// The full model's CoM (world) with the torso at `torso` and the legs solved for `soles`.
    fn com_at(
        &mut self,
        at: &LegTargets<'_>,
        pitched: bool,
        branches: &mut [usize; 2],
    ) -> Result<([Real; NQ], Vector3)> {
        let q = solve_legs(&self.legs, at, pitched, branches)?;
        let c = crate::center_of_mass(&self.model, &mut self.data, &q)?;
        Ok((q, at.torso.act_point(&c)))
    }

    /// The nominal posture for `params` (its CoM height is the cart-table model's).
    fn nominal(&mut self, biped: &Biped11Params, params: &WalkParams) -> Result<Nominal> {
        let rot = SE3::rot_y(params.torso_pitch).rotation;
        let pitched = params.torso_pitch != 0.0;
        let torso = SE3::new(rot, Vector3::new(0.0, 0.0, params.pelvis_height));
        let feet = [
            SE3::from_translation(Vector3::new(0.0, biped.l2, 0.0)),
            SE3::from_translation(Vector3::new(0.0, -biped.l7, 0.0)),
        ];
        let at = LegTargets {
            torso: &torso,
            soles: [&feet[0], &feet[1]],
            q_prev: &[0.0; NQ],
            time: 0.0,
        };
        let (q, com) = self.com_at(&at, pitched, &mut [usize::MAX; 2])?;
        Ok(Nominal {
            rot,
            pitched,
            torso,
            feet,
            q,
            com,
        })
    }

    /// How the CoM moves per unit of torso motion with the feet held (2×2, `jac[r][c] = ∂com_r/∂p_c`; about
    /// the share of the mass above the ankles on the diagonal), by central differences at the nominal
    /// posture. The planner then keeps it current by Broyden's update from every correction step: it varies
    /// by a few per cent along a walk, and the updated matrix makes the Newton-like step `p += jac⁻¹ e`
    /// converge in one step almost always.
    fn initial_jacobian(&mut self, biped: &Biped11Params, n0: &Nominal) -> Result<[[Real; 2]; 2]> {
        let mut jac = [[0.0; 2]; 2];
        for k in 0..2 {
            let mut com_at = |delta: Real| -> Result<Vector3> {
                let mut tp = n0.torso;
                tp.translation[k] += delta;
                let at = LegTargets {
                    torso: &tp,
                    soles: [&n0.feet[0], &n0.feet[1]],
                    q_prev: &n0.q,
                    time: 0.0,
                };
                Ok(self.com_at(&at, n0.pitched, &mut [usize::MAX; 2])?.1)
            };
            let step = 1e-4 * (biped.l4 + biped.l5);
            let (plus, minus) = (com_at(step)?, com_at(-step)?);
            for r in 0..2 {
                jac[r][k] = (plus[r] - minus[r]) / (2.0 * step);
            }
        }
        Ok(jac)
    }

    /// [`plan_walk`] into `out`, reusing the storage of its vectors (every field is overwritten; on error the
    /// contents are unspecified), by the fast route of the torso correction where it applies (`fast_route`)
    /// or by the reference route at every sample (for the tests that check the two against each other).
    pub(crate) fn plan(
        &mut self,
        biped: &Biped11Params,
        params: &WalkParams,
        fast_route: bool,
        out: &mut WalkPlan,
    ) -> Result<()> {
        params.validate(biped)?;
        let samples = params.duration() * params.sample_rate;
        if samples > MAX_WALK_SAMPLES as Real {
            return Err(Error::TooLarge {
                what: "WalkParams.sample_rate × duration: gait samples",
                // `samples` is finite and positive (validated parameters); saturates beyond usize.
                requested: samples as usize,
                limit: MAX_WALK_SAMPLES,
                hint: "MAX_WALK_SAMPLES (about 1.2 kB each with the dynamics, and as much again in Python): \
                       plan fewer steps or sample less often",
            });
        }
        let n0 = self.nominal(biped, params)?;
        fill_task_plan(biped, params, n0.com.z, &mut out.task, &mut self.task)?;
        let mut jac = self.initial_jacobian(biped, &n0)?;
        self.correct_torso(params, &n0, fast_route, &mut jac, out)?;

        // Velocities and accelerations from C² cubic splines, per joint and per torso coordinate.
        let dt = out.task.dt;
        cubic_spline_derivatives_columns_into(&out.q, dt, &mut out.qd, &mut out.qdd)?;
        self.position.clear();
        self.position
            .extend(out.torso.iter().map(|t| <[Real; 3]>::from(t.translation)));
        cubic_spline_derivatives_columns_into(
            &self.position,
            dt,
            &mut out.torso_velocity,
            &mut out.torso_acceleration,
        )?;
        limit_violations_into(
            &self.model,
            &out.task.time,
            &out.q,
            &mut out.limit_violations,
        );
        Ok(())
    }

    /// The torso trajectory, the joint angles and the full model's CoM of every sample of `out.task`: the
    /// torso position corrected so that the CoM lies on the preview-control CoM (see [`plan_walk`]), from
    /// the Jacobian estimate `jac`.
    fn correct_torso(
        &mut self,
        params: &WalkParams,
        n0: &Nominal,
        fast_route: bool,
        jac: &mut [[Real; 2]; 2],
        out: &mut WalkPlan,
    ) -> Result<()> {
        let task = &out.task;
        let n = task.time.len();
        let (torso, qs, coms) = (&mut out.torso, &mut out.q, &mut out.com);
        torso.clear();
        torso.reserve(n);
        qs.clear();
        qs.reserve(n);
        coms.clear();
        coms.reserve(n);
        let (rot, pitched, h) = (n0.rot, n0.pitched, params.pelvis_height);
        let mut q_prev = n0.q;
        // CoM-to-torso offsets of the last eight samples (floor plane), newest first.
        let mut offsets = [[n0.com.x, n0.com.y]; 8];
        let mut worst_track: Real = 0.0;
        let mut branches = [usize::MAX; 2];
        let mut fast = if fast_route && !pitched {
            FastRoute::prepare(&self.legs, &mut self.trig_com, self.limits, task, &rot)?
        } else {
            None
        };
        let (legs, model, data) = (&self.legs, &self.model, &mut self.data);
        for i in 0..n {
            if params.interrupt.is_raised() {
                return Err(Error::Interrupted {
                    during: "gait planning",
                });
            }
            let target = task.com[i];
            let guess = warm_start(&offsets, i);
            let sample = CorrectionSample {
                rot: &rot,
                soles: [&task.left_sole[i], &task.right_sole[i]],
                q_prev: &q_prev,
                target: [target[0], target[1]],
                p0: Vector3::new(target[0] - guess[0], target[1] - guess[1], h),
            };
            let jac_before = *jac;
            let fast_result = match &mut fast {
                Some(route) if branches[0] < 4 && branches[1] < 4 => {
                    route.correct(legs, &sample, branches, jac)
                }
                _ => None,
            };
            let (p, q, com) = match fast_result {
                Some(r) => r,
                None => {
                    // The reference route, from the same state.
                    *jac = jac_before;
                    let mut q = q_prev;
                    let (p, com) = broyden(jac, sample.target, sample.p0, |p| {
                        let t = SE3::new(rot, *p);
                        let at = LegTargets {
                            torso: &t,
                            soles: sample.soles,
                            q_prev: &q_prev,
                            time: task.time[i],
                        };
                        q = solve_legs(legs, &at, pitched, &mut branches)?;
                        Ok(Some(t.act_point(&crate::center_of_mass(model, data, &q)?)))
                    })?
                    .ok_or(Error::NotConverged {
                        iterations: 0,
                        residual: Real::NAN,
                        stopped_by: "no sample of the walk to start from",
                    })?;
                    (p, q, com)
                }
            };
            let t = SE3::new(rot, p);
            let (ex, ey) = (sample.target[0] - com.x, sample.target[1] - com.y);
            worst_track = worst_track.max(crate::math::sqrt(ex * ex + ey * ey));
            // The offset at the exact solution p* rather than at p (they differ by (J − I) J⁻¹ e, up to about
            // the tolerance, which the extrapolation would amplify a hundredfold):
            // o(p*) = target − p* ≈ o(p) + e − J⁻¹ e.
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            let step = [
                (jac[1][1] * ex - jac[0][1] * ey) / det,
                (jac[0][0] * ey - jac[1][0] * ex) / det,
            ];
            offsets.rotate_right(1);
            offsets[0] = [
                com.x - t.translation.x + ex - step[0],
                com.y - t.translation.y + ey - step[1],
            ];
            torso.push(t);
            qs.push(q);
            coms.push([com.x, com.y, com.z]);
            q_prev = q;
        }
        out.com_tracking_error = worst_track;
        Ok(())
    }
}

/// Every interval where a joint is outside its range, with the worst excess.
pub fn limit_violations(model: &Model, time: &[Real], q: &[[Real; NQ]]) -> Vec<LimitViolation> {
    let mut out = Vec::new();
    limit_violations_into(model, time, q, &mut out);
    out
}

/// [`limit_violations`] into `out` (cleared first).
fn limit_violations_into(
    model: &Model,
    time: &[Real],
    q: &[[Real; NQ]],
    out: &mut Vec<LimitViolation>,
) {
    out.clear();
    for j in 0..NQ.min(model.nq()) {
        let (lo, hi) = (model.lower_limits()[j], model.upper_limits()[j]);
        let mut open: Option<LimitViolation> = None;
        for (i, qi) in q.iter().enumerate() {
            let x = qi[j];
            let by = if x < lo {
                lo - x
            } else if x > hi {
                x - hi
            } else {
                0.0
            };
            if by > 0.0 {
                let v = open.get_or_insert(LimitViolation {
                    joint: String::from(JOINT_NAMES[j]),
                    start: time[i],
                    end: time[i],
                    worst_value: x,
                    by,
                    min: lo,
                    max: hi,
                });
                v.end = time[i];
                if by > v.by {
                    v.by = by;
                    v.worst_value = x;
                }
            } else if let Some(v) = open.take() {
                out.push(v);
            }
        }
        if let Some(v) = open.take() {
            out.push(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_leg_ik_branch_equals_that_solution_of_the_full_solve() {
        let biped = Biped11Params::default();
        let model = biped.build().unwrap();
        for side in [LegSide::Left, LegSide::Right] {
            let leg = LegIk::new(&model, side).unwrap();
            let mut checked = 0;
            for k in 0..40 {
                let x = k as Real;
                let q = [
                    0.2 * crate::math::sin(x),
                    -0.4 + 0.3 * crate::math::cos(1.3 * x),
                    0.3 + 0.5 * crate::math::sin(0.7 * x).abs(),
                    -0.2 + 0.2 * crate::math::cos(2.1 * x),
                    0.15 * crate::math::sin(1.7 * x),
                ];
                let target = leg.forward(0.0, &q);
                let all = leg.solve(0.0, &target).unwrap();
                for (b, s) in all.iter().enumerate() {
                    assert_eq!(
                        leg.solve_branch(0.0, &target, b).unwrap(),
                        *s,
                        "{side:?} {k} branch {b}"
                    );
                    checked += 1;
                }
            }
            assert_eq!(checked, 160);
            assert!(leg.solve_branch(0.0, &SE3::identity(), 4).is_err());
            let fixed = leg.fix_sole_orientation(0.0, &Matrix3::identity()).unwrap();
            let mut b = LegBranch::new();
            assert!(leg.branch_at(&fixed, &Vector3::zeros(), 4, &mut b).is_err());
            assert!(leg
                .branch_at(&fixed, &Vector3::new(Real::NAN, 0.0, -0.7), 0, &mut b)
                .is_err());
        }
    }

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn leg_branch_by_sines_and_cosines_equals_the_branch_solve() {
        // Flat soles under a torso of constant orientation (upright, and pitched about y with the hip roll at
        // zero, where the full pose is reachable): the prepared route equals solve_branch to rounding, and its
        // sines and cosines are those of its angles.
        let model = Biped11Params::default().build().unwrap();
        for side in [LegSide::Left, LegSide::Right] {
            let leg = LegIk::new(&model, side).unwrap();
            for pitch in [0.0, 0.2] {
                let rot = SE3::rot_y(pitch).rotation.transpose();
                let fixed = leg.fix_sole_orientation(0.0, &rot).unwrap();
                let mut b = LegBranch::new();
                let mut compared = 0;
                for k in 0..30 {
                    let x = k as Real;
                    let roll = if pitch == 0.0 {
                        0.1 * crate::math::sin(x)
                    } else {
                        0.0
                    };
                    let q = [
                        roll,
                        -0.3 + 0.2 * crate::math::cos(1.3 * x),
                        0.4 + 0.4 * crate::math::sin(0.7 * x).abs(),
                        0.0,
                        -roll,
                    ];
                    // The ankle pitch that keeps the sole at the fixed orientation.
                    let mut q = q;
                    q[3] = -(q[1] + q[2]) - pitch * leg_sign(&leg);
                    let target = leg.forward(0.0, &q);
                    if (target.rotation - rot).abs().max() > 1e-12 {
                        continue;
                    }
                    for branch in 0..4 {
                        let Ok(reference) = leg.solve_branch(0.0, &target, branch) else {
                            continue;
                        };
                        leg.branch_at(&fixed, &target.translation, branch, &mut b)
                            .unwrap();
                        let s = leg.branch_solution(&fixed, &b).unwrap();
                        for i in 0..5 {
                            assert!(
                                (s.q[i] - reference.q[i]).abs() < 1e-13,
                                "{side:?} {k} {branch} {i}"
                            );
                            let (sn, cs) = crate::math::sin_cos(s.q[i]);
                            assert!((sn - b.sin[i]).abs() < 1e-14 && (cs - b.cos[i]).abs() < 1e-14);
                        }
                        assert_eq!(s.within_limits, reference.within_limits);
                        compared += 1;
                    }
                }
                assert!(compared >= 60, "{side:?} pitch {pitch}: {compared}");
            }
        }
    }

    /// +1 if the leg's pitch joints turn about +y of the torso.
    fn leg_sign(leg: &LegIk) -> Real {
        let up = leg.forward(0.0, &[0.0, 0.0, 0.0, 0.1, 0.0]).rotation;
        // A positive ankle pitch tilts the sole normal forward (+x) for +y.
        if up[(0, 2)] > 0.0 {
            1.0
        } else {
            -1.0
        }
    }

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn the_fast_torso_correction_plans_the_same_walk_as_the_reference_route() {
        let biped = Biped11Params::default();
        let model = biped.build().unwrap();
        let mut data = Data::new(&model);
        let params = WalkParams {
            steps: 10,
            ..WalkParams::for_biped(&biped)
        };
        let fast = plan_walk(&biped, &params).unwrap();
        let mut reference = WalkPlan::default();
        WalkModel::new(&biped)
            .unwrap()
            .plan(&biped, &params, false, &mut reference)
            .unwrap();
        assert_eq!(fast.task, reference.task);
        assert_eq!(fast.q.len(), reference.q.len());
        let mut worst_q: Real = 0.0;
        for i in 0..fast.q.len() {
            for j in 0..NQ {
                worst_q = worst_q.max((fast.q[i][j] - reference.q[i][j]).abs());
            }
            // The CoM of the planned angles by the model's forward kinematics (an independent route) is the
            // reported one and lies on the preview-control CoM to the tolerance.
            let c = fast.torso[i]
                .act_point(&crate::center_of_mass(&model, &mut data, &fast.q[i]).unwrap());
            let reported = Vector3::from(fast.com[i]);
            assert!(
                (c - reported).norm() < 1e-12,
                "sample {i}: {c} vs {reported}"
            );
            let target = fast.task.com[i];
            let e = ((c.x - target[0]).powi(2) + (c.y - target[1]).powi(2)).sqrt();
            assert!(
                e < COM_TOLERANCE * 1.01,
                "sample {i}: CoM {e:e} from the target"
            );
        }
        // The torso (hence the angles) is determined to COM_TOLERANCE only: the two routes round differently
        // and may stop at different iterations, a few 1e-10 rad apart at most.
        assert!(worst_q < 1e-9, "joint angles differ by {worst_q:e} rad");
        assert!(
            fast.com_tracking_error < COM_TOLERANCE && reference.com_tracking_error < COM_TOLERANCE
        );
        assert_eq!(fast.limit_violations, reference.limit_violations);
    }
}
