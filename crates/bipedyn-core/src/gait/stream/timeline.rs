//! The task-space side of the streaming planner: the phases of the walk, the footstep queue, the soles and the
//! ZMP reference of one sample at a time — the batch planner's timeline (`plan.rs`) with the footsteps taken
//! from a queue as each swing begins instead of from a list made up front.

use super::StreamError;
use crate::gait::plan::{min_jerk, Support, WalkParams};
use crate::gait::support::Point2;
use crate::math::{sqrt, Real};
use crate::model::biped11::Biped11Params;

/// The task-space state of one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TaskSample {
    pub(super) time: Real,
    pub(super) support: Support,
    /// Sole frame positions (world; z above the floor).
    pub(super) left: [Real; 3],
    pub(super) right: [Real; 3],
    pub(super) zmp: Point2,
}

impl TaskSample {
    pub(super) const STANDING: Self = Self {
        time: 0.0,
        support: Support::Double,
        left: [0.0; 3],
        right: [0.0; 3],
        zmp: [0.0; 2],
    };
}

/// Where the planner's timeline is (see [`StreamingPlanner::phase`](super::StreamingPlanner::phase)).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlannerPhase {
    /// Standing on both feet, ZMP between the ankles; a queued step starts a walk.
    Standing,
    /// Walking (the weight shift onto the left foot, then the steps of the queue).
    Walking,
    /// The closing step (the feet brought side by side) or the weight shift back between the ankles has
    /// begun: no step is accepted until standing again.
    Closing,
}

/// A fixed-capacity queue of footprints (allocated once).
#[derive(Clone, Debug)]
struct StepQueue {
    items: alloc::vec::Vec<Point2>,
    head: usize,
    len: usize,
}

impl StepQueue {
    fn new(capacity: usize) -> Self {
        Self {
            items: alloc::vec![[0.0; 2]; capacity],
            head: 0,
            len: 0,
        }
    }
    fn capacity(&self) -> usize {
        self.items.len()
    }
    fn push(&mut self, p: Point2) -> bool {
        if self.len == self.items.len() {
            return false;
        }
        let slot = (self.head + self.len) % self.items.len();
        self.items[slot] = p;
        self.len += 1;
        true
    }
    fn pop(&mut self) -> Option<Point2> {
        if self.len == 0 {
            return None;
        }
        let p = self.items[self.head];
        self.head = (self.head + 1) % self.items.len();
        self.len -= 1;
        Some(p)
    }
    fn get(&self, i: usize) -> Point2 {
        self.items[(self.head + i) % self.items.len()]
    }
}

/// The swing under way.
#[derive(Clone, Copy, Debug)]
struct Swing {
    foot: Support,
    position: Point2,
}

/// One walk: from the start of the weight shift to the end of the shift back.
#[derive(Clone, Copy, Debug)]
struct Walk {
    /// Start of the weight shift onto the left foot (s).
    t_quiet: Real,
    /// Start of the first swing (s).
    t_first: Real,
    /// The ZMP before the walk (the standing one).
    from: Point2,
    /// Index of the current swing (1-based; 0 before the first).
    k: usize,
    swing: Swing,
    /// Index of the closing swing once decided.
    closing: Option<usize>,
}

#[derive(Clone, Copy, Debug)]
enum Mode {
    Standing {
        zmp: Point2,
        /// A walk may start from this time (s).
        earliest: Real,
    },
    Walking(Walk),
}

/// The timeline: phase timing from validated [`WalkParams`] and the biped, the feet, the queue.
#[derive(Clone, Debug)]
pub(super) struct Timeline {
    dt: Real,
    period: Real,
    t_ss: Real,
    t_ds: Real,
    shift: Real,
    step_height: Real,
    sway: Real,
    foot_centre: Real,
    /// Nominal lateral positions of the left and right sole frames (m).
    y_nominal: [Real; 2],
    /// Foot length and width (m), for the overlap check of a pushed step.
    foot: [Real; 2],
    /// Hip-to-ankle height and the shortest of the legs' stretched lengths (m), for the reach check.
    hip_to_ankle: Real,
    longest: Real,
    /// Lateral distance between the hip joints (m).
    hip_spacing: Real,
    queue: StepQueue,
    stop_requested: bool,
    starved: bool,
    left: Point2,
    right: Point2,
    mode: Mode,
}

impl Timeline {
    /// The timeline of `params` (validated) for `biped`, standing at the initial footprints, a walk possible
    /// from `params.settle_time` on, with a queue of `capacity` footprints.
    pub(super) fn new(biped: &Biped11Params, params: &WalkParams, capacity: usize) -> Self {
        let t_ds = params.step_period * params.double_support_fraction;
        let t_ss = params.step_period - t_ds;
        let (yl, yr) = (biped.l2, -biped.l7);
        let (left, right) = ([0.0, yl], [0.0, yr]);
        Self {
            dt: 1.0 / params.sample_rate,
            period: params.step_period,
            t_ss,
            t_ds,
            shift: params.shift_time(),
            step_height: params.step_height,
            sway: params.lateral_sway,
            foot_centre: 0.5 * biped.foot_length - biped.heel_to_ankle,
            y_nominal: [yl, yr],
            foot: [biped.foot_length, biped.foot_width],
            hip_to_ankle: params.pelvis_height - biped.ankle_height,
            longest: biped.l4.min(biped.l9) + biped.l5.min(biped.l10),
            hip_spacing: biped.l2 + biped.l7,
            queue: StepQueue::new(capacity),
            stop_requested: false,
            starved: false,
            left,
            right,
            // The batch planner's quiet standing: the ZMP at the origin, midway between the initial feet.
            mode: Mode::Standing {
                zmp: [0.0, 0.5 * (yl + yr)],
                earliest: params.settle_time,
            },
        }
    }

