//! The walking plan in task space: footsteps, support phases, ZMP reference, CoM by preview control, sole
//! trajectories.
//!
//! The walk (section VI.A of the paper): a starting phase from the upright double-support pose (quiet standing,
//! then the ZMP moves over the left foot), the first step with the right leg, steady steps with the support switched between the
//! feet, a final step that brings the feet side by side, and a closing double support. Every step ends in double
//! support; the walk ends with the ZMP moving back between the ankles and quiet standing in the posture it started from. Footprints are `step_length` apart along x: the right foot lands at x = L, the left at 2L, …, the
//! n-th swing at nL, and the closing swing beside it.
//!
//! World frame: x forward, y left, z up, origin on the floor midway between the initial feet.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

use super::preview::{CartTrajectory, PreviewController, PreviewOptions};
use super::support::{convex_hull_fixed, Point2};
use crate::error::{Error, Result};
use crate::math::{cos, sqrt, Real, Vector3};
use crate::model::biped11::Biped11Params;
use crate::spatial::SE3;

/// Which feet carry the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Support {
    /// Both feet on the ground.
    Double,
    /// Only the left foot (the right one swings).
    Left,
    /// Only the right foot (the left one swings).
    Right,
}

/// The name used in output (CLI tables, JSON, Python): [`Named::as_str`](crate::names::Named::as_str).
impl core::fmt::Display for Support {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(crate::names::Named::as_str(*self))
    }
}

/// Walking parameters. Lengths in metres, times in seconds, angles in radians.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WalkParams {
    /// Distance between consecutive footprints along x (m).
    pub step_length: Real,
    /// Highest lift of the swing sole above the floor (foot clearance, m).
    pub step_height: Real,
    /// Duration of one step: single support plus the double support that ends it (s).
    pub step_period: Real,
    /// Fraction of `step_period` in double support, in [0, 1).
    pub double_support_fraction: Real,
    /// Height of the pelvis (the torso origin, between the hip joints) above the floor (m).
    pub pelvis_height: Real,
    /// How far the ZMP reference moves sideways, as a fraction of the distance from the midline to the stance
    /// sole centre, in [0, 1]: 1 puts it at the sole centre; less makes the body sway less.
    pub lateral_sway: Real,
    /// Constant forward pitch of the torso (rad; positive leans forward).
    pub torso_pitch: Real,
    /// Number of steps after the start (≥ 1); a closing step that brings the feet together follows.
    pub steps: usize,
    /// Samples per second (Hz).
    pub sample_rate: Real,
    /// Quiet standing at the start and at the end (s). The preview controller anticipates the ZMP reference
    /// by its horizon, so a settling time shorter than the horizon makes the CoM jerk at the start.
    pub settle_time: Real,
    /// Smallest distance the ZMP must keep from the edge of the support polygon (m).
    pub zmp_margin: Real,
    /// Preview-control weights and horizon.
    pub preview: PreviewOptions,
    /// Checked at every sample of the planner: once raised, planning stops with [`Error::Interrupted`]
    /// (default: never). Not serialised.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub interrupt: crate::interrupt::Interrupt,
}

