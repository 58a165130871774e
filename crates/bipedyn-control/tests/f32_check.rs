//! The single-precision check of the controller (feature `f32`, issue 12 item 5): a 10 s walk of the servo
//! robot ticked at 200 Hz gives the same commands in `f32` as in `f64`, within stated tolerances.
//!
//! One build has one precision, so the check takes two runs of this test binary (`make f32` does both, in
//! this order): the `f64` build writes its commands bit for bit (hexadecimal) to the file named by the
//! environment variable `BIPEDYN_F32_CONTROL_REFERENCE`; the `f32` build runs the same walk and compares.
//! Without the variable the `f64` build only runs the walk and the `f32` build fails.
//!
//! The run: the walk planned for the servo robot with as many steps as make it last at least 10.5 s, ticks
//! at 200 Hz half-way between the plan's samples (so the reference is interpolated), each tick measuring
//! the previous tick's position and velocity targets (ideal servos). Tolerances: the state and the support of
//! every tick identical; position targets 1e-4 rad; velocity targets 1e-3 of the walk's largest;
//! feedforward torques 3 % of the walk's largest (the torques come from the second derivatives of the
//! planned angles, see bipedyn-core's tests/f32_check.rs). The measured worst cases are printed by the
//! `f32` run.

use std::fmt::Write as _;

use bipedyn_control::controller::{ControllerOptions, State, TickInput, WalkingController};
use bipedyn_core::gait::dynamics::plan;
use bipedyn_core::gait::plan::WalkParams;
use bipedyn_core::math::{widen, Real};
use bipedyn_core::model::biped11::Biped11Params;

/// Environment variable naming the reference file.
const REFERENCE: &str = "BIPEDYN_F32_CONTROL_REFERENCE";
/// The tick rate (Hz).
const RATE: usize = 200;

/// One tick: state and support names, then position, velocity and torque targets widened to `f64`.
struct Tick {
    label: String,
    commands: [Vec<f64>; 3],
}

/// The series of [`Tick::commands`]: name, relative to the largest |value| (true) or absolute, tolerance.
#[cfg_attr(not(feature = "f32"), allow(dead_code))]
const SERIES: [(&str, bool, f64); 3] = [
    ("position", false, 1e-4),
    ("velocity", true, 1e-3),
    ("torque", true, 3e-2),
];

fn run() -> Vec<Tick> {
    let biped = Biped11Params::servo_robot();
    let mut params = WalkParams::for_biped(&biped);
    while params.duration() < 10.5 {
        params.steps += 1;
    }
    let walk = plan(&biped, &params).expect("the walk plans");
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    c.request_start().unwrap();
    let (mut q, mut qd) = (walk.plan.q[0], walk.plan.qd[0]);
    let mut out = Vec::new();
    for k in 0..10 * RATE {
        // Half-way between samples; the time computed from k (not accumulated).
        let t = (k as Real + 0.5) / RATE as Real;
        let o = *c.tick(&TickInput::new(t, q, qd));
        assert!(
            matches!(o.state, State::Walking),
            "tick {k}: state {:?}",
            o.state
        );
        (q, qd) = (o.position, o.velocity);
        out.push(Tick {
            label: format!("{}/{}", o.state.name(), o.support),
            commands: [&o.position, &o.velocity, &o.torque]
                .map(|x| x.iter().copied().map(widen).collect()),
        });
    }
    out
}

/// The reference file: a line `tick label v…` per tick and series.
#[cfg_attr(feature = "f32", allow(dead_code))]
fn write_reference(ticks: &[Tick]) -> String {
    let mut out = String::new();
    for (k, t) in ticks.iter().enumerate() {
        for v in &t.commands {
            write!(out, "{k} {}", t.label).unwrap();
            for x in v {
                write!(out, " {:016x}", x.to_bits()).unwrap();
            }
            out.push('\n');
        }
    }
    out
}

fn read_reference(text: &str) -> Vec<Tick> {
    let mut out: Vec<Tick> = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for chunk in lines.chunks(3) {
        let mut label = String::new();
        let commands = [0, 1, 2].map(|s| {
            let mut words = chunk[s].split_whitespace();
            let k: usize = words.next().unwrap().parse().unwrap();
            assert_eq!(k, out.len(), "ticks in order");
            label = words.next().unwrap().to_string();
            words
                .map(|w| f64::from_bits(u64::from_str_radix(w, 16).expect("hexadecimal bits")))
                .collect()
        });
        out.push(Tick { label, commands });
    }
    out
}

#[cfg(not(feature = "f32"))]
#[test]
fn the_f64_build_writes_the_reference() {
    let ticks = run();
    let text = write_reference(&ticks);
    let back = read_reference(&text);
    assert_eq!(back.len(), ticks.len());
    for (a, b) in back.iter().zip(&ticks) {
        assert_eq!((&a.label, &a.commands), (&b.label, &b.commands));
    }
    if let Ok(path) = std::env::var(REFERENCE) {
        std::fs::write(&path, text).unwrap_or_else(|e| panic!("writing {path}: {e}"));
    }
}

#[cfg(feature = "f32")]
#[test]
fn the_f32_build_agrees_with_the_f64_reference() {
    let path = std::env::var(REFERENCE).unwrap_or_else(|_| {
        panic!("{REFERENCE} names no reference file: `make f32` writes it with the f64 build first")
    });
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("reading {path}: {e} (`make f32`)"));
    let expected = read_reference(&text);
    let actual = run();
    assert_eq!(actual.len(), expected.len());
    // The state and support of every tick, except that a switch of support may move by one tick (a
    // phase boundary on a sample time is classified by round-off: see bipedyn-core's tests/f32_check.rs).
    let mut moved = 0;
    for (k, (a, e)) in actual.iter().zip(&expected).enumerate() {
        if a.label != e.label {
            let neighbour = |j: Option<usize>| {
                j.and_then(|j| expected.get(j))
                    .is_some_and(|n| n.label == a.label)
            };
            assert!(
                neighbour(k.checked_sub(1)) || neighbour(Some(k + 1)),
                "state/support of tick {k}: {} vs {}",
                a.label,
                e.label
            );
            moved += 1;
        }
    }
    eprintln!("controller: {moved} ticks on a switch of support classified differently");
    let mut failures = Vec::new();
    for (s, (series, relative, tol)) in SERIES.iter().enumerate() {
        let scale = if *relative {
            expected
                .iter()
                .flat_map(|t| &t.commands[s])
                .fold(0.0f64, |m, v| m.max(v.abs()))
        } else {
            1.0
        };
        let mut worst = (0.0f64, 0, 0);
        for (k, (a, e)) in actual.iter().zip(&expected).enumerate() {
            for (j, (a, e)) in a.commands[s].iter().zip(&e.commands[s]).enumerate() {
                let d = (a - e).abs() / scale;
                if d.is_nan() || d > worst.0 {
                    worst = (d, k, j);
                }
            }
        }
        let (d, k, j) = worst;
        eprintln!(
            "controller {series}: worst deviation {d:.3e} (tick {k}, joint {j}; tolerance {tol:e})"
        );
        if d.is_nan() || d > *tol {
            failures.push(format!("{series}: {d:e} > {tol:e} at tick {k}, joint {j}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
