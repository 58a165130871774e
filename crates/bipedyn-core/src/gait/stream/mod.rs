//! The streaming gait planner: the walk of biped11 one tick at a time, the next steps planned while walking
//! ([`StreamingPlanner`]).
//!
//! # Method
//! The batch planner ([`GaitPlanner`](super::GaitPlanner)) plans a whole walk at once: the footsteps, the ZMP
//! reference, the cart-table CoM by ZMP preview control (S. Kajita et al., "Biped walking pattern generation
//! by using preview control of zero-moment point", *Proc. IEEE ICRA* 2003, pp. 1620–1626; see
//! [`preview`](super::preview)), the torso placed at every sample so that the full model's CoM follows the
//! cart-table CoM (leg IK in closed form, Broyden iterations), and the joint velocities and accelerations by a
//! C² natural cubic spline through all the samples. The streaming planner runs the same stages as a pipeline,
//! each one sample per tick, each stage a fixed number of samples ahead of the one it feeds:
//!
//! 1. **Timeline** (task space), `N + W + 2` samples ahead of the output: the support phase, the sole
//!    positions and the ZMP reference of the batch planner's timeline (quiet standing, the weight shift onto
//!    the left foot, swings alternating from the right foot, the closing swing that brings the feet side by
//!    side, the shift back between the ankles, standing), with each swing's footprint taken from a queue
//!    when the swing begins ([`StreamingPlanner::push_step`]). An empty queue at the start of a swing, or a
//!    [`StreamingPlanner::stop`] request once the queue is walked, makes that swing the closing one.
//! 2. **Preview control**, `W + 2` samples ahead: the controller of the batch planner (the same
//!    [`PreviewController`]: the same gains for the same sampling time, CoM height and options) run forward
//!    one sample per tick, `u(k) = −G_i Σ e − G_x x(k) − Σ_{j=1}^{N} G_p(j) p_ref(k + j)`, the preview
//!    sum taken directly over a ring buffer of the ZMP reference (`N` = horizon / Δt multiply-adds per axis;
//!    the batch planner's backward recursion needs the reference's end).
//! 3. **Torso correction** of that sample: the batch planner's own per-sample routine (fast route by the
//!    sines and cosines of the leg IK, the reference route by [`LegIk::solve`](crate::algorithm::ik::LegIk)
//!    and [`center_of_mass`](crate::center_of_mass) as fallback), at most
//!    [`MAX_COM_ITERATIONS`] CoM evaluations by each route.
//! 4. **Online spline**: the joint velocities and accelerations (and those of the torso) are the batch
//!    planner's natural cubic spline, computed locally. The spline's knot accelerations solve
//!    `M_{i−1} + 4 M_i + M_{i+1} = r_i = 6 (y_{i+1} − 2 y_i + y_{i−1}) / Δt²`; on an unbounded sequence the
//!    inverse of that tridiagonal Toeplitz matrix has the entries `λ^{|i−j|} / (2√3)`, `λ = √3 − 2 ≈ −0.268`,
//!    so `M_i = Σ_{|d| ≤ W} w_d r_{i+d}` with `w_d ∝ λ^{|d|}` truncated to `W` samples each side (a FIR
//!    filter; the weights are scaled so that they sum to 1/6 exactly, which keeps cubics exact), then
//!    `q̇_i = (y_{i+1} − y_i)/Δt − Δt (2 M_i + M_{i+1}) / 6` and `q̈_i = M_i` as in the batch spline. The
//!    truncation error is of the order of `|λ|^{W+1}` times the variation of `r` over the window
//!    (`|λ|^{13} ≈ 4e-8` for the default `W = 12`): the output waits `W + 2` samples for it.
//!
//! The output therefore lags the timeline by `N + W + 2` samples ([`StreamingPlanner::lookahead`], 1.67 s
//! at 200 Hz with the 1.6 s preview horizon): a step must be queued before the timeline reaches the start
//! of its swing, that long before the robot begins it. That is the preview controller's horizon, not a
//! choice of this module: the CoM must start moving towards a step 1.6 s before it.
//!
//! # Agreement with the batch planner
//! Given the footsteps of a batch plan (and a stop request), the stream reproduces its samples: the same
//! times and support phases, the same soles and ZMP reference (bit for bit: the same formulas in the same
//! order), the cart-table CoM to rounding (the same controller and the same `N`-sample horizon — the batch
//! planner too previews only `N` samples — the sum taken directly instead of by the backward recursion), hence the joint angles to the torso correction's tolerance
//! ([`COM_TOLERANCE`](super::walk::COM_TOLERANCE)); the velocities and accelerations differ by the spline's
//! truncation and by its end conditions (the batch spline's natural ends against the stream's data held
//! constant before the first sample; the walk stands still there). Measured on the default walks
//! ([`WalkParams::for_biped`], 6 steps, 200 Hz) of the human-scale biped and of
//! [`Biped11Params::servo_robot`] (test `streamed_walks_agree_with_the_batch_plans`, 2134 and 1521
//! samples): times, support phases, soles and ZMP reference identical; joint angles within 3.4e-10 and
//! 2.1e-9 rad, the torso within 2.1e-10 m; velocities within 1.0e-7 and 4.0e-7 rad/s, accelerations within
//! 9.9e-5 and 4.5e-4 rad/s² — the torso correction's tolerance (the angles are determined to a few 1e-10
//! rad, and the spline's `6/Δt²` amplifies that) rather than the truncation, which the test
//! `the_online_spline_is_the_batch_spline_of_the_streamed_angles` isolates: 9e-6 rad/s² on accelerations of
//! up to 92 rad/s² for `W = 12` (7.6e-2 for `W = 4`). Over the batch plan's last 10 samples, its natural end
//! condition (`q̈ = 0` at the last sample while the joints still settle) makes up to 4.9e-6 rad/s and
//! 3.4e-3 rad/s². The tests check [`AGREEMENT`] (ten times it over the last 10 samples).
//! When steps are pushed while walking, the timeline needs each footprint only when its swing begins: steps
//! queued one at a time, each as soon as the queue is empty, give the walk of the same steps queued up
//! front, bit for bit (test `steps_pushed_one_at_a_time_while_walking_give_the_same_walk`). The preview
//! sees a step once its swing has begun in the timeline, [`StreamingPlanner::lookahead`] before the output
//! reaches it; a step queued later than that finds the walk closed (the queue ran dry, the walk stops).
//!
//! # Cost
//! Built once ([`StreamingPlanner::new`]: the model, the leg IK, the preview gains, the ring buffers, the
//! footstep queue), then [`StreamingPlanner::next`] allocates nothing (a test counts the allocations over a
//! long stream), never panics and does bounded work: one timeline sample, `2N` multiply-adds of the
//! preview, one torso correction (at most `2 ×` [`MAX_COM_ITERATIONS`] CoM evaluations: the counts are
//! kept in [`StreamStats`]), `14 (2W + 1)` multiply-adds of the spline. The first call primes the pipeline
//! (`N + W + 2` samples: about as much work as that many ticks). Measured while walking (callgrind,
//! `benches/icount/run.sh`, ops `stream` and `stream_human`, 23 Dec 2026): 10,400 instructions per tick
//! for the servo robot and 9,800 for the human-scale biped at 200 Hz (`N` = 320, `W` = 12), of which the
//! torso correction (leg IK and CoM by sines and cosines, 1.5 CoM evaluations per sample on average, 4 at
//! most in the tests) takes about half and the preview sum most of the rest; the CoM evaluations per
//! sample stayed at most 4 over the tests' walks (the bound is `2 ×` [`MAX_COM_ITERATIONS`]). A leaning
//! torso (`WalkParams::torso_pitch` ≠ 0) leaves the fast route, as in the batch planner (the soles are then
//! solved for their normal only, the foot yaw free): every sample goes by the reference route, 29,500
//! instructions per tick for the servo robot at 0.1 rad (op `stream_pitched`).
//!
//! # Errors
//! Every failure is a [`StreamError`] value (`Copy`, no allocation); after a failure of
//! [`StreamingPlanner::next`] the planner is faulted and returns that error again. The leg IK's own error
//! messages allocate when they are made (the planner keeps only their kind): a fault allocates once.

