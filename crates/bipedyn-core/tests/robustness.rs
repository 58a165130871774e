//! Regression tests of issue 11 (items 1, 2, 7, 8, 9, 11, 12), issue 10 item 10 and issue 19 item 1: bad input
//! is a typed error naming the value at fault, never a crash, a panic or a silently wrong result.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]
#![cfg(all(feature = "urdf", feature = "serde"))]

use bipedyn_core::math::Vector3;
use bipedyn_core::model::biped11::{biped11, Biped11Params};
use bipedyn_core::model::dh::{DhConvention, DhRow};
use bipedyn_core::urdf::{self, UrdfOptions};
use bipedyn_core::*;

fn invalid_param(e: &Error) -> &str {
    match e {
        Error::InvalidParameter { name, .. } => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn frame_names(m: &Model) -> Vec<&str> {
    m.frames().iter().map(|f| f.name.as_str()).collect()
}

fn assert_unique_frame_names(m: &Model) {
    let mut names = frame_names(m);
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(
        names.len(),
        n,
        "duplicate frame names in {:?}",
        frame_names(m)
    );
}

// ---- 11.1: deep nesting ----

#[test]
fn deeply_nested_urdf_is_a_typed_error_not_a_stack_overflow() {
    let depth = 20_000;
    let xml = format!(
        "<robot name=\"r\"><link name=\"a\"/>{}{}</robot>",
        "<x>".repeat(depth),
        "</x>".repeat(depth)
    );
    let e = urdf::from_str(&xml, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&e, Error::Urdf { reason } if reason.contains("nested more than 256 deep")),
        "{e}"
    );
    // Real documents nest a few levels: a depth of 200 inside an ignored element still reads.
    let ok = format!(
        "<robot name=\"r\"><link name=\"a\"/><gazebo>{}{}</gazebo></robot>",
        "<x>".repeat(200),
        "</x>".repeat(200)
    );
    assert_eq!(
        urdf::from_str(&ok, &UrdfOptions::default())
            .unwrap()
            .njoints(),
        1
    );
}

// ---- 19.1: a Data of another model ----

#[test]
fn data_of_another_model_is_refused() {
    let biped = biped11();
    let mut rows = Vec::new();
    for k in 0..6 {
        rows.push(DhRow::revolute(&format!("j{k}"), 0.3, 0.1, 0.0, 0.0));
    }
    let mut b = ModelBuilder::new("six", "base", Inertia::zero());
    b.add_dh_chain(DhConvention::Modified, 0, SE3::identity(), &rows)
        .unwrap();
    let six = b.build().unwrap();
    let mut data_biped = Data::new(&biped);
    let q6 = vec![0.1; 6];
    let e = crba(&six, &mut data_biped, &q6).unwrap_err();
    assert!(
        matches!(
            e,
            Error::ModelDataMismatch {
                what: "nq",
                model: 6,
                ..
            }
        ),
        "{e}"
    );
    let v6 = vec![0.0; 6];
    assert!(matches!(
        rnea(&six, &mut data_biped, &q6, &v6, &v6),
        Err(Error::ModelDataMismatch { .. })
    ));
    assert!(matches!(
        forward_kinematics(&six, &mut data_biped, &q6),
        Err(Error::ModelDataMismatch { .. })
    ));
    assert!(matches!(
        aba(&six, &mut data_biped, &q6, &v6, &v6),
        Err(Error::ModelDataMismatch { .. })
    ));
    assert!(matches!(
        christoffel_symbols(&six, &mut data_biped, &q6),
        Err(Error::ModelDataMismatch { .. })
    ));
    assert!(matches!(
        kinetic_energy(&six, &mut data_biped, &q6, &v6),
        Err(Error::ModelDataMismatch { .. })
    ));
    assert!(matches!(
        frame_jacobian(&six, &mut data_biped, &q6, 1, ReferenceFrame::World),
        Err(Error::ModelDataMismatch { .. })
    ));
    // Same sizes, other tree: the structure fingerprint tells them apart.
    let mut b = ModelBuilder::new("branch", "base", Inertia::zero());
    b.add_dh_chain(DhConvention::Modified, 0, SE3::identity(), &rows[..3])
        .unwrap();
    let mut other = rows[3..].to_vec();
    for r in &mut other {
        r.name.push('b');
        r.link.push('b');
    }
    b.add_dh_chain(DhConvention::Modified, 0, SE3::identity(), &other)
        .unwrap();
    let branched = b.build().unwrap();
    let mut data_six = Data::new(&six);
    let e = crba(&branched, &mut data_six, &q6).unwrap_err();
    assert!(
        matches!(
            e,
            Error::ModelDataMismatch {
                what: "structure",
                ..
            }
        ),
        "{e}"
    );
    // Same structure, other masses: accepted (the workspace depends on the structure only).
    let heavier = Biped11Params {
        l4: 0.45,
        ..Default::default()
    }
    .build()
    .unwrap();
    let mut d = Data::new(&biped);
    crba(&heavier, &mut d, &[0.0; 11]).unwrap();
}

// ---- 11.7 / 10.10: frame names ----

#[test]
fn standard_dh_chain_has_unique_frame_names() {
    let rows = [
        DhRow::revolute("joint1", 0.0, 0.3, 0.0, 0.0),
        DhRow::revolute("joint2", 0.0, 0.2, 0.0, 0.0),
    ];
    let mut b = ModelBuilder::new("dh", "base", Inertia::zero());
    b.add_dh_chain(DhConvention::Standard, 0, SE3::identity(), &rows)
        .unwrap();
    let m = b.build().unwrap();
    assert_eq!(
        frame_names(&m),
        [
            "base",
            "joint1",
            "joint1_link_proximal",
            "joint2",
            "joint2_link_proximal",
            "joint1_link",
            "joint2_link"
        ]
    );
    // The link's name is its D-H frame: joint2_link is at the chain's end, 0.5 m out at q = 0.
    let mut d = Data::new(&m);
    forward_kinematics(&m, &mut d, &[0.0, 0.0]).unwrap();
    let end = d.frame_placements[m.frame_id("joint2_link").unwrap()];
    assert!((end.translation - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
}

#[test]
fn exported_then_imported_biped_has_unique_frame_names() {
    let biped = biped11();
    assert_unique_frame_names(&biped);
    let xml = urdf::to_string(&biped).unwrap();
    let back = urdf::from_str(&xml, &UrdfOptions::default()).unwrap();
    assert_unique_frame_names(&back);
    assert_eq!(
        frame_names(&back)
            .iter()
            .filter(|n| **n == "left_sole")
            .count(),
        1
    );
}

#[test]
fn urdf_joint_and_link_of_one_name_are_refused() {
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="c" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#;
    let e = urdf::from_str(xml, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&e, Error::Urdf { reason } if reason.contains("joint 'c' and link 'c' share a name")),
        "{e}"
    );
}

#[test]
fn free_flyer_root_has_one_name() {
    let fixed = biped11();
    let a = add_free_flyer(&fixed, "root_joint").unwrap();
    let xml = urdf::to_string(&fixed).unwrap();
    let b = urdf::from_str(&xml, &UrdfOptions::free_flyer()).unwrap();
    assert_eq!(a.link_names()[0], "universe");
    assert_eq!(b.link_names()[0], "universe");
}

// ---- 11.11: names XML cannot hold ----

#[test]
fn names_with_control_characters_are_refused() {
    for bad in ["a\u{1}", "\u{0}", "\u{fffe}", "tab\there"] {
        let mut b = ModelBuilder::new("m", "base", Inertia::zero());
        b.add_joint(JointSpec::revolute(bad, 0, SE3::identity(), Vector3::z()));
        let e = b.build().unwrap_err();
        assert!(
            matches!(&e, Error::InvalidModel { reason } if reason.contains(&format!("{bad:?}"))),
            "{bad:?}: {e}"
        );
        let mut b = ModelBuilder::new("m", bad, Inertia::zero());
        b.add_frame("f", 0, SE3::identity(), FrameKind::Operational);
        assert!(b.build().is_err(), "root link {bad:?}");
        let mut b = ModelBuilder::new("m", "base", Inertia::zero());
        b.add_frame(bad, 0, SE3::identity(), FrameKind::Operational);
        assert!(b.build().is_err(), "frame {bad:?}");
    }
    // From URDF: a character reference to a control character.
    let xml = r#"<robot name="r"><link name="a&#1;"/></robot>"#;
    assert!(urdf::from_str(xml, &UrdfOptions::default()).is_err());
}

// ---- 11.8: huge finite numbers ----

#[test]
fn huge_lengths_and_masses_are_refused_at_build_time() {
    let xml = r#"<robot name="r"><link name="a"/><link name="b"><inertial><mass value="1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1e200 0 0"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#;
    let e = urdf::from_str(xml, &UrdfOptions::default()).unwrap_err();
    assert_eq!(invalid_param(&e), "j.placement.translation[0]", "{e}");
    let heavy = xml
        .replace("1e200", "0")
        .replace("<mass value=\"1\"/>", "<mass value=\"1e308\"/>");
    let e = urdf::from_str(&heavy, &UrdfOptions::default()).unwrap_err();
    assert_eq!(invalid_param(&e), "b.mass", "{e}");
    let e = Biped11Params {
        l4: 1e300,
        ..Default::default()
    }
    .build()
    .unwrap_err();
    // Blamed on the parameter the user gave, and the value shown as a number a person can read.
    assert_eq!(invalid_param(&e), "Biped11Params.l4", "{e}");
    assert!(e.to_string().contains("= 1e300:"), "{e}");
}

#[test]
fn non_finite_results_are_errors() {
    let m = biped11();
    let mut d = Data::new(&m);
    let q = vec![0.0; 11];
    let v = vec![1e300; 11];
    let e = kinetic_energy(&m, &mut d, &q, &v).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFiniteResult {
                what: "kinetic_energy",
                ..
            }
        ),
        "{e}"
    );
    let zero = vec![0.0; 11];
    assert!(matches!(
        rnea(&m, &mut d, &q, &v, &zero),
        Err(Error::NonFiniteResult { what: "tau", .. })
    ));
    assert!(matches!(
        nonlinear_effects(&m, &mut d, &q, &v),
        Err(Error::NonFiniteResult { .. })
    ));
    // Ordinary inputs still pass.
    kinetic_energy(&m, &mut d, &q, &[1.0; 11]).unwrap();
}

