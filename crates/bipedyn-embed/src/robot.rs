//! The safe Rust side of the C ABI: what each handle owns and what it computes. [`crate::ffi`] checks pointers
//! and lengths and converts between C's `double` and the library's [`Real`]; the numerics are the core's.

use alloc::boxed::Box;
use core::alloc::Layout;

use bipedyn_core::gait::dynamics::Walk;
use bipedyn_core::gait::plan::{Support, WalkParams};
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::{Biped11Params, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::{Data, FrameIndex, Model, SE3};

use crate::ffi::BIPEDYN_NQ;
use crate::status::Status;
use bipedyn_control::servo::{ClampReport, HobbyServo, ServoBank};

/// Puts `value` on the heap, or [`Status::OutOfMemory`] if the heap cannot hold it (never an abort: `Box::new`
/// would call the allocation-error handler, and the fallible `Box::try_new` is not stable).
pub fn try_box<T>(value: T) -> Result<Box<T>, Status> {
    let layout = Layout::new::<T>();
    if layout.size() == 0 {
        // A zero-sized value takes no memory: `Box::new` does not allocate.
        return Ok(Box::new(value));
    }
    // SAFETY: the layout has a non-zero size, which is `alloc`'s only requirement.
    let ptr = unsafe { alloc::alloc::alloc(layout) }.cast::<T>();
    if ptr.is_null() {
        return Err(Status::OutOfMemory);
    }
    // SAFETY: `ptr` is a fresh block of the global allocator with `T`'s layout (so aligned and large enough),
    // written once here; `Box::from_raw` takes ownership of exactly such a block.
    unsafe {
        ptr.write(value);
        Ok(Box::from_raw(ptr))
    }
}

/// Heap bytes a planned walk of `samples` samples takes, with its planning scratch, as a pre-flight bound:
/// 180 scalars per sample plus 64 KiB. Measured on the servo robot (c/walk.c prints it): 2401 samples take
/// 2,775,473 bytes in double precision (144.5 doubles per sample), about half in single precision; the bound
/// leaves 25 % for the allocator's overhead and fragmentation.
pub fn walk_bytes(samples: usize) -> usize {
    samples
        .saturating_mul(180 * core::mem::size_of::<Real>())
        .saturating_add(64 << 10)
}

/// [`Status::OutOfMemory`] unless the static heap has `bytes` free. The model builder, the gait planner and the
/// controller's constructor allocate with the infallible `Vec` calls of the core (a failure there would end in
/// the allocation-error handler, which aborts): the constructors check this first, so that a walk too large for
/// the heap is a status. A pre-flight check, not a guarantee against fragmentation: size the heap with the
/// margin of [`walk_bytes`].
pub fn require_free(bytes: usize) -> Result<(), Status> {
    let s = crate::heap::ALLOCATOR.stats();
    let free = s.capacity.saturating_sub(s.bytes_in_use);
    if (free as u128) < bytes as u128 {
        Err(Status::OutOfMemory)
    } else {
        Ok(())
    }
}

/// Bytes checked free before building a biped (its model and Data take 47 kB in double precision).
pub(crate) const BIPED_BYTES: usize = 128 << 10;

/// The paper's 11-joint biped: its parameters, its model (fixed base at the torso) and the model's workspace.
pub struct Biped {
    /// The parameters the model was built from.
    pub params: Biped11Params,
    /// The model.
    pub model: Model,
    /// The workspace of the algorithms, allocated once (fallibly) here.
    pub data: Data,
    /// The sole frames, left then right.
    pub soles: [FrameIndex; 2],
}

/// Which sole (`BIPEDYN_LEFT` = 0, `BIPEDYN_RIGHT` = 1 in the header).
pub(crate) const LEFT: i32 = 0;
/// See [`LEFT`].
pub(crate) const RIGHT: i32 = 1;

impl Biped {
    /// Builds the model of `params` and its workspace.
    pub fn new(params: Biped11Params) -> Result<Self, Status> {
        require_free(BIPED_BYTES)?;
        let model = params.build()?;
        let data = Data::try_new(&model)?;
        let soles = [model.frame_id(LEFT_SOLE)?, model.frame_id(RIGHT_SOLE)?];
        Ok(Self {
            params,
            model,
            data,
            soles,
        })
    }

    /// Pose of a sole in the torso frame at the joint angles `q` (forward kinematics, eq. 2–3 of the paper).
    pub fn sole_pose(&mut self, side: i32, q: &[Real; NQ]) -> Result<SE3, Status> {
        let frame = match side {
            LEFT => self.soles[0],
            RIGHT => self.soles[1],
            _ => return Err(Status::InvalidParameter),
        };
        Ok(bipedyn_core::frame_placement(
            &self.model,
            &mut self.data,
            q,
            frame,
        )?)
    }

    /// Joint torques of the fixed-base model (torso held) by the recursive Newton–Euler algorithm (eq. 25).
    pub fn rnea(
        &mut self,
        q: &[Real; NQ],
        v: &[Real; NQ],
        a: &[Real; NQ],
    ) -> Result<[Real; NQ], Status> {
        let tau = bipedyn_core::rnea(&self.model, &mut self.data, q, v, a)?;
        let mut out = [0.0; NQ];
        for (o, t) in out.iter_mut().zip(tau.iter()) {
            *o = *t;
        }
        Ok(out)
    }
}

/// Walking parameters as C sees them: the fields of `WalkParams` a firmware sets (the preview-control
/// weights keep their defaults). Lengths in metres, times in seconds, angles in radians.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkParamsC {
    /// Distance between consecutive footprints along x (m).
    pub step_length: f64,
    /// Highest lift of the swing sole above the floor (m).
    pub step_height: f64,
    /// Duration of one step, single plus double support (s).
    pub step_period: f64,
    /// Fraction of the step in double support, in [0, 1).
    pub double_support_fraction: f64,
    /// Height of the pelvis above the floor (m).
    pub pelvis_height: f64,
    /// Sideways ZMP excursion, fraction of the distance to the stance sole centre, in [0, 1].
    pub lateral_sway: f64,
    /// Constant forward pitch of the torso (rad).
    pub torso_pitch: f64,
    /// Number of steps after the start (≥ 1); a closing step follows.
    pub steps: u32,
    /// Samples per second of the plan (Hz).
    pub sample_rate: f64,
    /// Quiet standing at the start and at the end (s).
    pub settle_time: f64,
    /// Smallest distance the ZMP keeps from the edge of the support polygon (m).
    pub zmp_margin: f64,
}

