//! The walking controller: it tracks the plan exactly (commands = the planner's samples and torques at
//! sample times), its state machine, every fault, zero allocations over 1,000,000 ticks, no panic on random
//! input.

use bipedyn_control::controller::{
    ControllerOptions, Fault, LimitPolicy, Measurement, PlannedWalk, Quantity, ReferenceSource,
    Refusal, State, TickInput, WalkingController,
};
use bipedyn_control::Error;
use bipedyn_core::gait::dynamics::{plan, Walk};
use bipedyn_core::gait::plan::{Support, WalkParams};
use bipedyn_core::gait::walk::NQ;
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::testing::{count_allocations, CountingAllocator, SplitMix64};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn servo_walk(steps: usize) -> (Biped11Params, Walk) {
    let biped = Biped11Params::servo_robot();
    let params = WalkParams {
        steps,
        ..WalkParams::for_biped(&biped)
    };
    let walk = plan(&biped, &params).unwrap();
    (biped, walk)
}

/// Ticks `c` at walk sample `i`'s time plus `offset` with the plan's own state as the measurement.
fn on_plan(walk: &Walk, i: usize, t: Real) -> TickInput {
    TickInput::new(t, walk.plan.q[i], walk.plan.qd[i])
}

#[test]
fn commands_are_the_plan_and_its_torques_at_sample_times() {
    let (biped, walk) = servo_walk(3);
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    assert_eq!(c.state(), State::Standing);
    assert!(c.plan_excesses().is_empty());
    c.request_start().unwrap();
    let n = walk.plan.len();
    let mut supports = [0usize; 3];
    for i in 0..n {
        let out = *c.tick(&on_plan(&walk, i, walk.plan.task.time[i]));
        let expected_state = if i + 1 == n {
            State::Standing
        } else {
            State::Walking
        };
        assert_eq!(out.state, expected_state, "sample {i}");
        assert_eq!(out.walk_time, walk.plan.task.time[i]);
        assert_eq!(out.support, walk.plan.task.support[i]);
        assert_eq!(out.position, walk.plan.q[i], "sample {i}");
        if i + 1 < n {
            assert_eq!(out.velocity, walk.plan.qd[i], "sample {i}");
            // The planner's own torques, bit for bit (the same routine on the same numbers).
            assert_eq!(out.torque, walk.dynamics.torque[i], "sample {i}");
        }
        assert_eq!(out.tracking_error, [0.0; NQ]);
        assert_eq!(
            (
                out.clamped_position,
                out.clamped_velocity,
                out.clamped_torque
            ),
            (0, 0, 0)
        );
        supports[walk.plan.task.support[i] as usize] += 1;
    }
    assert!(
        supports.iter().all(|&k| k > 0),
        "double, left and right support all tracked"
    );
}

#[test]
fn between_samples_the_reference_is_the_walk_planned_at_twice_the_rate() {
    // An independent route for the interpolation: the same walk planned at 400 Hz has samples halfway
    // between the 200 Hz ones. The plans differ by the preview controller's discretisation; the Hermite
    // midpoints of the 200 Hz plan agree with the 400 Hz samples to that level.
    let biped = Biped11Params::servo_robot();
    let params = WalkParams {
        steps: 2,
        ..WalkParams::for_biped(&biped)
    };
    let coarse = plan(&biped, &params).unwrap();
    let fine = plan(
        &biped,
        &WalkParams {
            sample_rate: 2.0 * params.sample_rate,
            ..params.clone()
        },
    )
    .unwrap();
    let mut source = PlannedWalk::new(&coarse).unwrap();
    let (mut dq, mut dqd, mut q_scale) = (0.0 as Real, 0.0 as Real, 0.0 as Real);
    for k in (1..fine.plan.len() - 1).step_by(2) {
        let s = fine.plan.task.time[k];
        let r = source.reference(s).unwrap();
        assert_eq!(r.support, coarse.plan.task.support[(k - 1) / 2]);
        for j in 0..NQ {
            dq = dq.max((r.q[j] - fine.plan.q[k][j]).abs());
            dqd = dqd.max((r.qd[j] - fine.plan.qd[k][j]).abs());
            q_scale = q_scale.max(fine.plan.qd[k][j].abs());
        }
    }
    // Both plans follow the same ZMP reference; at 5 ms the midpoints agree to well under a milliradian.
    assert!(dq < 2e-3, "position: {dq} rad");
    assert!(dqd < 0.05 * q_scale, "velocity: {dqd} rad/s of {q_scale}");
    // And the interpolant is continuous across a sample: just before and at a sample time.
    let i = 300;
    let t = coarse.plan.task.time[i];
    let before = source.reference(t - 1e-9).unwrap();
    let at = source.reference(t).unwrap();
    for j in 0..NQ {
        assert!((before.q[j] - at.q[j]).abs() < 1e-7);
        assert!((before.qd[j] - at.qd[j]).abs() < 1e-4);
    }
}

