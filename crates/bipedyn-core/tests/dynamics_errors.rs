//! Bad input is refused with typed errors, never a panic (issue 3, "Tests").
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::{Matrix3, Vector3};
use bipedyn_core::model::biped11::biped11;
use bipedyn_core::*;

fn is_size(r: &Error) -> bool {
    matches!(r, Error::SizeMismatch { .. })
}
fn is_nonfinite(r: &Error) -> bool {
    matches!(r, Error::NonFinite { .. })
}

#[test]
fn wrong_sizes_nan_and_inf_are_errors() {
    let model = biped11();
    let mut d = Data::new(&model);
    let q = vec![0.1; 11];
    let v = vec![0.2; 11];
    let short = vec![0.0; 10];
    let mut nan = vec![0.0; 11];
    nan[4] = f64::NAN;
    let mut inf = vec![0.0; 11];
    inf[7] = f64::INFINITY;
    for bad in [&short, &nan, &inf] {
        let check = |e: Error| assert!(is_size(&e) || is_nonfinite(&e), "{e}");
        check(rnea(&model, &mut d, bad, &v, &v).unwrap_err());
        check(rnea(&model, &mut d, &q, bad, &v).unwrap_err());
        check(rnea(&model, &mut d, &q, &v, bad).unwrap_err());
        check(crba(&model, &mut d, bad).unwrap_err());
        check(aba(&model, &mut d, bad, &v, &v).unwrap_err());
        check(aba(&model, &mut d, &q, bad, &v).unwrap_err());
        check(aba(&model, &mut d, &q, &v, bad).unwrap_err());
        check(forward_dynamics_cholesky(&model, &mut d, &q, &v, bad).unwrap_err());
        check(nonlinear_effects(&model, &mut d, &q, bad).unwrap_err());
        check(gravity_torques(&model, &mut d, bad).unwrap_err());
        check(coriolis_matrix(&model, &mut d, &q, bad).unwrap_err());
        check(coriolis_matrix_from_christoffel(&model, &mut d, bad, &v).unwrap_err());
        check(mass_matrix_time_derivative(&model, &mut d, bad, &v).unwrap_err());
        check(mass_matrix_derivatives(&model, &mut d, bad).unwrap_err());
        check(christoffel_symbols(&model, &mut d, bad).unwrap_err());
        check(kinetic_energy(&model, &mut d, &q, bad).unwrap_err());
        check(potential_energy(&model, &mut d, bad).unwrap_err());
        check(simplified_torques_eq26(&model, &mut d, &q, &v, bad).unwrap_err());
        check(mass_matrix_reference(&model, &mut d, bad).unwrap_err());
        let mut out = vec![0.0; 11];
        check(integrate(&model, bad, &v, 0.1, &mut out).unwrap_err());
        check(difference(&model, &q, bad, &mut out).unwrap_err());
    }
    // The error names the argument.
    let e = rnea(&model, &mut d, &q, &v, &nan).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFinite {
                what: "a",
                index: 4,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with("a[4]"), "{e}");
    let mut out = vec![0.0; 11];
    assert!(integrate(&model, &q, &v, f64::NAN, &mut out).is_err());
    assert!(integrate(&model, &q, &v, 0.1, &mut out[..5]).is_err());
}

#[test]
fn non_positive_definite_user_inertia_is_refused_at_build() {
    let mut b = ModelBuilder::new("bad", "base", Inertia::zero());
    let bad = Inertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(0.1, -0.05, 0.1)),
    );
    b.add_joint(JointSpec::revolute("j1", 0, SE3::identity(), Vector3::z()).with_link("l1", bad));
    assert!(matches!(b.build(), Err(Error::InvalidInertia { .. })));
    let mut b = ModelBuilder::new("bad2", "base", Inertia::zero());
    let neg_mass = Inertia::new(-1.0, Vector3::zeros(), Matrix3::identity());
    b.add_joint(
        JointSpec::revolute("j1", 0, SE3::identity(), Vector3::z()).with_link("l1", neg_mass),
    );
    assert!(matches!(b.build(), Err(Error::InvalidInertia { .. })));
    // Triangle inequality violated (not the inertia of any rigid body).
    let mut b = ModelBuilder::new("bad3", "base", Inertia::zero());
    let tri = Inertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.5)),
    );
    b.add_joint(JointSpec::revolute("j1", 0, SE3::identity(), Vector3::z()).with_link("l1", tri));
    assert!(matches!(b.build(), Err(Error::InvalidInertia { .. })));
}

#[test]
fn massless_subtree_is_a_singular_error_in_forward_dynamics() {
    let mut b = ModelBuilder::new("massless", "base", Inertia::zero());
    let j1 = b.add_joint(
        JointSpec::revolute("j1", 0, SE3::identity(), Vector3::z())
            .with_link("l1", Inertia::point_mass(1.0, Vector3::new(0.5, 0.0, 0.0))),
    );
    b.add_joint(JointSpec::revolute(
        "j2",
        j1,
        SE3::trans_x(0.5),
        Vector3::z(),
    ));
    let model = b.build().unwrap();
    let mut d = Data::new(&model);
    let z = [0.0, 0.0];
    assert!(matches!(
        aba(&model, &mut d, &z, &z, &z),
        Err(Error::Singular { .. })
    ));
    assert!(matches!(
        forward_dynamics_cholesky(&model, &mut d, &z, &z, &z),
        Err(Error::Singular { .. })
    ));
    // Christoffel symbols are refused for floating-base models.
    let ff = add_free_flyer(&model, "root_joint").unwrap();
    let mut d = Data::new(&ff);
    let q = ff.neutral();
    assert!(matches!(
        christoffel_symbols(&ff, &mut d, &q),
        Err(Error::InvalidModel { .. })
    ));
}
