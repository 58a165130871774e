//! The crate's own tests (std, the system allocator): the header, the status table, the heap, and the C ABI
//! called from Rust with good and bad input.

use std::path::PathBuf;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed header is what cbindgen makes of the sources now (`BIPEDYN_BLESS=1` rewrites it).
#[test]
fn header_is_up_to_date() {
    let dir = crate_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_crate(&dir)
        .with_config(config)
        .generate()
        .expect("cbindgen parses the crate");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = dir.join("include/bipedyn.h");
    if std::env::var_os("BIPEDYN_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write the header");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/bipedyn.h is not what cbindgen generates from the sources: run `make embed-header`"
    );
}

use crate::ffi::*;
use crate::heap::{CountingHeap, HEAP_BYTES};
use crate::status::Status;
use core::alloc::{GlobalAlloc, Layout};
use core::ptr::null_mut;

/// Every status has a distinct sentence, codes round-trip, an unknown code has a sentence too.
#[test]
fn status_codes_and_messages() {
    let mut seen = std::collections::HashSet::new();
    for (i, s) in Status::ALL.iter().enumerate() {
        assert_eq!(*s as i32, i as i32, "codes are dense, in order");
        assert_eq!(Status::from_code(i as i32), Some(*s));
        // SAFETY: the function returns a static NUL-terminated string.
        let m = unsafe { core::ffi::CStr::from_ptr(bipedyn_status_message(*s as i32)) };
        assert!(seen.insert(m.to_owned()), "{m:?} twice");
    }
    for code in [-1, Status::ALL.len() as i32, i32::MAX] {
        assert_eq!(Status::from_code(code), None);
        // SAFETY: as above.
        let m = unsafe { core::ffi::CStr::from_ptr(bipedyn_status_message(code)) };
        assert_eq!(m.to_str(), Ok("unknown status"));
    }
}

/// The heap frees (memory is reused), counts, and refuses what does not fit with a null pointer (a failure
/// counted), never an abort. The library's heap is not the test harness's global allocator: used directly.
#[test]
fn the_static_heap_frees_counts_and_refuses() {
    static mut BUF: [u8; 1 << 16] = [0; 1 << 16];
    // SAFETY: BUF is handed to this heap only, here.
    let heap = CountingHeap::new(unsafe { talc::source::Claim::array(&raw mut BUF) });
    let layout = Layout::from_size_align(20_000, 8).unwrap();
    for _ in 0..100 {
        // SAFETY: non-zero size; the block is freed with its layout.
        unsafe {
            let p = heap.alloc(layout);
            assert!(
                !p.is_null(),
                "a freed block is reused: 100 × 20 kB fit in 64 kB"
            );
            heap.dealloc(p, layout);
        }
    }
    let s = heap.stats();
    assert_eq!(
        (s.allocations, s.deallocations, s.failures, s.bytes_in_use),
        (100, 100, 0, 0)
    );
    assert_eq!(s.peak_bytes, 20_000);
    let huge = Layout::from_size_align(1 << 17, 8).unwrap();
    // SAFETY: non-zero size.
    let p = unsafe { heap.alloc(huge) };
    assert!(p.is_null());
    assert_eq!(heap.stats().failures, 1);
    // The library's own heap has its stated size.
    assert_eq!(crate::heap::ALLOCATOR.stats().capacity, HEAP_BYTES as u64);
}

fn servo_robot() -> *mut bipedyn_biped {
    let mut b = null_mut();
    // SAFETY: `b` is a writable pointer.
    assert_eq!(unsafe { bipedyn_biped_servo_robot(&mut b) }, Status::Ok);
    assert!(!b.is_null());
    b
}