#[test]
fn stop_finishes_the_step_and_comes_to_rest_on_both_feet_then_resumes() {
    let (biped, walk) = servo_walk(4);
    let options = ControllerOptions::default();
    let mut c = WalkingController::new(&biped, &walk, &options).unwrap();
    assert_eq!(c.request_stop(), Err(Refusal::NotWalking));
    c.request_start().unwrap();
    let dt = 0.005;
    let mut t = 0.0;
    let tick = |c: &mut WalkingController, t: Real| {
        let q = c.output().position;
        *c.tick(&TickInput::new(t, q, [0.0; NQ]))
    };
    // Walk into the second step's single support.
    let first_single = walk
        .plan
        .task
        .support
        .iter()
        .position(|s| *s != Support::Double)
        .unwrap();
    let stop_at = walk.plan.task.time[first_single] + 0.6;
    let mut walking_jump: Real = 0.0;
    let mut previous = *c.output();
    while t < stop_at {
        let out = tick(&mut c, t);
        assert_eq!(out.state, State::Walking);
        for j in 0..NQ {
            walking_jump = walking_jump.max((out.velocity[j] - previous.velocity[j]).abs());
        }
        previous = out;
        t += dt;
    }
    let support_at_request = c.output().support;
    assert_ne!(
        support_at_request,
        Support::Double,
        "the stop is asked in single support"
    );
    c.request_stop().unwrap();
    let mut states = Vec::new();
    let mut max_velocity_jump: Real = 0.0;
    for _ in 0..400 {
        let out = tick(&mut c, t);
        t += dt;
        if states.last() != Some(&out.state) {
            states.push(out.state);
        }
        if out.state == State::Stopping && out.support != Support::Double {
            assert_eq!(out.support, support_at_request, "the current step finishes");
        }
        for j in 0..NQ {
            max_velocity_jump =
                max_velocity_jump.max((out.velocity[j] - previous.velocity[j]).abs());
        }
        previous = out;
        if out.state == State::Standing {
            break;
        }
    }
    assert_eq!(states, [State::Stopping, State::Standing]);
    let rest = *c.output();
    assert_eq!(rest.support, Support::Double, "standing on both feet");
    assert_eq!(rest.velocity, [0.0; NQ]);
    assert!(
        rest.walk_time < walk.plan.task.time[walk.plan.len() - 1] - 1.0,
        "stopped mid-walk"
    );
    // The slow-down is smooth: no velocity step much larger than walking's own.
    assert!(
        max_velocity_jump < 1.5 * walking_jump,
        "velocity jump {max_velocity_jump} rad/s per tick, walking {walking_jump}"
    );
    // Standing stays put.
    for _ in 0..20 {
        let out = tick(&mut c, t);
        t += dt;
        assert_eq!(out.state, State::Standing);
        assert_eq!(out.position, rest.position);
    }
    // The feedforward at rest is the static torque of that posture: the planner's routine with zero rates.
    c.request_start().unwrap();
    let resumed = tick(&mut c, t);
    t += dt;
    assert_eq!(resumed.state, State::Walking);
    assert!(resumed.walk_time >= rest.walk_time && resumed.walk_time < rest.walk_time + 1e-3);
    let mut last = resumed;
    while c.state() == State::Walking {
        last = tick(&mut c, t);
        t += dt;
        assert!(t < 60.0);
    }
    assert_eq!(last.state, State::Standing);
    assert_eq!(
        last.walk_time,
        walk.plan.task.time[walk.plan.len() - 1] - walk.plan.task.time[0]
    );
    assert_eq!(last.position, walk.plan.q[walk.plan.len() - 1]);
    // The walk ends in the posture it starts from: it can be walked again.
    assert!(c.source().loops());
    c.request_start().unwrap();
    let again = tick(&mut c, t);
    assert_eq!((again.state, again.walk_time), (State::Walking, 0.0));
}