// ---- 11.9: free-flyer quaternions ----

#[test]
fn zero_or_non_unit_quaternion_is_refused() {
    let m = add_free_flyer(&biped11(), "root_joint").unwrap();
    let mut d = Data::new(&m);
    let mut q = m.neutral();
    q[6] = 0.0; // [0, 0, 0, 0]
    let v = vec![0.0; m.nv()];
    let e = forward_kinematics(&m, &mut d, &q).unwrap_err();
    assert!(invalid_param(&e).contains("q[3..7]"), "{e}");
    assert!(aba(&m, &mut d, &q, &v, &v).is_err());
    let mut out_q = vec![0.0; m.nq()];
    let mut out_v = vec![0.0; m.nv()];
    assert!(integrate(&m, &q, &v, 0.01, &mut out_q).is_err());
    assert!(difference(&m, &q, &m.neutral(), &mut out_v).is_err());
    assert!(difference(&m, &m.neutral(), &q, &mut out_v).is_err());
    // A quaternion of norm 1 + 5e-4 is within the tolerance and normalised.
    let mut q = m.neutral();
    q[6] = 1.0 + 5e-4;
    forward_kinematics(&m, &mut d, &q).unwrap();
    assert!(d.joint_placements[1].is_rigid(1e-12));
    q[6] = 1.0 + 2e-3;
    assert!(forward_kinematics(&m, &mut d, &q).is_err());
}

