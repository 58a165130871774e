//! Inverse kinematics: the closed-form biped11 leg IK and the Levenberg–Marquardt solver.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

mod common;

use bipedyn_core::math::{axis_angle, deg, Matrix3, Vector3};
use bipedyn_core::model::biped11::{self, Biped11Params, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::{
    forward_kinematics, frame_placement, inverse_kinematics, Data, Error, IkOptions, IkStatus,
    IkTarget, IkWorkspace, Inertia, JointLimits, JointSpec, LegIk, LegSide, Model, ModelBuilder,
    SE3,
};

// ---- the per-thread counting allocator of bipedyn_core::testing, to check that the solvers allocate nothing ----

#[global_allocator]
static ALLOC: bipedyn_core::testing::CountingAllocator = bipedyn_core::testing::CountingAllocator;

use bipedyn_core::testing::allocations;

// ---- helpers ----

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    d.min(2.0 * std::f64::consts::PI - d)
}

fn rotation_error(a: &Matrix3, b: &Matrix3) -> f64 {
    bipedyn_core::algorithm::ik::rotation_angle(&(a.transpose() * b))
}

fn leg_slice(side: LegSide) -> std::ops::Range<usize> {
    match side {
        LegSide::Left => 1..6,
        LegSide::Right => 6..11,
    }
}

fn sole_name(side: LegSide) -> &'static str {
    match side {
        LegSide::Left => LEFT_SOLE,
        LegSide::Right => RIGHT_SOLE,
    }
}

/// Round trip FK → leg IK → FK on `n` random configurations within limits; returns the worst errors.
fn leg_round_trip(model: &Model, n: usize, seed: u64) -> (f64, f64) {
    let mut data = Data::new(model);
    let mut rng = common::rng(seed);
    let mut worst = (0.0f64, 0.0f64);
    for side in [LegSide::Left, LegSide::Right] {
        let ik = LegIk::new(model, side).unwrap();
        let sole = model.frame_id(sole_name(side)).unwrap();
        let range = leg_slice(side);
        for _ in 0..n {
            let q = common::random_q(model, &mut rng);
            forward_kinematics(model, &mut data, &q).unwrap();
            let target = data.frame_placements[sole];
            let sols = ik.solve(q[0], &target).unwrap();
            assert_eq!(sols.len(), 4);
            let mut found = false;
            for s in &sols {
                // The solver's own error report, and an independent check through the model's FK.
                let mut q2 = q.clone();
                ik.write_q(q[0], s, &mut q2).unwrap();
                let reached = frame_placement(model, &mut data, &q2, sole).unwrap();
                let ep = (reached.translation - target.translation).norm();
                let eo = rotation_error(&reached.rotation, &target.rotation);
                assert!(
                    ep <= 1e-9 && eo <= 1e-9,
                    "q {q:?} → {s:?}: {ep:e} m, {eo:e} rad"
                );
                assert!(s.position_error <= 1e-9 && s.orientation_error <= 1e-9);
                assert!((s.position_error - ep).abs() < 1e-12);
                worst = (worst.0.max(ep), worst.1.max(eo));
                // The limit flags agree with the model's own check.
                assert_eq!(s.within_limits, model.check_limits(&q2).is_ok(), "{s:?}");
                let same = range
                    .clone()
                    .zip(s.q.iter())
                    .all(|(i, &a)| angle_diff(q[i], a) < 1e-6);
                if same {
                    assert!(
                        s.within_limits,
                        "the original configuration is within limits"
                    );
                    found = true;
                }
            }
            assert!(found, "original {q:?} not among {:?}", sols.as_slice());
        }
    }
    worst
}

// ---- closed-form leg IK ----

#[test]
fn leg_ik_round_trip_10000_random_configurations() {
    let model = biped11::biped11();
    let (ep, eo) = leg_round_trip(&model, 10_000, 11);
    eprintln!("worst round-trip errors: {ep:e} m, {eo:e} rad");
}