mod timeline;

use alloc::vec::Vec;

pub use timeline::PlannerPhase;
use timeline::{TaskSample, Timeline};

use super::plan::{Support, WalkParams};
use super::preview::PreviewController;
use super::sample::GaitSample;
use super::support::Point2;
use super::walk::{CorrectionState, FastRoute, Nominal, WalkModel, NQ};
use crate::error::{Error, Result};
use crate::math::{sqrt, Real, Vector3};
use crate::model::biped11::Biped11Params;
use crate::spatial::SE3;

pub use super::walk::MAX_COM_ITERATIONS;

/// Signals of the online spline: the 11 joint angles and the torso position (x, y, z).
const NS: usize = NQ + 3;

/// How far the torso correction may leave the full model's CoM from the cart-table CoM before the stream
/// faults with [`StreamError::NotConverged`] (m; the correction converges to
/// [`COM_TOLERANCE`](super::walk::COM_TOLERANCE) = 1e-10 m in practice).
pub const COM_FAULT_TOLERANCE: Real = 1e-6;

/// The tolerances of the agreement with the batch planner that the tests check (see the module docs).
pub const AGREEMENT: Agreement = Agreement {
    q: 1e-8,
    qd: 1e-5,
    qdd: 2e-3,
    torso: 1e-8,
};

