//! Forward kinematics and Jacobians of biped11 and of D-H chains.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

mod common;

use bipedyn_core::math::{deg, Matrix3, Vector3};
use bipedyn_core::model::biped11::{self, Biped11Params, JOINT_NAMES, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::model::dh::{dh_transform, DhConvention, DhRow};
use bipedyn_core::{
    center_of_mass, com_jacobian, forward_kinematics, frame_jacobian, frame_jacobian_dot_times_v,
    frame_placement, point_jacobian, Data, Error, Inertia, JointKind, JointSpec, ModelBuilder,
    ReferenceFrame, SE3,
};

fn sole_by_chained_eq2(p: &Biped11Params, q: &[f64], left: bool) -> SE3 {
    // eq. 2: ⁰H₆ = ⁰H₁ ¹H₂ … ⁵H₆, each factor the row's D-H matrix (modified reading), then the sole offset.
    let rows = if left {
        p.left_leg_rows()
    } else {
        p.right_leg_rows()
    };
    let first = if left { 1 } else { 6 };
    let mut h = Biped11Params::dh_base() * p.waist_row().transform(DhConvention::Modified, q[0]);
    for (k, row) in rows.iter().enumerate() {
        h = h * dh_transform(
            DhConvention::Modified,
            row.alpha,
            row.a,
            row.d,
            row.theta + q[first + k],
        );
    }
    // At q = 0 the sole sits below the ankle with the torso's orientation; recover its offset from there.
    let mut h0 = Biped11Params::dh_base() * p.waist_row().transform(DhConvention::Modified, 0.0);
    for row in rows.iter() {
        h0 = h0 * row.transform(DhConvention::Modified, 0.0);
    }
    let side = if left { 1.0 } else { -1.0 };
    h * (h0.inverse() * p.zero_pose_sole(side))
}

#[test]
fn zero_pose_is_standing_straight() {
    let p = Biped11Params::default();
    let model = p.build().unwrap();
    assert_eq!(model.nq(), 11);
    assert_eq!(model.nv(), 11);
    let mut data = Data::new(&model);
    let q = vec![0.0; 11];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let leg = p.l4 + p.l5 + p.ankle_height;
    for (name, y) in [(LEFT_SOLE, p.l2), (RIGHT_SOLE, -p.l7)] {
        let m = data.frame_placements[model.frame_id(name).unwrap()];
        assert!(
            (m.translation - Vector3::new(0.0, y, -leg)).norm() < 1e-14,
            "{name}: {}",
            m.translation
        );
        assert!(
            (m.rotation - Matrix3::identity()).abs().max() < 1e-14,
            "{name} orientation"
        );
    }
    // Knees directly below the hips, at thigh length.
    let lk = data.joint_placements[model.joint_id("left_knee").unwrap()].translation;
    assert!((lk - Vector3::new(0.0, p.l2, -p.l4)).norm() < 1e-14);
    let rk = data.joint_placements[model.joint_id("right_knee").unwrap()].translation;
    assert!((rk - Vector3::new(0.0, -p.l7, -p.l9)).norm() < 1e-14);
}

#[test]
fn joint_axes_and_signs_are_as_documented() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &[0.0; 11]).unwrap();
    let axis = |name: &str| {
        let j = model.joint_id(name).unwrap();
        match model.joints()[j].kind {
            JointKind::Revolute { axis } => data.joint_placements[j].rotation * axis,
            _ => unreachable!(),
        }
    };
    let close = |a: Vector3, b: Vector3| (a - b).norm() < 1e-14;
    assert!(close(axis("waist"), -Vector3::z()));
    for side in ["left", "right"] {
        for j in ["hip_pitch", "knee", "ankle_pitch"] {
            assert!(
                close(axis(&format!("{side}_{j}")), Vector3::y()),
                "{side}_{j}"
            );
        }
    }
    assert!(close(axis("left_hip_roll"), -Vector3::x()));
    assert!(close(axis("left_ankle_roll"), -Vector3::x()));
    assert!(close(axis("right_hip_roll"), Vector3::x()));
    assert!(close(axis("right_ankle_roll"), Vector3::x()));
    // Knee flexion (positive) moves the ankle backward.
    let mut q = [0.0; 11];
    q[3] = deg(30.0);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let ankle = data.joint_placements[model.joint_id("left_ankle_pitch").unwrap()].translation;
    assert!(
        ankle.x < -0.1,
        "knee flexion must move the ankle backward: {ankle}"
    );
    // Positive hip roll moves the left foot toward the right leg (adduction), and the right foot toward the left.
    let mut q = [0.0; 11];
    q[1] = deg(10.0);
    q[6] = deg(10.0);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let l = data.frame_placements[model.frame_id(LEFT_SOLE).unwrap()].translation;
    let r = data.frame_placements[model.frame_id(RIGHT_SOLE).unwrap()].translation;
    let p = Biped11Params::default();
    assert!(l.y < p.l2 - 0.05 && r.y > -p.l7 + 0.05, "{l} {r}");
}

