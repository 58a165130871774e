//! `bipedyn gait --fail-on-limits` and the servo preset's default walk (issue 10 item 4).
#![cfg(feature = "cli")]

use std::process::Command;

fn bipedyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bipedyn"))
        .args(args)
        .output()
        .expect("run bipedyn")
}

#[test]
fn servo_default_walk_passes_and_a_too_fast_walk_exits_2() {
    let dir = std::env::temp_dir().join(format!("bipedyn-cli-gait-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ok = bipedyn(&[
        "gait",
        "--preset",
        "servo",
        "--steps",
        "4",
        "--fail-on-limits",
    ]);
    let text = String::from_utf8_lossy(&ok.stdout);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(
        !text.contains("EXCEEDED") && text.contains("within their torque and speed limits"),
        "{text}"
    );
    // The generic scaling the preset used before: 0.39 s steps, pelvis at 92 % of the leg.
    let walk = dir.join("fast.toml");
    std::fs::write(
        &walk,
        "step_period = 0.3897114317029974\npelvis_height = 0.168\n",
    )
    .unwrap();
    let w = walk.to_str().unwrap();
    let args = ["gait", "--preset", "servo", "--steps", "4", "--walk", w];
    let plain = bipedyn(&args);
    assert_eq!(plain.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&plain.stdout).contains("EXCEEDED: left_knee speed"));
    // The outputs are written before the exit status says the limits were exceeded.
    let gait_csv = dir.join("gait.csv");
    let mut strict = args.to_vec();
    strict.extend(["--fail-on-limits", "-o", gait_csv.to_str().unwrap()]);
    let fail = bipedyn(&strict);
    assert_eq!(
        fail.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&fail.stderr)
    );
    assert!(gait_csv.exists());
    std::fs::remove_dir_all(&dir).ok();
}