#[test]
fn hold_freezes_at_the_measured_pose_with_the_gravity_holding_torque() {
    let (biped, walk) = servo_walk(2);
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    c.request_start().unwrap();
    // Into left single support.
    let i = walk
        .plan
        .task
        .support
        .iter()
        .position(|s| *s == Support::Left)
        .unwrap()
        + 10;
    for k in 0..i {
        c.tick(&on_plan(&walk, k, walk.plan.task.time[k]));
    }
    let mut measured = walk.plan.q[i];
    measured[7] += 0.01;
    c.request_hold();
    let t = walk.plan.task.time[i];
    let out = *c.tick(&TickInput::new(t, measured, [0.0; NQ]));
    assert_eq!(out.state, State::Hold);
    assert_eq!(out.position, measured);
    assert_eq!(out.velocity, [0.0; NQ]);
    assert_eq!(out.support, Support::Left);
    // An independent route for the swing (right) leg: it carries no load, so its holding torques are the
    // fixed-base gravity torques of biped11 (torso upright).
    let model = biped.build().unwrap();
    let mut data = bipedyn_core::Data::new(&model);
    let g = bipedyn_core::algorithm::rnea::gravity_torques(&model, &mut data, &measured)
        .unwrap()
        .clone();
    for j in 6..NQ {
        assert!(
            (out.torque[j] - g[j]).abs() < 1e-12 * (1.0 + g[j].abs()),
            "joint {j}: {} vs {}",
            out.torque[j],
            g[j]
        );
    }
    // The stance leg carries the weight: its hip-roll torque is far from the unloaded one.
    assert!((out.torque[1] - g[1]).abs() > 0.1);
    // Frozen, whatever comes.
    for k in 1..50 {
        let mut q = walk.plan.q[i + k];
        q[3] += 0.001 * k as Real;
        let o = *c.tick(&TickInput::new(t + 0.005 * k as Real, q, [0.0; NQ]));
        assert_eq!(
            (o.state, o.position, o.torque),
            (State::Hold, out.position, out.torque)
        );
    }
    assert_eq!(c.request_start(), Err(Refusal::Holding));
    c.reset();
    assert_eq!(c.state(), State::Standing);
    c.request_start().unwrap();
    let o = *c.tick(&on_plan(&walk, 0, 100.0));
    assert_eq!(o.state, State::Walking);
}

/// A controller walking the plan until sample `upto`, for the fault tests.
fn walking(upto: usize) -> (WalkingController, Walk) {
    let (biped, walk) = servo_walk(2);
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    c.request_start().unwrap();
    for k in 0..upto {
        assert_eq!(
            c.tick(&on_plan(&walk, k, walk.plan.task.time[k])).state,
            State::Walking
        );
    }
    (c, walk)
}

/// Checks that `input` at sample `i` faults with `expected` and holds at the last valid measured pose.
fn faults_with(input: TickInput, i: usize, expected: impl Fn(&Fault) -> bool) {
    let (_, walk) = servo_walk(2);
    faults_holding_at(input, i, expected, walk.plan.q[i - 1]);
}

/// [`faults_with`], holding at `held`.
fn faults_holding_at(
    input: TickInput,
    i: usize,
    expected: impl Fn(&Fault) -> bool,
    held: [Real; NQ],
) {
    let (mut c, walk) = walking(i);
    let out = *c.tick(&input);
    match out.state {
        State::Fault(f) => assert!(expected(&f), "got {f:?}"),
        s => panic!("no fault: {s:?}"),
    }
    assert_eq!(out.position, held, "held at the last valid measurement");
    assert_eq!(out.velocity, [0.0; NQ]);
    assert!(out.torque.iter().all(|x| x.is_finite()));
    // Latched: a good tick afterwards changes nothing.
    let next = *c.tick(&on_plan(&walk, i + 1, walk.plan.task.time[i + 1]));
    assert_eq!((next.state, next.position), (out.state, out.position));
    assert_eq!(c.request_start(), Err(Refusal::Holding));
}

