//! The hobby-servo model: the torque–speed line, deadband, quantisation, command-rate hold, the integration's
//! exactness and convergence, bad input, and no allocation per step.

use bipedyn_control::servo::{HobbyServo, ServoParams, ServoState};
use bipedyn_control::Error;
use bipedyn_core::math::Real;
use bipedyn_core::testing::{count_allocations, CountingAllocator};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

/// The preset without friction, deadband or quantisation: the ideal motor.
fn ideal() -> ServoParams {
    ServoParams {
        deadband: 0.0,
        coulomb: 0.0,
        viscous: 0.0,
        command_quantum: 0.0,
        sensor_quantum: 0.0,
        command_rate: 0.0,
        ..ServoParams::servo_robot()
    }
}

fn run(servo: &mut HobbyServo, duration: Real, dt: Real, load: Real) {
    let n = (duration / dt).round() as usize;
    for _ in 0..n {
        servo.step(dt, load).unwrap();
    }
}

fn invalid_name(e: Error) -> String {
    match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn a_stalled_servo_gives_its_stall_torque() {
    // Held against a load equal to the stall torque, far from its command: at rest, full drive, the motor torque
    // is the stall torque (zero speed on the torque–speed line).
    let p = ServoParams::servo_robot();
    let mut s = HobbyServo::new(p).unwrap();
    s.set_command(1.0).unwrap();
    run(&mut s, 0.2, 1e-3, -p.stall_torque);
    assert_eq!(s.velocity(), 0.0);
    assert_eq!(s.angle(), 0.0);
    assert_eq!(s.motor_torque(), p.stall_torque);
    assert_eq!(p.torque_speed_line(0.0), p.stall_torque);
    // A load beyond the stall torque back-drives it: the speed where the line meets the load, less friction.
    let load = -2.0 * p.stall_torque;
    run(&mut s, 0.5, 1e-3, load);
    let w = (p.stall_torque + load + p.coulomb) / p.damping();
    assert!(
        (s.velocity() - w).abs() < 1e-9 * w.abs(),
        "{} vs {w}",
        s.velocity()
    );
}

#[test]
fn an_unloaded_servo_reaches_its_no_load_speed() {
    let p = ideal();
    let mut s = HobbyServo::new(p).unwrap();
    s.set_command(100.0).unwrap(); // far away: the drive stays saturated
    run(&mut s, 0.3, 1e-3, 0.0); // > 20 mechanical time constants (14 ms)
    let w0 = p.no_load_speed;
    assert!((s.velocity() - w0).abs() < 1e-7 * w0, "{}", s.velocity());
    // On the torque–speed line all the way: motor torque = τ_s (1 − ω/ω_0).
    assert!((s.motor_torque() - p.torque_speed_line(s.velocity())).abs() < 1e-12);
    assert!(s.motor_torque().abs() < 1e-6);
    // With friction the terminal speed is (τ_s − τ_c) / (k_e + b).
    let pf = ServoParams {
        coulomb: 0.1,
        viscous: 0.05,
        ..p
    };
    let mut s = HobbyServo::new(pf).unwrap();
    s.set_command(100.0).unwrap();
    run(&mut s, 0.3, 1e-3, 0.0);
    let w = (pf.stall_torque - pf.coulomb) / pf.damping();
    assert!(
        (s.velocity() - w).abs() < 1e-7 * w,
        "{} vs {w}",
        s.velocity()
    );
}

#[test]
fn saturated_motion_is_integrated_exactly() {
    // J ω̇ = τ_s − c ω from rest: ω = ω_∞ (1 − e^(−t/T)), θ = ω_∞ (t − T (1 − e^(−t/T))), T = J/c,
    // whatever the substep (the drive is constant while saturated).
    for h in [1e-3, 1e-4, 1e-5] {
        let p = ServoParams {
            max_substep: h,
            ..ideal()
        };
        let mut s = HobbyServo::new(p).unwrap();
        s.set_command(100.0).unwrap();
        let t = 0.05;
        run(&mut s, t, 1e-2, 0.0);
        let (c, big_t) = (p.damping(), p.inertia / p.damping());
        let w_inf = p.stall_torque / c;
        let w = w_inf * (1.0 - (-t / big_t).exp());
        let theta = w_inf * (t - big_t * (1.0 - (-t / big_t).exp()));
        assert!(
            (s.velocity() - w).abs() < 1e-12 * w,
            "h {h}: {} vs {w}",
            s.velocity()
        );
        assert!(
            (s.angle() - theta).abs() < 1e-12 * theta,
            "h {h}: {} vs {theta}",
            s.angle()
        );
    }
}

/// The angles every 10 ms of a 0.5 rad step response of 0.25 s (overshoot, the deadband and friction on)
/// integrated with substep h.
fn step_response(h: Real) -> Vec<Real> {
    let p = ServoParams {
        max_substep: h,
        command_quantum: 0.0,
        ..ServoParams::servo_robot()
    };
    let mut s = HobbyServo::new(p).unwrap();
    s.set_command(0.5).unwrap();
    (0..25)
        .map(|_| {
            s.step(0.01, 0.0).unwrap();
            s.angle()
        })
        .collect()
}

fn max_error(a: &[Real], b: &[Real]) -> Real {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, Real::max)
}