/// Tolerances of the streamed samples against the batch planner's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Agreement {
    /// Joint angles (rad).
    pub q: Real,
    /// Joint velocities (rad/s).
    pub qd: Real,
    /// Joint accelerations (rad/s²).
    pub qdd: Real,
    /// Torso position (m).
    pub torso: Real,
}

/// Options of the streaming planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StreamOptions {
    /// Capacity of the footstep queue (1 to 10 000; default 16).
    pub queue_capacity: usize,
    /// Half width `W` of the online spline's window (samples, 1 to 64; default 12): the output waits `W + 2`
    /// samples longer, and the truncation error is of the order of `0.268^{W+1}` (module docs).
    pub spline_window: usize,
}

impl Default for StreamOptions {
    fn default() -> Self {
        Self {
            queue_capacity: 16,
            spline_window: 12,
        }
    }
}

/// A failure of the streaming planner (no allocation: `Copy`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StreamError {
    /// A pushed footprint has a non-finite coordinate (`index` 0: x, 1: y).
    NonFiniteStep {
        /// Which coordinate.
        index: usize,
    },
    /// The footstep queue is full.
    QueueFull {
        /// Its capacity ([`StreamOptions::queue_capacity`]).
        capacity: usize,
    },
    /// A pushed footprint would cross or overlap the other foot: `lateral` is its distance to the other
    /// foot's footprint across the walk, towards its own side (m; must be > 0, and at least the foot width
    /// unless the feet are a foot length apart).
    StepOverlap {
        /// The foot of the step.
        foot: Support,
        /// The lateral distance (m).
        lateral: Real,
    },
    /// A pushed footprint is too far from the other foot for the legs to reach both with the pelvis midway
    /// (the geometric check of [`WalkParams::validate`]'s step length).
    StepOutOfReach {
        /// The foot of the step.
        foot: Support,
        /// The hip-to-ankle distance it needs (m).
        stretch: Real,
        /// 99.9 % of the stretched leg (m).
        limit: Real,
    },
    /// A step was pushed, or a stop requested, while the walk is closing (after a stop request, or after the
    /// queue ran dry): wait for [`PlannerPhase::Standing`].
    Stopping,
    /// A stop was requested twice.
    StopAlreadyRequested,
    /// A stop was requested while standing with no step queued.
    NotWalking,
    /// The leg IK cannot reach the soles at this sample (or is singular there).
    Unreachable {
        /// Sample time (s).
        time: Real,
    },
    /// The planned joint angle is outside its range at this sample.
    JointLimit {
        /// Sample time (s).
        time: Real,
        /// Joint index (biped11 `q` order).
        joint: usize,
        /// The angle (rad).
        value: Real,
    },
    /// The torso correction left the CoM further than [`COM_FAULT_TOLERANCE`] from its target.
    NotConverged {
        /// Sample time (s).
        time: Real,
        /// Distance (m).
        residual: Real,
    },
    /// A result came out non-finite (inputs too large).
    NonFiniteResult {
        /// Sample time (s).
        time: Real,
    },
}

