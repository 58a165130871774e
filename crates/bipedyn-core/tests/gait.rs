//! Walking-pattern planning (issue 6): task-space plan.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::gait::plan::{lift, min_jerk, plan_task_space, Support, WalkParams};
use bipedyn_core::gait::support::signed_margin;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::Error;

#[test]
fn task_plan_footsteps_and_cart_zmp_inside_the_support_polygon() {
    let biped = Biped11Params::default();
    let params = WalkParams::for_biped(&biped);
    let plan = plan_task_space(&biped, &params, 0.85).unwrap();
    let n = plan.time.len();
    assert!((plan.time[n - 1] - params.duration()).abs() <= plan.dt);
    // 2 initial + steps + closing footprints; the first swing is the right foot; the last two are side by side.
    assert_eq!(plan.footsteps.len(), 2 + params.steps + 1);
    assert_eq!(plan.footsteps[2].foot, Support::Right);
    let last = plan.footsteps[plan.footsteps.len() - 1];
    let before = plan.footsteps[plan.footsteps.len() - 2];
    assert!((last.position[0] - before.position[0]).abs() < 1e-12 && last.foot != before.foot);
    // Steps are step_length apart.
    for w in plan.footsteps[2..plan.footsteps.len() - 1].windows(2) {
        assert!((w[1].position[0] - w[0].position[0] - params.step_length).abs() < 1e-12);
    }
    // One support polygon per stretch with the same feet on the ground (double support, then single support
    // on the alternate feet, …), each the hull of the corners of the feet down at its samples.
    assert_eq!(plan.support_polygon_index.len(), n);
    assert!(plan.support_polygons.len() <= 2 * params.steps + 3);
    assert!(plan.support_polygon(n).is_empty());
    for i in 0..n {
        let mut corners = Vec::new();
        for (foot, sole) in [
            (Support::Left, &plan.left_sole[i]),
            (Support::Right, &plan.right_sole[i]),
        ] {
            if plan.support[i] == Support::Double || plan.support[i] == foot {
                let (x, y) = (sole.translation.x, sole.translation.y);
                let (back, front) = (
                    -biped.heel_to_ankle,
                    biped.foot_length - biped.heel_to_ankle,
                );
                let w = 0.5 * biped.foot_width;
                corners.extend([
                    [x + back, y - w],
                    [x + front, y - w],
                    [x + front, y + w],
                    [x + back, y + w],
                ]);
            }
        }
        let hull = bipedyn_core::gait::support::convex_hull(&corners);
        assert_eq!(plan.support_polygon(i).len(), hull.len(), "sample {i}");
        for (a, b) in plan.support_polygon(i).iter().zip(&hull) {
            assert!(
                (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12,
                "sample {i}"
            );
        }
    }
    // The cart-table ZMP stays inside the support polygon with the margin; the reference too.
    let mut worst = f64::INFINITY;
    for i in 0..n {
        let m = signed_margin(plan.support_polygon(i), &plan.cart_zmp[i]);
        worst = worst.min(m);
        assert!(
            signed_margin(plan.support_polygon(i), &plan.zmp_reference[i])
                >= params.zmp_margin - 1e-12
        );
    }
    assert!(
        worst >= params.zmp_margin,
        "smallest cart-ZMP margin {worst}"
    );
    // Soles: on the floor unless swinging, the swing height peaks at step_height, poses continuous.
    let mut peak: f64 = 0.0;
    for i in 0..n {
        let (l, r) = (
            plan.left_sole[i].translation,
            plan.right_sole[i].translation,
        );
        match plan.support[i] {
            Support::Double => assert!(l.z == 0.0 && r.z == 0.0),
            Support::Left => assert!(l.z == 0.0),
            Support::Right => assert!(r.z == 0.0),
        }
        peak = peak.max(l.z).max(r.z);
        if i > 0 {
            let dl = (l - plan.left_sole[i - 1].translation).norm();
            let dr = (r - plan.right_sole[i - 1].translation).norm();
            assert!(dl < 0.02 && dr < 0.02, "sole jump at sample {i}");
        }
    }
    assert!((peak - params.step_height).abs() < 1e-4, "{peak}");
    // The CoM ends between the ankles, at rest, as it started (issue 10 item 3: it used to end over the
    // foot centres).
    let c = plan.com[n - 1];
    let mid_x = last.position[0];
    assert!((c[0] - mid_x).abs() < 0.01 && c[1].abs() < 0.01, "{c:?}");
    assert!(plan.com_velocity[n - 1][0].abs() < 0.02);
}

#[test]
fn blends_are_smooth() {
    assert_eq!(min_jerk(0.0), 0.0);
    assert_eq!(min_jerk(1.0), 1.0);
    assert!((lift(0.5) - 1.0).abs() < 1e-15);
    let h = 1e-4;
    for s in [0.0, 1.0] {
        let d = (min_jerk(s + h) - min_jerk(s - h)) / (2.0 * h);
        let dd = (lift(s + h) - 2.0 * lift(s) + lift(s - h)) / (h * h);
        assert!(d.abs() < 1e-6 && dd.abs() < 1e-2);
    }
}

#[test]
fn invalid_walks_name_the_parameter() {
    let biped = Biped11Params::default();
    let base = WalkParams::for_biped(&biped);
    let name_of = |p: WalkParams| match plan_task_space(&biped, &p, 0.85) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected an error, got {:?}", other.map(|p| p.time.len())),
    };
    assert_eq!(
        name_of(WalkParams {
            step_length: 2.0,
            ..base.clone()
        }),
        "WalkParams.step_length"
    );
    assert_eq!(
        name_of(WalkParams {
            step_period: -1.0,
            ..base.clone()
        }),
        "WalkParams.step_period"
    );
    assert_eq!(
        name_of(WalkParams {
            step_height: 0.5,
            ..base.clone()
        }),
        "WalkParams.step_height"
    );
    assert_eq!(
        name_of(WalkParams {
            steps: 0,
            ..base.clone()
        }),
        "WalkParams.steps"
    );
    assert_eq!(
        name_of(WalkParams {
            pelvis_height: 5.0,
            ..base.clone()
        }),
        "WalkParams.pelvis_height"
    );
    assert_eq!(
        name_of(WalkParams {
            lateral_sway: 0.1,
            ..base.clone()
        }),
        "WalkParams.lateral_sway"
    );
    assert_eq!(
        name_of(WalkParams {
            double_support_fraction: 1.0,
            ..base.clone()
        }),
        "WalkParams.double_support_fraction"
    );
    assert_eq!(
        name_of(WalkParams {
            sample_rate: f64::NAN,
            ..base.clone()
        }),
        "WalkParams.sample_rate"
    );
}

