//! Walking-pattern planning of biped11 (issue 6): a 10-step walk at 200 Hz with the full-model ZMP check.

use std::hint::black_box;

use bipedyn::gait::dynamics::plan;
use bipedyn::gait::plan::WalkParams;
use bipedyn::model::biped11::Biped11Params;
use criterion::Criterion;

pub fn benches(c: &mut Criterion) {
    let biped = Biped11Params::default();
    // The defaults otherwise: 1.6 s of quiet standing at each end (the preview horizon) make it 2,880 samples,
    // about 19k instructions per sample under callgrind (36k before the gait-speed work): the fixed-base RNEA
    // 6.4k, the torso correction (leg IK by sines and cosines + CoM, 1.8 evaluations per sample, then the
    // angles) 6.4k, the torque profile 1.3k, the task-space plan with the preview control 1.5k, the contact
    // torques 0.9k, the splines 0.4k.
    let params = WalkParams {
        steps: 10,
        ..WalkParams::for_biped(&biped)
    };
    let mut g = c.benchmark_group("gait");
    g.sample_size(10);
    g.bench_function("plan_10_steps_200hz_with_zmp", |b| {
        b.iter(|| plan(black_box(&biped), black_box(&params)).unwrap())
    });
    g.finish();
}