impl core::fmt::Display for StreamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        use crate::error::Shown;
        match *self {
            Self::NonFiniteStep { index } => {
                write!(f, "footstep coordinate {index} is not finite")
            }
            Self::QueueFull { capacity } => {
                write!(f, "the footstep queue is full ({capacity} steps)")
            }
            Self::StepOverlap { foot, lateral } => write!(
                f,
                "the {foot} footprint would cross or overlap the other foot (lateral distance {} m)",
                Shown(lateral)
            ),
            Self::StepOutOfReach {
                foot,
                stretch,
                limit,
            } => write!(
                f,
                "the {foot} footprint is out of reach: the legs would need {} m, at most {} m",
                Shown(stretch),
                Shown(limit)
            ),
            Self::Stopping => f.write_str("the walk is closing: no step accepted until standing"),
            Self::StopAlreadyRequested => f.write_str("a stop was already requested"),
            Self::NotWalking => f.write_str("nothing to stop: standing with no step queued"),
            Self::Unreachable { time } => {
                write!(f, "at t = {} s: the legs cannot reach the soles", Shown(time))
            }
            Self::JointLimit { time, joint, value } => write!(
                f,
                "at t = {} s: joint '{}' = {} rad outside its range",
                Shown(time),
                crate::model::biped11::JOINT_NAMES
                    .get(joint)
                    .copied()
                    .unwrap_or("?"),
                Shown(value)
            ),
            Self::NotConverged { time, residual } => write!(
                f,
                "at t = {} s: the torso correction left the CoM {} m from its target",
                Shown(time),
                Shown(residual)
            ),
            Self::NonFiniteResult { time } => {
                write!(f, "at t = {} s: a planned value is not finite", Shown(time))
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StreamError {}

/// Counts of the work done so far (for the bounded-work statement).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StreamStats {
    /// Samples emitted.
    pub samples: u64,
    /// Samples corrected (the pipeline is `W + 2` samples ahead of the output).
    pub corrected: u64,
    /// CoM evaluations of the torso correction by the fast route, in all.
    pub fast_evaluations: u64,
    /// CoM evaluations by the reference route, in all.
    pub reference_evaluations: u64,
    /// Samples corrected by the reference route (all of them when the fast route does not apply: a pitched
    /// torso).
    pub fallbacks: u64,
    /// The most CoM evaluations (both routes) of one sample.
    pub max_evaluations: usize,
    /// The largest distance left between the full model's CoM and the cart-table CoM (m).
    pub worst_com_error: Real,
}

/// One corrected sample in the spline's window.
#[derive(Clone, Copy, Debug)]
struct JointSample {
    torso: SE3,
    /// The joint angles, then the torso position.
    y: [Real; NS],
}

/// The streaming planner of biped11 (see the module docs).
///
/// ```
/// use bipedyn_core::gait::plan::WalkParams;
/// use bipedyn_core::gait::stream::{StreamingPlanner, StreamOptions};
/// use bipedyn_core::math::Real;
/// use bipedyn_core::model::biped11::Biped11Params;
///
/// let biped = Biped11Params::servo_robot();
/// let params = WalkParams::for_biped(&biped);
/// let mut planner = StreamingPlanner::new(&biped, &params, &StreamOptions::default())?;
/// for k in 1..=3 {
///     let y = if k % 2 == 1 { -biped.l7 } else { biped.l2 };
///     planner.push_step([k as Real * params.step_length, y]).unwrap();
/// }
/// planner.stop().unwrap();
/// let mut last = None;
/// for _ in 0..2000 {
///     last = Some(planner.next().unwrap());
/// }
/// // Standing again, the feet side by side at the last footprint.
/// let s = last.unwrap();
/// assert_eq!(s.left_sole.translation.x, 3.0 * params.step_length);
/// assert_eq!(s.right_sole.translation.x, 3.0 * params.step_length);
/// # Ok::<(), bipedyn_core::Error>(())
/// ```
pub struct StreamingPlanner {
    kinematics: WalkModel,
    n0: Nominal,
    fast: Option<FastRoute>,
    correction: CorrectionState,
    preview: PreviewController,
    timeline: Timeline,
    pelvis_height: Real,
    dt: Real,
    /// Preview horizon `N` and spline half window `W` (samples).
    horizon: usize,
    window: usize,
    /// The timeline's samples `P − N − W − 2 ..= P` (ring, by sample index modulo its length).
    task: Vec<TaskSample>,
    /// Their ZMP references, contiguous for the preview sum (the same ring indices).
    zref: Vec<Point2>,
    /// The cart-table states of the two axes and their summed ZMP errors.
    cart: [Vector3; 2],
    sum_e: [Real; 2],
    /// The corrected samples `k − W − 2 ..= k` (ring).
    joints: Vec<JointSample>,
    /// The spline's right-hand sides `r_j` for `j = k − 1 − 2W ..= k − 1` (ring; zero for `j ≤ 0`).
    rhs: Vec<[Real; NS]>,
    /// The spline's weights `w_{−W} … w_W`.
    weights: Vec<Real>,
    /// The knot accelerations `M_{i}` and `M_{i+1}` of the next sample to emit.
    knots: [[Real; NS]; 2],
    /// The next sample index of the timeline (`P`).
    produced: usize,
    started: bool,
    fault: Option<StreamError>,
    stats: StreamStats,
}

impl StreamingPlanner {
    /// The planner of `biped` walking with `params` (checked as by [`WalkParams::validate`];
    /// `params.steps` and `params.step_length` are not used: the steps come from
    /// [`StreamingPlanner::push_step`], and `params.interrupt` is not looked at), standing at the batch
    /// planner's initial footprints (the sole frames at `(0, l2)` and `(0, −l7)`), a walk possible from
    /// `params.settle_time` on. Allocates everything the stream needs.
    pub fn new(
        biped: &Biped11Params,
        params: &WalkParams,
        options: &StreamOptions,
    ) -> Result<Self> {
        params.validate(biped)?;
        if !(1..=10_000).contains(&options.queue_capacity) {
            return Err(Error::InvalidParameter {
                name: alloc::string::String::from("StreamOptions.queue_capacity"),
                value: options.queue_capacity as Real,
                reason: "must be in 1..=10000",
            });
        }
        if !(1..=64).contains(&options.spline_window) {
            return Err(Error::InvalidParameter {
                name: alloc::string::String::from("StreamOptions.spline_window"),
                value: options.spline_window as Real,
                reason: "must be in 1..=64",
            });
        }
        let mut kinematics = WalkModel::new(biped)?;
        let n0 = kinematics.nominal(biped, params)?;
        let jac = kinematics.initial_jacobian(biped, &n0)?;
        let dt = 1.0 / params.sample_rate;
        let preview = PreviewController::new(
            dt,
            n0.com.z,
            crate::model::STANDARD_GRAVITY,
            &params.preview,
        )?;
        let fast = if n0.pitched {
            None
        } else {
            FastRoute::for_flat_soles(&kinematics.legs, kinematics.limits, &n0.rot)?
        };
        let horizon = preview.gain_preview.len();
        let window = options.spline_window;
        let mut y0 = [0.0; NS];
        y0[..NQ].copy_from_slice(&n0.q);
        let torso0 = SE3::new(n0.rot, Vector3::new(0.0, 0.0, params.pelvis_height));
        y0[NQ..].copy_from_slice(torso0.translation.as_slice());
        // The weights λ^|d| / (2√3), scaled to sum to 1/6 (the exact sum of the untruncated ones).
        let lambda = sqrt(3.0) - 2.0;
        let mut weights: Vec<Real> = (0..=2 * window)
            .map(|i| {
                let d = i.abs_diff(window);
                (0..d).fold(1.0, |p, _| p * lambda)
            })
            .collect();
        let total: Real = weights.iter().sum();
        for w in &mut weights {
            *w /= 6.0 * total;
        }
        let correction = CorrectionState::new(&n0, jac);
        Ok(Self {
            timeline: Timeline::new(biped, params, options.queue_capacity),
            kinematics,
            n0,
            fast,
            correction,
            preview,
            pelvis_height: params.pelvis_height,
            dt,
            horizon,
            window,
            task: alloc::vec![TaskSample::STANDING; horizon + window + 3],
            zref: alloc::vec![[0.0; 2]; horizon + window + 3],
            cart: [Vector3::zeros(); 2],
            sum_e: [0.0; 2],
            joints: alloc::vec![
                JointSample {
                    torso: torso0,
                    y: y0,
                };
                window + 3
            ],
            rhs: alloc::vec![[0.0; NS]; 2 * window + 1],
            weights,
            knots: [[0.0; NS]; 2],
            produced: 0,
            started: false,
            fault: None,
            stats: StreamStats::default(),
        })
    }

    /// Appends the footprint of the next swing (the sole frame's position on the floor, world, m); the feet
    /// alternate, the right one first after standing. Errors: [`StreamError::NonFiniteStep`],
    /// [`StreamError::QueueFull`], [`StreamError::Stopping`] (after [`StreamingPlanner::stop`], or while
    /// the walk closes), [`StreamError::StepOverlap`] and [`StreamError::StepOutOfReach`] (a first
    /// geometric check against where the other foot will be; the leg IK at every tick is the complete one).
    /// A step must be queued [`StreamingPlanner::lookahead`] before its swing is to begin, or the walk
    /// closes instead.
    pub fn push_step(&mut self, position: Point2) -> core::result::Result<(), StreamError> {
        self.timeline.push(position)
    }

    /// Requests the end of the walk once the queued steps are walked: a closing swing brings the feet side by
    /// side, the ZMP moves back between the ankles, and the stream stands still (until new steps are
    /// pushed, accepted again once [`StreamingPlanner::phase`] is [`PlannerPhase::Standing`]). Errors:
    /// [`StreamError::StopAlreadyRequested`], [`StreamError::Stopping`] (the walk is already closing),
    /// [`StreamError::NotWalking`] (standing, nothing queued). To stop as soon as possible, drop the queue
    /// first ([`StreamingPlanner::clear_steps`]).
    pub fn stop(&mut self) -> core::result::Result<(), StreamError> {
        self.timeline.stop()
    }

    /// Drops the queued steps whose swing has not begun; returns how many.
    pub fn clear_steps(&mut self) -> usize {
        self.timeline.clear()
    }

    /// The timeline's phase (it runs [`StreamingPlanner::lookahead`] ahead of the output).
    pub fn phase(&self) -> PlannerPhase {
        self.timeline.phase()
    }

    /// Steps queued and not begun.
    pub fn queued_steps(&self) -> usize {
        self.timeline.queued()
    }

    /// The queue's capacity.
    pub fn queue_capacity(&self) -> usize {
        self.timeline.capacity()
    }

    /// Whether a stop is pending.
    pub fn stop_requested(&self) -> bool {
        self.timeline.stop_requested()
    }

    /// Whether the last walk closed because the queue ran dry (no stop had been requested).
    pub fn starved(&self) -> bool {
        self.timeline.starved()
    }

    /// How far the timeline runs ahead of the output (s): `(N + W + 2) Δt`.
    pub fn lookahead(&self) -> Real {
        (self.horizon + self.window + 2) as Real * self.dt
    }

    /// The sampling time Δt (s).
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// The counts of the work done so far.
    pub fn stats(&self) -> &StreamStats {
        &self.stats
    }

    /// The fault, if [`StreamingPlanner::next`] has failed.
    pub fn fault(&self) -> Option<StreamError> {
        self.fault
    }

    /// Primes the pipeline (the timeline `N + W + 2` samples ahead); [`StreamingPlanner::next`] does it on
    /// its first call. The steps queued by then are the ones the start of the walk sees. Idempotent.
    pub fn start(&mut self) -> core::result::Result<(), StreamError> {
        if let Some(e) = self.fault {
            return Err(e);
        }
        if self.started {
            return Ok(());
        }
        self.started = true;
        for _ in 0..self.horizon + self.window + 2 {
            if let Err(e) = self.advance() {
                self.fault = Some(e);
                return Err(e);
            }
        }
        Ok(())
    }

    /// The next sample of the walk (time `i Δt` for the `i`-th call, from 0). After an error the planner is
    /// faulted: every later call returns the same error.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> core::result::Result<GaitSample, StreamError> {
        self.start()?;
        match self.advance() {
            Ok(Some(s)) => {
                self.stats.samples += 1;
                Ok(s)
            }
            // After priming every step of the pipeline emits a sample.
            Ok(None) => Err(StreamError::NonFiniteResult { time: Real::NAN }),
            Err(e) => {
                self.fault = Some(e);
                Err(e)
            }
        }
    }

    /// One stage step of the pipeline: timeline sample `P`, preview and correction of sample `k = P − N`,
    /// spline knot `k − 1 − W`, output `i = k − W − 2` (when it exists).
    fn advance(&mut self) -> core::result::Result<Option<GaitSample>, StreamError> {
        let p = self.produced;
        let t = p as Real * self.dt;
        let ct = self.task.len();
        let ts = self.timeline.sample(t);
        self.task[p % ct] = ts;
        self.zref[p % ct] = ts.zmp;
        self.produced += 1;
        let Some(k) = p.checked_sub(self.horizon) else {
            return Ok(None);
        };
        let com = self.preview_step(k);
        self.correct(k, com)?;
        let Some(i) = k.checked_sub(self.window + 2) else {
            return Ok(None);
        };
        Ok(Some(self.emit(i)))
    }

    /// The preview controller at sample `k` (batch planner: `track_pair_into`): returns the cart-table CoM
    /// of sample `k` and steps the state to `k + 1`.
    fn preview_step(&mut self, k: usize) -> [Real; 2] {
        let ctl = &self.preview;
        let ct = self.task.len();
        let zk = self.zref[k % ct];
        // Σ_{j=1}^{N} G_p(j) p_ref(k + j) over the ring (two runs: up to its end, then from its start).
        let mut sum = [0.0; 2];
        let first = (k + 1) % ct;
        let n1 = self.horizon.min(ct - first);
        let (g1, g2) = ctl.gain_preview.split_at(n1);
        for (g, z) in g1.iter().zip(&self.zref[first..first + n1]) {
            sum[0] += g * z[0];
            sum[1] += g * z[1];
        }
        for (g, z) in g2.iter().zip(&self.zref[..g2.len()]) {
            sum[0] += g * z[0];
            sum[1] += g * z[1];
        }
        let mut com = [0.0; 2];
        for a in 0..2 {
            let x = self.cart[a];
            let p = (ctl.c * x)[0];
            com[a] = x[0];
            self.sum_e[a] += p - zk[a];
            let u = -ctl.gain_integral * self.sum_e[a] - (ctl.gain_state * x)[0] - sum[a];
            self.cart[a] = ctl.a * x + ctl.b * u;
        }
        com
    }

    /// The torso correction of sample `k` onto the cart-table CoM `com`, then the spline's right-hand side
    /// `r_{k−1}` and knot `M_{k−1−W}`.
    fn correct(&mut self, k: usize, com: [Real; 2]) -> core::result::Result<(), StreamError> {
        let ct = self.task.len();
        let ts = self.task[k % ct];
        let soles = [
            SE3::from_translation(Vector3::from(ts.left)),
            SE3::from_translation(Vector3::from(ts.right)),
        ];
        let time = ts.time;
        let before = self.evaluations();
        let c = self
            .kinematics
            .correct_sample(
                &self.n0,
                self.fast.as_mut(),
                &mut self.correction,
                self.pelvis_height,
                com,
                [&soles[0], &soles[1]],
                time,
            )
            .map_err(|e| match e {
                Error::Unreachable { .. } | Error::Singular { .. } => {
                    StreamError::Unreachable { time }
                }
                _ => StreamError::NonFiniteResult { time },
            })?;
        let st = &mut self.stats;
        st.corrected += 1;
        st.fast_evaluations = self.correction.fast_evaluations as u64;
        st.reference_evaluations = self.correction.reference_evaluations as u64;
        st.fallbacks = self.correction.fallbacks as u64;
        let used =
            self.correction.fast_evaluations + self.correction.reference_evaluations - before;
        st.max_evaluations = st.max_evaluations.max(used);
        if !(c.torso.translation.iter().all(|x| x.is_finite()) && c.q.iter().all(|x| x.is_finite()))
        {
            return Err(StreamError::NonFiniteResult { time });
        }
        if let Some((lo, hi)) = &self.kinematics.limits {
            for j in 0..NQ {
                if !(lo[j]..=hi[j]).contains(&c.q[j]) {
                    return Err(StreamError::JointLimit {
                        time,
                        joint: j,
                        value: c.q[j],
                    });
                }
            }
        }
        if c.error.is_nan() || c.error > COM_FAULT_TOLERANCE {
            return Err(StreamError::NotConverged {
                time,
                residual: c.error,
            });
        }
        st.worst_com_error = st.worst_com_error.max(c.error);
        let mut y = [0.0; NS];
        y[..NQ].copy_from_slice(&c.q);
        y[NQ..].copy_from_slice(c.torso.translation.as_slice());
        let cj = self.joints.len();
        if k == 0 {
            // Before the walk: the first sample held (the walk starts standing still).
            for s in &mut self.joints {
                *s = JointSample { torso: c.torso, y };
            }
        }
        self.joints[k % cj] = JointSample { torso: c.torso, y };
        // r_{k−1} from y_{k−2}, y_{k−1}, y_k (r_j = 0 for j ≤ 0: the data start at rest).
        let cr = self.rhs.len();
        if k >= 2 {
            let (a, b) = (&self.joints[(k - 2) % cj].y, &self.joints[(k - 1) % cj].y);
            let h2 = self.dt * self.dt;
            let r = &mut self.rhs[(k - 1) % cr];
            for s in 0..NS {
                r[s] = 6.0 * (y[s] - 2.0 * b[s] + a[s]) / h2;
            }
        }
        // M_j for j = k − 1 − W: Σ_d w_d r_{j+d}, d = −W ..= W (ring indices shifted by a multiple of its
        // length so that they stay non-negative).
        let base = k + cr - 1 - 2 * self.window;
        let mut m = [0.0; NS];
        let mut idx = base % cr;
        for w in &self.weights {
            let r = &self.rhs[idx];
            for s in 0..NS {
                m[s] += w * r[s];
            }
            idx += 1;
            if idx == cr {
                idx = 0;
            }
        }
        self.knots = [self.knots[1], m];
        Ok(())
    }

    /// CoM evaluations so far, both routes.
    fn evaluations(&self) -> usize {
        self.correction.fast_evaluations + self.correction.reference_evaluations
    }

    /// Sample `i` from the task ring, the joint ring and the knots `M_i`, `M_{i+1}`.
    fn emit(&self, i: usize) -> GaitSample {
        let ts = &self.task[i % self.task.len()];
        let cj = self.joints.len();
        let (a, b) = (&self.joints[i % cj], &self.joints[(i + 1) % cj]);
        let [m0, m1] = &self.knots;
        let h = self.dt;
        let mut yd = [0.0; NS];
        for s in 0..NS {
            yd[s] = (b.y[s] - a.y[s]) / h - h * (2.0 * m0[s] + m1[s]) / 6.0;
        }
        let mut q = [0.0; NQ];
        let mut qd = [0.0; NQ];
        let mut qdd = [0.0; NQ];
        q.copy_from_slice(&a.y[..NQ]);
        qd.copy_from_slice(&yd[..NQ]);
        qdd.copy_from_slice(&m0[..NQ]);
        GaitSample {
            time: ts.time,
            support: ts.support,
            q,
            qd,
            qdd,
            torso: a.torso,
            torso_velocity: [yd[NQ], yd[NQ + 1], yd[NQ + 2]],
            torso_acceleration: [m0[NQ], m0[NQ + 1], m0[NQ + 2]],
            left_sole: SE3::from_translation(Vector3::from(ts.left)),
            right_sole: SE3::from_translation(Vector3::from(ts.right)),
            zmp_reference: ts.zmp,
        }
    }
}