impl WalkParams {
    /// Defaults scaled to the leg length `l = l4 + l5` of `biped`: step length 0.3 l, clearance 0.06 l, period
    /// 0.9 s · √(l / 0.8 m), double support 20 %, pelvis at 92 % of the straight-leg height, full lateral sway,
    /// upright torso, 6 steps, 200 Hz, settling as long as the preview horizon (1.6 s), 5 mm ZMP margin (scaled
    /// down with the leg on small robots).
    ///
    /// The servo robot preset ([`Biped11Params::servo_robot`], recognised by its name
    /// [`SERVO_ROBOT_NAME`](crate::model::biped11::SERVO_ROBOT_NAME)) walks slower and lower than that
    /// scaling: step period 0.55 s and pelvis at 0.155 m (0.83 l above the ankle). The scaled 0.39 s period
    /// with the pelvis at 92 % of the leg swings the knee at 9.3 rad/s (the legs come close to straight as
    /// the wide hips sway), beyond its 5.2 rad/s servos; with these the peaks are 4.4 rad/s (hip pitch) and
    /// 0.63 N·m (hip roll) against 5.2 rad/s and 1.5 N·m (test `servo_preset_default_walk_is_within_its_servos`).
    pub fn for_biped(biped: &Biped11Params) -> Self {
        let leg = biped.l4 + biped.l5;
        let (step_period, pelvis_height) = if biped.name == crate::model::biped11::SERVO_ROBOT_NAME
        {
            (0.55, biped.ankle_height + 0.125)
        } else {
            (0.9 * sqrt(leg / 0.8), biped.ankle_height + 0.92 * leg)
        };
        Self {
            step_length: 0.3 * leg,
            step_height: 0.06 * leg,
            step_period,
            double_support_fraction: 0.2,
            pelvis_height,
            lateral_sway: 1.0,
            torso_pitch: 0.0,
            steps: 6,
            sample_rate: 200.0,
            settle_time: PreviewOptions::default().horizon,
            zmp_margin: (0.005 * leg / 0.8).min(0.005),
            preview: PreviewOptions::default(),
            interrupt: crate::interrupt::Interrupt::never(),
        }
    }

    fn bad(name: &str, value: Real, reason: &'static str) -> Error {
        Error::InvalidParameter {
            name: format!("WalkParams.{name}"),
            value,
            reason,
        }
    }

    /// Checks the parameters against the biped they are for; the error names the parameter at fault.
    pub fn validate(&self, biped: &Biped11Params) -> Result<()> {
        let finite_pos = [
            ("step_period", self.step_period),
            ("pelvis_height", self.pelvis_height),
            ("sample_rate", self.sample_rate),
        ];
        for (name, x) in finite_pos {
            if !x.is_finite() || x <= 0.0 {
                return Err(Self::bad(name, x, "must be finite and > 0"));
            }
        }
        for (name, x) in [
            ("step_length", self.step_length),
            ("step_height", self.step_height),
            ("settle_time", self.settle_time),
            ("zmp_margin", self.zmp_margin),
        ] {
            if !x.is_finite() || x < 0.0 {
                return Err(Self::bad(name, x, "must be finite and ≥ 0"));
            }
        }
        if !(0.0..1.0).contains(&self.double_support_fraction) {
            return Err(Self::bad(
                "double_support_fraction",
                self.double_support_fraction,
                "must be in [0, 1)",
            ));
        }
        if !(0.0..=1.0).contains(&self.lateral_sway) {
            return Err(Self::bad(
                "lateral_sway",
                self.lateral_sway,
                "must be in [0, 1]",
            ));
        }
        if !self.torso_pitch.is_finite() || self.torso_pitch.abs() > crate::math::deg(45.0) {
            return Err(Self::bad(
                "torso_pitch",
                self.torso_pitch,
                "must be within ±45°",
            ));
        }
        if self.steps == 0 {
            return Err(Self::bad("steps", 0.0, "at least one step"));
        }
        if self.steps > 10_000 {
            return Err(Self::bad(
                "steps",
                self.steps as Real,
                "at most 10 000 steps",
            ));
        }
        if self.sample_rate > 10_000.0 {
            return Err(Self::bad("sample_rate", self.sample_rate, "at most 10 kHz"));
        }
        // Bounds of their own first, so that the sample-count check below blames the count, not a period of
        // 1e300 s.
        if self.step_period > 60.0 {
            return Err(Self::bad("step_period", self.step_period, "at most 60 s"));
        }
        if self.settle_time > 3600.0 {
            return Err(Self::bad("settle_time", self.settle_time, "at most 3600 s"));
        }
        let samples = self.duration() * self.sample_rate;
        if samples > 5.0e6 {
            return Err(Self::bad(
                "steps",
                self.steps as Real,
                "the walk (steps × step_period at sample_rate) would exceed 5 million samples",
            ));
        }
        let ss = self.step_period * (1.0 - self.double_support_fraction);
        if ss * self.sample_rate < 4.0 {
            return Err(Self::bad(
                "step_period",
                self.step_period,
                "single support shorter than 4 samples",
            ));
        }
        self.validate_reach(biped)
    }

