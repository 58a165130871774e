//! Walking-pattern planning of biped11 (issue 6): a 10-step walk at 200 Hz with the full-model ZMP check.

use std::hint::black_box;

use bipedyn::gait::dynamics::plan;
use bipedyn::gait::plan::WalkParams;
use bipedyn::gait::GaitPlanner;
use bipedyn::model::biped11::Biped11Params;
use criterion::Criterion;

pub fn benches(c: &mut Criterion) {
    let biped = Biped11Params::default();
    // The defaults otherwise: 1.6 s of quiet standing at each end (the preview horizon) make it 2,880 samples
    // (where the instructions per sample go: benches/README.md).
    let params = WalkParams {
        steps: 10,
        ..WalkParams::for_biped(&biped)
    };
    let mut g = c.benchmark_group("gait");
    g.sample_size(10);
    // Fresh result storage every time: ~3.3 MB of new memory per plan, which the operating system maps and
    // zeroes page by page (~640 page faults per plan on this VM, about 1.2 ms of the time).
    g.bench_function("plan_10_steps_200hz_with_zmp", |b| {
        b.iter(|| plan(black_box(&biped), black_box(&params)).unwrap())
    });
    // The same plan again with one `GaitPlanner` (what a parameter sweep or an optimiser does): the model is
    // built once and the result memory reused, nothing allocated.
    let mut planner = GaitPlanner::new(&biped).unwrap();
    g.bench_function("planner_10_steps_200hz_with_zmp", |b| {
        b.iter(|| {
            planner
                .plan(black_box(&params))
                .map(|w| w.dynamics.min_margin)
                .unwrap()
        })
    });
    g.finish();
}
