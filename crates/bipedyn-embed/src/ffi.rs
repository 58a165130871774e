//! The C ABI. Conventions (after rustls-ffi's): opaque handles made by `bipedyn_*_new`-style constructors
//! into an out-parameter and released by `bipedyn_*_free` (which accepts NULL); every other function returns a
//! [`Status`] and writes its results through out-parameters, only on success; every array comes with its
//! length, checked against the one required.
//!
//! What the library checks (each an error status, never undefined behaviour): NULL pointers, misaligned
//! pointers, wrong lengths, NaN and infinite inputs (by the core's checks), a handle of another kind or one
//! already freed (each handle starts with a tag that `free` clears). What it cannot check, and is the caller's
//! contract: a non-NULL pointer points to as many readable (or writable) elements as its length says, and a
//! handle pointer is one this library made (or NULL). Handles are not thread-safe: one thread at a time.

use alloc::boxed::Box;
use core::ffi::c_char;

use bipedyn_core::gait::walk::NQ;
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::Biped11Params;

use bipedyn_control::controller::ControllerOptions;

use crate::control::{refusal, Controller, ControllerOptionsC, TickOutputC};
use crate::heap::{HeapCounters, ALLOCATOR};
use crate::robot::{try_box, Biped, GaitSampleC, PlannedWalk, ServoModels, Servos, WalkParamsC};
use crate::status::Status;

/// Number of joints of biped11 (the length of every joint array).
pub const BIPEDYN_NQ: usize = 11;
const _: () = assert!(BIPEDYN_NQ == NQ);
/// `side` of `bipedyn_biped_sole_pose`: the left sole.
pub const BIPEDYN_LEFT: i32 = 0;
/// `side` of `bipedyn_biped_sole_pose`: the right sole.
pub const BIPEDYN_RIGHT: i32 = 1;
const _: () = assert!(BIPEDYN_LEFT == crate::robot::LEFT && BIPEDYN_RIGHT == crate::robot::RIGHT);
/// `support` of a sample: both soles on the ground.
pub const BIPEDYN_SUPPORT_DOUBLE: i32 = 0;
/// `support` of a sample: the left sole only.
pub const BIPEDYN_SUPPORT_LEFT: i32 = 1;
/// `support` of a sample: the right sole only.
pub const BIPEDYN_SUPPORT_RIGHT: i32 = 2;

/// A biped: its parameters, model and workspace (opaque).
#[allow(non_camel_case_types)]
pub struct bipedyn_biped {
    _private: [u8; 0],
}

/// A planned walk (opaque).
#[allow(non_camel_case_types)]
pub struct bipedyn_walk {
    _private: [u8; 0],
}

/// The servo calibrations of every joint (opaque).
#[allow(non_camel_case_types)]
pub struct bipedyn_servos {
    _private: [u8; 0],
}

/// What a handle of C type `Self` holds, and the tag that marks it.
trait Handle {
    /// The Rust value behind the handle.
    type Inner;
    /// The tag at the start of every live handle of this kind.
    const TAG: u64;
}

impl Handle for bipedyn_biped {
    type Inner = Biped;
    const TAG: u64 = u64::from_be_bytes(*b"bpd:bipd");
}

impl Handle for bipedyn_walk {
    type Inner = PlannedWalk;
    const TAG: u64 = u64::from_be_bytes(*b"bpd:walk");
}

/// The hobby-servo model of every joint (opaque).
#[allow(non_camel_case_types)]
pub struct bipedyn_servo_models {
    _private: [u8; 0],
}

impl Handle for bipedyn_servo_models {
    type Inner = ServoModels;
    const TAG: u64 = u64::from_be_bytes(*b"bpd:smod");
}

impl Handle for bipedyn_servos {
    type Inner = Servos;
    const TAG: u64 = u64::from_be_bytes(*b"bpd:srvo");
}

/// The memory behind every handle: the tag first, then the value. `repr(C)`: the tag is at offset 0 in every
/// kind of handle, so that reading it is defined whatever kind of handle C passed.
#[repr(C)]
struct Tagged<T> {
    tag: u64,
    value: T,
}

/// The tag written over a handle's when it is freed.
const FREED: u64 = u64::from_be_bytes(*b"bpd:free");

/// Boxes `value` as a new handle.
fn new_handle<H: Handle>(value: H::Inner) -> Result<*mut H, Status> {
    let b = try_box(Tagged { tag: H::TAG, value })?;
    Ok(Box::into_raw(b).cast::<H>())
}