    /// The part of [`WalkParams::validate`] that depends on the biped: the legs' reach and the ZMP reference
    /// inside the stance foot.
    fn validate_reach(&self, biped: &Biped11Params) -> Result<()> {
        // Reach: the hip-to-ankle distance must stay between the folded (knee at its limit) and the straight leg.
        let (l4, l5) = (biped.l4.min(biped.l9), biped.l5.min(biped.l10));
        let longest = l4 + l5;
        let knee_max = biped.limits.knee.upper.min(crate::math::consts::PI);
        let shortest = sqrt(l4 * l4 + l5 * l5 + 2.0 * l4 * l5 * cos(knee_max));
        let hip_to_ankle = self.pelvis_height - biped.ankle_height;
        if hip_to_ankle > longest {
            return Err(Self::bad(
                "pelvis_height",
                self.pelvis_height,
                "higher than the straight legs reach",
            ));
        }
        // Feet are at most a step length apart in double support: each at L/2 from below the pelvis.
        let stretch =
            sqrt(hip_to_ankle * hip_to_ankle + 0.25 * self.step_length * self.step_length);
        if stretch > longest * 0.999 {
            return Err(Self::bad(
                "step_length",
                self.step_length,
                "longer than the legs can reach at this pelvis height",
            ));
        }
        if hip_to_ankle - self.step_height < shortest * 1.001 {
            return Err(Self::bad(
                "step_height",
                self.step_height,
                "foot clearance above what the folded leg can reach",
            ));
        }
        // The ZMP reference must lie inside the stance foot with the margin.
        let half_w = 0.5 * biped.foot_width;
        let l2 = biped.l2.min(biped.l7);
        if self.zmp_margin >= half_w {
            return Err(Self::bad(
                "zmp_margin",
                self.zmp_margin,
                "must be less than half the foot width: no ZMP reference fits inside the stance foot",
            ));
        }
        if (1.0 - self.lateral_sway) * l2 > half_w - self.zmp_margin {
            return Err(Self::bad(
                "lateral_sway",
                self.lateral_sway,
                "too small: the ZMP reference would leave the stance foot",
            ));
        }
        Ok(())
    }

    /// Duration of the weight shift before the first step and after the last (s): half a step period.
    pub fn shift_time(&self) -> Real {
        0.5 * self.step_period
    }

    /// Total duration of the walk (s): settling, weight shift, `steps + 1` steps, weight shift, settling.
    pub fn duration(&self) -> Real {
        2.0 * (self.settle_time + self.shift_time()) + (self.steps as Real + 1.0) * self.step_period
    }
}

/// One footprint of the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Footstep {
    /// `Support::Left` for a left footprint, `Support::Right` for a right one.
    pub foot: Support,
    /// Position of the sole frame on the floor (x, y).
    pub position: Point2,
    /// When the foot lands there (s); 0 for the initial stance.
    pub time: Real,
}

/// The task-space plan, one entry per sample.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TaskPlan {
    /// Sampling time (s).
    pub dt: Real,
    /// Sample times (s).
    pub time: Vec<Real>,
    /// Support phase of each sample.
    pub support: Vec<Support>,
    /// Footprints in order (the two initial ones first).
    pub footsteps: Vec<Footstep>,
    /// Left sole pose in the world.
    pub left_sole: Vec<SE3>,
    /// Right sole pose in the world.
    pub right_sole: Vec<SE3>,
    /// ZMP reference on the floor.
    pub zmp_reference: Vec<Point2>,
    /// CoM of the cart-table model (world; z constant).
    pub com: Vec<[Real; 3]>,
    /// CoM velocity of the cart-table model.
    pub com_velocity: Vec<[Real; 3]>,
    /// CoM acceleration of the cart-table model.
    pub com_acceleration: Vec<[Real; 3]>,
    /// ZMP of the cart-table model.
    pub cart_zmp: Vec<Point2>,
    /// The support polygons (convex hull of the feet on the ground, counter-clockwise), one per stretch of
    /// samples over which the feet on the ground do not move, in order. [`TaskPlan::support_polygon`] gives
    /// the one of a sample.
    pub support_polygons: Vec<Vec<Point2>>,
    /// For each sample, the index of its support polygon in `support_polygons`.
    pub support_polygon_index: Vec<usize>,
    /// Height of the CoM above the floor used by the cart-table model (m).
    pub com_height: Real,
}