// ---- 11.12: the value at fault ----

#[test]
fn nan_upper_limit_is_blamed_on_upper() {
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="nan" velocity="1" effort="1"/></joint></robot>"#;
    let e = urdf::from_str(xml, &UrdfOptions::default()).unwrap_err();
    assert_eq!(invalid_param(&e), "j.limits.upper", "{e}");
}

#[test]
fn gait_parameter_messages_name_the_parameter_at_fault() {
    use bipedyn_core::gait::plan::WalkParams;
    let biped = Biped11Params::default();
    let base = WalkParams::for_biped(&biped);
    base.validate(&biped).unwrap();
    let mut p = base.clone();
    p.step_period = 1e300;
    assert_eq!(
        invalid_param(&p.validate(&biped).unwrap_err()),
        "WalkParams.step_period"
    );
    let mut p = base.clone();
    p.zmp_margin = 0.5 * biped.foot_width;
    assert_eq!(
        invalid_param(&p.validate(&biped).unwrap_err()),
        "WalkParams.zmp_margin"
    );
    // A margin that fits but a sway too small is still blamed on the sway.
    let mut p = base.clone();
    p.lateral_sway = 0.0;
    assert_eq!(
        invalid_param(&p.validate(&biped).unwrap_err()),
        "WalkParams.lateral_sway"
    );
}