/// The value behind `h` after checking NULL, alignment and the tag.
///
/// # Safety
/// `h` is NULL or a pointer this library returned as a handle (of any kind), not freed.
unsafe fn handle<'a, H: Handle>(h: *const H) -> Result<&'a mut H::Inner, Status> {
    if h.is_null() {
        return Err(Status::NullPointer);
    }
    let t = h.cast::<Tagged<H::Inner>>().cast_mut();
    if !t.is_aligned() || !h.cast::<u64>().is_aligned() {
        return Err(Status::Misaligned);
    }
    // SAFETY: by the contract `h` points to a live `Tagged<_>` of some kind, all of which start with a `u64`
    // tag (`repr(C)`), so reading a `u64` at `h` is defined.
    let tag = unsafe { h.cast::<u64>().read() };
    if tag != H::TAG {
        return Err(Status::InvalidHandle);
    }
    // SAFETY: the tag says the handle is a live `Tagged<H::Inner>`; handles are used by one thread at a time
    // (the documented contract), so this is the only reference for the call's duration.
    Ok(unsafe { &mut (*t).value })
}

/// Frees the handle `h` (nothing for NULL or a handle that is not of kind `H`).
///
/// # Safety
/// As for [`handle`].
unsafe fn free_handle<H: Handle>(h: *mut H) {
    // SAFETY: forwarded contract.
    if unsafe { handle(h) }.is_err() {
        return;
    }
    let t = h.cast::<Tagged<H::Inner>>();
    // SAFETY: `handle` checked that `t` is a live `Tagged<H::Inner>`, made by `Box::into_raw` in `new_handle`:
    // the tag is cleared (a second `free` of the same pointer, while the memory is not reused, is then refused)
    // and the box is rebuilt and dropped once.
    unsafe {
        (*t).tag = FREED;
        drop(Box::from_raw(t));
    }
}

/// Writes `value` to the out-parameter `out`.
///
/// # Safety
/// `out` is NULL or points to writable memory for one `T`.
unsafe fn write_out<T>(out: *mut T, value: T) -> Result<(), Status> {
    if out.is_null() {
        return Err(Status::NullPointer);
    }
    if !out.is_aligned() {
        return Err(Status::Misaligned);
    }
    // SAFETY: non-NULL and aligned; writable for one `T` by the contract. `write` does not drop the old
    // contents (which may be uninitialised).
    unsafe { out.write(value) };
    Ok(())
}

/// The out-parameter `out` checked (NULL, alignment) before any work is done.
fn check_out<T>(out: *mut T) -> Result<(), Status> {
    if out.is_null() {
        Err(Status::NullPointer)
    } else if !out.is_aligned() {
        Err(Status::Misaligned)
    } else {
        Ok(())
    }
}

