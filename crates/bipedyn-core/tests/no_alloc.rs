//! After `Data::new`, the algorithms allocate nothing: a counting global allocator proves it.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

mod common;

use bipedyn_core::math::Vector3;
use bipedyn_core::model::biped11::{self, LEFT_SOLE};
use bipedyn_core::{
    center_of_mass, com_jacobian, forward_kinematics, frame_jacobian, frame_jacobian_dot_times_v,
    frame_placement, point_jacobian, Data, ReferenceFrame,
};

#[global_allocator]
static ALLOC: bipedyn_core::testing::CountingAllocator = bipedyn_core::testing::CountingAllocator;

use bipedyn_core::testing::count_allocations as allocations;

#[test]
fn the_counter_counts() {
    let (n, v) = allocations(|| vec![1.0f64; 100]);
    assert_eq!(n, 1);
    assert_eq!(v.len(), 100);
}

#[test]
fn kinematics_allocate_nothing() {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let mut rng = common::rng(11);
    let q = common::random_q(&model, &mut rng);
    let v = common::random_vec(11, 1.0, &mut rng);
    let sole = model.frame_id(LEFT_SOLE).unwrap();
    let knee = model.joint_id("right_knee").unwrap();
    let (n, ()) = allocations(|| {
        for _ in 0..10 {
            forward_kinematics(&model, &mut data, &q).unwrap();
            frame_placement(&model, &mut data, &q, sole).unwrap();
            frame_jacobian(&model, &mut data, &q, sole, ReferenceFrame::World).unwrap();
            frame_jacobian(&model, &mut data, &q, sole, ReferenceFrame::Local).unwrap();
            point_jacobian(
                &model,
                &mut data,
                &q,
                knee,
                &Vector3::new(0.1, 0.0, 0.0),
                ReferenceFrame::World,
            )
            .unwrap();
            frame_jacobian_dot_times_v(&model, &mut data, &q, &v, sole, ReferenceFrame::World)
                .unwrap();
            center_of_mass(&model, &mut data, &q).unwrap();
            com_jacobian(&model, &mut data, &q).unwrap();
        }
    });
    assert_eq!(n, 0, "kinematics allocated {n} times");
}