#[test]
fn leg_ik_handles_non_default_parameters() {
    let mut p = Biped11Params::servo_robot();
    p.l2 = 0.031;
    p.l7 = 0.044;
    p.l4 = 0.081;
    p.l5 = 0.066;
    p.l9 = 0.070;
    p.l10 = 0.090;
    p.ankle_height = 0.021;
    let model = p.build().unwrap();
    leg_round_trip(&model, 2000, 12);
    // The geometry read from the model is the parameters'.
    let l = LegIk::new(&model, LegSide::Left).unwrap();
    let r = LegIk::from_params(&p, LegSide::Right).unwrap();
    assert!((l.thigh() - 0.081).abs() < 1e-15 && (l.shank() - 0.066).abs() < 1e-15);
    assert!((r.thigh() - 0.070).abs() < 1e-15 && (r.shank() - 0.090).abs() < 1e-15);
    assert!((l.ankle_height() - 0.021).abs() < 1e-15);
    assert!((l.hip_centre() - Vector3::new(0.0, 0.031, 0.0)).norm() < 1e-15);
    assert!((r.hip_centre() - Vector3::new(0.0, -0.044, 0.0)).norm() < 1e-15);
}

#[test]
fn closed_form_forward_kinematics_equals_the_model() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(13);
    for side in [LegSide::Left, LegSide::Right] {
        let ik = LegIk::new(&model, side).unwrap();
        let sole = model.frame_id(sole_name(side)).unwrap();
        for _ in 0..500 {
            // Beyond the limits too: the closed form is pure geometry.
            let q: Vec<f64> = common::random_vec(11, 3.0, &mut rng);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let r = leg_slice(side);
            let leg: [f64; 5] = q[r].try_into().unwrap();
            let m = ik.forward(q[0], &leg);
            assert!(m.max_abs_diff(&data.frame_placements[sole]) < 1e-14);
        }
    }
}

