//! End-to-end tests of `bipedyn export-urdf`: the written URDF imports back to the same biped.
#![cfg(feature = "cli")]

use std::process::Command;

use bipedyn::model::biped11::{self, Biped11Params, JOINT_NAMES, LEFT_SOLE, RIGHT_SOLE};
use bipedyn::urdf::{self, UrdfOptions};
use bipedyn::{forward_kinematics, Data, Model};

fn bipedyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bipedyn"))
        .args(args)
        .output()
        .expect("run bipedyn")
}

/// Same joints, masses and sole poses (at a few configurations inside the limits) to 1e-12.
fn assert_same_biped(a: &Model, b: &Model) {
    let names: Vec<&str> = b.joints()[1..].iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, JOINT_NAMES);
    assert!((a.total_mass() - b.total_mass()).abs() < 1e-12);
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    for s in [0.0, 0.3, -0.6, 0.9] {
        let q: Vec<f64> = (0..11)
            .map(|i| {
                let (lo, hi) = (a.lower_limits()[i], a.upper_limits()[i]);
                lo + (hi - lo) * (0.5 + 0.5 * (s * (i as f64 + 1.0)).sin())
            })
            .collect();
        forward_kinematics(a, &mut da, &q).unwrap();
        forward_kinematics(b, &mut db, &q).unwrap();
        for f in [LEFT_SOLE, RIGHT_SOLE] {
            let pa = da.frame_placements[a.frame_id(f).unwrap()];
            let pb = db.frame_placements[b.frame_id(f).unwrap()];
            assert!(pa.max_abs_diff(&pb) < 1e-12, "{f}");
        }
    }
}

#[test]
fn export_urdf_to_file_imports_back_to_biped11() {
    let path = std::env::temp_dir().join(format!("bipedyn_cli_{}.urdf", std::process::id()));
    let p = path.to_str().unwrap();
    let out = bipedyn(&["export-urdf", "-o", p]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let imported = urdf::from_file(&path, &UrdfOptions::default());
    let _ = std::fs::remove_file(&path);
    assert_same_biped(&biped11::biped11(), &imported.unwrap());
}

#[test]
fn export_urdf_presets_to_stdout() {
    let out = bipedyn(&["export-urdf", "--preset", "servo"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let xml = String::from_utf8(out.stdout).unwrap();
    let m = urdf::from_str(&xml, &UrdfOptions::default()).unwrap();
    assert_same_biped(&Biped11Params::servo_robot().build().unwrap(), &m);

    let out = bipedyn(&["export-urdf", "--height", "1.6", "--mass", "52"]);
    assert!(out.status.success());
    let m = urdf::from_str(
        &String::from_utf8(out.stdout).unwrap(),
        &UrdfOptions::default(),
    )
    .unwrap();
    assert_same_biped(&Biped11Params::human(1.6, 52.0).build().unwrap(), &m);
}

#[test]
fn export_urdf_reports_bad_input() {
    let out = bipedyn(&["export-urdf", "--mass", "-3"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("mass"));
    let out = bipedyn(&["export-urdf", "-o", "/nonexistent/dir/x.urdf"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/dir/x.urdf"));
}
