//! A `GaitPlanner` allocates nothing when it plans a walk of the size it has planned before (counting global
//! allocator, per thread).
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::gait::plan::WalkParams;
use bipedyn_core::gait::GaitPlanner;
use bipedyn_core::model::biped11::Biped11Params;
use bipedyn_core::testing::{count_allocations as allocations, CountingAllocator};

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

#[test]
fn planning_a_walk_of_the_same_size_again_allocates_nothing() {
    for biped in [Biped11Params::default(), Biped11Params::servo_robot()] {
        let mut planner = GaitPlanner::new(&biped).unwrap();
        let params = WalkParams {
            steps: 3,
            ..WalkParams::for_biped(&biped)
        };
        let (first, _) = allocations(|| planner.plan(&params).map(|_| ()).unwrap());
        assert!(first > 0, "the first plan allocates its result memory");
        let before = planner.walk().clone();
        let (n, _) = allocations(|| planner.plan(&params).map(|_| ()).unwrap());
        assert_eq!(n, 0, "{}: the second plan allocated {n} times", biped.name);
        // The same walk, bit for bit.
        assert_eq!(*planner.walk(), before);
        // A shorter walk fits in the same memory.
        let shorter = WalkParams {
            steps: 2,
            ..params.clone()
        };
        let (n, _) = allocations(|| planner.plan(&shorter).map(|_| ()).unwrap());
        assert_eq!(n, 0, "{}: a shorter plan allocated {n} times", biped.name);
    }
}

#[test]
fn the_planner_plans_what_the_one_shot_plan_does() {
    let biped = Biped11Params::default();
    let mut planner = GaitPlanner::new(&biped).unwrap();
    for steps in [2, 4, 1] {
        let params = WalkParams {
            steps,
            ..WalkParams::for_biped(&biped)
        };
        let one_shot = bipedyn_core::gait::dynamics::plan(&biped, &params).unwrap();
        assert_eq!(*planner.plan(&params).unwrap(), one_shot, "{steps} steps");
        let kinematics = bipedyn_core::gait::walk::plan_walk(&biped, &params).unwrap();
        assert_eq!(*planner.plan_walk(&params).unwrap(), kinematics);
    }
}
