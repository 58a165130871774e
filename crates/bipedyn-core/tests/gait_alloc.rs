//! A `GaitPlanner` allocates nothing when it plans a walk of the size it has planned before (counting global
//! allocator, per thread).
#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`; test only

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use bipedyn_core::gait::plan::WalkParams;
use bipedyn_core::gait::GaitPlanner;
use bipedyn_core::model::biped11::Biped11Params;

struct Counting;

thread_local! {
    static ON: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ON.with(|c| c.get()) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ON.with(|c| c.get()) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Number of allocations made by `f` on this thread.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    COUNT.with(|c| c.set(0));
    ON.with(|c| c.set(true));
    let r = f();
    ON.with(|c| c.set(false));
    (COUNT.with(|c| c.get()), r)
}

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
