//! URDF import: one test per kind of bad input. Each checks the error variant and that the message names the
//! joint or link at fault.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]
#![cfg(feature = "urdf")]

use bipedyn_core::urdf::{self, UrdfOptions};
use bipedyn_core::Error;

fn import(xml: &str) -> Result<bipedyn_core::Model, Error> {
    urdf::from_str(xml, &UrdfOptions::default())
}

/// The error's message, which must contain every one of `needles`.
#[track_caller]
fn expect_urdf_error(xml: &str, needles: &[&str]) -> String {
    let e = import(xml).expect_err("import should fail");
    let msg = e.to_string();
    assert!(matches!(e, Error::Urdf { .. }), "wrong variant: {e:?}");
    for n in needles {
        assert!(msg.contains(n), "message {msg:?} should contain {n:?}");
    }
    msg
}

#[track_caller]
fn expect_inertia_error(xml: &str, link: &str, needle: &str) {
    match import(xml) {
        Err(Error::InvalidInertia { body, reason }) => {
            assert_eq!(body, link);
            assert!(
                reason.contains(needle),
                "{reason:?} should contain {needle:?}"
            );
        }
        other => panic!("expected InvalidInertia for link {link}, got {other:?}"),
    }
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

fn two_links_joint(joint_type: &str, extra: &str) -> String {
    format!(
        r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="j_bad" type="{joint_type}"><parent link="a"/><child link="b"/>{extra}</joint></robot>"#
    )
}

fn link_with_inertial(mass: &str, tensor: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/>
          <link name="heavy"><inertial><mass value="{mass}"/><inertia {tensor}/></inertial></link>
          <joint name="fix" type="fixed"><parent link="base"/><child link="heavy"/></joint></robot>"#
    )
}

const UNIT_TENSOR: &str = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1""#;

#[test]
fn missing_parent_link() {
    expect_urdf_error(
        r#"<robot name="r"><link name="b"/>
          <joint name="j1" type="revolute"><parent link="ghost"/><child link="b"/></joint></robot>"#,
        &["joint 'j1'", "parent link 'ghost'", "does not exist"],
    );
}

#[test]
fn missing_child_link() {
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/>
          <joint name="j1" type="revolute"><parent link="a"/><child link="ghost"/></joint></robot>"#,
        &["joint 'j1'", "child link 'ghost'"],
    );
}

#[test]
fn missing_parent_element() {
    // urdf-rs rejects the document without saying where; the element is retried alone to name it.
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="orphan" type="revolute"><child link="b"/></joint></robot>"#,
        &["joint 'orphan'", "parent"],
    );
}

#[test]
fn cycle() {
    expect_urdf_error(
        r#"<robot name="r"><link name="root"/><link name="a"/><link name="b"/><link name="c"/>
          <joint name="ja" type="fixed"><parent link="a"/><child link="b"/></joint>
          <joint name="jb" type="fixed"><parent link="b"/><child link="c"/></joint>
          <joint name="jc" type="fixed"><parent link="c"/><child link="a"/></joint></robot>"#,
        &["cycle", "'ja'", "'jb'", "'jc'"],
    );
}

#[test]
fn joint_from_a_link_to_itself() {
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/>
          <joint name="loop" type="fixed"><parent link="a"/><child link="a"/></joint></robot>"#,
        &["cycle", "joint 'loop'", "'a'"],
    );
}

#[test]
fn link_with_two_parents() {
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
          <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
          <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#,
        &["link 'c'", "'j1'", "'j2'", "tree"],
    );
}

#[test]
fn two_roots() {
    expect_urdf_error(
        r#"<robot name="r"><link name="left"/><link name="right"/><link name="c"/>
          <joint name="j" type="fixed"><parent link="left"/><child link="c"/></joint></robot>"#,
        &["2 root links", "'left'", "'right'"],
    );
}

#[test]
fn unknown_joint_type() {
    expect_urdf_error(&two_links_joint("hinge", ""), &["joint 'j_bad'", "hinge"]);
}

#[test]
fn missing_joint_type() {
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/><link name="b"/>
          <joint name="untyped"><parent link="a"/><child link="b"/></joint></robot>"#,
        &["joint 'untyped'", "type"],
    );
}

#[test]
fn unsupported_planar_joint() {
    expect_urdf_error(
        &two_links_joint("planar", ""),
        &["joint 'j_bad'", "planar", "not supported"],
    );
}

#[test]
fn unsupported_spherical_joint() {
    expect_urdf_error(
        &two_links_joint("spherical", ""),
        &["joint 'j_bad'", "spherical"],
    );
}

#[test]
fn floating_joint_inside_the_tree_is_not_silently_fixed() {
    expect_urdf_error(
        &two_links_joint("floating", ""),
        &[
            "joint 'j_bad'",
            "floating",
            "FreeFlyer",
            "root_link: Some(\"b\")",
        ],
    );
}