#[test]
fn planned_joint_angles_put_the_soles_where_the_plan_says() {
    use bipedyn_core::gait::walk::plan_walk;
    use bipedyn_core::model::biped11::{LEFT_SOLE, RIGHT_SOLE};
    use bipedyn_core::{forward_kinematics, Data};
    let biped = Biped11Params::default();
    for pitch in [0.0, 0.1] {
        let params = WalkParams {
            steps: 3,
            torso_pitch: pitch,
            ..WalkParams::for_biped(&biped)
        };
        let plan = plan_walk(&biped, &params).unwrap();
        let model = biped.build().unwrap();
        let mut data = Data::new(&model);
        let (lf, rf) = (
            model.frame_id(LEFT_SOLE).unwrap(),
            model.frame_id(RIGHT_SOLE).unwrap(),
        );
        let mut worst: f64 = 0.0;
        for i in 0..plan.q.len() {
            forward_kinematics(&model, &mut data, &plan.q[i]).unwrap();
            let l = plan.torso[i] * data.frame_placements[lf];
            let r = plan.torso[i] * data.frame_placements[rf];
            worst = worst.max((l.translation - plan.task.left_sole[i].translation).norm());
            worst = worst.max((r.translation - plan.task.right_sole[i].translation).norm());
            // The soles stay flat (their normal is vertical); with an upright torso their yaw is exact too.
            assert!((l.rotation.column(2) - bipedyn_core::math::Vector3::z()).norm() < 1e-9);
            if pitch == 0.0 {
                assert!((l.rotation - plan.task.left_sole[i].rotation).abs().max() < 1e-9);
                assert!((r.rotation - plan.task.right_sole[i].rotation).abs().max() < 1e-9);
            }
            // The torso keeps its height and pitch.
            assert!((plan.torso[i].translation.z - params.pelvis_height).abs() < 1e-12);
        }
        assert!(worst < 1e-9, "sole position error {worst:e}");
        assert!(
            plan.com_tracking_error < bipedyn_core::gait::walk::COM_TOLERANCE,
            "CoM tracking {:e}",
            plan.com_tracking_error
        );
        assert!(
            plan.limit_violations.is_empty(),
            "{:?}",
            plan.limit_violations
        );
        // Spline velocities agree with finite differences of the angles.
        let dt = plan.task.dt;
        for i in 1..plan.q.len() - 1 {
            for j in 0..11 {
                let fd = (plan.q[i + 1][j] - plan.q[i - 1][j]) / (2.0 * dt);
                assert!(
                    (fd - plan.qd[i][j]).abs() < 1e-2 * (1.0 + fd.abs()),
                    "joint {j} at {i}: {fd} vs {}",
                    plan.qd[i][j]
                );
            }
        }
    }
}