impl WalkParamsC {
    /// The C view of `p`.
    pub fn from_params(p: &WalkParams) -> Self {
        Self {
            step_length: f64::from(p.step_length),
            step_height: f64::from(p.step_height),
            step_period: f64::from(p.step_period),
            double_support_fraction: f64::from(p.double_support_fraction),
            pelvis_height: f64::from(p.pelvis_height),
            lateral_sway: f64::from(p.lateral_sway),
            torso_pitch: f64::from(p.torso_pitch),
            steps: u32::try_from(p.steps).unwrap_or(u32::MAX),
            sample_rate: f64::from(p.sample_rate),
            settle_time: f64::from(p.settle_time),
            zmp_margin: f64::from(p.zmp_margin),
        }
    }

    /// The defaults of `biped` ([`WalkParams::for_biped`]) with this view's fields; the core's
    /// [`WalkParams::validate`] checks them when the walk is planned.
    pub fn to_params(&self, biped: &Biped11Params) -> WalkParams {
        WalkParams {
            step_length: self.step_length as Real,
            step_height: self.step_height as Real,
            step_period: self.step_period as Real,
            double_support_fraction: self.double_support_fraction as Real,
            pelvis_height: self.pelvis_height as Real,
            lateral_sway: self.lateral_sway as Real,
            torso_pitch: self.torso_pitch as Real,
            steps: self.steps as usize,
            sample_rate: self.sample_rate as Real,
            settle_time: self.settle_time as Real,
            zmp_margin: self.zmp_margin as Real,
            ..WalkParams::for_biped(biped)
        }
    }
}

/// Which soles are on the ground, as C sees it.
pub fn support_code(s: Support) -> i32 {
    match s {
        Support::Double => 0,
        Support::Left => 1,
        Support::Right => 2,
    }
}

/// One sample of a planned walk, as C sees it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitSampleC {
    /// Time since the start of the walk (s).
    pub time: f64,
    /// Soles on the ground: `BIPEDYN_SUPPORT_DOUBLE` (0), `_LEFT` (1), `_RIGHT` (2).
    pub support: i32,
    /// Joint angles (rad), biped11 order.
    pub q: [f64; BIPEDYN_NQ],
    /// Joint velocities (rad/s).
    pub qd: [f64; BIPEDYN_NQ],
    /// Joint accelerations (rad/s²).
    pub qdd: [f64; BIPEDYN_NQ],
    /// Joint torques of the supported floating-base model (N·m): the planner's inverse dynamics.
    pub torque: [f64; BIPEDYN_NQ],
}

/// A planned walk (the gait planner's output with its dynamics).
pub struct PlannedWalk {
    /// The plan.
    pub walk: Walk,
}

fn to_f64<const N: usize>(x: &[Real; N]) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(x) {
        *o = f64::from(*v);
    }
    out
}

