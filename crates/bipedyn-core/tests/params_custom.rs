//! Changed parameter sets (issue 10 item 5): symmetric legs unless asked, their own name.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::algorithm::kinematics::frame_placement;
use bipedyn_core::model::biped11::{Biped11Params, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::{Data, Error};

fn sole_heights(p: &Biped11Params) -> (f64, f64) {
    let m = p.build().unwrap();
    let mut d = Data::new(&m);
    let q = vec![0.0; m.nq()];
    let mut z = |name| {
        frame_placement(&m, &mut d, &q, m.frame_id(name).unwrap())
            .unwrap()
            .translation
            .z
    };
    let l = z(LEFT_SOLE);
    (l, z(RIGHT_SOLE))
}

#[test]
fn a_longer_thigh_makes_both_legs_longer_and_renames_the_robot() {
    let human = Biped11Params::default();
    let p = human.with_lengths(&[("l4", 0.45)]).unwrap();
    assert_eq!((p.l4, p.l9), (0.45, 0.45));
    assert_eq!((p.l5, p.l10), (human.l5, human.l10));
    let (l, r) = sole_heights(&p);
    assert!((l - r).abs() < 1e-12, "soles at {l} and {r}");
    let (l0, _) = sole_heights(&human);
    assert!((l0 - l - (0.45 - human.l4)).abs() < 1e-12);
    assert_eq!(p.name, "biped11-human-1.75m-70kg-custom");
    assert_eq!(p.build().unwrap().name(), "biped11-human-1.75m-70kg-custom");
    // Hip offset and shank follow too; an explicit right-leg value builds the asymmetric robot asked for.
    let q = human.with_lengths(&[("l2", 0.1), ("l5", 0.5)]).unwrap();
    assert_eq!((q.l7, q.l10), (0.1, 0.5));
    let a = human.with_lengths(&[("l4", 0.45), ("l9", 0.44)]).unwrap();
    assert_eq!((a.l4, a.l9), (0.45, 0.44));
    let (l, r) = sole_heights(&a);
    assert!((l - r - (-0.01)).abs() < 1e-12, "{l} {r}");
    // Changing it again keeps one suffix; no change keeps the preset's name; an explicit name is kept.
    assert_eq!(p.with_lengths(&[("foot_width", 0.1)]).unwrap().name, p.name);
    assert_eq!(
        human.with_lengths(&[("l4", human.l4)]).unwrap().name,
        human.name
    );
    let mut named = human.clone();
    named.l4 = 0.45;
    named.name = String::from("long-thighs");
    let named = named.derived_from(&human, &["l4", "name"]).unwrap();
    assert_eq!((named.name.as_str(), named.l9), ("long-thighs", 0.45));
    // Bad input: typed errors naming the value.
    assert!(matches!(
        human.with_lengths(&[("thigh", 0.45)]),
        Err(Error::UnknownName { .. })
    ));
    match human.with_lengths(&[("l4", -0.45)]) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "Biped11Params.l4"),
        other => panic!("{other:?}"),
    }
}