#[test]
fn joint_limit_violations_are_reported_not_clipped() {
    use bipedyn_core::gait::walk::plan_walk;
    // Walking needs hip flexion (negative hip pitch); a hip range that allows only 0.05 rad of it is violated.
    let mut biped = Biped11Params::default();
    biped.limits.hip_pitch.lower = -0.05;
    let params = WalkParams {
        steps: 2,
        ..WalkParams::for_biped(&Biped11Params::default())
    };
    let plan = plan_walk(&biped, &params).unwrap();
    let v: Vec<_> = plan
        .limit_violations
        .iter()
        .filter(|v| v.joint.ends_with("hip_pitch"))
        .collect();
    assert!(
        v.iter().any(|x| x.joint == "left_hip_pitch")
            && v.iter().any(|x| x.joint == "right_hip_pitch")
    );
    for x in &v {
        assert!(x.by > 0.0 && x.worst_value < -0.05 && x.end >= x.start && x.min == -0.05);
    }
    // The angles themselves are not clipped.
    assert!(plan.q.iter().any(|q| q[2] < -0.06));
}

#[test]
fn full_model_zmp_stays_inside_the_support_polygon_and_wrenches_balance() {
    use bipedyn_core::gait::dynamics::plan;
    let biped = Biped11Params::default();
    let params = WalkParams {
        steps: 4,
        ..WalkParams::for_biped(&biped)
    };
    let walk = plan(&biped, &params).unwrap();
    let d = &walk.dynamics;
    eprintln!(
        "min margin {:.4} m at t = {:.3} s; wrench residual {:e}",
        d.min_margin, d.min_margin_time, d.wrench_residual
    );
    assert!(d.min_margin >= params.zmp_margin);
    assert!(d.wrench_residual < 1e-9, "{:e}", d.wrench_residual);
    // Quiet standing at the start: the ZMP is the CoM's projection and the feet carry the weight.
    let m = biped.build().unwrap().total_mass();
    assert!((d.vertical_force[0] - m * 9.80665).abs() < 1e-6 * m);
    let c = walk.plan.com[0];
    assert!((d.zmp[0][0] - c[0]).abs() < 1e-6 && (d.zmp[0][1] - c[1]).abs() < 1e-6);
    // The full-model ZMP stays near the cart-table ZMP: the difference is the legs' angular momentum and the
    // CoM's vertical motion, which the cart-table model ignores (measured: 5.7 cm at foot landing for the
    // default human; a sign or frame error would put it metres away).
    let worst = (0..d.zmp.len())
        .map(|i| {
            (d.zmp[i][0] - walk.plan.task.cart_zmp[i][0])
                .hypot(d.zmp[i][1] - walk.plan.task.cart_zmp[i][1])
        })
        .fold(0.0f64, f64::max);
    eprintln!("largest full-model vs cart-table ZMP difference {worst:.4} m");
    assert!(worst < 0.08);
}