#[test]
fn step_size_convergence() {
    // Self-convergence against a 1e-7 s reference, largest error along the response: second order (the drive
    // at the predicted mid-substep angle; exact while saturated).
    let reference = step_response(1e-7);
    let hs = [8e-4, 4e-4, 2e-4, 1e-4];
    let errs: Vec<Real> = hs
        .iter()
        .map(|&h| max_error(&step_response(h), &reference))
        .collect();
    eprintln!("step-size convergence: substeps {hs:?} s, largest errors {errs:?} rad");
    for k in 1..errs.len() {
        let order = (errs[k - 1] / errs[k]).log2();
        assert!(
            (1.8..2.6).contains(&order),
            "errors {errs:?}: order {order}"
        );
    }
    // The default substep (5e-5 s): far below a sensor count of a 12-bit encoder (1.5e-3 rad).
    let e = max_error(
        &step_response(ServoParams::servo_robot().max_substep),
        &reference,
    );
    eprintln!("default substep: largest error {e:e} rad");
    assert!(e < 1e-6, "{e}");
}

#[test]
fn agrees_with_an_independent_rk4_integration() {
    // Without friction and quantisation the right-hand side is Lipschitz: classic RK4 with a tiny step on
    // J ω̇ = clamp(kp·dz(u − θ), ±τ_s) − (k_e + b) ω is an independent route.
    let p = ServoParams {
        deadband: 0.004,
        viscous: 0.02,
        ..ideal()
    };
    let f = |th: Real, w: Real| -> (Real, Real) {
        let a = p.drive(0.5 - th) - p.damping() * w;
        (w, a / p.inertia)
    };
    let (mut th, mut w) = (0.0, 0.0);
    let h = 1e-6;
    for _ in 0..200_000 {
        let k1 = f(th, w);
        let k2 = f(th + 0.5 * h * k1.0, w + 0.5 * h * k1.1);
        let k3 = f(th + 0.5 * h * k2.0, w + 0.5 * h * k2.1);
        let k4 = f(th + h * k3.0, w + h * k3.1);
        th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    let mut s = HobbyServo::new(ServoParams {
        max_substep: 1e-6,
        ..p
    })
    .unwrap();
    s.set_command(0.5).unwrap();
    run(&mut s, 0.2, 0.01, 0.0);
    eprintln!(
        "RK4 vs servo: {:e} rad, {:e} rad/s",
        s.angle() - th,
        s.velocity() - w
    );
    assert!((s.angle() - th).abs() < 1e-9, "{} vs {th}", s.angle());
    assert!((s.velocity() - w).abs() < 1e-7, "{} vs {w}", s.velocity());
}

#[test]
fn the_deadband_holds_the_servo_still() {
    let p = ServoParams {
        deadband: 0.02,
        command_quantum: 0.0,
        ..ServoParams::servo_robot()
    };
    let mut s = HobbyServo::new(p).unwrap();
    // A command change inside the deadband: no drive, no motion.
    s.set_command(0.015).unwrap();
    run(&mut s, 0.2, 1e-3, 0.0);
    assert_eq!((s.angle(), s.velocity(), s.motor_torque()), (0.0, 0.0, 0.0));
    // Just beyond it the servo moves, and stops with the error within the deadband plus the friction's share.
    s.set_command(0.3).unwrap();
    run(&mut s, 0.5, 1e-3, 0.0);
    let e = 0.3 - s.angle();
    assert!(s.angle() > 0.2, "{}", s.angle());
    assert_eq!(s.velocity(), 0.0, "at rest (sticking)");
    assert!(e.abs() <= p.deadband + p.coulomb / p.kp + 1e-12, "{e}");
}

#[test]
fn commands_and_sensor_readings_are_quantised() {
    let p = ServoParams::smart_bus(1000.0);
    let q = p.command_quantum;
    let mut s = HobbyServo::new(p).unwrap();
    s.set_command(0.123_456).unwrap();
    s.step(1e-3, 0.0).unwrap();
    let held = s.held_command();
    assert!((held / q - (held / q).round()).abs() < 1e-9 && (held - 0.123_456).abs() <= 0.5 * q);
    run(&mut s, 0.5, 1e-3, 0.0);
    let m = s.measured();
    assert!((m / p.sensor_quantum - (m / p.sensor_quantum).round()).abs() < 1e-9);
    assert!((m - s.angle()).abs() <= 0.5 * p.sensor_quantum);
    // The servo settles to the held command within a sensor count, the deadband and the friction's share.
    let bound = 0.5 * p.sensor_quantum + p.deadband + p.coulomb / p.kp + 1e-12;
    assert!((s.angle() - held).abs() <= bound, "{}", s.angle() - held);
}

#[test]
fn the_command_is_sampled_and_held_at_the_command_rate() {
    for (rate, period_steps) in [(50.0, 20), (333.0, 4), (1000.0, 1)] {
        let p = ServoParams {
            command_rate: rate,
            command_quantum: 0.0,
            ..ServoParams::servo_robot()
        };
        let mut s = HobbyServo::new(p).unwrap();
        // At t = 0 the servo samples 0; the command changes at 0.5 ms, which it sees at the next sample.
        s.step(5e-4, 0.0).unwrap();
        s.set_command(0.2).unwrap();
        let mut seen = None;
        for k in 1..=40 {
            s.step(5e-4, 0.0).unwrap();
            if seen.is_none() && s.held_command() == 0.2 {
                seen = Some(k + 1); // half-milliseconds since t = 0
            }
            if seen.is_none() {
                assert_eq!(
                    s.angle(),
                    0.0,
                    "moved before sampling the command ({rate} Hz)"
                );
            }
        }
        // The first sampling instant after 0.5 ms is 1/rate (333 Hz: 3.003 ms, inside the 7th half-ms).
        let expect = ((1.0 / rate) / 5e-4).ceil() as usize;
        assert_eq!(seen, Some(expect.max(2)), "{rate} Hz ({period_steps} ms)");
    }
    // Sampled at every step when the rate is 0.
    let mut s = HobbyServo::new(ideal()).unwrap();
    s.set_command(0.2).unwrap();
    s.step(1e-3, 0.0).unwrap();
    assert_eq!(s.held_command(), 0.2);
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut s = HobbyServo::servo_robot();
    for dt in [0.0, -1e-3, Real::NAN, Real::INFINITY, 11.0] {
        assert_eq!(
            invalid_name(s.step(dt, 0.0).unwrap_err()),
            "dt",
            "dt = {dt}"
        );
    }
    assert_eq!(
        invalid_name(s.step(1e-3, Real::NAN).unwrap_err()),
        "load_torque"
    );
    assert_eq!(
        invalid_name(s.set_command(Real::NAN).unwrap_err()),
        "command"
    );
    assert_eq!(invalid_name(s.reset(Real::INFINITY).unwrap_err()), "angle");
    let bad_state = ServoState {
        velocity: Real::NAN,
        ..*s.state()
    };
    assert_eq!(
        invalid_name(s.set_state(bad_state).unwrap_err()),
        "ServoState.velocity"
    );
    let bad_state = ServoState {
        until_sample: 1.0,
        ..*s.state()
    };
    assert_eq!(
        invalid_name(s.set_state(bad_state).unwrap_err()),
        "ServoState.until_sample"
    );
    // The state is untouched by the refused calls.
    assert_eq!(*s.state(), ServoState::at_rest(s.params(), 0.0));
    let p = ServoParams::servo_robot();
    let cases: [(ServoParams, &str); 8] = [
        (ServoParams { kp: 0.0, ..p }, "ServoParams.kp"),
        (
            ServoParams {
                stall_torque: Real::NAN,
                ..p
            },
            "ServoParams.stall_torque",
        ),
        (
            ServoParams {
                no_load_speed: -1.0,
                ..p
            },
            "ServoParams.no_load_speed",
        ),
        (
            ServoParams {
                deadband: -1e-3,
                ..p
            },
            "ServoParams.deadband",
        ),
        (ServoParams { inertia: 0.0, ..p }, "ServoParams.inertia"),
        (ServoParams { coulomb: 1.5, ..p }, "ServoParams.coulomb"),
        (
            ServoParams {
                command_rate: 1e6,
                ..p
            },
            "ServoParams.command_rate",
        ),
        (
            ServoParams {
                max_substep: 0.1,
                ..p
            },
            "ServoParams.max_substep",
        ),
    ];
    for (params, name) in cases {
        assert_eq!(invalid_name(HobbyServo::new(params).unwrap_err()), name);
    }
    // simulate: lengths, NaN and times that do not increase.
    let t = [0.0, 0.01, 0.02];
    let mut out = [0.0; 3];
    let e = s.simulate(&t, &[0.0; 2], None, &mut out).unwrap_err();
    assert!(matches!(
        e,
        Error::Core(bipedyn_core::Error::SizeMismatch {
            what: "command",
            expected: 3,
            got: 2
        })
    ));
    let e = s
        .simulate(&[0.0, 0.01, 0.01], &[0.0; 3], None, &mut out)
        .unwrap_err();
    assert_eq!(invalid_name(e), "time[2]");
    let e = s
        .simulate(&t, &[0.0, Real::NAN, 0.0], None, &mut out)
        .unwrap_err();
    assert!(matches!(
        e,
        Error::Core(bipedyn_core::Error::NonFinite {
            what: "command",
            index: 1,
            ..
        })
    ));
}

#[test]
fn steps_allocate_nothing() {
    let mut s = HobbyServo::new(ServoParams::smart_bus(333.0)).unwrap();
    let (n, ()) = count_allocations(|| {
        for k in 0..20_000 {
            let t = k as Real * 5e-3;
            s.set_command(0.5 * (3.0 * t).sin()).unwrap();
            s.step(5e-3, 0.1 * (t).cos()).unwrap();
        }
    });
    assert_eq!(n, 0);
    let time: Vec<Real> = (0..1000).map(|k| k as Real * 2e-3).collect();
    let command: Vec<Real> = time
        .iter()
        .map(|t| if *t > 0.1 { 0.4 } else { 0.0 })
        .collect();
    let mut out = vec![0.0; time.len()];
    let (n, r) = count_allocations(|| s.simulate(&time, &command, None, &mut out));
    r.unwrap();
    assert_eq!(n, 0);
}
