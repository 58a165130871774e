//! End-to-end tests of `bipedyn torques`.
#![cfg(feature = "cli")]

use std::process::Command;

use bipedyn::model::biped11;
use bipedyn::{torque_profile, Data, JointTrajectory};

fn bipedyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bipedyn"))
        .args(args)
        .output()
        .expect("run bipedyn")
}

/// A leg-swinging motion, angles in degrees; returns (file content, time, q in radians).
fn motion(n: usize, freq: f64, amp_deg: f64) -> (String, Vec<f64>, Vec<f64>) {
    let mut text = String::from("time,q1,q2,q3,q4,q5,q6,q7,q8,q9,q10,q11\n");
    let (mut t, mut q) = (Vec::new(), Vec::new());
    for k in 0..n {
        let ts = k as f64 * 0.01;
        let ph = 2.0 * std::f64::consts::PI * freq * ts;
        let hip = -amp_deg * ph.sin();
        let knee = 1.5 * amp_deg * (1.0 - ph.cos());
        let row = [
            ts,
            2.0,
            1.0,
            hip,
            knee,
            -0.5 * hip,
            -1.0,
            -1.0,
            -hip,
            knee,
            0.5 * hip,
            1.0,
        ];
        text.push_str(
            &row.iter()
                .map(|x| format!("{x:.12}"))
                .collect::<Vec<_>>()
                .join(","),
        );
        text.push('\n');
        t.push(ts);
        q.extend(row[1..].iter().map(|d| d.to_radians()));
    }
    (text, t, q)
}

fn tmp(name: &str, content: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("bipedyn-cli-torques-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

#[test]
fn torques_csv_matches_the_library() {
    let (text, t, q) = motion(150, 1.0, 20.0);
    let input = tmp("walk.csv", &text);
    let output = input.with_file_name("tau.csv");
    let out = bipedyn(&[
        "torques",
        "--input",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "--output",
        output.to_str().unwrap(),
        "-o",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains("left_knee") && summary.contains("within"),
        "{summary}"
    );
    let model = biped11::biped11();
    let traj = JointTrajectory::from_positions(&model, t, q).unwrap();
    let mut data = Data::new(&model);
    let prof = torque_profile(&model, &mut data, &traj).unwrap();
    let csv = std::fs::read_to_string(&output).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 23);
    assert_eq!(header[4], "tau_left_knee [N·m]");
    assert_eq!(header[0], "time [s]");
    assert_eq!(header[12], "power_waist [W]");
    for (s, line) in lines.enumerate() {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        for k in 0..11 {
            let e = prof.torque_at(s)[k];
            assert!((v[1 + k] - e).abs() <= 1e-8 * e.abs().max(1.0));
            let p = prof.power_at(s)[k];
            assert!((v[12 + k] - p).abs() <= 1e-8 * p.abs().max(1.0));
        }
    }
}

#[test]
fn single_support_and_limit_violations() {
    // The servo robot swinging its legs fast: speed limits (5.2 rad/s) are exceeded.
    let (text, _, _) = motion(120, 3.0, 40.0);
    let input = tmp("fast.csv", &text);
    let out = bipedyn(&[
        "torques",
        "-i",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "--preset",
        "servo",
        "--support",
        "left",
        "--fail-on-limits",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The table on standard output: units in the header, speeds in the unit of the input.
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.contains("EXCEEDED") && summary.contains("speed"),
        "{summary}"
    );
    assert!(summary.contains("left sole on the ground"), "{summary}");
    assert!(
        summary.contains("|q̇| max [deg/s]") && summary.contains("|τ| max [N·m]"),
        "{summary}"
    );
    assert!(
        summary.contains("deg/s > limit 297.9"),
        "5.2 rad/s in deg/s: {summary}"
    );
    // CSV on standard output with --format csv; the outputs are written before the exit status 2.
    let out = bipedyn(&[
        "torques",
        "-i",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "--preset",
        "servo",
        "--support",
        "left",
        "--fail-on-limits",
        "--format",
        "csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let csv = String::from_utf8_lossy(&out.stdout);
    assert_eq!(csv.lines().count(), 121);
    // JSON names the limit kind in words, not as a Rust enum.
    let out = bipedyn(&[
        "torques",
        "-i",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "--preset",
        "servo",
        "--support",
        "left",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "no --fail-on-limits: exit 0");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let kinds: Vec<&str> = v["limit_violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["kind"].as_str().unwrap())
        .collect();
    assert!(kinds.contains(&"speed"), "{kinds:?}");
    assert!(
        kinds.iter().all(|k| ["speed", "torque"].contains(k)),
        "{kinds:?}"
    );
    assert_eq!(v["within_limits"], false);
}

#[test]
fn bad_input_is_reported() {
    let input = tmp("bad.csv", "0,1,2,3\n");
    let out = bipedyn(&["torques", "-i", input.to_str().unwrap(), "--unit", "rad"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected 12 columns"));
    let input = tmp("nan.csv", "0,1,2,3,4,5,6,7,8,9,10,x\n");
    let out = bipedyn(&["torques", "-i", input.to_str().unwrap(), "--unit", "rad"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a number"));
    let (text, _, _) = motion(3, 1.0, 10.0);
    let input = tmp("short.csv", &text);
    let out = bipedyn(&["torques", "-i", input.to_str().unwrap(), "--unit", "deg"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least 4 samples"));
    let input = tmp("inf.csv", "0,1,2,3,4,5,6,7,8,9,10,inf\n");
    let out = bipedyn(&["torques", "-i", input.to_str().unwrap(), "--unit", "rad"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("column 12 (right_ankle_roll): inf is not finite"),
        "{err}"
    );
}

#[test]
fn torques_never_overwrites_its_input() {
    let (text, _, _) = motion(20, 1.0, 10.0);
    let input = tmp("w.csv", &text);
    let out = bipedyn(&[
        "torques",
        "-i",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "-o",
        input.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("also the input"));
    assert_eq!(
        std::fs::read_to_string(&input).unwrap(),
        text,
        "the input is untouched"
    );
    // Through a hard link too.
    let link = input.with_file_name("w-link.csv");
    let _ = std::fs::remove_file(&link);
    std::fs::hard_link(&input, &link).unwrap();
    let out = bipedyn(&[
        "torques",
        "-i",
        input.to_str().unwrap(),
        "--unit",
        "deg",
        "-o",
        link.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&input).unwrap(), text);
}

#[test]
fn torques_reads_the_gait_csv() {
    let dir = std::env::temp_dir().join(format!("bipedyn-cli-torques-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gait = dir.join("gait.csv");
    let out = bipedyn(&["gait", "--steps", "1", "-o", gait.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(&gait).unwrap().lines().count() - 1;
    let out = bipedyn(&[
        "torques",
        "-i",
        gait.to_str().unwrap(),
        "--unit",
        "rad",
        "--format",
        "csv",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).lines().count() - 1,
        rows
    );
    // The gait CSV says its angles are in rad.
    let out = bipedyn(&["torques", "-i", gait.to_str().unwrap(), "--unit", "deg"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("is in rad"));
    std::fs::remove_dir_all(&dir).ok();
}