    pub(super) fn phase(&self) -> PlannerPhase {
        match &self.mode {
            Mode::Standing { .. } => PlannerPhase::Standing,
            Mode::Walking(w) if w.closing.is_some() => PlannerPhase::Closing,
            Mode::Walking(_) => PlannerPhase::Walking,
        }
    }

    pub(super) fn queued(&self) -> usize {
        self.queue.len
    }

    pub(super) fn capacity(&self) -> usize {
        self.queue.capacity()
    }

    pub(super) fn stop_requested(&self) -> bool {
        self.stop_requested
    }

    pub(super) fn starved(&self) -> bool {
        self.starved
    }

    /// The ZMP reference over the sole of a foot at `p` (as the batch planner).
    fn zmp_of(&self, p: Point2) -> Point2 {
        [p[0] + self.foot_centre, self.sway * p[1]]
    }

    /// Where each foot will be once the queued steps are walked, and the foot of the next step pushed.
    fn planned(&self) -> ([Point2; 2], Support) {
        let mut feet = [self.left, self.right];
        let mut next = Support::Right;
        if let Mode::Walking(w) = &self.mode {
            if w.k >= 1 {
                feet[foot_index(w.swing.foot)] = w.swing.position;
                next = other(w.swing.foot);
            }
        }
        for i in 0..self.queue.len {
            feet[foot_index(next)] = self.queue.get(i);
            next = other(next);
        }
        (feet, next)
    }

    /// Appends a footprint (sole frame position on the floor, world, m) for the next swing; the feet
    /// alternate, starting with the right one after standing. Checked: finite, the queue not full, the walk
    /// not closing, and a first geometric check against where the other foot will be (the soles must not
    /// cross or overlap; the legs must reach both feet with the pelvis midway, as [`WalkParams::validate`]
    /// judges the step length). The per-tick leg IK is the complete check.
    pub(super) fn push(&mut self, position: Point2) -> Result<(), StreamError> {
        if crate::check::finite_slice("step", &position).is_err() {
            let index = usize::from(position[0].is_finite());
            return Err(StreamError::NonFiniteStep { index });
        }
        if self.stop_requested || self.phase() == PlannerPhase::Closing {
            return Err(StreamError::Stopping);
        }
        if self.queue.len == self.queue.capacity() {
            return Err(self.full());
        }
        let (feet, foot) = self.planned();
        let stance = feet[foot_index(other(foot))];
        let dx = position[0] - stance[0];
        // Lateral distance to the stance foot, positive when the new foot is on its own side.
        let side = match foot {
            Support::Left => position[1] - stance[1],
            _ => stance[1] - position[1],
        };
        if side <= 0.0 || (side < self.foot[1] && dx.abs() < self.foot[0]) {
            return Err(StreamError::StepOverlap {
                foot,
                lateral: side,
            });
        }
        let dy = side - self.hip_spacing;
        let stretch = sqrt(self.hip_to_ankle * self.hip_to_ankle + 0.25 * (dx * dx + dy * dy));
        if stretch > self.longest * 0.999 {
            return Err(StreamError::StepOutOfReach {
                foot,
                stretch,
                limit: self.longest * 0.999,
            });
        }
        if !self.queue.push(position) {
            return Err(self.full());
        }
        Ok(())
    }

    fn full(&self) -> StreamError {
        StreamError::QueueFull {
            capacity: self.queue.capacity(),
        }
    }

    /// Requests the end of the walk after the queued steps.
    pub(super) fn stop(&mut self) -> Result<(), StreamError> {
        if self.stop_requested {
            return Err(StreamError::StopAlreadyRequested);
        }
        match self.phase() {
            PlannerPhase::Closing => Err(StreamError::Stopping),
            PlannerPhase::Standing if self.queue.len == 0 => Err(StreamError::NotWalking),
            _ => {
                self.stop_requested = true;
                Ok(())
            }
        }
    }

    /// Drops the queued steps not begun; returns how many.
    pub(super) fn clear(&mut self) -> usize {
        let n = self.queue.len;
        self.queue.len = 0;
        n
    }