#[test]
fn fk_equals_chained_dh_product_eq2() {
    let p = Biped11Params::default();
    let model = p.build().unwrap();
    let mut data = Data::new(&model);
    let mut rng = common::rng(1);
    let (lf, rf) = (
        model.frame_id(LEFT_SOLE).unwrap(),
        model.frame_id(RIGHT_SOLE).unwrap(),
    );
    for _ in 0..1000 {
        let q = common::random_q(&model, &mut rng);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let l = sole_by_chained_eq2(&p, &q, true);
        let r = sole_by_chained_eq2(&p, &q, false);
        assert!(data.frame_placements[lf].max_abs_diff(&l) < 1e-13);
        assert!(data.frame_placements[rf].max_abs_diff(&r) < 1e-13);
        // The D-H link frames are named frames.
        let f6 = data.frame_placements[model.frame_id("left_ankle_roll_link").unwrap()];
        assert!(f6.is_rigid(1e-12));
    }
}

#[test]
fn literal_standard_reading_of_table_1_gives_a_vertical_knee() {
    // Reading Table 1 through eq. 1 as printed (standard D-H) makes θ2 turn about z₁ = z₀ (the torso's vertical
    // axis) and the knee axis z₃ vertical: the reason biped11 reads the tables as modified D-H.
    let p = Biped11Params::default();
    let rows = p.left_leg_rows();
    let mut h = Biped11Params::dh_base() * dh_transform(DhConvention::Standard, 0.0, 0.0, 0.0, 0.0);
    let z0 = h.rotation.column(2).into_owned();
    h = h * dh_transform(
        DhConvention::Standard,
        rows[0].alpha,
        rows[0].a,
        0.0,
        rows[0].theta,
    );
    h = h * dh_transform(
        DhConvention::Standard,
        rows[1].alpha,
        rows[1].a,
        0.0,
        rows[1].theta,
    );
    // In standard D-H the knee (row 4) turns about z₃.
    let z3 = (h * dh_transform(DhConvention::Standard, rows[2].alpha, rows[2].a, 0.0, 0.0))
        .rotation
        .column(2)
        .into_owned();
    assert!((z3.cross(&Vector3::z())).norm() < 1e-12, "knee axis {z3}");
    assert!((z0 - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
}

#[test]
fn right_leg_is_the_mirror_image_of_the_left() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(2);
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    for _ in 0..200 {
        let mut q = common::random_q(&model, &mut rng);
        q[0] = 0.0;
        for k in 0..5 {
            q[6 + k] = q[1 + k];
        }
        forward_kinematics(&model, &mut data, &q).unwrap();
        let l = data.frame_placements[model.frame_id(LEFT_SOLE).unwrap()];
        let r = data.frame_placements[model.frame_id(RIGHT_SOLE).unwrap()];
        assert!((mirror * l.translation - r.translation).norm() < 1e-13);
        assert!((mirror * l.rotation * mirror - r.rotation).abs().max() < 1e-13);
    }
    // Mirrored inertias: the whole-body CoM of the symmetric pose lies in the sagittal plane.
    let c = center_of_mass(&model, &mut data, &[0.0; 11]).unwrap();
    assert!(c.y.abs() < 1e-14, "{c}");
}

#[test]
fn joint_limits_are_the_papers_ranges() {
    let model = biped11::biped11();
    let d = |x: f64| deg(x);
    let expect = [
        ("waist", -45.0, 45.0),
        ("hip_roll", -60.0, 50.0),
        ("hip_pitch", -50.0, 70.0),
        ("knee", 0.0, 140.0),
        ("ankle_pitch", -50.0, 70.0),
        ("ankle_roll", -60.0, 50.0),
    ];
    for (i, name) in JOINT_NAMES.iter().enumerate() {
        let (_, lo, hi) = expect.iter().find(|(n, _, _)| name.ends_with(n)).unwrap();
        assert_eq!(model.lower_limits()[i], d(*lo), "{name}");
        assert_eq!(model.upper_limits()[i], d(*hi), "{name}");
    }
    let mut q = vec![0.0; 11];
    q[3] = -0.1;
    match model.check_limits(&q) {
        Err(Error::JointLimit { joint, .. }) => assert_eq!(joint, "left_knee"),
        other => panic!("{other:?}"),
    }
}

fn fd_jacobian(
    model: &bipedyn_core::Model,
    q: &[f64],
    frame: usize,
    h: f64,
) -> bipedyn_core::math::Matrix6xX {
    let mut data = Data::new(model);
    let mut j = bipedyn_core::math::Matrix6xX::zeros(model.nv());
    for k in 0..model.nv() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[k] += h;
        qm[k] -= h;
        let mp = frame_placement(model, &mut data, &qp, frame).unwrap();
        let mm = frame_placement(model, &mut data, &qm, frame).unwrap();
        let dv = (mp.translation - mm.translation) / (2.0 * h);
        // Angular velocity from the rotation derivative: [ω]× = Ṙ Rᵀ.
        let m0 = frame_placement(model, &mut data, q, frame).unwrap();
        let w = (mp.rotation - mm.rotation) / (2.0 * h) * m0.rotation.transpose();
        let omega = Vector3::new(
            w[(2, 1)] - w[(1, 2)],
            w[(0, 2)] - w[(2, 0)],
            w[(1, 0)] - w[(0, 1)],
        ) * 0.5;
        for r in 0..3 {
            j[(r, k)] = dv[r];
            j[(3 + r, k)] = omega[r];
        }
    }
    j
}

