//! Servo calibration: angle ⇄ pulse round trips, clamping reported per joint, validation, no allocation.

use bipedyn_control::servo::{ClampLimit, Direction, ServoBank, ServoCalibration};
use bipedyn_control::Error;
use bipedyn_core::math::Real;
use bipedyn_core::model::biped11::{Biped11Params, JOINT_NAMES};
use bipedyn_core::testing::{count_allocations, CountingAllocator, SplitMix64};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn knee() -> ServoCalibration {
    let p = Biped11Params::servo_robot();
    ServoCalibration::for_joint(&p.limits.knee, Direction::Reversed).unwrap()
}

#[test]
fn angle_to_pulse_round_trips() {
    let bank = ServoBank::for_biped(&Biped11Params::servo_robot()).unwrap();
    assert_eq!(bank.len(), 11);
    assert_eq!(bank.names(), JOINT_NAMES);
    let mut rng = SplitMix64::new(12);
    let mut report = bank.new_report();
    let (mut pulses, mut back) = ([0.0; 11], [0.0; 11]);
    for _ in 0..200 {
        let angles: Vec<Real> = bank
            .calibrations()
            .iter()
            .map(|c| rng.uniform(c.angle_min, c.angle_max))
            .collect();
        assert_eq!(
            bank.to_pulses(&angles, &mut pulses, &mut report).unwrap(),
            0
        );
        assert!(!report.any());
        bank.to_angles(&pulses, &mut back).unwrap();
        for k in 0..11 {
            assert!((back[k] - angles[k]).abs() <= 8.0 * Real::EPSILON, "{k}");
            assert!((500.0..=2500.0).contains(&pulses[k]));
        }
    }
    // Pulse → angle → pulse, a reversed servo included.
    for c in [knee(), bank.calibrations()[0]] {
        for p in [500.0, 1234.5, 1500.0, 2500.0] {
            let a = c.angle_of(p);
            assert!((c.pulse_of(a) - p).abs() <= 4.0 * Real::EPSILON * 2500.0);
        }
    }
    // The preset's numbers: 2000 µs over π rad, centre 1500 µs at the middle of the joint range.
    let c = knee();
    let mid = 0.5 * (c.angle_min + c.angle_max);
    assert!((c.pulse_of(mid) - 1500.0).abs() < 1e-9);
    let span = c.pulse_of(c.angle_min) - c.pulse_of(c.angle_max); // reversed: decreasing
    assert!((span - 2000.0 / core::f64::consts::PI * (c.angle_max - c.angle_min)).abs() < 1e-9);
}

#[test]
fn every_clamp_is_reported_per_joint() {
    let bank = ServoBank::for_biped(&Biped11Params::servo_robot()).unwrap();
    let cals = bank.calibrations().to_vec();
    let mut angles: Vec<Real> = cals
        .iter()
        .map(|c| 0.5 * (c.angle_min + c.angle_max))
        .collect();
    angles[3] = cals[3].angle_max + 0.25; // left knee beyond its range
    angles[9] = cals[9].angle_min - 0.125; // right ankle pitch below its range
    let mut report = bank.new_report();
    let mut pulses = [0.0; 11];
    assert_eq!(
        bank.to_pulses(&angles, &mut pulses, &mut report).unwrap(),
        2
    );
    assert_eq!(report.count(), 2);
    let clamped: Vec<usize> = report.clamped().map(|(k, _)| k).collect();
    assert_eq!(clamped, [3, 9]);
    let r = report.joints()[3].range.unwrap();
    assert_eq!(r.limit, ClampLimit::AngleMax);
    assert_eq!((r.requested, r.applied), (angles[3], cals[3].angle_max));
    assert!((r.excess() - 0.25).abs() < 1e-12);
    assert_eq!(pulses[3], cals[3].pulse_of(cals[3].angle_max));
    let r = report.joints()[9].range.unwrap();
    assert_eq!(r.limit, ClampLimit::AngleMin);
    assert!((r.excess() - 0.125).abs() < 1e-12);
    assert!(report.joints()[3].pulse.is_none());
    // The report is overwritten by the next conversion.
    angles[3] = cals[3].angle_max;
    angles[9] = cals[9].angle_min;
    assert_eq!(
        bank.to_pulses(&angles, &mut pulses, &mut report).unwrap(),
        0
    );
    assert!(!report.any());

    // Pulse limits tighter than the joint range: the pulse stage clamps and says so, with µs.
    let c = ServoCalibration {
        pulse_min: 1000.0,
        pulse_max: 2000.0,
        ..knee()
    };
    let (p, j) = c.to_pulse(c.angle_min); // reversed: the lowest angle is the longest pulse
    assert!(j.range.is_none());
    let pc = j.pulse.unwrap();
    assert_eq!(
        (pc.limit, pc.applied, p),
        (ClampLimit::PulseMax, 2000.0, 2000.0)
    );
    assert!((pc.requested - c.pulse_of(c.angle_min)).abs() < 1e-12);
    // Both stages at once.
    let (p, j) = c.to_pulse(c.angle_max + 1.0);
    assert_eq!(j.range.unwrap().limit, ClampLimit::AngleMax);
    assert_eq!(j.pulse.unwrap().limit, ClampLimit::PulseMin);
    assert_eq!(p, 1000.0);
}