/// The array `(ptr, len)` as a slice, after checking NULL, alignment and that `len == expected`.
///
/// # Safety
/// `ptr` is NULL or points to `len` readable `f64`.
unsafe fn input<'a>(ptr: *const f64, len: usize, expected: usize) -> Result<&'a [f64], Status> {
    if ptr.is_null() {
        return Err(Status::NullPointer);
    }
    if !ptr.is_aligned() {
        return Err(Status::Misaligned);
    }
    if len != expected {
        return Err(Status::WrongLength);
    }
    // SAFETY: non-NULL, aligned, `len` readable elements by the contract (and `len · 8` bytes fit in the
    // caller's object, hence in `isize`).
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// A joint array from C, in the library's precision. Values are not checked here: the core's functions check
/// finiteness and name the offending entry.
///
/// # Safety
/// As for [`input`].
unsafe fn joints(ptr: *const f64, len: usize) -> Result<[Real; NQ], Status> {
    // SAFETY: forwarded contract.
    let x = unsafe { input(ptr, len, NQ) }?;
    let mut out = [0.0; NQ];
    for (o, v) in out.iter_mut().zip(x) {
        *o = *v as Real;
    }
    Ok(out)
}

/// The writable array `(ptr, len)` as a slice, after checking NULL, alignment and `len == expected`.
///
/// # Safety
/// `ptr` is NULL or points to `len` writable `f64`.
unsafe fn output<'a>(ptr: *mut f64, len: usize, expected: usize) -> Result<&'a mut [f64], Status> {
    if ptr.is_null() {
        return Err(Status::NullPointer);
    }
    if !ptr.is_aligned() {
        return Err(Status::Misaligned);
    }
    if len != expected {
        return Err(Status::WrongLength);
    }
    // SAFETY: non-NULL, aligned, `len` writable elements by the contract, not aliased by the inputs (the
    // caller's contract: outputs are distinct arrays).
    Ok(unsafe { core::slice::from_raw_parts_mut(ptr, len) })
}

fn status(r: Result<(), Status>) -> Status {
    match r {
        Ok(()) => Status::Ok,
        Err(s) => s,
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Status, heap, precision.

/// A sentence describing `status` (a static NUL-terminated string; never NULL; "unknown status" for a code
/// that is none of `bipedyn_status`).
#[no_mangle]
pub extern "C" fn bipedyn_status_message(status: i32) -> *const c_char {
    match Status::from_code(status) {
        Some(s) => s.message().as_ptr(),
        None => c"unknown status".as_ptr(),
    }
}

/// The heap's counters (allocations, frees, failures, bytes in use, peak, capacity) into `*out`.
///
/// # Safety
/// `out` is NULL or points to a writable `bipedyn_heap_stats`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_heap_stats(out: *mut HeapCounters) -> Status {
    // SAFETY: forwarded contract.
    status(unsafe { write_out(out, ALLOCATOR.stats()) })
}

/// The number of successful allocations since start-up (a loop that allocates nothing leaves it unchanged).
#[no_mangle]
pub extern "C" fn bipedyn_alloc_count() -> u64 {
    ALLOCATOR.stats().allocations
}

/// Bytes of the library's scalar: 8 (double precision) or 4 (a build with the `f32` feature). The C ABI is in
/// `double` either way.
#[no_mangle]
pub extern "C" fn bipedyn_real_bytes() -> u32 {
    core::mem::size_of::<Real>() as u32
}

// ---------------------------------------------------------------------------------------------------------------
// Bipeds.

fn new_biped(params: Biped11Params, out: *mut *mut bipedyn_biped) -> Result<(), Status> {
    check_out(out)?;
    let h = new_handle::<bipedyn_biped>(Biped::new(params)?)?;
    // SAFETY: `out` checked non-NULL and aligned; writable for one pointer by the contract.
    unsafe { out.write(h) };
    Ok(())
}

/// Sets `*out` to NULL if `out` can be written (so that a failed constructor leaves a NULL handle).
fn clear_out<T>(out: *mut *mut T) {
    if check_out(out).is_ok() {
        // SAFETY: non-NULL and aligned; writable for one pointer by the contract.
        unsafe { out.write(core::ptr::null_mut()) };
    }
}

/// The paper's acrylic servo robot (`Biped11Params::servo_robot`) into a new handle `*out` (NULL on error).
///
/// # Safety
/// `out` is NULL or points to a writable `bipedyn_biped *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_biped_servo_robot(out: *mut *mut bipedyn_biped) -> Status {
    clear_out(out);
    status(new_biped(Biped11Params::servo_robot(), out))
}

/// A human-scale biped of `height` (m) and `mass` (kg), scaled from anthropometric tables
/// (`Biped11Params::try_human`), into a new handle `*out` (NULL on error). Non-positive or non-finite values
/// are `BIPEDYN_STATUS_INVALID_PARAMETER`.
///
/// # Safety
/// `out` is NULL or points to a writable `bipedyn_biped *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_biped_human(
    height: f64,
    mass: f64,
    out: *mut *mut bipedyn_biped,
) -> Status {
    clear_out(out);
    status(
        Biped11Params::try_human(height as Real, mass as Real)
            .map_err(Status::from)
            .and_then(|p| new_biped(p, out)),
    )
}

/// Frees a biped (NULL: nothing).
///
/// # Safety
/// `biped` is NULL or a handle made by this library and not freed.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_biped_free(biped: *mut bipedyn_biped) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(biped) }
}