#[test]
fn jacobian_matches_central_differences_on_1000_configurations() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(3);
    let frames = [
        model.frame_id(LEFT_SOLE).unwrap(),
        model.frame_id(RIGHT_SOLE).unwrap(),
    ];
    let mut worst: f64 = 0.0;
    for it in 0..1000 {
        let q = common::random_q(&model, &mut rng);
        let f = frames[it % 2];
        let fd = fd_jacobian(&model, &q, f, 1e-6);
        let j = frame_jacobian(&model, &mut data, &q, f, ReferenceFrame::World)
            .unwrap()
            .clone();
        worst = worst.max((j - &fd).abs().max());
        // Local = blockdiag(Rᵀ, Rᵀ) · World.
        let jl = frame_jacobian(&model, &mut data, &q, f, ReferenceFrame::Local)
            .unwrap()
            .clone();
        let r = data.frame_placements[f].rotation;
        for c in 0..model.nv() {
            let lin = r.transpose() * fd.fixed_view::<3, 1>(0, c);
            let ang = r.transpose() * fd.fixed_view::<3, 1>(3, c);
            for k in 0..3 {
                assert!((jl[(k, c)] - lin[k]).abs() < 1e-7);
                assert!((jl[(3 + k, c)] - ang[k]).abs() < 1e-7);
            }
        }
    }
    assert!(worst < 1e-7, "worst |J − J_fd| = {worst:e}");
}