#[test]
fn ik_not_converged_says_which_limit_stopped_it() {
    let m = biped11();
    let mut d = Data::new(&m);
    let mut ws = IkWorkspace::new(&m);
    let f = m.frame_id("left_sole").unwrap();
    let opts = IkOptions {
        max_iterations: 40,
        ..Default::default()
    };
    // 10 m away: out of reach, the descent stalls long before 40 iterations.
    let target = IkTarget::Position(Vector3::new(10.0, 0.0, 0.0));
    let r = inverse_kinematics(&m, &mut d, &mut ws, f, &target, &m.neutral(), &opts).unwrap();
    assert_eq!(r.status, IkStatus::Stalled);
    let e = r.require_converged().unwrap_err();
    assert!(
        e.to_string().contains("stalled") && e.to_string().contains("before max_iterations"),
        "{e}"
    );
    // One iteration for a reachable target: the budget stops it.
    let opts = IkOptions {
        max_iterations: 1,
        max_restarts: 0,
        ..Default::default()
    };
    let mut d2 = Data::new(&m);
    let mut q = m.neutral();
    q[3] = 0.4;
    forward_kinematics(&m, &mut d2, &q).unwrap();
    let target = IkTarget::Pose(d2.frame_placements[f]);
    let r = inverse_kinematics(&m, &mut d, &mut ws, f, &target, &m.neutral(), &opts).unwrap();
    assert_eq!(r.status, IkStatus::MaxIterations);
    let e = r.require_converged().unwrap_err();
    assert!(e.to_string().contains("stopped by max_iterations"), "{e}");
}

#[test]
fn dh_chain_model_has_a_named_tool_frame() {
    use bipedyn_core::model::dh::chain_model;
    let rows = [
        DhRow::revolute("joint1", 0.2, 0.3, 0.1, 0.0),
        DhRow::revolute("joint2", -0.4, 0.2, 0.0, 0.5),
    ];
    for conv in [DhConvention::Standard, DhConvention::Modified] {
        let m = chain_model("dh", conv, SE3::identity(), &rows).unwrap();
        assert_unique_frame_names(&m);
        let q = [0.3, -0.7];
        let mut d = Data::new(&m);
        forward_kinematics(&m, &mut d, &q).unwrap();
        let mut h = SE3::identity();
        for (row, &qi) in rows.iter().zip(&q) {
            h = h * row.transform(conv, qi);
        }
        let tool = d.frame_placements[m.frame_id("tool").unwrap()];
        assert!(tool.max_abs_diff(&h) < 1e-14, "{conv:?}");
    }
    // A row named like the tool frame is a duplicate name, refused.
    let clash = [DhRow::revolute("tool", 0.0, 0.1, 0.0, 0.0)];
    assert!(matches!(
        chain_model("dh", DhConvention::Modified, SE3::identity(), &clash),
        Err(Error::InvalidModel { .. })
    ));
}

