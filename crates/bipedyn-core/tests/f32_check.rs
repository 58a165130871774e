//! The single-precision check (feature `f32`, issue 12 item 5): the default walks of the human-scale biped and
//! of the servo robot planned in `f32` agree with the same walks planned in `f64`.
//!
//! One build has one precision, so the check takes two runs of this test binary (`make f32` does both, in
//! this order): the `f64` build plans the walks and writes them, bit for bit (hexadecimal), to the file named
//! by the environment variable `BIPEDYN_F32_REFERENCE`; the `f32` build plans the same walks and compares
//! them with that file. Without the variable the `f64` build only plans the walks (a plain `cargo test`),
//! and the `f32` build fails: it has nothing to compare with.
//!
//! Tolerances (the measured worst cases, printed by the `f32` run, are in the README's "Single precision"
//! paragraph; measured worst cases human / servo robot in brackets): joint angles 1e-4 rad along the whole
//! walk (1.8e-5, 7e-6); joint velocities 1e-3 of the walk's largest (1.6e-4, 1.1e-4); feedforward torques 3 % of
//! the walk's largest torque (1.7 %, 0.45 %: the torques come from the second derivatives of the angles, which
//! amplify the `f32` round-off of the angles and of the CoM correction by about 4/Δt²); CoM 2e-5 m (6.9e-6,
//! 5.9e-7); the full model's ZMP 6 mm (3.1 mm, 0.27 mm; from those torques).

use std::fmt::Write as _;

use bipedyn_core::gait::dynamics::plan;
use bipedyn_core::gait::plan::{Support, WalkParams};
use bipedyn_core::math::widen;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::Real;

/// Environment variable naming the reference file.
const REFERENCE: &str = "BIPEDYN_F32_REFERENCE";

/// The walks of the check: name and parameters.
fn presets() -> [(&'static str, Biped11Params); 2] {
    [
        ("human", Biped11Params::default()),
        ("servo_robot", Biped11Params::servo_robot()),
    ]
}

/// The series compared, in this order, each with its tolerance: (name, relative to the series' largest
/// |value| (true) or absolute (false), tolerance).
const SERIES: [(&str, bool, f64); 6] = [
    // Checked apart (see `support_switches`); 0 here stands for "identical away from the switches".
    ("support", false, 0.0),
    ("q", false, 1e-4),
    ("qd", true, 1e-3),
    ("torque", true, 3e-2),
    ("com", false, 2e-5),
    ("zmp", false, 6e-3),
];

/// One walk: per series, per sample, the values widened to `f64`.
type Walk = Vec<Vec<Vec<f64>>>;

fn wide(x: &[Real]) -> Vec<f64> {
    x.iter().copied().map(widen).collect()
}

fn planned(biped: &Biped11Params) -> Walk {
    let params = WalkParams::for_biped(biped);
    let walk = plan(biped, &params).expect("the default walk plans");
    let support = |s: &Support| {
        vec![match s {
            Support::Double => 0.0,
            Support::Left => 1.0,
            Support::Right => 2.0,
        }]
    };
    vec![
        walk.plan.task.support.iter().map(support).collect(),
        walk.plan.q.iter().map(|x| wide(x)).collect(),
        walk.plan.qd.iter().map(|x| wide(x)).collect(),
        walk.dynamics.torque.iter().map(|x| wide(x)).collect(),
        walk.plan.com.iter().map(|x| wide(x)).collect(),
        walk.dynamics.zmp.iter().map(|x| wide(x)).collect(),
    ]
}

/// The reference file: a line `preset series sample v0 v1 …` per sample, values as the hexadecimal bits of
/// the `f64`.
#[cfg_attr(feature = "f32", allow(dead_code))]
fn write_reference(walks: &[(&str, Walk)]) -> String {
    let mut out = String::new();
    for (name, walk) in walks {
        for ((series, _, _), samples) in SERIES.iter().zip(walk) {
            for (k, v) in samples.iter().enumerate() {
                write!(out, "{name} {series} {k}").unwrap();
                for x in v {
                    write!(out, " {:016x}", x.to_bits()).unwrap();
                }
                out.push('\n');
            }
        }
    }
    out
}

/// The walk `name` of a reference file.
#[cfg_attr(not(feature = "f32"), allow(dead_code))]
fn read_reference(text: &str, name: &str) -> Walk {
    let mut walk: Walk = vec![Vec::new(); SERIES.len()];
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() != Some(name) {
            continue;
        }
        let series = words.next().expect("a series name");
        let s = SERIES
            .iter()
            .position(|(n, _, _)| *n == series)
            .unwrap_or_else(|| panic!("unknown series {series}"));
        let k: usize = words.next().expect("a sample index").parse().unwrap();
        assert_eq!(k, walk[s].len(), "samples in order");
        walk[s].push(
            words
                .map(|w| f64::from_bits(u64::from_str_radix(w, 16).expect("hexadecimal bits")))
                .collect(),
        );
    }
    walk
}