/// Forward kinematics and RNEA through the ABI equal the core's, bit for bit.
#[test]
fn biped_entry_points_equal_the_core() {
    use bipedyn_core::model::biped11::{Biped11Params, LEFT_SOLE};
    let b = servo_robot();
    let q: [f64; 11] = core::array::from_fn(|k| 0.05 * (k as f64) - 0.2);
    let v: [f64; 11] = core::array::from_fn(|k| 0.3 - 0.04 * (k as f64));
    let a: [f64; 11] = core::array::from_fn(|k| 0.1 * (k as f64).sin());
    let mut pose = [0.0; 16];
    let mut tau = [0.0; 11];
    // SAFETY: every pointer points to its length of doubles.
    unsafe {
        assert_eq!(
            bipedyn_biped_sole_pose(b, BIPEDYN_LEFT, q.as_ptr(), 11, pose.as_mut_ptr(), 16),
            Status::Ok
        );
        assert_eq!(
            bipedyn_biped_rnea(
                b,
                q.as_ptr(),
                11,
                v.as_ptr(),
                11,
                a.as_ptr(),
                11,
                tau.as_mut_ptr(),
                11
            ),
            Status::Ok
        );
    }
    let model = Biped11Params::servo_robot().build().unwrap();
    let mut data = bipedyn_core::Data::new(&model);
    let qr: Vec<_> = q.iter().map(|x| *x as bipedyn_core::Real).collect();
    let vr: Vec<_> = v.iter().map(|x| *x as bipedyn_core::Real).collect();
    let ar: Vec<_> = a.iter().map(|x| *x as bipedyn_core::Real).collect();
    let m =
        bipedyn_core::frame_placement(&model, &mut data, &qr, model.frame_id(LEFT_SOLE).unwrap())
            .unwrap();
    assert_eq!(pose[3], f64::from(m.translation.x));
    assert_eq!(pose[7], f64::from(m.translation.y));
    assert_eq!(pose[11], f64::from(m.translation.z));
    assert_eq!(pose[4 * 2 + 1], f64::from(m.rotation[(2, 1)]));
    assert_eq!(&pose[12..], &[0.0, 0.0, 0.0, 1.0]);
    let t = bipedyn_core::rnea(&model, &mut data, &qr, &vr, &ar).unwrap();
    for k in 0..11 {
        assert_eq!(tau[k], f64::from(t[k]));
    }
    // SAFETY: a live handle, freed once.
    unsafe { bipedyn_biped_free(b) };
}

/// NULL, misaligned, wrong lengths, NaN, a handle of another kind: each a status, the outputs untouched.
#[test]
fn bad_input_gives_statuses() {
    let b = servo_robot();
    let q = [0.0f64; 12];
    let mut nan_q = [0.0f64; 11];
    nan_q[4] = f64::NAN;
    let mut pose = [7.0f64; 17];
    // Misaligned pointers into a byte buffer (Rust may form them; C may not, so this is tested here).
    let bytes = [0u8; 8 * 20];
    let misaligned = bytes.as_ptr().wrapping_add(1).cast::<f64>();
    // SAFETY: every non-NULL pointer points to at least its length of readable/writable doubles, or is
    // rejected before any read (misaligned).
    unsafe {
        let p = pose.as_mut_ptr();
        assert_eq!(
            bipedyn_biped_sole_pose(null_mut(), 0, q.as_ptr(), 11, p, 16),
            Status::NullPointer
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, core::ptr::null(), 11, p, 16),
            Status::NullPointer
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, q.as_ptr(), 11, null_mut(), 16),
            Status::NullPointer
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, q.as_ptr(), 12, p, 16),
            Status::WrongLength
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, q.as_ptr(), 10, p, 16),
            Status::WrongLength
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, q.as_ptr(), 11, p, 17),
            Status::WrongLength
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, misaligned, 11, p, 16),
            Status::Misaligned
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 2, q.as_ptr(), 11, p, 16),
            Status::InvalidParameter
        );
        assert_eq!(
            bipedyn_biped_sole_pose(b, 0, nan_q.as_ptr(), 11, p, 16),
            Status::NotFinite
        );
        assert!(pose.iter().all(|x| *x == 7.0), "outputs untouched on error");
        let mut tau = [0.0; 11];
        let z = [0.0f64; 11];
        let t = tau.as_mut_ptr();
        assert_eq!(
            bipedyn_biped_rnea(b, z.as_ptr(), 11, nan_q.as_ptr(), 11, z.as_ptr(), 11, t, 11),
            Status::NotFinite
        );
        let mut inf = z;
        inf[0] = f64::INFINITY;
        assert_eq!(
            bipedyn_biped_rnea(b, z.as_ptr(), 11, z.as_ptr(), 11, inf.as_ptr(), 11, t, 11),
            Status::NotFinite
        );
        assert_eq!(
            bipedyn_biped_rnea(b, z.as_ptr(), 11, z.as_ptr(), 11, z.as_ptr(), 11, t, 0),
            Status::WrongLength
        );
        // A handle of another kind.
        let mut s = null_mut();
        assert_eq!(bipedyn_servos_for_biped(b, &mut s), Status::Ok);
        assert_eq!(
            bipedyn_biped_sole_pose(s.cast::<bipedyn_biped>(), 0, q.as_ptr(), 11, p, 16),
            Status::InvalidHandle
        );
        let mut n = 0usize;
        assert_eq!(
            bipedyn_walk_len(b.cast::<bipedyn_walk>(), &mut n),
            Status::InvalidHandle
        );
        // Constructors: NULL out, bad numbers (and the handle set to NULL).
        assert_eq!(bipedyn_biped_servo_robot(null_mut()), Status::NullPointer);
        let mut h = b;
        assert_eq!(
            bipedyn_biped_human(f64::NAN, 70.0, &mut h),
            Status::InvalidParameter
        );
        assert!(h.is_null());
        assert_eq!(
            bipedyn_biped_human(1.75, -1.0, &mut h),
            Status::InvalidParameter
        );
        assert_eq!(
            bipedyn_biped_human(1.75, f64::INFINITY, &mut h),
            Status::InvalidParameter
        );
        // Servo conversions.
        let mut pulses = [0.0; 11];
        let (mut rc, mut pc) = (0u32, 0u32);
        assert_eq!(
            bipedyn_servos_to_pulses(
                s,
                nan_q.as_ptr(),
                11,
                pulses.as_mut_ptr(),
                11,
                &mut rc,
                &mut pc
            ),
            Status::NotFinite
        );
        assert_eq!(
            bipedyn_servos_to_pulses(
                s,
                z.as_ptr(),
                11,
                pulses.as_mut_ptr(),
                11,
                null_mut(),
                &mut pc
            ),
            Status::NullPointer
        );
        bipedyn_servos_free(s);
        bipedyn_biped_free(null_mut());
        bipedyn_biped_free(b);
    }
}