impl TaskPlan {
    /// Empties every per-sample series, keeping (and growing to `n` samples) their storage; the footsteps and
    /// the support polygons are left to the planner.
    fn clear_and_reserve(&mut self, n: usize) {
        for v in [&mut self.left_sole, &mut self.right_sole] {
            v.clear();
            v.reserve_exact(n);
        }
        for v in [&mut self.zmp_reference, &mut self.cart_zmp] {
            v.clear();
            v.reserve_exact(n);
        }
        for v in [
            &mut self.com,
            &mut self.com_velocity,
            &mut self.com_acceleration,
        ] {
            v.clear();
            v.reserve_exact(n);
        }
        self.time.clear();
        self.time.reserve_exact(n);
        self.support.clear();
        self.support.reserve_exact(n);
        self.support_polygon_index.clear();
        self.support_polygon_index.reserve_exact(n);
    }

    /// The support polygon of sample `i` (counter-clockwise; empty if `i` is out of range).
    pub fn support_polygon(&self, i: usize) -> &[Point2] {
        self.support_polygon_index
            .get(i)
            .and_then(|&k| self.support_polygons.get(k))
            .map_or(&[], |p| p.as_slice())
    }
}

/// The swing foot at phase `s` ∈ [0, 1] of its swing from `from` to `to`: the floor position along the
/// minimum-jerk profile ([`min_jerk`]) and the height `step_height · lift(s)` ([`lift`]). One rule for the batch
/// planner and the streaming planner (`gait::stream`), which must agree bit for bit.
pub(crate) fn swing_foot(from: &Point2, to: &Point2, s: Real, step_height: Real) -> (Point2, Real) {
    let b = min_jerk(s);
    let p = [
        from[0] + (to[0] - from[0]) * b,
        from[1] + (to[1] - from[1]) * b,
    ];
    (p, step_height * lift(s))
}

/// Smooth 0 → 1 blend with zero velocity and acceleration at both ends (minimum jerk): `10s³ − 15s⁴ + 6s⁵`.
#[inline]
pub fn min_jerk(s: Real) -> Real {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Swing height profile `64 s³ (1 − s)³`: 0 with zero velocity and acceleration at both ends, 1 at mid-swing.
#[inline]
pub fn lift(s: Real) -> Real {
    let s = s.clamp(0.0, 1.0);
    let u = s * (1.0 - s);
    64.0 * u * u * u
}

/// Corners of a sole's rectangle on the floor, for a sole frame at `(x, y)` with yaw 0.
pub fn foot_corners(biped: &Biped11Params, p: Point2) -> [Point2; 4] {
    let back = -biped.heel_to_ankle;
    let front = biped.foot_length - biped.heel_to_ankle;
    let w = 0.5 * biped.foot_width;
    [
        [p[0] + back, p[1] - w],
        [p[0] + front, p[1] - w],
        [p[0] + front, p[1] + w],
        [p[0] + back, p[1] + w],
    ]
}

/// Plans footsteps, sole trajectories, the ZMP reference and the cart-table CoM. `com_height` is the CoM height
/// above the floor for the cart-table model (the full-model CoM at the nominal posture). A one-shot
/// convenience: [`GaitPlanner`](super::GaitPlanner) plans the whole walk into reused storage.
pub fn plan_task_space(
    biped: &Biped11Params,
    params: &WalkParams,
    com_height: Real,
) -> Result<TaskPlan> {
    params.validate(biped)?;
    let mut plan = TaskPlan::default();
    fill_task_plan(
        biped,
        params,
        com_height,
        &mut plan,
        &mut TaskWorkspace::default(),
    )?;
    Ok(plan)
}

/// The reusable memory of the task-space plan besides the plan itself: the ZMP reference by axis, the preview
/// terms, the cart-table trajectories and the last preview controller (kept while the sampling time, the CoM
/// height and the options stay the same: its design is deterministic, so reusing it changes no number).
#[derive(Default)]
pub(crate) struct TaskWorkspace {
    zmp_x: Vec<Real>,
    zmp_y: Vec<Real>,
    preview: [Vec<Real>; 2],
    cart: [CartTrajectory; 2],
    controller: Option<(PreviewOptions, PreviewController)>,
}

/// The preview controller for `dt`, `com_height` and `options`: the one kept in `slot` if it was designed for
/// them, else a new one (kept there).
fn controller<'c>(
    slot: &'c mut Option<(PreviewOptions, PreviewController)>,
    dt: Real,
    com_height: Real,
    options: &PreviewOptions,
) -> Result<&'c PreviewController> {
    let kept = match slot.take() {
        Some((o, c)) if o == *options && c.dt == dt && c.z_c == com_height && c.g == GRAVITY => {
            (o, c)
        }
        _ => (
            *options,
            PreviewController::new(dt, com_height, GRAVITY, options)?,
        ),
    };
    Ok(&slot.insert(kept).1)
}