#[test]
fn jacobian_columns_are_eq4() {
    // eq. 4 column by column: [z_{i−1} × (o_n − o_{i−1}); z_{i−1}] with the joint axes and origins from FK.
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(4);
    let f = model.frame_id(LEFT_SOLE).unwrap();
    for _ in 0..100 {
        let q = common::random_q(&model, &mut rng);
        let j = frame_jacobian(&model, &mut data, &q, f, ReferenceFrame::World)
            .unwrap()
            .clone();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let on = data.frame_placements[f].translation;
        for k in 0..11 {
            let ji = model.joint_of_dof(k);
            let m = data.joint_placements[ji];
            let z = m.rotation.column(2).into_owned();
            let expect_lin = if model.support(model.frames()[f].parent).contains(&ji) {
                z.cross(&(on - m.translation))
            } else {
                Vector3::zeros()
            };
            assert!((j.fixed_view::<3, 1>(0, k) - expect_lin).norm() < 1e-13);
        }
        // The right leg's columns do not move the left sole.
        for k in 6..11 {
            assert_eq!(j.column(k).norm(), 0.0);
        }
    }
}

#[test]
fn point_and_com_jacobians_match_finite_differences() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(5);
    let knee = model.joint_id("left_knee").unwrap();
    let c = model.inertias()[knee].com;
    let h = 1e-6;
    for _ in 0..100 {
        let q = common::random_q(&model, &mut rng);
        let jp = point_jacobian(&model, &mut data, &q, knee, &c, ReferenceFrame::World)
            .unwrap()
            .clone();
        let jc = com_jacobian(&model, &mut data, &q).unwrap().clone();
        for k in 0..11 {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[k] += h;
            qm[k] -= h;
            forward_kinematics(&model, &mut data, &qp).unwrap();
            let pp = data.joint_placements[knee].act_point(&c);
            let cp = center_of_mass(&model, &mut data, &qp).unwrap();
            forward_kinematics(&model, &mut data, &qm).unwrap();
            let pm = data.joint_placements[knee].act_point(&c);
            let cm = center_of_mass(&model, &mut data, &qm).unwrap();
            assert!(((pp - pm) / (2.0 * h) - jp.fixed_view::<3, 1>(0, k)).norm() < 1e-7);
            assert!(((cp - cm) / (2.0 * h) - jc.column(k)).norm() < 1e-7);
        }
    }
}

#[test]
fn jdot_qdot_matches_finite_differences() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(6);
    let f = model.frame_id(RIGHT_SOLE).unwrap();
    let h = 1e-6;
    for rf in [ReferenceFrame::World, ReferenceFrame::Local] {
        for _ in 0..100 {
            let q = common::random_q(&model, &mut rng);
            let v = common::random_vec(11, 2.0, &mut rng);
            let a = frame_jacobian_dot_times_v(&model, &mut data, &q, &v, f, rf).unwrap();
            // d/dt (J(q) v) at fixed v along q̇ = v.
            let qp: Vec<f64> = q.iter().zip(&v).map(|(x, y)| x + h * y).collect();
            let qm: Vec<f64> = q.iter().zip(&v).map(|(x, y)| x - h * y).collect();
            let jp = frame_jacobian(&model, &mut data, &qp, f, rf)
                .unwrap()
                .clone();
            let jm = frame_jacobian(&model, &mut data, &qm, f, rf)
                .unwrap()
                .clone();
            let vv = bipedyn_core::math::DVector::from_column_slice(&v);
            let fd = (jp * &vv - jm * &vv) / (2.0 * h);
            for k in 0..6 {
                assert!(
                    (fd[k] - a[k]).abs() < 1e-6 * (1.0 + a[k].abs()),
                    "{rf:?} row {k}: {} vs {}",
                    fd[k],
                    a[k]
                );
            }
        }
    }
}