    /// The task-space state at time `t` (s); the samples taken in time order, one sample period apart.
    pub(super) fn sample(&mut self, t: Real) -> TaskSample {
        let mut w = match self.mode {
            Mode::Walking(w) => w,
            Mode::Standing { zmp, earliest } => {
                // The walk starts at `earliest` or now, whichever is later; deciding one sample early keeps
                // the batch planner's start time (its settling time) exactly.
                if self.queue.len == 0 || t + self.dt <= earliest {
                    return self.standing(t, zmp);
                }
                let t_quiet = earliest.max(t);
                Walk {
                    t_quiet,
                    t_first: t_quiet + self.shift,
                    from: zmp,
                    k: 0,
                    swing: Swing {
                        foot: Support::Right,
                        position: self.right,
                    },
                    closing: None,
                }
            }
        };
        let (sample, ended) = self.walking(t, &mut w);
        self.mode = match ended {
            Some(zmp) => {
                self.stop_requested = false;
                Mode::Standing { zmp, earliest: t }
            }
            None => Mode::Walking(w),
        };
        sample
    }

    fn standing(&self, t: Real, zmp: Point2) -> TaskSample {
        TaskSample {
            time: t,
            support: Support::Double,
            left: [self.left[0], self.left[1], 0.0],
            right: [self.right[0], self.right[1], 0.0],
            zmp,
        }
    }

    /// One sample of a walk (the batch planner's `Timeline::sample` with the swings decided as they begin);
    /// the ZMP to stand with when the walk has ended at this sample.
    fn walking(&mut self, t: Real, w: &mut Walk) -> (TaskSample, Option<Point2>) {
        let rel = t - w.t_first;
        if rel < 0.0 {
            let s = min_jerk((t - w.t_quiet) / self.shift);
            let target = self.zmp_of(self.left);
            let zmp = [
                w.from[0] + (target[0] - w.from[0]) * s,
                w.from[1] + (target[1] - w.from[1]) * s,
            ];
            return (self.standing(t, zmp), None);
        }
        let k = (rel / self.period) as usize + 1;
        while w.k < k {
            // Land the swing under way, then begin the next one.
            if w.k >= 1 && w.closing.is_none_or(|n| w.k <= n) {
                match w.swing.foot {
                    Support::Left => self.left = w.swing.position,
                    _ => self.right = w.swing.position,
                }
            }
            w.k += 1;
            if w.closing.is_some() {
                continue;
            }
            let foot = if w.k % 2 == 1 {
                Support::Right
            } else {
                Support::Left
            };
            let position = match self.queue.pop() {
                Some(p) => p,
                None => {
                    // The closing swing: the foot lands beside the stance foot, at its nominal distance.
                    self.starved = !self.stop_requested;
                    w.closing = Some(w.k);
                    let (stance, i) = match foot {
                        Support::Left => (self.right, 1),
                        _ => (self.left, 0),
                    };
                    let j = foot_index(foot);
                    [
                        stance[0],
                        self.y_nominal[j] + (stance[1] - self.y_nominal[i]),
                    ]
                }
            };
            w.swing = Swing { foot, position };
        }
        let (mut left, mut right) = (self.left, self.right);
        if let Some(n) = w.closing.filter(|&n| w.k > n) {
            let t_last = w.t_first + n as Real * self.period;
            let s = min_jerk((t - t_last) / self.shift);
            let from = match w.swing.foot {
                Support::Left => self.zmp_of(right),
                _ => self.zmp_of(left),
            };
            let mid = [0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1])];
            let zmp = [
                from[0] + (mid[0] - from[0]) * s,
                from[1] + (mid[1] - from[1]) * s,
            ];
            let done = (t - t_last) / self.shift >= 1.0;
            return (self.standing(t, zmp), done.then_some(zmp));
        }
        let swing = w.swing;
        let phase = rel - (w.k as Real - 1.0) * self.period;
        let stance_pos = match swing.foot {
            Support::Left => right,
            _ => left,
        };
        let (mut lz, mut rz) = (0.0, 0.0);
        let (support, zmp);
        if phase < self.t_ss {
            support = other(swing.foot);
            let s = phase / self.t_ss;
            let from = match swing.foot {
                Support::Left => left,
                _ => right,
            };
            let (p, z) = crate::gait::plan::swing_foot(&from, &swing.position, s, self.step_height);
            match swing.foot {
                Support::Left => {
                    left = p;
                    lz = z;
                }
                _ => {
                    right = p;
                    rz = z;
                }
            }
            zmp = self.zmp_of(stance_pos);
        } else {
            support = Support::Double;
            match swing.foot {
                Support::Left => left = swing.position,
                _ => right = swing.position,
            }
            let s = min_jerk((phase - self.t_ss) / self.t_ds.max(self.dt));
            let from = self.zmp_of(stance_pos);
            let to = if w.closing == Some(w.k) {
                from
            } else {
                self.zmp_of(swing.position)
            };
            zmp = [
                from[0] + (to[0] - from[0]) * s,
                from[1] + (to[1] - from[1]) * s,
            ];
        }
        (
            TaskSample {
                time: t,
                support,
                left: [left[0], left[1], lz],
                right: [right[0], right[1], rz],
                zmp,
            },
            None,
        )
    }
}

fn foot_index(foot: Support) -> usize {
    match foot {
        Support::Left => 0,
        _ => 1,
    }
}

fn other(foot: Support) -> Support {
    match foot {
        Support::Left => Support::Right,
        _ => Support::Left,
    }
}
