//! The walking controller behind the C ABI: `bipedyn_control`'s [`WalkingController`] built once, then ticked
//! with the measurements as C passes them (arrays or NULL), its output flattened into a plain C struct.

use bipedyn_control::controller::{
    ControllerOptions, Fault, LimitPolicy, Measurement, Refusal, State, TickInput, TickOutput,
    WalkingController,
};
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::math::Real;

use crate::ffi::BIPEDYN_NQ;
use crate::robot::{support_code, Biped, PlannedWalk};
use crate::status::Status;

/// The controller's options as C sees them (angles in rad, times in s); see `ControllerOptions`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerOptionsC {
    /// How far a measured position may lie outside its joint range before a fault (rad, ≥ 0).
    pub range_tolerance: f64,
    /// Largest |measured − reference| position before a fault (rad, > 0; infinity: no check).
    pub tracking_bound: f64,
    /// Longest time between two ticks before a fault (s, > 0).
    pub max_tick_interval: f64,
    /// Consecutive ticks without positions tolerated before a fault.
    pub max_missing_ticks: u32,
    /// Largest tilt of the measured torso from the reference before a fault (rad, > 0; infinity: no check).
    pub tilt_bound: f64,
    /// Duration of the slow-down of a stop and the speed-up of a resume (s, > 0).
    pub stop_ramp: f64,
    /// A plan beyond the model's speed or torque limits: `BIPEDYN_LIMITS_REJECT` (0) refuses it at
    /// construction, `BIPEDYN_LIMITS_CLAMP` (1) accepts it and clamps the commands (reported per tick).
    pub limit_policy: i32,
}

impl ControllerOptionsC {
    /// The C view of `o`.
    pub fn from_options(o: &ControllerOptions) -> Self {
        Self {
            range_tolerance: f64::from(o.range_tolerance),
            tracking_bound: f64::from(o.tracking_bound),
            max_tick_interval: f64::from(o.max_tick_interval),
            max_missing_ticks: o.max_missing_ticks,
            tilt_bound: f64::from(o.tilt_bound),
            stop_ramp: f64::from(o.stop_ramp),
            limit_policy: match o.limit_policy {
                LimitPolicy::Reject => 0,
                LimitPolicy::Clamp => 1,
            },
        }
    }

    /// The options (checked by the controller's constructor), or [`Status::InvalidParameter`] for an unknown
    /// limit policy.
    pub fn to_options(&self) -> Result<ControllerOptions, Status> {
        Ok(ControllerOptions {
            range_tolerance: self.range_tolerance as Real,
            tracking_bound: self.tracking_bound as Real,
            max_tick_interval: self.max_tick_interval as Real,
            max_missing_ticks: self.max_missing_ticks,
            tilt_bound: self.tilt_bound as Real,
            stop_ramp: self.stop_ramp as Real,
            limit_policy: match self.limit_policy {
                0 => LimitPolicy::Reject,
                1 => LimitPolicy::Clamp,
                _ => return Err(Status::InvalidParameter),
            },
        })
    }
}

/// One tick's commands as C sees them; see `TickOutput`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickOutputC {
    /// The tick's time (s).
    pub time: f64,
    /// The walk time of the reference (s).
    pub walk_time: f64,
    /// `BIPEDYN_STATE_STANDING` (0), `_WALKING` (1), `_STOPPING` (2), `_HOLD` (3), `_FAULT` (4).
    pub state: i32,
    /// In state FAULT, why: a `BIPEDYN_FAULT_*` code (`BIPEDYN_FAULT_NONE` = 0 otherwise).
    pub fault: i32,
    /// The joint of an out-of-range or tracking fault, the entry of a non-finite measurement; −1 otherwise.
    pub fault_index: i32,
    /// Which measurement was non-finite: `BIPEDYN_MEASUREMENT_TIME` (0), `_POSITION` (1), `_VELOCITY` (2),
    /// `_ORIENTATION` (3); −1 otherwise.
    pub fault_measurement: i32,
    /// Soles on the ground: `BIPEDYN_SUPPORT_DOUBLE` (0), `_LEFT` (1), `_RIGHT` (2).
    pub support: i32,
    /// Position targets (rad).
    pub position: [f64; BIPEDYN_NQ],
    /// Velocity targets (rad/s).
    pub velocity: [f64; BIPEDYN_NQ],
    /// Feedforward torques from the inverse dynamics of the current support (N·m).
    pub torque: [f64; BIPEDYN_NQ],
    /// Measured minus reference position (rad; 0 without a measurement).
    pub tracking_error: [f64; BIPEDYN_NQ],
    /// Joints whose position target was clamped into the joint range (bit `k` for joint `k`).
    pub clamped_position: u32,
    /// Joints whose velocity target was clamped to the velocity limit.
    pub clamped_velocity: u32,
    /// Joints whose feedforward torque was clamped to the effort limit.
    pub clamped_torque: u32,
    /// Consecutive ticks without positions so far.
    pub missing_ticks: u32,
}

