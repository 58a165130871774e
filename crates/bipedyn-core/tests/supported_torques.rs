//! Joint torques standing on the ground (issue 10 item 1): the squat of the demo with the real support.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::algorithm::kinematics::frame_placement;
use bipedyn_core::gait::dynamics::plan;
use bipedyn_core::gait::plan::{Support, WalkParams};
use bipedyn_core::gait::supported::supported_torque_profile;
use bipedyn_core::model::biped11::{Biped11Params, JOINT_NAMES, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::{gravity_torques, reroot, Data, JointTrajectory, LegIk, LegSide, Model};

fn idx(name: &str) -> usize {
    JOINT_NAMES.iter().position(|&n| n == name).unwrap()
}

/// The issue's pose: the deepest point of the demo's squat — both soles raised 15 cm toward the torso from
/// their q = 0 placements (torso frame), orientation kept, waist 0, the closed-form leg IK's first solution
/// within the joint limits.
fn squat_pose(model: &Model, rise: f64) -> Vec<f64> {
    let mut data = Data::new(model);
    let zero = vec![0.0; model.nq()];
    let mut q = vec![0.0; model.nq()];
    for (side, sole) in [(LegSide::Left, LEFT_SOLE), (LegSide::Right, RIGHT_SOLE)] {
        let mut target =
            frame_placement(model, &mut data, &zero, model.frame_id(sole).unwrap()).unwrap();
        target.translation.z += rise;
        let leg = LegIk::new(model, side).unwrap();
        let sols = leg.solve(0.0, &target).unwrap();
        leg.write_q(0.0, sols.first_within_limits().unwrap(), &mut q)
            .unwrap();
    }
    q
}

fn still(model: &Model, q: &[f64], n: usize) -> JointTrajectory {
    let time: Vec<f64> = (0..n).map(|k| 0.1 * k as f64).collect();
    let qs: Vec<f64> = (0..n).flat_map(|_| q.iter().copied()).collect();
    JointTrajectory::from_positions(model, time, qs).unwrap()
}

#[test]
fn squat_on_the_left_sole_equals_the_rerooted_gravity_torques_of_the_issue() {
    let biped = Biped11Params::default();
    let model = biped.build().unwrap();
    let q = squat_pose(&model, 0.15);
    // Independently: the model re-rooted at the left sole, its gravity torques, back to the paper's order.
    let (rooted, map) =
        reroot(&model, model.frame_id(LEFT_SOLE).unwrap(), model.gravity()).unwrap();
    let mut qn = vec![0.0; 11];
    map.map_q(&q, &mut qn).unwrap();
    let mut data = Data::new(&rooted);
    let g = gravity_torques(&rooted, &mut data, &qn).unwrap().clone();
    let mut expected = vec![0.0; 11];
    map.unmap_q(g.as_slice(), &mut expected).unwrap();
    // The issue quotes knee −132.7, ankle +28.4, hip roll −114.7 N·m for "the same pose" on the left sole.
    // The demo's deepest squat (this pose) gives −133.17, +27.87, −114.73: the hip roll (the whole body held
    // sideways) agrees to the digit; knee and ankle 0.5 N·m off (no nearby squat depth gives both). Pinned:
    // the sign and size of each, and the hip roll to the issue's digit.
    for (joint, lo, hi) in [
        ("left_knee", -140.0, -125.0),
        ("left_ankle_pitch", 25.0, 31.0),
        ("left_hip_roll", -114.75, -114.65),
    ] {
        let x = expected[idx(joint)];
        assert!(lo < x && x < hi, "{joint}: {x} not in ({lo}, {hi})");
    }
    let traj = still(&model, &q, 5);
    let r = supported_torque_profile(&biped, &traj, &[Support::Left; 5]).unwrap();
    for s in 0..5 {
        for k in 0..11 {
            let t = r.profile.torque_at(s)[k];
            assert!(
                (t - expected[k]).abs() < 1e-9,
                "sample {s} {}: {t} vs {}",
                JOINT_NAMES[k],
                expected[k]
            );
        }
        assert_eq!(r.left_load[s], 1.0);
        assert!((r.vertical_force[s] - 9.80665 * model.total_mass()).abs() < 1e-9);
    }
    // The torso-fixed profile of the same pose is the legs hanging in the air: a few N·m at the knee.
    let mut d = Data::new(&model);
    let hanging = bipedyn_core::torque_profile(&model, &mut d, &traj).unwrap();
    assert!(hanging.torque_at(0)[idx("left_knee")].abs() < 10.0);
    // Standing on the right sole mirrors it.
    let r = supported_torque_profile(&biped, &traj, &[Support::Right; 5]).unwrap();
    for (l, rj, sign) in [
        ("left_knee", "right_knee", 1.0),
        ("left_hip_roll", "right_hip_roll", 1.0),
    ] {
        let (a, b) = (expected[idx(l)], r.profile.torque_at(2)[idx(rj)]);
        assert!((a - sign * b).abs() < 1e-9, "{rj}: {b} vs {a}");
    }
}

#[test]
fn double_support_squat_shares_the_weight_between_the_legs() {
    let biped = Biped11Params::default();
    let model = biped.build().unwrap();
    let q = squat_pose(&model, 0.15);
    let traj = still(&model, &q, 4);
    let single = supported_torque_profile(&biped, &traj, &[Support::Left; 4]).unwrap();
    let double = supported_torque_profile(&biped, &traj, &[Support::Double; 4]).unwrap();
    let t = double.profile.torque_at(0);
    // A symmetric pose: half the load on each foot, mirrored torques, each knee carrying about half of
    // what one knee carries alone (less the hanging leg's own weight).
    assert!((double.left_load[0] - 0.5).abs() < 1e-12);
    assert!((t[idx("left_knee")] - t[idx("right_knee")]).abs() < 1e-9);
    assert!((t[idx("left_hip_roll")] - t[idx("right_hip_roll")]).abs() < 1e-9);
    let alone = single.profile.torque_at(0)[idx("left_knee")];
    let ratio = t[idx("left_knee")] / alone;
    assert!(
        ratio > 0.4 && ratio < 0.6,
        "knee {} vs alone {alone}",
        t[idx("left_knee")]
    );
    // The hip roll no longer holds the whole body sideways.
    assert!(
        t[idx("left_hip_roll")].abs()
            < 0.2 * single.profile.torque_at(0)[idx("left_hip_roll")].abs()
    );
}

#[test]
fn planned_walk_torques_equal_the_supported_profile_of_its_joint_trajectory() {
    // The planner's floating-torso dynamics against the re-rooted route, along a whole walk (single and
    // double support).
    let biped = Biped11Params::default();
    let params = WalkParams {
        steps: 2,
        ..WalkParams::for_biped(&biped)
    };
    let walk = plan(&biped, &params).unwrap();
    let model = biped.build().unwrap();
    let p = &walk.plan;
    let traj = JointTrajectory::new(
        &model,
        p.task.time.clone(),
        p.q.as_flattened().to_vec(),
        p.qd.as_flattened().to_vec(),
        p.qdd.as_flattened().to_vec(),
    )
    .unwrap();
    let r = supported_torque_profile(&biped, &traj, &p.task.support).unwrap();
    // The planner's joint velocities and accelerations are a cubic spline of its joint angles; its torso
    // acceleration comes from the CoM plan. The re-rooted route takes the torso's acceleration from the
    // stance leg's q̈, so the two agree to the spline's accuracy: closely on smooth stretches, to 0.7 N·m
    // (of 80 N·m) over the few samples where a foot lands and q̈ jumps.
    let n = p.q.len();
    let (mut worst, mut close): (f64, usize) = (0.0, 0);
    for i in 0..n {
        let mut d: f64 = 0.0;
        for k in 0..11 {
            d = d.max((r.profile.torque_at(i)[k] - walk.dynamics.torque[i][k]).abs());
        }
        worst = worst.max(d);
        close += usize::from(d < 1e-2);
        assert!(
            (r.left_load[i] - walk.dynamics.left_load[i]).abs() < 1e-2,
            "sample {i}: left load {} vs {}",
            r.left_load[i],
            walk.dynamics.left_load[i]
        );
    }
    assert!(worst < 1.0, "largest torque difference {worst} N·m");
    assert!(
        close * 100 >= 98 * n,
        "{close} of {n} samples within 0.01 N·m"
    );
    assert!(p.task.support.contains(&Support::Double) && p.task.support.contains(&Support::Right));
}

#[test]
fn double_support_needs_both_soles_on_the_floor() {
    let biped = Biped11Params::default();
    let model = biped.build().unwrap();
    let mut q = squat_pose(&model, 0.15);
    q[idx("right_knee")] += 0.1; // the right sole leaves the floor
    let traj = still(&model, &q, 4);
    let err = supported_torque_profile(&biped, &traj, &[Support::Double; 4]).unwrap_err();
    assert!(format!("{err}").contains("support[0]"), "{err}");
    assert!(supported_torque_profile(&biped, &traj, &[Support::Double; 3]).is_err());
}
