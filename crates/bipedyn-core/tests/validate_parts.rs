//! The checks that the Python bindings used to repeat, now the core's (issue 19 item 2): a joint's limits, a
//! biped11 segment, the biped11 limit groups and a user's homogeneous matrix, each naming the field at fault.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::Matrix4;
use bipedyn_core::model::biped11::{Biped11Limits, Biped11Params, Segment};
use bipedyn_core::model::JointLimits;
use bipedyn_core::spatial::SE3;
use bipedyn_core::Error;

fn invalid(r: Result<impl Sized, Error>) -> (String, f64) {
    match r {
        Err(Error::InvalidParameter { name, value, .. }) => (name, value),
        Err(e) => panic!("expected InvalidParameter, got {e}"),
        Ok(_) => panic!("expected InvalidParameter, got Ok"),
    }
}

#[test]
fn joint_limits_name_the_field_at_fault() {
    assert!(JointLimits::unlimited().validate("JointLimits").is_ok());
    assert!(JointLimits::range(0.0, 0.0).validate("JointLimits").is_ok());
    let l = JointLimits::range(1.0, 0.0);
    assert_eq!(
        invalid(l.validate("JointLimits")),
        ("JointLimits.lower".into(), 1.0)
    );
    let (name, v) = invalid(JointLimits::range(0.0, f64::NAN).validate("J"));
    assert!(name == "J.upper" && v.is_nan());
    let (name, _) = invalid(JointLimits::range(f64::NAN, f64::NAN).validate("J"));
    assert_eq!(name, "J.lower");
    let l = JointLimits {
        effort: -1.0,
        ..JointLimits::unlimited()
    };
    assert_eq!(invalid(l.validate("J")), ("J.effort".into(), -1.0));
    let l = JointLimits {
        velocity: f64::NAN,
        ..JointLimits::unlimited()
    };
    assert_eq!(invalid(l.validate("J")).0, "J.velocity");
}

#[test]
fn a_segment_names_the_field_at_fault() {
    assert!(Segment::NONE.validate("Segment").is_ok());
    let s = Segment {
        mass: -2.0,
        ..Segment::NONE
    };
    assert_eq!(
        invalid(s.validate("Segment")),
        ("Segment.mass".into(), -2.0)
    );
    let s = Segment {
        com: [0.0, f64::INFINITY, 0.0],
        ..Segment::NONE
    };
    assert_eq!(invalid(s.validate("Segment")).0, "Segment.com[1]");
    let s = Segment {
        inertia: [0.0, 0.0, -1e-12],
        ..Segment::NONE
    };
    assert_eq!(
        invalid(s.validate("Segment")),
        ("Segment.inertia[2]".into(), -1e-12)
    );
}

#[test]
fn biped11_limits_and_params_check_every_group() {
    let mut l = Biped11Limits::paper([1.0; 6], [2.0; 6]);
    assert!(l.validate("Biped11Limits").is_ok());
    l.knee.effort = -3.0;
    assert_eq!(
        invalid(l.validate("Biped11Limits")),
        ("Biped11Limits.knee.effort".into(), -3.0)
    );
    let mut p = Biped11Params::default();
    assert!(p.validate().is_ok());
    p.limits.ankle_roll.lower = 2.0;
    p.limits.ankle_roll.upper = 1.0;
    assert_eq!(
        invalid(p.validate()),
        ("Biped11Params.limits.ankle_roll.lower".into(), 2.0)
    );
    let mut p = Biped11Params::default();
    p.thigh.inertia[0] = -1e-12;
    assert_eq!(invalid(p.validate()).0, "Biped11Params.thigh.inertia[0]");
}

#[test]
fn a_homogeneous_matrix_is_checked_finite_then_rigid() {
    let h = Matrix4::identity();
    assert_eq!(
        SE3::try_from_homogeneous("target", &h).unwrap(),
        SE3::identity()
    );
    let mut h = Matrix4::identity();
    h[(1, 3)] = f64::NAN;
    match SE3::try_from_homogeneous("target", &h) {
        Err(Error::NonFinite { what, index, value }) => {
            assert!(what == "target" && index == 7 && value.is_nan())
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    let mut h = Matrix4::identity();
    h[(0, 0)] = 2.0;
    assert_eq!(
        invalid(SE3::try_from_homogeneous("base", &h)),
        ("base".into(), 3.0)
    );
    let mut h = Matrix4::identity();
    h[(3, 3)] = 0.5;
    assert_eq!(invalid(SE3::try_from_homogeneous("base", &h)).0, "base");
}