#[test]
fn standard_dh_chain_round_trips_through_urdf_with_the_same_frame_names() {
    use bipedyn_core::model::dh::chain_model;
    let rows = [
        DhRow::revolute("joint1", 0.2, 0.3, 0.1, 0.0),
        DhRow::prismatic("joint2", -0.4, 0.2, 0.0, 0.5),
    ];
    let m = chain_model("dh", DhConvention::Standard, SE3::identity(), &rows).unwrap();
    let back = urdf::from_str(&urdf::to_string(&m).unwrap(), &UrdfOptions::default()).unwrap();
    assert_unique_frame_names(&back);
    let mut a = frame_names(&m);
    let mut b = frame_names(&back);
    a.sort_unstable();
    b.sort_unstable();
    assert_eq!(a, b);
}

/// A serial chain of `n` revolute joints (modified D-H), `n` DOF.
fn chain(n: usize) -> Model {
    let rows: Vec<DhRow> = (0..n)
        .map(|k| DhRow::revolute(&format!("j{k}"), 0.3, 0.1, 0.0, 0.0))
        .collect();
    let mut b = ModelBuilder::new(&format!("chain{n}"), "base", Inertia::zero());
    b.add_dh_chain(DhConvention::Modified, 0, SE3::identity(), &rows)
        .unwrap();
    b.build().unwrap()
}