/// Pose of a sole (`side`: `BIPEDYN_LEFT` or `BIPEDYN_RIGHT`) in the torso frame at the joint angles `q`
/// (`q_len` = `BIPEDYN_NQ`, rad), by forward kinematics (eq. 2–3 of the paper): the 4 × 4 homogeneous matrix,
/// row-major, into `pose` (`pose_len` = 16; metres).
///
/// # Safety
/// `biped` is NULL or a live handle; `q` is NULL or points to `q_len` readable doubles; `pose` is NULL or points
/// to `pose_len` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_biped_sole_pose(
    biped: *mut bipedyn_biped,
    side: i32,
    q: *const f64,
    q_len: usize,
    pose: *mut f64,
    pose_len: usize,
) -> Status {
    status((|| {
        // SAFETY (the three calls): forwarded contracts.
        let b = unsafe { handle(biped) }?;
        let q = unsafe { joints(q, q_len) }?;
        let out = unsafe { output(pose, pose_len, 16) }?;
        let m = b.sole_pose(side, &q)?;
        for r in 0..3 {
            for c in 0..3 {
                out[4 * r + c] = f64::from(m.rotation[(r, c)]);
            }
            out[4 * r + 3] = f64::from(m.translation[r]);
        }
        out[12..15].fill(0.0);
        out[15] = 1.0;
        Ok(())
    })())
}

/// Joint torques `tau` (N·m) of the fixed-base model (torso held still) at joint angles `q` (rad), velocities
/// `v` (rad/s) and accelerations `a` (rad/s²), by the recursive Newton–Euler algorithm (eq. 25 of the paper).
/// Every array has `BIPEDYN_NQ` entries.
///
/// # Safety
/// `biped` is NULL or a live handle; each array pointer is NULL or points to its length of doubles (readable,
/// or writable for `tau`).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn bipedyn_biped_rnea(
    biped: *mut bipedyn_biped,
    q: *const f64,
    q_len: usize,
    v: *const f64,
    v_len: usize,
    a: *const f64,
    a_len: usize,
    tau: *mut f64,
    tau_len: usize,
) -> Status {
    status((|| {
        // SAFETY (the five calls): forwarded contracts.
        let b = unsafe { handle(biped) }?;
        let q = unsafe { joints(q, q_len) }?;
        let v = unsafe { joints(v, v_len) }?;
        let a = unsafe { joints(a, a_len) }?;
        let out = unsafe { output(tau, tau_len, NQ) }?;
        let t = b.rnea(&q, &v, &a)?;
        for (o, x) in out.iter_mut().zip(t) {
            *o = f64::from(x);
        }
        Ok(())
    })())
}

// ---------------------------------------------------------------------------------------------------------------
// Walks.

/// The default walking parameters of `biped` (`WalkParams::for_biped`) into `*out`.
///
/// # Safety
/// `biped` is NULL or a live handle; `out` is NULL or points to a writable `bipedyn_walk_params`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_walk_params_default(
    biped: *mut bipedyn_biped,
    out: *mut WalkParamsC,
) -> Status {
    status((|| {
        // SAFETY (both calls): forwarded contracts.
        let b = unsafe { handle(biped) }?;
        let p = bipedyn_core::gait::plan::WalkParams::for_biped(&b.params);
        unsafe { write_out(out, WalkParamsC::from_params(&p)) }
    })())
}

/// Plans a walk of `biped` with `params` (the gait planner of section VI.A of the paper: footsteps, ZMP
/// reference, CoM by preview control, leg inverse kinematics, the supported inverse dynamics, the stability
/// check) into a new handle `*out` (NULL on error). Planning allocates (once); it is start-up work.
///
/// # Safety
/// `biped` is NULL or a live handle; `params` is NULL or points to a readable `bipedyn_walk_params`; `out` is
/// NULL or points to a writable `bipedyn_walk *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_walk_plan(
    biped: *mut bipedyn_biped,
    params: *const WalkParamsC,
    out: *mut *mut bipedyn_walk,
) -> Status {
    clear_out(out);
    status((|| {
        // SAFETY: forwarded contract.
        let b = unsafe { handle(biped) }?;
        if params.is_null() {
            return Err(Status::NullPointer);
        }
        if !params.is_aligned() {
            return Err(Status::Misaligned);
        }
        check_out(out)?;
        // SAFETY: non-NULL, aligned, readable by the contract; `WalkParamsC` is plain data (any bit pattern of
        // its fields is a valid value), copied out.
        let p = unsafe { params.read() };
        let h = new_handle::<bipedyn_walk>(PlannedWalk::plan(b, &p)?)?;
        // SAFETY: `out` checked non-NULL and aligned; writable by the contract.
        unsafe { out.write(h) };
        Ok(())
    })())
}

/// Frees a walk (NULL: nothing).
///
/// # Safety
/// `walk` is NULL or a handle made by this library and not freed.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_walk_free(walk: *mut bipedyn_walk) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(walk) }
}