fn to_f64(x: &[Real; NQ]) -> [f64; NQ] {
    let mut out = [0.0; NQ];
    for (o, v) in out.iter_mut().zip(x) {
        *o = f64::from(*v);
    }
    out
}

fn index(i: usize) -> i32 {
    i32::try_from(i).unwrap_or(i32::MAX)
}

/// The state code, the fault code, its index and its measurement.
fn state_codes(s: &State) -> (i32, i32, i32, i32) {
    let f = match s {
        State::Standing => return (0, 0, -1, -1),
        State::Walking => return (1, 0, -1, -1),
        State::Stopping => return (2, 0, -1, -1),
        State::Hold => return (3, 0, -1, -1),
        State::Fault(f) => f,
    };
    let (fault, idx, m) = match f {
        Fault::NonFinite { what, index: i } => {
            let m = match what {
                Measurement::Time => 0,
                Measurement::Position => 1,
                Measurement::Velocity => 2,
                Measurement::Orientation => 3,
            };
            (1, index(*i), m)
        }
        Fault::MissingMeasurement { .. } => (2, -1, -1),
        Fault::TimeBackwards { .. } => (3, -1, -1),
        Fault::LateTick { .. } => (4, -1, -1),
        Fault::OutOfRange { joint, .. } => (5, index(*joint), -1),
        Fault::TrackingError { joint, .. } => (6, index(*joint), -1),
        Fault::BadOrientation { .. } => (7, -1, -1),
        Fault::Tilt { .. } => (8, -1, -1),
        Fault::Reference => (9, -1, -1),
        Fault::Dynamics { .. } => (10, -1, -1),
    };
    (4, fault, idx, m)
}

impl TickOutputC {
    /// The C view of `o`.
    pub fn from_output(o: &TickOutput) -> Self {
        let (state, fault, fault_index, fault_measurement) = state_codes(&o.state);
        Self {
            time: f64::from(o.time),
            walk_time: f64::from(o.walk_time),
            state,
            fault,
            fault_index,
            fault_measurement,
            support: support_code(o.support),
            position: to_f64(&o.position),
            velocity: to_f64(&o.velocity),
            torque: to_f64(&o.torque),
            tracking_error: to_f64(&o.tracking_error),
            clamped_position: u32::from(o.clamped_position),
            clamped_velocity: u32::from(o.clamped_velocity),
            clamped_torque: u32::from(o.clamped_torque),
            missing_ticks: o.missing_ticks,
        }
    }
}

/// The status of a refused request.
pub fn refusal(r: Refusal) -> Status {
    match r {
        Refusal::Holding => Status::RefusedHolding,
        Refusal::CannotRestart => Status::RefusedCannotRestart,
        Refusal::NotWalking => Status::RefusedNotWalking,
    }
}

/// The walking controller of a biped and a planned walk.
pub struct Controller {
    /// The controller (it owns a copy of the walk).
    pub inner: WalkingController,
}

impl Controller {
    /// Builds the controller (the walk is copied: the walk handle may be freed afterwards).
    pub fn new(
        biped: &Biped,
        walk: &PlannedWalk,
        options: &ControllerOptionsC,
    ) -> Result<Self, Status> {
        let options = options.to_options()?;
        // The controller keeps a copy of the walk (and builds its own model and workspace).
        crate::robot::require_free(
            crate::robot::walk_bytes(walk.len()).saturating_add(crate::robot::BIPED_BYTES),
        )?;
        Ok(Self {
            inner: WalkingController::new(&biped.params, &walk.walk, &options)?,
        })
    }

    /// One tick. Returns the output and [`Status::ControllerFault`] when the controller is in a fault state
    /// (the output then holds the hold commands, to be applied).
    pub fn tick(
        &mut self,
        time: Real,
        q: Option<[Real; NQ]>,
        qd: Option<[Real; NQ]>,
        imu: Option<[Real; 4]>,
    ) -> (TickOutputC, Status) {
        let out = self.inner.tick(&TickInput { time, q, qd, imu });
        let c = TickOutputC::from_output(out);
        let s = if matches!(out.state, State::Fault(_)) {
            Status::ControllerFault
        } else {
            Status::Ok
        };
        (c, s)
    }
}