#[test]
fn walk_torques_from_newton_euler_equal_the_lagrangian_equations_of_motion() {
    // Along the plan, on the floating-base biped: RNEA(q, v, a) = D(q) a + C(q, v) v + g(q) (eq. 25), so the
    // joint torques of the plan (RNEA minus the contact terms) are those of the Lagrangian model.
    use bipedyn_core::algorithm::reroot::add_free_flyer;
    use bipedyn_core::gait::walk::plan_walk;
    use bipedyn_core::math::{DVector, Vector3};
    use bipedyn_core::{coriolis_matrix, crba, gravity_torques, rnea, Data};
    let biped = Biped11Params::default();
    let params = WalkParams {
        steps: 2,
        ..WalkParams::for_biped(&biped)
    };
    let plan = plan_walk(&biped, &params).unwrap();
    let model = add_free_flyer(&biped.build().unwrap(), "ff").unwrap();
    let mut data = Data::new(&model);
    let mut worst: f64 = 0.0;
    for i in (0..plan.q.len()).step_by(37) {
        let t = plan.torso[i];
        let mut q = vec![0.0; 18];
        q[0..3].copy_from_slice(t.translation.as_slice());
        q[6] = 1.0;
        q[7..].copy_from_slice(&plan.q[i]);
        let mut v = vec![0.0; 17];
        let mut a = vec![0.0; 17];
        v[0..3].copy_from_slice(Vector3::from(plan.torso_velocity[i]).as_slice());
        a[0..3].copy_from_slice(Vector3::from(plan.torso_acceleration[i]).as_slice());
        v[6..].copy_from_slice(&plan.qd[i]);
        a[6..].copy_from_slice(&plan.qdd[i]);
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
        let d = crba(&model, &mut data, &q).unwrap().clone();
        let c = coriolis_matrix(&model, &mut data, &q, &v).unwrap().clone();
        let g = gravity_torques(&model, &mut data, &q).unwrap().clone();
        let (va, vv) = (
            DVector::from_column_slice(&a),
            DVector::from_column_slice(&v),
        );
        let lagrange = d * va + c * vv + g;
        worst = worst.max((tau - lagrange).abs().max());
    }
    assert!(worst < 1e-9, "|RNEA − (D a + C v + g)| = {worst:e}");
}

#[test]
fn planned_com_is_the_full_model_com_on_the_cart_table_com() {
    // The CoM the plan reports (from the sines and cosines of the IK) against the model's forward kinematics
    // at the planned angles, and its distance from the preview-control CoM against the tolerance; the cart
    // table's CoM against its own ZMP (c − z_c c̈ / g).
    use bipedyn_core::gait::walk::{plan_walk, COM_TOLERANCE};
    let biped = Biped11Params::default();
    let model = biped.build().unwrap();
    let mut data = bipedyn_core::Data::new(&model);
    for steps in [1, 4] {
        let params = WalkParams {
            steps,
            ..WalkParams::for_biped(&biped)
        };
        let plan = plan_walk(&biped, &params).unwrap();
        for i in 0..plan.q.len() {
            let c = plan.torso[i]
                .act_point(&bipedyn_core::center_of_mass(&model, &mut data, &plan.q[i]).unwrap());
            let reported = plan.com[i];
            for k in 0..3 {
                assert!((c[k] - reported[k]).abs() < 1e-12, "sample {i} axis {k}");
            }
            let t = plan.task.com[i];
            assert!(((c.x - t[0]).powi(2) + (c.y - t[1]).powi(2)).sqrt() < COM_TOLERANCE);
            let z = plan.task.com_height;
            for k in 0..2 {
                let cart = t[k] - z * plan.task.com_acceleration[i][k] / 9.80665;
                assert!(
                    (cart - plan.task.cart_zmp[i][k]).abs() < 1e-12,
                    "sample {i}"
                );
            }
        }
    }
}