/// The number of samples of the walk into `*out`.
///
/// # Safety
/// `walk` is NULL or a live handle; `out` is NULL or points to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_walk_len(walk: *mut bipedyn_walk, out: *mut usize) -> Status {
    status((|| {
        // SAFETY (both calls): forwarded contracts.
        let w = unsafe { handle(walk) }?;
        unsafe { write_out(out, w.len()) }
    })())
}

/// Sample `index` of the walk (time, support, q, q̇, q̈ and the planner's joint torques) into `*out`;
/// `BIPEDYN_STATUS_INDEX_OUT_OF_RANGE` past the end.
///
/// # Safety
/// `walk` is NULL or a live handle; `out` is NULL or points to a writable `bipedyn_gait_sample`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_walk_sample(
    walk: *mut bipedyn_walk,
    index: usize,
    out: *mut GaitSampleC,
) -> Status {
    status((|| {
        // SAFETY (both calls): forwarded contracts.
        let w = unsafe { handle(walk) }?;
        check_out(out)?;
        let s = w.sample(index)?;
        unsafe { write_out(out, s) }
    })())
}

// ---------------------------------------------------------------------------------------------------------------
// Servo calibration.

/// Typical hobby servos on every joint of `biped` (500–2500 µs, centre 1500 µs, the model's joint ranges; a real
/// robot's offsets and directions come from its own calibration) into a new handle `*out` (NULL on error).
///
/// # Safety
/// `biped` is NULL or a live handle; `out` is NULL or points to a writable `bipedyn_servos *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servos_for_biped(
    biped: *mut bipedyn_biped,
    out: *mut *mut bipedyn_servos,
) -> Status {
    clear_out(out);
    status((|| {
        // SAFETY: forwarded contract.
        let b = unsafe { handle(biped) }?;
        check_out(out)?;
        let h = new_handle::<bipedyn_servos>(Servos::for_biped(b)?)?;
        // SAFETY: `out` checked non-NULL and aligned; writable by the contract.
        unsafe { out.write(h) };
        Ok(())
    })())
}

/// Frees servo calibrations (NULL: nothing).
///
/// # Safety
/// `servos` is NULL or a handle made by this library and not freed.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servos_free(servos: *mut bipedyn_servos) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(servos) }
}

/// Pulse widths `pulses` (µs) for the joint angles `angles` (rad), each clamped to its joint range and pulse
/// limits; which joints were clamped, never silently: bit `k` of `*range_clamped` (angle clamped to the joint
/// range) and of `*pulse_clamped` (pulse clamped to the limits) for joint `k`. Both arrays have `BIPEDYN_NQ`
/// entries. No allocation.
///
/// # Safety
/// `servos` is NULL or a live handle; `angles` (readable) and `pulses` (writable) are NULL or point to their
/// lengths of doubles; `range_clamped` and `pulse_clamped` are NULL or point to a writable `uint32_t`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servos_to_pulses(
    servos: *mut bipedyn_servos,
    angles: *const f64,
    angles_len: usize,
    pulses: *mut f64,
    pulses_len: usize,
    range_clamped: *mut u32,
    pulse_clamped: *mut u32,
) -> Status {
    status((|| {
        // SAFETY (the calls below): forwarded contracts.
        let s = unsafe { handle(servos) }?;
        let a = unsafe { joints(angles, angles_len) }?;
        let out = unsafe { output(pulses, pulses_len, NQ) }?;
        check_out(range_clamped)?;
        check_out(pulse_clamped)?;
        let mut p = [0.0; NQ];
        let masks = s.to_pulses(&a, &mut p)?;
        for (o, x) in out.iter_mut().zip(p) {
            *o = f64::from(x);
        }
        unsafe { write_out(range_clamped, masks.range) }?;
        unsafe { write_out(pulse_clamped, masks.pulse) }
    })())
}

/// Joint angles `angles` (rad) for the pulse widths `pulses` (µs), the exact inverse of the calibration (no
/// clamping). Both arrays have `BIPEDYN_NQ` entries.
///
/// # Safety
/// `servos` is NULL or a live handle; `pulses` (readable) and `angles` (writable) are NULL or point to their
/// lengths of doubles.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servos_to_angles(
    servos: *mut bipedyn_servos,
    pulses: *const f64,
    pulses_len: usize,
    angles: *mut f64,
    angles_len: usize,
) -> Status {
    status((|| {
        // SAFETY (the three calls): forwarded contracts.
        let s = unsafe { handle(servos) }?;
        let p = unsafe { joints(pulses, pulses_len) }?;
        let out = unsafe { output(angles, angles_len, NQ) }?;
        let mut a = [0.0; NQ];
        s.to_angles(&p, &mut a)?;
        for (o, x) in out.iter_mut().zip(a) {
            *o = f64::from(x);
        }
        Ok(())
    })())
}