impl PlannedWalk {
    /// Plans a walk of `biped` (the gait planner of section VI.A, checked for stability).
    pub fn plan(biped: &Biped, params: &WalkParamsC) -> Result<Self, Status> {
        let params = params.to_params(&biped.params);
        params.validate(&biped.params)?;
        // The planner's own bound on the sample count (`MAX_WALK_SAMPLES`) is checked by `plan`; this one is
        // the heap's.
        let samples = params.duration() * params.sample_rate;
        if samples < 1e9 {
            require_free(walk_bytes(samples as usize + 2))?;
        }
        Ok(Self {
            walk: bipedyn_core::gait::dynamics::plan(&biped.params, &params)?,
        })
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.walk.plan.len()
    }

    /// Whether the plan has no samples.
    pub fn is_empty(&self) -> bool {
        self.walk.plan.is_empty()
    }

    /// Sample `i`, or [`Status::IndexOutOfRange`].
    pub fn sample(&self, i: usize) -> Result<GaitSampleC, Status> {
        let s = self.walk.plan.sample(i).ok_or(Status::IndexOutOfRange)?;
        let torque = self
            .walk
            .dynamics
            .torque
            .get(i)
            .ok_or(Status::IndexOutOfRange)?;
        Ok(GaitSampleC {
            time: f64::from(s.time),
            support: support_code(s.support),
            q: to_f64(&s.q),
            qd: to_f64(&s.qd),
            qdd: to_f64(&s.qdd),
            torque: to_f64(torque),
        })
    }
}

/// The servo calibrations of every joint (angle ⇄ pulse width) with the clamp report of the last conversion.
pub struct Servos {
    /// The calibrations.
    pub bank: ServoBank,
    /// The clamps of the last conversion (allocated once here).
    pub report: ClampReport,
}

/// What a conversion to pulses clamped: bit `k` for joint `k`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClampMasks {
    /// Joints whose angle was clamped to the joint range.
    pub range: u32,
    /// Joints whose pulse was clamped to the pulse limits.
    pub pulse: u32,
}

impl Servos {
    /// Typical hobby servos on every joint of `biped` (`ServoBank::for_biped`: 500–2500 µs, centre 1500 µs, the
    /// joint ranges of the model).
    pub fn for_biped(biped: &Biped) -> Result<Self, Status> {
        let bank = ServoBank::for_biped(&biped.params)?;
        let report = bank.new_report();
        Ok(Self { bank, report })
    }

    /// Pulse widths (µs) of the joint angles (rad), clamped per joint, and which joints were clamped.
    pub fn to_pulses(
        &mut self,
        angles: &[Real; NQ],
        pulses: &mut [Real; NQ],
    ) -> Result<ClampMasks, Status> {
        self.bank.to_pulses(angles, pulses, &mut self.report)?;
        let mut masks = ClampMasks::default();
        for (k, c) in self.report.joints().iter().enumerate() {
            masks.range |= u32::from(c.range.is_some()) << k;
            masks.pulse |= u32::from(c.pulse.is_some()) << k;
        }
        Ok(masks)
    }

    /// Joint angles (rad) of the pulse widths (µs), the exact inverse (no clamping).
    pub fn to_angles(&self, pulses: &[Real; NQ], angles: &mut [Real; NQ]) -> Result<(), Status> {
        Ok(self.bank.to_angles(pulses, angles)?)
    }
}

/// The hobby-servo model on every joint (`HobbyServo::servo_robot`: the servo robot's servos, 50 Hz PWM, 1 µs
/// command resolution): what a program can run its controller against instead of a robot.
pub struct ServoModels {
    /// One servo per joint, biped11 order.
    pub servos: [HobbyServo; NQ],
}

impl ServoModels {
    /// The servos at rest at `angles` (rad).
    pub fn new(angles: &[Real; NQ]) -> Result<Self, Status> {
        bipedyn_core::check::finite_slice("angles", angles)?;
        let mut servos: [HobbyServo; NQ] = core::array::from_fn(|_| HobbyServo::servo_robot());
        for (s, a) in servos.iter_mut().zip(angles) {
            s.reset(*a)?;
        }
        Ok(Self { servos })
    }

    /// Puts `commands` (rad) on the lines, advances every servo by `dt` (s, in (0, 10]) under `load` (N·m, or
    /// none) and returns what their sensors read (rad). Every input is checked before any servo moves.
    pub fn step(
        &mut self,
        commands: &[Real; NQ],
        dt: Real,
        load: Option<&[Real; NQ]>,
    ) -> Result<[Real; NQ], Status> {
        bipedyn_core::check::finite_slice("commands", commands)?;
        if let Some(l) = load {
            bipedyn_core::check::finite_slice("load", l)?;
        }
        bipedyn_core::check::positive("dt", dt)?;
        if dt > bipedyn_control::servo::model::MAX_STEP {
            return Err(Status::InvalidParameter);
        }
        let mut measured = [0.0; NQ];
        for (k, s) in self.servos.iter_mut().enumerate() {
            s.set_command(commands[k])?;
            s.step(dt, load.map_or(0.0, |l| l[k]))?;
            measured[k] = s.measured();
        }
        Ok(measured)
    }
}