/// Angle → pulse → angle is the identity inside the ranges; a clamp is reported for its joint.
#[test]
fn servo_conversions_round_trip_and_report_clamps() {
    let b = servo_robot();
    let mut s = null_mut();
    let mut angles = [0.1f64; 11];
    let (mut pulses, mut back) = ([0.0; 11], [0.0; 11]);
    let (mut rc, mut pc) = (0u32, 0u32);
    // SAFETY: pointers to their lengths of doubles; live handles freed once.
    unsafe {
        assert_eq!(bipedyn_servos_for_biped(b, &mut s), Status::Ok);
        assert_eq!(
            bipedyn_servos_to_pulses(
                s,
                angles.as_ptr(),
                11,
                pulses.as_mut_ptr(),
                11,
                &mut rc,
                &mut pc
            ),
            Status::Ok
        );
        assert_eq!((rc, pc), (0, 0));
        assert_eq!(
            bipedyn_servos_to_angles(s, pulses.as_ptr(), 11, back.as_mut_ptr(), 11),
            Status::Ok
        );
        for k in 0..11 {
            assert!(
                (back[k] - angles[k]).abs() < 1e-12,
                "{k}: {} vs {}",
                back[k],
                angles[k]
            );
        }
        angles[3] = 100.0;
        assert_eq!(
            bipedyn_servos_to_pulses(
                s,
                angles.as_ptr(),
                11,
                pulses.as_mut_ptr(),
                11,
                &mut rc,
                &mut pc
            ),
            Status::Ok
        );
        assert_eq!(rc, 1 << 3, "joint 3 clamped to its range");
        bipedyn_servos_free(s);
        bipedyn_biped_free(b);
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The reference walk for the C program (c/walk.c runs the same loop through the C ABI and compares bit for bit).

use crate::control::{Controller, ControllerOptionsC, TickOutputC};
use crate::robot::{Biped, PlannedWalk, ServoModels, Servos, WalkParamsC};
use bipedyn_control::controller::ControllerOptions;
use bipedyn_core::gait::plan::WalkParams;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::Real;

/// Ticks of the walk: 10 s at 200 Hz.
const WALK_TICKS: usize = 2000;
/// A stop is requested at this tick (9 s).
const STOP_AT_TICK: usize = 1800;
/// Doubles per tick: time, walk time, state, support, clamp masks, position, velocity, torque, pulses, tracking
/// error.
const ROW: usize = 5 + 5 * 11;

fn record(rows: &mut Vec<f64>, o: &TickOutputC, pulses: &[f64; 11], clamped: u32) {
    rows.extend_from_slice(&[
        o.time,
        o.walk_time,
        f64::from(o.state),
        f64::from(o.support),
        f64::from(clamped),
    ]);
    rows.extend_from_slice(&o.position);
    rows.extend_from_slice(&o.velocity);
    rows.extend_from_slice(&o.torque);
    rows.extend_from_slice(pulses);
    rows.extend_from_slice(&o.tracking_error);
}

fn reals(x: &[f64; 11]) -> [Real; 11] {
    x.map(|v| v as Real)
}

/// The walk through the Rust API (no C ABI): the servo robot, 14 steps, the default controller options, the
/// measured positions equal to the previous tick's commands (`servo_model`: what the hobby-servo models read
/// after 5 ms of the commands), a stop at 9 s; positions → pulses.
fn rust_run(servo_model: bool) -> Vec<f64> {
    let biped = Biped::new(Biped11Params::servo_robot()).unwrap();
    let mut wp = WalkParamsC::from_params(&WalkParams::for_biped(&biped.params));
    wp.steps = 14;
    let walk = PlannedWalk::plan(&biped, &wp).unwrap();
    let options = ControllerOptionsC::from_options(&ControllerOptions::default());
    let mut c = Controller::new(&biped, &walk, &options).unwrap();
    let mut servos = Servos::for_biped(&biped).unwrap();
    let mut q = TickOutputC::from_output(c.inner.output()).position;
    let mut models = ServoModels::new(&reals(&q)).unwrap();
    c.inner.request_start().unwrap();
    let mut rows = Vec::with_capacity(WALK_TICKS * ROW);
    for k in 0..WALK_TICKS {
        let t = k as f64 / 200.0;
        if k == STOP_AT_TICK {
            c.inner.request_stop().unwrap();
        }
        let (o, s) = c.tick(t as Real, Some(reals(&q)), None, None);
        assert_eq!(s, Status::Ok, "tick {k}: {o:?}");
        let mut p = [0.0 as Real; 11];
        let masks = servos.to_pulses(&reals(&o.position), &mut p).unwrap();
        record(
            &mut rows,
            &o,
            &p.map(f64::from),
            masks.range | (masks.pulse << 16),
        );
        q = if servo_model {
            let dt = (1.0 / 200.0) as Real;
            models
                .step(&reals(&o.position), dt, None)
                .unwrap()
                .map(f64::from)
        } else {
            o.position
        };
    }
    rows
}

/// The same loop through the C ABI, called from Rust.
fn abi_run(servo_model: bool) -> Vec<f64> {
    let mut rows = Vec::with_capacity(WALK_TICKS * ROW);
    // SAFETY: every pointer is a live local or a live handle; arrays have the lengths passed.
    unsafe {
        let (mut b, mut w, mut c, mut s) = (null_mut(), null_mut(), null_mut(), null_mut());
        assert_eq!(bipedyn_biped_servo_robot(&mut b), Status::Ok);
        let mut wp = core::mem::zeroed();
        assert_eq!(bipedyn_walk_params_default(b, &mut wp), Status::Ok);
        wp.steps = 14;
        assert_eq!(bipedyn_walk_plan(b, &wp, &mut w), Status::Ok);
        let mut co = core::mem::zeroed();
        assert_eq!(bipedyn_controller_options_default(&mut co), Status::Ok);
        assert_eq!(bipedyn_controller_new(b, w, &co, &mut c), Status::Ok);
        assert_eq!(bipedyn_servos_for_biped(b, &mut s), Status::Ok);
        let mut o: TickOutputC = core::mem::zeroed();
        assert_eq!(bipedyn_controller_output(c, &mut o), Status::Ok);
        let mut q = o.position;
        let mut m = null_mut();
        assert_eq!(bipedyn_servo_models_new(q.as_ptr(), 11, &mut m), Status::Ok);
        assert_eq!(bipedyn_controller_request_start(c), Status::Ok);
        for k in 0..WALK_TICKS {
            if k == STOP_AT_TICK {
                assert_eq!(bipedyn_controller_request_stop(c), Status::Ok);
            }
            let t = k as f64 / 200.0;
            assert_eq!(
                bipedyn_controller_tick(
                    c,
                    t,
                    q.as_ptr(),
                    11,
                    core::ptr::null(),
                    0,
                    core::ptr::null(),
                    0,
                    &mut o
                ),
                Status::Ok
            );
            let mut p = [0.0; 11];
            let (mut rc, mut pc) = (0, 0);
            assert_eq!(
                bipedyn_servos_to_pulses(
                    s,
                    o.position.as_ptr(),
                    11,
                    p.as_mut_ptr(),
                    11,
                    &mut rc,
                    &mut pc
                ),
                Status::Ok
            );
            record(&mut rows, &o, &p, rc | (pc << 16));
            if servo_model {
                let n = core::ptr::null();
                let st = bipedyn_servo_models_step(
                    m,
                    o.position.as_ptr(),
                    11,
                    1.0 / 200.0,
                    n,
                    0,
                    q.as_mut_ptr(),
                    11,
                );
                assert_eq!(st, Status::Ok);
            } else {
                q = o.position;
            }
        }
        bipedyn_servo_models_free(m);
        bipedyn_servos_free(s);
        bipedyn_controller_free(c);
        bipedyn_walk_free(w);
        bipedyn_biped_free(b);
    }
    rows
}

/// The walks of the C program (measurements = previous commands; measurements = the servo models), by the Rust
/// API and through the C ABI: the same bits. They walk (most ticks in single support), stop after the request,
/// and `BIPEDYN_EMBED_REFERENCE=path` writes both, one after the other, for the C program.
#[test]
fn reference_walk() {
    let rows = rust_run(false);
    assert_eq!(rows.len(), WALK_TICKS * ROW);
    let abi = abi_run(false);
    assert!(
        rows.iter()
            .zip(&abi)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "the C ABI changes the numbers"
    );
    let servo_rows = rust_run(true);
    let servo_abi = abi_run(true);
    assert!(
        servo_rows
            .iter()
            .zip(&servo_abi)
            .all(|(a, b)| a.to_bits() == b.to_bits()),
        "the C ABI changes the numbers of the servo-model run"
    );
    assert!(rows != servo_rows, "the servo models lag the commands");
    let state = |k: usize| rows[k * ROW + 2] as i32;
    let support = |k: usize| rows[k * ROW + 3] as i32;
    let walking = (0..WALK_TICKS)
        .filter(|&k| state(k) == BIPEDYN_STATE_WALKING)
        .count();
    let single = (0..WALK_TICKS)
        .filter(|&k| support(k) != BIPEDYN_SUPPORT_DOUBLE)
        .count();
    assert!(
        walking >= STOP_AT_TICK - 10,
        "walking until the stop: {walking} ticks"
    );
    assert!(single > WALK_TICKS / 3, "single support: {single} ticks");
    let last = state(WALK_TICKS - 1);
    assert!(
        last == BIPEDYN_STATE_STOPPING || last == BIPEDYN_STATE_STANDING,
        "after the stop: {last}"
    );
    // The commands move: the walk is not a standing still.
    let q0 = &rows[5..16];
    let moved = (0..WALK_TICKS)
        .map(|k| {
            (0..11)
                .map(|j| (rows[k * ROW + 5 + j] - q0[j]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(moved > 0.1, "largest joint excursion {moved} rad");
    // With the servo models the walk is the same walk, stopped alike, all ticks without a fault.
    for k in 0..WALK_TICKS {
        assert_eq!(
            servo_rows[k * ROW + 2],
            rows[k * ROW + 2],
            "state at tick {k}"
        );
    }
    if let Some(path) = std::env::var_os("BIPEDYN_EMBED_REFERENCE") {
        let bytes: Vec<u8> = rows
            .iter()
            .chain(&servo_rows)
            .flat_map(|x| x.to_ne_bytes())
            .collect();
        std::fs::write(&path, bytes).expect("write the reference");
    }
}

/// Walks too long or too finely sampled are statuses (the planner's bound, the heap's pre-flight check), never
/// an attempt to allocate them.
#[test]
fn oversized_walks_are_statuses() {
    let b = servo_robot();
    // SAFETY: live handle, local out-parameters.
    unsafe {
        let mut wp: WalkParamsC = core::mem::zeroed();
        assert_eq!(bipedyn_walk_params_default(b, &mut wp), Status::Ok);
        let base = wp;
        for (steps, rate) in [(u32::MAX, 200.0), (2000, 200.0), (6, 1e12), (6, f64::MAX)] {
            wp = base;
            wp.steps = steps;
            wp.sample_rate = rate;
            let mut w = null_mut();
            let s = bipedyn_walk_plan(b, &wp, &mut w);
            assert!(
                matches!(s, Status::OutOfMemory | Status::InvalidParameter),
                "steps {steps}, rate {rate}: {s:?}"
            );
            assert!(w.is_null());
        }
        bipedyn_biped_free(b);
    }
}