#[test]
fn every_bad_measurement_is_a_fault_that_holds() {
    let i = 400;
    let (_, walk) = servo_walk(2);
    let t = walk.plan.task.time[i];
    let good = on_plan(&walk, i, t);
    let mut nan_q = good;
    nan_q.q.as_mut().unwrap()[4] = Real::NAN;
    faults_with(nan_q, i, |f| {
        *f == Fault::NonFinite {
            what: Measurement::Position,
            index: 4,
        }
    });
    let mut inf_qd = good;
    inf_qd.qd.as_mut().unwrap()[2] = Real::INFINITY;
    faults_with(inf_qd, i, |f| {
        *f == Fault::NonFinite {
            what: Measurement::Velocity,
            index: 2,
        }
    });
    faults_with(
        TickInput {
            time: Real::NAN,
            ..good
        },
        i,
        |f| {
            *f == Fault::NonFinite {
                what: Measurement::Time,
                index: 0,
            }
        },
    );
    faults_with(
        TickInput {
            imu: Some([0.0, Real::NAN, 0.0, 1.0]),
            ..good
        },
        i,
        |f| {
            *f == Fault::NonFinite {
                what: Measurement::Orientation,
                index: 1,
            }
        },
    );
    faults_with(
        TickInput {
            imu: Some([0.0, 0.0, 0.0, 1.1]),
            ..good
        },
        i,
        |f| matches!(f, Fault::BadOrientation { norm } if (norm - 1.1).abs() < 1e-12),
    );
    // 0.6 rad of pitch (about y): beyond the 0.5 rad tilt bound.
    let (s, co) = ((0.3 as Real).sin(), (0.3 as Real).cos());
    faults_with(
        TickInput {
            imu: Some([0.0, s, 0.0, co]),
            ..good
        },
        i,
        |f| matches!(f, Fault::Tilt { angle, .. } if (angle - 0.6).abs() < 1e-9),
    );
    faults_with(
        TickInput {
            time: walk.plan.task.time[i - 2],
            ..good
        },
        i,
        |f| matches!(f, Fault::TimeBackwards { .. }),
    );
    faults_with(
        TickInput {
            time: t + 0.06,
            ..good
        },
        i,
        |f| matches!(f, Fault::LateTick { interval, .. } if (interval - 0.065).abs() < 1e-9),
    );
    let mut out_of_range = good;
    out_of_range.q.as_mut().unwrap()[3] = -0.2; // knee range [0, 140°], tolerance 0.05 rad
    faults_with(
        out_of_range,
        i,
        |f| matches!(f, Fault::OutOfRange { joint: 3, value, .. } if *value == -0.2),
    );
    let mut off_track = good;
    off_track.q.as_mut().unwrap()[8] += 0.4;
    // A valid measurement far from the reference: held where the robot is, not pulled back.
    faults_holding_at(
        off_track,
        i,
        |f| matches!(f, Fault::TrackingError { joint: 8, error, .. } if (error - 0.4).abs() < 1e-12),
        off_track.q.unwrap(),
    );
    // A small tilt within the bound and a unit quaternion are fine.
    let (mut c, _) = walking(i);
    let (s, co) = ((0.1 as Real).sin(), (0.1 as Real).cos());
    let out = c.tick(&TickInput {
        imu: Some([s, 0.0, 0.0, co]),
        ..good
    });
    assert_eq!(out.state, State::Walking);
}

#[test]
fn missing_positions_are_tolerated_for_a_few_ticks_then_fault() {
    let i = 400;
    let (mut c, walk) = walking(i);
    let missing = |k: usize| TickInput {
        time: walk.plan.task.time[k],
        q: None,
        qd: None,
        imu: None,
    };
    for k in 0..2 {
        let out = *c.tick(&missing(i + k));
        assert_eq!(out.state, State::Walking);
        assert_eq!(out.missing_ticks, k as u32 + 1);
        assert_eq!(
            out.position,
            walk.plan.q[i + k],
            "commands from the reference"
        );
    }
    // A measurement resets the count; velocities alone may be missing.
    let out = *c.tick(&TickInput {
        qd: None,
        ..on_plan(&walk, i + 2, walk.plan.task.time[i + 2])
    });
    assert_eq!((out.state, out.missing_ticks), (State::Walking, 0));
    for k in 3..5 {
        assert_eq!(c.tick(&missing(i + k)).state, State::Walking);
    }
    let out = *c.tick(&missing(i + 5));
    assert_eq!(
        out.state,
        State::Fault(Fault::MissingMeasurement { ticks: 3 })
    );
    assert_eq!(
        out.position,
        walk.plan.q[i + 2],
        "held at the last measured pose"
    );
}

