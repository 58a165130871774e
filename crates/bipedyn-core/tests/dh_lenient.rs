//! The lenient mode of D-H models (issue 20): published tables whose link inertias are not physically consistent
//! (Robotics Toolbox's Puma560 has massless links with rotational inertia; its Stanford, UR10 and P8 have
//! principal moments breaking the triangle inequality) are refused by default and, in lenient mode, kept as
//! given with a warning naming the link; what the algorithms cannot compute with stays an error.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::{Matrix3, Vector3};
use bipedyn_core::model::dh::{chain_model, chain_model_lenient, DhConvention, DhRow};
use bipedyn_core::*;

/// One revolute row about z (α = a = d = 0: the link frame's z is the joint axis) carrying `inertia`.
fn one_link(inertia: Inertia) -> Vec<DhRow> {
    vec![DhRow::revolute("j1", 0.0, 0.0, 0.0, 0.0).with_link("l1", inertia)]
}

fn diag(x: f64, y: f64, z: f64) -> Matrix3 {
    Matrix3::from_diagonal(&Vector3::new(x, y, z))
}

#[test]
fn a_massless_link_with_rotational_inertia_is_refused_strictly_and_kept_leniently() {
    // Puma560's first link: m = 0, I = diag(0, 0.35, 0) about its own frame (here about z, the joint axis).
    let rows = one_link(Inertia::new(0.0, Vector3::zeros(), diag(0.0, 0.0, 0.35)));
    let err = chain_model("puma_l1", DhConvention::Standard, SE3::identity(), &rows).unwrap_err();
    assert!(
        matches!(err, Error::InvalidInertia { ref body, .. } if body.starts_with("l1")),
        "{err:?}"
    );
    let (model, warnings) = chain_model_lenient(
        "puma_l1",
        DhConvention::Standard,
        SE3::identity(),
        &rows,
        SE3::identity(),
    )
    .unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    // Both of its faults in one warning: rotational inertia without mass, and moments (0, 0, 0.35) that break
    // the triangle inequality.
    assert!(
        warnings[0].starts_with("l1") && warnings[0].contains("massless"),
        "{warnings:?}"
    );
    assert!(warnings[0].contains("triangle inequality"), "{warnings:?}");
    // The inertia is kept as given: the joint's inertia is Izz.
    let mut data = Data::new(&model);
    crba(&model, &mut data, &[0.3]).unwrap();
    assert_eq!(data.mass_matrix[(0, 0)], 0.35);
}

#[test]
fn a_triangle_inequality_breach_is_a_warning_and_the_dynamics_use_the_tensor_as_given() {
    // Principal moments (1, 0.1, 0.1): 1 > 0.1 + 0.1. About z the joint sees 0.1 + m·r² with the CoM at r.
    let (m, r) = (2.0, 0.3);
    let rows = one_link(Inertia::new(
        m,
        Vector3::new(r, 0.0, 0.0),
        diag(1.0, 0.1, 0.1),
    ));
    assert!(chain_model("tri", DhConvention::Standard, SE3::identity(), &rows).is_err());
    let (model, warnings) = chain_model_lenient(
        "tri",
        DhConvention::Standard,
        SE3::identity(),
        &rows,
        SE3::identity(),
    )
    .unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].contains("triangle inequality"), "{warnings:?}");
    let mut data = Data::new(&model);
    crba(&model, &mut data, &[0.0]).unwrap();
    assert!((data.mass_matrix[(0, 0)] - (0.1 + m * r * r)).abs() < 1e-15);
    // Inverse dynamics at rest under gravity along −z (the joint axis): no torque; with q̈ = 1, τ = M.
    let tau = rnea(&model, &mut data, &[0.0], &[0.0], &[1.0]).unwrap()[0];
    assert!((tau - (0.1 + m * r * r)).abs() < 1e-15);
}

#[test]
fn lenient_mode_still_refuses_what_cannot_be_computed_and_warns_nothing_for_sound_tables() {
    let bad = [
        Inertia::new(-1.0, Vector3::zeros(), diag(0.1, 0.1, 0.1)),
        Inertia::new(1.0, Vector3::zeros(), diag(f64::NAN, 0.1, 0.1)),
        Inertia::new(1.0, Vector3::zeros(), diag(-0.5, 0.1, 0.1)),
        Inertia::new(1.0, Vector3::new(2e4, 0.0, 0.0), diag(0.1, 0.1, 0.1)),
    ];
    for i in bad {
        let r = chain_model_lenient(
            "bad",
            DhConvention::Standard,
            SE3::identity(),
            &one_link(i),
            SE3::identity(),
        );
        assert!(r.is_err(), "{i:?} accepted");
    }
    let sound = one_link(Inertia::new(
        1.0,
        Vector3::new(0.1, 0.0, 0.0),
        diag(0.1, 0.2, 0.25),
    ));
    let (lenient, warnings) = chain_model_lenient(
        "ok",
        DhConvention::Standard,
        SE3::identity(),
        &sound,
        SE3::identity(),
    )
    .unwrap();
    assert!(warnings.is_empty());
    let strict = chain_model("ok", DhConvention::Standard, SE3::identity(), &sound).unwrap();
    let (mut a, mut b) = (Data::new(&strict), Data::new(&lenient));
    crba(&strict, &mut a, &[0.4]).unwrap();
    crba(&lenient, &mut b, &[0.4]).unwrap();
    assert_eq!(a.mass_matrix, b.mass_matrix);
}
