//! The stride map (plain and variational) allocates nothing: checked with a counting global allocator.

// The per-thread counting allocator of bipedyn_core::testing: the test harness's own threads (its output, on
// a loaded machine late enough to fall inside the measured window) do not count.
#[global_allocator]
static ALLOC: bipedyn_core::testing::CountingAllocator = bipedyn_core::testing::CountingAllocator;

use bipedyn_core::testing::allocations as allocs;
use bipedyn_sim::math::SVec;
use bipedyn_sim::stride::{stride, stride_n_variational, StrideOptions};
use bipedyn_sim::walkers::*;

#[test]
fn stride_maps_do_not_allocate() {
    let opts = StrideOptions::default();
    let w = SimplestWalker::new(SimplestParams::default()).unwrap();
    let b = PassiveBiped::passive(BipedParams::default()).unwrap();
    let pw = PoweredBiped::paper_flat_ground().unwrap();
    let x = SVec::<4>::new(0.2003109, -0.1998325, 0.4006218, -0.015823);
    let xb = SVec::<4>::new(0.2, -0.2, 0.4, -0.016);
    let xp = SVec::<4>::new(0.165, -0.205, 0.330, -0.065);
    let before = allocs();
    for _ in 0..3 {
        stride(&w, &x, &opts)
            .unwrap()
            .into_step("simplest")
            .unwrap();
        stride(&b, &xb, &opts).unwrap().into_step("biped").unwrap();
        stride(&pw, &xp, &opts)
            .unwrap()
            .into_step("powered")
            .unwrap();
        stride_n_variational(&w, &x, 2, &opts).unwrap();
        stride_n_variational(&pw, &xp, 1, &opts).unwrap();
    }
    let after = allocs();
    assert_eq!(
        after - before,
        0,
        "the stride maps allocated {} times",
        after - before
    );
}