#[test]
fn a_plan_beyond_the_servos_is_refused_or_clamped_and_reported() {
    let mut biped = Biped11Params::servo_robot();
    // Servos of half the torque and 3 rad/s: the default walk needs more (0.63 N·m at the hip roll, 4.4
    // rad/s at the hip pitch).
    biped.limits = bipedyn_core::model::biped11::Biped11Limits::paper([3.0; 6], [0.4; 6]);
    let params = WalkParams {
        steps: 2,
        ..WalkParams::for_biped(&biped)
    };
    let walk = plan(&biped, &params).unwrap();
    let e = WalkingController::new(&biped, &walk, &ControllerOptions::default())
        .err()
        .unwrap();
    let Error::PlanExceedsServos { excesses } = &e else {
        panic!("{e:?}")
    };
    assert!(excesses.iter().any(|x| x.quantity == Quantity::Speed));
    assert!(excesses.iter().any(|x| x.quantity == Quantity::Torque));
    for x in excesses {
        assert!(x.peak > x.limit);
        let series = match x.quantity {
            Quantity::Speed => &walk.plan.qd,
            Quantity::Torque => &walk.dynamics.torque,
        };
        let peak = series.iter().map(|v| v[x.joint].abs()).fold(0.0, Real::max);
        assert_eq!(x.peak, peak);
    }
    assert!(e.to_string().contains("left_hip_pitch speed"), "{e}");
    // Clamped instead: the list is kept and every tick reports what it clamps.
    let options = ControllerOptions {
        limit_policy: LimitPolicy::Clamp,
        ..ControllerOptions::default()
    };
    let mut c = WalkingController::new(&biped, &walk, &options).unwrap();
    assert_eq!(c.plan_excesses(), &excesses[..]);
    c.request_start().unwrap();
    let (mut velocity_flags, mut torque_flags) = (0u16, 0u16);
    for i in 0..walk.plan.len() {
        let out = *c.tick(&on_plan(&walk, i, walk.plan.task.time[i]));
        for j in 0..NQ {
            assert!(out.velocity[j].abs() <= 3.0);
            assert!(out.torque[j].abs() <= 0.4);
            let clamped = walk.dynamics.torque[i][j].abs() > 0.4 && i + 1 < walk.plan.len();
            assert_eq!(
                out.clamped_torque & (1 << j) != 0,
                clamped,
                "sample {i} joint {j}"
            );
        }
        velocity_flags |= out.clamped_velocity;
        torque_flags |= out.clamped_torque;
    }
    for x in excesses {
        let flags = match x.quantity {
            Quantity::Speed => velocity_flags,
            Quantity::Torque => torque_flags,
        };
        assert!(flags & (1 << x.joint) != 0);
    }
}

#[test]
fn bad_options_and_walks_are_typed_errors() {
    let (biped, walk) = servo_walk(1);
    for (field, options) in [
        (
            "ControllerOptions.tracking_bound",
            ControllerOptions {
                tracking_bound: Real::NAN,
                ..Default::default()
            },
        ),
        (
            "ControllerOptions.stop_ramp",
            ControllerOptions {
                stop_ramp: 0.0,
                ..Default::default()
            },
        ),
        (
            "ControllerOptions.range_tolerance",
            ControllerOptions {
                range_tolerance: -1.0,
                ..Default::default()
            },
        ),
        (
            "ControllerOptions.max_tick_interval",
            ControllerOptions {
                max_tick_interval: Real::INFINITY,
                ..Default::default()
            },
        ),
    ] {
        match WalkingController::new(&biped, &walk, &options) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: {:?}", other.err()),
        }
    }
    let mut one = walk.clone();
    for v in [&mut one.plan.q, &mut one.plan.qd, &mut one.plan.qdd] {
        v.truncate(1);
    }
    assert!(matches!(
        PlannedWalk::new(&one),
        Err(Error::InvalidWalk { .. })
    ));
    let mut short = walk.clone();
    short.plan.qd.truncate(10);
    assert!(matches!(
        PlannedWalk::new(&short),
        Err(Error::Core(bipedyn_core::Error::SizeMismatch { .. }))
    ));
    let mut nan = walk.clone();
    nan.plan.qd[5][2] = Real::NAN;
    assert!(matches!(
        WalkingController::new(&biped, &nan, &ControllerOptions::default()),
        Err(Error::Core(bipedyn_core::Error::NonFinite {
            what: "walk.plan.qd",
            ..
        }))
    ));
    let mut uneven = walk.clone();
    uneven.plan.task.time[7] += 0.004;
    assert!(matches!(
        PlannedWalk::new(&uneven),
        Err(Error::InvalidWalk { .. })
    ));
}