// ---------------------------------------------------------------------------------------------------------------
// The walking controller.

/// `state` of a tick's output: standing at a posture of the walk.
pub const BIPEDYN_STATE_STANDING: i32 = 0;
/// `state`: walking.
pub const BIPEDYN_STATE_WALKING: i32 = 1;
/// `state`: finishing the current step, then coming to rest on both feet.
pub const BIPEDYN_STATE_STOPPING: i32 = 2;
/// `state`: emergency hold (requested) at the measured pose.
pub const BIPEDYN_STATE_HOLD: i32 = 3;
/// `state`: holding because of a fault (`fault` says which).
pub const BIPEDYN_STATE_FAULT: i32 = 4;
/// `fault`: none.
pub const BIPEDYN_FAULT_NONE: i32 = 0;
/// `fault`: a NaN or infinite measurement (`fault_measurement`, `fault_index`).
pub const BIPEDYN_FAULT_NON_FINITE: i32 = 1;
/// `fault`: positions missing for more ticks in a row than allowed.
pub const BIPEDYN_FAULT_MISSING_MEASUREMENT: i32 = 2;
/// `fault`: the tick's time is earlier than the previous tick's.
pub const BIPEDYN_FAULT_TIME_BACKWARDS: i32 = 3;
/// `fault`: the tick came too late after the previous one.
pub const BIPEDYN_FAULT_LATE_TICK: i32 = 4;
/// `fault`: a measured position outside its joint range (`fault_index`: the joint).
pub const BIPEDYN_FAULT_OUT_OF_RANGE: i32 = 5;
/// `fault`: a measured position too far from the reference (`fault_index`: the joint).
pub const BIPEDYN_FAULT_TRACKING_ERROR: i32 = 6;
/// `fault`: the IMU quaternion is not of unit norm.
pub const BIPEDYN_FAULT_BAD_ORIENTATION: i32 = 7;
/// `fault`: the torso tilted from the reference beyond the bound.
pub const BIPEDYN_FAULT_TILT: i32 = 8;
/// `fault`: the reference source could not give the reference.
pub const BIPEDYN_FAULT_REFERENCE: i32 = 9;
/// `fault`: the reference's motion needs the feet to pull on the ground.
pub const BIPEDYN_FAULT_DYNAMICS: i32 = 10;
/// `fault_measurement`: the tick's time.
pub const BIPEDYN_MEASUREMENT_TIME: i32 = 0;
/// `fault_measurement`: a joint position.
pub const BIPEDYN_MEASUREMENT_POSITION: i32 = 1;
/// `fault_measurement`: a joint velocity.
pub const BIPEDYN_MEASUREMENT_VELOCITY: i32 = 2;
/// `fault_measurement`: the IMU orientation.
pub const BIPEDYN_MEASUREMENT_ORIENTATION: i32 = 3;
/// `limit_policy`: refuse a plan beyond the servos' speed or torque.
pub const BIPEDYN_LIMITS_REJECT: i32 = 0;
/// `limit_policy`: accept it and clamp the commands (reported per tick).
pub const BIPEDYN_LIMITS_CLAMP: i32 = 1;

/// The walking controller (opaque).
#[allow(non_camel_case_types)]
pub struct bipedyn_controller {
    _private: [u8; 0],
}

impl Handle for bipedyn_controller {
    type Inner = Controller;
    const TAG: u64 = u64::from_be_bytes(*b"bpd:ctrl");
}

/// The default controller options into `*out`.
///
/// # Safety
/// `out` is NULL or points to a writable `bipedyn_controller_options`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_options_default(
    out: *mut ControllerOptionsC,
) -> Status {
    let o = ControllerOptionsC::from_options(&ControllerOptions::default());
    // SAFETY: forwarded contract.
    status(unsafe { write_out(out, o) })
}

