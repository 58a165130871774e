//! One tick of the walking controller (issue 12): biped11 (the servo robot preset) walking its default plan,
//! in double and in single support, between two samples (so the tick interpolates as well).

use std::hint::black_box;

use bipedyn::control::controller::{ControllerOptions, State, TickInput, WalkingController};
use bipedyn::gait::dynamics::plan;
use bipedyn::gait::plan::{Support, WalkParams};
use bipedyn::model::biped11::Biped11Params;
use criterion::Criterion;

/// A controller walking the servo robot's default plan, ticked up to the first tick halfway between two
/// samples in `support` after the first step has started; returns it with that tick's input.
pub fn walking_at(support: Support) -> (WalkingController, TickInput) {
    let biped = Biped11Params::servo_robot();
    let walk = plan(&biped, &WalkParams::for_biped(&biped)).unwrap();
    let mut c = WalkingController::new(&biped, &walk, &ControllerOptions::default()).unwrap();
    c.request_start().unwrap();
    let task = &walk.plan.task;
    let first_step = task
        .support
        .iter()
        .position(|s| *s != Support::Double)
        .unwrap();
    let i = (first_step + 100..walk.plan.len())
        .find(|&i| task.support[i] == support && task.support[i + 1] == support)
        .unwrap();
    for k in 0..=i {
        c.tick(&TickInput::new(
            task.time[k],
            walk.plan.q[k],
            walk.plan.qd[k],
        ));
    }
    let input = TickInput::new(
        0.5 * (task.time[i] + task.time[i + 1]),
        walk.plan.q[i],
        walk.plan.qd[i],
    );
    assert_eq!(c.tick(&input).state, State::Walking);
    (c, input)
}

pub fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("controller_tick");
    for (name, support) in [
        ("double_support", Support::Double),
        ("single_support", Support::Left),
    ] {
        let (mut ctrl, input) = walking_at(support);
        // Ticking again at the same time is a full tick (the walk time does not move).
        g.bench_function(name, |b| b.iter(|| ctrl.tick(black_box(&input)).torque[3]));
    }
    g.finish();
}