#[test]
fn zero_pose_straight_knee_and_the_edge_of_reach() {
    let p = Biped11Params::default();
    let model = p.build().unwrap();
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    let target = p.zero_pose_sole(1.0);
    let sols = ik.solve(0.0, &target).unwrap();
    let s = sols.first_within_limits().unwrap();
    assert!(s.q.iter().all(|a| a.abs() < 1e-7), "{s:?}");
    assert!(s.position_error < 1e-12 && s.orientation_error < 1e-12);
    // Just beyond the reach by rounding-size amounts: clamped, still reached to 1e-9.
    let mut t = target;
    t.translation.z -= 1e-12;
    let sols = ik.solve(0.0, &t).unwrap();
    assert!(sols.iter().all(|s| s.position_error < 1e-11));
    // Clearly beyond: unreachable, naming the reach.
    t.translation.z -= 1e-6;
    match ik.solve(0.0, &t) {
        Err(Error::Unreachable { reason }) => {
            assert!(reason.contains("beyond the leg's reach"), "{reason}")
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // Far away and NaN.
    let far = SE3::from_translation(Vector3::new(0.3, 0.1, -2.0));
    assert!(matches!(
        ik.solve(0.0, &far),
        Err(Error::Unreachable { .. })
    ));
    let mut nan = target;
    nan.translation.x = f64::NAN;
    assert!(matches!(ik.solve(0.0, &nan), Err(Error::NonFinite { .. })));
    assert!(matches!(
        ik.solve(f64::INFINITY, &target),
        Err(Error::NonFinite { .. })
    ));
    let mut skew = target;
    skew.rotation[(0, 1)] = 0.1;
    assert!(matches!(
        ik.solve(0.0, &skew),
        Err(Error::InvalidParameter { .. })
    ));
}

#[test]
fn too_close_to_the_hip_is_unreachable() {
    let p = Biped11Params {
        l4: 0.45,
        l5: 0.30,
        ..Default::default()
    };
    let model = p.build().unwrap();
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    // Sole flat, ankle 0.1 m below the hip: closer than l4 − l5 = 0.15 m.
    let t = SE3::from_translation(Vector3::new(0.0, p.l2, -0.1 - p.ankle_height));
    match ik.solve(0.0, &t) {
        Err(Error::Unreachable { reason }) => assert!(reason.contains("closer than"), "{reason}"),
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn inconsistent_foot_yaw_is_unreachable_with_the_angle() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    let mut q = [0.0; 11];
    q[1] = deg(10.0);
    q[2] = deg(-20.0);
    q[3] = deg(40.0);
    q[4] = deg(-15.0);
    q[5] = deg(5.0);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let t = data.frame_placements[model.frame_id(LEFT_SOLE).unwrap()];
    assert!(ik.solve(0.0, &t).is_ok());
    // Turn the target foot about its own normal by 0.05 rad: the leg cannot.
    let mut yawed = t;
    yawed.rotation = t.rotation * axis_angle(&Vector3::z(), 0.05);
    match ik.solve(0.0, &yawed) {
        Err(Error::Unreachable { reason }) => {
            assert!(reason.contains("yaw"), "{reason}");
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // With the sole normal only, the same target is reachable, and the reached normal is the target's.
    let n = yawed.rotation.column(2).into_owned();
    let sols = ik.solve_normal(0.0, &yawed.translation, &n).unwrap();
    assert_eq!(sols.len(), 8);
    for s in &sols {
        let m = ik.forward(0.0, &s.q);
        assert!((m.translation - yawed.translation).norm() < 1e-12);
        assert!((m.rotation.column(2) - n).norm() < 1e-12);
        assert!(s.position_error < 1e-12 && s.orientation_error < 1e-12);
    }
    let s = sols.first_within_limits().unwrap();
    // The first in-limits branch is the original configuration (yaw is not free, so it is the same leg).
    for k in 0..5 {
        assert!(angle_diff(s.q[k], q[1 + k]) < 1e-9, "{s:?}");
    }
}

#[test]
fn solve_normal_round_trip() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(14);
    for side in [LegSide::Left, LegSide::Right] {
        let ik = LegIk::new(&model, side).unwrap();
        let sole = model.frame_id(sole_name(side)).unwrap();
        for _ in 0..2000 {
            let q = common::random_q(&model, &mut rng);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let t = data.frame_placements[sole];
            let n = t.rotation.column(2).into_owned();
            let sols = ik.solve_normal(q[0], &t.translation, &n).unwrap();
            let mut found = false;
            for s in &sols {
                let m = ik.forward(q[0], &s.q);
                assert!((m.translation - t.translation).norm() < 1e-9);
                assert!((m.rotation.column(2) - n).norm() < 1e-9);
                found |= leg_slice(side)
                    .zip(s.q.iter())
                    .all(|(i, &a)| angle_diff(q[i], a) < 1e-6);
            }
            assert!(found);
        }
    }
    // A flat foot beside the hip: the solution within limits has ankle roll = −hip roll and no net pitch.
    let p = Biped11Params::default();
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    let pos = Vector3::new(0.05, p.l2 + 0.08, -0.8);
    let sols = ik.solve_normal(0.0, &pos, &Vector3::z()).unwrap();
    let s = sols.first_within_limits().unwrap();
    assert!((s.q[0] + s.q[4]).abs() < 1e-12 && (s.q[1] + s.q[2] + s.q[3]).abs() < 1e-12);
    // Bad normals.
    assert!(matches!(
        ik.solve_normal(0.0, &pos, &Vector3::new(0.0, 0.0, 2.0)),
        Err(Error::InvalidParameter { .. })
    ));
    // Ankle straight below the hip (no hip roll) and the sole normal along the pitch axes: ankle roll 90°,
    // the ankle pitch is free.
    let below = Vector3::new(0.0, p.l2 - p.ankle_height, -0.8);
    assert!(matches!(
        ik.solve_normal(0.0, &below, &Vector3::y()),
        Err(Error::Singular { .. })
    ));
}

#[test]
fn ankle_on_the_hip_roll_axis_uses_the_orientation() {
    // Thigh straight forward, knee straight: the ankle centre lies on the hip roll axis, so the position
    // does not determine the hip roll; the sole orientation does.
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    let sole = model.frame_id(LEFT_SOLE).unwrap();
    let q = [
        0.1,
        0.3,
        -std::f64::consts::FRAC_PI_2,
        0.0,
        0.4,
        0.2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let t = data.frame_placements[sole];
    let sols = ik.solve(q[0], &t).unwrap();
    let mut found = false;
    for s in &sols {
        assert!(
            s.position_error < 1e-9 && s.orientation_error < 1e-9,
            "{s:?}"
        );
        found |= (0..5).all(|k| angle_diff(s.q[k], q[1 + k]) < 1e-6);
    }
    assert!(found, "{:?}", sols.as_slice());
    // The normal-only form cannot resolve it.
    let n = t.rotation.column(2).into_owned();
    assert!(matches!(
        ik.solve_normal(q[0], &t.translation, &n),
        Err(Error::Singular { .. })
    ));
}

#[test]
fn out_of_limit_branches_are_flagged() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let ik = LegIk::new(&model, LegSide::Right).unwrap();
    let sole = model.frame_id(RIGHT_SOLE).unwrap();
    // Knee hyper-extended (−20°, outside 0…140°): its mirror branch (+20°) is inside.
    let mut q = [0.0; 11];
    q[7] = deg(10.0);
    q[8] = deg(-20.0);
    q[9] = deg(5.0);
    forward_kinematics(&model, &mut data, &q).unwrap();
    let sols = ik.solve(0.0, &data.frame_placements[sole]).unwrap();
    let original = sols
        .iter()
        .find(|s| (0..5).all(|k| angle_diff(s.q[k], q[6 + k]) < 1e-9))
        .unwrap();
    assert!(!original.within_limits);
    assert_eq!(original.first_violation(), Some(2));
    assert_eq!(original.out_of_limits, [false, false, true, false, false]);
    let inside = sols.first_within_limits().unwrap();
    assert!((inside.q[2] - deg(20.0)).abs() < 1e-9);
    // The second hip roll branch (ankle "above" the hip) is always outside the hip roll range.
    for s in &sols.as_slice()[2..] {
        assert!(s.out_of_limits[0], "{s:?}");
    }
}

#[test]
fn leg_ik_rejects_a_model_that_is_not_biped11_like() {
    use bipedyn_core::model::dh::{DhConvention, DhRow};
    use bipedyn_core::{Inertia, ModelBuilder};
    // Same joint names as biped11, but the knee axis twisted by 90°.
    let p = Biped11Params::default();
    let mut rows = p.left_leg_rows();
    rows[2].alpha = deg(90.0);
    let mut b = ModelBuilder::new("bad", "torso", Inertia::zero());
    let w = b
        .add_dh_chain(
            DhConvention::Modified,
            0,
            Biped11Params::dh_base(),
            &[p.waist_row()],
        )
        .unwrap();
    let leg = b
        .add_dh_chain(DhConvention::Modified, w.joints[0], w.link_frames[0], &rows)
        .unwrap();
    let _ = DhRow::revolute("unused", 0.0, 0.0, 0.0, 0.0);
    b.add_frame(
        LEFT_SOLE,
        leg.joints[4],
        SE3::identity(),
        bipedyn_core::FrameKind::Operational,
    );
    let model = b.build().unwrap();
    match LegIk::new(&model, LegSide::Left) {
        Err(Error::InvalidModel { reason }) => assert!(reason.contains("parallel"), "{reason}"),
        other => panic!("expected InvalidModel, got {other:?}"),
    }
    // Missing joints: an unknown name.
    assert!(matches!(
        LegIk::new(&model, LegSide::Right),
        Err(Error::UnknownName { .. })
    ));
}

#[test]
fn leg_ik_allocates_nothing() {
    let model = biped11::biped11();
    let ik = LegIk::new(&model, LegSide::Left).unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, 0.05, -0.3, 0.6, -0.2, 0.02, 0.0, 0.0, 0.0, 0.0, 0.0];
    forward_kinematics(&model, &mut data, &q).unwrap();
    let t = data.frame_placements[model.frame_id(LEFT_SOLE).unwrap()];
    let n = t.rotation.column(2).into_owned();
    let before = allocations();
    for _ in 0..100 {
        let s = ik.solve(q[0], &t).unwrap();
        assert_eq!(s.len(), 4);
        let s = ik.solve_normal(q[0], &t.translation, &n).unwrap();
        assert_eq!(s.len(), 8);
    }
    assert_eq!(allocations() - before, 0);
}

// ---- Levenberg–Marquardt IK ----

/// A 7-DOF arm in the style of a URDF manipulator (alternating z / y axes, limits), with a tool frame.
fn arm7() -> Model {
    let mut b = ModelBuilder::new("arm7", "base", Inertia::zero());
    let axes = [
        Vector3::z(),
        Vector3::y(),
        Vector3::z(),
        -Vector3::y(),
        Vector3::z(),
        Vector3::y(),
        Vector3::z(),
    ];
    let offsets = [0.34, 0.0, 0.40, 0.0, 0.39, 0.0, 0.08];
    let limits = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0];
    let mut parent = 0;
    for k in 0..7 {
        let placement = SE3::from_translation(Vector3::new(0.0, 0.0, offsets[k]));
        let spec = JointSpec::revolute(&format!("a{k}"), parent, placement, axes[k])
            .with_limits(JointLimits::range(-deg(limits[k]), deg(limits[k])));
        parent = b.add_joint(spec);
    }
    b.add_frame(
        "tool",
        parent,
        SE3::from_translation(Vector3::new(0.0, 0.05, 0.12)),
        bipedyn_core::FrameKind::Operational,
    );
    b.build().unwrap()
}

/// Random reachable targets (FK of random q within limits) solved from the zero pose; returns the rate.
fn numeric_convergence(
    model: &Model,
    frames: &[&str],
    n: usize,
    seed: u64,
    position_only: bool,
) -> f64 {
    let mut data = Data::new(model);
    let mut check = Data::new(model);
    let mut ws = IkWorkspace::new(model);
    let mut rng = common::rng(seed);
    let zero = model.neutral();
    let opts = IkOptions::default();
    let mut converged = 0;
    let mut iterations = Vec::new();
    for k in 0..n {
        let frame = model.frame_id(frames[k % frames.len()]).unwrap();
        let q = common::random_q(model, &mut rng);
        forward_kinematics(model, &mut check, &q).unwrap();
        let t = check.frame_placements[frame];
        let target = if position_only {
            IkTarget::Position(t.translation)
        } else {
            IkTarget::Pose(t)
        };
        let r =
            inverse_kinematics(model, &mut data, &mut ws, frame, &target, &zero, &opts).unwrap();
        assert_eq!(r.converged, r.status == IkStatus::Converged);
        // Always within limits, converged or not.
        model.check_limits(r.q).unwrap();
        // The reported errors are those of the returned configuration (independent FK).
        forward_kinematics(model, &mut check, r.q).unwrap();
        let m = check.frame_placements[frame];
        let ep = (m.translation - t.translation).norm();
        assert!((ep - r.position_error).abs() < 1e-12);
        if !position_only {
            let eo = rotation_error(&m.rotation, &t.rotation);
            assert!((eo - r.orientation_error).abs() < 1e-12);
            assert!(((ep * ep + eo * eo).sqrt() - r.residual).abs() < 1e-12);
        } else {
            assert!((ep - r.residual).abs() < 1e-12);
        }
        if r.converged {
            assert!(r.residual <= 1e-10 && ep <= 1e-10, "{r:?}");
            converged += 1;
            iterations.push(r.iterations);
        } else {
            assert!(r.residual > 1e-10);
        }
    }
    iterations.sort();
    let rate = converged as f64 / n as f64;
    eprintln!(
        "{}: {converged}/{n} converged, median {} iterations, max {}",
        model.name(),
        iterations[iterations.len() / 2],
        iterations.last().unwrap()
    );
    rate
}

#[test]
fn numeric_ik_converges_on_random_biped11_targets_from_the_zero_pose() {
    let model = biped11::biped11();
    let rate = numeric_convergence(&model, &[LEFT_SOLE, RIGHT_SOLE], 2000, 31, false);
    assert!(rate >= 0.99, "convergence rate {rate}");
}

#[test]
fn numeric_ik_position_only_targets() {
    let model = biped11::biped11();
    let rate = numeric_convergence(&model, &[LEFT_SOLE, RIGHT_SOLE], 500, 32, true);
    assert!(rate >= 0.99, "convergence rate {rate}");
    let arm = arm7();
    let rate = numeric_convergence(&arm, &["tool"], 500, 33, true);
    assert!(rate >= 0.99, "convergence rate {rate}");
}

#[test]
fn numeric_ik_on_a_generic_7_dof_arm() {
    let arm = arm7();
    let rate = numeric_convergence(&arm, &["tool"], 1000, 34, false);
    assert!(rate >= 0.99, "convergence rate {rate}");
}

#[test]
fn numeric_ik_agrees_with_the_closed_form_leg_ik() {
    // Two independent routes: the numeric solution's leg angles are one of the closed-form branches for the
    // waist angle the numeric solver chose.
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut ws = IkWorkspace::new(&model);
    let mut rng = common::rng(35);
    for side in [LegSide::Left, LegSide::Right] {
        let ik = LegIk::new(&model, side).unwrap();
        let frame = model.frame_id(sole_name(side)).unwrap();
        for _ in 0..100 {
            let q = common::random_q(&model, &mut rng);
            forward_kinematics(&model, &mut data, &q).unwrap();
            let t = data.frame_placements[frame];
            let r = inverse_kinematics(
                &model,
                &mut data,
                &mut ws,
                frame,
                &IkTarget::Pose(t),
                &[0.0; 11],
                &IkOptions::default(),
            )
            .unwrap();
            if !r.converged {
                continue;
            }
            let sols = ik.solve(r.q[0], &t).unwrap();
            let found = sols.iter().any(|s| {
                leg_slice(side)
                    .zip(s.q.iter())
                    .all(|(i, &a)| angle_diff(r.q[i], a) < 1e-6)
            });
            assert!(found, "numeric {:?} not among {:?}", r.q, sols.as_slice());
        }
    }
}

#[test]
fn unreachable_targets_report_failure() {
    let model = biped11::biped11();
    let p = Biped11Params::default();
    let mut data = Data::new(&model);
    let mut ws = IkWorkspace::new(&model);
    let frame = model.frame_id(LEFT_SOLE).unwrap();
    let reach = p.l4 + p.l5 + p.ankle_height;
    let zero = [0.0; 11];
    let opts = IkOptions::default();
    // Beyond the leg's length, straight below the hip and off to the side; pose and position-only.
    for target in [
        IkTarget::Pose(SE3::from_translation(Vector3::new(
            0.0,
            p.l2,
            -(reach + 0.2),
        ))),
        IkTarget::Pose(SE3::from_translation(Vector3::new(0.9, 0.6, -0.5))),
        IkTarget::Position(Vector3::new(0.0, p.l2, -(reach + 0.2))),
        IkTarget::Position(Vector3::new(-1.5, 0.0, 0.0)),
    ] {
        let r =
            inverse_kinematics(&model, &mut data, &mut ws, frame, &target, &zero, &opts).unwrap();
        assert!(!r.converged, "{target:?}: {r:?}");
        assert_ne!(r.status, IkStatus::Converged);
        assert!(r.residual > 0.1, "{r:?}");
        assert!(r.iterations <= opts.max_iterations);
        model.check_limits(r.q).unwrap();
        let (iterations, residual) = (r.iterations, r.residual);
        match r.require_converged() {
            Err(Error::NotConverged {
                iterations: i,
                residual: res,
                stopped_by,
            }) => {
                assert!(i == iterations && res == residual && stopped_by == r.status.stopped_by())
            }
            other => panic!("expected NotConverged, got {other:?}"),
        }
    }
    // A seed outside the limits on a joint that does not move the frame is clamped too, through the restarts
    // (an unreachable target uses them all).
    let mut seed = zero;
    seed[8] = -1.0;
    let far = IkTarget::Position(Vector3::new(2.0, 0.0, 0.0));
    let r = inverse_kinematics(&model, &mut data, &mut ws, frame, &far, &seed, &opts).unwrap();
    assert!(
        r.restarts >= 1 && r.restarts <= opts.max_restarts && r.iterations <= opts.max_iterations
    );
    assert!(!r.converged && r.status == IkStatus::Stalled);
    model.check_limits(r.q).unwrap();
    // Straight below the hip, beyond reach: the best the leg can do is stretch towards it.
    let below = IkTarget::Position(Vector3::new(0.0, p.l2, -(reach + 0.2)));
    let r = inverse_kinematics(&model, &mut data, &mut ws, frame, &below, &zero, &opts).unwrap();
    assert!((r.residual - 0.2).abs() < 1e-6, "{r:?}");
    // Reachable by the chain but only outside the limits: the right sole at the left hip's far side.
    let crossed = IkTarget::Position(Vector3::new(0.0, 0.6, -0.6));
    let rf = model.frame_id(RIGHT_SOLE).unwrap();
    let r = inverse_kinematics(&model, &mut data, &mut ws, rf, &crossed, &zero, &opts).unwrap();
    assert!(!r.converged && r.residual > 1e-3, "{r:?}");
    model.check_limits(r.q).unwrap();
    // Without limits the same target is reached.
    let free = IkOptions {
        respect_limits: false,
        ..opts
    };
    let r = inverse_kinematics(&model, &mut data, &mut ws, rf, &crossed, &zero, &free).unwrap();
    assert!(r.converged, "{r:?}");
}

#[test]
fn numeric_ik_on_a_floating_base() {
    // A free-flyer root with one biped11 leg's worth of joints: the base alone can reach any pose.
    let base = biped11::biped11();
    let mut b = ModelBuilder::new("floating", "world", Inertia::zero());
    b.add_joint(JointSpec {
        name: "base".into(),
        kind: bipedyn_core::JointKind::FreeFlyer,
        parent: 0,
        placement: SE3::identity(),
        offset: 0.0,
        limits: JointLimits::unlimited(),
        link: "torso".into(),
        inertia: Inertia::zero(),
    });
    let src = base.to_builder();
    for j in &src.joints {
        let mut j = j.clone();
        j.parent += 1;
        b.joints.push(j);
    }
    for f in &src.frames {
        let mut f = f.clone();
        f.parent += 1;
        b.frames.push(f);
    }
    let model = b.build().unwrap();
    assert!(model.has_free_flyer());
    let mut data = Data::new(&model);
    let mut ws = IkWorkspace::new(&model);
    let frame = model.frame_id(LEFT_SOLE).unwrap();
    let t = SE3::new(
        axis_angle(&Vector3::new(0.3, -0.5, 0.8).normalize(), 2.5),
        Vector3::new(1.0, -2.0, 0.5),
    );
    let r = inverse_kinematics(
        &model,
        &mut data,
        &mut ws,
        frame,
        &IkTarget::Pose(t),
        &model.neutral(),
        &IkOptions::default(),
    )
    .unwrap();
    assert!(r.converged, "{r:?}");
    let quat = &r.q[3..7];
    let n: f64 = quat.iter().map(|x| x * x).sum();
    assert!((n - 1.0).abs() < 1e-12);
    forward_kinematics(&model, &mut data, r.q).unwrap();
    assert!(data.frame_placements[frame].max_abs_diff(&t) < 1e-10);
}

#[test]
fn numeric_ik_input_errors() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut ws = IkWorkspace::new(&model);
    let frame = model.frame_id(LEFT_SOLE).unwrap();
    let t = IkTarget::Pose(SE3::from_translation(Vector3::new(0.0, 0.1, -0.8)));
    let zero = [0.0; 11];
    let run = |data: &mut Data, ws: &mut IkWorkspace, f, t: &IkTarget, q: &[f64], o: &IkOptions| {
        inverse_kinematics(&model, data, ws, f, t, q, o).map(|r| r.converged)
    };
    for (name, o) in [
        (
            "tolerance",
            IkOptions {
                tolerance: 0.0,
                ..Default::default()
            },
        ),
        (
            "damping",
            IkOptions {
                damping: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "max_step",
            IkOptions {
                max_step: -1.0,
                ..Default::default()
            },
        ),
        (
            "position_weight",
            IkOptions {
                position_weight: -1.0,
                ..Default::default()
            },
        ),
        (
            "max_iterations",
            IkOptions {
                max_iterations: 0,
                ..Default::default()
            },
        ),
    ] {
        match run(&mut data, &mut ws, frame, &t, &zero, &o) {
            Err(Error::InvalidParameter { name: n, .. }) => {
                assert_eq!(n, format!("IkOptions.{name}"))
            }
            other => panic!("{name}: {other:?}"),
        }
    }
    let o = IkOptions::default();
    assert!(matches!(
        run(&mut data, &mut ws, frame, &t, &[0.0; 10], &o),
        Err(Error::SizeMismatch { .. })
    ));
    let mut nan = zero;
    nan[3] = f64::NAN;
    assert!(matches!(
        run(&mut data, &mut ws, frame, &t, &nan, &o),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        run(&mut data, &mut ws, 10_000, &t, &zero, &o),
        Err(Error::IndexOutOfRange { .. })
    ));
    let mut bad = SE3::identity();
    bad.rotation[(0, 0)] = 2.0;
    assert!(matches!(
        run(&mut data, &mut ws, frame, &IkTarget::Pose(bad), &zero, &o),
        Err(Error::InvalidParameter { .. })
    ));
    assert!(matches!(
        run(
            &mut data,
            &mut ws,
            frame,
            &IkTarget::Position(Vector3::new(f64::NAN, 0.0, 0.0)),
            &zero,
            &o
        ),
        Err(Error::NonFinite { .. })
    ));
    let arm = arm7();
    let mut other = IkWorkspace::new(&arm);
    assert!(matches!(
        run(&mut data, &mut other, frame, &t, &zero, &o),
        Err(Error::SizeMismatch { .. })
    ));
    // A seed outside the limits is clamped into them; a reachable target still converges.
    let mut seed = zero;
    seed[3] = -1.0;
    let r = inverse_kinematics(&model, &mut data, &mut ws, frame, &t, &seed, &o).unwrap();
    assert!(r.converged);
    model.check_limits(r.q).unwrap();
}

#[test]
fn numeric_ik_allocates_nothing() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut ws = IkWorkspace::new(&model);
    let frame = model.frame_id(RIGHT_SOLE).unwrap();
    let mut rng = common::rng(36);
    let mut targets = Vec::new();
    for _ in 0..50 {
        let q = common::random_q(&model, &mut rng);
        forward_kinematics(&model, &mut data, &q).unwrap();
        targets.push(IkTarget::Pose(data.frame_placements[frame]));
    }
    // Unreachable targets exercise the restarts too.
    targets.push(IkTarget::Position(Vector3::new(3.0, 0.0, 0.0)));
    let zero = [0.0; 11];
    let o = IkOptions::default();
    let before = allocations();
    for t in &targets {
        let r = inverse_kinematics(&model, &mut data, &mut ws, frame, t, &zero, &o).unwrap();
        assert!(r.iterations > 0);
    }
    assert_eq!(allocations() - before, 0);
}
