//! `bipedyn torques` on the gait CSV of `bipedyn gait` (issue 10 items 1 and 7): the support of each sample
//! from its `support` column.
#![cfg(feature = "cli")]

use std::process::Command;

fn bipedyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bipedyn"))
        .args(args)
        .output()
        .expect("run bipedyn")
}

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    // Column names without their units (`tau_waist [N·m]` -> `tau_waist`).
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.split(" [").next().unwrap_or(h).to_string())
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn torques_of_the_gait_csv_follow_its_support_column() {
    let dir = std::env::temp_dir().join(format!("bipedyn-cli-torques-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gait = dir.join("gait.csv");
    let o = bipedyn(&["gait", "--steps", "2", "-o", gait.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("torques.csv");
    let o = bipedyn(&[
        "torques",
        "-i",
        gait.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-o",
        "-",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("support per sample"));
    let (gh, grows) = read_csv(&gait);
    let (th, trows) = read_csv(&out);
    assert_eq!(grows.len(), trows.len());
    let support_col = gh.iter().position(|h| h == "support").unwrap();
    let supports: std::collections::BTreeSet<&str> =
        grows.iter().map(|r| r[support_col].as_str()).collect();
    assert_eq!(supports.len(), 3, "{supports:?}");
    // The planner's torques (its own floating-torso dynamics, written in gait.csv) against the torques the
    // CLI computes from the angles alone with the per-sample support: the same to the accuracy of the
    // spline derivatives of the angles, while the torso-fixed torques are off by the robot's weight.
    let (mut worst, mut close) = (0.0f64, 0usize);
    for (g, t) in grows.iter().zip(&trows) {
        let mut d = 0.0f64;
        for name in bipedyn::model::biped11::JOINT_NAMES {
            let col = format!("tau_{name}");
            let a: f64 = g[gh.iter().position(|h| *h == col).unwrap()]
                .parse()
                .unwrap();
            let b: f64 = t[th.iter().position(|h| *h == col).unwrap()]
                .parse()
                .unwrap();
            d = d.max((a - b).abs());
        }
        worst = worst.max(d);
        close += usize::from(d < 0.05);
    }
    assert!(worst < 2.0, "largest difference {worst} N·m");
    assert!(
        close * 100 >= 95 * grows.len(),
        "{close} of {} samples within 0.05 N·m",
        grows.len()
    );
    // --support with the gait CSV is a contradiction; so is --unit deg.
    for extra in [["--support", "left"], ["--unit", "deg"]] {
        let o = bipedyn(&["torques", "-i", gait.to_str().unwrap(), extra[0], extra[1]]);
        assert!(!o.status.success());
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(extra[0]),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    // A malformed header is the file's fault, not --unit's.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "garbage\n").unwrap();
    let o = bipedyn(&["torques", "-i", bad.to_str().unwrap(), "--unit", "deg"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && !err.contains("--unit"), "{err}");
    // A plain CSV still needs --unit.
    let plain = dir.join("plain.csv");
    let mut text = String::new();
    for k in 0..5 {
        text.push_str(&format!(
            "{},0,0,-20,40,-20,0,0,-20,40,-20,0\n",
            0.1 * k as f64
        ));
    }
    std::fs::write(&plain, text).unwrap();
    let o = bipedyn(&["torques", "-i", plain.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("--unit"));
    let o = bipedyn(&[
        "torques",
        "-i",
        plain.to_str().unwrap(),
        "--unit",
        "deg",
        "--support",
        "double",
        "--format",
        "csv",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = String::from_utf8_lossy(&o.stdout);
    let row: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // Both soles share the weight: each knee carries about half the body (a bent knee, negative torque).
    assert!(row[4] < -20.0 && (row[4] - row[9]).abs() < 1e-6, "{row:?}");
    std::fs::remove_dir_all(&dir).ok();
}