#[test]
fn mimic_joint() {
    let xml = format!(
        r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
          <joint name="leader" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>
          <joint name="follower" type="revolute"><parent link="b"/><child link="c"/>{LIMIT}
            <mimic joint="leader" multiplier="2"/></joint></robot>"#
    );
    expect_urdf_error(&xml, &["joint 'follower'", "mimic", "'leader'"]);
}

#[test]
fn nan_mass() {
    expect_inertia_error(&link_with_inertial("NaN", UNIT_TENSOR), "heavy", "mass");
}

#[test]
fn negative_mass() {
    expect_inertia_error(&link_with_inertial("-2", UNIT_TENSOR), "heavy", "mass");
}

#[test]
fn non_positive_definite_inertia() {
    // Eigenvalues of [[1, 2, 0], [2, 1, 0], [0, 0, 1]] are 3, 1 and −1.
    let tensor = r#"ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1""#;
    expect_inertia_error(
        &link_with_inertial("1", tensor),
        "heavy",
        "positive semi-definite",
    );
}

#[test]
fn inertia_violating_the_triangle_inequality() {
    let tensor = r#"ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="5""#;
    expect_inertia_error(&link_with_inertial("1", tensor), "heavy", "triangle");
}

#[test]
fn nan_inertia_entry() {
    let tensor = r#"ixx="1" ixy="0" ixz="0" iyy="NaN" iyz="0" izz="1""#;
    expect_inertia_error(&link_with_inertial("1", tensor), "heavy", "finite");
}

#[test]
fn unreadable_xml() {
    let msg = expect_urdf_error(
        "<robot name=\"r\">\n  <link name=\"a\">\n</robot>",
        &["unreadable XML", "line 3"],
    );
    assert!(msg.contains("link") || msg.contains("robot"), "{msg}");
}

#[test]
fn truncated_document() {
    expect_urdf_error(
        "<robot name=\"r\"><link name=\"a\"/>",
        &["unreadable XML", "<robot>"],
    );
}

#[test]
fn empty_document() {
    expect_urdf_error("", &["no <robot>"]);
}

#[test]
fn not_a_robot() {
    expect_urdf_error("<sdf version=\"1.6\"/>", &["<sdf>", "<robot>"]);
}

#[test]
fn bad_number_names_the_joint() {
    expect_urdf_error(
        &two_links_joint("revolute", r#"<origin xyz="1 2"/>"#),
        &["joint 'j_bad'", "expected 3"],
    );
}

#[test]
fn bad_mass_literal_names_the_link() {
    expect_urdf_error(
        &link_with_inertial("heavy-ish", UNIT_TENSOR),
        &["link 'heavy'", "float"],
    );
}

#[test]
fn non_finite_origin() {
    expect_urdf_error(
        &two_links_joint("fixed", r#"<origin xyz="0 0 inf"/>"#),
        &["joint 'j_bad'", "not finite"],
    );
}

#[test]
fn zero_axis() {
    let e = import(&two_links_joint(
        "revolute",
        &format!(r#"<axis xyz="0 0 0"/>{LIMIT}"#),
    ))
    .unwrap_err();
    assert!(matches!(e, Error::InvalidModel { .. }), "{e:?}");
    assert!(e.to_string().contains("joint 'j_bad'"), "{e}");
}

#[test]
fn inverted_limits() {
    let e = import(&two_links_joint(
        "revolute",
        r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#,
    ))
    .unwrap_err();
    assert!(e.to_string().contains("j_bad"), "{e}");
}

#[test]
fn negative_velocity_limit() {
    let e = import(&two_links_joint(
        "revolute",
        r#"<limit lower="-1" upper="1" effort="1" velocity="-1"/>"#,
    ))
    .unwrap_err();
    assert!(
        matches!(e, Error::InvalidParameter { ref name, .. } if name == "j_bad.limits.velocity")
    );
}

#[test]
fn duplicate_link_names() {
    expect_urdf_error(
        r#"<robot name="r"><link name="twin"/><link name="twin"/></robot>"#,
        &["two links", "'twin'"],
    );
}

#[test]
fn duplicate_joint_names() {
    expect_urdf_error(
        r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
          <joint name="same" type="fixed"><parent link="a"/><child link="b"/></joint>
          <joint name="same" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#,
        &["two joints", "'same'"],
    );
}

#[test]
fn no_links() {
    expect_urdf_error(r#"<robot name="empty"/>"#, &["no <link>"]);
}

#[test]
fn unknown_root_link_option() {
    let opts = UrdfOptions {
        root_link: Some("nowhere".into()),
        ..UrdfOptions::default()
    };
    let e = urdf::from_str(r#"<robot name="r"><link name="a"/></robot>"#, &opts).unwrap_err();
    assert_eq!(
        e,
        Error::UnknownName {
            kind: "link",
            name: "nowhere".into()
        }
    );
}

#[test]
fn missing_file() {
    let e = urdf::from_file("/nonexistent/dir/robot.urdf", &UrdfOptions::default()).unwrap_err();
    assert!(matches!(e, Error::Urdf { .. }));
    assert!(e.to_string().contains("/nonexistent/dir/robot.urdf"), "{e}");
}