#[test]
fn standard_and_modified_chains_match_their_matrices() {
    // A 4-row mixed revolute/prismatic chain in both conventions.
    for conv in [DhConvention::Standard, DhConvention::Modified] {
        let rows = vec![
            DhRow::revolute("a", 0.3, 0.2, 0.1, 0.4),
            DhRow::prismatic("b", -1.1, 0.05, 0.2, 0.3),
            DhRow::revolute("c", 1.57, 0.0, -0.2, -0.7),
            DhRow::revolute("d", 0.0, 0.4, 0.0, 0.0).with_link(
                "tool",
                Inertia::point_mass(1.0, Vector3::new(0.1, 0.0, 0.0)),
            ),
        ];
        let mut b = ModelBuilder::new("chain", "base", Inertia::zero());
        let base = SE3::from_rpy_xyz([0.1, 0.2, 0.3], [0.5, -0.5, 1.0]);
        b.add_dh_chain(conv, 0, base, &rows).unwrap();
        let model = b.build().unwrap();
        let mut data = Data::new(&model);
        let mut rng = common::rng(7);
        let tool = model.frame_id("tool").unwrap();
        for _ in 0..100 {
            let q = common::random_vec(4, 2.0, &mut rng);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let mut h = base;
            for (row, &qi) in rows.iter().zip(&q) {
                h = h * row.transform(conv, qi);
            }
            assert!(
                data.frame_placements[tool].max_abs_diff(&h) < 1e-13,
                "{conv:?}"
            );
        }
    }
    // The standard matrix is the product Rz Tz Tx Rx, the modified one Rx Tx Rz Tz.
    let (al, a, d, th) = (0.7, 0.3, -0.2, 1.1);
    let s = SE3::rot_z(th) * SE3::trans_z(d) * SE3::trans_x(a) * SE3::rot_x(al);
    assert!(dh_transform(DhConvention::Standard, al, a, d, th).max_abs_diff(&s) < 1e-15);
    let m = SE3::rot_x(al) * SE3::trans_x(a) * SE3::rot_z(th) * SE3::trans_z(d);
    assert!(dh_transform(DhConvention::Modified, al, a, d, th).max_abs_diff(&m) < 1e-15);
}

#[test]
fn bad_inputs_are_errors() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    assert!(matches!(
        forward_kinematics(&model, &mut data, &[0.0; 10]),
        Err(Error::SizeMismatch {
            what: "q",
            expected: 11,
            got: 10
        })
    ));
    let mut q = [0.0; 11];
    q[4] = f64::NAN;
    assert!(matches!(
        forward_kinematics(&model, &mut data, &q),
        Err(Error::NonFinite { index: 4, .. })
    ));
    q[4] = f64::INFINITY;
    assert!(matches!(
        frame_jacobian(&model, &mut data, &q, 0, ReferenceFrame::World),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        frame_jacobian(&model, &mut data, &[0.0; 11], 9999, ReferenceFrame::World),
        Err(Error::IndexOutOfRange { .. })
    ));
    assert!(matches!(
        model.frame_id("nose"),
        Err(Error::UnknownName { .. })
    ));
    assert!(matches!(
        frame_jacobian_dot_times_v(
            &model,
            &mut data,
            &[0.0; 11],
            &[0.0; 3],
            0,
            ReferenceFrame::World
        ),
        Err(Error::SizeMismatch { what: "v", .. })
    ));
}