#[test]
fn bad_calibrations_and_inputs_are_typed_errors() {
    let c = knee();
    let name = |e: Error| match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("{other:?}"),
    };
    let cases = [
        (
            ServoCalibration {
                pulse_per_rad: 0.0,
                ..c
            },
            "S.pulse_per_rad",
        ),
        (
            ServoCalibration {
                pulse_max: 400.0,
                ..c
            },
            "S.pulse_max",
        ),
        (
            ServoCalibration {
                centre_pulse: 3000.0,
                ..c
            },
            "S.centre_pulse",
        ),
        (
            ServoCalibration {
                zero_offset: Real::NAN,
                ..c
            },
            "S.zero_offset",
        ),
        (
            ServoCalibration {
                angle_max: -1.0,
                ..c
            },
            "S.angle_max",
        ),
        (
            ServoCalibration {
                angle_min: Real::NEG_INFINITY,
                ..c
            },
            "S.angle_min",
        ),
    ];
    for (bad, field) in cases {
        assert_eq!(name(bad.validate("S").unwrap_err()), field);
    }
    let e = ServoBank::new(
        vec!["a".into(), "b".into()],
        vec![
            c,
            ServoCalibration {
                pulse_min: -1.0,
                ..c
            },
        ],
    )
    .unwrap_err();
    assert_eq!(name(e), "ServoBank[b].pulse_min");
    let bank = ServoBank::new(vec!["a".into(), "b".into()], vec![c, c]).unwrap();
    let mut report = bank.new_report();
    let mut pulses = [0.0; 2];
    let e = bank
        .to_pulses(&[0.1, Real::NAN], &mut pulses, &mut report)
        .unwrap_err();
    assert!(matches!(
        e,
        Error::Core(bipedyn_core::Error::NonFinite {
            what: "angles",
            index: 1,
            ..
        })
    ));
    let e = bank
        .to_pulses(&[0.1], &mut pulses, &mut report)
        .unwrap_err();
    assert!(matches!(
        e,
        Error::Core(bipedyn_core::Error::SizeMismatch {
            what: "angles",
            expected: 2,
            got: 1
        })
    ));
    let e = bank
        .to_angles(&[1500.0, Real::INFINITY], &mut pulses)
        .unwrap_err();
    assert!(matches!(
        e,
        Error::Core(bipedyn_core::Error::NonFinite {
            what: "pulses",
            index: 1,
            ..
        })
    ));
}

#[test]
fn conversions_allocate_nothing() {
    let bank = ServoBank::for_biped(&Biped11Params::servo_robot()).unwrap();
    let mut report = bank.new_report();
    let (mut pulses, mut back) = ([0.0; 11], [0.0; 11]);
    let (n, ()) = count_allocations(|| {
        for k in 0..10_000 {
            let angles = [0.001 * k as Real; 11];
            bank.to_pulses(&angles, &mut pulses, &mut report).unwrap();
            bank.to_angles(&pulses, &mut back).unwrap();
        }
    });
    assert_eq!(n, 0);
}