/// The walking controller of `biped` for the planned `walk` (copied: the walk handle may be freed afterwards),
/// standing at the walk's first posture, into a new handle `*out` (NULL on error). Checks the options and the
/// walk's joint speeds and torques against the model's limits (`BIPEDYN_STATUS_PLAN_EXCEEDS_SERVOS` with
/// `BIPEDYN_LIMITS_REJECT`). All the controller's memory is allocated here.
///
/// # Safety
/// `biped` and `walk` are NULL or live handles; `options` is NULL or points to a readable
/// `bipedyn_controller_options`; `out` is NULL or points to a writable `bipedyn_controller *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_new(
    biped: *mut bipedyn_biped,
    walk: *mut bipedyn_walk,
    options: *const ControllerOptionsC,
    out: *mut *mut bipedyn_controller,
) -> Status {
    clear_out(out);
    status((|| {
        // SAFETY (both calls): forwarded contracts.
        let b = unsafe { handle(biped) }?;
        let w = unsafe { handle(walk) }?;
        if options.is_null() {
            return Err(Status::NullPointer);
        }
        if !options.is_aligned() {
            return Err(Status::Misaligned);
        }
        check_out(out)?;
        // SAFETY: non-NULL, aligned, readable by the contract; plain data, copied out.
        let o = unsafe { options.read() };
        let h = new_handle::<bipedyn_controller>(Controller::new(b, w, &o)?)?;
        // SAFETY: `out` checked non-NULL and aligned; writable by the contract.
        unsafe { out.write(h) };
        Ok(())
    })())
}

/// Frees a controller (NULL: nothing).
///
/// # Safety
/// `controller` is NULL or a handle made by this library and not freed.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_free(controller: *mut bipedyn_controller) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(controller) }
}

/// A measurement that may be absent: NULL with length 0 is "not measured"; NULL with another length is
/// `BIPEDYN_STATUS_NULL_POINTER`; otherwise the length must be `N`.
///
/// # Safety
/// As for [`input`].
unsafe fn optional<const N: usize>(
    ptr: *const f64,
    len: usize,
) -> Result<Option<[Real; N]>, Status> {
    if ptr.is_null() && len == 0 {
        return Ok(None);
    }
    // SAFETY: forwarded contract.
    let x = unsafe { input(ptr, len, N) }?;
    let mut out = [0.0; N];
    for (o, v) in out.iter_mut().zip(x) {
        *o = *v as Real;
    }
    Ok(Some(out))
}

/// One control tick at `time` (s, the controller's clock, non-decreasing) with the measured joint positions
/// `q` (rad), velocities `qd` (rad/s) and the torso orientation `imu` (unit quaternion x, y, z, w: world from
/// torso). Each measurement may be absent: NULL with length 0 (positions: tolerated for a few ticks; velocities
/// and IMU: not needed). The commands into `*out`. Returns `BIPEDYN_STATUS_OK`, or
/// `BIPEDYN_STATUS_CONTROLLER_FAULT` when the controller is in a fault state (NaN or infinite measurements,
/// time going backwards, a late tick, tracking lost, …): `*out` is then written too, with the hold commands
/// (to be applied) and the fault's code. No allocation, bounded work.
///
/// # Safety
/// `controller` is NULL or a live handle; each array is NULL or points to its length of readable doubles; `out`
/// is NULL or points to a writable `bipedyn_tick_output`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn bipedyn_controller_tick(
    controller: *mut bipedyn_controller,
    time: f64,
    q: *const f64,
    q_len: usize,
    qd: *const f64,
    qd_len: usize,
    imu: *const f64,
    imu_len: usize,
    out: *mut TickOutputC,
) -> Status {
    let r = (|| {
        // SAFETY (the calls below): forwarded contracts.
        let c = unsafe { handle(controller) }?;
        check_out(out)?;
        let q = unsafe { optional::<NQ>(q, q_len) }?;
        let qd = unsafe { optional::<NQ>(qd, qd_len) }?;
        let imu = unsafe { optional::<4>(imu, imu_len) }?;
        let (o, s) = c.tick(time as Real, q, qd, imu);
        unsafe { write_out(out, o) }?;
        Ok(s)
    })();
    match r {
        Ok(s) | Err(s) => s,
    }
}

/// The last tick's commands (before the first tick: the standing commands of the start) into `*out`.
///
/// # Safety
/// `controller` is NULL or a live handle; `out` is NULL or points to a writable `bipedyn_tick_output`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_output(
    controller: *mut bipedyn_controller,
    out: *mut TickOutputC,
) -> Status {
    status((|| {
        // SAFETY (both calls): forwarded contracts.
        let c = unsafe { handle(controller) }?;
        unsafe { write_out(out, TickOutputC::from_output(c.inner.output())) }
    })())
}