/// The timing of a walk's phases and where its feet go (from validated parameters), for
/// [`Timeline::sample`].
struct Timeline<'a> {
    params: &'a WalkParams,
    /// Footprints: the initial pair, then the swings in order.
    footsteps: &'a [Footstep],
    /// End of the quiet standing at the start (s).
    t_quiet: Real,
    /// Start of the first swing (s).
    t_first: Real,
    /// End of the last step (s).
    t_last: Real,
    /// Weight-shift duration (s).
    shift: Real,
    /// Single support of one step (s).
    t_ss: Real,
    /// Double support of one step (s).
    t_ds: Real,
    /// Sampling time (s).
    dt: Real,
    /// Sole frame to sole centre along x (m).
    foot_centre: Real,
}

/// Where the feet are and the ZMP reference at one sample.
struct SampleState {
    support: Support,
    left: Point2,
    right: Point2,
    /// Heights of the soles above the floor.
    lz: Real,
    rz: Real,
    zmp: Point2,
}

/// The feet placed by the swings landed so far (`landed` of them): the swing index only grows with time, so
/// each landing is applied once (re-walking all landed swings at every sample made planning quadratic in the
/// number of steps: 4 s for 5,000 steps).
struct Landed {
    landed: usize,
    left: Point2,
    right: Point2,
}

impl Timeline<'_> {
    fn n_swings(&self) -> usize {
        self.params.steps + 1
    }

    /// The ZMP reference over the sole of a foot at `p`.
    fn zmp_of(&self, p: Point2) -> Point2 {
        [p[0] + self.foot_centre, self.params.lateral_sway * p[1]]
    }

    /// The state of the walk at time `t`, the samples taken in time order.
    fn sample(&self, t: Real, placed: &mut Landed) -> SampleState {
        let footsteps = self.footsteps;
        let n_swings = self.n_swings();
        let step_period = self.params.step_period;
        // Which swing are we in (0 = before the first)?
        let rel = t - self.t_first;
        let (left, right) = (footsteps[0].position, footsteps[1].position);
        if rel < 0.0 {
            // Starting phase: quiet standing, then the ZMP moves from the midline over the left foot (the first
            // stance foot).
            let s = min_jerk((t - self.t_quiet) / self.shift);
            let target = self.zmp_of(left);
            return SampleState {
                support: Support::Double,
                left,
                right,
                lz: 0.0,
                rz: 0.0,
                zmp: [target[0] * s, target[1] * s],
            };
        }
        // Swings that have landed so far.
        let k = ((rel / step_period) as usize + 1).min(n_swings + 1);
        while placed.landed < (k - 1).min(n_swings) {
            let fs = &footsteps[2 + placed.landed];
            match fs.foot {
                Support::Left => placed.left = fs.position,
                _ => placed.right = fs.position,
            }
            placed.landed += 1;
        }
        let (mut left, mut right) = (placed.left, placed.right);
        if k > n_swings {
            // Closing phase: the ZMP moves from the last stance foot back between the ankles, then quiet
            // standing — where the walk started (the same posture: the CoM over the ankles, no ankle torque).
            let s = min_jerk((t - self.t_last) / self.shift);
            let last = footsteps[2 + n_swings - 1];
            let from = match last.foot {
                Support::Left => self.zmp_of(right),
                _ => self.zmp_of(left),
            };
            let mid = [0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1])];
            return SampleState {
                support: Support::Double,
                left,
                right,
                lz: 0.0,
                rz: 0.0,
                zmp: [
                    from[0] + (mid[0] - from[0]) * s,
                    from[1] + (mid[1] - from[1]) * s,
                ],
            };
        }
        let swing = footsteps[1 + k];
        let phase = rel - (k as Real - 1.0) * step_period;
        let stance_pos = match swing.foot {
            Support::Left => right,
            _ => left,
        };
        let (mut lz, mut rz) = (0.0, 0.0);
        let (support, zmp);
        if phase < self.t_ss {
            support = if swing.foot == Support::Right {
                Support::Left
            } else {
                Support::Right
            };
            let s = phase / self.t_ss;
            let from = match swing.foot {
                Support::Left => left,
                _ => right,
            };
            let (p, z) = swing_foot(&from, &swing.position, s, self.params.step_height);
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
            // Double support ending the step: the ZMP moves from the old stance foot to the one that just
            // landed (the next stance foot); after the closing swing it stays for the closing phase.
            support = Support::Double;
            match swing.foot {
                Support::Left => left = swing.position,
                _ => right = swing.position,
            }
            let s = min_jerk((phase - self.t_ss) / self.t_ds.max(self.dt));
            let from = self.zmp_of(stance_pos);
            let to = if k < n_swings {
                self.zmp_of(swing.position)
            } else {
                from
            };
            zmp = [
                from[0] + (to[0] - from[0]) * s,
                from[1] + (to[1] - from[1]) * s,
            ];
        }
        SampleState {
            support,
            left,
            right,
            lz,
            rz,
            zmp,
        }
    }
}