#[test]
fn bad_models_are_refused_naming_the_culprit() {
    let p = Biped11Params {
        l4: 0.0,
        ..Default::default()
    };
    match p.build() {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "Biped11Params.l4"),
        other => panic!("{other:?}"),
    }
    let mut p = Biped11Params::default();
    p.thigh.mass = -1.0;
    match p.build() {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "Biped11Params.thigh.mass"),
        other => panic!("{other:?}"),
    }
    let mut p = Biped11Params::default();
    p.shank.inertia = [1.0, 0.01, 0.01];
    assert!(matches!(p.build(), Err(Error::InvalidInertia { .. })));
    assert!(Biped11Params::try_human(-1.0, 70.0).is_err());
    assert!(Biped11Params::try_human(1.7, f64::NAN).is_err());

    let mut b = ModelBuilder::new("m", "base", Inertia::zero());
    b.add_joint(JointSpec::revolute(
        "j",
        0,
        SE3::identity(),
        Vector3::zeros(),
    ));
    assert!(matches!(b.build(), Err(Error::InvalidModel { .. })));
    let mut b = ModelBuilder::new("m", "base", Inertia::zero());
    b.add_joint(JointSpec::revolute("j", 0, SE3::identity(), Vector3::z()));
    b.add_joint(JointSpec::revolute("j", 1, SE3::identity(), Vector3::z()));
    assert!(
        matches!(b.build(), Err(Error::InvalidModel { reason }) if reason.contains("duplicate joint name 'j'"))
    );
    let mut b = ModelBuilder::new("m", "base", Inertia::zero());
    b.add_joint(JointSpec::revolute("j", 3, SE3::identity(), Vector3::z()));
    assert!(matches!(b.build(), Err(Error::InvalidModel { reason }) if reason.contains("'j'")));
    let mut b = ModelBuilder::new("m", "base", Inertia::zero());
    let bad = Inertia::new(
        1.0,
        Vector3::zeros(),
        Matrix3::from_diagonal(&Vector3::new(1.0, -0.1, 1.0)),
    );
    b.add_joint(JointSpec::revolute("j", 0, SE3::identity(), Vector3::z()).with_link("shin", bad));
    assert!(matches!(b.build(), Err(Error::InvalidInertia { body, .. }) if body == "shin"));
    let mut b = ModelBuilder::new("m", "base", Inertia::zero());
    let lim = bipedyn_core::JointLimits::range(1.0, -1.0);
    b.add_joint(JointSpec::revolute("j", 0, SE3::identity(), Vector3::z()).with_limits(lim));
    assert!(
        matches!(b.build(), Err(Error::InvalidParameter { name, .. }) if name == "j.limits.lower")
    );
}

#[test]
fn servo_preset_builds_and_stands() {
    let p = Biped11Params::servo_robot();
    let model = p.build().unwrap();
    let mut data = Data::new(&model);
    let c = center_of_mass(&model, &mut data, &[0.0; 11]).unwrap();
    assert!(c.x.abs() < 0.02 && c.y.abs() < 1e-12);
    assert!(
        (model.total_mass() - 1.5).abs() < 0.2,
        "{}",
        model.total_mass()
    );
    assert!(model.effort_limits().iter().all(|&e| e == 1.5));
    let h = Biped11Params::human(1.8, 80.0).build().unwrap();
    assert!((h.total_mass() - 80.0).abs() < 1e-9, "{}", h.total_mass());
}

#[test]
fn wrench_torques_equal_jacobian_transpose_times_wrench() {
    use bipedyn_core::algorithm::jacobian::add_frame_wrench_torques;
    use bipedyn_core::Force;
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(8);
    let f = model.frame_id(RIGHT_SOLE).unwrap();
    for _ in 0..100 {
        let q = common::random_q(&model, &mut rng);
        let w = common::random_vec(6, 50.0, &mut rng);
        let force = Force::new(
            Vector3::new(w[0], w[1], w[2]),
            Vector3::new(w[3], w[4], w[5]),
        );
        let mut out = vec![1.0; 11];
        add_frame_wrench_torques(&model, &mut data, &q, f, &force, &mut out).unwrap();
        let j = frame_jacobian(&model, &mut data, &q, f, ReferenceFrame::World)
            .unwrap()
            .clone();
        let jt = j.transpose() * bipedyn_core::math::DVector::from_column_slice(&w);
        for k in 0..11 {
            assert!((out[k] - 1.0 - jt[k]).abs() < 1e-10 * (1.0 + jt[k].abs()));
        }
    }
    let mut short = vec![0.0; 3];
    assert!(
        add_frame_wrench_torques(&model, &mut data, &[0.0; 11], f, &Force::zero(), &mut short)
            .is_err()
    );
}
