//! The joint-trajectory CSV reader of `bipedyn torques` (`bipedyn::io::read_trajectory`, plain and named
//! layouts): any bytes give `Ok` or a typed error, never a panic; what it accepts is consistent and goes on
//! through the spline and the torque computation without a panic.
#![no_main]

use bipedyn::io::{read_trajectory, AngleUnit, JOINTS};
use bipedyn::model::biped11;
use bipedyn::{torque_profile, Data, JointTrajectory};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for unit in [AngleUnit::Radian, AngleUnit::Degree] {
        let Ok(t) = read_trajectory(data, unit) else {
            continue;
        };
        assert!(!t.is_empty(), "Ok with no sample");
        assert_eq!(t.q.len(), JOINTS * t.len(), "angles per sample");
        assert!(t.time.iter().chain(&t.q).all(|x| x.is_finite()), "a non-finite number accepted");
        if let Some(s) = &t.support {
            assert_eq!(s.len(), t.len(), "one support per sample");
        }
        // Bounded work: the spline and RNEA per sample.
        if t.len() > 512 {
            continue;
        }
        let model = biped11::biped11();
        if let Ok(traj) = JointTrajectory::from_positions(&model, t.time, t.q) {
            let mut d = Data::new(&model);
            let _ = torque_profile(&model, &mut d, &traj);
        }
    }
});