/// The samples whose support differs between `actual` and `expected` and where that difference is
/// not only a switch of support moved by one sample (the sample is next to a switch in the reference and
/// has the support of its neighbour there), and the number of the latter (5 samples for the servo robot's
/// default walk, none for the human's: the servo robot's phase boundaries fall on sample times).
/// A sample on a switch of support (a phase boundary at a sample time, in exact arithmetic) is classified by
/// the round-off of its phase, which differs between the precisions.
#[cfg_attr(not(feature = "f32"), allow(dead_code))]
fn support_switches(actual: &[Vec<f64>], expected: &[Vec<f64>]) -> (Vec<usize>, usize) {
    let (mut wrong, mut moved) = (Vec::new(), 0);
    for k in 0..expected.len() {
        if actual[k] == expected[k] {
            continue;
        }
        let neighbour = |j: Option<usize>| j.and_then(|j| expected.get(j)) == Some(&actual[k]);
        if neighbour(k.checked_sub(1)) || neighbour(Some(k + 1)) {
            moved += 1;
        } else {
            wrong.push(k);
        }
    }
    (wrong, moved)
}

/// The largest deviation of `actual` from `expected` per series (absolute, or relative to the largest
/// |expected| of the series), and where it is (sample, entry).
#[cfg_attr(not(feature = "f32"), allow(dead_code))]
fn deviations(actual: &Walk, expected: &Walk) -> Vec<(f64, usize, usize)> {
    let mut out = Vec::new();
    for (s, (_, relative, _)) in SERIES.iter().enumerate() {
        assert_eq!(
            actual[s].len(),
            expected[s].len(),
            "samples of {}",
            SERIES[s].0
        );
        let scale = if *relative {
            expected[s]
                .iter()
                .flatten()
                .fold(0.0f64, |m, v| m.max(v.abs()))
        } else {
            1.0
        };
        let mut worst = (0.0f64, 0, 0);
        for (k, (a, e)) in actual[s].iter().zip(&expected[s]).enumerate() {
            assert_eq!(a.len(), e.len());
            for (j, (a, e)) in a.iter().zip(e).enumerate() {
                let d = (a - e).abs() / scale;
                // NaN counts as the worst.
                if d.is_nan() || d > worst.0 {
                    worst = (d, k, j);
                }
            }
        }
        out.push(worst);
    }
    out
}

#[cfg(not(feature = "f32"))]
#[test]
fn the_f64_build_writes_the_reference() {
    let walks: Vec<(&str, Walk)> = presets()
        .iter()
        .map(|(name, biped)| (*name, planned(biped)))
        .collect();
    // The file round-trips exactly.
    let text = write_reference(&walks);
    for (name, walk) in &walks {
        assert_eq!(&read_reference(&text, name), walk);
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
    let mut failures = Vec::new();
    for (name, biped) in presets() {
        let expected = read_reference(&text, name);
        let mut actual = planned(&biped);
        let (wrong, moved) = support_switches(&actual[0], &expected[0]);
        eprintln!("{name} support: {moved} samples on a switch of support classified differently");
        if !wrong.is_empty() {
            failures.push(format!(
                "{name} support: differs at samples {wrong:?}; {moved} moved switches"
            ));
        }
        actual[0].clone_from(&expected[0]);
        for ((series, relative, tol), (d, k, j)) in
            SERIES.iter().zip(deviations(&actual, &expected))
        {
            let kind = if *relative {
                "of the largest"
            } else {
                "absolute"
            };
            eprintln!("{name} {series}: worst deviation {d:.3e} ({kind}; sample {k}, entry {j}; tolerance {tol:e})");
            if d.is_nan() || d > *tol {
                failures.push(format!(
                    "{name} {series}: {d:e} > {tol:e} at sample {k}, entry {j}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