#[test]
fn the_small_servo_robot_walks_too() {
    // A 0.15 m leg: the warm start of the torso correction must not throw the torso out of reach at the start
    // (regression: a degree-7 extrapolation over a history that begins with the nominal offset did).
    use bipedyn_core::gait::dynamics::plan;
    let biped = Biped11Params::servo_robot();
    for steps in [1, 2, 4] {
        let params = WalkParams {
            steps,
            ..WalkParams::for_biped(&biped)
        };
        let walk = plan(&biped, &params).unwrap();
        assert!(
            walk.dynamics.min_margin >= params.zmp_margin,
            "{steps} steps"
        );
        assert!(walk.plan.com_tracking_error < 1e-9, "{steps} steps");
    }
}

#[test]
fn the_walk_ends_in_the_quiet_standing_posture_it_started_from() {
    // Issue 10 item 3: the walk started with the CoM and ZMP over the ankles and ended over the foot centres
    // (+22 N·m of ankle torque per leg at the end against 0 at the start). The end matches the start to the
    // preview controller's settling over the final quiet standing (human: 3e-4 rad, 0.2 mm, 0.13 N·m;
    // servo robot: 2e-7 rad).
    use bipedyn_core::gait::dynamics::plan;
    for biped in [Biped11Params::default(), Biped11Params::servo_robot()] {
        let params = WalkParams::for_biped(&biped);
        let walk = plan(&biped, &params).unwrap();
        let (p, d) = (&walk.plan, &walk.dynamics);
        let n = p.q.len();
        for k in 0..11 {
            assert!(
                (p.q[0][k] - p.q[n - 1][k]).abs() < 1e-3,
                "{}: joint {k}: {} at the start, {} at the end",
                biped.name,
                p.q[0][k],
                p.q[n - 1][k]
            );
            assert!(
                (d.torque[0][k] - d.torque[n - 1][k]).abs() < 0.5,
                "{}: joint {k} torque {} at the start, {} at the end",
                biped.name,
                d.torque[0][k],
                d.torque[n - 1][k]
            );
        }
        // The ZMP relative to the midpoint of the ankles.
        let mid = |i: usize| {
            let (l, r) = (
                p.task.left_sole[i].translation,
                p.task.right_sole[i].translation,
            );
            [0.5 * (l.x + r.x), 0.5 * (l.y + r.y)]
        };
        let (m0, m1) = (mid(0), mid(n - 1));
        for k in 0..2 {
            let (a, b) = (d.zmp[0][k] - m0[k], d.zmp[n - 1][k] - m1[k]);
            assert!(
                (a - b).abs() < 1e-3,
                "{}: zmp {k}: {a} at the start, {b} at the end",
                biped.name
            );
        }
        assert!(p.task.support[0] == Support::Double && p.task.support[n - 1] == Support::Double);
    }
}

#[test]
fn servo_preset_default_walk_is_within_its_servos() {
    // Issue 10 item 4: with the generic scaling (0.39 s steps, pelvis at 92 % of the leg) the knee reached
    // 9.35 rad/s against the servos' 5.2 rad/s.
    use bipedyn_core::gait::dynamics::plan;
    let servo = Biped11Params::servo_robot();
    for steps in [4, 6] {
        let params = WalkParams {
            steps,
            ..WalkParams::for_biped(&servo)
        };
        let walk = plan(&servo, &params).unwrap();
        let prof = &walk.dynamics.profile;
        assert!(prof.within_limits(), "{steps} steps: {}", prof.summary());
        for p in &prof.peaks {
            assert!(p.torque_limit == 1.5 && p.speed_limit == 5.2, "{}", p.joint);
            assert!(
                p.max_abs_speed < 0.9 * p.speed_limit,
                "{}: {}",
                p.joint,
                p.max_abs_speed
            );
        }
        assert!(walk.plan.limit_violations.is_empty());
    }
    // The README's 1.4 kg.
    let m = servo.build().unwrap();
    assert!((m.total_mass() - 1.4).abs() < 1e-12, "{}", m.total_mass());
}