/// Every checked entry point of core that takes a Data refuses the Data of another model with
/// `ModelDataMismatch` (issue 19 item 1: `crba(&model_6dof, &mut data_12dof)` returned a 12 × 12 matrix).
#[test]
fn every_checked_entry_point_refuses_the_data_of_another_model() {
    use bipedyn_core::algorithm::jacobian::add_frame_wrench_torques;
    let six = chain(6);
    let twelve = chain(12);
    let (q, v, a) = (vec![0.1; 6], vec![0.2; 6], vec![0.3; 6]);
    let point = Vector3::new(0.0, 0.0, 0.1);
    let trajectory = JointTrajectory::new(
        &six,
        vec![0.0, 0.1],
        [q.clone(), q.clone()].concat(),
        [v.clone(), v.clone()].concat(),
        [a.clone(), a.clone()].concat(),
    )
    .unwrap();
    let mut ws = IkWorkspace::new(&six);
    let target = IkTarget::Position(Vector3::new(0.1, 0.0, 0.2));
    let mut out = vec![0.0; 6];
    let wrench = Force::zero();
    let mut d = Data::new(&twelve);
    let mut results: Vec<(&str, Result<()>)> = Vec::new();
    let mut check = |name, r: Result<()>| results.push((name, r));
    check("crba", crba(&six, &mut d, &q).map(drop));
    check(
        "mass_matrix_reference",
        mass_matrix_reference(&six, &mut d, &q).map(drop),
    );
    check(
        "forward_kinematics",
        forward_kinematics(&six, &mut d, &q).map(drop),
    );
    check(
        "frame_placement",
        frame_placement(&six, &mut d, &q, 1).map(drop),
    );
    check(
        "relative_placement",
        relative_placement(&six, &mut d, &q, 0, 1).map(drop),
    );
    check(
        "frame_jacobian",
        frame_jacobian(&six, &mut d, &q, 1, ReferenceFrame::World).map(drop),
    );
    check(
        "point_jacobian",
        point_jacobian(&six, &mut d, &q, 1, &point, ReferenceFrame::Local).map(drop),
    );
    check(
        "frame_jacobian_dot_times_v",
        frame_jacobian_dot_times_v(&six, &mut d, &q, &v, 1, ReferenceFrame::World).map(drop),
    );
    check(
        "add_frame_wrench_torques",
        add_frame_wrench_torques(&six, &mut d, &q, 1, &wrench, &mut out),
    );
    check("center_of_mass", center_of_mass(&six, &mut d, &q).map(drop));
    check("com_jacobian", com_jacobian(&six, &mut d, &q).map(drop));
    check("rnea", rnea(&six, &mut d, &q, &v, &a).map(drop));
    check(
        "nonlinear_effects",
        nonlinear_effects(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "gravity_torques",
        gravity_torques(&six, &mut d, &q).map(drop),
    );
    check("aba", aba(&six, &mut d, &q, &v, &a).map(drop));
    check(
        "forward_dynamics_cholesky",
        forward_dynamics_cholesky(&six, &mut d, &q, &v, &a).map(drop),
    );
    check(
        "coriolis_matrix",
        coriolis_matrix(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "mass_matrix_time_derivative",
        mass_matrix_time_derivative(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "mass_matrix_derivatives",
        mass_matrix_derivatives(&six, &mut d, &q).map(drop),
    );
    check(
        "christoffel_symbols",
        christoffel_symbols(&six, &mut d, &q).map(drop),
    );
    check(
        "coriolis_matrix_from_christoffel",
        coriolis_matrix_from_christoffel(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "kinetic_energy",
        kinetic_energy(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "potential_energy",
        potential_energy(&six, &mut d, &q).map(drop),
    );
    check(
        "mechanical_energy",
        mechanical_energy(&six, &mut d, &q, &v).map(drop),
    );
    check(
        "simplified_torques_eq26",
        simplified_torques_eq26(&six, &mut d, &q, &v, &a).map(drop),
    );
    check(
        "eq26_deviation",
        eq26_deviation(&six, &mut d, &trajectory).map(drop),
    );
    check(
        "torque_profile",
        torque_profile(&six, &mut d, &trajectory).map(drop),
    );
    check(
        "inverse_kinematics",
        inverse_kinematics(&six, &mut d, &mut ws, 1, &target, &q, &IkOptions::default()).map(drop),
    );
    assert_eq!(results.len(), 28);
    for (name, r) in results {
        match r {
            Err(Error::ModelDataMismatch {
                what: "nq",
                model: 6,
                data: 12,
            }) => {}
            other => panic!("{name}: expected ModelDataMismatch nq 6 vs 12, got {other:?}"),
        }
    }
    // The Data itself is untouched by the refusals and still serves its own model.
    crba(&twelve, &mut d, &[0.1; 12]).unwrap();
}

/// Forward kinematics scans only the joints and the user frames for a non-finite result (the other frames
/// are copies of joint placements); a failure still names the first frame at fault.
#[test]
fn overflowing_forward_kinematics_names_the_first_frame_at_fault() {
    let mut b = ModelBuilder::new("slides", "base", Inertia::zero());
    let one = b.add_joint(JointSpec::prismatic("s1", 0, SE3::identity(), Vector3::x()));
    let two = b.add_joint(JointSpec::prismatic(
        "s2",
        one,
        SE3::identity(),
        Vector3::x(),
    ));
    b.add_frame(
        "tip",
        two,
        SE3::from_translation(Vector3::new(0.0, 0.1, 0.0)),
        FrameKind::Operational,
    );
    let m = b.build().unwrap();
    let mut d = Data::new(&m);
    forward_kinematics(&m, &mut d, &[1e300, 1e300]).unwrap();
    // 1.7e308 + 1.7e308 overflows at joint 2, whose joint frame is frame 3: translation x is entry 9.
    let e = forward_kinematics(&m, &mut d, &[1.7e308, 1.7e308]).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFiniteResult {
                what: "frame_placements",
                index: 9,
                ..
            }
        ),
        "{e}"
    );
}