#[test]
fn a_million_ticks_allocate_nothing() {
    let (biped, walk) = servo_walk(2);
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    let dt = 0.005;
    let mut input = TickInput::new(0.0, walk.plan.q[0], [0.0; NQ]);
    let (mut walks, mut stops, mut holds) = (0, 0, 0);
    let mut brought_back = false;
    let (n, ()) = count_allocations(|| {
        for k in 0..1_000_000u32 {
            input.time = k as Real * dt;
            // Measurements on the commands (a perfect servo one tick late); after a reset the robot is
            // brought back to the walk's first posture.
            input.q = Some(if brought_back {
                walk.plan.q[0]
            } else {
                c.output().position
            });
            brought_back = false;
            let out = c.tick(&input);
            match out.state {
                // Walking, stopping, resuming and holding for the first 100,000 ticks (about 80 walks), then
                // standing.
                State::Standing if k < 100_000 => {
                    if c.request_start().is_ok() {
                        walks += 1;
                    }
                }
                State::Walking if k % 1777 == 0 => {
                    if c.request_stop().is_ok() {
                        stops += 1;
                    }
                }
                State::Walking if k % 25_001 == 0 => {
                    c.request_hold();
                    holds += 1;
                }
                State::Hold => {
                    c.reset();
                    brought_back = true;
                }
                State::Fault(f) => panic!("fault {f:?} at tick {k}"),
                _ => {}
            }
        }
    });
    assert_eq!(n, 0, "{n} allocations");
    assert!(
        walks > 50 && stops > 20 && holds >= 2,
        "{walks} walks, {stops} stops, {holds} holds"
    );
}

#[test]
fn random_input_never_panics_and_commands_stay_finite() {
    let (biped, walk) = servo_walk(2);
    let options = ControllerOptions::default();
    let mut c = WalkingController::new(&biped, &walk, &options).unwrap();
    let mut rng = SplitMix64::new(12);
    let weird = |rng: &mut SplitMix64, x: Real| -> Real {
        match rng.below(12) {
            0 => Real::NAN,
            1 => Real::INFINITY,
            2 => Real::NEG_INFINITY,
            3 => 1e300,
            4 => -1e-300,
            5 => rng.uniform(-10.0, 10.0),
            _ => x + rng.uniform(-0.01, 0.01),
        }
    };
    let mut t: Real = 0.0;
    let mut states = [0usize; 5];
    for k in 0..20_000 {
        let i = (k * 7) % walk.plan.len();
        let mut q = walk.plan.q[i];
        let mut qd = walk.plan.qd[i];
        let bad = rng.below(10) == 0;
        if bad {
            for j in 0..NQ {
                q[j] = weird(&mut rng, q[j]);
                qd[j] = weird(&mut rng, qd[j]);
            }
        }
        t = match rng.below(50) {
            0 => weird(&mut rng, t),
            1 => t - 0.01,
            2 => t + 1.0,
            _ => t + 0.005,
        };
        if !t.is_finite() {
            t = k as Real;
        }
        let imu = match rng.below(4) {
            0 => None,
            1 => Some([
                weird(&mut rng, 0.0),
                weird(&mut rng, 0.0),
                0.0,
                weird(&mut rng, 1.0),
            ]),
            _ => Some([0.0, 0.0, 0.0, 1.0]),
        };
        let input = TickInput {
            time: if rng.below(100) == 0 { Real::NAN } else { t },
            q: if rng.below(20) == 0 { None } else { Some(q) },
            qd: if rng.below(3) == 0 { None } else { Some(qd) },
            imu,
        };
        let out = *c.tick(&input);
        for j in 0..NQ {
            assert!(
                out.position[j].is_finite()
                    && out.velocity[j].is_finite()
                    && out.torque[j].is_finite()
            );
        }
        states[match out.state {
            State::Standing => 0,
            State::Walking => 1,
            State::Stopping => 2,
            State::Hold => 3,
            State::Fault(_) => 4,
        }] += 1;
        match rng.below(40) {
            0 => {
                let _ = c.request_start();
            }
            1 => {
                let _ = c.request_stop();
            }
            2 => c.request_hold(),
            3 | 4 | 5 => c.reset(),
            _ => {}
        }
        if matches!(out.state, State::Fault(_)) && rng.below(3) == 0 {
            c.reset();
        }
    }
    assert!(
        states.iter().all(|&n| n > 0),
        "every state visited: {states:?}"
    );
}