/// Footprints: the initial pair, then alternating swings starting with the right foot, then the closing one;
/// into `footsteps` (cleared first).
fn place_footsteps(
    biped: &Biped11Params,
    params: &WalkParams,
    t_first: Real,
    t_ss: Real,
    footsteps: &mut Vec<Footstep>,
) {
    let l = params.step_length;
    let (yl, yr) = (biped.l2, -biped.l7);
    footsteps.clear();
    footsteps.push(Footstep {
        foot: Support::Left,
        position: [0.0, yl],
        time: 0.0,
    });
    footsteps.push(Footstep {
        foot: Support::Right,
        position: [0.0, yr],
        time: 0.0,
    });
    let n_swings = params.steps + 1;
    for k in 1..=n_swings {
        let foot = if k % 2 == 1 {
            Support::Right
        } else {
            Support::Left
        };
        let x = if k <= params.steps {
            k as Real * l
        } else {
            params.steps as Real * l
        };
        let y = if foot == Support::Left { yl } else { yr };
        let land = t_first + (k as Real - 1.0) * params.step_period + t_ss;
        footsteps.push(Footstep {
            foot,
            position: [x, y],
            time: land,
        });
    }
}

/// The task-space plan of validated `params` into `plan`, reusing the storage of its vectors and of `ws`
/// (every field is overwritten; on error the contents are unspecified). Allocates nothing when `plan` and
/// `ws` hold a plan of the same size.
pub(crate) fn fill_task_plan(
    biped: &Biped11Params,
    params: &WalkParams,
    com_height: Real,
    plan: &mut TaskPlan,
    ws: &mut TaskWorkspace,
) -> Result<()> {
    if !com_height.is_finite() || com_height <= 0.0 {
        return Err(Error::InvalidParameter {
            name: String::from("com_height"),
            value: com_height,
            reason: "must be finite and > 0",
        });
    }
    let dt = 1.0 / params.sample_rate;
    let t_ds = params.step_period * params.double_support_fraction;
    let t_ss = params.step_period - t_ds;
    let shift = params.shift_time();
    // Phase boundaries: quiet standing until t_quiet, weight shift until t_first (first swing), swings until
    // t_last, weight shift back until t_back, quiet standing to the end.
    let t_quiet = params.settle_time;
    let t_first = t_quiet + shift;
    let t_last = t_first + (params.steps as Real + 1.0) * params.step_period;
    place_footsteps(biped, params, t_first, t_ss, &mut plan.footsteps);

    // With the feature `f32` a walk within a thousandth of a sample of a whole number of samples counts as
    // that number (the round-off of `duration / dt` is ~1e-4 sample there: it would add a sample that the
    // `f64` plan does not have).
    let n = libm_ceil(params.duration() / dt - crate::math::by_precision(0.0, 1e-3)) as usize + 1;
    plan.dt = dt;
    plan.com_height = com_height;
    plan.clear_and_reserve(n);
    let (zx, zy) = (&mut ws.zmp_x, &mut ws.zmp_y);
    zx.clear();
    zx.reserve(n);
    zy.clear();
    zy.reserve(n);
    let timeline = Timeline {
        params,
        footsteps: &plan.footsteps,
        t_quiet,
        t_first,
        t_last,
        shift,
        t_ss,
        t_ds,
        dt,
        foot_centre: 0.5 * biped.foot_length - biped.heel_to_ankle,
    };
    let mut last_corners: Option<(usize, [Point2; 8])> = None;
    let mut hull = [[0.0; 2]; 16];
    // The support polygons kept so far; the inner vectors of an earlier plan are reused.
    let mut polygons = 0usize;
    let mut placed = Landed {
        landed: 0,
        left: plan.footsteps[0].position,
        right: plan.footsteps[1].position,
    };
    for i in 0..n {
        if i % 1024 == 0 && params.interrupt.is_raised() {
            return Err(Error::Interrupted {
                during: "gait planning",
            });
        }
        let t = i as Real * dt;
        let s = timeline.sample(t, &mut placed);
        let mut pts = [[0.0; 2]; 8];
        let mut count = 0;
        for (foot, p) in [(Support::Left, s.left), (Support::Right, s.right)] {
            if s.support == Support::Double || s.support == foot {
                pts[count..count + 4].copy_from_slice(&foot_corners(biped, p));
                count += 4;
            }
        }
        // The feet on the ground move only at the phase switches: the hull is recomputed only then.
        if last_corners.as_ref() != Some(&(count, pts)) {
            let hull_len = convex_hull_fixed(&pts[..count], &mut hull);
            last_corners = Some((count, pts));
            match plan.support_polygons.get_mut(polygons) {
                Some(p) => {
                    p.clear();
                    p.extend_from_slice(&hull[..hull_len]);
                }
                None => plan.support_polygons.push(hull[..hull_len].to_vec()),
            }
            polygons += 1;
        }
        plan.support_polygon_index.push(polygons - 1);
        plan.time.push(t);
        plan.support.push(s.support);
        plan.left_sole.push(SE3::from_translation(Vector3::new(
            s.left[0], s.left[1], s.lz,
        )));
        plan.right_sole.push(SE3::from_translation(Vector3::new(
            s.right[0], s.right[1], s.rz,
        )));
        plan.zmp_reference.push(s.zmp);
        zx.push(s.zmp[0]);
        zy.push(s.zmp[1]);
    }
    plan.support_polygons.truncate(polygons);
    let (zx, zy) = (&ws.zmp_x, &ws.zmp_y);
    let ctl = controller(&mut ws.controller, dt, com_height, &params.preview)?;
    ctl.track_pair_into(zx, zy, &mut ws.preview, &mut ws.cart)?;
    let [cx, cy] = &ws.cart;
    for i in 0..n {
        plan.com.push([cx.com[i], cy.com[i], com_height]);
        plan.com_velocity
            .push([cx.com_velocity[i], cy.com_velocity[i], 0.0]);
        plan.com_acceleration
            .push([cx.com_acceleration[i], cy.com_acceleration[i], 0.0]);
        plan.cart_zmp.push([cx.zmp[i], cy.zmp[i]]);
    }
    Ok(())
}

/// Standard gravity of the cart-table model (m/s²): the models' own default.
const GRAVITY: Real = crate::model::STANDARD_GRAVITY;

fn libm_ceil(x: Real) -> Real {
    let f = x - (x % 1.0);
    if f < x {
        f + 1.0
    } else {
        f
    }
}