/// Start (or resume) walking at the next tick. Refused while holding (`BIPEDYN_STATUS_REFUSED_HOLDING`) and at
/// the end of a walk that cannot be walked again (`BIPEDYN_STATUS_REFUSED_CANNOT_RESTART`).
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_request_start(
    controller: *mut bipedyn_controller,
) -> Status {
    status((|| {
        // SAFETY: forwarded contract.
        let c = unsafe { handle(controller) }?;
        c.inner.request_start().map_err(refusal)
    })())
}

/// Stop at the next tick: finish the current step and come to rest on both feet. Refused unless walking
/// (`BIPEDYN_STATUS_REFUSED_NOT_WALKING`, `BIPEDYN_STATUS_REFUSED_HOLDING`).
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_request_stop(
    controller: *mut bipedyn_controller,
) -> Status {
    status((|| {
        // SAFETY: forwarded contract.
        let c = unsafe { handle(controller) }?;
        c.inner.request_stop().map_err(refusal)
    })())
}

/// Emergency hold at the next tick: frozen at the pose measured then, zero velocity, gravity-holding torques.
/// Latched until `bipedyn_controller_reset`. Always accepted.
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_request_hold(
    controller: *mut bipedyn_controller,
) -> Status {
    status((|| {
        // SAFETY: forwarded contract.
        let c = unsafe { handle(controller) }?;
        c.inner.request_hold();
        Ok(())
    })())
}

/// Leave Hold or Fault for Standing at the walk's first posture (the robot must be brought there; the tick
/// clock starts afresh).
///
/// # Safety
/// `controller` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_controller_reset(controller: *mut bipedyn_controller) -> Status {
    status((|| {
        // SAFETY: forwarded contract.
        let c = unsafe { handle(controller) }?;
        c.inner.reset();
        Ok(())
    })())
}

// ---------------------------------------------------------------------------------------------------------------
// The hobby-servo model.

/// The hobby-servo model on every joint (the servo robot's servos: 1.5 N·m stall, 5.2 rad/s no-load, a
/// proportional loop, deadband, 50 Hz PWM, 1 µs command resolution), at rest at `angles` (rad,
/// `BIPEDYN_NQ`), into a new handle `*out` (NULL on error).
///
/// # Safety
/// `angles` is NULL or points to `angles_len` readable doubles; `out` is NULL or points to a writable
/// `bipedyn_servo_models *`.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servo_models_new(
    angles: *const f64,
    angles_len: usize,
    out: *mut *mut bipedyn_servo_models,
) -> Status {
    clear_out(out);
    status((|| {
        // SAFETY: forwarded contract.
        let a = unsafe { joints(angles, angles_len) }?;
        check_out(out)?;
        let h = new_handle::<bipedyn_servo_models>(ServoModels::new(&a)?)?;
        // SAFETY: `out` checked non-NULL and aligned; writable by the contract.
        unsafe { out.write(h) };
        Ok(())
    })())
}

/// Frees servo models (NULL: nothing).
///
/// # Safety
/// `models` is NULL or a handle made by this library and not freed.
#[no_mangle]
pub unsafe extern "C" fn bipedyn_servo_models_free(models: *mut bipedyn_servo_models) {
    // SAFETY: forwarded contract.
    unsafe { free_handle(models) }
}

/// Puts `commands` (rad) on the servos' lines, advances them by `dt` seconds (in (0, 10]) under the external
/// torques `load` (N·m; NULL with length 0: unloaded) and writes what their sensors read into `measured` (rad).
/// Every array has `BIPEDYN_NQ` entries. Nothing moves unless every input is valid. No allocation.
///
/// # Safety
/// `models` is NULL or a live handle; each array is NULL or points to its length of doubles (readable, or
/// writable for `measured`).
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn bipedyn_servo_models_step(
    models: *mut bipedyn_servo_models,
    commands: *const f64,
    commands_len: usize,
    dt: f64,
    load: *const f64,
    load_len: usize,
    measured: *mut f64,
    measured_len: usize,
) -> Status {
    status((|| {
        // SAFETY (the calls below): forwarded contracts.
        let m = unsafe { handle(models) }?;
        let c = unsafe { joints(commands, commands_len) }?;
        let l = unsafe { optional::<NQ>(load, load_len) }?;
        let out = unsafe { output(measured, measured_len, NQ) }?;
        let y = m.step(&c, dt as Real, l.as_ref())?;
        for (o, x) in out.iter_mut().zip(y) {
            *o = f64::from(x);
        }
        Ok(())
    })())
}
